#version 460
#extension GL_GOOGLE_include_directive : require
#define IN0 4
#define IN1 0
#define OUT 4
#include "records.glsl"

// (t1, t2, t3, gimbal lock 0 or 1).
void process(uint i) { out4(i, quat_to_euler(in0_vec4(i, 0u), euler_axis(0u), euler_axis(1u), euler_axis(2u))); }
