// The SPIR-V of every kernel build, compiled by the build from the kernel tables' .shader and
// .defines fields (cmake/Shaders.cmake) and embedded in the binary.
#pragma once

#include <cstdint>
#include <span>
#include <string_view>

namespace rotbench {

// The SPIR-V named `name`: a kernel's name, and for a point kernel's other builds its name and the
// build's (quat_fast_descriptors, quat_fast_subgroup_uniform, quat_fast_float16). Throws Error
// when the build compiled none of that name.
std::span<const std::uint32_t> spirv_named(std::string_view name);

}  // namespace rotbench
