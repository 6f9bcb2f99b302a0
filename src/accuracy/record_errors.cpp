#include "accuracy/record_errors.hpp"

#include <algorithm>
#include <cmath>

namespace rotbench {

RecordErrors measure_records(const RecordKernel& kernel, const RecordParams& params,
                             const Records& records, std::span<const double> output) {
  RecordErrors e;
  e.elements = records.count;
  const auto in0 = static_cast<std::size_t>(kernel.in0);
  const auto in1 = static_cast<std::size_t>(kernel.in1);
  const auto out = static_cast<std::size_t>(kernel.out);
  const auto truth = static_cast<std::size_t>(kernel.truth_size);
  double sum = 0;
  double sum_sq = 0;
  for (std::size_t i = 0; i < records.count; ++i) {
    const double* o = output.data() + i * out;
    if (!std::all_of(o, o + out, [](double v) { return std::isfinite(v); })) {
      ++e.unwritten;
      continue;
    }
    const double err = kernel.error(params, records.in0.data() + i * in0,
                                    in1 > 0 ? records.in1.data() + i * in1 : nullptr,
                                    truth > 0 ? records.truth.data() + i * truth : nullptr, o);
    e.max = std::max(e.max, err);
    sum += err;
    sum_sq += err * err;
    if (kernel.drift != nullptr) e.max_drift.include(kernel.drift(o));
  }
  const auto n = static_cast<double>(std::max<std::size_t>(1, records.count - e.unwritten));
  e.mean = sum / n;
  e.rms = std::sqrt(sum_sq / n);
  return e;
}

}  // namespace rotbench
