// The suite's case families and names (docs/benchmark-json.md lists them), shared by the
// suite's units (src/suite/*.cpp) only.
#pragma once

#include <cstddef>
#include <cstdlib>
#include <iostream>
#include <string>
#include <string_view>

#include "kernels/kernel.hpp"

namespace rotbench {

// A case's benchmark name: <family>/<kernel>/<layout>/<points> (docs/benchmark-json.md); the
// catalogue's layout is "record".
inline std::string case_name(std::string_view family, std::string_view kernel,
                             std::string_view layout, std::size_t n) {
  std::string name(family);
  name.append("/").append(kernel).append("/").append(layout).append("/");
  return name + std::to_string(n);
}

// With GALLIVM_DEBUG set, llvmpipe prints each shader it compiles on stderr: a line before each
// case's pipeline names the case the next dump belongs to (bench/codegen.py reads them).
inline void announce_pipeline(const std::string& name) {
  if (std::getenv("GALLIVM_DEBUG") != nullptr) std::cerr << "rotbench: pipeline " << name << "\n";
}

inline const std::string kGpu = "gpu";
inline const std::string kCpuGlm = "cpu_glm";
inline const std::string kCpuSimd = "cpu_simd";
inline const std::string kCpuCopy = "cpu_copy";
inline const std::string kCpuGather = "cpu_gather";
inline const std::string kGpuComputeOnly = "gpu_compute";
inline const std::string kGpuPlain = "gpu_plain";
// The copy kernel's own submission with its dispatches left out, at submission-bound point
// counts: the floor under a small run (uploads, barriers, submit and fence wait).
inline const std::string kGpuSubmit = "gpu_submit";
// Up to here a run costs about its submission, not its work
// (results/archive/small-runs/SMALL-N.md). The suite measures the floor beside such a run, and
// times both by the host clock (no timestamps): a timestamp query costs more on lavapipe than
// the run's work.
inline constexpr std::size_t kSubmissionBoundPoints = std::size_t{1} << 16;

// Bytes read + written per point: the input and the output array in the layout and format (the
// CPU families work on float arrays).
inline std::size_t bytes_per_point(const PointKernel& k, Layout layout, StorageFormat format) {
  return std::size_t{2} * shape_of(layout, k.dim).floats_per_point * element_bytes(format);
}

}  // namespace rotbench
