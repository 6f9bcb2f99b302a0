// A record kernel's output against its float64 oracle, element by element, in the kernel's
// error unit; and the composition drift of the chain kernels.
#pragma once

#include <cstdint>
#include <span>
#include <vector>

#include "kernels/record_kernel.hpp"

namespace rotbench {

struct RecordErrors {
  std::size_t elements = 0;
  std::size_t unwritten = 0;  // output values still poisoned, or not finite
  double max = 0;
  double mean = 0;
  double rms = 0;
  Drift max_drift;  // chain kernels
  // The figure the kernel's bound applies to: the mean or the maximum.
  double bounded(const RecordKernel& k) const { return k.bound_on_mean ? mean : max; }
};

RecordErrors measure_records(const RecordKernel& kernel, const RecordParams& params,
                             const Records& records, std::span<const double> output);

// Element i's error against the oracle, in the kernel's error unit; NaN when an output value is
// still poisoned or not finite (an unwritten record).
double element_error(const RecordKernel& kernel, const RecordParams& params, const Records& records,
                     std::span<const double> output, std::size_t i);

// The float (or double) CPU reference's output for every element: the same shaders/lib text.
std::vector<double> reference_output(const RecordKernel& kernel, const RecordParams& params,
                                     const Records& records);

// The same on the worst conformant driver (kernel.rules_reference, which must be set), each
// element's evaluation under the adversary's `pattern` (math/rules_float.hpp).
std::vector<double> rules_reference_output(const RecordKernel& kernel, const RecordParams& params,
                                           const Records& records, std::uint64_t pattern);

}  // namespace rotbench
