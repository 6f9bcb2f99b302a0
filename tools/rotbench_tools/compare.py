"""CI regression gate: compare two rotbench runs, each benchmark on four verdicts.

Usage:
    rotbench-tools compare BASELINE.json NEW.json [--counts BASE_COUNTS.json NEW_COUNTS.json]
               [--jit BASE_JIT.json NEW_JIT.json] [--threshold 0.05] [--alpha 0.05]
               [--raw-threshold 0.25] [--raw-alpha 0.02] [--count-threshold 0.01]
               [--families gpu,cpu_simd,...] [--same-device] [--checks counts,accuracy]
               [--json OUT.json] [--markdown OUT.md]

The verdicts, each in its own column:

counts      Exact costs, from `rotbench run --count-instructions` files (--counts: callgrind's
            instructions and estimated cycles per point) and rotbench-tools codegen --dump files
            (--jit: static instructions of each kernel's native JIT code). They do not vary
            between processes (spread < 0.1%), so any increase beyond --count-threshold (1%)
            is MORE, a regression; no statistics are needed.
throughput  Raw points per second, the copy ceilings included, by the device's clock and by
            the host's from submit to fence (which holds the host's part of a run: the quick
            suite's copies at 2^10 points are mostly that). Processes drift up to 1.4x
            apart on a shared machine, more than repetitions within one, so a file merged from
            several processes (rotbench-tools merge-runs) is judged by its processes' medians:
            SLOWER when the median drops by more than --raw-threshold and a one-sided Mann-Whitney U
            test over the process medians gives p < --raw-alpha. A file of one process is
            judged by its repetitions, and a note says so. A row "all cases" judges the
            geometric mean over every benchmark per process: what a change that slows every
            kernel alike moves.
fraction    Each benchmark's bytes/s over its copy ceiling's (same family, layout, points, and
            repetition) in the same process, which cancels drift that moves a whole process
            alike but also every slowdown the copy shares. SLOWER when the median fraction
            drops by more than --threshold with a one-sided U p < --alpha, over the process
            medians where the file holds several processes (repetitions of one process share
            its state: a kernel's fraction moved by 12% between processes of one binary, every
            repetition of each alike), else over the repetitions.
accuracy    max_err_eps is deterministic: any increase, or a value above error_bound_eps, is
            ACCURACY. A benchmark that failed in NEW is ERROR.

A change beyond a threshold that is not significant is "noisy"; one that so few samples could
never make significant (the exact test's smallest p is not below alpha) is "undecided", and
says so. Neither fails.

--checks judges only the verdicts named (default all four). With counts,accuracy the two
positional files may be the --count-instructions files themselves, which hold each case's
errors: a judgement that needs no timed process (scripts/measure-gate.sh --timed).

Refused as bad input (one stderr line, exit 2): files the gate cannot judge, benchmarks present
on one side only (named), count files without their counters or counted on another CPU or
instruction set, and with --same-device two devices or drivers.

Exit status: 0 no regression, 1 at least one regression, 2 bad input.
"""
from __future__ import annotations

import argparse
import json
import math
import warnings
from dataclasses import dataclass, field
from functools import cached_property
from typing import Optional

import numpy as np

from rotbench_tools import rotbench_json as rj

PROG = "rotbench-tools compare"
REGRESSIONS = ("MORE", "SLOWER", "ACCURACY", "ERROR")
SUITE_ROW = "all cases (geometric mean)"
GPOINTS = 1e-9  # throughput is shown in Gpoint/s


@dataclass
class Check:
    """One verdict of one row, with the numbers it was made from."""

    verdict: str = "-"
    text: str = ""
    values: dict = field(default_factory=dict)  # the relative changes and p-values, for --json

    @property
    def regression(self) -> bool:
        return self.verdict in REGRESSIONS


@dataclass
class Row:
    name: str
    checks: dict = field(default_factory=dict)  # column -> Check

    @property
    def regressions(self) -> list:
        return [f"{column} {c.verdict}" for column, c in self.checks.items() if c.regression]


COLUMNS = ("counts", "throughput", "fraction", "accuracy")


