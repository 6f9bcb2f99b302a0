#!/usr/bin/env bash
# The reference report: the main benchmark on the default device (the newest lavapipe, the one
# `bash scripts/run-benchmark.sh` and `rotbench run` take), every point kernel (and the example
# declared in examples/rotor3/) in every layout
# beside the CPU references at 2^16, 2^20 and 2^24 points, as results/reference/<device>.json and
# results/reference/<device>/REPORT.md (rotbench-tools report), the device spelled as rotbench-tools
# devices spells it.
# The README's headline is the drivers' (scripts/driver-reports.sh). Extra arguments go to the run.
set -euo pipefail
cd "$(dirname "$0")/.."
source scripts/report-env.sh "$@"
set -- "${script_args[@]}"
device=$(rotbench_tool devices "$rotbench" --default --paths)
mkdir -p results/reference
json="results/reference/$device.json"
resume=()  # an interrupted run kept its finished cases in $json.partial: go on with it
[[ -e "$json.partial" ]] && resume=(--resume)
# Beside the built-ins, the example of a kernel declared in a file (docs/kernel-files.md).
declared=(--kernel-file examples/rotor3/rotor3.toml)
"$rotbench" run "${declared[@]}" --kernels "$("$rotbench" kernels --names points "${declared[@]}")" \
  --points 64Ki,1Mi,16Mi --repetitions 5 --json "$json" "$@" "${resume[@]}"
# The bounds the kernel tables of this code declare (a run's own, if another, is named beside).
"$rotbench" kernels --json "${declared[@]}" > build/kernels.json
rotbench_tool report "$json" --out results/reference --kernels build/kernels.json \
  --command "bash scripts/reference-reports.sh $*"
