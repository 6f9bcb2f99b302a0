// The defaults a run takes from its device, on hand-written device descriptions: the variant of
// each layout and the addressing of each driver (runner/kernel_run.hpp).
#include <gtest/gtest.h>

#include "runner/kernel_run.hpp"

namespace rotbench {
namespace {

vk::DeviceInfo lavapipe(const std::string& driver_info) {
  vk::DeviceInfo d;
  d.driver_name = "llvmpipe";
  d.driver_info = driver_info;
  d.scalar_block_layout = true;
  d.max_workgroup_size_x = 1024;
  return d;
}

TEST(Defaults, LlvmMajorVersionIsReadFromTheDriverInfo) {
  EXPECT_EQ(vk::llvm_major_version(lavapipe("Mesa 25.0.7-2~bpo12+1 (LLVM 15.0.6)")), 15);
  EXPECT_EQ(vk::llvm_major_version(lavapipe("Mesa 26.2.6-1 (LLVM 22.1.8)")), 22);
  EXPECT_EQ(vk::llvm_major_version(lavapipe("SwiftShader driver")), std::nullopt);
  EXPECT_EQ(vk::llvm_major_version(lavapipe("Mesa (LLVM x)")), std::nullopt);
}

TEST(Defaults, VectorDescriptorsOnlyOnLlvm15LavapipesInInterleavedFloat32) {
  const auto fp32 = StorageFormat::float32;
  for (const char* info : {"Mesa 22.3.6 (LLVM 15.0.6)", "Mesa 25.0.7-2~bpo12+1 (LLVM 15.0.6)"}) {
    SCOPED_TRACE(info);
    EXPECT_EQ(default_addressing(lavapipe(info), false, fp32), Addressing::vector_descriptors);
    EXPECT_EQ(default_addressing(lavapipe(info), true, fp32), Addressing::device_address);
    EXPECT_EQ(default_addressing(lavapipe(info), false, StorageFormat::float16),
              Addressing::device_address);
  }
  vk::DeviceInfo no_scalar_layout = lavapipe("Mesa 22.3.6 (LLVM 15.0.6)");
  no_scalar_layout.scalar_block_layout = false;
  EXPECT_EQ(default_addressing(no_scalar_layout, false, fp32), Addressing::device_address);
  EXPECT_EQ(default_addressing(lavapipe("Mesa 26.1.6-1~bpo13+1 (LLVM 19.1.7)"), false, fp32),
            Addressing::device_address);
  vk::DeviceInfo swiftshader = lavapipe("SwiftShader driver (LLVM 10.0.0)");
  swiftshader.driver_name = "SwiftShader driver";
  EXPECT_EQ(default_addressing(swiftshader, false, fp32), Addressing::device_address);
}

TEST(Defaults, GivenSettingsAreKeptAndTheRestResolved) {
  const vk::DeviceInfo d = lavapipe("Mesa 25.0.7-2~bpo12+1 (LLVM 15.0.6)");
  RunOptions given;
  given.addressing = Addressing::descriptors;
  given.variant = {64, 0};
  const RunOptions kept = resolve_defaults(given, d, false);
  EXPECT_EQ(kept.addressing, Addressing::descriptors);
  EXPECT_EQ(kept.variant.workgroup_size, 64U);
  EXPECT_EQ(kept.variant.points_per_invocation, 4U);
  const RunOptions planar = resolve_defaults(RunOptions{}, d, true);
  EXPECT_EQ(planar.addressing, Addressing::device_address);
  EXPECT_EQ(planar.variant.workgroup_size, 512U);
  EXPECT_EQ(planar.variant.points_per_invocation, 16U);
}

}  // namespace
}  // namespace rotbench
