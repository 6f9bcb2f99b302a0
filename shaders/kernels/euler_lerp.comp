#version 460
#extension GL_GOOGLE_include_directive : require
#define IN0 6
#define IN1 1
#define OUT 4
#include "records.glsl"

// Input 0: (e0, e1), XYZ Euler angles; input 1: t.
void process(uint i) { out4(i, euler_lerp(in0_vec3(i, 0u), in0_vec3(i, 3u), in1(i, 0u))); }
