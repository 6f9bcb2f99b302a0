// The Vulkan devices the GPU tests run on: every CPU device present (both lavapipes when
// scripts/setup.sh installed them), each opened once with the validation layer on.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "vk/context.hpp"

namespace rotbench::test {

// The largest point count of the per-kernel cases: a prime past a million, or past 100 000 in
// the sanitizer build, where checking each point against the oracle costs ten times as much
// (the 20M and 64M cases cover the large-run paths in the release build).
#ifdef ROTBENCH_SANITIZED
inline constexpr std::size_t kLargeCase = 100003;
#else
inline constexpr std::size_t kLargeCase = 1000003;
#endif

// Found at run time, so the test list does not depend on the machine that built it.
std::vector<std::uint32_t> cpu_devices();
vk::Context& context_for(std::uint32_t device);
// The default device (the newest lavapipe).
vk::Context& default_context();

}  // namespace rotbench::test
