"""What llvmpipe generates for rotbench's point kernels: x86 instruction counts per kernel.

Usage:
    rotbench-tools codegen --rotbench build/release/rotbench \
        --device "Mesa 25.0.7[,Mesa 26.2.6...]" \
        --kernels copy,mat3,quat_fast --layouts padded,soa \
        [--addressing device-address,descriptors,subgroup-uniform] [--storage float32,float16] \
        --out CODEGEN.md
    rotbench-tools codegen --dump STDERR.txt --run RUN.json --json JIT.json
    rotbench-tools codegen --rotbench build/release/rotbench --capture JIT.json [--missing-ok] \
        -- --device "Mesa 26.2.6" --kernels copy,quat_fast [RUN-ARGUMENTS...]

The second form counts the JIT code of every case of one `rotbench run --json RUN.json`
made with GALLIVM_DEBUG=asm and MESA_SHADER_CACHE_DISABLE=true, from its stderr: rotbench
names each case's pipeline on a line of its own before llvmpipe compiles it, and each case's
counts are those of the first compute function after that line, in the variant the run used.
JIT.json holds the run's context and, per case, the counts by class: the static, exact cost
measure of the CI gate (rotbench-tools compare --jit). The third form makes that run itself (in the
variant of the first form, below) and writes its counts; where the driver prints no code (Mesa
22.3.6's release build), --missing-ok says so and writes nothing.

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
import tempfile

from rotbench_tools import rotbench_json as rj

PROG = "rotbench-tools codegen"
# The variant every kernel is compiled in, pinned so that every count is of the same step: one
# point per lane, so that no loop over points per invocation is left for the count to miss
# (gallivm unrolls some and not others) and the function's static count is per 8 points.
WORKGROUP_SIZE = 256
POINTS_PER_INVOCATION = 1
FUNCTION = "cs_co_variant"
# Mesa 26 compiles a compute shader without barriers as one function, with no coroutine: its
# step is this one's body.
PLAIN_FUNCTION = "cs_variant"
POINTS = 4096

# Instruction classes, tested in order on (mnemonic, operands) in AT&T syntax.
# vpinsrw/vpextrw with a memory operand are one 16-bit lane each: x86 has no 16-bit gather or
# scatter, so a float16 array is read and written a lane at a time.
SCALAR_MEMORY = re.compile(
    r"^(?:v?movd|v?movss|vpinsrd|vpextrd|vpinsrw|vpextrw|vextractps|vinsertps|movl|movw|movzwl)$"
)
CLASSES = (
    ("float16 conversion", lambda m, ops: m in ("vcvtph2ps", "vcvtps2ph")),
    ("gather", lambda m, ops: "gather" in m),
    ("scatter", lambda m, ops: "scatter" in m),
    (
        "scalar load/store",
        lambda m, ops: SCALAR_MEMORY.match(m) is not None
        and "(" in ops
        and "%rsp" not in ops
        and "%rbp" not in ops,
    ),  # stack spills are not the kernel's data
    (
        "vector load/store",
        lambda m, ops: re.match(r"^vmov(?:aps|ups|dqa|dqu)\w*$", m) is not None and "(" in ops,
    ),
    # a * b + c in one rounding: what contraction makes of a product and a sum
    ("FMA", lambda m, ops: re.match(r"^vfn?m(?:add|sub)\d*[ps][sd]$", m) is not None),
    (
        "FP arithmetic",
        lambda m, ops: re.match(r"^v(?:add|sub|mul|div|sqrt|max|min)[ps][sd]$", m) is not None,
    ),
)


def classify(mnemonic: str, operands: str) -> str:
    return next((name for name, test in CLASSES if test(mnemonic, operands)), "other")


def is_backward_jump(mnemonic: str, operands: str) -> bool:
    """A jump to a lower address: the disassembler prints the target as a signed offset."""
    return mnemonic.startswith("j") and operands.strip().startswith("-")


LABEL = re.compile(r"^[A-Za-z_][\w.]*:$")
INSTRUCTION = re.compile(r"^\s+[0-9a-f]+:\s+([a-z][a-z0-9]*)\s*(.*)$")
PIPELINE_LINE = re.compile(r"^rotbench: pipeline (\S+)$")


def compute_functions(dump: str) -> list:
    """(case, name, body) of every FUNCTION and PLAIN_FUNCTION in a GALLIVM_DEBUG=asm dump, the
    body as (mnemonic, operands) pairs and the case the last `rotbench: pipeline <case>` line
    before it named (None before any)."""
    out, case, current = [], None, None
    for line in dump.splitlines():
        named = PIPELINE_LINE.match(line)
        if named:
            case, current = named.group(1), None
        elif LABEL.match(line):
            name = line[:-1]
            current = [] if name in (FUNCTION, PLAIN_FUNCTION) else None
            if current is not None:
                out.append((case, name, current))
        elif current is not None:
            match = INSTRUCTION.match(line)
            if match:
                current.append((match.group(1), match.group(2)))
    return out


def functions(dump: str) -> list:
    """The bodies of every FUNCTION in a dump."""
    return [body for _, name, body in compute_functions(dump) if name == FUNCTION]


def functions_by_case(dump: str) -> dict:
    """case -> body of the first FUNCTION after each `rotbench: pipeline <case>` line, or of
    its first PLAIN_FUNCTION where the case has no FUNCTION (Mesa 26)."""
    found = [(case, name, body) for case, name, body in compute_functions(dump) if case]
    out = {}
    for case, name, body in found:
        if name == FUNCTION:
            out.setdefault(case, body)
    for case, name, body in found:
        if name == PLAIN_FUNCTION:
            out.setdefault(case, body)
    return out


def count(body: list) -> dict:
    """Instructions of one function by class, with the total and the backward jumps."""
    counts = {name: 0 for name, _ in CLASSES}
    counts["other"] = 0
    for mnemonic, operands in body:
        counts[classify(mnemonic, operands)] += 1
    counts["total"] = len(body)
    counts["backward jumps"] = sum(is_backward_jump(m, ops) for m, ops in body)
    # Instructions that read or write the stack frame: spills and reloads of values the
    # registers could not hold, and arrays kept in memory (a dynamically indexed vector).
    counts["stack"] = sum(("(%rsp" in ops or "(%rbp" in ops) for _, ops in body)
    return counts


def builds(built: list, addressings: str, storages: str) -> list:
    """The (addressing, storage) pairs asked for that the kernels are built in (`builds` of
    `rotbench kernels --json`), in the order asked."""
    known = {storage for _, storage in built}
    out = []
    for storage in storages.split(","):
        if storage not in known:
            raise rj.BadInput("--storage", f"'{storage}' is not one of {', '.join(sorted(known))}")
        for addressing in addressings.split(","):
            if (addressing, storage) in built:
                out.append((addressing, storage))
    return out


def capture(rotbench: str, run_args: list, env: dict = None) -> str:
    """The stderr of `rotbench run RUN_ARGS` compiled for counting: GALLIVM_DEBUG=asm with the
    shader cache off (every shader compiled and printed), POINTS points at one point per lane,
    one repetition, no CPU families. BadInput when the run fails."""
    env = dict(os.environ if env is None else env, GALLIVM_DEBUG="asm")
    env.update(MESA_SHADER_CACHE_DISABLE="true")
    env.setdefault("XDG_RUNTIME_DIR", "/tmp")
    cmd = [rotbench, "run", *run_args, "--workgroup-size", str(WORKGROUP_SIZE)]
    cmd += ["--points-per-invocation", str(POINTS_PER_INVOCATION), "--points", str(POINTS)]
    cmd += ["--repetitions", "1", "--no-cpu"]
    proc = subprocess.run(
        cmd,
        env=env,
        stdout=subprocess.DEVNULL,
        stderr=subprocess.PIPE,
        text=True,
        errors="replace",
        timeout=600,
        check=False,
    )
    if proc.returncode != 0:
        last = (proc.stderr.strip().splitlines() or ["no output"])[-1]
        raise rj.BadInput(rotbench, f"'{' '.join(cmd)}' failed: {last}")
    return proc.stderr


# A release llvmpipe built without GALLIVM_DEBUG support (Mesa 22.3.6) prints no code.
NO_CODE = (
    "printed no JIT code under GALLIVM_DEBUG=asm (no llvmpipe, or a release build without it, as "
    "Mesa 22.3.6's: results/archive/levers/MESA22-JIT.md reads that one's code from memory instead)"
)


def has_code(dump: str) -> bool:
    return re.search(rf"^(?:{FUNCTION}|{PLAIN_FUNCTION}):", dump, re.MULTILINE) is not None


def kernel_counts(rotbench: str, device: str, build: tuple, kernel: str, layout: str):
    """The counts of one kernel's compute function; None where the driver prints no code."""
    addressing, storage = build
    args = ["--device", device, "--addressing", addressing, "--storage", storage]
    dump = capture(rotbench, args + ["--kernels", kernel, "--layouts", layout])
    if not has_code(dump):
        return None
    case = f"gpu/{kernel}/{layout}/{POINTS}"
    body = functions_by_case(dump).get(case)
    if body is None:
        raise rj.BadInput(
            rotbench,
            f"no {FUNCTION} of {case} in the GALLIVM_DEBUG=asm dump (is "
            f"'{device}' an llvmpipe device?)",
        )
    return count(body)


