// The regression gate's injected faults, in one place: the test hooks scripts/measure-gate.sh
// gives `rotbench run` (--slow-kernel, --slow-extra-work, --slow-frame-every, --slow-submits,
// --inexact-kernel) to show that the gate catches a slowdown of one kernel, of the shared point
// frame, of the host's submissions, and a loss of accuracy (results/gate/DETECTION.md). An
// ordinary run's Injection is empty and changes nothing: the suite applies it only to the run
// options and parameters it hands a point kernel's run (runner/kernel_run.hpp carries the three
// slowdowns to the device: extra_work, frame_repeat_every, extra_submits).
#pragma once

#include <cstdint>
#include <string>

#include "kernels/kernel.hpp"
#include "runner/kernel_run.hpp"

namespace rotbench {

struct Injection {
  std::string slow_kernel;  // this kernel gets slow_extra_work more work
  double slow_extra_work = 0;
  std::uint32_t slow_frame_every = 0;  // every K-th workgroup of every point kernel works twice
  std::uint32_t slow_submits = 0;      // empty submissions before every point-kernel run
  std::string inexact_kernel;          // this kernel's rotation loses its low 8 mantissa bits

  // Throws Error(usage) for a hook that names no point kernel.
  void check() const;
  // The hooks in effect, as "flag=value ..." (empty when none): the JSON context says them.
  std::string text() const;
  // A point kernel's run options with the slowdowns that apply to it.
  RunOptions run_options(const PointKernel& kernel, RunOptions options) const;
  // The parameters a point kernel's case applies, after the hooks.
  PointParams params(const PointKernel& kernel, const Transform& transform) const;
};

}  // namespace rotbench
