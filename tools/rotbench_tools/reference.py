"""Generate docs/reference.md, the GPU math reference, from the kernel tables and results.

Usage:
    rotbench-tools reference KERNELS.json [RUN.json ...] [--out docs/reference.md] [--command "..."]
                 [--worst-cases results/inputs/worst-cases.json] [--claims CLAIMS.json]

KERNELS.json is `rotbench kernels --json`; each RUN.json is `rotbench run --json` output from one
device. For every kernel the reference gives its formula, the shaders/lib function to read and
copy (with file and line, found by scanning shaders/lib), the bytes it moves and FLOPs it costs,
its declared error bound and why, and per device the measured error and throughput at the
largest point count in the runs, and the worst case that `rotbench_worst_case` found for it.
The means' reductions (the kernel table's "reductions") get a section of their own: each build's
term, cost, workgroup sum, accumulator and bound, and with --claims (`rotbench claims` output)
the error measured at each spread. Written atomically; bad input: one stderr line, exit 2.
"""
from __future__ import annotations

import math
import os
import re
import struct

from rotbench_tools import kernel_table, markdown
from rotbench_tools import rotbench_json as rj

PROG = "rotbench-tools reference"
# The checkout the reference describes: its shaders/lib, docs/ and results/ (--repo, default the
# current folder, where the scripts run it).
LIB = os.path.join("shaders", "lib")
GROUP_TITLES = {
    "ceiling": "Copy ceilings",
    "uniform": "One rotation applied to many points",
    "per_point": "A rotation per point, in its natural storage",
    "conversion": "Conversions",
    "map": "Exponential and logarithm maps",
    "interpolation": "Interpolation",
    "chain": "Composition chains",
    "fractal": "Complex iteration",
}


def parse_args(argv):
    parser = rj.OneLineArgumentParser(prog=PROG, description="Generate the GPU math reference.")
    parser.add_argument("kernels", metavar="KERNELS.json")
    parser.add_argument("runs", nargs="*", metavar="RUN.json")
    parser.add_argument("--repo", default=".", help="the rotbench checkout (default: .)")
    parser.add_argument("--out", default=None, help="default: REPO/docs/reference.md")
    parser.add_argument("--command", default=None)
    parser.add_argument(
        "--worst-cases",
        default=None,
        help="rotbench_worst_case --json output (default: REPO/results/inputs/worst-cases.json)",
    )
    parser.add_argument(
        "--claims",
        default=None,
        metavar="CLAIMS.json",
        help="`rotbench claims` output: the means' errors measured at each spread",
    )
    args = parser.parse_args(argv)
    args.out = args.out or os.path.join(args.repo, "docs", "reference.md")
    args.worst_cases = args.worst_cases or os.path.join(
        args.repo, "results", "inputs", "worst-cases.json"
    )
    return args


def function_text(lines: list, start: int) -> str:
    """The definition that starts at lines[start], through the brace that closes it."""
    depth, out = 0, []
    for line in lines[start:]:
        out.append(line)
        depth += line.count("{") - line.count("}")
        if depth == 0 and "}" in line:
            break
    return "\n".join(out)


def glsl_definitions(repo: str) -> dict:
    """function name -> (relative path, line, the comment block above it, its text) in
    REPO/shaders/lib."""
    out = {}
    lib = os.path.join(repo, LIB)
    if not os.path.isdir(lib):
        raise rj.BadInput(lib, "no such folder: --repo names no rotbench checkout")
    for name in sorted(os.listdir(lib)):
        path = os.path.join(lib, name)
        with open(path) as f:
            lines = f.read().splitlines()
        for i, line in enumerate(lines):
            m = re.match(r"^(?:real|vec[234]|mat[234]|bool|int)\s+(\w+)\(", line)
            if not m:
                continue
            comment = []
            j = i - 1
            while j >= 0 and lines[j].startswith("//"):
                comment.insert(0, lines[j][2:].strip())
                j -= 1
            out.setdefault(
                m.group(1),
                (f"shaders/lib/{name}", i + 1, " ".join(comment), function_text(lines, i)),
            )
    return out


