#include "suite/instruction_count.hpp"

#include <valgrind/callgrind.h>

#include <array>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "common/error.hpp"

namespace rotbench {

namespace {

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

InstructionCount count_once(const std::string& name, const std::function<void()>& work) {
  static int dumps = 0;  // callgrind numbers its dumps callgrind.out.1, .2, ...
  CALLGRIND_ZERO_STATS;
  work();
  CALLGRIND_DUMP_STATS_AT(name.c_str());
  const std::filesystem::path dump = std::filesystem::path(std::getenv(kCallgrindDirVariable)) /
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

}  // namespace

bool counting_instructions() {
  return RUNNING_ON_VALGRIND != 0 && std::getenv(kCallgrindDirVariable) != nullptr;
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
  for (const char* option : kCallgrindCacheModel) text.append(" ").append(option);
  return text + "; estimated cycles = L1 hits + 5 LL hits + 35 RAM accesses";
}

std::string instruction_set() {
  __builtin_cpu_init();
  if (__builtin_cpu_supports("avx512f")) return "avx512f";
  if (__builtin_cpu_supports("avx2")) return "avx2";
  return "sse4.2";
}

}  // namespace rotbench
