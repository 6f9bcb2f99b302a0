"""Turn rotbench Google Benchmark JSON files into per-device Markdown reports with plots.

Usage:
    rotbench-tools report RUN.json [RUN2.json ...] [--out results] [--command "the command line"]

Runs are grouped by device and driver (context rotbench_device, rotbench_driver_info);
each group gets OUT/<slug>/REPORT.md with PNG plots beside it (OUT is --out): first
headline.png (each kernel's best layout against its copy ceiling, beside its max error against
its bound), then plots drawn as lines over two or more point counts and as bars at one. A
section the run has no data for is left out and named under "Not in this run" with the
`rotbench run` flag that brings it. When one device
name appears with more than one driver (say lavapipe on Mesa 22.3.6 and on Mesa 25.0.7),
OUT/comparison/REPORT.md compares them and every report links to it.

All inputs are validated before anything is written, and every file is written to a
temporary file in its final folder and renamed into place, so a failed or interrupted
run leaves existing reports intact. Bad input: one stderr line, exit status 2.
"""
from __future__ import annotations

import math
import os
from dataclasses import dataclass
from typing import Optional


from rotbench_tools import kernel_table
from rotbench_tools import rotbench_json as rj
from rotbench_tools.markdown import DASH, fmt, fmt_err, points_text, md_table, code_block, unique
from rotbench_tools.plots import (
    HeadlineBar,
    error_fraction,
    headline_figure,
    legend_outside,
    plain_log_ticks,
    png_bytes,
    pyplot,
    series_colour,
    with_notes,
)
from rotbench_tools.grouping import (
    COMPARISON_DIR,
    FAMILY_ORDER,
    CPU_REFERENCES,
    LAYOUT_ORDER,
    COPY_FAMILY_ORDER,
    Group,
    kernel_order,
    short_name,
    slugify,
    group_runs,
    comparison_sets,
    pct_of_copy,
)

PROG = "rotbench-tools report"


# --------------------------------------------------------------------------- grouping


# --------------------------------------------------------------------------- numbers


@dataclass
class Numbers:
    """Everything a table row shows for one benchmark; NaN marks a missing counterpart."""

    gpts: float
    gbps: float
    pct_copy: float
    pct_cpu_copy: float
    x_glm: float
    x_simd: float
    max_err: float
    rms_err: float
    bound: float
    cv: float


def ratio_of_medians(bench: rj.Benchmark, other: Optional[rj.Benchmark], counter: str) -> float:
    """Across families there is no repetition pairing, so compare medians."""
    if other is None:
        return math.nan
    return bench.median(counter) / other.median(counter)


def numbers(group: Group, bench: rj.Benchmark, run: rj.Run) -> Numbers:
    def counterpart(family, kernel):
        if family == bench.family:
            return None  # "speedup over itself" is noise in a table
        return group.find(family, kernel, bench.layout, bench.points, bench.dim, prefer=run)

    cpu_copy = group.find(
        "cpu_copy", group.ceiling(bench.dim), bench.layout, bench.points, bench.dim, prefer=run
    )
    return Numbers(
        gpts=bench.median("points_per_second") / 1e9,
        gbps=bench.median("bytes_per_second") / 1e9,
        pct_copy=pct_of_copy(bench, run),
        pct_cpu_copy=ratio_of_medians(bench, cpu_copy, "bytes_per_second") * 100.0,
        x_glm=ratio_of_medians(bench, counterpart("cpu_glm", bench.kernel), "points_per_second"),
        x_simd=ratio_of_medians(bench, counterpart("cpu_simd", bench.kernel), "points_per_second"),
        max_err=bench.worst("max_err_eps"),
        rms_err=bench.worst("rms_err_eps"),
        bound=kernel_table.bound(group.table, bench, run.context_str("rotbench_storage")),
        cv=bench.cv_percent("points_per_second"),
    )


# --------------------------------------------------------------------------- markdown


def result_table(group: Group, pairs: list, copy_header: str, with_family: bool) -> str:
    header = (["family"] if with_family else []) + [
        "kernel",
        "dim",
        "Gpoints/s (median)",
        "GB/s",
        copy_header,
        "% of CPU copy pass",
        "\u00d7 cpu_glm",
        "\u00d7 cpu_simd",
        "max err (eps\u00b7|v|)",
        "bound",
        "cv %",
    ]
    rows = []
    for bench, run in pairs:
        n = numbers(group, bench, run)
        rows.append(
            ([bench.family] if with_family else [])
            + [
                run.kernel_label(bench.kernel),
                bench.dim,
                fmt(n.gpts, ".4g"),
                fmt(n.gbps, ".4g"),
                fmt(n.pct_copy, ".1f"),
                fmt(n.pct_cpu_copy, ".1f"),
                fmt(n.x_glm, ".2f", "\u00d7"),
                fmt(n.x_simd, ".2f", "\u00d7"),
                fmt_err(n.max_err, n.bound),
                kernel_table.bound_text(group.table, bench, run.context_str("rotbench_storage")),
                fmt(n.cv, ".1f"),
            ]
        )
    return md_table(header, rows)


def workload_section(group: Group, layout: str) -> str:
    points = group.workload_points(layout)
    primary = group.at(group.primary, layout, points)
    cpu = [
        pair
        for family in FAMILY_ORDER
        if family != group.primary
        for pair in group.at(family, layout, points)
    ]
    copy_header = "% of device copy" if group.primary == "gpu" else f"% of {group.primary} copy"
    parts = [f"### {layout}, {points_text(points)} points"]
    if primary:
        parts += [f"{group.primary}:", result_table(group, primary, copy_header, False)]
    if cpu:
        parts += [
            "CPU references (% of copy: of the same family's copy):",
            result_table(group, cpu, "% of own copy", True),
        ]
    return "\n\n".join(parts)


