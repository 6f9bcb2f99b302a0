#!/usr/bin/env bash
# The CI regression gate: this tree's quick device suite against the commit that made
# results/baseline/quick.json, both built and measured on this machine. bench/compare.py judges
# every case on four verdicts (README, "CI regression gate"):
#   counts      exact, from one `rotbench run --count-instructions` per side (callgrind's
#               instructions and estimated cycles per point) and the static instructions of
#               each case's native JIT code (GALLIVM_DEBUG=asm, bench/codegen.py --dump): any
#               increase above 1% fails;
#   throughput  raw points/s over GATE_ROUNDS timed processes a side, alternating (ABBA...), by
#               a U test over the process medians, the copy kernels included;
#   fraction    each case's fraction of the copy kernel in the same process, as before;
#   accuracy    any larger max error.
# Extra arguments go to the new side's `rotbench run` only (the test hooks of
# scripts/measure-gate.sh).
#   GATE_ROUNDS  timed processes per side (default 4)
#   GATE_DIR     where the runs and the baseline's build go (default build/gate)
#   GATE_DEVICE  the device both sides run on (default Mesa 25.0.7)
set -euo pipefail
cd "$(dirname "$0")/.."
export XDG_RUNTIME_DIR=${XDG_RUNTIME_DIR:-/tmp}
source scripts/gate-lib.sh
rounds=${GATE_ROUNDS:-4}
if ! [[ $rounds =~ ^[0-9]+$ ]] || [ "$rounds" -lt 2 ]; then
  echo "ci-gate: GATE_ROUNDS must be an integer >= 2 (each side is merged from its processes), not '$rounds'" >&2
  exit 2
fi
export GATE_DIR=${GATE_DIR:-build/gate}
dir=$GATE_DIR
new_bin=build/release/rotbench
start=$SECONDS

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
  # Where the baseline's build puts rotbench: the top of the build folder, or src/ in older trees.
  base_binary() {
    local b
    for b in "$base_src/build/rotbench" "$base_src/build/src/rotbench"; do
      if [ -x "$b" ]; then echo "$b"; return; fi
    done
  }
  if [ -z "$(base_binary)" ]; then
    echo "ci-gate: building the baseline's commit ${base_commit:0:12} in $base_src" >&2
    rm -rf "$base_src" && mkdir -p "$base_src"
    git archive "$base_commit" | tar -x -C "$base_src"
    # The archive has no history: keep git from finding this clone's around it.
    GIT_CEILING_DIRECTORIES=$PWD/$dir cmake -S "$base_src" -B "$base_src/build" -G Ninja \
      -DCMAKE_BUILD_TYPE=Release -DROTBENCH_GIT_COMMIT="${base_commit:0:12}" \
      -DROTBENCH_DRIVERS="$PWD/.deps/drivers.json" >/dev/null
    GIT_CEILING_DIRECTORIES=$PWD/$dir cmake --build "$base_src/build" --target rotbench >/dev/null
  fi
  base_bin=$(base_binary)
fi
mkdir -p "$dir"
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
echo "ci-gate: baseline ${base_commit:0:12} against this tree, $rounds timed processes a side" \
     "and one count a side, on this machine ($((SECONDS - start)) s)"
gate_compare base new "$rounds"
