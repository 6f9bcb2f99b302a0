// The reduction kernels (kernels/reduction_kernel.hpp): each mean's term, in every build the
// benchmark compares (how the workgroup adds, in what precision it accumulates).
#pragma once

#include <optional>
#include <span>
#include <string>
#include <string_view>

#include "kernels/reduction_kernel.hpp"
#include "vk/context.hpp"

namespace rotbench::means {

std::span<const ReductionKernel> reduction_kernels();
// nullptr when no kernel has that name.
const ReductionKernel* find_reduction_kernel(std::string_view name);
// The default build of a mean ("chordal" or "karcher"); nullptr for another name.
const ReductionKernel* default_reduction(std::string_view mean);
// Why this device cannot run the kernel (subgroup arithmetic, shaderFloat64), or nothing.
std::optional<std::string> missing_feature(const vk::DeviceInfo& device,
                                           const ReductionKernel& kernel);

}  // namespace rotbench::means
