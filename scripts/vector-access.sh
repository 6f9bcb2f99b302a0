#!/usr/bin/env bash
# How the point kernels reach their buffers, on every lavapipe of this machine: buffer device
# addresses (the default), scalar descriptors and vector descriptors (one vec4, vec3 or vec2 load
# and store per point), each a separate `rotbench run` of the copy kernels and rotations beside
# them, so every % of copy is a ratio from one process (the sweep
# scripts/sweeps/vector-access.toml). Every setting runs once per round for ROUNDS rounds (default
# 3), so that drift between processes falls on all alike. Writes
# results/archive/vector-access/*.json and results/archive/vector-access/VECTOR-ACCESS.md
# (rotbench-tools levers), then results/archive/vector-access/CODEGEN.md, the JIT code of each
# access on the lavapipes that print it (rotbench-tools codegen). Extra arguments go to every run.
set -euo pipefail
cd "$(dirname "$0")/.."
source scripts/tools.sh
source scripts/committed-tree.sh "$@"
set -- "${script_args[@]}"
out=results/archive/vector-access
rotbench_tool sweep scripts/sweeps/vector-access.toml --rotbench build/release/rotbench \
  --out "$out" ${ROUNDS:+--rounds "$ROUNDS"} -- "$@"
rotbench_tool levers "$out"/*.json --out "$out/VECTOR-ACCESS.md" \
  --title "Buffer access: device addresses, scalar descriptors, vector descriptors" \
  --command "bash scripts/vector-access.sh $*"
lavapipes=$(rotbench_tool devices build/release/rotbench --lavapipes | paste -sd,)
rotbench_tool codegen --rotbench build/release/rotbench \
  --device "$lavapipes" --kernels copy,quat_fast,copy2 \
  --layouts padded,packed --addressing device-address,descriptors,vector-descriptors \
  --storage float32 --out "$out/CODEGEN.md" --command "bash scripts/vector-access.sh $*"
