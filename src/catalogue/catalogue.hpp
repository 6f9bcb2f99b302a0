// The catalogue: every record kernel (kernels/record_kernel.hpp), declared in one file per
// group (per_point.cpp, conversions.cpp, maps.cpp, interpolation.cpp, chains.cpp, fractals.cpp),
// and the parameters and oracles that other code uses beside the tables.
#pragma once

#include <array>
#include <span>
#include <string_view>

#include <glm/glm.hpp>
#include <glm/gtc/quaternion.hpp>

#include "kernels/record_kernel.hpp"
#include "math/euler.hpp"

namespace rotbench {

// Every record kernel, in group order: per-point rotations, conversions, maps, interpolations,
// composition chains, fractals.
std::span<const RecordKernel> record_kernels();
// nullptr when no kernel has that name.
const RecordKernel* find_record_kernel(std::string_view name);

namespace catalogue {

// The conversions' Euler axis order (a, b, c) in params 0-2, and its matrix by GLM's rotate()s.
RecordParams euler_params(const math::EulerOrder& order);
glm::dmat3 euler_matrix(const std::array<int, 3>& axes, const glm::dvec3& t);

// Composition chains: params 0 = K steps, 1 = renormalise every M steps (0: never).
RecordParams chain_params(int steps, int every);

// Fractals: params 0 = iteration limit; Julia: c = (params 1, params 2). The pixels of a
// width x height image of `view` (x0, y0, x1, y1), row-major from the top.
RecordParams fractal_params(int iterations, glm::dvec2 julia_c = {-0.8, 0.156});
Records pixel_inputs(std::size_t width, std::size_t height, const glm::dvec4& view);
// The quaternion Julia set: params 0 = iteration limit, 1-4 = c's i, j, k and real part, 5 = the
// slice's k; a point (x, y, z) of the slice is q = x + y i + z j + k k. Its samples: each pixel
// of a width x height image of `view`, at `depth` values of z from z_front down to -z_front, a
// pixel's samples consecutive.
RecordParams quat_julia_params(int iterations,
                               const glm::dquat& c = glm::dquat(-0.291, -0.399, 0.339, 0.437),
                               double slice_k = 0);
Records volume_inputs(std::size_t width, std::size_t height, std::size_t depth,
                      const glm::dvec4& view, double z_front);

// The angle between two rotations given as quaternions of any length and sign: the angle a^-1 b
// turns by, 4 atan2(|a - b|, |a + b|) on the normalised, same-side pair (twice the angle between
// the unit quaternions, accurate near 0 and near pi where an acos of a.b is not); and SLERP in
// double, q0 (q0^-1 q1)^t.
double rotation_distance(glm::dquat a, glm::dquat b);
glm::dquat slerp(const glm::dquat& q0, const glm::dquat& q1, double t);

}  // namespace catalogue
}  // namespace rotbench
