#include "vk/context.hpp"

#include <algorithm>
#include <array>
#include <cctype>
#include <charconv>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <sstream>

#include "common/error.hpp"
#include "vk/drivers.hpp"
#include "vk/memory_types.hpp"

namespace rotbench::vk {

namespace {

constexpr const char* kValidationLayer = "VK_LAYER_KHRONOS_validation";

bool env_flag(const char* name) {
  const char* v = std::getenv(name);
  return v != nullptr && std::string_view(v) != "0" && !std::string_view(v).empty();
}

std::string version_string(std::uint32_t v) {
  return std::to_string(VK_API_VERSION_MAJOR(v)) + "." + std::to_string(VK_API_VERSION_MINOR(v)) +
         "." + std::to_string(VK_API_VERSION_PATCH(v));
}

std::string type_string(::vk::PhysicalDeviceType t) {
  switch (t) {
    case ::vk::PhysicalDeviceType::eCpu:
      return "cpu";
    case ::vk::PhysicalDeviceType::eDiscreteGpu:
      return "discrete";
    case ::vk::PhysicalDeviceType::eIntegratedGpu:
      return "integrated";
    case ::vk::PhysicalDeviceType::eVirtualGpu:
      return "virtual";
    default:
      return "other";
  }
}

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return s;
}

std::optional<std::uint32_t> compute_queue_family(const ::vk::raii::PhysicalDevice& pd) {
  const auto families = pd.getQueueFamilyProperties();
  for (std::uint32_t i = 0; i < families.size(); ++i) {
    if (families[i].queueFlags & ::vk::QueueFlagBits::eCompute) return i;
  }
  return std::nullopt;
}

}  // namespace

std::optional<int> llvm_major_version(const DeviceInfo& device) {
  const std::string_view info = device.driver_info;
  const std::size_t at = info.find("LLVM ");
  if (at == std::string_view::npos) return std::nullopt;
  int major = 0;
  const char* first = info.data() + at + 5;
  const auto [end, error] = std::from_chars(first, info.data() + info.size(), major);
  if (error != std::errc() || end == first) return std::nullopt;
  return major;
}

