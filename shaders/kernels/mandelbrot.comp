#version 460
#extension GL_GOOGLE_include_directive : require
#define IN0 2
#define IN1 0
#define OUT 1
#include "records.glsl"

// The pixel is c, z0 = 0; params[0] is the iteration limit.
void process(uint i) { out1(i, 0u, escape_iterations(vec2(real(0), real(0)), in0_vec2(i, 0u), real(pc.params[0]))); }
