"""Render the catalogue's benchmarks and `rotbench claims` output as CATALOGUE.md.

Usage:
    rotbench-tools catalogue-report DIR [--suite RUN.json ...] [--kernels KERNELS.json]
                              [--jit JIT.json] [--command "the commands"]

DIR holds claims.json, mandelbrot.png, julia.png and quat_julia.png from `rotbench claims --out
DIR`. Each
--suite file is `rotbench run --json` output; its `gpu/<kernel>/record/<n>` benchmarks (the
catalogue) give the storage table, the comparisons, the catalogue table and the rooflines; --jit
(rotbench-tools codegen --dump of a run of the catalogue) its JIT code. Writes DIR/CATALOGUE.md,
headline.png (plots.headline_figure: each kernel against the copy kernel and its bound),
drift.png, interpolation.png and, where claims.json has the means, means.png (the two means'
distance and the naive average's error against the spread), each atomically. Bad input: one
stderr line, exit status 2.
"""
from __future__ import annotations

import math
import os

from rotbench_tools import grouping, kernel_table, markdown
from rotbench_tools import plots
from rotbench_tools import rotbench_json as rj

PROG = "rotbench-tools catalogue-report"

#: The per-point kernels, each with the representation its rotations are stored in; the bytes a
#: rotation takes come from the kernel table (`rotbench kernels --json`: its second stream).
STORED_AS = {
    "pp_mat3": "3x3 matrix",
    "pp_quat": "unit quaternion",
    "pp_axis_angle": "axis + angle",
    "pp_euler": "Euler angles XYZ",
    "pp_mat2": "2x2 matrix",
    "pp_complex": "unit complex number",
}


def stored_bytes(table: dict, kernel: str) -> float:
    """Bytes of one stored rotation: the kernel's second input stream."""
    entry = table.get(kernel)
    if entry is None or "scalars_in1" not in entry:
        return math.nan
    return entry["scalars_in1"] * (8 if entry.get("precision") == "f64" else 4)


def parse_args(argv):
    parser = rj.OneLineArgumentParser(prog=PROG, description="Render the catalogue's report.")
    parser.add_argument("folder", metavar="DIR")
    parser.add_argument("--suite", action="append", default=[], metavar="RUN.json")
    parser.add_argument(
        "--command", default=None, help="the command lines that produced the inputs"
    )
    parser.add_argument(
        "--kernels",
        default=None,
        metavar="KERNELS.json",
        help="`rotbench kernels --json`: bytes per stored rotation, FLOPs per composition",
    )
    parser.add_argument(
        "--jit",
        default=None,
        metavar="JIT.json",
        help="rotbench-tools codegen --dump counts of the catalogue's JIT code",
    )
    parser.add_argument(
        "--jit-missing", default=None, metavar="WHY", help="why there are no JIT counts"
    )
    return parser.parse_args(argv)


def load_claims(folder: str) -> dict:
    path = os.path.join(folder, "claims.json")
    doc = rj.read_json(path)
    for key in ("device", "composition_drift", "interpolation", "gimbal_lock", "fractals"):
        if not isinstance(doc, dict) or key not in doc:
            raise rj.BadInput(path, f"no {key!r} section (not `rotbench claims` output)")
    means = doc.get("means")
    if means is not None:  # rotbench claims since the means (the reductions) came
        throughput = means.get("throughput") if isinstance(means, dict) else None
        if not isinstance(means.get("sets") if isinstance(means, dict) else None, list) or not (
            isinstance(throughput, dict) and isinstance(throughput.get("rows"), list)
        ):
            raise rj.BadInput(path, "its 'means' section has no 'sets' or no 'throughput' rows")
    return doc


def records_of(runs: list, family: str = "gpu") -> dict:
    """kernel -> (benchmark, run) for the largest point count per kernel over all files, of the
    kernels themselves or (family gpu_compute) of their compute-only builds."""
    out = {}
    for run in runs:
        for bench in run.records.values():
            if bench.family != family:
                continue
            if bench.kernel not in out or bench.points > out[bench.kernel][0].points:
                out[bench.kernel] = (bench, run)
    return out


def roofline(bench, compute) -> dict:
    """A catalogue kernel's measured rate and the rates that bound it (roofline_section)."""
    rate = bench.median("points_per_second")
    fraction = bench.median("fraction_of_copy")
    copy = rate / fraction if math.isfinite(fraction) and fraction > 0 else math.nan
    arithmetic = compute.median("points_per_second")
    return {
        "measured": rate,
        "copy": copy,
        "arithmetic": arithmetic,
        "serial": 1.0 / (1.0 / copy + 1.0 / arithmetic),
    }


def pair_ratios(records: dict, compute: dict, a: str, b: str) -> dict | None:
    """Kernel a's rate over kernel b's, as measured and at their rooflines: by bytes alone
    (copy bounds), by arithmetic alone (compute-only builds) and with the two in turn (serial
    bounds); with each kernel's fraction of its serial bound. None unless both were measured
    with their compute-only builds."""
    if not all(k in records and k in compute for k in (a, b)):
        return None
    ra = roofline(records[a][0], compute[a][0])
    rb = roofline(records[b][0], compute[b][0])
    out = {key: ra[key] / rb[key] for key in ("measured", "copy", "arithmetic", "serial")}
    out["a_of_serial"] = ra["measured"] / ra["serial"]
    out["b_of_serial"] = rb["measured"] / rb["serial"]
    return out


