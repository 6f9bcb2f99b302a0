// Reading a SPIR-V module's instructions (the SPIR-V specification, section 2.3): after the
// 5-word header, each instruction's first word holds its word count in the high 16 bits and its
// opcode in the low 16, its operands follow.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <string>

namespace rotbench::vk {

struct SpirvInstruction {
  std::uint32_t opcode;
  std::span<const std::uint32_t> operands;
  std::span<const std::uint32_t> words;  // the instruction as it is, its first word included
};

constexpr std::size_t kSpirvHeaderWords = 5;

// Calls f with each instruction of the module in order; stops at a malformed word count.
template <typename F>
void for_each_instruction(std::span<const std::uint32_t> spirv, F&& f) {
  for (std::size_t at = kSpirvHeaderWords; at < spirv.size();) {
    const std::uint32_t count = spirv[at] >> 16;
    if (count == 0 || at + count > spirv.size()) return;
    const std::span<const std::uint32_t> words = spirv.subspan(at, count);
    f(SpirvInstruction{spirv[at] & 0xffffu, words.subspan(1), words});
    at += count;
  }
}

// A literal string operand: UTF-8 bytes, nul-terminated, packed little end first into words.
inline std::string literal_string(std::span<const std::uint32_t> words) {
  std::string s;
  for (std::uint32_t w : words) {
    for (int byte = 0; byte < 4; ++byte) {
      const char c = static_cast<char>((w >> (8 * byte)) & 0xffu);
      if (c == '\0') return s;
      s += c;
    }
  }
  return s;
}

}  // namespace rotbench::vk
