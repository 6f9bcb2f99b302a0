// What the catalogue's group files share: moving records between double and the kernels' GLSL
// types, writing inputs as the device reads them, the test rotations, and the distances the
// oracles measure with. The oracles are written without the shaders/lib formula they check:
// GLM's mat3_cast, quat_cast, angleAxis, rotate and orthonormalize in double, closed forms, or
// long double where the kernel itself runs in double.
#pragma once

#include <cmath>
#include <cstdint>
#include <initializer_list>
#include <limits>
#include <numbers>
#include <span>
#include <string_view>
#include <vector>

#include <glm/glm.hpp>
#include <glm/gtc/quaternion.hpp>

#include "accuracy/inputs.hpp"
#include "kernels/error_bound.hpp"
#include "kernels/record_kernel.hpp"
#include "math/glsl.hpp"

namespace rotbench::catalogue {

inline constexpr double kPi = std::numbers::pi;
inline constexpr double kInf = std::numeric_limits<double>::infinity();

// The error units of the catalogue's bounds.
inline constexpr std::string_view kEpsV = "eps |v|";
inline constexpr std::string_view kEpsUnit = "eps";
inline constexpr std::string_view kEpsRad = "eps rad";
inline constexpr std::string_view kPerStep = "eps rad per step";
inline constexpr std::string_view kMismatch = "fraction of pixels";

// The accuracy of shaders/lib/trig.glsl, which the bounds of every kernel with a sin, cos or
// atan2 inherit (u = 2^-24 = eps/2; docs/trig.md): derived
// from the Vulkan precision rules, so it holds on every conformant driver, contracted or not.
#define ROTBENCH_SINCOS_ACCURACY "sin and cos <= 2.5u each (trig.glsl, on any conformant driver)"
// Why a bound made mostly of sines' and cosines' 2.5u stands above what the search finds.
#define ROTBENCH_SINCOS_GAP                                                                      \
  "it takes every sine and cosine at its derived 2.5u at once, a figure trig.glsl's worst over " \
  "every float stays below (docs/trig.md); and " ROTBENCH_FIRST_ORDER_GAP
#define ROTBENCH_ATAN_ACCURACY                                                                \
  "atan2 <= 4.5u + 1 ulp of its result, <= 8.5u = 4.25 eps for results <= pi (trig.glsl, on " \
  "any conformant driver)"

// Division, square root, length and normalize as the Vulkan precision rules bound them, which a
// kernel that uses them inherits: x / y 2.5 ulp, inversesqrt 2 ulp, sqrt as 1 / inversesqrt,
// length as sqrt(dot(x, x)) and normalize as x inversesqrt(dot(x, x)). An ulp of a result is at
// most 2u of it, so relative to the result: a quotient 5u, a square root 9u, the length of an
// n-vector (9 + n/2)u, a normalized n-vector (5 + n/2)u. Correctly rounded (the CPU reference,
// and every driver measured here: docs/reference.md) they are u, u, (1 + n/2)u and (2 + n/2)u.
#define ROTBENCH_SQRT_DIV_ACCURACY                                                         \
  "x / y <= 5u, sqrt <= 9u, length of an n-vector <= (9 + n/2)u, normalize <= (5 + n/2)u " \
  "(the Vulkan precision rules: 2.5 ulp, 1 / inversesqrt, sqrt(dot), x inversesqrt(dot))"

// The atan accuracy of a *_builtin kernel: the driver's own atan(y, x), which the Vulkan precision
// rules allow 4096 ulp. With results in [0, pi/2] an ulp is at most eps, in [0, pi] 2 eps.
#define ROTBENCH_BUILTIN_ATAN_ACCURACY                                                         \
  "atan2 is the driver's atan(y, x), <= 4096 ulp of its result (the Vulkan precision rules): " \
  "<= 4096 eps for results <= pi/2, 8192 eps for results <= pi"

// The *_builtin build of a kernel that takes an atan2: the same declaration with the driver's atan
// (ROTBENCH_BUILTIN_ATAN, shaders/lib/trig.glsl) and the bound that rule gives. Its .name,
// .shader and .defines are written out, as cmake/Shaders.cmake reads them.
struct BuiltinAtan {
  std::string_view name{};
  std::string_view shader{};
  std::string_view defines{};
  double error_bound = 0;
  std::string_view error_bound_why{};
};
RecordKernel with_builtin_atan(std::span<const RecordKernel> group, std::string_view base,
                               const BuiltinAtan& build);
// A group's kernels, then its *_builtin builds.
std::vector<RecordKernel> joined(std::span<const RecordKernel> kernels,
                                 std::span<const RecordKernel> builds);

// How a rotation is stored (the per-point and chain kernels).
enum class Storage : std::uint8_t { mat3, quat, axis_angle, euler_xyz, complex, mat2 };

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

// Appends values rounded to Real (a float kernel's input: the oracle sees what the device reads).
template <typename Real = float>
void push(std::vector<double>& v, std::initializer_list<double> values) {
  for (double x : values) v.push_back(static_cast<double>(static_cast<Real>(x)));
}
void push(std::vector<double>& v, const glm::dmat3& m);  // column-major, rounded to float
void push_truth(std::vector<double>& v, const glm::dquat& q);

glm::dquat quat_at(const double* p);  // (x, y, z, w) -> GLM
glm::dvec3 vec3_at(const double* p);
glm::dmat3 mat3_at(const double* p);
double to_float(double x);

double max_abs_diff(const glm::dmat3& a, const glm::dmat3& b);
// |q - p| for unit quaternions, and the same up to sign (q and -q are one rotation).
double quat_distance(const glm::dquat& q, const glm::dquat& p);
double quat_distance_up_to_sign(const glm::dquat& q, const glm::dquat& p);
// GLM's angleAxis, with the identity for a zero angle (where the axis is arbitrary).
glm::dquat rotation_of_vector(const glm::dvec3& w);

// A uniformly random unit axis: the vector part of a uniform rotation, normalised.
glm::dvec3 random_axis(Random& random);
// n rotations: the hard cases (the identity, half turns about the axes with each of x, y, z the
// largest component in turn, a half turn with w = -0.0, near-identity and near-half turns) first,
// then uniformly random ones.
std::vector<glm::dquat> rotations(std::size_t n, std::uint64_t seed);
// The element of the rotation q: in0 the unit quaternion (x, y, z, w) rounded to float, the truth
// q in double (RecordKernel::record_of_rotation).
void quat_record(const glm::dquat& q, Records& r);
// The same rotation as its matrix, column-major, rounded to float.
void matrix_record(const glm::dquat& q, Records& r);
// Those rotations as quat_record's elements.
Records quat_inputs(std::size_t n, const RecordParams&, std::uint64_t seed);
// Those rotations as matrix_record's elements.
Records matrix_inputs(std::size_t n, const RecordParams&, std::uint64_t seed);

}  // namespace rotbench::catalogue
