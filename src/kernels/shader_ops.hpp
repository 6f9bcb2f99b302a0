// What a kernel's compiled shader asks of the Vulkan precision rules (appendix "Precision and
// Operation of SPIR-V Instructions"): the operations of its SPIR-V along every path of the call
// graph from the entry point, each call site counted. A call of shaders/lib/trig.glsl's
// portable_sin, portable_cos or portable_atan2 counts as one trig call and is not entered: its
// own operations are in its derived bound (docs/trig.md), and in a *_builtin build it is the
// driver's atan, a built-in trig call.
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <vector>

namespace rotbench {

struct ShaderOps {
  int trig_calls = 0;     // trig.glsl's, or a GLSL sin, cos, atan or atan2 built-in
  int builtin_trig = 0;   // of those, the driver's built-ins (only 2^-11 absolute, 4096 ulp)
  int divisions = 0;      // OpFDiv: 2.5 ulp
  int square_roots = 0;   // GLSL.std.450 Sqrt: inherited from 1 / inversesqrt
  int inverse_sqrts = 0;  // InverseSqrt: 2 ulp
  int lengths = 0;        // Length: sqrt(dot(x, x))
  int normalizes = 0;     // Normalize: x inversesqrt(dot(x, x))
  bool contraction_allowed = true;  // false when the arithmetic is `precise` (NoContraction)
};

ShaderOps shader_ops(std::span<const std::uint32_t> spirv);

// The precision rules those operations rely on, one line each, the correctly rounded +, -, *
// first.
std::vector<std::string> precision_rules(const ShaderOps& ops);

}  // namespace rotbench