def sweep_section(group: Group, layout: str) -> str:
    """Gpoints/s of the primary family at every point count, one row per kernel."""
    pairs = group.at(group.primary, layout)
    all_points = sorted({b.points for b, _ in pairs})
    cells = {}
    for bench, _ in pairs:
        cells.setdefault((bench.kernel, bench.dim), {})[bench.points] = (
            bench.median("points_per_second") / 1e9
        )
    rows = [
        [kernel, dim] + [fmt(values.get(p, math.nan), ".4g") for p in all_points]
        for (kernel, dim), values in cells.items()
    ]
    return f"### {layout}\n\n" + md_table(["kernel", "dim"] + [f"{p:,}" for p in all_points], rows)


# --------------------------------------------------------------------------- best variants


def largest_points(group: Group, family: str, kernel: str, also: tuple = ()) -> Optional[int]:
    """The largest point count of a family's kernel, preferring one where a family in `also`
    ran the same kernel too (a CPU counterpart to compare with)."""
    mine = {b.points for b, _ in group.entries() if b.family == family and b.kernel == kernel}
    shared = mine & {
        b.points for b, _ in group.entries() if b.family in also and b.kernel == kernel
    }
    return max(shared or mine, default=None)


def best_variant(group: Group, families, kernel: str, dim: int, points: int):
    """(bench, run) with the highest median points/s among these families and every layout at
    this point count: the variant a user of the device (or of the CPU) would pick."""
    pairs = [
        (b, r)
        for b, r in group.entries()
        if b.family in families and b.kernel == kernel and b.dim == dim and b.points == points
    ]
    return max(pairs, key=lambda pair: pair[0].median("points_per_second"), default=None)


def best_variants(group: Group) -> list:
    """Per primary-family kernel: (kernel, dim, points, best device pair, best CPU pair)."""
    kernels = sorted(
        {(b.kernel, b.dim, b.is_ceiling) for b, _ in group.entries() if b.family == group.primary},
        key=lambda k: (-k[1], not k[2], k[0]),
    )
    rows = []
    for kernel, dim, is_ceiling in kernels:
        cpu_families = (
            ["cpu_copy"] if is_ceiling else [f for f in CPU_REFERENCES if f != group.primary]
        )
        points = largest_points(group, group.primary, kernel, also=tuple(cpu_families))
        device = best_variant(group, [group.primary], kernel, dim, points)
        cpu = best_variant(group, cpu_families, kernel, dim, points)
        rows.append((kernel, dim, points, device, cpu))
    return rows


def best_variant_section(group: Group) -> str:
    """Goal-style ratios for each kernel's best variant: against the device copy of its layout,
    the CPU copy pass over the same bytes, and the best CPU reference (any family, any layout)."""
    if group.primary != "gpu":
        return ""
    rows = []
    for kernel, dim, points, (bench, run), cpu in best_variants(group):
        n = numbers(group, bench, run)
        cpu_bench = cpu[0] if cpu else None
        gather = group.find("cpu_gather", group.ceiling(dim), bench.layout, points, dim, prefer=run)
        pct_gather = ratio_of_medians(bench, gather, "bytes_per_second") * 100.0
        rows.append(
            [
                kernel,
                dim,
                f"{points:,}",
                bench.layout,
                fmt(n.gpts, ".3g"),
                fmt(n.gbps, ".3g"),
                fmt(n.pct_copy, ".0f"),
                fmt(pct_gather, ".0f"),
                fmt(n.pct_cpu_copy, ".0f"),
                f"{cpu_bench.family} {cpu_bench.layout}" if cpu_bench else DASH,
                fmt(_gpts(cpu_bench), ".3g"),
                fmt(ratio_of_medians(bench, cpu_bench, "points_per_second"), ".2f", "\u00d7"),
            ]
        )
    table = md_table(
        [
            "kernel",
            "dim",
            "points",
            "best layout",
            "Gpoints/s",
            "GB/s",
            "% of device copy (same layout)",
            "% of gather/scatter copy (same bytes)",
            "% of CPU copy pass (same bytes)",
            "best CPU reference",
            "its Gpoints/s",
            "device \u00d7 CPU",
        ],
        rows,
    )
    return "\n\n".join(
        [
            "The fastest layout of each kernel on the device at its largest point count with a CPU "
            "counterpart, against: the device's copy kernel in that layout (its ceiling); the "
            "gather/scatter copy over the same bytes (cpu_gather, where the CPU has AVX-512: a "
            "plain loop of one 8-lane gather and one scatter per 8 elements, the instruction class "
            "llvmpipe emits for every load and store; a reference rate, not a bound, since code "
            "that overlaps more gathers can beat it); the CPU copy pass (memcpy) over the same "
            "bytes, the CPU's ceiling. Then the fastest native CPU reference of the same kernel in "
            "any layout (for the copy kernels: the CPU copy pass). Plot: `best-variants.png`.",
            table,
            access_rate_text(group),
        ]
    )


def headline_bars(group: Group, series: str) -> list:
    """The headline figure's bars of a group (plots.headline_figure): per point kernel of the
    primary family, the best variant's (best_variants) fraction of its layout's copy kernel,
    beside the kernel's largest max error over every layout and point count as a fraction of
    its declared bound."""
    storage = group.runs[0].context_str("rotbench_storage") if group.runs else ""
    bars = []
    for kernel, dim, _, (bench, run), _ in best_variants(group):
        if bench.is_ceiling:
            continue  # a copy over itself is 1, and copies have no error
        errors = [
            b.worst("max_err_eps")
            for b, _ in group.entries()
            if b.family == group.primary and b.kernel == kernel and b.dim == dim
        ]
        errors = [e for e in errors if math.isfinite(e)]
        bars.append(
            HeadlineBar(
                kernel,
                series,
                pct_of_copy(bench, run) / 100.0 if run.ceiling_of(bench) else math.nan,
                error_fraction(
                    max(errors, default=math.nan),
                    kernel_table.bound(group.table, bench, storage or "float32"),
                ),
                bench.layout,
            )
        )
    return bars


