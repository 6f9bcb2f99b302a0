#include "means/reduction_run.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <string>

#include "common/error.hpp"
#include "means/reductions.hpp"

namespace rotbench::means {

namespace {

std::uint32_t partial_words(const ReductionKernel& k) {
  return static_cast<std::uint32_t>(k.sum_size) * (k.accumulator == Precision::f64 ? 2U : 1U);
}

// Partial sums a workgroup stores: one, or one per subgroup.
std::size_t partials_per_workgroup(const ReductionKernel& k, const vk::DeviceInfo& device) {
  if (k.workgroup_sum != WorkgroupSum::per_subgroup) return 1;
  return ReductionRun::kWorkgroupSize / std::max<std::uint32_t>(1, device.subgroup_size);
}

std::size_t workgroups_of(std::size_t n) {
  return (n + ReductionRun::kRotationsPerWorkgroup - 1) / ReductionRun::kRotationsPerWorkgroup;
}

// The kernel's SPIR-V once the device is known to run it and the set to fit.
std::span<const std::uint32_t> checked_spirv(const vk::Context& context, const ReductionKernel& k,
                                             std::size_t count, bool weighted) {
  check_run(context, k, count, weighted);
  return k.spirv();
}

}  // namespace

void check_run(const vk::Context& context, const ReductionKernel& kernel, std::size_t count,
               bool weighted) {
  if (count == 0) throw Error(ExitCode::usage, "the set of rotations is empty");
  if (const auto why = missing_feature(context.info(), kernel)) {
    throw Error(ExitCode::unsupported, *why);
  }
  const std::size_t bytes = reduction_bytes(kernel, count, weighted) +
                            workgroups_of(count) *
                                (partials_per_workgroup(kernel, context.info()) - 1) *
                                partial_words(kernel) * sizeof(float);
  const std::uint64_t heap = context.info().heap_bytes;
  if (heap > 0 && bytes > heap) {
    throw Error(ExitCode::usage, std::to_string(count) + " rotations need " +
                                     std::to_string(bytes >> 20) + " MiB of device memory; '" +
                                     context.info().name + "' has " + std::to_string(heap >> 20) +
                                     " MiB");
  }
}

std::size_t reduction_bytes(const ReductionKernel& kernel, std::size_t n, bool weighted) {
  const std::size_t per =
      ReductionKernel::kRotationBytes + (weighted ? ReductionKernel::kWeightBytes : 0);
  // n * per overflows only past 2^60 rotations: saturate, so that the check refuses it.
  if (n > (std::size_t{1} << 58)) return static_cast<std::size_t>(-1);
  return n * per + workgroups_of(n) * partial_words(kernel) * sizeof(float);
}

ReductionRun::ReductionRun(const vk::Context& context, const ReductionKernel& kernel,
                           std::size_t count, bool weighted, const RunOptions& options)
    : context_(context),
      kernel_(kernel),
      count_(count),
      workgroups_(workgroups_of(count)),
      partials_per_workgroup_(partials_per_workgroup(kernel, context.info())),
      options_(options),
      pipeline_(context, checked_spirv(context, kernel, count, weighted),
                vk::Specialization{kWorkgroupSize, kRotationsPerInvocation, 1},
                sizeof(ReductionPushConstants)),
      rotations_(context, {1, 4}, count, options.memory, options.max_segment_bytes),
      partials_(context, {1, partial_words(kernel)}, workgroups_ * partials_per_workgroup_,
                options.memory),
      commands_(allocate_commands(context)),
      queries_(make_timestamp_queries(context)),
      fence_(context.device(), ::vk::FenceCreateInfo()) {
  if (weighted) {
    weights_.emplace(context, vk::ArrayShape{1, 1}, count, options.memory,
                     options.max_segment_bytes);
  }
}

std::size_t ReductionRun::bytes_read() const {
  return count_ *
         (ReductionKernel::kRotationBytes + (weights_ ? ReductionKernel::kWeightBytes : 0));
}

std::string ReductionRun::case_name() const {
  return std::string(kernel_.name) + "/reduction/" + std::to_string(count_);
}

void ReductionRun::set_rotations(std::span<const glm::vec4> rotations) {
  if (rotations.size() != count_) throw Error(ExitCode::failure, "rotation count mismatch");
  std::vector<float> w(4 * count_);
  std::memcpy(w.data(), rotations.data(), w.size() * sizeof(float));
  rotations_.write(w);
}

void ReductionRun::set_weights(std::span<const float> weights) {
  if (!weights_ || weights.size() != count_) {
    throw Error(ExitCode::failure, "weight count mismatch");
  }
  weights_->write(weights);
}

void ReductionRun::set_mu(const glm::vec4& mu) {
  if (mu != mu_) recorded_ = false;
  mu_ = mu;
}

void ReductionRun::poison_partials() {
  poison(context_, fence_, partials_, options_.fence_timeout, case_name());
}

// Dispatches never cross an allocation of the rotations or weights, and each but the last covers
// whole workgroups, so that workgroup g of the run stores its partial at g.
void ReductionRun::record() {
  const ::vk::raii::CommandBuffer& cmd = commands_;
  cmd.reset();
  cmd.begin(::vk::CommandBufferBeginInfo());
  std::vector<const vk::DeviceArray*> inputs{&rotations_};
  if (weights_) inputs.push_back(&*weights_);
  record_run_start(cmd, inputs, queries_);
  cmd.bindPipeline(::vk::PipelineBindPoint::eCompute, *pipeline_.pipeline());
  std::size_t max_points = std::size_t{context_.info().max_workgroups_x} * kRotationsPerWorkgroup;
  if (options_.max_points_per_dispatch > 0) {
    max_points = std::min(max_points, options_.max_points_per_dispatch);
  }
  for (std::size_t first = 0; first < count_;) {
    std::size_t n = dispatch_elements(first, count_, max_points, inputs);
    if (first + n < count_) n -= n % kRotationsPerWorkgroup;
    if (n == 0) throw Error(ExitCode::failure, "a dispatch of the reduction holds no workgroup");
    ReductionPushConstants push{
        {mu_.x, mu_.y, mu_.z, mu_.w},
        rotations_.address(0, first),
        weights_ ? weights_->address(0, first) : 0,
        partials_.address(0, first / kRotationsPerWorkgroup * partials_per_workgroup_),
        static_cast<std::uint32_t>(n),
        weights_ ? 1U : 0U};
    cmd.pushConstants<ReductionPushConstants>(*pipeline_.layout(),
                                              ::vk::ShaderStageFlagBits::eCompute, 0, push);
    cmd.dispatch(static_cast<std::uint32_t>(workgroups_of(n)), 1, 1);
    first += n;
  }
  record_run_end(cmd, partials_, queries_);
  cmd.end();
  recorded_ = true;
}

Timing ReductionRun::run() {
  if (!recorded_) record();
  return timed_submit(context_, fence_, commands_, queries_, options_.fence_timeout, case_name());
}

ReductionSum ReductionRun::sum() const {
  std::vector<float> w(partials() * partial_words(kernel_));
  partials_.read(w);
  const auto size = static_cast<std::size_t>(kernel_.sum_size);
  std::vector<double> partials(this->partials() * size);
  if (kernel_.accumulator == Precision::f64) {
    std::memcpy(partials.data(), w.data(), partials.size() * sizeof(double));
  } else {
    std::transform(w.begin(), w.end(), partials.begin(),
                   [](float v) { return static_cast<double>(v); });
  }
  ReductionSum s{std::vector<double>(size, 0.0), 0};
  for (std::size_t g = 0; g < this->partials(); ++g) {
    bool written = true;
    for (std::size_t k = 0; k < size; ++k) {
      const double v = partials[g * size + k];
      written = written && !std::isnan(v);
      s.values[k] += v;
    }
    if (!written) ++s.unwritten;
  }
  return s;
}

}  // namespace rotbench::means
