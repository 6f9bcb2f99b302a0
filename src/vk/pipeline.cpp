#include "vk/pipeline.hpp"

namespace rotbench::vk {

namespace {

::vk::raii::PipelineLayout make_layout(const Context& context, std::uint32_t push_bytes) {
  const ::vk::PushConstantRange range(::vk::ShaderStageFlagBits::eCompute, 0, push_bytes);
  return {context.device(), ::vk::PipelineLayoutCreateInfo({}, {}, range)};
}

::vk::raii::Pipeline make_pipeline(const Context& context, const ::vk::raii::PipelineLayout& layout,
                                   std::span<const std::uint32_t> spirv,
                                   const Specialization& specialization) {
  const ::vk::raii::ShaderModule module(
      context.device(), ::vk::ShaderModuleCreateInfo({}, spirv.size_bytes(), spirv.data()));
  const std::array entries{
      ::vk::SpecializationMapEntry(0, offsetof(Specialization, workgroup_size),
                                   sizeof(std::uint32_t)),
      ::vk::SpecializationMapEntry(1, offsetof(Specialization, points_per_invocation),
                                   sizeof(std::uint32_t)),
      ::vk::SpecializationMapEntry(2, offsetof(Specialization, point_stride),
                                   sizeof(std::uint32_t)),
  };
  const ::vk::SpecializationInfo info(static_cast<std::uint32_t>(entries.size()), entries.data(),
                                      sizeof(Specialization), &specialization);
  const ::vk::PipelineShaderStageCreateInfo stage({}, ::vk::ShaderStageFlagBits::eCompute, *module,
                                                  "main", &info);
  return {context.device(), nullptr, ::vk::ComputePipelineCreateInfo({}, stage, *layout)};
}

}  // namespace

ComputePipeline::ComputePipeline(const Context& context, std::span<const std::uint32_t> spirv,
                                 const Specialization& specialization, std::uint32_t push_bytes)
    : layout_(make_layout(context, push_bytes)),
      pipeline_(make_pipeline(context, layout_, spirv, specialization)) {}

}  // namespace rotbench::vk