PLAIN_FAMILY = "gpu_plain"  # `rotbench run --plain`: each kernel's plain shader


def plain_section(group: Group) -> str:
    """rotbench's own build of each kernel against its plain shader (family gpu_plain) in the
    same layout, from the same process: the claim that no simpler shader does the work faster."""
    plain = sorted(
        (pair for pair in group.entries() if pair[0].family == PLAIN_FAMILY),
        key=lambda pair: (kernel_order(pair[0]), LAYOUT_ORDER.index(pair[0].layout)),
    )
    rows = []
    for bench, run in plain:
        mine = group.find("gpu", bench.kernel, bench.layout, bench.points, bench.dim, prefer=run)
        if mine is None:
            continue
        ratio = ratio_of_medians(mine, bench, "points_per_second")
        rows.append(
            [
                bench.kernel,
                bench.layout,
                f"{bench.points:,}",
                fmt(_gpts(mine), ".3g"),
                fmt(mine.cv_percent(), ".1f", "%"),
                fmt(_gpts(bench), ".3g"),
                fmt(bench.cv_percent(), ".1f", "%"),
                fmt(ratio, ".2f", "\u00d7"),
            ]
        )
    if not rows:
        return ""
    return "\n\n".join(
        [
            "Each kernel's own build (the run's addressing and variant) against its plain "
            "shader (`shaders/kernels/plain/`: descriptor-bound arrays typed as the layout's "
            "points, 256 invocations x 4 points, the same formula), timed in the same process. "
            "A ratio below 1 is a simpler shader doing the same work faster; the spread (CV of "
            "the repetitions) says how far below 1 is noise.",
            md_table(
                [
                    "kernel",
                    "layout",
                    "points",
                    "rotbench Gpoints/s",
                    "rotbench CV",
                    "plain Gpoints/s",
                    "plain CV",
                    "rotbench / plain",
                ],
                rows,
            ),
        ]
    )


def access_rate_text(group: Group) -> str:
    """Copy throughput as 32-bit elements moved per second: on llvmpipe every element is one
    lane of a gather or scatter (docs/performance.md), so this rate, not bytes, is its limit."""
    copies = sorted(
        (
            b
            for b, _ in group.entries()
            if b.family in COPY_FAMILY_ORDER
            and b.is_ceiling
            and b.points == largest_points(group, b.family, b.kernel, also=("cpu_copy",))
        ),
        key=lambda b: (COPY_FAMILY_ORDER.index(b.family), -b.dim, b.layout),
    )
    if not copies:
        return ""
    rates = "; ".join(
        f"{b.family} {b.kernel} {b.layout} {b.median('bytes_per_second') / 4e9:.2f}" for b in copies
    )
    return (
        "32-bit elements read + written per second by the copy kernels (G/s, largest point "
        f"count): {rates}. A device whose copies move about the same number of elements "
        "per second in layouts of different widths is limited by its per-element memory "
        "instructions, not by bytes (llvmpipe's code: rotbench's docs/performance.md)."
    )


def context_rows(group: Group) -> list:
    """Context facts; differing values across a group's files are all shown."""
    items = [
        ("Device", "rotbench_device"),
        ("Device type", "rotbench_device_type"),
        ("Driver", "rotbench_driver_name"),
        ("Driver info", "rotbench_driver_info"),
        ("Vulkan API version", "rotbench_api_version"),
        ("Subgroup size", "rotbench_subgroup_size"),
        ("Float controls", "rotbench_float_controls"),
        ("Rounding of the kernels", "rotbench_rounding_mode"),
        ("CPU model", "rotbench_cpu_model"),
        ("CPU caches (bytes, as reported)", "rotbench_cpu_caches"),
        ("LP_NUM_THREADS", "rotbench_lp_num_threads"),
        ("Compiler", "rotbench_compiler"),
        ("Build type", "rotbench_build_type"),
        ("Git commit", "rotbench_git_commit"),
        ("rotbench version", "rotbench_version"),
        ("Point-kernel variant", "rotbench_variant"),
        ("Timing", "rotbench_timing"),
        ("Timestamp period (ns)", "rotbench_timestamp_period_ns"),
        ("Memory", "rotbench_memory"),
        ("Date", "date"),
        ("Host", "host_name"),
        ("CPUs", "num_cpus"),
    ]
    rows = [
        [label, "; ".join(unique(run.context_str(key) for run in group.runs)) or DASH]
        for label, key in items
    ]
    declared = {
        f"{name}: {d.get('declaration')}, shader sha256 {d.get('shader_sha256')}"
        for run in group.runs
        for name, d in run.declared().items()
    }
    if declared:
        rows.append(["Declared kernels (--kernel-file)", "; ".join(sorted(declared))])
    return rows


def command_text(group: Group, command: Optional[str]) -> str:
    if command:
        return command
    return "\n".join(unique(run.context_str("rotbench_command") for run in group.runs))


def legend(group: Group) -> str:
    device = group.primary
    return "\n".join(
        [
            "- Gpoints/s, GB/s: median over repetitions of points_per_second / bytes_per_second.",
            f"- % of device copy: median over repetitions of bytes/s divided by the {device} copy "
            "(3D) or copy2 (2D) of the same layout and points at the same repetition, i.e. the "
            "share of the bandwidth a pure copy reaches; stable across processes.",
            "- % of CPU copy pass: median bytes/s over the median bytes/s of cpu_copy with the "
            "same layout, points and dim.",
            "- \u00d7 cpu_glm, \u00d7 cpu_simd: median points/s over that of the same kernel, "
            "layout and points on the CPU reference.",
            "- max err: max_err_eps, in units of eps\u00b7|v| with eps = 2^-23; bold when above "
            "the kernel's declared bound.",
            "- cv %: standard deviation over mean of points/s across repetitions.",
            f"- {DASH}: no counterpart benchmark in the input (or fewer than 2 repetitions).",
        ]
    )