@dataclass
class CountFiles:
    """The exact counts of both sides, where given (--counts, --jit)."""

    base: Optional[rj.Run] = None
    new: Optional[rj.Run] = None
    base_jit: Optional[rj.JitCounts] = None
    new_jit: Optional[rj.JitCounts] = None

    @cached_property
    def base_table(self) -> dict:
        return count_table(self.base, self.base_jit)

    @cached_property
    def new_table(self) -> dict:
        return count_table(self.new, self.new_jit)


def parse_args(argv):
    parser = rj.OneLineArgumentParser(
        prog=PROG, description="Gate on rotbench regressions between two benchmark JSON files."
    )
    parser.add_argument("baseline", metavar="BASELINE.json")
    parser.add_argument("new", metavar="NEW.json")
    parser.add_argument(
        "--counts",
        nargs=2,
        metavar=("BASE_COUNTS.json", "NEW_COUNTS.json"),
        help="`rotbench run --count-instructions` files of both sides",
    )
    parser.add_argument(
        "--jit",
        nargs=2,
        metavar=("BASE_JIT.json", "NEW_JIT.json"),
        help="rotbench-tools codegen --dump files of both sides",
    )
    parser.add_argument(
        "--threshold",
        type=float,
        default=0.05,
        help="relative drop of the median fraction of ceiling that counts " "(default 0.05 = 5%%)",
    )
    parser.add_argument(
        "--alpha",
        type=float,
        default=0.05,
        help="significance level of the fraction's one-sided U test",
    )
    parser.add_argument(
        "--raw-threshold",
        type=float,
        default=0.25,
        help="relative drop of raw throughput that counts (default 0.25)",
    )
    parser.add_argument(
        "--raw-alpha",
        type=float,
        default=0.02,
        help="significance level of the raw throughput's U test (default "
        "0.02: four processes a side must separate completely)",
    )
    parser.add_argument(
        "--count-threshold",
        type=float,
        default=0.01,
        help="relative increase of an exact count that fails (default 0.01)",
    )
    parser.add_argument(
        "--families",
        type=rj.parse_families,
        default=None,
        help="comma-separated families to compare (default: all)",
    )
    parser.add_argument(
        "--same-device",
        action="store_true",
        help="refuse files whose device or driver differ (two builds measured on one machine)",
    )
    parser.add_argument(
        "--checks",
        type=parse_checks,
        default=COLUMNS,
        help="comma-separated verdicts to judge (default: " + ",".join(COLUMNS) + ")",
    )
    parser.add_argument(
        "--json",
        metavar="OUT.json",
        help="also write every row's verdicts here (scripts/measure-gate.sh)",
    )
    parser.add_argument(
        "--markdown",
        metavar="OUT.md",
        help="also write the verdicts as a GitHub-flavoured markdown table, regressions "
        "first (a CI job summary or a pull-request comment)",
    )
    args = parser.parse_args(argv)
    for name in ("threshold", "raw_threshold", "count_threshold"):
        if not getattr(args, name) >= 0:
            parser.error(f"--{name.replace('_', '-')} must be >= 0")
    for name in ("alpha", "raw_alpha"):
        if not 0 < getattr(args, name) <= 1:
            parser.error(f"--{name.replace('_', '-')} must be in (0, 1]")
    return args


def parse_checks(text: str) -> tuple:
    names = tuple(name for name in text.split(",") if name)
    unknown = [name for name in names if name not in COLUMNS]
    if unknown or not names:
        raise argparse.ArgumentTypeError(
            f"unknown verdict '{','.join(unknown)}' (one of {', '.join(COLUMNS)})"
        )
    return names


# --------------------------------------------------------------------------- statistics


def one_sided_p(new: np.ndarray, base: np.ndarray, alternative: str) -> float:
    """Mann-Whitney U p-value that `new` is stochastically less/greater than `base`.

    Identical samples make the statistic degenerate (NaN); that is "no evidence", p = 1.
    scipy is imported here: the gate's count-only tools (rotbench-tools landings) never need it.
    """
    from scipy.stats import mannwhitneyu

    with warnings.catch_warnings(), np.errstate(all="ignore"):
        warnings.simplefilter("ignore")
        p = float(mannwhitneyu(new, base, alternative=alternative).pvalue)
    return 1.0 if math.isnan(p) else p


