#!/usr/bin/env bash
# The CI gate's detection matrix (docs/ci-gate.md; results/gate/DETECTION.md): ROUNDS more rounds
# (default 10) of the gate's measurements of this tree against itself, with nothing changed on the
# new side and with each injected regression. A round counts the baseline and every new side once
# (two at a time: counts do not depend on the load), then runs four timed processes of each,
# alternating the order, and judges every new side against the round's baseline with
# rotbench-tools compare as scripts/ci-gate.sh does (gate-judge.sh). Rounds accumulate in MATRIX_DIR
# (default build/matrix), measured with one copy of the binary, so that a matrix can be measured
# in parts; rotbench-tools gate-matrix then tabulates every round there: how often each injection
# was caught, by which verdict, and what else was flagged. A round that times every side takes 20 to
# 35 minutes on this 2-core machine; one that counts them and times fewer (--timed), less.
#
# Usage: measure-gate.sh [ROUNDS] [--timed NAME,...]
# --timed names the new sides that are also timed (default: all). The others are judged on their
# counts and accuracy alone (rotbench-tools compare --checks counts,accuracy), which fail the gate
# whatever the timed verdicts say: a round of counts for every side and timed processes for the
# baseline and the unchanged side alone takes about 11 minutes. ROUNDS 0 measures nothing and judges
# every round in MATRIX_DIR again from the runs it kept, with this tree's rotbench-tools compare and
# the gate's thresholds (gate-judge.sh).
set -euo pipefail
cd "$(dirname "$0")/.."
source scripts/matrix-env.sh "$@"
set -- "${script_args[@]}"
command="bash scripts/measure-gate.sh${*:+ $*}"
rounds=10 timed=all
while [ $# -gt 0 ]; do
  case $1 in
    --timed) timed=${2:?measure-gate: --timed needs a list of new sides}; shift 2 ;;
    *) rounds=$1; shift ;;
  esac
done
if ! [[ $rounds =~ ^[0-9]+$ ]]; then
  echo "measure-gate: ROUNDS must be a whole number, not '$rounds'" >&2
  exit 2
fi
# name|the kernel its injection affects (* every kernel, - none)|the new side's flags
configs=(
  "unchanged|-|"
  "kernel-2pct|quat_fast|--slow-kernel quat_fast --slow-extra-work 0.02"
  "kernel-5pct|quat_fast|--slow-kernel quat_fast --slow-extra-work 0.05"
  "kernel-10pct|quat_fast|--slow-kernel quat_fast --slow-extra-work 0.10"
  "kernel-2x|quat_fast|--slow-kernel quat_fast --slow-extra-work 1.0"
  "every-kernel-10pct|*|--slow-kernel all --slow-extra-work 0.10"
  "worse-variant|*|--workgroup-size 64 --points-per-invocation 1"
  "host-submit|*|--slow-submits 1"
  "accuracy|quat_fast|--inexact-kernel quat_fast"
)
names=() affected=() flags=() is_timed=()
for c in "${configs[@]}"; do
  IFS='|' read -r name kernel args <<<"$c"
  names+=("$name") affected+=("$kernel") flags+=("$args")
  if [ "$timed" = all ] || [[ ",$timed," == *",$name,"* ]]; then is_timed+=(1); else is_timed+=(0); fi
