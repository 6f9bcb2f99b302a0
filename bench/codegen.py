#!/usr/bin/python3
"""What llvmpipe generates for rotbench's point kernels: x86 instruction counts per kernel.

Usage:
    codegen.py --rotbench build/release/src/rotbench --device "Mesa 25.0.7" \
        --kernels copy,mat3,quat_fast --layouts padded,soa \
        [--addressing device-address,descriptors,subgroup-uniform] [--storage float32,float16] \
        --out results/levers/CODEGEN.md

For each build (each addressing over float32, and device addresses over float16 when --storage
names it), kernel and layout it runs `rotbench run` on a few points with GALLIVM_DEBUG=asm (and
the shader cache off, so every shader is compiled and printed), takes the disassembly of the
kernel's compute function (`cs_co_variant`; a run compiles its copy ceiling first and the
kernel last), and counts its instructions by class. Every kernel is compiled at one point per
lane, so the function is one 8-lane step and its static counts are per 8 points; its backward
jumps (loops, whose bodies run more than once) are counted too. Writes the Markdown
atomically; bad input: one stderr line, exit status 2.
"""
from __future__ import annotations

import json
import os
import re
import subprocess
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import report  # noqa: E402
import rotbench_json as rj  # noqa: E402

PROG = "codegen.py"
# The variant every kernel is compiled in, pinned so that every count is of the same step: one
# point per lane, so that no loop over points per invocation is left for the count to miss
# (gallivm unrolls some and not others) and the function's static count is per 8 points.
WORKGROUP_SIZE = 256
POINTS_PER_INVOCATION = 1
FUNCTION = "cs_co_variant"

# Instruction classes, tested in order on (mnemonic, operands) in AT&T syntax.
# vpinsrw/vpextrw with a memory operand are one 16-bit lane each: x86 has no 16-bit gather or
# scatter, so a float16 array is read and written a lane at a time.
SCALAR_MEMORY = re.compile(
    r"^(?:v?movd|v?movss|vpinsrd|vpextrd|vpinsrw|vpextrw|vextractps|vinsertps|movl|movw|movzwl)$")
CLASSES = (
    ("float16 conversion", lambda m, ops: m in ("vcvtph2ps", "vcvtps2ph")),
    ("gather", lambda m, ops: "gather" in m),
    ("scatter", lambda m, ops: "scatter" in m),
    ("scalar load/store", lambda m, ops: SCALAR_MEMORY.match(m) is not None and "(" in ops
     and "%rsp" not in ops and "%rbp" not in ops),  # stack spills are not the kernel's data
    ("vector load/store", lambda m, ops: re.match(r"^vmov(?:aps|ups|dqa|dqu)\w*$", m) is not None
     and "(" in ops),
    ("FP arithmetic", lambda m, ops: re.match(
        r"^v(?:f?n?m(?:add|sub)\d*|add|sub|mul|div|sqrt|max|min)[ps][sd]$", m) is not None),
)


def classify(mnemonic: str, operands: str) -> str:
    return next((name for name, test in CLASSES if test(mnemonic, operands)), "other")


def is_backward_jump(mnemonic: str, operands: str) -> bool:
    """A jump to a lower address: the disassembler prints the target as a signed offset."""
    return mnemonic.startswith("j") and operands.strip().startswith("-")


def functions(dump: str) -> list:
    """The bodies, as (mnemonic, operands) lists, of every FUNCTION in a GALLIVM_DEBUG=asm dump."""
    bodies, current = [], None
    for line in dump.splitlines():
        if re.match(r"^[A-Za-z_][\w.]*:$", line):
            current = [] if line[:-1] == FUNCTION else None
            if current is not None:
                bodies.append(current)
        elif current is not None:
            match = re.match(r"^\s+[0-9a-f]+:\s+([a-z][a-z0-9]*)\s*(.*)$", line)
            if match:
                current.append((match.group(1), match.group(2)))
    return bodies


def builds(addressings: str, storages: str) -> list:
    """(addressing, storage) pairs: every addressing over float32, float16 over device addresses
    (the only build it has)."""
    out = []
    for storage in storages.split(","):
        if storage not in ("float32", "float16"):
            raise rj.BadInput("--storage", f"'{storage}' is not float32 or float16")
        for addressing in addressings.split(","):
            if storage == "float32" or addressing == "device-address":
                out.append((addressing, storage))
    return out


