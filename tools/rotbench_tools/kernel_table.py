"""The kernel tables as `rotbench kernels --json` prints them: what the code declares of each
kernel (its error bound, formula, FLOPs, bytes), read when a report is made. A report shows the
bound the tables declare today, and says beside it where the run it reports recorded another
(a run made before a bound was derived again)."""
from __future__ import annotations

import math
from typing import Optional

from rotbench_tools import rotbench_json as rj
from rotbench_tools.markdown import fmt

#: `--kernels` of every report that prints a bound.
HELP = "`rotbench kernels --json` of the code: the bounds to report (default: the runs' own)"


def load(path: Optional[str]) -> dict:
    """name -> entry; {} without a path (the reports then use the bounds the runs recorded)."""
    if not path:
        return {}
    kernels = rj.read_json(path)
    if not isinstance(kernels, list) or not all(isinstance(k, dict) for k in kernels):
        raise rj.BadInput(path, "not `rotbench kernels --json` output (a list of kernels)")
    return {k["name"]: k for k in kernels if "name" in k}


def recorded(bench: rj.Benchmark) -> float:
    return bench.worst("error_bound_eps")


def bound(table: dict, bench: rj.Benchmark, storage: str = "float32") -> float:
    """The declared bound of the benchmark's kernel, or the run's where the table has none."""
    entry = table.get(bench.kernel)
    if entry is None:
        return recorded(bench)
    key = "error_bound_float16" if storage == "float16" else "error_bound"
    return float(entry.get(key, recorded(bench)))


def bound_text(table: dict, bench: rj.Benchmark, storage: str = "float32") -> str:
    """The bound as a table cell: "35", or "35 (run: 76)" where the run recorded another."""
    declared, ran = bound(table, bench, storage), recorded(bench)
    text = fmt(declared, ".3g")
    if math.isfinite(ran) and not math.isclose(declared, ran, rel_tol=1e-6, abs_tol=1e-12):
        text += f" (run: {fmt(ran, '.3g')})"
    return text