def render(rows: list, devices: list, command: str, silent: list = ()) -> str:
    """One row per (device, build, kernel, layout); a device column when there are several."""
    columns = [name for name, _ in CLASSES] + ["other", "total", "backward jumps"]
    first = ["device"] if len(devices) > 1 else []
    head = first + ["addressing", "storage", "kernel", "layout"]
    lines = [
        "| " + " | ".join(head + columns) + " |",
        "|" + " --- |" * (len(columns) + len(head)),
    ]
    for device, (addressing, storage), kernel, layout, counts in rows:
        cells = ([device] if first else []) + [addressing, storage, kernel, layout]
        cells += [str(counts[c]) for c in columns]
        lines.append("| " + " | ".join(cells) + " |")
    return "\n".join(
        [
            f"# What llvmpipe generates: {', '.join(devices)}",
            "",
            "x86 instructions in each kernel's compute function per 8 points, counted from the "
            "`GALLIVM_DEBUG=asm` disassembly by `rotbench-tools codegen`. The function "
            f"(`cs_co_variant`) runs one 8-lane step of a {WORKGROUP_SIZE}-invocation workgroup at "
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
            *[f"{device} {NO_CODE}.\n" for device in silent],
        ]
    )


def counts_of(dump: str, run: rj.Run, where: str) -> dict:
    """The counts document of one run: its context and each of its device cases' counts."""
    bodies = functions_by_case(dump)
    cases = {}
    for name in sorted(list(run.benchmarks) + list(run.records)):
        case = rj.case_name(name)
        if not case.startswith(("gpu/", "gpu_compute/")):
            continue
        if case not in bodies:
            raise rj.BadInput(
                where,
                f"no {FUNCTION} after a 'rotbench: pipeline {case}' "
                "line (run with GALLIVM_DEBUG=asm and "
                "MESA_SHADER_CACHE_DISABLE=true on llvmpipe)",
            )
        cases[case] = count(bodies[case])
    if not cases:
        raise rj.BadInput(run.path, "no device cases")
    return {"context": run.context, "cases": cases}


