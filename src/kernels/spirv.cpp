#include "kernels/spirv.hpp"

#include <algorithm>
#include <string>

#include "common/error.hpp"
#include "kernels/record_kernel.hpp"
#include "rotbench/spirv/registry.h"

namespace rotbench {

std::span<const std::uint32_t> spirv_named(std::string_view name) {
  const auto& registry = generated::kSpirv;
  const auto* found = std::find_if(registry.begin(), registry.end(),
                                   [&](const generated::SpirvEntry& e) { return e.name == name; });
  if (found == registry.end()) {
    throw Error(ExitCode::failure, "no SPIR-V named '" + std::string(name) + "' was built");
  }
  return found->words;
}

std::span<const std::uint32_t> RecordKernel::spirv() const { return spirv_named(name); }

std::span<const std::uint32_t> RecordKernel::compute_only_spirv() const {
  return spirv_named(std::string(name) + "_compute_only");
}

}  // namespace rotbench
