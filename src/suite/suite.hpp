// The benchmark suite on Google Benchmark: from the kernel table it registers, for one device,
// every kernel x layout x point count on the device, and the same work on native CPU references
// in the same process, so every report has its ceilings measured beside it
// (docs/benchmark-json.md lists the names and counters). One job per unit: registration.cpp
// plans and registers the cases, point_cases.cpp and record_cases.cpp run them, inputs.cpp makes
// their inputs, memory.cpp keeps them within the machine, measure.hpp and counters.cpp time,
// count and report them, counting.cpp sets up a count run, context.cpp fills the JSON context.
#pragma once

#include <cstdint>
#include <filesystem>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <tuple>
#include <vector>

#include <benchmark/benchmark.h>

#include "accuracy/error_stats.hpp"
#include "runner/kernel_run.hpp"
#include "runner/record_run.hpp"
#include "suite/injection.hpp"
#include "vk/context.hpp"

namespace rotbench {

struct SuiteOptions {
  vk::ContextOptions context;
  std::vector<const PointKernel*> kernels;          // in table order
  std::vector<const RecordKernel*> record_kernels;  // the catalogue, in table order
  std::vector<Layout> layouts;                      // empty: every layout each kernel has
  std::vector<std::size_t> points;
  // When not 0, the copy kernels also run at this point count, where a run costs what its
  // submission costs, so that the host's part of a run is measured too (the quick suite: 2^10).
  std::size_t submission_points = 0;
  bool cpu = true;  // register the cpu_glm, cpu_simd and cpu_copy families
  // Also time each catalogue kernel's compute-only build (family gpu_compute): the arithmetic
  // bound of its roofline.
  bool rooflines = false;
  // Also run each point kernel's plain shader where it has one (family gpu_plain: descriptors,
  // 256 invocations x 4 points), beside the kernel's own build in the same process.
  bool plain = false;
  RunOptions run;
  std::uint64_t seed = 1;
  // The rotation of the 3D cases and the angle of the 2D ones; seeded random when absent (and
  // the translation of the translating kernels always).
  std::optional<glm::dquat> rotation;
  std::optional<double> angle;
  std::optional<std::filesystem::path> dump;  // write each case's arrays as .npy here
  Injection injection;  // the regression gate's test hooks: none in an ordinary run
};

class Suite {
 public:
  explicit Suite(SuiteOptions options);
  ~Suite();

  const vk::DeviceInfo& device() const { return context_.info(); }
  // Registers the cases, but those in `finished` (a resumed run's journal), and adds the device
  // and build facts to the JSON context.
  void register_benchmarks(const std::set<std::string>& finished = {});
  // The cases registered to run.
  std::size_t cases() const { return cases_; }
  // Every case of the run, in the order they run, those in `finished` too.
  const std::vector<std::string>& case_names() const { return case_names_; }
  // Called with a case's name when it first starts (a progress line).
  void on_case_start(std::function<void(const std::string&)> f) { case_started_ = std::move(f); }
  // Cases that failed (their benchmark was skipped with the error), with the reason.
  const std::vector<std::string>& failures() const { return failures_; }
  // Cases the device cannot run (a feature it lacks), with the reason: skipped, not failed.
  const std::vector<std::string>& unsupported() const { return unsupported_; }

