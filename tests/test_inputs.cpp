// Inputs are reproducible and what they claim to be; layouts round-trip; the CPU references and
// copies do what they claim.
#include <gtest/gtest.h>

#include <bit>

#include <glm/gtc/packing.hpp>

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
  const glm::dvec3 none(0);
  ErrorAccumulator acc;
  acc.add({2, 0, 0}, none, {2, 0, 0}, {2 + 4 * kEps, 0, 0});  // 2 eps |v| off
  acc.add({0, 0, 0}, none, {0, 0, 0}, {0, 0, 0});
  const ErrorStats s = acc.result();
  EXPECT_DOUBLE_EQ(s.max_err_eps, 2.0);
  EXPECT_DOUBLE_EQ(s.max_abs_err, 4 * kEps);
  EXPECT_DOUBLE_EQ(s.rms_err_eps, std::sqrt(4.0 / 2));
  ErrorAccumulator zero;
  zero.add({0, 0, 0}, none, {0, 0, 0}, {1e-30, 0, 0});
  EXPECT_TRUE(std::isinf(zero.result().max_err_eps));
}

// With a translation t the unit is eps (|v| + |t|): the zero point moved to t is no special case,
// and the norm error is that of out - t.
TEST(ErrorStats, TranslationsCountInTheUnit) {
  ErrorAccumulator acc;
  acc.add({0, 0, 0}, {4, 0, 0}, {4, 0, 0}, {4 + 8 * kEps, 0, 0});  // 2 eps (|v| + |t|) off
  acc.add({0, 3, 0}, {1, 0, 0}, {1, 3, 0}, {1, 3, 0});
  const ErrorStats s = acc.result();
  EXPECT_DOUBLE_EQ(s.max_err_eps, 2.0);
  EXPECT_DOUBLE_EQ(s.max_norm_err_eps, 2.0);
}

TEST(KernelTable, NamesAreUniqueAndCeilingsExist) {
  for (const PointKernel& k : kernels()) {
    EXPECT_EQ(find_kernel(k.name), &k);
    EXPECT_TRUE(ceiling_of(k).is_copy());
    EXPECT_EQ(ceiling_of(k).dim, k.dim);
    for (const PointBuild& b : kPointBuilds) {
      ASSERT_FALSE(k.spirv(b.addressing, b.storage).empty());
      EXPECT_EQ(k.spirv(b.addressing, b.storage)[0], 0x07230203U) << "SPIR-V magic";
    }
    // Each build is its own module: the float16 one differs from the device-address one.
    EXPECT_NE(k.spirv(Addressing::device_address, StorageFormat::float16).data(),
              k.spirv(Addressing::device_address, StorageFormat::float32).data());
    EXPECT_TRUE(is_built(Addressing::device_address, StorageFormat::float16));
    EXPECT_FALSE(is_built(Addressing::descriptors, StorageFormat::float16));
  }
  EXPECT_EQ(find_kernel("nope"), nullptr);
}

// The float CPU reference of every kernel against the float64 oracle, within its bound, on
// every transform case and the special points.
TEST(KernelTable, CpuReferencesMeetTheirBounds) {
  for (const PointKernel& k : kernels()) {
    auto points = random_points(20000, k.dim, 3);
    const auto special = special_points(k.dim);
    points.insert(points.end(), special.begin(), special.end());
    for (const TransformCase& c : transform_cases(k.dim, 4, k.translates())) {
      const Transform oracle = k.oracle_transform(c.transform);
      const PointParams params = k.encode(c.transform);
      std::vector<glm::vec3> out;
      out.reserve(points.size());
      for (const glm::vec3& v : points) out.push_back(k.reference(params, v));
      const auto data = encode_points(Layout::packed, k.dim, out);
      const ErrorStats e = measure_output(Layout::packed, k.dim, points, oracle, data);
      EXPECT_LE(e.max_err_eps, k.error_bound_eps) << k.name << " " << c.name;
      if (k.is_copy()) {
        EXPECT_EQ(e.max_err_eps, 0.0);
      }
    }
  }
}

