#version 460
#extension GL_GOOGLE_include_directive : require
#define IN0 4
#define IN1 0
#define OUT 4
#include "records.glsl"

void process(uint i) { out4(i, quat_to_axis_angle(in0_vec4(i, 0u))); }
