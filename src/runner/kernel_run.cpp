#include "runner/kernel_run.hpp"

#include <algorithm>
#include <bit>
#include <cmath>

#include "vk/error.hpp"

namespace rotbench {

namespace {

::vk::raii::CommandBuffer allocate_commands(const vk::Context& context) {
  ::vk::raii::CommandBuffers buffers(
      context.device(),
      ::vk::CommandBufferAllocateInfo(*context.command_pool(), ::vk::CommandBufferLevel::ePrimary, 1));
  return std::move(buffers[0]);
}

::vk::raii::QueryPool make_queries(const vk::Context& context) {
  if (!context.info().timestamps) return nullptr;
  return {context.device(), ::vk::QueryPoolCreateInfo({}, ::vk::QueryType::eTimestamp, 2)};
}

void memory_barrier(const ::vk::raii::CommandBuffer& cmd, ::vk::PipelineStageFlags src_stage,
                    ::vk::AccessFlags src, ::vk::PipelineStageFlags dst_stage, ::vk::AccessFlags dst) {
  cmd.pipelineBarrier(src_stage, dst_stage, {}, ::vk::MemoryBarrier(src, dst), {}, {});
}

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
      queries_(make_queries(context)),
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
  output_.fill(std::bit_cast<float>(kPoisonBits));
  if (output_.staged()) {
    const ::vk::raii::CommandBuffer cmd = allocate_commands(context_);
    cmd.begin(::vk::CommandBufferBeginInfo(::vk::CommandBufferUsageFlagBits::eOneTimeSubmit));
    output_.record_upload(cmd);
    memory_barrier(cmd, ::vk::PipelineStageFlagBits::eTransfer, ::vk::AccessFlagBits::eTransferWrite,
                   ::vk::PipelineStageFlagBits::eComputeShader,
                   ::vk::AccessFlagBits::eShaderWrite | ::vk::AccessFlagBits::eShaderRead);
    cmd.end();
    submit_and_wait(cmd, "poisoning the output");
  }
}

// Dispatches cover [first, first + n) and never cross an allocation or exceed
// maxComputeWorkGroupCount[0] workgroups.
void KernelRun::record() {
  const ::vk::raii::CommandBuffer& cmd = commands_;
  cmd.reset();
  cmd.begin(::vk::CommandBufferBeginInfo());
  const auto compute = ::vk::PipelineStageFlagBits::eComputeShader;
  const auto transfer = ::vk::PipelineStageFlagBits::eTransfer;
  if (input_.staged()) {
    input_.record_upload(cmd);
    memory_barrier(cmd, transfer, ::vk::AccessFlagBits::eTransferWrite, compute,
                   ::vk::AccessFlagBits::eShaderRead);
  }
  if (*queries_) {
    cmd.resetQueryPool(*queries_, 0, 2);
    cmd.writeTimestamp(::vk::PipelineStageFlagBits::eTopOfPipe, *queries_, 0);
  }
  cmd.bindPipeline(::vk::PipelineBindPoint::eCompute, *pipeline_.pipeline());
  const std::size_t per_group =
      std::size_t{options_.variant.workgroup_size} * options_.variant.points_per_invocation;
  std::size_t max_points =
      std::min(input_.segment_points(), std::size_t{context_.info().max_workgroups_x} * per_group);
  if (options_.max_points_per_dispatch > 0) max_points = std::min(max_points, options_.max_points_per_dispatch);
  dispatches_ = 0;
  auto dispatch_range = [&](std::size_t begin, std::size_t end) {
    for (std::size_t first = begin; first < end;) {
      const std::size_t segment_end = (first / input_.segment_points() + 1) * input_.segment_points();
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
  if (*queries_) cmd.writeTimestamp(::vk::PipelineStageFlagBits::eBottomOfPipe, *queries_, 1);
  if (output_.staged()) {
    memory_barrier(cmd, compute, ::vk::AccessFlagBits::eShaderWrite, transfer,
                   ::vk::AccessFlagBits::eTransferRead);
    output_.record_download(cmd);
    memory_barrier(cmd, transfer, ::vk::AccessFlagBits::eTransferWrite,
                   ::vk::PipelineStageFlagBits::eHost, ::vk::AccessFlagBits::eHostRead);
  } else {
    memory_barrier(cmd, compute, ::vk::AccessFlagBits::eShaderWrite,
                   ::vk::PipelineStageFlagBits::eHost, ::vk::AccessFlagBits::eHostRead);
  }
  cmd.end();
  recorded_ = true;
}

void KernelRun::submit_and_wait(const ::vk::raii::CommandBuffer& cmd, std::string_view what) const {
  context_.device().resetFences(*fence_);
  const ::vk::CommandBuffer handle = *cmd;
  try {
    context_.queue().submit(::vk::SubmitInfo({}, {}, handle), *fence_);
    const auto timeout =
        std::chrono::duration_cast<std::chrono::nanoseconds>(options_.fence_timeout).count();
    const ::vk::Result r =
        context_.device().waitForFences(*fence_, VK_TRUE, static_cast<std::uint64_t>(timeout));
    if (r == ::vk::Result::eTimeout) {
      throw Error(ExitCode::timeout, "fence wait timed out after " +
                                         std::to_string(options_.fence_timeout.count()) +
                                         " ms " + std::string(what) + " (" +
                                         case_name(kernel_, layout_, count_) + ")");
    }
  } catch (const ::vk::DeviceLostError&) {
    throw Error(ExitCode::failure, "device lost " + std::string(what) + " (" +
                                       case_name(kernel_, layout_, count_) + ")");
  } catch (const ::vk::OutOfDeviceMemoryError&) {
    throw Error(ExitCode::unsupported, "out of device memory " + std::string(what) + " (" +
                                           case_name(kernel_, layout_, count_) + ")");
  }
}

Timing KernelRun::run() {
  if (!recorded_) record();
  const auto start = std::chrono::steady_clock::now();
  submit_and_wait(commands_, "running the kernel");
  Timing t;
  t.host_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (*queries_) {
    const auto [result, stamps] = queries_.getResults<std::uint64_t>(
        0, 2, 2 * sizeof(std::uint64_t), sizeof(std::uint64_t),
        ::vk::QueryResultFlagBits::e64 | ::vk::QueryResultFlagBits::eWait);
    if (result == ::vk::Result::eSuccess) {
      const unsigned bits = context_.info().timestamp_valid_bits;
      const std::uint64_t mask = bits >= 64 ? ~0ULL : ((1ULL << bits) - 1);
      const std::uint64_t ticks = (stamps[1] - stamps[0]) & mask;
      t.device_seconds = static_cast<double>(ticks) *
                         static_cast<double>(context_.info().timestamp_period_ns) * 1e-9;
    }
  }
  return t;
}

std::vector<float> KernelRun::output() const {
  std::vector<float> data(count_ * shape_of(layout_, kernel_.dim).floats_per_point);
  output_.read(data);
  return data;
}

}  // namespace rotbench
