#include "kernels/spirv.hpp"

#include <algorithm>
#include <map>
#include <string>

#include "common/error.hpp"
#include "kernels/record_kernel.hpp"
#include "kernels/reduction_kernel.hpp"
#include "rotbench/spirv/registry.h"

namespace rotbench {

namespace {

const generated::SpirvEntry* embedded(std::string_view name) {
  const auto& registry = generated::kSpirv;
  const auto* found = std::find_if(registry.begin(), registry.end(),
                                   [&](const generated::SpirvEntry& e) { return e.name == name; });
  return found == registry.end() ? nullptr : found;
}

std::map<std::string, std::vector<std::uint32_t>, std::less<>>& compiled() {
  static std::map<std::string, std::vector<std::uint32_t>, std::less<>> words;
  return words;
}

}  // namespace

bool is_embedded_spirv(std::string_view name) { return embedded(name) != nullptr; }

void add_spirv(std::string name, std::vector<std::uint32_t> words) {
  if (is_embedded_spirv(name)) {
    throw Error(ExitCode::usage, "SPIR-V '" + name + "' is a built-in kernel's");
  }
  compiled()[std::move(name)] = std::move(words);
}

std::span<const std::uint32_t> spirv_named(std::string_view name) {
  if (const auto* found = embedded(name)) return found->words;
  if (const auto found = compiled().find(name); found != compiled().end()) return found->second;
  throw Error(ExitCode::failure, "no SPIR-V named '" + std::string(name) + "' was built");
}

std::span<const std::uint32_t> RecordKernel::spirv() const { return spirv_named(name); }
std::span<const std::uint32_t> ReductionKernel::spirv() const { return spirv_named(name); }

std::span<const std::uint32_t> RecordKernel::compute_only_spirv() const {
  return spirv_named(std::string(name) + "_compute_only");
}

}  // namespace rotbench