namespace {

DeviceInfo describe(const ::vk::raii::PhysicalDevice& pd, std::uint32_t index) {
  const auto props =
      pd.getProperties2<::vk::PhysicalDeviceProperties2, ::vk::PhysicalDeviceVulkan11Properties,
                        ::vk::PhysicalDeviceVulkan12Properties>();
  const auto& p = props.get<::vk::PhysicalDeviceProperties2>().properties;
  const auto& p11 = props.get<::vk::PhysicalDeviceVulkan11Properties>();
  const auto& p12 = props.get<::vk::PhysicalDeviceVulkan12Properties>();
  DeviceInfo info;
  info.index = index;
  info.name = p.deviceName.data();
  info.type = type_string(p.deviceType);
  info.driver_name = p12.driverName.data();
  info.driver_info = p12.driverInfo.data();
  info.api_version_raw = p.apiVersion;
  info.api_version = version_string(p.apiVersion);
  info.subgroup_size = p11.subgroupSize;
  info.subgroup_shuffle =
      (p11.subgroupSupportedStages & ::vk::ShaderStageFlagBits::eCompute) &&
      (p11.subgroupSupportedOperations & ::vk::SubgroupFeatureFlagBits::eShuffle);
  info.subgroup_arithmetic =
      (p11.subgroupSupportedStages & ::vk::ShaderStageFlagBits::eCompute) &&
      (p11.subgroupSupportedOperations & ::vk::SubgroupFeatureFlagBits::eArithmetic);
  if (p.apiVersion >= VK_API_VERSION_1_3) {
    info.full_subgroups =
        pd.getFeatures2<::vk::PhysicalDeviceFeatures2, ::vk::PhysicalDeviceVulkan13Features>()
            .get<::vk::PhysicalDeviceVulkan13Features>()
            .computeFullSubgroups == VK_TRUE;
  }
  std::ostringstream fc;
  fc << "denorm_preserve_f32=" << p12.shaderDenormPreserveFloat32
     << " denorm_flush_f32=" << p12.shaderDenormFlushToZeroFloat32
     << " rte_f32=" << p12.shaderRoundingModeRTEFloat32
     << " rte_f64=" << p12.shaderRoundingModeRTEFloat64
     << " rtz_f32=" << p12.shaderRoundingModeRTZFloat32
     << " signed_zero_inf_nan_f32=" << p12.shaderSignedZeroInfNanPreserveFloat32;
  info.float_controls = fc.str();
  // Test hook: ROTBENCH_HIDE_FEATURES=shaderFloat64 reports the feature missing (and leaves it
  // disabled), so the path that skips a case the device cannot run is tested on lavapipe, which
  // has every feature rotbench uses.
  const char* hidden_features = std::getenv("ROTBENCH_HIDE_FEATURES");
  const auto hidden = [&](std::string_view feature) {
    return hidden_features != nullptr &&
           std::string_view(hidden_features).find(feature) != std::string_view::npos;
  };
  info.shader_float64 = pd.getFeatures().shaderFloat64 == VK_TRUE && !hidden("shaderFloat64");
  info.rounding_rte_f32 =
      p12.shaderRoundingModeRTEFloat32 == VK_TRUE && !hidden("shaderRoundingModeRTEFloat32");
  info.rounding_rte_f64 =
      p12.shaderRoundingModeRTEFloat64 == VK_TRUE && !hidden("shaderRoundingModeRTEFloat64");
  info.storage_float16 =
      pd.getFeatures2<::vk::PhysicalDeviceFeatures2, ::vk::PhysicalDeviceVulkan11Features>()
              .get<::vk::PhysicalDeviceVulkan11Features>()
              .storageBuffer16BitAccess == VK_TRUE &&
      !hidden("storageBuffer16BitAccess");
  info.scalar_block_layout =
      pd.getFeatures2<::vk::PhysicalDeviceFeatures2, ::vk::PhysicalDeviceVulkan12Features>()
              .get<::vk::PhysicalDeviceVulkan12Features>()
              .scalarBlockLayout == VK_TRUE &&
      !hidden("scalarBlockLayout");
  if (const auto family = compute_queue_family(pd)) {
    info.timestamp_valid_bits = pd.getQueueFamilyProperties()[*family].timestampValidBits;
  }
  info.timestamp_period_ns = p.limits.timestampPeriod;
  if (const char* period = std::getenv("ROTBENCH_TIMESTAMP_PERIOD_NS")) {
    const float ns = std::strtof(period, nullptr);
    if (!(ns >= 1.0F) || !(p.limits.timestampPeriod > 0.0F)) {
      throw Error(ExitCode::usage, std::string("ROTBENCH_TIMESTAMP_PERIOD_NS='") + period +
                                       "': a period of at least 1 ns on a device with timestamps");
    }
    info.timestamp_tick_divisor = static_cast<double>(ns) / p.limits.timestampPeriod;
    info.timestamp_period_ns = ns;
  }
  info.timestamps =
      info.timestamp_valid_bits > 0 && p.limits.timestampComputeAndGraphics == VK_TRUE;
  info.max_workgroups_x = p.limits.maxComputeWorkGroupCount[0];
  info.max_workgroup_size_x = p.limits.maxComputeWorkGroupSize[0];
  info.max_storage_buffer_range = p.limits.maxStorageBufferRange;
  info.min_storage_buffer_offset_alignment = p.limits.minStorageBufferOffsetAlignment;
  info.max_allocation_bytes = p11.maxMemoryAllocationSize;
  const auto memory = pd.getMemoryProperties();
  for (std::uint32_t h = 0; h < memory.memoryHeapCount; ++h) {
    if (memory.memoryHeaps[h].flags & ::vk::MemoryHeapFlagBits::eDeviceLocal) {
      info.heap_bytes = std::max<std::uint64_t>(info.heap_bytes, memory.memoryHeaps[h].size);
    }
  }
  info.unified_memory = is_unified_memory(memory);
  return info;
}

::vk::raii::Instance make_instance(const ::vk::raii::Context& context, bool validation) {
  // 1.3, so that a 1.3 device's Vulkan13Features (computeFullSubgroups) may be queried and
  // enabled; a 1.2 device still opens, at its own version.
  const ::vk::ApplicationInfo app("rotbench", 1, "rotbench", 1, VK_API_VERSION_1_3);
  std::vector<const char*> layers;
  std::vector<const char*> extensions;
  if (validation) {
    const auto available = context.enumerateInstanceLayerProperties();
    const bool found = std::any_of(available.begin(), available.end(), [](const auto& l) {
      return std::string_view(l.layerName.data()) == kValidationLayer;
    });
    if (!found) {
      throw Error(ExitCode::unsupported,
                  "validation requested but VK_LAYER_KHRONOS_validation is not installed "
                  "(apt-get install vulkan-validationlayers)");
    }
    layers.push_back(kValidationLayer);
    extensions.push_back(VK_EXT_DEBUG_UTILS_EXTENSION_NAME);
  }
  // Synchronization validation too: a missing barrier is a wrong benchmark, not a style issue.
  const std::array enables{::vk::ValidationFeatureEnableEXT::eSynchronizationValidation};
  const ::vk::ValidationFeaturesEXT features(enables, {});
  ::vk::InstanceCreateInfo info({}, &app, layers, extensions);
  if (validation) info.pNext = &features;
  try {
    return {context, info};
  } catch (const ::vk::IncompatibleDriverError&) {
    throw Error(ExitCode::unsupported,
                "no Vulkan device found: the loader found no usable driver (apt-get install "
                "mesa-vulkan-drivers; check VK_DRIVER_FILES)");
  }
}

VKAPI_ATTR VkBool32 VKAPI_CALL
on_validation_message(VkDebugUtilsMessageSeverityFlagBitsEXT, VkDebugUtilsMessageTypeFlagsEXT,
                      const VkDebugUtilsMessengerCallbackDataEXT* data, void* user) {
  static_cast<std::atomic<std::uint32_t>*>(user)->fetch_add(1);
  std::cerr << "rotbench: validation: " << (data->pMessage != nullptr ? data->pMessage : "")
            << "\n";
  return VK_FALSE;
}

}  // namespace

