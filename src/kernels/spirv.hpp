// The SPIR-V of every kernel build, compiled by the build from the kernel tables' .shader and
// .defines fields (cmake/Shaders.cmake) and embedded in the binary, and of the declared kernels,
// compiled at run time.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace rotbench {

// The SPIR-V named `name`: a kernel's name, and for a point kernel's other builds its name and the
// build's (quat_fast_descriptors, quat_fast_subgroup_uniform, quat_fast_float16). Throws Error
// when the build compiled none of that name.
std::span<const std::uint32_t> spirv_named(std::string_view name);

// Whether the build embedded SPIR-V of that name.
bool is_embedded_spirv(std::string_view name);

// Serves `words` as the SPIR-V named `name` from now on: a declared kernel's builds, compiled at
// run time (declared/kernel_file.hpp). A name the build embedded is refused.
void add_spirv(std::string name, std::vector<std::uint32_t> words);

}  // namespace rotbench