// Float16 inputs: every coordinate a float16 value, every nonzero length where the float16
// bound holds, and each direction kept to float16 precision.
TEST(Float16Points, AreFloat16ValuesInTheBoundedRange) {
  for (int dim : {2, 3}) {
    auto points = random_points(20000, dim, 5);
    const auto special = special_points(dim);
    points.insert(points.end(), special.begin(), special.end());
    const auto half = to_float16_points(points);
    ASSERT_EQ(half.size(), points.size());
    for (std::size_t i = 0; i < points.size(); ++i) {
      const glm::dvec3 h(half[i]);
      const glm::dvec3 p(points[i]);
      for (int c = 0; c < 3; ++c) {
        EXPECT_EQ(glm::unpackHalf1x16(glm::packHalf1x16(half[i][c])), half[i][c]);
      }
      if (glm::length(p) == 0) {
        EXPECT_EQ(glm::length(h), 0.0);
        continue;
      }
      EXPECT_GE(glm::length(h), kFloat16MinLength) << i;
      EXPECT_LE(glm::length(h), kFloat16MaxLength) << i;
      // Each coordinate moves by at most half a float16 ulp (2^-11 |h|, or 2^-25 subnormal).
      EXPECT_LE(glm::length(glm::normalize(h) - glm::normalize(p)), 4 * 0x1p-11) << i;
    }
  }
  EXPECT_EQ(glm::length(glm::dvec3(to_float16_points(special_points(3))[0])), 0.0);
}

// The float16 bound's derivation (PointKernel::error_bound_for), checked on the host: each kernel's
// float CPU reference on float16 inputs, its output narrowed to float16 by either neighbour
// (rounded to nearest, and truncated toward zero: the two a Vulkan driver may pick).
TEST(KernelTable, Float16StorageMeetsItsBound) {
  const auto truncate = [](float x) {
    const float r = glm::unpackHalf1x16(glm::packHalf1x16(x));
    if (std::abs(r) <= std::abs(x)) return r;
    // One float16 ulp toward zero: the neighbour on the other side of x.
    const std::uint16_t bits = glm::packHalf1x16(r);
    return glm::unpackHalf1x16(static_cast<std::uint16_t>(bits - 1));
  };
  for (const PointKernel& k : kernels()) {
    auto points = random_points(20000, k.dim, 6);
    const auto special = special_points(k.dim);
    points.insert(points.end(), special.begin(), special.end());
    points = to_float16_points(points);
    for (const TransformCase& c : transform_cases(k.dim, 7, k.translates())) {
      const PointParams params = k.encode(c.transform);
      for (bool toward_zero : {false, true}) {
        std::vector<glm::vec3> out;
        for (const glm::vec3& v : points) {
          glm::vec3 r = k.reference(params, v);
          for (int i = 0; i < 3; ++i) {
            r[i] = toward_zero ? truncate(r[i]) : glm::unpackHalf1x16(glm::packHalf1x16(r[i]));
          }
          out.push_back(r);
        }
        const ErrorStats e =
            measure_output(Layout::packed, k.dim, points, k.oracle_transform(c.transform),
                           encode_points(Layout::packed, k.dim, out));
        EXPECT_LE(e.max_err_eps, k.error_bound_for(StorageFormat::float16))
            << k.name << " " << c.name << (toward_zero ? " toward zero" : " nearest");
        if (k.is_copy()) {
          EXPECT_EQ(e.max_err_eps, 0.0);
        } else if (c.name.starts_with("uniform random") || c.name.starts_with("random angle")) {
          // The narrowing is most of the bound, not a bound that cannot be reached. (Identity,
          // half and near-identity turns take float16 values to float16 values, or nearly.)
          EXPECT_GT(e.max_err_eps, toward_zero ? 4096.0 : 2048.0) << k.name << " " << c.name;
        }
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
