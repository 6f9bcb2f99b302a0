#!/usr/bin/env bash
# rotbench's point kernels against a plain shader (shaders/kernels/plain/), on every lavapipe of
# this machine: `rotbench run --plain` times each kernel that has one (copy, quat_fast) in its
# own build and in its plain shader, in every layout, in one process; once with device
# addresses (the default build) and once with vector descriptors, so that rotbench's best
# build is among them. Every setting runs once per round for ROUNDS rounds (default 3), so that
# drift between processes falls on all alike. Writes results/plain/*.json and
# results/plain/PLAIN.md (rotbench-plain-report). Extra arguments go to every run.
set -euo pipefail
cd "$(dirname "$0")/.."
source scripts/tools.sh
source scripts/committed-tree.sh "$@"
set -- "${script_args[@]}"
export XDG_RUNTIME_DIR=${XDG_RUNTIME_DIR:-/tmp}
out=results/plain
rounds=${ROUNDS:-3}
mkdir -p "$out"
common=(--kernels copy,quat_fast --plain --points 4Mi --repetitions 3 --no-cpu)
source scripts/rounds-lib.sh
lavapipe_rounds "$out" "$rounds" "device-address vector-descriptors" "${common[@]}" "$@"
rotbench_tool plain-report "$out"/*.json --out "$out/PLAIN.md" \
  --command "bash scripts/plain-shader.sh $*"
