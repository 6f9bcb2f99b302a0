# The `rotbench` program, above the suite (src/suite/): its command line (cli/: parse and check
# the flags, plan the cases, run them) and what a run writes (output/: the table, the progress
# lines, the JSON and its journal); beside it the search programs (search/). The Python tools
# that read its JSON are tools/rotbench_tools/. The program is built from the folders cli/ and
# output/ (scripts/gate-lib.sh lists them).
add_library(rotbench_cli STATIC
  cli/arguments.cpp
  cli/commands.cpp
  cli/counting.cpp
  cli/device.cpp
  cli/identity.cpp
  cli/mean.cpp
  cli/options.cpp
  cli/plan.cpp
  cli/resume.cpp
  cli/run.cpp
  output/gb_json.cpp
  output/interrupt.cpp
  output/journal.cpp
  output/journal_check.cpp
  output/progress.cpp
  output/results_table.cpp
  output/run_reporter.cpp)
target_include_directories(rotbench_cli PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_include_directories(rotbench_cli PRIVATE ${CMAKE_BINARY_DIR}/generated)
add_dependencies(rotbench_cli rotbench_git_commit)
target_link_libraries(rotbench_cli PUBLIC rotbench_suite CLI11::CLI11)

add_executable(rotbench cli/main.cpp)
target_link_libraries(rotbench PRIVATE rotbench_cli)
target_include_directories(rotbench PRIVATE ${CMAKE_BINARY_DIR}/generated)  # --version
add_dependencies(rotbench rotbench_git_commit)
# At the top of the build folder: build/release/rotbench.
set_target_properties(rotbench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})

# The worst cases of shaders/lib/trig.glsl over every float of its domain (docs/trig.md).
add_executable(rotbench_trig_search search/trig_search.cpp)
target_link_libraries(rotbench_trig_search PRIVATE rotbench_core CLI11::CLI11 Threads::Threads)
set_target_properties(rotbench_trig_search PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})

# The worst error of each kernel's CPU reference, found by search (docs/reference.md).
add_executable(rotbench_worst_case search/worst_case.cpp)
target_link_libraries(rotbench_worst_case PRIVATE rotbench_core CLI11::CLI11 Threads::Threads)
set_target_properties(rotbench_worst_case PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