def storage_section(records: dict, table: dict, compute: dict) -> str:
    rows, rate = [], {}
    for kernel, label in STORED_AS.items():
        stored = markdown.fmt(stored_bytes(table, kernel), ".0f")
        if kernel not in records:
            continue
        bench, _ = records[kernel]
        rate[kernel] = bench.median("points_per_second")
        rows.append(
            [
                f"`{kernel}`",
                label,
                stored,
                int(bench.median("bytes_per_point")),
                markdown.fmt(bench.median("points_per_second") * 1e-9, ".3f"),
                markdown.fmt(bench.median("bytes_per_second") * 1e-9, ".2f"),
                markdown.fmt(bench.median("fraction_of_copy") * 100, ".0f", "%"),
                markdown.fmt_err(bench.worst("max_err_eps"), kernel_table.bound(table, bench)),
                kernel_table.bound_text(table, bench),
            ]
        )
    if not rows:
        return "No `pp_*` benchmarks in the --suite files.\n"
    text = [
        markdown.md_table(
            [
                "kernel",
                "rotation stored as",
                "bytes stored",
                "bytes moved / point",
                "Gpoint/s",
                "GB/s",
                "% of copy",
                "max err (eps |v|)",
                "bound",
            ],
            rows,
        )
    ]
    verdicts = []
    for small, large in (("pp_quat", "pp_mat3"), ("pp_complex", "pp_mat2")):
        if small in rate and large in rate:
            ratio = rate[small] / rate[large]
            verdicts.append(
                f"`{small}` runs at {ratio:.2f}x the points per second of `{large}` "
                f"({stored_bytes(table, small):.0f} vs {stored_bytes(table, large):.0f} "
                "bytes per rotation): the "
                f"claim {'holds' if ratio > 1.05 else 'does not hold'} on this device."
            )
            r = pair_ratios(records, compute, small, large)
            if r is not None:
                verdicts.append(
                    f"At their rooflines (below) it would run at {r['copy']:.2f}x "
                    f"by bytes alone, {r['arithmetic']:.2f}x by arithmetic "
                    f"alone and {r['serial']:.2f}x with the two in turn."
                )
    text.append(
        "The lecture: complex numbers and quaternions give a *moderate reduction in "
        "computational cost/bandwidth/storage*. " + " ".join(verdicts)
    )
    text.append(
        "Storage is packed: a mat3 in a std430 array is three vec4 columns, 48 bytes, so "
        "rotbench reads 36-byte records as scalars rather than declaring `mat3[]`. "
        "% of copy is bandwidth against the copy kernel on packed points at the same count "
        "(the per-point kernels read two arrays, so it can pass 100%)."
    )
    return "\n\n".join(text) + "\n"


def catalogue_section(records: dict, table: dict) -> str:
    rows = [
        [
            f"`{kernel}`",
            int(bench.median("points")),
            markdown.fmt(bench.median("points_per_second") * 1e-6, ".1f"),
            markdown.fmt(bench.median("flops_per_second") * 1e-9, ".2f"),
            markdown.fmt_err(bench.worst("bounded_err"), kernel_table.bound(table, bench)),
            kernel_table.bound_text(table, bench),
        ]
        for kernel, (bench, _) in sorted(records.items())
    ]
    return (
        markdown.md_table(["kernel", "elements", "Melem/s", "GFLOP/s", "error", "bound"], rows)
        + "\n\nErrors are in each kernel's unit (`rotbench kernels`): eps = 2^-23; chains per "
        "step; fractals the fraction of pixels whose escape count differs from float64.\n"
    )


def roofline_section(records: dict, compute: dict, table: dict) -> str:
    """Each catalogue kernel against the two rates that bound it on this device: the bytes it
    moves at the copy kernel's bandwidth, and its arithmetic, timed by its compute-only build."""
    rows = []
    for kernel, (bench, _) in sorted(records.items()):
        if kernel not in compute:
            continue
        r = roofline(bench, compute[kernel][0])
        rate, copy_rate, arithmetic_rate, serial = (
            r["measured"],
            r["copy"],
            r["arithmetic"],
            r["serial"],
        )
        bound = min(copy_rate, arithmetic_rate)
        rows.append(
            [
                f"`{kernel}`",
                int(bench.median("bytes_per_point")),
                markdown.fmt(bench.median("flops_per_point"), ".0f"),
                str(table.get(kernel, {}).get("transcendentals", "-")),
                markdown.fmt(rate * 1e-6, ".1f"),
                markdown.fmt(copy_rate * 1e-6, ".1f"),
                markdown.fmt(arithmetic_rate * 1e-6, ".1f"),
                "bytes" if copy_rate <= arithmetic_rate else "arithmetic",
                markdown.fmt(rate / bound * 100, ".0f", "%"),
                markdown.fmt(serial * 1e-6, ".1f"),
                markdown.fmt(rate / serial * 100, ".0f", "%"),
            ]
        )
    if not rows:
        return "No compute-only builds in the --suite files (`rotbench run --rooflines`).\n"
    return (
        markdown.md_table(
            [
                "kernel",
                "bytes/elem",
                "FLOPs/elem",
                "trig calls/elem",
                "Melem/s",
                "copy bound",
                "arithmetic bound",
                "bound by",
                "% of it",
                "serial bound",
                "% of serial",
            ],
            rows,
        )
        + "\n\nRates in M elements/s at each kernel's largest element count. The copy bound is the "
        "copy kernel's bandwidth (packed points, the same run and point count) over the kernel's "
        "bytes per element; the arithmetic bound is the rate of its compute-only build "
        "(`shaders/lib/records.glsl`, `ROTBENCH_COMPUTE_ONLY`: the same arithmetic, one record "
        "loaded and one sum stored per invocation, family `gpu_compute`). A roofline takes the "
        "lower of the two, which a device reaches when memory traffic and arithmetic overlap; "
        "the serial bound, 1 / (1/copy + 1/arithmetic), is the rate when they take turns, as "
        "llvmpipe's threads do (each runs its lanes' loads, arithmetic and stores in order). "
        "A kernel above 100% of its copy bound moves wider records than the copy kernel's three "
        "floats, whose per-element cost the copy bound charges to every byte. FLOPs count +, "
        "-, *, / and sqrt as the formula is written; the calls of sin, cos and atan2 are counted "
        "apart, each a polynomial of about 20 FLOPs in `shaders/lib/trig.glsl` (the declared "
        "count is the compiled shader's: `tests/test_declarations.cpp`). The fractals have no "
        "compute-only build: their work depends on each pixel.\n"
    )


