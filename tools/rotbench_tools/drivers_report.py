"""The Vulkan implementations side by side: results/drivers/DRIVERS.md.

Usage:
    rotbench-tools drivers-report RUN.json [RUN.json ...] [--catalogue CAT.json ...] --out DIR
                      [--command "..."]

Each RUN.json is one driver's runs merged by rotbench-tools merge-runs from interleaved rounds (one
process per driver per round), so that a drift of the shared machine falls on every driver
alike. Per layout and kernel, the table gives each driver's throughput as the median of its
process medians with their range, and its fraction of the copy kernel in the same process; the
accuracy table gives each driver's max error against the kernel's bound: the point kernels
from the RUN files, the catalogue from the CAT files (one per driver, in the same
order). Above the tables, headline.png (plots.headline_figure): per point kernel and driver,
the best layout's throughput over its copy kernel beside the max error over the bound.
Written atomically; bad input: one stderr line, exit status 2.
"""
from __future__ import annotations

import math
import os
import re

import numpy as np

from rotbench_tools import grouping
from rotbench_tools import kernel_table, markdown, plots, report
from rotbench_tools import rotbench_json as rj

PROG = "rotbench-tools drivers-report"


def parse_args(argv):
    parser = rj.OneLineArgumentParser(prog=PROG, description="Compare Vulkan implementations.")
    parser.add_argument("runs", nargs="+", metavar="RUN.json")
    parser.add_argument("--catalogue", nargs="+", default=[], metavar="CAT.json")
    parser.add_argument("--out", required=True)
    parser.add_argument("--command", default=None)
    parser.add_argument("--kernels", metavar="KERNELS.json", help=kernel_table.HELP)
    return parser.parse_args(argv)


def driver_label(run: rj.Run) -> str:
    """`Mesa 25.0.7` (without the Debian revision), else the device's first word."""
    mesa = re.match(r"Mesa \d+\.\d+\.\d+", grouping.driver_of(run))
    return mesa.group(0) if mesa else run.context_str("rotbench_device").split(" ")[0]


def throughput_cell(bench: rj.Benchmark, ceiling) -> str:
    medians = bench.process_medians("points_per_second") / 1e9
    text = f"{np.median(medians):.3g}"
    if medians.size > 1:
        text += f" [{medians.min():.3g}-{medians.max():.3g}]"
    if ceiling is not None and ceiling is not bench:
        fraction = np.median(rj.fraction_of_ceiling(bench, ceiling)) * 100
        text += f" ({fraction:.0f}%)"
    return text


def clear_of_the_rest(ranges: dict) -> str:
    """Which drivers' process ranges do not overlap: the drivers in order of their medians,
    `>` where every process of the left one beat every process of the right one, `~` where
    their ranges overlap."""
    order = sorted(ranges, key=lambda label: -np.median(ranges[label]))
    text = order[0] if order else ""
    for faster, slower in zip(order, order[1:]):
        text += (" > " if ranges[faster].min() > ranges[slower].max() else " ~ ") + slower
    return text


def points_of(runs: list, layout: str) -> int:
    """The largest point count every run measured in this layout."""
    common = None
    for run in runs:
        have = {b.points for b in run.benchmarks.values() if b.layout == layout}
        common = have if common is None else common & have
    return max(common) if common else 0


def throughput_section(runs: list, labels: list) -> str:
    out = []
    layouts = [
        lay
        for lay in grouping.LAYOUT_ORDER
        if any(b.layout == lay for run in runs for b in run.benchmarks.values())
    ]
    for layout in layouts:
        points = points_of(runs, layout)
        if not points:
            continue
        kernels = sorted(
            {
                (b.dim, b.kernel)
                for run in runs
                for b in run.benchmarks.values()
                if b.layout == layout and b.points == points and b.family == "gpu"
            },
            key=lambda dk: (-dk[0], dk[1] not in ("copy", "copy2"), markdown.natural_key(dk[1])),
        )
        rows = []
        for dim, kernel in kernels:
            row = [kernel]
            ranges = {}
            for label, run in zip(labels, runs):
                bench = run.find("gpu", kernel, layout, points, dim=dim)
                row.append(throughput_cell(bench, run.ceiling_of(bench)) if bench else "")
                if bench:
                    ranges[label] = bench.process_medians("points_per_second")
            rows.append(row + [clear_of_the_rest(ranges)])
        out.append(f"### {layout}, {markdown.points_text(points)} points")
        out.append(markdown.md_table(["kernel"] + labels + ["clear of the spread"], rows))
    return "\n\n".join(out)


def gpu_benchmarks(run: rj.Run, catalogue) -> list:
    benches = list(run.benchmarks.values())
    if catalogue is not None:
        benches += list(catalogue.records.values())
    return [b for b in benches if b.family == "gpu"]


