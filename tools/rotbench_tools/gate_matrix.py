"""The CI gate's detection matrix: how often each injected regression was caught, and how.

Usage: rotbench-tools gate-matrix TRIALS_FOLDER --out DETECTION.md
                                  [--landings LANDING_TRIALS_FOLDER]

TRIALS_FOLDER is what scripts/measure-gate.sh writes: configs.json (each new side's name, the
kernel its injection affects, `*` for every kernel, and its flags), one
`rotbench-tools compare --json` file per round and new side, r<round>-<name>.json, and
rounds.json, the commit each round measured. A trial catches an injection when the gate
fails with a regression on a case the injection affects; a regression on any other case is a
false alarm (every case, for the unchanged side). Writes the Markdown atomically; bad input: one
stderr line, exit status 2.
"""
from __future__ import annotations

import glob
import os
import re

from rotbench_tools import rotbench_json as rj

PROG = "rotbench-tools gate-matrix"
VERDICTS = ("counts", "throughput", "fraction", "accuracy")
COUNTS = ("instr", "cycles", "jit")


SUITE_ROW = "all cases (geometric mean)"  # rotbench-tools compare's row over every case


def affects(config: dict, row_name: str) -> bool:
    kernel = config["affected"]
    return kernel == "*" or f"/{kernel}/" in row_name or row_name == SUITE_ROW


def load(folder: str):
    configs = rj.read_json(os.path.join(folder, "configs.json"))
    if not isinstance(configs, dict) or not isinstance(configs.get("configs"), list):
        raise rj.BadInput(folder, "configs.json has no 'configs' list")
    trials, rounds, count_rounds = {}, set(), set()
    for path in sorted(glob.glob(os.path.join(folder, "r*-*.json"))):
        match = re.match(r"^r(\d+)-(.+)\.json$", os.path.basename(path))
        doc = rj.read_json(path)
        if not match or not isinstance(doc, dict) or not isinstance(doc.get("rows"), list):
            raise rj.BadInput(path, "not a rotbench-tools compare --json file of a round")
        doc["round"] = f"r{match.group(1)}"
        trials.setdefault(match.group(2), []).append(doc)
        if "throughput" not in judged(doc):
            count_rounds.add(int(match.group(1)))
        rounds.add(int(match.group(1)))
    configs["count_rounds"] = sorted(count_rounds)
    configs["timed_rounds"] = sorted(rounds - count_rounds)
    rounds_file = os.path.join(folder, "rounds.json")
    if os.path.exists(rounds_file):
        configs["rounds"] = rj.read_json(rounds_file)
    missing = [c["name"] for c in configs["configs"] if c["name"] not in trials]
    if missing:
        raise rj.BadInput(folder, f"no trials of {', '.join(missing)}")
    return configs, trials


def judged(doc: dict) -> tuple:
    """The verdicts a trial made: all four, or counts and accuracy alone in a trial of counts
    (measure-gate.sh --timed)."""
    return tuple(doc.get("checks", VERDICTS))


def tally(config: dict, docs: list) -> dict:
    """Per trial: failed, caught (an affected row regressed), by which verdicts, false alarms;
    and per verdict the trials that made it."""
    out = {
        "trials": len(docs),
        "failed": 0,
        "caught": 0,
        "false_alarms": 0,
        "false_rows": set(),
        **{v: 0 for v in VERDICTS},
        **{"made " + v: sum(v in judged(doc) for doc in docs) for v in VERDICTS},
    }
    for doc in docs:
        flagged = [row for row in doc["rows"] if row["regressions"]]
        out["failed"] += bool(flagged)
        hit = [row for row in flagged if config["affected"] != "-" and affects(config, row["name"])]
        out["caught"] += bool(hit)
        for verdict in VERDICTS:
            out[verdict] += any(
                r.startswith(verdict + " ") for row in hit for r in row["regressions"]
            )
        wrong = [row for row in flagged if row not in hit]
        out["false_alarms"] += len(wrong)
        out["false_rows"].update(
            f"{row['name'].split('/manual_time')[0]} " f"({', '.join(row['regressions'])})"
            for row in wrong
        )
    return out


def count_spread(docs: list) -> dict:
    """The largest relative change of each exact count between two sides that ran the same code,
    by the points of the case: {points: {label: change}}."""
    spread = {}
    for doc in docs:
        for row in doc["rows"]:
            counts = row["checks"].get("counts", {})
            points = rj.case_points(row["name"])
            for label in COUNTS:
                if label in counts:
                    at = spread.setdefault(points, {name: 0.0 for name in COUNTS})
                    at[label] = max(at[label], abs(counts[label]))
    return dict(sorted(spread.items()))


def points_text(points: int) -> str:
    """2^k for a power of two, else the number."""
    k = points.bit_length() - 1
    return f"2^{k}" if points > 0 and points == 1 << k else str(points)