def min_attainable_p(n_base: int, n_new: int) -> float:
    """Smallest one-sided exact Mann-Whitney p for these sample sizes: 1 / C(n+m, n).

    With too few samples the test can never reach alpha, which would make a verdict silently
    toothless; notes() says so.
    """
    return 1.0 / math.comb(n_base + n_new, n_base)


def repetitions_needed(alpha: float) -> int:
    n = 1
    while min_attainable_p(n, n) >= alpha and n < 1000:
        n += 1
    return n


def judge(
    base: np.ndarray,
    new: np.ndarray,
    threshold: float,
    alpha: float,
    scale: float = 1.0,
    unit: str = "repetitions",
) -> Check:
    """A change must be both large and significant to count; medians are shown times `scale`.

    A change beyond the threshold that the samples could never make significant (too few of
    them for the exact test to reach alpha) is "undecided", not "noisy": the test could not
    decide, which says nothing about the noise.
    """
    base_median, new_median = float(np.median(base)), float(np.median(new))
    change = new_median / base_median - 1.0
    if change < 0:
        p = one_sided_p(new, base, "less")
        verdict = "SLOWER" if change < -threshold and p < alpha else "ok"
    else:
        p = one_sided_p(new, base, "greater")
        verdict = "faster" if change > threshold and p < alpha else "ok"
    text = (
        f"{_num(base_median * scale)}->{_num(new_median * scale)} "
        f"{change * 100:+.2f}% p={p:.3f} n={base.size}/{new.size} {unit}"
    )
    if verdict == "ok" and abs(change) > threshold:
        smallest = min_attainable_p(base.size, new.size)
        if smallest >= alpha:
            verdict = "undecided"
            text += (
                f"; cannot decide: n={base.size}/{new.size} {unit}, the smallest possible p "
                f"is {smallest:.3g} >= {alpha:g}"
            )
        else:
            verdict = "noisy"
    return Check(verdict, text, {"change": change, "p": p})


def samples_of(bench: rj.Benchmark, counter: str) -> np.ndarray:
    """Per-process medians where the file holds several processes, else the repetitions."""
    by_process = bench.process_medians(counter)
    return by_process if by_process.size > 1 else bench.samples(counter)


def unit_of(base: rj.Benchmark, new: rj.Benchmark) -> str:
    """What samples_of() draws from each side: `processes`, `repetitions`, or both, in order."""
    units = [
        "processes" if b.process_medians("points_per_second").size > 1 else "repetitions"
        for b in (base, new)
    ]
    return units[0] if units[0] == units[1] else "/".join(units)


def rates(bench: rj.Benchmark) -> dict:
    """Points per second by the device's clock and by the host's, submit to fence (which holds
    the host's part of a run), as samples; the host's only where the file has it."""
    out = {"device": samples_of(bench, "points_per_second")}
    e2e = samples_of(bench, "e2e_seconds")
    if np.isfinite(e2e).all() and (e2e > 0).all():
        out["e2e"] = bench.points / e2e
    return out


def fraction_samples(bench: rj.Benchmark, ceiling: rj.Benchmark) -> np.ndarray:
    """Each repetition's fraction of its ceiling, as per-process medians where the file holds
    several processes (the repetitions in the order rj.fraction_of_ceiling gives them)."""
    fractions = rj.fraction_of_ceiling(bench, ceiling)
    medians = bench.medians_by_process(fractions)
    return fractions if medians.size < 2 else medians


def throughput_check(base: dict, new: dict, args, unit: str) -> Check:
    """The device's and the host's rates, each judged; SLOWER when either is."""
    checks = {
        kind: judge(base[kind], new[kind], args.raw_threshold, args.raw_alpha, GPOINTS, unit)
        for kind in base
        if kind in new
    }
    verdicts = [c.verdict for c in checks.values()]
    verdict = next((v for v in ("SLOWER", "undecided", "noisy", "faster") if v in verdicts), "ok")
    values = {}
    for kind, c in checks.items():
        prefix = "" if kind == "device" else kind + "_"
        values.update({prefix + key: value for key, value in c.values.items()})
    text = "; ".join(f"{kind} {c.text}" for kind, c in checks.items())
    return Check(verdict, text, values)


# --------------------------------------------------------------------------- checks


