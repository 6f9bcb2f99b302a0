// rotbench: `devices` lists the Vulkan devices, `kernels` the kernel table, `run` benchmarks
// kernels on a device beside native CPU references (Google Benchmark underneath: every
// --benchmark_* flag passes through).
#include <unistd.h>

#include <algorithm>
#include <csignal>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <optional>
#include <set>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "arguments.hpp"
#include "catalogue/catalogue.hpp"
#include "common/error.hpp"
#include "driver_process.hpp"
#include "instruction_count.hpp"
#include "interrupt.hpp"
#include "journal.hpp"
#include "kernels/shader_ops.hpp"
#include "lecture/experiments.hpp"
#include "math/rotation_input.hpp"
#include "progress.hpp"
#include "report/output.hpp"
#include "results_table.hpp"
#include "rotbench_git_commit.hpp"
#include "run_reporter.hpp"
#include "suite.hpp"

namespace rotbench {
namespace {

struct RunFlags {
  std::string device;
  std::string kernels = "*";
  std::string layouts;
  std::string points;
  int repetitions = 5;
  bool repetitions_given = false;
  bool points_given = false;
  std::string json;
  bool resume = false;
  std::string dump;
  std::string memory = "auto";
  std::string addressing;  // empty: the device and layout's default (default_addressing)
  std::string storage = "float32";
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
  // Test hooks (README, "CI regression gate"); hidden from --help.
  std::string slow_kernel;
  double slow_extra_work = 0;
  std::uint32_t slow_frame_every = 0;
  std::uint32_t slow_submits = 0;
  std::string inexact_kernel;
};

// Both tables: the point kernels, then the lecture catalogue.
std::vector<std::string> kernel_names() {
  std::vector<std::string> names;
  for (const Kernel& k : kernels()) names.emplace_back(k.name);
  for (const RecordKernel& k : record_kernels()) names.emplace_back(k.name);
  return names;
}

// Every device of every driver, numbered as --device takes them; a driver that cannot be loaded
// is named on stderr. --json: this process's devices, for the process that started it
// (driver_process.cpp).
int list_devices_command(bool json) {
  const DeviceList list = all_devices();
  if (json) {
    std::vector<vk::DeviceInfo> infos;
    for (const Device& d : list.devices) infos.push_back(d.info);
    std::printf("%s\n", devices_json(infos).c_str());
    return 0;
  }
  for (const std::string& line : list.unavailable)
    std::fprintf(stderr, "rotbench: %s\n", line.c_str());
  if (list.devices.empty())
    throw Error(ExitCode::unsupported, "no Vulkan device found (is an ICD installed?)");
  std::printf("%-3s %-10s %-36s %-10s %-18s %-40s %s\n", "#", "type", "name", "api", "driver",
              "driver info", "runs");
  for (const Device& device : list.devices) {
    const vk::DeviceInfo& d = device.info;
    const std::string runs =
        device.driver ? "under " + device.driver->name + "'s loader" : "in this process";
    std::printf("%-3u %-10s %-36s %-10s %-18s %-40s %s\n", d.index, d.type.c_str(), d.name.c_str(),
                d.api_version.c_str(), d.driver_name.c_str(),
                d.driver_info.empty() ? "-" : d.driver_info.c_str(), runs.c_str());
  }
  return 0;
}

// The device a command runs on, chosen among every driver's: when its driver needs a process of
// its own, the command goes on there and this does not return. Returns the device's index in this
// process, for vk::ContextOptions; in a driver's own process, the device it was started for.
std::string device_in_this_process(const std::string& wanted,
                                   const std::vector<std::string>& argv) {
  if (vk::this_process_driver()) return wanted;
  const DeviceList list = all_devices();
  const Device& device = [&]() -> const Device& {
    try {
      return choose(list, wanted);
    } catch (const Error&) {
      for (const std::string& line : list.unavailable) {
        std::fprintf(stderr, "rotbench: %s\n", line.c_str());
      }
      throw;
    }
  }();
  if (device.driver) exec_for_device(device, {argv.begin() + 1, argv.end()});
  return std::to_string(device.local_index);
}

// Both tables as JSON: what docs/reference.md is generated from (bench/reference.py).
int list_kernels_json() {
  nlohmann::json out = nlohmann::json::array();
  nlohmann::json builds = nlohmann::json::array();
  for (const PointBuild& b : kPointBuilds) {
    builds.push_back({to_string(b.addressing), to_string(b.storage)});
  }
  for (const Kernel& k : kernels()) {
    out.push_back({{"name", k.name},
                   {"table", "points"},
                   {"group", k.is_copy() ? "ceiling" : "uniform"},
                   {"dim", k.dim},
                   {"formula", k.formula},
                   {"glsl", k.glsl},
                   {"shader", k.shader},
                   {"defines", k.defines},
                   {"translates", k.translates},
                   {"diagnostic", k.diagnostic},
                   {"builds", builds},
                   {"flops", k.flops_per_point},
                   {"error_bound", k.error_bound_eps},
                   {"error_bound_float16", k.error_bound_for(StorageFormat::float16)},
                   {"float16_lengths", {kFloat16MinLength, kFloat16MaxLength}},
                   {"error_unit", "eps |v|"},
                   {"error_bound_why", k.error_bound_why},
                   {"error_bound_gap", k.error_bound_gap},
                   {"precision_rules", precision_rules(shader_ops(k.spirv(
                                           Addressing::device_address, StorageFormat::float32)))},
                   {"precision", "f32"}});
  }
  for (const RecordKernel& k : record_kernels()) {
    out.push_back({{"name", k.name},
                   {"table", "records"},
                   {"group", k.group},
                   {"formula", k.formula},
                   {"glsl", k.glsl},
                   {"shader", k.shader},
                   {"defines", k.defines},
                   {"variant_of", k.variant_of},
                   {"euler_order", k.euler_order},
                   {"flops", k.flops},
                   {"transcendentals", k.transcendentals},
                   {"error_bound", k.error_bound},
                   {"error_unit", k.error_unit},
                   {"error_bound_why", k.error_bound_why},
                   {"error_bound_gap", k.error_bound_gap},
                   {"precision_rules", precision_rules(shader_ops(k.spirv()))},
                   {"bound_on_mean", k.bound_on_mean},
                   {"precision", to_string(k.precision)},
                   {"scalars_in", k.in0 + k.in1},
                   {"scalars_in0", k.in0},
                   {"scalars_in1", k.in1},
                   {"scalars_out", k.out},
                   {"bytes_per_element", k.bytes_per_element()}});
  }
  std::printf("%s\n", out.dump(2).c_str());
  return 0;
}

// The kernels the reports and the gate measure, comma-separated, for scripts: every point kernel
// but the diagnostic builds, or every catalogue kernel.
int list_kernel_names(const std::string& table) {
  std::string names;
  const auto add = [&](std::string_view name) {
    names += (names.empty() ? "" : ",") + std::string(name);
  };
  if (table == "points") {
    for (const Kernel& k : kernels()) {
      if (!k.diagnostic) add(k.name);
    }
  } else {
    for (const RecordKernel& k : record_kernels()) add(k.name);
  }
  std::printf("%s\n", names.c_str());
  return 0;
}

int list_kernels_command() {
  std::printf("Point kernels: one transform of every point (bound in eps (|v| + |t|)):\n");
  std::printf("%-18s %-3s %-6s %-9s %s\n", "kernel", "dim", "FLOPs", "bound", "formula");
  for (const Kernel& k : kernels()) {
    std::printf("%-18s %-3d %-6d %-9.2f %s\n", std::string(k.name).c_str(), k.dim,
                k.flops_per_point, k.error_bound_eps, std::string(k.formula).c_str());
  }
  std::printf(
      "\nThe lecture catalogue (per element; chains per step, fractals per iteration; trig: sin, "
      "cos and atan2 calls, apart from the FLOPs):\n");
  std::printf("%-19s %-13s %-5s %-6s %-6s %-5s %-26s %s\n", "kernel", "group", "prec", "bytes",
              "FLOPs", "trig", "bound", "formula");
  for (const RecordKernel& k : record_kernels()) {
    char bound[64];
    std::snprintf(bound, sizeof bound, "%g %s", k.error_bound, std::string(k.error_unit).c_str());
    std::printf("%-19s %-13s %-5s %-6zu %-6g %-5d %-26s %s\n", std::string(k.name).c_str(),
                std::string(k.group).c_str(), std::string(to_string(k.precision)).c_str(),
                k.bytes_per_element(), k.flops, k.transcendentals, bound,
                std::string(k.formula).c_str());
  }
  return 0;
}

// A user's quaternion x,y,z,w: non-finite or zero-length input is rejected; a non-unit one is
// normalised with a warning (the kernels assume |q| = 1; the oracle would not).
glm::dquat parse_rotation(const std::string& text) {
  const std::vector<double> v = parse_numbers(text, 4, "--rotation");
  const glm::dquat q(v[3], v[0], v[1], v[2]);
  const double norm = glm::length(q);
  if (!(norm > 1e-150))
    throw Error(ExitCode::usage, "--rotation '" + text + "': zero-length quaternion");
  // A driver's own process (vk::this_process_driver) parses the same arguments again: the process
  // that started it has warned.
  if (std::abs(norm - 1) > 1e-9 && !vk::this_process_driver()) {
    std::fprintf(stderr, "rotbench: warning: --rotation has norm %.17g; normalised\n", norm);
  }
  return q / norm;
}

// --dump: a folder that exists or can be made, and can be written in.
void check_dump_folder(const std::filesystem::path& path) {
  std::error_code ec;
  if (std::filesystem::exists(path, ec) && !std::filesystem::is_directory(path, ec)) {
    throw Error(ExitCode::usage, "--dump '" + path.string() + "' is a file, not a folder");
  }
  std::filesystem::create_directories(path, ec);
  const std::filesystem::path probe_path = path / ".rotbench-probe";
  std::ofstream probe(probe_path);
  if (ec || !probe) throw Error(ExitCode::usage, "cannot write in --dump '" + path.string() + "'");
  probe.close();
  std::filesystem::remove(probe_path);
}

// Google Benchmark flags that would leave the run with nothing to measure.
void check_passthrough(const std::vector<std::string>& passthrough) {
  for (const std::string& a : passthrough) {
    const std::string key = "--benchmark_repetitions=";
    if (a.starts_with(key)) {
      const std::string value = a.substr(key.size());
      if (value.empty() || value.find_first_not_of("0123456789") != std::string::npos ||
          std::stol(value) < 1) {
        throw Error(ExitCode::usage, a + ": must be a whole number of at least 1 (it would run "
                                         "nothing)");
      }
    }
  }
}

// The command line as the journal keeps it: after `rotbench`, without --resume.
std::vector<std::string> journal_arguments(const std::vector<std::string>& argv) {
  std::vector<std::string> args;
  for (std::size_t i = 1; i < argv.size(); ++i) {
    if (argv[i] != "--resume") args.push_back(argv[i]);
  }
  return args;
}

// --json FILE and --resume: the journal to go on with, or none; one line and exit 2 for a
// --resume without one, or a journal that a run without --resume would overwrite. A FILE that is
// a file has its journal beside it, locked (`lock`) for the run: a second run on the same FILE is
// refused, naming the first. A stream (a device, FIFO, socket, standard output) has none.
std::optional<JsonOutput> json_output(const RunFlags& f, const std::vector<std::string>& argv,
                                      OutputLock& lock) {
  if (f.json.empty()) {
    if (f.resume) {
      throw Error(ExitCode::usage,
                  "--resume goes on with the run that --json FILE names: give the same --json");
    }
    return std::nullopt;
  }
  JsonOutput out;
  out.target = output_target(f.json, "--json");
  out.path = out.target.path;
  out.identity.arguments = journal_arguments(argv);
  out.identity.build = this_build();
  const std::time_t now = std::time(nullptr);
  char started[32];
  std::strftime(started, sizeof started, "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&now));
  out.identity.started = started;
  if (const char* k = std::getenv("ROTBENCH_TEST_KILL_DURING_JOURNAL")) {
    out.kill_during_append = std::stoul(k);  // test hook: tests/cli/test_interrupt.py
  }
  if (out.target.stream) {
    out.journal = false;
    if (f.resume) {
      throw Error(ExitCode::usage, "--resume: --json '" + f.json +
                                       "' is not a file (a device, FIFO, socket or standard "
                                       "output): such a run keeps no journal to resume");
    }
    return out;
  }
  const std::filesystem::path journal = journal_path(out.path);
  std::error_code ec;
  const bool exists = std::filesystem::exists(journal, ec);
  lock = OutputLock(journal, "--json '" + f.json + "'", counting_instructions());
  // The lock made the journal empty, or found one a kill left so (no case kept): none.
  const bool keeps = std::filesystem::file_size(journal, ec) > 0 && !ec;
  if (f.resume) {
    if (!exists) {
      throw Error(ExitCode::usage, "--resume: there is no journal '" + journal.string() +
                                       "' (no run with this --json was interrupted)");
    }
    if (keeps) {
      out.resumed = read_journal(journal);
      check_same_run(journal, out.resumed->identity, out.identity, false);
    }
  } else if (keeps && !read_journal(journal).cases.empty()) {
    throw Error(ExitCode::usage,
                "'" + journal.string() + "' keeps the finished cases of an " +
                    "interrupted run: add --resume to go on with it, or remove it");
  }  // a journal of a run killed before its first case finished keeps nothing: overwritten
  return out;
}

// SIGINT and SIGTERM from here on: one line saying what is kept and how to go on.
void handle_interrupts(const std::optional<JsonOutput>& json,
                       const std::vector<std::string>& argv) {
  if (!json) {
    on_interrupt_say("no case is kept without --json FILE");
    return;
  }
  if (!json->journal) {
    on_interrupt_say("--json '" + json->target.given.string() +
                     "' is not a file, so no journal keeps the finished cases: run again "
                     "to measure them");
    return;
  }
  std::vector<std::string> resume = argv;
  if (std::find(resume.begin(), resume.end(), "--resume") == resume.end()) {
    resume.emplace_back("--resume");
  }
  on_interrupt_resume(journal_path(json->path).string(), shell_command(resume));
  interrupt_count(json->resumed ? json->resumed->cases.size() : 0, 0);
}

// A run's identity once its device is open: the device's name and driver.
RunIdentity identity_of(const JsonOutput& json, const vk::DeviceInfo& device) {
  RunIdentity id = json.identity;
  id.device = device.name + " (" + device.driver_info + ")";
  return id;
}

// argv: the command line as given, the program's name first.
int run_command(const RunFlags& f, const std::vector<std::string>& passthrough,
                const std::vector<std::string>& argv) {
  SuiteOptions options;
  // Each kernel brings its copy ceiling: every "% of copy" is measured in the same run.
  for (const std::string& name : match_names(f.kernels, kernel_names(), "kernel")) {
    if (const RecordKernel* r = find_record_kernel(name)) {
      options.record_kernels.push_back(r);
      continue;
    }
    for (const Kernel* k : {find_kernel(name), &ceiling_of(*find_kernel(name))}) {
      if (std::find(options.kernels.begin(), options.kernels.end(), k) == options.kernels.end()) {
        options.kernels.push_back(k);
      }
    }
  }
  // Table order: kernels as declared, so each copy ceiling runs beside its kernels.
  std::sort(options.kernels.begin(), options.kernels.end());
  if (!f.layouts.empty()) {
    for (const std::string& name : match_names(f.layouts, {"padded", "packed", "soa"}, "layout")) {
      options.layouts.push_back(*parse_layout(name));
    }
  }
  // A --layouts that leaves no case of the selected kernels (copy2 has no packed layout).
  if (!options.layouts.empty() && options.record_kernels.empty()) {
    std::string have;
    bool any = false;
    for (const Kernel* k : options.kernels) {
      have += std::string(have.empty() ? "" : "; ") + std::string(k->name) + ":";
      for (Layout layout : layouts_for(k->dim)) {
        have += " " + std::string(to_string(layout));
        any = any || std::find(options.layouts.begin(), options.layouts.end(), layout) !=
                         options.layouts.end();
      }
    }
    if (!any) {
      throw Error(ExitCode::usage, "--layouts '" + f.layouts + "' leaves no case of --kernels '" +
                                       f.kernels + "' (" + have + ")");
    }
  }
  if (f.quick) {
    options.points = {1U << 20};
    options.submission_points = 1U << 10;
  } else if (f.sweep) {
    for (std::size_t n = 1U << 12; n <= (1U << 26); n *= 4) options.points.push_back(n);
  } else {
    if (f.points_given && f.points.empty()) throw Error(ExitCode::usage, "--points '': empty");
    options.points = parse_point_list(f.points.empty() ? "16Mi" : f.points);
  }
  options.cpu = !f.no_cpu;
  options.rooflines = f.rooflines;
  if (f.rooflines && options.record_kernels.empty()) {
    throw Error(ExitCode::usage,
                "--rooflines times catalogue kernels' compute-only builds, and "
                "--kernels '" +
                    f.kernels + "' selects none");
  }
  if (f.rooflines && f.count_instructions) {
    throw Error(ExitCode::usage, "--rooflines times the compute-only builds; count without it");
  }
  options.plain = f.plain;
  // The copy kernels come with any selection, as the ceilings: the rotations asked for decide.
  const auto rotation = [](const Kernel* k) { return !k->is_copy(); };
  const bool rotations = std::any_of(options.kernels.begin(), options.kernels.end(), rotation);
  if (f.plain && std::none_of(options.kernels.begin(), options.kernels.end(), [&](const Kernel* k) {
        return !k->plain_shader.empty() && (rotation(k) || !rotations);
      })) {
    std::string have;
    for (const Kernel& k : kernels()) {
      if (!k.plain_shader.empty())
        have += std::string(have.empty() ? "" : ", ") + std::string(k.name);
    }
    throw Error(ExitCode::usage, "--plain runs the plain shaders of " + have + ", and --kernels '" +
                                     f.kernels + "' selects none");
  }
  if (f.memory == "mapped") {
    options.run.memory = vk::MemoryMode::mapped;
  } else if (f.memory == "staged") {
    options.run.memory = vk::MemoryMode::staged;
  }
  options.run.variant = {f.workgroup_size, f.points_per_invocation};
  if (!f.addressing.empty()) options.run.addressing = *parse_addressing(f.addressing);
  options.run.storage = *parse_storage_format(f.storage);
  if (f.plain && options.run.storage != StorageFormat::float32) {
    throw Error(ExitCode::usage,
                "--plain runs float32 plain shaders; --storage '" + f.storage + "' has none");
  }
  options.run.runs_per_submit = f.runs_per_submit;
  options.run.fence_timeout = std::chrono::milliseconds(f.fence_timeout_ms);
  options.seed = f.seed;
  if (!f.rotation.empty()) options.rotation = parse_rotation(f.rotation);
  if (!f.matrix.empty()) {
    const std::vector<double> v = parse_numbers(f.matrix, 9, "--matrix");
    const glm::dmat3 rows(v[0], v[1], v[2], v[3], v[4], v[5], v[6], v[7], v[8]);
    options.rotation = math::rotation_from_matrix(glm::transpose(rows), "--matrix");
  }
  if (!f.angle.empty()) options.angle = parse_numbers(f.angle, 1, "--angle")[0];
  if (!f.dump.empty()) options.dump = f.dump;
  options.slow_kernel = f.slow_kernel;
  options.slow_extra_work = f.slow_extra_work;
  options.inexact_kernel = f.inexact_kernel;
  options.run.frame_repeat_every = f.slow_frame_every;
  options.run.extra_submits = f.slow_submits;
  for (const std::string* hook : {&f.slow_kernel, &f.inexact_kernel}) {
    if (!hook->empty() && find_kernel(*hook) == nullptr) {
      throw Error(ExitCode::usage, "unknown kernel '" + *hook + "' in a test hook flag");
    }
  }
  check_passthrough(passthrough);
  OutputLock json_lock;
  const std::optional<JsonOutput> json = json_output(f, argv, json_lock);
  OutputLock dump_lock;
  if (!f.dump.empty()) {
    check_dump_folder(f.dump);
    dump_lock = OutputLock(f.dump, "--dump '" + f.dump + "'", counting_instructions());
  }
  handle_interrupts(json, argv);
  options.context = {device_in_this_process(f.device, argv), f.validation};
  // --json - (or /dev/stdout): the JSON alone on stdout, the table and messages on stderr.
  if (json && json->target.fd == STDOUT_FILENO) route_stdout_to_stderr();
  if (f.count_instructions && !counting_instructions()) {
    // The counts are of CPU instructions: only a CPU implementation's work is one.
    const vk::Context device(options.context);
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

  Suite suite(options);
  if (json && json->resumed) {
    check_same_run(journal_path(f.json), json->resumed->identity,
                   identity_of(*json, suite.device()), true);
  }
  std::printf("rotbench: device %s (%s, Vulkan %s)%s\n", suite.device().name.c_str(),
              suite.device().driver_info.empty() ? suite.device().driver_name.c_str()
                                                 : suite.device().driver_info.c_str(),
              suite.device().api_version.c_str(), f.validation ? ", validation on" : "");
  std::set<std::string> finished;
  if (json && json->resumed) {
    for (const JournalCase& c : json->resumed->cases) finished.insert(c.name);
  }
  suite.register_benchmarks(finished);
  std::string command = argv[0];
  for (std::size_t i = 1; i < argv.size(); ++i) command += " " + argv[i];
  benchmark::AddCustomContext("rotbench_command", command);

  // A count is exact: one repetition of one iteration (Suite::register_benchmarks).
  const int repetitions = counting_instructions()           ? 1
                          : f.quick && !f.repetitions_given ? 10
                                                            : f.repetitions;
  std::vector<std::string> gb_args{"rotbench",
                                   "--benchmark_repetitions=" + std::to_string(repetitions)};
  if (f.quick && !counting_instructions()) {
    gb_args.emplace_back("--benchmark_enable_random_interleaving=true");
  }
  // Google Benchmark times each iteration as one run, so with K runs per submission a case's
  // wall time is K times the time it counts: shorten its minimum (0.5 s, 0.05 s quick) to match.
  const bool min_time_given =
      std::any_of(passthrough.begin(), passthrough.end(),
                  [](const std::string& a) { return a.starts_with("--benchmark_min_time"); });
  if (!min_time_given && !counting_instructions() && (f.quick || f.runs_per_submit > 1)) {
    const double min_time = (f.quick ? 0.05 : 0.5) / f.runs_per_submit;
    gb_args.push_back("--benchmark_min_time=" + std::to_string(min_time));
  }
  gb_args.insert(gb_args.end(), passthrough.begin(), passthrough.end());
  std::vector<char*> gb_argv;
  gb_argv.reserve(gb_args.size());
  for (std::string& a : gb_args) gb_argv.push_back(a.data());
  int gb_argc = static_cast<int>(gb_argv.size());
  benchmark::Initialize(&gb_argc, gb_argv.data());
  if (gb_argc > 1) {
    throw Error(ExitCode::usage, std::string("unrecognized benchmark flag '") + gb_argv[1] + "'");
  }
  ResultsTable table(counting_instructions());
  const std::size_t total = suite.case_names().size();
  Progress progress(total, total - suite.cases());
  suite.on_case_start([&progress](const std::string& name) { progress.started(name); });
  std::optional<JsonOutput> output = json;
  if (output) {
    output->identity = identity_of(*output, suite.device());
    output->identity.cases = total;
    output->case_order = suite.case_names();
  }
  RunReporter reporter(table, progress, std::move(output));
  std::size_t ran = 0;
  if (suite.cases() == 0) {
    // A resumed run whose journal holds every case: only the file is left to write.
    std::fprintf(stderr, "rotbench: the journal holds every case of the run\n");
    reporter.Finalize();
  } else {
    ran = benchmark::RunSpecifiedBenchmarks(&reporter);
    if (ran == 0) return static_cast<int>(ExitCode::usage);  // Google Benchmark said which filter
  }
  benchmark::Shutdown();
  reporter.write_json();
  // Skipped cases were each reported on one line; a run that could run none of them failed.
  if (!table.skipped().empty() && table.skipped().size() == total) {
    return static_cast<int>(ExitCode::unsupported);
  }
  if (!table.failed().empty()) {
    std::fprintf(stderr, "rotbench: %zu case(s) failed\n", table.failed().size());
    return static_cast<int>(ExitCode::failure);
  }
  return 0;
}

// The names of an enum's values, as its parse_* function accepts them (for CLI11's IsMember).
template <typename Values>
std::vector<std::string> names_of(const Values& values) {
  std::vector<std::string> names;
  names.reserve(std::size(values));
  for (const auto v : values) names.emplace_back(to_string(v));
  return names;
}

int main_impl(int argc, char** argv) {
  CLI::App app{"rotbench: rotations on Vulkan compute, measured against native CPU references"};
  app.require_subcommand(1);
  app.set_version_flag("--version",
                       "rotbench " ROTBENCH_VERSION " (commit " ROTBENCH_GIT_COMMIT ")");
  CLI::App* devices_cmd = app.add_subcommand(
      "devices", "list the Vulkan devices of every driver rotbench can run (.deps/drivers.json)");
  bool devices_as_json = false;
  devices_cmd->add_flag("--json", devices_as_json, "as JSON");
  CLI::App* kernels_cmd = app.add_subcommand("kernels", "list the kernel tables");
  bool kernels_json = false;
  std::string kernels_names;
  kernels_cmd->add_flag("--json", kernels_json,
                        "as JSON (what docs/reference.md is generated from)");
  kernels_cmd
      ->add_option("--names", kernels_names,
                   "only the names, comma-separated, of the point kernels the reports and the "
                   "gate measure (points) or of the catalogue (records)")
      ->check(CLI::IsMember({"points", "records"}))
      ->excludes(kernels_cmd->get_option("--json"));
  CLI::App* lecture = app.add_subcommand(
      "lecture",
      "measure composition drift, interpolation paths and gimbal lock, render the fractals");
  std::string lecture_out = "results/lecture";
  std::string lecture_device;
  bool lecture_validation = false;
  bool lecture_quick = false;
  std::uint64_t lecture_seed = 1;
  lecture->add_option("--out", lecture_out,
                      "folder for lecture.json and the PNGs (default results/lecture; one run "
                      "per folder at a time)");
  lecture->add_option("--device", lecture_device, "device index or name/driver substring");
  lecture->add_flag("--validation", lecture_validation, "enable the Khronos validation layer");
  lecture->add_flag("--quick", lecture_quick, "chains to 1000 steps, small images");
  lecture->add_option("--seed", lecture_seed);
  CLI::App* run = app.add_subcommand(
      "run", "benchmark kernels on a device (Google Benchmark --benchmark_* flags pass through)");
  run->allow_extras();
  RunFlags f;
  run->add_option("--device", f.device,
                  "device index or name/driver substring (default: newest lavapipe)");
  run->add_option("--kernels", f.kernels, "kernel names or globs, comma-separated");
  run->add_option("--layouts", f.layouts,
                  "padded, packed, soa (default: every layout a kernel has)");
  auto* points = run->add_option(
      "--points", f.points, "point counts, comma-separated: 65536, 1M, 16Mi, 2^20 (default 16Mi)");
  run->add_option("--repetitions", f.repetitions,
                  "repetitions per case (median and spread reported)")
      ->check(CLI::Range(1, 1000));
  run->add_option("--json", f.json,
                  "write Google Benchmark JSON here when the run completes: a file through "
                  "FILE.tmp renamed over it (its mode and owner kept), each finished case kept "
                  "in the journal FILE.partial until then, one run per FILE at a time; a device, "
                  "FIFO, socket, /dev/stdout or /dev/fd/N in place, with no journal (no "
                  "--resume); - for stdout (the table then goes to stderr)");
  run->add_flag("--resume", f.resume,
                "go on with the interrupted run of the same command and --json FILE: run only "
                "the cases its FILE.partial does not hold (a FILE that is a file only)");
  run->add_option("--dump", f.dump,
                  "write each device case's inputs, output and float64 oracle as .npy in this "
                  "folder (one run per folder at a time)");
  run->add_option("--memory", f.memory,
                  "auto, mapped (host-visible) or staged (device-local + staging)")
      ->check(CLI::IsMember({"auto", "mapped", "staged"}));
  run->add_option(
         "--addressing", f.addressing,
         "how the point kernels reach their buffers: device-address, descriptors, "
         "subgroup-uniform (device addresses the same in every lane of a subgroup) or "
         "vector-descriptors (descriptors typed as one vector per point); default: the "
         "driver's fastest, vector-descriptors in padded and packed on lavapipe with LLVM 15, "
         "device-address otherwise")
      ->check(CLI::IsMember(names_of(kAddressings)));
  run->add_option("--storage", f.storage,
                  "how the point kernels store coordinates: float32 (default) or float16 (16-bit "
                  "storage, half the bytes; computed in float; device addresses only)")
      ->check(CLI::IsMember(names_of(kStorageFormats)));
  run->add_flag("--validation", f.validation,
                "enable the Khronos validation layer (also ROTBENCH_VALIDATION=1)");
  run->add_flag("--no-cpu", f.no_cpu, "skip the native CPU references");
  auto* quick =
      run->add_flag("--quick", f.quick,
                    "the CI suite: 2^20 points (the copy kernels also at 2^10, where a run costs "
                    "its submission), 10 interleaved repetitions");
  auto* sweep = run->add_flag("--sweep", f.sweep, "points 2^12 to 2^26 in powers of 4");
  quick->excludes(sweep);
  points->excludes(quick)->excludes(sweep);
  run->add_option("--workgroup-size", f.workgroup_size,
                  "invocations per workgroup (default: 512 in soa, 256 in the other layouts)")
      ->check(CLI::Range(1, 1024));
  run->add_option("--points-per-invocation", f.points_per_invocation,
                  "points each invocation rotates (default: 16 in soa, 4 in the other layouts)")
      ->check(CLI::Range(1, 64));
  run->add_option("--runs-per-submit", f.runs_per_submit,
                  "record each point-kernel run this many times in one submission and report "
                  "the time per run (small-N batching; default 1)")
      ->check(CLI::Range(1, 4096));
  run->add_option("--fence-timeout-ms", f.fence_timeout_ms, "fail a case whose submit takes longer")
      ->check(CLI::Range(std::int64_t{0}, std::int64_t{3600000}));
  run->add_option("--seed", f.seed,
                  "seed of the random points and rotations (default 1): the same seed, the same "
                  "inputs");
  run->add_option("--rotation", f.rotation,
                  "quaternion x,y,z,w of the 3D cases (w scalar; normalised if not unit)");
  auto* matrix =
      run->add_option("--matrix", f.matrix,
                      "rotation matrix of the 3D cases, 9 numbers row by row (must be a rotation)");
  matrix->excludes(run->get_option("--rotation"));
  run->add_option("--angle", f.angle, "angle in radians of the 2D cases");
  run->add_flag("--rooflines", f.rooflines,
                "also time each catalogue kernel's compute-only build (family gpu_compute), the "
                "arithmetic bound of its roofline (docs/reference.md)");
  run->add_flag("--plain", f.plain,
                "also run the plain shader of each point kernel that has one (family gpu_plain: "
                "descriptor-bound, 256 x 4 points; docs/performance.md), the reference rotbench's "
                "own build is compared with");
  run->add_flag("--count-instructions", f.count_instructions,
                "count each case's work in CPU instructions and estimated cycles under valgrind's "
                "callgrind instead of timing it (CPU drivers only; README, \"CI regression "
                "gate\")");
  // Test hooks of the regression gate: an empty group keeps them out of --help.
  const std::string hooks;
  run->add_option("--slow-kernel", f.slow_kernel,
                  "test hook: give this kernel --slow-extra-work more work")
      ->group(hooks);
  run->add_option("--slow-extra-work", f.slow_extra_work,
                  "fraction of the points dispatched again (1 = twice)")
      ->check(CLI::Range(0.0, 10.0))
      ->group(hooks);
  run->add_option("--slow-frame-every", f.slow_frame_every,
                  "test hook: every K-th workgroup of every point kernel does its work twice")
      ->check(CLI::Range(1, 1 << 20))
      ->group(hooks);
  run->add_option("--slow-submits", f.slow_submits,
                  "test hook: this many empty submissions before every point-kernel run")
      ->check(CLI::Range(1, 1000))
      ->group(hooks);
  run->add_option("--inexact-kernel", f.inexact_kernel,
                  "test hook: drop 8 mantissa bits of this kernel's rotation")
      ->group(hooks);
  const std::string first = argc > 1 ? argv[1] : "";
  if (!first.empty() && first[0] != '-' && first != "devices" && first != "kernels" &&
      first != "run" && first != "lecture") {
    throw Error(ExitCode::usage,
                std::string("unknown command '") + argv[1] + "' (devices, kernels, run, lecture)");
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return app.exit(e);
    std::cerr << "rotbench: " << e.what() << "\n";
    return static_cast<int>(ExitCode::usage);
  }
  f.repetitions_given = run->count("--repetitions") > 0;
  f.points_given = run->count("--points") > 0;
  if (app.got_subcommand("devices")) return list_devices_command(devices_as_json);
  if (app.got_subcommand("kernels")) {
    if (!kernels_names.empty()) return list_kernel_names(kernels_names);
    return kernels_json ? list_kernels_json() : list_kernels_command();
  }
  if (app.got_subcommand("lecture")) {
    std::error_code ec;
    std::filesystem::create_directories(lecture_out, ec);
    if (ec) throw Error(ExitCode::usage, "cannot create '" + lecture_out + "': " + ec.message());
    const OutputLock lock(lecture_out, "lecture --out '" + lecture_out + "'");
    const vk::Context context(
        {device_in_this_process(lecture_device, {argv, argv + argc}), lecture_validation});
    std::printf("rotbench: device %s (%s)\n", context.info().name.c_str(),
                context.info().driver_info.c_str());
    lecture::run_all(context, {lecture_out, lecture_quick, lecture_seed});
    std::printf("rotbench: wrote %s/lecture.json, mandelbrot.png, julia.png\n",
                lecture_out.c_str());
    if (context.validation() && context.validation_messages() > 0) {
      throw Error(ExitCode::failure,
                  std::to_string(context.validation_messages()) + " validation messages");
    }
    return 0;
  }
  std::vector<std::string> extras = run->remaining();
  for (const std::string& e : extras) {
    if (e.rfind("--benchmark_", 0) != 0)
      throw Error(ExitCode::usage, "unknown argument '" + e + "'");
  }
  return run_command(f, extras, std::vector<std::string>(argv, argv + argc));
}

}  // namespace
}  // namespace rotbench

int main(int argc, char** argv) {
  try {
    return rotbench::main_impl(argc, argv);
  } catch (const rotbench::Error& e) {
    std::cerr << "rotbench: " << e.what() << "\n";
    return static_cast<int>(e.code());
  } catch (const vk::SystemError& e) {
    std::cerr << "rotbench: Vulkan error: " << e.what() << "\n";
    return static_cast<int>(rotbench::ExitCode::failure);
  } catch (const std::exception& e) {
    std::cerr << "rotbench: " << e.what() << "\n";
    return static_cast<int>(rotbench::ExitCode::failure);
  }
}
