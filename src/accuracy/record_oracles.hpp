// Inputs and float64 oracles of the record kernels (kernels/record_kernel.hpp). Each oracle is
// written without the shaders/lib formula it checks: GLM's mat3_cast, quat_cast, angleAxis,
// rotate and orthonormalize in double, closed forms (the K-fold power of a rotation is the
// rotation by K times its angle), or long double where the kernel itself runs in double.
#pragma once

#include <cstdint>

#include <glm/glm.hpp>
#include <glm/gtc/quaternion.hpp>

#include "kernels/record_kernel.hpp"
#include "math/euler.hpp"

namespace rotbench::oracle {

// How a per-point rotation is stored (kernels pp_*).
enum class Storage : std::uint8_t { mat3, quat, axis_angle, euler_xyz, complex, mat2 };

template <Storage S>
Records per_point_inputs(std::size_t n, const RecordParams& params, std::uint64_t seed);
double per_point_error(const RecordParams&, const double* in0, const double* in1,
                       const double* truth, const double* out);
double per_point_error_2d(const RecordParams&, const double* in0, const double* in1,
                          const double* truth, const double* out);

// Conversions. Euler kernels take the intrinsic axes (a, b, c) in params 0-2.
RecordParams euler_params(const math::EulerOrder& order);
glm::dmat3 euler_matrix(const std::array<int, 3>& axes, const glm::dvec3& t);  // GLM rotate()s

Records quat_inputs(std::size_t n, const RecordParams&, std::uint64_t seed);    // in0 = q
Records matrix_inputs(std::size_t n, const RecordParams&, std::uint64_t seed);  // in0 = R(q)
Records euler_inputs(std::size_t n, const RecordParams& params, std::uint64_t seed);
Records euler_matrix_inputs(std::size_t n, const RecordParams& params, std::uint64_t seed);
Records axis_angle_inputs(std::size_t n, const RecordParams&, std::uint64_t seed);
Records rotation_vector_inputs(std::size_t n, const RecordParams&, std::uint64_t seed);
Records angle_inputs(std::size_t n, const RecordParams&, std::uint64_t seed);
Records unit_complex_inputs(std::size_t n, const RecordParams&, std::uint64_t seed);

double quat_to_mat3_error(const RecordParams&, const double*, const double*, const double* truth,
                          const double* out);
double mat3_to_quat_error(const RecordParams&, const double*, const double*, const double* truth,
                          const double* out);
double euler_to_mat3_error(const RecordParams&, const double* in0, const double*, const double*,
                           const double* out);
double euler_to_quat_error(const RecordParams&, const double* in0, const double*, const double*,
                           const double* out);
double mat3_to_euler_error(const RecordParams&, const double*, const double*, const double* truth,
                           const double* out);
double axis_angle_to_quat_error(const RecordParams&, const double*, const double*,
                                const double* truth, const double* out);
double quat_to_axis_angle_error(const RecordParams&, const double*, const double*,
                                const double* truth, const double* out);
double so3_exp_error(const RecordParams&, const double* in0, const double*, const double*,
                     const double* out);
double so3_log_error(const RecordParams&, const double*, const double*, const double* truth,
                     const double* out);
double so2_exp_error(const RecordParams&, const double* in0, const double*, const double*,
                     const double* out);
double so2_log_error(const RecordParams&, const double* in0, const double*, const double*,
                     const double* out);

// Interpolation: in0 = (q0, q1), in1 = t; the Euler lerp takes their XYZ angles, the matrix
// lerp their matrices.
struct InterpolationCase {
  glm::dquat q0, q1;
  double t;
};
std::vector<InterpolationCase> interpolation_cases(std::size_t n, std::uint64_t seed,
                                                   bool half_turn);
Records interpolation_inputs(std::size_t n, const RecordParams&, std::uint64_t seed);
Records euler_lerp_inputs(std::size_t n, const RecordParams&, std::uint64_t seed);
Records mat3_lerp_inputs(std::size_t n, const RecordParams&, std::uint64_t seed);
double euler_lerp_error(const RecordParams&, const double* in0, const double* in1, const double*,
                        const double* out);
double mat3_lerp_error(const RecordParams&, const double* in0, const double* in1, const double*,
                       const double* out);
glm::dquat slerp(const glm::dquat& q0, const glm::dquat& q1, double t);  // q0 (q0^-1 q1)^t
double slerp_error(const RecordParams&, const double* in0, const double* in1, const double*,
                   const double* out);
double nlerp_error(const RecordParams&, const double* in0, const double* in1, const double*,
                   const double* out);

// Composition chains: params 0 = K steps, 1 = renormalise every M steps (0: never).
RecordParams chain_params(int steps, int every);
template <Storage S, typename Real>
Records chain_inputs(std::size_t n, const RecordParams& params, std::uint64_t seed);
template <Storage S>
double chain_error(const RecordParams& params, const double* in0, const double*,
                   const double* truth, const double* out);
template <Storage S>
Drift chain_drift(const double* out);

// Fractals: params 0 = iteration limit; Julia: c = (params 1, params 2). The pixels of a
// width x height image of `view` (x0, y0, x1, y1), row-major from the top.
RecordParams fractal_params(int iterations, glm::dvec2 julia_c = {-0.8, 0.156});
Records pixel_inputs(std::size_t width, std::size_t height, const glm::dvec4& view);
Records mandelbrot_inputs(std::size_t n, const RecordParams&, std::uint64_t seed);
Records julia_inputs(std::size_t n, const RecordParams&, std::uint64_t seed);
double mandelbrot_error(const RecordParams& params, const double* in0, const double*, const double*,
                        const double* out);
double julia_error(const RecordParams& params, const double* in0, const double*, const double*,
                   const double* out);

// Distance between two rotations given as quaternions of any length and sign: the angle of
// q0^-1 q1, as 2 atan2(|a - b|, |a + b|) on the normalised, same-side pair.
double rotation_distance(glm::dquat a, glm::dquat b);

}  // namespace rotbench::oracle
