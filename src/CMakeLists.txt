# rotbench_core: the Vulkan host (vk/), the kernel table (kernels/), the math references
# (math/), accuracy (accuracy/) and the runner that ties them together (runner/).
add_library(rotbench_core STATIC
  accuracy/error_stats.cpp
  accuracy/inputs.cpp
  accuracy/record_errors.cpp
  accuracy/record_oracles.cpp
  kernels/gather_copy.cpp
  kernels/kernel.cpp
  kernels/layout.cpp
  kernels/record_kernels.cpp
  lecture/experiments.cpp
  cli/points.cpp
  report/npy.cpp
  runner/kernel_run.cpp
  runner/record_run.cpp
  runner/submission.cpp
  vk/buffer.cpp
  vk/context.cpp
  vk/pipeline.cpp
  vk/point_storage.cpp)
add_dependencies(rotbench_core rotbench_shaders)
target_include_directories(rotbench_core PUBLIC
  ${CMAKE_CURRENT_SOURCE_DIR}
  ${CMAKE_SOURCE_DIR}/shaders/lib
  ${CMAKE_BINARY_DIR}/generated)
target_compile_definitions(rotbench_core PUBLIC
  GLM_FORCE_XYZW_ONLY
  ROTBENCH_EXTRA_ICD="${ROTBENCH_EXTRA_ICD}")
target_link_libraries(rotbench_core PUBLIC Vulkan::Vulkan glm::glm nlohmann_json::nlohmann_json)

add_executable(rotbench cli/main.cpp)
target_link_libraries(rotbench PRIVATE rotbench_suite CLI11::CLI11)
