#include "cli/commands.hpp"

#include <cstdio>
#include <filesystem>
#include <optional>

#include <nlohmann/json.hpp>

#include "catalogue/catalogue.hpp"
#include "claims/claims.hpp"
#include "cli/device.hpp"
#include "common/error.hpp"
#include "kernels/kernel.hpp"
#include "kernels/shader_ops.hpp"
#include "means/reductions.hpp"
#include "report/output.hpp"
#include "vk/driver_process.hpp"

namespace rotbench {

// Every device of every driver, numbered as --device takes them; a driver that cannot be loaded
// is named on stderr. --json: this process's devices, for the process that started it
// (vk/driver_process.cpp).
int devices_command(bool json) {
  const DeviceList list = all_devices();
  if (json) {
    std::vector<vk::DeviceInfo> infos;
    for (const Device& d : list.devices) infos.push_back(d.info);
    // A driver's own process lists its devices for its parent, which alone knows them all.
    const bool whole_list = !vk::this_process_driver() && !list.devices.empty();
    const std::optional<std::uint32_t> chosen =
        whole_list ? std::optional(choose(list, "").info.index) : std::nullopt;
    std::printf("%s\n", devices_json(infos, chosen).c_str());
    return 0;
  }
  for (const std::string& line : list.unavailable)
    std::fprintf(stderr, "rotbench: %s\n", line.c_str());
  if (list.devices.empty())
    throw Error(ExitCode::unsupported, "no Vulkan device found (is an ICD installed?)");
  std::printf("%-3s %-10s %-36s %-10s %-18s %-40s %s\n", "#", "type", "name", "api", "driver",
              "driver info", "runs");
  for (const Device& device : list.devices) {
    const vk::DeviceInfo& d = device.info;
    const std::string runs =
        device.driver ? "under " + device.driver->name + "'s loader" : "in this process";
    std::printf("%-3u %-10s %-36s %-10s %-18s %-40s %s\n", d.index, d.type.c_str(), d.name.c_str(),
                d.api_version.c_str(), d.driver_name.c_str(),
                d.driver_info.empty() ? "-" : d.driver_info.c_str(), runs.c_str());
  }
  return 0;
}

// Both tables as JSON: what docs/reference.md is generated from (bench/reference.py).
int kernels_json_command() {
  nlohmann::json out = nlohmann::json::array();
  nlohmann::json builds = nlohmann::json::array();
  for (const PointBuild& b : kPointBuilds) {
    builds.push_back({to_string(b.addressing), to_string(b.storage)});
  }
  for (const PointKernel& k : kernels()) {
    out.push_back({{"name", k.name},
                   {"table", "points"},
                   {"group", k.is_copy() ? "ceiling" : "uniform"},
                   {"dim", k.dim},
                   {"formula", k.formula},
                   {"glsl", k.glsl},
                   {"shader", k.shader},
                   {"defines", k.defines},
                   {"translates", k.translates()},
                   {"diagnostic", k.diagnostic},
                   {"builds", builds},
                   {"flops", k.flops_per_point},
                   {"error_bound", k.error_bound_eps},
                   {"error_bound_float16", k.error_bound_for(StorageFormat::float16)},
                   {"float16_lengths", {kFloat16MinLength, kFloat16MaxLength}},
                   {"error_unit", "eps |v|"},
                   {"error_bound_why", k.error_bound_why},
                   {"error_bound_gap", k.error_bound_gap},
                   {"precision_rules", precision_rules(shader_ops(k.spirv(
                                           Addressing::device_address, StorageFormat::float32)))},
                   {"precision", "f32"},
                   {"params", k.params->name},
                   {"cpu_reference", k.batch != nullptr}});
    if (k.is_declared()) {
      out.back()["declaration"] = k.declaration;
      if (!k.has_error_bound) out.back()["error_bound"] = nullptr;
    }
  }
  for (const RecordKernel& k : record_kernels()) {
    out.push_back({{"name", k.name},
                   {"table", "records"},
                   {"group", k.group},
                   {"formula", k.formula},
                   {"glsl", k.glsl},
                   {"shader", k.shader},
                   {"defines", k.defines},
                   {"variant_of", k.variant_of},
                   {"euler_order", k.euler_order},
                   {"flops", k.flops},
                   {"transcendentals", k.transcendentals},
                   {"error_bound", k.error_bound},
                   {"error_unit", k.error_unit},
                   {"error_bound_why", k.error_bound_why},
                   {"error_bound_gap", k.error_bound_gap},
                   {"precision_rules", precision_rules(shader_ops(k.spirv()))},
                   {"bound_on_mean", k.bound_on_mean},
                   {"precision", to_string(k.precision)},
                   {"scalars_in", k.in0 + k.in1},
                   {"scalars_in0", k.in0},
                   {"scalars_in1", k.in1},
                   {"scalars_out", k.out},
                   {"bytes_per_element", k.bytes_per_element()}});
  }
  for (const ReductionKernel& k : means::reduction_kernels()) {
    out.push_back({{"name", k.name},
                   {"table", "reductions"},
                   {"mean", k.mean},
                   {"formula", k.formula},
                   {"glsl", k.glsl},
                   {"shader", k.shader},
                   {"defines", k.defines},
                   {"workgroup_sum", to_string(k.workgroup_sum)},
                   {"accumulator", to_string(k.accumulator)},
                   {"sum_size", k.sum_size},
                   {"flops", k.flops},
                   {"transcendentals", k.transcendentals},
                   {"bytes_per_rotation", ReductionKernel::kRotationBytes},
                   {"bytes_per_weight", ReductionKernel::kWeightBytes},
                   {"default", k.default_build},
                   {"error_bound_why", k.error_bound_why}});
  }
  std::printf("%s\n", out.dump(2).c_str());
  return 0;
}

// The kernels the reports and the gate measure, comma-separated, for scripts: every point kernel
// but the diagnostic builds, or every catalogue kernel.
int kernel_names_command(const std::string& table) {
  std::string names;
  const auto add = [&](std::string_view name) {
    if (!names.empty()) names += ',';
    names += name;
  };
  if (table == "points") {
    for (const PointKernel& k : kernels()) {
      if (!k.diagnostic) add(k.name);
    }
  } else {
    for (const RecordKernel& k : record_kernels()) add(k.name);
  }
  std::printf("%s\n", names.c_str());
  return 0;
}

int kernels_command() {
  std::printf("Point kernels: one transform of every point (bound in eps (|v| + |t|)):\n");
  std::printf("%-18s %-3s %-6s %-9s %s\n", "kernel", "dim", "FLOPs", "bound", "formula");
  for (const PointKernel& k : kernels()) {
    char bound[32] = "-";
    if (k.has_error_bound) std::snprintf(bound, sizeof bound, "%.2f", k.error_bound_eps);
    std::string formula(k.formula);
    if (k.is_declared()) formula += " [declared in " + std::string(k.declaration) + "]";
    std::printf("%-18s %-3d %-6d %-9s %s\n", std::string(k.name).c_str(), k.dim, k.flops_per_point,
                bound, formula.c_str());
  }
  std::printf(
      "\nRecord kernels, the catalogue (per element; chains per step, fractals per iteration; "
      "trig: sin, cos and atan2 calls, apart from the FLOPs):\n");
  std::printf("%-19s %-13s %-5s %-6s %-6s %-5s %-26s %s\n", "kernel", "group", "prec", "bytes",
              "FLOPs", "trig", "bound", "formula");
  for (const RecordKernel& k : record_kernels()) {
    char bound[64];
    std::snprintf(bound, sizeof bound, "%g %s", k.error_bound, std::string(k.error_unit).c_str());
    std::printf("%-19s %-13s %-5s %-6zu %-6g %-5d %-26s %s\n", std::string(k.name).c_str(),
                std::string(k.group).c_str(), std::string(to_string(k.precision)).c_str(),
                k.bytes_per_element(), k.flops, k.transcendentals, bound,
                std::string(k.formula).c_str());
  }
  std::printf(
      "\nReduction kernels, the means (per rotation; 16 bytes read, 20 with weights; the default "
      "build of each mean marked *):\n");
  std::printf("%-21s %-8s %-9s %-5s %-6s %-5s %s\n", "kernel", "mean", "sum", "acc", "FLOPs",
              "trig", "term");
  for (const ReductionKernel& k : means::reduction_kernels()) {
    std::printf("%-21s %-8s %-9s %-5s %-6g %-5d %s\n",
                (std::string(k.name) + (k.default_build ? " *" : "")).c_str(),
                std::string(k.mean).c_str(), std::string(to_string(k.workgroup_sum)).c_str(),
                std::string(to_string(k.accumulator)).c_str(), k.flops, k.transcendentals,
                std::string(k.formula).c_str());
  }
  return 0;
}

int claims_command(const ClaimsFlags& f, const std::vector<std::string>& argv) {
  std::error_code ec;
  std::filesystem::create_directories(f.out, ec);
  if (ec) throw Error(ExitCode::usage, "cannot create '" + f.out + "': " + ec.message());
  const OutputLock lock(f.out, "claims --out '" + f.out + "'");
  const vk::Context context({device_in_this_process(f.device, argv), f.validation});
  std::printf("rotbench: device %s (%s)\n", context.info().name.c_str(),
              context.info().driver_info.c_str());
  claims::run_all(context, {f.out, f.quick, f.seed});
  std::printf("rotbench: wrote %s/claims.json, mandelbrot.png, julia.png, quat_julia.png\n",
              f.out.c_str());
  if (context.validation() && context.validation_messages() > 0) {
    throw Error(ExitCode::failure,
                std::to_string(context.validation_messages()) + " validation messages");
  }
  return 0;
}

}  // namespace rotbench
