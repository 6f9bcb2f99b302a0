// A reduction kernel, the means' kind (shaders/lib/reduction.glsl): it maps each rotation of a
// set to a term and sums the terms, one partial sum per workgroup, which the host adds in double
// and turns into the mean (src/means/). Each entry of src/means/reductions.cpp declares once,
// with named fields, its shader and defines (read by the build: cmake/Shaders.cmake), the term's
// formula and shaders/lib function, how the workgroup adds and in what precision it accumulates,
// and the FLOPs and bytes of a rotation; the benchmark, the claims, the tests and
// `rotbench kernels` read them.
#pragma once

#include <cstdint>
#include <span>
#include <string_view>

#include "kernels/record_kernel.hpp"

namespace rotbench {

// How a workgroup adds its invocations' sums.
enum class WorkgroupSum : std::uint8_t {
  subgroup,  // subgroupAdd, then one shared slot per subgroup (subgroup arithmetic)
  shared,    // a tree over shared memory, halving each step behind a barrier
  // No workgroup sum: each subgroup stores its subgroupAdd, and the host adds workgroup size /
  // subgroup size partials per workgroup.
  per_subgroup,
};

constexpr std::string_view to_string(WorkgroupSum s) {
  switch (s) {
    case WorkgroupSum::shared:
      return "shared";
    case WorkgroupSum::per_subgroup:
      return "per_subgroup";
    case WorkgroupSum::subgroup:
      break;
  }
  return "subgroup";
}

struct ReductionKernel {
  std::string_view name{};
  std::string_view mean{};  // the mean it serves: chordal or karcher
  std::string_view formula{};
  // How the error of the mean it gives is bounded: derived (the chordal sum, for each set) or
  // measured.
  std::string_view error_bound_why{};
  std::string_view glsl{};     // the shaders/lib function of its term
  std::string_view shader{};   // its source in shaders/kernels/
  std::string_view defines{};  // preprocessor definitions of its build, space-separated
  WorkgroupSum workgroup_sum = WorkgroupSum::subgroup;
  Precision accumulator = Precision::f32;
  int sum_size = 0;  // scalars of a term, and of a partial sum
  // Per rotation, the term as the formula is written plus the sum_size adds of the accumulation;
  // transcendentals counts the atan2 calls apart (trig.glsl).
  double flops = 0;
  int transcendentals = 0;
  // Bytes read per rotation: the packed quaternion, and its weight when the set has weights.
  static constexpr std::size_t kRotationBytes = 16;
  static constexpr std::size_t kWeightBytes = 4;
  // The default build of its mean: the one `rotbench mean` and the claims use.
  bool default_build = false;

  std::size_t accumulator_bytes() const { return accumulator == Precision::f64 ? 8 : 4; }
  std::span<const std::uint32_t> spirv() const;  // kernels/spirv.hpp
};

}  // namespace rotbench
