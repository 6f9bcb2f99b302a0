// A float as the worst conformant Vulkan driver may compute it: +, -, * and conversions
// correctly rounded (the kernels declare RoundingModeRTE), no contraction, and each operation the
// precision rules bound more loosely displaced from its correctly rounded result by as many whole
// ulps as its rule allows, in the direction an Adversary picks:
//   x / y            2.5 ulp                      -> +-2 ulps
//   inversesqrt(x)   2 ulp                        -> +-1 ulp
//   sqrt(x)          inherited from 1 / inversesqrt: 2 ulp, then 2.5 ulp of the quotient
//                                                 -> +-4 ulps
//   length(x)        inherited from sqrt(dot(x, x))
//   normalize(x)     inherited from x inversesqrt(dot(x, x))
// (the Vulkan specification, appendix "Precision and Operation of SPIR-V Instructions"). A
// correctly rounded result is within 0.5 ulp, so each displaced one stays within its rule.
// Glsl<RulesFloat> (glsl.hpp) is the shaders/lib text on that driver: the worst-case search runs
// it to reach the room the rules leave above the CPU's correctly rounded operations.
#pragma once

#include <cmath>
#include <compare>
#include <cstdint>
#include <limits>

#include <glm/glm.hpp>

namespace rotbench::math {

// Which way each loosely bounded operation goes, one evaluation at a time: pattern 0 displaces
// every one up, 1 every one down, a mask (kMask set) operation i < 63 up where its bit i is set,
// and any other pattern each operation by a sign drawn from the pattern and the operation's index
// in the evaluation. Thread-local, so that the search's threads each have their own.
class Adversary {
 public:
  static constexpr std::uint64_t kMask = std::uint64_t{1} << 63;

  // Starts an evaluation under `pattern`.
  static void begin(std::uint64_t pattern) {
    state().pattern = pattern;
    state().op = 0;
  }
  // The signed displacement, in ulps, of the next operation allowed `allowance` ulps.
  static int next(int allowance) {
    State& s = state();
    const std::uint64_t op = s.op++;
    if (s.pattern == 0) return allowance;
    if (s.pattern == 1) return -allowance;
    if ((s.pattern & kMask) != 0)
      return op >= 63 || ((s.pattern >> op) & 1) != 0 ? allowance : -allowance;
    // splitmix64 of (pattern, op): a sign per operation.
    std::uint64_t z = s.pattern * 0x9E3779B97F4A7C15ULL + op + 1;
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
    z ^= z >> 31;
    return (z & 1) != 0 ? allowance : -allowance;
  }
  // The loosely bounded operations of the evaluation so far.
  static std::uint64_t operations() { return state().op; }
  // The mask with the same signs for the first 63 operations as `pattern`.
  static std::uint64_t as_mask(std::uint64_t pattern) {
    if ((pattern & kMask) != 0) return pattern;
    const State saved = state();
    begin(pattern);
    std::uint64_t mask = kMask;
    for (int i = 0; i < 63; ++i) mask |= next(1) > 0 ? std::uint64_t{1} << i : 0;
    state() = saved;
    return mask;
  }

 private:
  struct State {
    std::uint64_t pattern = 0;
    std::uint64_t op = 0;
  };
  static State& state() {
    thread_local State s;
    return s;
  }
};

struct RulesFloat {
  float v = 0;

  constexpr RulesFloat() = default;
  // NOLINTBEGIN(google-explicit-constructor): GLSL's real(x) and GLM's static_cast<T>(x).
  constexpr RulesFloat(float x) : v(x) {}
  constexpr RulesFloat(double x) : v(static_cast<float>(x)) {}
  constexpr RulesFloat(int x) : v(static_cast<float>(x)) {}
  // NOLINTEND(google-explicit-constructor)
  explicit constexpr operator float() const { return v; }
  explicit constexpr operator double() const { return v; }
  explicit constexpr operator int() const { return static_cast<int>(v); }

  // x moved by k ulps (0 and infinities stay: a displaced zero or infinity is no conformant
  // result of a division or root that gives one exactly).
  static float displaced(float x, int k) {
    if (x == 0 || !std::isfinite(x)) return x;
    for (int i = 0; i < std::abs(k); ++i) x = std::nextafter(x, k > 0 ? INFINITY : -INFINITY);
    return x;
  }

  friend RulesFloat operator+(RulesFloat a, RulesFloat b) { return a.v + b.v; }
  friend RulesFloat operator-(RulesFloat a, RulesFloat b) { return a.v - b.v; }
  friend RulesFloat operator*(RulesFloat a, RulesFloat b) { return a.v * b.v; }
  friend RulesFloat operator/(RulesFloat a, RulesFloat b) {
    return displaced(a.v / b.v, Adversary::next(2));
  }
  friend RulesFloat operator-(RulesFloat a) { return -a.v; }
  RulesFloat& operator+=(RulesFloat b) { return *this = *this + b; }
  RulesFloat& operator-=(RulesFloat b) { return *this = *this - b; }
  RulesFloat& operator*=(RulesFloat b) { return *this = *this * b; }
  RulesFloat& operator/=(RulesFloat b) { return *this = *this / b; }
  friend bool operator==(RulesFloat a, RulesFloat b) { return a.v == b.v; }
  friend auto operator<=>(RulesFloat a, RulesFloat b) { return a.v <=> b.v; }
};

// The scalar built-ins of GLSL on RulesFloat, found by argument-dependent lookup.
inline RulesFloat sqrt(RulesFloat x) {
  return RulesFloat::displaced(std::sqrt(x.v), Adversary::next(4));
}
inline RulesFloat inversesqrt(RulesFloat x) {
  const auto exact = static_cast<float>(1 / std::sqrt(static_cast<double>(x.v)));
  return RulesFloat::displaced(exact, Adversary::next(1));
}

// length and normalize as the rules build them, more specialized than GLM's templates.
template <glm::length_t L, glm::qualifier Q>
RulesFloat length(const glm::vec<L, RulesFloat, Q>& x) {
  return sqrt(glm::dot(x, x));
}
template <glm::length_t L, glm::qualifier Q>
glm::vec<L, RulesFloat, Q> normalize(const glm::vec<L, RulesFloat, Q>& x) {
  return x * inversesqrt(glm::dot(x, x));
}

}  // namespace rotbench::math

// GLM's geometric functions ask for an IEC 559 type; RulesFloat is float's values.
template <>
struct std::numeric_limits<rotbench::math::RulesFloat> : std::numeric_limits<float> {};
