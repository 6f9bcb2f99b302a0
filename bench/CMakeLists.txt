# The benchmark suite on Google Benchmark and the `rotbench` program that runs it, above the
# library (src/); beside them the Python tools that read its JSON: compare.py (the CI regression
# gate), report.py (results/ reports) and the others.
add_library(rotbench_suite STATIC arguments.cpp driver_process.cpp dump.cpp gb_json.cpp
                                  instruction_count.cpp interrupt.cpp journal.cpp progress.cpp
                                  results_table.cpp run_reporter.cpp suite.cpp)
target_include_directories(rotbench_suite PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_include_directories(rotbench_suite PRIVATE ${CMAKE_BINARY_DIR}/generated)
add_dependencies(rotbench_suite rotbench_git_commit)
target_compile_definitions(rotbench_suite PRIVATE ROTBENCH_BUILD_TYPE="${CMAKE_BUILD_TYPE}")
target_link_libraries(rotbench_suite PUBLIC rotbench_core benchmark::benchmark Threads::Threads)

add_executable(rotbench main.cpp)
target_link_libraries(rotbench PRIVATE rotbench_suite CLI11::CLI11)
# At the top of the build folder: build/release/rotbench.
set_target_properties(rotbench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})

# The worst cases of shaders/lib/trig.glsl over every float of its domain (docs/trig.md).
add_executable(rotbench_trig_search trig_search.cpp)
target_link_libraries(rotbench_trig_search PRIVATE rotbench_core CLI11::CLI11 Threads::Threads)
set_target_properties(rotbench_trig_search PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})

# The worst error of each kernel's CPU reference, found by search (docs/reference.md).
add_executable(rotbench_worst_case worst_case.cpp)
target_link_libraries(rotbench_worst_case PRIVATE rotbench_core CLI11::CLI11 Threads::Threads)
set_target_properties(rotbench_worst_case PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
