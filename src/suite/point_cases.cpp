// The point kernels' cases: the device families (gpu, gpu_submit, gpu_plain) and the CPU
// families beside them (cpu_glm, cpu_simd, cpu_copy, cpu_gather), each checked against the
// oracle on its first run, then timed or counted.
#include <algorithm>
#include <bit>
#include <cstring>
#include <functional>
#include <thread>

#include "kernels/batch.hpp"
#include "kernels/gather_copy.hpp"
#include "suite/cached.hpp"
#include "suite/dump.hpp"
#include "suite/families.hpp"
#include "suite/measure.hpp"

namespace rotbench {
namespace {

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

}  // namespace

KernelRun& Suite::kernel_run(const std::string& family, const PointKernel& kernel, Layout layout,
                             std::size_t n) {
  auto& slot = runs_[{family, kernel.name, layout, n}];
  if (slot) return *slot;
  make_room_for_run(kernel, layout, n);
  RunOptions run_options = options_.injection.run_options(kernel, options_.run);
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
  run->set_params(options_.injection.params(kernel, in.transform));
  auto& fresh = runs_[{family, kernel.name, layout, n}];
  fresh = std::move(run);
  return *fresh;
}

Suite::CheckedRun Suite::checked_run(const std::string& family, const PointKernel& kernel,
                                     Layout layout, std::size_t n) {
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
  ErrorStats e =
      measure_output(layout, kernel.dim, in.points, kernel.oracle_transform(in.transform), out);
  e.past_end = run.floats_written_past_end();
  if (options_.dump && family != kGpuSubmit) {  // a floor computes nothing to dump
    dump_point_case(*options_.dump, case_name(family, kernel.name, to_string(layout), n), kernel,
                    layout, in.points, kernel.oracle_transform(in.transform),
                    options_.injection.params(kernel, in.transform), out);
  }
  return {run, errors_.emplace(key, e).first->second, true};
}

std::vector<Layout> Suite::case_layouts(const PointKernel& kernel) const {
  std::vector<Layout> out;
  for (Layout layout : layouts_for(kernel.dim)) {
    if (options_.layouts.empty() || std::find(options_.layouts.begin(), options_.layouts.end(),
                                              layout) != options_.layouts.end()) {
      out.push_back(layout);
    }
  }
  return out;
}

// fraction_of_copy: this repetition's bytes/s over the latest repetition of the same family's copy
// kernel (same layout, points, dim); fraction_of_cpu_copy: over the cpu_copy pass. Absent until
// that ceiling has run (the first repetitions of an interleaved run). bench/compare.py pairs
// repetitions itself; these counters put the same ratio in every JSON entry.
void Suite::set_ceiling_fractions(benchmark::State& state, const std::string& family,
                                  const PointKernel& kernel, Layout layout, StorageFormat format,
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

void Suite::gpu_case(benchmark::State& state, const std::string& name, const std::string& family,
                     const PointKernel& kernel, Layout layout, std::size_t n) {
  started(name);
  guard_device_case(state, name, [&] {
    enter_point_count(n);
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
    if (const std::string why = check_declared_bound(kernel, options_.run.storage, errors);
        !floor && !why.empty()) {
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
                     const PointKernel& kernel, Layout layout, std::size_t n) {
  started(name);
  release_all_but(n);
  Inputs& in = inputs(kernel.dim, n);
  const PointParams params = options_.injection.params(kernel, in.transform);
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

}  // namespace rotbench
