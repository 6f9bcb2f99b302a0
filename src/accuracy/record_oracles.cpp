#include "accuracy/record_oracles.hpp"

#include <algorithm>
#include <cmath>
#include <complex>
#include <limits>
#include <numbers>

#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtx/orthonormalize.hpp>

#include "accuracy/error_stats.hpp"
#include "accuracy/inputs.hpp"
#include "math/glsl.hpp"
#include "math/oracle.hpp"

namespace rotbench::oracle {

namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kInf = std::numeric_limits<double>::infinity();

double to_float(double x) { return static_cast<double>(static_cast<float>(x)); }

// Appends values rounded to float (the device's input) or kept in double.
template <typename Real = float>
void push(std::vector<double>& v, std::initializer_list<double> values) {
  for (double x : values) v.push_back(static_cast<double>(static_cast<Real>(x)));
}
void push_truth(std::vector<double>& v, const glm::dquat& q) {
  v.insert(v.end(), {q.x, q.y, q.z, q.w});
}

glm::dquat quat_at(const double* p) { return {p[3], p[0], p[1], p[2]}; }  // (x, y, z, w) -> GLM
glm::dvec3 vec3_at(const double* p) { return {p[0], p[1], p[2]}; }
glm::dmat3 mat3_at(const double* p) { return {vec3_at(p), vec3_at(p + 3), vec3_at(p + 6)}; }

double max_abs_diff(const glm::dmat3& a, const glm::dmat3& b) {
  double m = 0;
  for (int c = 0; c < 3; ++c) {
    for (int r = 0; r < 3; ++r) m = std::max(m, std::abs(a[c][r] - b[c][r]));
  }
  return m;
}

// |q - p| for the unit quaternions q and p up to sign (q and -q are one rotation).
double quat_distance_up_to_sign(const glm::dquat& q, const glm::dquat& p) {
  const glm::dvec4 a(q.x, q.y, q.z, q.w);
  const glm::dvec4 b(p.x, p.y, p.z, p.w);
  return std::min(glm::length(a - b), glm::length(a + b));
}

double quat_distance(const glm::dquat& q, const glm::dquat& p) {
  return glm::length(glm::dvec4(q.x - p.x, q.y - p.y, q.z - p.z, q.w - p.w));
}

// GLM's angleAxis, with the identity for a zero angle (where the axis is arbitrary).
glm::dquat rotation_of_vector(const glm::dvec3& w) {
  const double t = glm::length(w);
  return t == 0 ? glm::dquat(1, 0, 0, 0) : glm::angleAxis(t, w / t);
}

// The inputs' hard cases: the identity, half turns about the axes (each of x, y, z the largest
// quaternion component in turn), a half turn with w = -0.0, near-identity and near-half turns.
std::vector<glm::dquat> special_rotations() {
  const glm::dvec3 diagonal = glm::normalize(glm::dvec3(1, -2, 3));
  return {glm::dquat(1, 0, 0, 0),         glm::dquat(0, 1, 0, 0),
          glm::dquat(0, 0, 1, 0),         glm::dquat(0, 0, 0, 1),
          glm::dquat(-0.0, 0.6, 0, 0.8),  glm::angleAxis(kPi, diagonal),
          glm::angleAxis(1e-6, diagonal), glm::angleAxis(kPi - 1e-6, diagonal),
          glm::dquat(-1, 0, 0, 0),        glm::angleAxis(2.0, diagonal) * -1.0};
}

// A uniformly random unit axis: the vector part of a uniform rotation, normalised.
glm::dvec3 random_axis(Random& random) {
  const glm::dquat q = uniform_rotation(random);
  return glm::normalize(glm::dvec3(q.x, q.y, q.z));
}

std::vector<glm::dquat> rotations(std::size_t n, std::uint64_t seed) {
  std::vector<glm::dquat> out = special_rotations();
  out.resize(std::min(n, out.size()));
  Random random(seed);
  while (out.size() < n) out.push_back(uniform_rotation(random));
  return out;
}

}  // namespace

