#!/usr/bin/env bash
# Cost against point count: every point kernel in its best layout on lavapipe (soa,
# results/archive/reference-llvm15/*/REPORT.md "Best variant"), beside the CPU references,
# from 2^10 to 2^26 points in powers of 4; then 2^28 points (256M) for the copy and two rotations
# without the CPU families, whose arrays would not fit in 24 GiB beside the device's (the sweep
# scripts/sweeps/scaling.toml). Writes results/archive/scaling/*.json and the report
# results/archive/scaling/<device>/REPORT.md (rotbench-tools report). Extra arguments go to both
# runs.
set -euo pipefail
cd "$(dirname "$0")/.."
source scripts/tools.sh
source scripts/committed-tree.sh "$@"
set -- "${script_args[@]}"
out=results/archive/scaling
rotbench_tool sweep scripts/sweeps/scaling.toml --rotbench build/release/rotbench --out "$out" \
  -- "$@"
rotbench_tool report "$out/sweep.json" "$out/256M.json" --out "$out" \
  --command "bash scripts/scaling.sh $*"
