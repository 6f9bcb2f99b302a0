// Which memory type an allocation takes, decided from the device's memory properties alone, so
// that the choice is tested on the memory tables of devices this machine has not got (a discrete
// GPU's: tests/test_memory_types.cpp).
#pragma once

#include <cstdint>
#include <optional>
#include <span>

#include <vulkan/vulkan.hpp>

namespace rotbench::vk {

// Memory the host reads and writes as fast as its own and the device as fast as its own: a
// device-local, host-visible, host-coherent, host-cached type on the largest device-local heap
// (a CPU implementation, an integrated GPU). A discrete GPU's host-visible device memory is no
// such thing: a PCIe window (often 256 MiB), uncached, which the host reads at a fraction of a
// GB/s; and its host memory is not device-local: kernels reading it measure the PCIe bus.
bool is_unified_memory(const ::vk::PhysicalDeviceMemoryProperties& memory);

// The first memory type that type_bits allows and that has every flag of a choice, for the first
// choice any type has; none when no choice is met.
std::optional<std::uint32_t> pick_memory_type(const ::vk::PhysicalDeviceMemoryProperties& memory,
                                              std::uint32_t type_bits,
                                              std::span<const ::vk::MemoryPropertyFlags> choices);

// What an allocation is for: a point array in device memory (staged), its host-visible staging
// buffer, or a point array the host maps (mapped).
enum class MemoryUse { staged_array, staging, mapped_array };

// The memory types each use asks for, best first:
// - a staged array: device-local;
// - staging: host-visible and coherent, cached where the device has it, since the host reads
//   every output back (a discrete GPU's uncached host memory is write-combined: reads crawl);
// - a mapped array: on unified memory, in it; elsewhere (--memory mapped on a discrete GPU) in
//   host memory as staging is, which the device then reads over its bus.
std::span<const ::vk::MemoryPropertyFlags> memory_choices(MemoryUse use, bool unified);

}  // namespace rotbench::vk
