// The third step of `rotbench run`: the plan run. Its outputs are checked and locked (--json and
// its journal, --dump), the device chosen (a driver's own process started where it needs one),
// the run re-executed under callgrind for --count-instructions, then the suite's cases run under
// Google Benchmark, reported to the table, the progress lines and the JSON.
#pragma once

#include "cli/plan.hpp"

namespace rotbench {

// The exit status: 0, or ExitCode's failure (a case failed), usage or unsupported (no case ran).
int run_plan(RunPlan plan);

}  // namespace rotbench