def jit_section(records: dict, compute: dict, jit: dict | None, missing: str | None) -> str:
    """Each catalogue kernel's JIT code beside its compute-only build's (rotbench-tools codegen
    --dump): what a kernel below its serial bound runs that its arithmetic does not."""
    if not jit:
        return (
            "No JIT counts given (`rotbench-tools catalogue-report --jit`, from "
            "`rotbench-tools codegen --dump`)" + (f": {missing}" if missing else "") + ".\n"
        )
    frame = jit.get("gpu/copy/packed/4096", {}).get("stack")
    rows, below, unlike, widest = [], [], [], (0.0, "")
    for kernel, (bench, _) in sorted(records.items()):
        code = next((c for name, c in jit.items() if name.startswith(f"gpu/{kernel}/")), None)
        alone = next(
            (c for name, c in jit.items() if name.startswith(f"gpu_compute/{kernel}/")), None
        )
        if code is None:
            continue
        r = roofline(bench, compute[kernel][0]) if kernel in compute else None
        of_serial = r["measured"] / r["serial"] if r else math.nan
        rows.append(
            [
                f"`{kernel}`",
                code["total"],
                code["FP arithmetic"] + code["FMA"],
                code["gather"],
                code["scatter"],
                code.get("stack", "-"),
                code["backward jumps"],
                alone["total"] if alone else "-",
                markdown.fmt(of_serial * 100, ".0f", "%"),
            ]
        )
        if alone:
            extra = code["total"] / alone["total"] - 1
            if abs(extra) > abs(widest[0]):
                widest = (extra, kernel)
            if of_serial < 0.9:
                # Spills or lane loops that its arithmetic alone does not have.
                if code.get("stack", 0) > max(frame or 0, alone.get("stack", 0)) + 4 or (
                    code["backward jumps"] > alone["backward jumps"]
                ):
                    unlike.append(kernel)
                below.append(
                    f"`{kernel}` ({of_serial * 100:.0f}%: {code['total']} instructions against "
                    f"{alone['total']}, {code.get('stack', '-')} stack accesses, "
                    f"{code['backward jumps']} backward jump"
                    f"{'s' if code['backward jumps'] != 1 else ''})"
                )
    if not rows:
        return "The JIT counts name none of the --suite files' catalogue kernels.\n"
    text = [
        markdown.md_table(
            [
                "kernel",
                "instructions / 8 elem",
                "FP arithmetic + FMA",
                "gathers",
                "scatters",
                "stack accesses",
                "backward jumps",
                "compute-only instructions",
                "% of serial bound",
            ],
            rows,
        ),
        "x86 instructions of each kernel's compute function on this driver, counted from the "
        "`GALLIVM_DEBUG=asm` disassembly by `rotbench-tools codegen --dump`, compiled at 256 "
        "invocations and one element per lane, so that a function is one 8-lane step and its "
        "static counts are per 8 elements (the timed runs take 4 elements per lane, the same "
        "step in a loop). Stack accesses are the spills and reloads, and the frame every "
        f"function keeps (the copy kernel's: {frame}); a backward jump is a loop (the "
        "invocation's own, and a chain's or a fractal's steps).",
        f"Each kernel's code is its compute-only build's plus its stores: the largest "
        f"difference in instructions is {widest[0] * 100:+.0f}% (`{widest[1]}`). "
        + (
            "Below 90% of the serial bound: "
            + "; ".join(below)
            + ". "
            + (
                "Their code is their compute-only builds' with no spill and no loop over the "
                "lanes added: the shortfall is not in the arithmetic compiled but in the serial "
                "model itself, which charges their loads and stores at the copy kernel's "
                "bandwidth and their arithmetic at the compute-only build's, in turn."
                if not unlike
                else "Spills or loops that their compute-only builds lack: "
                + ", ".join(f"`{k}`" for k in unlike)
                + "."
            )
            if below
            else "Every kernel runs at 90% or more of its serial bound."
        ),
    ]
    return "\n\n".join(text) + "\n"


#: The lecture's comparisons between representations: (a, b, what is compared), each read as
#: a's rate over b's.
COMPARISONS = (
    ("pp_quat", "pp_mat3", "a point rotated by its own quaternion or matrix"),
    ("pp_quat", "pp_axis_angle", "... by its own quaternion or axis-angle"),
    ("pp_quat", "pp_euler", "... by its own quaternion or Euler angles"),
    ("pp_complex", "pp_mat2", "a 2D point by its own unit complex number or 2x2 matrix"),
    ("euler_to_quat", "euler_to_mat3", "Euler angles to a quaternion or to a matrix"),
    ("quat_to_mat3", "mat3_to_quat", "quaternion to matrix or back"),
    ("quat_to_euler", "mat3_to_euler", "Euler angles from a quaternion or from a matrix"),
    ("nlerp", "slerp", "interpolation: NLERP or SLERP"),
    ("slerp", "mat3_lerp", "... SLERP or lerped, orthonormalised matrices"),
    ("slerp", "euler_lerp", "... SLERP or lerped Euler angles"),
)


