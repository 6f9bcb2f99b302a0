// Data layouts of a point array in device memory, and their host-side encoding.
#pragma once

#include <array>
#include <cstddef>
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
  std::uint32_t stride;            // floats between consecutive points
  bool planar;                     // plane = point count (soa) or 1
  std::uint32_t floats_per_point;  // stored floats per point, padding included
};
LayoutShape shape_of(Layout layout, int dim);

// The type of each stored coordinate. float16 (16-bit storage, storageBuffer16BitAccess) halves
// the bytes of every layout; kernels widen to float, compute in float and narrow once at the
// store. The host encoding stays float: a float16 array is written from floats that must be
// float16 values (to_float16_points) and read back widened, which is exact.
enum class StorageFormat : std::uint8_t { float32, float16 };
inline constexpr std::array kStorageFormats{StorageFormat::float32, StorageFormat::float16};

std::string_view to_string(StorageFormat format);
std::optional<StorageFormat> parse_storage_format(std::string_view name);
inline std::size_t element_bytes(StorageFormat format) {
  return format == StorageFormat::float16 ? 2 : 4;
}

// The lengths |v| over which float16 storage's error bound holds (PointKernel::error_bound_for):
// from 2^-6, so that float16's subnormal spacing (2^-24) stays within 2^-18 |v|, to 2^15, far from
// its largest finite value (65504) after any rotation.
inline constexpr double kFloat16MinLength = 0x1p-6;
inline constexpr double kFloat16MaxLength = 0x1p15;

// The bit pattern written over every output float before a run: a NaN no kernel produces from
// finite input, so a float still holding it was not written (accuracy/error_stats.hpp counts
// them).
inline constexpr std::uint32_t kPoisonBits = 0x7fc0dead;

// Host copies of point arrays in a layout. Points are held as vec3 (z = 0 in 2D); the padded
// 3D layout stores w = 1 so the pass-through lane is distinguishable from the poison pattern.
std::vector<float> encode_points(Layout layout, int dim, std::span<const glm::vec3> points);
glm::vec3 decode_point(Layout layout, int dim, std::span<const float> data, std::size_t count,
                       std::size_t i);

}  // namespace rotbench