def measured(runs: list, kernel: str) -> list:
    """Per run, the benchmark of this kernel on the device with the most points."""
    rows = []
    for run in runs:
        candidates = [
            b
            for b in list(run.benchmarks.values()) + list(run.records.values())
            if b.family == "gpu" and b.kernel == kernel
        ]
        if not candidates:
            continue
        top = max(b.points for b in candidates)
        for b in sorted((b for b in candidates if b.points == top), key=lambda b: b.layout):
            rows.append(
                [
                    run.context_str("rotbench_driver_info")
                    or run.context_str("rotbench_device")
                    or run.path,
                    b.layout,
                    f"{b.points:,}",
                    markdown.fmt(b.median("points_per_second") * 1e-9, ".3f"),
                    markdown.fmt(b.median("bytes_per_second") * 1e-9, ".2f"),
                    markdown.fmt(
                        b.worst("bounded_err") if b.layout == "record" else b.worst("max_err_eps"),
                        ".3g",
                    ),
                    markdown.fmt(b.worst("rms_err_eps"), ".3g"),
                ]
            )
    return rows


def numbers(values) -> str:
    """Input scalars as text that reads back as the same value: 9 digits for a float, 17 for a
    double that is not one."""

    def exact(v: float) -> str:
        is_float = struct.unpack("f", struct.pack("f", v))[0] == v if abs(v) < 3e38 else False
        return f"{v:.9g}" if is_float else f"{v:.17g}"

    return "(" + ", ".join(exact(v) for v in values) + ")"


def largest_found(name: str, found: dict, driver: dict) -> float:
    """The larger of the two searches' worst errors: on the CPU reference, and on the worst
    conformant driver where the kernel has one."""
    return max(found[name]["error"], driver[name]["error"] if name in driver else 0)


