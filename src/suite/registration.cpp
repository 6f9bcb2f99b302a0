// Which cases a run has, in the order they run, and their registration with Google Benchmark.
#include <set>

#include "kernels/gather_copy.hpp"
#include "suite/context.hpp"
#include "suite/families.hpp"
#include "suite/instruction_count.hpp"
#include "suite/suite.hpp"

namespace rotbench {
namespace {

// A count run counts each case's work once: one iteration (and one repetition,
// bench/cli/plan.cpp).
void counted(benchmark::internal::Benchmark* b) {
  if (counting_instructions()) b->Iterations(1);
}

// A case's ceilings (set_ceiling_fractions): its family's copy case and cpu_copy's, of its
// layout, points and dim; a record case's is the gpu copy on packed points.
std::string ceiling(const std::string& family, Layout layout, std::size_t n, int dim) {
  return family + "/" + std::string(to_string(layout)) + "/" + std::to_string(n) + "/" +
         std::to_string(dim);
}

// A point case's ceilings: a copy kernel's case measures one, any other is judged by its
// family's and cpu_copy's.
std::pair<std::string, std::vector<std::string>> point_ceilings(const std::string& family,
                                                                const PointKernel& k, Layout layout,
                                                                std::size_t n) {
  if (k.is_copy()) return {ceiling(family, layout, n, k.dim), {}};
  return {"", {ceiling(family, layout, n, k.dim), ceiling(kCpuCopy, layout, n, k.dim)}};
}

}  // namespace

// A case of the run, planned before any is registered.
struct Suite::PlannedCase {
  std::string name;
  std::string ceiling;                 // a copy kernel's case: the ceiling it measures
  std::vector<std::string> judged_by;  // the ceilings of the others
  std::function<void()> add;
};

// A device family's case of a point kernel: gpu (the run's build), gpu_submit or gpu_plain.
void Suite::plan_device_case(std::vector<PlannedCase>& plan, const std::string& family,
                             const PointKernel* k, Layout layout, std::size_t n) {
  const bool submission_bound = n == options_.submission_points;
  const std::string name = case_name(family, k->name, to_string(layout), n);
  const auto [measures, judged] = point_ceilings(family, *k, layout, n);
  plan.push_back({name, measures, judged, [=, this] {
                    auto* b = benchmark::RegisterBenchmark(
                                  name.c_str(),
                                  [this, name, family, k, layout, n](benchmark::State& s) {
                                    gpu_case(s, name, family, *k, layout, n);
                                  })
                                  ->UseManualTime()
                                  ->Unit(benchmark::kMillisecond)
                                  ->Apply(counted);
                    // Their device time is about a third of their submit-to-fence time: a third
                    // of the quick suite's minimum keeps their wall time that of the other cases.
                    if (submission_bound && !counting_instructions()) b->MinTime(0.015);
                    registered_points_.emplace_back(family, k, layout, n);
                  }});
}

// The CPU families run where their layout is natural, for a kernel with a CPU reference: the
// reference loop on packed points, the vectorised loop on soa; the copy passes over the bytes of
// every layout (the gather/scatter one where the CPU has AVX-512).
void Suite::plan_cpu_cases(std::vector<PlannedCase>& plan, const PointKernel* k, Layout layout,
                           std::size_t n) {
  const Layout packed = k->dim == 3 ? Layout::packed : Layout::padded;
  const bool reference = k->batch != nullptr;  // a declared kernel has none
  const std::vector<std::pair<const std::string*, bool>> cpu_families{
      {&kCpuGlm, reference && layout == packed},
      {&kCpuSimd, reference && layout == Layout::soa},
      {&kCpuCopy, k->is_copy()},
      {&kCpuGather, k->is_copy() && gather_copy_supported()}};
  for (const auto& [family_of, wanted] : cpu_families) {
    if (!wanted) continue;
    const std::string& family = *family_of;
    const std::string name = case_name(family, k->name, to_string(layout), n);
    const auto [measures, judged] = point_ceilings(family, *k, layout, n);
    plan.push_back({name, measures, judged, [=, this] {
                      benchmark::RegisterBenchmark(
                          name.c_str(),
                          [this, name, family, k, layout, n](benchmark::State& s) {
                            cpu_case(s, name, family, *k, layout, n);
                          })
                          ->Unit(benchmark::kMillisecond)
                          ->UseRealTime()
                          ->Apply(counted);
                    }});
  }
}

void Suite::plan_point_cases(std::vector<PlannedCase>& plan, std::size_t n) {
  const bool submission_bound = n == options_.submission_points;
  for (const PointKernel* k : options_.kernels) {
    if (submission_bound && !k->is_copy()) continue;
    for (Layout layout : case_layouts(*k)) {
      plan_device_case(plan, kGpu, k, layout, n);
      if (k->is_copy() && (submission_bound || n <= kSubmissionBoundPoints)) {
        plan_device_case(plan, kGpuSubmit, k, layout, n);
      }
      if (options_.plain && !k->plain_shader.empty() && !submission_bound) {
        plan_device_case(plan, kGpuPlain, k, layout, n);
      }
      if (options_.cpu && !submission_bound) plan_cpu_cases(plan, k, layout, n);
    }
  }
}

void Suite::plan_record_cases(std::vector<PlannedCase>& plan, std::size_t n) {
  for (const RecordKernel* k : options_.record_kernels) {
    const std::string record_name = case_name(kGpu, k->name, "record", n);
    plan.push_back({record_name, "", {ceiling(kGpu, Layout::packed, n, 3)}, [=, this] {
                      benchmark::RegisterBenchmark(record_name.c_str(),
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
                      benchmark::RegisterBenchmark(compute_name.c_str(),
                                                   [this, compute_name, k, n](benchmark::State& s) {
                                                     compute_only_case(s, compute_name, *k, n);
                                                   })
                          ->UseManualTime()
                          ->Unit(benchmark::kMillisecond);
                    }});
  }
}

void Suite::register_benchmarks(const std::set<std::string>& finished) {
  add_context(context_.info(), options_);
  // Every case first, in the order they run; then those still to run are registered.
  std::vector<PlannedCase> plan;
  std::vector<std::size_t> point_counts = options_.points;
  if (options_.submission_points > 0) point_counts.push_back(options_.submission_points);
  for (std::size_t n : point_counts) {
    plan_point_cases(plan, n);
    if (n != options_.submission_points) plan_record_cases(plan, n);
  }
  // A resumed run: the cases its journal holds are done, but a copy kernel's case runs again
  // where a case still to run is judged by it, so that every fraction of copy stays a ratio
  // measured in one process.
  std::set<std::string> needed;
  for (const PlannedCase& c : plan) {
    if (!finished.contains(c.name)) needed.insert(c.judged_by.begin(), c.judged_by.end());
  }
  for (const PlannedCase& c : plan) {
    case_names_.push_back(c.name);
    if (finished.contains(c.name) && !needed.contains(c.ceiling)) continue;
    c.add();
    ++cases_;
  }
}

}  // namespace rotbench