 private:
  struct Inputs;
  struct RecordCase;
  RecordCase& record_setup(const RecordKernel& kernel, std::size_t n);
  Inputs& inputs(int dim, std::size_t n);
  // A device family's run of a point kernel: gpu (the run's build), gpu_plain or gpu_submit.
  KernelRun& kernel_run(const std::string& family, const PointKernel& kernel, Layout layout,
                        std::size_t n);
  // A point case's run and the errors of its first, checked run; fresh: checked by this call.
  struct CheckedRun {
    KernelRun& run;
    const ErrorStats& errors;
    bool fresh;
  };
  CheckedRun checked_run(const std::string& family, const PointKernel& kernel, Layout layout,
                         std::size_t n);
  // The layouts a kernel's cases run in: those it has, filtered by options_.layouts.
  std::vector<Layout> case_layouts(const PointKernel& kernel) const;
  void prepare_counts(std::size_t n);
  void enter_point_count(std::size_t n);
  void gpu_case(benchmark::State& state, const std::string& name, const std::string& family,
                const PointKernel& kernel, Layout layout, std::size_t n);
  void cpu_case(benchmark::State& state, const std::string& name, const std::string& family,
                const PointKernel& kernel, Layout layout, std::size_t n);
  // The memory policy (suite/memory.cpp): the point counts refused up front, the cases released
  // when the run moves to another point count, and the cache emptied before it outgrows its
  // budget.
  void check_memory() const;
  void release_all_but(std::size_t n);
  void make_room_for_run(const PointKernel& kernel, Layout layout, std::size_t n);
  void make_room_for_records(const RecordKernel& kernel, std::size_t elements);
  // The run's cases in order (suite/registration.cpp).
  struct PlannedCase;
  void plan_point_cases(std::vector<PlannedCase>& plan, std::size_t n);
  void plan_device_case(std::vector<PlannedCase>& plan, const std::string& family,
                        const PointKernel* k, Layout layout, std::size_t n);
  void plan_cpu_cases(std::vector<PlannedCase>& plan, const PointKernel* k, Layout layout,
                      std::size_t n);
  void plan_record_cases(std::vector<PlannedCase>& plan, std::size_t n);
  void started(const std::string& name);
  void set_ceiling_fractions(benchmark::State& state, const std::string& family,
                             const PointKernel& kernel, Layout layout, StorageFormat format,
                             std::size_t n, double seconds);
  void fail(benchmark::State& state, const std::string& name, const std::string& why);
  // A device case's body: a case that fails is skipped with its error, a fence timeout ends the
  // process.
  void guard_device_case(benchmark::State& state, const std::string& name,
                         const std::function<void()>& body);
  void record_case(benchmark::State& state, const std::string& name, const RecordKernel& kernel,
                   std::size_t n);
  void compute_only_case(benchmark::State& state, const std::string& name,
                         const RecordKernel& kernel, std::size_t n);

  SuiteOptions options_;
  vk::Context context_;
  std::map<std::pair<int, std::size_t>, std::unique_ptr<Inputs>> inputs_;
  std::map<std::tuple<std::string, std::string_view, Layout, std::size_t>,
           std::unique_ptr<KernelRun>>
      runs_;
  std::map<std::tuple<std::string, std::string_view, Layout, std::size_t>, ErrorStats> errors_;
  std::map<std::pair<std::string_view, std::size_t>, std::unique_ptr<RecordCase>> record_cases_;
  std::vector<std::string> failures_;
  std::vector<std::string> unsupported_;
  // Bytes/s of the latest copy-kernel repetition per (family, layout, points, dim).
  std::map<std::tuple<std::string, Layout, std::size_t, int>, double> ceilings_;
  std::size_t cases_ = 0;
  std::vector<std::string> case_names_;
  std::function<void(const std::string&)> case_started_;
  std::set<std::string> started_;
  // The device cases registered, for prepare_counts().
  std::vector<std::tuple<std::string, const PointKernel*, Layout, std::size_t>> registered_points_;
  std::vector<std::pair<const RecordKernel*, std::size_t>> registered_records_;
  std::size_t counted_points_ = 0;  // the point count prepare_counts() last set up
};

// Elements of a record kernel's case of n points: the per-point, conversion, map and
// interpolation kernels take one element per point; a chain element is K = 1000 steps and a
// fractal pixel up to 256 iterations, so they take n / 1024 and n / 64 (at least 1024); the
// others stop at 2^22 elements (their inputs and oracles are computed in double on the host).
std::size_t record_elements(const RecordKernel& kernel, std::size_t n);

}  // namespace rotbench
