// The catalogue's groups, each declared in its own file; catalogue.cpp joins them in this order.
#pragma once

#include <span>

#include "kernels/record_kernel.hpp"

namespace rotbench::catalogue {

std::span<const RecordKernel> per_point_kernels();
std::span<const RecordKernel> conversion_kernels();
std::span<const RecordKernel> map_kernels();
std::span<const RecordKernel> interpolation_kernels();
std::span<const RecordKernel> chain_kernels();
std::span<const RecordKernel> fractal_kernels();

}  // namespace rotbench::catalogue
