#version 460
#extension GL_GOOGLE_include_directive : require
#define SUM_SIZE 10
#include "reduction.glsl"

// The ten distinct entries of w q q^T, columns from the diagonal down: M00 M10 M20 M30 M11 M21
// M31 M22 M32 M33. Written out: indexed by a loop, llvmpipe keeps the matrix and the
// accumulators in memory and runs at a fraction of the unrolled rate.
void add_term(uint i, vec4 q, real w) {
  mat4 m = chordal_term(q, w);
  accumulate(0u, m[0][0]);
  accumulate(1u, m[0][1]);
  accumulate(2u, m[0][2]);
  accumulate(3u, m[0][3]);
  accumulate(4u, m[1][1]);
  accumulate(5u, m[1][2]);
  accumulate(6u, m[1][3]);
  accumulate(7u, m[2][2]);
  accumulate(8u, m[2][3]);
  accumulate(9u, m[3][3]);
}
