#version 460
#extension GL_GOOGLE_include_directive : require
#define IN0 8
#define IN1 1
#define OUT 4
#include "records.glsl"

// Input 0: (q0, q1); input 1: t.
void process(uint i) { out4(i, quat_slerp(in0_vec4(i, 0u), in0_vec4(i, 4u), in1(i, 0u))); }
