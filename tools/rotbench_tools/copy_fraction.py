"""Every rotation kernel against the copy kernel of its layout, per lavapipe, beside the JIT
code of both (scripts/copy-fraction.sh).

Usage: rotbench-tools copy-fraction RUN.json [RUN.json ...] --out COPY-FRACTION.md
                                    [--jit JIT.json ...] [--command "..."]

Each run is one `rotbench run` process on one driver, in its default variant and addressing: a
kernel's fraction of copy is the ratio of its median to the copy kernel's of the same layout
in the same process. A file's name ends in -rN for the Nth round; a cell gives the median over
the rounds and the range. Each JIT.json (rotbench-tools codegen --dump) holds one driver's
instruction counts of every case's compute function per 8-lane step; a driver without one is
shown without them. Bad input: one stderr line, exit status 2.
"""
from __future__ import annotations

import statistics
from collections import defaultdict

from rotbench_tools import grouping
from rotbench_tools import markdown
from rotbench_tools import rotbench_json as rj

PROG = "rotbench-tools copy-fraction"
GOAL = 95.0  # % of copy every memory-bound rotation is asked to reach


def parse_args(argv):
    parser = rj.OneLineArgumentParser(prog=PROG, description="Rotations against their copy.")
    parser.add_argument("runs", nargs="+", metavar="RUN.json")
    parser.add_argument("--out", required=True)
    parser.add_argument("--jit", action="append", default=[], metavar="JIT.json")
    parser.add_argument("--command", default=None)
    return parser.parse_args(argv)


def fractions(runs: list) -> tuple:
    """driver -> (kernel, layout) -> [% of copy per round], and each kernel's copy kernel."""
    out, copy_of = defaultdict(lambda: defaultdict(list)), {}
    for run in runs:
        driver = run.context_str("rotbench_driver_info")
        for b in run.benchmarks.values():
            if b.family == "gpu" and not b.is_ceiling:
                ceiling = run.ceiling_of(b)
                if ceiling is None:
                    raise rj.BadInput(run.path, f"{b.run_name} has no copy case beside it")
                out[driver][(b.kernel, b.layout)].append(grouping.pct_of_copy(b, run))
                copy_of[b.kernel] = ceiling.kernel
    return out, copy_of


def jit_by_driver(paths: list) -> dict:
    """driver -> (kernel, layout) -> counts of its compute function."""
    out = {}
    for path in paths:
        jit = rj.load_jit_counts(path)
        cases = {}
        for name, counts in jit.cases.items():
            family, kernel, layout, _ = name.split("/")
            if family == "gpu":
                cases[(kernel, layout)] = counts
        out[jit.context_str("rotbench_driver_info")] = cases
    return out


def code_cells(code: dict, copy: dict) -> list:
    if not code or not copy:
        return [markdown.DASH] * 4
    fp = code.get("FP arithmetic", 0) + code.get("FMA", 0)
    return [
        f"{code['total']} ({copy['total']})",
        f"{100.0 * copy['total'] / code['total']:.0f}%",
        str(fp),
        f"{code.get('stack', 0)} ({copy.get('stack', 0)}), "
        f"{code.get('backward jumps', 0)} ({copy.get('backward jumps', 0)})",
    ]


def main(argv) -> int:
    args = parse_args(argv)
    runs = rj.load_runs(args.runs)
    table, copy_of = fractions(runs)
    jit = jit_by_driver(args.jit)
    header = [
        "driver",
        "kernel",
        "layout",
        "rounds",
        "% copy [range]",
        f">= {GOAL:.0f}%",
        "instructions / 8 points (copy)",
        "copy / kernel instructions",
        "FP instructions",
        "stack accesses, loops (copy)",
    ]
    rows, below = [], defaultdict(int)
    for driver in sorted(table, key=markdown.natural_key):
        code = jit.get(driver, {})
        for (kernel, layout), pcts in sorted(table[driver].items()):
            median = statistics.median(pcts)
            reached = median >= GOAL
            if not reached:
                below[driver] += 1
            copy_kernel = copy_of[kernel]
            rows.append(
                [
                    driver,
                    kernel,
                    layout,
                    len(pcts),
                    f"{median:.1f}% [{min(pcts):.1f}-{max(pcts):.1f}]",
                    "yes" if reached else "no",
                ]
                + code_cells(code.get((kernel, layout)), code.get((copy_kernel, layout)))
            )
    intro = (
        "Each lavapipe ran every point kernel in its default variant and addressing as separate "
        "`rotbench run` processes, one per round; a cell is the median over the rounds of a "
        "kernel's % of the copy kernel of the same layout in the same process, and the range. "
        "The JIT columns count the kernel's compute function and, in brackets, its copy's, "
        "compiled at 256 x 1 so that one function is one 8-lane step "
        "(`rotbench-tools codegen --dump`); "
        "copy / kernel instructions is the fraction of copy the kernel would reach if every "
        "instruction cost the same. Generated by `rotbench-tools copy-fraction`."
    )
    summary = [
        f"- {driver}: {below.get(driver, 0)} of {len(table[driver])} below {GOAL:.0f}%"
        + ("" if driver in jit else " (this build prints no JIT code)")
        for driver in sorted(table, key=markdown.natural_key)
    ]
    markdown.write_markdown(
        PROG,
        args.out,
        "Rotations against their copy",
        intro,
        args.command,
        [markdown.md_table(header, rows), ""] + summary,
    )
    return 0


run = rj.command(PROG, main)  # rotbench-tools copy-fraction (__main__.py)
