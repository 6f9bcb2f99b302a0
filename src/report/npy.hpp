// NumPy .npy files (format version 1.0), so anyone can check rotbench's numbers with numpy or
// scipy: numpy.load("output.npy").
#pragma once

#include <cstddef>
#include <filesystem>
#include <functional>
#include <ostream>
#include <span>
#include <vector>

namespace rotbench {

// Writes what `write` makes to path by write_output (report/output.hpp): a file through
// path.tmp renamed over it, a device, FIFO or socket in place.
void write_file_atomically(const std::filesystem::path& path,
                           const std::function<void(std::ostream&)>& write);

// A C-order array of float32 or float64 with the given shape.
void write_npy(const std::filesystem::path& path, std::span<const float> data,
               const std::vector<std::size_t>& shape);
void write_npy(const std::filesystem::path& path, std::span<const double> data,
               const std::vector<std::size_t>& shape);

// A C-order float32 or float64 array read from a .npy file (format version 1, 2 or 3), as
// doubles. Throws Error(usage) with one line naming the file and the problem: missing, not .npy,
// another dtype, Fortran order, or shorter than its shape.
struct NpyArray {
  std::vector<std::size_t> shape;
  std::vector<double> values;
};
NpyArray read_npy(const std::filesystem::path& path);

}  // namespace rotbench
