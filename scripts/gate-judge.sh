#!/usr/bin/env bash
# The CI gate's judge: the verdicts on two sides that scripts/ci-gate.sh measured into GATE_DIR,
# with the gate's thresholds, then the ledger's checks. The gate runs the reference's copy of this
# file (.ci/run hands over to it), so a change cannot loosen the judge it is held to: a change to
# the judge takes effect from the landing after the one that brings it (docs/ci-gate.md, "The
# judge"). What it judges, with rotbench-tools compare and rotbench-tools landings:
#   compare           every `gpu` case on counts, throughput, fraction of copy and accuracy, at
#                     --threshold 0.20 and --alpha 0.02 (raw throughput and counts at
#                     compare's own defaults);
#   check-reference   the reference's counts, measured now, against the ledger's;
#   creep             the new side's counts against the ledger's creep anchor.
# The ledger's checks run where the ledger verifies (`rotbench-tools landings reference`) and the
# timed processes exist; without them, where --counts-only, the counts and accuracy are judged.
#
# Usage: gate-judge.sh --reference COMMIT --out PREFIX [--rounds N | --counts-only]
#                      [--sides BASE NEW]
#   reads GATE_DIR/BASE-counts.json, NEW-counts.json, BASE-jit.json, NEW-jit.json and, unless
#   --counts-only, the timed processes BASE-K.json and NEW-K.json for K = 1..N (sides default
#   "base new"); writes PREFIX-verdict.json (rotbench-tools compare --json), PREFIX-compare.md and
#   PREFIX-ledger.txt. Run in the tree whose ledger is checked. Exit 0 passed, 1 failed, 2 bad
#   input.
#
# Sourced (scripts/measure-gate.sh), it defines gate_compare and gate_compare_counts only.
source "$(dirname "${BASH_SOURCE[0]}")/tools.sh"

# gate_judge BASE NEW [rotbench-tools compare arguments]: rotbench-tools compare with both sides'
# count files.
gate_judge() {
  local base=$1 new=$2
  shift 2
  rotbench_tool compare --families gpu --same-device \
    --counts "$GATE_DIR/$base-counts.json" "$GATE_DIR/$new-counts.json" \
    --jit "$GATE_DIR/$base-jit.json" "$GATE_DIR/$new-jit.json" "$@"
}

# gate_compare BASE NEW ROUNDS [rotbench-tools compare flags]: the two sides' timed processes merged
# (GATE_DIR/BASE.json, NEW.json), judged with their counts at the gate's thresholds.
gate_compare() {
  local base=$1 new=$2 rounds=$3 side
  shift 3
  for side in "$base" "$new"; do
    rotbench_tool merge-runs $(seq -f "$GATE_DIR/$side-%g.json" 1 "$rounds") \
      --out "$GATE_DIR/$side.json" >/dev/null
  done
  gate_judge "$base" "$new" --threshold 0.20 --alpha 0.02 "$@" \
    "$GATE_DIR/$base.json" "$GATE_DIR/$new.json"
}

# gate_compare_counts BASE NEW [rotbench-tools compare flags]: the two sides judged on their counts
# and accuracy alone: the count files hold each case's errors, so no timed process is needed.
gate_compare_counts() {
  gate_judge "$1" "$2" --checks counts,accuracy "${@:3}" \
    "$GATE_DIR/$1-counts.json" "$GATE_DIR/$2-counts.json"
}

[ "${BASH_SOURCE[0]}" = "$0" ] || return 0
set -euo pipefail
reference="" out="" rounds="" counts_only=0 base=base new=new
while [ $# -gt 0 ]; do
  case $1 in
    --reference) reference=${2:?gate-judge: --reference needs a commit}; shift 2 ;;
    --out) out=${2:?gate-judge: --out needs a path prefix}; shift 2 ;;
    --rounds) rounds=${2:?gate-judge: --rounds needs a number}; shift 2 ;;
    --counts-only) counts_only=1; shift ;;
    --sides) base=${2:?gate-judge: --sides needs two names} new=${3:?gate-judge: --sides needs two names}; shift 3 ;;
    *) echo "gate-judge: unknown argument '$1' (--reference, --out, --rounds, --counts-only, --sides)" >&2; exit 2 ;;
  esac
done
if [ -z "$reference" ] || [ -z "$out" ] || [ -z "${GATE_DIR:-}" ]; then
  echo "gate-judge: needs --reference COMMIT, --out PREFIX and GATE_DIR" >&2
  exit 2
fi
if [ "$counts_only" = 0 ] && ! [[ $rounds =~ ^[0-9]+$ ]]; then
  echo "gate-judge: --rounds must be a whole number (or --counts-only), not '$rounds'" >&2
  exit 2
fi

status=0
if [ "$counts_only" = 1 ]; then
  gate_compare_counts "$base" "$new" --json "$out-verdict.json" --markdown "$out-compare.md" ||
    status=$?
else
  gate_compare "$base" "$new" "$rounds" --json "$out-verdict.json" --markdown "$out-compare.md" ||
    status=$?
fi
[ "$status" -le 1 ] || exit "$status"

# Against the ledger: the reference's counts as recorded, and the creep since the anchor. A
# failure fails the gate; bad input (a broken ledger) stops it.
: >"$out-ledger.txt"
ledger_check() {
  local s=0
  rotbench_tool landings "$@" >"$out-ledger-check.txt" || s=$?
  tee -a "$out-ledger.txt" <"$out-ledger-check.txt"
  rm -f "$out-ledger-check.txt"
  [ "$s" -le 1 ] || exit "$s"
  [ "$s" = 0 ] || status=1
}
if [ "$counts_only" = 1 ]; then
  echo "gate-judge: counts and accuracy only: no ledger checks" | tee -a "$out-ledger.txt"
elif why=$(rotbench_tool landings reference 2>&1 >/dev/null); then
  ledger_check check-reference --commit "$reference" --counts "$GATE_DIR/$base-counts.json" \
    --jit "$GATE_DIR/$base-jit.json"
  ledger_check creep --counts "$GATE_DIR/$new-counts.json" --jit "$GATE_DIR/$new-jit.json"
else
  echo "gate-judge: no verified ledger of landings: no creep check ($why)" | tee -a "$out-ledger.txt"
fi
exit "$status"
