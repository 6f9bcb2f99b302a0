#include "instruction_count.hpp"

#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>
#include <valgrind/callgrind.h>

#include <array>
#include <cerrno>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "common/error.hpp"
#include "driver_process.hpp"

namespace rotbench {

namespace {

// The directory the callgrind process dumps into: set by run_under_callgrind for its child.
constexpr const char* kDumpDirVariable = "ROTBENCH_CALLGRIND_DIR";
constexpr const char* kShaderCacheVariable = "MESA_SHADER_CACHE_DISABLE";

// A fixed cache model, so that the estimate depends on the code and not on the cache sizes
// valgrind would read from this machine's cpuid: 32 KiB 8-way L1s and an 8 MiB 16-way last
// level, 64-byte lines. The last level is well below every working set at 2^20 points (16-32
// MiB: each line streams in once) and far above those at 2^10. At 32 MiB it held the padded
// copy's 32 MiB exactly, and its hits then depended on where the buffers landed: estimated
// cycles 96.77-97.51 per point over six processes, where 8 MiB gives 110.31-110.32.
constexpr std::array kCacheModel{"--I1=32768,8,64", "--D1=32768,8,64", "--LL=8388608,16,64"};

// The events of one callgrind dump ("events:" names them, "totals:" sums them).
std::map<std::string, double> read_totals(const std::filesystem::path& dump) {
  std::ifstream in(dump);
  std::vector<std::string> names;
  std::map<std::string, double> totals;
  for (std::string line; std::getline(in, line);) {
    std::istringstream words(line);
    std::string key;
    words >> key;
    if (key == "events:") {
      for (std::string name; words >> name;) names.push_back(name);
    } else if (key == "totals:") {
      for (const std::string& name : names) words >> totals[name];
    }
  }
  if (names.empty() || totals.size() != names.size()) {
    throw Error(ExitCode::failure, "cannot read callgrind's dump '" + dump.string() + "'");
  }
  return totals;
}

std::string find_on_path(const std::string& program) {
  const char* path = std::getenv("PATH");
  std::istringstream dirs(path != nullptr ? path : "");
  for (std::string dir; std::getline(dirs, dir, ':');) {
    const std::filesystem::path candidate = std::filesystem::path(dir) / program;
    if (!dir.empty() && access(candidate.c_str(), X_OK) == 0) return candidate;
  }
  return {};
}

InstructionCount count_once(const std::string& name, const std::function<void()>& work) {
  static int dumps = 0;  // callgrind numbers its dumps callgrind.out.1, .2, ...
  CALLGRIND_ZERO_STATS;
  work();
  CALLGRIND_DUMP_STATS_AT(name.c_str());
  const std::filesystem::path dump = std::filesystem::path(std::getenv(kDumpDirVariable)) /
                                     ("callgrind.out." + std::to_string(++dumps));
  std::map<std::string, double> e = read_totals(dump);
  std::filesystem::remove(dump);
  // iai-callgrind's estimate: every access hits L1, the last level or RAM.
  const double accesses = e["Ir"] + e["Dr"] + e["Dw"];
  const double l1_misses = e["I1mr"] + e["D1mr"] + e["D1mw"];
  const double ll_misses = e["ILmr"] + e["DLmr"] + e["DLmw"];
  return {e["Ir"], (accesses - l1_misses) + 5 * (l1_misses - ll_misses) + 35 * ll_misses};
}

// Whether the instrumentation was switched on since the last count.
bool switched_on = false;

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

}  // namespace

bool counting_instructions() {
  return RUNNING_ON_VALGRIND != 0 && std::getenv(kDumpDirVariable) != nullptr;
}

void set_instrumentation(bool on) {
  if (on) {
    CALLGRIND_START_INSTRUMENTATION;
  } else {
    CALLGRIND_STOP_INSTRUMENTATION;
  }
  switched_on = on;
}

InstructionCount count_instructions(std::string_view label, const std::function<void()>& work) {
  // Switched on, the instrumentation simulates empty caches: the first count after it would
  // miss where the others hit (a copy at 2^16 points: 21% more estimated cycles, 0.08% fewer
  // instructions). That count is made twice and the first dropped.
  const std::string name(label);
  if (switched_on) count_once(name + " (warm-up)", work);
  switched_on = false;
  return count_once(name, work);
}

std::string instruction_counter() {
  std::string text = "callgrind (valgrind " + std::to_string(__VALGRIND_MAJOR__) + "." +
                     std::to_string(__VALGRIND_MINOR__) + ") --cache-sim=yes";
  for (const char* option : kCacheModel) text.append(" ").append(option);
  return text + "; estimated cycles = L1 hits + 5 LL hits + 35 RAM accesses";
}

std::string instruction_set() {
  __builtin_cpu_init();
  if (__builtin_cpu_supports("avx512f")) return "avx512f";
  if (__builtin_cpu_supports("avx2")) return "avx2";
  return "sse4.2";
}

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
  command.insert(command.end(), kCacheModel.begin(), kCacheModel.end());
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
  setenv(kDumpDirVariable, dir.c_str(), 1);
  pid_t child = 0;
  const int spawned = posix_spawn(&child, valgrind.c_str(), nullptr, nullptr, argv.data(), environ);
  unsetenv(kDumpDirVariable);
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

}  // namespace rotbench
