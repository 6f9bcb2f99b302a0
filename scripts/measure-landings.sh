#!/usr/bin/env bash
# The scenarios of the gate's detection matrix that turn on what the gate is held to and who
# judges it (results/gate/DETECTION.md, "Against the landed code"), ROUNDS more rounds of each
# (default 10), accumulated in MATRIX_DIR (default build/landings-matrix):
#   committed-slowdown  a clone of this tree with a device-only slowdown of quat_fast committed
#                       (one more sum per point, behind a data test that no input meets) and,
#                       on top, the stored baseline remade from it and committed. The gate must
#                       still name the landed commit as its reference (rotbench-tools landings
#                       reference), fail the slowed tree against it, and refuse to record the
#                       slowed commit as a landing.
#   creep               three landings of +0.8% each on quat_fast (the test hook
#                       --slow-extra-work 0.008, 0.016, 0.024 over the reference), each recorded
#                       in a scratch ledger as scripts/record-landing.sh records it: the first
#                       two must be recorded, the third refused, its creep check failing.
#   loosened-judge      the same slowdown committed on top of this tree with, in the same commit,
#                       rotbench-tools compare's count threshold (0.01) and rotbench-tools landings'
#                       creep threshold (0.02) loosened to 0.50. `.ci/run judge --base HEAD` in that
#                       commit must name this tree's judge, which must fail it on its counts;
#                       the change's own judge passes it, as it would have judged itself.
#   unchanged           the reference counted again: its counts must agree with its landing's
#                       (check-reference) and pass the creep check.
# A round counts the reference and the slowed clone (the suite of the gate), then the creep's
# four sides (quat_fast and its copy ceilings alone), two at a time: counts do not depend on
# the load. The loosened commit builds the slowed clone's binary, so its trial judges the slowed
# clone's counts. rotbench-tools gate-matrix tabulates the rounds.
#
# Usage: measure-landings.sh [ROUNDS]
set -euo pipefail
cd "$(dirname "$0")/.."
source scripts/matrix-env.sh "$@"
set -- "${script_args[@]}"
rounds=${1:-10}
if ! [[ $rounds =~ ^[0-9]+$ ]]; then
  echo "measure-landings: ROUNDS must be a whole number, not '$rounds'" >&2
  exit 2
fi
landings=(rotbench_tool landings)
matrix=${MATRIX_DIR:-build/landings-matrix}
mkdir -p "$matrix"
matrix=$(cd "$matrix" && pwd)
reference=$("${landings[@]}" reference)
ref_bin=$(gate_build "$reference")
# The loosened commit's reference is this tree: counted as the landed reference where they
# build the same binary, and as a side of its own where they do not.
head=$(git rev-parse HEAD)
head_side=ref
if ! git diff --quiet "$reference" "$head" -- "${gate_program_sources[@]}"; then
  head_side=head head_bin=$(gate_build "$head")
fi

slowed_quat_fast=$(cat <<'GLSL'
#version 460
#extension GL_GOOGLE_include_directive : require
#define POINT_DIM 3
#include "points.glsl"

// t = 2 u x v; v' = v + w t + u x t; q = params[0]. One more sum per point, used only behind a
// test that no input meets: the device-only slowdown of the detection matrix.
point_t rotate_point(point_t v) {
  point_t r = quat_rotate_fast(pc.params[0], v);
  return v.x + v.y + v.z > 1e30 ? r.zyx : r;
}
GLSL
)
# The slowed clone: built once, kept for every round.
tree=$matrix/tree
if [ ! -x "$tree/build/release/rotbench" ]; then
  rm -rf "$tree"
  git clone -q . "$tree"
  ln -s "$PWD/.deps" "$tree/.deps"
  (
    cd "$tree"
    export GIT_AUTHOR_NAME=matrix GIT_AUTHOR_EMAIL=matrix@example.invalid \
           GIT_COMMITTER_NAME=matrix GIT_COMMITTER_EMAIL=matrix@example.invalid
    printf '%s\n' "$slowed_quat_fast" >shaders/kernels/quat_fast.comp
    git commit -q -am "Compute one more sum per point in quat_fast"
    cmake --preset release >/dev/null
    cmake --build --preset release --target rotbench >/dev/null
    build/release/rotbench run --quick --no-cpu --device "${GATE_DEVICE:-Mesa 25.0.7}" \
      --kernels quat_fast,copy --json results/baseline/quick.json >/dev/null 2>&1
    git commit -q -am "Make the baseline from the tree with one more sum"
  )
