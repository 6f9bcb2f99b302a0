# The benchmark suite on Google Benchmark, used by `rotbench run`, plus the Python tools that
# read its JSON: compare.py (the CI regression gate) and report.py (results/ reports).
add_library(rotbench_suite STATIC instruction_count.cpp suite.cpp table_reporter.cpp)
target_include_directories(rotbench_suite PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_include_directories(rotbench_suite PRIVATE ${CMAKE_BINARY_DIR}/generated)
add_dependencies(rotbench_suite rotbench_git_commit)
target_compile_definitions(rotbench_suite PRIVATE ROTBENCH_BUILD_TYPE="${CMAKE_BUILD_TYPE}")
target_link_libraries(rotbench_suite PUBLIC rotbench_core benchmark::benchmark Threads::Threads)
