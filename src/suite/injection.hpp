// The regression gate's injected faults, in one place: the test hooks scripts/measure-gate.sh
// gives `rotbench run` (--slow-kernel, --slow-extra-work, --slow-submits, --inexact-kernel) to
// show that the gate catches a slowdown of one kernel or of every kernel alike, of the host's
// submissions, and a loss of accuracy (results/gate/DETECTION.md). An ordinary run's Injection is
// empty and changes nothing: the suite applies it only to the run options and parameters it hands
// a point kernel's run, and the runner carries the slowdowns out (runner/kernel_run.hpp,
// InjectedFaults). The shaders have no hook.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>

#include "kernels/kernel.hpp"
#include "runner/kernel_run.hpp"

namespace rotbench {

struct Injection {
  // slow_kernel names the point kernel that gets slow_extra_work more work, or is kAllKernels.
  static constexpr std::string_view kAllKernels = "all";
  std::string slow_kernel;
  double slow_extra_work = 0;
  std::uint32_t slow_submits = 0;  // empty submissions before every point-kernel run
  std::string inexact_kernel;      // this kernel's rotation loses its low 8 mantissa bits

  // Throws Error(usage) for a hook that names no point kernel (nor, for slow_kernel, all).
  void check() const;
  // The hooks in effect, as "flag=value ..." (empty when none): the JSON context says them.
  std::string text() const;
  // Whether slow_kernel names this point kernel, or all.
  bool slows(const PointKernel& kernel) const;
  // A point kernel's run options with the slowdowns that apply to it.
  RunOptions run_options(const PointKernel& kernel, RunOptions options) const;
  // The parameters a point kernel's case applies, after the hooks.
  PointParams params(const PointKernel& kernel, const Transform& transform) const;
};

}  // namespace rotbench