double rotation_distance(glm::dquat a, glm::dquat b) {
  a = glm::normalize(a);
  b = glm::normalize(b);
  if (glm::dot(a, b) < 0) b = -b;
  const glm::dvec4 u(a.x, a.y, a.z, a.w);
  const glm::dvec4 v(b.x, b.y, b.z, b.w);
  return 2 * std::atan2(glm::length(u - v), glm::length(u + v));
}

// --- per-point rotations -----------------------------------------------------------------------

template <Storage S>
Records per_point_inputs(std::size_t n, const RecordParams&, std::uint64_t seed) {
  constexpr bool planar = S == Storage::complex || S == Storage::mat2;
  const int dim = planar ? 2 : 3;
  Records r;
  r.count = n;
  std::vector<glm::vec3> points = random_points(n, dim, seed);
  const auto special = special_points(dim);
  std::copy_n(special.begin(), std::min(n, special.size()), points.begin());
  Random random(seed + 1);
  const std::vector<glm::dquat> qs = rotations(n, seed + 2);
  for (std::size_t i = 0; i < n; ++i) {
    const glm::vec3 p = points[i];
    if (planar) {
      push(r.in0, {p.x, p.y});
    } else {
      push(r.in0, {p.x, p.y, p.z});
    }
    glm::dquat q = qs[i];
    if constexpr (S == Storage::mat3) {
      const glm::dmat3 m = glm::mat3_cast(q);
      push(r.in1,
           {m[0][0], m[0][1], m[0][2], m[1][0], m[1][1], m[1][2], m[2][0], m[2][1], m[2][2]});
    } else if constexpr (S == Storage::quat) {
      push(r.in1, {q.x, q.y, q.z, q.w});
    } else if constexpr (S == Storage::axis_angle) {
      // Not glm::angle(q), which takes asin for |w| near 1 and so assumes w >= 0.
      const double s = glm::length(glm::dvec3(q.x, q.y, q.z));
      const double t = 2 * std::atan2(s, q.w);
      const glm::dvec3 k = s == 0 ? glm::dvec3(1, 0, 0) : glm::dvec3(q.x, q.y, q.z) / s;
      push(r.in1, {k.x, k.y, k.z, t});
    } else if constexpr (S == Storage::euler_xyz) {
      // The stored angles are exact: the truth is their rotation, by GLM's rotate().
      const glm::dvec3 t(to_float(random.uniform(-kPi, kPi)),
                         to_float(random.uniform(-kPi / 2, kPi / 2)),
                         to_float(random.uniform(-kPi, kPi)));
      push(r.in1, {t.x, t.y, t.z});
      q = glm::quat_cast(euler_matrix({0, 1, 2}, t));
    } else {
      const double t = random.uniform(-kPi, kPi);
      q = math::rotation_about_z(t);
      if constexpr (S == Storage::complex) {
        push(r.in1, {std::cos(t), std::sin(t)});
      } else {
        push(r.in1, {std::cos(t), std::sin(t), -std::sin(t), std::cos(t)});
      }
    }
    push_truth(r.truth, q);
  }
  return r;
}

template Records per_point_inputs<Storage::mat3>(std::size_t, const RecordParams&, std::uint64_t);
template Records per_point_inputs<Storage::quat>(std::size_t, const RecordParams&, std::uint64_t);
template Records per_point_inputs<Storage::axis_angle>(std::size_t, const RecordParams&,
                                                       std::uint64_t);
template Records per_point_inputs<Storage::euler_xyz>(std::size_t, const RecordParams&,
                                                      std::uint64_t);
template Records per_point_inputs<Storage::complex>(std::size_t, const RecordParams&,
                                                    std::uint64_t);
template Records per_point_inputs<Storage::mat2>(std::size_t, const RecordParams&, std::uint64_t);

namespace {
// |out - R v| / (eps |v|), as ErrorAccumulator measures the uniform kernels: a zero point must
// stay exactly zero.
double point_error(const glm::dvec3& v, const glm::dquat& q, const glm::dvec3& out) {
  const double d = glm::length(out - math::oracle_rotate(q, v));
  const double len = glm::length(v);
  if (len == 0) return d == 0 ? 0 : kInf;
  return d / (kEps * len);
}
}  // namespace