def worst_case_table(kernels: list, found: dict, driver: dict) -> list:
    """Every searched kernel's bound beside the largest error found, with their ratio."""
    rows = [
        [
            f"`{k['name']}`",
            f"{k['error_bound']:g} {k['error_unit']}",
            f"{found[k['name']]['error']:.4g}",
            f"{driver[k['name']]['error']:.4g}" if k["name"] in driver else "-",
            f"{k['error_bound'] / largest_found(k['name'], found, driver):.2f}x",
        ]
        for k in kernels
        if k["name"] in found
    ]
    within = sum(1 for r in rows if float(r[4][:-1]) <= 2)
    return [
        "## Bounds and the worst cases found",
        "",
        f"{within} of {len(rows)} bounds are within 2x of the largest error found. A bound is "
        "the sum of each operation's worst case, on any conformant driver, with and without "
        "contraction into FMA; the worst cases of the terms rarely meet in one input, so a "
        "search finds less. The wider gaps have causes of their own: a chain's bound grows "
        "linearly with its steps while its rounding errors, of random sign, grow as their "
        "square root; an Euler extraction's worst case on the CPU reference is at a detected "
        "gimbal lock, "
        "where the search reaches the rotation the lock drops but not the other terms at their "
        "largest in the same input; a bound that inherits "
        "trig.glsl's sin, cos or atan2 allows their derived bound where their measured "
        "worst is below it ([trig.md](trig.md)). A kernel with a division, a square root, a "
        "length or a normalize is bounded by what the precision rules allow them (below), "
        "several times what the correctly rounded operations of the CPU reference and of "
        "every driver measured here make; so the search runs it a second time on the worst "
        "conformant driver, emulated ([`src/math/rules_float.hpp`]"
        "(../src/math/rules_float.hpp): each division, sqrt and inversesqrt displaced from "
        "its correctly rounded result by as many ulps as its rule allows, 2, 4 and 1, up or "
        "down as an adversary's pattern picks, and the pattern searched with the inputs), "
        "whose worst error is in the fourth column. Each kernel whose bound is more than "
        "twice the larger of its worst cases "
        "says why under its entry (its declaration's `error_bound_gap`; "
        "`tests/test_worst_cases_gpu.cpp` holds the two to each other).",
        "",
        "**The precision rules each bound relies on** (the Vulkan specification, appendix "
        '"Precision and Operation of SPIR-V Instructions"), with u = 2^-24 = eps/2 and an ulp of '
        "a result at most 2u of it: +, -, * and conversions correctly rounded (u each); x / y "
        "2.5 ulp (5u); inversesqrt 2 ulp (4u); sqrt inherited from 1 / inversesqrt (9u); a dot "
        "product and a matrix product inherited from their sums of products; length(x) from "
        "sqrt(dot(x, x)) ((9 + n/2)u for n components); normalize(x) from x inversesqrt(dot(x, "
        "x)) ((5 + n/2)u); sin, cos and atan only to 2^-11 absolute and 4096 ulp, which is why "
        "the kernels take trig.glsl's; and contraction of a * b + c into one FMA wherever a "
        "result is not `precise`, which every derivation allows (a contraction removes a "
        "rounding). The rules leave the rounding direction of a correctly rounded operation to "
        "the driver unless the shader declares `RoundingModeRTE`, which every kernel does "
        "([`shaders/lib/rounding.glsl`](../shaders/lib/rounding.glsl)): on a driver that "
        "reports `shaderRoundingModeRTEFloat32` (every lavapipe here) the bounds' u per "
        "operation holds, and lavapipe's `quat_fast_precise` reproduces the CPU reference bit "
        "for bit. A driver without it (SwiftShader here) runs the kernels with the declaration "
        "left out and rounds in a direction of its own, where each u of a bound may double, "
        "so the bound at most doubles; each run's `rotbench_rounding_mode` says which held.",
        "",
        markdown.md_table(
            [
                "kernel",
                "bound",
                "worst found",
                "worst on the worst conformant driver",
                "bound / worst",
            ],
            rows,
        ),
        "",
    ]


def worst_case_line(k: dict, worst: dict | None, driver: dict | None = None) -> list:
    """The largest error each search found, its input, and the bound's distance from it."""
    if worst is None:
        return []
    lines = []
    for case, where in (
        (worst, "on the CPU reference"),
        (driver, "on the worst conformant driver"),
    ):
        if case is None:
            continue
        inputs = "; ".join(f"{name} = {numbers(v)}" for name, v in case["input"].items())
        pattern = f", the adversary's pattern {case['pattern']}" if "pattern" in case else ""
        lines += [
            f"**Worst case found {where}:** {case['error']:.4g} {case['error_unit']}, at "
            f"{inputs}{pattern}; the bound is {case['bound_over_worst']:.2f}x it "
            f"({case['searched']:,} inputs searched; local steps: {case['steps']}).",
            "",
        ]
    if k.get("error_bound_gap"):
        lines += [f"**Why the bound is more than twice it:** {k['error_bound_gap']}.", ""]
    return lines