#: The exact counts of a case, by the label the table shows.
COUNT_LABELS = ("instr", "cycles", "jit")


def count_table(counts: Optional[rj.Run], jit: Optional[rj.JitCounts]) -> dict:
    """case -> {label: value} of the count files given: callgrind's instructions and estimated
    cycles per point, and the JIT code's static instructions. The form rotbench-tools landings keeps
    a landed commit's counts in."""
    table = {}
    if counts is not None:
        for name, bench in counts.benchmarks.items():
            row = table.setdefault(rj.case_name(name), {})
            for label, counter in zip(COUNT_LABELS, rj.COUNT_COUNTERS):
                row[label] = bench.worst(counter)
    if jit is not None:
        for name, case in jit.cases.items():
            table.setdefault(name, {})["jit"] = float(case["total"])
    return table


def counts_check(base: Optional[dict], new: Optional[dict], threshold: float) -> Check:
    """MORE if any exact count grew by more than `threshold`; fewer if all that changed fell.
    `base` and `new` are one case's rows of count_table()."""
    changes = [
        (label, base[label], new[label])
        for label in COUNT_LABELS
        if base is not None and new is not None and label in base and label in new
    ]
    if not changes:
        return Check()
    relative = [new / base - 1.0 if base > 0 else math.inf for _, base, new in changes]
    if any(r > threshold for r in relative):
        verdict = "MORE"
    elif any(r < -threshold for r in relative):
        verdict = "fewer"
    else:
        verdict = "same"
    text = ", ".join(
        f"{label} {new:.4g} {r * 100:+.2f}%" for (label, _, new), r in zip(changes, relative)
    )
    return Check(verdict, text, {label: r for (label, _, _), r in zip(changes, relative)})


def accuracy_check(base: rj.Benchmark, new: rj.Benchmark) -> Check:
    """NaN in the new error means it could not be measured or is garbage: a regression."""
    old_err, new_err = base.worst("max_err_eps"), new.worst("max_err_eps")
    bound = new.worst("error_bound_eps")
    text = f"{_num(old_err)}->{_num(new_err)}/{_num(bound)}"
    increased = not math.isnan(old_err) and new_err > old_err
    over_bound = not math.isnan(bound) and new_err > bound
    regression = math.isnan(new_err) or increased or over_bound
    return Check("ACCURACY" if regression else "ok", text)


def compare_benchmark(name: str, base_run: rj.Run, new_run: rj.Run, files: CountFiles, args) -> Row:
    base, new = base_run.benchmarks[name], new_run.benchmarks[name]
    row = Row(name)
    if "counts" in args.checks:
        case = rj.case_name(name)
        row.checks["counts"] = counts_check(
            files.base_table.get(case), files.new_table.get(case), args.count_threshold
        )
    unit = unit_of(base, new)
    if "throughput" in args.checks:
        row.checks["throughput"] = throughput_check(rates(base), rates(new), args, unit)
    if "fraction" in args.checks:
        row.checks["fraction"] = (
            Check("-", "the ceiling itself")
            if base.is_ceiling
            else judge(
                fraction_samples(base, base_run.ceiling_of(base)),
                fraction_samples(new, new_run.ceiling_of(new)),
                args.threshold,
                args.alpha,
                unit=unit,
            )
        )
    if "accuracy" in args.checks:
        row.checks["accuracy"] = accuracy_check(base, new)
    return row


def suite_row(base_run: rj.Run, new_run: rj.Run, names: list, args) -> Row:
    """The geometric mean of every benchmark's rates, per process (or repetition)."""

    def geomeans(run):
        columns = [rates(run.benchmarks[n]) for n in names]
        out = {}
        for kind in columns[0]:
            if all(kind in c for c in columns):
                size = min(c[kind].size for c in columns)
                out[kind] = np.exp(np.mean([np.log(c[kind][:size]) for c in columns], axis=0))
        return out

    row = Row(SUITE_ROW)
    unit = unit_of(base_run.benchmarks[names[0]], new_run.benchmarks[names[0]])
    row.checks["throughput"] = throughput_check(geomeans(base_run), geomeans(new_run), args, unit)
    return row


