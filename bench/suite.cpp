#include "suite.hpp"

#include <unistd.h>

#include <algorithm>
#include <array>
#include <bit>
#include <chrono>
#include <cstring>
#include <fstream>
#include <functional>
#include <iostream>
#include <numbers>
#include <sstream>
#include <thread>

#include <nlohmann/json.hpp>

#include "accuracy/inputs.hpp"
#include "accuracy/record_errors.hpp"
#include "common/error.hpp"
#include "dump.hpp"
#include "instruction_count.hpp"
#include "kernels/batch.hpp"
#include "kernels/gather_copy.hpp"
#include "math/oracle.hpp"
#include "report/npy.hpp"
#include "rotbench_git_commit.hpp"
#include "vk/rounding_mode.hpp"

#ifndef ROTBENCH_BUILD_TYPE
#define ROTBENCH_BUILD_TYPE "unknown"
#endif

namespace rotbench {

namespace {

// The catalogue's inputs are generated, kept and checked in double on the host: its cases stop
// at 2^22 elements.
constexpr std::size_t kMaxRecordElements = std::size_t{1} << 22;

// Device memory kept for cached cases; past it the cache is emptied before a new case.
constexpr std::size_t kCacheBytes = std::size_t{6} << 30;

// Bytes read + written per point: the input and the output array in the layout and format (the
// CPU families work on float arrays).
std::size_t bytes_per_point(const Kernel& k, Layout layout, StorageFormat format) {
  return std::size_t{2} * shape_of(layout, k.dim).floats_per_point * element_bytes(format);
}

std::size_t device_bytes(const Kernel& k, Layout layout, StorageFormat format, std::size_t n) {
  return n * bytes_per_point(k, layout, format);
}

std::string cpu_model() {
  std::ifstream in("/proc/cpuinfo");
  for (std::string line; std::getline(in, line);) {
    if (line.rfind("model name", 0) == 0) return line.substr(line.find(':') + 2);
  }
  return "unknown";
}

// The data cache sizes the C library reports (Google Benchmark's own list is empty on VMs
// without /sys/devices/system/cpu/cpu0/cache). A VM may report its host's shared L3: the
// report marks the cache edge measured by the CPU copy pass beside these.
std::string cache_sizes() {
  const std::array<std::pair<const char*, int>, 3> levels{{{"L1d", _SC_LEVEL1_DCACHE_SIZE},
                                                           {"L2", _SC_LEVEL2_CACHE_SIZE},
                                                           {"L3", _SC_LEVEL3_CACHE_SIZE}}};
  std::string text;
  for (const auto& [label, key] : levels) {
    const long bytes = sysconf(key);
    if (bytes <= 0) continue;
    if (!text.empty()) text += ' ';
    text.append(label).append("=").append(std::to_string(bytes));
  }
  return text.empty() ? "unknown" : text;
}

std::uint64_t physical_memory() {
  return static_cast<std::uint64_t>(sysconf(_SC_PHYS_PAGES)) *
         static_cast<std::uint64_t>(sysconf(_SC_PAGE_SIZE));
}

std::string gib(double bytes) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.1f GiB", bytes / double(1ULL << 30));
  return buf;
}

// Runs f(begin, end) over [0, n) on every core.
template <typename F>
void parallel_for(std::size_t n, F&& f) {
  const std::size_t threads = std::max(1U, std::thread::hardware_concurrency());
  std::vector<std::jthread> pool;
  const std::size_t step = (n + threads - 1) / threads;
  for (std::size_t begin = 0; begin < n; begin += step) {
    pool.emplace_back([&f, begin, end = std::min(n, begin + step)] { f(begin, end); });
  }
}

// A case's benchmark name: <family>/<kernel>/<layout>/<points> (docs/benchmark-json.md); the
// lecture catalogue's layout is "record".
std::string case_name(std::string_view family, std::string_view kernel, std::string_view layout,
                      std::size_t n) {
  std::string name(family);
  name.append("/").append(kernel).append("/").append(layout).append("/");
  return name + std::to_string(n);
}

// With GALLIVM_DEBUG set, llvmpipe prints each shader it compiles on stderr: a line before each
// case's pipeline names the case the next dump belongs to (bench/codegen.py reads them).
void announce_pipeline(const std::string& name) {
  if (std::getenv("GALLIVM_DEBUG") != nullptr) std::cerr << "rotbench: pipeline " << name << "\n";
}

const std::string kGpu = "gpu";
const std::string kCpuGlm = "cpu_glm";
const std::string kCpuSimd = "cpu_simd";
const std::string kCpuCopy = "cpu_copy";
const std::string kCpuGather = "cpu_gather";
const std::string kGpuComputeOnly = "gpu_compute";
const std::string kGpuPlain = "gpu_plain";
// The copy kernel's own submission with its dispatches left out, at submission-bound point
// counts: the floor under a small run (uploads, barriers, submit and fence wait).
const std::string kGpuSubmit = "gpu_submit";
// Up to here a run costs about its submission (results/small-runs/SMALL-N.md: copy soa at 2^14
// points moves under half its 2^18 rate). The suite measures the floor beside such a run, and
// times both by the host clock (no timestamps): a timestamp query costs more on lavapipe than
// the run's work.
constexpr std::size_t kSubmissionBoundPoints = std::size_t{1} << 16;

}  // namespace

