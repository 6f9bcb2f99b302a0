#version 460
#extension GL_GOOGLE_include_directive : require
#define IN0 3
#define IN1 4
#define OUT 3
#include "records.glsl"

// Rodrigues with k_i, t_i stored as (k, t) (16 bytes): cos and sin are evaluated per point.
void process(uint i) { out3(i, axis_angle_rotate(in1_vec4(i, 0u), in0_vec3(i, 0u))); }
