#include "gpu_test_devices.hpp"

#include <gtest/gtest.h>

#include <cstdlib>
#include <map>
#include <memory>
#include <string>

namespace rotbench::test {

namespace {

// One context per device for the whole run, destroyed by the environment's TearDown: Vulkan
// devices must not outlive main() (lavapipe's own exit handlers have run by then).
std::map<std::uint32_t, std::unique_ptr<vk::Context>>& contexts() {
  static std::map<std::uint32_t, std::unique_ptr<vk::Context>> c;
  return c;
}

// The in-process lavapipes (tests/DriverTests.cmake), unless the environment names the drivers:
// set before main(), so before the first Vulkan instance.
const bool kDriversChosen = [] {
  if (std::getenv("VK_DRIVER_FILES") == nullptr && std::getenv("VK_ICD_FILENAMES") == nullptr &&
      *ROTBENCH_TEST_DRIVER_FILES != 0) {
    setenv("VK_DRIVER_FILES", ROTBENCH_TEST_DRIVER_FILES, 0);
  }
  return true;
}();

class ContextEnvironment : public ::testing::Environment {
 public:
  void TearDown() override { contexts().clear(); }
};
const auto* const kEnvironment = ::testing::AddGlobalTestEnvironment(new ContextEnvironment);

}  // namespace

std::vector<std::uint32_t> cpu_devices() {
  std::vector<std::uint32_t> out;
  for (const vk::DeviceInfo& d : vk::list_devices()) {
    if (d.type == "cpu") out.push_back(d.index);
  }
  return out;
}

vk::Context& context_for(std::uint32_t device) {
  auto& c = contexts()[device];
  if (!c) c = std::make_unique<vk::Context>(vk::ContextOptions{std::to_string(device), true});
  return *c;
}

// Kept under a key past any device index.
vk::Context& default_context() {
  auto& c = contexts()[~0U];
  if (!c) c = std::make_unique<vk::Context>(vk::ContextOptions{"", true});
  return *c;
}

}  // namespace rotbench::test
