#!/usr/bin/python3
"""CI regression gate: compare two rotbench Google Benchmark JSON files.

Usage:
    compare.py BASELINE.json NEW.json [--threshold 0.05] [--alpha 0.05]
               [--families gpu,cpu_simd,...] [--same-device]

Raw throughput of one process varies up to 2x between processes on the CI machines, so
the gate judges each benchmark's *fraction of ceiling*: its bytes/s divided by the
bytes/s of the copy (3D) or copy2 (2D) benchmark of the same family, layout and points,
measured in the same process. A benchmark is SLOWER when the median fraction dropped by
more than --threshold (relative) and a one-sided Mann-Whitney U test says the drop is
significant (p < --alpha). Accuracy counters are deterministic, so any increase of
max_err_eps, or max_err_eps above error_bound_eps, is an ACCURACY regression.

A fraction of ceiling transfers between runs only on one machine: where another CPU's gathers
are faster than its arithmetic, the copy speeds up more than a rotation and every fraction
drops. --same-device refuses files from different devices or drivers; scripts/ci-gate.sh
compares two builds measured on the same machine.

Exit status: 0 no regression, 1 at least one regression, 2 bad input (one stderr line).
"""
from __future__ import annotations

import math
import os
import sys
import warnings
from dataclasses import dataclass

import numpy as np
from scipy.stats import mannwhitneyu

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import rotbench_json as rj  # noqa: E402

PROG = "compare.py"
REGRESSION_VERDICTS = ("SLOWER", "ACCURACY", "ERROR")


@dataclass
class Row:
    """One line of the comparison table."""

    name: str
    verdicts: tuple
    base_median: float = math.nan
    new_median: float = math.nan
    change: float = math.nan
    p_value: float = math.nan
    ceiling: bool = False
    accuracy: str = ""
    n_base: int = 0
    n_new: int = 0

    @property
    def regression(self) -> bool:
        return any(v in REGRESSION_VERDICTS for v in self.verdicts)

    @property
    def verdict(self) -> str:
        return "+".join(self.verdicts)


def parse_args(argv):
    parser = rj.OneLineArgumentParser(
        prog=PROG, description="Gate on rotbench regressions between two benchmark JSON files.")
    parser.add_argument("baseline", metavar="BASELINE.json")
    parser.add_argument("new", metavar="NEW.json")
    parser.add_argument("--threshold", type=float, default=0.05,
                        help="relative drop of the median fraction of ceiling that counts "
                             "(default 0.05 = 5%%)")
    parser.add_argument("--alpha", type=float, default=0.05,
                        help="significance level of the one-sided Mann-Whitney U test")
    parser.add_argument("--families", type=rj.parse_families, default=None,
                        help="comma-separated families to compare (default: all)")
    parser.add_argument("--same-device", action="store_true",
                        help="refuse files whose device or driver differ (two builds "
                             "measured on one machine)")
    args = parser.parse_args(argv)
    if not args.threshold >= 0:
        parser.error("--threshold must be >= 0")
    if not 0 < args.alpha <= 1:
        parser.error("--alpha must be in (0, 1]")
    return args


# --------------------------------------------------------------------------- statistics

def one_sided_p(new: np.ndarray, base: np.ndarray, alternative: str) -> float:
    """Mann-Whitney U p-value that `new` is stochastically less/greater than `base`.

    Identical samples make the statistic degenerate (NaN); that is "no evidence", p = 1.
    """
    with warnings.catch_warnings(), np.errstate(all="ignore"):
        warnings.simplefilter("ignore")
        p = float(mannwhitneyu(new, base, alternative=alternative).pvalue)
    return 1.0 if math.isnan(p) else p


def min_attainable_p(n_base: int, n_new: int) -> float:
    """Smallest one-sided exact Mann-Whitney p for these sample sizes: 1 / C(n+m, n).

    With too few repetitions the test can never reach alpha, which would make the gate
    silently toothless; main() warns about it.
    """
    return 1.0 / math.comb(n_base + n_new, n_base)


def repetitions_needed(alpha: float) -> int:
    n = 1
    while min_attainable_p(n, n) >= alpha and n < 1000:
        n += 1
    return n


def judge(change: float, p_less: float, p_greater: float, threshold: float,
          alpha: float) -> str:
    """Performance verdict: a change must be both large and significant to count."""
    if change < -threshold:
        return "SLOWER" if p_less < alpha else "noisy"
    if change > threshold:
        return "faster" if p_greater < alpha else "noisy"
    return "ok"


