// What every run on the device shares: one-off command buffers, timestamp queries, barriers, and
// the submit-and-wait with its timeout and its one-line errors (device lost, out of memory).
#pragma once

#include <chrono>
#include <optional>
#include <span>
#include <string>
#include <string_view>

#include "vk/context.hpp"
#include "vk/device_array.hpp"

namespace rotbench {

struct Timing {
  std::optional<double> device_seconds;  // timestamps around the dispatches, when available
  double host_seconds = 0;               // submit to fence signalled, transfers included
};

::vk::raii::CommandBuffer allocate_commands(const vk::Context& context);
// Two timestamps, or a null pool when the queue has none.
::vk::raii::QueryPool make_timestamp_queries(const vk::Context& context);
void memory_barrier(const ::vk::raii::CommandBuffer& cmd, ::vk::PipelineStageFlags src_stage,
                    ::vk::AccessFlags src, ::vk::PipelineStageFlags dst_stage,
                    ::vk::AccessFlags dst);

// Writes kPoisonBits over every word of `output` (on the device too when it is staged).
void poison(const vk::Context& context, const ::vk::raii::Fence& fence, vk::DeviceArray& output,
            std::chrono::milliseconds timeout, const std::string& case_name);

// The start of a run's command buffer: staged inputs uploaded, then the first timestamp, written
// once the uploads are done.
void record_run_start(const ::vk::raii::CommandBuffer& cmd,
                      std::span<const vk::DeviceArray* const> inputs,
                      const ::vk::raii::QueryPool& queries);
// Its end: the second timestamp, then the output made visible to the host (downloaded if staged).
void record_run_end(const ::vk::raii::CommandBuffer& cmd, const vk::DeviceArray& output,
                    const ::vk::raii::QueryPool& queries);

// The elements from `first` (of `count`) that the next dispatch covers: at most max_points, and
// within one allocation of every stream, so that no dispatch crosses a segment boundary.
std::size_t dispatch_elements(std::size_t first, std::size_t count, std::size_t max_points,
                              std::span<const vk::DeviceArray* const> streams);

// Submits cmd and waits for `fence`; throws Error with `what` and `case_name` in its message on
// a timeout (ExitCode::timeout), a lost device or exhausted device memory.
void submit_and_wait(const vk::Context& context, const ::vk::raii::Fence& fence,
                     const ::vk::raii::CommandBuffer& cmd, std::chrono::milliseconds timeout,
                     std::string_view what, const std::string& case_name);

// Submits and waits as above, with the host time and, when `queries` is not null, the device
// time between its two timestamps.
Timing timed_submit(const vk::Context& context, const ::vk::raii::Fence& fence,
                    const ::vk::raii::CommandBuffer& cmd, const ::vk::raii::QueryPool& queries,
                    std::chrono::milliseconds timeout, const std::string& case_name);

}  // namespace rotbench
