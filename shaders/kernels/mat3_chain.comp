#version 460
#extension GL_GOOGLE_include_directive : require
#define IN0 9
#define IN1 0
#define OUT 9
#include "records.glsl"

// r <- r s, K = params[0] times from the identity, renormalised every M = params[1] steps
// (never when M = 0).
void process(uint i) {
  mat3 s = in0_mat3(i, 0u);
  mat3 r = mat3(real(1));
  uint steps = uint(pc.params[0]);
  uint every = uint(pc.params[1]);
  for (uint k = 1u; k <= steps; ++k) {
    r = r * s;
    if (every != 0u && k % every == 0u) r = mat3_renormalize(r);
  }
  out_mat3(i, r);
}