def comparisons_section(records: dict, compute: dict, table: dict) -> str:
    """Each comparison as measured and at the two kernels' rooflines, with its basis: whether
    both kernels run at their serial bounds, and whether bytes or arithmetic decide it."""
    rows = []
    for a, b, what in COMPARISONS:
        r = pair_ratios(records, compute, a, b)
        if r is None:
            continue

        def cost(k: str) -> str:
            entry = table.get(k, {})
            trig = entry.get("transcendentals", 0)
            flops = markdown.fmt(records[k][0].median("flops_per_point"), ".0f")
            return f"{int(records[k][0].median('bytes_per_point'))} B, {flops} + {trig}"

        slow = [
            f"`{k}` at {f * 100:.0f}%"
            for k, f in ((a, r["a_of_serial"]), (b, r["b_of_serial"]))
            if f < 0.9
        ]
        decided = (
            "bytes"
            if abs(math.log(r["serial"] / r["copy"]))
            <= abs(math.log(r["serial"] / r["arithmetic"]))
            else "arithmetic"
        )
        rows.append(
            [
                what,
                f"`{a}` / `{b}`",
                f"{cost(a)} / {cost(b)}",
                f"{r['measured']:.2f}x",
                f"{r['copy']:.2f}x",
                f"{r['arithmetic']:.2f}x",
                f"{r['serial']:.2f}x",
                decided,
                "both at their serial bounds" if not slow else ", ".join(slow) + " of serial",
            ]
        )
    if not rows:
        return "No pair of compared kernels with compute-only builds in the --suite files.\n"
    return (
        markdown.md_table(
            [
                "comparison",
                "a / b",
                "bytes, FLOPs + trig calls per element",
                "measured",
                "by bytes alone",
                "by arithmetic alone",
                "in turn",
                "decided by",
                "basis",
            ],
            rows,
        )
        + "\n\nEach ratio is a's elements per second over b's. Measured is what ran (the "
        "catalogue table); the next three are the ratios of their rooflines' rates (below): the "
        "copy bounds (bytes alone), the compute-only builds (arithmetic alone) and the serial "
        "bounds (both in turn, as llvmpipe runs them). *Decided by* names the part whose ratio "
        "the serial one is nearer. Where both kernels run at 90% or more of their serial bounds, "
        "the measured ratio is the representations'; where one runs below, part of the gap is "
        "that kernel's code (*What llvmpipe compiled*, below) and the ratio in turn is the "
        "representations' own.\n"
    )


def composition_cost(records: dict, table: dict) -> str:
    """Device time per composition of the chain kernels in the --suite files: K = the FLOPs per
    element over the kernel table's FLOPs per step (`rotbench kernels --json`)."""
    parts = []
    for kernel, (bench, _) in sorted(records.items()):
        if "_chain" not in kernel or kernel not in table:
            continue
        steps = bench.median("flops_per_point") / float(table[kernel]["flops"])
        rate = bench.median("points_per_second") * steps
        parts.append(f"`{kernel}` {1e9 / rate:.2f} ns" if math.isfinite(rate) and rate > 0 else "")
    parts = [p for p in parts if p]
    if not parts:
        return ""
    return (
        "\n\nDevice time per composition (all elements in flight, from the catalogue's K = 1000 "
        "runs): " + ", ".join(parts) + ".\n"
    )


def drift_section(claims: dict, records: dict, table: dict) -> str:
    drift = claims["composition_drift"]
    rows = drift["rows"]
    steps = sorted({r["steps"] for r in rows})
    everies = sorted({r["renormalize_every"] for r in rows})
    kernels = list(dict.fromkeys(r["kernel"] for r in rows))
    by = {(r["kernel"], r["renormalize_every"], r["steps"]): r for r in rows}
    angle_rows, group_rows = [], []
    for kernel in kernels:
        for every in everies:
            label = [f"`{kernel}`", "never" if every == 0 else f"every {every}"]
            cells = [
                markdown.fmt(by[(kernel, every, k)]["angle_error_max_rad"], ".2e")
                if (kernel, every, k) in by
                else "-"
                for k in steps
            ]
            angle_rows.append(label + cells)
            last = max((k for k in steps if (kernel, every, k) in by), default=None)
            if last is None:
                continue
            r = by[(kernel, every, last)]
            matrix = kernel.startswith("mat3")
            group_rows.append(
                label
                + [
                    f"{last:,}",
                    markdown.fmt(r["scale_drift_max"], ".2e"),
                    markdown.fmt(r["orthogonality_drift_max"], ".2e") if matrix else "-",
                    markdown.fmt(r["det_drift_max"], ".2e") if matrix else "-",
                ]
            )
    skipped = "".join(f"\n\nSkipped `{s['kernel']}`: {s['reason']}." for s in drift["skipped"])
    return (
        f"{drift['elements']} random steps per row, each composed K times from the identity on "
        "the device, renormalised never, every step or every 100 steps (`quat_renormalize`, "
        "`mat3_renormalize` (Gram-Schmidt), `complex_renormalize` (2 / (1 + |z|^2)) in "
        "`shaders/lib/composition.glsl`). Max angle error against the exact K-fold rotation "
        "(the rotation by K times the step's angle), in radians:\n\n"
        + markdown.md_table(["kernel", "renormalised"] + [f"K = {k:,}" for k in steps], angle_rows)
        + "\n\nHow far the result left the rotation group at the largest K (max over elements):\n\n"
        + markdown.md_table(
            [
                "kernel",
                "renormalised",
                "K",
                "|q| - 1 or column norm - 1",
                "||R^T R - I||",
                "|det R - 1|",
            ],
            group_rows,
        )
        + skipped
        + composition_cost(records, table)
        + "\n"
    )


def plot_drift(claims: dict) -> bytes:
    plt = plots.pyplot()
    fig, ax = plt.subplots(figsize=(7.5, 4.5))
    rows = claims["composition_drift"]["rows"]
    for i, kernel in enumerate(sorted({r["kernel"] for r in rows})):
        for every, style in ((0, "-"), (1, ":")):
            pts = sorted(
                (r["steps"], r["angle_error_max_rad"])
                for r in rows
                if r["kernel"] == kernel and r["renormalize_every"] == every
            )
            if pts:
                ax.plot(
                    [p[0] for p in pts],
                    [max(p[1], 1e-18) for p in pts],
                    style,
                    marker="o",
                    color=plots.series_colour(kernel, i),
                    label=f"{kernel} ("
                    f"{'renormalised every step' if every else 'never renormalised'})",
                )
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel("compositions K")
    ax.set_ylabel("max angle error (rad)")
    ax.set_title("Composition drift on " + claims["device"]["driver_info"])
    ax.grid(True, which="both", alpha=0.3)
    plots.legend_outside(ax)
    return plots.png_bytes(fig)


