// The rounding-mode declaration of rotbench's SPIR-V (shaders/lib/rounding.glsl) against what a
// device supports: every kernel declares RoundingModeRTE for its float width, which a device may
// only be given when it reports shaderRoundingModeRTEFloat32 (or ...Float64).
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "vk/context.hpp"

namespace rotbench::vk {

// The float widths (32, 64) whose RoundingModeRTE the SPIR-V declares.
std::vector<std::uint32_t> declared_rte_widths(std::span<const std::uint32_t> spirv);

// The SPIR-V without each RoundingModeRTE execution mode whose width the device does not support,
// and without the capability and SPV_KHR_float_controls when none is left; empty when the device
// supports every one it declares (the SPIR-V is then given as it is).
std::vector<std::uint32_t> without_unsupported_rte(std::span<const std::uint32_t> spirv,
                                                   const DeviceInfo& device);

// How the device rounds rotbench's kernels, for a run's context: round to nearest for each width
// (32-bit floats, the f64 chains' 64-bit ones) whose declaration it honours, else the driver's
// own direction.
std::string rounding_mode_text(const DeviceInfo& device);

}  // namespace rotbench::vk
