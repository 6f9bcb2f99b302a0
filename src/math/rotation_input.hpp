// Rotations given by a user, checked before anything uses them: a matrix must be a rotation
// (orthogonal, det = +1) to within float rounding, and is converted by Shepperd's method in
// double. Anything else is an Error(usage) that says what is wrong, never a silent wrong number.
#pragma once

#include <cmath>
#include <cstdio>
#include <string>

#include <glm/glm.hpp>
#include <glm/gtc/quaternion.hpp>

#include "common/error.hpp"
#include "math/glsl.hpp"

namespace rotbench::math {

// ||R^T R - I||_F above this is not float rounding of a rotation (that is ~1e-7).
inline constexpr double kOrthogonalityTolerance = 1e-5;

inline glm::dquat rotation_from_matrix(const glm::dmat3& m, const std::string& what) {
  auto fail = [&](const char* fmt, double value) {
    char buf[160];
    std::snprintf(buf, sizeof buf, fmt, value);
    throw Error(ExitCode::usage, what + ": " + buf);
  };
  for (int c = 0; c < 3; ++c) {
    for (int r = 0; r < 3; ++r) {
      if (!std::isfinite(m[c][r])) fail("entry %g is not finite", m[c][r]);
    }
  }
  const double det = glm::determinant(m);
  if (!(det > 0)) fail("det = %g: not a rotation (a reflection or singular)", det);
  const glm::dmat3 e = glm::transpose(m) * m - glm::dmat3(1);
  double sum = 0;
  for (int c = 0; c < 3; ++c) sum += glm::dot(e[c], e[c]);
  if (std::sqrt(sum) > kOrthogonalityTolerance) {
    fail("||R^T R - I|| = %g: not orthogonal", std::sqrt(sum));
  }
  const glm::dvec4 q = Glsl<double>{}.mat3_to_quat(m);
  return glm::normalize(glm::dquat(q.w, q.x, q.y, q.z));
}

}  // namespace rotbench::math
