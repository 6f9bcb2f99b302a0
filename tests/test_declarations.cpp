// Each kernel's declarations against its compiled shader: the sin, cos and atan2 calls that
// RecordKernel::transcendentals declares are counted in the SPIR-V the build made from the
// kernel's shader, along the call graph from its entry point; and every build declares the
// round-to-nearest its error bound takes.
#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include <gtest/gtest.h>

#include "catalogue/catalogue.hpp"
#include "catalogue/records.hpp"
#include "kernels/kernel.hpp"
#include "kernels/shader_ops.hpp"
#include "vk/rounding_mode.hpp"
#include "vk/spirv_module.hpp"

namespace rotbench {
namespace {

int transcendental_calls(std::span<const std::uint32_t> spirv) {
  return shader_ops(spirv).trig_calls;
}

TEST(Declarations, TranscendentalCallsAreThoseOfTheCompiledShader) {
  for (const RecordKernel& k : record_kernels()) {
    SCOPED_TRACE(std::string(k.name));
    EXPECT_EQ(transcendental_calls(k.spirv()), k.transcendentals);
    // The compute-only build (the roofline's arithmetic bound) does the same arithmetic.
    EXPECT_EQ(transcendental_calls(k.compute_only_spirv()), k.transcendentals);
  }
}

// The counter finds calls where they are: a known kernel of each kind, by hand.
TEST(Declarations, CountsTheTrigCallsOfHandCountedKernels) {
  const auto calls = [](std::string_view name) {
    for (const RecordKernel& k : record_kernels()) {
      if (k.name == name) return transcendental_calls(k.spirv());
    }
    ADD_FAILURE() << "no kernel " << name;
    return -1;
  };
  EXPECT_EQ(calls("quat_to_mat3"), 0);  // 1 - 2(y^2 + z^2), 2(xy - wz), ...
  EXPECT_EQ(calls("so2_exp"), 2);       // (cos t, sin t)
  EXPECT_EQ(calls("so2_log"), 1);       // atan2(y, x)
  EXPECT_EQ(calls("so2_log_builtin"), 1);
  EXPECT_EQ(calls("euler_to_quat"), 6);  // cos and sin of each half angle
}

// The bounds take round to nearest (u per correctly rounded operation), so every build of every
// kernel declares RoundingModeRTE for the width of its arithmetic (shaders/lib/rounding.glsl).
TEST(Declarations, EveryBuildDeclaresRoundToNearestForItsWidth) {
  using Widths = std::vector<std::uint32_t>;
  for (const PointKernel& k : kernels()) {
    for (const PointBuild& b : kPointBuilds) {
      SCOPED_TRACE(std::string(k.name) + " " + std::string(to_string(b.addressing)));
      EXPECT_EQ(vk::declared_rte_widths(k.spirv(b.addressing, b.storage)), Widths{32});
    }
  }
  for (const RecordKernel& k : record_kernels()) {
    SCOPED_TRACE(std::string(k.name));
    const Widths width{k.precision == Precision::f64 ? 64U : 32U};
    EXPECT_EQ(vk::declared_rte_widths(k.spirv()), width);
    EXPECT_EQ(vk::declared_rte_widths(k.compute_only_spirv()), width);
  }
}

// A device without the rounding mode gets the module without its declaration and with nothing
// else changed; one with it gets the module as it is.
TEST(Declarations, RoundingModeIsLeftOutOnlyWhereUnsupported) {
  const std::span<const std::uint32_t> spirv =
      find_kernel("quat_fast")->spirv(Addressing::device_address, StorageFormat::float32);
  vk::DeviceInfo with, without;
  with.rounding_rte_f32 = true;
  EXPECT_TRUE(vk::without_unsupported_rte(spirv, with).empty());
  const std::vector<std::uint32_t> stripped = vk::without_unsupported_rte(spirv, without);
  ASSERT_FALSE(stripped.empty());
  EXPECT_TRUE(vk::declared_rte_widths(stripped).empty());
  // Removed: the execution mode (4 words), the capability (2) and the extension's OpExtension
  // ("SPV_KHR_float_controls": 1 + 6 words).
  EXPECT_EQ(spirv.size() - stripped.size(), 4U + 2U + 7U);
  std::size_t other_instructions = 0, kept_instructions = 0;
  vk::for_each_instruction(spirv, [&](const vk::SpirvInstruction&) { ++other_instructions; });
  vk::for_each_instruction(stripped, [&](const vk::SpirvInstruction&) { ++kept_instructions; });
  EXPECT_EQ(other_instructions - kept_instructions, 3U);
}

// A catalogue kernel whose shader divides, takes a square root, an inversesqrt, a length or a
// normalize has its reference on the worst conformant driver too (RecordKernel::rules_reference),
// so that the worst-case search reaches the room the precision rules leave those operations. The
// chains' are in the renormalization their default parameters never run; a *_builtin build has
// no search.
TEST(Declarations, EveryLooselyBoundedOperationHasTheWorstConformantDriversReference) {
  for (const RecordKernel& k : record_kernels()) {
    if (k.group == "chain" || !k.variant_of.empty()) continue;
    SCOPED_TRACE(std::string(k.name));
    const ShaderOps ops = shader_ops(k.spirv());
    const int loose =
        ops.divisions + ops.square_roots + ops.inverse_sqrts + ops.lengths + ops.normalizes;
    if (loose > 0) {
      EXPECT_NE(k.rules_reference, nullptr);
    }
  }
}

// A run's context names the rounding of each width apart: a device may honour RoundingModeRTE for
// 32-bit floats and not for the f64 chains' 64-bit ones, or the other way round.
TEST(Declarations, RoundingModeTextNamesEachWidth) {
  vk::DeviceInfo both, f32_only, f64_only, neither;
  both.rounding_rte_f32 = both.rounding_rte_f64 = true;
  f32_only.rounding_rte_f32 = true;
  f64_only.rounding_rte_f64 = true;
  const auto mentions = [](const vk::DeviceInfo& d, std::string_view part) {
    return vk::rounding_mode_text(d).find(part) != std::string::npos;
  };
  EXPECT_TRUE(mentions(both, "32- and 64-bit"));
  EXPECT_FALSE(mentions(both, "driver's"));
  EXPECT_TRUE(mentions(f32_only, "no shaderRoundingModeRTEFloat64"));
  EXPECT_FALSE(mentions(f32_only, "no shaderRoundingModeRTEFloat32"));
  EXPECT_TRUE(mentions(f64_only, "no shaderRoundingModeRTEFloat32"));
  EXPECT_FALSE(mentions(f64_only, "no shaderRoundingModeRTEFloat64"));
  EXPECT_TRUE(mentions(neither, "no shaderRoundingModeRTEFloat32 or ...Float64"));
  EXPECT_FALSE(mentions(neither, "round to nearest"));
}

// Each derivation accounts for the operations its shader has that the precision rules do not
// round correctly: division, square root, inversesqrt, length and normalize by the rules' own
// figures (records.hpp: ROTBENCH_SQRT_DIV_ACCURACY), trig.glsl's calls by theirs, and a driver's
// atan by its 4096 ulp. The chains are left out: their division and length are in the
// renormalization, which their default parameters (every = 0) never run.
TEST(Declarations, EveryDerivationAccountsForItsShadersInexactOperations) {
  for (const RecordKernel& k : record_kernels()) {
    if (k.group == "chain") continue;
    SCOPED_TRACE(std::string(k.name));
    const ShaderOps ops = shader_ops(k.spirv());
    const std::string_view why = k.error_bound_why;
    if (ops.divisions + ops.square_roots + ops.inverse_sqrts + ops.lengths + ops.normalizes > 0) {
      EXPECT_NE(why.find(ROTBENCH_SQRT_DIV_ACCURACY), std::string_view::npos);
    }
    if (ops.builtin_trig > 0) {
      EXPECT_NE(why.find("4096 ulp"), std::string_view::npos);
    } else if (ops.trig_calls > 0) {
      EXPECT_NE(why.find("trig.glsl, on any conformant driver"), std::string_view::npos);
    }
  }
  // The point kernels' parameters are made on the host: their shaders round correctly only.
  for (const PointKernel& k : kernels()) {
    SCOPED_TRACE(std::string(k.name));
    const ShaderOps ops = shader_ops(k.spirv(Addressing::device_address, StorageFormat::float32));
    EXPECT_EQ(precision_rules(ops).size(), 2U);
  }
}

// The counter finds each operation where it is: kernels of each kind, by hand.
TEST(Declarations, CountsTheInexactOperationsOfHandCountedKernels) {
  const auto ops = [](std::string_view name) {
    return shader_ops(find_record_kernel(name)->spirv());
  };
  EXPECT_EQ(ops("quat_to_mat3").divisions, 0);  // products and sums only
  EXPECT_EQ(ops("nlerp").normalizes, 1);        // normalize(q0 (1 - t) + q1 t)
  EXPECT_EQ(ops("so3_exp").square_roots, 1);    // t = sqrt(w.w)
  EXPECT_EQ(ops("so2_log").divisions, 0);       // atan2 alone: its divisions are trig.glsl's
  EXPECT_EQ(ops("so2_log").builtin_trig, 0);
  EXPECT_EQ(ops("so2_log_builtin").builtin_trig, 1);
  EXPECT_TRUE(
      shader_ops(
          find_kernel("quat_fast")->spirv(Addressing::device_address, StorageFormat::float32))
          .contraction_allowed);
  EXPECT_FALSE(shader_ops(find_kernel("quat_fast_precise")
                              ->spirv(Addressing::device_address, StorageFormat::float32))
                   .contraction_allowed);
}

}  // namespace
}  // namespace rotbench
