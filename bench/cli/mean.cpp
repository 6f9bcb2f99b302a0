#include "cli/mean.hpp"

#include <cmath>
#include <cstdio>
#include <numbers>
#include <optional>

#include <nlohmann/json.hpp>

#include "catalogue/catalogue.hpp"
#include "cli/arguments.hpp"
#include "cli/device.hpp"
#include "common/error.hpp"
#include "means/means.hpp"
#include "means/reductions.hpp"
#include "report/npy.hpp"
#include "report/output.hpp"
#include "vk/drivers.hpp"

namespace rotbench {

namespace {

constexpr double kDegree = std::numbers::pi / 180;

double parse_tolerance(const std::string& text) {
  char* end = nullptr;
  const double t = std::strtod(text.c_str(), &end);
  if (end == text.c_str() || *end != '\0' || !std::isfinite(t) || t <= 0) {
    throw Error(ExitCode::usage,
                "--tolerance must be a positive finite angle in radians, not '" + text + "'");
  }
  return t;
}

std::size_t parse_count(const std::string& text) {
  if (text == "0") throw Error(ExitCode::usage, "--count must be at least 1");
  return parse_points(text);
}

means::RotationSet read_set(const MeanFlags& f) {
  means::RotationSet set;
  const NpyArray q = read_npy(f.rotations);
  if (q.shape.size() != 2 || q.shape[1] != 4) {
    throw Error(ExitCode::usage, "'" + f.rotations + "': shape must be (N, 4), rows x y z w");
  }
  for (std::size_t i = 0; i < q.shape[0]; ++i) {
    set.rotations.emplace_back(q.values[4 * i], q.values[4 * i + 1], q.values[4 * i + 2],
                               q.values[4 * i + 3]);
  }
  if (!f.weights.empty()) {
    const NpyArray w = read_npy(f.weights);
    if (w.shape.size() != 1)
      throw Error(ExitCode::usage, "'" + f.weights + "': shape must be (N,)");
    for (double v : w.values) set.weights.push_back(static_cast<float>(v));
  }
  return set;
}

// The mean's build with the workgroup sum and accumulator asked for, each the default build's
// where not given.
const ReductionKernel& build_of(std::string_view mean, const MeanFlags& f) {
  const ReductionKernel& d = *means::default_reduction(mean);
  const std::string sum =
      f.workgroup_sum.empty() ? std::string(to_string(d.workgroup_sum)) : f.workgroup_sum;
  const std::string acc =
      f.accumulator.empty() ? std::string(to_string(d.accumulator)) : f.accumulator;
  for (const ReductionKernel& k : means::reduction_kernels()) {
    if (k.mean == mean && to_string(k.workgroup_sum) == sum && to_string(k.accumulator) == acc) {
      return k;
    }
  }
  throw Error(ExitCode::usage, "no " + std::string(mean) + " build sums by " + sum + " in " + acc);
}

nlohmann::json quat_json(const glm::dquat& q) { return {q.x, q.y, q.z, q.w}; }

// JSON has no infinity: an unbounded error is null.
nlohmann::json finite_or_null(double v) {
  return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr);
}

}  // namespace

CLI::App* add_mean(CLI::App& app, MeanFlags& f) {
  CLI::App* mean = app.add_subcommand(
      "mean", "the mean of many rotations on a device, chordal and Karcher, beside float64");
  auto* rotations =
      mean->add_option("--rotations", f.rotations, "a .npy of shape (N, 4): rows x y z w");
  mean->add_option("--weights", f.weights, "a .npy of shape (N,): a weight >= 0 per rotation")
      ->needs(rotations);
  auto* count = mean->add_option("--count", f.count, "a seeded cluster of N rotations instead")
                    ->excludes(rotations);
  mean->add_option("--spread", f.spread_deg,
                   "the cluster's rotations lie within this angle of its centre, in degrees")
      ->check(CLI::Range(0.0, 180.0))
      ->needs(count);
  mean->add_flag("--weighted", f.weighted, "the cluster's weights uniform in [0.25, 1.75)")
      ->needs(count);
  mean->add_flag("--antipodal", f.antipodal, "every other rotation of the cluster stored as -q")
      ->needs(count);
  mean->add_option("--seed", f.seed)->needs(count);
  mean->add_option("--method", f.method)->check(CLI::IsMember({"chordal", "karcher", "both"}));
  mean->add_option("--workgroup-sum", f.workgroup_sum,
                   "how a workgroup adds its sums (default: the default build's, per_subgroup)")
      ->check(CLI::IsMember({"subgroup", "shared", "per_subgroup"}));
  mean->add_option("--accumulator", f.accumulator, "float or double accumulators (default f32)")
      ->check(CLI::IsMember({"f32", "f64"}));
  mean->add_option("--tolerance", f.tolerance,
                   "the Karcher mean stops when its step is below this, in radians (1e-6)");
  mean->add_option("--max-iterations", f.max_iterations)->check(CLI::Range(1, 10000));
  mean->add_option("--device", f.device, "device index or name/driver substring");
  mean->add_flag("--validation", f.validation, "enable the Khronos validation layer");
  mean->add_option("--json", f.json, "write the means and their errors here");
  return mean;
}

