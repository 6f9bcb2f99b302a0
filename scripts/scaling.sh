#!/usr/bin/env bash
# Cost against point count, issue 5's goal 4: every point kernel in its best layout on lavapipe
# (soa, results/llvmpipe-*/REPORT.md "Best variant"), beside the CPU references, from 2^10 to
# 2^26 points in powers of 4; then 2^28 points (256M) for the copy and two rotations without the
# CPU families, whose arrays would not fit in 24 GiB beside the device's. Writes
# results/scaling/*.json and the report results/scaling/<device>/REPORT.md (rotbench-report).
# Extra arguments go to both runs.
set -euo pipefail
cd "$(dirname "$0")/.."
source scripts/tools.sh
source scripts/committed-tree.sh "$@"
set -- "${script_args[@]}"
export XDG_RUNTIME_DIR=${XDG_RUNTIME_DIR:-/tmp}
out=results/scaling
mkdir -p "$out"
bin=build/release/rotbench
point_kernels=$(build/release/rotbench kernels --names points)  # all but the diagnostic builds
$bin run --device "Mesa 25.0.7" --kernels "$point_kernels" --layouts soa \
  --points 2^10,2^12,2^14,2^16,2^18,2^20,2^22,2^24,2^26 --repetitions 5 --json "$out/sweep.json" "$@"
$bin run --device "Mesa 25.0.7" --kernels copy,mat3,quat_fast --layouts soa --points 2^28 \
  --repetitions 3 --no-cpu --json "$out/256M.json" "$@"
rotbench_tool report "$out/sweep.json" "$out/256M.json" --out "$out" \
  --command "bash scripts/scaling.sh $*"
