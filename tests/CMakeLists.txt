find_package(GTest REQUIRED)
include(GoogleTest)

# Pure math: the lecture's identities and the CPU references against independent formulas.
add_executable(rotbench_math_tests test_declarations.cpp test_defaults.cpp test_identities.cpp test_inputs.cpp test_kernel_files.cpp
                                  test_lecture.cpp test_memory_types.cpp test_points_parsing.cpp
                                  test_rules_float.cpp)
target_link_libraries(rotbench_math_tests PRIVATE rotbench_cli GTest::gtest_main)
gtest_discover_tests(rotbench_math_tests DISCOVERY_TIMEOUT 60)

# Every kernel on lavapipe (every CPU Vulkan device present), with the validation layer on.
add_executable(rotbench_gpu_tests gpu_test_devices.cpp test_kernels_gpu.cpp test_means_gpu.cpp
                                 test_records_gpu.cpp test_worst_cases_gpu.cpp)
if(ROTBENCH_SANITIZE)
  target_compile_definitions(rotbench_gpu_tests PRIVATE ROTBENCH_SANITIZED)
endif()
target_link_libraries(rotbench_gpu_tests PRIVATE rotbench_core GTest::gtest_main)
include(DriverTests.cmake)
rotbench_in_process_lavapipes(ROTBENCH_TEST_ICDS)
# The binary sets VK_DRIVER_FILES to these unless its environment names drivers (a one-entry
# ENVIRONMENT: gtest_discover_tests splits a longer one's entries into properties).
target_compile_definitions(rotbench_gpu_tests PRIVATE
                           ROTBENCH_TEST_DRIVER_FILES="${ROTBENCH_TEST_ICDS}"
                           ROTBENCH_WORST_CASES="${CMAKE_SOURCE_DIR}/results/inputs/worst-cases.json")
gtest_discover_tests(rotbench_gpu_tests DISCOVERY_TIMEOUT 120
                     PROPERTIES ENVIRONMENT "ROTBENCH_VALIDATION=1" TIMEOUT 900)
# Each unpacked driver of .deps/drivers.json, alone, in the process it runs in.
if(NOT ROTBENCH_SANITIZE)
  rotbench_driver_tests(rotbench_gpu_tests)
endif()

# COST: a test's rough seconds on the 2-core CI machine (release build; the sanitized build
# takes 1-2x), so that `ctest -j` on a clean clone, which has no timings of its own yet, starts
# the long tests first instead of ending on them.

# The Python tools run from this checkout as `pip install .` would install them (pyproject.toml).
set(ROTBENCH_TOOLS_PATH "PYTHONPATH=${CMAKE_SOURCE_DIR}/tools")

# The real binaries on bad input: every row of docs/bad-input.md.
add_test(NAME cli_bad_input
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_bad_input.py
                 $<TARGET_FILE:rotbench> ${CMAKE_SOURCE_DIR}/docs/bad-input.md)
set_tests_properties(cli_bad_input PROPERTIES COST 40 TIMEOUT 600
                     ENVIRONMENT "XDG_RUNTIME_DIR=/tmp;${ROTBENCH_TOOLS_PATH}:${CMAKE_CURRENT_SOURCE_DIR}/python")

# kill -9 during a run leaves an existing results file intact and its finished cases in the
# journal, and --resume completes the run into the file an uninterrupted one would write.
add_test(NAME cli_interrupt
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_interrupt.py $<TARGET_FILE:rotbench>)
set_tests_properties(cli_interrupt PROPERTIES COST 25 TIMEOUT 900
                     ENVIRONMENT "XDG_RUNTIME_DIR=/tmp;${ROTBENCH_TOOLS_PATH}:${CMAKE_CURRENT_SOURCE_DIR}/python")

# --resume over edited and damaged journals: the table of docs/bad-input.md's journal rows, then
# seeded single-byte edits; none may give exit 0 with a file an uninterrupted run could not have
# written.
add_test(NAME cli_journal
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_journal.py
                 $<TARGET_FILE:rotbench> ${CMAKE_SOURCE_DIR}/docs/bad-input.md)
# Its byte edits: 1000 in the release build (60-80 s); 200 under the sanitizers, where each
# costs five times as much (200 take 80 s).
if(ROTBENCH_SANITIZE)
  set(journal_edits 200)
else()
  set(journal_edits 1000)
endif()
set_tests_properties(cli_journal PROPERTIES COST 80 TIMEOUT 900
                     ENVIRONMENT "XDG_RUNTIME_DIR=/tmp;ROTBENCH_JOURNAL_EDITS=${journal_edits};${ROTBENCH_TOOLS_PATH}:${CMAKE_CURRENT_SOURCE_DIR}/python")

# Output paths with spaces, through symlinks, on a disk that fills, in a read-only folder.
add_test(NAME cli_disk
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_disk.py $<TARGET_FILE:rotbench>)
set_tests_properties(cli_disk PROPERTIES COST 3 TIMEOUT 600 SKIP_RETURN_CODE 77
                                         ENVIRONMENT "XDG_RUNTIME_DIR=/tmp")

# Outputs where the user points them: FIFOs, device nodes, sockets, stdout, links, file modes, two
# runs at once, SIGINT and SIGTERM; as root and as nobody.
add_test(NAME cli_outputs
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_outputs.py $<TARGET_FILE:rotbench>)
set_tests_properties(cli_outputs PROPERTIES COST 50 TIMEOUT 900 ENVIRONMENT "XDG_RUNTIME_DIR=/tmp")

