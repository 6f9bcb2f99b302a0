// Interpolation between two rotations: SLERP, NLERP, the lerp of Euler angles and the lerp of
// matrices re-orthonormalised, each against the same method in double. How far the methods leave
// SLERP's path, `rotbench claims` measures (claims/claims.cpp).
#include <array>

#include <glm/gtx/orthonormalize.hpp>

#include "accuracy/error_stats.hpp"
#include "catalogue/catalogue.hpp"
#include "catalogue/groups.hpp"
#include "catalogue/records.hpp"

namespace rotbench::catalogue {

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

namespace {

constexpr std::string_view kGroup = "interpolation";

// --- inputs ------------------------------------------------------------------------------------

struct InterpolationCase {
  glm::dquat q0, q1;
  double t;
};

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
    for (const glm::dquat& q : {q0, q1}) push(r.in0, glm::mat3_cast(q));
    push(r.in1, {t});
  }
  return r;
}

// --- oracles -----------------------------------------------------------------------------------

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

// --- references --------------------------------------------------------------------------------

template <typename Real>
void slerp_ref(const RecordParams&, const double* in0, const double* in1, double* out) {
  Io<Real>::put(out, math::Glsl<Real>{}.quat_slerp(Io<Real>::v4(in0), Io<Real>::v4(in0 + 4),
                                                   Io<Real>::s(in1)));
}
template <typename Real>
void nlerp_ref(const RecordParams&, const double* in0, const double* in1, double* out) {
  Io<Real>::put(out, math::Glsl<Real>{}.quat_nlerp(Io<Real>::v4(in0), Io<Real>::v4(in0 + 4),
                                                   Io<Real>::s(in1)));
}
void euler_lerp_ref(const RecordParams&, const double* in0, const double* in1, double* out) {
  F::put(out, Lib{}.euler_lerp(F::v3(in0), F::v3(in0 + 3), F::s(in1)));
}
template <typename Real>
void mat3_lerp_ref(const RecordParams&, const double* in0, const double* in1, double* out) {
  Io<Real>::put(out, math::Glsl<Real>{}.mat3_lerp(Io<Real>::m3(in0), Io<Real>::m3(in0 + 9),
                                                  Io<Real>::s(in1)));
}

