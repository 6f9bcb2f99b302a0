#!/usr/bin/env bash
# Every rotation kernel against the copy kernel of its layout on the four lavapipes of this machine,
# in the default variant and addressing: ROUNDS rounds (default 3) of one `rotbench run` per
# lavapipe at 2^22 points, so that drift between processes falls on every driver alike, then each
# lavapipe's JIT code of every kernel, counted by rotbench-tools codegen (the sweep
# scripts/sweeps/copy-fraction.toml). Writes results/archive/copy-fraction/COPY-FRACTION.md
# (rotbench-tools copy-fraction), replacing the committed runs only when every run completed. Extra
# arguments go to every timed run.
set -euo pipefail
cd "$(dirname "$0")/.."
source scripts/tools.sh
source scripts/committed-tree.sh "$@"
set -- "${script_args[@]}"
out=results/archive/copy-fraction
rotbench_tool sweep scripts/sweeps/copy-fraction.toml --rotbench build/release/rotbench \
  --out "$out" ${ROUNDS:+--rounds "$ROUNDS"} -- "$@"
jit=()
for f in "$out"/jit/*.json; do [ -e "$f" ] && jit+=(--jit "$f"); done
rotbench_tool copy-fraction "$out"/runs/*.json "${jit[@]}" \
  --out "$out/COPY-FRACTION.md" --command "bash scripts/copy-fraction.sh $*"
