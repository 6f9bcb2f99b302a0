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

template <auto Reference>
void apply_batch(const RotationParams& params, const StridedArrays& a, std::size_t begin,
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
