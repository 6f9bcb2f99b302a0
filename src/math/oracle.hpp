// The float64 oracle: every kernel's output is compared with GLM's quaternion-to-matrix
// conversion evaluated in double, a formula rotbench does not write itself, so a mistake in
// rotation.glsl cannot hide in both the kernel and its reference.
#pragma once

#include <glm/glm.hpp>
#include <glm/gtc/quaternion.hpp>

namespace rotbench::math {

// A 2D rotation by t is the 3D rotation by t about z; 2D points are (x, y, 0).
inline glm::dvec3 oracle_rotate(const glm::dquat& q, const glm::dvec3& v) {
  return glm::mat3_cast(q) * v;
}

// The rotation about z by t, as a unit quaternion (cos(t/2), 0, 0, sin(t/2)).
inline glm::dquat rotation_about_z(double t) {
  return {std::cos(t / 2), 0.0, 0.0, std::sin(t / 2)};
}

}  // namespace rotbench::math