def dump_counts(dump_path: str, run_path: str) -> dict:
    """The --dump form's document, from a run's stderr and its JSON."""
    try:
        with open(dump_path, encoding="utf-8", errors="replace") as handle:
            dump = handle.read()
    except OSError as err:
        raise rj.BadInput(dump_path, f"cannot read: {err.strerror or err}") from None
    return counts_of(dump, rj.load_run(run_path), dump_path)


def captured_counts(rotbench: str, run_args: list, where: str, env: dict = None):
    """The counts document of `rotbench run RUN_ARGS` made by capture(); None where the driver
    prints no code."""
    with tempfile.TemporaryDirectory() as scratch:
        run_json = os.path.join(scratch, "run.json")
        dump = capture(rotbench, run_args + ["--json", run_json], env)
        if not has_code(dump):
            return None
        return counts_of(dump, rj.load_run(run_json), where)


def capture_counts(rotbench: str, run_args: list, out: str, missing_ok: bool) -> int:
    """The --capture form: run, count, write OUT; or, where the driver prints no code, say so
    and write nothing (an error unless missing_ok)."""
    doc = captured_counts(rotbench, run_args, " ".join(run_args))
    if doc is None:
        if not missing_ok:
            raise rj.BadInput(rotbench, f"the device {NO_CODE}")
        print(f"{PROG}: the device {NO_CODE}; {out} not written", file=sys.stderr)
        return 0
    rj.write_atomic(out, (json.dumps(doc, indent=1) + "\n").encode())
    print(out)
    return 0


