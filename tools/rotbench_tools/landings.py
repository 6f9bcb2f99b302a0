"""The CI gate's reference: the ledger of landed commits and their exact counts.

results/baseline/landings.json lists, oldest first, each commit recorded as landed on main
(scripts/record-landing.sh), with the exact counts of the quick device suite measured from its
code (callgrind's instructions and estimated cycles per point, the JIT code's static
instructions), the machine they were counted on, the gate's verdict against the landing before,
and, where a regression was let through, the acceptance and its reason.

Usage:
    rotbench-tools landings reference [--ledger PATH] [--head REV]
    rotbench-tools landings record --commit SHA --counts C.json --jit J.json
                      [--against SHA --verdict V.json] [--accept REASON] [--anchor REASON]
                      [--ledger PATH]
    rotbench-tools landings creep --counts C.json --jit J.json [--threshold 0.02] [--ledger PATH]
                      [--head REV]
    rotbench-tools landings check-reference --commit SHA --counts C.json --jit J.json
                      [--ledger PATH]
    rotbench-tools landings plot --out PNG [--counts C.json --jit J.json] [--ledger PATH]

reference        verifies the ledger as committed in HEAD's history and prints the commit the
                 gate holds the tree to: the newest landing. The rules (docs/ci-gate.md):
                 every commit that touches the ledger appends exactly one landing and leaves
                 the others as they were; it is made directly on top of the commit it
                 records, and changes nothing outside results/baseline/; each landing was
                 gated against the one before it and passed, or carries an acceptance; and its
                 counts are no MORE than the landing before's, unless accepted.
record           appends a landing to the working tree's ledger, refused when the gate's
                 verdict (rotbench-tools compare --json) or the creep check fails it, unless
                 --accept.
creep            judges counts against the anchor, the newest landing that is the first
                 recorded, one accepted with a regression or a release (--anchor): any count
                 up by more than --threshold (2%) since then fails, however small each
                 landing's step was.
check-reference  the counts of a landed commit, measured now, must agree with the ledger's
                 within 1%: the ledger describes the code it names.
plot             each case's counts across the landings, relative to the first.

A check that needs counts made on one machine (the CPU, the instruction set, the device and
its driver) says "cannot decide" where the machines differ, and passes.

Exit status: 0 pass, 1 a regression, creep or disagreement, 2 bad input or a broken ledger.
"""
from __future__ import annotations

import io
import json
import os
import subprocess
import sys
from typing import Optional

from rotbench_tools import compare
from rotbench_tools import rotbench_json as rj

PROG = "rotbench-tools landings"
LEDGER = "results/baseline/landings.json"
RECORDING_ROOM = "results/baseline/"
CREEP_THRESHOLD = 0.02
AGREEMENT = 0.01

#: What a count depends on besides the code, as each side's context names it.
MACHINE_KEYS = rj.COUNT_CONTEXT_KEYS + ("rotbench_device", "rotbench_driver_info")


# --------------------------------------------------------------------------- git


def git(*args: str) -> str:
    result = subprocess.run(["git", *args], capture_output=True, text=True)
    if result.returncode != 0:
        raise rj.BadInput("git " + " ".join(args), result.stderr.strip() or "failed")
    return result.stdout


def ledger_at(rev: str, path: str) -> Optional[dict]:
    """The ledger as committed in `rev`, or None where that commit has none."""
    shown = subprocess.run(["git", "show", f"{rev}:{path}"], capture_output=True, text=True)
    if shown.returncode != 0:
        return None
    try:
        doc = json.loads(shown.stdout)
    except json.JSONDecodeError as err:
        raise rj.BadInput(f"{rev[:12]}:{path}", f"not JSON: {err.msg}") from None
    if not isinstance(doc, dict) or not isinstance(doc.get("landings"), list):
        raise rj.BadInput(f"{rev[:12]}:{path}", "no 'landings' list")
    return doc


# --------------------------------------------------------------------------- counts


def machine_of(counts: rj.Run, jit: rj.JitCounts) -> dict:
    machine = {key: counts.context_str(key) for key in MACHINE_KEYS}
    machine["jit_isa"] = jit.context_str("rotbench_isa")
    return machine


def machine_difference(a: dict, b: dict) -> Optional[str]:
    """None where two landings' counts were made on one machine, else what differs."""
    for key in sorted(set(a) | set(b)):
        if a.get(key) != b.get(key):
            return f"{key} '{b.get(key)}' against '{a.get(key)}'"
    return None


def gpu_cases(table: dict) -> dict:
    """The cases the gate judges: the device's (not the submission floors, gpu_submit/)."""
    return {case: row for case, row in table.items() if case.split("/")[0] == "gpu"}