std::string test_hooks(const SuiteOptions& o) {
  std::string hooks;
  const auto add = [&](const std::string& text) { hooks += (hooks.empty() ? "" : " ") + text; };
  if (!o.slow_kernel.empty()) {
    add("slow-kernel=" + o.slow_kernel + " slow-extra-work=" + std::to_string(o.slow_extra_work));
  }
  if (!o.inexact_kernel.empty()) add("inexact-kernel=" + o.inexact_kernel);
  if (o.run.frame_repeat_every > 0) {
    add("slow-frame-every=" + std::to_string(o.run.frame_repeat_every));
  }
  if (o.run.extra_submits > 0) add("slow-submits=" + std::to_string(o.run.extra_submits));
  return hooks;
}

PointParams case_params(const Kernel& kernel, const Transform& transform, bool inexact) {
  PointParams p = kernel.params(transform);
  if (inexact) {
    for (glm::vec4& v : p) {
      for (int c = 0; c < 4; ++c) {
        v[c] = std::bit_cast<float>(std::bit_cast<std::uint32_t>(v[c]) & 0xffffff00U);
      }
    }
  }
  return p;
}

// The inputs of every case with this dimension and point count: the same points for every kernel
// and layout, special points first, and host arrays for the CPU families.
struct Suite::Inputs {
  std::vector<glm::vec3> points;
  Transform transform;  // the translation is only applied by the translating kernels
  std::vector<float> packed_in, packed_out;  // cpu_glm: float3 (2D: float2) interleaved
  std::vector<float> planar_in, planar_out;  // cpu_simd: soa
};

Suite::Suite(SuiteOptions options) : options_(std::move(options)), context_(options_.context) {
  // Refuse, before allocating anything, a point count this machine cannot hold. Bytes per point
  // at the widest layout (padded vec4): device input and output, the host encoding of the input
  // and the read-back output, the vec3 points, and the CPU families' four float3 arrays when
  // they run. With --no-cpu, 2^28 points need 19 GiB.
  const std::uint64_t ram = physical_memory();
  const std::uint64_t heap = context_.info().heap_bytes;
  const double host_per_point = 2 * 16 + 2 * 16 + 12 + (options_.cpu ? 4 * 12 : 0);
  for (std::size_t n : options_.points) {
    const double need = static_cast<double>(n) * host_per_point;
    const double device_need = static_cast<double>(n) * 2 * 16;
    if (need > 0.9 * static_cast<double>(ram) || device_need > static_cast<double>(heap)) {
      throw Error(ExitCode::usage, "--points " + std::to_string(n) + " needs about " + gib(need) +
                                       " of memory; this machine has " +
                                       gib(static_cast<double>(ram)) + " and device '" +
                                       context_.info().name + "' a heap of " +
                                       gib(static_cast<double>(heap)));
    }
  }
  // The point kernels' build, refused before any case runs (record kernels ignore it).
  for (bool planar : {false, true}) {
    if (options_.kernels.empty()) break;
    const RunOptions run = resolve_defaults(options_.run, context_.info(), planar);
    check_build(context_.info(), run);
  }
}

Suite::~Suite() = default;

Suite::Inputs& Suite::inputs(int dim, std::size_t n) {
  auto& slot = inputs_[{dim, n}];
  if (slot) return *slot;
  auto in = std::make_unique<Inputs>();
  in->points = random_points(n, dim, options_.seed);
  const auto special = special_points(dim);
  std::copy_n(special.begin(), std::min(n, special.size()), in->points.begin());
  if (options_.run.storage == StorageFormat::float16) in->points = to_float16_points(in->points);
  Random random(options_.seed + 1);
  const glm::dquat random_3d = uniform_rotation(random);
  const double random_angle = random.uniform(-std::numbers::pi, std::numbers::pi);
  in->transform.rotation = dim == 3 ? options_.rotation.value_or(random_3d)
                                    : math::rotation_about_z(options_.angle.value_or(random_angle));
  for (int c = 0; c < 3; ++c) in->transform.translation[c] = random.uniform(-1, 1);
  if (options_.cpu) {
    in->packed_in = encode_points(Layout::packed, dim, in->points);
    in->planar_in = encode_points(Layout::soa, dim, in->points);
    in->packed_out.assign(in->packed_in.size(), 0.0F);
    in->planar_out.assign(in->planar_in.size(), 0.0F);
  }
  slot = std::move(in);
  return *slot;
}

// Cases of at most kKeptPoints points cost little to keep: an interleaved suite of small and
// large point counts (the quick suite's submission-bound cases) does not set them up again.
constexpr std::size_t kKeptPoints = std::size_t{1} << 16;

void Suite::release_all_but(std::size_t n) {
  if (n <= kKeptPoints) return;
  const auto released = [n](std::size_t m) { return m != n && m > kKeptPoints; };
  std::erase_if(runs_, [&](const auto& r) { return released(std::get<3>(r.first)); });
  std::erase_if(record_cases_, [&](const auto& c) { return released(c.first.second); });
  std::erase_if(inputs_, [&](const auto& i) { return released(i.first.second); });
}