def absent_lines(group: Group) -> list:
    """One sentence per section this run has no data for, naming the `rotbench run` flag that
    brings it."""
    lines = []
    counts = point_counts(group)
    if len(counts) < 2:
        lines.append(
            f"Point-count sweep: the run measured one point count ({points_text(counts[0])}); "
            "`--sweep` (2^12 to 2^26 in powers of 4) or several `--points` "
            "(`--points 64Ki,1Mi,16Mi`) bring the sweep table and plots."
            if counts
            else "Point-count sweep: the run measured no point kernel."
        )
    if group.primary == "gpu" and not has_family(group, CPU_REFERENCES + ("cpu_copy",)):
        lines.append(
            f"CPU references and the CPU copy pass: {NO_CPU}; without it `rotbench run` "
            "measures cpu_simd, cpu_glm and cpu_copy beside the device."
        )
    if group.primary == "gpu" and not has_family(group, (PLAIN_FAMILY,)):
        lines.append(
            "Against a plain shader: `--plain` also runs each kernel's plain shader "
            "(family gpu_plain)."
        )
    return lines


def headline_text(plots: list) -> str:
    if not any(name == HEADLINE_PNG for name, _, _ in plots):
        return ""
    return (
        "## At a glance\n\n"
        f"![each kernel's best layout against its copy ceiling and its bound]({HEADLINE_PNG})"
        "\n\nLeft: each point kernel's fastest layout (named at its bar) at its largest point "
        "count, its throughput over the copy kernel of that layout in the same run (1 = the "
        "copy). Right: its largest max error over every layout and point count, over its "
        "declared bound (1 = the bound)."
    )


def render_report(group: Group, plots: list, command: Optional[str], comparison_link: bool) -> str:
    cmd = command_text(group, command)
    sweep = len(point_counts(group)) > 1
    absent = absent_lines(group)
    pictures = [(name, title) for name, _, title in plots if name != HEADLINE_PNG]
    plain = plain_section(group)
    parts = [
        f"# rotbench: {group.device} \u2014 {group.driver}",
        "Inputs: " + ", ".join(f"`{run.path}`" for run in group.runs),
        rj.partial_notes(group.runs),
        "## Command\n\n" + (code_block(cmd) if cmd else f"{DASH} (not recorded)"),
        "## Context\n\n" + md_table(["", ""], context_rows(group)),
        headline_text(plots),
        "## How to read the tables\n\n" + legend(group),
        "## Results at the largest point count\n\n"
        + "\n\n".join(workload_section(group, layout) for layout in group.layouts()),
        (
            f"## Point-count sweep ({group.primary}, Gpoints/s)\n\n"
            + "\n\n".join(sweep_section(group, layout) for layout in group.layouts())
            if sweep
            else ""
        ),
        "## Best variant per kernel against the ceilings\n\n"
        + (best_variant_section(group) or f"{DASH} (no device runs)"),
        ("## Against a plain shader\n\n" + plain) if plain else "",
        "## Plots\n\n"
        + (
            "\n\n".join(f"![{title}]({name})" for name, title in pictures)
            or f"{DASH} (nothing to plot)"
        ),
        ("## Not in this run\n\n" + "\n".join(f"- {line}" for line in absent)) if absent else "",
    ]
    if comparison_link:
        parts.append(
            "## Driver comparison\n\nOther drivers of this device: see "
            f"[the driver comparison](../{COMPARISON_DIR}/REPORT.md)."
        )
    failed = failed_lines(group)
    if failed:
        parts.append("## Failed benchmarks\n\n" + failed)
    return "\n\n".join(part for part in parts if part) + "\n"


def failed_lines(group: Group) -> str:
    return "\n".join(
        f"- `{name}`: {message}"
        for run in group.runs
        for name, message in sorted(run.failed.values())
    )


# --------------------------------------------------------------------------- plots
#
# Every plot takes its form from its data: over two or more point counts, lines against the
# point count; at one point count, bars per kernel. Each legend entry is something drawn, and a
# comparison the data lacks is said under the plot's title (plots.with_notes).


def series(pairs: list) -> tuple:
    ordered = sorted(pairs, key=lambda pair: pair[0].points)
    return (
        [b.points for b, _ in ordered],
        [b.median("points_per_second") / 1e9 for b, _ in ordered],
    )


def point_counts(group: Group, layout: Optional[str] = None) -> list:
    """The primary family's point counts (of one layout): two or more make a sweep."""
    return sorted(
        {
            b.points
            for b, _ in group.entries()
            if b.family == group.primary and (layout is None or b.layout == layout)
        }
    )


def throughput_axes(ax, title: str, xlabel: str, notes: tuple = ()) -> None:
    """Log-log Gpoints/s against points, gridded, legend outside."""
    ax.set_xscale("log", base=2)
    ax.set_yscale("log")
    plain_log_ticks(ax)
    with_notes(ax, title, list(notes))
    ax.set_xlabel(xlabel)
    ax.set_ylabel("throughput (Gpoints/s, median)")
    ax.grid(True, which="both", alpha=0.3)
    legend_outside(ax)


def has_family(group: Group, families) -> bool:
    return any(b.family in families for b, _ in group.entries())


NO_CPU = "the run had `--no-cpu`"


def cpu_reference_note(group: Group, layout: str, dim: int, missing: list, every: int) -> str:
    """Why `missing` (kernel names) of a layout and dim have no CPU reference beside them."""
    if not missing:
        return ""
    if not has_family(group, CPU_REFERENCES):
        return f"no CPU reference: {NO_CPU}"
    if layout and len(missing) == every:
        return (
            f"no CPU reference in {layout} for {dim}D: the CPU references run where their layout "
            "is natural, cpu_glm on packed 3D and padded 2D points, cpu_simd on soa"
        )
    where = f" in {layout}" if layout else ""
    declared = {name for run in group.runs for name in run.declared()}
    if set(missing) <= declared:
        return (
            f"no CPU reference for {', '.join(missing)}: a kernel declared in a file brings "
            "none, and is checked against the float64 oracle alone"
        )
    return f"no CPU reference for {', '.join(missing)}{where}: cpu_simd and cpu_glm did not run it"