def accuracy_section(runs: list, catalogues: list, labels: list, table: dict) -> str:
    names = {}
    for run, catalogue in zip(runs, catalogues):
        for bench in gpu_benchmarks(run, catalogue):
            names.setdefault(bench.kernel, bench)
    rows = []
    for kernel, first in names.items():
        bound = kernel_table.bound(table, first)
        row = [kernel, kernel_table.bound_text(table, first)]
        for run, catalogue in zip(runs, catalogues):
            # A record kernel's bounded statistic (its mean for the fractals' pixel fraction).
            errors = [
                b.worst("bounded_err" if b.layout == rj.RECORD_LAYOUT else "max_err_eps")
                for b in gpu_benchmarks(run, catalogue)
                if b.kernel == kernel
            ]
            errors = [e for e in errors if math.isfinite(e)]
            row.append(markdown.fmt_err(max(errors), bound) if errors else "")
        rows.append(row)
    return markdown.md_table(["kernel", "bound"] + labels, rows)


def driver_rows(runs: list, labels: list) -> list:
    rows = []
    for label, run in zip(labels, runs):
        processes = max(
            (b.process_medians("points_per_second").size for b in run.benchmarks.values()),
            default=0,
        )
        rows.append(
            [
                label,
                run.context_str("rotbench_device"),
                grouping.driver_of(run) or "-",
                run.context_str("rotbench_api_version") or "-",
                str(processes),
            ]
        )
    return rows


HEADLINE_PNG = "headline.png"


def headline_figure(runs: list, labels: list, table: dict):
    """The headline figure (plots.headline_figure) with one colour per driver: per point kernel,
    each driver's fastest layout against its copy kernel, and its max error against its bound."""
    bars = []
    for label, run in zip(labels, runs):
        group = grouping.group_runs([run])[0]
        group.table = table
        bars += report.headline_bars(group, label)
    if not bars:
        return None
    return plots.headline_figure(
        bars,
        "Each point kernel's best layout against its copy ceiling, its max error against its "
        "bound, per driver",
    )


def headline_text(labels: list) -> str:
    return (
        f"![each kernel's best layout against its copy ceiling and its bound]({HEADLINE_PNG})"
        "\n\nLeft: each point kernel's fastest layout on each driver (named at its bar), its "
        "throughput over the copy kernel of that layout in the same run (1 = the copy). Right: "
        "its largest max error over every layout, over its declared bound (1 = the bound)."
    )


def render(runs: list, catalogues: list, command, table: dict, headline: bool = False) -> str:
    labels = [driver_label(run) for run in runs]
    parts = [
        "# rotbench: the Vulkan implementations side by side",
        markdown.made_by(command, [r for r in runs + catalogues if r is not None]),
        rj.partial_notes(runs + catalogues),
        "Each driver ran the same suite in interleaved rounds, one process per driver per "
        "round. Throughput is the median of the process medians in Gpoint/s, [their range], "
        "(the median fraction of the copy kernel in the same process). The last column orders the "
        "drivers by median: `>` where every process of one beat every process of the next, `~` "
        "where their ranges overlap. Errors are the largest "
        "measured over every layout, in the kernel's unit (docs/reference.md); for the fractals, "
        "the fraction of pixels whose escape count differs from float64.",
        markdown.md_table(
            ["driver", "device", "driver info", "Vulkan", "processes"], driver_rows(runs, labels)
        ),
        headline_text(labels) if headline else "",
        "## Throughput",
        throughput_section(runs, labels),
        "## Accuracy",
        accuracy_section(runs, catalogues, labels, table),
    ]
    return "\n\n".join(part for part in parts if part) + "\n"


def main(argv) -> int:
    args = parse_args(argv)
    runs = rj.load_runs(args.runs, journal_ok=True)
    if args.catalogue and len(args.catalogue) != len(runs):
        raise rj.BadInput(
            args.catalogue[0], f"{len(args.catalogue)} catalogue runs for {len(runs)} drivers"
        )
    catalogues = (
        rj.load_runs(args.catalogue, journal_ok=True) if args.catalogue else [None] * len(runs)
    )
    table = kernel_table.load(args.kernels)
    figure = headline_figure(runs, [driver_label(run) for run in runs], table)
    text = render(runs, catalogues, args.command, table, headline=figure is not None)
    os.makedirs(args.out, exist_ok=True)
    if figure is not None:
        rj.write_atomic(os.path.join(args.out, HEADLINE_PNG), plots.png_bytes(figure))
    page = os.path.join(args.out, "DRIVERS.md")
    rj.write_atomic(page, text.encode())
    print(f"{PROG}: wrote {page}")
    return 0


run = rj.command(PROG, main)  # rotbench-tools drivers-report (__main__.py)
