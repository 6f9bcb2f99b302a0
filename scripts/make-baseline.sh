#!/usr/bin/env bash
# The CI gate's baseline, results/baseline/quick.json: the gate's own quick suite (scripts/ci-gate.sh)
# run in RUNS separate processes (default 3), merged by bench/merge_runs.py so that the baseline's
# medians sit in the middle of the drift between processes rather than at one process's edge.
set -euo pipefail
cd "$(dirname "$0")/.."
export XDG_RUNTIME_DIR=${XDG_RUNTIME_DIR:-/tmp}
runs=${RUNS:-3}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
files=()
for i in $(seq 1 "$runs"); do
  ROTBENCH_GATE_RUN_ONLY=1 ROTBENCH_GATE_OUT="$tmp/run$i.json" bash scripts/ci-gate.sh
  files+=("$tmp/run$i.json")
done
/usr/bin/python3 bench/merge_runs.py "${files[@]}" --out results/baseline/quick.json