def kernel_entry(
    k: dict, defs: dict, runs: list, worst: dict | None = None, driver: dict | None = None
) -> str:
    lines = [f"### `{k['name']}`", "", f"**Formula:** {k['formula']}", ""]
    lines += glsl_quote(k["glsl"], defs, "a GLSL built-in operation")
    if k.get("variant_of"):
        lines += [
            f"**Build:** `{k['variant_of']}` with `{k['defines']}`: the driver's own "
            "`atan(y, x)` in place of `portable_atan2` (`shaders/lib/trig.glsl`), so that the "
            "driver's atan error is measured beside trig.glsl's.",
            "",
        ]
    cost = [
        f"{k['flops']:g} FLOPs"
        + (
            " per step"
            if k["group"] == "chain"
            else " per iteration"
            if k["group"] == "fractal"
            else " per element"
        )
    ]
    if k.get("transcendentals"):
        calls = k["transcendentals"]
        cost[0] += f" and {calls} call{'s' if calls > 1 else ''} of sin, cos or atan2 apart"
    if "bytes_per_element" in k:
        cost.append(
            f"{k['bytes_per_element']} bytes read + written per element "
            f"({k['scalars_in']} scalars in, {k['scalars_out']} out, {k['precision']})"
        )
    lines += ["**Cost:** " + "; ".join(cost) + ".", ""]
    if k.get("precision_rules") and k["group"] != "ceiling":
        lines += [
            "**Precision rules its compiled shader relies on** (`src/kernels/shader_ops.cpp`, "
            "from its SPIR-V): " + "; ".join(k["precision_rules"]) + ".",
            "",
        ]
    bound_of = "mean" if k.get("bound_on_mean") else "max"
    lines += [
        f"**Error bound:** {bound_of} error <= {k['error_bound']:g} {k['error_unit']} against the "
        f"float64 oracle: {k['error_bound_why']}.",
        "",
    ]
    if "error_bound_float16" in k:
        low, high = (f"2^{math.log2(x):g}" for x in k["float16_lengths"])
        lines += [
            f"**Over float16 storage** (`--storage float16`): max error <= "
            f"{k['error_bound_float16']:g} {k['error_unit']} for {low} <= |v| <= {high}"
            + (
                " (float16 values are copied exactly)."
                if k["group"] == "ceiling"
                else ": the float bound plus the one narrowing of each output coordinate to "
                "either float16 neighbour (`PointKernel::error_bound_for`, "
                "`src/kernels/kernel.hpp`)."
            ),
            "",
        ]
    lines += worst_case_line(k, worst, driver)
    rows = measured(runs, k["name"])
    if rows:
        lines += [
            markdown.md_table(
                ["device", "layout", "points", "Gpoint/s", "GB/s", f"{bound_of} err", "rms err"],
                rows,
            ),
            "",
        ]
    return "\n".join(lines)


def glsl_quote(fn: str, defs: dict, undefined: str = "") -> list:
    """The function's definition quoted from shaders/lib/, linked to its line; for one defined
    nowhere there, its name and what it is (`undefined`)."""
    if fn not in defs:
        what = f" ({undefined})" if undefined else ""
        return [f"**GLSL:** `{fn}`{what}.", ""] if fn not in ("-", "") else []
    path, line, comment, text = defs[fn]
    return [
        f"**GLSL:** [`{fn}`](../{path}#L{line}) in `{path}`, line {line}."
        + (f" {comment}" if comment else ""),
        "",
        "```glsl",
        text,
        "```",
        "",
    ]


def per_build(builds: list, field: str, label: str) -> list:
    """A field that every build of a mean shares as one line; else a line per build."""
    values = list(dict.fromkeys(k[field] for k in builds))
    if len(values) == 1:
        return [f"**{label}:** {values[0]}" + ("" if values[0].endswith(".") else "."), ""]
    return [
        f"**{label}** of `{k['name']}`: {k[field]}" + ("" if k[field].endswith(".") else ".")
        for k in builds
    ] + [""]


WORKGROUP_SUMS = {
    "subgroup": "subgroupAdd, a shared slot per subgroup",
    "shared": "a tree in shared memory",
}
MEAN_TITLES = {"chordal": "The chordal L2 mean", "karcher": "The Karcher (geodesic) mean"}