def failed_in(run: rj.Run, families) -> dict:
    """run_name -> error message of the benchmarks that failed in `run`."""
    return {
        run_name: message
        for key, (run_name, message) in run.failed.items()
        if families is None or key.family in families
    }


def build_rows(base_run: rj.Run, new_run: rj.Run, files: CountFiles, args) -> list:
    base_failed, new_failed = failed_in(base_run, args.families), failed_in(new_run, args.families)
    rows = []
    judged = []
    for name in sorted(
        set(base_run.select(args.families)) | set(base_failed) | set(new_failed), key=_sort_key
    ):
        if name in new_failed:
            rows.append(Row(name, {"accuracy": Check("ERROR", new_failed[name])}))
        elif name in base_failed:
            rows.append(
                Row(name, {"accuracy": Check("-", "failed in the baseline: " + base_failed[name])})
            )
        else:
            rows.append(compare_benchmark(name, base_run, new_run, files, args))
            judged.append(name)
    if len(judged) > 1 and "throughput" in args.checks:
        rows.append(suite_row(base_run, new_run, judged, args))
    return rows


def _by_case(run: rj.Run) -> dict:
    return {rj.case_name(name): bench for name, bench in run.benchmarks.items()}


def _sort_key(run_name: str):
    parts = run_name.split("/")
    return (parts[0], parts[2] if len(parts) > 2 else "", rj.case_points(run_name), run_name)


# --------------------------------------------------------------------------- input checks


def device_of(run) -> str:
    return (
        f"{run.context_str('rotbench_device') or '?'} / "
        f"{run.context_str('rotbench_driver_info') or '?'}"
    )


def storage_of(run: rj.Run) -> str:
    """The point kernels' storage format."""
    storage = run.context_str("rotbench_storage")
    if not storage:
        raise rj.BadInput(run.path, "context has no rotbench_storage (not written by rotbench run)")
    return storage


def require_same_cases(base: set, new: set, base_path: str, new_path: str) -> None:
    """Both sides must hold the same benchmarks: a case on one side only is named."""
    for missing, have, path in (
        (base - new, base_path, new_path),
        (new - base, new_path, base_path),
    ):
        if missing:
            shown = ", ".join(sorted(missing)[:3]) + (", ..." if len(missing) > 3 else "")
            raise rj.BadInput(
                path,
                f"lacks {len(missing)} benchmark"
                f"{'s' if len(missing) > 1 else ''} of {have}: {shown}",
            )


def check_inputs(base_run: rj.Run, new_run: rj.Run, args) -> None:
    """Refuse inputs the gate cannot judge: missing ceilings, other benchmark sets, two storage
    formats (the same case names over other bytes), and with --same-device two devices."""
    for run in (base_run, new_run):
        run.require_ceilings(run.select(args.families).values())
    if storage_of(base_run) != storage_of(new_run):
        raise rj.BadInput(
            new_run.path,
            f"stores points as {storage_of(new_run)}, "
            f"{base_run.path} as {storage_of(base_run)}: compare "
            "runs of one --storage",
        )
    if args.same_device and device_of(base_run) != device_of(new_run):
        raise rj.BadInput(
            new_run.path,
            f"ran on {device_of(new_run)}, {base_run.path} on "
            f"{device_of(base_run)} (--same-device)",
        )
    require_same_cases(
        *(
            set(run.select(args.families)) | set(failed_in(run, args.families))
            for run in (base_run, new_run)
        ),
        base_run.path,
        new_run.path,
    )


def check_counted_on_one_machine(base, new) -> None:
    """Counts depend on the CPU and the instruction set the code was compiled for."""
    for key in rj.COUNT_CONTEXT_KEYS:
        if base.context_str(key) != new.context_str(key):
            raise rj.BadInput(
                new.path,
                f"counted with {key} '{new.context_str(key)}', "
                f"{base.path} with '{base.context_str(key)}': counts "
                "compare on one CPU and instruction set",
            )


