#!/usr/bin/env bash
# README command 2: set up, build, and run the whole test suite through ctest: the release
# build, then the debug preset with AddressSanitizer + UndefinedBehaviorSanitizer.
# ROTBENCH_SKIP_SANITIZERS=1 runs the release build only. Tests run one per core: most of a
# test's time is one thread (process start, validation layer, shader compiles), and none
# asserts a timing.
set -euo pipefail
cd "$(dirname "$0")/.."
# Each part says what it took, as .ci/run's stages do.
stage_by=run-tests
source scripts/stage.sh
stage setup bash scripts/setup.sh
export XDG_RUNTIME_DIR=${XDG_RUNTIME_DIR:-/tmp}
cmake --preset release >/dev/null
stage "release build" cmake --build --preset release
stage "release tests" ctest --preset release -j"$(nproc)"
if [ "${ROTBENCH_SKIP_SANITIZERS:-0}" != 1 ]; then
  cmake --preset debug >/dev/null
  stage "sanitized build" cmake --build --preset debug
  # The 20M/64M-point cases are the release run's: under ASan they only repeat it, slower;
  # valgrind (cli_count) cannot run an ASan binary. The sanitizers check host code, which each
  # build (addressing, storage) shares between its kernels: every kernel runs in the default
  # build, and copy, copy2 and quat_fast in the others. cli_readme_commands checks the README's
  # commands, one of them under valgrind.
  others='(mat2|mat3|mat4|quat_sandwich|quat_fast_precise|axis_angle|complex)_[a-z]+_'
  builds='(descriptors|subgroup_uniform|vector_descriptors|float16)'
  stage "sanitized tests" ctest --preset debug -j"$(nproc)" \
    -E "TwentyMillion|SixtyFourMillion|python_tools|cli_count|cli_readme_commands|MatchesOracleWithinBound/$others$builds"
fi
