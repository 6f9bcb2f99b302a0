// How a case is measured, shared by the suite's units (src/suite/*.cpp) only: the timed loop of
// a device case, the counted iteration of a --count-instructions process, and the counters each
// family's entries carry (docs/benchmark-json.md).
#pragma once

#include <algorithm>
#include <chrono>
#include <cmath>
#include <string>

#include <benchmark/benchmark.h>

#include "accuracy/error_stats.hpp"
#include "accuracy/record_errors.hpp"
#include "kernels/kernel.hpp"
#include "kernels/record_kernel.hpp"
#include "runner/submission.hpp"
#include "suite/instruction_count.hpp"

namespace rotbench {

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
inline constexpr double kCountedPoints = 1 << 16;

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

// A point kernel's counters: rates, sizes and its errors against the oracle.
void set_counters(benchmark::State& state, const PointKernel& kernel, Layout layout,
                  StorageFormat format, std::size_t n, const ErrorStats& e);

// Why a point case's checked run failed, or "" when it did not.
std::string check_errors(const ErrorStats& e);

// Why a declared kernel's case broke the bound its declaration states, or "" when it did not or
// states none. The built-ins' bounds are held by the tests (tests/test_kernels_gpu.cpp); a
// declared kernel's by its run, which is what a consumer's test runs.
std::string check_declared_bound(const PointKernel& kernel, StorageFormat format,
                                 const ErrorStats& e);

// A record kernel's counters: rates per element, its errors in its own unit, and a chain's
// drift; returns the bytes per element (for its fraction of copy).
double set_record_counters(benchmark::State& state, const RecordKernel& kernel,
                           std::size_t elements, double work, const RecordErrors& e);

// A compute-only build's counters: rates, and the bytes it moves (one record in and one value
// out per invocation).
void set_compute_only_counters(benchmark::State& state, const RecordKernel& kernel,
                               std::size_t elements, double work,
                               std::uint32_t points_per_invocation);

}  // namespace rotbench
