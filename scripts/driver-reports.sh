#!/usr/bin/env bash
# The Vulkan implementations side by side (results/drivers/DRIVERS.md): every point kernel on
# each CPU driver of this machine in interleaved rounds (one process per driver per round, the
# order rotated each round, so that the shared machine's drift falls on every driver alike),
# then the catalogue once per driver for its accuracy; merged per driver by
# rotbench-tools merge-runs, tabled by rotbench-tools drivers-report (DRIVERS.md) and reported per
# driver by rotbench-tools report (<driver>/REPORT.md, comparison/REPORT.md); the README's headline
# from the same runs (rotbench-tools readme). The drivers are every one rotbench lists on this
# machine (rotbench-tools devices; scripts/setup.sh installs five).
#   DRIVER_ROUNDS  processes per driver (default 4)
#   DRIVER_POINTS  the point kernels' point count (default 1Mi)
#   DRIVER_CATALOGUE_ONLY=1  runs the catalogue again and rewrites DRIVERS.md, keeping the
#                  committed point-kernel runs (results/drivers/<driver>.json) and reports
set -euo pipefail
cd "$(dirname "$0")/.."
source scripts/report-env.sh "$@"
set -- "${script_args[@]}"
rounds=${DRIVER_ROUNDS:-4}
points=${DRIVER_POINTS:-1Mi}
out=results/drivers
work=build/drivers
mkdir -p "$work" "$out"
# Every CPU driver of this machine, as rotbench lists them (scripts/setup.sh installs five).
mapfile -t present < <(rotbench_tool devices "$rotbench")
echo "driver-reports: ${present[*]}" >&2
point_kernels=$("$rotbench" kernels --names points)
catalogue="copy,$("$rotbench" kernels --names records)"
slug() { echo "${1// /-}"; }
catalogue_only=${DRIVER_CATALOGUE_ONLY:-0}
[[ $catalogue_only == 1 ]] && rounds=0
if [[ $catalogue_only != 1 ]]; then
  rotbench_tool sweep scripts/sweeps/drivers.toml --rotbench "$rotbench" --out "$work" \
    --rounds "$rounds" --set points="$points"
fi
merged=()
catalogues=()
for driver in "${present[@]}"; do
  s=$(slug "$driver")
  if [[ $catalogue_only != 1 ]]; then
    rotbench_tool merge-runs $(seq -f "$work/$s-r%g.json" 1 "$rounds") \
      --out "$out/$s.json" >/dev/null
  fi
  "$rotbench" run --device "$driver" --kernels "$catalogue" --layouts packed --no-cpu \
    --points 1Mi --repetitions 1 --json "$out/$s-catalogue.json" >/dev/null
  merged+=("$out/$s.json")
  catalogues+=("$out/$s-catalogue.json")
done
# The bounds the kernel tables of this code declare (a run's own, if another, is named beside).
"$rotbench" kernels --json > "$work/kernels.json"
rotbench_tool drivers-report "${merged[@]}" --catalogue "${catalogues[@]}" \
  --kernels "$work/kernels.json" --out "$out" --command "bash scripts/driver-reports.sh"
[[ $catalogue_only == 1 ]] && exit 0
# One report per implementation, with plots, and the lavapipes' comparison (rotbench-tools report).
rotbench_tool report "${merged[@]}" --out "$out" --kernels "$work/kernels.json" \
  --command "bash scripts/driver-reports.sh"
# The README's headline: every point kernel on every driver, at one commit.
rotbench_tool readme "${merged[@]}" --readme README.md --command "bash scripts/driver-reports.sh"
# What each lavapipe compiles: x86 instructions per 8 points of every point kernel
# (GALLIVM_DEBUG=asm; a lavapipe whose build prints none is named under the table).
lavapipes=$(rotbench_tool devices "$rotbench" --lavapipes | paste -sd,)
rotbench_tool codegen --rotbench "$rotbench" --device "$lavapipes" \
  --kernels "$point_kernels" --layouts padded,packed,soa --addressing device-address \
  --out "$out/CODEGEN.md" --command "bash scripts/driver-reports.sh"
