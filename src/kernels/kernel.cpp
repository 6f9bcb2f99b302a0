#include "kernels/kernel.hpp"

#include <cmath>

#include "kernels/batch.hpp"
#include "math/glsl.hpp"
#include "rotbench/spirv/axis_angle.h"
#include "rotbench/spirv/complex.h"
#include "rotbench/spirv/copy.h"
#include "rotbench/spirv/copy2.h"
#include "rotbench/spirv/mat2.h"
#include "rotbench/spirv/mat3.h"
#include "rotbench/spirv/quat_fast.h"
#include "rotbench/spirv/quat_fast_precise.h"
#include "rotbench/spirv/quat_sandwich.h"

namespace rotbench {

namespace {

using Lib = math::Glsl<float>;

glm::vec3 xyz(const glm::vec4& v) { return {v.x, v.y, v.z}; }
glm::vec2 xy(const glm::vec3& v) { return {v.x, v.y}; }
glm::vec3 from2(const glm::vec2& v) { return {v.x, v.y, 0.0F}; }

// --- parameters: double -> float, rounded once -------------------------------------------

RotationParams no_params(const glm::dquat&) { return {}; }

RotationParams matrix_params(const glm::dquat& q) {
  const glm::dmat3 m = glm::mat3_cast(q);
  return {glm::vec4(glm::vec3(m[0]), 0), glm::vec4(glm::vec3(m[1]), 0),
          glm::vec4(glm::vec3(m[2]), 0)};
}

RotationParams quaternion_params(const glm::dquat& q) {
  return {glm::vec4(static_cast<float>(q.x), static_cast<float>(q.y), static_cast<float>(q.z),
                    static_cast<float>(q.w)),
          glm::vec4(0), glm::vec4(0)};
}

// Axis k and angle t of q = cos(t/2) + sin(t/2) k, with cos t and sin t taken in double.
RotationParams axis_angle_params(const glm::dquat& q) {
  const glm::dvec3 u{q.x, q.y, q.z};
  const double s = glm::length(u);
  const glm::dvec3 k = s > 0 ? u / s : glm::dvec3(1, 0, 0);
  const double t = 2 * std::atan2(s, q.w);
  return {glm::vec4(glm::vec3(k), static_cast<float>(std::cos(t))),
          glm::vec4(static_cast<float>(std::sin(t)), 0, 0, 0), glm::vec4(0)};
}

// The 2D kernels take rotations about z (math::rotation_about_z): t = 2 atan2(q.z, q.w).
glm::dvec2 unit_complex(const glm::dquat& q) {
  const double t = 2 * std::atan2(q.z, q.w);
  return {std::cos(t), std::sin(t)};
}

RotationParams matrix2_params(const glm::dquat& q) {
  const glm::dvec2 z = unit_complex(q);
  return {glm::vec4(glm::dvec4(z.x, z.y, -z.y, z.x)), glm::vec4(0), glm::vec4(0)};
}

RotationParams complex_params(const glm::dquat& q) {
  const glm::dvec2 z = unit_complex(q);
  return {glm::vec4(glm::dvec4(z.x, z.y, 0, 0)), glm::vec4(0), glm::vec4(0)};
}

// --- float CPU references: the kernels' formulas ------------------------------------------

glm::vec3 copy_reference(const RotationParams&, const glm::vec3& v) { return v; }

glm::vec3 matrix_reference(const RotationParams& p, const glm::vec3& v) {
  return glm::mat3(xyz(p[0]), xyz(p[1]), xyz(p[2])) * v;
}

glm::vec3 sandwich_reference(const RotationParams& p, const glm::vec3& v) {
  return Lib{}.quat_rotate_sandwich(p[0], v);
}

glm::vec3 fast_reference(const RotationParams& p, const glm::vec3& v) {
  return Lib{}.quat_rotate_fast(p[0], v);
}

glm::vec3 rodrigues_reference(const RotationParams& p, const glm::vec3& v) {
  return Lib{}.rodrigues_rotate(xyz(p[0]), p[0].w, p[1].x, v);
}

glm::vec3 matrix2_reference(const RotationParams& p, const glm::vec3& v) {
  return from2(glm::mat2(p[0].x, p[0].y, p[0].z, p[0].w) * xy(v));
}

glm::vec3 complex_reference(const RotationParams& p, const glm::vec3& v) {
  return from2(Lib{}.complex_multiply(glm::vec2(p[0].x, p[0].y), xy(v)));
}

// Error bounds, u = eps/2 = 2^-24 the unit roundoff. Rounding the parameters to float moves
// each by at most u relatively; a length-n dot product in float errs by at most gamma_n ~ n u
// times the sum of |terms| (Higham, Accuracy and Stability, 3.1). Bounds are first order in u.
constexpr std::array kKernels{
    Kernel{"copy", 3, "v' = v", "-", spirv_copy, 0, 0.0, "no arithmetic: the output is the input",
           no_params, copy_reference, apply_batch<copy_reference>},
    Kernel{"mat3", 3, "v' = R v", "mat3 * vec3", spirv_mat3, 15, 3.5,
           "per row (gamma_3 + u) sum_j |R_ij||v_j| <= 4u |v|; over 3 rows "
           "4u || |R| ||_2 |v| <= 4u sqrt(3) |v| = 3.46 eps |v|",
           matrix_params, matrix_reference, apply_batch<matrix_reference>},
    Kernel{"quat_sandwich", 3, "v' = q (0, v) q*", "quat_rotate_sandwich", spirv_quat_sandwich, 56,
           10.0,
           "each Hamilton product errs by <= (gamma_4 + ...) ~ 4u |p||q| per component, two "
           "products and |q|^2 = 1 +- 2u from rounding q: ~20u |v| = 10 eps |v|",
           quaternion_params, sandwich_reference, apply_batch<sandwich_reference>},
    Kernel{"quat_fast", 3, "t = 2 u x v; v' = v + w t + u x t", "quat_rotate_fast", spirv_quat_fast,
           30, 8.0,
           "rounding q moves the map by <= 4u |v|; t errs by <= 4u |v|, w t and u x t add "
           "<= 6u |v|, the two sums 2u |v|: 16u |v| = 8 eps |v|",
           quaternion_params, fast_reference, apply_batch<fast_reference>},
    Kernel{"quat_fast_precise", 3, "t = 2 u x v; v' = v + w t + u x t", "quat_rotate_fast",
           spirv_quat_fast_precise, 30, 8.0,
           "as quat_fast, every product rounded on its own (GLSL precise): rounding q moves the "
           "map by <= 4u |v|; t errs by <= 4u |v|, w t and u x t add "
           "<= 6u |v|, the two sums 2u |v|: 16u |v| = 8 eps |v|",
           quaternion_params, fast_reference, apply_batch<fast_reference>},
    Kernel{"axis_angle", 3, "v' = v cos t + (k x v) sin t + k (k.v)(1 - cos t)", "rodrigues_rotate",
           spirv_axis_angle, 31, 8.0,
           "rounding k, cos t, sin t moves the map by <= 5u |v|; the three terms err by <= 3u, "
           "4u, 4u of |v| and their sums 2u |v|: 16u |v| = 8 eps |v|",
           axis_angle_params, rodrigues_reference, apply_batch<rodrigues_reference>},
    Kernel{"copy2", 2, "v' = v", "-", spirv_copy2, 0, 0.0, "no arithmetic: the output is the input",
           no_params, copy_reference, apply_batch<copy_reference>},
    Kernel{"mat2", 2, "v' = [c -s; s c] v", "mat2 * vec2", spirv_mat2, 6, 2.2,
           "per row (gamma_2 + u)(|c||x| + |s||y|); over 2 rows 3u || |M| ||_2 |v| <= "
           "3u sqrt(2) |v| = 2.12 eps |v|",
           matrix2_params, matrix2_reference, apply_batch<matrix2_reference>},
    Kernel{"complex", 2, "v' = (c + is)(x + iy) = (cx - sy) + (sx + cy)i", "complex_multiply",
           spirv_complex, 6, 2.2, "the same products and sums as mat2: 2.12 eps |v|",
           complex_params, complex_reference, apply_batch<complex_reference>},
};

}  // namespace

std::span<const Kernel> kernels() { return kKernels; }

const Kernel* find_kernel(std::string_view name) {
  for (const Kernel& k : kKernels) {
    if (k.name == name) return &k;
  }
  return nullptr;
}

const Kernel& ceiling_of(const Kernel& kernel) {
  return *find_kernel(kernel.dim == 3 ? "copy" : "copy2");
}

}  // namespace rotbench
