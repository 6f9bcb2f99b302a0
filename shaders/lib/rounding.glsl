// Round to nearest even in every correctly rounded operation (+, -, *, conversions to `real`).
// The Vulkan precision rules (appendix "Precision and Operation of SPIR-V Instructions") leave
// the rounding direction of those operations to the driver unless the entry point declares
// RoundingModeRTE (SPV_KHR_float_controls, core in Vulkan 1.2), and every error bound rotbench
// derives takes u = 2^-24 per operation, which round-to-nearest gives and round-toward-zero
// doubles. A device without shaderRoundingModeRTEFloat32 (or ...Float64 for a double build)
// runs the same SPIR-V with the declaration removed (src/vk/rounding_mode.cpp), and its runs
// say so.
#extension GL_EXT_spirv_intrinsics : require
// 4467: the capability RoundingModeRTE; 4462: the execution mode RoundingModeRTE, whose operand
// is the width of the floating-point type it applies to.
#ifdef REAL_DOUBLE
spirv_execution_mode(extensions = ["SPV_KHR_float_controls"], capabilities = [4467], 4462, 64);
#else
spirv_execution_mode(extensions = ["SPV_KHR_float_controls"], capabilities = [4467], 4462, 32);
#endif
