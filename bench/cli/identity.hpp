// A run's identity, which its journal keeps and a --resume must match (output/journal.hpp): the
// command, the build and when it started, known before any device is open; then the device.
#pragma once

#include <string>
#include <vector>

#include "output/journal.hpp"
#include "vk/context.hpp"

namespace rotbench {

// argv: the command line as given, the program's name first; kept without it and --resume.
RunIdentity run_identity(const std::vector<std::string>& argv);

// The identity once its device is open: the device's name and driver added.
RunIdentity on_device(RunIdentity identity, const vk::DeviceInfo& device);

}  // namespace rotbench
