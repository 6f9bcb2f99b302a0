"""results/README.md, the index of the committed reports, from results/reports.toml and git.

Usage:
    rotbench-index [--reports results/reports.toml] [--out results/README.md] [--check]
    rotbench-index --plan [NAME ...]

For each report it gives the question the report answers, the command that remakes it, the
commit and the devices its runs name (their JSON contexts), and its state:
  current   every path of its `measured` set has the same content in this tree as at that
            commit, the commit was clean, and each Mesa package it ran on is the one a fresh
            machine gets now: for an unpacked Mesa the one scripts/setup.sh pins, for the
            system's the candidate of `apt-cache policy mesa-vulkan-drivers` (the version
            `apt-get install` takes, which scripts/setup.sh --upgrade brings CI's machine to);
  stale     otherwise, saying what changed;
  archived  a finished experiment, kept for its conclusion.
Nothing is measured: the index costs a few git commands, so CI checks it (--check: exit 1 if
the committed index is not what this tree gives, listing the stale reports).

--plan prints the reports to remake, the named ones or every report that is not archived, one
"NAME<TAB>MINUTES<TAB>COMMAND" line each, each after the reports it reads (`after`); the
commands are what scripts/reports.sh runs.
"""
from __future__ import annotations

import glob
import json
import os
import re
import subprocess
import tomllib
from dataclasses import dataclass, field

from rotbench_tools import rotbench_json as rj
from rotbench_tools.markdown import md_table, unique

PROG = "rotbench-index"
SETUP = "scripts/setup.sh"
SYSTEM_MESA = "mesa-vulkan-drivers"  # the package of the system's lavapipe
# The layout of results/: a folder per report, archived experiments under ARCHIVE, and the
# inputs of CI and the tests under INPUTS (the gate's ledger in results/baseline/).
ARCHIVE = "results/archive/"
INPUTS = ("results/inputs/", "results/baseline/")


@dataclass
class Report:
    name: str
    pages: list
    question: str
    command: str
    runs: list
    measured: list
    minutes: int
    after: list = field(default_factory=list)
    archived: bool = False
    conclusion: str = ""


def load(path: str) -> tuple:
    """The reports and the inputs of a reports.toml; BadInput names what is wrong."""
    try:
        with open(path, "rb") as f:
            doc = tomllib.load(f)
    except OSError as err:
        raise rj.BadInput(path, f"cannot read: {err.strerror}")
    except tomllib.TOMLDecodeError as err:
        raise rj.BadInput(path, f"not TOML: {err}")
    sets = doc.get("measured", {})
    reports = []
    for entry in doc.get("report", []):
        entry = dict(entry)
        name = entry.get("name", "?")
        missing = [
            k
            for k in ("name", "pages", "question", "command", "runs", "measured")
            if k not in entry
        ]
        if missing:
            raise rj.BadInput(path, f"report '{name}' has no {', '.join(missing)}")
        if entry["measured"] not in sets:
            raise rj.BadInput(path, f"report '{name}': no measured set '{entry['measured']}'")
        entry["measured"] = sets[entry["measured"]]
        entry.setdefault("minutes", 0)
        try:
            reports.append(Report(**entry))
        except TypeError as err:
            raise rj.BadInput(path, f"report '{name}': {err}")
    inputs = doc.get("input", [])
    check_layout(path, reports, inputs)
    names = {r.name for r in reports}
    for r in reports:
        for a in r.after:
            if a not in names:
                raise rj.BadInput(
                    path, f"report '{r.name}' comes after '{a}', which is not a report"
                )
    return reports, inputs


def check_layout(path: str, reports: list, inputs: list) -> None:
    """An archived report's files lie under ARCHIVE and no other's do; inputs lie under INPUTS."""
    for r in reports:
        for p in r.pages + r.runs:
            if p.startswith("results/") and p.startswith(ARCHIVE) != r.archived:
                where = "under" if r.archived else "outside"
                raise rj.BadInput(path, f"report '{r.name}': {p} belongs {where} {ARCHIVE}")
    for i in inputs:
        if not i.get("path", "").startswith(INPUTS):
            raise rj.BadInput(path, f"input {i.get('path')} belongs under {' or '.join(INPUTS)}")


def git(*args: str) -> str:
    result = subprocess.run(["git", *args], capture_output=True, text=True)
    return result.stdout.strip() if result.returncode == 0 else ""


def differs(commit: str, path: str) -> bool:
    """Whether the tracked content of `path` (a folder or a file) differs between `commit` and
    the working tree: the tree about to be committed, which in a clean clone is HEAD's."""
    return subprocess.run(["git", "diff", "--quiet", commit, "--", path]).returncode != 0