def judge_counts(base: dict, new: dict, threshold: float) -> list:
    """(case, check) of every case in both tables whose counts grew beyond `threshold`."""
    out = []
    for case in sorted(set(base) & set(new)):
        check = compare.counts_check(base[case], new[case], threshold)
        if check.verdict == "MORE":
            out.append((case, check))
    return out


def load_side(counts_path: str, jit_path: str) -> tuple:
    """(count table of the gate's cases, machine) of one side's count files."""
    counts, jit = rj.load_counts(counts_path), rj.load_jit_counts(jit_path)
    return gpu_cases(compare.count_table(counts, jit)), machine_of(counts, jit)


# --------------------------------------------------------------------------- verification


def short(commit: Optional[str]) -> str:
    return (commit or "-")[:12]


def verify(path: str, head: str) -> list:
    """The landings of the ledger as committed in `head`, once every rule holds (else
    BadInput naming the commit that breaks one)."""
    ledger = ledger_at(head, path)
    if ledger is None:
        raise rj.BadInput(
            path, f"{head} records no landing: run scripts/record-landing.sh on the landed commit"
        )
    for commit in git("log", "--reverse", "--format=%H", head, "--", path).split():
        parents = git("rev-list", "--parents", "-n", "1", commit).split()[1:]
        before = ledger_at(parents[0], path) if parents else None
        old = before["landings"] if before else []
        new = ledger_at(commit, path)
        if new is None:
            raise rj.BadInput(path, f"commit {short(commit)} removed it")
        new = new["landings"]
        where = f"commit {short(commit)}"
        if len(new) != len(old) + 1 or new[: len(old)] != old:
            changed = next(
                (i for i, entry in enumerate(old) if i >= len(new) or new[i] != entry), None
            )
            problem = (
                f"changed landing {changed} ({short(old[changed].get('commit'))})"
                if changed is not None
                else f"appended {len(new) - len(old)} landings"
            )
            raise rj.BadInput(
                path, f"{where} {problem}: the ledger only takes one landing a commit"
            )
        recorded = new[-1].get("commit")
        if not parents or recorded != parents[0]:
            raise rj.BadInput(
                path,
                f"{where} records {short(recorded)}, which is not its parent: a landing is "
                "recorded directly on top of the landed commit (scripts/record-landing.sh)",
            )
        touched = [
            name
            for name in git("diff-tree", "--no-commit-id", "--name-only", "-r", commit).split()
            if not name.startswith(RECORDING_ROOM)
        ]
        if touched:
            raise rj.BadInput(
                path,
                f"{where} records a landing and changes {', '.join(touched[:3])}: a recording "
                f"commit changes {RECORDING_ROOM} only",
            )
    landings = ledger["landings"]
    for before, entry in zip(landings, landings[1:]):
        check_step(path, before, entry)
    return landings


def check_step(path: str, before: dict, entry: dict) -> None:
    """A landing was gated against the one before and passed, or its regression was accepted."""
    where = f"landing {short(entry['commit'])}"
    if entry.get("against") != before["commit"]:
        raise rj.BadInput(
            path,
            f"{where} was gated against {short(entry.get('against'))}, not the landing "
            f"before it ({short(before['commit'])})",
        )
    if entry.get("accepted"):
        return
    if entry.get("regressions"):
        raise rj.BadInput(path, f"{where} has regressions ({entry['verdict']}) and no acceptance")
    if machine_difference(before["machine"], entry["machine"]) is None:
        more = judge_counts(before["counts"], entry["counts"], AGREEMENT)
        if more:
            case, check = more[0]
            raise rj.BadInput(
                path,
                f"{where} counts MORE than {short(before['commit'])} ({case}: {check.text}) "
                "and has no acceptance",
            )


def anchor_of(landings: list) -> dict:
    return next(entry for entry in reversed(landings) if entry.get("anchor"))


def describe(landings: list) -> str:
    newest, anchor = landings[-1], anchor_of(landings)
    accepted = ""
    if newest.get("accepted"):
        # An acceptance moves the anchor only where it let a regression or a creep through.
        let_through = str(newest.get("anchor") or "").startswith("accepted")
        accepted = f"; it was accepted{' with a regression' if let_through else ''}: "
        accepted += newest["accepted"]
    return (
        f"reference {short(newest['commit'])}: the newest of {len(landings)} landing"
        f"{'s' if len(landings) > 1 else ''} in {LEDGER}, each verified in git{accepted}; "
        f"creep anchor {short(anchor['commit'])} ({anchor['anchor']})"
    )


# --------------------------------------------------------------------------- commands


def cmd_reference(args) -> int:
    landings = verify(args.ledger, args.head)
    print(describe(landings), file=sys.stderr)
    print(landings[-1]["commit"])
    return 0