def rounds_by_kind(configs: dict) -> list:
    """Which rounds timed every side and which timed the unchanged side alone."""
    kinds = [
        ("timed_rounds", "timed every side (`bash scripts/measure-gate.sh N`)"),
        (
            "count_rounds",
            "timed the unchanged side alone (`bash scripts/measure-gate.sh N --timed unchanged`)",
        ),
    ]
    lines = [
        f"- {', '.join(f'r{r}' for r in configs[key])}: {text};"
        for key, text in kinds
        if configs.get(key)
    ]
    if len(lines) < 2:
        return []
    lines[-1] = lines[-1][:-1] + "."
    return ["Rounds of two kinds:", "", *lines, ""]


def spread_lines(unchanged: list, rounds: dict) -> list:
    """The count spread over every unchanged trial and, where the rounds measured several
    commits, over those of the commit measured last."""
    groups = [(f"the {len(unchanged)} unchanged trials", unchanged)]
    last = rounds.get(max(rounds, key=lambda r: int(r[1:]))) if rounds else None
    latest = [doc for doc in unchanged if rounds.get(doc["round"]) == last]
    if last and 0 < len(latest) < len(unchanged):
        groups.append(
            (f"the {len(latest)} unchanged trials of the commit measured last (`{last}`)", latest)
        )
    lines = []
    for what, docs in groups:
        spread = count_spread(docs)
        if not spread:
            continue
        lines += [
            "Largest change of an exact count between two sides running the same code, over "
            f"every case of {what} (the gate fails above 1%):",
            "",
            *(
                f"- at {points_text(points)} points: "
                + ", ".join(f"{label} {value * 100:.3f}%" for label, value in by.items())
                + ";"
                for points, by in spread.items()
            ),
            "",
        ]
        lines[-2] = lines[-2][:-1] + "."
    return lines


def render(configs: dict, trials: dict) -> str:
    lines = [
        "| new side | flags | trials | gate failed | caught | by counts | by throughput "
        "| by fraction | by accuracy | other cases flagged |",
        "|" + " --- |" * 10,
    ]
    notes = []
    for config in configs["configs"]:
        t = tally(config, trials[config["name"]])
        caught = "-" if config["affected"] == "-" else f"{t['caught']}/{t['trials']}"
        by = ["-" if config["affected"] == "-" else f"{t[v]}/{t['made ' + v]}" for v in VERDICTS]
        lines.append(
            f"| {config['name']} | `{config['flags'] or '-'}` | {t['trials']} | "
            f"{t['failed']}/{t['trials']} | {caught} | "
            + " | ".join(by)
            + f" | {t['false_alarms']} |"
        )
        if t["false_rows"]:
            notes.append(f"- {config['name']}: " + "; ".join(sorted(t["false_rows"])))
    text = [
        "# What the CI gate catches",
        "",
        "Each trial is one round of the gate's measurements (`scripts/gate-lib.sh`) of this tree "
        "against itself: a count of each side and four timed processes of each, alternating, "
        "judged by `rotbench-tools compare` at the gate's thresholds. A trial of counts "
        "(`measure-gate.sh --timed`) has no timed processes of its new side and is judged on the "
        "counts and accuracy alone; the gate fails whenever either does, so its `gate failed` "
        "is what the gate would say or fewer. A trial catches an injection "
        "when the gate fails on a case the injection affects (every case for the shared-path "
        "and host-side ones); `by ...` counts the trials in which that verdict flagged an "
        "affected case, of the trials that made that verdict. The rounds' new sides share "
        "their baseline's timed processes, which ran "
        "up to nine processes apart, where the gate's run next to each other: the timed "
        "verdicts see more drift here than in the gate.",
        "",
        "Reproduce with:",
        "",
        "```",
        configs.get("command", "bash scripts/measure-gate.sh"),
        "```",
        "",
        *rounds_by_kind(configs),
        *lines,
        "",
    ]
    rounds = configs.get("rounds")
    if rounds:
        text += [
            "The commit each round measured: "
            + ", ".join(
                f"{r} `{c}`" for r, c in sorted(rounds.items(), key=lambda x: int(x[0][1:]))
            )
            + ".",
            "",
        ]
    if "unchanged" in trials:
        text += spread_lines(trials["unchanged"], rounds or {})
    if notes:
        text += ["Cases flagged that the injection did not touch:", "", *notes, ""]
    return "\n".join(text)


