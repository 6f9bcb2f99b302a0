// The point kernel table (kernel.hpp): each kernel's parameters (built in double, rounded once),
// its float CPU reference (the shaders/lib formula through math/glsl.hpp) and its entry.
#include <algorithm>
#include <cctype>
#include <cmath>
#include <string>
#include <vector>

#include "common/error.hpp"
#include "kernels/batch.hpp"
#include "kernels/error_bound.hpp"
#include "kernels/kernel.hpp"
#include "kernels/spirv.hpp"
#include "math/glsl.hpp"

namespace rotbench {

namespace {

using Lib = math::Glsl<float>;

glm::vec3 xyz(const glm::vec4& v) { return {v.x, v.y, v.z}; }
glm::vec2 xy(const glm::vec3& v) { return {v.x, v.y}; }
glm::vec3 from2(const glm::vec2& v) { return {v.x, v.y, 0.0F}; }

// --- float CPU references: the kernels' formulas ------------------------------------------

glm::vec3 copy_reference(const PointParams&, const glm::vec3& v) { return v; }

glm::vec3 matrix_reference(const PointParams& p, const glm::vec3& v) {
  return glm::mat3(xyz(p[0]), xyz(p[1]), xyz(p[2])) * v;
}

glm::vec3 affine_reference(const PointParams& p, const glm::vec3& v) {
  return Lib{}.mat4_transform_point(glm::mat4(p[0], p[1], p[2], p[3]), v);
}

glm::vec3 sandwich_reference(const PointParams& p, const glm::vec3& v) {
  return Lib{}.quat_rotate_sandwich(p[0], v);
}

glm::vec3 fast_reference(const PointParams& p, const glm::vec3& v) {
  return Lib{}.quat_rotate_fast(p[0], v);
}

glm::vec3 rodrigues_reference(const PointParams& p, const glm::vec3& v) {
  return Lib{}.rodrigues_rotate(xyz(p[0]), p[0].w, p[1].x, v);
}

glm::vec3 matrix2_reference(const PointParams& p, const glm::vec3& v) {
  return from2(glm::mat2(p[0].x, p[0].y, p[0].z, p[0].w) * xy(v));
}

glm::vec3 complex_reference(const PointParams& p, const glm::vec3& v) {
  return from2(Lib{}.complex_multiply(glm::vec2(p[0].x, p[0].y), xy(v)));
}

constexpr std::string_view kNoArithmetic = "no arithmetic: the output is the input";
constexpr std::string_view kFastBound =
    "rounding q moves the map by <= 4u |v|; t errs by <= 4u |v|, w t and u x t add <= 6u |v|, "
    "the two sums 2u |v|: 16u |v| = 8 eps |v|";

// Error bounds, u = eps/2 = 2^-24 the unit roundoff. Rounding the parameters to float moves
// each by at most u relatively; a length-n dot product in float errs by at most gamma_n ~ n u
// times the sum of |terms| (Higham, Accuracy and Stability, 3.1). Bounds are first order in u.
constexpr std::array kKernels{
    PointKernel{.name = "copy",
                .formula = "v' = v",
                .glsl = "-",
                .shader = "copy.comp",
                .defines = "POINT_DIM=3",
                .plain_shader = "plain/copy.comp",
                .error_bound_why = kNoArithmetic,
                .params = &encodings::none,
                .reference = copy_reference,
                .batch = apply_batch<copy_reference>},
    PointKernel{.name = "mat3",
                .formula = "v' = R v",
                .glsl = "mat3 * vec3",
                .shader = "mat3.comp",
                .flops_per_point = 15,
                .error_bound_eps = 3.5,
                .error_bound_why = "per row (gamma_3 + u) sum_j |R_ij||v_j| <= 4u |v|; over 3 rows "
                                   "4u || |R| ||_2 |v| <= 4u sqrt(3) |v| = 3.46 eps |v|",
                .error_bound_gap = ROTBENCH_MATRIX_GAP,
                .params = &encodings::mat3,
                .reference = matrix_reference,
                .batch = apply_batch<matrix_reference>},
    PointKernel{
        .name = "mat4",
        .formula = "v' = M (v, 1), M = [R t; 0 1]",
        .glsl = "mat4_transform_point",
        .shader = "mat4.comp",
        .flops_per_point = 21,
        .error_bound_eps = 4.5,
        .error_bound_why =
            "per row a 4-term dot product (gamma_4) of entries rounded to float (u): "
            "5u (sum_j |R_ij||v_j| + |t_i|); over 3 rows 5u (sqrt(3) |v| + |t|) <= "
            "5 sqrt(3) u (|v| + |t|) = 4.33 eps (|v| + |t|)",
        .error_bound_gap =
            "the search turns the rotation and steps the point with no translation, where "
            "adding t_i = 0 is exact and mat4 computes mat3's very numbers (the same worst "
            "case): the fifth u per row is a translation's sum; beyond it, " ROTBENCH_MATRIX_GAP,
        .params = &encodings::mat4,
        .reference = affine_reference,
        .batch = apply_batch<affine_reference>},
    PointKernel{
        .name = "quat_sandwich",
        .formula = "v' = q (0, v) q*",
        .glsl = "quat_rotate_sandwich",
        .shader = "quat_sandwich.comp",
        .flops_per_point = 56,
        .error_bound_eps = 10.0,
        .error_bound_why =
            "each Hamilton product errs by <= (gamma_4 + ...) ~ 4u |p||q| per component, two "
            "products and |q|^2 = 1 +- 2u from rounding q: ~20u |v| = 10 eps |v|",
        .error_bound_gap =
            "two Hamilton products of 4-term sums and the scale of q: " ROTBENCH_FIRST_ORDER_GAP,
        .params = &encodings::quaternion,
        .reference = sandwich_reference,
        .batch = apply_batch<sandwich_reference>},
    PointKernel{.name = "quat_fast",
                .formula = "t = 2 u x v; v' = v + w t + u x t",
                .glsl = "quat_rotate_fast",
                .shader = "quat_fast.comp",
                .plain_shader = "plain/quat_fast.comp",
                .flops_per_point = 30,
                .error_bound_eps = 8.0,
                .error_bound_why = kFastBound,
                .params = &encodings::quaternion,
                .reference = fast_reference,
                .batch = apply_batch<fast_reference>},
    PointKernel{.name = "quat_fast_precise",
                .formula = "t = 2 u x v; v' = v + w t + u x t",
                .glsl = "quat_rotate_fast",
                .shader = "quat_fast.comp",
                .defines = "ROTBENCH_PRECISE",
                .flops_per_point = 30,
                .error_bound_eps = 8.0,
                .error_bound_why =
                    "as quat_fast, evaluated as written (GLSL precise: no reassociation, "
                    "no FMA)",
                .params = &encodings::quaternion,
                .reference = fast_reference,
                .batch = apply_batch<fast_reference>,
                .diagnostic = true},
    PointKernel{
        .name = "axis_angle",
        .formula = "v' = v cos t + (k x v) sin t + k (k.v)(1 - cos t)",
        .glsl = "rodrigues_rotate",
        .shader = "axis_angle.comp",
        .flops_per_point = 31,
        .error_bound_eps = 8.0,
        .error_bound_why =
            "rounding k, cos t, sin t moves the map by <= 5u |v|; the three terms err by <= "
            "3u, 4u, 4u of |v| and their sums 2u |v|: 16u |v| = 8 eps |v|",
        .params = &encodings::axis_angle,
        .reference = rodrigues_reference,
        .batch = apply_batch<rodrigues_reference>},
    PointKernel{.name = "copy2",
                .dim = 2,
                .formula = "v' = v",
                .glsl = "-",
                .shader = "copy.comp",
                .defines = "POINT_DIM=2",
                .error_bound_why = kNoArithmetic,
                .params = &encodings::none,
                .reference = copy_reference,
                .batch = apply_batch<copy_reference>},
    PointKernel{.name = "mat2",
                .dim = 2,
                .formula = "v' = [c -s; s c] v",
                .glsl = "mat2 * vec2",
                .shader = "mat2.comp",
                .flops_per_point = 6,
                .error_bound_eps = 2.2,
                .error_bound_why =
                    "per row (gamma_2 + u)(|c||x| + |s||y|); over 2 rows 3u || |M| ||_2 "
                    "|v| <= 3u sqrt(2) |v| = 2.12 eps |v|",
                .params = &encodings::mat2,
                .reference = matrix2_reference,
                .batch = apply_batch<matrix2_reference>},
    PointKernel{.name = "complex",
                .dim = 2,
                .formula = "v' = (c + is)(x + iy) = (cx - sy) + (sx + cy)i",
                .glsl = "complex_multiply",
                .shader = "complex.comp",
                .flops_per_point = 6,
                .error_bound_eps = 2.2,
                .error_bound_why = "the same products and sums as mat2: 2.12 eps |v|",
                .params = &encodings::unit_complex,
                .reference = complex_reference,
                .batch = apply_batch<complex_reference>},
};

}  // namespace

std::string_view to_string(Addressing addressing) {
  switch (addressing) {
    case Addressing::descriptors:
      return "descriptors";
    case Addressing::subgroup_uniform:
      return "subgroup-uniform";
    case Addressing::vector_descriptors:
      return "vector-descriptors";
    case Addressing::device_address:
      break;
  }
  return "device-address";
}

std::optional<Addressing> parse_addressing(std::string_view name) {
  for (Addressing a : kAddressings) {
    if (to_string(a) == name) return a;
  }
  return std::nullopt;
}

bool is_built(Addressing addressing, StorageFormat storage) {
  return std::ranges::any_of(kPointBuilds, [&](const PointBuild& b) {
    return b.addressing == addressing && b.storage == storage;
  });
}

// The build's SPIR-V is named after the kernel and, for the other builds, the addressing or the
// storage format with '-' as '_' (cmake/Shaders.cmake: ROTBENCH_POINT_BUILDS).
std::string build_suffix(const PointBuild& build) {
  if (build.storage != StorageFormat::float32) return std::string(to_string(build.storage));
  if (build.addressing == Addressing::device_address) return {};
  std::string a(to_string(build.addressing));
  std::replace(a.begin(), a.end(), '-', '_');
  return a;
}

std::string spirv_name(std::string_view kernel, const PointBuild& build) {
  const std::string suffix = build_suffix(build);
  return suffix.empty() ? std::string(kernel) : std::string(kernel) + "_" + suffix;
}

std::string build_define(const PointBuild& build) {
  std::string define = build_suffix(build);
  if (define.empty()) return define;
  std::transform(define.begin(), define.end(), define.begin(),
                 [](unsigned char c) { return static_cast<char>(std::toupper(c)); });
  return "ROTBENCH_" + define;
}

std::span<const std::uint32_t> PointKernel::spirv(Addressing addressing,
                                                  StorageFormat storage) const {
  return spirv_named(spirv_name(name, {addressing, storage}));
}

std::span<const std::uint32_t> PointKernel::plain_spirv() const {
  return spirv_named(std::string(name) + "_plain");
}

double PointKernel::error_bound_for(StorageFormat format) const {
  if (format == StorageFormat::float32 || is_copy()) return error_bound_eps;
  constexpr double eps = 0x1p-23;
  constexpr double ulp_over_value = 0x1p-10;  // a normal float16's ulp, relative
  constexpr double subnormal_ulp = 0x1p-24;
  const double b = error_bound_eps;
  return b + ulp_over_value / eps * (1 + b * eps) +
         std::sqrt(3.0) * subnormal_ulp / (eps * kFloat16MinLength);
}

namespace {

// The built-ins, then the declared kernels: one array, so that table order is address order, and
// its room made once, so that no kernel ever moves.
constexpr std::size_t kMaxDeclaredKernels = 64;

std::vector<PointKernel>& table() {
  static std::vector<PointKernel> all = [] {
    std::vector<PointKernel> t;
    t.reserve(kKernels.size() + kMaxDeclaredKernels);
    t.assign(kKernels.begin(), kKernels.end());
    return t;
  }();
  return all;
}

}  // namespace

std::span<const PointKernel> kernels() { return table(); }

void add_kernel(const PointKernel& kernel) {
  if (table().size() == table().capacity()) {
    throw Error(ExitCode::usage, "at most " + std::to_string(kMaxDeclaredKernels) +
                                     " kernels can be declared in files");
  }
  table().push_back(kernel);
}

const PointKernel* find_kernel(std::string_view name) {
  for (const PointKernel& k : table()) {
    if (k.name == name) return &k;
  }
  return nullptr;
}

const PointKernel& ceiling_of(const PointKernel& kernel) {
  return *find_kernel(kernel.dim == 3 ? "copy" : "copy2");
}

}  // namespace rotbench
