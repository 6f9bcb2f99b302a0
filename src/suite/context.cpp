#include "suite/context.hpp"

#include <unistd.h>

#include <array>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include <benchmark/benchmark.h>
#include <nlohmann/json.hpp>

#include "declared/kernel_file.hpp"
#include "rotbench_git_commit.hpp"
#include "suite/instruction_count.hpp"
#include "vk/device_array.hpp"
#include "vk/drivers.hpp"
#include "vk/rounding_mode.hpp"

#ifndef ROTBENCH_BUILD_TYPE
#define ROTBENCH_BUILD_TYPE "unknown"
#endif

namespace rotbench {
namespace {

std::string cpu_model() {
  std::ifstream in("/proc/cpuinfo");
  for (std::string line; std::getline(in, line);) {
    if (line.rfind("model name", 0) == 0) return line.substr(line.find(':') + 2);
  }
  return "unknown";
}

// The data cache sizes the C library reports (Google Benchmark's own list is empty on VMs
// without /sys/devices/system/cpu/cpu0/cache). A VM may report its host's shared L3: the
// report marks the cache edge measured by the CPU copy pass beside these.
std::string cache_sizes() {
  const std::array<std::pair<const char*, int>, 3> levels{{{"L1d", _SC_LEVEL1_DCACHE_SIZE},
                                                           {"L2", _SC_LEVEL2_CACHE_SIZE},
                                                           {"L3", _SC_LEVEL3_CACHE_SIZE}}};
  std::string text;
  for (const auto& [label, key] : levels) {
    const long bytes = sysconf(key);
    if (bytes <= 0) continue;
    if (!text.empty()) text += ' ';
    text.append(label).append("=").append(std::to_string(bytes));
  }
  return text.empty() ? "unknown" : text;
}

// The context's addressing: the one given, or each layout's default on this device (for example
// "padded:vector-descriptors,packed:vector-descriptors,soa:device-address").
std::string addressing_setting(const RunOptions& run, const vk::DeviceInfo& device) {
  if (run.addressing) return std::string(to_string(*run.addressing));
  std::string out;
  for (Layout layout : layouts_for(3)) {
    const bool planar = shape_of(layout, 3).planar;
    if (!out.empty()) out += ',';
    out.append(to_string(layout))
        .append(":")
        .append(to_string(default_addressing(device, planar, run.storage)));
  }
  return out;
}

}  // namespace

void add_context(const vk::DeviceInfo& d, const SuiteOptions& options) {
  benchmark::AddCustomContext("rotbench_device", d.name);
  benchmark::AddCustomContext("rotbench_device_type", d.type);
  benchmark::AddCustomContext("rotbench_driver_name", d.driver_name);
  benchmark::AddCustomContext("rotbench_driver_info", d.driver_info);
  if (const std::string package = vk::driver_package(d); !package.empty()) {
    benchmark::AddCustomContext("rotbench_driver_package", package);
  }
  benchmark::AddCustomContext("rotbench_api_version", d.api_version);
  benchmark::AddCustomContext("rotbench_subgroup_size", std::to_string(d.subgroup_size));
  benchmark::AddCustomContext("rotbench_float_controls", d.float_controls);
  benchmark::AddCustomContext("rotbench_rounding_mode", vk::rounding_mode_text(d));
  const char* lp = std::getenv("LP_NUM_THREADS");
  benchmark::AddCustomContext("rotbench_lp_num_threads", lp != nullptr ? lp : "default");
  benchmark::AddCustomContext("rotbench_cpu_model", cpu_model());
  benchmark::AddCustomContext("rotbench_cpu_caches", cache_sizes());
  benchmark::AddCustomContext("rotbench_compiler", "g++ " __VERSION__);
  benchmark::AddCustomContext("rotbench_build_type", ROTBENCH_BUILD_TYPE);
  benchmark::AddCustomContext("rotbench_version", ROTBENCH_VERSION);
  benchmark::AddCustomContext("rotbench_git_commit", ROTBENCH_GIT_COMMIT);
  benchmark::AddCustomContext("rotbench_timing", d.timestamps ? "timestamp queries" : "host clock");
  const RunOptions& run = options.run;
  // The memory the arrays live in: mapped (unified memory, or --memory mapped) or staged
  // (device-local, copied to and from host-visible staging around each run).
  benchmark::AddCustomContext("rotbench_memory",
                              vk::is_staged(run.memory, d) ? "staged" : "mapped");
  std::ostringstream period;
  period << d.timestamp_period_ns;
  benchmark::AddCustomContext("rotbench_timestamp_period_ns", period.str());
  const auto setting = [](std::uint32_t value) {
    return value == 0 ? std::string("layout-default") : std::to_string(value);
  };
  benchmark::AddCustomContext(
      "rotbench_variant",
      "workgroup_size=" + setting(run.variant.workgroup_size) + " points_per_invocation=" +
          setting(run.variant.points_per_invocation) + " addressing=" + addressing_setting(run, d) +
          " storage=" + std::string(to_string(run.storage)) +
          " runs_per_submit=" + std::to_string(run.runs_per_submit));
  // For the tools that read the JSON (bench/rotbench_json.py): each dimension's copy kernel, the
  // ceiling its benchmarks are measured against, and how the point kernels store coordinates.
  nlohmann::json ceilings = nlohmann::json::object();
  for (const PointKernel& k : kernels()) {
    if (k.is_copy()) ceilings[std::to_string(k.dim)] = k.name;
  }
  benchmark::AddCustomContext("rotbench_ceilings", ceilings.dump());
  // What ran of each declared kernel: its declaration as given, its shader and their digests.
  if (!kernel_files().empty()) {
    nlohmann::json declared = nlohmann::json::object();
    for (const KernelFile& f : kernel_files()) {
      declared[f.name] = {{"declaration", f.declaration.string()},
                          {"shader", f.shader.string()},
                          {"shader_sha256", f.shader_sha256},
                          {"spirv_sha256", f.spirv_sha256}};
    }
    benchmark::AddCustomContext("rotbench_kernel_files", declared.dump());
  }
  benchmark::AddCustomContext("rotbench_storage", std::string(to_string(run.storage)));
  benchmark::AddCustomContext("rotbench_isa", instruction_set());
  if (counting_instructions()) {
    benchmark::AddCustomContext("rotbench_instruction_counter", instruction_counter());
  }
  if (const std::string hooks = options.injection.text(); !hooks.empty()) {
    benchmark::AddCustomContext("rotbench_test_hooks", hooks);
  }
}

}  // namespace rotbench
