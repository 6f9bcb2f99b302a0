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


def split(doc) -> Optional[tuple]:
    """(kernels, reductions) of a `rotbench kernels --json` document, or None if it is none: a
    list of entries, the means' reductions among them marked "table": "reductions", or an object
    whose arrays hold them, the reductions in its "reductions" array."""
    if isinstance(doc, dict):
        reductions = doc.get("reductions", [])
        kernels = [
            k for key, v in doc.items() if key != "reductions" and isinstance(v, list) for k in v
        ]
    elif isinstance(doc, list):
        reductions = [k for k in doc if isinstance(k, dict) and k.get("table") == "reductions"]
        kernels = [k for k in doc if not (isinstance(k, dict) and k.get("table") == "reductions")]
    else:
        return None
    if not isinstance(reductions, list) or not all(
        isinstance(k, dict) for k in kernels + reductions
    ):
        return None
    return kernels, reductions


def load(path: Optional[str]) -> dict:
    """name -> entry, the reductions' too; {} without a path (the reports then use the bounds the
    runs recorded)."""
    if not path:
        return {}
    tables = split(rj.read_json(path))
    if tables is None:
        raise rj.BadInput(path, "not `rotbench kernels --json` output (a list of kernels)")
    return {k["name"]: k for k in tables[0] + tables[1] if "name" in k}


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
