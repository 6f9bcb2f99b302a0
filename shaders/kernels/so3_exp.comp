#version 460
#extension GL_GOOGLE_include_directive : require
#define IN0 3
#define IN1 0
#define OUT 4
#include "records.glsl"

void process(uint i) { out4(i, so3_exp(in0_vec3(i, 0u))); }
