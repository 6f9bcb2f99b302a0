#version 460
#extension GL_GOOGLE_include_directive : require
#define IN0 3
#define IN1 0
#define OUT 9
#include "records.glsl"

void process(uint i) { out_mat3(i, euler_to_mat3(euler_axis(0u), euler_axis(1u), euler_axis(2u), in0_vec3(i, 0u))); }