double per_point_error(const RecordParams&, const double* in0, const double*, const double* truth,
                       const double* out) {
  return point_error(vec3_at(in0), quat_at(truth), vec3_at(out));
}

double per_point_error_2d(const RecordParams&, const double* in0, const double*,
                          const double* truth, const double* out) {
  return point_error({in0[0], in0[1], 0}, quat_at(truth), {out[0], out[1], 0});
}

// --- conversions -------------------------------------------------------------------------------

RecordParams euler_params(const math::EulerOrder& order) {
  const auto axes = order.intrinsic_axes();
  RecordParams p{};
  for (std::size_t k = 0; k < 3; ++k) p[k] = static_cast<float>(axes[k]);
  return p;
}

glm::dmat3 euler_matrix(const std::array<int, 3>& axes, const glm::dvec3& t) {
  glm::dmat4 m(1);
  for (int k = 0; k < 3; ++k) {
    glm::dvec3 axis(0);
    axis[axes[static_cast<std::size_t>(k)]] = 1;
    m = glm::rotate(m, t[k], axis);
  }
  return glm::dmat3(m);
}

namespace {
std::array<int, 3> axes_of(const RecordParams& p) {
  return {static_cast<int>(p[0]), static_cast<int>(p[1]), static_cast<int>(p[2])};
}

// Angles with the middle one at and near its gimbal-lock values (+-pi/2 for Tait-Bryan orders,
// 0 and pi for proper Euler orders), then random.
std::vector<glm::dvec3> euler_angles(std::size_t n, const std::array<int, 3>& axes,
                                     std::uint64_t seed) {
  const bool proper = axes[0] == axes[2];
  const double lock = proper ? 0 : kPi / 2;
  std::vector<glm::dvec3> out;
  for (double offset : {0.0, 1e-8, -1e-6, 1e-4, -1e-2}) {
    out.emplace_back(0.3, lock + std::abs(offset), -1.1);
    out.emplace_back(-2.0, (proper ? kPi : -kPi / 2) - std::abs(offset), 0.7);
  }
  out.resize(std::min(n, out.size()));
  Random random(seed);
  while (out.size() < n) {
    out.emplace_back(random.uniform(-kPi, kPi),
                     proper ? random.uniform(0, kPi) : random.uniform(-kPi / 2, kPi / 2),
                     random.uniform(-kPi, kPi));
  }
  for (glm::dvec3& t : out) t = glm::dvec3(glm::vec3(t));
  return out;
}
}  // namespace

Records quat_inputs(std::size_t n, const RecordParams&, std::uint64_t seed) {
  Records r;
  r.count = n;
  for (const glm::dquat& q : rotations(n, seed)) {
    push(r.in0, {q.x, q.y, q.z, q.w});
    push_truth(r.truth, q);
  }
  return r;
}

Records matrix_inputs(std::size_t n, const RecordParams&, std::uint64_t seed) {
  Records r;
  r.count = n;
  for (const glm::dquat& q : rotations(n, seed)) {
    const glm::dmat3 m = glm::mat3_cast(q);
    push(r.in0, {m[0][0], m[0][1], m[0][2], m[1][0], m[1][1], m[1][2], m[2][0], m[2][1], m[2][2]});
    push_truth(r.truth, q);
  }
  return r;
}

Records euler_inputs(std::size_t n, const RecordParams& params, std::uint64_t seed) {
  Records r;
  r.count = n;
  for (const glm::dvec3& t : euler_angles(n, axes_of(params), seed)) push(r.in0, {t.x, t.y, t.z});
  return r;
}

Records euler_matrix_inputs(std::size_t n, const RecordParams& params, std::uint64_t seed) {
  Records r;
  r.count = n;
  for (const glm::dvec3& t : euler_angles(n, axes_of(params), seed)) {
    const glm::dmat3 m = euler_matrix(axes_of(params), t);
    push(r.in0, {m[0][0], m[0][1], m[0][2], m[1][0], m[1][1], m[1][2], m[2][0], m[2][1], m[2][2]});
    push_truth(r.truth, glm::quat_cast(m));
  }
  return r;
}

