// One reduction kernel over a set of n rotations on one device: the object the means iterate,
// the benchmark times and the tests check, as RecordRun is for the catalogue. The command buffer
// is recorded once; a Karcher step's mu is a push constant, so a new mu re-records it.
#pragma once

#include <optional>
#include <span>
#include <vector>

#include <glm/glm.hpp>

#include "kernels/reduction_kernel.hpp"
#include "runner/kernel_run.hpp"

namespace rotbench::means {

// Mirrors the push_constant block of shaders/lib/reduction.glsl (std430).
struct ReductionPushConstants {
  std::array<float, 4> params;  // mu
  ::vk::DeviceAddress rotations;
  ::vk::DeviceAddress weights;
  ::vk::DeviceAddress partials;
  std::uint32_t count;
  std::uint32_t weighted;
};
static_assert(sizeof(ReductionPushConstants) == 48);

// The sum of the terms, added in double from the workgroups' partial sums.
struct ReductionSum {
  std::vector<double> values;  // kernel.sum_size
  std::size_t unwritten = 0;   // partial sums still the poison NaN: none was stored there
};

class ReductionRun {
 public:
  // Invocations per workgroup and rotations per invocation (shaders/lib/reduction.glsl).
  static constexpr std::uint32_t kWorkgroupSize = 256;
  static constexpr std::uint32_t kRotationsPerInvocation = 4;
  static constexpr std::size_t kRotationsPerWorkgroup =
      std::size_t{kWorkgroupSize} * kRotationsPerInvocation;

  // Throws Error(ExitCode::unsupported) naming the feature when the device cannot run the kernel,
  // and Error(ExitCode::usage) for no rotations or more than the device's memory holds.
  ReductionRun(const vk::Context& context, const ReductionKernel& kernel, std::size_t count,
               bool weighted, const RunOptions& options = {});

  const ReductionKernel& kernel() const { return kernel_; }
  std::size_t count() const { return count_; }
  std::size_t workgroups() const { return workgroups_; }
  // Partial sums the host adds: one per workgroup, or one per subgroup (WorkgroupSum).
  std::size_t partials() const { return workgroups_ * partials_per_workgroup_; }
  // Bytes the kernel reads per run: the rotations, and the weights when weighted.
  std::size_t bytes_read() const;

  // x, y, z, w per rotation.
  void set_rotations(std::span<const glm::vec4> rotations);
  void set_weights(std::span<const float> weights);  // weighted runs only
  void set_mu(const glm::vec4& mu);                  // the Karcher step's
  void poison_partials();
  Timing run();
  ReductionSum sum() const;

 private:
  void record();
  std::string case_name() const;

  const vk::Context& context_;
  const ReductionKernel& kernel_;
  std::size_t count_;
  std::size_t workgroups_;
  std::size_t partials_per_workgroup_;
  RunOptions options_;
  vk::ComputePipeline pipeline_;
  vk::DeviceArray rotations_;
  std::optional<vk::DeviceArray> weights_;
  vk::DeviceArray partials_;
  glm::vec4 mu_{0, 0, 0, 1};
  ::vk::raii::CommandBuffer commands_;
  ::vk::raii::QueryPool queries_;
  ::vk::raii::Fence fence_;
  bool recorded_ = false;
};

// The device memory a run of n rotations takes, in bytes.
std::size_t reduction_bytes(const ReductionKernel& kernel, std::size_t n, bool weighted);
// What the constructor checks before it allocates: Error(usage) for no rotations or more than the
// device's memory holds, Error(unsupported) for a feature the device lacks.
void check_run(const vk::Context& context, const ReductionKernel& kernel, std::size_t count,
               bool weighted);

}  // namespace rotbench::means
