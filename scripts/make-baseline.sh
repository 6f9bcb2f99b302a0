#!/usr/bin/env bash
# The stored baseline, results/baseline/quick.json: the quick suite of the point kernels run in
# RUNS separate processes (default 3), merged by bench/merge_runs.py so that its medians sit in
# the middle of the drift between processes. Commit it with the tree it measured:
# scripts/ci-gate.sh builds the commit that last wrote it to measure beside the new tree.
set -euo pipefail
cd "$(dirname "$0")/.."
export XDG_RUNTIME_DIR=${XDG_RUNTIME_DIR:-/tmp}
point_kernels=$(build/release/rotbench kernels --names points)  # all but the diagnostic builds
runs=${RUNS:-3}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
files=()
for i in $(seq 1 "$runs"); do
  build/release/rotbench run --quick --kernels "$point_kernels" --json "$tmp/run$i.json" >/dev/null
  files+=("$tmp/run$i.json")
done
/usr/bin/python3 bench/merge_runs.py "${files[@]}" --out results/baseline/quick.json