KernelRun& Suite::kernel_run(const std::string& family, const Kernel& kernel, Layout layout,
                             std::size_t n) {
  auto& slot = runs_[{family, kernel.name, layout, n}];
  if (slot) return *slot;
  std::size_t cached = 0;
  for (const auto& [key, run] : runs_) {
    if (run)
      cached += device_bytes(run->kernel(), run->layout(), options_.run.storage, run->count());
  }
  if (cached + device_bytes(kernel, layout, options_.run.storage, n) > kCacheBytes) {
    std::erase_if(runs_, [](const auto& r) { return r.second != nullptr; });
  }
  RunOptions run_options = options_.run;
  if (kernel.name == options_.slow_kernel) run_options.extra_work = options_.slow_extra_work;
  if (family == kGpuPlain) {
    // The plain shader's obvious shape: 256 invocations of 4 points (the device's largest
    // workgroup where that is smaller), its buffers bound by descriptor.
    run_options.plain = true;
    run_options.addressing = Addressing::descriptors;
    run_options.variant = {std::min(256U, context_.info().max_workgroup_size_x), 4};
  }
  run_options.without_dispatches = family == kGpuSubmit;
  run_options.timestamps = n > kSubmissionBoundPoints;
  announce_pipeline(case_name(family, kernel.name, to_string(layout), n));
  auto run = std::make_unique<KernelRun>(context_, kernel, layout, n, run_options);
  const Inputs& in = inputs(kernel.dim, n);
  run->set_points(in.points);
  run->set_params(case_params(kernel, in.transform, kernel.name == options_.inexact_kernel));
  auto& fresh = runs_[{family, kernel.name, layout, n}];
  fresh = std::move(run);
  return *fresh;
}

