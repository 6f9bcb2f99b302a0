// Sets of rotations to average: seeded clusters about a centre, and a user's set checked before
// any work.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include <glm/glm.hpp>
#include <glm/gtc/quaternion.hpp>

namespace rotbench::means {

struct RotationSet {
  std::vector<glm::vec4> rotations;  // (x, y, z, w), as the device reads them
  std::vector<float> weights;        // empty: every weight is 1
  bool weighted() const { return !weights.empty(); }
};

struct Cluster {
  std::size_t count = 0;
  double spread_rad = 0;   // each rotation lies within this angle of the centre
  bool weighted = false;   // weights uniform in [0.25, 1.75)
  bool antipodal = false;  // every other rotation stored as -q: the same rotation
  std::uint64_t seed = 1;
};

// `count` rotations centre * exp(v), v uniform in the ball of radius spread_rad (angle r =
// spread cbrt(u) about a uniform axis), each rounded once to float; the centre is a uniform
// rotation of the seed.
RotationSet clustered_set(const Cluster& cluster);
glm::dquat cluster_centre(std::uint64_t seed);

// Throws Error(usage) with one line naming the first problem: no rotations, a rotation that is
// not finite or far from unit length (| |q| - 1 | > 1e-3), a weight count that is not the
// rotation count, a negative or non-finite weight, or weights that are all zero.
void check_set(const RotationSet& set);

// Throws Error(usage) when a set of n rotations cannot be held on the host beside its device copy
// (lavapipe's device memory is the host's): n (16 + 4 weighted) bytes twice, against the
// machine's physical memory.
void check_host_memory(std::size_t n, bool weighted);

// Rotation i in double, normalised.
glm::dquat rotation_at(const RotationSet& set, std::size_t i);
double weight_at(const RotationSet& set, std::size_t i);

}  // namespace rotbench::means
