#version 460
#extension GL_GOOGLE_include_directive : require
#define IN0 2
#define IN1 2
#define OUT 2
#include "records.glsl"

// z_i w_i, z_i = (cos t_i, sin t_i) stored as 2 floats (8 bytes).
void process(uint i) { out2(i, complex_multiply(in1_vec2(i, 0u), in0_vec2(i, 0u))); }
