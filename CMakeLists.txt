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
# Kernel declaration files (src/declared/): TOML, their shaders compiled by glslang's library,
# their digests by OpenSSL.
find_package(glslang REQUIRED)
find_package(tomlplusplus REQUIRED)
find_package(OpenSSL REQUIRED)
# The chordal mean's 4x4 eigenproblem (src/means/means.cpp), header-only.
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(Threads REQUIRED)

add_compile_options(-Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion)
# The float CPU references are the formulas as written: no a*b + c contracted into an FMA (GCC
# contracts by default in C++), whatever vector ISA a function is compiled for.
add_compile_options(-ffp-contract=off)
if(ROTBENCH_SANITIZE)
  # At -O1, as AddressSanitizer's documentation asks "to get a reasonable performance": every
  # load and store is still checked, and the frames of a report stay whole (no frame pointer
  # omitted, no call turned into a jump).
  add_compile_options(-O1 -fno-omit-frame-pointer -fno-optimize-sibling-calls)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=all)
  add_link_options(-fsanitize=address,undefined)
endif()

# The other Vulkan implementations scripts/setup.sh unpacks, and how each runs
# (src/vk/drivers.hpp); read at run time, so a build does not depend on them.
set(ROTBENCH_DRIVERS "${CMAKE_SOURCE_DIR}/.deps/drivers.json" CACHE FILEPATH
    "the list of unpacked Vulkan drivers (scripts/drivers.py)")

# Every kernel's SPIR-V, from the kernel tables (cmake/Shaders.cmake reads their .name, .shader
# and .defines fields): the point kernels in each of their builds, the catalogue by group, the
# means' reductions.
include(cmake/Shaders.cmake)
rotbench_kernel_table(KIND point FILES ${CMAKE_SOURCE_DIR}/src/kernels/point_kernels.cpp)
file(GLOB ROTBENCH_CATALOGUE_GROUPS CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/src/catalogue/*.cpp)
rotbench_kernel_table(KIND record FILES ${ROTBENCH_CATALOGUE_GROUPS})
rotbench_kernel_table(KIND reduction FILES ${CMAKE_SOURCE_DIR}/src/means/reductions.cpp)
rotbench_spirv_registry()
add_custom_target(rotbench_shaders DEPENDS ${ROTBENCH_SPIRV_HEADERS})

# The commit in every JSON context is the one built, not the one configured (cmake/GitCommit.cmake);
# beside it the version, the project()'s above: `rotbench --version` prints both.
set(ROTBENCH_GIT_COMMIT "" CACHE STRING "commit to report when the sources have no git history")
set(ROTBENCH_GIT_COMMIT_HEADER ${CMAKE_BINARY_DIR}/generated/rotbench_git_commit.hpp)
add_custom_target(rotbench_git_commit
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${CMAKE_SOURCE_DIR} -DOUT=${ROTBENCH_GIT_COMMIT_HEADER}
          -DCOMMIT=${ROTBENCH_GIT_COMMIT} -DVERSION=${PROJECT_VERSION}
          -P ${CMAKE_SOURCE_DIR}/cmake/GitCommit.cmake
  BYPRODUCTS ${ROTBENCH_GIT_COMMIT_HEADER})

add_subdirectory(src)
add_subdirectory(bench)
# cmake --install, the CMake package rotbench::glsl, cpack -G DEB.
include(cmake/Install.cmake)
if(ROTBENCH_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
