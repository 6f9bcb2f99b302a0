// The inputs of a run's cases, made once per dimension and point count from the seed.
#include <algorithm>
#include <numbers>

#include "accuracy/inputs.hpp"
#include "math/oracle.hpp"
#include "suite/cached.hpp"

namespace rotbench {

Suite::Inputs& Suite::inputs(int dim, std::size_t n) {
  auto& slot = inputs_[{dim, n}];
  if (slot) return *slot;
  auto in = std::make_unique<Inputs>();
  in->points = random_points(n, dim, options_.seed);
  const auto special = special_points(dim);
  std::copy_n(special.begin(), std::min(n, special.size()), in->points.begin());
  if (options_.run.storage == StorageFormat::float16) in->points = to_float16_points(in->points);
  Random random(options_.seed + 1);
  const glm::dquat random_3d = uniform_rotation(random);
  const double random_angle = random.uniform(-std::numbers::pi, std::numbers::pi);
  in->transform.rotation = dim == 3 ? options_.rotation.value_or(random_3d)
                                    : math::rotation_about_z(options_.angle.value_or(random_angle));
  for (int c = 0; c < 3; ++c) in->transform.translation[c] = random.uniform(-1, 1);
  if (options_.cpu) {
    in->packed_in = encode_points(Layout::packed, dim, in->points);
    in->planar_in = encode_points(Layout::soa, dim, in->points);
    in->packed_out.assign(in->packed_in.size(), 0.0F);
    in->planar_out.assign(in->planar_in.size(), 0.0F);
  }
  slot = std::move(in);
  return *slot;
}

}  // namespace rotbench
