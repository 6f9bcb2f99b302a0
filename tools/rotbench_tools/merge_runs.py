"""Merge rotbench runs of the same suite into one file, as if one process had run every
repetition: the CI gate's baseline drawn from several processes.

Usage: rotbench-tools merge-runs RUN.json RUN2.json [...] --out BASELINE.json

Raw throughput and even a kernel's fraction of the copy kernel drift between processes on a
shared machine, more than between the repetitions of one; a baseline from one process can sit
at the edge of that drift and make the gate false-alarm. Merged, the baseline's repetitions
span several processes and its medians sit in the middle. Every input is validated as
rotbench-tools compare validates it and must hold the same benchmarks on the same device; repetition
indices are renumbered file after file (a kernel and its copy ceiling keep their pairing),
each entry records the process it came from as `process_index` (rotbench-tools compare judges raw
throughput by process), aggregates are dropped (the tools compute medians from the
repetitions), and the context is the first file's, with the merge command added. Written
atomically; bad input: one stderr line, exit status 2.
"""
from __future__ import annotations

import json
import os
import tempfile

from rotbench_tools import rotbench_json as rj

PROG = "rotbench-tools merge-runs"


def main(argv) -> int:
    parser = rj.OneLineArgumentParser(prog=PROG, description=__doc__.splitlines()[0])
    parser.add_argument("runs", nargs="+", metavar="RUN.json")
    parser.add_argument("--out", required=True)
    args = parser.parse_args(argv)
    if len(args.runs) < 2:
        raise rj.BadInput(args.runs[0], "merging needs at least two runs")
    runs = rj.load_runs(args.runs)
    first = runs[0]
    for run in runs[1:]:
        if run.benchmarks.keys() != first.benchmarks.keys():
            raise rj.BadInput(run.path, f"holds other benchmarks than {first.path}")
        for key in ("rotbench_device", "rotbench_driver_info", "rotbench_variant"):
            if run.context_str(key) != first.context_str(key):
                raise rj.BadInput(run.path, f"{key} differs from {first.path}")
    docs = [rj.read_json(path) for path in args.runs]
    merged = {"context": dict(docs[0]["context"]), "benchmarks": []}
    merged["context"]["rotbench_merged_from"] = " ".join(
        run.context_str("rotbench_command") or run.path for run in runs
    )
    offset = process_offset = 0
    for doc in docs:
        entries = [e for e in doc["benchmarks"] if e.get("run_type") == "iteration"]
        for entry in entries:
            merged["benchmarks"].append(
                dict(
                    entry,
                    repetition_index=offset + entry.get("repetition_index", 0),
                    process_index=process_offset + entry.get("process_index", 0),
                )
            )
        offset += 1 + max((e.get("repetition_index", 0) for e in entries), default=0)
        process_offset += 1 + max((e.get("process_index", 0) for e in entries), default=0)
    kind, where = rj.output_target(args.out)
    if kind == "file" and not os.path.isdir(os.path.dirname(os.path.abspath(where))):
        raise rj.BadInput(args.out, "output folder does not exist")
    text = json.dumps(merged, indent=1)
    # What is written reads back before it replaces anything.
    with tempfile.TemporaryDirectory() as scratch:
        check = os.path.join(scratch, "merged.json")
        with open(check, "w") as out:
            out.write(text)
        rj.load_run(check)
    rj.write_atomic(args.out, text.encode())
    if kind == "file":
        print(args.out)
    return 0


run = rj.command(PROG, main)  # rotbench-tools merge-runs (__main__.py)
