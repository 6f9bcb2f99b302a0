#include "suite/suite.hpp"

#include <cstdlib>
#include <iostream>

#include "common/error.hpp"
#include "suite/cached.hpp"

namespace rotbench {

Suite::Suite(SuiteOptions options) : options_(std::move(options)), context_(options_.context) {
  check_memory();
  // The point kernels' build, refused before any case runs (record kernels ignore it).
  for (bool planar : {false, true}) {
    if (options_.kernels.empty()) break;
    const RunOptions run = resolve_defaults(options_.run, context_.info(), planar);
    check_build(context_.info(), run);
  }
}

Suite::~Suite() = default;

void Suite::started(const std::string& name) {
  if (case_started_ && started_.insert(name).second) case_started_(name);
}

void Suite::fail(benchmark::State& state, const std::string& name, const std::string& why) {
  failures_.push_back(name + ": " + why);
  state.SkipWithError(why.c_str());
}

// A device case's body; a case that fails is skipped with its error and the run goes on, one
// whose fence wait timed out ends the process (work may still be in flight on the device: no
// destructor may free its memory).
void Suite::guard_device_case(benchmark::State& state, const std::string& name,
                              const std::function<void()>& body) {
  try {
    body();
  } catch (const Error& e) {
    if (e.code() == ExitCode::timeout) {
      std::cerr << "rotbench: " << e.what() << "\n";
      std::_Exit(static_cast<int>(ExitCode::timeout));
    }
    fail(state, name, e.what());
  }
}

}  // namespace rotbench
