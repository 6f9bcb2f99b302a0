# rotbench_core, the library, in layers that include only downwards:
#   common/    the error type
#   math/      the GLSL library compiled as C++, the float64 oracle, Euler conventions
#   vk/        the Vulkan host (Vulkan-Hpp RAII)
#   kernels/   data layouts, the point kernel table, the record kernel type, the SPIR-V
#   accuracy/  seeded inputs and error statistics against the oracles
#   catalogue/ the catalogue: one file per group of record kernels
#   declared/  point kernels declared in files (--kernel-file), compiled at run time
#   runner/    one kernel run on a device
#   means/     the mean of many rotations: the reduction kernels, their runs, the float64 oracles
#   report/    .npy files, and where every output goes (output.hpp)
#   claims/    `rotbench claims`: the lecture's claims that are not throughput
#   sanitizer/ the sanitized build only: which leaks LeakSanitizer leaves unreported, and why
# and above it rotbench_suite (suite/): the benchmark suite on Google Benchmark.
add_library(rotbench_core STATIC
  accuracy/error_stats.cpp
  accuracy/inputs.cpp
  accuracy/record_errors.cpp
  catalogue/catalogue.cpp
  catalogue/chains.cpp
  catalogue/conversions.cpp
  catalogue/fractals.cpp
  catalogue/interpolation.cpp
  catalogue/maps.cpp
  catalogue/per_point.cpp
  catalogue/records.cpp
  declared/kernel_file.cpp
  kernels/gather_copy.cpp
  kernels/glsl_compiler.cpp
  kernels/layout.cpp
  kernels/params_encodings.cpp
  kernels/point_kernels.cpp
  kernels/shader_ops.cpp
  kernels/spirv.cpp
  means/means.cpp
  means/reduction_run.cpp
  means/reductions.cpp
  means/sets.cpp
  claims/claims.cpp
  claims/means.cpp
  report/npy.cpp
  report/output.cpp
  runner/kernel_run.cpp
  runner/record_run.cpp
  runner/submission.cpp
  vk/buffer.cpp
  vk/checkout_paths.cpp
  vk/context.cpp
  vk/device_array.cpp
  vk/driver_process.cpp
  vk/drivers.cpp
  vk/memory_types.cpp
  vk/pipeline.cpp
  vk/rounding_mode.cpp)
add_dependencies(rotbench_core rotbench_shaders)
target_include_directories(rotbench_core PUBLIC
  ${CMAKE_CURRENT_SOURCE_DIR}
  ${CMAKE_SOURCE_DIR}/shaders/lib
  ${CMAKE_BINARY_DIR}/generated)
target_compile_definitions(rotbench_core PUBLIC GLM_FORCE_XYZW_ONLY)
# The checkout's path, in vk/checkout_paths.cpp alone: see there.
set_source_files_properties(vk/checkout_paths.cpp PROPERTIES
  COMPILE_DEFINITIONS "ROTBENCH_DRIVERS=\"${ROTBENCH_DRIVERS}\";ROTBENCH_GLSL=\"${CMAKE_SOURCE_DIR}/shaders/lib\"")
target_link_libraries(rotbench_core PUBLIC Vulkan::Vulkan glm::glm nlohmann_json::nlohmann_json
                      PRIVATE glslang::glslang glslang::SPIRV
                              glslang::glslang-default-resource-limits
                              tomlplusplus::tomlplusplus OpenSSL::Crypto Eigen3::Eigen)
# The sanitized build's runtime settings (sanitizer/runtime.cpp: the modules kept loaded, the
# suppressions), in every program that links the library: nothing calls it, so the linker is told
# to take it, and to export the two names the loader and LeakSanitizer look up.
if(ROTBENCH_SANITIZE)
  # glslang is built without RTTI, so UBSan's vptr check has no type information to check its
  # classes against (undefined typeinfo for glslang::TShader at link time).
  set_source_files_properties(kernels/glsl_compiler.cpp PROPERTIES COMPILE_OPTIONS
                              -fno-sanitize=vptr)
  target_sources(rotbench_core PRIVATE sanitizer/runtime.cpp)
  target_link_options(rotbench_core INTERFACE
    "LINKER:--undefined=rotbench_sanitizer_runtime"
    "LINKER:--export-dynamic-symbol=dlclose"
    "LINKER:--export-dynamic-symbol=__lsan_default_suppressions")
endif()

# The benchmark suite on Google Benchmark (suite/): for one device, every case of the kernels
# chosen, their inputs, timing loops, instruction counts and counters, and the JSON context.
add_library(rotbench_suite STATIC
  suite/context.cpp
  suite/counters.cpp
  suite/counting.cpp
  suite/dump.cpp
  suite/injection.cpp
  suite/inputs.cpp
  suite/instruction_count.cpp
  suite/memory.cpp
  suite/point_cases.cpp
  suite/record_cases.cpp
  suite/registration.cpp
  suite/suite.cpp)
target_include_directories(rotbench_suite PRIVATE ${CMAKE_BINARY_DIR}/generated)
add_dependencies(rotbench_suite rotbench_git_commit)
target_compile_definitions(rotbench_suite PRIVATE ROTBENCH_BUILD_TYPE="${CMAKE_BUILD_TYPE}")
target_link_libraries(rotbench_suite PUBLIC rotbench_core benchmark::benchmark Threads::Threads)
