#!/usr/bin/env bash
# The committed reference reports: the main benchmark on both lavapipes of this machine (Mesa
# 22.3.6 from Debian 12, Mesa 25.0.7 from bookworm-backports), then one report per driver and
# their comparison under results/, and the README's headline (rotbench-readme). Extra arguments
# go to both `rotbench run`s.
set -euo pipefail
cd "$(dirname "$0")/.."
source scripts/tools.sh
source scripts/committed-tree.sh "$@"
set -- "${script_args[@]}"
export XDG_RUNTIME_DIR=${XDG_RUNTIME_DIR:-/tmp}
mkdir -p results/runs
runs=()
point_kernels=$(build/release/rotbench kernels --names points)  # all but the diagnostic builds
for driver in "Mesa 22.3.6" "Mesa 25.0.7"; do
  json="results/runs/lavapipe-${driver// /-}.json"
  resume=()  # an interrupted run kept its finished cases in $json.partial: go on with it
  [[ -e "$json.partial" ]] && resume=(--resume)
  build/release/rotbench run --device "$driver" --kernels "$point_kernels" --points 64Ki,1Mi,16Mi --repetitions 5 \
    --json "$json" "$@" "${resume[@]}"
  runs+=("$json")
done
# The bounds the kernel tables of this code declare (a run's own, if another, is named beside).
build/release/rotbench kernels --json > build/kernels.json
rotbench_tool report "${runs[@]}" --out results --kernels build/kernels.json \
  --command "bash scripts/reference-reports.sh $*"
rotbench_tool readme "${runs[@]}" --readme README.md