def interpolation_section(claims: dict) -> str:
    interp = claims["interpolation"]
    rows = [
        [
            f"`{m['method']}`",
            markdown.fmt(m["path_deviation_max_rad"], ".3g"),
            markdown.fmt(m["path_deviation_median_rad"], ".3g"),
            markdown.fmt(m["speed_unevenness_max"], ".3g"),
            markdown.fmt(m["speed_unevenness_median"], ".3g"),
        ]
        for m in interp["methods"]
    ]
    return (
        f"{interp['pairs']} pairs of rotations 0.2-2.6 rad apart, each at {interp['grid']} values "
        "of t on the device. Path deviation: the largest angle between the method's rotation "
        "and the float64 SLERP at the same t. Speed unevenness: (max - min) / mean of the angle "
        "turned per step of t (0 is uniform speed).\n\n"
        + markdown.md_table(
            ["method", "path deviation max (rad)", "median", "speed unevenness max", "median"], rows
        )
        + "\n"
    )


def plot_interpolation(claims: dict) -> bytes:
    plt = plots.pyplot()
    fig, ax = plt.subplots(figsize=(6.5, 4.5))
    for i, m in enumerate(claims["interpolation"]["methods"]):
        ys = m["example_fraction_of_angle"]
        ts = [j / (len(ys) - 1) for j in range(len(ys))]
        ax.plot(ts, ys, marker=".", color=plots.series_colour(m["method"], i), label=m["method"])
    ax.plot([0, 1], [0, 1], color="grey", linewidth=0.8, linestyle="--", label="uniform speed")
    ax.set_xlabel("t")
    ax.set_ylabel("angle from q0 / angle from q0 to q1")
    ax.set_title("One pair: how far along each method is at t")
    ax.grid(True, alpha=0.3)
    plots.legend_outside(ax)
    return plots.png_bytes(fig)


def gimbal_section(claims: dict) -> str:
    g = claims["gimbal_lock"]
    jac = [
        [
            markdown.fmt(r["theta_y_degrees"], "g"),
            markdown.fmt(r["det"], ".3g"),
            markdown.fmt(r["angle_between_x_and_z_axes_degrees"], ".3g"),
        ]
        for r in g["jacobian"]
    ]
    ext = [
        [
            markdown.fmt(r["theta_y_offset_from_90_degrees_rad"], ".0e"),
            ", ".join(f"{a:.6f}" for a in r["angles"]),
            "yes" if r["lock"] else "no",
            markdown.fmt(r["matrix_error_eps"], ".3g"),
        ]
        for r in g["extraction"]
    ]
    return (
        "R = Rx Ry Rz with theta_x = 0.7, theta_z = -0.4. The axes that theta_x and theta_z turn "
        "about are e_x and Rx Ry e_z; the Jacobian of the rotation with respect to the three "
        "angles has determinant cos theta_y, and at theta_y = 90 degrees both angles turn about "
        "one axis: rank 2.\n\n"
        + markdown.md_table(
            ["theta_y (deg)", "det J", "angle between the theta_x and theta_z axes (deg)"], jac
        )
        + "\n\nExtraction on the device (`mat3_to_euler`, Shepperd then Bernardes-Viollet) at "
        "theta_y = 90 degrees minus an offset: near the lock theta_x and theta_z drift apart "
        "individually (only their sum is determined), the lock is flagged with theta_z := 0, "
        "and the matrix of the returned angles stays within its bound of the input.\n\n"
        + markdown.md_table(["offset (rad)", "angles returned", "lock", "matrix error (eps)"], ext)
        + "\n"
    )


#: The map each fractal iterates, where it is not the complex z <- z^2 + c.
ITERATION = {"quat_julia": "q <- q^2 + c over the quaternions"}


def fractal_section(claims: dict, records: dict) -> str:
    parts = []
    for f in claims["fractals"]:
        rate = ""
        if f["kernel"] in records:
            bench = records[f["kernel"]][0]
            rate = (
                f", {bench.median('iterations_per_second') * 1e-9:.2f} G iterations/s in the suite"
            )
        iteration = ITERATION.get(f["kernel"], "z <- z^2 + c")
        # A slice of the quaternion set is sampled at depths under each pixel.
        depth = f.get("depth_samples")
        size = f"{f['width']}x{f['height']}" + (f" pixels x {depth} depths" if depth else "")
        what = "samples" if depth else "pixels"
        parts.append(
            f"![{f['kernel']}]({f['png']})\n\n`{f['kernel']}`: {size}, at most "
            f"{f['iterations_limit']:g} iterations of {iteration}, "
            f"{f['iterations_total']:,.0f} in all"
            f"{rate}; {f['pixels_differing_from_float64'] * 100:.2f}% of {what} escape at a "
            "different count than in float64."
        )
    return "\n\n".join(parts) + "\n"


MEANS_PNG = "means.png"
MEAN_NAMES = {"chordal": "chordal", "karcher": "Karcher"}
#: The kinds of set `rotbench claims` averages, in the order the tables list them.
SET_KINDS = ("plain", "weighted", "antipodal", "weighted, antipodal")


def set_kind(s: dict) -> str:
    """A set's kind as the tables name it: plain, weighted, antipodal (half stored as -q)."""
    return ", ".join(k for k in ("weighted", "antipodal") if s.get(k)) or "plain"


def sorted_sets(means: dict) -> list:
    kinds = {k: i for i, k in enumerate(SET_KINDS)}
    return sorted(means["sets"], key=lambda s: (s["spread_deg"], kinds.get(set_kind(s), 9)))


def bound_value(value) -> float:
    """A bound from the JSON: null is Infinity (JSON has none): no bound could be derived."""
    return math.inf if value is None else float(value)


def degrees(value: float) -> str:
    return f"{value:g} degree" + ("" if value == 1 else "s")


def times(ratio: float) -> str:
    """A ratio as "1.37x" or, from 100 up, "458,000x"."""
    return f"{ratio:.3g}x" if ratio < 100 else f"{float(f'{ratio:.3g}'):,.0f}x"


