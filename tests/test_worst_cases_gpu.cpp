// The worst inputs found by bench/search/worst_case.cpp (results/inputs/worst-cases.json) as
// fixed cases: each reproduces its recorded error on the float CPU reference, which it was found
// on, and stays within its kernel's bound on every CPU Vulkan device, validation on. Each device's
// error at the input is printed beside the CPU's.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <map>
#include <string>
#include <string_view>

#include <nlohmann/json.hpp>

#include "accuracy/error_stats.hpp"
#include "accuracy/record_errors.hpp"
#include "catalogue/catalogue.hpp"
#include "gpu_test_devices.hpp"
#include "runner/kernel_run.hpp"
#include "runner/record_run.hpp"

namespace rotbench {
namespace {

// The search's worst cases on the CPU reference ("kernels"), or on the worst conformant driver
// ("worst_conformant_driver").
nlohmann::json worst_cases(const char* search = "kernels") {
  std::ifstream in(ROTBENCH_WORST_CASES);
  EXPECT_TRUE(in) << "cannot read " << ROTBENCH_WORST_CASES;
  return nlohmann::json::parse(in)[search];
}

std::string device_name(const vk::Context& context) {
  return context.info().name + " " + context.info().driver_info;
}

// The recorded error is the CPU's to the last bits printed, whatever the build type: the
// reference is compiled without contraction, and the oracle is double.
void expect_reproduced(double error, double recorded) {
  EXPECT_NEAR(error, recorded, 1e-9 * recorded);
}

Records one_record(const nlohmann::json& input) {
  Records r;
  r.count = 1;
  r.in0 = input["in0"].get<std::vector<double>>();
  if (input.contains("in1")) r.in1 = input["in1"].get<std::vector<double>>();
  if (input.contains("truth")) r.truth = input["truth"].get<std::vector<double>>();
  return r;
}

void check_record(const RecordKernel& k, const nlohmann::json& c) {
  const Records r = one_record(c["input"]);
  const RecordParams& p = k.default_params;
  const double cpu = element_error(k, p, r, reference_output(k, p, r), 0);
  expect_reproduced(cpu, c["error"].get<double>());
  for (std::uint32_t device : test::cpu_devices()) {
    vk::Context& context = test::context_for(device);
    if (missing_feature(context.info(), k)) continue;
    RecordRun run(context, k, 1);
    run.set_inputs(r);
    run.set_params(p);
    run.poison_output();
    run.run();
    const double gpu = element_error(k, p, r, run.output(), 0);
    std::printf("%-20s cpu %.4g  %s %.4g %s\n", std::string(k.name).c_str(), cpu,
                device_name(context).c_str(), gpu, std::string(k.error_unit).c_str());
    EXPECT_LE(gpu, k.error_bound) << context.info().driver_info;
    EXPECT_EQ(context.validation_messages(), 0U);
  }
}

void check_point(const PointKernel& k, const nlohmann::json& c) {
  const auto q = c["input"]["rotation_xyzw"].get<std::vector<double>>();
  const auto v = c["input"]["point"].get<std::vector<float>>();
  const Transform t{glm::dquat(q[3], q[0], q[1], q[2]), glm::dvec3(0)};
  const std::vector<glm::vec3> points{{v[0], v[1], v[2]}};
  const double cpu = reference_error(k, t.rotation, points[0]);
  expect_reproduced(cpu, c["error"].get<double>());
  for (std::uint32_t device : test::cpu_devices()) {
    vk::Context& context = test::context_for(device);
    for (Layout layout : layouts_for(k.dim)) {
      KernelRun run(context, k, layout, 1);
      run.set_points(points);
      run.set_params(k.encode(t));
      run.poison_output();
      run.run();
      const ErrorStats e = measure_output(layout, k.dim, points, t, run.output());
      std::printf("%-20s cpu %.4g  %s %s %.4g eps |v|\n", std::string(k.name).c_str(), cpu,
                  device_name(context).c_str(), std::string(to_string(layout)).c_str(),
                  e.max_err_eps);
      EXPECT_EQ(e.unwritten, 0U);
      EXPECT_LE(e.max_err_eps, k.error_bound_eps) << context.info().driver_info;
    }
    EXPECT_EQ(context.validation_messages(), 0U);
  }
}

TEST(WorstCases, ReproduceOnTheCpuAndStayWithinBoundOnEveryDevice) {
  const nlohmann::json cases = worst_cases();
  ASSERT_FALSE(cases.empty());
  ASSERT_FALSE(test::cpu_devices().empty()) << "no CPU Vulkan device: run scripts/setup.sh";
  for (const nlohmann::json& c : cases) {
    const std::string name = c["kernel"];
    SCOPED_TRACE(name);
    if (const PointKernel* k = find_kernel(name)) {
      check_point(*k, c);
    } else {
      const RecordKernel* rk = find_record_kernel(name);
      ASSERT_NE(rk, nullptr) << "no kernel " << name;
      check_record(*rk, c);
    }
  }
}

// The worst conformant driver's cases (math/rules_float.hpp) reproduce on its emulation, under
// their adversary's pattern, and stay within bound: the bounds' room for division and square
// root holds where that room is taken.
TEST(WorstCases, ReproduceOnTheWorstConformantDriverWithinBound) {
  const nlohmann::json cases = worst_cases("worst_conformant_driver");
  ASSERT_FALSE(cases.empty());
  for (const nlohmann::json& c : cases) {
    const std::string name = c["kernel"];
    SCOPED_TRACE(name);
    const RecordKernel* k = find_record_kernel(name);
    ASSERT_NE(k, nullptr) << "no catalogue kernel " << name;
    ASSERT_NE(k->rules_reference, nullptr);
    const Records r = one_record(c["input"]);
    const std::vector<double> out =
        rules_reference_output(*k, k->default_params, r, c["pattern"].get<std::uint64_t>());
    const double e = element_error(*k, k->default_params, r, out, 0);
    expect_reproduced(e, c["error"].get<double>());
    EXPECT_LE(e, k->error_bound);
  }
}

// The recorded bounds are the declarations' (a search run after the last bound change), every
// kernel with a rules_reference was searched on the worst conformant driver too, and a kernel
// states why its bound stands more than twice above the larger of its worst cases found exactly
// where it does (error_bound_gap, shown in docs/reference.md).
TEST(WorstCases, EachBoundMoreThanTwiceItsWorstExplainsTheGap) {
  const nlohmann::json cases = worst_cases();
  ASSERT_FALSE(cases.empty());
  std::map<std::string, double> on_driver;
  for (const nlohmann::json& c : worst_cases("worst_conformant_driver")) {
    EXPECT_EQ(c["error_bound"].get<double>(),
              find_record_kernel(c["kernel"].get<std::string>())->error_bound);
    on_driver[c["kernel"]] = c["error"].get<double>();
  }
  for (const nlohmann::json& c : cases) {
    const std::string name = c["kernel"];
    SCOPED_TRACE(name);
    double bound = 0;
    std::string_view gap;
    if (const PointKernel* k = find_kernel(name)) {
      bound = k->error_bound_eps;
      gap = k->error_bound_gap;
    } else {
      const RecordKernel* rk = find_record_kernel(name);
      ASSERT_NE(rk, nullptr) << "no kernel " << name;
      bound = rk->error_bound;
      gap = rk->error_bound_gap;
      EXPECT_EQ(on_driver.contains(name), rk->rules_reference != nullptr)
          << "search again: the kernels with a worst conformant driver changed";
    }
    EXPECT_EQ(c["error_bound"].get<double>(), bound) << "search again: the bound changed";
    const double worst = std::max(c["error"].get<double>(), on_driver[name]);
    const bool over_twice = bound > 2 * worst;
    EXPECT_EQ(!gap.empty(), over_twice)
        << (over_twice ? "the bound is over twice the worst found and says not why"
                       : "the bound is within twice the worst found but explains a gap");
  }
}

}  // namespace
}  // namespace rotbench
