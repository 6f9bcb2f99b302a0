// The exponential and logarithm maps of SO(3) and SO(2): rotation vectors and angles to unit
// quaternions and complex numbers and back, with their Taylor branches near zero and their
// branch cuts at pi.
#include <array>

#include "accuracy/error_stats.hpp"
#include "catalogue/catalogue.hpp"
#include "catalogue/groups.hpp"
#include "catalogue/records.hpp"

namespace rotbench::catalogue {

namespace {

constexpr std::string_view kGroup = "map";

// --- inputs ------------------------------------------------------------------------------------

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

// --- oracles -----------------------------------------------------------------------------------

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

// --- references --------------------------------------------------------------------------------

template <typename Real>
void so3_exp_ref(const RecordParams&, const double* in0, const double*, double* out) {
  Io<Real>::put(out, math::Glsl<Real>{}.so3_exp(Io<Real>::v3(in0)));
}
template <typename Real>
void so3_log_ref(const RecordParams&, const double* in0, const double*, double* out) {
  Io<Real>::put(out, math::Glsl<Real>{}.so3_log(Io<Real>::v4(in0)));
}
void so2_exp_ref(const RecordParams&, const double* in0, const double*, double* out) {
  F::put(out, Lib{}.so2_exp(F::s(in0)));
}
template <typename Real>
void so2_log_ref(const RecordParams&, const double* in0, const double*, double* out) {
  out[0] = static_cast<double>(math::Glsl<Real>{}.so2_log(Io<Real>::v2(in0)));
}

const std::array kKernels{
    RecordKernel{
        .name = "so3_exp",
        .group = kGroup,
        .formula = "exp(t k) = (sin(t/2) k, cos(t/2)), Taylor below t = 2^-7",
        .glsl = "so3_exp",
        .shader = "so3_exp.comp",
        .in0 = 3,
        .out = 4,
        .flops = 12,
        .transcendentals = 2,
        .error_bound = 27.0,
        .error_unit = kEpsUnit,
        .error_bound_why =
            "t = sqrt(w.w) errs by 10.5u, which moves the half angle by 10.5u t/2 <= "
            "33u (|w| < 2 pi) and scales the vector part by 10.5u; the quotient "
            "sin(t/2)/t 5u, " ROTBENCH_SINCOS_ACCURACY " (3.5u over the pair), the "
            "product w im u: ~53u = 26.5 eps (~16u = 8 eps with correctly rounded sqrt "
            "and division); the Taylor series below |w| = 2^-7 errs by "
            "3u. " ROTBENCH_SQRT_DIV_ACCURACY,
        .error_bound_gap =
            "its largest term, t's error moving the half angle (33u), needs |w| near "
            "2 pi and sqrt's largest displacement in one input; and " ROTBENCH_FIRST_ORDER_GAP,
        .steppable_in0 = true,
        .inputs = rotation_vector_inputs,
        .reference = so3_exp_ref<float>,
        .rules_reference = so3_exp_ref<math::RulesFloat>,
        .error = so3_exp_error},
    RecordKernel{
        .name = "so3_log",
        .group = kGroup,
        .formula = "log q = 2 atan2(|u|, |w|) u / |u|, Taylor below |u| = 2^-7 |w|",
        .glsl = "so3_log",
        .shader = "so3_log.comp",
        .in0 = 4,
        .out = 3,
        .truth_size = 4,
        .flops = 11,
        .transcendentals = 1,
        .error_bound = 34.0,
        .error_unit = kEpsRad,
        .error_bound_why =
            "judged as a rotation, t = |u f|: rounding q (2u); n = |u| errs by 10.5u, "
            "which moves t by 10.5u |t - sin t| <= 33u; f = 2 atan2(n, w) / n by its "
            "atan2 of a result <= pi/2 (w >= 0: 2 x 6.5u = 13u) and quotient (5u t <= 16u); "
            "the product u f (u t): ~67u = 33.5 eps rad (~29u = 14.5 eps rad with correctly "
            "rounded sqrt and division). " ROTBENCH_ATAN_ACCURACY ". " ROTBENCH_SQRT_DIV_ACCURACY,
        .record_of_rotation = quat_record,
        .inputs = quat_inputs,
        .reference = so3_log_ref<float>,
        .rules_reference = so3_log_ref<math::RulesFloat>,
        .error = so3_log_error},
    RecordKernel{
        .name = "so2_exp",
        .group = kGroup,
        .formula = "exp(i t) = cos t + i sin t",
        .glsl = "so2_exp",
        .shader = "so2_exp.comp",
        .in0 = 1,
        .out = 2,
        .flops = 0,
        .transcendentals = 2,
        .error_bound = 1.77,
        .error_unit = kEpsUnit,
        .error_bound_why = "|error| <= sqrt 2 x 2.5u = 1.77 eps: " ROTBENCH_SINCOS_ACCURACY,
        .error_bound_gap = "it takes the sine and the cosine of one angle each at its derived "
                           "2.5u, which trig.glsl's worst over every float stays below for "
                           "each, at different angles (docs/trig.md)",
        .steppable_in0 = true,
        .inputs = angle_inputs,
        .reference = so2_exp_ref,
        .error = so2_exp_error},
    RecordKernel{.name = "so2_log",
                 .group = kGroup,
                 .formula = "log z = atan2(im z, re z)",
                 .glsl = "so2_log",
                 .shader = "so2_log.comp",
                 .in0 = 2,
                 .out = 1,
                 .flops = 0,
                 .transcendentals = 1,
                 .error_bound = 4.25,
                 .error_unit = kEpsRad,
                 .error_bound_why = "atan2 alone: " ROTBENCH_ATAN_ACCURACY,
                 .steppable_in0 = true,
                 .inputs = unit_complex_inputs,
                 .reference = so2_log_ref<float>,
                 .rules_reference = so2_log_ref<math::RulesFloat>,
                 .error = so2_log_error},
};

// The logarithms with the driver's own atan: t = 2 atan2 of a result <= pi/2, and so2_log's of one
// <= pi.
const std::array kBuiltinAtan{
    with_builtin_atan(
        kKernels, "so3_log",
        {.name = "so3_log_builtin",
         .shader = "so3_log.comp",
         .defines = "ROTBENCH_BUILTIN_ATAN",
         .error_bound = 8220.0,
         .error_bound_why = "judged as a rotation: so3_log's budget without its atan2 (54u) and t "
                            "= 2 atan2 (<= 8192 eps): ~8219 eps. " ROTBENCH_BUILTIN_ATAN_ACCURACY
                            ". " ROTBENCH_SQRT_DIV_ACCURACY}),
    with_builtin_atan(kKernels, "so2_log",
                      {.name = "so2_log_builtin",
                       .shader = "so2_log.comp",
                       .defines = "ROTBENCH_BUILTIN_ATAN",
                       .error_bound = 8192.0,
                       .error_bound_why = "atan2 alone: " ROTBENCH_BUILTIN_ATAN_ACCURACY}),
};

}  // namespace

std::span<const RecordKernel> map_kernels() {
  static const std::vector<RecordKernel> all = joined(kKernels, kBuiltinAtan);
  return all;
}

}  // namespace rotbench::catalogue