def means_sets_table(means: dict) -> str:
    rows = []
    for s in sorted_sets(means):
        chordal, karcher = s["chordal"], s["karcher"]
        bound = bound_value(chordal.get("error_bound_rad"))
        iterations = f"{karcher['iterations']} / {karcher['oracle_iterations']}"
        rows.append(
            [
                markdown.fmt(s["spread_deg"], "g"),
                "yes" if s["weighted"] else "no",
                "yes" if s["antipodal"] else "no",
                markdown.fmt_err(chordal["error_rad"], bound),
                markdown.fmt(bound, ".3g") if math.isfinite(bound) else "none: gap too small",
                markdown.fmt(karcher["error_rad"], ".3g"),
                "not derived (measured)",
                iterations + ("" if karcher["converged"] else " (not converged)"),
                markdown.fmt(s["chordal_to_karcher_rad"], ".3g"),
                markdown.fmt(s["device_chordal_to_karcher_rad"], ".3g"),
                markdown.fmt(s["naive_error_rad"], ".3g"),
            ]
        )
    return markdown.md_table(
        [
            "spread (deg)",
            "weighted",
            "antipodal",
            "chordal error (rad)",
            "chordal bound (rad)",
            "Karcher error (rad)",
            "Karcher bound",
            "Karcher iterations (device / float64)",
            "chordal to Karcher, float64 (rad)",
            "chordal to Karcher, device (rad)",
            "naive average's error (rad)",
        ],
        rows,
    )


def means_claim_text(means: dict) -> str:
    """The lecture's claim as numbers: how far apart the two means are as the spread grows,
    where that exceeds the device's own error, and what the naive average gets wrong."""
    sets = sorted_sets(means)
    plain = [s for s in sets if set_kind(s) == "plain"] or sets
    low, high = plain[0], plain[-1]
    parts = [
        "The lecture: Lie groups are *very* useful for taking averages of rotations. Over the "
        f"plain sets the two float64 means are {low['chordal_to_karcher_rad']:.3g} rad apart at "
        f"a spread of {degrees(low['spread_deg'])} and {high['chordal_to_karcher_rad']:.3g} rad "
        f"at {degrees(high['spread_deg'])}."
    ]
    device = max(max(s["chordal"]["error_rad"], s["karcher"]["error_rad"]) for s in sets)
    apart = [s["spread_deg"] for s in plain if s["chordal_to_karcher_rad"] > device]
    if apart:
        parts.append(
            f"From {degrees(min(apart))} up that is more than the device's largest error "
            f"({device:.3g} rad): there the choice of mean matters more than the float "
            "arithmetic."
        )
    else:
        parts.append(
            f"At every spread that is within the device's largest error ({device:.3g} rad): "
            "on these sets the choice of mean is lost in the float arithmetic."
        )
    naive = {}
    for s in sets:
        kind = "the antipodal sets" if s["antipodal"] else "the sets stored with one sign"
        naive[kind] = max(naive.get(kind, 0.0), s["naive_error_rad"])
    said = [f"{v:.3g} rad on {k}" for k, v in naive.items()]
    parts.append(
        "The naive average, normalize(sum w q) with each q's sign as stored, is off the float64 "
        "Karcher mean by up to " + " and ".join(said) + " (half of an antipodal set is stored as "
        "-q, the same rotation: both means take q and -q alike, through q q^T and the log)."
    )
    return " ".join(parts)


def throughput_builds(rows: list) -> list:
    return list(dict.fromkeys(r["kernel"] for r in rows))


def means_throughput_table(throughput: dict) -> str:
    rows = throughput["rows"]
    order = {k: i for i, k in enumerate(throughput_builds(rows))}
    cells = []
    for r in sorted(rows, key=lambda r: (order[r["kernel"]], r["rotations"])):
        seconds = (
            f"{markdown.fmt(r['seconds_median'], '.3g')} ("
            f"{markdown.fmt(r['seconds_min'], '.3g')}-{markdown.fmt(r['seconds_max'], '.3g')})"
        )
        cells.append(
            [
                f"`{r['kernel']}`",
                r["workgroup_sum"],
                r["accumulator"],
                markdown.points_text(int(r["rotations"])),
                seconds,
                markdown.fmt(r["rotations_per_second"] * 1e-6, ",.1f"),
                markdown.fmt(r["fraction_of_copy"] * 100, ".0f", "%"),
                markdown.fmt(r["error_rad"], ".3g"),
            ]
        )
    return markdown.md_table(
        [
            "build",
            "workgroup sum",
            "accumulator",
            "rotations",
            "seconds: median (min-max)",
            "M rotations/s",
            "% of copy",
            "error (rad)",
        ],
        cells,
    )


def default_build(mean: str, means: dict, table: dict) -> str | None:
    """The build the kernel table marks default for this mean, else the one the sets ran."""
    for name, entry in table.items():
        if entry.get("table", "reductions") == "reductions" and entry.get("mean") == mean:
            if entry.get("default"):
                return name
    ran = [s[mean]["kernel"] for s in means["sets"] if "kernel" in s.get(mean, {})]
    return ran[0] if ran else None


def compared_count(rows: list) -> int:
    """The rotation count to compare builds at: the largest at which the most builds ran."""
    counts = {}
    for r in rows:
        counts.setdefault(r["rotations"], set()).add(r["kernel"])
    return max(counts, key=lambda n: (len(counts[n]), n))


def clear_lead(a: dict, b: dict) -> bool:
    """Whether a's slowest repetition was faster than b's fastest."""
    return a["seconds_max"] < b["seconds_min"]


def lead_text(a: dict, b: dict) -> str:
    """Whether a's lead over b is clear of the repetitions' spread."""
    if clear_lead(a, b):
        return "its slowest repetition faster than the other's fastest"
    return "within the spread of the repetitions"


def compare_errors(a: float, b: float) -> str:
    """a against b, where a factor of 2 either way is "about the same as" (rounding noise)."""
    if a < b / 2:
        return "smaller than"
    if a > 2 * b:
        return "larger than"
    return "about the same as"