def one_reason(notes: list) -> list:
    """The notes, with those that --no-cpu explains said once."""
    if sum(1 for note in notes if note.endswith(NO_CPU)) < 2:
        return notes
    rest = [note for note in notes if note and not note.endswith(NO_CPU)]
    return [f"no CPU reference and no CPU copy pass: {NO_CPU}"] + rest


def cpu_copy_note(group: Group) -> str:
    return "" if has_family(group, ("cpu_copy",)) else f"no CPU copy pass: {NO_CPU}"


def best_cpu(group: Group, kernel: str, layout: str, points: int, dim: int):
    """The fastest CPU reference of a kernel in this layout at these points, or None."""
    found = [
        group.find(family, kernel, layout, points, dim)
        for family in CPU_REFERENCES
        if family != group.primary
    ]
    found = [b for b in found if b is not None]
    return max(found, key=lambda b: b.median("points_per_second"), default=None)


def throughput_bars(ax, group: Group, layout: str, dim: int, points: int) -> None:
    """One point count: per kernel its Gpoints/s, its layout's copy ceiling, the CPU copy pass
    over the same bytes and its best CPU reference in the same layout."""
    kernels = [b for b, _ in group.at(group.primary, layout, points) if b.dim == dim]
    kernels = [b for b in kernels if not b.is_ceiling] or kernels
    ceiling = group.ceiling(dim)
    copy = _gpts(group.find(group.primary, ceiling, layout, points, dim))
    cpu_copy = _gpts(group.find("cpu_copy", ceiling, layout, points, dim))
    cpu = [best_cpu(group, b.kernel, layout, points, dim) for b in kernels]
    values = {
        f"{group.primary} kernel": [_gpts(b) for b in kernels],
        f"{group.primary} {ceiling} (copy ceiling)": [copy] * len(kernels),
        "CPU copy pass (same bytes)": (
            [cpu_copy] * len(kernels) if group.primary != "cpu_copy" else []
        ),
        "best CPU reference (same layout)": [_gpts(b) for b in cpu],
    }
    # Bars on a linear axis from zero: their lengths are the throughputs, so ratios read true.
    grouped_bars(ax, [b.kernel for b in kernels], values, log=False)
    missing = [b.kernel for b, c in zip(kernels, cpu) if c is None and not b.is_ceiling]
    notes = [cpu_reference_note(group, layout, dim, missing, len(kernels)), cpu_copy_note(group)]
    with_notes(ax, f"{layout}, {dim}D points, {points:,} points", one_reason(notes))
    ax.set_ylabel("throughput (Gpoints/s, median)")
    ax.set_xlabel("kernel")
    legend_outside(ax)


def throughput_lines(ax, group: Group, layout: str, dim: int) -> None:
    """A sweep: Gpoints/s vs points per kernel, with the device and CPU copy ceilings."""
    pairs = [p for p in group.at(group.primary, layout) if p[0].dim == dim]
    for kernel in sorted({b.kernel for b, _ in pairs if not b.is_ceiling}):
        ax.plot(*series([p for p in pairs if p[0].kernel == kernel]), marker="o", label=kernel)
    ceiling = [p for p in pairs if p[0].kernel == group.ceiling(dim)]
    if ceiling:
        ax.plot(
            *series(ceiling),
            "k--",
            marker="s",
            linewidth=2,
            label=f"{group.primary} {group.ceiling(dim)} (ceiling)",
        )
    cpu_copy = [p for p in group.at("cpu_copy", layout) if p[0].dim == dim]
    if cpu_copy and group.primary != "cpu_copy":
        ax.plot(
            *series(cpu_copy),
            color="grey",
            linestyle="-.",
            marker="D",
            linewidth=2,
            label="CPU copy pass",
        )
    notes = [cpu_copy_note(group)] if group.primary != "cpu_copy" else []
    throughput_axes(ax, f"{layout}, {dim}D points", "points per dispatch", notes)


def plot_throughput(group: Group, layout: str):
    """Per dimension: lines over a sweep of point counts, bars at one point count."""
    pairs = group.at(group.primary, layout)
    dims = sorted({b.dim for b, _ in pairs}, reverse=True)
    if not dims:
        return None
    counts = point_counts(group, layout)
    plt = pyplot()
    fig, axes = plt.subplots(1, len(dims), figsize=(6.4 * len(dims), 4.8), squeeze=False)
    for ax, dim in zip(axes[0], dims):
        if len(counts) > 1:
            throughput_lines(ax, group, layout, dim)
        else:
            throughput_bars(ax, group, layout, dim, counts[0])
    what = "Throughput vs points" if len(counts) > 1 else "Throughput per kernel"
    fig.suptitle(f"{what} \u2014 {short_name(group.device)}, {short_name(group.driver)}")
    fig.tight_layout()
    return fig


def common_points(group: Group, layout: str) -> Optional[int]:
    """The largest point count where a primary kernel also ran on a CPU reference."""
    best = None
    for bench, run in group.at(group.primary, layout):
        if bench.is_ceiling:
            continue
        if any(
            group.find(f, bench.kernel, layout, bench.points, bench.dim, prefer=run)
            for f in CPU_REFERENCES
            if f != group.primary
        ):
            best = max(best or 0, bench.points)
    return best


