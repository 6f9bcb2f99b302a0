// `rotbench run`'s command line, the first of its three steps (options, plan, run): every flag
// added to CLI11, then parsed and checked into one typed value, RunRequest. Nothing here opens a
// device or a file; a flag's error is one line and exit 2 (docs/bad-input.md), in the order the
// flags' checks have always run.
#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <glm/gtc/quaternion.hpp>

#include "catalogue/catalogue.hpp"
#include "kernels/kernel.hpp"
#include "suite/injection.hpp"
#include "vk/device_array.hpp"

namespace rotbench {

// The run flags as CLI11 binds them: text where a value is parsed later (run_request), typed
// where CLI11's validators and transformers parse it.
struct RunFlags {
  std::string device;
  std::string kernels = "*";
  std::vector<std::string> kernel_files;
  std::string layouts;
  std::string points;
  int repetitions = 5;
  std::string json;
  bool resume = false;
  std::string dump;
  vk::MemoryMode memory = vk::MemoryMode::automatic;
  Addressing addressing = Addressing::device_address;  // when given (else the device's default)
  StorageFormat storage = StorageFormat::float32;
  bool validation = false;
  bool no_cpu = false;
  bool quick = false;
  bool sweep = false;
  std::uint32_t workgroup_size = 0;  // 0: the layout's default (runner/kernel_run.hpp)
  std::uint32_t points_per_invocation = 0;
  std::uint32_t runs_per_submit = 1;
  std::int64_t fence_timeout_ms = 60000;
  std::uint64_t seed = 1;
  std::string rotation;
  std::string matrix;
  std::string angle;
  bool count_instructions = false;
  bool rooflines = false;
  bool plain = false;
  Injection injection;  // the gate's test hooks, hidden from --help
};

// Adds every flag of `rotbench run` to `run`, bound to `flags`.
void add_run_flags(CLI::App& run, RunFlags& flags);

// --kernel-file FILE, repeatable: `run`'s and `kernels`'s (declared/kernel_file.hpp).
void add_kernel_file_flag(CLI::App& command, std::vector<std::string>& files);

// What `rotbench run` was asked, every value parsed and the flags checked against each other.
struct RunRequest {
  std::vector<std::string> argv;         // the command line as given, the program's name first
  std::vector<std::string> passthrough;  // the --benchmark_* flags, for Google Benchmark
  std::string device;
  std::string kernels_given;  // --kernels as given, for messages
  // The point kernels selected, each with its copy ceiling, in table order; the catalogue's.
  std::vector<const PointKernel*> kernels;
  std::vector<const RecordKernel*> record_kernels;
  std::vector<Layout> layouts;  // empty: every layout each kernel has
  // The point counts --points names (16Mi when absent); --quick and --sweep have their own.
  std::vector<std::size_t> points;
  std::string json;  // --json FILE, empty without
  std::optional<std::filesystem::path> dump;
  Injection injection;
  std::optional<glm::dquat> rotation;  // from --rotation or --matrix
  std::optional<double> angle;
  std::int64_t fence_timeout_ms = 60000;
  std::uint64_t seed = 1;
  int repetitions = 5;
  vk::MemoryMode memory = vk::MemoryMode::automatic;
  std::uint32_t workgroup_size = 0;
  std::uint32_t points_per_invocation = 0;
  std::uint32_t runs_per_submit = 1;
  std::optional<Addressing> addressing;
  StorageFormat storage = StorageFormat::float32;
  bool validation = false;
  bool quick = false;
  bool sweep = false;
  bool repetitions_given = false;
  bool resume = false;
  bool cpu = true;
  bool count_instructions = false;
  bool rooflines = false;
  bool plain = false;
};

// After CLI11 has parsed `run`: the request, or one-line Error(usage) naming the first flag that
// is wrong. argv: the whole command line; extras: what CLI11 left (the --benchmark_* flags).
RunRequest run_request(const CLI::App& run, const RunFlags& flags, std::vector<std::string> argv,
                       std::vector<std::string> extras);

}  // namespace rotbench
