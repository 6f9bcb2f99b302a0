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

namespace rotbench::math {

// shaders/lib/trig.glsl, the float functions every kernel's sin, cos and atan2 are.
struct PortableTrig {
  using real = float;
  static float floor(float x) { return std::floor(x); }
  static float abs(float x) { return std::abs(x); }
  static float min(float x, float y) { return std::min(x, y); }
  static float max(float x, float y) { return std::max(x, y); }
  static int floatBitsToInt(float x) { return std::bit_cast<int>(x); }
  // NOLINTBEGIN: GLSL text, formatted and named as a shader.
#include "trig.glsl"
  // NOLINTEND
};

// GLSL built-ins (cross, dot, ...) resolve to GLM's by argument-dependent lookup.
template <typename T>
struct Glsl {
  using real = T;
  using vec2 = glm::vec<2, T>;
  using vec3 = glm::vec<3, T>;
  using vec4 = glm::vec<4, T>;
  using mat2 = glm::mat<2, 2, T>;
  using mat3 = glm::mat<3, 3, T>;
  using mat4 = glm::mat<4, 4, T>;

  // GLSL's scalar built-ins. Members, so that they hide <cmath>'s double versions; the vector
  // built-ins (dot, cross, length, normalize) still resolve to GLM's by argument-dependent lookup.
  static T sqrt(T x) { return std::sqrt(x); }
  static T abs(T x) { return std::abs(x); }
  // The kernels' sin, cos and atan2: trig.glsl's in float; in double, the C library's, so that
  // Glsl<double> is the formula with exact elementary functions.
  static T portable_sin(T x) {
    if constexpr (std::is_same_v<T, float>) return PortableTrig{}.portable_sin(x);
    return std::sin(x);
  }
  static T portable_cos(T x) {
    if constexpr (std::is_same_v<T, float>) return PortableTrig{}.portable_cos(x);
    return std::cos(x);
  }
  static T portable_atan2(T y, T x) {
    if constexpr (std::is_same_v<T, float>) return PortableTrig{}.portable_atan2(y, x);
    return std::atan2(y, x);
  }

  // NOLINTBEGIN: GLSL text, formatted and named as a shader.
#include "composition.glsl"
#include "conversions.glsl"
#include "fractal.glsl"
#include "interpolation.glsl"
#include "maps.glsl"
#include "rotation.glsl"
#undef PRECISE
  // NOLINTEND
};

}  // namespace rotbench::math
