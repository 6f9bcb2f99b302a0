"""matplotlib for the reports, imported lazily with the file-only Agg backend: figures as PNG
bytes, legends outside the axes, plain log ticks, one colour per series."""
from __future__ import annotations

import io
import math
from dataclasses import dataclass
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
        low, high = sorted(ax.get_ylim())
        if low > 0 and high / low < 10:  # under a decade: every minor tick, or none would show
            return f"{value:.3g}"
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


def with_notes(ax, title: str, notes: list) -> None:
    """The axes' title with a line under it for each absent comparison, so that what a plot
    lacks is said on the plot itself."""
    import textwrap

    lines = [title] + [textwrap.fill(note, 70) for note in notes if note]
    ax.set_title("\n".join(lines), fontsize="medium" if not notes else "small")


def error_fraction(error: float, bound: float) -> float:
    """A max error as a fraction of its declared bound; NaN without a positive bound."""
    if not (math.isfinite(error) and math.isfinite(bound)) or bound <= 0:
        return math.nan
    return error / bound


@dataclass(frozen=True)
class HeadlineBar:
    """One kernel on one device (the series) in the headline figure."""

    kernel: str
    series: str
    of_copy: float  # throughput over the copy kernel of the same layout and run
    of_bound: float  # max error over the declared bound (error_fraction)
    layout: str = ""  # the layout of_copy was measured in


HEADLINE_COPY = "throughput / copy kernel of its best layout"
HEADLINE_ERROR = "max error / declared bound"


def headline_figure(bars: list, title: str, copy_label: str = HEADLINE_COPY):
    """The report's question in one picture: per kernel (rows) and device (one colour each),
    the best layout's throughput as a fraction of its copy ceiling (left), beside the max error
    as a fraction of its bound (right); 1 is the ceiling and the bound. Each bar carries its
    value (and layout), so a zero error still shows."""
    plt = pyplot()
    kernels = list(dict.fromkeys(bar.kernel for bar in bars))
    series = list(dict.fromkeys(bar.series for bar in bars))
    height = 0.8 / max(1, len(series))
    fig, axes = plt.subplots(
        1,
        2,
        figsize=(11.0, 1.6 + len(kernels) * (0.35 if len(series) == 1 else 0.2 * len(series))),
        sharey=True,
        squeeze=False,
    )
    for ax, field, label in (
        (axes[0][0], "of_copy", copy_label),
        (axes[0][1], "of_bound", HEADLINE_ERROR),
    ):
        top = 1.0
        for j, name in enumerate(series):
            mine = [b for b in bars if b.series == name and math.isfinite(getattr(b, field))]
            ys = [kernels.index(b.kernel) + (j - (len(series) - 1) / 2) * height for b in mine]
            values = [getattr(b, field) for b in mine]
            ax.barh(
                ys,
                values,
                height,
                label=name,
                color=series_colour(name, j) if len(series) > 1 else "tab:blue",
            )
            for y, value, bar in zip(ys, values, mine):
                text = (f"{value:.2f}" if value >= 0.01 or value == 0 else f"{value:.1g}") + (
                    f" {bar.layout}" if field == "of_copy" and bar.layout else ""
                )
                ax.text(value, y, " " + text, va="center", fontsize="x-small")
            top = max([top] + values)
        ax.axvline(1.0, color="red" if field == "of_bound" else "black", linewidth=1.2)
        ax.set_xlim(0, top * 1.25)
        ax.set_xlabel(label + (" (1 = the copy)" if field == "of_copy" else " (1 = the bound)"))
        ax.grid(True, axis="x", alpha=0.3)
    axes[0][0].set_yticks(range(len(kernels)))
    axes[0][0].set_yticklabels(kernels)
    axes[0][0].set_ylim(len(kernels) - 0.5, -0.5)
    fig.suptitle(title)
    fig.tight_layout()
    if len(series) > 1:  # below both sides: every device has a bar on the left
        fig.legend(
            *axes[0][0].get_legend_handles_labels(),
            loc="upper center",
            bbox_to_anchor=(0.5, 0.0),
            ncol=min(len(series), 5),
            fontsize="small",
        )
    return fig
