#version 460
#extension GL_GOOGLE_include_directive : require
#define IN0 2
#define IN1 0
#define OUT 1
#include "records.glsl"

// The pixel is z0, c = (params[1], params[2]); params[0] is the iteration limit.
void process(uint i) {
  vec2 c = vec2(real(pc.params[1]), real(pc.params[2]));
  out1(i, 0u, escape_iterations(in0_vec2(i, 0u), c, real(pc.params[0])));
}
