#!/usr/bin/env bash
# Small runs on the four lavapipes of this machine: the copy kernel and quat_fast at 2^10 points
# beside their submission floor (the gpu_submit case), with llvmpipe's default threads and with
# LP_NUM_THREADS=0 (every dispatch run on the submitting thread); then small-N batching
# (--runs-per-submit 1, 4, 16, 64 at 1Ki, 16Ki and 256Ki points on Mesa 25.0.7). Every setting
# runs once per round, for ROUNDS rounds (default 3), so that drift between processes falls on
# every setting alike. Writes results/small-runs/FLOOR.md (rotbench-floor-report) and
# results/small-runs/SMALL-N.md (rotbench-levers --e2e), replacing the committed runs only when
# every run of the sweep completed. Extra arguments go to every run.
set -euo pipefail
cd "$(dirname "$0")/.."
source scripts/tools.sh
source scripts/committed-tree.sh "$@"
set -- "${script_args[@]}"
export XDG_RUNTIME_DIR=${XDG_RUNTIME_DIR:-/tmp}
out=results/small-runs
rounds=${ROUNDS:-3}
mkdir -p "$out"
tmp=$(mktemp -d "$out/.small-runs-XXXXXX")
trap 'rm -rf "$tmp"' EXIT
mkdir -p "$tmp/floor" "$tmp/batching"
for round in $(seq 1 "$rounds"); do
  for mesa in 22.3.6 25.0.7 26.1.6 26.2.6; do
    for threads in default 0; do
      setting=()
      [ "$threads" = default ] || setting=("LP_NUM_THREADS=$threads")
      env "${setting[@]}" build/release/rotbench run --device "Mesa $mesa" \
        --kernels copy,quat_fast --layouts padded,soa --points 1Ki --repetitions 5 --no-cpu \
        --json "$tmp/floor/mesa-$mesa-threads-$threads-r$round.json" "$@" >/dev/null
    done
  done
  # K runs per submission: the minimum time is per counted run, so it is divided by K to keep
  # the wall time of every setting the same.
  for k in 1 4 16 64; do
    build/release/rotbench run --kernels copy,quat_fast --layouts soa --points 1Ki,16Ki,256Ki \
      --repetitions 5 --no-cpu --device "Mesa 25.0.7" --runs-per-submit "$k" \
      --benchmark_min_time="$(awk "BEGIN { print 0.05 / $k }")" \
      --json "$tmp/batching/mesa25-runs-per-submit-$k-r$round.json" "$@" >/dev/null
  done
done
rm -rf "$out"/floor "$out"/batching
mv "$tmp/floor" "$tmp/batching" "$out"/
rotbench_tool floor-report "$out"/floor/*.json --out "$out/FLOOR.md" \
  --command "bash scripts/small-runs.sh $*"
rotbench_tool levers "$out"/batching/*.json --e2e --out "$out/SMALL-N.md" \
  --title "Small-N batching on lavapipe" --command "bash scripts/small-runs.sh $*"
