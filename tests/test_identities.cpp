// The lecture's identities, checked on the library the kernels run (rotation.glsl through
// math/glsl.hpp, in double) against independent formulas: the lecture's own component forms
// and matrices, and GLM.
#include <gtest/gtest.h>

#include <numbers>

#include <glm/gtc/quaternion.hpp>
#include <glm/gtx/rotate_vector.hpp>

#include "accuracy/inputs.hpp"
#include "math/glsl.hpp"
#include "math/oracle.hpp"

namespace rotbench {
namespace {

using Lib = math::Glsl<double>;
using glm::dmat2;
using glm::dmat3;
using glm::dvec2;
using glm::dvec3;
using glm::dvec4;
constexpr double kTol = 1e-14;
constexpr double kPi = std::numbers::pi;

// Quaternions as dvec4(x, y, z, w): 1 = (0,0,0,1), i = (1,0,0,0), ...
const dvec4 kOne{0, 0, 0, 1}, kI{1, 0, 0, 0}, kJ{0, 1, 0, 0}, kK{0, 0, 1, 0};

void expect_near(const dvec4& a, const dvec4& b, double tol = kTol) {
  for (int c = 0; c < 4; ++c) EXPECT_NEAR(a[c], b[c], tol) << "component " << c;
}
void expect_near(const dvec3& a, const dvec3& b, double tol = kTol) {
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(a[c], b[c], tol) << "component " << c;
}
void expect_near(const dmat3& a, const dmat3& b, double tol = kTol) {
  for (int c = 0; c < 3; ++c) expect_near(a[c], b[c], tol);
}

dvec4 as_vec4(const glm::dquat& q) { return {q.x, q.y, q.z, q.w}; }

// The lecture's axis-angle matrix, written out entry by entry (row i, column j).
dmat3 lecture_axis_angle_matrix(const dvec3& u, double t) {
  const double c = std::cos(t), s = std::sin(t), k = 1 - c;
  dmat3 m;
  m[0][0] = c + u.x * u.x * k;
  m[1][0] = u.x * u.y * k - u.z * s;
  m[2][0] = u.x * u.z * k + u.y * s;
  m[0][1] = u.y * u.x * k + u.z * s;
  m[1][1] = c + u.y * u.y * k;
  m[2][1] = u.y * u.z * k - u.x * s;
  m[0][2] = u.z * u.x * k - u.y * s;
  m[1][2] = u.z * u.y * k + u.x * s;
  m[2][2] = c + u.z * u.z * k;
  return m;
}

dmat3 lecture_rx(double t) {
  return glm::transpose(dmat3(1, 0, 0, 0, std::cos(t), -std::sin(t), 0, std::sin(t), std::cos(t)));
}
dmat3 lecture_ry(double t) {
  return glm::transpose(dmat3(std::cos(t), 0, std::sin(t), 0, 1, 0, -std::sin(t), 0, std::cos(t)));
}
dmat3 lecture_rz(double t) {
  return glm::transpose(dmat3(std::cos(t), -std::sin(t), 0, std::sin(t), std::cos(t), 0, 0, 0, 1));
}

TEST(Hamilton, UnitsSquareToMinusOneAndIjkIsMinusOne) {
  Lib lib;
  expect_near(lib.quat_multiply(kI, kI), -kOne);
  expect_near(lib.quat_multiply(kJ, kJ), -kOne);
  expect_near(lib.quat_multiply(kK, kK), -kOne);
  expect_near(lib.quat_multiply(lib.quat_multiply(kI, kJ), kK), -kOne);
  // ...and the product does not commute: ij = k, ji = -k.
  expect_near(lib.quat_multiply(kI, kJ), kK);
  expect_near(lib.quat_multiply(kJ, kI), -kK);
}

TEST(Hamilton, ScalarVectorFormEqualsComponentFormula) {
  Lib lib;
  Random random(7);
  for (int trial = 0; trial < 100; ++trial) {
    const double a1 = random.uniform(-2, 2), b1 = random.uniform(-2, 2), c1 = random.uniform(-2, 2),
                 d1 = random.uniform(-2, 2);
    const double a2 = random.uniform(-2, 2), b2 = random.uniform(-2, 2), c2 = random.uniform(-2, 2),
                 d2 = random.uniform(-2, 2);
    // The lecture's "Quaternion Product in Components".
    const dvec4 expected{
        a1 * b2 + b1 * a2 + c1 * d2 - d1 * c2, a1 * c2 - b1 * d2 + c1 * a2 + d1 * b2,
        a1 * d2 + b1 * c2 - c1 * b2 + d1 * a2, a1 * a2 - b1 * b2 - c1 * c2 - d1 * d2};
    expect_near(lib.quat_multiply({b1, c1, d1, a1}, {b2, c2, d2, a2}), expected, 1e-13);
  }
}

TEST(Hamilton, PureImaginaryProductIsCrossMinusDot) {
  Lib lib;
  const dvec3 u{0.3, -1.2, 2.0}, v{-0.7, 0.4, 1.1};
  expect_near(lib.quat_multiply(dvec4(u, 0), dvec4(v, 0)),
              dvec4(glm::cross(u, v), -glm::dot(u, v)));
}

TEST(Rotation, SandwichEqualsLectureMatrixEqualsGlmMat3Cast) {
  Lib lib;
  Random random(11);
  for (int trial = 0; trial < 50; ++trial) {
    const glm::dquat q = uniform_rotation(random);
    const double t = 2 * std::atan2(glm::length(dvec3(q.x, q.y, q.z)), q.w);
    const dvec3 u = glm::normalize(dvec3(q.x, q.y, q.z));
    // q = cos(t/2) + sin(t/2) u, the lecture's axis-angle quaternion.
    expect_near(as_vec4(q), dvec4(std::sin(t / 2) * u, std::cos(t / 2)), 1e-14);
    const dmat3 lecture = lecture_axis_angle_matrix(u, t);
    expect_near(lecture, glm::mat3_cast(q), 1e-14);
    const dvec3 v{random.uniform(-1, 1), random.uniform(-1, 1), random.uniform(-1, 1)};
    expect_near(lib.quat_rotate_sandwich(as_vec4(q), v), lecture * v, 1e-14);
    expect_near(lib.quat_rotate_fast(as_vec4(q), v), lecture * v, 1e-14);
    expect_near(lib.rodrigues_rotate(u, std::cos(t), std::sin(t), v), lecture * v, 1e-14);
  }
}

TEST(Rotation, ComplexMultiplyEqualsTwoByTwoMatrix) {
  Lib lib;
  Random random(3);
  for (int trial = 0; trial < 50; ++trial) {
    const double t = random.uniform(-kPi, kPi);
    const dvec2 v{random.uniform(-1, 1), random.uniform(-1, 1)};
    // The lecture's [cos -sin; sin cos], column-major.
    const dmat2 m(std::cos(t), std::sin(t), -std::sin(t), std::cos(t));
    const dvec2 z = lib.complex_multiply({std::cos(t), std::sin(t)}, v);
    EXPECT_NEAR(z.x, (m * v).x, kTol);
    EXPECT_NEAR(z.y, (m * v).y, kTol);
  }
}

TEST(Rotation, ThreeDimensionalOrderMattersTwoDimensionalDoesNot) {
  const double q = kPi / 2;
  const dmat3 y_then_z =
      lecture_rz(q) * lecture_ry(q);  // column vectors: the first applied is rightmost
  const dmat3 z_then_y = lecture_ry(q) * lecture_rz(q);
  // Hand-derived: Rz Ry sends x to -z... compare a column that differs.
  expect_near(y_then_z * dvec3(1, 0, 0), dvec3(0, 0, -1));
  expect_near(z_then_y * dvec3(1, 0, 0), dvec3(0, 1, 0));
  Lib lib;
  const dvec2 v{0.3, 0.8};
  const dvec2 a{std::cos(0.4), std::sin(0.4)}, b{std::cos(1.3), std::sin(1.3)};
  const dvec2 ab = lib.complex_multiply(a, lib.complex_multiply(b, v));
  const dvec2 ba = lib.complex_multiply(b, lib.complex_multiply(a, v));
  EXPECT_NEAR(ab.x, ba.x, kTol);
  EXPECT_NEAR(ab.y, ba.y, kTol);
}

TEST(Rotation, QAndMinusQRotateAlike) {
  Lib lib;
  Random random(5);
  for (int trial = 0; trial < 20; ++trial) {
    const dvec4 q = as_vec4(uniform_rotation(random));
    const dvec3 v{0.5, -0.25, 2};
    expect_near(lib.quat_rotate_sandwich(q, v), lib.quat_rotate_sandwich(-q, v));
    expect_near(lib.quat_rotate_fast(q, v), lib.quat_rotate_fast(-q, v));
  }
}

TEST(Rotation, QuaternionCompositionMatchesMatrixProduct) {
  Lib lib;
  Random random(9);
  for (int trial = 0; trial < 20; ++trial) {
    const glm::dquat p = uniform_rotation(random), q = uniform_rotation(random);
    const dvec4 pq = lib.quat_multiply(as_vec4(p), as_vec4(q));
    const glm::dquat composed(pq.w, pq.x, pq.y, pq.z);
    expect_near(glm::mat3_cast(composed), glm::mat3_cast(p) * glm::mat3_cast(q), 1e-14);
  }
}

TEST(Rotation, LectureEulerProductIsRxRyRz) {
  // The lecture's closed form of Rx Ry Rz, entry (row 1, column 2) = -cos(ty) sin(tx), etc.
  const double tx = 0.3, ty = -0.7, tz = 1.1;
  const dmat3 r = lecture_rx(tx) * lecture_ry(ty) * lecture_rz(tz);
  EXPECT_NEAR(r[0][0], std::cos(ty) * std::cos(tz), kTol);
  EXPECT_NEAR(r[2][0], std::sin(ty), kTol);
  EXPECT_NEAR(r[2][1], -std::cos(ty) * std::sin(tx), kTol);
  EXPECT_NEAR(r[2][2], std::cos(tx) * std::cos(ty), kTol);
  // At ty = pi/2 only tx + tz matters (gimbal lock).
  const dmat3 a = lecture_rx(0.2) * lecture_ry(kPi / 2) * lecture_rz(0.5);
  const dmat3 b = lecture_rx(0.6) * lecture_ry(kPi / 2) * lecture_rz(0.1);
  expect_near(a, b, 1e-14);
}

TEST(Oracle, TwoDimensionalRotationsAreRotationsAboutZ) {
  const glm::dquat q = math::rotation_about_z(0.9);
  expect_near(math::oracle_rotate(q, {1, 0, 0}), dvec3(std::cos(0.9), std::sin(0.9), 0));
}

}  // namespace
}  // namespace rotbench
