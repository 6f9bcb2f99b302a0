// llvmpipe's memory access, run natively: a copy that moves every 32-bit element as one lane of
// an 8-lane gather with 64-bit addresses (vpgatherqd) and one lane of a scatter (vpscatterqd),
// the instructions lavapipe emits for every load and store of a compute kernel
// (results/archive/levers/CODEGEN.md). Its throughput, the suite's cpu_gather family, is the rate
// of that instruction class on this CPU next to memcpy's: a reference, not a bound, since code that
// overlaps more gathers (llvmpipe's, 16 points per invocation) runs faster (docs/performance.md).
#pragma once

#include <cstddef>

namespace rotbench {

// True when this CPU has AVX-512 (F and VL), which the gather/scatter copy needs.
bool gather_copy_supported();

// dst[i] = src[i] for i < n, by 8-lane gathers and scatters (the tail elementwise).
void gather_scatter_copy(const float* src, float* dst, std::size_t n);

}  // namespace rotbench
