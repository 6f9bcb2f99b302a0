// One kernel, in one layout and variant, over one point array on one device: the object the
// benchmark times and the tests check. The command buffer is recorded once and resubmitted.
#pragma once

#include <algorithm>
#include <chrono>
#include <optional>
#include <span>
#include <vector>

#include "kernels/kernel.hpp"
#include "runner/submission.hpp"
#include "vk/device_array.hpp"
#include "vk/pipeline.hpp"

namespace rotbench {

struct Variant {
  // 0 takes the default of the layout (default_variant).
  std::uint32_t workgroup_size = 0;
  std::uint32_t points_per_invocation = 0;
};

// The defaults are the fastest settings the levers experiment found on lavapipe, three rounds of
// each with the ranges apart (results/archive/levers/LEVERS.md): planar arrays (soa) run 512
// invocations x 16 points per workgroup; interleaved points and records 256 x 4, where 16 points
// per invocation is slower. A device with smaller workgroups (SwiftShader: 256) gets its largest.
Variant default_variant(const vk::DeviceInfo& device, bool planar);

// The fastest addressing on each lavapipe, every round of every padded and packed kernel
// (results/archive/vector-access/VECTOR-ACCESS.md): with LLVM 15, llvmpipe moves a vector-typed
// descriptor's points with scalar loads and stores, which beat the gathers and scatters it emits
// for device addresses; with LLVM 19 and 22 both are gathers, and device addresses are level or
// faster. Planar arrays keep their scalar planes in either build, float16 storage is built with
// device addresses only, and every other device takes device addresses.
Addressing default_addressing(const vk::DeviceInfo& device, bool planar, StorageFormat storage);

// The slowdowns the regression gate's detection matrix injects into a run (suite/injection.hpp
// makes them from `rotbench run`'s test hook flags). Zero in every ordinary run, which then
// enters none of their code; the results are the same either way.
struct InjectedFaults {
  // This fraction of the points dispatched again after the real work (1.0 does the work twice,
  // 0.1 adds 10%): device work slowed.
  double extra_work = 0.0;
  // This many empty submissions, each waited for, before the run's own: the host's submission
  // path slowed, inside the host time the run reports.
  std::uint32_t extra_submits = 0;
};

struct RunOptions {
  Variant variant;
  std::optional<Addressing> addressing;  // none: default_addressing of the device and layout
  StorageFormat storage = StorageFormat::float32;
  vk::MemoryMode memory = vk::MemoryMode::automatic;
  std::chrono::milliseconds fence_timeout{60000};
  // Small-N batching: the run's dispatches recorded this many times into its one command buffer,
  // each repeat ordered after the last by a barrier, so one submission and one fence wait serve
  // them all; run() reports the time per repeat.
  std::uint32_t runs_per_submit = 1;
  // Run the kernel's plain shader (PointKernel::plain_shader) in place of its rotbench build,
  // through the descriptor path its bindings need: the suite's gpu_plain reference family.
  bool plain = false;
  // Record the run's command buffer without its dispatches (uploads, timestamps and barriers
  // kept): the submission floor under the run, the suite's gpu_submit reference family.
  bool without_dispatches = false;
  // Time the run's dispatches with timestamp queries. Off, the run is timed by the host clock from
  // submit to fence: on lavapipe each timestamp is a flush that wakes llvmpipe's threads, 20-40 us,
  // more than a run of 2^10 points costs without them (docs/performance.md, "Small point
  // counts").
  bool timestamps = true;
  InjectedFaults faults;  // none in an ordinary run
  // Test hooks that force the large-run paths at small sizes: 0 keeps the device's limits
  // (maxComputeWorkGroupCount, maxMemoryAllocationSize).
  std::size_t max_points_per_dispatch = 0;
  std::size_t max_segment_bytes = 0;
};

// options with each variant field left at 0 taken from default_variant(device, planar), and the
// addressing, when none is given, from default_addressing.
RunOptions resolve_defaults(RunOptions options, const vk::DeviceInfo& device, bool planar);

// Throws the usage or unsupported error that a run with these (resolved) options would meet on
// the device: a workgroup no larger than the device's maximum; subgroup-uniform needs subgroup
// shuffles, full subgroups, and a workgroup size that is a multiple of the subgroup size;
// float16 storage needs storageBuffer16BitAccess and is built with device addresses only; a
// plain shader runs with descriptors over float32.
void check_build(const vk::DeviceInfo& info, const RunOptions& options);

// Points one workgroup of the variant covers.
inline std::size_t points_per_workgroup(const Variant& v) {
  return std::size_t{v.workgroup_size} * v.points_per_invocation;
}
// The most points one dispatch may cover: maxComputeWorkGroupCount[0] workgroups, or the test
// hook's limit when smaller.
std::size_t max_dispatch_points(const vk::Context& context, const RunOptions& options);
// The most points, up to `limit`, one storage-buffer descriptor of points of this size may span
// (maxStorageBufferRange), rounded down so that dispatches of that many points, one after
// another from a buffer's start, all begin at a multiple of minStorageBufferOffsetAlignment.
std::size_t max_descriptor_points(const vk::Context& context, std::size_t point_bytes,
                                  std::size_t limit);

class KernelRun {
 public:
  KernelRun(const vk::Context& context, const PointKernel& kernel, Layout layout, std::size_t count,
            const RunOptions& options = {});

  const PointKernel& kernel() const { return kernel_; }
  Layout layout() const { return layout_; }
  std::size_t count() const { return count_; }
  std::size_t dispatches() const { return dispatches_; }

  void set_points(std::span<const glm::vec3> points);
  void set_params(const PointParams& params);
  void poison_output();
  Timing run();
  std::vector<float> output() const;  // in encode_points()'s encoding
  // Output floats written in the poisoned guard of kGuardPoints points after the end of each of
  // the output's planes: a shader that writes past its own point (0 for a correct one).
  std::size_t floats_written_past_end() const;
  static constexpr std::size_t kGuardPoints = 64;

 private:
  struct Dispatch {
    std::size_t first, count;
  };
  void record();
  // The coordinate the shader's array c reads: 2D kernels fill their unused third with y.
  int coordinate(int c) const { return std::min(c, kernel_.dim - 1); }
  // Descriptor build: one set per dispatch, binding its ranges of the input and output.
  void bind_ranges(std::span<const Dispatch> dispatches);
  // The injected faults (options_.faults): the points dispatched again, and the injected
  // submissions, returning the seconds they took.
  std::size_t injected_points() const;
  double submit_injected();

  const vk::Context& context_;
  const PointKernel& kernel_;
  Layout layout_;
  std::size_t count_;
  RunOptions options_;
  vk::ComputePipeline pipeline_;
  vk::DeviceArray input_;
  vk::DeviceArray output_;
  PointParams params_{};
  ::vk::raii::DescriptorPool descriptor_pool_{nullptr};
  std::vector<::vk::raii::DescriptorSet> descriptor_sets_;
  ::vk::raii::CommandBuffer commands_;
  ::vk::raii::CommandBuffer empty_commands_{nullptr};  // for options_.faults.extra_submits
  ::vk::raii::QueryPool queries_;
  ::vk::raii::Fence fence_;
  bool recorded_ = false;
  std::size_t dispatches_ = 0;
};

}  // namespace rotbench