done
for name in ${timed//,/ }; do
  if [ "$name" != all ] && [[ " ${names[*]} " != *" $name "* ]]; then
    echo "measure-gate: --timed names '$name', which is not a new side (${names[*]})" >&2
    exit 2
  fi
done
matrix=${MATRIX_DIR:-build/matrix}
mkdir -p "$matrix"
bin=$matrix/rotbench
if [ "$rounds" = 0 ] && [ ! -x "$bin" ]; then
  echo "measure-gate: $matrix holds no rounds to judge again" >&2
  exit 2
fi
[ "$rounds" = 0 ] || commit=$(build/release/rotbench run --kernels copy --points 64 --no-cpu --repetitions 1 \
  --benchmark_min_time=0.001 --json "$matrix/probe.json" >/dev/null 2>&1 &&
  /usr/bin/python3 -c 'import json,sys; print(json.load(open(sys.argv[1]))["context"]["rotbench_git_commit"])' \
  "$matrix/probe.json")
if [ "$rounds" != 0 ] && [ -x "$bin" ] && [ "$(cat "$matrix/commit")" != "$commit" ]; then
  echo "measure-gate: $matrix holds rounds of $(cat "$matrix/commit"), not of this build ($commit): remove it to start over" >&2
  exit 2
fi
if [ ! -x "$bin" ]; then
  cp build/release/rotbench "$bin"
  echo "$commit" > "$matrix/commit"
  # The committed trials of earlier commits stay in the matrix as its first rounds, each with
  # the commit it measured (results/gate/trials/rounds.json).
  if [ -f results/gate/trials/rounds.json ]; then
    /usr/bin/python3 - "$matrix" <<'PY'
import json, os, shutil, sys
matrix, trials = sys.argv[1], "results/gate/trials"
for r, commit in json.load(open(os.path.join(trials, "rounds.json"))).items():
    os.makedirs(os.path.join(matrix, r), exist_ok=True)
    open(os.path.join(matrix, r, "commit"), "w").write(commit + "\n")
    for f in os.listdir(trials):
        if f.startswith(r + "-"):
            shutil.copy(os.path.join(trials, f), os.path.join(matrix, r, "verdicts-" + f[len(r) + 1:]))
PY
  fi
fi
gate_suite_of "$("$bin" kernels --names points)"

# The command of the last measuring run: judging again keeps it.
if [ "$rounds" != 0 ]; then
  {
    echo '{"command": "'"$command"'", "commit": "'"$commit"'", "configs": ['
    for k in "${!names[@]}"; do
      [ "$k" -gt 0 ] && echo ","
      printf '{"name": "%s", "affected": "%s", "flags": "%s"}' "${names[$k]}" "${affected[$k]}" "${flags[$k]}"
    done
    echo ']}'
  } > "$matrix/configs.json"
fi

side() {  # index into sides: count or time that side
  local what=$1 j=$2
  shift 2
  if [ "$j" = 0 ]; then
    "gate_$what" base "$bin" "$@"
  else
    # shellcheck disable=SC2086  # the flags are words
    "gate_$what" "${names[$((j - 1))]}" "$bin" "$@" ${flags[$((j - 1))]}
  fi
}

# judge_round DIR: every new side of a round against its baseline, from the files it kept: a
# side with timed processes on all four verdicts, one with counts alone on counts and accuracy.
judge_round() {
  export GATE_DIR=$1
  local name
  for name in "${names[@]}"; do
    if [ -f "$GATE_DIR/$name-1.json" ]; then
      gate_compare base "$name" 4 --json "$GATE_DIR/verdicts-$name.json" >/dev/null || true
    else
      gate_compare_counts base "$name" --json "$GATE_DIR/verdicts-$name.json" >/dev/null || true
    fi
  done
}

if [ "$rounds" = 0 ]; then
  for d in $(find "$matrix" -maxdepth 1 -type d -regex '.*/r[0-9]+' | sort -V); do
    [ -f "$d/base-counts.json" ] && judge_round "$d"  # imported rounds keep their verdicts only
  done
fi
first=$(($(find "$matrix" -maxdepth 1 -type d -regex '.*/r[0-9]+' | wc -l) + 1))
for r in $(seq "$first" $((first + rounds - 1))); do
  echo "measure-gate: round $r ($((r - first + 1)) of $rounds)" >&2
  export GATE_DIR=$matrix/r$r.tmp
  rm -rf "$GATE_DIR" && mkdir -p "$GATE_DIR"
  count=$((${#names[@]} + 1))
  for ((j = 0; j < count; j += 2)); do
    side count "$j" & pids=($!)
    if [ $((j + 1)) -lt "$count" ]; then side count $((j + 1)) & pids+=($!); fi
    for pid in "${pids[@]}"; do wait "$pid"; done
  done
  times=(0)  # the baseline and the timed new sides, as indices into sides
  for k in "${!names[@]}"; do [ "${is_timed[$k]}" = 1 ] && times+=($((k + 1))); done
  if [ "${#times[@]}" -gt 1 ]; then
    for i in 1 2 3 4; do
      order=("${times[@]}")
      [ $((i % 2)) = 0 ] && order=($(printf '%s\n' "${times[@]}" | tac))
      for j in "${order[@]}"; do side time "$j" "$i"; done
    done
  fi
  judge_round "$GATE_DIR"
  echo "$commit" > "$GATE_DIR/commit"
  mv "$GATE_DIR" "$matrix/r$r"
done
rm -rf results/gate/trials && mkdir -p results/gate/trials
cp "$matrix/configs.json" results/gate/trials/
rounds="{"
for d in $(find "$matrix" -maxdepth 1 -type d -regex '.*/r[0-9]+' | sort -V); do
  r=$(basename "$d")
  for f in "$d"/verdicts-*.json; do cp "$f" "results/gate/trials/$r-$(basename "$f" .json | sed 's/^verdicts-//').json"; done
  [ "$rounds" = "{" ] || rounds+=", "
  rounds+="\"$r\": \"$(cat "$d/commit" 2>/dev/null || cat "$matrix/commit")\""
done
echo "$rounds}" > results/gate/trials/rounds.json
rotbench_tool gate-matrix results/gate/trials --landings results/gate/landings \
  --out results/gate/DETECTION.md
