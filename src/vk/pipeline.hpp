// A compute pipeline for one kernel variant: the embedded SPIR-V, its specialization constants
// and the push-constant layout of its frame (shaders/lib/points.glsl or records.glsl).
#pragma once

#include <array>
#include <cstdint>
#include <span>

#include <glm/glm.hpp>

#include "vk/context.hpp"

namespace rotbench::vk {

// Mirrors the push_constant block of shaders/lib/points.glsl (std430).
struct PushConstants {
  std::array<glm::vec4, 4> params;
  std::array<::vk::DeviceAddress, 3> src;
  std::array<::vk::DeviceAddress, 3> dst;
  std::uint32_t count;
  std::uint32_t pad;
};
static_assert(sizeof(PushConstants) == 120);

// Mirrors the push_constant block of shaders/lib/records.glsl (std430).
struct RecordPushConstants {
  std::array<float, 12> params;
  std::array<::vk::DeviceAddress, 2> src;
  ::vk::DeviceAddress dst;
  std::uint32_t count;
  std::uint32_t pad;
};
static_assert(sizeof(RecordPushConstants) == 80);

// The specialization constants of points.glsl and records.glsl, by constant_id; a shader
// ignores those it does not declare.
struct Specialization {
  std::uint32_t workgroup_size = 256;       // id 0
  std::uint32_t points_per_invocation = 4;  // id 1
  std::uint32_t point_stride = 4;           // id 2
  std::uint32_t subgroup_size = 8;          // id 3: read by the subgroup-uniform build only
  std::array<std::uint32_t, 3> euler_axes{0, 1, 2};  // ids 5-7: records.glsl's Euler axis order
};

// The storage-buffer arrays of points.glsl's descriptor build: binding 0 src[3], binding 1
// dst[3], in set 0.
inline constexpr std::array<std::uint32_t, 2> kPointBindings{3, 3};

class ComputePipeline {
 public:
  // push_bytes: the kernel frame's push-constant block (PushConstants or RecordPushConstants).
  // storage_arrays: descriptor counts of set 0's storage-buffer bindings 0, 1, ...; empty for
  // shaders that reach their buffers by device address only. full_subgroups: every subgroup
  // has all subgroup_size invocations (VK_PIPELINE_SHADER_STAGE_CREATE_REQUIRE_FULL_SUBGROUPS_BIT;
  // the device must have computeFullSubgroups and the workgroup size be a multiple of it).
  ComputePipeline(const Context& context, std::span<const std::uint32_t> spirv,
                  const Specialization& specialization,
                  std::uint32_t push_bytes = sizeof(PushConstants),
                  std::span<const std::uint32_t> storage_arrays = {}, bool full_subgroups = false);
  const ::vk::raii::Pipeline& pipeline() const { return pipeline_; }
  const ::vk::raii::PipelineLayout& layout() const { return layout_; }
  // Set 0's layout; null without storage_arrays.
  const ::vk::raii::DescriptorSetLayout& set_layout() const { return set_layout_; }

 private:
  ::vk::raii::DescriptorSetLayout set_layout_;
  ::vk::raii::PipelineLayout layout_;
  ::vk::raii::Pipeline pipeline_;
};

}  // namespace rotbench::vk