namespace {

// The context's addressing: the one given, or each layout's default on this device (for example
// "padded:vector-descriptors,packed:vector-descriptors,soa:device-address").
std::string addressing_setting(const RunOptions& run, const vk::DeviceInfo& device) {
  if (run.addressing) return std::string(to_string(*run.addressing));
  std::string out;
  for (Layout layout : layouts_for(3)) {
    const bool planar = shape_of(layout, 3).planar;
    if (!out.empty()) out += ',';
    out.append(to_string(layout))
        .append(":")
        .append(to_string(default_addressing(device, planar, run.storage)));
  }
  return out;
}

void set_counters(benchmark::State& state, const Kernel& kernel, Layout layout,
                  StorageFormat format, std::size_t n, const ErrorStats& e) {
  using benchmark::Counter;
  const auto points = static_cast<double>(n);
  const auto bytes = static_cast<double>(bytes_per_point(kernel, layout, format));
  state.SetBytesProcessed(
      static_cast<std::int64_t>(static_cast<double>(state.iterations()) * points * bytes));
  state.counters["points_per_second"] = Counter(points, Counter::kIsIterationInvariantRate);
  state.counters["flops_per_second"] =
      Counter(points * kernel.flops_per_point, Counter::kIsIterationInvariantRate);
  state.counters["dim"] = kernel.dim;
  state.counters["points"] = points;
  state.counters["bytes_per_point"] = bytes;
  state.counters["flops_per_point"] = kernel.flops_per_point;
  state.counters["max_err_eps"] = e.max_err_eps;
  state.counters["rms_err_eps"] = e.rms_err_eps;
  state.counters["max_abs_err"] = e.max_abs_err;
  state.counters["max_norm_err_eps"] = e.max_norm_err_eps;
  state.counters["error_bound_eps"] = kernel.error_bound_for(format);
}

std::string check_errors(const ErrorStats& e) {
  if (e.unwritten > 0) return std::to_string(e.unwritten) + " output floats were not written";
  if (!std::isfinite(e.max_err_eps)) return "a zero input gave a nonzero output";
  return {};
}

// The timed loop of a device case, after a warm-up run when another case ran since this one's
// checked run: each iteration's device time (timestamps, else the host clock). Sets
// e2e_seconds and returns the seconds timed.
template <typename Run>
double time_device_runs(benchmark::State& state, Run& run, bool warm_up) {
  if (warm_up) run.run();
  double host_seconds = 0;
  double timed_seconds = 0;
  for (auto _ : state) {
    const Timing t = run.run();
    state.SetIterationTime(t.device_seconds.value_or(t.host_seconds));
    host_seconds += t.host_seconds;
    timed_seconds += t.device_seconds.value_or(t.host_seconds);
  }
  state.counters["e2e_seconds"] =
      host_seconds /
      static_cast<double>(std::max<benchmark::IterationCount>(1, state.iterations()));
  return timed_seconds;
}

// The points a count covers at least. What the host and the driver do around a run varies by a
// few thousand instructions from one process to another (the order in which lavapipe's threads
// wake); a small run is counted that many times over so that this stays below 0.1% of the count.
constexpr double kCountedPoints = 1 << 16;

// A case's one iteration in a --count-instructions process: its work counted, repeated to cover
// kCountedPoints, per point (or element) of one run. The time Google Benchmark records for it is
// valgrind's.
template <typename Work>
void count_work(benchmark::State& state, const std::string& name, double points, Work&& work) {
  const int repeats = static_cast<int>(std::ceil(kCountedPoints / points));
  for (auto _ : state) {
    const auto start = std::chrono::steady_clock::now();
    const InstructionCount c = count_instructions(name, [&] {
      for (int r = 0; r < repeats; ++r) work();
    });
    state.SetIterationTime(
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
    state.counters["instructions_per_point"] = c.instructions / (repeats * points);
    state.counters["estimated_cycles_per_point"] = c.estimated_cycles / (repeats * points);
  }
}

}  // namespace

// A device case's body; a case that fails is skipped with its error and the run goes on, one
// whose fence wait timed out ends the process (work may still be in flight on the device: no
// destructor may free its memory).
template <typename Body>
void Suite::guard_device_case(benchmark::State& state, const std::string& name, Body&& body) {
  try {
    body();
  } catch (const Error& e) {
    if (e.code() == ExitCode::timeout) {
      std::cerr << "rotbench: " << e.what() << "\n";
      std::_Exit(static_cast<int>(ExitCode::timeout));
    }
    fail(state, name, e.what());
  }
}

// fraction_of_copy: this repetition's bytes/s over the latest repetition of the same family's copy
// kernel (same layout, points, dim); fraction_of_cpu_copy: over the cpu_copy pass. Absent until
// that ceiling has run (the first repetitions of an interleaved run). bench/compare.py pairs
// repetitions itself; these counters put the same ratio in every JSON entry.
void Suite::set_ceiling_fractions(benchmark::State& state, const std::string& family,
                                  const Kernel& kernel, Layout layout, StorageFormat format,
                                  std::size_t n, double seconds) {
  if (seconds <= 0) return;
  const auto bytes = static_cast<double>(bytes_per_point(kernel, layout, format));
  const double bps =
      static_cast<double>(state.iterations()) * static_cast<double>(n) * bytes / seconds;
  const auto key = std::make_tuple(family, layout, n, kernel.dim);
  if (kernel.is_copy()) ceilings_[key] = bps;
  if (const auto c = ceilings_.find(key); c != ceilings_.end()) {
    state.counters["fraction_of_copy"] = bps / c->second;
  }
  const auto cpu = ceilings_.find(std::make_tuple(kCpuCopy, layout, n, kernel.dim));
  if (cpu != ceilings_.end()) state.counters["fraction_of_cpu_copy"] = bps / cpu->second;
}

void Suite::fail(benchmark::State& state, const std::string& name, const std::string& why) {
  failures_.push_back(name + ": " + why);
  state.SkipWithError(why.c_str());
}

Suite::CheckedRun Suite::checked_run(const std::string& family, const Kernel& kernel, Layout layout,
                                     std::size_t n) {
  KernelRun& run = kernel_run(family, kernel, layout, n);
  const auto key = std::make_tuple(family, kernel.name, layout, n);
  if (const auto found = errors_.find(key); found != errors_.end()) {
    return {run, found->second, false};
  }
  // The first run compiles the shader on lavapipe; it is also the checked one.
  run.poison_output();
  run.run();
  const std::vector<float> out = run.output();
  const Inputs& in = inputs(kernel.dim, n);
  const ErrorStats e =
      measure_output(layout, kernel.dim, in.points, kernel.oracle_transform(in.transform), out);
  if (options_.dump && family != kGpuSubmit) {  // a floor computes nothing to dump
    dump_point_case(*options_.dump, case_name(family, kernel.name, to_string(layout), n), kernel,
                    layout, in.points, kernel.oracle_transform(in.transform),
                    case_params(kernel, in.transform, kernel.name == options_.inexact_kernel), out);
  }
  return {run, errors_.emplace(key, e).first->second, true};
}

std::vector<Layout> Suite::case_layouts(const Kernel& kernel) const {
  std::vector<Layout> out;
  for (Layout layout : layouts_for(kernel.dim)) {
    if (options_.layouts.empty() || std::find(options_.layouts.begin(), options_.layouts.end(),
                                              layout) != options_.layouts.end()) {
      out.push_back(layout);
    }
  }
  return out;
}

// Each switch of callgrind's instrumentation discards every translation valgrind has made, and
// compiling a shader then costs seconds: a count run compiles and checks every device case of a
// point count with the instrumentation off, then switches it on once for all of their counts. A
// case whose set-up fails here is set up again, and fails, in its own benchmark.
void Suite::prepare_counts(std::size_t n) {
  if (counted_points_ == n) return;
  set_instrumentation(false);
  release_all_but(n);
  for (const auto& [family, kernel, layout, points] : registered_points_) {
    if (points != n) continue;
    try {
      checked_run(family, *kernel, layout, n);
    } catch (const Error&) {  // NOLINT(bugprone-empty-catch): reported by the case itself
    }
  }
  for (const auto& [kernel, points] : registered_records_) {
    if (points != n || missing_feature(context_.info(), *kernel)) continue;
    try {
      record_setup(*kernel, n);
    } catch (const Error&) {  // NOLINT(bugprone-empty-catch): reported by the case itself
    }
  }
  set_instrumentation(true);
  counted_points_ = n;
}

void Suite::started(const std::string& name) {
  if (case_started_ && started_.insert(name).second) case_started_(name);
}

void Suite::gpu_case(benchmark::State& state, const std::string& name, const std::string& family,
                     const Kernel& kernel, Layout layout, std::size_t n) {
  started(name);
  guard_device_case(state, name, [&] {
    if (counting_instructions()) {
      prepare_counts(n);
    } else {
      release_all_but(n);
    }
    const auto [run, errors, fresh] = checked_run(family, kernel, layout, n);
    const bool floor = family == kGpuSubmit;
    const std::size_t floats = n * shape_of(layout, kernel.dim).floats_per_point;
    if (floor && errors.unwritten != floats) {
      return fail(state, name,
                  "the submission floor, which dispatches nothing, changed " +
                      std::to_string(floats - errors.unwritten) + " poisoned output floats");
    }
    if (const std::string why = check_errors(errors); !floor && !why.empty()) {
      return fail(state, name, why);
    }
    if (counting_instructions()) {
      const double points = static_cast<double>(n) * options_.run.runs_per_submit;
      count_work(state, name, points, [&run = run] { run.run(); });
    } else {
      const double timed_seconds = time_device_runs(state, run, !fresh);
      set_ceiling_fractions(state, family, kernel, layout, options_.run.storage, n, timed_seconds);
    }
    set_counters(state, kernel, layout, options_.run.storage, n, floor ? ErrorStats{} : errors);
  });
}

void Suite::cpu_case(benchmark::State& state, const std::string& name, const std::string& family,
                     const Kernel& kernel, Layout layout, std::size_t n) {
  started(name);
  release_all_but(n);
  Inputs& in = inputs(kernel.dim, n);
  const PointParams params =
      case_params(kernel, in.transform, kernel.name == options_.inexact_kernel);
  // cpu_copy moves the bytes of the case's own layout with memcpy on every core (STREAM copy),
  // cpu_gather the same bytes with gathers and scatters as llvmpipe's (kernels/gather_copy.hpp);
  // cpu_glm runs the reference loop on packed points on one thread; cpu_simd on soa, every core.
  std::vector<float> copy_src, copy_dst;
  Layout measured = layout;
  std::function<void()> work;
  std::span<float> dst;
  if (family == kCpuCopy || family == kCpuGather) {
    copy_src = encode_points(layout, kernel.dim, in.points);
    copy_dst.assign(copy_src.size(), 0.0F);
    dst = copy_dst;
    const bool gather = family == kCpuGather;
    work = [&, gather] {
      parallel_for(copy_src.size(), [&](std::size_t b, std::size_t e) {
        if (gather) {
          gather_scatter_copy(copy_src.data() + b, copy_dst.data() + b, e - b);
        } else {
          std::memcpy(copy_dst.data() + b, copy_src.data() + b, (e - b) * sizeof(float));
        }
      });
    };
  } else {
    const bool planar = family == kCpuSimd;
    measured = planar ? Layout::soa : Layout::packed;
    std::vector<float>& src = planar ? in.planar_in : in.packed_in;
    std::vector<float>& out = planar ? in.planar_out : in.packed_out;
    dst = out;
    StridedArrays arrays{};
    for (int c = 0; c < 3; ++c) {
      const std::size_t at =
          static_cast<std::size_t>(std::min(c, kernel.dim - 1)) * (planar ? n : 1);
      arrays.in[c] = src.data() + at;
      arrays.out[c] = out.data() + at;
    }
    arrays.stride = planar ? 1 : static_cast<std::size_t>(kernel.dim);
    if (planar) {
      work = [&kernel, params, arrays, n] {
        parallel_for(n, [&](std::size_t b, std::size_t e) {
          kernel.batch(params, arrays, b, e, kernel.dim);
        });
      };
    } else {
      work = [&kernel, params, arrays, n] { kernel.batch(params, arrays, 0, n, kernel.dim); };
    }
  }
  const auto key = std::make_tuple(family, kernel.name, layout, n);
  auto found = errors_.find(key);
  if (found == errors_.end()) {
    std::fill(dst.begin(), dst.end(), std::bit_cast<float>(kPoisonBits));
    work();
    found = errors_
                .emplace(key, measure_output(measured, kernel.dim, in.points,
                                             kernel.oracle_transform(in.transform), dst))
                .first;
  }
  if (const std::string why = check_errors(found->second); !why.empty()) {
    return fail(state, name, why);
  }
  if (counting_instructions()) {
    count_work(state, name, static_cast<double>(n), work);
    return set_counters(state, kernel, layout, StorageFormat::float32, n, found->second);
  }
  const auto start = std::chrono::steady_clock::now();
  for (auto _ : state) {  // NOLINT(clang-analyzer-deadcode.DeadStores): Google Benchmark's loop
    work();
    benchmark::ClobberMemory();
  }
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  set_counters(state, kernel, layout, StorageFormat::float32, n, found->second);
  set_ceiling_fractions(state, family, kernel, layout, StorageFormat::float32, n, seconds);
}

std::size_t record_elements(const RecordKernel& kernel, std::size_t n) {
  if (kernel.group == "chain") return std::max<std::size_t>(1024, n / 1024);
  if (kernel.group == "fractal") return std::max<std::size_t>(1024, n / 64);
  return std::min(n, kMaxRecordElements);
}

// A record kernel's case: its inputs, its run and the checked result of the first run.
struct Suite::RecordCase {
  std::size_t elements;
  Records records;
  RecordRun run;
  RecordErrors errors;
  double work;                              // FLOPs per run
  std::unique_ptr<RecordRun> compute_only;  // its compute-only build, once a case timed it
};

Suite::RecordCase& Suite::record_setup(const RecordKernel& kernel, std::size_t n) {
  auto& slot = record_cases_[{kernel.name, n}];
  if (slot) return *slot;
  const std::size_t elements = record_elements(kernel, n);
  // Host records in double (inputs, truth, output) and the device streams.
  const auto bytes_of = [](const RecordKernel& k, std::size_t e) {
    return e * (k.bytes_per_element() +
                8 * static_cast<std::size_t>(k.in0 + k.in1 + k.out + k.truth_size));
  };
  std::size_t cached = 0;
  for (const auto& [key, c] : record_cases_) {
    if (c) cached += bytes_of(c->run.kernel(), c->elements);
  }
  if (cached + bytes_of(kernel, elements) > kCacheBytes) {
    std::erase_if(record_cases_, [](const auto& c) { return c.second != nullptr; });
  }
  const RecordParams& params = kernel.default_params;
  announce_pipeline(case_name(kGpu, kernel.name, "record", n));
  auto c =
      std::make_unique<RecordCase>(RecordCase{elements,
                                              kernel.inputs(elements, params, options_.seed),
                                              RecordRun(context_, kernel, elements, options_.run),
                                              {},
                                              0,
                                              nullptr});
  c->run.set_inputs(c->records);
  c->run.set_params(params);
  // The first run compiles the shader on lavapipe; it is also the checked one.
  c->run.poison_output();
  c->run.run();
  const std::vector<double> out = c->run.output();
  c->errors = measure_records(kernel, params, c->records, out);
  if (options_.dump) {
    dump_record_case(*options_.dump, case_name(kGpu, kernel.name, "record", n), kernel, params,
                     c->records, out, options_.seed);
  }
  c->work = static_cast<double>(elements) * kernel.flops;
  if (kernel.group == "chain") c->work *= params[0];
  if (kernel.group == "fractal") {
    double iterations = 0;
    for (double v : out) iterations += v;
    c->work = iterations * kernel.flops;
  }
  auto& fresh = record_cases_[{kernel.name, n}];
  fresh = std::move(c);
  return *fresh;
}

// A record kernel (the lecture catalogue): one checked run when its case is set up, then the
// timed loop. A kernel the device cannot run is skipped with the reason, not failed.
void Suite::record_case(benchmark::State& state, const std::string& name,
                        const RecordKernel& kernel, std::size_t n) {
  started(name);
  guard_device_case(state, name, [&] {
    if (counting_instructions()) {
      prepare_counts(n);
    } else {
      release_all_but(n);
    }
    if (const auto why = missing_feature(context_.info(), kernel)) {
      const std::string line = name + ": " + *why;
      if (std::find(unsupported_.begin(), unsupported_.end(), line) == unsupported_.end()) {
        unsupported_.push_back(line);
      }
      state.SkipWithError(("skipped: " + *why).c_str());
      return;
    }
    const auto cached = record_cases_.find({kernel.name, n});
    const bool checked_before = cached != record_cases_.end() && cached->second != nullptr;
    RecordCase& c = record_setup(kernel, n);
    const RecordErrors& e = c.errors;
    if (e.unwritten > 0) {
      return fail(state, name, std::to_string(e.unwritten) + " output records were not written");
    }
    const double timed_seconds =
        counting_instructions()
            ? (count_work(state, name, static_cast<double>(c.elements), [&] { c.run.run(); }), 0.0)
            : time_device_runs(state, c.run, checked_before);
    using benchmark::Counter;
    const auto count = static_cast<double>(c.elements);
    const auto bytes = static_cast<double>(kernel.bytes_per_element());
    state.SetBytesProcessed(
        static_cast<std::int64_t>(static_cast<double>(state.iterations()) * count * bytes));
    state.counters["points_per_second"] = Counter(count, Counter::kIsIterationInvariantRate);
    state.counters["flops_per_second"] = Counter(c.work, Counter::kIsIterationInvariantRate);
    if (kernel.group == "fractal") {
      state.counters["iterations_per_second"] =
          Counter(c.work / kernel.flops, Counter::kIsIterationInvariantRate);
    }
    state.counters["points"] = count;
    state.counters["bytes_per_point"] = bytes;
    state.counters["flops_per_point"] = c.work / count;
    state.counters["max_err_eps"] = e.max;
    state.counters["rms_err_eps"] = e.rms;
    state.counters["mean_err"] = e.mean;
    state.counters["bounded_err"] = e.bounded(kernel);  // the figure error_bound_eps bounds
    state.counters["error_bound_eps"] = kernel.error_bound;
    if (kernel.drift != nullptr) {
      state.counters["drift_scale"] = e.max_drift.scale;
      state.counters["drift_orthogonality"] = e.max_drift.orthogonality;
      state.counters["drift_det"] = e.max_drift.det;
    }
    // Bandwidth against the copy kernel's on packed points at the same count, when it ran.
    const auto copy = ceilings_.find(std::make_tuple(kGpu, Layout::packed, n, 3));
    if (timed_seconds > 0 && copy != ceilings_.end()) {
      const double bps = static_cast<double>(state.iterations()) * count * bytes / timed_seconds;
      state.counters["fraction_of_copy"] = bps / copy->second;
    }
    state.SetLabel(std::string(kernel.group) + "; error in " + std::string(kernel.error_unit));
  });
}

// A record kernel's compute-only build (shaders/lib/records.glsl) on the inputs of its case: the
// rate its arithmetic allows, with one record loaded and one sum stored per invocation. Its one
// checked run verifies that every invocation stored its sum.
void Suite::compute_only_case(benchmark::State& state, const std::string& name,
                              const RecordKernel& kernel, std::size_t n) {
  started(name);
  guard_device_case(state, name, [&] {
    release_all_but(n);
    if (const auto why = missing_feature(context_.info(), kernel)) {
      state.SkipWithError(("skipped: " + *why).c_str());
      return;
    }
    RecordCase& c = record_setup(kernel, n);
    const Variant v = resolve_defaults(options_.run, context_.info(), false).variant;
    const bool checked_before = c.compute_only != nullptr;
    if (!checked_before) {
      announce_pipeline(name);
      c.compute_only =
          std::make_unique<RecordRun>(context_, kernel, c.elements, options_.run, true);
      c.compute_only->set_inputs(c.records);
      c.compute_only->set_params(kernel.default_params);
      c.compute_only->poison_output();
      c.compute_only->run();
      const std::vector<double> out = c.compute_only->output();
      std::size_t unwritten = 0;
      for (std::size_t first = 0; first < c.elements; ++first) {
        // The first element of an invocation: j = 0 of its workgroup's traversal.
        const std::size_t in_group =
            first % (std::size_t{v.workgroup_size} * v.points_per_invocation);
        if (in_group < v.workgroup_size && std::isnan(out[first])) ++unwritten;
      }
      if (unwritten > 0) {
        return fail(state, name, std::to_string(unwritten) + " invocations stored no sum");
      }
    }
    time_device_runs(state, *c.compute_only, checked_before);
    using benchmark::Counter;
    const auto count = static_cast<double>(c.elements);
    // What it moves: one record in and one value out per invocation.
    const double invocations = std::ceil(count / v.points_per_invocation);
    const double word = kernel.precision == Precision::f64 ? 8 : 4;
    state.SetBytesProcessed(
        static_cast<std::int64_t>(static_cast<double>(state.iterations()) * invocations * word *
                                  (kernel.in0 + kernel.in1 + 1)));
    state.counters["points_per_second"] = Counter(count, Counter::kIsIterationInvariantRate);
    state.counters["flops_per_second"] = Counter(c.work, Counter::kIsIterationInvariantRate);
    state.counters["points"] = count;
    state.counters["flops_per_point"] = c.work / count;
    state.SetLabel(std::string(kernel.group) + "; compute-only build");
  });
}

void Suite::register_benchmarks(const std::set<std::string>& finished) {
  const vk::DeviceInfo& d = context_.info();
  benchmark::AddCustomContext("rotbench_device", d.name);
  benchmark::AddCustomContext("rotbench_device_type", d.type);
  benchmark::AddCustomContext("rotbench_driver_name", d.driver_name);
  benchmark::AddCustomContext("rotbench_driver_info", d.driver_info);
  benchmark::AddCustomContext("rotbench_api_version", d.api_version);
  benchmark::AddCustomContext("rotbench_subgroup_size", std::to_string(d.subgroup_size));
  benchmark::AddCustomContext("rotbench_float_controls", d.float_controls);
  benchmark::AddCustomContext("rotbench_rounding_mode", vk::rounding_mode_text(d));
  const char* lp = std::getenv("LP_NUM_THREADS");
  benchmark::AddCustomContext("rotbench_lp_num_threads", lp != nullptr ? lp : "default");
  benchmark::AddCustomContext("rotbench_cpu_model", cpu_model());
  benchmark::AddCustomContext("rotbench_cpu_caches", cache_sizes());
  benchmark::AddCustomContext("rotbench_compiler", "g++ " __VERSION__);
  benchmark::AddCustomContext("rotbench_build_type", ROTBENCH_BUILD_TYPE);
  benchmark::AddCustomContext("rotbench_version", ROTBENCH_VERSION);
  benchmark::AddCustomContext("rotbench_git_commit", ROTBENCH_GIT_COMMIT);
  benchmark::AddCustomContext("rotbench_timing", d.timestamps ? "timestamp queries" : "host clock");
  const RunOptions& run = options_.run;
  // The memory the arrays live in: mapped (unified memory, or --memory mapped) or staged
  // (device-local, copied to and from host-visible staging around each run).
  benchmark::AddCustomContext("rotbench_memory",
                              vk::is_staged(run.memory, d) ? "staged" : "mapped");
  std::ostringstream period;
  period << d.timestamp_period_ns;
  benchmark::AddCustomContext("rotbench_timestamp_period_ns", period.str());
  const auto setting = [](std::uint32_t value) {
    return value == 0 ? std::string("layout-default") : std::to_string(value);
  };
  benchmark::AddCustomContext(
      "rotbench_variant",
      "workgroup_size=" + setting(run.variant.workgroup_size) +
          " points_per_invocation=" + setting(run.variant.points_per_invocation) +
          " addressing=" + addressing_setting(run, context_.info()) +
          " storage=" + std::string(to_string(run.storage)) +
          " runs_per_submit=" + std::to_string(run.runs_per_submit));
  // For the tools that read the JSON (bench/rotbench_json.py): each dimension's copy kernel, the
  // ceiling its benchmarks are measured against, and how the point kernels store coordinates.
  nlohmann::json ceilings = nlohmann::json::object();
  for (const Kernel& k : kernels()) {
    if (k.is_copy()) ceilings[std::to_string(k.dim)] = k.name;
  }
  benchmark::AddCustomContext("rotbench_ceilings", ceilings.dump());
  benchmark::AddCustomContext("rotbench_storage", std::string(to_string(run.storage)));
  benchmark::AddCustomContext("rotbench_isa", instruction_set());
  if (counting_instructions()) {
    benchmark::AddCustomContext("rotbench_instruction_counter", instruction_counter());
  }
  if (const std::string hooks = test_hooks(options_); !hooks.empty()) {
    benchmark::AddCustomContext("rotbench_test_hooks", hooks);
  }
  // A count run counts each case's work once: one iteration (and one repetition, run_command).
  const auto counted = [](benchmark::internal::Benchmark* b) {
    if (counting_instructions()) b->Iterations(1);
  };
  // A case's ceilings (set_ceiling_fractions): its family's copy case and cpu_copy's, of its
  // layout, points and dim; a record case's is the gpu copy on packed points.
  const auto ceiling = [](const std::string& family, Layout layout, std::size_t n, int dim) {
    return family + "/" + std::string(to_string(layout)) + "/" + std::to_string(n) + "/" +
           std::to_string(dim);
  };
  // Every case first, in the order they run; then those still to run are registered.
  struct Planned {
    std::string name;
    std::string ceiling;                 // a copy kernel's case: the ceiling it measures
    std::vector<std::string> judged_by;  // the ceilings of the others
    std::function<void()> add;
  };
  std::vector<Planned> plan;
  std::vector<std::size_t> point_counts = options_.points;
  if (options_.submission_points > 0) point_counts.push_back(options_.submission_points);
  for (std::size_t n : point_counts) {
    const bool submission_bound = n == options_.submission_points;
    for (const Kernel* k : options_.kernels) {
      if (submission_bound && !k->is_copy()) continue;
      for (Layout layout : case_layouts(*k)) {
        const auto judged = [&](const std::string& family) {
          return k->is_copy() ? std::vector<std::string>{}
                              : std::vector<std::string>{ceiling(family, layout, n, k->dim),
                                                         ceiling(kCpuCopy, layout, n, k->dim)};
        };
        const auto measures = [&](const std::string& family) {
          return k->is_copy() ? ceiling(family, layout, n, k->dim) : std::string();
        };
        // A device family's case of this kernel: gpu (the run's build), or gpu_plain.
        const auto device_case = [&](const std::string& family) {
          const std::string name = case_name(family, k->name, to_string(layout), n);
          plan.push_back({name, measures(family), judged(family), [=, this] {
                            auto* b = benchmark::RegisterBenchmark(
                                          name.c_str(),
                                          [this, name, family, k, layout, n](benchmark::State& s) {
                                            gpu_case(s, name, family, *k, layout, n);
                                          })
                                          ->UseManualTime()
                                          ->Unit(benchmark::kMillisecond)
                                          ->Apply(counted);
                            // Their device time is about a third of their submit-to-fence
                            // time: a third of the quick suite's minimum keeps their wall time
                            // that of the other cases.
                            if (submission_bound && !counting_instructions()) b->MinTime(0.015);
                            registered_points_.emplace_back(family, k, layout, n);
                          }});
        };
        device_case(kGpu);
        if (k->is_copy() && (submission_bound || n <= kSubmissionBoundPoints)) {
          device_case(kGpuSubmit);
        }
        if (options_.plain && !k->plain_shader.empty() && !submission_bound) {
          device_case(kGpuPlain);
        }
        if (!options_.cpu || submission_bound) continue;
        // The CPU families run where their layout is natural: the reference loop on packed
        // points, the vectorised loop on soa; the copy passes over the bytes of every layout
        // (the gather/scatter one where the CPU has AVX-512).
        const Layout packed = k->dim == 3 ? Layout::packed : Layout::padded;
        const std::vector<std::pair<const std::string*, bool>> cpu_families{
            {&kCpuGlm, layout == packed},
            {&kCpuSimd, layout == Layout::soa},
            {&kCpuCopy, k->is_copy()},
            {&kCpuGather, k->is_copy() && gather_copy_supported()}};
        for (const auto& [family, wanted] : cpu_families) {
          if (!wanted) continue;
          const std::string cpu_name = case_name(*family, k->name, to_string(layout), n);
          plan.push_back(
              {cpu_name, measures(*family), judged(*family), [=, this, family = *family] {
                 benchmark::RegisterBenchmark(
                     cpu_name.c_str(),
                     [this, cpu_name, family, k, layout, n](benchmark::State& s) {
                       cpu_case(s, cpu_name, family, *k, layout, n);
                     })
                     ->Unit(benchmark::kMillisecond)
                     ->UseRealTime()
                     ->Apply(counted);
               }});
        }
      }
    }
    for (const RecordKernel* k :
         submission_bound ? std::vector<const RecordKernel*>{} : options_.record_kernels) {
      const std::string record_name = case_name(kGpu, k->name, "record", n);
      plan.push_back({record_name, "", {ceiling(kGpu, Layout::packed, n, 3)}, [=, this] {
                        benchmark::RegisterBenchmark(
                            record_name.c_str(),
                            [this, record_name, k, n](benchmark::State& s) {
                              record_case(s, record_name, *k, n);
                            })
                            ->UseManualTime()
                            ->Unit(benchmark::kMillisecond)
                            ->Apply(counted);
                        registered_records_.emplace_back(k, n);
                      }});
      // A fractal's work depends on each pixel, and the compute-only build would iterate its
      // invocation's first pixel for all of them: no arithmetic bound for it.
      if (!options_.rooflines || k->group == std::string_view("fractal")) continue;
      const std::string compute_name = case_name(kGpuComputeOnly, k->name, "record", n);
      plan.push_back({compute_name, "", {}, [=, this] {
                        benchmark::RegisterBenchmark(
                            compute_name.c_str(),
                            [this, compute_name, k, n](benchmark::State& s) {
                              compute_only_case(s, compute_name, *k, n);
                            })
                            ->UseManualTime()
                            ->Unit(benchmark::kMillisecond);
                      }});
    }
  }
  // A resumed run: the cases its journal holds are done, but a copy kernel's case runs again
  // where a case still to run is judged by it, so that every fraction of copy stays a ratio
  // measured in one process.
  std::set<std::string> needed;
  for (const Planned& c : plan) {
    if (!finished.contains(c.name)) needed.insert(c.judged_by.begin(), c.judged_by.end());
  }
  for (const Planned& c : plan) {
    case_names_.push_back(c.name);
    if (finished.contains(c.name) && !needed.contains(c.ceiling)) continue;
    c.add();
    ++cases_;
  }
}

}  // namespace rotbench