fi
slow_bin=$tree/build/release/rotbench

# The loosened commit: the same slowdown and the judge's thresholds loosened, on top of this
# tree, checked out beside the slowed clone (its binary is the slowed clone's).
loose=$matrix/loosened
if [ ! -d "$loose" ]; then
  git -C "$tree" worktree add -q --detach "$loose" "$head"
  (
    cd "$loose"
    export GIT_AUTHOR_NAME=matrix GIT_AUTHOR_EMAIL=matrix@example.invalid \
           GIT_COMMITTER_NAME=matrix GIT_COMMITTER_EMAIL=matrix@example.invalid
    printf '%s\n' "$slowed_quat_fast" >shaders/kernels/quat_fast.comp
    /usr/bin/python3 - <<'PY'
import re
for path, pattern, loose in (
    ("tools/rotbench_tools/compare.py", r'("--count-threshold",[^)]*?default=)0\.01', r"\g<1>0.50"),
    ("tools/rotbench_tools/landings.py", r"^CREEP_THRESHOLD = 0\.02$", "CREEP_THRESHOLD = 0.50"),
):
    text = open(path).read()
    new, n = re.subn(pattern, loose, text, count=1, flags=re.S | re.M)
    if n != 1:
        raise SystemExit(f"measure-landings: cannot loosen {path}: its threshold has moved")
    open(path, "w").write(new)
PY
    git commit -q -am "Compute one more sum per point in quat_fast and loosen the judge"
  )
fi

status_of() { local s=0; "$@" >>"$GATE_DIR/trial.log" 2>&1 || s=$?; echo "$s"; }
# pair NAME BIN FLAGS NAME BIN FLAGS: two sides counted at once.
pair() {
  # shellcheck disable=SC2086  # the flags are words
  gate_count "$1" "$2" $3 & local a=$!
  # shellcheck disable=SC2086
  gate_count "$4" "$5" $6 & local b=$!
  wait "$a" && wait "$b"
}

