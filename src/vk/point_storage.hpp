// One point array on the device, in a data layout, split into allocations no larger than the
// device allows (maxMemoryAllocationSize is 2 GiB on lavapipe: 64M padded points need 1 GiB,
// 256M need 4 GiB). Mapped on unified memory; device-local with host-visible staging otherwise.
// Coordinates are stored as float or float16 (StorageFormat); the host side is float either way.
#pragma once

#include <span>
#include <utility>
#include <vector>

#include "kernels/layout.hpp"
#include "vk/buffer.hpp"

namespace rotbench::vk {

enum class MemoryMode { automatic, mapped, staged };

class PointStorage {
 public:
  // max_segment_bytes: 0 for the device's limit; smaller values split the array further.
  PointStorage(const Context& context, Layout layout, int dim, std::size_t count, MemoryMode mode,
               StorageFormat format = StorageFormat::float32, std::size_t max_segment_bytes = 0);
  // An array of records of `words` 32-bit words each (a record kernel's stream: 2 words per
  // double), interleaved in one plane.
  PointStorage(const Context& context, std::uint32_t words, std::size_t count, MemoryMode mode,
               std::size_t max_segment_bytes = 0);

  std::size_t count() const { return count_; }
  bool staged() const { return staged_; }
  // Points of one allocation: a dispatch never crosses a segment boundary.
  std::size_t segment_points() const { return segment_points_; }
  // Device address of coordinate c of point i.
  ::vk::DeviceAddress address(int c, std::size_t i) const;
  // The storage-buffer range of points [first, first + n) of coordinate c's plane (soa), or of
  // the interleaved array (other layouts: every c gives the same range). The points must lie in
  // one segment.
  ::vk::DescriptorBufferInfo range(int c, std::size_t first, std::size_t n) const;
  // Coordinates between consecutive points in one plane, and the bytes of each.
  std::uint32_t plane_stride() const { return plane_stride_; }
  std::size_t element_bytes() const { return element_bytes_; }

  // Host data is encode_points()'s encoding: planes one after another. A float16 array takes
  // only floats that are float16 values (or NaN), so that what the device reads is what the
  // caller's oracle sees; any other throws.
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
  // The segment holding point i of coordinate c's plane, and i's index within it.
  std::pair<const Segment&, std::size_t> locate(int c, std::size_t i) const;
  template <typename F>
  void for_each_host_slice(F&& f) const;
  void allocate(const Context& context, MemoryMode mode, std::size_t max_segment_bytes);

  std::size_t count_;
  std::uint32_t plane_stride_;  // coordinates per point in one plane
  StorageFormat format_ = StorageFormat::float32;
  std::size_t element_bytes_ = sizeof(float);
  std::uint32_t planes_;
  bool planar_;
  bool staged_;
  std::size_t segment_points_;
  std::size_t segments_per_plane_;
  std::vector<Segment> segments_;  // plane-major
};

}  // namespace rotbench::vk
