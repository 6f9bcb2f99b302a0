// Conversions between rotation representations: quaternion <-> matrix (Shepperd), Euler angles ->
// matrix and quaternion in all 24 conventions, matrix and quaternion -> Euler angles with gimbal
// lock flagged, axis-angle <-> quaternion. Each judged against GLM in double.
#include <algorithm>
#include <array>

#include <glm/gtc/matrix_transform.hpp>

#include "accuracy/error_stats.hpp"
#include "catalogue/catalogue.hpp"
#include "catalogue/groups.hpp"
#include "catalogue/records.hpp"

namespace rotbench::catalogue {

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

constexpr std::string_view kGroup = "conversion";

std::array<int, 3> axes_of(const RecordParams& p) {
  return {static_cast<int>(p[0]), static_cast<int>(p[1]), static_cast<int>(p[2])};
}
int axis(const RecordParams& p, std::size_t k) { return static_cast<int>(p[k]); }

// --- inputs ------------------------------------------------------------------------------------

// Angles with the middle one at and near its gimbal-lock values (+-pi/2 for Tait-Bryan orders,
// 0 and pi for proper Euler orders), then random; rounded to float.
std::vector<glm::dvec3> euler_angles(std::size_t n, const std::array<int, 3>& axes,
                                     std::uint64_t seed) {
  const bool proper = axes[0] == axes[2];
  const double lock = proper ? 0 : kPi / 2;
  std::vector<glm::dvec3> out;
  for (double offset : {0.0, 1e-8, 0.99 * 0x1p-20, -1e-6, 1e-4, -1e-2}) {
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

Records euler_inputs(std::size_t n, const RecordParams& params, std::uint64_t seed) {
  Records r;
  r.count = n;
  for (const glm::dvec3& t : euler_angles(n, axes_of(params), seed)) push(r.in0, {t.x, t.y, t.z});
  return r;
}

// The rotations of Euler angles at and near gimbal lock, as a matrix or as a quaternion; the
// truth is the exact rotation the rounded input was made from.
template <bool Matrix>
Records euler_rotation_inputs(std::size_t n, const RecordParams& params, std::uint64_t seed) {
  Records r;
  r.count = n;
  for (const glm::dvec3& t : euler_angles(n, axes_of(params), seed)) {
    const glm::dmat3 m = euler_matrix(axes_of(params), t);
    const glm::dquat q = glm::quat_cast(m);
    if constexpr (Matrix) {
      push(r.in0, m);
      push_truth(r.truth, q);
    } else {
      quat_record(q, r);
    }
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

// --- oracles -----------------------------------------------------------------------------------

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

// Extracted angles are judged by their matrix (at gimbal lock they are not unique); the lock flag
// must be 0 or 1 and the angles in their documented ranges.
double euler_angles_error(const RecordParams& p, const double*, const double*, const double* truth,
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

// --- references --------------------------------------------------------------------------------

void quat_to_mat3_ref(const RecordParams&, const double* in0, const double*, double* out) {
  F::put(out, Lib{}.quat_to_mat3(F::v4(in0)));
}
template <typename Real>
void mat3_to_quat_ref(const RecordParams&, const double* in0, const double*, double* out) {
  Io<Real>::put(out, math::Glsl<Real>{}.mat3_to_quat(Io<Real>::m3(in0)));
}
void euler_to_mat3_ref(const RecordParams& p, const double* in0, const double*, double* out) {
  F::put(out, Lib{}.euler_to_mat3(axis(p, 0), axis(p, 1), axis(p, 2), F::v3(in0)));
}
void euler_to_quat_ref(const RecordParams& p, const double* in0, const double*, double* out) {
  F::put(out, Lib{}.euler_to_quat(axis(p, 0), axis(p, 1), axis(p, 2), F::v3(in0)));
}
template <typename Real>
void mat3_to_euler_ref(const RecordParams& p, const double* in0, const double*, double* out) {
  Io<Real>::put(
      out, math::Glsl<Real>{}.mat3_to_euler(Io<Real>::m3(in0), axis(p, 0), axis(p, 1), axis(p, 2)));
}
template <typename Real>
void quat_to_euler_ref(const RecordParams& p, const double* in0, const double*, double* out) {
  Io<Real>::put(
      out, math::Glsl<Real>{}.quat_to_euler(Io<Real>::v4(in0), axis(p, 0), axis(p, 1), axis(p, 2)));
}
void axis_angle_to_quat_ref(const RecordParams&, const double* in0, const double*, double* out) {
  F::put(out, Lib{}.axis_angle_to_quat(F::v4(in0)));
}
template <typename Real>
void quat_to_axis_angle_ref(const RecordParams&, const double* in0, const double*, double* out) {
  Io<Real>::put(out, math::Glsl<Real>{}.quat_to_axis_angle(Io<Real>::v4(in0)));
}

const RecordParams kXYZ = euler_params(*math::parse_euler_order("XYZ"));

// Bounds, u = 2^-24: rounding a stored rotation to float moves its map by <= ~2u-4u (as in
// kernels/point_kernels.cpp); sin, cos and atan2 are trig.glsl's, whose derived bounds hold on
// any conformant driver (records.hpp: ROTBENCH_SINCOS_ACCURACY, ROTBENCH_ATAN_ACCURACY).
const std::array kKernels{
    RecordKernel{.name = "quat_to_mat3",
                 .group = kGroup,
                 .formula = "R = I + 2w [u]x + 2 [u]x^2",
                 .glsl = "quat_to_mat3",
                 .shader = "quat_to_mat3.comp",
                 .in0 = 4,
                 .out = 9,
                 .truth_size = 4,
                 .flops = 30,
                 .error_bound = 4.0,
                 .error_unit = kEpsUnit,
                 .error_bound_why = "each entry 1 - 2(y^2 + z^2) or 2(xy +- wz): <= 3u from the "
                                    "products and sums, 4u from rounding q: 7u = 3.5 eps",
                 .record_of_rotation = quat_record,
                 .inputs = quat_inputs,
                 .reference = quat_to_mat3_ref,
                 .error = quat_to_mat3_error},
    RecordKernel{.name = "mat3_to_quat",
                 .group = kGroup,
                 .formula = "Shepperd: largest of 4w^2 = 1 + tr R, 4x^2 = 1 + 2R_00 - tr R, ...",
                 .glsl = "mat3_to_quat",
                 .shader = "mat3_to_quat.comp",
                 .in0 = 9,
                 .out = 4,
                 .truth_size = 4,
                 .flops = 12,
                 .error_bound = 10.0,
                 .error_unit = kEpsUnit,
                 .error_bound_why =
                     "the largest component is >= 1/2: its square root r errs by 10u (9u and "
                     "the rounding of 1 + t, halved), the quotient s = 1/2r by 15u, each other "
                     "component by 16u relative; with the rounding of R (u per entry, through "
                     "s <= 1/2: <= 2.6u over the vector) ~19u = 9.3 eps. Correctly rounded "
                     "sqrt and division give ~6.6u = 3.3 eps. " ROTBENCH_SQRT_DIV_ACCURACY,
                 .record_of_rotation = matrix_record,
                 .inputs = matrix_inputs,
                 .reference = mat3_to_quat_ref<float>,
                 .rules_reference = mat3_to_quat_ref<math::RulesFloat>,
                 .error = mat3_to_quat_error},
    RecordKernel{
        .name = "euler_to_mat3",
        .group = kGroup,
        .formula = "R = R_a(t1) R_b(t2) R_c(t3)",
        .glsl = "euler_to_mat3",
        .shader = "euler_to_mat3.comp",
        .in0 = 3,
        .out = 9,
        .flops = 36,
        .transcendentals = 6,
        .error_bound = 10.0,
        .error_unit = kEpsUnit,
        .error_bound_why =
            "R_a holds its sin and cos as they are; each of the two column rotations forms "
            "c col_i + s col_j with |c| + |s| <= sqrt 2, so the three sin/cos errors (2.5u each) "
            "and the products' and sums' roundings compound to ~18u = 9 "
            "eps. " ROTBENCH_SINCOS_ACCURACY,
        .error_bound_gap = "over the three column rotations, " ROTBENCH_SINCOS_GAP,
        .default_params = kXYZ,
        .euler_order = true,
        .steppable_in0 = true,
        .inputs = euler_inputs,
        .reference = euler_to_mat3_ref,
        .error = euler_to_mat3_error},
    RecordKernel{
        .name = "euler_to_quat",
        .group = kGroup,
        .formula = "q = q_a(t1) q_b(t2) q_c(t3)",
        .glsl = "euler_to_quat",
        .shader = "euler_to_quat.comp",
        .in0 = 3,
        .out = 4,
        .flops = 62,
        .transcendentals = 6,
        .error_bound = 10.0,
        .error_unit = kEpsUnit,
        .error_bound_why =
            "three unit factors (cos, sin) of half angles (2.5u sqrt 2 each) "
            "and two Hamilton products (4u each): ~19u = 9.5 eps. " ROTBENCH_SINCOS_ACCURACY,
        .error_bound_gap = "over the three half-angle factors, " ROTBENCH_SINCOS_GAP,
        .default_params = kXYZ,
        .euler_order = true,
        .steppable_in0 = true,
        .inputs = euler_inputs,
        .reference = euler_to_quat_ref,
        .error = euler_to_quat_error},
    RecordKernel{.name = "mat3_to_euler",
                 .group = kGroup,
                 .formula = "Shepperd's q, then t2 = 2 atan2(|(c, d)|, |(a, b)|), t1, t3 = "
                            "atan2(b, a) +- atan2(d, c)",
                 .glsl = "mat3_to_euler",
                 .shader = "mat3_to_euler.comp",
                 .in0 = 9,
                 .out = 4,
                 .truth_size = 4,
                 .flops = 34,
                 .transcendentals = 3,
                 .error_bound = 53.0,
                 .error_unit = kEpsUnit,
                 .error_bound_why =
                     "judged as a matrix: Shepperd's q errs by 9.3 eps (mat3_to_quat), a rotation "
                     "of up to 18.6 eps, and its permuted (a, b, c, d) by 1 eps; then "
                     "quat_to_euler's angle terms, 32.8 eps away from a lock and 31.4 eps at one: "
                     "52.4 eps (39 eps, the lock case, with correctly rounded sqrt and "
                     "division). " ROTBENCH_ATAN_ACCURACY ". " ROTBENCH_SQRT_DIV_ACCURACY,
                 .error_bound_gap =
                     "on the CPU reference the worst found is at a detected lock, where the "
                     "search reaches the drop's 2 x 2^-20 = 16 eps but not, in the same input, "
                     "the lock case's other terms at their largest (Shepperd's 18.6 eps, t1's 10 "
                     "eps, t2's and the float pi's 3.5 eps); on the worst conformant driver it is "
                     "away from a lock, where Shepperd's 18.6 eps and the angles' 32.8 eps do "
                     "not meet at their largest either: " ROTBENCH_FIRST_ORDER_GAP,
                 .default_params = kXYZ,
                 .euler_order = true,
                 .record_of_rotation = matrix_record,
                 .inputs = euler_rotation_inputs<true>,
                 .reference = mat3_to_euler_ref<float>,
                 .rules_reference = mat3_to_euler_ref<math::RulesFloat>,
                 .error = euler_angles_error},
    RecordKernel{.name = "quat_to_euler",
                 .group = kGroup,
                 .formula = "t2 = 2 atan2(|(c, d)|, |(a, b)|), t1, t3 = atan2(b, a) +- atan2(d, c) "
                            "of a permuted q (Bernardes and Viollet)",
                 .glsl = "quat_to_euler",
                 .shader = "quat_to_euler.comp",
                 .in0 = 4,
                 .out = 4,
                 .truth_size = 4,
                 .flops = 22,
                 .transcendentals = 3,
                 .error_bound = 35.0,
                 .error_unit = kEpsUnit,
                 .error_bound_why =
                     "judged as a matrix, whose entries move by at most the sum of the angles' "
                     "errors: rounding q and forming the permuted (a, b, c, d), 2 eps. Away from "
                     "a lock, t1 and t3 = s +- d of the half-angle atan2s (4.25 eps each) err by "
                     "2 max(|e_s|, |e_d|) <= 8.5 eps together, plus their sums' roundings (2 eps "
                     "each, results <= 2 pi) and wrap_angle's float 2 pi (1.47 eps each, its "
                     "subtraction exact by Sterbenz); t2 = 2 atan2(|(c, d)|, |(a, b)|) by twice "
                     "6.5u (a result <= pi/2), the lengths' 10u each (10 eps) and, for Tait-Bryan "
                     "orders, the float pi/2 and its subtraction (0.87 eps): 34.8 eps. At a "
                     "detected lock, t1 = 2 atan2 errs by 8.5 + 1.47 eps and t2 by 1.9 eps (its "
                     "atan2 is near 0 or pi/2, where the lengths do not move it), and t3 := 0 "
                     "drops the commutator of R_b(t2) and R_c(t3), a rotation by 2 |sin(t3/2)| "
                     "|t2'| with |t2'| (t2 from 0 or pi) <= 2^-20 + 1 eps + the float pi's 0.73 "
                     "eps: 19.5 eps; 33.4 eps in all. The larger case, 34.8 eps, is the bound "
                     "(33.4, the lock case, with correctly rounded sqrt). " ROTBENCH_ATAN_ACCURACY
                     ". " ROTBENCH_SQRT_DIV_ACCURACY,
                 .error_bound_gap =
                     "the worst found, on the CPU reference and on the worst conformant driver, "
                     "is at a detected lock, where the search reaches the drop's 2 x 2^-20 = 16 "
                     "eps but not, in the same input, the lock case's other terms at their "
                     "largest (t1's 10 eps, t2's and the float pi's 3.5 eps, q's 2 eps)",
                 .default_params = kXYZ,
                 .euler_order = true,
                 .record_of_rotation = quat_record,
                 .inputs = euler_rotation_inputs<false>,
                 .reference = quat_to_euler_ref<float>,
                 .rules_reference = quat_to_euler_ref<math::RulesFloat>,
                 .error = euler_angles_error},
    RecordKernel{.name = "axis_angle_to_quat",
                 .group = kGroup,
                 .formula = "q = (sin(t/2) k, cos(t/2))",
                 .glsl = "axis_angle_to_quat",
                 .shader = "axis_angle_to_quat.comp",
                 .in0 = 4,
                 .out = 4,
                 .truth_size = 4,
                 .flops = 4,
                 .transcendentals = 2,
                 .error_bound = 4.0,
                 .error_unit = kEpsUnit,
                 .error_bound_why = "rounding k and t (|t| <= 2 pi: 4u) and sin, cos (2.5u each): "
                                    "~7.5u = 3.75 eps. " ROTBENCH_SINCOS_ACCURACY,
                 .inputs = axis_angle_inputs,
                 .reference = axis_angle_to_quat_ref,
                 .error = axis_angle_to_quat_error},
    RecordKernel{.name = "quat_to_axis_angle",
                 .group = kGroup,
                 .formula = "t = 2 atan2(|u|, |w|), k = +-u / |u|",
                 .glsl = "quat_to_axis_angle",
                 .shader = "quat_to_axis_angle.comp",
                 .in0 = 4,
                 .out = 4,
                 .truth_size = 4,
                 .flops = 10,
                 .transcendentals = 1,
                 .error_bound = 13.0,
                 .error_unit = kEpsRad,
                 .error_bound_why =
                     "judged as a rotation, whose quaternion (cos(t/2), sin(t/2) k) the oracle "
                     "normalizes: n = |u| may err by 10.5u, but k = u / n and t = 2 atan2(n, w) "
                     "carry it with effects that cancel exactly (tan(t/2) |k| = (n'/w)(|u|/n') "
                     "= |u|/w whatever n' is); rounding q (2u); the quotient's 5u per component, "
                     "a vector error of 5u |k| that moves the rotation by <= 10u; and t = 2 "
                     "atan2(n, w) of a result <= pi/2 (w >= 0), 2 x 6.5u: 25u = 12.5 eps rad "
                     "(17u = 8.5 eps rad with correctly rounded "
                     "division). " ROTBENCH_ATAN_ACCURACY ". " ROTBENCH_SQRT_DIV_ACCURACY,
                 .error_bound_gap =
                     "t's atan2, half the bound, is taken at its derived 4.5u + 1 ulp, which "
                     "trig.glsl's worst over its dense sample stays below (docs/trig.md); "
                     "and " ROTBENCH_FIRST_ORDER_GAP,
                 .record_of_rotation = quat_record,
                 .inputs = quat_inputs,
                 .reference = quat_to_axis_angle_ref<float>,
                 .rules_reference = quat_to_axis_angle_ref<math::RulesFloat>,
                 .error = quat_to_axis_angle_error},
};

// quat_to_axis_angle with the driver's own atan: t = 2 atan2 of a result <= pi/2. The Euler
// extractions get none: they compare their atan2 results with a 2^-20 gimbal-lock window, which
// a 4096-ulp atan (up to 1e-3 rad) would widen a thousandfold.
const std::array kBuiltinAtan{
    with_builtin_atan(
        kKernels, "quat_to_axis_angle",
        {.name = "quat_to_axis_angle_builtin",
         .shader = "quat_to_axis_angle.comp",
         .defines = "ROTBENCH_BUILTIN_ATAN",
         .error_bound = 8200.0,
         .error_bound_why =
             "judged as a rotation: quat_to_axis_angle's budget without its atan2 "
             "(12u) and t = 2 atan2 (<= 8192 eps): ~8198 eps. " ROTBENCH_BUILTIN_ATAN_ACCURACY
             ". " ROTBENCH_SQRT_DIV_ACCURACY}),
};

}  // namespace

std::span<const RecordKernel> conversion_kernels() {
  static const std::vector<RecordKernel> all = joined(kKernels, kBuiltinAtan);
  return all;
}

}  // namespace rotbench::catalogue
