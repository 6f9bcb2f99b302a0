// The built-in parameter encodings (kernel.hpp: ParamsEncoding): each built on the host in double
// and rounded once to float, so that shaders only multiply and add.
#include <array>
#include <cmath>

#include "kernels/kernel.hpp"

namespace rotbench {
namespace {

PointParams no_params(const Transform&) { return {}; }

PointParams matrix_params(const Transform& t) {
  const glm::dmat3 m = glm::mat3_cast(t.rotation);
  return {glm::vec4(glm::vec3(m[0]), 0), glm::vec4(glm::vec3(m[1]), 0),
          glm::vec4(glm::vec3(m[2]), 0), glm::vec4(0)};
}

// M = [R t; 0 1], column-major.
PointParams affine_params(const Transform& t) {
  PointParams p = matrix_params(t);
  p[3] = glm::vec4(glm::vec3(t.translation), 1);
  return p;
}

PointParams quaternion_params(const Transform& t) {
  const glm::dquat& q = t.rotation;
  return {glm::vec4(static_cast<float>(q.x), static_cast<float>(q.y), static_cast<float>(q.z),
                    static_cast<float>(q.w)),
          glm::vec4(0), glm::vec4(0), glm::vec4(0)};
}

// Axis k and angle t of q = cos(t/2) + sin(t/2) k, with cos t and sin t taken in double.
PointParams axis_angle_params(const Transform& transform) {
  const glm::dquat& q = transform.rotation;
  const glm::dvec3 u{q.x, q.y, q.z};
  const double s = glm::length(u);
  const glm::dvec3 k = s > 0 ? u / s : glm::dvec3(1, 0, 0);
  const double t = 2 * std::atan2(s, q.w);
  return {glm::vec4(glm::vec3(k), static_cast<float>(std::cos(t))),
          glm::vec4(static_cast<float>(std::sin(t)), 0, 0, 0), glm::vec4(0), glm::vec4(0)};
}

// The 2D kernels take rotations about z (math::rotation_about_z): t = 2 atan2(q.z, q.w).
glm::dvec2 unit_complex(const glm::dquat& q) {
  const double t = 2 * std::atan2(q.z, q.w);
  return {std::cos(t), std::sin(t)};
}

PointParams matrix2_params(const Transform& t) {
  const glm::dvec2 z = unit_complex(t.rotation);
  return {glm::vec4(glm::dvec4(z.x, z.y, -z.y, z.x)), glm::vec4(0), glm::vec4(0), glm::vec4(0)};
}

PointParams complex_params(const Transform& t) {
  const glm::dvec2 z = unit_complex(t.rotation);
  return {glm::vec4(glm::dvec4(z.x, z.y, 0, 0)), glm::vec4(0), glm::vec4(0), glm::vec4(0)};
}

}  // namespace

namespace encodings {

const ParamsEncoding none{.name = "none", .layout = "nothing", .encode = no_params};
const ParamsEncoding mat3{.name = "mat3",
                          .dim = 3,
                          .layout = "params[0..2].xyz: the columns of R",
                          .encode = matrix_params};
const ParamsEncoding mat4{.name = "mat4",
                          .dim = 3,
                          .layout = "params[0..3]: the columns of M = [R t; 0 1]",
                          .encode = affine_params,
                          .translates = true};
const ParamsEncoding quaternion{.name = "quaternion",
                                .dim = 3,
                                .layout = "params[0] = (x, y, z, w): q = w + xi + yj + zk",
                                .encode = quaternion_params};
const ParamsEncoding axis_angle{
    .name = "axis_angle",
    .dim = 3,
    .layout = "params[0] = (k, cos t), params[1].x = sin t: t about the unit axis k",
    .encode = axis_angle_params};
const ParamsEncoding mat2{.name = "mat2",
                          .dim = 2,
                          .layout = "params[0] = (cos t, sin t, -sin t, cos t): R's columns",
                          .encode = matrix2_params};
const ParamsEncoding unit_complex{.name = "unit_complex",
                                  .dim = 2,
                                  .layout = "params[0].xy = (cos t, sin t): z = e^(it)",
                                  .encode = complex_params};

}  // namespace encodings

namespace {

constexpr std::array kEncodings{&encodings::none,        &encodings::mat3,       &encodings::mat4,
                                &encodings::quaternion,  &encodings::axis_angle, &encodings::mat2,
                                &encodings::unit_complex};

}  // namespace

std::span<const ParamsEncoding* const> params_encodings() { return kEncodings; }

const ParamsEncoding* find_params_encoding(std::string_view name) {
  for (const ParamsEncoding* e : kEncodings) {
    if (e->name == name) return e;
  }
  return nullptr;
}

}  // namespace rotbench
