#version 460
#extension GL_GOOGLE_include_directive : require
#define SUM_SIZE 4
#include "reduction.glsl"

// (w log(mu^-1 q), w): the weighted tangent vectors and the weights, summed.
void add_term(uint i, vec4 q, real w) {
  vec4 mu = vec4(pc.params[0], pc.params[1], pc.params[2], pc.params[3]);
  vec4 t = karcher_term(mu, q, w);
  accumulate(0u, t.x);
  accumulate(1u, t.y);
  accumulate(2u, t.z);
  accumulate(3u, t.w);
}
