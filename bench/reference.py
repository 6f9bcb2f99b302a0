#!/usr/bin/python3
"""Generate docs/reference.md, the GPU math reference, from the kernel tables and results.

Usage:
    reference.py KERNELS.json [RUN.json ...] [--out docs/reference.md] [--command "..."]

KERNELS.json is `rotbench kernels --json`; each RUN.json is `rotbench run --json` output from one
device. For every kernel the reference gives its formula, the shaders/lib function to read and
copy (with file and line, found by scanning shaders/lib), the bytes it moves and FLOPs it costs,
its declared error bound and why, and per device the measured error and throughput at the
largest point count in the runs. Written atomically; bad input: one stderr line, exit 2.
"""
from __future__ import annotations

import math
import os
import re
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import report  # noqa: E402
import rotbench_json as rj  # noqa: E402

PROG = "reference.py"
REPO = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
LIB = os.path.join(REPO, "shaders", "lib")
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
    parser.add_argument("--out", default=os.path.join(REPO, "docs", "reference.md"))
    parser.add_argument("--command", default=None)
    return parser.parse_args(argv)


def function_text(lines: list, start: int) -> str:
    """The definition that starts at lines[start], through the brace that closes it."""
    depth, out = 0, []
    for line in lines[start:]:
        out.append(line)
        depth += line.count("{") - line.count("}")
        if depth == 0 and "}" in line:
            break
    return "\n".join(out)


def glsl_definitions() -> dict:
    """function name -> (relative path, line, the comment block above it, its text) in
    shaders/lib."""
    out = {}
    for name in sorted(os.listdir(LIB)):
        path = os.path.join(LIB, name)
        with open(path) as f:
            lines = f.read().splitlines()
        for i, line in enumerate(lines):
            m = re.match(r"^(?:real|vec[234]|mat[23]|bool|int)\s+(\w+)\(", line)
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
                    report.fmt(b.median("points_per_second") * 1e-9, ".3f"),
                    report.fmt(b.median("bytes_per_second") * 1e-9, ".2f"),
                    report.fmt(
                        b.worst("bounded_err") if b.layout == "record" else b.worst("max_err_eps"),
                        ".3g",
                    ),
                    report.fmt(b.worst("rms_err_eps"), ".3g"),
                ]
            )
    return rows


def kernel_entry(k: dict, defs: dict, runs: list) -> str:
    lines = [f"### `{k['name']}`", "", f"**Formula:** {k['formula']}", ""]
    fn = k["glsl"]
    if fn in defs:
        path, line, comment, text = defs[fn]
        lines += [
            f"**GLSL:** [`{fn}`](../{path}#L{line}) in `{path}`, line {line}."
            + (f" {comment}" if comment else ""),
            "",
            "```glsl",
            text,
            "```",
            "",
        ]
    elif fn not in ("-", ""):
        lines += [f"**GLSL:** `{fn}` (a GLSL built-in operation).", ""]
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
    if "bytes_per_element" in k:
        cost.append(
            f"{k['bytes_per_element']} bytes read + written per element "
            f"({k['scalars_in']} scalars in, {k['scalars_out']} out, {k['precision']})"
        )
    lines += ["**Cost:** " + "; ".join(cost) + ".", ""]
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
                "either float16 neighbour (`Kernel::error_bound_for`, "
                "`src/kernels/kernel.hpp`)."
            ),
            "",
        ]
    rows = measured(runs, k["name"])
    if rows:
        lines += [
            report.md_table(
                ["device", "layout", "points", "Gpoint/s", "GB/s", f"{bound_of} err", "rms err"],
                rows,
            ),
            "",
        ]
    return "\n".join(lines)


def render(kernels: list, runs: list, command: str | None) -> str:
    defs = glsl_definitions()
    parts = [
        "# rotbench GPU math reference",
        "",
        "Every kernel rotbench runs, generated from its one declaration (the point kernels in "
        "`src/kernels/point_kernels.cpp`, the lecture catalogue in `src/catalogue/`, one file "
        "per group) by `bench/reference.py`. Each GLSL function is written once in "
        "`shaders/lib/` in the common subset of GLSL and C++, so the same text is the shader "
        "and the float CPU reference; the float64 oracles are independent "
        "(`src/math/oracle.hpp`, and each group's file in `src/catalogue/`). eps = 2^-23. "
        "Every sin, cos and atan2 is `shaders/lib/trig.glsl`'s, never a GLSL built-in, so the "
        "bounds that inherit theirs hold on any conformant Vulkan driver "
        "([trig.md](trig.md)). The measured errors below come from each device named.",
        "",
    ]
    if command:
        parts += ["Regenerate with:", "", report.code_block(command), ""]
    for group, title in GROUP_TITLES.items():
        members = [k for k in kernels if k["group"] == group]
        if not members:
            continue
        parts += [f"## {title}", ""] + [kernel_entry(k, defs, runs) for k in members]
    return "\n".join(parts)


def main(argv) -> int:
    args = parse_args(argv)
    doc = rj.read_json(args.kernels)
    if not isinstance(doc, list) or not all(isinstance(k, dict) and "name" in k for k in doc):
        raise rj.BadInput(args.kernels, "not `rotbench kernels --json` output")
    runs = rj.load_runs(args.runs)
    rj.write_atomic(args.out, render(doc, runs, args.command).encode())
    print(f"{PROG}: wrote {args.out}")
    return 0


if __name__ == "__main__":
    rj.run_main(PROG, main)
