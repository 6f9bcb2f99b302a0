// The record kernel table (record_kernel.hpp). The float CPU references below are the shaders'
// process() functions written against the same shaders/lib functions (math/glsl.hpp); the
// oracles are in accuracy/record_oracles.cpp.
#include <cmath>

#include "accuracy/record_oracles.hpp"
#include "kernels/record_kernel.hpp"
#include "math/glsl.hpp"
#include "rotbench/spirv/axis_angle_to_quat.h"
#include "rotbench/spirv/complex_chain.h"
#include "rotbench/spirv/complex_chain_f64.h"
#include "rotbench/spirv/euler_lerp.h"
#include "rotbench/spirv/euler_to_mat3.h"
#include "rotbench/spirv/euler_to_quat.h"
#include "rotbench/spirv/julia.h"
#include "rotbench/spirv/mandelbrot.h"
#include "rotbench/spirv/mat3_chain.h"
#include "rotbench/spirv/mat3_chain_f64.h"
#include "rotbench/spirv/mat3_lerp.h"
#include "rotbench/spirv/mat3_to_euler.h"
#include "rotbench/spirv/mat3_to_quat.h"
#include "rotbench/spirv/nlerp.h"
#include "rotbench/spirv/pp_axis_angle.h"
#include "rotbench/spirv/pp_complex.h"
#include "rotbench/spirv/pp_euler.h"
#include "rotbench/spirv/pp_mat2.h"
#include "rotbench/spirv/pp_mat3.h"
#include "rotbench/spirv/pp_quat.h"
#include "rotbench/spirv/quat_chain.h"
#include "rotbench/spirv/quat_chain_f64.h"
#include "rotbench/spirv/quat_to_axis_angle.h"
#include "rotbench/spirv/quat_to_mat3.h"
#include "rotbench/spirv/slerp.h"
#include "rotbench/spirv/so2_exp.h"
#include "rotbench/spirv/so2_log.h"
#include "rotbench/spirv/so3_exp.h"
#include "rotbench/spirv/so3_log.h"

