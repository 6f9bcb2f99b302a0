#version 460
#extension GL_GOOGLE_include_directive : require
#define IN0 4
#define IN1 0
#define OUT 9
#include "records.glsl"

void process(uint i) { out_mat3(i, quat_to_mat3(in0_vec4(i, 0u))); }