def builds_table(reductions: list, means: dict | None) -> str:
    rows_of = {}
    for r in (means or {}).get("throughput", {}).get("rows", []):
        if r["rotations"] >= rows_of.get(r["kernel"], {}).get("rotations", 0):
            rows_of[r["kernel"]] = r
    skipped = {
        s["kernel"]: s["reason"] for s in (means or {}).get("throughput", {}).get("skipped", [])
    }
    rows = []
    for k in reductions:
        calls = k.get("transcendentals", 0)
        row = [
            f"`{k['name']}`" + (" (default)" if k.get("default") else ""),
            k["mean"],
            f"`{k['glsl']}`",
            f"{k['flops']:g} + {calls}",
            f"{k['bytes_per_rotation']} (+{k.get('bytes_per_weight', 0)})",
            WORKGROUP_SUMS.get(k["workgroup_sum"], k["workgroup_sum"]),
            k["accumulator"],
            f"`{k['defines']}`" if k.get("defines") else "-",
        ]
        if means is not None:
            r = rows_of.get(k["name"])
            row.append(
                f"{markdown.fmt(r['error_rad'], '.3g')} at {r['rotations']:,}"
                if r
                else ("skipped: " + skipped[k["name"]] if k["name"] in skipped else "-")
            )
        rows.append(row)
    header = [
        "build",
        "mean",
        "term",
        "FLOPs + atan2 calls / rotation",
        "bytes / rotation (+ weight)",
        "workgroup sum",
        "accumulator",
        "defines",
    ]
    if means is not None:
        header.append("error (rad) at rotations, timed")
    return markdown.md_table(header, rows)


def spread_table(mean: str, means: dict) -> list:
    """A mean's error at each spread and kind of set, as the claims' sets measured it."""
    sets = [s for s in means["sets"] if mean in s]
    if not sets:
        return []

    def kind_of(s):
        return ", ".join(k for k in ("weighted", "antipodal") if s.get(k)) or "plain"

    kinds = list(dict.fromkeys(kind_of(s) for s in sets))
    cells = {}
    for s in sets:
        error = markdown.fmt(s[mean]["error_rad"], ".3g")
        if mean == "chordal":
            bound = s[mean].get("error_bound_rad")
            error = markdown.fmt_err(s[mean]["error_rad"], math.inf if bound is None else bound)
            error += (
                f" (bound {markdown.fmt(bound, '.3g')})" if bound is not None else " (no bound)"
            )
        cells[(s["spread_deg"], kind_of(s))] = error
    spreads = sorted({s["spread_deg"] for s in sets})
    built = ", ".join(f"`{k}`" for k in dict.fromkeys(s[mean]["kernel"] for s in sets))
    return [
        f"**Measured** with {built} (`rotbench claims`, {means['rotations']:,} rotations a set; "
        "error in rad against the float64 mean of the same float rotations):",
        "",
        markdown.md_table(
            ["spread (deg)"] + kinds,
            [[f"{x:g}"] + [cells.get((x, kind), "-") for kind in kinds] for x in spreads],
        ),
        "",
    ]


def means_section(reductions: list, defs: dict, claims: dict | None) -> list:
    means = claims.get("means") if claims else None
    parts = [
        "## Means of many rotations",
        "",
        "Each build sums one term per rotation (`shaders/lib/means.glsl`) in the frame "
        "`shaders/lib/reduction.glsl`: 16 rotations an invocation, the workgroup's sum by its "
        "build, one partial sum per workgroup added on the host in double; the host turns the "
        "sum into the mean (`src/means/`). `rotbench mean` runs any build on a set of your own.",
        "",
        builds_table(reductions, means),
        "",
    ]
    for mean in dict.fromkeys(k["mean"] for k in reductions):
        builds = [k for k in reductions if k["mean"] == mean]
        parts += [f"### {MEAN_TITLES.get(mean, mean)}", ""]
        parts += per_build(builds, "formula", "Formula")
        for fn in dict.fromkeys(k["glsl"] for k in builds):
            parts += glsl_quote(fn, defs)
        parts += per_build(builds, "error_bound_why", "Error bound")
        if means is not None:
            parts += spread_table(mean, means)
    return parts