std::uint32_t choose_device(const std::vector<DeviceInfo>& devices, const std::string& wanted) {
  if (devices.empty()) {
    throw Error(
        ExitCode::unsupported,
        "no Vulkan device found (is an ICD installed? apt-get install mesa-vulkan-drivers)");
  }
  if (wanted.empty()) {
    // Newest by API version, then by Mesa version (two lavapipes can report the same API).
    const auto newness = [](const DeviceInfo& d) {
      std::array<int, 3> mesa{};
      if (const auto at = d.driver_info.find("Mesa "); at != std::string::npos) {
        std::sscanf(d.driver_info.c_str() + at + 5, "%d.%d.%d", mesa.data(), &mesa[1], &mesa[2]);
      }
      return std::make_pair(d.api_version_raw, mesa);
    };
    std::optional<std::uint32_t> best;
    for (const DeviceInfo& d : devices) {
      if (d.type == "cpu" && (!best || newness(d) > newness(devices[*best]))) best = d.index;
    }
    return best.value_or(0);
  }
  if (std::all_of(wanted.begin(), wanted.end(), [](unsigned char c) { return std::isdigit(c); })) {
    const unsigned long index = std::stoul(wanted.size() > 9 ? "4294967295" : wanted);
    if (index < devices.size()) return static_cast<std::uint32_t>(index);
  } else {
    for (const DeviceInfo& d : devices) {
      if (lower(d.name + " " + d.driver_info).find(lower(wanted)) != std::string::npos) {
        return d.index;
      }
    }
  }
  std::string have;
  for (const DeviceInfo& d : devices) {
    have += (have.empty() ? "" : ", ") + std::to_string(d.index) + ": " + d.name + " / " +
            d.driver_info;
  }
  throw Error(ExitCode::usage, "no Vulkan device matches --device '" + wanted + "' (have " + have +
                                   "; see 'rotbench devices')");
}

std::vector<DeviceInfo> list_devices() {
  add_in_process_drivers();
  const ::vk::raii::Context context;
  const ::vk::raii::Instance instance = make_instance(context, false);
  std::vector<DeviceInfo> out;
  const ::vk::raii::PhysicalDevices devices(instance);
  for (std::uint32_t i = 0; i < devices.size(); ++i) out.push_back(describe(devices[i], i));
  return out;
}

