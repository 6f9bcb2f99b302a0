#version 460
#extension GL_GOOGLE_include_directive : require
#define IN0 2
#define IN1 0
#define OUT 1
#include "records.glsl"

void process(uint i) { out1(i, 0u, so2_log(in0_vec2(i, 0u))); }