@dataclass
class Provenance:
    commits: list  # as the runs name them, "-dirty" kept
    devices: list  # "device, driver"
    mesa: list  # the Mesa versions the runs name ("26.2.6-1")
    packages: list  # "mesa-vulkan-drivers 22.3.6-1+deb12u2"


def provenance(report: Report) -> Provenance:
    commits, devices, mesa, packages = [], [], [], []
    paths = sorted({p for pattern in report.runs for p in glob.glob(pattern, recursive=True)})
    for path in paths:
        try:
            with open(path, encoding="utf-8") as f:
                doc = json.load(f)
        except (OSError, ValueError):
            continue
        if not isinstance(doc, dict):
            continue
        context = doc.get("context", {})
        # A run's context, or claims.json's device.
        package = context.get("rotbench_driver_package") or doc.get("device", {}).get(
            "driver_package"
        )
        if package:
            packages.append(package)
        commit = context.get("rotbench_git_commit") or doc.get("commit")
        if commit:
            commits.append(commit)
        device, driver = context.get("rotbench_device"), context.get("rotbench_driver_info")
        if device and driver:
            devices.append(f"{re.sub(r' [(].*', '', device)}, {driver}")
            found = re.match(r"Mesa (\S+)", driver)
            if found:
                mesa.append(found.group(1))
    return Provenance(
        sorted(unique(commits)),
        sorted(unique(devices)),
        sorted(unique(mesa)),
        sorted(unique(packages)),
    )


def pinned_mesa() -> dict:
    """Upstream version -> the package scripts/setup.sh installs ("26.2.6" -> "26.2.6-1")."""
    try:
        with open(SETUP, encoding="utf-8") as f:
            text = f.read()
    except OSError:
        return {}
    pins = re.findall(r"mesa-vulkan-drivers=([0-9.]+)(-\S*?)\"", text)
    return {upstream: upstream + revision for upstream, revision in pins}


def system_mesa() -> str:
    """The version of the system's mesa-vulkan-drivers that a fresh machine gets: apt's
    candidate, "" where apt has none."""
    try:
        result = subprocess.run(
            ["apt-cache", "policy", SYSTEM_MESA], capture_output=True, text=True, check=False
        )
    except OSError:  # no apt: not a Debian machine
        return ""
    found = re.search(r"Candidate: (\S+)", result.stdout)
    return found.group(1) if found and found.group(1) != "(none)" else ""


def package_changes(made: Provenance, pins: dict, system: str) -> list:
    """Why the Mesa packages the runs name are not the ones a fresh machine gets."""
    why = []
    for version in made.mesa:
        upstream = version.split("-")[0]
        if upstream in pins:  # an unpacked Mesa: its driver_info names the package
            if pins[upstream] != version:
                why.append(f"ran on Mesa {version}; {SETUP} installs {pins[upstream]}")
            continue
        # The system's Mesa: its driver_info has no Debian revision, the run's package has.
        named = [p.split()[1] for p in made.packages if p.startswith(f"{SYSTEM_MESA} {upstream}")]
        if not named:
            why.append(f"its runs on the system's Mesa {upstream} name no {SYSTEM_MESA} package")
        for ran in named:
            if ran != system:
                now = f"a fresh machine gets {system}" if system else "apt has no candidate here"
                why.append(f"ran on {SYSTEM_MESA} {ran}; {now}")
    return why


def state(report: Report, made: Provenance, pins: dict, system: str) -> str:
    """ "current", "archived", or "stale: why"."""
    if report.archived:
        return "archived"
    if not made.commits:
        return "stale: its runs name no commit"
    why = []
    dirty = [c for c in made.commits if c.endswith("-dirty")]
    if dirty:
        why.append(f"made from a tree with uncommitted changes ({', '.join(dirty)})")
    changed = []
    for commit in made.commits:
        sha = commit.removesuffix("-dirty")
        if not git("rev-parse", "--verify", "--quiet", f"{sha}^{{commit}}"):
            why.append(f"its commit {sha} is not in this history")
            continue
        changed += [p for p in report.measured if differs(sha, p)]
    if changed:
        why.append("changed since: " + ", ".join(unique(changed)))
    why += package_changes(made, pins, system)
    if len(made.commits) > 1:
        why.append(f"its runs come from {len(made.commits)} commits")
    return "stale: " + "; ".join(why) if why else "current"


def link(page: str) -> str:
    """A page's link from results/README.md."""
    return f"[{os.path.basename(page)}]({os.path.relpath(page, 'results')})"


