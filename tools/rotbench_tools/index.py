"""results/README.md, the index of the committed reports, from results/reports.toml and git.

Usage:
    rotbench-tools index [--reports results/reports.toml] [--out results/README.md] [--check]
                   [--build build/release]
    rotbench-tools index --plan [NAME ...] [--build build/release]
    (--fingerprint FILE, the build's fingerprint as rotbench-tools fingerprint printed it, for
    --build)

For each report it gives the question the report answers, the command that remakes it, the
commit and the devices its runs name (their JSON contexts), and its state:
  current   what it ran is what this tree runs, the commit was clean, and each Mesa package it
            ran on is the one a fresh machine gets now: for an unpacked Mesa the one
            scripts/setup.sh pins, for the system's the candidate of `apt-cache policy
            mesa-vulkan-drivers` (the version `apt-get install` takes, which
            scripts/setup.sh --upgrade brings CI's machine to);
  stale     otherwise, saying what changed;
  archived  a finished experiment, kept for its conclusion; its code lives in history: its
            `commit` is the commit whose tree made it with its `command`, whose scripts that
            commit must hold, and its folder's NOTES.md says how it was made and checked.
What it ran is its fingerprint (rotbench-tools fingerprint, the file reports.toml's `fingerprint`
names): the SPIR-V of each kernel build it ran, the machine code of the program and of the CPU
references it compared against, and the blob of each script and tool of its command. The index
compares it with the fingerprint of the release build (--build, which must be up to date with
this tree) and names what differs. A report without a fingerprint of its runs, or an index
without a build, falls back to the tree rule: every path of the report's `measured` set has the
same content in this tree as at the commit its runs name; the index says so on stderr.
Nothing is measured: the index costs a few git commands and a few seconds of reading the
build, so CI checks it (--check: exit 1 if the committed index is not what this tree gives,
listing the stale reports and what changed for each).

--plan prints the reports to remake, the named ones or, with no names, every stale report and
the reports that read one (`after`), one "NAME<TAB>MINUTES<TAB>COMMAND" line each, each after
the reports it reads; the commands are what scripts/reports.sh runs.
"""
from __future__ import annotations

import os
import re
import subprocess
import sys
import tomllib
from dataclasses import dataclass, field

from rotbench_tools import fingerprint as fp
from rotbench_tools import rotbench_json as rj
from rotbench_tools.grouping import LAYOUT_ORDER
from rotbench_tools.markdown import md_table, unique

PROG = "rotbench-tools index"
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
    fingerprint: str = ""  # the file of the fingerprint of what its runs ran
    commit: str = ""  # archived: the commit whose tree made it with `command`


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
    for r in reports:
        if r.archived:
            check_archived(path, r)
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
        for p in r.pages + r.runs + ([r.fingerprint] if r.fingerprint else []):
            if p.startswith("results/") and p.startswith(ARCHIVE) != r.archived:
                where = "under" if r.archived else "outside"
                raise rj.BadInput(path, f"report '{r.name}': {p} belongs {where} {ARCHIVE}")
    for i in inputs:
        if not i.get("path", "").startswith(INPUTS):
            raise rj.BadInput(path, f"input {i.get('path')} belongs under {' or '.join(INPUTS)}")


def notes(report: Report) -> str:
    """An archived report's NOTES.md: how it was made, at which commit, and whether it builds."""
    return f"{ARCHIVE}{report.name}/NOTES.md"


def check_archived(path: str, report: Report) -> None:
    """An archived report names the commit that made it and has its NOTES.md."""
    where = f"archived report '{report.name}'"
    if not report.commit:
        raise rj.BadInput(path, f"{where} names no commit (the commit whose tree made it)")
    if not os.path.isfile(notes(report)):
        raise rj.BadInput(path, f"{where} has no {notes(report)}")


