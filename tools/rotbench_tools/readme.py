"""The README's headline table, from the drivers' runs: one source for its numbers.

Usage: rotbench-tools readme RUN.json [RUN.json ...] --readme README.md [--check]

For each point kernel, on each device and driver of the runs: its fastest layout at the largest
point count the runs share, its Gpoint/s there with its percent of that layout's copy kernel in
the same run; then its bound and its largest error against the float64 oracle on any of them.
Written between the README's `<!-- headline: ... -->` markers, with the commands that made the
runs and their commit. With
--check the README is left alone and the exit status is 1 when its block differs from what the
runs give (tests/python/test_readme.py). Bad input: one stderr line, exit status 2.
"""
from __future__ import annotations

import os
import sys

from rotbench_tools import devices, grouping
from rotbench_tools import markdown
from rotbench_tools import rotbench_json as rj

PROG = "rotbench-tools readme"
BEGIN = "<!-- headline: by rotbench-tools readme, from the runs below; do not edit -->"
END = "<!-- headline: end -->"


def kernels_of(groups: list) -> list:
    """The device's point kernels, 3D before 2D, each ceiling before its kernels."""
    seen = {}
    for group in groups:
        for bench, _ in group.entries():
            if bench.family == "gpu":
                seen.setdefault(bench.kernel, bench)
    return [b.kernel for b in sorted(seen.values(), key=grouping.kernel_order)]


def headline(groups: list, paths: list, command: str = "") -> str:
    points = min(max(b.points for b, _ in g.entries() if b.family == "gpu") for g in groups)
    header = ["kernel", "bound"]
    header += [devices.of_run(g.runs[0]) for g in groups]
    header += ["max err"]
    rows = []
    for kernel in kernels_of(groups):
        row, errors, bound = [f"`{kernel}`"], [], None
        for group in groups:
            pairs = [
                (b, r)
                for b, r in group.entries()
                if b.family == "gpu" and b.kernel == kernel and b.points == points
            ]
            if not pairs:
                row.append(markdown.DASH)
                continue
            bench, run = max(pairs, key=lambda pair: pair[0].median("points_per_second"))
            bound = bound if bound is not None else bench.worst("error_bound_eps")
            errors += [b.worst("max_err_eps") for b, _ in pairs]
            pct = grouping.pct_of_copy(bench, run)
            row.append(
                f"{bench.median('points_per_second') * 1e-9:.3f} ({bench.layout}, "
                f"{markdown.fmt(pct, '.0f', '%')})"
            )
        worst = max(errors) if errors else float("nan")
        rows.append([row[0], markdown.fmt(bound, ".3g")] + row[1:] + [markdown.fmt(worst, ".3g")])
    commands = (
        [command]
        if command
        else markdown.unique(run.context_str("rotbench_command") for g in groups for run in g.runs)
    )
    commits = markdown.unique(
        run.context_str("rotbench_git_commit") for g in groups for run in g.runs
    )
    folders = {os.path.dirname(path) for path in paths}
    if len(folders) == 1:
        names = ", ".join(os.path.basename(path) for path in paths)
        sources = f"`{folders.pop()}/` {names}"
    else:
        sources = ", ".join(f"`{path}`" for path in paths)
    return "\n".join(
        [
            f"Gpoint/s (fastest layout, % of its copy) at {points:,} points, commit "
            f"{', '.join(commits)}; from {sources}, made by:",
            "",
            markdown.code_block("\n".join(commands)),
            "",
            markdown.md_table(header, rows),
        ]
    )


def splice(text: str, block: str, path: str) -> str:
    if BEGIN not in text or END not in text:
        raise rj.BadInput(path, f"no '{BEGIN}' ... '{END}' markers")
    start = text.index(BEGIN) + len(BEGIN)
    end = text.index(END)
    return text[:start] + "\n" + block + "\n" + text[end:]


def main(argv) -> int:
    parser = rj.OneLineArgumentParser(prog=PROG, description=__doc__.splitlines()[0])
    parser.add_argument("runs", nargs="+", metavar="RUN.json")
    parser.add_argument("--readme", required=True)
    parser.add_argument("--command", default="", help="what made the runs (default: their own)")
    parser.add_argument(
        "--check",
        action="store_true",
        help="exit 1 if the README's block is not what the runs give",
    )
    args = parser.parse_args(argv)
    # Relative to the README and in a fixed order, so that the block is the same from any folder.
    paths = sorted(
        os.path.relpath(path, os.path.dirname(os.path.abspath(args.readme))) for path in args.runs
    )
    groups = grouping.group_runs(rj.load_runs(sorted(args.runs, key=os.path.abspath)))
    try:
        with open(args.readme, encoding="utf-8") as handle:
            text = handle.read()
    except OSError as err:
        raise rj.BadInput(args.readme, f"cannot read: {err.strerror or err}") from None
    updated = splice(text, headline(groups, paths, args.command), args.readme)
    if args.check:
        if updated != text:
            print(
                f"{PROG}: {args.readme}'s headline is not what {', '.join(args.runs)} give: "
                f"run rotbench-tools readme without --check",
                file=sys.stderr,
            )
            return 1
        return 0
    rj.write_atomic(args.readme, updated.encode())
    print(args.readme)
    return 0


run = rj.command(PROG, main)  # rotbench-tools readme (__main__.py)
