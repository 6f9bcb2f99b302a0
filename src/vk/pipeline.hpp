// A compute pipeline for one kernel variant: the embedded SPIR-V, its specialization constants
// and the push-constant layout every rotbench kernel shares (shaders/lib/points.glsl).
#pragma once

#include <array>
#include <cstdint>
#include <span>

#include <glm/glm.hpp>

#include "vk/context.hpp"

namespace rotbench::vk {

// Mirrors the push_constant block of shaders/lib/points.glsl (std430).
struct PushConstants {
  std::array<glm::vec4, 3> params;
  std::array<::vk::DeviceAddress, 3> src;
  std::array<::vk::DeviceAddress, 3> dst;
  std::uint32_t count;
  std::uint32_t pad;
};
static_assert(sizeof(PushConstants) == 104);

// The specialization constants of points.glsl, by constant_id.
struct Specialization {
  std::uint32_t workgroup_size = 256;       // id 0
  std::uint32_t points_per_invocation = 4;  // id 1
  std::uint32_t point_stride = 4;           // id 2
};

class ComputePipeline {
 public:
  ComputePipeline(const Context& context, std::span<const std::uint32_t> spirv,
                  const Specialization& specialization);
  const ::vk::raii::Pipeline& pipeline() const { return pipeline_; }
  const ::vk::raii::PipelineLayout& layout() const { return layout_; }

 private:
  ::vk::raii::PipelineLayout layout_;
  ::vk::raii::Pipeline pipeline_;
};

}  // namespace rotbench::vk
