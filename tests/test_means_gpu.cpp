// The means of many rotations (src/means/) on every CPU Vulkan device with the validation layer
// on: each reduction build's chordal mean within its derived bound of the float64 oracle, the
// Karcher mean within 1e-6 rad of its oracle, both unchanged by q -> -q, and hand-derived cases
// about one axis, where both means have closed forms; the checks of a user's set.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "catalogue/catalogue.hpp"
#include "common/error.hpp"
#include "gpu_test_devices.hpp"
#include "means/means.hpp"
#include "means/reductions.hpp"

namespace rotbench {
namespace {

constexpr double kDegree = std::numbers::pi / 180;

means::DeviceMean mean_on(vk::Context& context, const ReductionKernel& k,
                          const means::RotationSet& set) {
  means::ReductionRun run(context, k, set.rotations.size(), set.weighted());
  run.set_rotations(set.rotations);
  if (set.weighted()) run.set_weights(set.weights);
  return k.mean == "chordal" ? means::chordal_mean(run, set, context.info().rounding_rte_f32)
                             : means::karcher_mean(run, set, 1e-7, 100);
}

// Rotations about z by each angle, rounded to float.
means::RotationSet about_z(std::initializer_list<double> angles) {
  means::RotationSet set;
  for (double a : angles) {
    set.rotations.emplace_back(0.0F, 0.0F, static_cast<float>(std::sin(a / 2)),
                               static_cast<float>(std::cos(a / 2)));
  }
  return set;
}

double angle_about_z(const glm::dquat& q) { return 2 * std::atan2(q.z, q.w); }

class MeanOnDevice : public ::testing::TestWithParam<const ReductionKernel*> {};

// Sizes across the workgroup (1024 rotations) and dispatch boundaries, at every spread, plain,
// weighted and with q and -q mixed.
TEST_P(MeanOnDevice, MatchesItsOracle) {
  const ReductionKernel& k = *GetParam();
  for (std::uint32_t device : test::cpu_devices()) {
    vk::Context& context = test::context_for(device);
    SCOPED_TRACE(context.info().driver_info);
    ASSERT_TRUE(context.validation());
    if (const auto why = means::missing_feature(context.info(), k)) GTEST_SKIP() << *why;
    for (std::size_t n : {1UL, 1023UL, 1025UL, 70001UL}) {
      for (double spread : {1.0, 30.0, 90.0}) {
        for (int kind = 0; kind < 3; ++kind) {
          SCOPED_TRACE(std::to_string(n) + " rotations, spread " + std::to_string(spread) +
                       ", kind " + std::to_string(kind));
          const means::RotationSet set =
              means::clustered_set({n, spread * kDegree, kind == 1, kind == 2, 7});
          const means::DeviceMean m = mean_on(context, k, set);
          if (k.mean == "chordal") {
            const double error = catalogue::rotation_distance(m.mean, means::chordal_mean_f64(set));
            ASSERT_TRUE(std::isfinite(m.error_bound_rad));
            EXPECT_LE(error, m.error_bound_rad);
          } else {
            const means::KarcherOracle o = means::karcher_mean_f64(set);
            EXPECT_TRUE(m.converged);
            EXPECT_LE(catalogue::rotation_distance(m.mean, o.mean), 1e-6);
          }
        }
      }
    }
    EXPECT_EQ(context.validation_messages(), 0U);
  }
}

// q and -q are one rotation: flipping the sign of every other stored quaternion leaves each mean
// where it was, while the naive average, normalize(sum q), moves by tenths of a radian.
TEST_P(MeanOnDevice, IgnoresTheSignOfEachQuaternion) {
  const ReductionKernel& k = *GetParam();
  vk::Context& context = test::default_context();
  if (const auto why = means::missing_feature(context.info(), k)) GTEST_SKIP() << *why;
  const means::RotationSet plain = means::clustered_set({5000, 60 * kDegree, true, false, 3});
  const means::RotationSet mixed = means::clustered_set({5000, 60 * kDegree, true, true, 3});
  EXPECT_LE(catalogue::rotation_distance(mean_on(context, k, plain).mean,
                                         mean_on(context, k, mixed).mean),
            1e-6);
  EXPECT_GT(catalogue::rotation_distance(means::naive_mean(plain), means::naive_mean(mixed)), 0.1);
  EXPECT_EQ(context.validation_messages(), 0U);
}

// About one axis both means have closed forms. Rotations by 0 and t with weights 1 and 3: the
// Karcher mean is the weighted mean of the angles, 3t/4; the chordal mean's quaternion is the top
// eigenvector of sum w (s, c)(s, c)^T in the (z, w) plane, at the half of atan2(sum w sin a,
// sum w cos a), so its angle is atan2(3 sin t, 1 + 3 cos t).
TEST_P(MeanOnDevice, HandDerivedWeightedPair) {
  const ReductionKernel& k = *GetParam();
  vk::Context& context = test::default_context();
  if (const auto why = means::missing_feature(context.info(), k)) GTEST_SKIP() << *why;
  const double t = 2.0;
  means::RotationSet set = about_z({0.0, t});
  set.weights = {1.0F, 3.0F};
  const double want =
      k.mean == "chordal" ? std::atan2(3 * std::sin(t), 1 + 3 * std::cos(t)) : 0.75 * t;
  EXPECT_NEAR(angle_about_z(mean_on(context, k, set).mean), want, 1e-6);
  // The symmetric triple -t, 0, t averages to the identity both ways.
  const means::RotationSet triple = about_z({-1.0, 0.0, 1.0});
  EXPECT_NEAR(angle_about_z(mean_on(context, k, triple).mean), 0.0, 1e-6);
  EXPECT_EQ(context.validation_messages(), 0U);
}

std::vector<const ReductionKernel*> all_reductions() {
  std::vector<const ReductionKernel*> v;
  for (const ReductionKernel& k : means::reduction_kernels()) v.push_back(&k);
  return v;
}

}  // namespace

void PrintTo(const ReductionKernel* k, std::ostream* os) { *os << k->name; }

namespace {

INSTANTIATE_TEST_SUITE_P(Means, MeanOnDevice, ::testing::ValuesIn(all_reductions()),
                         [](const auto& p) { return std::string(p.param->name); });

// The float64 oracles on their own: the hand-derived pair, and the two means meeting as the
// spread shrinks (they differ at second order in the spread).
TEST(MeanOracles, HandDerivedAndConverging) {
  means::RotationSet pair = about_z({0.0, 2.0});
  pair.weights = {1.0F, 3.0F};
  EXPECT_NEAR(angle_about_z(means::karcher_mean_f64(pair).mean), 1.5, 1e-7);
  EXPECT_NEAR(angle_about_z(means::chordal_mean_f64(pair)),
              std::atan2(3 * std::sin(2.0), 1 + 3 * std::cos(2.0)), 1e-7);
  double previous = 1;
  for (double spread : {90.0, 30.0, 10.0}) {
    const means::RotationSet set = means::clustered_set({20000, spread * kDegree, false, false, 5});
    const double apart = catalogue::rotation_distance(means::chordal_mean_f64(set),
                                                      means::karcher_mean_f64(set).mean);
    EXPECT_LT(apart, previous / 4) << "spread " << spread;
    previous = apart;
  }
}

void expect_refused(const means::RotationSet& set, const std::string& line) {
  try {
    means::check_set(set);
    ADD_FAILURE() << "accepted; wanted: " << line;
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ExitCode::usage);
    EXPECT_EQ(std::string(e.what()), line);
  }
}

TEST(MeanSets, RefusedWithOneLine) {
  expect_refused({}, "the set of rotations is empty");
  means::RotationSet set = about_z({0.0, 1.0});
  set.weights = {1.0F, -1.0F};
  expect_refused(set, "weight 1 is negative");
  set.weights = {NAN, 1.0F};
  expect_refused(set, "weight 0 is not finite");
  set.weights = {0.0F, 0.0F};
  expect_refused(set, "every weight is zero: the mean is undefined");
  set.weights = {1.0F};
  expect_refused(set, "1 weights for 2 rotations");
  set.weights.clear();
  set.rotations[1] = glm::vec4(0, 0, 0, 2);
  expect_refused(set, "rotation 1 has length 2.000000, not a unit quaternion");
  // More rotations than any host holds twice over; a million fit.
  EXPECT_THROW(means::check_host_memory(std::size_t{1} << 50, true), Error);
  EXPECT_NO_THROW(means::check_host_memory(std::size_t{1} << 20, true));
}

}  // namespace
}  // namespace rotbench