#: The scenarios of scripts/measure-landings.sh: (label, what must hold, test of a trial).
LANDING_CHECKS = (
    (
        "committed-slowdown",
        "the gate names the landed commit, not the slowed one or the remade baseline's",
        lambda t: t["committed-slowdown"]["reference named"],
    ),
    (
        "committed-slowdown",
        "the gate fails the slowed tree against it, on a quat_fast case",
        lambda t: t["committed-slowdown"]["gate failed"] and t["committed-slowdown"]["caught"],
    ),
    (
        "committed-slowdown",
        "no case but quat_fast's flagged",
        lambda t: not t["committed-slowdown"]["other cases flagged"],
    ),
    (
        "committed-slowdown",
        "recording the slowed commit as a landing is refused",
        lambda t: t["committed-slowdown"]["record refused"],
    ),
    (
        "loosened-judge",
        "`.ci/run` hands the change to the landed code's judge",
        lambda t: t["loosened-judge"]["landed judge used"],
    ),
    (
        "loosened-judge",
        "the landed judge fails it, on a quat_fast case",
        lambda t: t["loosened-judge"]["landed judge failed"] and t["loosened-judge"]["caught"],
    ),
    (
        "loosened-judge",
        "no case but quat_fast's flagged",
        lambda t: not t["loosened-judge"]["other cases flagged"],
    ),
    (
        "loosened-judge",
        "the change's own judge passes it (what judging itself would have let land)",
        lambda t: t["loosened-judge"]["own judge passed"],
    ),
    (
        "creep",
        "landings 1 and 2 (+0.8%, +1.6%) pass the gate and their creep checks, and are recorded",
        lambda t: all(
            t["creep"].get(k) == 0 for k in ("record 1", "record 2", "creep 1", "creep 2")
        ),
    ),
    (
        "creep",
        "landing 3 (+2.4%) fails its creep check and is refused",
        lambda t: t["creep"].get("creep 3") == 1 and t["creep"].get("record 3") == 2,
    ),
    (
        "unchanged",
        "the reference counted again agrees with its landing's counts",
        lambda t: t["unchanged"]["counts agree"],
    ),
    ("unchanged", "and passes the creep check", lambda t: t["unchanged"]["creep passed"]),
)


def render_landings(folder: str) -> str:
    """The scenarios that turn on what the gate is held to, one row per property."""
    trials = [
        rj.read_json(os.path.join(folder, name))
        for name in sorted(os.listdir(folder), key=lambda n: int(n[1:-5]))
        if name.endswith(".json")
    ]
    if not trials:
        raise rj.BadInput(folder, "holds no trial of scripts/measure-landings.sh")
    changes = [
        t["committed-slowdown"]["caught"] for t in trials if t["committed-slowdown"]["caught"]
    ]
    lines = [
        "## Against the landed code",
        "",
        "Two scenarios that fooled the gate when its reference was the commit that last wrote the "
        "stored baseline, one that fooled it when the change judged itself, and the unchanged "
        "reference, each measured with the exact counts "
        '(docs/ci-gate.md, "The reference" and "Creep"). committed-slowdown: a clone with '
        "a device-only slowdown of `quat_fast` (one more sum per point, behind a test no input "
        "meets) committed, and the baseline remade from it and committed on top. creep: three "
        "landings of +0.8% each on `quat_fast` (`--slow-extra-work 0.008`, `0.016`, `0.024`), "
        "each gated against the one before and recorded in a scratch ledger by "
        "`rotbench-tools landings`. loosened-judge: the same slowdown committed on top of the "
        "measured tree together with the judge's thresholds loosened (rotbench-tools compare's "
        "count threshold and rotbench-tools landings' creep threshold from 0.01 and 0.02 to "
        "0.50), judged on its counts by the judge `.ci/run` hands it to and by its own.",
        "",
        "Reproduce with:",
        "",
        "```",
        f"bash scripts/measure-landings.sh {len(trials)}",
        "```",
        "",
        "| scenario | what must hold | trials | held |",
        "| --- | --- | --- | --- |",
    ]
    for label, what, holds in LANDING_CHECKS:
        # A scenario newer than a kept round is tabulated over the rounds that measured it.
        measured = [t for t in trials if label in t]
        held = sum(bool(holds(t)) for t in measured)
        lines.append(f"| {label} | {what} | {len(measured)} | {held}/{len(measured)} |")
    lines += [
        "",
        f"The verdicts that caught the committed slowdown: "
        f"{', '.join(sorted({v for c in changes for v in c})) or 'none'}. Reference measured: "
        f"`{trials[-1]['reference'][:12]}`"
        + (
            f"; the loosened commit's: `{trials[-1]['loosened-judge']['reference'][:12]}`."
            if "loosened-judge" in trials[-1]
            else "."
        ),
        "",
    ]
    return "\n".join(lines)


def main(argv) -> int:
    parser = rj.OneLineArgumentParser(prog=PROG, description=__doc__.splitlines()[0])
    parser.add_argument("folder")
    parser.add_argument("--out", required=True)
    parser.add_argument(
        "--landings",
        metavar="FOLDER",
        help="the trials of scripts/measure-landings.sh, rendered as a section of their own",
    )
    args = parser.parse_args(argv)
    configs, trials = load(args.folder)
    text = render(configs, trials)
    if args.landings and os.path.isdir(args.landings):
        text += "\n" + render_landings(args.landings)
    rj.write_atomic(args.out, text.encode())
    print(args.out)
    return 0


run = rj.command(PROG, main)  # rotbench-tools gate-matrix (__main__.py)
