// The GLSL rotation library (shaders/lib/rotation.glsl) compiled as C++ over GLM.
//
// rotation.glsl is written in the common subset of GLSL and C++/GLM, so including it inside this
// template gives the CPU references the very formulas the kernels run: Glsl<float> is a kernel's
// float CPU reference, Glsl<double> the same formula in double. Neither is the oracle; that is
// GLM's own mat3_cast in double (oracle.hpp).
#pragma once

#include <cmath>

#include <glm/glm.hpp>

namespace rotbench::math {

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
  static T sin(T x) { return std::sin(x); }
  static T cos(T x) { return std::cos(x); }
  static T sqrt(T x) { return std::sqrt(x); }
  static T abs(T x) { return std::abs(x); }
  static T atan(T y, T x) { return std::atan2(y, x); }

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
