// RulesFloat (src/math/rules_float.hpp), the worst conformant driver the worst-case search runs:
// each loosely bounded operation is displaced by exactly its allowance from the correctly rounded
// result, stays within its Vulkan precision rule against the exact value in double, and goes the
// way the adversary's pattern says.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <random>

#include "math/glsl.hpp"
#include "math/rules_float.hpp"

namespace rotbench::math {
namespace {

float ulp_of(float x) { return std::nextafter(std::abs(x), INFINITY) - std::abs(x); }

float moved(float x, int k) {
  for (int i = 0; i < std::abs(k); ++i) x = std::nextafter(x, k > 0 ? INFINITY : -INFINITY);
  return x;
}

TEST(RulesFloat, DivisionAndRootsTakeTheirWholeAllowanceWithinTheirRule) {
  std::mt19937 random(7);
  std::uniform_real_distribution<float> value(0.01F, 100.0F);
  for (int i = 0; i < 10000; ++i) {
    const float x = value(random);
    const float y = value(random);
    for (std::uint64_t pattern : {0U, 1U}) {
      const int sign = pattern == 0 ? 1 : -1;
      Adversary::begin(pattern);
      const float q = static_cast<float>(RulesFloat(x) / RulesFloat(y));
      EXPECT_EQ(q, moved(x / y, 2 * sign));
      EXPECT_LE(std::abs(q - static_cast<double>(x) / y), 2.5 * ulp_of(x / y));
      Adversary::begin(pattern);
      const float r = static_cast<float>(sqrt(RulesFloat(x)));
      EXPECT_EQ(r, moved(std::sqrt(x), 4 * sign));
      // sqrt as 1 / inversesqrt: 2 ulp, then the quotient's 2.5 ulp.
      EXPECT_LE(std::abs(r - std::sqrt(static_cast<double>(x))), 4.5 * ulp_of(std::sqrt(x)));
      Adversary::begin(pattern);
      const float s = static_cast<float>(inversesqrt(RulesFloat(x)));
      EXPECT_LE(std::abs(s - 1 / std::sqrt(static_cast<double>(x))), 2 * ulp_of(s));
    }
  }
}

// normalize is x inversesqrt(dot(x, x)) with the rule's one displacement, not GLM's
// 1 / sqrt(dot), which would take a division's and a root's.
TEST(RulesFloat, NormalizeAndLengthAreTheRulesOwn) {
  struct Lib : Glsl<RulesFloat> {
    static vec3 unit(vec3 v) { return normalize(v); }
    static real norm(vec3 v) { return length(v); }
  };
  Adversary::begin(0);
  const Lib::vec3 n = Lib::unit(Lib::vec3(3.0F, 4.0F, 12.0F));  // |v| = 13
  const float inverse = moved(static_cast<float>(1.0 / 13.0), 1);
  EXPECT_EQ(static_cast<float>(n.x), 3.0F * inverse);
  EXPECT_EQ(static_cast<float>(n.z), 12.0F * inverse);
  Adversary::begin(1);
  EXPECT_EQ(static_cast<float>(Lib::norm(Lib::vec3(3.0F, 4.0F, 12.0F))), moved(13.0F, -4));
}

// A pattern other than 0 and 1 gives each operation its own sign, both signs in a few operations,
// and the same signs again when the evaluation starts over; its mask gives the same 63 signs, and
// a mask's bit flips one operation's alone.
TEST(RulesFloat, APatternDrawsEachOperationsSignAndRepeats) {
  const auto signs = [](std::uint64_t pattern) {
    Adversary::begin(pattern);
    std::uint64_t bits = 0;
    for (int i = 0; i < 63; ++i) bits |= Adversary::next(2) > 0 ? std::uint64_t{1} << i : 0;
    return bits;
  };
  const std::uint64_t a = signs(5);
  EXPECT_NE(a, 0U);
  EXPECT_NE(a, ~Adversary::kMask);
  EXPECT_EQ(signs(5), a);
  EXPECT_NE(signs(6), a);
  EXPECT_EQ(signs(Adversary::as_mask(5)), a);
  EXPECT_EQ(signs(Adversary::as_mask(5) ^ 8U), a ^ 8U);
  EXPECT_EQ(signs(Adversary::as_mask(0)), ~Adversary::kMask);
  EXPECT_EQ(signs(Adversary::as_mask(1)), 0U);
}

}  // namespace
}  // namespace rotbench::math
