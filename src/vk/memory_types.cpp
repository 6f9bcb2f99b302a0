#include "vk/memory_types.hpp"

#include <algorithm>
#include <array>

namespace rotbench::vk {

namespace {

using Bit = ::vk::MemoryPropertyFlagBits;
constexpr ::vk::MemoryPropertyFlags kHost = Bit::eHostVisible | Bit::eHostCoherent;
constexpr std::array<::vk::MemoryPropertyFlags, 1> kDeviceLocal{Bit::eDeviceLocal};
constexpr std::array<::vk::MemoryPropertyFlags, 2> kHostMemory{kHost | Bit::eHostCached, kHost};
constexpr std::array<::vk::MemoryPropertyFlags, 3> kUnified{
    Bit::eDeviceLocal | kHost | Bit::eHostCached, kHost | Bit::eHostCached, kHost};

std::span<const ::vk::MemoryType> types_of(const ::vk::PhysicalDeviceMemoryProperties& memory) {
  return {memory.memoryTypes.data(), memory.memoryTypeCount};
}

}  // namespace

bool is_unified_memory(const ::vk::PhysicalDeviceMemoryProperties& memory) {
  ::vk::DeviceSize largest = 0;
  for (std::uint32_t h = 0; h < memory.memoryHeapCount; ++h) {
    if (memory.memoryHeaps[h].flags & ::vk::MemoryHeapFlagBits::eDeviceLocal) {
      largest = std::max(largest, memory.memoryHeaps[h].size);
    }
  }
  const ::vk::MemoryPropertyFlags unified = kUnified[0];
  const auto types = types_of(memory);
  return std::any_of(types.begin(), types.end(), [&](const ::vk::MemoryType& t) {
    return (t.propertyFlags & unified) == unified &&
           memory.memoryHeaps[t.heapIndex].size == largest;
  });
}

std::optional<std::uint32_t> pick_memory_type(const ::vk::PhysicalDeviceMemoryProperties& memory,
                                              std::uint32_t type_bits,
                                              std::span<const ::vk::MemoryPropertyFlags> choices) {
  const auto types = types_of(memory);
  for (const ::vk::MemoryPropertyFlags flags : choices) {
    for (std::uint32_t t = 0; t < types.size(); ++t) {
      if ((type_bits & (1U << t)) != 0 && (types[t].propertyFlags & flags) == flags) return t;
    }
  }
  return std::nullopt;
}

std::span<const ::vk::MemoryPropertyFlags> memory_choices(MemoryUse use, bool unified) {
  switch (use) {
    case MemoryUse::staged_array:
      return kDeviceLocal;
    case MemoryUse::staging:
      return kHostMemory;
    case MemoryUse::mapped_array:
      break;
  }
  return unified ? std::span<const ::vk::MemoryPropertyFlags>(kUnified) : kHostMemory;
}

}  // namespace rotbench::vk
