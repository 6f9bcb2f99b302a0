// A point kernel declared in a file, outside rotbench's sources: a TOML table in the fields the
// built-in table uses (kernel.hpp), and a GLSL file in the built-ins' form (a `rotate_point` over
// shaders/lib/points.glsl), compiled at run time into every build the built-ins have
// (kPointBuilds) with the definitions cmake/Shaders.cmake gives them. docs/kernel-files.md.
//
//   name = "rotor3"                    a new name: no built-in's, no other file's
//   shader = "rotor3.comp"             beside the declaration, or an absolute path
//   dim = 3                            2 or 3
//   params = "quaternion"              the encoding it receives (params_encodings())
//   flops_per_point = 33               as its formula is written
//   error_bound_eps = 16.0             optional: without it the error is measured, not judged
//   formula, glsl, error_bound_why, defines   optional text, as the built-ins'
#pragma once

#include <filesystem>
#include <span>
#include <string>

#include "kernels/kernel.hpp"

namespace rotbench {

// What a run names of a declared kernel, so that a result says what ran.
struct KernelFile {
  std::string name;
  std::filesystem::path declaration;  // as given on the command line
  std::filesystem::path shader;
  std::string shader_sha256;  // of the shader file's bytes, as sha256sum prints it
  std::string spirv_sha256;   // of its first build's SPIR-V words, little-endian
};

// Reads, checks and compiles the declaration at `path`, and adds its kernel to kernels(). Any
// problem is one line, Error(usage), before any work: a missing or mistyped field, an unknown
// encoding, a clashing name, a shader that is missing or does not compile (glslang's message,
// with its file and line).
const PointKernel& load_kernel_file(const std::filesystem::path& path);

// Every declaration load_kernel_file() read, in order.
std::span<const KernelFile> kernel_files();

}  // namespace rotbench
