// Error of a kernel's output against the float64 oracle, in units of eps (|v| + |t|), eps =
// 2^-23 (FLT_EPSILON, one ulp at 1), t the case's translation (0 but for a translating kernel): a
// rotation is linear, so its rounding error scales with |v|, and a translation's with |t|.
#pragma once

#include <cstddef>
#include <span>

#include <glm/glm.hpp>
#include <glm/gtc/quaternion.hpp>

#include "kernels/kernel.hpp"
#include "kernels/layout.hpp"

namespace rotbench {

inline constexpr double kEps = 0x1p-23;

struct ErrorStats {
  std::size_t points = 0;
  std::size_t unwritten = 0;  // output floats still holding the poison pattern, or not finite
  std::size_t past_end = 0;   // floats written after the output's end (KernelRun's guard)
  double max_err_eps = 0;     // max |out - oracle| / (eps (|v| + |t|))
  double rms_err_eps = 0;
  double max_abs_err = 0;       // max |out - oracle|
  double max_norm_err_eps = 0;  // max ||out - t| - |v|| / (eps (|v| + |t|))
};

class ErrorAccumulator {
 public:
  // A zero input with no translation must give an exactly zero output (any error counts as
  // infinite).
  void add(const glm::dvec3& input, const glm::dvec3& translation, const glm::dvec3& oracle,
           const glm::dvec3& output);
  void add_unwritten(std::size_t n) { stats_.unwritten += n; }
  ErrorStats result() const;

 private:
  ErrorStats stats_;
  double sum_sq_ = 0;
};

// Decodes a kernel's output (encode_points() encoding), checks every float was written and
// measures it against oracle_rotate(t.rotation, input) + t.translation.
ErrorStats measure_output(Layout layout, int dim, std::span<const glm::vec3> inputs,
                          const Transform& t, std::span<const float> output);

// The error of kernel k's float CPU reference on one point rotated by q (no translation), in
// eps |v|: what the worst-case search maximises and its replay reproduces.
double reference_error(const PointKernel& k, const glm::dquat& q, const glm::vec3& v);

}  // namespace rotbench
