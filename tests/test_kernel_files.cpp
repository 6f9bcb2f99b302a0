// Kernels declared in files (declared/kernel_file.hpp): glslang's library at run time makes the
// very SPIR-V glslangValidator made at build time, for every build of every built-in point
// kernel; a declaration of a built-in's own shader loads into a kernel with that kernel's builds;
// and a declaration's fields reach the kernel as the built-in table's would.
#include <filesystem>
#include <fstream>
#include <span>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "common/error.hpp"
#include "declared/kernel_file.hpp"
#include "kernels/glsl_compiler.hpp"
#include "kernels/kernel.hpp"
#include "kernels/spirv.hpp"
#include "vk/drivers.hpp"

namespace rotbench {
namespace {

const std::filesystem::path kShaders = std::filesystem::path(vk::glsl_dir()).parent_path();

std::vector<std::string> words_of(std::string_view text) {
  std::istringstream in{std::string(text)};
  std::vector<std::string> out;
  for (std::string w; in >> w;) out.push_back(w);
  return out;
}

bool same_words(std::span<const std::uint32_t> a, std::span<const std::uint32_t> b) {
  return std::equal(a.begin(), a.end(), b.begin(), b.end());
}

TEST(KernelFiles, RunTimeCompileMakesTheBuildsSpirvWordForWord) {
  int builds = 0;
  for (const PointKernel& k : kernels()) {
    if (k.is_declared()) continue;
    for (const PointBuild& b : kPointBuilds) {
      SCOPED_TRACE(spirv_name(k.name, b));
      GlslSource source{kShaders / "kernels" / k.shader, words_of(k.defines), {vk::glsl_dir()}};
      if (const std::string d = build_define(b); !d.empty()) source.defines.push_back(d);
      EXPECT_TRUE(same_words(compile_compute_shader(source), k.spirv(b.addressing, b.storage)));
      ++builds;
    }
  }
  EXPECT_GE(builds, 50);
}

class KernelFile : public ::testing::Test {
 protected:
  std::filesystem::path write(const std::string& name, const std::string& text) {
    const std::filesystem::path path = dir_ / name;
    std::ofstream(path) << text;
    return path;
  }
  std::filesystem::path dir_ = [] {
    auto d = std::filesystem::temp_directory_path() /
             ("rotbench-kernel-files-" +
              std::to_string(::testing::UnitTest::GetInstance()->random_seed()));
    std::filesystem::create_directories(d);
    return d;
  }();
  void TearDown() override { std::filesystem::remove_all(dir_); }
};

TEST_F(KernelFile, OfABuiltInsShaderHasThatKernelsBuilds) {
  const PointKernel& fast = *find_kernel("quat_fast");
  const PointKernel& k = load_kernel_file(
      write("mine.toml", "name = \"mine\"\nshader = \"" +
                             (kShaders / "kernels" / "quat_fast.comp").string() +
                             "\"\ndim = 3\nparams = \"quaternion\"\nflops_per_point = 30\n"));
  EXPECT_EQ(k.name, "mine");
  EXPECT_TRUE(k.is_declared());
  EXPECT_FALSE(k.has_error_bound);  // measured, not judged
  EXPECT_EQ(k.params, &encodings::quaternion);
  EXPECT_EQ(k.batch, nullptr);  // no CPU reference
  EXPECT_EQ(&ceiling_of(k), find_kernel("copy"));
  for (const PointBuild& b : kPointBuilds) {
    SCOPED_TRACE(spirv_name("mine", b));
    EXPECT_TRUE(same_words(k.spirv(b.addressing, b.storage), fast.spirv(b.addressing, b.storage)));
  }
  ASSERT_EQ(kernel_files().size(), 1U);
  EXPECT_EQ(kernel_files()[0].spirv_sha256.size(), 64U);
  // The same name again, from another file, is refused before anything is compiled.
  try {
    load_kernel_file(write("again.toml", "name = \"mine\"\n"));
    FAIL() << "a second 'mine' was accepted";
  } catch (const Error& e) {
    EXPECT_EQ(e.code(), ExitCode::usage);
    EXPECT_NE(std::string(e.what()).find("is also declared by"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace rotbench
