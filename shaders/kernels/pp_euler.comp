#version 460
#extension GL_GOOGLE_include_directive : require
#define IN0 3
#define IN1 3
#define OUT 3
#include "records.glsl"

// R = Rx Ry Rz from the angles (12 bytes): six sin/cos and two matrix products per point.
void process(uint i) { out3(i, euler_to_mat3(0, 1, 2, in1_vec3(i, 0u)) * in0_vec3(i, 0u)); }
