#!/usr/bin/env bash
# Measures the CI gate (README "CI regression gate"): N gate runs with nothing changed (false
# alarms), then runs with a deliberate slowdown of one kernel (work done twice, 10% more work)
# and a deliberate accuracy loss in the new side. The baseline's commit is built once. Prints
# one line per run with the cases that regressed.
set -uo pipefail
cd "$(dirname "$0")/.."
n=${1:-10}
out=$(mktemp -d)
gate() {  # label, rotbench flags...
  local label=$1; shift
  GATE_DIR=$out bash scripts/ci-gate.sh "$@" > "$out/gate.txt" 2>&1
  local rc=$?
  echo "$label: exit $rc: $(tail -n 1 "$out/gate.txt") [$(grep -E '^gpu/.*(SLOWER|ACCURACY)' "$out/gate.txt" | awk '{print $1, $4}' | tr '\n' ' ')]"
}
for i in $(seq "$n"); do gate "unchanged $i"; done
gate "quat_fast twice" --slow-kernel quat_fast --slow-extra-work 1.0
gate "quat_fast +10%" --slow-kernel quat_fast --slow-extra-work 0.1
gate "mat3 +10%" --slow-kernel mat3 --slow-extra-work 0.1
gate "quat_fast inexact" --inexact-kernel quat_fast
rm -rf "$out"
