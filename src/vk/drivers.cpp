#include "vk/drivers.hpp"

#include <array>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <memory>

#include <nlohmann/json.hpp>

#include "common/error.hpp"
#include "vk/checkout_paths.hpp"
#include "vk/context.hpp"

namespace rotbench::vk {

std::optional<std::filesystem::path> installed_data_dir() {
  // An installed program has its data folder beside its bin/ (cmake/Install.cmake); one in the
  // build tree, or copied from it, has none there.
  std::error_code ec;
  const std::filesystem::path self = std::filesystem::read_symlink("/proc/self/exe", ec);
  const std::filesystem::path data =
      (self.parent_path() / ROTBENCH_INSTALLED_DATA).lexically_normal();
  if (!ec && std::filesystem::is_directory(data, ec)) return data;
  return std::nullopt;
}

std::filesystem::path drivers_file() {
  if (const char* env = std::getenv("ROTBENCH_DRIVERS")) return env;
  // A driver's own process is started under the driver's loader, which /proc/self/exe then
  // names: its parent passes the list it read (bench/driver_process.cpp).
  if (const auto data = installed_data_dir()) return *data / "drivers.json";
  return checkout_drivers_file();
}

std::filesystem::path glsl_dir() {
  if (const auto data = installed_data_dir()) return *data / "glsl";
  return checkout_glsl_dir();
}

namespace {

std::vector<Driver> read_drivers() {
  const std::filesystem::path path = drivers_file();
  std::error_code ec;
  if (path.empty() || !std::filesystem::exists(path, ec)) return {};
  std::ifstream in(path);
  std::vector<Driver> out;
  try {
    for (const auto& d : nlohmann::json::parse(in)) {
      out.push_back({d.at("name"), d.value("deb", ""), d.at("package"),
                     d.at("icd").get<std::string>(), d.at("loader").get<std::string>(),
                     d.at("library_path")});
    }
  } catch (const nlohmann::json::exception& e) {
    throw Error(ExitCode::usage, "cannot read the driver list '" + path.string() +
                                     "' (run scripts/setup.sh again): " + e.what());
  }
  return out;
}

// The installed version of a Debian package, from dpkg; empty where there is none (or no dpkg).
std::string installed_version(const std::string& deb) {
  const std::string command = "dpkg-query -W -f='${Version}' " + deb + " 2>/dev/null";
  const std::unique_ptr<FILE, int (*)(FILE*)> pipe(::popen(command.c_str(), "r"), ::pclose);
  if (!pipe) return "";
  std::string version;
  std::array<char, 256> chunk{};
  while (std::fgets(chunk.data(), chunk.size(), pipe.get()) != nullptr) version += chunk.data();
  return version;
}

bool starts_with(const std::string& text, const std::string& prefix) {
  return !prefix.empty() && text.starts_with(prefix);
}

}  // namespace

std::string driver_package(const DeviceInfo& device) {
  for (const Driver& d : installed_drivers()) {
    // "Mesa 26.2.6" begins its driver_info; "SwiftShader" its device name.
    if (starts_with(device.driver_info, d.name) || starts_with(device.name, d.name)) {
      return d.deb.empty() ? d.package : d.deb + " " + d.package;
    }
  }
  // A Mesa the list does not have is the system's: its driver_info has no Debian revision.
  if (!device.driver_info.starts_with("Mesa ")) return "";
  const std::string version = installed_version("mesa-vulkan-drivers");
  return version.empty() ? "" : "mesa-vulkan-drivers " + version;
}

const std::vector<Driver>& installed_drivers() {
  static const std::vector<Driver> drivers = read_drivers();
  return drivers;
}

std::optional<Driver> this_process_driver() {
  const char* name = std::getenv("ROTBENCH_DRIVER");
  if (name == nullptr) return std::nullopt;
  for (const Driver& d : installed_drivers()) {
    if (d.name == name) return d;
  }
  return std::nullopt;
}

bool user_chose_drivers() {
  return std::getenv("VK_DRIVER_FILES") != nullptr || std::getenv("VK_ICD_FILENAMES") != nullptr;
}

void add_in_process_drivers() {
  static const bool done = [] {
    if (user_chose_drivers()) return true;
    std::string files;
    if (const char* add = std::getenv("VK_ADD_DRIVER_FILES")) files = add;
    for (const Driver& d : installed_drivers()) {
      if (d.own_process()) continue;
      files += (files.empty() ? "" : ":") + d.icd.string();
    }
    if (!files.empty()) setenv("VK_ADD_DRIVER_FILES", files.c_str(), 1);
    return true;
  }();
  (void)done;
}

}  // namespace rotbench::vk
