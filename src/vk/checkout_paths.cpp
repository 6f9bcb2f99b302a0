#include "vk/checkout_paths.hpp"

// The one place where the path of the checkout a build was made from enters the program's code.
// It is an object of its own, compiled with ROTBENCH_DRIVERS and ROTBENCH_GLSL alone, so that the
// code of everything else is the same in every checkout whatever its path's length (a string
// constant's length is compiled into the code that uses it); `rotbench-tools fingerprint` leaves
// this object out.
namespace rotbench::vk {

const char* checkout_drivers_file() { return ROTBENCH_DRIVERS; }

const char* checkout_glsl_dir() { return ROTBENCH_GLSL; }

}  // namespace rotbench::vk
