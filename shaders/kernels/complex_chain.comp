#version 460
#extension GL_GOOGLE_include_directive : require
#define IN0 2
#define IN1 0
#define OUT 2
#include "records.glsl"

// r <- r s, K = params[0] times from the identity, renormalised every M = params[1] steps
// (never when M = 0).
void process(uint i) {
  vec2 s = in0_vec2(i, 0u);
  vec2 r = vec2(real(1), real(0));
  uint steps = uint(pc.params[0]);
  uint every = uint(pc.params[1]);
  for (uint k = 1u; k <= steps; ++k) {
    r = complex_multiply(r, s);
    if (every != 0u && k % every == 0u) r = complex_renormalize(r);
  }
  out2(i, r);
}
