#include "accuracy/record_errors.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "math/rules_float.hpp"

namespace rotbench {

double element_error(const RecordKernel& kernel, const RecordParams& params, const Records& records,
                     std::span<const double> output, std::size_t i) {
  const auto stride = [](int scalars) { return static_cast<std::size_t>(scalars); };
  const double* o = output.data() + i * stride(kernel.out);
  if (!std::all_of(o, o + kernel.out, [](double v) { return std::isfinite(v); })) {
    return std::numeric_limits<double>::quiet_NaN();
  }
  return kernel.error(
      params, records.in0.data() + i * stride(kernel.in0),
      kernel.in1 > 0 ? records.in1.data() + i * stride(kernel.in1) : nullptr,
      kernel.truth_size > 0 ? records.truth.data() + i * stride(kernel.truth_size) : nullptr, o);
}

RecordErrors measure_records(const RecordKernel& kernel, const RecordParams& params,
                             const Records& records, std::span<const double> output) {
  RecordErrors e;
  e.elements = records.count;
  double sum = 0;
  double sum_sq = 0;
  for (std::size_t i = 0; i < records.count; ++i) {
    const double err = element_error(kernel, params, records, output, i);
    if (std::isnan(err)) {
      ++e.unwritten;
      continue;
    }
    e.max = std::max(e.max, err);
    sum += err;
    sum_sq += err * err;
    if (kernel.drift != nullptr) {
      e.max_drift.include(kernel.drift(output.data() + i * static_cast<std::size_t>(kernel.out)));
    }
  }
  const auto n = static_cast<double>(std::max<std::size_t>(1, records.count - e.unwritten));
  e.mean = sum / n;
  e.rms = std::sqrt(sum_sq / n);
  return e;
}

namespace {

// Element by element through `reference`, with `before` called ahead of each.
template <typename Before>
std::vector<double> output_of(const RecordKernel& kernel,
                              void (*reference)(const RecordParams&, const double*, const double*,
                                                double*),
                              const RecordParams& params, const Records& records, Before before) {
  const auto in0 = static_cast<std::size_t>(kernel.in0);
  const auto in1 = static_cast<std::size_t>(kernel.in1);
  const auto out = static_cast<std::size_t>(kernel.out);
  std::vector<double> output(records.count * out);
  for (std::size_t i = 0; i < records.count; ++i) {
    before();
    reference(params, records.in0.data() + i * in0,
              in1 > 0 ? records.in1.data() + i * in1 : nullptr, output.data() + i * out);
  }
  return output;
}

}  // namespace

std::vector<double> reference_output(const RecordKernel& kernel, const RecordParams& params,
                                     const Records& records) {
  return output_of(kernel, kernel.reference, params, records, [] {});
}

std::vector<double> rules_reference_output(const RecordKernel& kernel, const RecordParams& params,
                                           const Records& records, std::uint64_t pattern) {
  return output_of(kernel, kernel.rules_reference, params, records,
                   [pattern] { math::Adversary::begin(pattern); });
}

}  // namespace rotbench