def kernel_counts(rotbench: str, device: str, build: tuple, kernel: str, layout: str) -> dict:
    env = dict(os.environ, GALLIVM_DEBUG="asm", MESA_SHADER_CACHE_DISABLE="true")
    env.setdefault("XDG_RUNTIME_DIR", "/tmp")
    addressing, storage = build
    cmd = [rotbench, "run", "--device", device, "--addressing", addressing, "--storage", storage,
           "--kernels", kernel,
           "--layouts", layout, "--workgroup-size", str(WORKGROUP_SIZE),
           "--points-per-invocation", str(POINTS_PER_INVOCATION), "--points", "4096", "--repetitions", "1", "--no-cpu"]
    proc = subprocess.run(cmd, env=env, capture_output=True, text=True, timeout=300, check=False)
    if proc.returncode != 0:
        last = (proc.stderr.strip().splitlines() or ["no output"])[-1]
        raise rj.BadInput(rotbench, f"'{' '.join(cmd)}' failed: {last}")
    bodies = functions(proc.stderr)
    expected = 1 if kernel in rj.CEILING_KERNELS else 2
    if len(bodies) != expected:
        raise rj.BadInput(rotbench, f"{kernel}/{layout}: expected {expected} compute functions in "
                                    f"the GALLIVM_DEBUG=asm dump, found {len(bodies)} (is "
                                    f"'{device}' an llvmpipe device?)")
    counts = {name: 0 for name, _ in CLASSES}
    counts["other"] = 0
    for mnemonic, operands in bodies[-1]:
        counts[classify(mnemonic, operands)] += 1
    counts["total"] = len(bodies[-1])
    counts["backward jumps"] = sum(is_backward_jump(m, ops) for m, ops in bodies[-1])
    return counts


def render(rows: list, device: str, command: str) -> str:
    columns = [name for name, _ in CLASSES] + ["other", "total", "backward jumps"]
    lines = ["| addressing | storage | kernel | layout | " + " | ".join(columns) + " |",
             "|" + " --- |" * (len(columns) + 4)]
    for (addressing, storage), kernel, layout, counts in rows:
        cells = [str(counts[c]) for c in columns]
        lines.append(f"| {addressing} | {storage} | {kernel} | {layout} | " + " | ".join(cells)
                     + " |")
    return "\n".join([
        f"# What llvmpipe generates: {device}",
        "",
        "x86 instructions in each kernel's compute function per 8 points, counted from the "
        "`GALLIVM_DEBUG=asm` disassembly by `bench/codegen.py`. The function (`cs_co_variant`) "
        f"runs one 8-lane step of a {WORKGROUP_SIZE}-invocation workgroup at "
        f"{POINTS_PER_INVOCATION} point per lane (the kernels are compiled so for this count), "
        "so its static counts are per 8 points; the few instructions of its set-up and of "
        "untaken branches are counted too. Scalar loads and stores exclude the stack; over "
        "float16 storage they are the 16-bit lane inserts and extracts (`vpinsrw`, `vpextrw`) "
        "that x86, with no 16-bit gather or scatter, reads and writes it with. The "
        "counts are static: a backward jump marks a loop whose body runs more than once "
        "(in the descriptor build, loops over the lanes), so those rows count fewer "
        "instructions than run. See docs/performance.md for what the counts explain.",
        "",
        "Reproduce with:",
        "",
        "```",
        command,
        "```",
        "",
        *lines,
        "",
    ])


def main(argv) -> int:
    parser = rj.OneLineArgumentParser(prog=PROG, description=__doc__.splitlines()[0])
    parser.add_argument("--rotbench", required=True)
    parser.add_argument("--device", required=True)
    parser.add_argument("--kernels", required=True)
    parser.add_argument("--layouts", required=True)
    parser.add_argument("--addressing", default="device-address,descriptors,subgroup-uniform")
    parser.add_argument("--storage", default="float32")
    parser.add_argument("--out", required=True)
    parser.add_argument("--command", default=None)
    args = parser.parse_args(argv)
    if not os.access(args.rotbench, os.X_OK):
        raise rj.BadInput(args.rotbench, "not an executable (build rotbench first)")
    table = subprocess.run([args.rotbench, "kernels", "--json"], capture_output=True, text=True,
                           timeout=60, check=True).stdout
    dims = {k["name"]: k["dim"] for k in json.loads(table) if k.get("table") == "points"}
    rows = []
    for build in builds(args.addressing, args.storage):
        for kernel in args.kernels.split(","):
            if kernel not in dims:
                raise rj.BadInput(args.rotbench, f"'{kernel}' is not a point kernel")
            for layout in args.layouts.split(","):
                if layout == "packed" and dims[kernel] == 2:
                    continue  # 2D points have no packed layout distinct from padded
                rows.append((build, kernel, layout, kernel_counts(
                    args.rotbench, args.device, build, kernel, layout)))
    command = args.command or " ".join([PROG] + argv)
    report.write_atomic(args.out, render(rows, args.device, command).encode())
    print(args.out)
    return 0


if __name__ == "__main__":
    rj.run_main(PROG, main)