int mean_command(const MeanFlags& f, const std::vector<std::string>& argv) {
  // Everything the command line can get wrong is refused before the device starts.
  if (f.rotations.empty() && f.count.empty()) {
    throw Error(ExitCode::usage, "mean needs --rotations Q.npy or --count N");
  }
  const double tolerance = parse_tolerance(f.tolerance);
  const std::size_t count = f.count.empty() ? 0 : parse_count(f.count);
  std::optional<means::RotationSet> given;
  if (!f.rotations.empty()) {
    given = read_set(f);
    means::check_set(*given);
  }
  const bool weighted = given ? given->weighted() : f.weighted;
  std::vector<const ReductionKernel*> builds;
  for (std::string_view m : {"chordal", "karcher"}) {
    if (f.method == m || f.method == "both") builds.push_back(&build_of(m, f));
  }
  std::optional<OutputTarget> json;
  if (!f.json.empty()) json = output_target(f.json, "--json");
  const OutputLock lock =
      json && !json->stream ? OutputLock(json->path, "mean --json '" + f.json + "'") : OutputLock();
  if (json && json->fd == 1) route_stdout_to_stderr();

  const vk::Context context({device_in_this_process(f.device, argv), f.validation});
  const std::size_t n = given ? given->rotations.size() : count;
  for (const ReductionKernel* k : builds) means::check_run(context, *k, n, weighted);
  means::check_host_memory(n, weighted);
  const means::RotationSet set =
      given ? *given
            : means::clustered_set({n, f.spread_deg * kDegree, f.weighted, f.antipodal, f.seed});
  std::printf("rotbench: device %s (%s), %zu rotations%s\n", context.info().name.c_str(),
              context.info().driver_info.c_str(), n, weighted ? ", weighted" : "");

  nlohmann::json out;
  out["device"] = {{"name", context.info().name},
                   {"driver_info", context.info().driver_info},
                   {"driver_package", vk::driver_package(context.info())}};
  out["rotations"] = n;
  out["weighted"] = weighted;
  out["methods"] = nlohmann::json::array();
  std::optional<glm::dquat> chordal, karcher;
  for (const ReductionKernel* k : builds) {
    means::ReductionRun run(context, *k, n, weighted);
    run.set_rotations(set.rotations);
    if (weighted) run.set_weights(set.weights);
    nlohmann::json j{{"method", k->mean}, {"kernel", k->name}};
    means::DeviceMean m;
    glm::dquat oracle;
    if (k->mean == "chordal") {
      m = means::chordal_mean(run, set, context.info().rounding_rte_f32);
      oracle = means::chordal_mean_f64(set);
      chordal = m.mean;
    } else {
      m = means::karcher_mean(run, set, tolerance, f.max_iterations);
      const means::KarcherOracle o = means::karcher_mean_f64(set);
      oracle = o.mean;
      j["oracle_iterations"] = o.iterations;
      j["last_step_rad"] = m.last_step_rad;
      karcher = m.mean;
    }
    const double error = catalogue::rotation_distance(m.mean, oracle);
    j["mean"] = quat_json(m.mean);
    j["oracle_mean"] = quat_json(oracle);
    j["error_rad"] = error;
    j["error_bound_rad"] = finite_or_null(m.error_bound_rad);
    j["iterations"] = m.iterations;
    j["converged"] = m.converged;
    j["device_seconds"] = m.device_seconds;
    std::printf("%-8s %-26s mean (%.9f, %.9f, %.9f, %.9f)  error %.3g rad",
                std::string(k->mean).c_str(), std::string(k->name).c_str(), m.mean.x, m.mean.y,
                m.mean.z, m.mean.w, error);
    if (std::isfinite(m.error_bound_rad)) std::printf(" (bound %.3g)", m.error_bound_rad);
    if (k->mean == "karcher") {
      std::printf(", %d iterations%s", m.iterations, m.converged ? "" : " (not converged)");
    }
    std::printf("\n");
    out["methods"].push_back(j);
    if (k->mean == "karcher" && !m.converged) {
      std::fprintf(stderr,
                   "rotbench: the Karcher mean did not converge to %g rad in %d iterations\n",
                   tolerance, f.max_iterations);
    }
  }
  if (chordal && karcher) {
    out["chordal_to_karcher_rad"] = catalogue::rotation_distance(*chordal, *karcher);
    std::printf("chordal to Karcher: %.3g rad\n", out["chordal_to_karcher_rad"].get<double>());
  }
  if (json) write_output(*json, out.dump(2) + "\n");
  if (context.validation() && context.validation_messages() > 0) {
    throw Error(ExitCode::failure,
                std::to_string(context.validation_messages()) + " validation messages");
  }
  return 0;
}

}  // namespace rotbench
