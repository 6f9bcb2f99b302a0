#!/usr/bin/env bash
# Small runs on the four lavapipes of this machine: the copy kernel and quat_fast at 2^10 points
# beside their submission floor (the gpu_submit case), with llvmpipe's default threads and with
# LP_NUM_THREADS=0 (every dispatch run on the submitting thread); then small-N batching
# (--runs-per-submit 1, 4, 16, 64 at 1Ki, 16Ki and 256Ki points on Mesa 25.0.7), the sweep
# scripts/sweeps/small-runs.toml. Every setting runs once per round, for ROUNDS rounds (default 3),
# so that drift between processes falls on every setting alike. Writes
# results/archive/small-runs/FLOOR.md (rotbench-tools floor-report) and
# results/archive/small-runs/SMALL-N.md (rotbench-tools levers --e2e), replacing the committed runs
# only when every run of the sweep completed. Extra arguments go to every run.
set -euo pipefail
cd "$(dirname "$0")/.."
source scripts/tools.sh
source scripts/committed-tree.sh "$@"
set -- "${script_args[@]}"
out=results/archive/small-runs
rotbench_tool sweep scripts/sweeps/small-runs.toml --rotbench build/release/rotbench \
  --out "$out" ${ROUNDS:+--rounds "$ROUNDS"} -- "$@"
rotbench_tool floor-report "$out"/floor/*.json --out "$out/FLOOR.md" \
  --command "bash scripts/small-runs.sh $*"
rotbench_tool levers "$out"/batching/*.json --e2e --out "$out/SMALL-N.md" \
  --title "Small-N batching on lavapipe" --command "bash scripts/small-runs.sh $*"