Records axis_angle_inputs(std::size_t n, const RecordParams&, std::uint64_t seed) {
  Records r;
  r.count = n;
  Random random(seed);
  for (std::size_t i = 0; i < n; ++i) {
    const glm::dvec3 k = random_axis(random);
    const double t =
        i < 4 ? std::array{0.0, kPi, -kPi, 2 * kPi}[i] : random.uniform(-2 * kPi, 2 * kPi);
    push(r.in0, {k.x, k.y, k.z, t});
    r.truth.insert(r.truth.end(), {k.x, k.y, k.z, t});
  }
  return r;
}

// Rotation vectors of length 0, sqrt(FLT_MIN), around the Taylor switch at 2^-7, pi - 1e-6,
// pi, above pi and up to 2 pi, then random directions with lengths uniform in [0, pi].
Records rotation_vector_inputs(std::size_t n, const RecordParams&, std::uint64_t seed) {
  const double switch_at = 0x1p-7;
  const std::array lengths{
      0.0,          std::sqrt(static_cast<double>(std::numeric_limits<float>::min())),
      1e-10,        switch_at * (1 - 0x1p-20),
      switch_at,    switch_at * (1 + 0x1p-20),
      kPi - 1e-6,   kPi,
      kPi + 1e-3,   4.0,
      2 * kPi - 0.1};
  Records r;
  r.count = n;
  Random random(seed);
  for (std::size_t i = 0; i < n; ++i) {
    const glm::dvec3 k = random_axis(random);
    const double t = i < lengths.size() ? lengths[i] : random.uniform(0, kPi);
    const glm::dvec3 w = k * t;
    push(r.in0, {w.x, w.y, w.z});
  }
  return r;
}

Records angle_inputs(std::size_t n, const RecordParams&, std::uint64_t seed) {
  Records r;
  r.count = n;
  Random random(seed);
  const std::array special{0.0, kPi, -kPi, kPi / 2, 1e-30, 100.0};
  for (std::size_t i = 0; i < n; ++i)
    push(r.in0, {i < special.size() ? special[i] : random.uniform(-kPi, kPi)});
  return r;
}

Records unit_complex_inputs(std::size_t n, const RecordParams&, std::uint64_t seed) {
  Records r;
  r.count = n;
  Random random(seed);
  const std::array special{0.0, kPi, -kPi, kPi / 2, -kPi / 2, 1e-30};
  for (std::size_t i = 0; i < n; ++i) {
    const double t = i < special.size() ? special[i] : random.uniform(-kPi, kPi);
    push(r.in0, {std::cos(t), std::sin(t)});
  }
  // cos(pi) = -1 and sin(pi) = 1.2e-16 round to (-1, 1.2e-16): the case with the zero imaginary
  // part's sign deciding +pi or -pi comes from an explicit -0.0.
  if (n > 2) r.in0[5] = -0.0;
  return r;
}

double quat_to_mat3_error(const RecordParams&, const double*, const double*, const double* truth,
                          const double* out) {
  return max_abs_diff(mat3_at(out), glm::mat3_cast(quat_at(truth))) / kEps;
}

double mat3_to_quat_error(const RecordParams&, const double*, const double*, const double* truth,
                          const double* out) {
  return quat_distance_up_to_sign(quat_at(out), quat_at(truth)) / kEps;
}

double euler_to_mat3_error(const RecordParams& p, const double* in0, const double*, const double*,
                           const double* out) {
  return max_abs_diff(mat3_at(out), euler_matrix(axes_of(p), vec3_at(in0))) / kEps;
}

double euler_to_quat_error(const RecordParams& p, const double* in0, const double*, const double*,
                           const double* out) {
  return quat_distance_up_to_sign(quat_at(out),
                                  glm::quat_cast(euler_matrix(axes_of(p), vec3_at(in0)))) /
         kEps;
}