def load_count_files(args) -> CountFiles:
    files = CountFiles()
    if args.counts:
        files.base, files.new = (rj.load_counts(path) for path in args.counts)
        check_counted_on_one_machine(files.base, files.new)
        require_same_cases(
            set(_by_case(files.base)), set(_by_case(files.new)), files.base.path, files.new.path
        )
    if args.jit:
        files.base_jit, files.new_jit = (rj.load_jit_counts(path) for path in args.jit)
        check_counted_on_one_machine(files.base_jit, files.new_jit)
        require_same_cases(
            set(files.base_jit.cases),
            set(files.new_jit.cases),
            files.base_jit.path,
            files.new_jit.path,
        )
    return files


# --------------------------------------------------------------------------- output


def _num(value: float) -> str:
    return "-" if math.isnan(value) else f"{value:.4g}"


def format_table(rows: list) -> str:
    header = ("benchmark",) + COLUMNS + ("regression",)
    cells = [header]
    for row in rows:
        cells.append(
            (
                row.name,
                *(_cell(row.checks.get(c)) for c in COLUMNS),
                ", ".join(row.regressions) or "-",
            )
        )
    widths = [max(len(line[i]) for line in cells) for i in range(len(header))]
    lines = [
        "  ".join(text.ljust(width) for text, width in zip(line, widths)).rstrip() for line in cells
    ]
    lines.insert(1, "  ".join("-" * width for width in widths))
    return "\n".join(lines)


def format_markdown(rows: list, notes_: list, args) -> str:
    """The table for a reviewer: the summary as its heading, the rows with a regression first
    (each in bold), every cell's verdict first, then the notes and the legend."""
    ordered = [r for r in rows if r.regressions] + [r for r in rows if not r.regressions]

    def escape(text: str) -> str:
        return text.replace("|", "\\|")

    lines = [
        f"### {summary(rows)}",
        "",
        "| benchmark | " + " | ".join(COLUMNS) + " | regression |",
        "|---" * (len(COLUMNS) + 2) + "|",
    ]
    for row in ordered:
        name = f"**{row.name}**" if row.regressions else row.name
        cells = [escape(_cell(row.checks.get(c))) for c in COLUMNS]
        lines.append(
            f"| {name} | " + " | ".join(cells) + f" | {', '.join(row.regressions) or '-'} |"
        )
    lines += [""] + [f"> {escape(line)}" for line in notes_]
    lines += ["", "<details><summary>legend</summary>", "", legend(args), "", "</details>", ""]
    return "\n".join(lines)


def _cell(check: Optional[Check]) -> str:
    if check is None or (check.verdict == "-" and not check.text):
        return "-"
    return f"{check.verdict} {check.text}".strip()


def legend(args) -> str:
    return "\n".join(
        [
            "legend: counts = instructions (instr) and estimated cycles (cycles) per point under "
            "callgrind, and static instructions of the native JIT code (jit): new and change; "
            f"MORE = an increase above {args.count_threshold:.1%} (regression), fewer = a "
            "decrease.",
            "        throughput = Gpoint/s by the device's clock (device) and the host's, submit "
            "to fence (e2e), median over processes (or repetitions) base->new, change, one-sided "
            f"U p, samples: SLOWER = a drop of either above {args.raw_threshold:.0%} with p < "
            f"{args.raw_alpha:g} (regression).",
            "        fraction = bytes/s over the copy ceiling in the same repetition, median "
            "over processes (or repetitions) base->new, change, one-sided U p, samples: "
            f"SLOWER = a drop above {args.threshold:.1%} with p < {args.alpha:g} (regression).",
            "        accuracy = max_err_eps old->new/bound: ACCURACY = any increase or above the "
            "bound (regression); ERROR = the benchmark failed in NEW. faster, noisy (a change "
            "beyond the threshold but not significant) and undecided (a change beyond the "
            "threshold that so few samples could never make significant) never fail.",
        ]
    )


def declared_notes(base_run: rj.Run, new_run: rj.Run) -> list:
    """The kernels declared in files, which are not rotbench's, and whose shader changed."""
    base, new = base_run.declared(), new_run.declared()
    out = []
    for name in sorted(set(base) | set(new)):
        b, n = base.get(name, {}), new.get(name, {})
        where = n.get("declaration") or b.get("declaration")
        out.append(f"note: {name} is a kernel declared in {where}, not one of rotbench's")
        if b and n and b.get("shader_sha256") != n.get("shader_sha256"):
            out.append(
                f"note: {name}'s shader differs: sha256 {str(b.get('shader_sha256'))[:12]} "
                f"in the baseline, {str(n.get('shader_sha256'))[:12]} in the new run"
            )
    return out


