#include "vk/driver_process.hpp"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <sstream>

#include <nlohmann/json.hpp>

#include "common/error.hpp"

namespace rotbench {

namespace {

// AddressSanitizer's runtime must be the first library the system's loader maps: under another
// driver's ld-linux-x86-64.so.2 the process dies before main. So a sanitized build lists only
// the drivers of its own process.
#ifdef __SANITIZE_ADDRESS__
constexpr bool kSanitized = true;
#else
constexpr bool kSanitized = false;
#endif

// This program's own path: a process started under a driver's loader sees the loader as its
// executable, so the process that started it says (ROTBENCH_SELF).
std::string self_path() {
  if (const char* self = std::getenv("ROTBENCH_SELF")) return self;
  return std::filesystem::read_symlink("/proc/self/exe");
}

// This process's environment with `changes` (NAME=value) in place of the same names.
std::vector<std::string> environment_with(const std::vector<std::string>& changes) {
  std::map<std::string, std::string> env;
  for (char** e = environ; *e != nullptr; ++e) {
    const std::string entry = *e;
    env[entry.substr(0, entry.find('='))] = entry;
  }
  for (const std::string& c : changes) env[c.substr(0, c.find('='))] = c;
  std::vector<std::string> out;
  out.reserve(env.size());
  for (auto& [name, entry] : env) out.push_back(entry);
  return out;
}

std::vector<char*> pointers(std::vector<std::string>& words) {
  std::vector<char*> out;
  out.reserve(words.size() + 1);
  for (std::string& w : words) out.push_back(w.data());
  out.push_back(nullptr);
  return out;
}

// How a driver's process is started: under its loader, with only its ICD, knowing its driver.
std::vector<std::string> driver_command(const vk::Driver& d, const std::vector<std::string>& args) {
  std::vector<std::string> command{d.loader, "--library-path", d.library_path, self_path()};
  command.insert(command.end(), args.begin(), args.end());
  return command;
}

std::vector<std::string> driver_environment(const vk::Driver& d) {
  return {"ROTBENCH_DRIVER=" + d.name, "VK_DRIVER_FILES=" + d.icd.string(),
          "ROTBENCH_SELF=" + self_path(), "ROTBENCH_DRIVERS=" + vk::drivers_file().string()};
}

struct Captured {
  int status = -1;
  std::string out;
  std::string err;
};

// Runs `command` with `changes` to the environment; its stdout and stderr captured.
Captured run_captured(std::vector<std::string> command, const std::vector<std::string>& changes) {
  Captured result;
  int out_pipe[2];
  if (pipe(out_pipe) != 0) return result;
  char err_path[] = "/tmp/rotbench-stderr-XXXXXX";
  const int err_fd = mkstemp(err_path);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_adddup2(&actions, out_pipe[1], STDOUT_FILENO);
  posix_spawn_file_actions_addclose(&actions, out_pipe[0]);
  if (err_fd >= 0) posix_spawn_file_actions_adddup2(&actions, err_fd, STDERR_FILENO);
  std::vector<std::string> env = environment_with(changes);
  const std::vector<char*> argv = pointers(command);
  const std::vector<char*> envp = pointers(env);
  pid_t child = 0;
  const int spawned = posix_spawn(&child, argv[0], &actions, nullptr, argv.data(), envp.data());
  posix_spawn_file_actions_destroy(&actions);
  close(out_pipe[1]);
  if (spawned == 0) {
    char buffer[4096];
    for (ssize_t n; (n = read(out_pipe[0], buffer, sizeof buffer)) > 0;) {
      result.out.append(buffer, static_cast<std::size_t>(n));
    }
    int status = 0;
    while (waitpid(child, &status, 0) < 0 && errno == EINTR) {
    }
    result.status = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  }
  close(out_pipe[0]);
  if (err_fd >= 0) {
    lseek(err_fd, 0, SEEK_SET);
    char buffer[4096];
    for (ssize_t n; (n = read(err_fd, buffer, sizeof buffer)) > 0;) {
      result.err.append(buffer, static_cast<std::size_t>(n));
    }
    close(err_fd);
    unlink(err_path);
  }
  return result;
}

std::string last_line(const std::string& text) {
  std::istringstream in(text);
  std::string line, last;
  while (std::getline(in, line)) {
    if (!line.empty()) last = line;
  }
  return last;
}

vk::DeviceInfo info_from_json(const nlohmann::json& j) {
  vk::DeviceInfo d;
  d.index = j.at("index");
  d.name = j.at("name");
  d.type = j.at("type");
  d.driver_name = j.at("driver_name");
  d.driver_info = j.at("driver_info");
  d.api_version = j.at("api_version");
  d.api_version_raw = j.at("api_version_raw");
  return d;
}

}  // namespace

std::string devices_json(const std::vector<vk::DeviceInfo>& devices,
                         std::optional<std::uint32_t> default_index) {
  nlohmann::json out = nlohmann::json::array();
  for (const vk::DeviceInfo& d : devices) {
    out.push_back({{"index", d.index},
                   {"name", d.name},
                   {"type", d.type},
                   {"driver_name", d.driver_name},
                   {"driver_info", d.driver_info},
                   {"api_version", d.api_version},
                   {"api_version_raw", d.api_version_raw}});
    if (default_index) out.back()["default"] = d.index == *default_index;
  }
  return out.dump(2);
}

DeviceList all_devices() {
  DeviceList list;
  for (const vk::DeviceInfo& d : vk::list_devices())
    list.devices.push_back({d, std::nullopt, d.index});
  if (vk::this_process_driver() || vk::user_chose_drivers()) return list;
  for (const vk::Driver& driver : vk::installed_drivers()) {
    if (!driver.own_process()) continue;
    if (kSanitized) continue;
    const Captured c =
        run_captured(driver_command(driver, {"devices", "--json"}), driver_environment(driver));
    try {
      if (c.status != 0) throw std::runtime_error(last_line(c.err));
      for (const auto& j : nlohmann::json::parse(c.out)) {
        vk::DeviceInfo info = info_from_json(j);
        const std::uint32_t local = info.index;
        info.index = static_cast<std::uint32_t>(list.devices.size());
        list.devices.push_back({info, driver, local});
      }
    } catch (const std::exception& e) {
      list.unavailable.push_back("driver '" + driver.name + "' (" + driver.loader.string() +
                                 ") cannot be loaded: " +
                                 (std::string(e.what()).empty() ? "exit " + std::to_string(c.status)
                                                                : std::string(e.what())));
    }
  }
  return list;
}

const Device& choose(const DeviceList& list, const std::string& wanted) {
  std::vector<vk::DeviceInfo> infos;
  infos.reserve(list.devices.size());
  for (const Device& d : list.devices) infos.push_back(d.info);
  return list.devices[vk::choose_device(infos, wanted)];
}

void exec_for_device(const Device& device, const std::vector<std::string>& args) {
  const vk::Driver& driver = *device.driver;
  std::vector<std::string> command = driver_command(driver, args);
  std::vector<std::string> changes = driver_environment(driver);
  changes.push_back("ROTBENCH_DEVICE=" + std::to_string(device.local_index));
  std::vector<std::string> env = environment_with(changes);
  const std::vector<char*> argv = pointers(command);
  const std::vector<char*> envp = pointers(env);
  execve(argv[0], argv.data(), envp.data());
  throw Error(ExitCode::unsupported,
              "cannot start driver '" + driver.name + "' under " + driver.loader.string());
}

std::vector<std::string> self_command() {
  const auto driver = vk::this_process_driver();
  if (driver && driver->own_process()) return driver_command(*driver, {});
  return {self_path()};
}

}  // namespace rotbench