// The angles are judged by their matrix (at gimbal lock they are not unique); the lock flag must
// be 0 or 1 and the angles in their documented ranges.
double mat3_to_euler_error(const RecordParams& p, const double*, const double*, const double* truth,
                           const double* out) {
  const auto axes = axes_of(p);
  const bool proper = axes[0] == axes[2];
  const double slack = 1e-6;
  const bool middle_ok =
      proper ? (out[1] >= -slack && out[1] <= kPi + slack) : std::abs(out[1]) <= kPi / 2 + slack;
  if ((out[3] != 0 && out[3] != 1) || !middle_ok || std::abs(out[0]) > kPi + slack ||
      std::abs(out[2]) > kPi + slack) {
    return kInf;
  }
  return max_abs_diff(euler_matrix(axes, vec3_at(out)), glm::mat3_cast(quat_at(truth))) / kEps;
}

double axis_angle_to_quat_error(const RecordParams&, const double*, const double*,
                                const double* truth, const double* out) {
  return quat_distance(quat_at(out), glm::angleAxis(truth[3], vec3_at(truth))) / kEps;
}

double quat_to_axis_angle_error(const RecordParams&, const double*, const double*,
                                const double* truth, const double* out) {
  const glm::dvec3 k = vec3_at(out);
  if (std::abs(glm::length(k) - 1) > 1e-5 || out[3] < 0 || out[3] > kPi + 1e-6) return kInf;
  return rotation_distance(glm::angleAxis(out[3], k), quat_at(truth)) / kEps;
}

double so3_exp_error(const RecordParams&, const double* in0, const double*, const double*,
                     const double* out) {
  return quat_distance(quat_at(out), rotation_of_vector(vec3_at(in0))) / kEps;
}

// The rotation of the result against the input's, and the result the shorter vector: |w| <= pi.
double so3_log_error(const RecordParams&, const double*, const double*, const double* truth,
                     const double* out) {
  const glm::dvec3 w = vec3_at(out);
  if (glm::length(w) > kPi * (1 + 1e-6)) return kInf;
  return rotation_distance(rotation_of_vector(w), quat_at(truth)) / kEps;
}

double so2_exp_error(const RecordParams&, const double* in0, const double*, const double*,
                     const double* out) {
  return std::hypot(out[0] - std::cos(in0[0]), out[1] - std::sin(in0[0])) / kEps;
}

double so2_log_error(const RecordParams&, const double* in0, const double*, const double*,
                     const double* out) {
  if (std::abs(out[0]) > kPi * (1 + 1e-6)) return kInf;
  return std::abs(out[0] - std::atan2(in0[1], in0[0])) / kEps;
}

// --- interpolation -----------------------------------------------------------------------------

// q0 and q1 first as the edge cases (q1 = q0, q1 = -q0, q1 within 1e-7 of q0 and of -q0, a half
// turn apart, or 150 degrees for the matrix lerp, whose average of two matrices a half turn
// apart is singular) at t = 0, 1 and 1/2, then random pairs at random t.
std::vector<InterpolationCase> interpolation_cases(std::size_t n, std::uint64_t seed,
                                                   bool half_turn) {
  Random random(seed);
  const glm::dquat a = uniform_rotation(random);
  const glm::dvec3 axis(0, 0.6, 0.8);
  const glm::dquat nudge = glm::angleAxis(2e-7, axis);
  const glm::dquat far = half_turn ? glm::dquat(0, 1, 0, 0) : glm::angleAxis(2.6, axis);
  const std::array<glm::dquat, 5> partners{a, -a, a * nudge, -(a * nudge), a * far};
  std::vector<InterpolationCase> out;
  for (std::size_t i = 0; i < n; ++i) {
    if (i < 3 * partners.size()) {
      out.push_back({a, partners[i / 3], std::array{0.0, 1.0, 0.5}[i % 3]});
    } else {
      const glm::dquat q0 = uniform_rotation(random);
      // Without half turns, pairs are at most 150 degrees apart.
      const glm::dquat q1 = half_turn
                                ? uniform_rotation(random)
                                : q0 * glm::angleAxis(random.uniform(0, 2.6), random_axis(random));
      out.push_back({q0, q1, random.uniform()});
    }
  }
  return out;
}

