// The memory type each allocation takes (vk/memory_types.hpp), on the memory tables of devices
// this machine has not got, modelled on what their drivers report: a discrete GPU must get its
// arrays in device memory with cached staging, never host memory its kernels read over PCIe.
#include <gtest/gtest.h>

#include <utility>
#include <vector>

#include "vk/memory_types.hpp"

namespace rotbench {
namespace {

using Bit = ::vk::MemoryPropertyFlagBits;
using vk::MemoryUse;
constexpr ::vk::DeviceSize kGiB = ::vk::DeviceSize{1} << 30;
const ::vk::MemoryPropertyFlags kHost = Bit::eHostVisible | Bit::eHostCoherent;

struct Table {
  std::vector<std::pair<::vk::DeviceSize, bool>> heaps;                    // size, device-local
  std::vector<std::pair<std::uint32_t, ::vk::MemoryPropertyFlags>> types;  // heap, flags
};

::vk::PhysicalDeviceMemoryProperties memory(const Table& t) {
  ::vk::PhysicalDeviceMemoryProperties m;
  m.memoryHeapCount = static_cast<std::uint32_t>(t.heaps.size());
  for (std::size_t h = 0; h < t.heaps.size(); ++h) {
    m.memoryHeaps[h] = ::vk::MemoryHeap(
        t.heaps[h].first,
        t.heaps[h].second ? ::vk::MemoryHeapFlagBits::eDeviceLocal : ::vk::MemoryHeapFlags());
  }
  m.memoryTypeCount = static_cast<std::uint32_t>(t.types.size());
  for (std::size_t i = 0; i < t.types.size(); ++i) {
    m.memoryTypes[i] = ::vk::MemoryType(t.types[i].second, t.types[i].first);
  }
  return m;
}

// The type an allocation for `use` takes, with every type allowed.
std::optional<std::uint32_t> type_for(const ::vk::PhysicalDeviceMemoryProperties& m,
                                      MemoryUse use) {
  return vk::pick_memory_type(m, ~0U, vk::memory_choices(use, vk::is_unified_memory(m)));
}

// lavapipe: one heap, one type with every flag.
const Table kLavapipe{{{2 * kGiB, true}}, {{0, Bit::eDeviceLocal | kHost | Bit::eHostCached}}};
// An NVIDIA discrete GPU (80 GiB): device memory, host memory (uncached, then cached) and the
// 256 MiB PCIe window of device memory the host can map, uncached.
const Table kNvidia{{{80 * kGiB, true}, {128 * kGiB, false}, {246U << 20, true}},
                    {{1, {}},
                     {0, Bit::eDeviceLocal},
                     {0, Bit::eDeviceLocal},
                     {1, kHost},
                     {1, kHost | Bit::eHostCached},
                     {2, Bit::eDeviceLocal | kHost}}};
// The same with resizable BAR: the window spans all device memory, still uncached for the host.
const Table kNvidiaResizableBar{{{80 * kGiB, true}, {128 * kGiB, false}},
                                {{0, Bit::eDeviceLocal},
                                 {1, kHost},
                                 {1, kHost | Bit::eHostCached},
                                 {0, Bit::eDeviceLocal | kHost}}};
// An integrated GPU: one device-local heap of system memory, mapped and cached.
const Table kIntegrated{{{16 * kGiB, true}},
                        {{0, Bit::eDeviceLocal},
                         {0, Bit::eDeviceLocal | kHost},
                         {0, Bit::eDeviceLocal | kHost | Bit::eHostCached}}};

TEST(MemoryTypes, OnlySharedCachedMemoryOnTheLargestDeviceHeapIsUnified) {
  EXPECT_TRUE(vk::is_unified_memory(memory(kLavapipe)));
  EXPECT_TRUE(vk::is_unified_memory(memory(kIntegrated)));
  EXPECT_FALSE(vk::is_unified_memory(memory(kNvidia)));
  EXPECT_FALSE(vk::is_unified_memory(memory(kNvidiaResizableBar)));
  // Cached and mapped, but only a small heap of it: a window, not the device's memory.
  const Table window{{{8 * kGiB, true}, {256U << 20, true}},
                     {{0, Bit::eDeviceLocal}, {1, Bit::eDeviceLocal | kHost | Bit::eHostCached}}};
  EXPECT_FALSE(vk::is_unified_memory(memory(window)));
}

TEST(MemoryTypes, ADiscreteGpuStagesThroughCachedHostMemory) {
  for (const Table* t : {&kNvidia, &kNvidiaResizableBar}) {
    const auto m = memory(*t);
    const auto device = type_for(m, MemoryUse::staged_array);
    ASSERT_TRUE(device.has_value());
    EXPECT_EQ(m.memoryTypes[*device].propertyFlags, ::vk::MemoryPropertyFlags(Bit::eDeviceLocal));
    EXPECT_EQ(m.memoryTypes[*device].heapIndex, 0U);  // the 80 GiB, not the window
    for (MemoryUse use : {MemoryUse::staging, MemoryUse::mapped_array}) {
      const auto host = type_for(m, use);
      ASSERT_TRUE(host.has_value());
      EXPECT_EQ(m.memoryTypes[*host].propertyFlags, kHost | Bit::eHostCached);
    }
  }
}

TEST(MemoryTypes, UnifiedMemoryIsMappedWhereTheDeviceIs) {
  const auto integrated = memory(kIntegrated);
  const auto mapped = type_for(integrated, MemoryUse::mapped_array);
  ASSERT_TRUE(mapped.has_value());
  EXPECT_EQ(*mapped, 2U);
  EXPECT_EQ(type_for(memory(kLavapipe), MemoryUse::mapped_array), 0U);
}

TEST(MemoryTypes, TheBufferAllowsTheType) {
  const auto m = memory(kNvidia);
  const auto choices = vk::memory_choices(MemoryUse::staging, false);
  // A buffer that cannot live in cached memory gets the uncached host type, then none.
  EXPECT_EQ(vk::pick_memory_type(m, ~(1U << 4), choices), 3U);
  EXPECT_EQ(vk::pick_memory_type(m, 1U << 1, choices), std::nullopt);
}

}  // namespace
}  // namespace rotbench
