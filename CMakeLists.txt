cmake_minimum_required(VERSION 3.25)
project(rotbench VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

option(ROTBENCH_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(ROTBENCH_BUILD_TESTS "Build the GoogleTest suite" ON)

find_package(Vulkan REQUIRED)
find_package(glm REQUIRED)
find_package(benchmark REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(Threads REQUIRED)

add_compile_options(-Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion)
# The float CPU references are the formulas as written: no a*b + c contracted into an FMA (GCC
# contracts by default in C++), whatever vector ISA a function is compiled for.
add_compile_options(-ffp-contract=off)
if(ROTBENCH_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=address,undefined)
endif()

# The second lavapipe (Mesa from bookworm-backports), unpacked by scripts/setup.sh. Its ICD file
# is added to the loader's driver list at start-up when present (src/vk/context.cpp).
set(ROTBENCH_EXTRA_ICD "${CMAKE_SOURCE_DIR}/.deps/mesa-25.0.7/icd.json" CACHE FILEPATH
    "Vulkan ICD manifest added beside the system drivers when it exists")

include(cmake/Shaders.cmake)
rotbench_point_shader(NAME copy SOURCE copy.comp DEFINES POINT_DIM=3)
rotbench_point_shader(NAME copy2 SOURCE copy.comp DEFINES POINT_DIM=2)
foreach(kernel mat3 quat_sandwich quat_fast axis_angle mat2 complex)
  rotbench_point_shader(NAME ${kernel} SOURCE ${kernel}.comp)
endforeach()
# GLSL `precise` on the quaternion formula: exact arithmetic, which the driver's compiler may not
# reassociate or fuse, to measure what its rewriting of the default build does.
rotbench_point_shader(NAME quat_fast_precise SOURCE quat_fast.comp DEFINES ROTBENCH_PRECISE)
rotbench_point_shader_umbrella()
# The lecture catalogue (src/kernels/record_kernels.cpp); the chains also in double.
foreach(kernel pp_mat3 pp_quat pp_axis_angle pp_euler pp_complex pp_mat2
               quat_to_mat3 mat3_to_quat euler_to_mat3 euler_to_quat mat3_to_euler
               axis_angle_to_quat quat_to_axis_angle so3_exp so3_log so2_exp so2_log
               slerp nlerp euler_lerp mat3_lerp quat_chain mat3_chain complex_chain mandelbrot julia)
  rotbench_shader(NAME ${kernel} SOURCE ${kernel}.comp)
endforeach()
foreach(kernel quat_chain mat3_chain complex_chain)
  rotbench_shader(NAME ${kernel}_f64 SOURCE ${kernel}.comp DEFINES REAL_DOUBLE)
endforeach()
add_custom_target(rotbench_shaders DEPENDS ${ROTBENCH_SPIRV_HEADERS})

# The commit in every JSON context is the one built, not the one configured (cmake/GitCommit.cmake).
set(ROTBENCH_GIT_COMMIT "" CACHE STRING "commit to report when the sources have no git history")
set(ROTBENCH_GIT_COMMIT_HEADER ${CMAKE_BINARY_DIR}/generated/rotbench_git_commit.hpp)
add_custom_target(rotbench_git_commit
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${CMAKE_SOURCE_DIR} -DOUT=${ROTBENCH_GIT_COMMIT_HEADER}
          -DCOMMIT=${ROTBENCH_GIT_COMMIT} -P ${CMAKE_SOURCE_DIR}/cmake/GitCommit.cmake
  BYPRODUCTS ${ROTBENCH_GIT_COMMIT_HEADER})

add_subdirectory(src)
add_subdirectory(bench)
if(ROTBENCH_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