def render(reports: list, inputs: list) -> tuple:
    """The page, and the names of the stale reports it lists."""
    pins, system = pinned_mesa(), system_mesa()
    rows, archived, stale = [], [], []
    for r in reports:
        made = provenance(r)
        s = state(r, made, pins, system)
        cells = [
            f"{r.name}: " + ", ".join(link(p) for p in r.pages),
            r.question,
            f"`{r.command}` (about {r.minutes} min)",
            ", ".join(made.commits) or "-",
            "; ".join(made.devices) or "-",
        ]
        if r.archived:
            archived.append((r, cells))
        else:
            rows.append(cells + [s])
            if s != "current":
                stale.append(r.name)
    lines = [
        "# Results",
        "",
        "<!-- generated by rotbench-index from results/reports.toml and git; do not edit -->",
        "Every committed report, the question it answers, the command that remakes it, and the "
        "commit and devices its runs name. *Current*: the files it measured (the "
        "`measured` sets of [reports.toml](reports.toml)) have the same content now as at that "
        "commit, the commit was clean, and each Mesa package it ran on is the one a fresh "
        "machine gets (an unpacked one as scripts/setup.sh pins it, the system's as apt "
        "serves it now); *stale* says what differs. `bash scripts/reports.sh "
        "[NAME ...]` remakes them; `rotbench_tool index` (scripts/tools.sh) remakes this page "
        "and CI checks it (`--check`).",
        "",
        f"Each report has a folder of its own under results/, an archived experiment one under "
        f"{ARCHIVE}, and the inputs of CI and the tests lie under {' and '.join(INPUTS)}; "
        "paths spell a device as `rotbench devices --json` does.",
        "",
        "## Reports",
        "",
        md_table(["report", "question", "command", "commit", "devices", "state"], rows),
        "",
        f"Stale: {', '.join(stale) if stale else 'none'}.",
        "",
        "## Archived experiments",
        "",
        "Finished experiments, kept for their conclusions; their code has moved on since, and "
        "they are not remade.",
        "",
    ]
    for r, cells in archived:
        lines += [
            f"### {r.name}",
            "",
            cells[0].split(": ", 1)[1] + f" ({cells[2]}; {cells[3]})",
            "",
            f"{r.question} {r.conclusion}",
            "",
        ]
    lines += ["## Inputs of CI and the tests", ""]
    lines += [f"- `{i['path']}`: {i['what']}" for i in inputs]
    return "\n".join(lines) + "\n", stale


def plan(reports: list, names: list) -> list:
    by_name = {r.name: r for r in reports}
    unknown = [n for n in names if n not in by_name]
    if unknown:
        known = ", ".join(r.name for r in reports)
        raise rj.BadInput(
            "results/reports.toml", f"no report {', '.join(unknown)} (known: {known})"
        )
    wanted = names or [r.name for r in reports if not r.archived]
    ordered, seen = [], set()

    def visit(name):
        if name in seen:
            return
        seen.add(name)
        for a in by_name[name].after:
            if a in wanted:
                visit(a)
        ordered.append(by_name[name])

    for name in wanted:
        visit(name)
    return ordered


def main(argv) -> int:
    parser = rj.OneLineArgumentParser(prog=PROG, description=__doc__.splitlines()[0])
    parser.add_argument("names", nargs="*", metavar="NAME", help="with --plan: the reports")
    parser.add_argument("--reports", default="results/reports.toml")
    parser.add_argument("--out", default="results/README.md")
    mode = parser.add_mutually_exclusive_group()
    mode.add_argument("--check", action="store_true", help="exit 1 if --out is not up to date")
    mode.add_argument("--plan", action="store_true", help="the reports to remake, in order")
    args = parser.parse_args(argv)
    if args.names and not args.plan:
        parser.error("report names go with --plan")
    reports, inputs = load(args.reports)
    if args.plan:
        for r in plan(reports, args.names):
            print(f"{r.name}\t{r.minutes}\t{r.command}")
        return 0
    text, stale = render(reports, inputs)
    if args.check:
        try:
            with open(args.out, encoding="utf-8") as f:
                committed = f.read()
        except OSError:
            committed = ""
        print(f"{PROG}: stale reports: {', '.join(stale) if stale else 'none'}")
        if committed != text:
            print(
                f"{PROG}: {args.out} is not up to date: run rotbench_tool index (scripts/tools.sh)"
            )
            return 1
        print(f"{PROG}: {args.out} is up to date")
        return 0
    rj.write_atomic(args.out, text.encode())
    print(f"{PROG}: wrote {args.out}")
    return 0


run = rj.console_script(PROG, main)  # pyproject.toml's console script

if __name__ == "__main__":
    run()
