// The GLSL rotation library (shaders/lib/rotation.glsl) compiled as C++ over GLM.
//
// rotation.glsl is written in the common subset of GLSL and C++/GLM, so including it inside this
// template gives the CPU references the very formulas the kernels run: Glsl<float> is a kernel's
// float CPU reference, Glsl<double> the same formula in double. Neither is the oracle; that is
// GLM's own mat3_cast in double (oracle.hpp).
#pragma once

#include <algorithm>
#include <bit>
#include <cmath>
#include <type_traits>

#include <glm/glm.hpp>

#include "math/rules_float.hpp"

namespace rotbench::math {

// shaders/lib/trig.glsl, the float functions every kernel's sin, cos and atan2 are: in float, or
// in RulesFloat (rules_float.hpp) as the worst conformant driver computes them. floor, abs, min,
// max and the bit pattern are exact on any driver.
template <typename Real>
struct PortableTrig {
  using real = Real;
  static Real floor(Real x) { return Real(std::floor(static_cast<float>(x))); }
  static Real abs(Real x) { return Real(std::abs(static_cast<float>(x))); }
  static Real min(Real x, Real y) { return y < x ? y : x; }
  static Real max(Real x, Real y) { return x < y ? y : x; }
  static int floatBitsToInt(Real x) { return std::bit_cast<int>(static_cast<float>(x)); }
  // NOLINTBEGIN: GLSL text, formatted and named as a shader.
#include "trig.glsl"
  // NOLINTEND
};

// GLSL built-ins (cross, dot, ...) resolve to GLM's by argument-dependent lookup, and for
// RulesFloat length and normalize to rules_float.hpp's.
template <typename T>
struct Glsl {
  using real = T;
  using vec2 = glm::vec<2, T>;
  using vec3 = glm::vec<3, T>;
  using vec4 = glm::vec<4, T>;
  using mat2 = glm::mat<2, 2, T>;
  using mat3 = glm::mat<3, 3, T>;
  using mat4 = glm::mat<4, 4, T>;
  static constexpr bool kRules = std::is_same_v<T, RulesFloat>;
  static constexpr bool kTrig = std::is_same_v<T, float> || kRules;

  // GLSL's scalar built-ins. Members, so that they hide <cmath>'s double versions; the vector
  // built-ins (dot, cross, length, normalize) still resolve to GLM's by argument-dependent lookup.
  static T sqrt(T x) {
    if constexpr (kRules) {
      return math::sqrt(x);
    } else {
      return std::sqrt(x);
    }
  }
  static T abs(T x) {
    if constexpr (kRules) {
      return PortableTrig<T>::abs(x);
    } else {
      return std::abs(x);
    }
  }
  // The kernels' sin, cos and atan2: trig.glsl's in float (and RulesFloat); in double, the C
  // library's, so that Glsl<double> is the formula with exact elementary functions.
  static T portable_sin(T x) {
    if constexpr (kTrig) {
      return PortableTrig<T>{}.portable_sin(x);
    } else {
      return std::sin(x);
    }
  }
  static T portable_cos(T x) {
    if constexpr (kTrig) {
      return PortableTrig<T>{}.portable_cos(x);
    } else {
      return std::cos(x);
    }
  }
  static T portable_atan2(T y, T x) {
    if constexpr (kTrig) {
      return PortableTrig<T>{}.portable_atan2(y, x);
    } else {
      return std::atan2(y, x);
    }
  }

  // NOLINTBEGIN: GLSL text, formatted and named as a shader.
#include "composition.glsl"
#include "conversions.glsl"
#include "fractal.glsl"
#include "interpolation.glsl"
#include "maps.glsl"
#include "means.glsl"
#include "rotation.glsl"
#undef PRECISE
  // NOLINTEND
};

}  // namespace rotbench::math
