#!/usr/bin/env bash
# README command 1: set up, build the release preset, run the main benchmark on lavapipe (the
# newest installed), and write a fresh report under results/. Extra arguments go to `rotbench
# run` (for example --device 'Mesa 22' or --points 1Mi,16Mi).
set -euo pipefail
cd "$(dirname "$0")/.."
source scripts/tools.sh
bash scripts/setup.sh
cmake --preset release >/dev/null
cmake --build --preset release
export XDG_RUNTIME_DIR=${XDG_RUNTIME_DIR:-/tmp}
mkdir -p results/latest
cmd=(build/release/rotbench run --json results/latest/run.json "$@")
# An interrupted run kept its finished cases in run.json.partial: go on with it.
resume=()
[[ -e results/latest/run.json.partial ]] && resume=(--resume) && echo "resuming the interrupted run"
"${cmd[@]}" "${resume[@]}"
rotbench_tool report results/latest/run.json --out results/latest --command "${cmd[*]}"
echo "report: results/latest/ (REPORT.md per device and driver)"
