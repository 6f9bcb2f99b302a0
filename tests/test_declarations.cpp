// Each kernel's declarations against its compiled shader: the sin, cos and atan2 calls that
// RecordKernel::transcendentals declares are counted in the SPIR-V the build made from the
// kernel's shader, along the call graph from its entry point; and every build declares the
// round-to-nearest its error bound takes.
#include <cstdint>
#include <map>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include <gtest/gtest.h>

#include "catalogue/catalogue.hpp"
#include "kernels/kernel.hpp"
#include "vk/rounding_mode.hpp"
#include "vk/spirv_module.hpp"

namespace rotbench {
namespace {

// SPIR-V opcodes (the SPIR-V specification, section 3.52) and GLSL.std.450 instruction numbers.
constexpr std::uint32_t kOpExtInstImport = 11, kOpExtInst = 12, kOpName = 5, kOpEntryPoint = 15,
                        kOpFunction = 54, kOpFunctionEnd = 56, kOpFunctionCall = 57;
constexpr std::uint32_t kGlslSin = 13, kGlslCos = 14, kGlslAtan = 18, kGlslAtan2 = 25;

// The calls of a sin, cos or atan2 along every path of the call graph from the entry point, each
// branch counted (the kernels' other branches call none): a call of trig.glsl's portable_sin,
// portable_cos or portable_atan2 counts one and is not entered (the atan2 of a *_builtin build
// is the driver's atan inside it), as does a GLSL.std.450 Sin, Cos, Atan or Atan2 anywhere else.
int transcendental_calls(std::span<const std::uint32_t> spirv) {
  struct Function {
    int direct = 0;                    // trig calls and extended instructions
    std::vector<std::uint32_t> calls;  // other functions called, once per call site
  };
  std::map<std::uint32_t, std::string> names;
  std::map<std::uint32_t, Function> functions;
  std::uint32_t glsl_set = 0, entry = 0, current = 0;
  std::vector<std::uint32_t> call_sites;  // (caller, callee) pairs, resolved after every name
  vk::for_each_instruction(spirv, [&](const vk::SpirvInstruction& i) {
    const std::uint32_t opcode = i.opcode;
    const std::span<const std::uint32_t> operands = i.operands;
    if (opcode == kOpName) names[operands[0]] = vk::literal_string(operands.subspan(1));
    if (opcode == kOpExtInstImport && vk::literal_string(operands.subspan(1)) == "GLSL.std.450") {
      glsl_set = operands[0];
    }
    if (opcode == kOpEntryPoint) entry = operands[1];
    if (opcode == kOpFunction) current = operands[1];
    if (opcode == kOpFunctionEnd) current = 0;
    if (opcode == kOpFunctionCall) call_sites.insert(call_sites.end(), {current, operands[2]});
    if (opcode == kOpExtInst && operands[2] == glsl_set) {
      const std::uint32_t op = operands[3];
      if (op == kGlslSin || op == kGlslCos || op == kGlslAtan || op == kGlslAtan2) {
        ++functions[current].direct;
      }
    }
  });
  const auto is_trig = [&](std::uint32_t id) {
    const std::string_view name = names[id];
    return name.starts_with("portable_sin(") || name.starts_with("portable_cos(") ||
           name.starts_with("portable_atan2(");
  };
  for (std::size_t k = 0; k < call_sites.size(); k += 2) {
    Function& caller = functions[call_sites[k]];
    if (is_trig(call_sites[k + 1])) {
      ++caller.direct;
    } else {
      caller.calls.push_back(call_sites[k + 1]);
    }
  }
  // SPIR-V forbids recursion, so the walk ends.
  const auto total = [&](auto&& self, std::uint32_t id) -> int {
    const Function& f = functions[id];
    int n = f.direct;
    for (std::uint32_t callee : f.calls) n += self(self, callee);
    return n;
  };
  return total(total, entry);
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
  for (const Kernel& k : kernels()) {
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

}  // namespace
}  // namespace rotbench
