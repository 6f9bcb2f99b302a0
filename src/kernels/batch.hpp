// The float CPU reference over whole arrays: the loop form the compiler vectorises (one point per
// SIMD lane, as llvmpipe runs one invocation per lane), instantiated from each kernel's reference
// function so the formula is still written once.
#pragma once

#include <cstddef>

#include "kernels/kernel.hpp"

namespace rotbench {

// Coordinate c of point i is in[c][i * stride]: stride 1 for soa, 3 for packed float3, 2 for
// packed 2D points.
struct StridedArrays {
  const float* in[3];
  float* out[3];
  std::size_t stride;
};

// Compiled for AVX-512, AVX2 and the x86-64 baseline, chosen at load time by the CPU
// (function multiversioning), so the reference uses the vector width of the machine it runs on
// as llvmpipe does, and the binary still runs everywhere. No FMA target: a contracted a*b + c
// would no longer be the shader formula's rounding.
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__) && !defined(__SANITIZE_ADDRESS__)
#define ROTBENCH_SIMD_CLONES __attribute__((target_clones("avx512f", "avx2", "default")))
#else
#define ROTBENCH_SIMD_CLONES
#endif

template <auto Reference>
ROTBENCH_SIMD_CLONES void apply_batch(const RotationParams& params, const StridedArrays& a, std::size_t begin,
                 std::size_t end, int dim) {
  const std::size_t s = a.stride;
  if (dim == 3) {
    for (std::size_t i = begin; i < end; ++i) {
      const glm::vec3 r = Reference(params, glm::vec3(a.in[0][i * s], a.in[1][i * s], a.in[2][i * s]));
      a.out[0][i * s] = r.x;
      a.out[1][i * s] = r.y;
      a.out[2][i * s] = r.z;
    }
  } else {
    for (std::size_t i = begin; i < end; ++i) {
      const glm::vec3 r = Reference(params, glm::vec3(a.in[0][i * s], a.in[1][i * s], 0.0F));
      a.out[0][i * s] = r.x;
      a.out[1][i * s] = r.y;
    }
  }
}

}  // namespace rotbench