Context::Context(const ContextOptions& options)
    : context_((add_in_process_drivers(), ::vk::raii::Context())),
      instance_(make_instance(context_, options.validation || env_flag("ROTBENCH_VALIDATION"))),
      messages_(std::make_unique<std::atomic<std::uint32_t>>(0)),
      physical_device_(nullptr),
      device_(nullptr),
      queue_(nullptr),
      command_pool_(nullptr) {
  if (options.validation || env_flag("ROTBENCH_VALIDATION")) {
    using Severity = ::vk::DebugUtilsMessageSeverityFlagBitsEXT;
    using Type = ::vk::DebugUtilsMessageTypeFlagBitsEXT;
    messenger_.emplace(instance_, ::vk::DebugUtilsMessengerCreateInfoEXT(
                                      {}, Severity::eWarning | Severity::eError,
                                      Type::eGeneral | Type::eValidation | Type::ePerformance,
                                      &on_validation_message, messages_.get()));
  }
  ::vk::raii::PhysicalDevices devices(instance_);
  std::vector<DeviceInfo> infos;
  for (std::uint32_t i = 0; i < devices.size(); ++i) infos.push_back(describe(devices[i], i));
  // A process started for one driver (vk/driver_process.cpp) is told which of its devices.
  const char* local = std::getenv("ROTBENCH_DEVICE");
  const std::uint32_t chosen = choose_device(infos, local != nullptr ? local : options.device);
  physical_device_ = std::move(devices[chosen]);
  info_ = infos[chosen];
  memory_ = physical_device_.getMemoryProperties();
  if (info_.api_version_raw < VK_API_VERSION_1_2) {
    throw Error(ExitCode::unsupported, "device '" + info_.name + "' supports Vulkan " +
                                           info_.api_version + "; rotbench needs 1.2");
  }
  const auto family = compute_queue_family(physical_device_);
  if (!family)
    throw Error(ExitCode::unsupported, "device '" + info_.name + "' has no compute queue");
  queue_family_ = *family;

  const auto supported =
      physical_device_
          .getFeatures2<::vk::PhysicalDeviceFeatures2, ::vk::PhysicalDeviceVulkan12Features>();
  if (supported.get<::vk::PhysicalDeviceVulkan12Features>().bufferDeviceAddress != VK_TRUE) {
    throw Error(ExitCode::unsupported,
                "device '" + info_.name + "' lacks bufferDeviceAddress, which rotbench needs");
  }
  ::vk::StructureChain<::vk::PhysicalDeviceFeatures2, ::vk::PhysicalDeviceVulkan11Features,
                       ::vk::PhysicalDeviceVulkan12Features, ::vk::PhysicalDeviceVulkan13Features>
      enabled;
  enabled.get<::vk::PhysicalDeviceFeatures2>().features.shaderFloat64 =
      info_.shader_float64 ? VK_TRUE : VK_FALSE;
  // For --storage float16.
  enabled.get<::vk::PhysicalDeviceVulkan11Features>().storageBuffer16BitAccess =
      info_.storage_float16 ? VK_TRUE : VK_FALSE;
  enabled.get<::vk::PhysicalDeviceVulkan12Features>().bufferDeviceAddress = VK_TRUE;
  // For --addressing vector-descriptors: packed points as vec3 arrays.
  enabled.get<::vk::PhysicalDeviceVulkan12Features>().scalarBlockLayout =
      info_.scalar_block_layout ? VK_TRUE : VK_FALSE;
  // For --addressing subgroup-uniform, whose pipelines require full subgroups.
  enabled.get<::vk::PhysicalDeviceVulkan13Features>().computeFullSubgroups = VK_TRUE;
  if (!info_.full_subgroups) enabled.unlink<::vk::PhysicalDeviceVulkan13Features>();
  const float priority = 1.0F;
  const ::vk::DeviceQueueCreateInfo queue_info({}, queue_family_, 1, &priority);
  ::vk::DeviceCreateInfo device_info({}, queue_info);
  device_info.pNext = &enabled.get<::vk::PhysicalDeviceFeatures2>();
  device_ = ::vk::raii::Device(physical_device_, device_info);
  queue_ = ::vk::raii::Queue(device_, queue_family_, 0);
  command_pool_ = ::vk::raii::CommandPool(
      device_, {::vk::CommandPoolCreateFlagBits::eResetCommandBuffer, queue_family_});
}

}  // namespace rotbench::vk
