// The Vulkan devices the GPU tests run on: every CPU device present (both lavapipes when
// scripts/setup.sh installed them), each opened once with the validation layer on.
#pragma once

#include <cstdint>
#include <vector>

#include "vk/context.hpp"

namespace rotbench::test {

// Found at run time, so the test list does not depend on the machine that built it.
std::vector<std::uint32_t> cpu_devices();
vk::Context& context_for(std::uint32_t device);
// The default device (the newest lavapipe).
vk::Context& default_context();

}  // namespace rotbench::test
