#include "cli/identity.hpp"

#include <ctime>

namespace rotbench {

RunIdentity run_identity(const std::vector<std::string>& argv) {
  RunIdentity id;
  for (std::size_t i = 1; i < argv.size(); ++i) {
    if (argv[i] != "--resume") id.arguments.push_back(argv[i]);
  }
  id.build = this_build();
  const std::time_t now = std::time(nullptr);
  char started[32];
  std::strftime(started, sizeof started, "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&now));
  id.started = started;
  return id;
}

RunIdentity on_device(RunIdentity identity, const vk::DeviceInfo& device) {
  identity.device = device.name + " (" + device.driver_info + ")";
  return identity;
}

}  // namespace rotbench
