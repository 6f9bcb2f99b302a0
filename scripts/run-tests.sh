#!/usr/bin/env bash
# README command 2: set up, build, and run the whole test suite through ctest: the release
# build, then the debug preset with AddressSanitizer + UndefinedBehaviorSanitizer.
# ROTBENCH_SKIP_SANITIZERS=1 runs the release build only. Tests run one per core: most of a
# test's time is one thread (process start, validation layer, shader compiles), and none
# asserts a timing.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
export XDG_RUNTIME_DIR=${XDG_RUNTIME_DIR:-/tmp}
cmake --preset release >/dev/null
cmake --build --preset release
ctest --preset release -j"$(nproc)"
if [ "${ROTBENCH_SKIP_SANITIZERS:-0}" != 1 ]; then
  cmake --preset debug >/dev/null
  cmake --build --preset debug
  # The 20M/64M-point cases are the release run's: under ASan they only repeat it, slower;
  # valgrind (cli_count) cannot run an ASan binary.
  ctest --preset debug -j"$(nproc)" -E 'TwentyMillion|SixtyFourMillion|python_tools|cli_count'
fi
