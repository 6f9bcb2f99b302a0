#!/usr/bin/env bash
# The levers as benchmark variants, each a separate `rotbench run` of the copy kernel and two
# rotations beside it (so every % copy is a ratio measured in one process): workgroup size x points
# per invocation, buffer device addresses vs descriptors vs subgroup-uniform addresses, float16
# storage, llvmpipe's vector width, LP_NUM_THREADS, and the two Mesa versions (small runs and their
# batching: scripts/small-runs.sh), as the sweep scripts/sweeps/levers.toml declares them
# (rotbench-tools sweep): every setting once per round, for ROUNDS rounds (default 3), so drift
# between processes on this shared machine falls on all settings alike. Writes
# results/archive/levers/*.json and results/archive/levers/LEVERS.md (rotbench-tools levers); then
# results/archive/levers/CODEGEN.md, what llvmpipe generates (rotbench-tools codegen). Extra
# arguments go to every run.
set -euo pipefail
cd "$(dirname "$0")/.."
source scripts/tools.sh
source scripts/committed-tree.sh "$@"
set -- "${script_args[@]}"
out=results/archive/levers
rotbench_tool sweep scripts/sweeps/levers.toml --rotbench build/release/rotbench --out "$out" \
  ${ROUNDS:+--rounds "$ROUNDS"} -- "$@"
rotbench_tool levers "$out"/*.json --out "$out/LEVERS.md" --command "bash scripts/levers.sh $*"
rotbench_tool codegen --rotbench build/release/rotbench --device "Mesa 25.0.7" \
  --kernels copy,mat3,quat_fast,quat_fast_precise,quat_sandwich,axis_angle,copy2,mat2,complex \
  --layouts padded,packed,soa --storage float32,float16 --out "$out/CODEGEN.md" \
  --command "bash scripts/levers.sh $*"