def notes(base_run: rj.Run, new_run: rj.Run, args) -> list:
    """Warnings that do not change the verdict but change how to read it."""
    out = []
    if device_of(base_run) != device_of(new_run):
        out.append(f"note: baseline ran on {device_of(base_run)}, new on {device_of(new_run)}")
    out += declared_notes(base_run, new_run)
    benches = [
        (base_run.benchmarks[n], new_run.benchmarks[n])
        for n in base_run.select(args.families)
        if n in new_run.benchmarks
    ]
    for label, sizes, alpha in (
        (
            "fraction",
            {
                (samples_of(b, "bytes_per_second").size, samples_of(n, "bytes_per_second").size)
                for b, n in benches
                if not b.is_ceiling
            },
            args.alpha,
        ),
        (
            "throughput",
            {
                (samples_of(b, "points_per_second").size, samples_of(n, "points_per_second").size)
                for b, n in benches
            },
            args.raw_alpha,
        ),
    ):
        weak = sorted(s for s in sizes if min_attainable_p(*s) >= alpha)
        if weak and label in args.checks:
            n_base, n_new = weak[0]
            out.append(
                f"note: cannot decide the {label} verdict: with {n_base} baseline and {n_new} "
                f"new samples the smallest possible p is {min_attainable_p(n_base, n_new):.3g} "
                f">= {alpha:g}, so no benchmark can be SLOWER on it; use "
                f"{repetitions_needed(alpha)} or more a side"
            )
    timed = {"throughput", "fraction"} & set(args.checks)
    if benches and timed:
        single = [
            run.path
            for run, b in zip((base_run, new_run), benches[0])
            if b.process_medians("points_per_second").size < 2
        ]
        if single:
            out.append(
                f"note: {' and '.join(single)} hold{'s' if len(single) == 1 else ''} one process: "
                f"{' and '.join(sorted(timed))} are judged over its repetitions, which share "
                "that process's state and cannot show the drift between processes "
                "(rotbench-tools merge-runs merges several)"
            )
    if not args.counts and not args.jit and "counts" in args.checks:
        out.append("note: no count files (--counts, --jit): the counts verdict is not made")
    return out


def summary(rows: list) -> str:
    cases = [r for r in rows if r.name != SUITE_ROW]
    regressions = sum(bool(r.regressions) for r in rows)
    counts = {}
    for row in rows:
        for column, check in row.checks.items():
            if check.verdict not in ("-", "ok", "same"):
                key = f"{column} {check.verdict}"
                counts[key] = counts.get(key, 0) + 1
    detail = ", ".join(
        f"{n} {key}"
        for key, n in sorted(
            counts.items(), key=lambda kv: (kv[0].split()[1] not in REGRESSIONS, kv[0])
        )
    )
    plural = "" if regressions == 1 else "s"
    text = f"compare: {len(cases)} benchmarks, {regressions} regression{plural}"
    return f"{text} ({detail})" if detail else text


def main(argv) -> int:
    args = parse_args(argv)
    base_run, new_run = rj.load_run(args.baseline), rj.load_run(args.new)
    check_inputs(base_run, new_run, args)
    rows = build_rows(base_run, new_run, load_count_files(args), args)
    notes_ = notes(base_run, new_run, args)
    for line in notes_:
        print(line)
    print(format_table(rows))
    print(legend(args))
    print(summary(rows))
    if args.json:
        doc = {
            "summary": summary(rows),
            "checks": list(args.checks),
            "rows": [
                {
                    "name": row.name,
                    "regressions": row.regressions,
                    "checks": {
                        column: {"verdict": c.verdict, "text": c.text, **c.values}
                        for column, c in row.checks.items()
                    },
                }
                for row in rows
            ],
        }
        rj.write_atomic(args.json, (json.dumps(doc, indent=1) + "\n").encode())
    if args.markdown:
        rj.write_atomic(args.markdown, format_markdown(rows, notes_, args).encode())
    return 1 if any(r.regressions for r in rows) else 0


run = rj.command(PROG, main)  # rotbench-tools compare (__main__.py)