def measure(base: np.ndarray, new: np.ndarray):
    """Median of each side, relative change, and the p-value in the change's direction."""
    base_median, new_median = float(np.median(base)), float(np.median(new))
    change = new_median / base_median - 1.0
    p_less = one_sided_p(new, base, "less")
    p_greater = one_sided_p(new, base, "greater")
    return base_median, new_median, change, p_less, p_greater


# --------------------------------------------------------------------------- rows

def accuracy_check(base: rj.Benchmark, new: rj.Benchmark):
    """(is_regression, text) for the deterministic accuracy counters.

    NaN in the new error means it could not be measured or is garbage: a regression.
    """
    old_err, new_err = base.worst("max_err_eps"), new.worst("max_err_eps")
    bound = new.worst("error_bound_eps")
    text = f"{_num(old_err)} -> {_num(new_err)} / {_num(bound)}"
    if math.isnan(new_err):
        return True, text
    increased = not math.isnan(old_err) and new_err > old_err
    over_bound = not math.isnan(bound) and new_err > bound
    return increased or over_bound, text


def compare_benchmark(name: str, base_run: rj.Run, new_run: rj.Run, args) -> Row:
    """Judge one benchmark present in both files."""
    base, new = base_run.benchmarks[name], new_run.benchmarks[name]
    if base.is_ceiling:
        base_s, new_s = base.samples("bytes_per_second"), new.samples("bytes_per_second")
    else:
        base_s = rj.fraction_of_ceiling(base, base_run.ceiling_of(base))
        new_s = rj.fraction_of_ceiling(new, new_run.ceiling_of(new))
    base_med, new_med, change, p_less, p_greater = measure(base_s, new_s)
    if base.is_ceiling:
        verdicts = ["ceiling"]
    else:
        verdicts = [judge(change, p_less, p_greater, args.threshold, args.alpha)]
    acc_regression, acc_text = accuracy_check(base, new)
    if acc_regression:
        verdicts = [v for v in verdicts if v in ("SLOWER", "ceiling")] + ["ACCURACY"]
    return Row(name=name, verdicts=tuple(verdicts), base_median=base_med, new_median=new_med,
               change=change, p_value=p_less if change < 0 else p_greater,
               ceiling=base.is_ceiling, accuracy=acc_text,
               n_base=base_s.size, n_new=new_s.size)


def build_rows(base_run: rj.Run, new_run: rj.Run, args) -> list:
    """All rows, including benchmarks present on one side only or failed in NEW."""
    base_sel = base_run.select(args.families)
    new_sel = new_run.select(args.families)
    new_failed = {run_name: message for key, (run_name, message) in new_run.failed.items()
                  if args.families is None or key.family in args.families}
    rows = []
    for name in sorted(set(base_sel) | set(new_sel) | set(new_failed), key=_sort_key):
        if name in new_failed:
            rows.append(Row(name=name, verdicts=("ERROR",), accuracy=new_failed[name]))
        elif name in base_sel and name in new_sel:
            rows.append(compare_benchmark(name, base_run, new_run, args))
        else:
            rows.append(Row(name=name, verdicts=(
                "only-in-baseline" if name in base_sel else "only-in-new",)))
    return rows


def _sort_key(run_name: str):
    parts = run_name.split("/")
    points = int(parts[3]) if len(parts) > 3 and parts[3].isdigit() else 0
    return (parts[0], parts[2] if len(parts) > 2 else "", points, run_name)


def device_of(run: rj.Run) -> str:
    return (f"{run.context_str('rotbench_device') or '?'} / "
            f"{run.context_str('rotbench_driver_info') or '?'}")


def storage_of(run: rj.Run) -> str:
    """The point kernels' storage format (`storage=` of rotbench_variant; runs from before it
    was recorded stored float32)."""
    for field in (run.context_str("rotbench_variant") or "").split():
        if field.startswith("storage="):
            return field[len("storage="):]
    return "float32"


def check_inputs(base_run: rj.Run, new_run: rj.Run, args) -> None:
    """Refuse inputs the gate cannot judge: missing ceilings, nothing in common, two storage
    formats (the same case names over other bytes), and with --same-device two devices."""
    for run in (base_run, new_run):
        run.require_ceilings(run.select(args.families).values())
    if storage_of(base_run) != storage_of(new_run):
        raise rj.BadInput(new_run.path, f"stores points as {storage_of(new_run)}, "
                                        f"{base_run.path} as {storage_of(base_run)}: compare "
                                        "runs of one --storage")
    if args.same_device and device_of(base_run) != device_of(new_run):
        raise rj.BadInput(new_run.path, f"ran on {device_of(new_run)}, {base_run.path} on "
                                        f"{device_of(base_run)} (--same-device)")
    base_sel, new_sel = base_run.select(args.families), new_run.select(args.families)
    scope = f" in families {','.join(args.families)}" if args.families else ""
    if not set(base_sel) & set(new_sel):
        raise rj.BadInput(new_run.path, f"no benchmarks{scope} in common with "
                                        f"{base_run.path}")


