#include "vk/pipeline.hpp"

#include <vector>

#include "vk/rounding_mode.hpp"

namespace rotbench::vk {

namespace {

::vk::raii::DescriptorSetLayout make_set_layout(const Context& context,
                                                std::span<const std::uint32_t> storage_arrays) {
  if (storage_arrays.empty()) return nullptr;
  std::vector<::vk::DescriptorSetLayoutBinding> bindings;
  for (std::uint32_t b = 0; b < storage_arrays.size(); ++b) {
    bindings.emplace_back(b, ::vk::DescriptorType::eStorageBuffer, storage_arrays[b],
                          ::vk::ShaderStageFlagBits::eCompute);
  }
  return {context.device(), ::vk::DescriptorSetLayoutCreateInfo({}, bindings)};
}

::vk::raii::PipelineLayout make_layout(const Context& context, std::uint32_t push_bytes,
                                       const ::vk::raii::DescriptorSetLayout& set_layout) {
  const ::vk::PushConstantRange range(::vk::ShaderStageFlagBits::eCompute, 0, push_bytes);
  std::vector<::vk::DescriptorSetLayout> sets;
  if (*set_layout) sets.push_back(*set_layout);
  return {context.device(), ::vk::PipelineLayoutCreateInfo({}, sets, range)};
}

::vk::raii::Pipeline make_pipeline(const Context& context, const ::vk::raii::PipelineLayout& layout,
                                   std::span<const std::uint32_t> spirv,
                                   const Specialization& specialization, bool full_subgroups) {
  // The kernels declare RoundingModeRTE; a device that does not support it gets them without.
  const std::vector<std::uint32_t> supported = without_unsupported_rte(spirv, context.info());
  if (!supported.empty()) spirv = supported;
  const ::vk::raii::ShaderModule module(
      context.device(), ::vk::ShaderModuleCreateInfo({}, spirv.size_bytes(), spirv.data()));
  const std::array entries{
      ::vk::SpecializationMapEntry(0, offsetof(Specialization, workgroup_size),
                                   sizeof(std::uint32_t)),
      ::vk::SpecializationMapEntry(1, offsetof(Specialization, points_per_invocation),
                                   sizeof(std::uint32_t)),
      ::vk::SpecializationMapEntry(2, offsetof(Specialization, point_stride),
                                   sizeof(std::uint32_t)),
      ::vk::SpecializationMapEntry(3, offsetof(Specialization, subgroup_size),
                                   sizeof(std::uint32_t)),
      ::vk::SpecializationMapEntry(5, offsetof(Specialization, euler_axes), sizeof(std::uint32_t)),
      ::vk::SpecializationMapEntry(6, offsetof(Specialization, euler_axes) + 4,
                                   sizeof(std::uint32_t)),
      ::vk::SpecializationMapEntry(7, offsetof(Specialization, euler_axes) + 8,
                                   sizeof(std::uint32_t)),
  };
  const ::vk::SpecializationInfo info(static_cast<std::uint32_t>(entries.size()), entries.data(),
                                      sizeof(Specialization), &specialization);
  const ::vk::PipelineShaderStageCreateFlags flags =
      full_subgroups ? ::vk::PipelineShaderStageCreateFlagBits::eRequireFullSubgroups
                     : ::vk::PipelineShaderStageCreateFlags{};
  const ::vk::PipelineShaderStageCreateInfo stage(flags, ::vk::ShaderStageFlagBits::eCompute,
                                                  *module, "main", &info);
  return {context.device(), nullptr, ::vk::ComputePipelineCreateInfo({}, stage, *layout)};
}

}  // namespace

ComputePipeline::ComputePipeline(const Context& context, std::span<const std::uint32_t> spirv,
                                 const Specialization& specialization, std::uint32_t push_bytes,
                                 std::span<const std::uint32_t> storage_arrays, bool full_subgroups)
    : set_layout_(make_set_layout(context, storage_arrays)),
      layout_(make_layout(context, push_bytes, set_layout_)),
      pipeline_(make_pipeline(context, layout_, spirv, specialization, full_subgroups)) {}

}  // namespace rotbench::vk
