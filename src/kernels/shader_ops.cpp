#include "kernels/shader_ops.hpp"

#include <map>
#include <string_view>

#include "vk/spirv_module.hpp"

namespace rotbench {

namespace {

// SPIR-V opcodes and decorations (the SPIR-V specification, sections 3.20 and 3.52) and
// GLSL.std.450 instruction numbers.
constexpr std::uint32_t kOpName = 5, kOpExtInstImport = 11, kOpExtInst = 12, kOpEntryPoint = 15,
                        kOpFunction = 54, kOpFunctionEnd = 56, kOpFunctionCall = 57,
                        kOpDecorate = 71, kOpFDiv = 136;
constexpr std::uint32_t kDecorationNoContraction = 42;
constexpr std::uint32_t kGlslSin = 13, kGlslCos = 14, kGlslAtan = 18, kGlslAtan2 = 25,
                        kGlslSqrt = 31, kGlslInverseSqrt = 32, kGlslLength = 66,
                        kGlslNormalize = 69;

ShaderOps& operator+=(ShaderOps& a, const ShaderOps& b) {
  a.trig_calls += b.trig_calls;
  a.builtin_trig += b.builtin_trig;
  a.divisions += b.divisions;
  a.square_roots += b.square_roots;
  a.inverse_sqrts += b.inverse_sqrts;
  a.lengths += b.lengths;
  a.normalizes += b.normalizes;
  return a;
}

bool is_portable_trig(std::string_view name) {
  return name.starts_with("portable_sin(") || name.starts_with("portable_cos(") ||
         name.starts_with("portable_atan2(");
}

}  // namespace

ShaderOps shader_ops(std::span<const std::uint32_t> spirv) {
  struct Function {
    ShaderOps direct;
    std::vector<std::uint32_t> calls;  // other functions called, once per call site
  };
  std::map<std::uint32_t, std::string> names;
  std::map<std::uint32_t, Function> functions;
  std::vector<std::pair<std::uint32_t, std::uint32_t>> call_sites;  // resolved after every name
  std::uint32_t glsl_set = 0, entry = 0, current = 0;
  bool no_contraction = false;
  vk::for_each_instruction(spirv, [&](const vk::SpirvInstruction& i) {
    const auto op = i.operands;
    switch (i.opcode) {
      case kOpName:
        names[op[0]] = vk::literal_string(op.subspan(1));
        break;
      case kOpExtInstImport:
        if (vk::literal_string(op.subspan(1)) == "GLSL.std.450") glsl_set = op[0];
        break;
      case kOpEntryPoint:
        entry = op[1];
        break;
      case kOpFunction:
        current = op[1];
        break;
      case kOpFunctionEnd:
        current = 0;
        break;
      case kOpFunctionCall:
        call_sites.emplace_back(current, op[2]);
        break;
      case kOpDecorate:
        if (op.size() >= 2 && op[1] == kDecorationNoContraction) no_contraction = true;
        break;
      case kOpFDiv:
        ++functions[current].direct.divisions;
        break;
      case kOpExtInst: {
        if (op[2] != glsl_set) break;
        ShaderOps& d = functions[current].direct;
        switch (op[3]) {
          case kGlslSin:
          case kGlslCos:
          case kGlslAtan:
          case kGlslAtan2:
            ++d.trig_calls;
            ++d.builtin_trig;
            break;
          case kGlslSqrt:
            ++d.square_roots;
            break;
          case kGlslInverseSqrt:
            ++d.inverse_sqrts;
            break;
          case kGlslLength:
            ++d.lengths;
            break;
          case kGlslNormalize:
            ++d.normalizes;
            break;
          default:
            break;
        }
        break;
      }
      default:
        break;
    }
  });
  for (const auto& [caller, callee] : call_sites) {
    if (is_portable_trig(names[callee])) {
      // A *_builtin build's portable_atan2 is the driver's atan inside it.
      ++functions[caller].direct.trig_calls;
      if (functions[callee].direct.builtin_trig > 0) ++functions[caller].direct.builtin_trig;
    } else {
      functions[caller].calls.push_back(callee);
    }
  }
  // SPIR-V forbids recursion, so the walk ends.
  const auto total = [&](auto&& self, std::uint32_t id) -> ShaderOps {
    const Function& f = functions[id];
    ShaderOps ops = f.direct;
    for (std::uint32_t callee : f.calls) ops += self(self, callee);
    return ops;
  };
  ShaderOps ops = total(total, entry);
  ops.contraction_allowed = !no_contraction;
  return ops;
}

std::vector<std::string> precision_rules(const ShaderOps& ops) {
  std::vector<std::string> rules{
      "+, -, * correctly rounded (u each, round to nearest: "
      "shaders/lib/rounding.glsl)"};
  rules.emplace_back(ops.contraction_allowed
                         ? "a * b + c may be contracted into one FMA (the bound allows both)"
                         : "no contraction (`precise`): evaluated as written");
  if (ops.divisions > 0) rules.emplace_back("x / y: 2.5 ulp");
  if (ops.square_roots > 0) rules.emplace_back("sqrt: inherited from 1 / inversesqrt");
  if (ops.inverse_sqrts > 0) rules.emplace_back("inversesqrt: 2 ulp");
  if (ops.lengths > 0) rules.emplace_back("length: inherited from sqrt(dot(x, x))");
  if (ops.normalizes > 0) rules.emplace_back("normalize: inherited from x inversesqrt(dot(x, x))");
  if (ops.trig_calls > ops.builtin_trig) {
    rules.emplace_back(
        "trig.glsl's sin, cos and atan2, bounded from the rules above (docs/trig.md)");
  }
  if (ops.builtin_trig > 0) {
    rules.emplace_back("the driver's atan: 4096 ulp (sin, cos: 2^-11 absolute)");
  }
  return rules;
}

}  // namespace rotbench
