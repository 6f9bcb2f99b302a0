// Data layouts of a point array in device memory, and their host-side encoding.
#pragma once

#include <cstdint>
#include <optional>
#include <span>
#include <string_view>
#include <vector>

#include <glm/glm.hpp>

namespace rotbench {

// padded: 3D points as vec4 (w passed through), 2D as vec2. packed: 3D as float3, no padding
// (2D has no packed form distinct from padded). soa: one array per coordinate.
enum class Layout : std::uint8_t { padded, packed, soa };

std::string_view to_string(Layout layout);
std::optional<Layout> parse_layout(std::string_view name);
// The layouts a kernel of this dimension runs in.
std::span<const Layout> layouts_for(int dim);

// How point i's coordinate c sits in a float array: data[i * stride + c * plane].
struct LayoutShape {
  std::uint32_t stride;           // floats between consecutive points
  bool planar;                    // plane = point count (soa) or 1
  std::uint32_t floats_per_point; // stored floats per point, padding included
};
LayoutShape shape_of(Layout layout, int dim);

// Host copies of point arrays in a layout. Points are held as vec3 (z = 0 in 2D); the padded
// 3D layout stores w = 1 so the pass-through lane is distinguishable from the poison pattern.
std::vector<float> encode_points(Layout layout, int dim, std::span<const glm::vec3> points);
glm::vec3 decode_point(Layout layout, int dim, std::span<const float> data, std::size_t count,
                       std::size_t i);

}  // namespace rotbench
