#include "vk/buffer.hpp"

#include "common/error.hpp"
#include "vk/memory_types.hpp"

namespace rotbench::vk {

namespace {

::vk::raii::DeviceMemory allocate(const Context& context, const ::vk::raii::Buffer& buffer,
                                  std::span<const ::vk::MemoryPropertyFlags> choices,
                                  bool& host_visible) {
  const auto requirements = buffer.getMemoryRequirements();
  const auto type =
      pick_memory_type(context.memory_properties(), requirements.memoryTypeBits, choices);
  if (!type) {
    throw Error(ExitCode::unsupported, "device '" + context.info().name +
                                           "' has no memory type with " +
                                           ::vk::to_string(choices.back()));
  }
  host_visible = static_cast<bool>(context.memory_properties().memoryTypes[*type].propertyFlags &
                                   ::vk::MemoryPropertyFlagBits::eHostVisible);
  const ::vk::MemoryAllocateFlagsInfo flags(::vk::MemoryAllocateFlagBits::eDeviceAddress);
  const ::vk::MemoryAllocateInfo info(requirements.size, *type, &flags);
  try {
    return {context.device(), info};
  } catch (const ::vk::OutOfDeviceMemoryError&) {
    throw Error(ExitCode::unsupported,
                "out of device memory allocating " + std::to_string(requirements.size) + " bytes");
  } catch (const ::vk::OutOfHostMemoryError&) {
    throw Error(ExitCode::unsupported,
                "out of host memory allocating " + std::to_string(requirements.size) + " bytes");
  }
}

}  // namespace

Buffer::Buffer(const Context& context, ::vk::DeviceSize size, ::vk::BufferUsageFlags usage,
               std::span<const ::vk::MemoryPropertyFlags> choices)
    : size_(size),
      buffer_(context.device(),
              ::vk::BufferCreateInfo({}, size,
                                     usage | ::vk::BufferUsageFlagBits::eShaderDeviceAddress)),
      memory_(allocate(context, buffer_, choices, host_visible_)) {
  buffer_.bindMemory(*memory_, 0);
  address_ = context.device().getBufferAddress(::vk::BufferDeviceAddressInfo(*buffer_));
  if (host_visible_) {
    mapped_ = static_cast<std::byte*>(memory_.mapMemory(0, size));
  }
}

}  // namespace rotbench::vk
