// `rotbench mean`: the mean of a set of rotations on a device, chordal and Karcher, beside their
// float64 oracles: a user's set (.npy) or a seeded cluster.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

namespace rotbench {

struct MeanFlags {
  std::string rotations;  // Q.npy, (N, 4) rows x y z w
  std::string weights;    // W.npy, (N,)
  std::string count;      // a seeded cluster of this many rotations
  double spread_deg = 30;
  bool weighted = false;
  bool antipodal = false;
  std::uint64_t seed = 1;
  std::string method = "both";
  std::string workgroup_sum;  // empty: the default build's (means/reductions.cpp)
  std::string accumulator;
  std::string tolerance = "1e-6";
  int max_iterations = 50;
  std::string device;
  bool validation = false;
  std::string json;
};

CLI::App* add_mean(CLI::App& app, MeanFlags& f);
int mean_command(const MeanFlags& f, const std::vector<std::string>& argv);

}  // namespace rotbench
