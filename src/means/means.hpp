// The mean of many rotations (lecture, "Not Covered"), two ways, on the device and in float64:
//   chordal: the unit eigenvector of the largest eigenvalue of M = sum w_i q_i q_i^T (Markley et
//            al. 2007; scipy's Rotation.mean), M summed on the device (reductions.cpp), the
//            eigenvector found on the host (Eigen, in double);
//   Karcher: the geodesic mean, mu <- mu exp(sum w_i log(mu^-1 q_i) / sum w_i) from the set's
//            first rotation until the step is below a tolerance, each step one map and one
//            reduction on the device.
// The float64 oracles read the rotations as the device does (rounded to float), and are written
// without the shaders/lib formulas: GLM's outerProduct, inverse, log and exp in double.
#pragma once

#include <array>

#include <glm/glm.hpp>
#include <glm/gtc/quaternion.hpp>

#include "kernels/reduction_kernel.hpp"
#include "means/reduction_run.hpp"
#include "means/sets.hpp"

namespace rotbench::means {

// The chordal sum's ten distinct entries, in the kernel's order (chordal_sum.comp), and the mean
// they give.
using ChordalSum = std::array<double, 10>;
struct ChordalSolution {
  glm::dquat mean;       // w >= 0
  double largest = 0;    // lambda_1 of M
  double gap = 0;        // lambda_1 - lambda_2
  double frobenius = 0;  // |M|_F
};
ChordalSolution solve_chordal(const ChordalSum& m);

// A bound, in radians, on the angle between the chordal mean of a device sum and the exact
// chordal mean of the same float rotations, on any conformant driver: each entry of M is a sum
// of terms rounded twice (w q, then (w q) q^T) added in at most 4 + 255 steps in the
// accumulator's precision (reduction.glsl: 4 rotations per invocation, 256 invocations added in
// any order, at most 255 steps deep), then in double on the host, so |dM|_2 <= |dM|_F <= gamma
// sum_i w_i |q_i|^2 with gamma = n u / (1 - n u) (Higham, "Accuracy and Stability of Numerical
// Algorithms", 3.1). By Davis and Kahan's sin theta theorem (in Yu, Wang and Samworth 2015's form)
// the top eigenvector moves by sin theta <= 2 |dM|_2 / gap, the gap of the exact M being at least
// the computed gap less 2 |dM|_2 (Weyl), and a rotation's angle is twice its quaternion's. Infinity
// where the gap is too small to bound anything.
double chordal_error_bound(const ReductionKernel& kernel, const ChordalSolution& solution,
                           double weighted_norms, std::size_t partials);

// The float64 oracles.
glm::dquat chordal_mean_f64(const RotationSet& set);
struct KarcherOracle {
  glm::dquat mean;
  int iterations = 0;
};
KarcherOracle karcher_mean_f64(const RotationSet& set, double tolerance = 1e-13,
                               int max_iterations = 200);
// normalize(sum w_i q_i), the sign of each q_i as stored: the average a reader might try first,
// which a set with q and -q mixed defeats.
glm::dquat naive_mean(const RotationSet& set);
// sum_i w_i |q_i|^2 of the float rotations: the scale of the chordal sum's rounding.
double weighted_norms(const RotationSet& set);

// A mean on the device.
struct DeviceMean {
  glm::dquat mean;
  int iterations = 1;          // device passes: 1 for the chordal mean
  bool converged = true;       // the Karcher step fell below the tolerance
  double last_step_rad = 0;    // the Karcher step's length at the end
  double device_seconds = 0;   // the passes' dispatches, by timestamps (host time without)
  double error_bound_rad = 0;  // chordal: chordal_error_bound; Karcher: not derived (NaN)
};

// The set must be on the run (set_rotations, set_weights). Each pass is checked: its partials
// poisoned first, and every workgroup's found written, or Error(failure).
DeviceMean chordal_mean(ReductionRun& run, const RotationSet& set, bool round_to_nearest);
DeviceMean karcher_mean(ReductionRun& run, const RotationSet& set, double tolerance,
                        int max_iterations);

}  // namespace rotbench::means
