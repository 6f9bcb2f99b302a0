#!/usr/bin/env bash
# The CI gate's detection matrix (README, "CI regression gate"; results/gate/DETECTION.md):
# TRIALS rounds (default 10) of the gate's measurements of this tree against itself, with
# nothing changed on the new side and with each injected regression. A round counts the baseline
# and every new side once (two at a time: counts do not depend on the load), then runs four timed
# processes of each, alternating the order, and judges every new side against the round's
# baseline with bench/compare.py as scripts/ci-gate.sh does. bench/gate_matrix.py then tabulates
# how often each injection was caught, by which verdict, and what else was flagged.
# Takes about 18 minutes a round on this 2-core machine.
set -euo pipefail
cd "$(dirname "$0")/.."
export XDG_RUNTIME_DIR=${XDG_RUNTIME_DIR:-/tmp}
source scripts/gate-lib.sh
trials=${1:-10}
if ! [[ $trials =~ ^[0-9]+$ ]] || [ "$trials" -lt 1 ]; then
  echo "measure-gate: TRIALS must be a positive integer, not '$trials'" >&2
  exit 2
fi
out=results/gate
bin=build/release/src/rotbench
export GATE_DIR
GATE_DIR=$(mktemp -d "${TMPDIR:-/tmp}/measure-gate-XXXXXX")
trap 'rm -rf "$GATE_DIR"' EXIT
rm -rf "$out/trials.tmp" && mkdir -p "$out/trials.tmp"

# name|what the new side is given (its affected kernel first: * for every kernel)
configs=(
  "unchanged|-|"
  "kernel-2pct|quat_fast|--slow-kernel quat_fast --slow-extra-work 0.02"
  "kernel-5pct|quat_fast|--slow-kernel quat_fast --slow-extra-work 0.05"
  "kernel-10pct|quat_fast|--slow-kernel quat_fast --slow-extra-work 0.10"
  "kernel-2x|quat_fast|--slow-kernel quat_fast --slow-extra-work 1.0"
  "frame-10pct|*|--slow-frame-every 10"
  "worse-variant|*|--workgroup-size 64 --points-per-invocation 1"
  "host-submit|*|--slow-submits 1"
  "accuracy|quat_fast|--inexact-kernel quat_fast"
)
names=() affected=() flags=()
for c in "${configs[@]}"; do
  IFS='|' read -r name kernel args <<<"$c"
  names+=("$name") affected+=("$kernel") flags+=("$args")
done

{
  echo '{"command": "bash scripts/measure-gate.sh '"$trials"'", "configs": ['
  for k in "${!names[@]}"; do
    [ "$k" -gt 0 ] && echo ","
    printf '{"name": "%s", "affected": "%s", "flags": "%s"}' "${names[$k]}" "${affected[$k]}" "${flags[$k]}"
  done
  echo ']}'
} > "$out/trials.tmp/configs.json"

for r in $(seq 1 "$trials"); do
  echo "measure-gate: round $r of $trials" >&2
  # Counts, two sides at a time.
  sides=(base "${names[@]}")
  for ((k = 0; k < ${#sides[@]}; k += 2)); do
    pids=()
    for j in $k $((k + 1)); do
      [ "$j" -ge ${#sides[@]} ] && continue
      if [ "$j" = 0 ]; then
        gate_count base "$bin" &
      else
        # shellcheck disable=SC2086  # the flags are words
        gate_count "${sides[$j]}" "$bin" ${flags[$((j - 1))]} &
      fi
      pids+=($!)
    done
    for pid in "${pids[@]}"; do wait "$pid"; done
  done
  # Timed processes, the order reversed every other time.
  for i in 1 2 3 4; do
    order=("${!sides[@]}")
    [ $((i % 2)) = 0 ] && order=($(printf '%s\n' "${order[@]}" | tac))
    for j in "${order[@]}"; do
      if [ "$j" = 0 ]; then
        gate_time base "$bin" "$i"
      else
        # shellcheck disable=SC2086
        gate_time "${sides[$j]}" "$bin" "$i" ${flags[$((j - 1))]}
      fi
    done
  done
  for name in "${names[@]}"; do
    gate_compare base "$name" 4 --json "$out/trials.tmp/r$r-$name.json" >/dev/null || true
  done
done
rm -rf "$out/trials" && mv "$out/trials.tmp" "$out/trials"
/usr/bin/python3 bench/gate_matrix.py "$out/trials" --out "$out/DETECTION.md"