def grouped_bars(ax, labels: list, series_by_name: dict, log: bool) -> None:
    """Side-by-side bars per label, one colour per series name in every subplot.

    Series without any value are dropped (no empty slots, no legend entry); a missing single
    value leaves its bar out rather than drawing it as zero.
    """
    drawable = {
        name: values
        for name, values in series_by_name.items()
        if any(math.isfinite(v) and (v > 0 or not log) for v in values)
    }
    width = 0.8 / max(1, len(drawable))
    for i, (name, values) in enumerate(drawable.items()):
        xs = [x + (i - (len(drawable) - 1) / 2) * width for x in range(len(labels))]
        keep = [(x, v) for x, v in zip(xs, values) if math.isfinite(v) and (v > 0 or not log)]
        ax.bar(
            [x for x, _ in keep],
            [v for _, v in keep],
            width,
            label=name,
            color=series_colour(name, list(series_by_name).index(name)),
        )
    ax.set_xticks(range(len(labels)))
    ax.set_xticklabels(labels, rotation=30, ha="right")
    ax.set_xlim(-0.5, len(labels) - 0.5)
    if log:
        ax.set_yscale("log")
        plain_log_ticks(ax)
    ax.grid(True, axis="y", which="both", alpha=0.3)


def plot_device_vs_cpu(group: Group):
    """Device and CPU reference Gpoints/s per kernel at the largest common point count."""
    layouts = [(layout, common_points(group, layout)) for layout in group.layouts()]
    layouts = [(layout, p) for layout, p in layouts if p]
    if not layouts:
        return None
    plt = pyplot()
    fig, axes = plt.subplots(1, len(layouts), figsize=(6.4 * len(layouts), 4.8), squeeze=False)
    families = [group.primary] + [f for f in CPU_REFERENCES if f != group.primary]
    for ax, (layout, points) in zip(axes[0], layouts):
        kernels = [b for b, _ in group.at(group.primary, layout, points) if not b.is_ceiling]
        values = {
            f: [_gpts(group.find(f, b.kernel, layout, points, b.dim)) for b in kernels]
            for f in families
        }
        grouped_bars(ax, [b.kernel for b in kernels], values, log=True)
        notes = [
            cpu_reference_note(
                group,
                layout,
                dim,
                [
                    b.kernel
                    for b in kernels
                    if b.dim == dim and best_cpu(group, b.kernel, layout, points, dim) is None
                ],
                sum(1 for b in kernels if b.dim == dim),
            )
            for dim in sorted({b.dim for b in kernels}, reverse=True)
        ]
        with_notes(ax, f"{layout}, {points:,} points", notes)
        ax.set_ylabel("throughput (Gpoints/s, median, log)")
        ax.set_xlabel("kernel")
        legend_outside(ax)
    fig.suptitle(
        f"Device vs CPU references \u2014 {short_name(group.device)}, "
        f"{short_name(group.driver)}"
    )
    fig.tight_layout()
    return fig


def _gpts(bench: Optional[rj.Benchmark]) -> float:
    return math.nan if bench is None else bench.median("points_per_second") / 1e9


def draw_bounds(ax, bounds: list) -> None:
    """A red bar across each kernel's slot at its declared bound; one legend entry."""
    label = "declared bound"
    for x, bound in enumerate(bounds):
        if math.isfinite(bound) and bound > 0:
            ax.hlines(bound, x - 0.45, x + 0.45, colors="red", linewidth=2, label=label)
            label = None


def plot_accuracy(group: Group):
    """Max and RMS error per kernel against its declared bound (log y)."""
    layouts = [(layout, group.workload_points(layout)) for layout in group.layouts()]
    layouts = [
        (layout, p, [b for b, _ in group.at(group.primary, layout, p) if not b.is_ceiling])
        for layout, p in layouts
    ]
    layouts = [item for item in layouts if item[2]]
    if not layouts:
        return None
    plt = pyplot()
    fig, axes = plt.subplots(1, len(layouts), figsize=(6.4 * len(layouts), 4.8), squeeze=False)
    for ax, (layout, points, kernels) in zip(axes[0], layouts):
        grouped_bars(
            ax,
            [b.kernel for b in kernels],
            {
                "max err": [b.worst("max_err_eps") for b in kernels],
                "RMS err": [b.worst("rms_err_eps") for b in kernels],
            },
            log=True,
        )
        draw_bounds(ax, [kernel_table.bound(group.table, b) for b in kernels])
        ax.set_title(f"{group.primary}, {layout}, {points:,} points")
        ax.set_ylabel("error (eps\u00b7|v|, eps = 2^-23, log)")
        ax.set_xlabel("kernel (bars missing where the error is 0)")
        legend_outside(ax)
    fig.suptitle(
        f"Accuracy vs float64 oracle \u2014 {short_name(group.device)}, "
        f"{short_name(group.driver)}"
    )
    fig.tight_layout()
    return fig


def cache_edge(group: Group, dim: int) -> Optional[tuple]:
    """(last point count in cache, first out of it) where the CPU copy pass of this dimension
    loses the most throughput between consecutive point counts, if it loses over a quarter."""
    pairs = [p for p in group.entries() if p[0].family == "cpu_copy" and p[0].dim == dim]
    best = max(pairs, key=lambda p: p[0].median("points_per_second"), default=None)
    if best is None:
        return None
    xs, ys = series([p for p in pairs if p[0].layout == best[0].layout])
    drops = [(ys[i + 1] / ys[i], xs[i], xs[i + 1]) for i in range(len(xs) - 1)]
    worst = min(drops, default=None)
    return (worst[1], worst[2]) if worst and worst[0] < 0.75 else None


