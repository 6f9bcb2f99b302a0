// `rotbench run --count-instructions`: the same command started again under valgrind's callgrind,
// where the suite counts each case's work instead of timing it (suite/instruction_count.hpp).
#pragma once

#include <string>
#include <vector>

#include "vk/context.hpp"

namespace rotbench {

// Refuses a device whose work callgrind cannot count (a GPU, or SwiftShader's JIT code), then
// runs argv (the command line as given, the program's name first) under callgrind and returns
// its exit status.
int count_under_callgrind(const vk::ContextOptions& options, const std::vector<std::string>& argv);

}  // namespace rotbench
