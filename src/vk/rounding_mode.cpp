#include "vk/rounding_mode.hpp"

#include <algorithm>

#include "vk/spirv_module.hpp"

namespace rotbench::vk {

namespace {

// SPIR-V specification, sections 3.6, 3.31 and 3.52.
constexpr std::uint32_t kOpExtension = 10;
constexpr std::uint32_t kOpCapability = 17;
constexpr std::uint32_t kOpExecutionMode = 16;
constexpr std::uint32_t kCapabilityRoundingModeRTE = 4467;
constexpr std::uint32_t kExecutionModeRoundingModeRTE = 4462;

bool is_rte_mode(const SpirvInstruction& i) {
  return i.opcode == kOpExecutionMode && i.operands.size() == 3 &&
         i.operands[1] == kExecutionModeRoundingModeRTE;
}

bool names_float_controls(const SpirvInstruction& i) {
  return i.opcode == kOpExtension && literal_string(i.operands) == "SPV_KHR_float_controls";
}

bool supports_rte(const DeviceInfo& device, std::uint32_t width) {
  return (width == 32 && device.rounding_rte_f32) || (width == 64 && device.rounding_rte_f64);
}

}  // namespace

std::vector<std::uint32_t> declared_rte_widths(std::span<const std::uint32_t> spirv) {
  std::vector<std::uint32_t> widths;
  for_each_instruction(spirv, [&](const SpirvInstruction& i) {
    if (is_rte_mode(i)) widths.push_back(i.operands[2]);
  });
  return widths;
}

std::vector<std::uint32_t> without_unsupported_rte(std::span<const std::uint32_t> spirv,
                                                   const DeviceInfo& device) {
  const std::vector<std::uint32_t> widths = declared_rte_widths(spirv);
  const auto supported = [&](std::uint32_t w) { return supports_rte(device, w); };
  if (std::all_of(widths.begin(), widths.end(), supported)) return {};
  const bool keep_any = std::any_of(widths.begin(), widths.end(), supported);
  std::vector<std::uint32_t> out(spirv.begin(), spirv.begin() + kSpirvHeaderWords);
  for_each_instruction(spirv, [&](const SpirvInstruction& i) {
    const bool drop = (is_rte_mode(i) && !supported(i.operands[2])) ||
                      (!keep_any && i.opcode == kOpCapability && i.operands.size() == 1 &&
                       i.operands[0] == kCapabilityRoundingModeRTE) ||
                      (!keep_any && names_float_controls(i));
    if (!drop) out.insert(out.end(), i.words.begin(), i.words.end());
  });
  return out;
}

std::string rounding_mode_text(const DeviceInfo& device) {
  const bool f32 = device.rounding_rte_f32;
  const bool f64 = device.rounding_rte_f64;
  if (f32 && f64)
    return "round to nearest even (RoundingModeRTE declared for 32- and 64-bit floats)";
  const std::string drivers =
      "RoundingModeRTE left out, and each bound's correctly rounded terms may double";
  if (f32) {
    return "round to nearest even for 32-bit floats; the driver's for the f64 chains (no "
           "shaderRoundingModeRTEFloat64: " +
           drivers + ")";
  }
  if (f64) {
    return "the driver's for 32-bit floats (no shaderRoundingModeRTEFloat32: " + drivers +
           "); round to nearest even for the f64 chains";
  }
  return "the driver's (no shaderRoundingModeRTEFloat32 or ...Float64: " + drivers + ")";
}

}  // namespace rotbench::vk
