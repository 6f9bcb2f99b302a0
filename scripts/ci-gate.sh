#!/usr/bin/env bash
# The CI regression gate: the quick suite on lavapipe against the baseline committed in
# results/baseline/, judged by bench/compare.py (fraction of the copy ceiling measured in the
# same run; a drop of more than 10% with Mann-Whitney U p < 0.01 on the device cases, and any
# larger max error). Lower thresholds false-alarm on this shared 2-core machine (README). Extra
# arguments go to `rotbench run`.
set -euo pipefail
cd "$(dirname "$0")/.."
export XDG_RUNTIME_DIR=${XDG_RUNTIME_DIR:-/tmp}
out=${ROTBENCH_GATE_OUT:-build/release/quick.json}
source scripts/point-kernels.sh
build/release/src/rotbench run --quick --kernels "$point_kernels" --json "$out" "$@" >/dev/null
# scripts/make-baseline.sh runs the same suite for the baseline itself.
[ -n "${ROTBENCH_GATE_RUN_ONLY:-}" ] && exit 0
/usr/bin/python3 bench/compare.py --threshold 0.10 --alpha 0.01 --families gpu results/baseline/quick.json "$out"