def cmd_record(args) -> int:
    path = args.ledger
    ledger = ledger_at("HEAD", path) or {
        "about": "The commits recorded as landed on main, oldest first, with their exact counts "
        "(rotbench-tools landings, docs/ci-gate.md). Written by scripts/record-landing.sh only.",
        "landings": [],
    }
    landings = ledger["landings"]
    if landings:
        verify(path, "HEAD")
    commit = git("rev-parse", args.commit).strip()
    if commit != git("rev-parse", "HEAD").strip():
        raise rj.BadInput(
            path, f"{short(commit)} is not HEAD: a landing is recorded directly on top of it"
        )
    if any(entry["commit"] == commit for entry in landings):
        raise rj.BadInput(path, f"{short(commit)} is recorded already")
    table, machine = load_side(args.counts, args.jit)
    entry = {
        "commit": commit,
        "against": None,
        "verdict": None,
        "regressions": [],
        "accepted": args.accept,
        "anchor": None,
        "machine": machine,
        "counts": table,
    }
    problems = []
    if landings:
        if args.against != landings[-1]["commit"] or not args.verdict:
            raise rj.BadInput(
                path,
                f"a landing is gated against the newest one, {short(landings[-1]['commit'])} "
                "(--against, --verdict)",
            )
        verdict = rj.read_json(args.verdict)
        entry["against"], entry["verdict"] = args.against, verdict["summary"]
        entry["regressions"] = [row["name"] for row in verdict["rows"] if row["regressions"]]
        if entry["regressions"]:
            problems.append(
                f"the gate fails it against {short(args.against)}: {verdict['summary']}"
            )
        anchor = anchor_of(landings)
        creep = creep_of(anchor, table, machine, args.threshold)
        if creep:
            problems.append(creep)
    if problems and not args.accept:
        raise rj.BadInput(
            path,
            f"refusing to record {short(commit)}: {'; '.join(problems)}; fix it, or give "
            "--accept REASON to let it through",
        )
    if not landings:
        entry["anchor"] = "the first landing recorded"
    elif args.accept and problems:
        entry["anchor"] = f"accepted: {args.accept}"
    elif args.anchor:
        entry["anchor"] = f"a release: {args.anchor}"
    landings.append(entry)
    rj.write_atomic(path, (json.dumps(ledger, indent=1, sort_keys=False) + "\n").encode())
    print(
        f"{PROG}: recorded {short(commit)} as landing {len(landings)}"
        + (f", accepted: {args.accept}" if args.accept else "")
    )
    return 0


def creep_of(anchor: dict, table: dict, machine: dict, threshold: float) -> Optional[str]:
    """What crept past the anchor, or None; a note on stdout where it cannot be decided."""
    differs = machine_difference(anchor["machine"], machine)
    if differs:
        print(
            f"{PROG}: creep: cannot decide: the anchor {short(anchor['commit'])} was counted "
            f"with {differs}"
        )
        return None
    more = judge_counts(anchor["counts"], table, threshold)
    for case, check in more:
        print(f"{PROG}: creep: {case}: {check.text} since the anchor {short(anchor['commit'])}")
    if not more:
        return None
    return (
        f"{len(more)} case{'s' if len(more) > 1 else ''} crept more than {threshold:.0%} "
        f"since the anchor {short(anchor['commit'])} ({anchor['anchor']})"
    )


def cmd_creep(args) -> int:
    landings = verify(args.ledger, args.head)
    table, machine = load_side(args.counts, args.jit)
    anchor = anchor_of(landings)
    creep = creep_of(anchor, table, machine, args.threshold)
    if creep:
        print(f"{PROG}: creep: {creep}")
        return 1
    print(
        f"{PROG}: creep: no count more than {args.threshold:.0%} above the anchor "
        f"{short(anchor['commit'])} ({anchor['anchor']})"
    )
    return 0


def cmd_check_reference(args) -> int:
    ledger = ledger_at("HEAD", args.ledger) or {"landings": []}
    commit = git("rev-parse", args.commit).strip()
    entry = next((e for e in ledger["landings"] if e["commit"] == commit), None)
    if entry is None:
        print(f"{PROG}: {short(commit)} is not in the ledger: nothing to check its counts against")
        return 0
    table, machine = load_side(args.counts, args.jit)
    differs = machine_difference(entry["machine"], machine)
    if differs:
        print(
            f"{PROG}: cannot check the ledger's counts of {short(commit)}: counted with {differs}"
        )
        return 0
    apart = judge_counts(entry["counts"], table, AGREEMENT) + judge_counts(
        table, entry["counts"], AGREEMENT
    )
    for case, check in apart:
        print(f"{PROG}: {case}: counted now and in the ledger {check.text} apart")
    if apart:
        print(f"{PROG}: the ledger's counts of {short(commit)} are not those of its code")
        return 1
    print(f"{PROG}: the ledger's counts of {short(commit)} agree with its code counted now")
    return 0


