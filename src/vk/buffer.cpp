#include "vk/buffer.hpp"

#include "common/error.hpp"

namespace rotbench::vk {

namespace {

::vk::raii::DeviceMemory allocate(const Context& context, const ::vk::raii::Buffer& buffer,
                                  ::vk::MemoryPropertyFlags properties) {
  const auto requirements = buffer.getMemoryRequirements();
  const auto type = context.find_memory_type(requirements.memoryTypeBits, properties);
  if (!type) {
    throw Error(ExitCode::unsupported, "device '" + context.info().name +
                                           "' has no memory type with " +
                                           ::vk::to_string(properties));
  }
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
               ::vk::MemoryPropertyFlags properties)
    : size_(size),
      buffer_(context.device(),
              ::vk::BufferCreateInfo({}, size,
                                     usage | ::vk::BufferUsageFlagBits::eShaderDeviceAddress)),
      memory_(allocate(context, buffer_, properties)) {
  buffer_.bindMemory(*memory_, 0);
  address_ = context.device().getBufferAddress(::vk::BufferDeviceAddressInfo(*buffer_));
  if (properties & ::vk::MemoryPropertyFlagBits::eHostVisible) {
    mapped_ = static_cast<std::byte*>(memory_.mapMemory(0, size));
  }
}

}  // namespace rotbench::vk
