#include "vk/point_storage.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <string>

#include <glm/gtc/packing.hpp>

#include "vk/error.hpp"

namespace rotbench::vk {

namespace {
constexpr auto kStorage = ::vk::BufferUsageFlagBits::eStorageBuffer;
constexpr auto kTransferSrc = ::vk::BufferUsageFlagBits::eTransferSrc;
constexpr auto kTransferDst = ::vk::BufferUsageFlagBits::eTransferDst;
constexpr auto kHost =
    ::vk::MemoryPropertyFlagBits::eHostVisible | ::vk::MemoryPropertyFlagBits::eHostCoherent;
}  // namespace

PointStorage::PointStorage(const Context& context, Layout layout, int dim, std::size_t count,
                           MemoryMode mode, StorageFormat format, std::size_t max_segment_bytes)
    : count_(count), format_(format), element_bytes_(rotbench::element_bytes(format)) {
  const LayoutShape shape = shape_of(layout, dim);
  planar_ = shape.planar;
  planes_ = shape.planar ? static_cast<std::uint32_t>(dim) : 1U;
  plane_stride_ = shape.planar ? 1U : shape.floats_per_point;
  allocate(context, mode, max_segment_bytes);
}

PointStorage::PointStorage(const Context& context, std::uint32_t words, std::size_t count,
                           MemoryMode mode, std::size_t max_segment_bytes)
    : count_(count), plane_stride_(words), planes_(1), planar_(false) {
  allocate(context, mode, max_segment_bytes);
}

void PointStorage::allocate(const Context& context, MemoryMode mode,
                            std::size_t max_segment_bytes) {
  staged_ = mode == MemoryMode::staged ||
            (mode == MemoryMode::automatic && !context.info().unified_memory);
  std::uint64_t limit = std::min<std::uint64_t>(context.info().max_allocation_bytes, 1ULL << 31);
  if (max_segment_bytes > 0) limit = std::min<std::uint64_t>(limit, max_segment_bytes);
  // Segments hold a multiple of 1024 points (whole workgroups of the 256 x 4 default).
  const std::size_t point_bytes = plane_stride_ * element_bytes_;
  segment_points_ = std::max<std::size_t>(1024, (limit / point_bytes) / 1024 * 1024);
  segments_per_plane_ = (count_ + segment_points_ - 1) / segment_points_;
  const auto device_memory =
      staged_ ? ::vk::MemoryPropertyFlags(::vk::MemoryPropertyFlagBits::eDeviceLocal)
              : ::vk::MemoryPropertyFlags(kHost);
  for (std::uint32_t p = 0; p < planes_; ++p) {
    for (std::size_t s = 0; s < segments_per_plane_; ++s) {
      const std::size_t points = std::min(segment_points_, count_ - s * segment_points_);
      const std::size_t floats = points * plane_stride_;
      const ::vk::DeviceSize bytes = floats * element_bytes_;
      Segment seg{Buffer(context, bytes, kStorage | kTransferSrc | kTransferDst, device_memory),
                  std::nullopt, p * count_ * plane_stride_ + s * segment_points_ * plane_stride_,
                  floats};
      if (staged_) seg.staging.emplace(context, bytes, kTransferSrc | kTransferDst, kHost);
      segments_.push_back(std::move(seg));
    }
  }
}

std::pair<const PointStorage::Segment&, std::size_t> PointStorage::locate(int c,
                                                                          std::size_t i) const {
  const std::size_t plane = planar_ ? static_cast<std::size_t>(c) : 0;
  const std::size_t s = i / segment_points_;
  return {segments_[plane * segments_per_plane_ + s], i - s * segment_points_};
}

::vk::DeviceAddress PointStorage::address(int c, std::size_t i) const {
  const auto [seg, local] = locate(c, i);
  const std::size_t lane = planar_ ? 0 : static_cast<std::size_t>(c);
  return seg.device.address() + (local * plane_stride_ + lane) * element_bytes_;
}

::vk::DescriptorBufferInfo PointStorage::range(int c, std::size_t first, std::size_t n) const {
  if (n == 0 || (first + n - 1) / segment_points_ != first / segment_points_) {
    throw Error(ExitCode::failure, "a descriptor range crosses a point-array segment");
  }
  const auto [seg, local] = locate(c, first);
  const std::size_t point_bytes = plane_stride_ * element_bytes_;
  return {*seg.device.buffer(), local * point_bytes, n * point_bytes};
}

template <typename F>
void PointStorage::for_each_host_slice(F&& f) const {
  for (const Segment& seg : segments_) {
    f(seg.staging ? seg.staging->mapped() : seg.device.mapped(), seg.first_float, seg.floats);
  }
}

void PointStorage::write(std::span<const float> encoded) {
  for_each_host_slice([&](std::byte* dst, std::size_t first, std::size_t floats) {
    const float* src = encoded.data() + first;
    if (format_ == StorageFormat::float32) {
      std::memcpy(dst, src, floats * sizeof(float));
      return;
    }
    auto* half = reinterpret_cast<std::uint16_t*>(dst);
    for (std::size_t k = 0; k < floats; ++k) {
      half[k] = glm::packHalf1x16(src[k]);
      if (glm::unpackHalf1x16(half[k]) != src[k] && !std::isnan(src[k])) {
        throw Error(ExitCode::failure, "coordinate " + std::to_string(src[k]) +
                                           " is not a float16 value (to_float16_points)");
      }
    }
  });
}

void PointStorage::read(std::span<float> encoded) const {
  for_each_host_slice([&](const std::byte* src, std::size_t first, std::size_t floats) {
    float* dst = encoded.data() + first;
    if (format_ == StorageFormat::float32) {
      std::memcpy(dst, src, floats * sizeof(float));
      return;
    }
    const auto* half = reinterpret_cast<const std::uint16_t*>(src);
    std::transform(half, half + floats, dst, glm::unpackHalf1x16);
  });
}

// A float16 array holds the value narrowed: a NaN stays a NaN, so a poisoned float16 coordinate
// that no kernel wrote reads back as one and is counted unwritten.
void PointStorage::fill(float value) {
  for_each_host_slice([&](std::byte* dst, std::size_t, std::size_t floats) {
    if (format_ == StorageFormat::float32) {
      std::fill_n(reinterpret_cast<float*>(dst), floats, value);
    } else {
      std::fill_n(reinterpret_cast<std::uint16_t*>(dst), floats, glm::packHalf1x16(value));
    }
  });
}

void PointStorage::record_upload(const ::vk::raii::CommandBuffer& cmd) const {
  for (const Segment& seg : segments_) {
    cmd.copyBuffer(*seg.staging->buffer(), *seg.device.buffer(),
                   ::vk::BufferCopy(0, 0, seg.device.size()));
  }
}

void PointStorage::record_download(const ::vk::raii::CommandBuffer& cmd) const {
  for (const Segment& seg : segments_) {
    cmd.copyBuffer(*seg.device.buffer(), *seg.staging->buffer(),
                   ::vk::BufferCopy(0, 0, seg.device.size()));
  }
}

}  // namespace rotbench::vk
