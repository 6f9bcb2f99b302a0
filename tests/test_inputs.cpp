// Inputs are reproducible and what they claim to be; layouts round-trip; the CPU references and
// copies do what they claim.
#include <gtest/gtest.h>

#include <bit>

#include "accuracy/error_stats.hpp"
#include "accuracy/inputs.hpp"
#include "kernels/gather_copy.hpp"
#include "kernels/kernel.hpp"
#include "kernels/layout.hpp"

namespace rotbench {
namespace {

TEST(Inputs, ShoemakeRotationsAreUnitAndUniform) {
  Random random(42);
  // For a uniform rotation, each of |w|, |x|, |y|, |z| has mean 4/(3 pi)... test the simpler
  // invariant E[w^2] = E[x^2] = 1/4 (the Haar measure is symmetric in the four components).
  double sum[4] = {0, 0, 0, 0};
  const int n = 200000;
  for (int i = 0; i < n; ++i) {
    const glm::dquat q = uniform_rotation(random);
    ASSERT_NEAR(glm::length(q), 1.0, 1e-15);
    sum[0] += q.w * q.w;
    sum[1] += q.x * q.x;
    sum[2] += q.y * q.y;
    sum[3] += q.z * q.z;
  }
  for (double s : sum) EXPECT_NEAR(s / n, 0.25, 0.003);
}

TEST(Inputs, SeededInputsAreReproducible) {
  EXPECT_EQ(random_points(1000, 3, 5), random_points(1000, 3, 5));
  EXPECT_NE(random_points(1000, 3, 5), random_points(1000, 3, 6));
  for (const glm::vec3& p : random_points(1000, 2, 1)) EXPECT_EQ(p.z, 0.0F);
}

TEST(Inputs, SpecialPointsSpanSixtyDecades) {
  const auto points = special_points(3);
  double lo = 1e300, hi = 0;
  for (const glm::vec3& p : points) {
    const double l = glm::length(glm::dvec3(p));  // in float, |1e-30 v|^2 underflows
    if (l > 0) {
      lo = std::min(lo, l);
      hi = std::max(hi, l);
    }
  }
  EXPECT_LE(lo, 1.0001e-30);
  EXPECT_GE(hi, 0.9999e30);
}

TEST(Layout, EncodeDecodeRoundTrips) {
  const auto points = random_points(257, 3, 2);
  for (int dim : {2, 3}) {
    for (Layout layout : layouts_for(dim)) {
      const auto pts = random_points(257, dim, 2);
      const auto data = encode_points(layout, dim, pts);
      EXPECT_EQ(data.size(), pts.size() * shape_of(layout, dim).floats_per_point);
      for (std::size_t i = 0; i < pts.size(); ++i) {
        EXPECT_EQ(decode_point(layout, dim, data, pts.size(), i), pts[i]) << to_string(layout);
      }
    }
  }
}

TEST(ErrorStats, MeasuresInUnitsOfEpsTimesLength) {
  ErrorAccumulator acc;
  acc.add({2, 0, 0}, {2, 0, 0}, {2 + 4 * kEps, 0, 0});  // 2 eps |v| off
  acc.add({0, 0, 0}, {0, 0, 0}, {0, 0, 0});
  const ErrorStats s = acc.result();
  EXPECT_DOUBLE_EQ(s.max_err_eps, 2.0);
  EXPECT_DOUBLE_EQ(s.max_abs_err, 4 * kEps);
  EXPECT_DOUBLE_EQ(s.rms_err_eps, std::sqrt(4.0 / 2));
  ErrorAccumulator zero;
  zero.add({0, 0, 0}, {0, 0, 0}, {1e-30, 0, 0});
  EXPECT_TRUE(std::isinf(zero.result().max_err_eps));
}

TEST(KernelTable, NamesAreUniqueAndCeilingsExist) {
  for (const Kernel& k : kernels()) {
    EXPECT_EQ(find_kernel(k.name), &k);
    EXPECT_TRUE(ceiling_of(k).is_copy());
    EXPECT_EQ(ceiling_of(k).dim, k.dim);
    for (Addressing a : kAddressings) {
      EXPECT_FALSE(k.spirv[a].empty());
      EXPECT_EQ(k.spirv[a][0], 0x07230203U) << "SPIR-V magic";
    }
  }
  EXPECT_EQ(find_kernel("nope"), nullptr);
}

// The float CPU reference of every kernel against the float64 oracle, within its bound, on
// every rotation case and the special points.
TEST(KernelTable, CpuReferencesMeetTheirBounds) {
  for (const Kernel& k : kernels()) {
    auto points = random_points(20000, k.dim, 3);
    const auto special = special_points(k.dim);
    points.insert(points.end(), special.begin(), special.end());
    for (const RotationCase& c : rotation_cases(k.dim, 4)) {
      const glm::dquat rotation = k.oracle_rotation(c.rotation);
      const RotationParams params = k.params(c.rotation);
      std::vector<glm::vec3> out;
      for (const glm::vec3& v : points) out.push_back(k.reference(params, v));
      const auto data = encode_points(Layout::packed, k.dim, out);
      const ErrorStats e = measure_output(Layout::packed, k.dim, points, rotation, data);
      EXPECT_LE(e.max_err_eps, k.error_bound_eps) << k.name << " " << c.name;
      if (k.is_copy()) {
        EXPECT_EQ(e.max_err_eps, 0.0);
      }
    }
  }
}

// The cpu_gather family's copy (llvmpipe's gathers and scatters, run natively) moves every
// element bit for bit, whole 8-lane steps and the tail alike, and writes nothing past n.
constexpr std::uint32_t kPoison = 0x7fc0dead;

TEST(GatherScatterCopy, CopiesEveryElementBitForBit) {
  if (!gather_copy_supported()) GTEST_SKIP() << "no AVX-512 on this CPU";
  for (std::size_t n : {0UL, 1UL, 7UL, 8UL, 9UL, 4099UL}) {
    std::vector<float> src(n);
    for (std::size_t i = 0; i < n; ++i) {
      src[i] = std::bit_cast<float>(
          static_cast<std::uint32_t>(0x3f800000U + (i * 2654435761U) % 0x800000U));
    }
    std::vector<float> dst(n + 1, std::bit_cast<float>(kPoison));
    gather_scatter_copy(src.data(), dst.data(), n);
    for (std::size_t i = 0; i < n; ++i) {
      ASSERT_EQ(std::bit_cast<std::uint32_t>(dst[i]), std::bit_cast<std::uint32_t>(src[i]))
          << i << " of " << n;
    }
    EXPECT_EQ(std::bit_cast<std::uint32_t>(dst[n]), kPoison) << "wrote past the end, n = " << n;
  }
}

}  // namespace
}  // namespace rotbench
