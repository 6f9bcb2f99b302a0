// The second step of `rotbench run`: what a request runs, before any file or device is opened:
// the suite's options (its cases follow from them, suite/registration.cpp) and the arguments
// Google Benchmark is started with.
#pragma once

#include <string>
#include <vector>

#include "cli/options.hpp"
#include "suite/suite.hpp"

namespace rotbench {

struct RunPlan {
  RunRequest request;
  SuiteOptions suite;  // suite.context.device is the run's to set: choosing it may start a process
  std::vector<std::string> benchmark_args;  // "rotbench" first, then --benchmark_* flags
};

RunPlan plan_run(RunRequest request);

}  // namespace rotbench
