#version 460
#extension GL_GOOGLE_include_directive : require
#define IN0 4
#define IN1 0
#define OUT 4
#include "records.glsl"

// r <- r s, K = params[0] times from the identity, renormalised every M = params[1] steps
// (never when M = 0).
void process(uint i) {
  vec4 s = in0_vec4(i, 0u);
  vec4 r = vec4(real(0), real(0), real(0), real(1));
  uint steps = uint(pc.params[0]);
  uint every = uint(pc.params[1]);
  for (uint k = 1u; k <= steps; ++k) {
    r = quat_multiply(r, s);
    if (every != 0u && k % every == 0u) r = quat_renormalize(r);
  }
  out4(i, r);
}
