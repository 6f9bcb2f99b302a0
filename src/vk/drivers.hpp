// The Vulkan implementations rotbench runs beside the system's, as scripts/setup.sh unpacked them
// and listed them in .deps/drivers.json (scripts/drivers.py). One built against this system's C
// library joins the loader's drivers in this process (add_in_process_drivers). One built against
// a newer C library cannot be loaded here: a process of its own runs it, started under the dynamic
// loader it brings (vk/driver_process.hpp).
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace rotbench::vk {

struct DeviceInfo;

struct Driver {
  std::string name;     // "Mesa 26.2.6", "SwiftShader"
  std::string deb;      // the Debian package it was unpacked from: "mesa-vulkan-drivers"
  std::string package;  // that package's version: "26.2.6-1"
  std::filesystem::path icd;
  std::filesystem::path loader;  // empty: this process can load it
  std::string library_path;      // the loader's --library-path
  bool own_process() const { return !loader.empty(); }
};

// The driver list this process reads: the file ROTBENCH_DRIVERS names (empty: none); else, for
// an installed rotbench, <prefix>/share/rotbench/drivers.json; else the checkout's
// .deps/drivers.json (the ROTBENCH_DRIVERS cache variable of the build).
std::filesystem::path drivers_file();

// An installed rotbench's data folder, <prefix>/share/rotbench; none for one in its build tree.
std::optional<std::filesystem::path> installed_data_dir();

// The GLSL library a shader compiled at run time includes: an installed rotbench's
// <prefix>/share/rotbench/glsl, else the checkout's shaders/lib.
std::filesystem::path glsl_dir();

// What drivers_file() lists: nothing when there is none. A file that cannot be read is an Error.
const std::vector<Driver>& installed_drivers();

// Inside a process started for one driver (ROTBENCH_DRIVER names it), that driver.
std::optional<Driver> this_process_driver();

// The Debian package and version of the driver `device` runs on, as "mesa-vulkan-drivers
// 22.3.6-1+deb12u2": an unpacked driver's from the list, the system's Mesa from dpkg; empty for
// a driver that no Debian package rotbench knows of brought (its driver_info names its version).
std::string driver_package(const DeviceInfo& device);

// Whether the user chose the loader's drivers (VK_DRIVER_FILES, VK_ICD_FILENAMES): then rotbench
// adds none and starts no driver process of its own.
bool user_chose_drivers();

// Adds the ICD manifest of every in-process driver to the loader's (VK_ADD_DRIVER_FILES) before
// the first instance, unless the user chose the drivers.
void add_in_process_drivers();

}  // namespace rotbench::vk
