// The suite's facts in the JSON context, beside Google Benchmark's own (docs/benchmark-json.md):
// the device and driver, the host, the build, and the settings every case of the run shares.
#pragma once

#include "suite/suite.hpp"

namespace rotbench {

void add_context(const vk::DeviceInfo& device, const SuiteOptions& options);

}  // namespace rotbench
