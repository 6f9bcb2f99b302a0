#!/usr/bin/env bash
# Issue 5's levers as benchmark variants, each a separate `rotbench run` of the copy kernel and
# two rotations beside it (so every % copy is a ratio measured in one process): workgroup size
# x points per invocation, buffer device addresses vs descriptors vs subgroup-uniform
# addresses, float16 storage, llvmpipe's vector width, LP_NUM_THREADS, and the two Mesa
# versions (small runs and their batching: scripts/small-runs.sh). Every setting runs once per
# round, for ROUNDS rounds (default 3), so drift between processes on this shared machine falls
# on all settings alike. Writes results/levers/*.json and results/levers/LEVERS.md
# (rotbench-levers); then results/levers/CODEGEN.md, what llvmpipe generates
# (rotbench-codegen). Extra arguments go to every run.
set -euo pipefail
cd "$(dirname "$0")/.."
source scripts/tools.sh
source scripts/committed-tree.sh "$@"
set -- "${script_args[@]}"
export XDG_RUNTIME_DIR=${XDG_RUNTIME_DIR:-/tmp}
out=results/levers
rounds=${ROUNDS:-3}
mkdir -p "$out"
tmp=$(mktemp -d "$out/.levers-XXXXXX")
trap 'rm -rf "$tmp"' EXIT
common=(--kernels copy,quat_fast,mat3 --layouts padded,soa --points 4Mi --repetitions 5 --no-cpu)
wg256=(--workgroup-size 256 --points-per-invocation 4)
run() {  # name, then rotbench run flags
  local name=$1
  shift
  build/release/rotbench run "${common[@]}" --json "$tmp/$name-r$round.json" "$@" >/dev/null
}
for round in $(seq 1 "$rounds"); do
  for wg in 64 256 512; do
    for ppi in 1 4 16; do
      run "mesa25-wg${wg}-ppi${ppi}" --device "Mesa 25.0.7" --workgroup-size "$wg" --points-per-invocation "$ppi" "$@"
    done
  done
  # The other levers at 256 x 4, the interleaved default, in both layouts.
  run "mesa25-descriptors" --device "Mesa 25.0.7" "${wg256[@]}" --addressing descriptors "$@"
  run "mesa25-subgroup-uniform" --device "Mesa 25.0.7" "${wg256[@]}" --addressing subgroup-uniform "$@"
  LP_NATIVE_VECTOR_WIDTH=512 run "mesa25-vector512" --device "Mesa 25.0.7" "${wg256[@]}" "$@"
  LP_NUM_THREADS=1 run "mesa25-lp1" --device "Mesa 25.0.7" "${wg256[@]}" "$@"
  run "mesa25-float16" --device "Mesa 25.0.7" "${wg256[@]}" --storage float16 "$@"
  run "mesa22-wg256-ppi4" --device "Mesa 22.3.6" "${wg256[@]}" "$@"
  run "mesa22-descriptors" --device "Mesa 22.3.6" "${wg256[@]}" --addressing descriptors "$@"
  run "mesa22-float16" --device "Mesa 22.3.6" "${wg256[@]}" --storage float16 "$@"
done
# Replace the committed runs only when every run of this sweep completed.
rm -rf "$out"/*.json
mv "$tmp"/*.json "$out"/
rotbench_tool levers "$out"/*.json --out "$out/LEVERS.md" --command "bash scripts/levers.sh $*"
rotbench_tool codegen --rotbench build/release/rotbench --device "Mesa 25.0.7" \
  --kernels copy,mat3,quat_fast,quat_fast_precise,quat_sandwich,axis_angle,copy2,mat2,complex \
  --layouts padded,packed,soa --storage float32,float16 --out "$out/CODEGEN.md" \
  --command "bash scripts/levers.sh $*"
