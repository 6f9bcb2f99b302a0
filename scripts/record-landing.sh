#!/usr/bin/env bash
# Records HEAD as landed on main: the newest entry of results/baseline/landings.json, the
# reference that scripts/ci-gate.sh holds every later change to (docs/ci-gate.md). Run it on
# the commit that landed, before any change of the work that follows; it commits the record
# itself, directly on top of that commit, as the ledger's rules require.
#
# Remaking the reference is gated: HEAD is measured against the newest landing by that landing's
# own gate (`.ci/run gate --base PREVIOUS`), and a HEAD that the gate fails, or whose counts crept
# more than 2% past the creep anchor, is refused unless --accept gives a reason, which the ledger
# keeps and the gate prints; the landing is recorded by that gate's `rotbench-tools landings`. A
# HEAD whose .ci/run, the one file CI takes from a change, differs from the newest landing's is
# refused before any work unless --accept says why. The gate's new side becomes the stored
# baseline: its counts go into the ledger, its GATE_ROUNDS (4) timed processes, merged, into
# results/baseline/quick.json (for `rotbench-tools compare results/baseline/quick.json RUN.json`),
# and results/baseline/counts-history.png plots every case's counts across the landings.
#
# Usage: record-landing.sh [--accept REASON] [--anchor REASON]
#   --accept REASON  record HEAD although the gate fails it (the creep anchor moves to it) or
#                    its .ci/run differs from the newest landing's
#   --anchor REASON  make HEAD the creep anchor (a release)
set -euo pipefail
cd "$(dirname "$0")/.."
source scripts/tools.sh
flags=()
while [ $# -gt 0 ]; do
  case $1 in
    --accept|--anchor)
      if [ -z "${2// /}" ]; then echo "record-landing: $1 needs a reason" >&2; exit 2; fi
      flags+=("$1" "$2"); shift 2 ;;
    *) echo "record-landing: unknown argument '$1' (--accept REASON, --anchor REASON)" >&2; exit 2 ;;
  esac
done
if [ -n "$(git status --porcelain --untracked-files=no)" ]; then
  echo "record-landing: the tree has uncommitted changes: a landing is recorded from the commit as it landed" >&2
  exit 2
fi
head=$(git rev-parse HEAD)
ledger=results/baseline/landings.json
export GATE_DIR=build/record

against=()
if git cat-file -e "HEAD:$ledger" 2>/dev/null; then
  said=$(mktemp)
  previous=$(rotbench_tool landings reference 2>"$said") || { cat "$said" >&2; rm -f "$said"; exit 2; }
  rm -f "$said"
  if [ "$previous" = "$head" ]; then
    echo "record-landing: HEAD ${head:0:12} is the newest landing already" >&2
    exit 2
  fi
  accepted=0
  for f in "${flags[@]}"; do [ "$f" != --accept ] || accepted=1; done
  if ! git diff --quiet "$previous" HEAD -- .ci/run && [ "$accepted" = 0 ]; then
    echo "record-landing: HEAD changes .ci/run, the one file CI takes from a change, since the landing ${previous:0:12}: refused unless --accept REASON says why" >&2
    exit 2
  fi
  against=(--against "$previous" --verdict "$GATE_DIR/verdict.json")
else
  previous=$head  # the first landing: measured against itself, gated against nothing
fi
rm -rf "$GATE_DIR"
mkdir -p "$GATE_DIR"
cmake --preset release >/dev/null
cmake --build --preset release >/dev/null
status=0
bash .ci/run gate --base "$previous" || status=$?
[ "$status" -le 1 ] || exit "$status"

# The landing is recorded by the judge that gated it, the previous landing's, through that
# commit's own scripts/tools.sh: its tools need not run as this tree's do.
read -r _ judge < <(bash .ci/run judge --base "$previous" 2>/dev/null)
judge_landings() { (source "$judge/scripts/tools.sh" && rotbench_tool landings "$@"); }
judge_landings record --commit "$head" --counts "$GATE_DIR/new-counts.json" \
  --jit "$GATE_DIR/new-jit.json" "${against[@]}" "${flags[@]}"
rotbench_tool merge-runs $(seq -f "$GATE_DIR/new-%g.json" 1 "${GATE_ROUNDS:-4}") \
  --out results/baseline/quick.json >/dev/null
judge_landings plot --out results/baseline/counts-history.png >/dev/null
git add "$ledger" results/baseline/quick.json results/baseline/counts-history.png
git commit -q -m "Record the landing of ${head:0:12}" -m "$(
  echo "The reference of the CI gate from here on (bash scripts/record-landing.sh${flags[*]:+ ${flags[*]}})."
  [ ${#against[@]} = 0 ] || echo "Gated against ${previous:0:12}: $(/usr/bin/python3 -c \
    'import json, sys; print(json.load(open(sys.argv[1]))["summary"])' "$GATE_DIR/verdict.json")."
)"
echo "record-landing: recorded ${head:0:12} in $(git rev-parse --short=12 HEAD)"
