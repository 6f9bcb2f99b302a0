// Seeded, reproducible inputs: random points, uniformly random rotations (Shoemake), and the
// fixed cases that break careless rotation code.
#pragma once

#include <cstdint>
#include <random>
#include <span>
#include <string>
#include <vector>

#include <glm/glm.hpp>
#include <glm/gtc/quaternion.hpp>

#include "kernels/kernel.hpp"

namespace rotbench {

// std::mt19937_64 is specified bit for bit; the distributions of <random> are not, so uniform
// numbers are built from its bits here and the inputs are the same with every standard library.
class Random {
 public:
  explicit Random(std::uint64_t seed) : engine_(seed) {}
  double uniform();  // [0, 1), 53 random bits
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }

 private:
  std::mt19937_64 engine_;
};

// Shoemake, "Uniform random rotations" (Graphics Gems III, 1992): uniform on SO(3).
glm::dquat uniform_rotation(Random& random);

struct TransformCase {
  std::string name;
  Transform transform;
};

// 3D: identity, 180 degrees about x, y, z and a random axis, near-identity turns, and random
// rotations. 2D (rotations about z): identity, quarter and half turns, near-identity, random.
// With translations (for a translating kernel), the random rotations again with a translation of
// the points' scale and with one of 10^3 times it.
std::vector<TransformCase> transform_cases(int dim, std::uint64_t seed, bool translations = false);

// n points uniform in [-1, 1]^dim (z = 0 in 2D).
std::vector<glm::vec3> random_points(std::size_t n, int dim, std::uint64_t seed);

// Axis-aligned points, the zero vector, and lengths from 1e-30 to 1e30.
std::vector<glm::vec3> special_points(int dim);

// The same points for a float16 point array: each nonzero point scaled by a power of two (exact)
// to a length in [2^-5, 2^8], inside [kFloat16MinLength, kFloat16MaxLength] (kernels/layout.hpp)
// after rounding, then each coordinate rounded to the nearest float16 value. The
// directions of the special points survive; their lengths from 1e-30 to 1e30 do not.
std::vector<glm::vec3> to_float16_points(std::span<const glm::vec3> points);

}  // namespace rotbench
