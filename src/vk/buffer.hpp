// A VkBuffer with its own memory, addressable from shaders (buffer device address) and mapped
// when host-visible; its memory type the first of `choices` the device has
// (vk/memory_types.hpp).
#pragma once

#include <cstddef>
#include <span>

#include "vk/context.hpp"

namespace rotbench::vk {

class Buffer {
 public:
  Buffer(const Context& context, ::vk::DeviceSize size, ::vk::BufferUsageFlags usage,
         std::span<const ::vk::MemoryPropertyFlags> choices);

  const ::vk::raii::Buffer& buffer() const { return buffer_; }
  ::vk::DeviceAddress address() const { return address_; }
  ::vk::DeviceSize size() const { return size_; }
  // nullptr unless the memory is host-visible (every choice that is asks for host-coherent).
  std::byte* mapped() const { return mapped_; }

 private:
  ::vk::DeviceSize size_;
  ::vk::raii::Buffer buffer_;
  bool host_visible_ = false;
  ::vk::raii::DeviceMemory memory_;
  ::vk::DeviceAddress address_ = 0;
  std::byte* mapped_ = nullptr;
};

}  // namespace rotbench::vk
