// One record kernel over n elements on one device: the object the benchmark times and the tests
// check, as KernelRun is for the point kernels. The command buffer is recorded once.
#pragma once

#include <optional>
#include <vector>

#include "kernels/record_kernel.hpp"
#include "runner/kernel_run.hpp"

namespace rotbench {

class RecordRun {
 public:
  // Throws Error(ExitCode::unsupported) naming the feature when the device cannot run the kernel
  // (an f64 kernel without shaderFloat64).
  // compute_only: the kernel's compute-only build, whose output is one sum per invocation at
  // the index of the invocation's first element (shaders/lib/records.glsl).
  RecordRun(const vk::Context& context, const RecordKernel& kernel, std::size_t count,
            const RunOptions& options = {}, bool compute_only = false);

  const RecordKernel& kernel() const { return kernel_; }
  std::size_t count() const { return count_; }

  // The inputs (Records::in0, in1 for `count` elements), rounded to the kernel's precision.
  void set_inputs(const Records& records);
  void set_params(const RecordParams& params);
  void poison_output();
  Timing run();
  // count * kernel.out values.
  std::vector<double> output() const;

 private:
  void record();
  // Made when first recorded, and again after set_params changes a kernel's Euler order.
  const vk::ComputePipeline& pipeline();
  std::string case_name() const;

  const vk::Context& context_;
  const RecordKernel& kernel_;
  std::size_t count_;
  RunOptions options_;
  std::span<const std::uint32_t> spirv_;
  std::optional<vk::ComputePipeline> pipeline_;
  vk::DeviceArray in0_;
  std::optional<vk::DeviceArray> in1_;
  vk::DeviceArray out_;
  RecordParams params_{};
  ::vk::raii::CommandBuffer commands_;
  ::vk::raii::QueryPool queries_;
  ::vk::raii::Fence fence_;
  bool recorded_ = false;
};

// Why this device cannot run the kernel, or nothing when it can.
std::optional<std::string> missing_feature(const vk::DeviceInfo& device,
                                           const RecordKernel& kernel);

}  // namespace rotbench