Records interpolation_inputs(std::size_t n, const RecordParams&, std::uint64_t seed) {
  Records r;
  r.count = n;
  for (const auto& [q0, q1, t] : interpolation_cases(n, seed, true)) {
    push(r.in0, {q0.x, q0.y, q0.z, q0.w, q1.x, q1.y, q1.z, q1.w});
    push(r.in1, {t});
  }
  return r;
}

Records euler_lerp_inputs(std::size_t n, const RecordParams&, std::uint64_t seed) {
  Records r;
  r.count = n;
  math::Glsl<double> lib;
  for (const auto& [q0, q1, t] : interpolation_cases(n, seed, true)) {
    const glm::dvec4 e0 = lib.quat_to_euler(glm::dvec4(q0.x, q0.y, q0.z, q0.w), 0, 1, 2);
    const glm::dvec4 e1 = lib.quat_to_euler(glm::dvec4(q1.x, q1.y, q1.z, q1.w), 0, 1, 2);
    push(r.in0, {e0.x, e0.y, e0.z, e1.x, e1.y, e1.z});
    push(r.in1, {t});
  }
  return r;
}

Records mat3_lerp_inputs(std::size_t n, const RecordParams&, std::uint64_t seed) {
  Records r;
  r.count = n;
  for (const auto& [q0, q1, t] : interpolation_cases(n, seed, false)) {
    for (const glm::dquat& q : {q0, q1}) {
      const glm::dmat3 m = glm::mat3_cast(q);
      push(r.in0,
           {m[0][0], m[0][1], m[0][2], m[1][0], m[1][1], m[1][2], m[2][0], m[2][1], m[2][2]});
    }
    push(r.in1, {t});
  }
  return r;
}

double euler_lerp_error(const RecordParams&, const double* in0, const double* in1, const double*,
                        const double* out) {
  const double t = in1[0];
  const glm::dvec3 e = vec3_at(in0) * (1 - t) + vec3_at(in0 + 3) * t;
  return quat_distance_up_to_sign(quat_at(out), glm::quat_cast(euler_matrix({0, 1, 2}, e))) / kEps;
}

double mat3_lerp_error(const RecordParams&, const double* in0, const double* in1, const double*,
                       const double* out) {
  const double t = in1[0];
  const glm::dmat3 m = mat3_at(in0) * (1 - t) + mat3_at(in0 + 9) * t;
  return quat_distance_up_to_sign(quat_at(out), glm::quat_cast(glm::orthonormalize(m))) / kEps;
}

glm::dquat slerp(const glm::dquat& q0, const glm::dquat& q1, double t) {
  const glm::dquat a = glm::normalize(q0);
  glm::dquat d = glm::conjugate(a) * glm::normalize(q1);
  if (d.w < 0) d = -d;  // the shorter arc
  const glm::dvec3 u(d.x, d.y, d.z);
  const double s = glm::length(u);
  if (s == 0) return a;
  const double angle = 2 * std::atan2(s, d.w);
  return a * glm::angleAxis(t * angle, u / s);
}

double slerp_error(const RecordParams&, const double* in0, const double* in1, const double*,
                   const double* out) {
  return quat_distance(quat_at(out), slerp(quat_at(in0), quat_at(in0 + 4), in1[0])) / kEps;
}

double nlerp_error(const RecordParams&, const double* in0, const double* in1, const double*,
                   const double* out) {
  const glm::dvec4 q0(in0[0], in0[1], in0[2], in0[3]);
  glm::dvec4 q1(in0[4], in0[5], in0[6], in0[7]);
  if (glm::dot(q0, q1) < 0) q1 = -q1;
  const glm::dvec4 o = glm::normalize(q0 * (1 - in1[0]) + q1 * in1[0]);
  return glm::length(glm::dvec4(out[0], out[1], out[2], out[3]) - o) / kEps;
}

