"""Markdown for the generated pages: numbers as table cells, tables and code blocks."""
from __future__ import annotations

import math
import re

DASH = "\u2014"  # a missing number


def natural_key(text: str):
    """Sort 'Mesa 9.0' before 'Mesa 22.3.6' (numbers compared as numbers)."""
    return [
        (0, int(part), "") if part.isdigit() else (1, 0, part)
        for part in re.split(r"(\d+)", text)
        if part
    ]


def fmt(value: float, spec: str, suffix: str = "") -> str:
    return DASH if value is None or not math.isfinite(value) else f"{value:{spec}}{suffix}"


def fmt_err(value: float, bound: float) -> str:
    """Errors above their declared bound are bold, so a broken kernel is hard to miss."""
    text = fmt(value, ".3g")
    over = math.isfinite(value) and math.isfinite(bound) and value > bound
    return f"**{text}** (over bound)" if over else text


def points_text(points: int) -> str:
    exponent = points.bit_length() - 1
    return f"{points:,} (2^{exponent})" if points > 1 and points == 1 << exponent else f"{points:,}"


def md_table(header: list, rows: list) -> str:
    def line(cells):
        return "| " + " | ".join(str(c).replace("|", "\\|") for c in cells) + " |"

    return "\n".join([line(header), line(["---"] * len(header))] + [line(r) for r in rows])


def code_block(text: str) -> str:
    fence = "`" * max(3, 1 + max((len(m) for m in re.findall(r"`+", text)), default=0))
    return f"{fence}\n{text}\n{fence}"


def unique(values) -> list:
    seen = []
    for value in values:
        if value and value not in seen:
            seen.append(value)
    return seen


def made_by(command, runs: list) -> str:
    """A report's first lines: the command that made it and the commits its runs name."""
    commits = unique(run.context_str("rotbench_git_commit") for run in runs) or ["unknown"]
    text = f"Made at commit {', '.join(commits)}"
    return text + (" by:\n\n" + code_block(command) if command else ".")
