// rotbench's one error type: a one-line message for the user, and the exit code it maps to.
#pragma once

#include <stdexcept>
#include <string>

namespace rotbench {

enum class ExitCode : int {
  ok = 0,
  failure = 1,      // a case failed (validation message, wrong result, device error)
  usage = 2,        // bad input: flags, values, files
  unsupported = 3,  // the device or machine cannot do what was asked
  timeout = 4,      // a fence wait ran past its limit
};

class Error : public std::runtime_error {
 public:
  Error(ExitCode code, const std::string& message) : std::runtime_error(message), code_(code) {}
  ExitCode code() const { return code_; }

 private:
  ExitCode code_;
};

}  // namespace rotbench
