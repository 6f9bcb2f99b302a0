#include "means/sets.hpp"

#include <cmath>
#include <string>

#include <unistd.h>

#include "accuracy/inputs.hpp"
#include "common/error.hpp"

namespace rotbench::means {

glm::dquat cluster_centre(std::uint64_t seed) {
  Random random(seed);
  return uniform_rotation(random);
}

RotationSet clustered_set(const Cluster& cluster) {
  Random random(cluster.seed);
  const glm::dquat centre = uniform_rotation(random);
  RotationSet set;
  set.rotations.reserve(cluster.count);
  for (std::size_t i = 0; i < cluster.count; ++i) {
    // The axis of a uniform rotation is uniform on the sphere.
    const glm::dquat a = uniform_rotation(random);
    const glm::dvec3 axis = glm::normalize(glm::dvec3(a.x, a.y, a.z));
    const double r = cluster.spread_rad * std::cbrt(random.uniform());
    glm::dquat q = centre * glm::angleAxis(r, axis);
    if (cluster.antipodal && i % 2 == 1) q = -q;
    set.rotations.emplace_back(static_cast<float>(q.x), static_cast<float>(q.y),
                               static_cast<float>(q.z), static_cast<float>(q.w));
    if (cluster.weighted) set.weights.push_back(static_cast<float>(random.uniform(0.25, 1.75)));
  }
  return set;
}

void check_set(const RotationSet& set) {
  if (set.rotations.empty()) throw Error(ExitCode::usage, "the set of rotations is empty");
  for (std::size_t i = 0; i < set.rotations.size(); ++i) {
    const glm::dvec4 q(set.rotations[i]);
    const double n = glm::length(q);
    if (!std::isfinite(n)) {
      throw Error(ExitCode::usage, "rotation " + std::to_string(i) + " is not finite");
    }
    if (std::abs(n - 1) > 1e-3) {
      throw Error(ExitCode::usage, "rotation " + std::to_string(i) + " has length " +
                                       std::to_string(n) + ", not a unit quaternion");
    }
  }
  if (!set.weighted()) return;
  if (set.weights.size() != set.rotations.size()) {
    throw Error(ExitCode::usage, std::to_string(set.weights.size()) + " weights for " +
                                     std::to_string(set.rotations.size()) + " rotations");
  }
  bool any = false;
  for (std::size_t i = 0; i < set.weights.size(); ++i) {
    const float w = set.weights[i];
    if (!std::isfinite(w)) {
      throw Error(ExitCode::usage, "weight " + std::to_string(i) + " is not finite");
    }
    if (w < 0) throw Error(ExitCode::usage, "weight " + std::to_string(i) + " is negative");
    any = any || w > 0;
  }
  if (!any) throw Error(ExitCode::usage, "every weight is zero: the mean is undefined");
}

void check_host_memory(std::size_t n, bool weighted) {
  const auto pages = static_cast<std::uint64_t>(sysconf(_SC_PHYS_PAGES));
  const auto page = static_cast<std::uint64_t>(sysconf(_SC_PAGESIZE));
  const std::uint64_t have = pages * page;
  const std::uint64_t per = 2 * (sizeof(glm::vec4) + (weighted ? sizeof(float) : 0));
  if (have > 0 && n > have / per) {
    throw Error(ExitCode::usage,
                std::to_string(n) + " rotations need " +
                    std::to_string((static_cast<std::uint64_t>(n) / 1024 * per) >> 10) +
                    " MiB of host memory; this machine has " + std::to_string(have >> 20) + " MiB");
  }
}

glm::dquat rotation_at(const RotationSet& set, std::size_t i) {
  const glm::vec4& q = set.rotations[i];
  return glm::normalize(glm::dquat(q.w, q.x, q.y, q.z));
}

double weight_at(const RotationSet& set, std::size_t i) {
  return set.weighted() ? static_cast<double>(set.weights[i]) : 1.0;
}

}  // namespace rotbench::means
