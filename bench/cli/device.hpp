// The device a command runs on, chosen among every driver's (vk/driver_process.hpp).
#pragma once

#include <string>
#include <vector>

namespace rotbench {

// When the device's driver needs a process of its own, the command goes on there (argv, the
// command line as given, started again) and this does not return. Returns the device's index in
// this process, for vk::ContextOptions; in a driver's own process, the device it was started for.
std::string device_in_this_process(const std::string& wanted, const std::vector<std::string>& argv);

}  // namespace rotbench
