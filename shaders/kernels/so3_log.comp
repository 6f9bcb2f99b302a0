#version 460
#extension GL_GOOGLE_include_directive : require
#define IN0 4
#define IN1 0
#define OUT 3
#include "records.glsl"

void process(uint i) { out3(i, so3_log(in0_vec4(i, 0u))); }
