#include "vk/device_array.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <string>

#include <glm/gtc/packing.hpp>

#include "common/error.hpp"
#include "vk/memory_types.hpp"

namespace rotbench::vk {

namespace {
constexpr auto kStorage = ::vk::BufferUsageFlagBits::eStorageBuffer;
constexpr auto kTransferSrc = ::vk::BufferUsageFlagBits::eTransferSrc;
constexpr auto kTransferDst = ::vk::BufferUsageFlagBits::eTransferDst;
}  // namespace

DeviceArray::DeviceArray(const Context& context, const ArrayShape& shape, std::size_t count,
                         MemoryMode mode, std::size_t max_segment_bytes)
    : shape_(shape), count_(count) {
  allocate(context, mode, max_segment_bytes);
}

void DeviceArray::allocate(const Context& context, MemoryMode mode, std::size_t max_segment_bytes) {
  staged_ = is_staged(mode, context.info());
  std::uint64_t limit = std::min<std::uint64_t>(context.info().max_allocation_bytes, 1ULL << 31);
  if (max_segment_bytes > 0) limit = std::min<std::uint64_t>(limit, max_segment_bytes);
  // Segments hold a multiple of 1024 points (whole workgroups of the 256 x 4 default).
  const std::size_t point_bytes = shape_.stride * element_bytes();
  segment_points_ = std::max<std::size_t>(1024, (limit / point_bytes) / 1024 * 1024);
  segments_per_plane_ = (count_ + segment_points_ - 1) / segment_points_;
  const bool unified = context.info().unified_memory;
  const auto device_memory =
      memory_choices(staged_ ? MemoryUse::staged_array : MemoryUse::mapped_array, unified);
  for (std::uint32_t p = 0; p < shape_.planes; ++p) {
    for (std::size_t s = 0; s < segments_per_plane_; ++s) {
      const std::size_t points = std::min(segment_points_, count_ - s * segment_points_);
      const std::size_t floats = points * shape_.stride;
      const ::vk::DeviceSize bytes = floats * element_bytes();
      Segment seg{Buffer(context, bytes, kStorage | kTransferSrc | kTransferDst, device_memory),
                  std::nullopt, p * count_ * shape_.stride + s * segment_points_ * shape_.stride,
                  floats};
      if (staged_) {
        seg.staging.emplace(context, bytes, kTransferSrc | kTransferDst,
                            memory_choices(MemoryUse::staging, unified));
      }
      segments_.push_back(std::move(seg));
    }
  }
}

std::pair<const DeviceArray::Segment&, std::size_t> DeviceArray::locate(int c,
                                                                        std::size_t i) const {
  const std::size_t plane = shape_.planes > 1 ? static_cast<std::size_t>(c) : 0;
  const std::size_t s = i / segment_points_;
  return {segments_[plane * segments_per_plane_ + s], i - s * segment_points_};
}

::vk::DeviceAddress DeviceArray::address(int c, std::size_t i) const {
  const auto [seg, local] = locate(c, i);
  const std::size_t lane = shape_.planes > 1 ? 0 : static_cast<std::size_t>(c);
  return seg.device.address() + (local * shape_.stride + lane) * element_bytes();
}

::vk::DescriptorBufferInfo DeviceArray::range(int c, std::size_t first, std::size_t n) const {
  if (n == 0 || (first + n - 1) / segment_points_ != first / segment_points_) {
    throw Error(ExitCode::failure, "a descriptor range crosses a point-array segment");
  }
  const auto [seg, local] = locate(c, first);
  const std::size_t point_bytes = shape_.stride * element_bytes();
  return {*seg.device.buffer(), local * point_bytes, n * point_bytes};
}

template <typename F>
void DeviceArray::for_each_host_slice(F&& f) const {
  for (const Segment& seg : segments_) {
    f(seg.staging ? seg.staging->mapped() : seg.device.mapped(), seg.first_float, seg.floats);
  }
}

void DeviceArray::write(std::span<const float> encoded) {
  for_each_host_slice([&](std::byte* dst, std::size_t first, std::size_t floats) {
    const float* src = encoded.data() + first;
    if (!shape_.float16) {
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

void DeviceArray::read(std::span<float> encoded) const {
  for_each_host_slice([&](const std::byte* src, std::size_t first, std::size_t floats) {
    float* dst = encoded.data() + first;
    if (!shape_.float16) {
      std::memcpy(dst, src, floats * sizeof(float));
      return;
    }
    const auto* half = reinterpret_cast<const std::uint16_t*>(src);
    std::transform(half, half + floats, dst, glm::unpackHalf1x16);
  });
}

// A float16 array holds the value narrowed: a NaN stays a NaN, so a poisoned float16 coordinate
// that no kernel wrote reads back as one and is counted unwritten.
void DeviceArray::fill(float value) {
  for_each_host_slice([&](std::byte* dst, std::size_t, std::size_t floats) {
    if (!shape_.float16) {
      std::fill_n(reinterpret_cast<float*>(dst), floats, value);
    } else {
      std::fill_n(reinterpret_cast<std::uint16_t*>(dst), floats, glm::packHalf1x16(value));
    }
  });
}

void DeviceArray::record_upload(const ::vk::raii::CommandBuffer& cmd) const {
  for (const Segment& seg : segments_) {
    cmd.copyBuffer(*seg.staging->buffer(), *seg.device.buffer(),
                   ::vk::BufferCopy(0, 0, seg.device.size()));
  }
}

void DeviceArray::record_download(const ::vk::raii::CommandBuffer& cmd) const {
  for (const Segment& seg : segments_) {
    cmd.copyBuffer(*seg.device.buffer(), *seg.staging->buffer(),
                   ::vk::BufferCopy(0, 0, seg.device.size()));
  }
}

}  // namespace rotbench::vk
