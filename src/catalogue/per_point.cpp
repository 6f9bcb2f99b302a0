// Per-point rotations: a point and its own rotation in each representation's natural storage,
// to measure what each costs in bytes, throughput and accuracy.
#include <algorithm>
#include <array>
#include <cmath>

#include "accuracy/error_stats.hpp"
#include "catalogue/catalogue.hpp"
#include "catalogue/groups.hpp"
#include "catalogue/records.hpp"
#include "math/oracle.hpp"

namespace rotbench::catalogue {

namespace {

constexpr std::string_view kGroup = "per_point";

// --- inputs: the points of the uniform kernels, each with a rotation of the catalogue's set ----

// The rotation q stored as a kernel of storage mat3, quat or axis_angle reads it (in1, rounded
// to float), and q as the truth (RecordKernel::record_of_rotation).
template <Storage S>
void rotation_record(const glm::dquat& q, Records& r) {
  if constexpr (S == Storage::mat3) {
    push(r.in1, glm::mat3_cast(q));
  } else if constexpr (S == Storage::quat) {
    push(r.in1, {q.x, q.y, q.z, q.w});
  } else {
    static_assert(S == Storage::axis_angle);
    // Not glm::angle(q), which takes asin for |w| near 1 and so assumes w >= 0.
    const glm::dvec3 u(q.x, q.y, q.z);
    const double s = glm::length(u);
    const double t = 2 * std::atan2(s, q.w);
    const glm::dvec3 k = s == 0 ? glm::dvec3(1, 0, 0) : u / s;
    push(r.in1, {k.x, k.y, k.z, t});
  }
  push_truth(r.truth, q);
}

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
    if constexpr (S == Storage::mat3 || S == Storage::quat || S == Storage::axis_angle) {
      rotation_record<S>(q, r);
      continue;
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

// --- oracle: |out - R v| / (eps |v|), as the uniform kernels are measured ----------------------

// A zero point must stay exactly zero.
double point_error(const glm::dvec3& v, const glm::dquat& q, const glm::dvec3& out) {
  const double d = glm::length(out - math::oracle_rotate(q, v));
  const double len = glm::length(v);
  if (len == 0) return d == 0 ? 0 : kInf;
  return d / (kEps * len);
}

double per_point_error(const RecordParams&, const double* in0, const double*, const double* truth,
                       const double* out) {
  return point_error(vec3_at(in0), quat_at(truth), vec3_at(out));
}

double per_point_error_2d(const RecordParams&, const double* in0, const double*,
                          const double* truth, const double* out) {
  return point_error({in0[0], in0[1], 0}, quat_at(truth), {out[0], out[1], 0});
}

// --- references: the shaders' process(), the same shaders/lib calls ---------------------------

void pp_mat3_ref(const RecordParams&, const double* in0, const double* in1, double* out) {
  F::put(out, F::m3(in1) * F::v3(in0));
}
void pp_quat_ref(const RecordParams&, const double* in0, const double* in1, double* out) {
  F::put(out, Lib{}.quat_rotate_fast(F::v4(in1), F::v3(in0)));
}
void pp_axis_angle_ref(const RecordParams&, const double* in0, const double* in1, double* out) {
  F::put(out, Lib{}.axis_angle_rotate(F::v4(in1), F::v3(in0)));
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

// Bounds as kernels/point_kernels.cpp derives them, u = 2^-24.
const std::array kKernels{
    RecordKernel{.name = "pp_mat3",
                 .group = kGroup,
                 .formula = "v'_i = R_i v_i",
                 .glsl = "mat3 * vec3",
                 .shader = "pp_mat3.comp",
                 .in0 = 3,
                 .in1 = 9,
                 .out = 3,
                 .truth_size = 4,
                 .flops = 15,
                 .error_bound = 3.5,
                 .error_unit = kEpsV,
                 .error_bound_why = "as mat3, whose u per row beside gamma_3 is this rounding of "
                                    "R_i to float: 3.46 eps |v|",
                 .error_bound_gap = ROTBENCH_MATRIX_GAP,
                 .steppable_in0 = true,
                 .record_of_rotation = rotation_record<Storage::mat3>,
                 .inputs = per_point_inputs<Storage::mat3>,
                 .reference = pp_mat3_ref,
                 .error = per_point_error},
    RecordKernel{.name = "pp_quat",
                 .group = kGroup,
                 .formula = "v'_i = q_i v_i q_i*",
                 .glsl = "quat_rotate_fast",
                 .shader = "pp_quat.comp",
                 .in0 = 3,
                 .in1 = 4,
                 .out = 3,
                 .truth_size = 4,
                 .flops = 30,
                 .error_bound = 8.0,
                 .error_unit = kEpsV,
                 .error_bound_why = "as quat_fast: 16u |v| = 8 eps |v|",
                 .steppable_in0 = true,
                 .record_of_rotation = rotation_record<Storage::quat>,
                 .inputs = per_point_inputs<Storage::quat>,
                 .reference = pp_quat_ref,
                 .error = per_point_error},
    RecordKernel{
        .name = "pp_axis_angle",
        .group = kGroup,
        .formula = "v'_i = Rodrigues(k_i, t_i) v_i",
        .glsl = "rodrigues_rotate",
        .shader = "pp_axis_angle.comp",
        .in0 = 3,
        .in1 = 4,
        .out = 3,
        .truth_size = 4,
        .flops = 31,
        .transcendentals = 2,
        .error_bound = 12.0,
        .error_unit = kEpsV,
        .error_bound_why =
            "axis_angle's 8 eps |v| with cos t, sin t evaluated per point, "
            "whose 2.5u each reach v through three terms: 11.75 eps |v|. " ROTBENCH_SINCOS_ACCURACY,
        .error_bound_gap =
            "as axis_angle, with the per-point sine and cosine: " ROTBENCH_SINCOS_GAP,
        .steppable_in0 = true,
        .record_of_rotation = rotation_record<Storage::axis_angle>,
        .inputs = per_point_inputs<Storage::axis_angle>,
        .reference = pp_axis_angle_ref,
        .error = per_point_error},
    RecordKernel{.name = "pp_euler",
                 .group = kGroup,
                 .formula = "v'_i = Rx(a_i) Ry(b_i) Rz(c_i) v_i",
                 .glsl = "euler_to_mat3",
                 .shader = "pp_euler.comp",
                 .in0 = 3,
                 .in1 = 3,
                 .out = 3,
                 .truth_size = 4,
                 .flops = 51,
                 .transcendentals = 6,
                 .error_bound = 15.0,
                 .error_unit = kEpsV,
                 .error_bound_why =
                     "euler_to_mat3's entries (~18u) and the product with v (4u sqrt 3): "
                     "~29u |v| = 14.5 eps |v|. " ROTBENCH_SINCOS_ACCURACY,
                 .error_bound_gap = "euler_to_mat3's entries are most of it, with that kernel's "
                                    "gap: " ROTBENCH_SINCOS_GAP,
                 .steppable_in0 = true,
                 .inputs = per_point_inputs<Storage::euler_xyz>,
                 .reference = pp_euler_ref,
                 .error = per_point_error},
    RecordKernel{.name = "pp_complex",
                 .group = kGroup,
                 .formula = "w'_i = z_i w_i",
                 .glsl = "complex_multiply",
                 .shader = "pp_complex.comp",
                 .in0 = 2,
                 .in1 = 2,
                 .out = 2,
                 .truth_size = 4,
                 .flops = 6,
                 .error_bound = 2.2,
                 .error_unit = kEpsV,
                 .error_bound_why = "as complex, whose u per row beside gamma_2 is this rounding "
                                    "of z_i to float: 2.12 eps |v|",
                 .steppable_in0 = true,
                 .inputs = per_point_inputs<Storage::complex>,
                 .reference = pp_complex_ref,
                 .error = per_point_error_2d},
    RecordKernel{.name = "pp_mat2",
                 .group = kGroup,
                 .formula = "v'_i = M_i v_i",
                 .glsl = "mat2 * vec2",
                 .shader = "pp_mat2.comp",
                 .in0 = 2,
                 .in1 = 4,
                 .out = 2,
                 .truth_size = 4,
                 .flops = 6,
                 .error_bound = 2.2,
                 .error_unit = kEpsV,
                 .error_bound_why = "as mat2, whose u per row beside gamma_2 is this rounding of "
                                    "M_i to float: 2.12 eps |v|",
                 .steppable_in0 = true,
                 .inputs = per_point_inputs<Storage::mat2>,
                 .reference = pp_mat2_ref,
                 .error = per_point_error_2d},
};

}  // namespace

std::span<const RecordKernel> per_point_kernels() { return kKernels; }

}  // namespace rotbench::catalogue
