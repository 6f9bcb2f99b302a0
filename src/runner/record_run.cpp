#include "runner/record_run.hpp"

#include <algorithm>
#include <cstring>

#include "common/error.hpp"

namespace rotbench {

namespace {

std::uint32_t words(const RecordKernel& k, int scalars) {
  return static_cast<std::uint32_t>(scalars) * (k.precision == Precision::f64 ? 2U : 1U);
}

// Host records in double -> the device's 32-bit words (floats, or doubles as word pairs).
std::vector<float> encode(const RecordKernel& k, const std::vector<double>& values) {
  if (k.precision == Precision::f64) {
    std::vector<float> w(2 * values.size());
    std::memcpy(w.data(), values.data(), values.size() * sizeof(double));
    return w;
  }
  std::vector<float> w(values.size());
  std::transform(values.begin(), values.end(), w.begin(),
                 [](double v) { return static_cast<float>(v); });
  return w;
}

// The kernel's SPIR-V, once the device is known to run it: a module using Float64 on a device
// without shaderFloat64 is invalid usage, so the check comes before the pipeline.
std::span<const std::uint32_t> supported_spirv(const vk::Context& context, const RecordKernel& k,
                                               bool compute_only) {
  if (const auto why = missing_feature(context.info(), k)) throw Error(ExitCode::unsupported, *why);
  return compute_only ? k.compute_only_spirv() : k.spirv();
}

}  // namespace

std::optional<std::string> missing_feature(const vk::DeviceInfo& device,
                                           const RecordKernel& kernel) {
  if (kernel.precision == Precision::f64 && !device.shader_float64) {
    return "device '" + device.name + "' lacks shaderFloat64, which " + std::string(kernel.name) +
           " needs";
  }
  return std::nullopt;
}

RecordRun::RecordRun(const vk::Context& context, const RecordKernel& kernel, std::size_t count,
                     const RunOptions& options, bool compute_only)
    : context_(context),
      kernel_(kernel),
      count_(count),
      options_(resolve_defaults(options, context.info(), false)),
      spirv_(supported_spirv(context, kernel, compute_only)),
      in0_(context, {1, words(kernel, kernel.in0)}, count, options.memory,
           options.max_segment_bytes),
      out_(context, {1, words(kernel, kernel.out)}, count, options.memory,
           options.max_segment_bytes),
      commands_(allocate_commands(context)),
      queries_(make_timestamp_queries(context)),
      fence_(context.device(), ::vk::FenceCreateInfo()) {
  if (count == 0) throw Error(ExitCode::usage, "a kernel run needs at least one element");
  if (kernel.in1 > 0) {
    in1_.emplace(context, vk::ArrayShape{1, words(kernel, kernel.in1)}, count, options.memory,
                 options.max_segment_bytes);
  }
}

std::string RecordRun::case_name() const {
  return std::string(kernel_.name) + "/record/" + std::to_string(count_);
}

void RecordRun::set_inputs(const Records& records) {
  if (records.count != count_) throw Error(ExitCode::failure, "element count mismatch");
  in0_.write(encode(kernel_, records.in0));
  if (in1_) in1_->write(encode(kernel_, records.in1));
  recorded_ = false;
}

void RecordRun::set_params(const RecordParams& params) {
  // A kernel's Euler order is its pipeline's specialization (records.glsl): another order is
  // another pipeline.
  if (kernel_.euler_order && !std::equal(params.begin(), params.begin() + 3, params_.begin())) {
    pipeline_.reset();
  }
  params_ = params;
  recorded_ = false;
}

const vk::ComputePipeline& RecordRun::pipeline() {
  if (!pipeline_) {
    vk::Specialization s{options_.variant.workgroup_size, options_.variant.points_per_invocation,
                         1};
    if (kernel_.euler_order) {
      for (std::size_t k = 0; k < 3; ++k) s.euler_axes[k] = static_cast<std::uint32_t>(params_[k]);
    }
    pipeline_.emplace(context_, spirv_, s, sizeof(vk::RecordPushConstants));
  }
  return *pipeline_;
}

void RecordRun::poison_output() {
  poison(context_, fence_, out_, options_.fence_timeout, case_name());
}

// As KernelRun::record: dispatches never cross an allocation of any stream.
void RecordRun::record() {
  const ::vk::raii::CommandBuffer& cmd = commands_;
  cmd.reset();
  cmd.begin(::vk::CommandBufferBeginInfo());
  std::vector<const vk::DeviceArray*> inputs{&in0_};
  if (in1_) inputs.push_back(&*in1_);
  record_run_start(cmd, inputs, queries_);
  const vk::ComputePipeline& pipeline = this->pipeline();
  cmd.bindPipeline(::vk::PipelineBindPoint::eCompute, *pipeline.pipeline());
  const std::size_t per_group = points_per_workgroup(options_.variant);
  const std::size_t max_points = max_dispatch_points(context_, options_);
  std::vector<const vk::DeviceArray*> streams = inputs;
  streams.push_back(&out_);
  for (std::size_t first = 0; first < count_;) {
    const std::size_t n = dispatch_elements(first, count_, max_points, streams);
    vk::RecordPushConstants push{
        params_, {}, out_.address(0, first), static_cast<std::uint32_t>(n), 0};
    push.src[0] = in0_.address(0, first);
    push.src[1] = in1_ ? in1_->address(0, first) : push.src[0];
    cmd.pushConstants<vk::RecordPushConstants>(*pipeline.layout(),
                                               ::vk::ShaderStageFlagBits::eCompute, 0, push);
    cmd.dispatch(static_cast<std::uint32_t>((n + per_group - 1) / per_group), 1, 1);
    first += n;
  }
  record_run_end(cmd, out_, queries_);
  cmd.end();
  recorded_ = true;
}

Timing RecordRun::run() {
  if (!recorded_) record();
  return timed_submit(context_, fence_, commands_, queries_, options_.fence_timeout, case_name());
}

// An unwritten value reads back as the poison NaN (for doubles, a NaN made of two poison words).
std::vector<double> RecordRun::output() const {
  std::vector<float> w(count_ * words(kernel_, kernel_.out));
  out_.read(w);
  std::vector<double> out(count_ * static_cast<std::size_t>(kernel_.out));
  if (kernel_.precision == Precision::f64) {
    std::memcpy(out.data(), w.data(), out.size() * sizeof(double));
  } else {
    std::transform(w.begin(), w.end(), out.begin(), [](float v) { return static_cast<double>(v); });
  }
  return out;
}

}  // namespace rotbench
