"""matplotlib for the reports, imported lazily with the file-only Agg backend: figures as PNG
bytes, legends outside the axes, plain log ticks, one colour per series."""
from __future__ import annotations

import io
import math
from typing import Optional


def pyplot():
    """Import matplotlib lazily with the file-only Agg backend (CI has no display)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def png_bytes(fig) -> bytes:
    buffer = io.BytesIO()
    fig.savefig(buffer, format="png", dpi=110, bbox_inches="tight")
    pyplot().close(fig)
    return buffer.getvalue()


def legend_outside(ax, title: Optional[str] = None) -> None:
    """Legends right of the axes never hide a ceiling line, a bar or a bound marker."""
    ax.legend(fontsize="small", title=title, loc="upper left", bbox_to_anchor=(1.01, 1.0))


def plain_log_ticks(ax) -> None:
    """Label log y ticks as 0.5 or 20, not 5x10^-1; minor ticks only at 2 and 5 per decade."""
    from matplotlib.ticker import FuncFormatter

    def minor(value, _pos):
        mantissa = value / 10 ** math.floor(math.log10(value)) if value > 0 else 0
        return f"{value:g}" if round(mantissa, 6) in (2.0, 5.0) else ""

    ax.yaxis.set_major_formatter(FuncFormatter(lambda value, _pos: f"{value:g}"))
    ax.yaxis.set_minor_formatter(FuncFormatter(minor))


SERIES_COLOURS = {
    "gpu": "tab:blue",
    "cpu_simd": "tab:orange",
    "cpu_glm": "tab:green",
    "cpu_copy": "tab:grey",
    "max err": "tab:purple",
    "RMS err": "tab:cyan",
}


def series_colour(name: str, index: int) -> str:
    return SERIES_COLOURS.get(name, f"C{index % 10}")
