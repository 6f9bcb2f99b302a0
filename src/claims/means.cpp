// The lecture's "Not Covered": Lie groups are "*very* useful for taking averages of rotations".
// For seeded clusters at spreads of 1 to 90 degrees (plain, weighted, and with q and -q mixed):
// each mean on the device against its float64 oracle, the chordal mean's derived bound, the
// Karcher iterations, how far the two means lie apart, and what the naive average gets wrong.
// Then every reduction build's throughput against the copy kernel over the same bytes, in
// interleaved rounds so that a slow moment of the machine slows every build alike.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <numbers>
#include <vector>

#include "accuracy/inputs.hpp"
#include "catalogue/catalogue.hpp"
#include "claims/claims.hpp"
#include "common/error.hpp"
#include "kernels/kernel.hpp"
#include "means/means.hpp"
#include "means/reductions.hpp"
#include "runner/kernel_run.hpp"

namespace rotbench::claims {

namespace {

constexpr double kDegree = std::numbers::pi / 180;
constexpr double kTolerance = 1e-6;
constexpr int kMaxIterations = 50;

nlohmann::json finite_or_null(double v) {
  return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr);
}

double seconds_of(const Timing& t) { return t.device_seconds.value_or(t.host_seconds); }

struct Spread {
  double median = 0, min = 0, max = 0;
};

Spread spread_of(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return {v[v.size() / 2], v.front(), v.back()};
}

// A mean on the device with one build over `set`, against the float64 mean `oracle`.
means::DeviceMean device_mean(const vk::Context& context, const ReductionKernel& k,
                              const means::RotationSet& set) {
  means::ReductionRun run(context, k, set.rotations.size(), set.weighted());
  run.set_rotations(set.rotations);
  if (set.weighted()) run.set_weights(set.weights);
  return k.mean == "chordal" ? means::chordal_mean(run, set, context.info().rounding_rte_f32)
                             : means::karcher_mean(run, set, kTolerance, kMaxIterations);
}

nlohmann::json accuracy(const vk::Context& context, const Options& options) {
  const std::size_t n = options.quick ? 4096 : 65536;
  const ReductionKernel& chordal = *means::default_reduction("chordal");
  const ReductionKernel& karcher = *means::default_reduction("karcher");
  nlohmann::json sets = nlohmann::json::array();
  struct Kind {
    bool weighted, antipodal;
  };
  for (double spread : {1.0, 10.0, 30.0, 60.0, 90.0}) {
    for (const Kind kind : {Kind{false, false}, Kind{true, false}, Kind{false, true}}) {
      const means::RotationSet set =
          means::clustered_set({n, spread * kDegree, kind.weighted, kind.antipodal, options.seed});
      const glm::dquat chordal_f64 = means::chordal_mean_f64(set);
      const means::KarcherOracle karcher_f64 = means::karcher_mean_f64(set);
      const means::DeviceMean c = device_mean(context, chordal, set);
      const means::DeviceMean k = device_mean(context, karcher, set);
      sets.push_back(
          {{"spread_deg", spread},
           {"weighted", kind.weighted},
           {"antipodal", kind.antipodal},
           {"chordal",
            {{"kernel", chordal.name},
             {"error_rad", catalogue::rotation_distance(c.mean, chordal_f64)},
             {"error_bound_rad", finite_or_null(c.error_bound_rad)}}},
           {"karcher",
            {{"kernel", karcher.name},
             {"error_rad", catalogue::rotation_distance(k.mean, karcher_f64.mean)},
             {"iterations", k.iterations},
             {"converged", k.converged},
             {"oracle_iterations", karcher_f64.iterations}}},
           {"chordal_to_karcher_rad", catalogue::rotation_distance(chordal_f64, karcher_f64.mean)},
           {"device_chordal_to_karcher_rad", catalogue::rotation_distance(c.mean, k.mean)},
           {"naive_error_rad",
            catalogue::rotation_distance(means::naive_mean(set), karcher_f64.mean)}});
    }
  }
  return {{"rotations", n},
          {"tolerance_rad", kTolerance},
          {"max_iterations", kMaxIterations},
          {"sets", sets}};
}

// Each build at each count, and the copy kernel over packed points moving the same bytes (16 per
// rotation read; 12 read and 12 written per point), each timed `repetitions` times after a
// warm-up run, round by round. A Karcher build is timed as one step, at the set's centre.
nlohmann::json throughput(const vk::Context& context, const Options& options) {
  const std::vector<std::size_t> counts =
      options.quick ? std::vector<std::size_t>{1024, 16384, 65536}
                    : std::vector<std::size_t>{1024, 16384, 262144, 4194304, 16777216};
  const int repetitions = options.quick ? 3 : 7;
  nlohmann::json rows = nlohmann::json::array();
  nlohmann::json skipped = nlohmann::json::array();
  std::vector<const ReductionKernel*> builds;
  for (const ReductionKernel& k : means::reduction_kernels()) {
    if (const auto why = means::missing_feature(context.info(), k)) {
      skipped.push_back({{"kernel", k.name}, {"reason", *why}});
    } else {
      builds.push_back(&k);
    }
  }
  const PointKernel& copy = *find_kernel("copy");
  for (std::size_t n : counts) {
    const means::RotationSet set =
        means::clustered_set({n, 30 * kDegree, false, false, options.seed});
    const glm::dquat centre = means::cluster_centre(options.seed);
    const glm::dquat chordal_f64 = means::chordal_mean_f64(set);
    const glm::dquat karcher_f64 = means::karcher_mean_f64(set).mean;
    const std::size_t copy_points = std::max<std::size_t>(1, n * 16 / 24);
    KernelRun copy_run(context, copy, Layout::packed, copy_points);
    copy_run.set_points(random_points(copy_points, 3, options.seed));
    copy_run.set_params({});
    copy_run.poison_output();
    copy_run.run();
    const std::vector<float> copied = copy_run.output();
    if (std::any_of(copied.begin(), copied.end(), [](float v) { return std::isnan(v); })) {
      throw Error(ExitCode::failure, "the copy kernel left output unwritten");
    }
    std::vector<std::unique_ptr<means::ReductionRun>> runs;
    std::vector<double> errors;
    for (const ReductionKernel* k : builds) {
      // The checked mean first: every pass's partials poisoned and found written.
      const means::DeviceMean m = device_mean(context, *k, set);
      errors.push_back(
          catalogue::rotation_distance(m.mean, k->mean == "chordal" ? chordal_f64 : karcher_f64));
      auto run = std::make_unique<means::ReductionRun>(context, *k, n, false);
      run->set_rotations(set.rotations);
      run->set_mu(glm::vec4(static_cast<float>(centre.x), static_cast<float>(centre.y),
                            static_cast<float>(centre.z), static_cast<float>(centre.w)));
      run->run();  // warm-up
      runs.push_back(std::move(run));
    }
    std::vector<std::vector<double>> seconds(builds.size());
    std::vector<double> copy_seconds;
    for (int r = 0; r < repetitions; ++r) {
      copy_seconds.push_back(seconds_of(copy_run.run()));
      for (std::size_t b = 0; b < builds.size(); ++b)
        seconds[b].push_back(seconds_of(runs[b]->run()));
    }
    // The host's part of a pass: the partials read back and added in double, the median of
    // `repetitions`.
    std::vector<double> host_sum_seconds;
    for (const auto& run : runs) {
      std::vector<double> t;
      for (int r = 0; r < repetitions; ++r) {
        const auto start = std::chrono::steady_clock::now();
        static_cast<void>(run->sum());
        t.push_back(
            std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count());
      }
      host_sum_seconds.push_back(spread_of(t).median);
    }
    const Spread c = spread_of(copy_seconds);
    const double copy_bps = static_cast<double>(copy_points * 24) / c.median;
    for (std::size_t b = 0; b < builds.size(); ++b) {
      const ReductionKernel& k = *builds[b];
      const Spread s = spread_of(seconds[b]);
      const auto bytes = static_cast<double>(runs[b]->bytes_read());
      rows.push_back({{"kernel", k.name},
                      {"mean", k.mean},
                      {"workgroup_sum", to_string(k.workgroup_sum)},
                      {"accumulator", to_string(k.accumulator)},
                      {"rotations", n},
                      {"bytes_read", bytes},
                      {"seconds_median", s.median},
                      {"seconds_min", s.min},
                      {"seconds_max", s.max},
                      {"rotations_per_second", static_cast<double>(n) / s.median},
                      {"workgroups", runs[b]->workgroups()},
                      {"host_sum_seconds", host_sum_seconds[b]},
                      {"copy_seconds_median", c.median},
                      {"copy_points", copy_points},
                      {"fraction_of_copy", bytes / s.median / copy_bps},
                      {"error_rad", errors[b]}});
    }
  }
  return {
      {"repetitions", repetitions}, {"rotations", counts}, {"rows", rows}, {"skipped", skipped}};
}

}  // namespace

nlohmann::json rotation_means(const vk::Context& context, const Options& options) {
  nlohmann::json j = accuracy(context, options);
  j["throughput"] = throughput(context, options);
  return j;
}

}  // namespace rotbench::claims
