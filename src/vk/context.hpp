// The Vulkan instance, the chosen physical device and its compute queue, with the Khronos
// validation layer on request. Everything is Vulkan-Hpp RAII: no destroy call is written by hand.
#pragma once

#include <atomic>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <vulkan/vulkan_raii.hpp>

namespace rotbench::vk {

struct DeviceInfo {
  std::uint32_t index = 0;
  std::string name;
  std::string type;         // cpu, discrete, integrated, virtual, other
  std::string driver_name;  // e.g. llvmpipe
  std::string driver_info;  // e.g. Mesa 25.0.7-2~bpo12+1 (LLVM 15.0.6)
  std::string api_version;  // e.g. 1.4.305
  std::uint32_t api_version_raw = 0;
  std::uint32_t subgroup_size = 0;
  bool subgroup_shuffle = false;     // subgroupShuffle in compute shaders
  bool subgroup_arithmetic = false;  // subgroupAdd in compute shaders (the means' reductions)
  bool full_subgroups = false;       // computeFullSubgroups (Vulkan 1.3): enabled when present
  std::string float_controls;        // denormal and rounding-mode support for fp32
  // shaderRoundingModeRTEFloat32 / ...Float64: the kernels' RoundingModeRTE may be given
  // (vk/rounding_mode.hpp).
  bool rounding_rte_f32 = false;
  bool rounding_rte_f64 = false;
  bool shader_float64 = false;
  bool storage_float16 = false;      // storageBuffer16BitAccess: float16 point arrays
  bool scalar_block_layout = false;  // scalarBlockLayout: packed vec3 arrays (12-byte stride)
  bool timestamps = false;
  float timestamp_period_ns = 0;
  // Test hook ROTBENCH_TIMESTAMP_PERIOD_NS=P: the device's timestamps read back are divided by
  // this (P over the device's own period), and P is the period reported, so that a device whose
  // counter ticks every 1 ns (lavapipe) runs the conversion of a device whose tick is P ns; 0 off.
  double timestamp_tick_divisor = 0;
  std::uint32_t timestamp_valid_bits = 0;
  std::uint64_t heap_bytes = 0;                // the largest device-local heap
  std::uint64_t max_allocation_bytes = 0;      // maxMemoryAllocationSize
  std::uint32_t max_workgroups_x = 0;          // maxComputeWorkGroupCount[0]
  std::uint32_t max_workgroup_size_x = 0;      // maxComputeWorkGroupSize[0]
  std::uint32_t max_storage_buffer_range = 0;  // bytes one storage-buffer descriptor spans
  std::uint64_t min_storage_buffer_offset_alignment = 0;
  // The host and the device share fast memory: arrays are mapped, not staged
  // (vk/memory_types.hpp).
  bool unified_memory = false;
};

// The LLVM major version a Mesa driver names in its driver info ("Mesa 25.0.7 (LLVM 15.0.6)"),
// which decides what llvmpipe compiles; none for a driver that names none.
std::optional<int> llvm_major_version(const DeviceInfo& device);

struct ContextOptions {
  std::string device;       // index, or a case-insensitive substring of "name driver_info"
  bool validation = false;  // also on with ROTBENCH_VALIDATION=1
};

// Every device the loader reports in this process; no device is opened.
std::vector<DeviceInfo> list_devices();

// The device `wanted` names: an index, or a case-insensitive substring of "name driver_info";
// empty: the newest CPU device (the newest lavapipe), else device 0, so that rotbench measures
// lavapipe unless told otherwise. Throws Error naming the devices there are when none matches.
std::uint32_t choose_device(const std::vector<DeviceInfo>& devices, const std::string& wanted);

class Context {
 public:
  explicit Context(const ContextOptions& options);
  Context(const Context&) = delete;
  Context& operator=(const Context&) = delete;

  const DeviceInfo& info() const { return info_; }
  const ::vk::raii::Device& device() const { return device_; }
  const ::vk::raii::Queue& queue() const { return queue_; }
  const ::vk::raii::CommandPool& command_pool() const { return command_pool_; }
  bool validation() const { return messenger_.has_value(); }
  // Validation messages (warnings and errors) received so far; each is also printed on stderr.
  std::uint32_t validation_messages() const { return *messages_; }

  const ::vk::PhysicalDeviceMemoryProperties& memory_properties() const { return memory_; }

 private:
  ::vk::raii::Context context_;
  ::vk::raii::Instance instance_;
  std::unique_ptr<std::atomic<std::uint32_t>> messages_;
  std::optional<::vk::raii::DebugUtilsMessengerEXT> messenger_;
  ::vk::raii::PhysicalDevice physical_device_;
  DeviceInfo info_;
  ::vk::PhysicalDeviceMemoryProperties memory_;
  std::uint32_t queue_family_ = 0;
  ::vk::raii::Device device_;
  ::vk::raii::Queue queue_;
  ::vk::raii::CommandPool command_pool_;
};

}  // namespace rotbench::vk
