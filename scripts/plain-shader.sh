#!/usr/bin/env bash
# rotbench's point kernels against a plain shader (shaders/kernels/plain/), on every lavapipe of
# this machine: `rotbench run --plain` times each kernel that has one (copy, quat_fast) in its own
# build and in its plain shader, in every layout, in one process; once with device addresses (the
# default build) and once with vector descriptors, so that rotbench's best build is among them (the
# sweep scripts/sweeps/plain.toml). Every setting runs once per round for ROUNDS rounds (default 3),
# so that drift between processes falls on all alike. Writes results/archive/plain/*.json and
# results/archive/plain/PLAIN.md (rotbench-tools plain-report). Extra arguments go to every run.
set -euo pipefail
cd "$(dirname "$0")/.."
source scripts/tools.sh
source scripts/committed-tree.sh "$@"
set -- "${script_args[@]}"
out=results/archive/plain
rotbench_tool sweep scripts/sweeps/plain.toml --rotbench build/release/rotbench --out "$out" \
  ${ROUNDS:+--rounds "$ROUNDS"} -- "$@"
rotbench_tool plain-report "$out"/*.json --out "$out/PLAIN.md" \
  --command "bash scripts/plain-shader.sh $*"
