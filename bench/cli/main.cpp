// rotbench: `devices` lists the Vulkan devices, `kernels` the kernel tables, `claims`
// measures the lecture's claims that are not throughput, `mean` averages a set of rotations on a
// device, and `run` benchmarks kernels on a device
// beside native CPU references (Google Benchmark underneath: every --benchmark_* flag passes
// through). A run goes one way: options.hpp parses and checks its flags, plan.hpp plans its
// cases, run.hpp runs them.
#include <iostream>

#include <CLI/CLI.hpp>

#include "cli/commands.hpp"
#include "cli/mean.hpp"
#include "cli/options.hpp"
#include "cli/plan.hpp"
#include "cli/run.hpp"
#include "common/error.hpp"
#include "declared/kernel_file.hpp"
#include "rotbench_git_commit.hpp"
#include "vk/context.hpp"

namespace rotbench {
namespace {

// `rotbench claims`'s flags, bound to `f`.
CLI::App* add_claims(CLI::App& app, ClaimsFlags& f) {
  CLI::App* claims = app.add_subcommand(
      "claims",
      "measure the lecture's claims (composition drift, interpolation paths, gimbal lock) and "
      "render its fractals");
  claims->add_option("--out", f.out,
                     "folder for claims.json and the PNGs (default results/claims; one run per "
                     "folder at a time)");
  claims->add_option("--device", f.device, "device index or name/driver substring");
  claims->add_flag("--validation", f.validation, "enable the Khronos validation layer");
  claims->add_flag("--quick", f.quick, "chains to 1000 steps, small images");
  claims->add_option("--seed", f.seed);
  return claims;
}

// `rotbench kernels`'s flags.
struct KernelsFlags {
  bool json = false;
  std::string names;
  std::vector<std::string> kernel_files;
};

CLI::App* add_kernels(CLI::App& app, KernelsFlags& f) {
  CLI::App* kernels = app.add_subcommand("kernels", "list the kernel tables");
  kernels->add_flag("--json", f.json, "as JSON (what docs/reference.md is generated from)");
  kernels
      ->add_option("--names", f.names,
                   "only the names, comma-separated, of the point kernels the reports and the "
                   "gate measure (points) or of the catalogue (records)")
      ->check(CLI::IsMember({"points", "records"}))
      ->excludes(kernels->get_option("--json"));
  add_kernel_file_flag(*kernels, f.kernel_files);
  return kernels;
}

int main_impl(int argc, char** argv) {
  const std::vector<std::string> args(argv, argv + argc);
  CLI::App app{"rotbench: rotations on Vulkan compute, measured against native CPU references"};
  app.require_subcommand(1);
  app.set_version_flag("--version",
                       "rotbench " ROTBENCH_VERSION " (commit " ROTBENCH_GIT_COMMIT ")");
  bool devices_json = false;
  app.add_subcommand(
         "devices", "list the Vulkan devices of every driver rotbench can run (.deps/drivers.json)")
      ->add_flag("--json", devices_json, "as JSON");
  KernelsFlags kernels;
  add_kernels(app, kernels);
  ClaimsFlags claims;
  add_claims(app, claims);
  MeanFlags mean;
  add_mean(app, mean);
  CLI::App* run = app.add_subcommand(
      "run", "benchmark kernels on a device (Google Benchmark --benchmark_* flags pass through)");
  run->allow_extras();
  RunFlags flags;
  add_run_flags(*run, flags);
  const std::string first = argc > 1 ? argv[1] : "";
  std::string commands;
  bool known = first.empty() || first[0] == '-';
  for (const CLI::App* command : app.get_subcommands({})) {
    commands += (commands.empty() ? "" : ", ") + command->get_name();
    known = known || command->get_name() == first;
  }
  if (!known) {
    throw Error(ExitCode::usage, "unknown command '" + first + "' (" + commands + ")");
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return app.exit(e);
    std::cerr << "rotbench: " << e.what() << "\n";
    return static_cast<int>(ExitCode::usage);
  }
  if (app.got_subcommand("devices")) return devices_command(devices_json);
  if (app.got_subcommand("kernels")) {
    for (const std::string& file : kernels.kernel_files) load_kernel_file(file);
    if (!kernels.names.empty()) return kernel_names_command(kernels.names);
    return kernels.json ? kernels_json_command() : kernels_command();
  }
  if (app.got_subcommand("claims")) return claims_command(claims, args);
  if (app.got_subcommand("mean")) return mean_command(mean, args);
  return run_plan(plan_run(run_request(*run, flags, args, run->remaining())));
}

}  // namespace
}  // namespace rotbench

int main(int argc, char** argv) {
  try {
    return rotbench::main_impl(argc, argv);
  } catch (const rotbench::Error& e) {
    std::cerr << "rotbench: " << e.what() << "\n";
    return static_cast<int>(e.code());
  } catch (const vk::SystemError& e) {
    std::cerr << "rotbench: Vulkan error: " << e.what() << "\n";
    return static_cast<int>(rotbench::ExitCode::failure);
  } catch (const std::exception& e) {
    std::cerr << "rotbench: " << e.what() << "\n";
    return static_cast<int>(rotbench::ExitCode::failure);
  }
}
