#include "runner/submission.hpp"

#include <algorithm>
#include <bit>

#include "common/error.hpp"
#include "kernels/layout.hpp"

namespace rotbench {

::vk::raii::CommandBuffer allocate_commands(const vk::Context& context) {
  ::vk::raii::CommandBuffers buffers(
      context.device(), ::vk::CommandBufferAllocateInfo(*context.command_pool(),
                                                        ::vk::CommandBufferLevel::ePrimary, 1));
  return std::move(buffers[0]);
}

::vk::raii::QueryPool make_timestamp_queries(const vk::Context& context) {
  if (!context.info().timestamps) return nullptr;
  return {context.device(), ::vk::QueryPoolCreateInfo({}, ::vk::QueryType::eTimestamp, 2)};
}

void memory_barrier(const ::vk::raii::CommandBuffer& cmd, ::vk::PipelineStageFlags src_stage,
                    ::vk::AccessFlags src, ::vk::PipelineStageFlags dst_stage,
                    ::vk::AccessFlags dst) {
  cmd.pipelineBarrier(src_stage, dst_stage, {}, ::vk::MemoryBarrier(src, dst), {}, {});
}

void poison(const vk::Context& context, const ::vk::raii::Fence& fence, vk::DeviceArray& output,
            std::chrono::milliseconds timeout, const std::string& case_name) {
  output.fill(std::bit_cast<float>(kPoisonBits));
  if (!output.staged()) return;
  const ::vk::raii::CommandBuffer cmd = allocate_commands(context);
  cmd.begin(::vk::CommandBufferBeginInfo(::vk::CommandBufferUsageFlagBits::eOneTimeSubmit));
  output.record_upload(cmd);
  memory_barrier(cmd, ::vk::PipelineStageFlagBits::eTransfer, ::vk::AccessFlagBits::eTransferWrite,
                 ::vk::PipelineStageFlagBits::eComputeShader,
                 ::vk::AccessFlagBits::eShaderWrite | ::vk::AccessFlagBits::eShaderRead);
  cmd.end();
  submit_and_wait(context, fence, cmd, timeout, "poisoning the output", case_name);
}

void record_run_start(const ::vk::raii::CommandBuffer& cmd,
                      std::span<const vk::DeviceArray* const> inputs,
                      const ::vk::raii::QueryPool& queries) {
  bool staged = false;
  for (const vk::DeviceArray* in : inputs) {
    if (in->staged()) in->record_upload(cmd);
    staged = staged || in->staged();
  }
  if (staged) {
    memory_barrier(cmd, ::vk::PipelineStageFlagBits::eTransfer,
                   ::vk::AccessFlagBits::eTransferWrite,
                   ::vk::PipelineStageFlagBits::eComputeShader, ::vk::AccessFlagBits::eShaderRead);
  }
  if (*queries) {
    cmd.resetQueryPool(*queries, 0, 2);
    // A top-of-pipe timestamp waits for nothing before it: on a GPU it would be written while
    // the uploads still run, and the run's time would hold them. After uploads, the first
    // timestamp waits for the transfers (on lavapipe a flush; mapped runs keep top of pipe).
    const auto stage =
        staged ? ::vk::PipelineStageFlagBits::eTransfer : ::vk::PipelineStageFlagBits::eTopOfPipe;
    cmd.writeTimestamp(stage, *queries, 0);
  }
}

void record_run_end(const ::vk::raii::CommandBuffer& cmd, const vk::DeviceArray& output,
                    const ::vk::raii::QueryPool& queries) {
  const auto compute = ::vk::PipelineStageFlagBits::eComputeShader;
  const auto transfer = ::vk::PipelineStageFlagBits::eTransfer;
  if (*queries) cmd.writeTimestamp(::vk::PipelineStageFlagBits::eBottomOfPipe, *queries, 1);
  if (output.staged()) {
    memory_barrier(cmd, compute, ::vk::AccessFlagBits::eShaderWrite, transfer,
                   ::vk::AccessFlagBits::eTransferRead);
    output.record_download(cmd);
    memory_barrier(cmd, transfer, ::vk::AccessFlagBits::eTransferWrite,
                   ::vk::PipelineStageFlagBits::eHost, ::vk::AccessFlagBits::eHostRead);
  } else {
    memory_barrier(cmd, compute, ::vk::AccessFlagBits::eShaderWrite,
                   ::vk::PipelineStageFlagBits::eHost, ::vk::AccessFlagBits::eHostRead);
  }
}

void submit_and_wait(const vk::Context& context, const ::vk::raii::Fence& fence,
                     const ::vk::raii::CommandBuffer& cmd, std::chrono::milliseconds timeout,
                     std::string_view what, const std::string& case_name) {
  context.device().resetFences(*fence);
  const ::vk::CommandBuffer handle = *cmd;
  try {
    context.queue().submit(::vk::SubmitInfo({}, {}, handle), *fence);
    const auto ns = std::chrono::duration_cast<std::chrono::nanoseconds>(timeout).count();
    const ::vk::Result r =
        context.device().waitForFences(*fence, VK_TRUE, static_cast<std::uint64_t>(ns));
    if (r == ::vk::Result::eTimeout) {
      throw Error(ExitCode::timeout, "fence wait timed out after " +
                                         std::to_string(timeout.count()) + " ms " +
                                         std::string(what) + " (" + case_name + ")");
    }
  } catch (const ::vk::DeviceLostError&) {
    throw Error(ExitCode::failure, "device lost " + std::string(what) + " (" + case_name + ")");
  } catch (const ::vk::OutOfDeviceMemoryError&) {
    throw Error(ExitCode::unsupported,
                "out of device memory " + std::string(what) + " (" + case_name + ")");
  }
}

Timing timed_submit(const vk::Context& context, const ::vk::raii::Fence& fence,
                    const ::vk::raii::CommandBuffer& cmd, const ::vk::raii::QueryPool& queries,
                    std::chrono::milliseconds timeout, const std::string& case_name) {
  const auto start = std::chrono::steady_clock::now();
  submit_and_wait(context, fence, cmd, timeout, "running the kernel", case_name);
  Timing t;
  // Submit to fence: reading the timestamps back is the measurement's cost, not the run's.
  t.host_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (*queries) {
    auto [result, stamps] = queries.getResults<std::uint64_t>(
        0, 2, 2 * sizeof(std::uint64_t), sizeof(std::uint64_t),
        ::vk::QueryResultFlagBits::e64 | ::vk::QueryResultFlagBits::eWait);
    if (result == ::vk::Result::eSuccess) {
      const unsigned bits = context.info().timestamp_valid_bits;
      const std::uint64_t mask = bits >= 64 ? ~0ULL : ((1ULL << bits) - 1);
      if (context.info().timestamp_tick_divisor > 0) {  // the test hook (vk/context.hpp)
        for (std::uint64_t& s : stamps) {
          s = static_cast<std::uint64_t>(static_cast<double>(s) /
                                         context.info().timestamp_tick_divisor);
        }
      }
      const std::uint64_t ticks = (stamps[1] - stamps[0]) & mask;
      t.device_seconds = static_cast<double>(ticks) *
                         static_cast<double>(context.info().timestamp_period_ns) * 1e-9;
    }
  }
  return t;
}

std::size_t dispatch_elements(std::size_t first, std::size_t count, std::size_t max_points,
                              std::span<const vk::DeviceArray* const> streams) {
  std::size_t n = std::min(count - first, max_points);
  for (const vk::DeviceArray* s : streams) {
    const std::size_t seg = s->segment_points();
    n = std::min(n, (first / seg + 1) * seg - first);
  }
  return n;
}

}  // namespace rotbench
