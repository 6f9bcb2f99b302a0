#include <cmath>

#include "suite/families.hpp"
#include "suite/measure.hpp"

namespace rotbench {

void set_counters(benchmark::State& state, const PointKernel& kernel, Layout layout,
                  StorageFormat format, std::size_t n, const ErrorStats& e) {
  using benchmark::Counter;
  const auto points = static_cast<double>(n);
  const auto bytes = static_cast<double>(bytes_per_point(kernel, layout, format));
  state.SetBytesProcessed(
      static_cast<std::int64_t>(static_cast<double>(state.iterations()) * points * bytes));
  state.counters["points_per_second"] = Counter(points, Counter::kIsIterationInvariantRate);
  state.counters["flops_per_second"] =
      Counter(points * kernel.flops_per_point, Counter::kIsIterationInvariantRate);
  state.counters["dim"] = kernel.dim;
  state.counters["points"] = points;
  state.counters["bytes_per_point"] = bytes;
  state.counters["flops_per_point"] = kernel.flops_per_point;
  state.counters["max_err_eps"] = e.max_err_eps;
  state.counters["rms_err_eps"] = e.rms_err_eps;
  state.counters["max_abs_err"] = e.max_abs_err;
  state.counters["max_norm_err_eps"] = e.max_norm_err_eps;
  if (kernel.has_error_bound) state.counters["error_bound_eps"] = kernel.error_bound_for(format);
}

std::string check_declared_bound(const PointKernel& kernel, StorageFormat format,
                                 const ErrorStats& e) {
  if (!kernel.is_declared() || !kernel.has_error_bound) return {};
  const double bound = kernel.error_bound_for(format);
  if (e.max_err_eps <= bound) return {};
  return "max error " + std::to_string(e.max_err_eps) + " eps (|v| + |t|) exceeds the bound " +
         std::to_string(bound) + " eps that " + std::string(kernel.declaration) + " declares";
}

std::string check_errors(const ErrorStats& e) {
  if (e.past_end > 0) {
    return std::to_string(e.past_end) + (e.past_end == 1 ? " float was" : " floats were") +
           " written past the end of the output";
  }
  if (e.unwritten > 0) return std::to_string(e.unwritten) + " output floats were not written";
  if (!std::isfinite(e.max_err_eps)) return "a zero input gave a nonzero output";
  return {};
}

double set_record_counters(benchmark::State& state, const RecordKernel& kernel,
                           std::size_t elements, double work, const RecordErrors& e) {
  using benchmark::Counter;
  const auto count = static_cast<double>(elements);
  const auto bytes = static_cast<double>(kernel.bytes_per_element());
  state.SetBytesProcessed(
      static_cast<std::int64_t>(static_cast<double>(state.iterations()) * count * bytes));
  state.counters["points_per_second"] = Counter(count, Counter::kIsIterationInvariantRate);
  state.counters["flops_per_second"] = Counter(work, Counter::kIsIterationInvariantRate);
  if (kernel.group == "fractal") {
    state.counters["iterations_per_second"] =
        Counter(work / kernel.flops, Counter::kIsIterationInvariantRate);
  }
  state.counters["points"] = count;
  state.counters["bytes_per_point"] = bytes;
  state.counters["flops_per_point"] = work / count;
  state.counters["max_err_eps"] = e.max;
  state.counters["rms_err_eps"] = e.rms;
  state.counters["mean_err"] = e.mean;
  state.counters["bounded_err"] = e.bounded(kernel);  // the figure error_bound_eps bounds
  state.counters["error_bound_eps"] = kernel.error_bound;
  if (kernel.drift != nullptr) {
    state.counters["drift_scale"] = e.max_drift.scale;
    state.counters["drift_orthogonality"] = e.max_drift.orthogonality;
    state.counters["drift_det"] = e.max_drift.det;
  }
  return bytes;
}

void set_compute_only_counters(benchmark::State& state, const RecordKernel& kernel,
                               std::size_t elements, double work,
                               std::uint32_t points_per_invocation) {
  using benchmark::Counter;
  const auto count = static_cast<double>(elements);
  // What it moves: one record in and one value out per invocation.
  const double invocations = std::ceil(count / points_per_invocation);
  const double word = kernel.precision == Precision::f64 ? 8 : 4;
  state.SetBytesProcessed(
      static_cast<std::int64_t>(static_cast<double>(state.iterations()) * invocations * word *
                                (kernel.in0 + kernel.in1 + 1)));
  state.counters["points_per_second"] = Counter(count, Counter::kIsIterationInvariantRate);
  state.counters["flops_per_second"] = Counter(work, Counter::kIsIterationInvariantRate);
  state.counters["points"] = count;
  state.counters["flops_per_point"] = work / count;
}

}  // namespace rotbench
