// The lecture's claims about rotations, checked on the CPU in double against hand-derived
// matrices and independent formulas (GLM), through the very shaders/lib functions the kernels
// run (math/glsl.hpp instantiated in double).
#include <gtest/gtest.h>

#include <numbers>

#include <glm/gtc/matrix_transform.hpp>

#include "accuracy/inputs.hpp"
#include "catalogue/catalogue.hpp"
#include "math/euler.hpp"
#include "math/glsl.hpp"
#include "math/rotation_input.hpp"

namespace rotbench {
namespace {

using D = math::Glsl<double>;
constexpr double kPi = std::numbers::pi;

double max_diff(const glm::dmat3& a, const glm::dmat3& b) {
  double m = 0;
  for (int c = 0; c < 3; ++c) {
    for (int r = 0; r < 3; ++r) m = std::max(m, std::abs(a[c][r] - b[c][r]));
  }
  return m;
}

// Rows as written on paper; GLM is column-major.
glm::dmat3 rows(double a, double b, double c, double d, double e, double f, double g, double h,
                double i) {
  return glm::transpose(glm::dmat3(a, b, c, d, e, f, g, h, i));
}

glm::dmat3 euler(int a, int b, int c, glm::dvec3 t) { return D{}.euler_to_mat3(a, b, c, t); }

// "Rotate 90 degrees around Y, then around Z, then around X" against "around Z, then Y, then X":
// about fixed axes, the first rotation is the rightmost factor.
TEST(Lecture, WaterBottleOrderMatters) {
  const double q = kPi / 2;
  const glm::dmat3 y_z_x = euler(0, 2, 1, {q, q, q});  // Rx Rz Ry
  const glm::dmat3 z_y_x = euler(0, 1, 2, {q, q, q});  // Rx Ry Rz
  EXPECT_LT(max_diff(y_z_x, rows(0, -1, 0, 1, 0, 0, 0, 0, 1)), 1e-15);
  EXPECT_LT(max_diff(z_y_x, rows(0, 0, 1, 0, -1, 0, 1, 0, 0)), 1e-15);
  EXPECT_GT(max_diff(y_z_x, z_y_x), 0.5);  // entries differ by 1
  // 2D rotations commute (lecture, "Commutativity of Rotations-2D").
  const glm::dvec2 a = D{}.so2_exp(0.7);
  const glm::dvec2 b = D{}.so2_exp(-2.1);
  EXPECT_EQ(D{}.complex_multiply(a, b), D{}.complex_multiply(b, a));
}

// The lecture's product R = Rx Ry Rz written out entry by entry.
TEST(Lecture, EulerXYZIsTheLecturesProduct) {
  const double x = 0.3, y = -1.1, z = 2.5;
  const double cx = std::cos(x), sx = std::sin(x), cy = std::cos(y), sy = std::sin(y);
  const double cz = std::cos(z), sz = std::sin(z);
  const glm::dmat3 lecture = rows(cy * cz, -cy * sz, sy,                                     //
                                  cz * sx * sy + cx * sz, cx * cz - sx * sy * sz, -cy * sx,  //
                                  -cx * cz * sy + sx * sz, cz * sx + cx * sy * sz, cx * cy);
  EXPECT_LT(max_diff(euler(0, 1, 2, {x, y, z}), lecture), 1e-15);
}

// At theta_y = pi/2, R depends on theta_x + theta_z only (lecture, "Gimbal Lock, continued").
TEST(Lecture, GimbalLockMatrixDependsOnTheSumOnly) {
  for (double s : {0.0, 0.4, -2.0}) {
    const glm::dmat3 locked =
        rows(0, 0, 1, std::sin(s), std::cos(s), 0, -std::cos(s), std::sin(s), 0);
    for (double x : {-1.0, 0.25, 3.0}) {
      EXPECT_LT(max_diff(euler(0, 1, 2, {x, kPi / 2, s - x}), locked), 1e-15);
    }
  }
}

// The angular velocity of each angle, w_k = vee(dR/dt_k R^T), by central differences: at the
// lock w_x and w_z are the same axis and the Jacobian of R has rank 2; elsewhere rank 3.
glm::dmat3 angular_jacobian(glm::dvec3 t) {
  glm::dmat3 j;
  const double h = 1e-6;
  for (int k = 0; k < 3; ++k) {
    glm::dvec3 a = t, b = t;
    a[k] += h;
    b[k] -= h;
    const glm::dmat3 w =
        (euler(0, 1, 2, a) - euler(0, 1, 2, b)) * (1 / (2 * h)) * glm::transpose(euler(0, 1, 2, t));
    j[k] = glm::dvec3(w[1][2], w[2][0], w[0][1]);  // the skew matrix's axial vector
  }
  return j;
}

TEST(Lecture, GimbalLockDropsTheJacobianToRankTwo) {
  const glm::dmat3 locked = angular_jacobian({0.7, kPi / 2, -0.4});
  EXPECT_NEAR(glm::length(glm::cross(locked[0], locked[2])), 0, 1e-8);  // x and z: one axis
  EXPECT_NEAR(glm::determinant(locked), 0, 1e-8);
  EXPECT_NEAR(glm::length(locked[1]), 1, 1e-8);
  const glm::dmat3 free = angular_jacobian({0.7, 0.3, -0.4});
  EXPECT_NEAR(std::abs(glm::determinant(free)), std::cos(0.3), 1e-8);  // |det| = cos theta_y
}

// Every convention, in double: the angles' matrix is the matrix (GLM's rotate()s as the oracle),
// at lock too, where t3 = 0 and the flag is set.
TEST(Euler, ExtractionRoundTripsInEveryConventionIncludingGimbalLock) {
  Random random(3);
  for (const math::EulerOrder& order : math::kEulerOrders) {
    SCOPED_TRACE(std::string(order.name));
    const auto ax = order.intrinsic_axes();
    const double lock = order.proper() ? 0.0 : kPi / 2;
    for (int i = 0; i < 200; ++i) {
      glm::dvec3 t(random.uniform(-kPi, kPi),
                   order.proper() ? random.uniform(0, kPi) : random.uniform(-kPi / 2, kPi / 2),
                   random.uniform(-kPi, kPi));
      if (i % 4 == 0) t.y = (i % 8 == 0 ? 1 : -1) * lock;
      if (i % 4 == 1 && order.proper()) t.y = kPi;
      const glm::dmat3 m = catalogue::euler_matrix(ax, t);
      const glm::dvec4 e = D{}.mat3_to_euler(m, ax[0], ax[1], ax[2]);
      EXPECT_LT(max_diff(catalogue::euler_matrix(ax, glm::dvec3(e)), m), 1e-12) << i;
      const bool at_lock = i % 4 == 0 || (i % 4 == 1 && order.proper());
      EXPECT_EQ(e.w, at_lock ? 1.0 : 0.0) << i;
      if (at_lock) {
        EXPECT_EQ(e.z, 0.0);
      }
    }
  }
}

// Intrinsic "XYZ" is R = Rx(a) Ry(b) Rz(c); extrinsic "xyz" rotates about fixed x, then y, then
// z: R = Rz(c) Ry(b) Rx(a).
TEST(Euler, IntrinsicAndExtrinsicNamesMeanWhatTheySay) {
  const glm::dvec3 t(0.1, 0.2, 0.3);
  const auto rot = [](double a, glm::dvec3 axis) {
    return glm::dmat3(glm::rotate(glm::dmat4(1), a, axis));
  };
  const glm::dvec3 x(1, 0, 0), y(0, 1, 0), z(0, 0, 1);
  const auto intrinsic = *math::parse_euler_order("XYZ");
  const auto extrinsic = *math::parse_euler_order("xyz");
  const auto at = [](const math::EulerOrder& o, glm::dvec3 a) {
    const auto ax = o.intrinsic_axes();
    return euler(ax[0], ax[1], ax[2], o.to_intrinsic(a));
  };
  EXPECT_LT(max_diff(at(intrinsic, t), rot(t.x, x) * rot(t.y, y) * rot(t.z, z)), 1e-15);
  EXPECT_LT(max_diff(at(extrinsic, t), rot(t.z, z) * rot(t.y, y) * rot(t.x, x)), 1e-15);
  EXPECT_FALSE(math::parse_euler_order("XYY").has_value());
}

// Shepperd's method takes each branch: w, x, y, z in turn the largest component.
TEST(Shepperd, EachComponentLargestInTurn) {
  const glm::dvec3 axis = glm::normalize(glm::dvec3(0.3, -0.2, 0.1));
  const std::array<glm::dquat, 4> cases{
      glm::angleAxis(0.4, axis),                                      // w
      glm::angleAxis(2.9, glm::normalize(glm::dvec3(1, 0.2, 0.1))),   // x
      glm::angleAxis(3.0, glm::normalize(glm::dvec3(0.1, -1, 0.3))),  // y
      glm::angleAxis(kPi, glm::normalize(glm::dvec3(0.2, 0.1, 1)))};  // z, a half turn
  for (int largest = 0; largest < 4; ++largest) {
    const glm::dquat q = cases[static_cast<std::size_t>(largest)];
    const glm::dvec4 got = D{}.mat3_to_quat(glm::mat3_cast(q));
    const glm::dvec4 want(q.x, q.y, q.z, q.w);
    const int component = largest == 0 ? 3 : largest - 1;
    for (int c = 0; c < 4; ++c) {
      if (c != component) {
        EXPECT_LT(std::abs(want[c]), std::abs(want[component]));
      }
    }
    EXPECT_GT(got[component], 0);  // the sign of the largest component
    EXPECT_LT(std::min(glm::length(got - want), glm::length(got + want)), 1e-15) << largest;
  }
}

TEST(Shepperd, UserMatricesThatAreNotRotationsAreRejected) {
  const glm::dmat3 r = glm::mat3_cast(glm::angleAxis(1.0, glm::dvec3(0, 0.6, 0.8)));
  EXPECT_NO_THROW(math::rotation_from_matrix(r, "--matrix"));
  const auto rejects = [](const glm::dmat3& m, const char* says) {
    try {
      math::rotation_from_matrix(m, "--matrix");
      ADD_FAILURE() << "accepted";
    } catch (const Error& e) {
      EXPECT_EQ(e.code(), ExitCode::usage);
      EXPECT_NE(std::string(e.what()).find(says), std::string::npos) << e.what();
    }
  };
  rejects(-r, "det = -1");  // a reflection
  rejects(glm::dmat3(0), "det = 0");
  rejects(r * 1.01, "not orthogonal");
  glm::dmat3 nan = r;
  nan[1][1] = std::nan("");
  rejects(nan, "not finite");
}

// The distance between two rotations is the angle of the rotation from one to the other: a turn
// by t about any axis is t from the identity and from its own negative's, at any t in [0, pi].
TEST(RotationDistance, IsTheAngleOfTheRelativeRotation) {
  Random random(11);
  for (double t : {0.0, 1e-7, 0.5, 2.0, 3.14159}) {
    const glm::dquat r = uniform_rotation(random);
    const glm::dvec3 k = glm::normalize(glm::dvec3(r.x, r.y, r.z));
    const glm::dquat q = r * glm::angleAxis(t, k);
    EXPECT_NEAR(catalogue::rotation_distance(r, q), t, 1e-12);
    EXPECT_NEAR(catalogue::rotation_distance(-r, 3.0 * q), t, 1e-12);
  }
}

// SLERP (Shoemake): on the shorter arc, at constant angular speed, q0 at t = 0, q1 at t = 1,
// and q1 = -q0 is no motion at all.
TEST(Slerp, ConstantSpeedShortestPathAndEdgeCases) {
  Random random(5);
  for (int i = 0; i < 100; ++i) {
    const glm::dquat a = uniform_rotation(random);
    const glm::dquat b = uniform_rotation(random);
    const glm::dvec4 q0(a.x, a.y, a.z, a.w), q1(b.x, b.y, b.z, b.w);
    const double total = catalogue::rotation_distance(a, b);
    for (double t : {0.0, 0.25, 0.5, 1.0}) {
      const glm::dvec4 s = D{}.quat_slerp(q0, q1, t);
      const glm::dquat sq(s.w, s.x, s.y, s.z);
      EXPECT_NEAR(catalogue::rotation_distance(a, sq), t * total, 1e-12);
      const glm::dquat o = catalogue::slerp(a, b, t);
      EXPECT_LT(glm::length(glm::dvec4(o.x, o.y, o.z, o.w) - s), 1e-14);
    }
    EXPECT_LT(glm::length(D{}.quat_slerp(q0, -q0, 0.7) - q0), 1e-15);
    EXPECT_LT(glm::length(D{}.quat_slerp(q0, q0, 0.3) - q0), 1e-15);
  }
}

// NLERP follows the same arc at a speed that varies along t: slow at the ends, fast in the middle.
TEST(Slerp, NlerpSpeedIsNotUniform) {
  const glm::dvec4 q0(0, 0, 0, 1);
  const glm::dvec4 q1(0, 0, std::sin(1.2), std::cos(1.2));  // 2.4 rad apart as rotations
  const auto angle = [&](double t) {
    const glm::dvec4 s = D{}.quat_nlerp(q0, q1, t);
    return 2 * std::atan2(s.z, s.w);
  };
  const double h = 1e-3;
  const double end_speed = angle(h) / h;
  const double mid_speed = (angle(0.5 + h) - angle(0.5 - h)) / (2 * h);
  EXPECT_GT(mid_speed / end_speed, 1.3);
  EXPECT_NEAR(angle(0.5), 1.2, 1e-12);  // the midpoint is on the SLERP path
}

// exp and log: inverse for |w| < pi; log picks the shorter vector (|w| <= pi) and gives q and -q
// the same answer; both are smooth across their Taylor switches.
TEST(ExpLog, InverseShortestAndContinuousAcrossTheTaylorSwitch) {
  Random random(9);
  for (int i = 0; i < 200; ++i) {
    const glm::dquat r = uniform_rotation(random);
    const glm::dvec3 k = glm::normalize(glm::dvec3(r.x, r.y, r.z));
    const glm::dvec3 w = k * random.uniform(0, kPi * 0.999);
    const glm::dvec4 q = D{}.so3_exp(w);
    EXPECT_LT(glm::length(D{}.so3_log(q) - w), 1e-14);
    EXPECT_LT(glm::length(D{}.so3_log(-q) - w), 1e-14);
    const glm::dquat g = glm::angleAxis(glm::length(w), k);
    EXPECT_LT(glm::length(q - glm::dvec4(g.x, g.y, g.z, g.w)), 1e-15);
    // Past pi, log returns the same rotation the short way round.
    const glm::dvec3 long_way = k * (2 * kPi - glm::length(w));
    EXPECT_LT(glm::length(D{}.so3_log(D{}.so3_exp(long_way)) + w), 1e-13);
  }
  for (double t : {0x1p-7 * (1 - 1e-12), 0x1p-7, 0x1p-7 * (1 + 1e-12)}) {
    const glm::dvec4 q = D{}.so3_exp(glm::dvec3(t, 0, 0));
    EXPECT_NEAR(q.x, std::sin(t / 2), 1e-18);
    EXPECT_NEAR(q.w, std::cos(t / 2), 1e-16);
  }
  EXPECT_EQ(D{}.so3_exp(glm::dvec3(0)), glm::dvec4(0, 0, 0, 1));
  const glm::dvec3 half = D{}.so3_log(glm::dvec4(0.6, 0, 0.8, -0.0));  // w = -0.0: a half turn
  EXPECT_NEAR(glm::length(half), kPi, 1e-15);
  EXPECT_EQ(D{}.so3_log(glm::dvec4(0, 0, 0, 1)), glm::dvec3(0));
  EXPECT_NEAR(D{}.so2_log(D{}.so2_exp(3.0)), 3.0, 1e-15);
}

}  // namespace
}  // namespace rotbench