def default_text(mean: str, means: dict, table: dict) -> str:
    """Which build of one mean is the default, whether it is the fastest measured, and what the
    f64 accumulator costs and buys beside its f32 build: every word from the rows."""
    throughput = means["throughput"]
    rows = [r for r in throughput["rows"] if r["mean"] == mean]
    skipped = {s["kernel"]: s["reason"] for s in throughput.get("skipped", [])}
    default = default_build(mean, means, table)
    name = MEAN_NAMES.get(mean, mean)
    if not rows:
        return f"No {name} build was timed."
    n = compared_count(rows)
    at = {r["kernel"]: r for r in rows if r["rotations"] == n}
    ranked = sorted(at.values(), key=lambda r: -r["rotations_per_second"])
    fastest = ranked[0]
    where = f"at {markdown.points_text(n)} rotations"

    def rate(r):
        return f"{r['rotations_per_second'] * 1e-6:,.1f} M rotations/s"

    def build(r):
        return f"`{r['kernel']}` ({r['workgroup_sum']} sum, {r['accumulator']} accumulator)"

    if default is None:
        parts = [f"No default {name} build is declared (no --kernels table, no sets)."]
    elif default not in at:
        why = f": skipped, {skipped[default]}" if default in skipped else ""
        parts = [f"The default {name} build, `{default}`, was not timed {where}{why}."]
    elif len(ranked) == 1:
        parts = [f"The default {name} build, {build(fastest)}, is the only one timed {where}."]
    elif fastest["kernel"] == default:
        second = ranked[1]
        ratio = fastest["rotations_per_second"] / second["rotations_per_second"]
        parts = [
            f"The default {name} build, {build(fastest)}, is the fastest {where}: "
            f"{rate(fastest)}, {ratio:.2f}x "
            f"the next, `{second['kernel']}` ({rate(second)}), {lead_text(fastest, second)}."
        ]
    else:
        mine = at[default]
        parts = [
            f"The default {name} build, {build(mine)}, is not the fastest {where}: "
            f"{build(fastest)} runs at {rate(fastest)}, "
            f"{fastest['rotations_per_second'] / mine['rotations_per_second']:.2f}x the "
            f"default's {rate(mine)}, {lead_text(fastest, mine)}."
        ]
        errors = f"({mine['error_rad']:.3g} rad against {fastest['error_rad']:.3g})"
        compared = compare_errors(mine["error_rad"], fastest["error_rad"])
        if not clear_lead(fastest, mine):
            parts.append(f"The default's error is {compared} the other's {errors}.")
        elif compared == "smaller than":
            parts.append(
                f"The default's error is smaller {errors}: it is the default for accuracy, not "
                "speed."
            )
        else:
            parts.append(
                f"Its error is {compared} the other's {errors}: on this device the measurements "
                "do not bear the declared default out."
            )
    base = at.get(default) if default in at else None
    doubles = [r for r in at.values() if r["accumulator"] == "f64"]
    if base is not None and base["accumulator"] == "f32":
        doubles = [r for r in doubles if r["workgroup_sum"] == base["workgroup_sum"]] or doubles
    if doubles and base is not None and base["accumulator"] == "f32":
        double = doubles[0]
        cost = double["seconds_median"] / base["seconds_median"]
        overlap = not (clear_lead(double, base) or clear_lead(base, double))
        if compare_errors(double["error_rad"], base["error_rad"]) == "smaller than":
            buys = (
                f"an error of {double['error_rad']:.3g} rad in place of "
                f"{base['error_rad']:.3g}"
                + (
                    f", {times(base['error_rad'] / double['error_rad'])} smaller"
                    if double["error_rad"] > 0
                    else ""
                )
            )
        else:
            buys = (
                f"no smaller error ({double['error_rad']:.3g} rad against "
                f"{base['error_rad']:.3g})"
            )
        parts.append(
            f"The f64 accumulator (`{double['kernel']}`) takes {cost:.2f}x the time of "
            f"`{base['kernel']}` {where} and buys {buys}"
            + ("; the two times are within the spread of the repetitions" if overlap else "")
            + "."
        )
    else:
        f64 = [
            k
            for k in skipped
            if table.get(k, {}).get("mean", k.split("_")[0]) == mean
            and table.get(k, {}).get("accumulator", k.rsplit("_", 1)[-1]) == "f64"
        ]
        if f64:
            parts.append(f"The f64 accumulator (`{f64[0]}`) was skipped: {skipped[f64[0]]}.")
    return " ".join(parts)


def means_section(claims: dict, table: dict) -> str:
    means = claims["means"]
    throughput = means["throughput"]
    skipped = "".join(
        f"\n\nSkipped `{s['kernel']}`: {s['reason']}." for s in throughput.get("skipped", [])
    )
    means_of = list(dict.fromkeys(r["mean"] for r in throughput["rows"])) or [
        "chordal",
        "karcher",
    ]
    return (
        f"{means['rotations']:,} rotations per set, clustered within the spread of a random "
        "centre; weighted sets draw each weight uniform in [0.25, 1.75), antipodal ones store "
        "every other rotation as -q. The chordal mean is the top eigenvector of "
        "M = sum w q q^T (scipy's `Rotation.mean`), M summed on the device; the Karcher "
        "(geodesic) mean iterates mu <- mu exp(sum w log(mu^-1 q) / sum w) on the device until "
        f"its step is below {means['tolerance_rad']:g} rad (at most "
        f"{means['max_iterations']} steps); `shaders/lib/means.glsl`. Errors are angles against "
        "the float64 means of the same float rotations; the chordal bound is derived per set "
        "(`rotbench kernels`), the Karcher mean has none.\n\n"
        + means_sets_table(means)
        + "\n\n"
        + means_claim_text(means)
        + f"\n\n![means]({MEANS_PNG})\n\n"
        + f"Each build of each mean at each rotation count, {throughput['repetitions']} "
        "repetitions; % of copy is its bytes read per second over the copy kernel's; the error "
        "is the build's mean against float64 (for a Karcher build, the whole iteration with "
        "it):\n\n"
        + means_throughput_table(throughput)
        + skipped
        + "\n\n"
        + " ".join(default_text(m, means, table) for m in means_of)
        + "\n"
    )