# --------------------------------------------------------------------------- output

def _num(value: float) -> str:
    return "-" if math.isnan(value) else f"{value:.4g}"


def _median_text(row: Row, value: float) -> str:
    if math.isnan(value):
        return "-"
    return f"{value / 1e9:.3f} GB/s" if row.ceiling else f"{value:.4f}"


def format_table(rows: list) -> str:
    header = ("benchmark", "baseline", "new", "change %", "p-value", "verdict",
              "max_err_eps old -> new / bound")
    cells = [header] + [(
        row.name, _median_text(row, row.base_median), _median_text(row, row.new_median),
        "-" if math.isnan(row.change) else f"{row.change * 100:+.2f}",
        "-" if math.isnan(row.p_value) else f"{row.p_value:.4f}",
        row.verdict, row.accuracy) for row in rows]
    widths = [max(len(line[i]) for line in cells) for i in range(len(header))]
    lines = ["  ".join(text.ljust(width) for text, width in zip(line, widths)).rstrip()
             for line in cells]
    lines.insert(1, "  ".join("-" * width for width in widths))
    return "\n".join(lines)


def legend(args) -> str:
    return "\n".join([
        "legend: baseline/new = median over repetitions of the fraction of ceiling "
        "(bytes_per_second / bytes_per_second of copy (dim 3) or copy2 (dim 2) of the same "
        "family, layout and points, same repetition_index); change = relative change of "
        "that median; p = one-sided Mann-Whitney U in the direction of the change.",
        f"        SLOWER = drop > {args.threshold:.1%} with p < {args.alpha:g} (regression); "
        "faster = the same upwards (never fails); noisy = beyond the threshold but not "
        "significant; ACCURACY = max_err_eps increased or exceeds error_bound_eps "
        "(regression); ERROR = the benchmark failed in NEW (regression).",
        "        ceiling = a copy/copy2 ceiling itself: raw bytes/s change shown in GB/s, "
        "never gated on throughput (its accuracy is still checked).",
    ])


def notes(base_run: rj.Run, new_run: rj.Run, rows: list, alpha: float) -> list:
    """Warnings that do not change the verdict but change how to read it."""
    out = []
    if device_of(base_run) != device_of(new_run):
        out.append(f"note: baseline ran on {device_of(base_run)}, new on {device_of(new_run)}")
    sizes = {(r.n_base, r.n_new) for r in rows if r.n_base and not r.ceiling}
    weak = sorted(s for s in sizes if min_attainable_p(*s) >= alpha)
    if weak:
        n_base, n_new = weak[0]
        out.append(f"note: with {n_base} baseline and {n_new} new repetitions the "
                   f"Mann-Whitney test cannot reach p < {alpha:g}, so no benchmark can be "
                   f"SLOWER; use --benchmark_repetitions={repetitions_needed(alpha)} or more")
    return out


def summary(rows: list) -> str:
    compared = [r for r in rows if r.verdicts[0] not in ("only-in-baseline", "only-in-new")]
    regressions = sum(r.regression for r in rows)
    counts = {}
    for row in rows:
        for verdict in row.verdicts:
            counts[verdict] = counts.get(verdict, 0) + 1
    detail = ", ".join(f"{counts[v]} {v}" for v in ("SLOWER", "ACCURACY", "ERROR", "faster",
                                                    "noisy", "only-in-baseline",
                                                    "only-in-new") if counts.get(v))
    plural = "" if regressions == 1 else "s"
    text = f"compare: {len(compared)} benchmarks, {regressions} regression{plural}"
    return f"{text} ({detail})" if detail else text


def main(argv) -> int:
    args = parse_args(argv)
    base_run, new_run = rj.load_run(args.baseline), rj.load_run(args.new)
    check_inputs(base_run, new_run, args)
    rows = build_rows(base_run, new_run, args)
    for line in notes(base_run, new_run, rows, args.alpha):
        print(line)
    print(format_table(rows))
    print(legend(args))
    print(summary(rows))
    return 1 if any(r.regression for r in rows) else 0


if __name__ == "__main__":
    rj.run_main(PROG, main)
