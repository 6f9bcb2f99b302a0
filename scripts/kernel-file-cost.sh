#!/usr/bin/env bash
# What the run-time path costs (docs/kernel-files.md): the built-in quat_fast beside its own
# shader declared in a file (examples/quat_fast_declared/), in one run whose repetitions
# interleave, at 2^24 points on the default device; then the static counts of each case's JIT
# code (rotbench-tools codegen). Prints a Markdown table: per layout each kernel's median and range
# of device time over the repetitions, and whether the two JIT codes' counts are the same.
# Usage: kernel-file-cost.sh [REPETITIONS] (default 5)
set -euo pipefail
cd "$(dirname "$0")/.."
source scripts/tools.sh
rotbench=build/release/rotbench
declared=(--kernel-file examples/quat_fast_declared/quat_fast_declared.toml)
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
"$rotbench" run "${declared[@]}" --kernels quat_fast,quat_fast_declared --points 16Mi --no-cpu \
  --repetitions "${1:-5}" --benchmark_enable_random_interleaving=true --json "$out/run.json" \
  >/dev/null
rotbench_tool codegen --rotbench "$rotbench" --capture "$out/jit.json" -- "${declared[@]}" \
  --kernels quat_fast,quat_fast_declared --no-cpu >/dev/null
/usr/bin/python3 - "$out/run.json" "$out/jit.json" <<'PY'
import json, statistics, sys

run, jit = (json.load(open(p)) for p in sys.argv[1:3])
times = {}
for b in run["benchmarks"]:
    if b.get("run_type") == "iteration":
        times.setdefault(tuple(b["run_name"].split("/")[1:3]), []).append(b["real_time"])
counts = {tuple(k.split("/")[1:3]): v for k, v in jit["cases"].items()}
print("| layout | quat_fast ms: median (range) | quat_fast_declared ms: median (range) | JIT counts |")
print("| --- | --- | --- | --- |")
for layout in ("padded", "packed", "soa"):
    cells = []
    for kernel in ("quat_fast", "quat_fast_declared"):
        t = times[(kernel, layout)]
        cells.append(f"{statistics.median(t):.1f} ({min(t):.1f}-{max(t):.1f})")
    same = counts[("quat_fast", layout)] == counts[("quat_fast_declared", layout)]
    print(f"| {layout} | {cells[0]} | {cells[1]} | {'the same' if same else 'differ'} |")
print(f"\n{len(t)} repetitions a case, interleaved; device {run['context']['rotbench_device']}, "
      f"rotbench {run['context']['rotbench_git_commit']}")
PY