def history_changes(report: Report) -> list:
    """Why an archived report cannot be made again from this history: its commit is not in it,
    or lacks a script its command runs. The code that made it is to be one checkout away."""
    if not git("rev-parse", "--verify", "--quiet", f"{report.commit}^{{commit}}"):
        return [f"its commit {report.commit} is not in this history"]
    scripts = re.findall(r"(?<![\w./-])(scripts/[\w./-]+\.(?:sh|py))", report.command)
    return [
        f"its commit {report.commit} has no {s}"
        for s in scripts
        if not git("ls-tree", "--name-only", report.commit, "--", s)
    ]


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
    for doc in fp.run_documents(report.runs):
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


class Build:
    """The fingerprint of the release build of this tree, read once, on first use; `why_not`
    says why there is none (no build, a build behind this tree, an unreadable one)."""

    def __init__(self, path: str, fingerprint: str = ""):
        self.path, self.fingerprint = path, fingerprint
        self._digests, self.why_not, self._read = None, "", False

    @property
    def digests(self):
        if (
            not self._read and self.fingerprint
        ):  # the build's, as rotbench-tools fingerprint printed it
            self._read = True
            try:
                self._digests = fp.read(self.fingerprint)["digests"]
            except (OSError, ValueError):
                raise rj.BadInput(
                    self.fingerprint, "not a fingerprint of rotbench-tools fingerprint"
                )
        if not self._read:
            self._read = True
            self.why_not = behind(self.path)
            commit = fp.build_commit(self.path)
            if not self.why_not and commit.endswith("-dirty"):
                # Its program embeds a longer commit than a committed tree's build does.
                self.why_not = f"{self.path} is a build of uncommitted changes ({commit})"
            if not self.why_not:
                try:
                    self._digests = fp.build_fingerprint(self.path)
                except fp.BadBuild as err:
                    self.why_not = str(err)
        return self._digests


def behind(build: str) -> str:
    """Why `build` is not the build of this tree: "" where it is."""
    if not os.path.isfile(os.path.join(build, "build.ninja")):
        return f"no build at {build}"
    try:
        stale = fp.out_of_date(build)
    except (OSError, fp.BadBuild) as err:
        return f"cannot tell whether {build} is up to date ({err})"
    return f"{build} is behind this tree: {stale}" if stale else ""


def fingerprint_changes(report: Report, made: Provenance, build: Build):
    """What differs between what the report ran (its fingerprint) and what the build runs: a
    list, or None and why the fingerprint cannot tell."""
    if not report.fingerprint:
        return None, "it has no fingerprint"
    try:
        stored = fp.read(report.fingerprint)
    except (OSError, ValueError):
        return None, f"no fingerprint at {report.fingerprint}"
    if sorted(stored.get("commits", [])) != made.commits:
        return None, f"{report.fingerprint} is not of the runs it has"
    if build.digests is None:
        return None, build.why_not
    now = fp.report_part(build.digests, fp.tool_digests(".", report.command), report.runs)
    return differences(stored.get("digests", {}), now, fp.ran(report.runs)[0]), ""


def differences(stored: dict, now: dict, layouts: dict) -> list:
    """What differs between two fingerprints, by kind: "SPIR-V of quat_fast (padded, packed,
    soa) differs" (the layouts the report ran it in), the CPU references, the machine code of
    each source, the tools."""
    spirv, cpu, host, tools = [], [], [], []
    for key in sorted(set(stored) | set(now)):
        if stored.get(key) == now.get(key):
            continue
        kind, _, rest = key.partition("/")
        if kind == "spirv":
            spirv.append(rest.split("/")[0])
        elif kind == "cpu":
            cpu.append(rest)
        elif kind == "host":
            host.append(rest)
        else:
            tools.append(rest)

    def ran_in(kernel: str) -> str:
        present = layouts.get(kernel, [])
        ordered = [x for x in LAYOUT_ORDER if x in present] + sorted(
            set(present) - set(LAYOUT_ORDER)
        )
        return f" ({', '.join(ordered)})" if ordered else ""

    why = [f"SPIR-V of {k}{ran_in(k)} differs" for k in unique(spirv)]
    if cpu:
        why.append(f"CPU reference of {', '.join(cpu)} differs")
    if host:
        shown = ", ".join(host[:4]) + (f" and {len(host) - 4} more" if len(host) > 4 else "")
        why.append(f"machine code of {shown} differs")
    if tools:
        why.append(f"{', '.join(tools)} {'differs' if len(tools) == 1 else 'differ'}")
    return why


