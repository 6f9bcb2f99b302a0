#version 460
#extension GL_GOOGLE_include_directive : require
#define IN0 3
#define IN1 9
#define OUT 3
#include "records.glsl"

// v' = R_i v_i, R_i stored as 9 floats, column-major (36 bytes).
void process(uint i) { out3(i, in1_mat3(i, 0u) * in0_vec3(i, 0u)); }