def means_figure(claims: dict):
    """Against the spread, log y: how far apart the two float64 means are, and how far the
    naive average is from the Karcher mean, one colour per kind of set."""
    plt = plots.pyplot()
    fig, ax = plt.subplots(figsize=(7.5, 4.5))
    sets = sorted_sets(claims["means"])
    values = [v for s in sets for v in (s["chordal_to_karcher_rad"], s["naive_error_rad"]) if v > 0]
    floor = min(values) / 10 if values else 1e-16
    kinds = list(dict.fromkeys(set_kind(s) for s in sets))
    for i, kind in enumerate(kinds):
        mine = [s for s in sets if set_kind(s) == kind]
        xs = [s["spread_deg"] for s in mine]
        for field, style, what in (
            ("chordal_to_karcher_rad", "-", "chordal to Karcher"),
            ("naive_error_rad", "--", "naive average's error"),
        ):
            ax.plot(
                xs,
                [max(s[field], floor) for s in mine],
                style,
                marker="o" if style == "-" else "s",
                color=plots.series_colour(kind, i),
                label=f"{what} ({kind})",
            )
    ax.set_yscale("log")
    ax.set_xlabel("spread (degrees)")
    ax.set_ylabel("angle (rad)")
    plots.with_notes(
        ax,
        "The two means of many rotations, float64, on " + claims["device"]["driver_info"],
        [f"a zero is drawn at {floor:.2g}"]
        if any(v <= 0 for s in sets for v in (s["chordal_to_karcher_rad"], s["naive_error_rad"]))
        else [],
    )
    ax.grid(True, which="both", alpha=0.3)
    plots.legend_outside(ax)
    return fig


def plot_means(claims: dict) -> bytes:
    return plots.png_bytes(means_figure(claims))


HEADLINE_PNG = "headline.png"


def headline_figure(records: dict, table: dict, device: str):
    """The headline figure (plots.headline_figure): per catalogue kernel, its throughput over
    the copy kernel measured beside it (the run's fraction_of_copy), and its bounded error over
    its declared bound."""
    bars = [
        plots.HeadlineBar(
            kernel,
            device,
            bench.median("fraction_of_copy"),
            plots.error_fraction(bench.worst("bounded_err"), kernel_table.bound(table, bench)),
        )
        for kernel, (bench, _) in sorted(records.items())
    ]
    if not bars:
        return None
    return plots.headline_figure(
        bars,
        f"{device}: each catalogue kernel against the copy kernel and against its bound",
        copy_label="throughput / copy kernel measured beside it",
    )


HEADLINE_TEXT = (
    f"![each catalogue kernel against the copy kernel and its bound]({HEADLINE_PNG})\n\n"
    "Left: each catalogue kernel's throughput at its largest point count over the copy kernel "
    "measured beside it (1 = the copy). Right: its error in its own unit over its declared bound "
    "(1 = the bound)."
)


def render(
    claims: dict,
    runs: list,
    command: str | None,
    table: dict,
    jit: dict | None,
    jit_missing: str | None = None,
) -> str:
    records = records_of(runs)
    compute = records_of(runs, rj.COMPUTE_ONLY_FAMILY)
    device = claims["device"]
    head = [
        f"# The catalogue, measured: {device['name']} ({device['driver_info']})",
        "Generated by `rotbench-tools catalogue-report` from the catalogue's benchmarks in "
        "`rotbench run` and from `rotbench claims`.",
    ]
    head.append(markdown.made_by(command, runs))
    if rj.partial_notes(runs):
        head.append(rj.partial_notes(runs))
    if records:
        head.append(HEADLINE_TEXT)
    sections = [
        ("Per-point rotations: storage and bandwidth", storage_section(records, table, compute)),
        (
            "The catalogue",
            catalogue_section(records, table) if records else "No --suite file given.\n",
        ),
        ("Comparisons and their basis", comparisons_section(records, compute, table)),
        ("Rooflines", roofline_section(records, compute, table)),
        ("What llvmpipe compiled", jit_section(records, compute, jit, jit_missing)),
        ("Composition drift", drift_section(claims, records, table) + "\n![drift](drift.png)\n"),
        (
            "Interpolation",
            interpolation_section(claims) + "\n![interpolation](interpolation.png)\n",
        ),
        ("Gimbal lock", gimbal_section(claims)),
    ]
    if "means" in claims:
        sections.append(("Means", means_section(claims, table)))
    sections.append(("Complex iteration", fractal_section(claims, records)))
    return (
        "\n\n".join(head) + "\n\n" + "\n".join(f"## {title}\n\n{body}" for title, body in sections)
    )


def main(argv) -> int:
    args = parse_args(argv)
    claims = load_claims(args.folder)
    runs = rj.load_runs(args.suite, journal_ok=True)
    table = kernel_table.load(args.kernels)
    jit = rj.load_jit_counts(args.jit).cases if args.jit else None
    text = render(claims, runs, args.command, table, jit, args.jit_missing)
    device = claims["device"]["name"]
    figure = headline_figure(records_of(runs), table, grouping.short_name(device))
    if figure is not None:
        rj.write_atomic(os.path.join(args.folder, HEADLINE_PNG), plots.png_bytes(figure))
    rj.write_atomic(os.path.join(args.folder, "drift.png"), plot_drift(claims))
    rj.write_atomic(os.path.join(args.folder, "interpolation.png"), plot_interpolation(claims))
    if "means" in claims:
        rj.write_atomic(os.path.join(args.folder, MEANS_PNG), plot_means(claims))
    page = os.path.join(args.folder, "CATALOGUE.md")
    rj.write_atomic(page, text.encode())
    print(f"{PROG}: wrote {page}")
    return 0


run = rj.command(PROG, main)  # rotbench-tools catalogue-report (__main__.py)
