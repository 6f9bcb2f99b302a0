"""rotbench's own builds against the plain shaders, per driver and layout (scripts/plain-shader.sh).

Usage: rotbench-tools plain-report RUN.json [RUN.json ...] --out PLAIN.md [--command "..."]

Each run is one `rotbench run --plain` process: its gpu cases (the run's addressing, named in
its context) and its gpu_plain cases (each kernel's plain shader, shaders/kernels/plain/) ran
side by side, so each rotbench / plain ratio is one of medians from one process. A file's name
ends in -rN for the Nth round. A cell gives the median ratio over the rounds and their range;
the best build is, round by round, the fastest of the builds measured. Bad input: one stderr
line, exit status 2.
"""
from __future__ import annotations

import re
import statistics
from collections import defaultdict

from rotbench_tools import grouping
from rotbench_tools import markdown
from rotbench_tools import rotbench_json as rj

PROG = "rotbench-tools plain-report"
PLAIN = "gpu_plain"


def addressing_of(run: rj.Run) -> str:
    found = re.search(r"addressing=(\S+)", run.context_str("rotbench_variant"))
    if not found:
        raise rj.BadInput(run.path, "no addressing in its rotbench_variant context")
    return found.group(1)


def ratios(runs: list) -> dict:
    """(driver, kernel, layout) -> {addressing: {round: rotbench / plain}}, and the rates."""
    out = defaultdict(lambda: defaultdict(dict))
    for run in runs:
        driver = run.context_str("rotbench_driver_info")
        addressing = addressing_of(run)
        plain = [b for b in run.benchmarks.values() if b.family == PLAIN]
        if not plain:
            raise rj.BadInput(run.path, "no gpu_plain cases (not a `rotbench run --plain` run)")
        for p in plain:
            mine = run.find("gpu", p.kernel, p.layout, p.points, dim=p.dim)
            if mine is None:
                continue
            ratio = mine.median("points_per_second") / p.median("points_per_second")
            out[(driver, p.kernel, p.layout)][addressing][grouping.round_of(run)] = (
                ratio,
                mine.median("points_per_second"),
                p.median("points_per_second"),
            )
    return out


def cell(values: list) -> str:
    if not values:
        return markdown.DASH
    return f"{statistics.median(values):.2f} ({min(values):.2f}-{max(values):.2f})"


def render(runs: list, command: str | None) -> str:
    table = ratios(runs)
    addressings = sorted({a for per in table.values() for a in per})
    rows, slower = [], []
    for (driver, kernel, layout), per in sorted(table.items()):
        rounds = sorted({r for by_round in per.values() for r in by_round})
        best = [max(per[a][r][0] for a in addressings if r in per[a]) for r in rounds]
        plain_rate = [per[a][r][2] for a in addressings for r in rounds if r in per[a]]
        rows.append(
            [driver, kernel, layout, f"{statistics.median(plain_rate) * 1e-9:.3f}"]
            + [cell([per[a][r][0] for r in rounds if r in per[a]]) for a in addressings]
            + [cell(best)]
        )
        if max(best) < 1:
            slower.append(f"{kernel} {layout} on {driver} ({cell(best)})")
    verdict = (
        "In every driver and layout rotbench's best build is at least as fast as the plain "
        "shader in at least one round."
        if not slower
        else "Slower than the plain shader in every round: " + "; ".join(slower) + "."
    )
    return (
        "\n\n".join(
            [
                "# rotbench against a plain shader",
                "Each point kernel's own builds against its plain shader "
                "(`shaders/kernels/plain/`: two descriptor-bound std430 arrays typed as the "
                "layout's points, 256 invocations x 4 points strided by the workgroup size, the "
                "kernel's formula from `shaders/lib/`), "
                "both timed in one `rotbench run --plain` process. A cell is rotbench / plain in "
                "points per second: the median over the rounds, and their range in parentheses; "
                "*best* takes, round by round, the faster of the builds. Above 1 rotbench is "
                "faster.",
                "Reproduce with:\n\n" + markdown.code_block(command) if command else "",
                markdown.md_table(
                    ["driver", "kernel", "layout", "plain Gpoint/s"]
                    + [f"{a} / plain" for a in addressings]
                    + ["best / plain"],
                    rows,
                ),
                verdict,
            ]
        )
        + "\n"
    )


def main(argv) -> int:
    parser = rj.OneLineArgumentParser(prog=PROG, description=__doc__.splitlines()[0])
    parser.add_argument("runs", nargs="+", metavar="RUN.json")
    parser.add_argument("--out", required=True)
    parser.add_argument("--command", default=None)
    args = parser.parse_args(argv)
    runs = rj.load_runs(args.runs)
    rj.write_atomic(args.out, render(runs, args.command).encode())
    print(args.out)
    return 0


run = rj.command(PROG, main)  # rotbench-tools plain-report (__main__.py)
