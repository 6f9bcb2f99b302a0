// One kernel, in one layout and variant, over one point array on one device: the object the
// benchmark times and the tests check. The command buffer is recorded once and resubmitted.
#pragma once

#include <chrono>
#include <optional>
#include <span>
#include <vector>

#include "kernels/kernel.hpp"
#include "runner/submission.hpp"
#include "vk/pipeline.hpp"
#include "vk/point_storage.hpp"

namespace rotbench {

struct Variant {
  std::uint32_t workgroup_size = 256;
  std::uint32_t points_per_invocation = 4;
};

struct RunOptions {
  Variant variant;
  Addressing addressing = Addressing::device_address;
  vk::MemoryMode memory = vk::MemoryMode::automatic;
  std::chrono::milliseconds fence_timeout{60000};
  // Test hook for the regression gate: dispatch this fraction of the points again after the
  // real work (1.0 does the work twice, 0.1 adds 10%). Results are unchanged.
  double extra_work = 0.0;
  // Test hooks that force the large-run paths at small sizes: 0 keeps the device's limits
  // (maxComputeWorkGroupCount, maxMemoryAllocationSize).
  std::size_t max_points_per_dispatch = 0;
  std::size_t max_segment_bytes = 0;
};

// Points one workgroup of the variant covers.
inline std::size_t points_per_workgroup(const Variant& v) {
  return std::size_t{v.workgroup_size} * v.points_per_invocation;
}
// The most points one dispatch may cover: maxComputeWorkGroupCount[0] workgroups, or the test
// hook's limit when smaller.
std::size_t max_dispatch_points(const vk::Context& context, const RunOptions& options);
// The most points one storage-buffer descriptor of this layout may span (maxStorageBufferRange),
// rounded down so that every dispatch's first point meets minStorageBufferOffsetAlignment.
std::size_t max_descriptor_points(const vk::Context& context, std::uint32_t point_bytes);

class KernelRun {
 public:
  KernelRun(const vk::Context& context, const Kernel& kernel, Layout layout, std::size_t count,
            const RunOptions& options = {});

  const Kernel& kernel() const { return kernel_; }
  Layout layout() const { return layout_; }
  std::size_t count() const { return count_; }
  std::size_t dispatches() const { return dispatches_; }

  void set_points(std::span<const glm::vec3> points);
  void set_rotation(const RotationParams& params);
  void poison_output();
  Timing run();
  std::vector<float> output() const;  // in encode_points()'s encoding

 private:
  struct Dispatch {
    std::size_t first, count;
  };
  void record();
  // Descriptor build: one set per dispatch, binding its ranges of the input and output.
  void bind_ranges(std::span<const Dispatch> dispatches);

  const vk::Context& context_;
  const Kernel& kernel_;
  Layout layout_;
  std::size_t count_;
  RunOptions options_;
  vk::ComputePipeline pipeline_;
  vk::PointStorage input_;
  vk::PointStorage output_;
  RotationParams params_{};
  ::vk::raii::DescriptorPool descriptor_pool_{nullptr};
  std::vector<::vk::raii::DescriptorSet> descriptor_sets_;
  ::vk::raii::CommandBuffer commands_;
  ::vk::raii::QueryPool queries_;
  ::vk::raii::Fence fence_;
  bool recorded_ = false;
  std::size_t dispatches_ = 0;
};

}  // namespace rotbench