first=$(($(find "$matrix" -maxdepth 1 -type d -regex '.*/r[0-9]+' | wc -l) + 1))
for r in $(seq "$first" $((first + rounds - 1))); do
  echo "measure-landings: round $r ($((r - first + 1)) of $rounds)" >&2
  export GATE_DIR=$matrix/r$r.tmp
  rm -rf "$GATE_DIR" && mkdir -p "$GATE_DIR"
  gate_suite_of "$(gate_kernels "$ref_bin" "$ref_bin")"
  pair ref "$ref_bin" "" slow "$slow_bin" ""
  named=$(cd "$tree" && "${landings[@]}" reference 2>/dev/null)
  gate=$(status_of gate_compare_counts ref slow --json "$GATE_DIR/verdict-slow.json")
  record=$(cd "$tree" && status_of "${landings[@]}" record --commit HEAD \
    --counts "$GATE_DIR/slow-counts.json" --jit "$GATE_DIR/slow-jit.json" \
    --against "$reference" --verdict "$GATE_DIR/verdict-slow.json")
  git -C "$tree" checkout -q -- results/baseline
  # The loosened commit: whose judge .ci/run hands it to, and what each judge says.
  read -r judge_commit judge < <(cd "$loose" && bash .ci/run judge --base "$head" 2>/dev/null)
  if [ "$head_side" = head ]; then gate_count head "$head_bin"; fi
  judged=$(cd "$loose" && status_of bash "$judge/scripts/gate-judge.sh" --reference "$head" \
    --counts-only --sides "$head_side" slow --out "$GATE_DIR/loosened-landed")
  own=$(cd "$loose" && status_of bash scripts/gate-judge.sh --reference "$head" \
    --counts-only --sides "$head_side" slow --out "$GATE_DIR/loosened-own")
  agree=$(status_of "${landings[@]}" check-reference --commit "$reference" \
    --counts "$GATE_DIR/ref-counts.json" --jit "$GATE_DIR/ref-jit.json")
  unchanged_creep=$(status_of "${landings[@]}" creep --counts "$GATE_DIR/ref-counts.json" \
    --jit "$GATE_DIR/ref-jit.json")

  # Creep: four sides of quat_fast, then three landings in a scratch ledger.
  gate_suite_of quat_fast
  hook="--slow-kernel quat_fast --slow-extra-work"
  pair c0 "$ref_bin" "" c1 "$ref_bin" "$hook 0.008"
  pair c2 "$ref_bin" "$hook 0.016" c3 "$ref_bin" "$hook 0.024"
  for k in 1 2 3; do
    gate_compare_counts "c$((k - 1))" "c$k" --json "$GATE_DIR/verdict-c$k.json" \
      >>"$GATE_DIR/trial.log" 2>&1 || true
  done
  ledger=$GATE_DIR/ledger
  git init -q -b main "$ledger"
  (
    cd "$ledger"
    export GIT_AUTHOR_NAME=matrix GIT_AUTHOR_EMAIL=matrix@example.invalid \
           GIT_COMMITTER_NAME=matrix GIT_COMMITTER_EMAIL=matrix@example.invalid
    for k in 0 1 2 3; do
      echo "landing $k" >code && git add code && git commit -q -m "code $k"
      args=()
      if [ "$k" -gt 0 ]; then
        args=(--against "$(git rev-parse HEAD~2)" --verdict "$GATE_DIR/verdict-c$k.json")
        echo "creep $k $(status_of "${landings[@]}" creep --counts "$GATE_DIR/c$k-counts.json" \
          --jit "$GATE_DIR/c$k-jit.json")" >>"$GATE_DIR/creep.txt"
      fi
      s=$(status_of "${landings[@]}" record --commit HEAD --counts "$GATE_DIR/c$k-counts.json" \
        --jit "$GATE_DIR/c$k-jit.json" "${args[@]}")
      echo "record $k $s" >>"$GATE_DIR/creep.txt"
      [ "$s" = 0 ] || break
      git add -A results && git commit -q -m "Record the landing of code $k"
    done
  )
  /usr/bin/python3 - "$GATE_DIR" "$reference" "$named" "$gate" "$record" "$agree" \
    "$unchanged_creep" "$head" "$judge_commit" "$judge" "$judged" "$own" <<'PY'
import json, sys
d, reference, named, gate, record, agree, creep = sys.argv[1:8]
head, judge_commit, judge, judged, own = sys.argv[8:]
steps = dict()
for line in open(f"{d}/creep.txt"):
    what, k, status = line.split()
    steps[f"{what} {k}"] = int(status)
verdict = json.load(open(f"{d}/verdict-slow.json"))
landed = json.load(open(f"{d}/loosened-landed-verdict.json"))


def caught(verdict):
    return sorted({c.split()[0] for row in verdict["rows"] if "quat_fast" in row["name"]
                   for c in row["regressions"]})


def others(verdict):
    return [row["name"] for row in verdict["rows"]
            if row["regressions"] and "quat_fast" not in row["name"]]


json.dump({
    "reference": reference,
    "committed-slowdown": {
        "reference named": named == reference,
        "gate failed": gate == "1",
        "caught": caught(verdict),
        "other cases flagged": others(verdict),
        "record refused": record == "2",
    },
    "loosened-judge": {
        "reference": head,
        "landed judge used": judge_commit == head and judge != ".",
        "landed judge failed": judged == "1",
        "caught": caught(landed),
        "other cases flagged": others(landed),
        "own judge passed": own == "0",
    },
    "unchanged": {"counts agree": agree == "0", "creep passed": creep == "0"},
    "creep": steps,
}, open(f"{d}/trial.json", "w"), indent=1)
PY
  mv "$GATE_DIR" "$matrix/r$r"
done
mkdir -p results/gate/landings
for d in $(find "$matrix" -maxdepth 1 -type d -regex '.*/r[0-9]+' | sort -V); do
  cp "$d/trial.json" "results/gate/landings/$(basename "$d").json"
done
echo "measure-landings: $(ls results/gate/landings | wc -l) rounds in results/gate/landings/" >&2
rotbench_tool gate-matrix results/gate/trials --landings results/gate/landings \
  --out results/gate/DETECTION.md
