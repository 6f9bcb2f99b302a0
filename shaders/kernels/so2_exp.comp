#version 460
#extension GL_GOOGLE_include_directive : require
#define IN0 1
#define IN1 0
#define OUT 2
#include "records.glsl"

void process(uint i) { out2(i, so2_exp(in0(i, 0u))); }
