# A project outside rotbench's build that uses only what `cmake --install` put under a prefix:
# the two lines below find the GLSL library and compile a shader against it, and the last ones
# hold a declared kernel to its bound. test_consumer.py
# configures it with CMAKE_PREFIX_PATH naming a temporary prefix.
cmake_minimum_required(VERSION 3.25)
project(rotbench_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)

find_package(rotbench 0.1 REQUIRED)
find_package(Vulkan REQUIRED)

add_executable(rotbench_consumer consumer.cpp)
target_compile_options(rotbench_consumer PRIVATE -Wall -Wextra -Wpedantic -Wconversion -Werror)
target_link_libraries(rotbench_consumer PRIVATE Vulkan::Vulkan)
# Embedded into the program: embedded/consumer.h defines spirv_consumer.
rotbench_add_shader(rotbench_consumer consumer.comp EMBED
                    OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/embedded)
# And as a file, by default in rotbench_spirv/: consumer.spv.
rotbench_add_shader(consumer_spirv consumer.comp)

# Its own point kernel, held to its declared bound by the installed rotbench (ctest), and the
# same kernel under a bound it breaks, which must fail.
enable_testing()
rotbench_add_kernel_test(consumer_rotate kernel/consumer_rotate.toml POINTS 4096)
rotbench_add_kernel_test(consumer_tight kernel/consumer_tight.toml POINTS 4096)
set_tests_properties(consumer_tight PROPERTIES WILL_FAIL TRUE)
