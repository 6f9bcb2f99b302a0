"""Where a running llvmpipe kernel spends its time, from its JIT code and perf samples.

Usage:
    rotbench-tools jit-profile --build NAME DISASSEMBLY SAMPLES RUN.json [--build ...]
                   --out MESA22-JIT.md [--command "..."] [--subject "a running soa copy"]
                   [--points-per-lane 1]

DISASSEMBLY is `objdump -D -b binary -m i386:x86-64 --adjust-vma=...` of the executable pages
the JIT code lives in, SAMPLES the sampled instruction pointers (`perf script -F ip`), one per
line, RUN.json a timed `rotbench run` of the same kernel and variant. For each build it takes
the function (code between two `ret`s) that holds most samples,
the kernel, and gives its instruction count (static, and as run when each short loop runs once
per lane) and the rate at which those run, the share of the samples that fall inside its short
loops (a backward jump of under 256 bytes: gallivm's loops over the 8 lanes), and the
instructions the most samples land on. scripts/mesa22-jit.sh produces the inputs. Writes the
Markdown atomically; bad input: one stderr line, exit status 2.
"""
from __future__ import annotations

import collections
import os
import re

from rotbench_tools import codegen
from rotbench_tools import markdown
from rotbench_tools import rotbench_json as rj

PROG = "rotbench-tools jit-profile"
INSTRUCTION = re.compile(r"^\s*([0-9a-f]+):\s+(?:[0-9a-f]{2} )+\s*(\S+)\s*(.*)$")
SHORT_LOOP_BYTES = 256
LANES = 8  # llvmpipe's 256-bit vectors of 32-bit lanes
TOP = 5


def read_instructions(path: str) -> list:
    """(address, mnemonic, operands) of every instruction objdump printed."""
    with open(path, encoding="utf-8") as handle:
        found = [INSTRUCTION.match(line) for line in handle]
    instructions = [(int(m.group(1), 16), m.group(2), m.group(3).strip()) for m in found if m]
    if not instructions:
        raise rj.BadInput(path, "no instructions: not an objdump disassembly")
    return instructions


def read_samples(path: str) -> collections.Counter:
    samples = collections.Counter()
    with open(path, encoding="utf-8") as handle:
        for line in handle:
            if line.strip():
                try:
                    samples[int(line.split()[0], 16)] += 1
                except ValueError:
                    raise rj.BadInput(path, f"not an instruction pointer: {line.strip()!r}")
    if not samples:
        raise rj.BadInput(path, "no samples")
    return samples


def functions(instructions: list) -> list:
    """The instruction lists between one `ret` and the next."""
    bodies, current = [], []
    for instruction in instructions:
        current.append(instruction)
        if instruction[1].startswith("ret"):
            bodies.append(current)
            current = []
    return bodies + ([current] if current else [])


def short_loops(body: list) -> list:
    """[target, jump] address ranges of the backward jumps of under SHORT_LOOP_BYTES."""
    loops = []
    for address, mnemonic, operands in body:
        target = re.match(r"^0x([0-9a-f]+)", operands)
        if mnemonic.startswith("j") and target:
            start = int(target.group(1), 16)
            if 0 < address - start < SHORT_LOOP_BYTES:
                loops.append((start, address))
    return loops


def profile(dis_path: str, samples_path: str) -> dict:
    instructions = read_instructions(dis_path)
    samples = read_samples(samples_path)
    total = sum(samples.values())

    def samples_in(body):
        return sum(samples[address] for address, _, _ in body)

    kernel = max(functions(instructions), key=samples_in)
    in_kernel = samples_in(kernel)
    if in_kernel == 0:
        raise rj.BadInput(samples_path, f"no sample falls in the code of {dis_path}")
    loops = short_loops(kernel)
    # A sample names the instruction after the one that waited, so a loop's closing jump and
    # the instruction after it count as inside.
    in_loops = sum(
        n
        for address, n in samples.items()
        if any(start <= address <= end + 8 for start, end in loops)
    )
    after = {address: (mnemonic, operands) for address, mnemonic, operands in kernel}
    previous = {}
    for (address, _, _), (_, mnemonic, operands) in zip(kernel[1:], kernel):
        previous[address] = f"{mnemonic} {operands}".strip()
    top = [
        (n, previous.get(address, " ".join(after.get(address, ("?", ""))).strip()))
        for address, n in samples.most_common()
        if address in after
    ][:TOP]
    # Each short loop runs once per lane: its body LANES times, not once.
    run = len(kernel) + sum(
        (LANES - 1) * sum(1 for a, _, _ in kernel if start <= a <= end) for start, end in loops
    )
    classes = codegen.count([(mnemonic, operands) for _, mnemonic, operands in kernel])
    return {
        "classes": classes,
        "instructions": len(kernel),
        "run": run,
        "share": in_kernel / total,
        "loops": len(loops),
        "in_loops": in_loops / in_kernel,
        "top": top,
        "total": total,
    }


