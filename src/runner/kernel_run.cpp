#include "runner/kernel_run.hpp"

#include <algorithm>
#include <array>
#include <cmath>

#include "runner/submission.hpp"
#include "vk/error.hpp"

namespace rotbench {

namespace {

std::string case_name(const Kernel& kernel, Layout layout, std::size_t count) {
  return std::string(kernel.name) + "/" + std::string(to_string(layout)) + "/" +
         std::to_string(count);
}

}  // namespace

KernelRun::KernelRun(const vk::Context& context, const Kernel& kernel, Layout layout,
                     std::size_t count, const RunOptions& options)
    : context_(context),
      kernel_(kernel),
      layout_(layout),
      count_(count),
      options_(options),
      pipeline_(context, kernel.spirv,
                {options.variant.workgroup_size, options.variant.points_per_invocation,
                 shape_of(layout, kernel.dim).stride}),
      input_(context, layout, kernel.dim, count, options.memory, options.max_segment_bytes),
      output_(context, layout, kernel.dim, count, options.memory, options.max_segment_bytes),
      commands_(allocate_commands(context)),
      queries_(make_timestamp_queries(context)),
      fence_(context.device(), ::vk::FenceCreateInfo()) {
  if (count == 0) throw Error(ExitCode::usage, "a kernel run needs at least one point");
}

void KernelRun::set_points(std::span<const glm::vec3> points) {
  if (points.size() != count_) throw Error(ExitCode::failure, "point count mismatch");
  input_.write(encode_points(layout_, kernel_.dim, points));
  recorded_ = false;
}

void KernelRun::set_rotation(const RotationParams& params) {
  params_ = params;
  recorded_ = false;
}

void KernelRun::poison_output() {
  poison(context_, fence_, output_, options_.fence_timeout, case_name(kernel_, layout_, count_));
}

std::size_t max_dispatch_points(const vk::Context& context, const RunOptions& options) {
  const std::size_t device =
      std::size_t{context.info().max_workgroups_x} * points_per_workgroup(options.variant);
  return options.max_points_per_dispatch > 0 ? std::min(device, options.max_points_per_dispatch)
                                             : device;
}

// Dispatches cover [first, first + n) and never cross an allocation or exceed
// maxComputeWorkGroupCount[0] workgroups.
void KernelRun::record() {
  const ::vk::raii::CommandBuffer& cmd = commands_;
  cmd.reset();
  cmd.begin(::vk::CommandBufferBeginInfo());
  const auto compute = ::vk::PipelineStageFlagBits::eComputeShader;
  const std::array<const vk::PointStorage*, 1> inputs{&input_};
  record_run_start(cmd, inputs, queries_);
  cmd.bindPipeline(::vk::PipelineBindPoint::eCompute, *pipeline_.pipeline());
  const std::size_t per_group = points_per_workgroup(options_.variant);
  const std::size_t max_points =
      std::min(input_.segment_points(), max_dispatch_points(context_, options_));
  dispatches_ = 0;
  auto dispatch_range = [&](std::size_t begin, std::size_t end) {
    for (std::size_t first = begin; first < end;) {
      const std::size_t segment_end =
          (first / input_.segment_points() + 1) * input_.segment_points();
      const std::size_t n = std::min({end - first, max_points, segment_end - first});
      vk::PushConstants push{params_, {}, {}, static_cast<std::uint32_t>(n), 0};
      for (int c = 0; c < 3; ++c) {
        const int coordinate = std::min(c, kernel_.dim - 1);
        push.src[c] = input_.address(coordinate, first);
        push.dst[c] = output_.address(coordinate, first);
      }
      cmd.pushConstants<vk::PushConstants>(*pipeline_.layout(), ::vk::ShaderStageFlagBits::eCompute,
                                           0, push);
      cmd.dispatch(static_cast<std::uint32_t>((n + per_group - 1) / per_group), 1, 1);
      ++dispatches_;
      first += n;
    }
  };
  dispatch_range(0, count_);
  if (options_.extra_work > 0) {
    // The repeated dispatches write what the first ones wrote: order them after those.
    memory_barrier(cmd, compute, ::vk::AccessFlagBits::eShaderWrite, compute,
                   ::vk::AccessFlagBits::eShaderWrite);
    const double extra = options_.extra_work * static_cast<double>(count_);
    dispatch_range(0, std::min(count_, static_cast<std::size_t>(std::llround(extra))));
  }
  record_run_end(cmd, output_, queries_);
  cmd.end();
  recorded_ = true;
}

Timing KernelRun::run() {
  if (!recorded_) record();
  return timed_submit(context_, fence_, commands_, queries_, options_.fence_timeout,
                      case_name(kernel_, layout_, count_));
}

std::vector<float> KernelRun::output() const {
  std::vector<float> data(count_ * shape_of(layout_, kernel_.dim).floats_per_point);
  output_.read(data);
  return data;
}

}  // namespace rotbench
