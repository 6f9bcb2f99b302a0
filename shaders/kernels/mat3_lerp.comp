#version 460
#extension GL_GOOGLE_include_directive : require
#define IN0 18
#define IN1 1
#define OUT 4
#include "records.glsl"

// Input 0: (R0, R1), column-major; input 1: t.
void process(uint i) { out4(i, mat3_lerp(in0_mat3(i, 0u), in0_mat3(i, 9u), in1(i, 0u))); }
