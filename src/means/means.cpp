#include "means/means.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include <Eigen/Eigenvalues>
#include <glm/gtx/quaternion.hpp>

#include "common/error.hpp"

namespace rotbench::means {

namespace {

constexpr double kUnitF32 = 0x1p-24;
constexpr double kUnitF64 = 0x1p-53;

double gamma(double n, double u) { return n * u / (1 - n * u); }

glm::dquat canonical(glm::dquat q) { return q.w < 0 ? -q : q; }

// The run's sum, once every workgroup is known to have stored its partial.
std::vector<double> checked_sum(const ReductionSum& s, const ReductionKernel& k) {
  if (s.unwritten > 0) {
    throw Error(ExitCode::failure, std::string(k.name) + ": " + std::to_string(s.unwritten) +
                                       " partial sums were not stored");
  }
  return s.values;
}

ChordalSum chordal_entries(const std::vector<double>& values) {
  ChordalSum m{};
  std::copy(values.begin(), values.end(), m.begin());
  return m;
}

// The Karcher mean's update in double, mu exp(v), by GLM's exp of the pure quaternion v/2. GLM's
// exp returns a default-constructed (unset) quaternion below its epsilon: no step there.
glm::dquat step(const glm::dquat& mu, const glm::dvec3& v) {
  if (0.5 * glm::length(v) < std::numeric_limits<double>::epsilon()) return mu;
  return glm::normalize(mu * glm::exp(glm::dquat(0, 0.5 * v)));
}

}  // namespace

ChordalSolution solve_chordal(const ChordalSum& m) {
  Eigen::Matrix4d a;
  std::size_t k = 0;
  for (int c = 0; c < 4; ++c) {
    for (int r = c; r < 4; ++r) {
      a(r, c) = m[k];
      a(c, r) = m[k];
      ++k;
    }
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix4d> solver(a);
  if (solver.info() != Eigen::Success) {
    throw Error(ExitCode::failure, "the chordal mean's eigenproblem did not converge");
  }
  const Eigen::Vector4d v = solver.eigenvectors().col(3);  // eigenvalues ascend
  return {canonical(glm::normalize(glm::dquat(v(3), v(0), v(1), v(2)))), solver.eigenvalues()(3),
          solver.eigenvalues()(3) - solver.eigenvalues()(2), a.norm()};
}

double chordal_error_bound(const ReductionKernel& kernel, const ChordalSolution& solution,
                           double weighted_norms, std::size_t partials) {
  const double chain = 4 + 255;  // adds in one accumulator (reduction.glsl)
  const double term = gamma(2, kUnitF32);
  const double adds =
      kernel.accumulator == Precision::f64 ? gamma(chain, kUnitF64) : gamma(chain, kUnitF32);
  const double host = gamma(static_cast<double>(partials), kUnitF64);
  const double dm = (term + adds + host) * weighted_norms;
  // Eigen's own backward error, a small multiple of u_64 |M|, is added to dM's.
  const double e = dm + 64 * kUnitF64 * solution.frobenius;
  const double gap = solution.gap - 2 * e;
  if (gap <= 0) return std::numeric_limits<double>::infinity();
  const double s = 2 * e / gap;
  return s >= 1 ? std::numbers::pi : 2 * std::asin(s);
}

glm::dquat chordal_mean_f64(const RotationSet& set) {
  glm::dmat4 m(0.0);
  for (std::size_t i = 0; i < set.rotations.size(); ++i) {
    const glm::dquat q = rotation_at(set, i);
    const glm::dvec4 v(q.x, q.y, q.z, q.w);
    m += weight_at(set, i) * glm::outerProduct(v, v);
  }
  ChordalSum s{};
  std::size_t k = 0;
  for (int c = 0; c < 4; ++c) {
    for (int r = c; r < 4; ++r) s[k++] = m[c][r];
  }
  return solve_chordal(s).mean;
}

KarcherOracle karcher_mean_f64(const RotationSet& set, double tolerance, int max_iterations) {
  glm::dquat mu = canonical(rotation_at(set, 0));
  for (int it = 1; it <= max_iterations; ++it) {
    glm::dvec3 sum(0.0);
    double weights = 0;
    const glm::dquat inverse = glm::inverse(mu);
    for (std::size_t i = 0; i < set.rotations.size(); ++i) {
      // GLM's log of a unit quaternion is (0, t/2 k) for its angle t in [0, 2 pi): on the
      // shorter side, t in [0, pi].
      const glm::dquat d = canonical(inverse * rotation_at(set, i));
      const glm::dquat l = glm::log(d);
      sum += weight_at(set, i) * 2.0 * glm::dvec3(l.x, l.y, l.z);
      weights += weight_at(set, i);
    }
    const glm::dvec3 v = sum / weights;
    mu = canonical(step(mu, v));
    if (glm::length(v) < tolerance) return {mu, it};
  }
  return {mu, max_iterations};
}

glm::dquat naive_mean(const RotationSet& set) {
  glm::dvec4 s(0.0);
  for (std::size_t i = 0; i < set.rotations.size(); ++i) {
    s += weight_at(set, i) * glm::dvec4(set.rotations[i]);
  }
  const glm::dvec4 n = glm::normalize(s);
  return canonical(glm::dquat(n.w, n.x, n.y, n.z));
}

double weighted_norms(const RotationSet& set) {
  double s = 0;
  for (std::size_t i = 0; i < set.rotations.size(); ++i) {
    const glm::dvec4 q(set.rotations[i]);
    s += weight_at(set, i) * glm::dot(q, q);
  }
  return s;
}

namespace {

void add(DeviceMean& m, const Timing& t) {
  m.device_seconds += t.device_seconds.value_or(t.host_seconds);
}

}  // namespace

DeviceMean chordal_mean(ReductionRun& run, const RotationSet& set, bool round_to_nearest) {
  DeviceMean m;
  run.poison_partials();
  add(m, run.run());
  const ChordalSolution s = solve_chordal(chordal_entries(checked_sum(run.sum(), run.kernel())));
  m.mean = s.mean;
  // Without RoundingModeRTE the driver may round toward zero, which doubles u.
  const double factor = round_to_nearest ? 1 : 2;
  m.error_bound_rad =
      factor * chordal_error_bound(run.kernel(), s, weighted_norms(set), run.partials());
  return m;
}

DeviceMean karcher_mean(ReductionRun& run, const RotationSet& set, double tolerance,
                        int max_iterations) {
  DeviceMean m;
  m.error_bound_rad = std::numeric_limits<double>::quiet_NaN();
  m.converged = false;
  glm::dquat mu = canonical(rotation_at(set, 0));
  for (m.iterations = 1; m.iterations <= max_iterations; ++m.iterations) {
    // The device sees mu in float: the step is taken from that mu.
    const glm::vec4 mu_f(static_cast<float>(mu.x), static_cast<float>(mu.y),
                         static_cast<float>(mu.z), static_cast<float>(mu.w));
    mu = glm::normalize(glm::dquat(mu_f.w, mu_f.x, mu_f.y, mu_f.z));
    run.set_mu(mu_f);
    run.poison_partials();
    add(m, run.run());
    const std::vector<double> s = checked_sum(run.sum(), run.kernel());
    const glm::dvec3 v = glm::dvec3(s[0], s[1], s[2]) / s[3];
    mu = canonical(step(mu, v));
    m.last_step_rad = glm::length(v);
    if (m.last_step_rad < tolerance) {
      m.converged = true;
      break;
    }
  }
  m.iterations = std::min(m.iterations, max_iterations);
  m.mean = mu;
  return m;
}

}  // namespace rotbench::means
