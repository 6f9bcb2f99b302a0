#include "cli/device.hpp"

#include <cstdio>

#include "common/error.hpp"
#include "report/output.hpp"
#include "vk/driver_process.hpp"

namespace rotbench {

std::string device_in_this_process(const std::string& wanted,
                                   const std::vector<std::string>& argv) {
  if (vk::this_process_driver()) return wanted;
  const DeviceList list = all_devices();
  const Device& device = [&]() -> const Device& {
    try {
      return choose(list, wanted);
    } catch (const Error&) {
      for (const std::string& line : list.unavailable) {
        std::fprintf(stderr, "rotbench: %s\n", line.c_str());
      }
      throw;
    }
  }();
  if (device.driver) {
    keep_locks_across_exec();  // the run goes on in the driver's own process, the same pid
    exec_for_device(device, {argv.begin() + 1, argv.end()});
  }
  return std::to_string(device.local_index);
}

}  // namespace rotbench
