#include "suite/injection.hpp"

#include <bit>

#include "common/error.hpp"

namespace rotbench {

namespace {

void require_point_kernel(const std::string& name) {
  if (find_kernel(name) == nullptr) {
    throw Error(ExitCode::usage, "unknown kernel '" + name + "' in a test hook flag");
  }
}

}  // namespace

void Injection::check() const {
  if (!slow_kernel.empty() && slow_kernel != kAllKernels) require_point_kernel(slow_kernel);
  if (!inexact_kernel.empty()) require_point_kernel(inexact_kernel);
}

bool Injection::slows(const PointKernel& kernel) const {
  return slow_kernel == kAllKernels || kernel.name == slow_kernel;
}

std::string Injection::text() const {
  std::string hooks;
  const auto add = [&](const std::string& t) { hooks += (hooks.empty() ? "" : " ") + t; };
  if (!slow_kernel.empty()) {
    add("slow-kernel=" + slow_kernel + " slow-extra-work=" + std::to_string(slow_extra_work));
  }
  if (!inexact_kernel.empty()) add("inexact-kernel=" + inexact_kernel);
  if (slow_submits > 0) add("slow-submits=" + std::to_string(slow_submits));
  return hooks;
}

RunOptions Injection::run_options(const PointKernel& kernel, RunOptions options) const {
  if (slows(kernel)) options.faults.extra_work = slow_extra_work;
  options.faults.extra_submits = slow_submits;
  return options;
}

PointParams Injection::params(const PointKernel& kernel, const Transform& transform) const {
  PointParams p = kernel.encode(transform);
  if (kernel.name == inexact_kernel) {
    for (glm::vec4& v : p) {
      for (int c = 0; c < 4; ++c) {
        v[c] = std::bit_cast<float>(std::bit_cast<std::uint32_t>(v[c]) & 0xffffff00U);
      }
    }
  }
  return p;
}

}  // namespace rotbench
