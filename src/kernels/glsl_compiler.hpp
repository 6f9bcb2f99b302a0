// GLSL compiled to SPIR-V at run time with glslang's library, exactly as the build compiles the
// built-in kernels with glslangValidator (cmake/rotbenchShader.cmake): compute stage, Vulkan 1.2
// client, SPIR-V 1.5, each definition a `#define` of the preamble, "" includes searched beside
// the including file and then in the include folders. The same glslang gives the same words.
#pragma once

#include <cstdint>
#include <filesystem>
#include <span>
#include <string>
#include <vector>

namespace rotbench {

struct GlslSource {
  std::filesystem::path file;
  std::vector<std::string> defines;  // NAME or NAME=VALUE, as glslangValidator's -D
  std::vector<std::filesystem::path> include_dirs;
};

// The SPIR-V of `source`, or Error(usage) with glslang's first error as one line, naming the file
// and line where it is ("FILE:LINE: 'rotate_point' : no matching overloaded function found").
std::vector<std::uint32_t> compile_compute_shader(const GlslSource& source);

}  // namespace rotbench