// --- composition chains ------------------------------------------------------------------------

RecordParams chain_params(int steps, int every) {
  RecordParams p{};
  p[0] = static_cast<float>(steps);
  p[1] = static_cast<float>(every);
  return p;
}

// Steps of random axis and angle in [-pi, pi] (about z for the complex chain); the truth is the
// step's axis and angle as the kernel reads them (computed in double from its rounded record, so
// an f32 chain is judged on its composition, not on the rounding of its step).
template <Storage S, typename Real>
Records chain_inputs(std::size_t n, const RecordParams&, std::uint64_t seed) {
  Records r;
  r.count = n;
  Random random(seed);
  for (std::size_t i = 0; i < n; ++i) {
    if constexpr (S == Storage::complex) {
      const double t = random.uniform(-kPi, kPi);
      push<Real>(r.in0, {std::cos(t), std::sin(t)});
      const double* z = &r.in0[2 * i];
      r.truth.insert(r.truth.end(), {0, 0, 1, std::atan2(z[1], z[0])});
    } else {
      const glm::dquat q = uniform_rotation(random);
      glm::dquat stored;
      if constexpr (S == Storage::quat) {
        push<Real>(r.in0, {q.x, q.y, q.z, q.w});
        stored = glm::normalize(quat_at(&r.in0[4 * i]));
      } else {
        const glm::dmat3 m = glm::mat3_cast(q);
        push<Real>(r.in0, {m[0][0], m[0][1], m[0][2], m[1][0], m[1][1], m[1][2], m[2][0], m[2][1],
                           m[2][2]});
        stored = glm::quat_cast(glm::orthonormalize(mat3_at(&r.in0[9 * i])));
      }
      if (stored.w < 0) stored = -stored;
      const double s = glm::length(glm::dvec3(stored.x, stored.y, stored.z));
      const glm::dvec3 k =
          s > 0 ? glm::dvec3(stored.x, stored.y, stored.z) / s : glm::dvec3(1, 0, 0);
      r.truth.insert(r.truth.end(), {k.x, k.y, k.z, 2 * std::atan2(s, stored.w)});
    }
  }
  return r;
}

template Records chain_inputs<Storage::quat, float>(std::size_t, const RecordParams&,
                                                    std::uint64_t);
template Records chain_inputs<Storage::quat, double>(std::size_t, const RecordParams&,
                                                     std::uint64_t);
template Records chain_inputs<Storage::mat3, float>(std::size_t, const RecordParams&,
                                                    std::uint64_t);
template Records chain_inputs<Storage::mat3, double>(std::size_t, const RecordParams&,
                                                     std::uint64_t);
template Records chain_inputs<Storage::complex, float>(std::size_t, const RecordParams&,
                                                       std::uint64_t);
template Records chain_inputs<Storage::complex, double>(std::size_t, const RecordParams&,
                                                        std::uint64_t);

// The angle between the composed rotation and the exact K-fold power, the rotation by K t about
// k, evaluated in long double; reported per step, in eps (2^-23 rad).
template <Storage S>
double chain_error(const RecordParams& params, const double*, const double*, const double* truth,
                   const double* out) {
  const long double steps = params[0];
  const long double half = steps * static_cast<long double>(truth[3]) / 2;
  const auto c = static_cast<double>(std::cos(half));
  const auto s = static_cast<double>(std::sin(half));
  const glm::dquat exact(c, s * truth[0], s * truth[1], s * truth[2]);
  glm::dquat got;
  if constexpr (S == Storage::quat) {
    got = quat_at(out);
  } else if constexpr (S == Storage::mat3) {
    got = glm::quat_cast(glm::orthonormalize(mat3_at(out)));
  } else {
    const double t = std::atan2(out[1], out[0]);
    got = glm::dquat(std::cos(t / 2), 0, 0, std::sin(t / 2));
  }
  return rotation_distance(got, exact) / (kEps * static_cast<double>(std::max(1.0L, steps)));
}

template double chain_error<Storage::quat>(const RecordParams&, const double*, const double*,
                                           const double*, const double*);