def tree_changes(report: Report, made: Provenance) -> list:
    """The tree rule: the paths of its `measured` set that differ from the commits its runs
    name."""
    why, changed = [], []
    for commit in made.commits:
        sha = commit.removesuffix("-dirty")
        if not git("rev-parse", "--verify", "--quiet", f"{sha}^{{commit}}"):
            why.append(f"its commit {sha} is not in this history")
            continue
        changed += [p for p in report.measured if differs(sha, p)]
    if changed:
        why.append("changed since: " + ", ".join(unique(changed)))
    return why


def state(
    report: Report, made: Provenance, pins: dict, system: str, build: Build, notes: list
) -> str:
    """ "current", "archived", "stale: why", or "archived: why" where an archived report
    cannot be made again from this history; `notes` gets why a report is judged by the tree
    rule rather than by its fingerprint."""
    if report.archived:
        why = history_changes(report)
        return "archived: " + "; ".join(why) if why else "archived"
    if not made.commits:
        return "stale: its runs name no commit"
    why = []
    dirty = [c for c in made.commits if c.endswith("-dirty")]
    if dirty:
        why.append(f"made from a tree with uncommitted changes ({', '.join(dirty)})")
    changes, why_not = fingerprint_changes(report, made, build)
    if changes is None:
        notes.append(f"{report.name}: judged by the tree rule: {why_not}")
        changes = tree_changes(report, made)
    why += changes
    why += package_changes(made, pins, system)
    if len(made.commits) > 1:
        why.append(f"its runs come from {len(made.commits)} commits")
    return "stale: " + "; ".join(why) if why else "current"


def link(page: str) -> str:
    """A page's link from results/README.md."""
    return f"[{os.path.basename(page)}]({os.path.relpath(page, 'results')})"


def states(reports: list, build: Build, notes: list) -> dict:
    """Each report's provenance and state, by name."""
    pins, system = pinned_mesa(), system_mesa()
    out = {}
    for r in reports:
        made = provenance(r)
        out[r.name] = (made, state(r, made, pins, system, build, notes))
    return out


