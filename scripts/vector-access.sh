#!/usr/bin/env bash
# How the point kernels reach their buffers, on every lavapipe of this machine: buffer device
# addresses (the default), scalar descriptors and vector descriptors (one vec4, vec3 or vec2
# load and store per point), each a separate `rotbench run` of the copy kernels and rotations
# beside them, so every % of copy is a ratio from one process. Every setting runs once per
# round for ROUNDS rounds (default 3), so that drift between processes falls on all alike.
# Writes results/vector-access/*.json and results/vector-access/VECTOR-ACCESS.md
# (rotbench-levers), then results/vector-access/CODEGEN.md, the JIT code of each access on the
# lavapipes that print it (rotbench-codegen). Extra arguments go to every run.
set -euo pipefail
cd "$(dirname "$0")/.."
source scripts/tools.sh
source scripts/committed-tree.sh "$@"
set -- "${script_args[@]}"
export XDG_RUNTIME_DIR=${XDG_RUNTIME_DIR:-/tmp}
out=results/vector-access
rounds=${ROUNDS:-3}
mkdir -p "$out"
common=(--kernels copy,quat_fast,mat3,copy2,complex --layouts padded,packed --points 4Mi
  --repetitions 3 --no-cpu)
source scripts/rounds-lib.sh
lavapipe_rounds "$out" "$rounds" "device-address descriptors vector-descriptors" "${common[@]}" "$@"
rotbench_tool levers "$out"/*.json --out "$out/VECTOR-ACCESS.md" \
  --title "Buffer access: device addresses, scalar descriptors, vector descriptors" \
  --command "bash scripts/vector-access.sh $*"
rotbench_tool codegen --rotbench build/release/rotbench \
  --device "Mesa 25.0.7,Mesa 26.1.6,Mesa 26.2.6" --kernels copy,quat_fast,copy2 \
  --layouts padded,packed --addressing device-address,descriptors,vector-descriptors \
  --storage float32 --out "$out/CODEGEN.md" --command "bash scripts/vector-access.sh $*"