template double chain_error<Storage::mat3>(const RecordParams&, const double*, const double*,
                                           const double*, const double*);
template double chain_error<Storage::complex>(const RecordParams&, const double*, const double*,
                                              const double*, const double*);

template <Storage S>
Drift chain_drift(const double* out) {
  Drift d;
  if constexpr (S == Storage::quat) {
    d.scale = std::abs(glm::length(glm::dvec4(out[0], out[1], out[2], out[3])) - 1);
  } else if constexpr (S == Storage::complex) {
    d.scale = std::abs(std::hypot(out[0], out[1]) - 1);
  } else {
    const glm::dmat3 m = mat3_at(out);
    for (int c = 0; c < 3; ++c) d.scale = std::max(d.scale, std::abs(glm::length(m[c]) - 1));
    const glm::dmat3 e = glm::transpose(m) * m - glm::dmat3(1);
    double sum = 0;
    for (int c = 0; c < 3; ++c) sum += glm::dot(e[c], e[c]);
    d.orthogonality = std::sqrt(sum);
    d.det = std::abs(glm::determinant(m) - 1);
  }
  return d;
}

template Drift chain_drift<Storage::quat>(const double*);
template Drift chain_drift<Storage::mat3>(const double*);
template Drift chain_drift<Storage::complex>(const double*);

// --- fractals ----------------------------------------------------------------------------------

RecordParams fractal_params(int iterations, glm::dvec2 julia_c) {
  RecordParams p{};
  p[0] = static_cast<float>(iterations);
  p[1] = static_cast<float>(julia_c.x);
  p[2] = static_cast<float>(julia_c.y);
  return p;
}

Records pixel_inputs(std::size_t width, std::size_t height, const glm::dvec4& view) {
  Records r;
  r.count = width * height;
  for (std::size_t y = 0; y < height; ++y) {
    for (std::size_t x = 0; x < width; ++x) {
      const double fx = (static_cast<double>(x) + 0.5) / static_cast<double>(width);
      const double fy = (static_cast<double>(y) + 0.5) / static_cast<double>(height);
      push(r.in0, {view.x + fx * (view.z - view.x), view.w - fy * (view.w - view.y)});
    }
  }
  return r;
}

namespace {
// An image of n pixels with the view's aspect ratio, padded with the view's corner point.
Records view_inputs(std::size_t n, const glm::dvec4& view) {
  const double aspect = (view.z - view.x) / (view.w - view.y);
  const auto width = static_cast<std::size_t>(
      std::max(1.0, std::floor(std::sqrt(static_cast<double>(n) * aspect))));
  const std::size_t height = std::max<std::size_t>(1, n / width);
  Records r = pixel_inputs(width, height, view);
  r.count = n;
  r.in0.resize(2 * n, view.x);
  return r;
}

double escape_count(std::complex<double> z, std::complex<double> c, double limit) {
  double k = 0;
  while (k < limit && std::norm(z) <= 4) {
    z = z * z + c;
    k += 1;
  }
  return k;
}
}  // namespace

Records mandelbrot_inputs(std::size_t n, const RecordParams&, std::uint64_t) {
  return view_inputs(n, {-2.5, -1.25, 1.0, 1.25});
}

Records julia_inputs(std::size_t n, const RecordParams&, std::uint64_t) {
  return view_inputs(n, {-1.6, -1.0, 1.6, 1.0});
}

// An escape count either matches the float64 iteration's or not: 1 for a mismatch, so the mean
// is the fraction of pixels that differ (orbits near the set's boundary are chaotic, and any
// rounding difference eventually changes their count).
double mandelbrot_error(const RecordParams& params, const double* in0, const double*, const double*,
                        const double* out) {
  return out[0] == escape_count(0, {in0[0], in0[1]}, params[0]) ? 0 : 1;
}

double julia_error(const RecordParams& params, const double* in0, const double*, const double*,
                   const double* out) {
  return out[0] == escape_count({in0[0], in0[1]}, {params[1], params[2]}, params[0]) ? 0 : 1;
}

}  // namespace rotbench::oracle
