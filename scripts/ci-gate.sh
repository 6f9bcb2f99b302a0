#!/usr/bin/env bash
# The CI regression gate: this tree's quick device suite against the reference, the code that
# last landed on main, both built and measured on this machine (docs/ci-gate.md).
#
# The reference is the newest landing of results/baseline/landings.json, verified in git by
# rotbench-landings (every rule in docs/ci-gate.md, "The reference"), or the commit --base names
# (a CI system's base commit: a pull request's merge-base). rotbench-compare judges every case on
# four verdicts:
#   counts      exact, from one `rotbench run --count-instructions` per side (callgrind's
#               instructions and estimated cycles per point) and the static instructions of
#               each case's native JIT code (GALLIVM_DEBUG=asm, rotbench-codegen --dump): any
#               increase above 1% fails;
#   throughput  raw points/s over GATE_ROUNDS timed processes a side, alternating (ABBA...), by
#               a U test over the process medians, the copy kernels included;
#   fraction    each case's fraction of the copy kernel in the same process, as before;
#   accuracy    any larger max error.
# Then the tree's counts against the ledger's creep anchor (any count up by more than 2% since
# then fails), and the reference's counts measured now against the ledger's (they must agree).
#
# Usage: ci-gate.sh [--base REF] [rotbench flags]
# The rotbench flags go to the new side's `rotbench run` only (the test hooks of
# scripts/measure-gate.sh).
#   GATE_ROUNDS  timed processes per side (default 4, at least 4: the U test's smallest p with
#                n a side is 1 / C(2n, n), and 3 a side gives 0.05, above its 0.02)
#   GATE_DIR     where the runs and summary.md go (default build/gate; the reference is built
#                in build/gate/reference-<commit> whatever GATE_DIR, and kept for the next gate)
#   GATE_DEVICE  the device both sides run on (default Mesa 25.0.7)
set -euo pipefail
cd "$(dirname "$0")/.."
export XDG_RUNTIME_DIR=${XDG_RUNTIME_DIR:-/tmp}
source scripts/gate-lib.sh
base_ref=""
if [ "${1:-}" = --base ]; then
  base_ref=${2:?ci-gate: --base needs a commit}
  shift 2
fi
rounds=${GATE_ROUNDS:-4}
if ! [[ $rounds =~ ^[0-9]+$ ]] || [ "$rounds" -lt 4 ]; then
  echo "ci-gate: GATE_ROUNDS must be an integer >= 4 (below it the U test can never reach p < 0.02), not '$rounds'" >&2
  exit 2
fi
export GATE_DIR=${GATE_DIR:-build/gate}
dir=$GATE_DIR
new_bin=build/release/rotbench
landings=(rotbench_tool landings)
start=$SECONDS
mkdir -p "$dir"
rm -f "$dir/summary.md"

if [ "$(git rev-parse --is-shallow-repository)" = true ] && ! git fetch -q --unshallow; then
  echo "ci-gate: a shallow clone without its history cannot build or verify the reference" >&2
  exit 2
fi
if [ -n "$base_ref" ]; then
  if ! base_commit=$(git rev-parse --verify -q "$base_ref^{commit}"); then
    echo "ci-gate: --base '$base_ref' names no commit of this clone" >&2
    exit 2
  fi
  why="reference ${base_commit:0:12}: given by --base $base_ref"
  # The ledger still holds the creep anchor, where it is verified.
  have_ledger=1
  "${landings[@]}" reference >/dev/null 2>"$dir/reference.txt" || have_ledger=0
else
  if ! base_commit=$("${landings[@]}" reference 2>"$dir/reference.txt"); then
    echo "ci-gate: $(cat "$dir/reference.txt")" >&2
    exit 2
  fi
  why=$(cat "$dir/reference.txt")
  have_ledger=1
fi
echo "ci-gate: $why" >&2
# The gate's own code is part of the tree it judges: a change to it is said, for review.
gate_code=(.ci scripts/ci-gate.sh scripts/gate-lib.sh scripts/tools.sh
           tools/rotbench_tools/{compare,landings,rotbench_json,merge_runs,codegen}.py)
