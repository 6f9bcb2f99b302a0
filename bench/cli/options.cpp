#include "cli/options.hpp"

#include <algorithm>
#include <array>
#include <cstdio>
#include <string_view>
#include <type_traits>

#include "cli/arguments.hpp"
#include "common/error.hpp"
#include "declared/kernel_file.hpp"
#include "math/rotation_input.hpp"
#include "vk/drivers.hpp"

namespace rotbench {
namespace {

// The names of an enum's values, as its parse function reads them (CLI11's IsMember checks a
// flag's text against them, with its message "X not in {a,b}").
template <typename Values>
std::vector<std::string> names_of(const Values& values) {
  std::vector<std::string> names;
  names.reserve(std::size(values));
  for (const auto v : values) {
    if constexpr (std::is_convertible_v<decltype(v), std::string_view>) {
      names.emplace_back(v);
    } else {
      names.emplace_back(to_string(v));
    }
  }
  return names;
}

// An enum flag: its text checked against the names, then typed by `parse`.
template <typename Enum, typename Values, typename Parse>
CLI::Option* add_enum(CLI::App& run, const std::string& name, Enum& value, const Values& values,
                      Parse parse, const std::string& help) {
  return run
      .add_option_function<std::string>(
          name, [&value, parse](const std::string& text) { value = *parse(text); }, help)
      ->check(CLI::IsMember(names_of(values)));
}

std::optional<vk::MemoryMode> parse_memory(std::string_view name) {
  if (name == "mapped") return vk::MemoryMode::mapped;
  if (name == "staged") return vk::MemoryMode::staged;
  if (name == "auto") return vk::MemoryMode::automatic;
  return std::nullopt;
}

}  // namespace

void add_kernel_file_flag(CLI::App& command, std::vector<std::string>& files) {
  command
      .add_option("--kernel-file", files,
                  "a point kernel declared in a TOML file, its GLSL compiled at run time "
                  "(docs/kernel-files.md); repeatable")
      ->take_all()
      ->allow_extra_args(false);
}

namespace {

// Which kernels run, on which points and layouts.
void add_selection_flags(CLI::App& run, RunFlags& f) {
  run.add_option("--device", f.device,
                 "device index or name/driver substring (default: newest lavapipe)");
  run.add_option("--kernels", f.kernels, "kernel names or globs, comma-separated");
  add_kernel_file_flag(run, f.kernel_files);
  run.add_option("--layouts", f.layouts,
                 "padded, packed, soa (default: every layout a kernel has)");
  run.add_option("--points", f.points,
                 "point counts, comma-separated: 65536, 1M, 16Mi, 2^20 (default 16Mi)");
  run.add_option("--repetitions", f.repetitions,
                 "repetitions per case (median and spread reported)")
      ->check(CLI::Range(1, 1000));
}

// The suites --points stands for, and the CPU references beside the device.
void add_suite_flags(CLI::App& run, RunFlags& f) {
  run.add_flag("--no-cpu", f.no_cpu, "skip the native CPU references");
  auto* quick =
      run.add_flag("--quick", f.quick,
                   "the CI suite: 2^20 points (the copy kernels also at 2^10, where a run costs "
                   "its submission), 10 interleaved repetitions");
  auto* sweep = run.add_flag("--sweep", f.sweep, "points 2^12 to 2^26 in powers of 4");
  quick->excludes(sweep);
  run.get_option("--points")->excludes(quick)->excludes(sweep);
}

// Where the run's results go.
void add_output_flags(CLI::App& run, RunFlags& f) {
  run.add_option("--json", f.json,
                 "write Google Benchmark JSON here when the run completes: a file through "
                 "FILE.tmp renamed over it (its mode and owner kept), each finished case kept "
                 "in the journal FILE.partial until then, one run per FILE at a time; a device, "
                 "FIFO, socket, /dev/stdout or /dev/fd/N in place, with no journal (no "
                 "--resume); - for stdout (the table then goes to stderr)");
  run.add_flag("--resume", f.resume,
               "go on with the interrupted run of the same command and --json FILE: run only "
               "the cases its FILE.partial does not hold (a FILE that is a file only)");
  run.add_option("--dump", f.dump,
                 "write each device case's inputs, output and float64 oracle as .npy in this "
                 "folder (one run per folder at a time)");
}

// Where the arrays live and how the point kernels reach and store them.
void add_memory_flags(CLI::App& run, RunFlags& f) {
  add_enum(run, "--memory", f.memory, std::array{"auto", "mapped", "staged"}, parse_memory,
           "auto, mapped (host-visible) or staged (device-local + staging)");
  add_enum(run, "--addressing", f.addressing, kAddressings, parse_addressing,
           "how the point kernels reach their buffers: device-address, descriptors, "
           "subgroup-uniform (device addresses the same in every lane of a subgroup) or "
           "vector-descriptors (descriptors typed as one vector per point); default: the "
           "driver's fastest, vector-descriptors in padded and packed on lavapipe with LLVM 15, "
           "device-address otherwise");
  add_enum(run, "--storage", f.storage, kStorageFormats, parse_storage_format,
           "how the point kernels store coordinates: float32 (default) or float16 (16-bit "
           "storage, half the bytes; computed in float; device addresses only)");
  run.add_flag("--validation", f.validation,
               "enable the Khronos validation layer (also ROTBENCH_VALIDATION=1)");
}

// The point kernels' variant and submissions.
void add_variant_flags(CLI::App& run, RunFlags& f) {
  run.add_option("--workgroup-size", f.workgroup_size,
                 "invocations per workgroup (default: 512 in soa, 256 in the other layouts)")
      ->check(CLI::Range(1, 1024));
  run.add_option("--points-per-invocation", f.points_per_invocation,
                 "points each invocation rotates (default: 16 in soa, 4 in the other layouts)")
      ->check(CLI::Range(1, 64));
  run.add_option("--runs-per-submit", f.runs_per_submit,
                 "record each point-kernel run this many times in one submission and report "
                 "the time per run (small-N batching; default 1)")
      ->check(CLI::Range(1, 4096));
  run.add_option("--fence-timeout-ms", f.fence_timeout_ms, "fail a case whose submit takes longer")
      ->check(CLI::Range(std::int64_t{0}, std::int64_t{3600000}));
}

// The inputs the kernels transform.
void add_input_flags(CLI::App& run, RunFlags& f) {
  run.add_option("--seed", f.seed,
                 "seed of the random points and rotations (default 1): the same seed, the same "
                 "inputs");
  run.add_option("--rotation", f.rotation,
                 "quaternion x,y,z,w of the 3D cases (w scalar; normalised if not unit)");
  auto* matrix =
      run.add_option("--matrix", f.matrix,
                     "rotation matrix of the 3D cases, 9 numbers row by row (must be a rotation)");
  matrix->excludes(run.get_option("--rotation"));
  run.add_option("--angle", f.angle, "angle in radians of the 2D cases");
}

// What else a run measures.
void add_measure_flags(CLI::App& run, RunFlags& f) {
  run.add_flag("--rooflines", f.rooflines,
               "also time each catalogue kernel's compute-only build (family gpu_compute), the "
               "arithmetic bound of its roofline (docs/reference.md)");
  run.add_flag("--plain", f.plain,
               "also run the plain shader of each point kernel that has one (family gpu_plain: "
               "descriptor-bound, 256 x 4 points; docs/performance.md), the reference rotbench's "
               "own build is compared with");
  run.add_flag("--count-instructions", f.count_instructions,
               "count each case's work in CPU instructions and estimated cycles under valgrind's "
               "callgrind instead of timing it (CPU drivers only; README, \"CI regression "
               "gate\")");
}

// The regression gate's test hooks (suite/injection.hpp): an empty group keeps them out of
// --help.
void add_hook_flags(CLI::App& run, Injection& hooks) {
  const std::string hidden;
  run.add_option("--slow-kernel", hooks.slow_kernel,
                 "test hook: give this kernel (or all) --slow-extra-work more work")
      ->group(hidden);
  run.add_option("--slow-extra-work", hooks.slow_extra_work,
                 "fraction of the points dispatched again (1 = twice)")
      ->check(CLI::Range(0.0, 10.0))
      ->group(hidden);
  run.add_option("--slow-submits", hooks.slow_submits,
                 "test hook: this many empty submissions before every point-kernel run")
      ->check(CLI::Range(1, 1000))
      ->group(hidden);
  run.add_option("--inexact-kernel", hooks.inexact_kernel,
                 "test hook: drop 8 mantissa bits of this kernel's rotation")
      ->group(hidden);
}

// The kernels --kernels names, each point kernel with its copy ceiling (every "% of copy" is
// measured in the same run), in table order so that each ceiling runs beside its kernels.
void select_kernels(RunRequest& r) {
  std::vector<std::string> known;
  for (const PointKernel& k : kernels()) known.emplace_back(k.name);
  for (const RecordKernel& k : record_kernels()) known.emplace_back(k.name);
  for (const std::string& name : match_names(r.kernels_given, known, "kernel")) {
    if (const RecordKernel* record = find_record_kernel(name)) {
      r.record_kernels.push_back(record);
      continue;
    }
    for (const PointKernel* k : {find_kernel(name), &ceiling_of(*find_kernel(name))}) {
      if (std::find(r.kernels.begin(), r.kernels.end(), k) == r.kernels.end()) {
        r.kernels.push_back(k);
      }
    }
  }
  std::sort(r.kernels.begin(), r.kernels.end());
}

// --layouts, refused when it leaves no case of the selected kernels (copy2 has no packed layout).
void select_layouts(RunRequest& r, const std::string& given) {
  if (given.empty()) return;
  for (const std::string& name : match_names(given, {"padded", "packed", "soa"}, "layout")) {
    r.layouts.push_back(*parse_layout(name));
  }
  if (!r.record_kernels.empty()) return;
  std::string have;
  bool any = false;
  for (const PointKernel* k : r.kernels) {
    have += std::string(have.empty() ? "" : "; ") + std::string(k->name) + ":";
    for (Layout layout : layouts_for(k->dim)) {
      have += " " + std::string(to_string(layout));
      any = any || std::find(r.layouts.begin(), r.layouts.end(), layout) != r.layouts.end();
    }
  }
  if (!any) {
    throw Error(ExitCode::usage, "--layouts '" + given + "' leaves no case of --kernels '" +
                                     r.kernels_given + "' (" + have + ")");
  }
}

// --rooflines and --plain, refused where they would add no case.
void check_extra_families(const RunRequest& r) {
  if (r.rooflines && r.record_kernels.empty()) {
    throw Error(ExitCode::usage,
                "--rooflines times catalogue kernels' compute-only builds, and "
                "--kernels '" +
                    r.kernels_given + "' selects none");
  }
  if (r.rooflines && r.count_instructions) {
    throw Error(ExitCode::usage, "--rooflines times the compute-only builds; count without it");
  }
  // The copy kernels come with any selection, as the ceilings: the rotations asked for decide.
  const auto rotation = [](const PointKernel* k) { return !k->is_copy(); };
  const bool rotations = std::any_of(r.kernels.begin(), r.kernels.end(), rotation);
  if (r.plain && std::none_of(r.kernels.begin(), r.kernels.end(), [&](const PointKernel* k) {
        return !k->plain_shader.empty() && (rotation(k) || !rotations);
      })) {
    std::string have;
    for (const PointKernel& k : kernels()) {
      if (!k.plain_shader.empty())
        have += std::string(have.empty() ? "" : ", ") + std::string(k.name);
    }
    throw Error(ExitCode::usage, "--plain runs the plain shaders of " + have + ", and --kernels '" +
                                     r.kernels_given + "' selects none");
  }
  if (r.plain && r.storage != StorageFormat::float32) {
    throw Error(ExitCode::usage, "--plain runs float32 plain shaders; --storage '" +
                                     std::string(to_string(r.storage)) + "' has none");
  }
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

// --rotation, --matrix (row by row) and --angle.
void parse_transform(RunRequest& r, const RunFlags& f) {
  if (!f.rotation.empty()) r.rotation = parse_rotation(f.rotation);
  if (!f.matrix.empty()) {
    const std::vector<double> v = parse_numbers(f.matrix, 9, "--matrix");
    const glm::dmat3 rows(v[0], v[1], v[2], v[3], v[4], v[5], v[6], v[7], v[8]);
    r.rotation = math::rotation_from_matrix(glm::transpose(rows), "--matrix");
  }
  if (!f.angle.empty()) r.angle = parse_numbers(f.angle, 1, "--angle")[0];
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

// The values taken as CLI11 typed them.
void copy_typed(RunRequest& r, const CLI::App& run, const RunFlags& f) {
  r.device = f.device;
  r.validation = f.validation;
  r.kernels_given = f.kernels;
  r.quick = f.quick;
  r.sweep = f.sweep;
  r.repetitions = f.repetitions;
  r.repetitions_given = run.count("--repetitions") > 0;
  r.json = f.json;
  r.resume = f.resume;
  if (!f.dump.empty()) r.dump = f.dump;
  r.memory = f.memory;
  if (run.count("--addressing") > 0) r.addressing = f.addressing;
  r.storage = f.storage;
  r.workgroup_size = f.workgroup_size;
  r.points_per_invocation = f.points_per_invocation;
  r.runs_per_submit = f.runs_per_submit;
  r.fence_timeout_ms = f.fence_timeout_ms;
  r.seed = f.seed;
  r.cpu = !f.no_cpu;
  r.count_instructions = f.count_instructions;
  r.rooflines = f.rooflines;
  r.plain = f.plain;
  r.injection = f.injection;
}

}  // namespace

void add_run_flags(CLI::App& run, RunFlags& flags) {
  // In the order --help lists them, which is also the order CLI11 checks them in.
  add_selection_flags(run, flags);
  add_output_flags(run, flags);
  add_memory_flags(run, flags);
  add_suite_flags(run, flags);
  add_variant_flags(run, flags);
  add_input_flags(run, flags);
  add_measure_flags(run, flags);
  add_hook_flags(run, flags.injection);
}

RunRequest run_request(const CLI::App& run, const RunFlags& flags, std::vector<std::string> argv,
                       std::vector<std::string> extras) {
  RunRequest r;
  r.argv = std::move(argv);
  // What CLI11 left is refused first, as the word it does not know.
  for (const std::string& e : extras) {
    if (e.rfind("--benchmark_", 0) != 0)
      throw Error(ExitCode::usage, "unknown argument '" + e + "'");
  }
  copy_typed(r, run, flags);
  // Before any kernel is looked up: a declared kernel joins the table that --kernels matches.
  for (const std::string& file : flags.kernel_files) load_kernel_file(file);
  select_kernels(r);
  select_layouts(r, flags.layouts);
  // --points given empty is an error; --quick and --sweep exclude it (CLI11 said so).
  if (!r.quick && !r.sweep) {
    r.points = parse_point_list(run.count("--points") > 0 ? flags.points : "16Mi");
  }
  check_extra_families(r);
  parse_transform(r, flags);
  r.injection.check();
  check_passthrough(extras);
  r.passthrough = std::move(extras);
  return r;
}

}  // namespace rotbench
