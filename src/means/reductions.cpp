// Each mean's reduction, once per build. The default is the per-subgroup sum in float: on lavapipe
// it is the fastest, the extra partials included, as llvmpipe runs each subgroup of a workgroup as
// a coroutine that a barrier suspends; and float accumulation keeps the mean's error far below the
// float inputs' own (results/catalogue, "Means"). The other builds are the comparison.
#include "means/reductions.hpp"

#include <algorithm>
#include <array>
#include <string>

namespace rotbench::means {

namespace {

constexpr std::string_view kChordal =
    "w q q^T, its 10 distinct entries summed; mean = the "
    "eigenvector of the largest eigenvalue (host, in double)";
constexpr std::string_view kKarcher = "(w log(mu^-1 q), w) summed; mu <- mu exp(sum w v / sum w)";
constexpr std::string_view kChordalBound =
    "derived for each set: 2 asin(2 |dM| / (gap - 2 |dM|)) with |dM| <= gamma_261 sum w |q|^2 "
    "(Davis-Kahan; src/means/means.hpp)";
constexpr std::string_view kKarcherBound =
    "measured, not derived: the iteration's fixed point moves with each step's log and atan2 "
    "error";

const std::array kKernels{
    ReductionKernel{.name = "chordal_sum",
                    .mean = "chordal",
                    .formula = kChordal,
                    .error_bound_why = kChordalBound,
                    .glsl = "chordal_term",
                    .shader = "chordal_sum.comp",
                    .sum_size = 10,
                    .flops = 24},
    ReductionKernel{.name = "chordal_sum_shared",
                    .mean = "chordal",
                    .formula = kChordal,
                    .error_bound_why = kChordalBound,
                    .glsl = "chordal_term",
                    .shader = "chordal_sum.comp",
                    .defines = "ROTBENCH_REDUCE_SHARED",
                    .workgroup_sum = WorkgroupSum::shared,
                    .sum_size = 10,
                    .flops = 24},
    ReductionKernel{.name = "chordal_sum_per_subgroup",
                    .mean = "chordal",
                    .formula = kChordal,
                    .error_bound_why = kChordalBound,
                    .glsl = "chordal_term",
                    .shader = "chordal_sum.comp",
                    .defines = "ROTBENCH_REDUCE_PER_SUBGROUP",
                    .workgroup_sum = WorkgroupSum::per_subgroup,
                    .sum_size = 10,
                    .flops = 24,
                    .default_build = true},
    ReductionKernel{.name = "chordal_sum_f64",
                    .mean = "chordal",
                    .formula = kChordal,
                    .error_bound_why = kChordalBound,
                    .glsl = "chordal_term",
                    .shader = "chordal_sum.comp",
                    .defines = "ROTBENCH_ACCUMULATE_DOUBLE",
                    .accumulator = Precision::f64,
                    .sum_size = 10,
                    .flops = 24},
    ReductionKernel{.name = "karcher_step",
                    .mean = "karcher",
                    .formula = kKarcher,
                    .error_bound_why = kKarcherBound,
                    .glsl = "karcher_term",
                    .shader = "karcher_step.comp",
                    .sum_size = 4,
                    .flops = 47,
                    .transcendentals = 1},
    ReductionKernel{.name = "karcher_step_shared",
                    .mean = "karcher",
                    .formula = kKarcher,
                    .error_bound_why = kKarcherBound,
                    .glsl = "karcher_term",
                    .shader = "karcher_step.comp",
                    .defines = "ROTBENCH_REDUCE_SHARED",
                    .workgroup_sum = WorkgroupSum::shared,
                    .sum_size = 4,
                    .flops = 47,
                    .transcendentals = 1},
    ReductionKernel{.name = "karcher_step_per_subgroup",
                    .mean = "karcher",
                    .formula = kKarcher,
                    .error_bound_why = kKarcherBound,
                    .glsl = "karcher_term",
                    .shader = "karcher_step.comp",
                    .defines = "ROTBENCH_REDUCE_PER_SUBGROUP",
                    .workgroup_sum = WorkgroupSum::per_subgroup,
                    .sum_size = 4,
                    .flops = 47,
                    .transcendentals = 1,
                    .default_build = true},
    ReductionKernel{.name = "karcher_step_f64",
                    .mean = "karcher",
                    .formula = kKarcher,
                    .error_bound_why = kKarcherBound,
                    .glsl = "karcher_term",
                    .shader = "karcher_step.comp",
                    .defines = "ROTBENCH_ACCUMULATE_DOUBLE",
                    .accumulator = Precision::f64,
                    .sum_size = 4,
                    .flops = 47,
                    .transcendentals = 1},
};

}  // namespace

std::span<const ReductionKernel> reduction_kernels() { return kKernels; }

const ReductionKernel* find_reduction_kernel(std::string_view name) {
  const auto* const it = std::find_if(kKernels.begin(), kKernels.end(),
                                      [&](const ReductionKernel& k) { return k.name == name; });
  return it == kKernels.end() ? nullptr : &*it;
}

const ReductionKernel* default_reduction(std::string_view mean) {
  const auto* const it =
      std::find_if(kKernels.begin(), kKernels.end(),
                   [&](const ReductionKernel& k) { return k.mean == mean && k.default_build; });
  return it == kKernels.end() ? nullptr : &*it;
}

std::optional<std::string> missing_feature(const vk::DeviceInfo& device,
                                           const ReductionKernel& kernel) {
  const std::string who = "device '" + device.name + "' lacks ";
  if (kernel.workgroup_sum != WorkgroupSum::shared && !device.subgroup_arithmetic) {
    return who + "subgroup arithmetic in compute shaders, which " + std::string(kernel.name) +
           " needs";
  }
  if (kernel.accumulator == Precision::f64 && !device.shader_float64) {
    return who + "shaderFloat64, which " + std::string(kernel.name) + " needs";
  }
  return std::nullopt;
}

}  // namespace rotbench::means
