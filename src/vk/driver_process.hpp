// Every Vulkan device of every driver rotbench can run (vk/drivers.hpp), and running a command on
// one whose driver needs a process of its own: this program started again under that driver's
// dynamic loader, with only that driver's ICD, and told which of its devices to open.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "vk/context.hpp"
#include "vk/drivers.hpp"

namespace rotbench {

struct Device {
  vk::DeviceInfo info;               // info.index: the device's number in the list
  std::optional<vk::Driver> driver;  // set: its driver runs in a process of its own
  std::uint32_t local_index = 0;     // its index in the process that runs it
};

struct DeviceList {
  std::vector<Device> devices;           // this process's devices first, then each driver's
  std::vector<std::string> unavailable;  // one line per driver that could not be loaded
};

// In a process started for one driver, or where the user chose the drivers, only this process's
// devices.
DeviceList all_devices();

// `rotbench devices --json`: how a driver's process tells its devices to the one that started it,
// and the list scripts read (tools/rotbench_tools/devices.py). `default_index`, where given, is
// marked "default": true, the device `rotbench run` takes without --device.
std::string devices_json(const std::vector<vk::DeviceInfo>& devices,
                         std::optional<std::uint32_t> default_index = std::nullopt);

// The device `wanted` names among all of them (vk::choose_device's rules over the whole list).
const Device& choose(const DeviceList& list, const std::string& wanted);

// Runs this program again with `args` (after argv[0]) in the device's driver process, told to open
// that device; does not return.
[[noreturn]] void exec_for_device(const Device& device, const std::vector<std::string>& args);

// The command that starts this program in this process's driver environment: the driver's loader
// and library path first when this process runs under one.
std::vector<std::string> self_command();

}  // namespace rotbench
