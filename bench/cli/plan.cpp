#include "cli/plan.hpp"

#include <algorithm>

#include "suite/instruction_count.hpp"

namespace rotbench {
namespace {

// The suite's cases: the kernels, layouts and point counts, and the families beside them.
SuiteOptions suite_options(const RunRequest& r) {
  SuiteOptions o;
  o.context.validation = r.validation;
  o.kernels = r.kernels;
  o.record_kernels = r.record_kernels;
  o.layouts = r.layouts;
  if (r.quick) {
    o.points = {1U << 20};
    o.submission_points = 1U << 10;
  } else if (r.sweep) {
    for (std::size_t n = 1U << 12; n <= (1U << 26); n *= 4) o.points.push_back(n);
  } else {
    o.points = r.points;
  }
  o.cpu = r.cpu;
  o.rooflines = r.rooflines;
  o.plain = r.plain;
  o.run.memory = r.memory;
  o.run.variant = {r.workgroup_size, r.points_per_invocation};
  o.run.addressing = r.addressing;
  o.run.storage = r.storage;
  o.run.runs_per_submit = r.runs_per_submit;
  o.run.fence_timeout = std::chrono::milliseconds(r.fence_timeout_ms);
  o.seed = r.seed;
  o.rotation = r.rotation;
  o.angle = r.angle;
  o.dump = r.dump;
  o.injection = r.injection;
  return o;
}

// Google Benchmark's arguments: the repetitions, the quick suite's interleaving and minimum time,
// then the --benchmark_* flags given, which take precedence.
std::vector<std::string> benchmark_args(const RunRequest& r) {
  // A count is exact: one repetition of one iteration (suite/registration.cpp).
  const int repetitions = counting_instructions()           ? 1
                          : r.quick && !r.repetitions_given ? 10
                                                            : r.repetitions;
  std::vector<std::string> args{"rotbench",
                                "--benchmark_repetitions=" + std::to_string(repetitions)};
  if (r.quick && !counting_instructions()) {
    args.emplace_back("--benchmark_enable_random_interleaving=true");
  }
  // Google Benchmark times each iteration as one run, so with K runs per submission a case's
  // wall time is K times the time it counts: shorten its minimum (0.5 s, 0.05 s quick) to match.
  const bool min_time_given =
      std::any_of(r.passthrough.begin(), r.passthrough.end(),
                  [](const std::string& a) { return a.starts_with("--benchmark_min_time"); });
  if (!min_time_given && !counting_instructions() && (r.quick || r.runs_per_submit > 1)) {
    const double min_time = (r.quick ? 0.05 : 0.5) / r.runs_per_submit;
    args.push_back("--benchmark_min_time=" + std::to_string(min_time));
  }
  args.insert(args.end(), r.passthrough.begin(), r.passthrough.end());
  return args;
}

}  // namespace

RunPlan plan_run(RunRequest request) {
  RunPlan plan;
  plan.suite = suite_options(request);
  plan.benchmark_args = benchmark_args(request);
  plan.request = std::move(request);
  return plan;
}

}  // namespace rotbench
