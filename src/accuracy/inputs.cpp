#include "accuracy/inputs.hpp"

#include <cmath>
#include <numbers>

#include <glm/gtc/packing.hpp>

namespace rotbench {

double Random::uniform() { return static_cast<double>(engine_() >> 11) * 0x1p-53; }

glm::dquat uniform_rotation(Random& random) {
  const double u1 = random.uniform();
  const double u2 = random.uniform();
  const double u3 = random.uniform();
  const double a = std::sqrt(1 - u1);
  const double b = std::sqrt(u1);
  const double tau = 2 * std::numbers::pi;
  return glm::dquat(b * std::cos(tau * u3), a * std::sin(tau * u2), a * std::cos(tau * u2),
                    b * std::sin(tau * u3));
}

namespace {

glm::dquat about(const glm::dvec3& axis, double angle) {
  return glm::angleAxis(angle, glm::normalize(axis));
}

glm::dvec3 random_axis(Random& random) {
  const glm::dquat q = uniform_rotation(random);
  return glm::normalize(glm::dvec3(q.x, q.y, q.z));
}

}  // namespace

std::vector<TransformCase> transform_cases(int dim, std::uint64_t seed, bool translations) {
  Random random(seed);
  const double pi = std::numbers::pi;
  std::vector<TransformCase> cases{{"identity", {glm::dquat(1, 0, 0, 0)}}};
  if (dim == 3) {
    cases.push_back({"half turn about x", {about({1, 0, 0}, pi)}});
    cases.push_back({"half turn about y", {about({0, 1, 0}, pi)}});
    cases.push_back({"half turn about z", {about({0, 0, 1}, pi)}});
    cases.push_back({"half turn about a random axis", {about(random_axis(random), pi)}});
    cases.push_back({"1e-4 rad about a random axis", {about(random_axis(random), 1e-4)}});
    cases.push_back({"1e-7 rad about a random axis", {about(random_axis(random), 1e-7)}});
    for (int i = 0; i < 4; ++i) {
      cases.push_back({"uniform random " + std::to_string(i), {uniform_rotation(random)}});
    }
  } else {
    const glm::dvec3 z{0, 0, 1};
    cases.push_back({"quarter turn", {about(z, pi / 2)}});
    cases.push_back({"half turn", {about(z, pi)}});
    cases.push_back({"1e-4 rad", {about(z, 1e-4)}});
    cases.push_back({"1e-7 rad", {about(z, 1e-7)}});
    for (int i = 0; i < 4; ++i) {
      cases.push_back({"random angle " + std::to_string(i), {about(z, random.uniform(-pi, pi))}});
    }
  }
  if (translations) {
    const std::size_t rotations = cases.size();
    for (const glm::dvec3& t : {glm::dvec3(0.3, -0.7, 1.1), glm::dvec3(1e3, -2e3, 5e2)}) {
      for (std::size_t i = rotations - 4; i < rotations; ++i) {
        TransformCase c = cases[i];
        c.name += " translated by (" + std::to_string(t.x) + ", " + std::to_string(t.y) + ", " +
                  std::to_string(t.z) + ")";
        c.transform.translation = t;
        cases.push_back(c);
      }
    }
  }
  return cases;
}

std::vector<glm::vec3> random_points(std::size_t n, int dim, std::uint64_t seed) {
  Random random(seed);
  std::vector<glm::vec3> points(n);
  for (glm::vec3& p : points) {
    for (int c = 0; c < dim; ++c) p[c] = static_cast<float>(random.uniform(-1, 1));
  }
  return points;
}

std::vector<glm::vec3> special_points(int dim) {
  std::vector<glm::vec3> points{glm::vec3(0)};
  for (int c = 0; c < dim; ++c) {
    glm::vec3 e(0);
    e[c] = 1;
    points.push_back(e);
    points.push_back(-e);
  }
  const glm::dvec3 direction =
      glm::normalize(dim == 3 ? glm::dvec3(1, -2, 3) : glm::dvec3(3, -2, 0));
  for (int e = -30; e <= 30; e += 5) {
    points.emplace_back(direction * std::pow(10.0, e));
  }
  return points;
}

std::vector<glm::vec3> to_float16_points(std::span<const glm::vec3> points) {
  std::vector<glm::vec3> out(points.begin(), points.end());
  for (glm::vec3& p : out) {
    const double length = glm::length(glm::dvec3(p));
    if (length == 0) continue;
    int e = 0;
    while (std::ldexp(length, e) < 0x1p-5) ++e;
    while (std::ldexp(length, e) > 0x1p8) --e;
    for (int c = 0; c < 3; ++c) {
      p[c] = glm::unpackHalf1x16(glm::packHalf1x16(std::ldexp(p[c], e)));
    }
  }
  return out;
}

}  // namespace rotbench