edited=$(git diff --name-only "$base_commit" -- "${gate_code[@]}" | tr '\n' ' ')
if [ -n "$edited" ]; then
  why+="; this change edits the gate itself since the reference, review it: ${edited% }"
  echo "ci-gate: this change edits the gate itself since the reference, review it: ${edited% }" >&2
fi

# Build the reference's commit unless nothing its binary is built from differs from this tree.
if git diff --quiet "$base_commit" -- "${gate_program_sources[@]}"; then
  base_bin=$new_bin
else
  base_bin=$(gate_build "$base_commit")
fi
kernels=$(gate_kernels "$new_bin" "$base_bin")
gate_suite_of "$kernels"
echo "ci-gate: gating $kernels" >&2

# The exact counts do not depend on what else the machine runs: both sides count at once.
gate_count base "$base_bin" & pids=($!)
gate_count new "$new_bin" "$@" & pids+=($!)
sides=(base new)
for k in 0 1; do
  if ! wait "${pids[$k]}"; then
    echo "ci-gate: counting the ${sides[$k]} side failed:" >&2
    tail -n 3 "$dir/${sides[$k]}-counts.log" >&2
    exit 1
  fi
done
echo "ci-gate: counted both sides in $((SECONDS - start)) s" >&2

# Timed: alternate the order (ABBA...) so that a drift over the gate's minutes falls on both
# sides.
for i in $(seq 1 "$rounds"); do
  if [ $((i % 2)) = 1 ]; then
    gate_time base "$base_bin" "$i" || exit 1
    gate_time new "$new_bin" "$i" "$@" || exit 1
  else
    gate_time new "$new_bin" "$i" "$@" || exit 1
    gate_time base "$base_bin" "$i" || exit 1
  fi
done
echo "ci-gate: reference ${base_commit:0:12} against this tree, $rounds timed processes a side" \
     "and one count a side, on this machine ($((SECONDS - start)) s)"
status=0
gate_compare base new "$rounds" --json "$dir/verdict.json" --markdown "$dir/compare.md" ||
  status=$?
[ "$status" -le 1 ] || exit "$status"

# Against the ledger: the reference's counts as recorded, and the creep since the anchor.
: >"$dir/ledger-checks.txt"
# ledger_check ARGS: one check of rotbench-landings, shown and kept for the summary; a failure
# fails the gate, bad input (a broken ledger) stops it.
ledger_check() {
  local s=0
  "${landings[@]}" "$@" >"$dir/ledger-check.txt" || s=$?
  tee -a "$dir/ledger-checks.txt" <"$dir/ledger-check.txt"
  [ "$s" -le 1 ] || exit "$s"
  [ "$s" = 0 ] || status=1
}
if [ "$have_ledger" = 1 ]; then
  ledger_check check-reference --commit "$base_commit" --counts "$dir/base-counts.json" \
    --jit "$dir/base-jit.json"
  ledger_check creep --counts "$dir/new-counts.json" --jit "$dir/new-jit.json"
  "${landings[@]}" plot --counts "$dir/new-counts.json" --jit "$dir/new-jit.json" \
    --out "$dir/counts-history.png" >/dev/null
  echo "counts across the landings and this tree: $dir/counts-history.png" >>"$dir/ledger-checks.txt"
else
  echo "ci-gate: no verified ledger of landings: no creep check ($(cat "$dir/reference.txt"))" |
    tee -a "$dir/ledger-checks.txt"
fi

# The summary a reviewer reads: the verdict, what it was held to, then the table.
{
  head -n 1 "$dir/compare.md"
  echo
  echo "- $why"
  sed 's/^/- /' "$dir/ledger-checks.txt"
  echo "- gate: $([ "$status" = 0 ] && echo passed || echo FAILED)"
  tail -n +2 "$dir/compare.md"
} >"$dir/summary.md"
if [ -n "${GITHUB_STEP_SUMMARY:-}" ]; then cat "$dir/summary.md" >>"$GITHUB_STEP_SUMMARY"; fi
exit "$status"
