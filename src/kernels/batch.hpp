// The float CPU reference over whole arrays: the loop form the compiler vectorises (one point per
// SIMD lane, as llvmpipe runs one invocation per lane), instantiated from each kernel's reference
// function so the formula is still written once.
#pragma once

#include <cstddef>

#include "kernels/kernel.hpp"

namespace rotbench {

// Coordinate c of point i is in[c][i * stride]: stride 1 for soa, 3 for packed float3, 2 for
// packed 2D points (the only strides the suite uses).
struct StridedArrays {
  const float* in[3];
  float* out[3];
  std::size_t stride;
};

// Compiled for AVX-512, AVX2 and the x86-64 baseline, chosen at load time by the CPU
// (function multiversioning), so the reference uses the vector width of the machine it runs on
// as llvmpipe does, and the binary still runs everywhere. No FMA target: a contracted a*b + c
// would no longer be the shader formula's rounding.
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__) && \
    !defined(__SANITIZE_ADDRESS__)
#define ROTBENCH_SIMD_CLONES __attribute__((target_clones("avx512f", "avx2", "default")))
#else
#define ROTBENCH_SIMD_CLONES
#endif

// One loop per (dimension, stride) known at compile time, over restrict-qualified pointers: with
// a run-time stride and six possibly aliasing arrays GCC's vectoriser gives up (more alias checks
// than it will version for), and the loop runs one point at a time.
template <auto Reference, int Dim, std::size_t Stride>
ROTBENCH_SIMD_CLONES void apply_strided(const PointParams& params, const float* __restrict x,
                                        const float* __restrict y, const float* __restrict z,
                                        float* __restrict ox, float* __restrict oy,
                                        float* __restrict oz, std::size_t begin, std::size_t end) {
  for (std::size_t i = begin; i < end; ++i) {
    const std::size_t k = i * Stride;
    const glm::vec3 r = Reference(params, glm::vec3(x[k], y[k], Dim == 3 ? z[k] : 0.0F));
    ox[k] = r.x;
    oy[k] = r.y;
    if constexpr (Dim == 3) oz[k] = r.z;
  }
}

template <auto Reference>
void apply_batch(const PointParams& params, const StridedArrays& a, std::size_t begin,
                 std::size_t end, int dim) {
  const auto run = [&]<int Dim, std::size_t Stride>() {
    apply_strided<Reference, Dim, Stride>(params, a.in[0], a.in[1], a.in[2], a.out[0], a.out[1],
                                          a.out[2], begin, end);
  };
  if (a.stride == 1) {
    dim == 3 ? run.template operator()<3, 1>() : run.template operator()<2, 1>();
  } else if (dim == 3) {
    run.template operator()<3, 3>();  // packed float3
  } else {
    run.template operator()<2, 2>();  // packed 2D points
  }
}

}  // namespace rotbench
