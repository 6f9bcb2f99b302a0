#include "catalogue/records.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>

#include "catalogue/catalogue.hpp"

namespace rotbench::catalogue {

void push(std::vector<double>& v, const glm::dmat3& m) {
  push(v, {m[0][0], m[0][1], m[0][2], m[1][0], m[1][1], m[1][2], m[2][0], m[2][1], m[2][2]});
}

void push_truth(std::vector<double>& v, const glm::dquat& q) {
  v.insert(v.end(), {q.x, q.y, q.z, q.w});
}

glm::dquat quat_at(const double* p) { return {p[3], p[0], p[1], p[2]}; }
glm::dvec3 vec3_at(const double* p) { return {p[0], p[1], p[2]}; }
glm::dmat3 mat3_at(const double* p) { return {vec3_at(p), vec3_at(p + 3), vec3_at(p + 6)}; }
double to_float(double x) { return static_cast<double>(static_cast<float>(x)); }

double max_abs_diff(const glm::dmat3& a, const glm::dmat3& b) {
  double m = 0;
  for (int c = 0; c < 3; ++c) {
    for (int r = 0; r < 3; ++r) m = std::max(m, std::abs(a[c][r] - b[c][r]));
  }
  return m;
}

double quat_distance(const glm::dquat& q, const glm::dquat& p) {
  return glm::length(glm::dvec4(q.x - p.x, q.y - p.y, q.z - p.z, q.w - p.w));
}

double quat_distance_up_to_sign(const glm::dquat& q, const glm::dquat& p) {
  const glm::dvec4 a(q.x, q.y, q.z, q.w);
  const glm::dvec4 b(p.x, p.y, p.z, p.w);
  return std::min(glm::length(a - b), glm::length(a + b));
}

glm::dquat rotation_of_vector(const glm::dvec3& w) {
  const double t = glm::length(w);
  return t == 0 ? glm::dquat(1, 0, 0, 0) : glm::angleAxis(t, w / t);
}

glm::dvec3 random_axis(Random& random) {
  const glm::dquat q = uniform_rotation(random);
  return glm::normalize(glm::dvec3(q.x, q.y, q.z));
}

std::vector<glm::dquat> rotations(std::size_t n, std::uint64_t seed) {
  const glm::dvec3 diagonal = glm::normalize(glm::dvec3(1, -2, 3));
  std::vector<glm::dquat> out{glm::dquat(1, 0, 0, 0),         glm::dquat(0, 1, 0, 0),
                              glm::dquat(0, 0, 1, 0),         glm::dquat(0, 0, 0, 1),
                              glm::dquat(-0.0, 0.6, 0, 0.8),  glm::angleAxis(kPi, diagonal),
                              glm::angleAxis(1e-6, diagonal), glm::angleAxis(kPi - 1e-6, diagonal),
                              glm::dquat(-1, 0, 0, 0),        glm::angleAxis(2.0, diagonal) * -1.0};
  out.resize(std::min(n, out.size()));
  Random random(seed);
  while (out.size() < n) out.push_back(uniform_rotation(random));
  return out;
}

void quat_record(const glm::dquat& q, Records& r) {
  push(r.in0, {q.x, q.y, q.z, q.w});
  push_truth(r.truth, q);
}

void matrix_record(const glm::dquat& q, Records& r) {
  push(r.in0, glm::mat3_cast(q));
  push_truth(r.truth, q);
}

namespace {

Records records_of_rotations(std::size_t n, std::uint64_t seed,
                             void (*record)(const glm::dquat&, Records&)) {
  Records r;
  r.count = n;
  for (const glm::dquat& q : rotations(n, seed)) record(q, r);
  return r;
}

}  // namespace

Records quat_inputs(std::size_t n, const RecordParams&, std::uint64_t seed) {
  return records_of_rotations(n, seed, quat_record);
}

Records matrix_inputs(std::size_t n, const RecordParams&, std::uint64_t seed) {
  return records_of_rotations(n, seed, matrix_record);
}

double rotation_distance(glm::dquat a, glm::dquat b) {
  a = glm::normalize(a);
  b = glm::normalize(b);
  if (glm::dot(a, b) < 0) b = -b;
  const glm::dvec4 u(a.x, a.y, a.z, a.w);
  const glm::dvec4 v(b.x, b.y, b.z, b.w);
  // The quaternions lie at 4D angle t = 2 atan2(|u - v|, |u + v|) apart; a^-1 b has scalar part
  // u.v = cos t, so it turns by 2t.
  return 4 * std::atan2(glm::length(u - v), glm::length(u + v));
}

RecordKernel with_builtin_atan(std::span<const RecordKernel> group, std::string_view base,
                               const BuiltinAtan& build) {
  const auto found = std::ranges::find(group, base, &RecordKernel::name);
  if (found == group.end()) throw std::logic_error("no catalogue kernel " + std::string(base));
  RecordKernel k = *found;
  k.name = build.name;
  k.shader = build.shader;
  k.defines = build.defines;
  k.error_bound = build.error_bound;
  k.error_bound_why = build.error_bound_why;
  k.error_bound_gap = {};
  k.rules_reference = nullptr;
  k.variant_of = found->name;
  // No worst-case search: its CPU reference is the base kernel's.
  k.steppable_in0 = false;
  k.steppable_in1 = false;
  k.record_of_rotation = nullptr;
  return k;
}

std::vector<RecordKernel> joined(std::span<const RecordKernel> kernels,
                                 std::span<const RecordKernel> builds) {
  std::vector<RecordKernel> out(kernels.begin(), kernels.end());
  out.insert(out.end(), builds.begin(), builds.end());
  return out;
}

}  // namespace rotbench::catalogue
