#include "accuracy/error_stats.hpp"

#include <bit>
#include <cmath>
#include <limits>

#include "math/oracle.hpp"

namespace rotbench {

void ErrorAccumulator::add(const glm::dvec3& input, const glm::dvec3& translation,
                           const glm::dvec3& oracle, const glm::dvec3& output) {
  const double scale = kEps * (glm::length(input) + glm::length(translation));
  const double abs_err = glm::length(output - oracle);
  const double norm_err = std::abs(glm::length(output - translation) - glm::length(input));
  const auto relative = [&](double e) {
    if (e == 0) return 0.0;
    return scale > 0 ? e / scale : std::numeric_limits<double>::infinity();
  };
  const double err = relative(abs_err);
  ++stats_.points;
  stats_.max_err_eps = std::max(stats_.max_err_eps, err);
  stats_.max_abs_err = std::max(stats_.max_abs_err, abs_err);
  stats_.max_norm_err_eps = std::max(stats_.max_norm_err_eps, relative(norm_err));
  sum_sq_ += err * err;
}

ErrorStats ErrorAccumulator::result() const {
  ErrorStats s = stats_;
  s.rms_err_eps = s.points > 0 ? std::sqrt(sum_sq_ / static_cast<double>(s.points)) : 0.0;
  return s;
}

ErrorStats measure_output(Layout layout, int dim, std::span<const glm::vec3> inputs,
                          const Transform& t, std::span<const float> output) {
  ErrorAccumulator acc;
  std::size_t unwritten = 0;
  for (float f : output) {
    if (std::bit_cast<std::uint32_t>(f) == kPoisonBits || !std::isfinite(f)) ++unwritten;
  }
  acc.add_unwritten(unwritten);
  for (std::size_t i = 0; i < inputs.size(); ++i) {
    const glm::dvec3 v(inputs[i]);
    acc.add(v, t.translation, math::oracle_rotate(t.rotation, v) + t.translation,
            glm::dvec3(decode_point(layout, dim, output, inputs.size(), i)));
  }
  return acc.result();
}

double reference_error(const PointKernel& k, const glm::dquat& q, const glm::vec3& v) {
  const Transform t{q, glm::dvec3(0)};
  ErrorAccumulator acc;
  acc.add(glm::dvec3(v), glm::dvec3(0), math::oracle_rotate(q, glm::dvec3(v)),
          glm::dvec3(k.reference(k.encode(t), v)));
  return acc.result().max_err_eps;
}

}  // namespace rotbench
