#version 460
#extension GL_GOOGLE_include_directive : require
#define IN0 9
#define IN1 0
#define OUT 4
#include "records.glsl"

void process(uint i) { out4(i, mat3_to_quat(in0_mat3(i, 0u))); }
