// The commands other than `run`: `devices`, `kernels` and `claims`. Each returns the exit
// status.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace rotbench {

// `rotbench devices [--json]`: every device of every driver, numbered as --device takes them.
int devices_command(bool json);

// `rotbench kernels`: both tables; --json, as docs/reference.md is generated from them; --names
// points|records, the names only.
int kernels_command();
int kernels_json_command();
int kernel_names_command(const std::string& table);

// `rotbench claims`'s flags.
struct ClaimsFlags {
  std::string out = "results/claims";
  std::string device;
  bool validation = false;
  bool quick = false;
  std::uint64_t seed = 1;
};

// Composition drift, interpolation paths, gimbal lock and the fractals, written to f.out.
int claims_command(const ClaimsFlags& f, const std::vector<std::string>& argv);

}  // namespace rotbench