def main(argv) -> int:
    argv, run_args = rj.split_run_arguments(argv)
    parser = rj.OneLineArgumentParser(prog=PROG, description=__doc__.splitlines()[0])
    parser.add_argument("--rotbench")
    parser.add_argument("--device")
    parser.add_argument("--kernels")
    parser.add_argument("--layouts")
    parser.add_argument("--addressing", default="device-address,descriptors,subgroup-uniform")
    parser.add_argument("--storage", default="float32")
    parser.add_argument("--out", help="the Markdown table (first form)")
    parser.add_argument("--command", default=None)
    parser.add_argument("--dump", help="a run's stderr with GALLIVM_DEBUG=asm (second form)")
    parser.add_argument("--run", help="that run's --json file")
    parser.add_argument("--json", help="where the second form writes its counts")
    parser.add_argument("--capture", metavar="JIT.json", help="the third form: run and count")
    parser.add_argument(
        "--missing-ok", action="store_true", help="with --capture: no code is no error"
    )
    args = parser.parse_args(argv)
    if args.capture is not None:
        if args.rotbench is None or not run_args:
            parser.error("--capture needs --rotbench and the run's arguments after --")
        return capture_counts(args.rotbench, run_args, args.capture, args.missing_ok)
    if args.dump is not None:
        for name in ("run", "json"):
            if getattr(args, name) is None:
                parser.error(f"--dump needs --{name}")
        doc = dump_counts(args.dump, args.run)
        rj.write_atomic(args.json, (json.dumps(doc, indent=1) + "\n").encode())
        print(args.json)
        return 0
    for name in ("rotbench", "device", "kernels", "layouts", "out"):
        if getattr(args, name) is None:
            parser.error(f"--{name} is required (or --dump, --run and --json)")
    if not os.access(args.rotbench, os.X_OK):
        raise rj.BadInput(args.rotbench, "not an executable (build rotbench first)")
    table = subprocess.run(
        [args.rotbench, "kernels", "--json"], capture_output=True, text=True, timeout=60, check=True
    ).stdout
    points = [k for k in json.loads(table) if k.get("table") == "points"]
    dims = {k["name"]: k["dim"] for k in points}
    rows = []
    devices = args.device.split(",")
    for kernel in args.kernels.split(","):
        if kernel not in dims:
            raise rj.BadInput(args.rotbench, f"'{kernel}' is not a point kernel")
    cells = [
        (build, kernel, layout)
        for build in builds([tuple(b) for b in points[0]["builds"]], args.addressing, args.storage)
        for kernel in args.kernels.split(",")
        for layout in args.layouts.split(",")
        if not (layout == "packed" and dims[kernel] == 2)  # 2D points: packed is padded
    ]
    silent = []  # the devices that print no code: named under the table
    for device in devices:
        for build, kernel, layout in cells:
            counts = kernel_counts(args.rotbench, device, build, kernel, layout)
            if counts is None:
                silent.append(device)
                break
            rows.append((device, build, kernel, layout, counts))
    printing = [d for d in devices if d not in silent]
    if not printing:
        raise rj.BadInput(args.rotbench, f"{', '.join(devices)} {NO_CODE}")
    command = args.command or " ".join([PROG] + argv)
    rj.write_atomic(args.out, render(rows, printing, command, silent).encode())
    print(args.out)
    return 0


run = rj.command(PROG, main)  # rotbench-tools codegen (__main__.py)
