// The GLSL rotation library (shaders/lib/rotation.glsl) compiled as C++ over GLM.
//
// rotation.glsl is written in the common subset of GLSL and C++/GLM, so including it inside this
// template gives the CPU references the very formulas the kernels run: Glsl<float> is a kernel's
// float CPU reference, Glsl<double> the same formula in double. Neither is the oracle; that is
// GLM's own mat3_cast in double (oracle.hpp).
#pragma once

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

  // NOLINTBEGIN: GLSL text, formatted and named as a shader.
#include "rotation.glsl"
  // NOLINTEND
};

}  // namespace rotbench::math