def cmd_plot(args) -> int:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    ledger = rj.read_json(args.ledger) if os.path.exists(args.ledger) else {"landings": []}
    points = [(short(e["commit"]), e["counts"]) for e in ledger["landings"]]
    if args.counts:
        points.append(("this tree", load_side(args.counts, args.jit)[0]))
    if not points:
        raise rj.BadInput(args.ledger, "no landing to plot")
    first = points[0][1]
    figure, axes = plt.subplots(len(compare.COUNT_LABELS), 1, figsize=(9, 8), sharex=True)
    x = range(len(points))
    for axis, label in zip(axes, compare.COUNT_LABELS):
        for case in sorted(first):
            ys = [
                (table[case][label] / first[case][label] - 1.0) * 100
                if case in table and label in table[case] and first[case].get(label)
                else float("nan")
                for _, table in points
            ]
            axis.plot(x, ys, marker="o", linewidth=1, markersize=3)
        axis.axhline(CREEP_THRESHOLD * 100, color="red", linestyle=":", linewidth=1)
        axis.set_ylabel(f"{label}, % vs {points[0][0]}")
        axis.grid(True, alpha=0.3)
    axes[-1].set_xticks(list(x))
    axes[-1].set_xticklabels([name for name, _ in points], rotation=30, ha="right")
    axes[0].set_title(
        "Exact counts of each gated case across the landings (red: the creep threshold)"
    )
    figure.tight_layout()
    buffer = io.BytesIO()
    figure.savefig(buffer, format="png", dpi=90)
    rj.write_atomic(args.out, buffer.getvalue())
    print(f"{PROG}: plotted {len(first)} cases over {len(points)} points into {args.out}")
    return 0


# --------------------------------------------------------------------------- CLI


def parse_args(argv):
    parser = rj.OneLineArgumentParser(prog=PROG, description=__doc__.splitlines()[0])
    commands = parser.add_subparsers(dest="command", required=True)

    def command(name, help_text):
        sub = commands.add_parser(name, help=help_text)
        sub.error = parser.error
        sub.add_argument("--ledger", default=LEDGER, help=f"the ledger (default {LEDGER})")
        return sub

    def side(sub, required=True):
        sub.add_argument(
            "--counts",
            required=required,
            metavar="C.json",
            help="`rotbench run --count-instructions` file",
        )
        sub.add_argument(
            "--jit", required=required, metavar="J.json", help="rotbench-tools codegen --dump file"
        )

    reference = command("reference", "verify the ledger and print the gate's reference")
    reference.add_argument("--head", default="HEAD", help="the commit whose ledger (default HEAD)")
    record = command("record", "append a landing to the ledger")
    record.add_argument("--commit", required=True)
    side(record)
    record.add_argument("--against", help="the landing the gate held it to")
    record.add_argument(
        "--verdict", metavar="V.json", help="that gate's rotbench-tools compare --json"
    )
    record.add_argument(
        "--accept",
        metavar="REASON",
        help="record it despite a regression (the creep anchor then moves to it) or a change "
        "that scripts/record-landing.sh refuses",
    )
    record.add_argument("--anchor", metavar="REASON", help="make it the creep anchor (a release)")
    record.add_argument("--threshold", type=float, default=CREEP_THRESHOLD)
    creep = command("creep", "judge counts against the creep anchor")
    side(creep)
    creep.add_argument("--head", default="HEAD")
    creep.add_argument(
        "--threshold",
        type=float,
        default=CREEP_THRESHOLD,
        help="cumulative increase that fails (default 0.02)",
    )
    check = command("check-reference", "the ledger's counts of a commit against a fresh count")
    check.add_argument("--commit", required=True)
    side(check)
    plot = command("plot", "each case's counts across the landings")
    plot.add_argument("--out", required=True, metavar="PNG")
    side(plot, required=False)
    args = parser.parse_args(argv)
    if getattr(args, "accept", None) is not None and not args.accept.strip():
        parser.error("--accept needs a reason")
    if getattr(args, "counts", None) and not getattr(args, "jit", None):
        parser.error("--counts needs --jit")
    return args


def main(argv) -> int:
    args = parse_args(argv)
    return {
        "reference": cmd_reference,
        "record": cmd_record,
        "creep": cmd_creep,
        "check-reference": cmd_check_reference,
        "plot": cmd_plot,
    }[args.command](args)


run = rj.command(PROG, main)  # rotbench-tools landings (__main__.py)