def device_rate(path: str) -> float:
    """Gpoint/s of the run's one device benchmark (median over repetitions)."""
    benches = [b for b in rj.load_run(path).benchmarks.values() if b.family == "gpu"]
    if len(benches) > 1:  # a rotation's run holds its copy ceiling too
        benches = [b for b in benches if not b.is_ceiling]
    if len(benches) != 1:
        raise rj.BadInput(path, f"expected one device benchmark, found {len(benches)}")
    return benches[0].median("points_per_second") * 1e-9


def time_split(p: dict) -> str:
    """The time of 8 points (8 / rate) that the kernel's samples spend in its short loops and
    elsewhere in it: where a rotation's time goes beside its copy's."""
    ns = 8 / p["rate"] * p["share"]
    return f"{ns * p['in_loops']:.1f} + {ns * (1 - p['in_loops']):.1f}"


def render(builds: list, command: str, subject: str, points_per_lane: int) -> str:
    header = [
        "build",
        "Gpoint/s",
        "kernel function: instructions",
        "gathers, scatters",
        "FP (FMA)",
        "stack accesses",
        "short loops",
        f"instructions run per 8 points (loops x {LANES})",
        "instructions run per ns",
        "samples in the kernel",
        "of those, inside its short loops",
        "ns per 8 points: in its short loops + elsewhere in the kernel",
    ]
    rows = [
        [
            name,
            f"{p['rate']:.3f}",
            p["instructions"],
            f"{p['classes']['gather']}, {p['classes']['scatter']}",
            f"{p['classes']['FP arithmetic'] + p['classes']['FMA']} ({p['classes']['FMA']})",
            p["classes"]["stack"],
            p["loops"],
            f"{p['run'] / points_per_lane:.0f}",
            f"{p['run'] / points_per_lane / LANES * p['rate']:.1f}",
            f"{p['share'] * 100:.0f}% of {p['total']}",
            f"{p['in_loops'] * 100:.0f}%",
            time_split(p),
        ]
        for name, p in builds
    ]
    lines = [
        "# Mesa 22.3.6's JIT code, sampled",
        "",
        "Mesa 22.3.6's release build prints no disassembly (`GALLIVM_DEBUG` needs a debug "
        f"build), so `scripts/mesa22-jit.sh` samples {subject} "
        "with `perf record -e cpu-clock`, dumps the JIT code pages with gdb and "
        "disassembles them with objdump; `rotbench-tools jit-profile` takes the function that "
        "holds most samples (the kernel: one 8-lane step of "
        f"{points_per_lane} point{'s' if points_per_lane > 1 else ''} per lane), counts "
        "its instructions and where the samples fall; the rate is of a separate timed run of "
        "the same build (all cores), so the time of 8 points splits as the kernel's samples "
        "do. A short loop is a backward jump of "
        f"under {SHORT_LOOP_BYTES} bytes: gallivm's loops over the 8 lanes, one per load "
        "or store. The instruction classes are `rotbench-tools codegen`'s; a stack access reads or "
        "writes the frame: a spill, a reload, or an array kept in memory. See "
        "docs/performance.md.",
        "",
    ]
    if command:
        lines += ["Reproduce with:", "", markdown.code_block(command), ""]
    lines += [markdown.md_table(header, rows), ""]
    for name, p in builds:
        lines += [f"Instructions the most samples follow, {name}:", ""]
        lines += [f"- {n} samples: `{text}`" for n, text in p["top"]]
        lines.append("")
    return "\n".join(lines)


def main(argv) -> int:
    parser = rj.OneLineArgumentParser(prog=PROG, description=__doc__.splitlines()[0])
    parser.add_argument(
        "--build",
        nargs=4,
        action="append",
        required=True,
        metavar=("NAME", "DISASSEMBLY", "SAMPLES", "RUN.json"),
    )
    parser.add_argument("--out", required=True)
    parser.add_argument("--command", default=None)
    parser.add_argument(
        "--subject",
        default="a running soa copy (256 x 1 point per invocation)",
        help="what was sampled, for the text",
    )
    parser.add_argument(
        "--points-per-lane",
        type=int,
        default=1,
        help="points one 8-lane step of the kernel function handles (its points per invocation)",
    )
    args = parser.parse_args(argv)
    if args.points_per_lane < 1:
        parser.error("--points-per-lane must be >= 1")
    for _, dis, samples, run in args.build:
        for path in (dis, samples, run):
            if not os.path.isfile(path):
                raise rj.BadInput(path, "no such file")
    builds = [
        (name, dict(profile(dis, samples), rate=device_rate(run)))
        for name, dis, samples, run in args.build
    ]
    rj.write_atomic(
        args.out, render(builds, args.command, args.subject, args.points_per_lane).encode()
    )
    print(args.out)
    return 0


run = rj.command(PROG, main)  # rotbench-tools jit-profile (__main__.py)
