#!/usr/bin/env bash
# The catalogue's report and the GPU math reference: on the default device (or those
# CATALOGUE_DRIVERS names), the catalogue's benchmarks and their JIT code and
# `rotbench claims` (drift, interpolation, gimbal lock, fractals), rendered as
# results/catalogue/<device>/CATALOGUE.md; then docs/reference.md from the kernel tables, these runs,
# the reference run of scripts/reference-reports.sh and the catalogue runs of
# scripts/driver-reports.sh (every kernel's error on each driver).
set -euo pipefail
cd "$(dirname "$0")/.."
source scripts/report-env.sh "$@"
set -- "${script_args[@]}"
# The catalogue, and the copy kernel its bandwidth is measured against.
catalogue="copy,$("$rotbench" kernels --names records)"
command="bash scripts/catalogue-reports.sh"
# The default device (rotbench-tools devices); CATALOGUE_DRIVERS="Mesa 22.3.6,..." measures others.
# docs/reference.md also reads every driver's catalogue run (scripts/driver-reports.sh).
default=$(rotbench_tool devices "$rotbench" --default)
IFS=, read -r -a drivers <<< "${CATALOGUE_DRIVERS:-$default}"
mkdir -p results/catalogue results/inputs
"$rotbench" kernels --json > results/inputs/kernels.json
catalogues=()
for driver in "${drivers[@]}"; do
  out="results/catalogue/${driver// /-}"
  catalogues+=("$out/catalogue.json")
  mkdir -p "$out"
  "$rotbench" claims --device "$driver" --out "$out"
  resume=()  # an interrupted run kept its finished cases in catalogue.json.partial
  [[ -e "$out/catalogue.json.partial" ]] && resume=(--resume)
  "$rotbench" run --device "$driver" --kernels "$catalogue" --layouts packed --no-cpu \
    --points 1Mi,4Mi --repetitions 5 --rooflines --json "$out/catalogue.json" "${resume[@]}"
  # The JIT code of each kernel and its compute-only build, counted by rotbench-tools codegen at one
  # element per lane, so that a function is one 8-lane step.
  jit_json=$(mktemp -u "$out/.jit-XXXXXX.json")  # beside the committed one, which it replaces
  rotbench_tool codegen --rotbench "$rotbench" --capture "$jit_json" --missing-ok -- \
    --device "$driver" --kernels "$catalogue" --layouts packed --rooflines >/dev/null
  if [[ -e $jit_json ]]; then
    mv "$jit_json" "$out/jit.json"
    jit=(--jit "$out/jit.json")
  else
    rm -f "$out/jit.json"
    jit=(--jit-missing "this build of $driver prints no JIT code under GALLIVM_DEBUG=asm \
(results/archive/levers/MESA22-JIT.md reads it from memory instead)")
  fi
  rotbench_tool catalogue-report "$out" --suite "$out/catalogue.json" \
    --kernels results/inputs/kernels.json "${jit[@]}" --command "$command"
done
rotbench_tool reference results/inputs/kernels.json "results/reference/${default// /-}.json" \
  "${catalogues[@]}" results/drivers/*-catalogue.json --out docs/reference.md \
  --claims "results/catalogue/${default// /-}/claims.json" \
  --command "bash scripts/driver-reports.sh; $command"
