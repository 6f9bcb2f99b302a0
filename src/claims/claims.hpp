// `rotbench claims`: the lecture's claims that are not throughput, measured on a device and
// written as one JSON file (`rotbench-tools catalogue-report` renders it) plus the fractal images:
// composition drift, interpolation paths and speeds, the gimbal-lock demonstration, the means of
// many rotations.
#pragma once

#include <cstdint>
#include <filesystem>

#include <nlohmann/json.hpp>

#include "vk/context.hpp"

namespace rotbench::claims {

struct Options {
  std::filesystem::path out;  // claims.json, mandelbrot.png, julia.png, quat_julia.png go here
  bool quick = false;         // chains to K = 1000 and small images (the CI and test size)
  std::uint64_t seed = 1;
};

// Each returns its section of claims.json.
nlohmann::json composition_drift(const vk::Context& context, const Options& options);
nlohmann::json interpolation_paths(const vk::Context& context, const Options& options);
nlohmann::json gimbal_lock(const vk::Context& context);
// The means of many rotations (claims/means.cpp): accuracy at each spread, and throughput.
nlohmann::json rotation_means(const vk::Context& context, const Options& options);
// Renders the fractals on the device into out/<name>.png: the two complex ones and a slice of
// the quaternion Julia set.
nlohmann::json fractal_images(const vk::Context& context, const Options& options);

// All of the above into out/claims.json (written atomically).
void run_all(const vk::Context& context, const Options& options);

}  // namespace rotbench::claims
