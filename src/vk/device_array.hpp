// One array on the device, split into allocations no larger than the device allows
// (maxMemoryAllocationSize is 2 GiB on lavapipe: 64M padded points need 1 GiB, 256M need 4 GiB).
// Mapped on unified memory; device-local with host-visible staging otherwise (vk/memory_types.hpp).
// Values are stored as float or float16; the host side is float either way. The runner gives a
// point array its shape from the data layout (kernels/layout.hpp) and a record stream its words.
#pragma once

#include <span>
#include <utility>
#include <vector>

#include "vk/buffer.hpp"

namespace rotbench::vk {

enum class MemoryMode { automatic, mapped, staged };

// Whether an array of this mode is staged on the device: automatic stages unless the memory is
// unified.
inline bool is_staged(MemoryMode mode, const DeviceInfo& device) {
  return mode == MemoryMode::staged || (mode == MemoryMode::automatic && !device.unified_memory);
}

// How an array's values sit in memory: `planes` planes one after another (one per coordinate
// for planar points), each of `count` elements of `stride` values.
struct ArrayShape {
  std::uint32_t planes = 1;
  std::uint32_t stride = 1;
  bool float16 = false;  // values stored as float16 (16-bit storage), else float
};

class DeviceArray {
 public:
  // max_segment_bytes: 0 for the device's limit; smaller values split the array further.
  DeviceArray(const Context& context, const ArrayShape& shape, std::size_t count, MemoryMode mode,
              std::size_t max_segment_bytes = 0);

  std::size_t count() const { return count_; }
  bool staged() const { return staged_; }
  // Elements of one allocation: a dispatch never crosses a segment boundary.
  std::size_t segment_points() const { return segment_points_; }
  // Device address of coordinate c of element i.
  ::vk::DeviceAddress address(int c, std::size_t i) const;
  // The storage-buffer range of elements [first, first + n) of coordinate c's plane (planar), or
  // of the interleaved array (every c gives the same range). They must lie in one segment.
  ::vk::DescriptorBufferInfo range(int c, std::size_t first, std::size_t n) const;
  // Values between consecutive elements in one plane, and the bytes of each.
  std::uint32_t plane_stride() const { return shape_.stride; }
  std::size_t element_bytes() const { return shape_.float16 ? 2 : sizeof(float); }

  // Host data holds the planes one after another (encode_points()'s encoding of points). A
  // float16 array takes only floats that are float16 values (or NaN), so that what the device
  // reads is what the caller's oracle sees; any other throws.
  void write(std::span<const float> encoded);
  void read(std::span<float> encoded) const;
  void fill(float value);

  // Staged mode: copies between the staging buffers and the device buffers.
  void record_upload(const ::vk::raii::CommandBuffer& cmd) const;
  void record_download(const ::vk::raii::CommandBuffer& cmd) const;

 private:
  struct Segment {
    Buffer device;
    std::optional<Buffer> staging;
    std::size_t first_float;  // in the host encoding
    std::size_t floats;       // coordinates held
  };
  // The segment holding element i of coordinate c's plane, and i's index within it.
  std::pair<const Segment&, std::size_t> locate(int c, std::size_t i) const;
  template <typename F>
  void for_each_host_slice(F&& f) const;
  void allocate(const Context& context, MemoryMode mode, std::size_t max_segment_bytes);

  ArrayShape shape_;
  std::size_t count_;
  bool staged_;
  std::size_t segment_points_;
  std::size_t segments_per_plane_;
  std::vector<Segment> segments_;  // plane-major
};

}  // namespace rotbench::vk
