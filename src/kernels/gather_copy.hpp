// llvmpipe's memory access, run natively: a copy that moves every 32-bit element as one lane of
// an 8-lane gather with 64-bit addresses (vpgatherqd) and one lane of a scatter (vpscatterqd),
// the instructions lavapipe emits for every load and store of a compute kernel
// (results/levers/CODEGEN.md). Its throughput is the ceiling of that code shape on this CPU, the
// cpu_gather family of the suite (docs/performance.md).
#pragma once

#include <cstddef>

namespace rotbench {

// True when this CPU has AVX-512 (F and VL), which the gather/scatter copy needs.
bool gather_copy_supported();

// dst[i] = src[i] for i < n, by 8-lane gathers and scatters (the tail elementwise).
void gather_scatter_copy(const float* src, float* dst, std::size_t n);

}  // namespace rotbench
