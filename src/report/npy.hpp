// NumPy .npy files (format version 1.0), so anyone can check rotbench's numbers with numpy or
// scipy: numpy.load("output.npy"). And the write-to-temp-then-rename that keeps an existing
// file intact when a run is interrupted.
#pragma once

#include <cstddef>
#include <filesystem>
#include <functional>
#include <ostream>
#include <span>
#include <vector>

namespace rotbench {

// Writes through `write` into path.tmp, then renames it over path; on any failure path is
// untouched and the temporary removed. Throws Error(usage) naming the path when it cannot.
void write_file_atomically(const std::filesystem::path& path,
                           const std::function<void(std::ostream&)>& write);

// A C-order array of float32 or float64 with the given shape.
void write_npy(const std::filesystem::path& path, std::span<const float> data,
               const std::vector<std::size_t>& shape);
void write_npy(const std::filesystem::path& path, std::span<const double> data,
               const std::vector<std::size_t>& shape);

}  // namespace rotbench