const std::array kKernels{
    RecordKernel{
        .name = "slerp",
        .group = kGroup,
        .formula = "(sin((1-t)p) q0 + sin(tp) q1) / sin p, p = angle(q0, +-q1)",
        .glsl = "quat_slerp",
        .shader = "slerp.comp",
        .in0 = 8,
        .in1 = 1,
        .out = 4,
        .flops = 51,
        .transcendentals = 4,
        .error_bound = 29.0,
        .error_unit = kEpsUnit,
        .error_bound_why =
            "three sines (1.4u relative each below pi/4, 2.5u above), the weighted sum (2u) "
            "and division (5u), the rounding of q0, q1 and t (~3u), and the angle p by "
            "Kahan's atan2 form, 2 atan2(|q0 - q1|, |q0 + q1|): the atan2 (2 x 8.5u) and the "
            "lengths' 11u each (2 x 11u), whose error moves the result by up to t times it: "
            "~56.5u = 28.3 eps (~36.5u = 18.3 eps with correctly rounded sqrt and "
            "division). " ROTBENCH_ATAN_ACCURACY ". " ROTBENCH_SQRT_DIV_ACCURACY,
        .error_bound_gap =
            "its largest terms, the atan2's 17u and the lengths' 22u, reach the result only "
            "through t times the angle's error; and " ROTBENCH_FIRST_ORDER_GAP,
        .steppable_in1 = true,
        .inputs = interpolation_inputs,
        .reference = slerp_ref<float>,
        .rules_reference = slerp_ref<math::RulesFloat>,
        .error = slerp_error},
    RecordKernel{.name = "nlerp",
                 .group = kGroup,
                 .formula = "normalize((1-t) q0 + t (+-q1))",
                 .glsl = "quat_nlerp",
                 .shader = "nlerp.comp",
                 .in0 = 8,
                 .in1 = 1,
                 .out = 4,
                 .flops = 32,
                 .error_bound = 5.0,
                 .error_unit = kEpsUnit,
                 .error_bound_why =
                     "the sum (3u) and normalisation (7u) of a vector of length >= 1/sqrt 2: "
                     "~10u = 5 eps (~7u = 3.5 eps with a correctly rounded 1 / "
                     "sqrt). " ROTBENCH_SQRT_DIV_ACCURACY,
                 .error_bound_gap = ROTBENCH_FIRST_ORDER_GAP,
                 .steppable_in1 = true,
                 .inputs = interpolation_inputs,
                 .reference = nlerp_ref<float>,
                 .rules_reference = nlerp_ref<math::RulesFloat>,
                 .error = nlerp_error},
    RecordKernel{.name = "euler_lerp",
                 .group = kGroup,
                 .formula = "q(lerp(e0, e1, t)), XYZ angles",
                 .glsl = "euler_lerp",
                 .shader = "euler_lerp.comp",
                 .in0 = 6,
                 .in1 = 1,
                 .out = 4,
                 .flops = 71,
                 .transcendentals = 6,
                 .error_bound = 12.0,
                 .error_unit = kEpsUnit,
                 .error_bound_why =
                     "against the same method in double: the lerp of angles (|e| <= pi: 3u "
                     "relative to pi) and euler_to_quat (10 eps, from its six sines and "
                     "cosines: " ROTBENCH_SINCOS_ACCURACY
                     "): ~12 eps. Its distance from the SLERP path is "
                     "the method's, reported by `rotbench claims`",
                 .error_bound_gap = "euler_to_quat's 10 eps is most of it, with that kernel's "
                                    "gap: " ROTBENCH_SINCOS_GAP,
                 .steppable_in0 = true,
                 .steppable_in1 = true,
                 .inputs = euler_lerp_inputs,
                 .reference = euler_lerp_ref,
                 .error = euler_lerp_error},
    RecordKernel{
        .name = "mat3_lerp",
        .group = kGroup,
        .formula = "q(GramSchmidt((1-t) R0 + t R1))",
        .glsl = "mat3_lerp",
        .shader = "mat3_lerp.comp",
        .in0 = 18,
        .in1 = 1,
        .out = 4,
        .flops = 73,
        .error_bound = 24.0,
        .error_unit = kEpsUnit,
        .error_bound_why =
            "against the same method in double, for pairs up to 150 degrees apart, whose "
            "lerped columns are no shorter than cos(75 deg) = 0.26: the lerp errs by 2u "
            "per entry, 13u relative to a column; x = normalize(c0) adds 6.5u, y = "
            "normalize(c1 - x (x.c1)) follows x and adds its own 8.5u / 0.26 = 33u; the "
            "quaternion of those columns errs by half their 54u, and Shepperd by 9.3 eps: "
            "~46u = 23 eps (~32u = 16 eps with correctly rounded sqrt and division). A half "
            "turn apart the average is singular; no input is that far. " ROTBENCH_SQRT_DIV_ACCURACY,
        .error_bound_gap =
            "its largest term, y's 33u, needs the shortest lerped column (0.26, a pair 150 "
            "degrees apart) and normalize's largest error in one input; "
            "and " ROTBENCH_FIRST_ORDER_GAP,
        .steppable_in1 = true,
        .inputs = mat3_lerp_inputs,
        .reference = mat3_lerp_ref<float>,
        .rules_reference = mat3_lerp_ref<math::RulesFloat>,
        .error = mat3_lerp_error},
};

// SLERP with the driver's own atan: p = 2 atan2 of a result <= pi/2, whose error moves the result
// by up to t times it.
const std::array kBuiltinAtan{
    with_builtin_atan(
        kKernels, "slerp",
        {.name = "slerp_builtin",
         .shader = "slerp.comp",
         .defines = "ROTBENCH_BUILTIN_ATAN",
         .error_bound = 8215.0,
         .error_bound_why = "slerp's budget without its atan2 (39.5u) and p = 2 atan2 (<= 8192 "
                            "eps), times t <= 1: ~8212 eps. " ROTBENCH_BUILTIN_ATAN_ACCURACY
                            ". " ROTBENCH_SQRT_DIV_ACCURACY}),
};

}  // namespace

std::span<const RecordKernel> interpolation_kernels() {
  static const std::vector<RecordKernel> all = joined(kKernels, kBuiltinAtan);
  return all;
}

}  // namespace rotbench::catalogue
