#include "cli/counting.hpp"

#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "common/error.hpp"
#include "suite/instruction_count.hpp"
#include "vk/driver_process.hpp"

namespace rotbench {

namespace {

constexpr const char* kShaderCacheVariable = "MESA_SHADER_CACHE_DISABLE";

std::string find_on_path(const std::string& program) {
  const char* path = std::getenv("PATH");
  std::istringstream dirs(path != nullptr ? path : "");
  for (std::string dir; std::getline(dirs, dir, ':');) {
    const std::filesystem::path candidate = std::filesystem::path(dir) / program;
    if (!dir.empty() && access(candidate.c_str(), X_OK) == 0) return candidate;
  }
  return {};
}

// What ended a run under valgrind, from its log ("Process terminating with default action of
// signal 4 (SIGILL)" and the line after it), or "" when it ended by itself.
std::string termination(const std::filesystem::path& log) {
  std::ifstream in(log);
  std::string line, why;
  bool next = false;
  for (; std::getline(in, line);) {
    const auto text = line.find("== ");
    const std::string message = text == std::string::npos ? line : line.substr(text + 3);
    if (message.starts_with("Process terminating")) {
      why = message;
      next = true;
    } else if (next && !message.empty()) {
      why += ": " + message;
      next = false;
    }
  }
  return why;
}

// Runs `args` (this program's own arguments, after argv[0]) under callgrind and returns its exit
// status. Refuses with a one-line Error (exit 2) when valgrind is not on PATH.
int run_under_callgrind(const std::vector<std::string>& args) {
  const std::string valgrind = find_on_path("valgrind");
  if (valgrind.empty()) {
    throw Error(ExitCode::usage,
                "--count-instructions runs under valgrind, which is not on PATH (apt-get "
                "install valgrind)");
  }
  std::string dir_template =
      (std::filesystem::temp_directory_path() / "rotbench-callgrind-XXXXXX").string();
  if (mkdtemp(dir_template.data()) == nullptr) {
    throw Error(ExitCode::failure, "cannot create a directory for callgrind's dumps");
  }
  const std::filesystem::path dir = dir_template;
  // valgrind's own messages go to a file: stderr stays the program's, and a failure under
  // valgrind is told in one line (below).
  const std::filesystem::path log = dir / "valgrind.log";
  std::vector<std::string> command{valgrind,
                                   "-q",
                                   "--tool=callgrind",
                                   "--instr-atstart=no",
                                   "--cache-sim=yes",
                                   "--log-file=" + log.string(),
                                   "--callgrind-out-file=" + (dir / "callgrind.out").string()};
  command.insert(command.end(), kCallgrindCacheModel.begin(), kCallgrindCacheModel.end());
  // In a driver's own process, valgrind runs that driver's loader, which runs this program.
  const std::vector<std::string> self = self_command();
  command.insert(command.end(), self.begin(), self.end());
  command.insert(command.end(), args.begin(), args.end());
  std::vector<char*> argv;
  argv.reserve(command.size() + 1);
  for (std::string& word : command) argv.push_back(word.data());
  argv.push_back(nullptr);
  // Mesa writes its on-disk shader cache from a thread of its own after a compile; running while
  // a case is counted, it would add to that case's count. Every shader is compiled instead, out of
  // the counted work.
  const char* cache = std::getenv(kShaderCacheVariable);
  const std::string saved_cache = cache != nullptr ? cache : "";
  setenv(kShaderCacheVariable, "true", 1);
  setenv(kCallgrindDirVariable, dir.c_str(), 1);
  pid_t child = 0;
  const int spawned = posix_spawn(&child, valgrind.c_str(), nullptr, nullptr, argv.data(), environ);
  unsetenv(kCallgrindDirVariable);
  if (cache != nullptr) {
    setenv(kShaderCacheVariable, saved_cache.c_str(), 1);
  } else {
    unsetenv(kShaderCacheVariable);
  }
  int status = 0;
  while (spawned == 0 && waitpid(child, &status, 0) < 0 && errno == EINTR) {
  }
  const std::string why = termination(log);
  std::error_code ignored;
  std::filesystem::remove_all(dir, ignored);
  if (spawned != 0) throw Error(ExitCode::failure, "cannot start '" + valgrind + "'");
  if (WIFEXITED(status) && WEXITSTATUS(status) != 0 && why.empty()) return WEXITSTATUS(status);
  if (!why.empty() || !WIFEXITED(status)) {
    // A JIT that emits an instruction valgrind does not emulate (SwiftShader's Subzero) ends the
    // process with SIGILL: the device's work cannot be counted on that driver.
    throw Error(ExitCode::unsupported,
                "--count-instructions: the run under valgrind ended: " +
                    (why.empty() ? "signal " + std::to_string(WTERMSIG(status)) : why) +
                    (why.find("SIGILL") != std::string::npos
                         ? " (the driver's JIT code uses an instruction valgrind does not emulate)"
                         : ""));
  }
  return 0;
}

}  // namespace

int count_under_callgrind(const vk::ContextOptions& options, const std::vector<std::string>& argv) {
  // The counts are of CPU instructions: only a CPU implementation's work is one.
  const vk::Context device(options);
  // Measured: SwiftShader's JIT code stops valgrind 3.19 with SIGILL at its first shader.
  if (device.info().driver_name.find("SwiftShader") != std::string::npos) {
    throw Error(ExitCode::unsupported,
                "--count-instructions: SwiftShader's JIT code uses an instruction valgrind does "
                "not emulate (it stops with SIGILL); count on a lavapipe");
  }
  if (device.info().type != "cpu") {
    throw Error(ExitCode::usage, "--count-instructions counts a CPU driver's work, and device '" +
                                     device.info().name + "' is a " + device.info().type +
                                     " device");
  }
  return run_under_callgrind({argv.begin() + 1, argv.end()});
}

}  // namespace rotbench