def render(
    kernels: list,
    runs: list,
    command: str | None,
    worst: dict | None = None,
    repo: str = ".",
    reductions: list | None = None,
    claims: dict | None = None,
) -> str:
    """worst: the rotbench_worst_case --json document, or None; repo: the checkout; reductions:
    the kernel table's means' reductions; claims: `rotbench claims` output, or None."""
    defs = glsl_definitions(repo)
    found = {w["kernel"]: w for w in worst["kernels"]} if worst else {}
    driver = {w["kernel"]: w for w in worst.get("worst_conformant_driver", [])} if worst else {}
    parts = [
        "# rotbench GPU math reference",
        "",
        "Every kernel rotbench runs, generated from its one declaration (the point kernels in "
        "`src/kernels/point_kernels.cpp`, the catalogue in `src/catalogue/`, one file "
        "per group) by `rotbench-tools reference`. Each GLSL function is written once in "
        "`shaders/lib/` in the common subset of GLSL and C++, so the same text is the shader "
        "and the float CPU reference; the float64 oracles are independent "
        "(`src/math/oracle.hpp`, and each group's file in `src/catalogue/`). eps = 2^-23. "
        "Every sin, cos and atan2 is `shaders/lib/trig.glsl`'s, never a GLSL built-in, so the "
        "bounds that inherit theirs hold on any conformant Vulkan driver "
        "([trig.md](trig.md)). The measured errors below come from each device named. "
        "`rotbench run --kernels NAME --dump DIR` writes any kernel's case as NumPy files to "
        "check with your own tools: a point kernel's input, rotation, output and float64 "
        "oracle; a catalogue kernel's input streams, the exact values they were rounded from, "
        "the device's output, the CPU reference's, each element's error against the oracle, "
        "and its declaration, parameters and Euler convention in `kernel.json`.",
        "",
    ]
    if worst:
        parts += [
            "Each worst case was found on the float CPU reference, which compiles the same "
            "shaders/lib text, by random restarts of the kernel's own inputs, then local steps "
            "from the worst: a few ulps on each input the oracle reads as it is, and turns of a "
            "few 2^-24 rad about each axis of the exact rotation an element is made from, the "
            "element made from it again (`bench/search/worst_case.cpp`); "
            "`tests/test_worst_cases_gpu.cpp` reproduces each one, runs the CPU reference's on "
            "every CPU Vulkan device against the bound, and holds the worst conformant "
            "driver's, on its emulation, to the bound too. Found with:",
            "",
            markdown.code_block(
                "build/release/" + worst["command"] + " --json results/inputs/worst-cases.json"
            ),
            "",
        ]
    if command:
        parts += ["Regenerate with:", "", markdown.code_block(command), ""]
    if found:
        parts += worst_case_table(kernels, found, driver)
    for group, title in GROUP_TITLES.items():
        members = [k for k in kernels if k["group"] == group]
        if not members:
            continue
        parts += [f"## {title}", ""] + [
            kernel_entry(k, defs, runs, found.get(k["name"]), driver.get(k["name"]))
            for k in members
        ]
    if reductions:
        parts += means_section(reductions, defs, claims)
    return "\n".join(parts)


def main(argv) -> int:
    args = parse_args(argv)
    tables = kernel_table.split(rj.read_json(args.kernels))
    if tables is None or not all("name" in k for k in tables[0] + tables[1]):
        raise rj.BadInput(args.kernels, "not `rotbench kernels --json` output")
    kernels, reductions = tables
    claims = rj.read_json(args.claims) if args.claims else None
    if claims is not None and not (
        isinstance(claims, dict)
        and isinstance(claims.get("means"), dict)
        and isinstance(claims["means"].get("sets"), list)
    ):
        raise rj.BadInput(args.claims, "no 'means' sets (not `rotbench claims` output)")
    runs = rj.load_runs(args.runs)
    worst = rj.read_json(args.worst_cases) if os.path.exists(args.worst_cases) else None
    text = render(kernels, runs, args.command, worst, args.repo, reductions, claims)
    rj.write_atomic(args.out, text.encode())
    print(f"{PROG}: wrote {args.out}")
    return 0


run = rj.command(PROG, main)  # rotbench-tools reference (__main__.py)
