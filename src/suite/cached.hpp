// The inputs and record cases the suite keeps between cases, shared by its units
// (src/suite/*.cpp) only; suite/memory.cpp decides how many it keeps.
#pragma once

#include <memory>
#include <vector>

#include "accuracy/record_errors.hpp"
#include "catalogue/records.hpp"
#include "runner/record_run.hpp"
#include "suite/suite.hpp"

namespace rotbench {

// The inputs of every case with this dimension and point count: the same points for every kernel
// and layout, special points first, and host arrays for the CPU families.
struct Suite::Inputs {
  std::vector<glm::vec3> points;
  Transform transform;  // the translation is only applied by the translating kernels
  std::vector<float> packed_in, packed_out;  // cpu_glm: float3 (2D: float2) interleaved
  std::vector<float> planar_in, planar_out;  // cpu_simd: soa
};

// A record kernel's case: its inputs, its run and the checked result of the first run.
struct Suite::RecordCase {
  std::size_t elements;
  Records records;
  RecordRun run;
  RecordErrors errors;
  double work;                              // FLOPs per run
  std::unique_ptr<RecordRun> compute_only;  // its compute-only build, once a case timed it
};

}  // namespace rotbench
