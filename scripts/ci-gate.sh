#!/usr/bin/env bash
# The CI regression gate: a tree's quick device suite against the reference, the code that last
# landed on main, both built and measured on this machine (docs/ci-gate.md). `.ci/run gate` runs
# the reference's own copy of this file on the tree, so the gate that judges a change, and its
# judge (scripts/gate-judge.sh) above all, are the landed code's; the tree's judge is run beside it
# on the same measurements, and what it would have said is printed, not counted.
#
# The reference is the newest landing of results/baseline/landings.json, verified in git by
# rotbench-tools landings (every rule in docs/ci-gate.md, "The reference"), or the commit --base
# names (a CI system's base commit: a pull request's merge-base). Both sides are measured here:
# exact counts from one `rotbench run --count-instructions` a side (callgrind's instructions and
# estimated cycles per point) and the static instructions of each case's native JIT code
# (GALLIVM_DEBUG=asm, rotbench-tools codegen --dump); then GATE_ROUNDS timed processes a side,
# alternating (ABBA...). gate-judge.sh then judges every case on four verdicts (counts,
# throughput, fraction of copy, accuracy) and checks the ledger: the reference's counts against
# its landing's, and the tree's against the creep anchor.
#
# Usage: ci-gate.sh [--tree DIR] [--reference COMMIT] [--base REF] [--kernel-file K.toml]...
#                   [rotbench flags]
#   --tree DIR          the checkout to measure (default: the one this file is in); its
#                       build/release/rotbench is the new side
#   --kernel-file K     a kernel declared in a file (docs/kernel-files.md), gated beside the
#                       built-ins on both sides
#   --reference COMMIT  the commit this copy of the gate was taken from (.ci/run): it must be the
#                       reference that this copy's rules find, or the --base commit
# The rotbench flags go to the new side's `rotbench run` only (the test hooks of
# scripts/measure-gate.sh).
#   GATE_ROUNDS  timed processes per side (default 4, at least 4: the U test's smallest p with
#                n a side is 1 / C(2n, n), and 3 a side gives 0.05, above its 0.02)
#   GATE_DIR     where the runs and summary.md go, in the tree (default build/gate; the reference
#                is built in build/gate/reference-<commit> whatever GATE_DIR, and kept for the
#                next gate)
#   GATE_DEVICE  the device both sides run on (default Mesa 25.0.7)
set -euo pipefail
gate_root=$(cd "$(dirname "$0")/.." && pwd)
export XDG_RUNTIME_DIR=${XDG_RUNTIME_DIR:-/tmp}
source "$gate_root/scripts/gate-lib.sh"
tree=$gate_root base_ref="" taken_from="" kernel_files=()
while [ $# -gt 0 ]; do
  case $1 in
    --tree) tree=$(cd "${2:?ci-gate: --tree needs a folder}" && pwd); shift 2 ;;
    --reference) taken_from=${2:?ci-gate: --reference needs a commit}; shift 2 ;;
    --base) base_ref=${2:?ci-gate: --base needs a commit}; shift 2 ;;
    --kernel-file)
      [ -f "${2:-}" ] || { echo "ci-gate: --kernel-file '${2:-}' is not a file" >&2; exit 2; }
      kernel_files+=(--kernel-file "$(realpath "$2")"); shift 2 ;;
    *) break ;;
  esac
done
cd "$tree"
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
else
  if ! base_commit=$("${landings[@]}" reference 2>"$dir/reference.txt"); then
    echo "ci-gate: $(cat "$dir/reference.txt")" >&2
    exit 2
  fi
  why=$(cat "$dir/reference.txt")
fi
if [ -n "$taken_from" ] && [ "$taken_from" != "$base_commit" ]; then
  echo "ci-gate: this gate was taken from ${taken_from:0:12}, but the reference is ${base_commit:0:12} ($why)" >&2
  exit 2
fi
echo "ci-gate: $why" >&2
# The gate's own code is part of the tree it judges: a change to it is said, for review.
gate_code=(.ci scripts/ci-gate.sh scripts/gate-lib.sh scripts/gate-judge.sh scripts/tools.sh
           tools/rotbench_tools/{compare,landings,rotbench_json,merge_runs,codegen}.py)
edited=$(git diff --name-only "$base_commit" -- "${gate_code[@]}" | tr '\n' ' ')
# The summary names the copy of the gate that judged: the reference's, or the tree's.
if [ "$gate_root" = "$tree" ]; then
  judged_by="this tree's own gate"
  why+="; judged by this tree's gate"
else
  judged_by="the reference's gate, the change's taking effect once it lands"
  from=${taken_from:-$base_commit}
  why+="; judged by the gate of ${from:0:12} in ${gate_root#"$tree"/}"
fi
if [ -n "$edited" ]; then
  why+="; this change edits the gate since the reference (judged by $judged_by): ${edited% }"
  echo "ci-gate: this change edits the gate since the reference (judged by $judged_by): ${edited% }" >&2
fi

# Build the reference's commit unless nothing its binary is built from differs from this tree.
if git diff --quiet "$base_commit" -- "${gate_program_sources[@]}"; then
  base_bin=$new_bin
else
  base_bin=$(gate_build "$base_commit")
fi
# A declared kernel (--kernel-file) is gated as the built-ins are, on both sides.
if [ ${#kernel_files[@]} -gt 0 ] && ! "$base_bin" kernels "${kernel_files[@]}" >/dev/null; then
  echo "ci-gate: the reference's rotbench cannot run the --kernel-file kernels (above)" >&2
  exit 2
fi
kernels=$(gate_kernels "$new_bin" "$base_bin" "${kernel_files[@]}")
gate_suite_of "$kernels" "${kernel_files[@]}"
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
# The verdicts: this copy's judge, then the tree's on the same files, said beside and not counted.
status=0
bash "$gate_root/scripts/gate-judge.sh" --reference "$base_commit" --rounds "$rounds" \
  --out "$dir/judge" || status=$?
[ "$status" -le 1 ] || exit "$status"
cp "$dir/judge-verdict.json" "$dir/verdict.json"
cp "$dir/judge-compare.md" "$dir/compare.md"
cp "$dir/judge-ledger.txt" "$dir/ledger-checks.txt"
if [ -n "$edited" ] && [ "$gate_root" != "$tree" ] && [ -f scripts/gate-judge.sh ]; then
  theirs=0
  bash scripts/gate-judge.sh --reference "$base_commit" --rounds "$rounds" \
    --out "$dir/change-judge" >"$dir/change-judge.log" 2>&1 || theirs=$?
  case $theirs in
    0) said="passed" ;;
    1) said="FAILED: $(head -n 1 "$dir/change-judge-compare.md" 2>/dev/null)" ;;
    *) said="could not judge (exit $theirs): $(tail -n 1 "$dir/change-judge.log")" ;;
  esac
  echo "the change's own judge, not counted until it lands, would say: $said" |
    tee -a "$dir/ledger-checks.txt"
fi
if "${landings[@]}" reference >/dev/null 2>&1; then
  "${landings[@]}" plot --counts "$dir/new-counts.json" --jit "$dir/new-jit.json" \
    --out "$dir/counts-history.png" >/dev/null
  echo "counts across the landings and this tree: $dir/counts-history.png" >>"$dir/ledger-checks.txt"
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
