#!/usr/bin/env bash
# Every rotation kernel against the copy kernel of its layout on the four lavapipes of this
# machine, in the default variant and addressing: ROUNDS rounds (default 3) of one
# `rotbench run` per lavapipe at 2^22 points, so that drift between processes falls on every
# driver alike, then one run per lavapipe with GALLIVM_DEBUG=asm at 256 x 1 (one 8-lane step per
# compute function) whose JIT code rotbench-codegen --dump counts. Writes
# results/copy-fraction/COPY-FRACTION.md (rotbench-copy-fraction), replacing the committed runs
# only when every run completed. Extra arguments go to every timed run.
set -euo pipefail
cd "$(dirname "$0")/.."
source scripts/tools.sh
source scripts/committed-tree.sh "$@"
set -- "${script_args[@]}"
export XDG_RUNTIME_DIR=${XDG_RUNTIME_DIR:-/tmp}
out=results/copy-fraction
rounds=${ROUNDS:-3}
kernels=$(build/release/rotbench kernels --names points)
mkdir -p "$out"
tmp=$(mktemp -d "$out/.copy-fraction-XXXXXX")
trap 'rm -rf "$tmp"' EXIT
mkdir -p "$tmp/runs" "$tmp/jit"
for round in $(seq 1 "$rounds"); do
  for mesa in 22.3.6 25.0.7 26.1.6 26.2.6; do
    build/release/rotbench run --device "Mesa $mesa" --kernels "$kernels" --points 4Mi \
      --repetitions 3 --no-cpu --json "$tmp/runs/mesa-$mesa-r$round.json" "$@" >/dev/null
  done
done
for mesa in 22.3.6 25.0.7 26.1.6 26.2.6; do
  GALLIVM_DEBUG=asm MESA_SHADER_CACHE_DISABLE=true build/release/rotbench run \
    --device "Mesa $mesa" --kernels "$kernels" --points 4096 --repetitions 1 --no-cpu \
    --workgroup-size 256 --points-per-invocation 1 --json "$tmp/jit-run.json" \
    2> "$tmp/jit-dump.txt" >/dev/null
  # A release llvmpipe built without GALLIVM_DEBUG support (Mesa 22.3.6) prints no code.
  if grep -q '^cs_co_variant:\|^cs_variant:' "$tmp/jit-dump.txt"; then
    rotbench_tool codegen --dump "$tmp/jit-dump.txt" --run "$tmp/jit-run.json" \
      --json "$tmp/jit/mesa-$mesa.json"
  fi
done
rm -rf "$out"/runs "$out"/jit
mv "$tmp/runs" "$tmp/jit" "$out"/
jit=()
for f in "$out"/jit/*.json; do [ -e "$f" ] && jit+=(--jit "$f"); done
rotbench_tool copy-fraction "$out"/runs/*.json "${jit[@]}" \
  --out "$out/COPY-FRACTION.md" --command "bash scripts/copy-fraction.sh $*"
