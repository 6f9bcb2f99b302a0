#pragma once

namespace rotbench::vk {

// The checkout's .deps/drivers.json, as the build was configured (the ROTBENCH_DRIVERS cache
// variable of CMakeLists.txt): the driver list of a program run from its build tree.
const char* checkout_drivers_file();

// The checkout's shaders/lib: the GLSL library of a program run from its build tree.
const char* checkout_glsl_dir();

}  // namespace rotbench::vk
