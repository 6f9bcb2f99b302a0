#!/usr/bin/env bash
# The CI regression gate: the quick suite on lavapipe against the baseline committed in
# results/baseline/, judged by bench/compare.py (fraction of the copy ceiling measured in the
# same run, Mann-Whitney U, and any larger max error). Extra arguments go to `rotbench run`.
set -euo pipefail
cd "$(dirname "$0")/.."
export XDG_RUNTIME_DIR=${XDG_RUNTIME_DIR:-/tmp}
out=${ROTBENCH_GATE_OUT:-build/release/quick.json}
build/release/src/rotbench run --quick --json "$out" "$@" >/dev/null
/usr/bin/python3 bench/compare.py results/baseline/quick.json "$out"