def best_variant_lines(ax, group: Group, rows: list, dim: int) -> None:
    """A sweep: each kernel's best device layout (solid) and best CPU reference (dashed, same
    colour) against points, with the measured CPU cache edge."""
    for i, (kernel, _, _, (device, _), cpu) in enumerate(rows):
        colour = "black" if device.is_ceiling else f"C{i % 10}"
        ax.plot(
            *series([p for p in group.at(group.primary, device.layout) if p[0].kernel == kernel]),
            color=colour,
            marker="o",
            linewidth=2.5 if device.is_ceiling else 1.5,
            label=f"{kernel} {device.layout}" + (" (device ceiling)" if device.is_ceiling else ""),
        )
        if cpu:
            ax.plot(
                *series(
                    [
                        p
                        for p in group.at(cpu[0].family, cpu[0].layout)
                        if p[0].kernel == cpu[0].kernel and p[0].dim == dim
                    ]
                ),
                color="grey" if device.is_ceiling else colour,
                linestyle="--",
                marker="x",
                linewidth=2.5 if device.is_ceiling else 1.5,
                label=f"{cpu[0].family} {cpu[0].kernel} {cpu[0].layout}",
            )
    edge = cache_edge(group, dim)
    if edge:
        ax.axvspan(*edge, color="tab:red", alpha=0.08, label="CPU copy leaves the cache (measured)")
    missing = [r[0] for r in rows if not r[4] and not r[3][0].is_ceiling]
    notes = [cpu_reference_note(group, "", dim, missing, len(rows))]
    title = f"{dim}D points: best device layout vs best CPU reference"
    throughput_axes(ax, title, "points", notes)


def best_variant_bars(ax, group: Group, rows: list, dim: int) -> None:
    """One point count: per kernel its best device layout, that layout's copy ceiling, the CPU
    copy pass over the same bytes and the best CPU reference in any layout."""
    ceiling = group.ceiling(dim)

    def at(family, row):
        _, _, points, (device, _), _ = row
        return _gpts(group.find(family, ceiling, device.layout, points, dim))

    kernel_rows = [r for r in rows if not r[3][0].is_ceiling]
    values = {
        f"{group.primary} kernel, best layout": [_gpts(r[3][0]) for r in rows],
        f"{group.primary} {ceiling} (copy ceiling, same layout)": [
            math.nan if r[3][0].is_ceiling else at(group.primary, r) for r in rows
        ],
        "CPU copy pass (same bytes)": [at("cpu_copy", r) for r in rows],
        "best CPU reference (any layout)": [
            math.nan if r[3][0].is_ceiling else _gpts(r[4][0] if r[4] else None) for r in rows
        ],
    }
    labels = [f"{r[0]} ({r[3][0].layout})" for r in rows]
    grouped_bars(ax, labels, values, log=False)  # linear from zero, as throughput_bars
    missing = [r[0] for r in kernel_rows if not r[4]]
    notes = [cpu_reference_note(group, "", dim, missing, len(kernel_rows)), cpu_copy_note(group)]
    points = sorted({r[2] for r in rows})
    with_notes(
        ax,
        f"{dim}D points at {', '.join(f'{p:,}' for p in points)}: best device layout",
        one_reason(notes),
    )
    ax.set_ylabel("throughput (Gpoints/s, median)")
    ax.set_xlabel("kernel (its best layout)")
    legend_outside(ax)


def plot_best_variants(group: Group):
    """Each kernel's best device layout beside both ceilings and its best CPU reference: lines
    over a sweep of point counts, bars at one."""
    rows = best_variants(group) if group.primary == "gpu" else []
    dims = sorted({dim for _, dim, _, _, _ in rows}, reverse=True)
    if not dims:
        return None
    sweep = len(point_counts(group)) > 1
    plt = pyplot()
    fig, axes = plt.subplots(1, len(dims), figsize=(6.4 * len(dims), 4.8), squeeze=False)
    for ax, dim in zip(axes[0], dims):
        mine = [r for r in rows if r[1] == dim]
        (best_variant_lines if sweep else best_variant_bars)(ax, group, mine, dim)
    fig.suptitle(f"Best variants \u2014 {short_name(group.device)}, {short_name(group.driver)}")
    fig.tight_layout()
    return fig


HEADLINE_PNG = "headline.png"


def plot_headline(group: Group):
    """The report's question in one picture (plots.headline_figure)."""
    bars = headline_bars(group, short_name(group.driver))
    if not bars:
        return None
    return headline_figure(
        bars,
        f"{short_name(group.device)}, {short_name(group.driver)}: each kernel's best layout "
        "against its copy ceiling, its max error against its bound",
    )


def report_figures(group: Group) -> list:
    """(file name, matplotlib Figure, title) of every plot that has data, the headline first."""
    sweep = len(point_counts(group)) > 1
    candidates = [(HEADLINE_PNG, plot_headline(group), "Best layout per kernel: copy and bound")]
    candidates += [
        (
            f"throughput-{slugify(layout)}.png",
            plot_throughput(group, layout),
            (
                f"Throughput vs points, {layout}"
                if len(point_counts(group, layout)) > 1
                else f"Throughput per kernel, {layout}, with both copy ceilings"
            ),
        )
        for layout in group.layouts()
    ]
    candidates += [
        (
            "best-variants.png",
            plot_best_variants(group),
            (
                "Best variants vs points, with both ceilings"
                if sweep
                else "Best variant per kernel, with both ceilings"
            ),
        ),
        (
            "device-vs-cpu.png",
            plot_device_vs_cpu(group),
            "Device vs CPU references at the largest common point count",
        ),
        ("accuracy.png", plot_accuracy(group), "Max and RMS error vs bound"),
    ]
    return [(name, fig, title) for name, fig, title in candidates if fig is not None]


def report_plots(group: Group) -> list:
    """(file name, PNG bytes, title) of every plot that has data, the headline first."""
    return [(name, png_bytes(fig), title) for name, fig, title in report_figures(group)]


# --------------------------------------------------------------------------- comparison


def comparison_points(groups: list, layout: str) -> Optional[int]:
    """The largest point count every driver ran for this layout."""
    sets = [{b.points for b, _ in g.at(g.primary, layout)} for g in groups]
    common = set.intersection(*sets) if sets else set()
    return max(common) if common else None


