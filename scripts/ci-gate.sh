#!/usr/bin/env bash
# The CI regression gate: this tree's quick device suite against the commit that made
# results/baseline/quick.json, both built and run here, in alternating processes (A/B). A
# kernel's fraction of the copy ceiling does not carry from the baseline's machine to another:
# on the CI machine of 2026-12-15 the copies ran 1.2-1.6x faster and the rotations hardly
# faster, so the stored fractions "dropped" 20-26% with no code changed (README, "CI
# regression gate"). bench/compare.py then judges the two merged sides: a drop of more than
# 10% with Mann-Whitney U p < 0.01, or any larger max error. Extra arguments go to the new
# side's `rotbench run` only (the test hooks of scripts/measure-gate.sh).
#   GATE_ROUNDS  processes per side (default 4: README, "CI regression gate")
#   GATE_DIR     where the sides' runs and the baseline build go (default build/gate)
set -euo pipefail
cd "$(dirname "$0")/.."
export XDG_RUNTIME_DIR=${XDG_RUNTIME_DIR:-/tmp}
source scripts/point-kernels.sh
rounds=${GATE_ROUNDS:-4}
if ! [[ $rounds =~ ^[0-9]+$ ]] || [ "$rounds" -lt 2 ]; then
  echo "ci-gate: GATE_ROUNDS must be an integer >= 2 (each side is merged from its processes), not '$rounds'" >&2
  exit 2
fi
dir=${GATE_DIR:-build/gate}
new_bin=build/release/src/rotbench

# The baseline's code is the commit that last wrote it (scripts/make-baseline.sh measures the
# tree it is committed with), or this tree while a new baseline is not yet committed.
if [ "$(git rev-parse --is-shallow-repository)" = true ] && ! git fetch -q --unshallow; then
  echo "ci-gate: a shallow clone without its history cannot build the baseline's commit" >&2
  exit 2
fi
base_commit=$(git log -1 --format=%H -- results/baseline/quick.json)
if [ -z "$base_commit" ]; then
  echo "ci-gate: no commit wrote results/baseline/quick.json" >&2
  exit 2
fi
code=(src shaders cmake CMakeLists.txt CMakePresets.json bench/CMakeLists.txt 'bench/*.cpp'
      'bench/*.hpp')
if ! git diff --quiet HEAD -- results/baseline/quick.json ||
   git diff --quiet "$base_commit" -- "${code[@]}"; then
  base_bin=$new_bin  # nothing the binary is built from has changed since the baseline
else
  base_src=$dir/baseline-${base_commit:0:12}
  base_bin=$base_src/build/src/rotbench
  if [ ! -x "$base_bin" ]; then
    echo "ci-gate: building the baseline's commit ${base_commit:0:12} in $base_src" >&2
    rm -rf "$base_src" && mkdir -p "$base_src"
    git archive "$base_commit" | tar -x -C "$base_src"
    # The archive has no history: keep git from finding this clone's around it.
    GIT_CEILING_DIRECTORIES=$PWD/$dir cmake -S "$base_src" -B "$base_src/build" -G Ninja \
      -DCMAKE_BUILD_TYPE=Release -DROTBENCH_GIT_COMMIT="${base_commit:0:12}" \
      -DROTBENCH_EXTRA_ICD="$PWD/.deps/mesa-25.0.7/icd.json" >/dev/null
    GIT_CEILING_DIRECTORIES=$PWD/$dir cmake --build "$base_src/build" --target rotbench >/dev/null
  fi
fi

# Alternate the order (ABBA...) so that a drift over the gate's minutes falls on both sides.
mkdir -p "$dir"
base_runs=() new_runs=()
suite=(run --quick --no-cpu --kernels "$point_kernels")
for i in $(seq 1 "$rounds"); do
  order=(base new)
  [ $((i % 2)) = 0 ] && order=(new base)
  for side in "${order[@]}"; do
    if [ "$side" = base ]; then
      "$base_bin" "${suite[@]}" --json "$dir/base$i.json" >/dev/null
      base_runs+=("$dir/base$i.json")
    else
      "$new_bin" "${suite[@]}" --json "$dir/new$i.json" "$@" >/dev/null
      new_runs+=("$dir/new$i.json")
    fi
  done
done
/usr/bin/python3 bench/merge_runs.py "${base_runs[@]}" --out "$dir/base.json" >/dev/null
/usr/bin/python3 bench/merge_runs.py "${new_runs[@]}" --out "$dir/new.json" >/dev/null
echo "ci-gate: baseline ${base_commit:0:12} against this tree, $rounds processes each on this machine"
/usr/bin/python3 bench/compare.py --threshold 0.10 --alpha 0.01 --families gpu --same-device \
  "$dir/base.json" "$dir/new.json"