# `rotbench run --dump`: the dumped input, rotation, output and oracle agree with each other.
add_test(NAME cli_dump
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_dump.py $<TARGET_FILE:rotbench>)
set_tests_properties(cli_dump PROPERTIES COST 3 TIMEOUT 600 ENVIRONMENT "XDG_RUNTIME_DIR=/tmp")

# `rotbench run --kernel-file`: the example rotor measured as a built-in, and its bound judged.
add_test(NAME cli_kernel_file
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_kernel_file.py $<TARGET_FILE:rotbench>)
set_tests_properties(cli_kernel_file PROPERTIES COST 5 TIMEOUT 600 ENVIRONMENT "XDG_RUNTIME_DIR=/tmp")

# `rotbench mean`: the chordal mean within its printed bound of scipy's Rotation.mean, the Karcher
# mean within 1e-5 rad of a float64 iteration, neither moved by q -> -q, validation on.
add_test(NAME cli_mean
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_mean.py $<TARGET_FILE:rotbench>)
set_tests_properties(cli_mean PROPERTIES COST 10 TIMEOUT 600 ENVIRONMENT "XDG_RUNTIME_DIR=/tmp")

# `rotbench run --memory staged`, a discrete GPU's path, against --memory mapped, validation on.
add_test(NAME cli_memory
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_memory.py $<TARGET_FILE:rotbench>)
set_tests_properties(cli_memory PROPERTIES COST 5 TIMEOUT 600 ENVIRONMENT "XDG_RUNTIME_DIR=/tmp")

# The Python tools (tools/rotbench_tools/), by pytest as pyproject.toml configures it.
# test_fingerprint.py reads this build (ROTBENCH_BUILD) and compiles edited copies of its sources.
add_test(NAME python_tools
         COMMAND /usr/bin/python3 -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/python
         WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
set_tests_properties(python_tools PROPERTIES COST 200 TIMEOUT 600
                     ENVIRONMENT "ROTBENCH_BUILD=${CMAKE_BINARY_DIR}")

# `rotbench claims --quick` and its report: the lecture's claims in the measured numbers.
add_test(NAME cli_claims
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_claims.py $<TARGET_FILE:rotbench>)
set_tests_properties(cli_claims PROPERTIES COST 12 TIMEOUT 600
                     ENVIRONMENT "XDG_RUNTIME_DIR=/tmp;${ROTBENCH_TOOLS_PATH}")

# `rotbench run --count-instructions` under valgrind: counts that repeat and grow with the work.
add_test(NAME cli_count
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_count.py $<TARGET_FILE:rotbench>)
set_tests_properties(cli_count PROPERTIES COST 40 TIMEOUT 600 ENVIRONMENT "XDG_RUNTIME_DIR=/tmp")

# rotbench as a dependency: this build installed into a temporary prefix, and tests/consumer/, a
# project outside this build, configured against that prefix, built and run on lavapipe with the
# validation layer on, its results held to the bounds the installed docs state.
add_test(NAME install_consumer
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/consumer/test_consumer.py
                 ${CMAKE_BINARY_DIR} ${PROJECT_VERSION} ${CMAKE_GENERATOR} ${ROTBENCH_DRIVERS})
set_tests_properties(install_consumer PROPERTIES COST 25 TIMEOUT 600
                                                 ENVIRONMENT "XDG_RUNTIME_DIR=/tmp")

# Every command of the README's "Using it" block does what its comment says (at 1Ki points).
add_test(NAME cli_readme_commands
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_readme_commands.py
                 $<TARGET_FILE:rotbench> ${CMAKE_SOURCE_DIR}/README.md)
set_tests_properties(cli_readme_commands PROPERTIES COST 85 TIMEOUT 900 ENVIRONMENT "XDG_RUNTIME_DIR=/tmp")

# The sanitized build only: no leak reported with the validation layer and every driver loaded,
# and a leak of rotbench's own code reported under the same suppressions (src/sanitizer/).
if(ROTBENCH_SANITIZE)
  add_test(NAME sanitizer_leaks
           COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_sanitizers.py $<TARGET_FILE:rotbench>)
  set_tests_properties(sanitizer_leaks PROPERTIES COST 15 TIMEOUT 600 ENVIRONMENT "XDG_RUNTIME_DIR=/tmp")
endif()

# The prepared run for a discrete GPU (scripts/gpu-run.sh, docs/gpu.md): its folder gathered from
# this build, then its runner on lavapipe at small sizes, every JSON it writes checked. The
# release build's: the folder carries a stripped release binary.
if(NOT ROTBENCH_SANITIZE)
  add_test(NAME gpu_run_local COMMAND bash ${CMAKE_SOURCE_DIR}/scripts/gpu-run.sh test)
  set_tests_properties(gpu_run_local PROPERTIES COST 45 TIMEOUT 600 ENVIRONMENT
    "XDG_RUNTIME_DIR=/tmp;GPU_DIR=${CMAKE_BINARY_DIR}/gpu-run;ROTBENCH_BINARY=$<TARGET_FILE:rotbench>")
endif()

# `rotbench devices --json` marks the device a run without --device takes, as scripts read it.
add_test(NAME cli_devices
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_devices.py $<TARGET_FILE:rotbench>)
set_tests_properties(cli_devices PROPERTIES COST 2 TIMEOUT 300
                     ENVIRONMENT "XDG_RUNTIME_DIR=/tmp;${ROTBENCH_TOOLS_PATH}")