def comparison_cells(groups: list, layout: str, points: int):
    """kernel -> per-driver (Gpoints/s, % of copy), NaN where a driver lacks the kernel."""
    kernels, ceilings = {}, set()
    for index, group in enumerate(groups):
        for bench, run in group.at(group.primary, layout, points):
            kernels.setdefault((bench.dim, bench.kernel), [(math.nan, math.nan)] * len(groups))[
                index
            ] = (bench.median("points_per_second") / 1e9, pct_of_copy(bench, run))
            if bench.is_ceiling:
                ceilings.add(bench.kernel)
    return sorted(kernels.items(), key=lambda kv: (-kv[0][0], kv[0][1] not in ceilings, kv[0][1]))


def comparison_section(device: str, groups: list) -> tuple:
    """Markdown and one PNG comparing the drivers of one device."""
    drivers = [short_name(g.driver) for g in groups]
    layouts = [
        layout
        for layout in unique(x for g in groups for x in g.layouts())
        if comparison_points(groups, layout)
    ]
    links = ", ".join(f"[{g.driver}](../{g.slug}/REPORT.md)" for g in groups)
    parts = [f"## {device}", f"Reports: {links}"]
    for layout in layouts:
        points = comparison_points(groups, layout)
        header = (
            ["kernel"]
            + [f"Gpoints/s {d}" for d in drivers]
            + [f"% of copy {d}" for d in drivers]
            + [f"{drivers[-1]} / {drivers[0]}"]
        )
        rows = [
            [kernel]
            + [fmt(g, ".4g") for g, _ in cells]
            + [fmt(c, ".1f") for _, c in cells]
            + [fmt(cells[-1][0] / cells[0][0], ".2f", "\u00d7")]
            for (_, kernel), cells in comparison_cells(groups, layout, points)
        ]
        parts += [f"### {layout}, {points_text(points)} points", md_table(header, rows)]
    name = f"comparison-{slugify(device)}.png"
    png = plot_comparison(device, groups, layouts) if layouts else None
    if png:
        parts.append(f"![Gpoints/s per kernel and driver, {device}]({name})")
    return "\n\n".join(parts), ([(name, png)] if png else [])


def plot_comparison(device: str, groups: list, layouts: list) -> bytes:
    plt = pyplot()
    fig, axes = plt.subplots(1, len(layouts), figsize=(6.4 * len(layouts), 4.8), squeeze=False)
    for ax, layout in zip(axes[0], layouts):
        points = comparison_points(groups, layout)
        cells = comparison_cells(groups, layout, points)
        values = {short_name(g.driver): [c[i][0] for _, c in cells] for i, g in enumerate(groups)}
        grouped_bars(ax, [kernel for (_, kernel), _ in cells], values, log=False)
        ax.set_title(f"{layout}, {points:,} points")
        ax.set_ylabel("throughput (Gpoints/s, median)")
        ax.set_xlabel("kernel")
        legend_outside(ax, title="driver")
    fig.suptitle(f"Driver comparison \u2014 {device}")
    fig.tight_layout()
    return png_bytes(fig)


def render_comparison(sets: list) -> tuple:
    parts = [
        "# rotbench driver comparison",
        "Gpoints/s are raw medians from different processes, which can differ up to 2x "
        "on a shared machine; % of copy (median of bytes/s over the same run's copy "
        "ceiling, per repetition) is the like-for-like figure.",
    ]
    files = []
    for device, groups in sets:
        text, pngs = comparison_section(device, groups)
        parts.append(text)
        files += pngs
    return "\n\n".join(parts) + "\n", files


# --------------------------------------------------------------------------- writing


def plan(groups: list, out: str, command: Optional[str]) -> list:
    """Every (path, bytes) to write, computed before anything touches the disk.

    Plots come before the REPORT.md that shows them, so a reader never sees a report
    pointing at a picture that is not there yet.
    """
    sets = comparison_sets(groups)
    compared = {g.slug for _, members in sets for g in members}
    files = []
    for group in groups:
        plots = report_plots(group)
        folder = os.path.join(out, group.slug)
        files += [(os.path.join(folder, name), data) for name, data, _ in plots]
        text = render_report(group, plots, command, group.slug in compared)
        files.append((os.path.join(folder, "REPORT.md"), text.encode("utf-8")))
    if sets:
        text, pngs = render_comparison(sets)
        folder = os.path.join(out, COMPARISON_DIR)
        files += [(os.path.join(folder, name), data) for name, data in pngs]
        files.append((os.path.join(folder, "REPORT.md"), text.encode("utf-8")))
    return files


def parse_args(argv):
    parser = rj.OneLineArgumentParser(
        prog=PROG, description="Write per-device Markdown reports from rotbench JSON runs."
    )
    parser.add_argument("runs", nargs="+", metavar="RUN.json")
    parser.add_argument("--out", default="results", help="output folder (default: results)")
    parser.add_argument(
        "--command",
        default=None,
        help="command line to quote in the report (default: context rotbench_command)",
    )
    parser.add_argument("--kernels", metavar="KERNELS.json", help=kernel_table.HELP)
    return parser.parse_args(argv)


def main(argv) -> int:
    args = parse_args(argv)
    runs = rj.load_runs(args.runs, journal_ok=True)
    for run in runs:
        run.require_ceilings(run.benchmarks.values())
    groups = group_runs(runs)
    table = kernel_table.load(args.kernels)
    for group in groups:
        group.table = table
    files = plan(groups, args.out, args.command)
    for path, data in files:
        rj.write_atomic(path, data)
    for group in groups:
        print(os.path.join(args.out, group.slug, "REPORT.md"))
    if any(path.endswith(os.path.join(COMPARISON_DIR, "REPORT.md")) for path, _ in files):
        print(os.path.join(args.out, COMPARISON_DIR, "REPORT.md"))
    return 0


run = rj.command(PROG, main)  # rotbench-tools report (__main__.py)
