#!/usr/bin/env bash
# Issue 5's levers as benchmark variants, each a separate `rotbench run` of the copy kernel and
# quat_fast beside it (so every figure is a ratio measured in one process): workgroup size x
# points per invocation, LP_NUM_THREADS, and the two Mesa versions. Writes results/levers/*.json
# and results/levers/LEVERS.md (bench/levers.py). Extra arguments go to every run.
set -euo pipefail
cd "$(dirname "$0")/.."
export XDG_RUNTIME_DIR=${XDG_RUNTIME_DIR:-/tmp}
out=results/levers
mkdir -p "$out"
rm -f "$out"/*.json
common=(--kernels copy,quat_fast,mat3 --layouts padded,soa --points 4Mi --repetitions 5 --no-cpu)
run() {  # name, then rotbench run flags
  local name=$1
  shift
  build/release/src/rotbench run "${common[@]}" --json "$out/$name.json" "$@" >/dev/null
}
for wg in 64 128 256 512; do
  for ppi in 1 4 16; do
    run "mesa25-wg${wg}-ppi${ppi}" --device "Mesa 25.0.7" --workgroup-size "$wg" --points-per-invocation "$ppi" "$@"
  done
done
LP_NUM_THREADS=1 run "mesa25-lp1" --device "Mesa 25.0.7" "$@"
run "mesa22-wg256-ppi4" --device "Mesa 22.3.6" "$@"
/usr/bin/python3 bench/levers.py "$out"/*.json --out "$out/LEVERS.md" --command "bash scripts/levers.sh $*"