namespace rotbench {

namespace {

using oracle::Storage;

// Records in double -> the kernel's GLSL types in T, and back.
template <typename T>
struct Io {
  using L = math::Glsl<T>;
  static T s(const double* p) { return static_cast<T>(p[0]); }
  static typename L::vec2 v2(const double* p) { return {s(p), s(p + 1)}; }
  static typename L::vec3 v3(const double* p) { return {s(p), s(p + 1), s(p + 2)}; }
  static typename L::vec4 v4(const double* p) { return {s(p), s(p + 1), s(p + 2), s(p + 3)}; }
  static typename L::mat3 m3(const double* p) { return {v3(p), v3(p + 3), v3(p + 6)}; }
  template <int N>
  static void put(double* out, const glm::vec<N, T>& v) {
    for (int k = 0; k < N; ++k) out[k] = static_cast<double>(v[k]);
  }
  static void put(double* out, const typename L::mat3& m) {
    for (int c = 0; c < 3; ++c) put(out + std::ptrdiff_t{3} * c, m[c]);
  }
};
using F = Io<float>;
using Lib = math::Glsl<float>;

int axis(const RecordParams& p, std::size_t k) { return static_cast<int>(p[k]); }

// --- references: one per shader, the same call -------------------------------------------------

void pp_mat3_ref(const RecordParams&, const double* in0, const double* in1, double* out) {
  F::put(out, F::m3(in1) * F::v3(in0));
}
void pp_quat_ref(const RecordParams&, const double* in0, const double* in1, double* out) {
  F::put(out, Lib{}.quat_rotate_fast(F::v4(in1), F::v3(in0)));
}
void pp_axis_angle_ref(const RecordParams&, const double* in0, const double* in1, double* out) {
  const glm::vec4 aa = F::v4(in1);
  F::put(out, Lib{}.rodrigues_rotate(glm::vec3(aa.x, aa.y, aa.z), std::cos(aa.w), std::sin(aa.w),
                                     F::v3(in0)));
}
void pp_euler_ref(const RecordParams&, const double* in0, const double* in1, double* out) {
  F::put(out, Lib{}.euler_to_mat3(0, 1, 2, F::v3(in1)) * F::v3(in0));
}
void pp_complex_ref(const RecordParams&, const double* in0, const double* in1, double* out) {
  F::put(out, Lib{}.complex_multiply(F::v2(in1), F::v2(in0)));
}
void pp_mat2_ref(const RecordParams&, const double* in0, const double* in1, double* out) {
  const glm::vec4 m = F::v4(in1);
  F::put(out, glm::mat2(m.x, m.y, m.z, m.w) * F::v2(in0));
}
void quat_to_mat3_ref(const RecordParams&, const double* in0, const double*, double* out) {
  F::put(out, Lib{}.quat_to_mat3(F::v4(in0)));
}
void mat3_to_quat_ref(const RecordParams&, const double* in0, const double*, double* out) {
  F::put(out, Lib{}.mat3_to_quat(F::m3(in0)));
}
void euler_to_mat3_ref(const RecordParams& p, const double* in0, const double*, double* out) {
  F::put(out, Lib{}.euler_to_mat3(axis(p, 0), axis(p, 1), axis(p, 2), F::v3(in0)));
}
void euler_to_quat_ref(const RecordParams& p, const double* in0, const double*, double* out) {
  F::put(out, Lib{}.euler_to_quat(axis(p, 0), axis(p, 1), axis(p, 2), F::v3(in0)));
}
void mat3_to_euler_ref(const RecordParams& p, const double* in0, const double*, double* out) {
  F::put(out, Lib{}.mat3_to_euler(F::m3(in0), axis(p, 0), axis(p, 1), axis(p, 2)));
}
void axis_angle_to_quat_ref(const RecordParams&, const double* in0, const double*, double* out) {
  F::put(out, Lib{}.axis_angle_to_quat(F::v4(in0)));
}
void quat_to_axis_angle_ref(const RecordParams&, const double* in0, const double*, double* out) {
  F::put(out, Lib{}.quat_to_axis_angle(F::v4(in0)));
}
void so3_exp_ref(const RecordParams&, const double* in0, const double*, double* out) {
  F::put(out, Lib{}.so3_exp(F::v3(in0)));
}
void so3_log_ref(const RecordParams&, const double* in0, const double*, double* out) {
  F::put(out, Lib{}.so3_log(F::v4(in0)));
}
void so2_exp_ref(const RecordParams&, const double* in0, const double*, double* out) {
  F::put(out, Lib{}.so2_exp(F::s(in0)));
}
void so2_log_ref(const RecordParams&, const double* in0, const double*, double* out) {
  out[0] = static_cast<double>(Lib{}.so2_log(F::v2(in0)));
}
void slerp_ref(const RecordParams&, const double* in0, const double* in1, double* out) {
  F::put(out, Lib{}.quat_slerp(F::v4(in0), F::v4(in0 + 4), F::s(in1)));
}
void nlerp_ref(const RecordParams&, const double* in0, const double* in1, double* out) {
  F::put(out, Lib{}.quat_nlerp(F::v4(in0), F::v4(in0 + 4), F::s(in1)));
}
void euler_lerp_ref(const RecordParams&, const double* in0, const double* in1, double* out) {
  F::put(out, Lib{}.euler_lerp(F::v3(in0), F::v3(in0 + 3), F::s(in1)));
}
void mat3_lerp_ref(const RecordParams&, const double* in0, const double* in1, double* out) {
  F::put(out, Lib{}.mat3_lerp(F::m3(in0), F::m3(in0 + 9), F::s(in1)));
}

// The chain loop of shaders/kernels/*_chain.comp, in T.
template <Storage S, typename T>
void chain_ref(const RecordParams& p, const double* in0, const double*, double* out) {
  using L = math::Glsl<T>;
  L lib{};
  const auto steps = static_cast<unsigned>(p[0]);
  const auto every = static_cast<unsigned>(p[1]);
  auto run = [&](auto r, const auto& s, auto multiply, auto renormalize) {
    for (unsigned k = 1; k <= steps; ++k) {
      r = multiply(r, s);
      if (every != 0 && k % every == 0) r = renormalize(r);
    }
    Io<T>::put(out, r);
  };
  if constexpr (S == Storage::quat) {
    run(
        typename L::vec4(0, 0, 0, 1), Io<T>::v4(in0),
        [&](auto a, auto b) { return lib.quat_multiply(a, b); },
        [&](auto q) { return lib.quat_renormalize(q); });
  } else if constexpr (S == Storage::mat3) {
    run(
        typename L::mat3(T(1)), Io<T>::m3(in0), [](auto a, auto b) { return a * b; },
        [&](auto m) { return lib.mat3_renormalize(m); });
  } else {
    run(
        typename L::vec2(1, 0), Io<T>::v2(in0),
        [&](auto a, auto b) { return lib.complex_multiply(a, b); },
        [&](auto z) { return lib.complex_renormalize(z); });
  }
}

void mandelbrot_ref(const RecordParams& p, const double* in0, const double*, double* out) {
  out[0] = static_cast<double>(Lib{}.escape_iterations(glm::vec2(0), F::v2(in0), p[0]));
}
void julia_ref(const RecordParams& p, const double* in0, const double*, double* out) {
  out[0] = static_cast<double>(Lib{}.escape_iterations(F::v2(in0), glm::vec2(p[1], p[2]), p[0]));
}

const RecordParams kNoParams{};
const RecordParams kXYZ = oracle::euler_params(*math::parse_euler_order("XYZ"));
const RecordParams kChain = oracle::chain_params(1000, 0);
const RecordParams kFractal = oracle::fractal_params(256);

constexpr std::string_view kEpsV = "eps |v|";
constexpr std::string_view kEpsUnit = "eps";
constexpr std::string_view kEpsRad = "eps rad";
constexpr std::string_view kPerStep = "eps rad per step";
constexpr std::string_view kMismatch = "fraction of pixels";

// The accuracy of the device's atan, which several bounds inherit.
#define ATAN_ACCURACY                                                                          \
  "GLSL's atan is the device's: Vulkan allows 4096 ulp; lavapipe measured up to 29 eps (Mesa " \
  "22.3.6 and 25.0.7 alike, 2^20 inputs), where the C library stays <= 2 eps"

using R = RecordKernel;
constexpr auto f32 = Precision::f32;
constexpr auto f64 = Precision::f64;

// Bounds: u = 2^-24. Rounding a stored rotation to float moves its map by <= ~2u-4u (as in
// kernel.cpp); sin/cos/atan2 of lavapipe and of the C library are not correctly rounded, and
// GLSL leaves their accuracy to the device, so bounds with them are the measured maximum over
// both lavapipes and the CPU with a margin, and say so.
// One kernel per row group, fields in declaration order.
// clang-format off
const std::array kRecordKernels{
    // name, group, formula, glsl, spirv, precision, in0, in1, out, truth, flops, bound, unit, why,
    // bound_on_mean, params, inputs, reference, error, drift
    R{"pp_mat3", "per_point", "v'_i = R_i v_i", "mat3 * vec3", spirv_pp_mat3, f32, 3, 9, 3, 4, 15, 4.0,
      kEpsV, "as mat3 (3.46 eps |v|) plus the rounding of R_i to float", false, kNoParams,
      oracle::per_point_inputs<Storage::mat3>, pp_mat3_ref, oracle::per_point_error, nullptr},
    R{"pp_quat", "per_point", "v'_i = q_i v_i q_i*", "quat_rotate_fast", spirv_pp_quat, f32, 3, 4, 3, 4, 30,
      8.0, kEpsV, "as quat_fast: 16u |v| = 8 eps |v|", false, kNoParams,
      oracle::per_point_inputs<Storage::quat>, pp_quat_ref, oracle::per_point_error, nullptr},
    R{"pp_axis_angle", "per_point", "v'_i = Rodrigues(k_i, t_i) v_i", "rodrigues_rotate",
      spirv_pp_axis_angle, f32, 3, 4, 3, 4, 33, 10.0, kEpsV,
      "axis_angle's 8 eps |v| with cos t, sin t evaluated per point (measured <= 1 ulp each)", false,
      kNoParams, oracle::per_point_inputs<Storage::axis_angle>, pp_axis_angle_ref,
      oracle::per_point_error, nullptr},
    R{"pp_euler", "per_point", "v'_i = Rx(a_i) Ry(b_i) Rz(c_i) v_i", "euler_to_mat3", spirv_pp_euler, f32, 3,
      3, 3, 4, 111, 12.0, kEpsV,
      "six sin/cos (1 ulp each), two matrix products (2 gamma_3 ~ 6u) and the product with v "
      "(4u sqrt 3): ~20u |v| with margin for the trig functions", false, kNoParams,
      oracle::per_point_inputs<Storage::euler_xyz>, pp_euler_ref, oracle::per_point_error, nullptr},
    R{"pp_complex", "per_point", "w'_i = z_i w_i", "complex_multiply", spirv_pp_complex, f32, 2, 2, 2, 4, 6,
      3.0, kEpsV, "as complex (2.12 eps |v|) plus the rounding of z_i", false, kNoParams,
      oracle::per_point_inputs<Storage::complex>, pp_complex_ref, oracle::per_point_error_2d, nullptr},
    R{"pp_mat2", "per_point", "v'_i = M_i v_i", "mat2 * vec2", spirv_pp_mat2, f32, 2, 4, 2, 4, 6, 3.0, kEpsV,
      "as mat2 (2.12 eps |v|) plus the rounding of M_i", false, kNoParams,
      oracle::per_point_inputs<Storage::mat2>, pp_mat2_ref, oracle::per_point_error_2d, nullptr},
    R{"quat_to_mat3", "conversion", "R = I + 2w [u]x + 2 [u]x^2", "quat_to_mat3", spirv_quat_to_mat3, f32, 4,
      0, 9, 4, 30, 4.0, kEpsUnit,
      "each entry 1 - 2(y^2 + z^2) or 2(xy +- wz): <= 3u from the products and sums, 4u from "
      "rounding q: 7u = 3.5 eps", false, kNoParams, oracle::quat_inputs, quat_to_mat3_ref,
      oracle::quat_to_mat3_error, nullptr},
    R{"mat3_to_quat", "conversion", "Shepperd: largest of 4w^2 = 1 + tr R, 4x^2 = 1 + 2R_00 - tr R, ...",
      "mat3_to_quat", spirv_mat3_to_quat, f32, 9, 0, 4, 4, 12, 4.0, kEpsUnit,
      "the largest component is >= 1/2: its square root errs by ~2u, each quotient by ~4u, plus "
      "the rounding of R (u per entry, halved by the square root): ~7u = 3.5 eps", false, kNoParams,
      oracle::matrix_inputs, mat3_to_quat_ref, oracle::mat3_to_quat_error, nullptr},
    R{"euler_to_mat3", "conversion", "R = R_a(t1) R_b(t2) R_c(t3)", "euler_to_mat3", spirv_euler_to_mat3, f32,
      3, 0, 9, 0, 96, 6.0, kEpsUnit,
      "six sin/cos (1 ulp each) and two products of 3-term dot products: ~10u, with margin for "
      "the trig functions", false, kXYZ, oracle::euler_inputs, euler_to_mat3_ref,
      oracle::euler_to_mat3_error, nullptr},
    R{"euler_to_quat", "conversion", "q = q_a(t1) q_b(t2) q_c(t3)", "euler_to_quat", spirv_euler_to_quat, f32,
      3, 0, 4, 0, 68, 6.0, kEpsUnit,
      "six sin/cos of half angles (1 ulp each) and two Hamilton products (4u each): ~12u",
      false, kXYZ, oracle::euler_inputs, euler_to_quat_ref, oracle::euler_to_quat_error, nullptr},
    R{"mat3_to_euler", "conversion",
      "Shepperd's q, then t2 = 2 atan2(|(c, d)|, |(a, b)|), t1, t3 = atan2(b, a) +- atan2(d, c)",
      "mat3_to_euler", spirv_mat3_to_euler, f32, 9, 0, 4, 4, 37, 128.0, kEpsUnit,
      "judged as a matrix: Shepperd's 3.5 eps and three atan2 (the C library's to 2 eps, the "
      "device's measured to 28 eps each on lavapipe; Vulkan allows 4096 ulp); at a detected "
      "lock t3 := 0 drops a rotation of up to 2^-20 x 2 pi = 50 eps. Measured max: CPU 7, "
      "lavapipe 59", false, kXYZ, oracle::euler_matrix_inputs, mat3_to_euler_ref,
      oracle::mat3_to_euler_error, nullptr},
    R{"axis_angle_to_quat", "conversion", "q = (sin(t/2) k, cos(t/2))", "axis_angle_to_quat",
      spirv_axis_angle_to_quat, f32, 4, 0, 4, 4, 6, 4.0, kEpsUnit,
      "rounding k and t (|t| <= 2 pi: 4u) and sin, cos (1 ulp each): ~6u = 3 eps", false, kNoParams,
      oracle::axis_angle_inputs, axis_angle_to_quat_ref, oracle::axis_angle_to_quat_error, nullptr},
    R{"quat_to_axis_angle", "conversion", "t = 2 atan2(|u|, |w|), k = +-u / |u|", "quat_to_axis_angle",
      spirv_quat_to_axis_angle, f32, 4, 0, 4, 4, 11, 32.0, kEpsRad,
      "judged as a rotation: rounding q, |u| and k (~6u) and atan2 of t <= pi: " ATAN_ACCURACY, false, kNoParams, oracle::quat_inputs, quat_to_axis_angle_ref,
      oracle::quat_to_axis_angle_error, nullptr},
    R{"so3_exp", "map", "exp(t k) = (sin(t/2) k, cos(t/2)), Taylor below t = 2^-7", "so3_exp", spirv_so3_exp,
      f32, 3, 0, 4, 0, 14, 4.0, kEpsUnit,
      "sqrt, sin and cos (1 ulp each) and the quotient sin(t/2)/t (2u), or the Taylor series "
      "(3u): ~6u = 3 eps", false, kNoParams, oracle::rotation_vector_inputs, so3_exp_ref,
      oracle::so3_exp_error, nullptr},
    R{"so3_log", "map", "log q = 2 atan2(|u|, |w|) u / |u|, Taylor below |u| = 2^-7 |w|", "so3_log",
      spirv_so3_log, f32, 4, 0, 3, 4, 12, 32.0, kEpsRad,
      "judged as a rotation: rounding q and |u| (~4u) and atan2 of t <= pi: " ATAN_ACCURACY, false, kNoParams, oracle::quat_inputs, so3_log_ref, oracle::so3_log_error, nullptr},
    R{"so2_exp", "map", "exp(i t) = cos t + i sin t", "so2_exp", spirv_so2_exp, f32, 1, 0, 2, 0, 2, 2.0,
      kEpsUnit, "sin and cos, 1 ulp each (measured): |error| <= sqrt 2 eps / 2", false, kNoParams,
      oracle::angle_inputs, so2_exp_ref, oracle::so2_exp_error, nullptr},
    R{"so2_log", "map", "log z = atan2(im z, re z)", "so2_log", spirv_so2_log, f32, 2, 0, 1, 0, 1, 32.0,
      kEpsRad, "atan2 of a result <= pi: " ATAN_ACCURACY, false, kNoParams,
      oracle::unit_complex_inputs, so2_log_ref, oracle::so2_log_error, nullptr},
    R{"slerp", "interpolation", "(sin((1-t)p) q0 + sin(tp) q1) / sin p, p = angle(q0, +-q1)",
      "quat_slerp", spirv_slerp, f32, 8, 1, 4, 0, 55, 32.0, kEpsUnit,
      "three sines (1 ulp each), the weighted sum and division (~4u), the rounding of q0, q1 and "
      "t, and the angle p by Kahan's atan2 form, whose error moves the result by up to t times "
      "it: " ATAN_ACCURACY, false, kNoParams,
      oracle::interpolation_inputs, slerp_ref, oracle::slerp_error, nullptr},
    R{"nlerp", "interpolation", "normalize((1-t) q0 + t (+-q1))", "quat_nlerp", spirv_nlerp, f32, 8, 1, 4, 0,
      32, 4.0, kEpsUnit,
      "the sum (3u) and normalisation (3u) of a vector of length >= 1/sqrt 2: ~6u = 3 eps", false,
      kNoParams, oracle::interpolation_inputs, nlerp_ref, oracle::nlerp_error, nullptr},
    R{"euler_lerp", "interpolation", "q(lerp(e0, e1, t)), XYZ angles", "euler_lerp", spirv_euler_lerp, f32,
      6, 1, 4, 0, 77, 8.0, kEpsUnit,
      "against the same method in double: the lerp of angles (|e| <= pi: 3u relative to pi) "
      "and euler_to_quat (6 eps): ~8 eps. Its distance from the SLERP path is the method's, "
      "reported by `rotbench lecture`", false, kNoParams, oracle::euler_lerp_inputs, euler_lerp_ref,
      oracle::euler_lerp_error, nullptr},
    R{"mat3_lerp", "interpolation", "q(GramSchmidt((1-t) R0 + t R1))", "mat3_lerp", spirv_mat3_lerp, f32, 18,
      1, 4, 0, 73, 16.0, kEpsUnit,
      "against the same method in double: the lerp (2u), Gram-Schmidt of columns no shorter "
      "than cos(75 deg) for pairs up to 150 degrees apart (~8u / 0.26) and Shepperd (3.5 eps): "
      "measured with margin; a half turn apart the average is singular and no input is that far",
      false, kNoParams, oracle::mat3_lerp_inputs, mat3_lerp_ref, oracle::mat3_lerp_error, nullptr},
    R{"quat_chain", "chain", "q <- q s, K times", "quat_multiply", spirv_quat_chain, f32, 4, 0, 4, 4, 28,
      8.0, kPerStep,
      "each Hamilton product adds <= 4u relative to |q|; the angle error grows at most linearly "
      "(<= ~8u per step; random rounding makes it grow like sqrt K)", false, kChain,
      oracle::chain_inputs<Storage::quat, float>, chain_ref<Storage::quat, float>,
      oracle::chain_error<Storage::quat>, oracle::chain_drift<Storage::quat>},
    R{"mat3_chain", "chain", "R <- R S, K times", "mat3 * mat3", spirv_mat3_chain, f32, 9, 0, 9, 4, 45, 8.0,
      kPerStep, "each product adds <= gamma_3 ~ 3u per entry of an orthonormal matrix: <= ~6u per "
      "step", false, kChain, oracle::chain_inputs<Storage::mat3, float>,
      chain_ref<Storage::mat3, float>, oracle::chain_error<Storage::mat3>,
      oracle::chain_drift<Storage::mat3>},
    R{"complex_chain", "chain", "z <- z s, K times", "complex_multiply", spirv_complex_chain, f32, 2, 0, 2, 4,
      6, 4.0, kPerStep, "each complex product adds <= 2u relative: <= ~3u per step", false, kChain,
      oracle::chain_inputs<Storage::complex, float>, chain_ref<Storage::complex, float>,
      oracle::chain_error<Storage::complex>, oracle::chain_drift<Storage::complex>},
    R{"quat_chain_f64", "chain", "q <- q s, K times, in double", "quat_multiply", spirv_quat_chain_f64, f64, 4,
      0, 4, 4, 28, 1e-7, kPerStep, "as quat_chain with u = 2^-53 (2^-29 of the float u)", false, kChain,
      oracle::chain_inputs<Storage::quat, double>, chain_ref<Storage::quat, double>,
      oracle::chain_error<Storage::quat>, oracle::chain_drift<Storage::quat>},
    R{"mat3_chain_f64", "chain", "R <- R S, K times, in double", "mat3 * mat3", spirv_mat3_chain_f64, f64, 9,
      0, 9, 4, 45, 1e-7, kPerStep, "as mat3_chain with u = 2^-53", false, kChain,
      oracle::chain_inputs<Storage::mat3, double>, chain_ref<Storage::mat3, double>,
      oracle::chain_error<Storage::mat3>, oracle::chain_drift<Storage::mat3>},
    R{"complex_chain_f64", "chain", "z <- z s, K times, in double", "complex_multiply",
      spirv_complex_chain_f64, f64, 2, 0, 2, 4, 6, 1e-7, kPerStep, "as complex_chain with u = 2^-53",
      false, kChain, oracle::chain_inputs<Storage::complex, double>,
      chain_ref<Storage::complex, double>, oracle::chain_error<Storage::complex>,
      oracle::chain_drift<Storage::complex>},
    R{"mandelbrot", "fractal", "z <- z^2 + c from z = 0, until |z| > 2", "escape_iterations",
      spirv_mandelbrot, f32, 2, 0, 1, 0, 11, 0.02, kMismatch,
      "escape counts of orbits near the boundary are chaotic: any rounding difference changes "
      "them; measured 0.2-0.5% of pixels differ from float64 at 256 iterations", true, kFractal,
      oracle::mandelbrot_inputs, mandelbrot_ref, oracle::mandelbrot_error, nullptr},
    R{"julia", "fractal", "z <- z^2 + c from z = pixel, c = -0.8 + 0.156i", "escape_iterations",
      spirv_julia, f32, 2, 0, 1, 0, 11, 0.05, kMismatch, "as mandelbrot", true, kFractal,
      oracle::julia_inputs, julia_ref, oracle::julia_error, nullptr},
};
// clang-format on

}  // namespace

std::span<const RecordKernel> record_kernels() { return kRecordKernels; }

const RecordKernel* find_record_kernel(std::string_view name) {
  for (const RecordKernel& k : kRecordKernels) {
    if (k.name == name) return &k;
  }
  return nullptr;
}

}  // namespace rotbench
