#include "runner/kernel_run.hpp"

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <numeric>

#include "common/error.hpp"
#include "runner/submission.hpp"

namespace rotbench {

namespace {

std::string case_name(const PointKernel& kernel, Layout layout, std::size_t count) {
  return std::string(kernel.name) + "/" + std::string(to_string(layout)) + "/" +
         std::to_string(count);
}

// The kernel's pipeline in the run's addressing (options resolved), after the checks its build
// needs.
vk::ComputePipeline point_pipeline(const vk::Context& context, const PointKernel& kernel,
                                   Layout layout, const RunOptions& options) {
  const vk::DeviceInfo& info = context.info();
  check_build(info, options);
  if (options.plain && kernel.plain_shader.empty()) {
    throw Error(ExitCode::usage, "kernel '" + std::string(kernel.name) + "' has no plain shader");
  }
  const vk::Specialization specialization{options.variant.workgroup_size,
                                          options.variant.points_per_invocation,
                                          shape_of(layout, kernel.dim).stride, info.subgroup_size};
  return {context,
          options.plain ? kernel.plain_spirv() : kernel.spirv(*options.addressing, options.storage),
          specialization,
          sizeof(vk::PushConstants),
          uses_descriptors(*options.addressing) ? std::span<const std::uint32_t>(vk::kPointBindings)
                                                : std::span<const std::uint32_t>(),
          options.addressing == Addressing::subgroup_uniform};
}

// A point array in the device's memory: one plane per coordinate in a planar layout.
vk::ArrayShape array_shape(Layout layout, int dim, StorageFormat storage) {
  const LayoutShape shape = shape_of(layout, dim);
  return {shape.planar ? static_cast<std::uint32_t>(dim) : 1U,
          shape.planar ? 1U : shape.floats_per_point, storage == StorageFormat::float16};
}

}  // namespace

void check_build(const vk::DeviceInfo& info, const RunOptions& options) {
  const Addressing addressing = options.addressing.value();
  if (options.variant.workgroup_size > info.max_workgroup_size_x) {
    throw Error(ExitCode::usage, "--workgroup-size " +
                                     std::to_string(options.variant.workgroup_size) +
                                     " is above device '" + info.name + "''s maximum of " +
                                     std::to_string(info.max_workgroup_size_x));
  }
  if (options.storage == StorageFormat::float16) {
    if (!info.storage_float16) {
      throw Error(ExitCode::unsupported, "device '" + info.name +
                                             "' lacks storageBuffer16BitAccess, which --storage "
                                             "float16 needs");
    }
    if (!is_built(addressing, options.storage)) {
      throw Error(ExitCode::usage,
                  "--storage float16 is built with --addressing device-address "
                  "only, not " +
                      std::string(to_string(addressing)));
    }
  }
  if (options.plain &&
      (addressing != Addressing::descriptors || options.storage != StorageFormat::float32)) {
    throw Error(ExitCode::usage,
                "a plain shader reads float32 points through descriptors (addressing "
                "descriptors, storage float32)");
  }
  if (addressing == Addressing::vector_descriptors && !info.scalar_block_layout) {
    throw Error(ExitCode::unsupported, "device '" + info.name +
                                           "' lacks scalarBlockLayout, which --addressing "
                                           "vector-descriptors needs for packed vec3 arrays");
  }
  if (addressing != Addressing::subgroup_uniform) return;
  const Variant& variant = options.variant;
  if (!info.subgroup_shuffle || !info.full_subgroups) {
    throw Error(ExitCode::unsupported, "device '" + info.name +
                                           "' lacks subgroup shuffles in compute shaders or "
                                           "computeFullSubgroups, which --addressing "
                                           "subgroup-uniform needs");
  }
  if (variant.workgroup_size % info.subgroup_size != 0) {
    throw Error(ExitCode::usage,
                "--addressing subgroup-uniform needs a workgroup size that is a "
                "multiple of the subgroup size (" +
                    std::to_string(info.subgroup_size) + "), not " +
                    std::to_string(variant.workgroup_size));
  }
}

KernelRun::KernelRun(const vk::Context& context, const PointKernel& kernel, Layout layout,
                     std::size_t count, const RunOptions& options)
    : context_(context),
      kernel_(kernel),
      layout_(layout),
      count_(count),
      options_(resolve_defaults(options, context.info(), shape_of(layout, kernel.dim).planar)),
      pipeline_(point_pipeline(context, kernel, layout, options_)),
      input_(context, array_shape(layout, kernel.dim, options.storage), count, options.memory,
             options.max_segment_bytes),
      output_(context, array_shape(layout, kernel.dim, options.storage), count + kGuardPoints,
              options.memory, options.max_segment_bytes),
      commands_(allocate_commands(context)),
      queries_(options.timestamps ? make_timestamp_queries(context) : nullptr),
      fence_(context.device(), ::vk::FenceCreateInfo()) {
  if (count == 0) throw Error(ExitCode::usage, "a kernel run needs at least one point");
  if (options.runs_per_submit == 0)
    throw Error(ExitCode::usage, "runs per submission must be >= 1");
  if (options.faults.extra_submits > 0) {
    empty_commands_ = allocate_commands(context);
    empty_commands_.begin(::vk::CommandBufferBeginInfo());
    empty_commands_.end();
  }
}

void KernelRun::set_points(std::span<const glm::vec3> points) {
  if (points.size() != count_) throw Error(ExitCode::failure, "point count mismatch");
  input_.write(encode_points(layout_, kernel_.dim, points));
  recorded_ = false;
}

void KernelRun::set_params(const PointParams& params) {
  params_ = params;
  recorded_ = false;
}

void KernelRun::poison_output() {
  poison(context_, fence_, output_, options_.fence_timeout, case_name(kernel_, layout_, count_));
}

Variant default_variant(const vk::DeviceInfo& device, bool planar) {
  const Variant v = planar ? Variant{512, 16} : Variant{256, 4};
  return {std::min(v.workgroup_size, device.max_workgroup_size_x), v.points_per_invocation};
}

Addressing default_addressing(const vk::DeviceInfo& device, bool planar, StorageFormat storage) {
  if (planar || storage != StorageFormat::float32 || !device.scalar_block_layout ||
      device.driver_name != "llvmpipe") {
    return Addressing::device_address;
  }
  const std::optional<int> llvm = llvm_major_version(device);
  return llvm && *llvm <= 15 ? Addressing::vector_descriptors : Addressing::device_address;
}

RunOptions resolve_defaults(RunOptions options, const vk::DeviceInfo& device, bool planar) {
  const Variant d = default_variant(device, planar);
  Variant& v = options.variant;
  if (v.workgroup_size == 0) v.workgroup_size = d.workgroup_size;
  if (v.points_per_invocation == 0) v.points_per_invocation = d.points_per_invocation;
  if (!options.addressing) options.addressing = default_addressing(device, planar, options.storage);
  return options;
}

std::size_t max_dispatch_points(const vk::Context& context, const RunOptions& options) {
  const std::size_t device =
      std::size_t{context.info().max_workgroups_x} * points_per_workgroup(options.variant);
  return options.max_points_per_dispatch > 0 ? std::min(device, options.max_points_per_dispatch)
                                             : device;
}

std::size_t max_descriptor_points(const vk::Context& context, std::size_t point_bytes,
                                  std::size_t limit) {
  const std::size_t alignment =
      std::max<std::size_t>(1, context.info().min_storage_buffer_offset_alignment);
  const std::size_t step = alignment / std::gcd(alignment, point_bytes);
  const std::size_t points =
      std::min<std::size_t>(limit, context.info().max_storage_buffer_range / point_bytes);
  return std::max(step, points / step * step);
}

// Dispatches cover [first, first + n) and never cross an allocation or exceed
// maxComputeWorkGroupCount[0] workgroups (nor, in the descriptor build, maxStorageBufferRange).
void KernelRun::record() {
  const std::size_t per_group = points_per_workgroup(options_.variant);
  const bool descriptors = uses_descriptors(*options_.addressing);
  std::size_t max_points =
      std::min(input_.segment_points(), max_dispatch_points(context_, options_));
  if (descriptors) {
    max_points =
        max_descriptor_points(context_, input_.plane_stride() * input_.element_bytes(), max_points);
  }
  std::vector<Dispatch> dispatches;
  auto split = [&](std::size_t begin, std::size_t end) {
    for (std::size_t first = begin; first < end;) {
      const std::size_t segment_end =
          (first / input_.segment_points() + 1) * input_.segment_points();
      const std::size_t n = std::min({end - first, max_points, segment_end - first});
      dispatches.push_back({first, n});
      first += n;
    }
  };
  split(0, count_);
  const std::size_t one_run = dispatches.size();
  for (std::uint32_t r = 1; r < options_.runs_per_submit; ++r) {
    for (std::size_t d = 0; d < one_run; ++d) dispatches.push_back(dispatches[d]);
  }
  if (options_.faults.extra_work > 0) split(0, injected_points());
  const ::vk::raii::CommandBuffer& cmd = commands_;
  cmd.reset();  // before its descriptor sets are replaced
  if (descriptors) bind_ranges(dispatches);
  cmd.begin(::vk::CommandBufferBeginInfo());
  const auto compute = ::vk::PipelineStageFlagBits::eComputeShader;
  const std::array<const vk::DeviceArray*, 1> inputs{&input_};
  record_run_start(cmd, inputs, queries_);
  cmd.bindPipeline(::vk::PipelineBindPoint::eCompute, *pipeline_.pipeline());
  for (std::size_t d = 0; d < dispatches.size(); ++d) {
    const auto [first, n] = dispatches[d];
    if (d > 0 && d % one_run == 0) {
      // Each repeat (and the extra work) writes what the run before it wrote: order it after.
      memory_barrier(cmd, compute, ::vk::AccessFlagBits::eShaderWrite, compute,
                     ::vk::AccessFlagBits::eShaderWrite);
    }
    vk::PushConstants push{params_, {}, {}, static_cast<std::uint32_t>(n), 0};
    if (descriptors) {
      cmd.bindDescriptorSets(::vk::PipelineBindPoint::eCompute, *pipeline_.layout(), 0,
                             *descriptor_sets_[d], {});
    } else {
      for (int c = 0; c < 3; ++c) {
        push.src[c] = input_.address(coordinate(c), first);
        push.dst[c] = output_.address(coordinate(c), first);
      }
    }
    cmd.pushConstants<vk::PushConstants>(*pipeline_.layout(), ::vk::ShaderStageFlagBits::eCompute,
                                         0, push);
    if (!options_.without_dispatches) {
      cmd.dispatch(static_cast<std::uint32_t>((n + per_group - 1) / per_group), 1, 1);
    }
  }
  dispatches_ = dispatches.size();
  record_run_end(cmd, output_, queries_);
  cmd.end();
  recorded_ = true;
}

void KernelRun::bind_ranges(std::span<const Dispatch> dispatches) {
  descriptor_sets_.clear();  // before the pool they came from
  const auto sets = static_cast<std::uint32_t>(dispatches.size());
  const ::vk::DescriptorPoolSize size(::vk::DescriptorType::eStorageBuffer,
                                      sets * (vk::kPointBindings[0] + vk::kPointBindings[1]));
  descriptor_pool_ = ::vk::raii::DescriptorPool(
      context_.device(), ::vk::DescriptorPoolCreateInfo(
                             ::vk::DescriptorPoolCreateFlagBits::eFreeDescriptorSet, sets, size));
  const std::vector<::vk::DescriptorSetLayout> layouts(sets, *pipeline_.set_layout());
  descriptor_sets_ = context_.device().allocateDescriptorSets(
      ::vk::DescriptorSetAllocateInfo(*descriptor_pool_, layouts));
  for (std::size_t d = 0; d < dispatches.size(); ++d) {
    std::array<::vk::DescriptorBufferInfo, 3> src, dst;
    for (int c = 0; c < 3; ++c) {
      src[c] = input_.range(coordinate(c), dispatches[d].first, dispatches[d].count);
      dst[c] = output_.range(coordinate(c), dispatches[d].first, dispatches[d].count);
    }
    const std::array writes{
        ::vk::WriteDescriptorSet(*descriptor_sets_[d], 0, 0, ::vk::DescriptorType::eStorageBuffer,
                                 {}, src),
        ::vk::WriteDescriptorSet(*descriptor_sets_[d], 1, 0, ::vk::DescriptorType::eStorageBuffer,
                                 {}, dst)};
    context_.device().updateDescriptorSets(writes, {});
  }
}

std::size_t KernelRun::injected_points() const {
  const double extra = options_.faults.extra_work * static_cast<double>(count_);
  return std::min(count_, static_cast<std::size_t>(std::llround(extra)));
}

double KernelRun::submit_injected() {
  const auto start = std::chrono::steady_clock::now();
  for (std::uint32_t k = 0; k < options_.faults.extra_submits; ++k) {
    submit_and_wait(context_, fence_, empty_commands_, options_.fence_timeout,
                    "in an injected submission", case_name(kernel_, layout_, count_));
  }
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

Timing KernelRun::run() {
  if (!recorded_) record();
  const double injected_seconds = options_.faults.extra_submits > 0 ? submit_injected() : 0.0;
  Timing t = timed_submit(context_, fence_, commands_, queries_, options_.fence_timeout,
                          case_name(kernel_, layout_, count_));
  t.host_seconds += injected_seconds;
  const double repeats = options_.runs_per_submit;
  if (t.device_seconds) *t.device_seconds /= repeats;
  t.host_seconds /= repeats;
  return t;
}

namespace {

// The output array as its planes hold it, each of count + kGuardPoints points.
std::vector<float> read_whole(const vk::DeviceArray& output, Layout layout, int dim) {
  std::vector<float> data(output.count() * shape_of(layout, dim).floats_per_point);
  output.read(data);
  return data;
}

}  // namespace

std::vector<float> KernelRun::output() const {
  const std::vector<float> whole = read_whole(output_, layout_, kernel_.dim);
  const std::size_t planes = array_shape(layout_, kernel_.dim, options_.storage).planes;
  const std::size_t plane = whole.size() / planes;
  const std::size_t kept = plane - kGuardPoints * output_.plane_stride();
  std::vector<float> data;
  data.reserve(planes * kept);
  for (std::size_t p = 0; p < planes; ++p) {
    data.insert(data.end(), whole.begin() + static_cast<std::ptrdiff_t>(p * plane),
                whole.begin() + static_cast<std::ptrdiff_t>(p * plane + kept));
  }
  return data;
}

std::size_t KernelRun::floats_written_past_end() const {
  const std::vector<float> whole = read_whole(output_, layout_, kernel_.dim);
  const std::size_t planes = array_shape(layout_, kernel_.dim, options_.storage).planes;
  const std::size_t plane = whole.size() / planes;
  const std::size_t guard = kGuardPoints * output_.plane_stride();
  std::size_t written = 0;
  for (std::size_t p = 0; p < planes; ++p) {
    for (std::size_t i = p * plane + plane - guard; i < (p + 1) * plane; ++i) {
      // A float16 array reads a poisoned value back as a NaN (DeviceArray::fill).
      const float f = whole[i];
      if (std::bit_cast<std::uint32_t>(f) != kPoisonBits && !std::isnan(f)) ++written;
    }
  }
  return written;
}

}  // namespace rotbench
