// `rotbench run --dump DIR`: each device case's arrays as NumPy .npy files in a folder of its own,
// named after the case, so that anyone can check a kernel against their own tools.
#pragma once

#include <cstdint>
#include <filesystem>
#include <span>
#include <string>

#include <glm/glm.hpp>

#include "kernels/kernel.hpp"
#include "kernels/record_kernel.hpp"

namespace rotbench {

// A point kernel's case: input.npy and output.npy (n x dim float32), oracle.npy (float64: the
// transform applied in double), rotation_xyzw.npy, translation.npy and params.npy (the push
// constants, 4 x 4 float32).
void dump_point_case(const std::filesystem::path& dir, const std::string& name,
                     const PointKernel& kernel, Layout layout, std::span<const glm::vec3> points,
                     const Transform& transform, const PointParams& params,
                     std::span<const float> output);

// A record kernel's case, every array float64 (an f32 kernel's inputs and outputs are floats,
// held exactly): in0.npy, in1.npy (when it has a second input), truth.npy (when its oracle
// measures against the exact values the inputs were rounded from), output.npy (the device's),
// reference.npy (the float CPU reference: the same shaders/lib text), error.npy (each element's
// error against the float64 oracle, in the kernel's unit) and kernel.json (its declaration, the
// parameters and the Euler convention, the seed, and what each file holds).
void dump_record_case(const std::filesystem::path& dir, const std::string& name,
                      const RecordKernel& kernel, const RecordParams& params,
                      const Records& records, std::span<const double> output, std::uint64_t seed);

}  // namespace rotbench