def render(reports: list, inputs: list, judged: dict) -> tuple:
    """The page, and the stale reports it lists, each with why."""
    rows, archived, stale = [], [], []
    for r in reports:
        made, s = judged[r.name]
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
                stale.append((r.name, s.removeprefix("stale: ")))
    lines = [
        "# Results",
        "",
        "<!-- generated by rotbench-tools index from results/reports.toml, the reports' "
        "fingerprints, the release build and git; do not edit -->",
        "Every committed report, the question it answers, the command that remakes it, and the "
        "commit and devices its runs name. *Current*: what it ran is what this tree runs, the "
        "commit was clean, and each Mesa package it ran on is the one a fresh machine gets (an "
        "unpacked one as scripts/setup.sh pins it, the system's as apt serves it now); *stale* "
        "says what differs. What it ran is its fingerprint (`rotbench-tools fingerprint`, the "
        "`fingerprint` file of [reports.toml](reports.toml)): the SPIR-V of each kernel build "
        "it ran, the machine code of the program and of the CPU references it compared "
        "against, and the scripts and tools of its command, compared with the release "
        "build's; a report without one is judged by the files of its `measured` set, which "
        "must have the same content now as at its commit. `bash scripts/reports.sh` remakes "
        "the stale ones (`[NAME ...]`: the named ones); `rotbench_tool index` "
        "(scripts/tools.sh) remakes this page and CI checks it (`--check`).",
        "",
        f"Each report has a folder of its own under results/, an archived experiment one under "
        f"{ARCHIVE}, and the inputs of CI and the tests lie under {' and '.join(INPUTS)}; "
        "paths spell a device as `rotbench devices --json` does.",
        "",
        "## Reports",
        "",
        md_table(["report", "question", "command", "commit", "devices", "state"], rows),
        "",
        f"Stale: {', '.join(n for n, _ in stale) if stale else 'none'}.",
        "",
        "## Archived experiments",
        "",
        "Finished experiments, kept for their conclusions and not remade. Their code is in "
        "history, not in this tree: each was made by its command in the tree of the commit "
        "named, after that commit's release build (`cmake --preset release && cmake --build "
        "--preset release`); its NOTES.md says how, and that the commit still builds.",
        "",
    ]
    for r, cells in archived:
        again = f"git worktree add ../{r.name} {r.commit} && cd ../{r.name} && {r.command}"
        made = judged[r.name][1]
        lines += [
            f"### {r.name}",
            "",
            cells[0].split(": ", 1)[1] + f"; {link(notes(r))}",
            "",
            f"Made at {r.commit}: `{again}` (the experiment: about {r.minutes} min; its runs "
            f"name {cells[3]})"
            + (
                f". Not from this history: {made.removeprefix('archived: ')}."
                if ": " in made
                else ""
            ),
            "",
            f"{r.question} {r.conclusion}",
            "",
        ]
    lines += ["## Inputs of CI and the tests", ""]
    lines += [f"- `{i['path']}`: {i['what']}" for i in inputs]
    return "\n".join(lines) + "\n", stale


def plan(reports: list, names: list, judged: dict = None) -> list:
    """The named reports, or every stale report and those that read one (`after`), each after
    the reports it reads."""
    by_name = {r.name: r for r in reports}
    unknown = [n for n in names if n not in by_name]
    if unknown:
        known = ", ".join(r.name for r in reports)
        raise rj.BadInput(
            "results/reports.toml", f"no report {', '.join(unknown)} (known: {known})"
        )
    if names:
        wanted = list(names)
    else:
        wanted = [
            r.name
            for r in reports
            if not r.archived and (judged is None or judged[r.name][1] != "current")
        ]
        grown = True
        while grown:  # a report that reads a remade one is remade after it
            grown = False
            for r in reports:
                if not r.archived and r.name not in wanted and set(r.after) & set(wanted):
                    wanted.append(r.name)
                    grown = True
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
    parser.add_argument("--build", default="build/release", help="the release build of this tree")
    parser.add_argument("--fingerprint", help="the build's fingerprint, read instead of --build")
    mode = parser.add_mutually_exclusive_group()
    mode.add_argument("--check", action="store_true", help="exit 1 if --out is not up to date")
    mode.add_argument("--plan", action="store_true", help="the reports to remake, in order")
    args = parser.parse_args(argv)
    if args.names and not args.plan:
        parser.error("report names go with --plan")
    reports, inputs = load(args.reports)
    build, notes = Build(args.build, args.fingerprint or ""), []
    judged = {} if args.plan and args.names else states(reports, build, notes)
    for note in notes:
        print(f"{PROG}: {note}", file=sys.stderr)
    if args.plan:
        for r in plan(reports, args.names, judged or None):
            print(f"{r.name}\t{r.minutes}\t{r.command}")
        return 0
    text, stale = render(reports, inputs, judged)
    if args.check:
        try:
            with open(args.out, encoding="utf-8") as f:
                committed = f.read()
        except OSError:
            committed = ""
        print(f"{PROG}: stale reports: {', '.join(n for n, _ in stale) if stale else 'none'}")
        for name, why in stale:
            print(f"{PROG}: {name}: {why}")
        for r in reports:
            if r.archived and judged[r.name][1] != "archived":
                print(f"{PROG}: {r.name}: {judged[r.name][1]}")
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


run = rj.command(PROG, main)  # rotbench-tools index (__main__.py)
