"""The report's pictures, read through matplotlib's artists: every legend entry has marks inside
the axes, no series lies outside them, and each plot draws the series of the table beside it.
The runs: the committed reference run (three point counts), the same run cut to two point
counts and to one, and synthetic runs with and without the CPU references."""
from __future__ import annotations

import json
import math
import os
import re
import tempfile
import unittest

import fixtures as fx

from rotbench_tools import grouping, kernel_table, plots, report
from rotbench_tools import rotbench_json as rj

REFERENCE = os.path.join(fx.REPO, "results", "reference", "Mesa-26.2.6.json")
KERNELS = os.path.join(fx.REPO, "results", "inputs", "kernels.json")
COPIES = ("copy", "copy2")


# --------------------------------------------------------------------------- the artists


def _inside(value: float, limits: tuple, log: bool, slack: float = 1e-6) -> bool:
    low, high = sorted(limits)
    if not math.isfinite(value) or (log and value <= 0):
        return False
    if log:
        low, high, value = math.log(low), math.log(high), math.log(value)
    span = (high - low) or 1.0
    return low - slack * span <= value <= high + slack * span


def _points_inside(ax, xs, ys) -> list:
    log_x, log_y = ax.get_xscale() == "log", ax.get_yscale() == "log"
    return [
        (x, y)
        for x, y in zip(xs, ys)
        if _inside(x, ax.get_xlim(), log_x) and _inside(y, ax.get_ylim(), log_y)
    ]


def _bar_marks(ax, patch) -> list:
    """The visible extent of a bar: its far end (and its middle across), if inside the axes."""
    x, y, w, h = patch.get_x(), patch.get_y(), patch.get_width(), patch.get_height()
    if w == 0 or h == 0:
        return []
    vertical = abs(h) >= abs(w) if ax.get_yscale() != "log" else True
    if ax.get_xscale() == "log" and ax.get_yscale() != "log":
        vertical = False
    # A bar from the axis out: its far end and its centre across must be inside the axes.
    if vertical:
        return _points_inside(ax, [x + w / 2], [y + h])
    return _points_inside(ax, [x + w], [y + h / 2])


def drawn(ax) -> dict:
    """label -> list of (x, y) marks of that label's artists that a reader can see."""
    out = {}
    for line in ax.get_lines():
        label = line.get_label()
        xs, ys = line.get_xdata(), line.get_ydata()
        inside = _points_inside(ax, list(map(float, xs)), list(map(float, ys)))
        has_marker = line.get_marker() not in (None, "", "None", " ")
        has_line = line.get_linestyle() not in ("None", "", " ") and len(inside) >= 2
        out.setdefault(label, []).extend(inside if has_marker or has_line else [])
    for container in ax.containers:
        marks = [m for patch in container.patches for m in _bar_marks(ax, patch)]
        out.setdefault(container.get_label(), []).extend(marks)
    for collection in ax.collections:  # hlines: the declared bounds
        marks = []
        for path in collection.get_paths():
            vertices = path.vertices
            marks += _points_inside(ax, vertices[:, 0], vertices[:, 1])
        out.setdefault(collection.get_label(), []).extend(marks)
    for patch in ax.patches:  # axvspan: the cache edge
        if patch.get_label().startswith("_"):
            continue
        box = patch.get_extents().transformed(ax.transData.inverted())
        low, high = sorted(ax.get_xlim())
        overlap = box.x1 >= low and box.x0 <= high
        out.setdefault(patch.get_label(), []).extend([(box.x0, 0.0)] if overlap else [])
    return out


def outside(ax) -> list:
    """(label, x, y) of every data point of a line or bar that lies outside the axes."""
    out = []
    for line in ax.get_lines():
        for x, y in zip(line.get_xdata(), line.get_ydata()):
            x, y = float(x), float(y)
            if math.isfinite(x) and math.isfinite(y) and not _points_inside(ax, [x], [y]):
                out.append((line.get_label(), x, y))
    for container in ax.containers:
        for patch in container.patches:
            if patch.get_width() and patch.get_height() and not _bar_marks(ax, patch):
                out.append((container.get_label(), patch.get_x(), patch.get_height()))
    return out


def legend_labels(ax) -> list:
    legend = ax.get_legend()
    return [text.get_text() for text in legend.get_texts()] if legend else []


def tick_labels(ax) -> list:
    return [t.get_text() for t in ax.get_xticklabels()] + [
        t.get_text() for t in ax.get_yticklabels()
    ]


def bar_at(ax, label: str, tick: str) -> bool:
    """Whether the bars labelled `label` have a visible bar in the slot of the x tick `tick`."""
    names = [t.get_text() for t in ax.get_xticklabels()]
    if tick not in names:
        return False
    slot = ax.get_xticks()[names.index(tick)]
    for container in ax.containers:
        if container.get_label() != label:
            continue
        for patch in container.patches:
            middle = patch.get_x() + patch.get_width() / 2
            if abs(middle - slot) < 0.45 and _bar_marks(ax, patch):
                return True
    return False


def picture_faults(fig) -> list:
    """What a reader of the figure would miss: legend entries without a visible mark, and data
    points outside the axes."""
    faults = []
    everywhere = {}
    for ax in fig.axes:
        for label, marks in drawn(ax).items():
            everywhere.setdefault(label, []).extend(marks)
    for legend in fig.legends:  # a figure's legend names what any of its axes draws
        for text in legend.get_texts():
            if not everywhere.get(text.get_text()):
                faults.append(f"figure legend entry {text.get_text()!r} has no visible mark")
    for ax in fig.axes:
        marks = drawn(ax)
        for label in legend_labels(ax):
            if not marks.get(label):
                faults.append(f"{ax.get_title()!r}: legend entry {label!r} has no visible mark")
        for label, x, y in outside(ax):
            faults.append(f"{ax.get_title()!r}: {label!r} at ({x:g}, {y:g}) is outside the axes")
    return faults


# --------------------------------------------------------------------------- the inputs


def cut_reference(path: str, keep: tuple) -> str:
    """The committed reference run with only the point counts in `keep`."""
    with open(REFERENCE, encoding="utf-8") as handle:
        doc = json.load(handle)
    doc["benchmarks"] = [
        b for b in doc["benchmarks"] if int(b["run_name"].split("/")[3]) in set(keep)
    ]
    return fx.write(path, doc)


def synthetic(path: str, families: tuple, points: tuple) -> str:
    specs = fx.registered(
        fx.suite(
            kernels=("mat3", "quat_fast", "complex"),
            families=families,
            layouts=("padded", "packed", "soa"),
            points=points,
        )
    )
    return fx.write(path, fx.build(specs)[0])


class Rendered:
    """One run's group, its figures (name -> Figure) and the REPORT.md beside them."""

    def __init__(self, path: str, kernels: str | None):
        runs = rj.load_runs([path], journal_ok=True)
        self.group = grouping.group_runs(runs)[0]
        self.group.table = kernel_table.load(kernels)
        figures = report.report_figures(self.group)
        self.figures = {name: fig for name, fig, _ in figures}
        listed = [(name, b"", title) for name, _, title in figures]
        self.text = report.render_report(self.group, listed, None, False)
        self.counts = sorted({b.points for b, _ in self.group.entries() if b.family == "gpu"})

    def close(self):
        for fig in self.figures.values():
            plots.pyplot().close(fig)


def section(text: str, heading: str) -> str:
    """The text under a heading, to the next heading of its level or above."""
    if heading + "\n" not in text:
        return ""
    body = text.split(heading + "\n", 1)[1]
    level = len(heading) - len(heading.lstrip("#"))
    return re.split(r"\n#{2,%d} " % level, body, maxsplit=1)[0]


def table_rows(text: str) -> list:
    """The rows of the Markdown tables in `text`, each a {header: cell} dict."""
    rows, header = [], None
    for line in text.splitlines():
        if not line.startswith("|"):
            header = None
            continue
        cells = [c.strip() for c in re.split(r"(?<!\\)\|", line.strip())[1:-1]]
        if header is None:
            header = cells
        elif not set("".join(cells)) <= set("- "):
            rows.append(dict(zip(header, cells)))
    return rows


# --------------------------------------------------------------------------- the checks


class Pictures(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        plots.pyplot().rcParams["figure.max_open_warning"] = 0  # they are kept to be read
        cls.tmp = tempfile.TemporaryDirectory()
        folder = cls.tmp.name
        cls.runs = {
            "three counts": Rendered(REFERENCE, KERNELS),
            "two counts": Rendered(
                cut_reference(os.path.join(folder, "two.json"), (1 << 20, 1 << 24)), KERNELS
            ),
            "one count": Rendered(
                cut_reference(os.path.join(folder, "one.json"), (1 << 24,)), KERNELS
            ),
            "synthetic, one count": Rendered(
                synthetic(
                    os.path.join(folder, "cpu.json"),
                    ("gpu", "cpu_simd", "cpu_glm", "cpu_copy"),
                    (1 << 20,),
                ),
                None,
            ),
            "no CPU references": Rendered(
                synthetic(os.path.join(folder, "gpu.json"), ("gpu",), (1 << 20,)), None
            ),
            "no CPU references, two counts": Rendered(
                synthetic(os.path.join(folder, "gpu2.json"), ("gpu",), (1 << 16, 1 << 20)), None
            ),
        }

    @classmethod
    def tearDownClass(cls):
        for rendered in cls.runs.values():
            rendered.close()
        cls.tmp.cleanup()

    def test_every_legend_entry_is_drawn_inside_the_axes(self):
        for case, rendered in self.runs.items():
            for name, fig in rendered.figures.items():
                with self.subTest(case=case, plot=name):
                    self.assertEqual(picture_faults(fig), [])

    def test_the_checker_catches_a_line_through_one_point(self):
        """The one-point line plots the reports drew before they took their form from the data:
        a dashed ceiling through a single point has a legend entry and no visible mark."""
        fig, ax = plots.pyplot().subplots()
        ax.plot([1 << 24], [0.5], marker="o", label="mat3")
        ax.plot([1 << 24], [0.8], "k--", label="gpu copy (ceiling)")
        ax.set_xscale("log", base=2)
        ax.set_yscale("log")
        ax.legend()
        faults = picture_faults(fig)
        plots.pyplot().close(fig)
        self.assertEqual(len(faults), 1, faults)
        self.assertIn("gpu copy (ceiling)", faults[0])

    def test_one_point_count_draws_bars_and_a_sweep_draws_lines(self):
        for case, rendered in self.runs.items():
            for name, fig in rendered.figures.items():
                if not name.startswith(("throughput-", "best-variants")):
                    continue
                with self.subTest(case=case, plot=name):
                    lines = [line for ax in fig.axes for line in ax.get_lines()]
                    bars = [c for ax in fig.axes for c in ax.containers]
                    if len(rendered.counts) > 1:
                        self.assertTrue(lines)
                        self.assertFalse(bars)
                    else:
                        self.assertTrue(bars)
                        self.assertFalse(lines)

    def test_each_throughput_plot_has_the_kernels_and_ceilings_of_its_table(self):
        for case, rendered in self.runs.items():
            for layout in rendered.group.layouts():
                fig = rendered.figures[f"throughput-{layout}.png"]
                head = next(
                    line for line in rendered.text.splitlines() if line.startswith(f"### {layout},")
                )
                block = section(rendered.text, head)
                device = table_rows(block.split("CPU references")[0])
                # A declared kernel's row is marked "(declared)"; its plot names it bare.
                kernels = {row["kernel"].removesuffix(" (declared)") for row in device} - set(
                    COPIES
                )
                with self.subTest(case=case, layout=layout):
                    self.assertTrue(kernels, block)
                    shown = set()
                    for ax in fig.axes:
                        shown |= set(legend_labels(ax)) | set(tick_labels(ax))
                    self.assertLessEqual(kernels, shown)
                    legends = " ".join(label for ax in fig.axes for label in legend_labels(ax))
                    self.assertIn("ceiling", legends)
                    cpu = (
                        table_rows(block.split("CPU references", 1)[1])
                        if "CPU ref" in block
                        else []
                    )
                    if any(row["family"] == "cpu_copy" for row in cpu):
                        self.assertIn("CPU copy pass", legends)
                    else:
                        self.assertNotIn("CPU copy pass", legends)
                        self.assertIn("no CPU copy pass", " ".join(a.get_title() for a in fig.axes))

    def test_the_best_variant_plot_has_every_row_of_its_table(self):
        for case, rendered in self.runs.items():
            fig = rendered.figures["best-variants.png"]
            rows = table_rows(
                section(rendered.text, "## Best variant per kernel against the ceilings")
            )
            axes = {int(re.match(r"(\d)D", ax.get_title()).group(1)): ax for ax in fig.axes}
            for row in rows:
                ax = axes[int(row["dim"])]
                kernel, layout, cpu = row["kernel"], row["best layout"], row["best CPU reference"]
                with self.subTest(case=case, kernel=kernel):
                    if len(rendered.counts) > 1:
                        labels = legend_labels(ax)
                        self.assertTrue(
                            any(label.startswith(f"{kernel} {layout}") for label in labels)
                        )
                        if cpu != "\u2014":
                            family, cpu_layout = cpu.split(" ")
                            self.assertIn(f"{family} {kernel} {cpu_layout}", labels)
                    else:
                        tick = f"{kernel} ({layout})"
                        self.assertTrue(bar_at(ax, "gpu kernel, best layout", tick))
                        if cpu != "\u2014" and kernel not in COPIES:
                            self.assertTrue(bar_at(ax, "best CPU reference (any layout)", tick))
                        if cpu == "\u2014":
                            self.assertIn("no CPU reference", ax.get_title())

    def test_the_device_vs_cpu_plot_has_every_cpu_reference_of_the_tables(self):
        for case, rendered in self.runs.items():
            fig = rendered.figures.get("device-vs-cpu.png")
            has_cpu = "| cpu_simd |" in rendered.text or "| cpu_glm |" in rendered.text
            with self.subTest(case=case):
                self.assertEqual(fig is not None, has_cpu)
            if fig is None:
                continue
            for ax in fig.axes:
                layout, points = re.match(r"(\w+), ([\d,]+) points", ax.get_title()).groups()
                head = f"### {layout}, "
                block = next(
                    section(rendered.text, line)
                    for line in rendered.text.splitlines()
                    if line.startswith(head)
                )
                cpu = table_rows(block.split("CPU references", 1)[1]) if "CPU ref" in block else []
                if int(points.replace(",", "")) != max(rendered.counts):
                    continue  # the tables are of the largest point count
                refs = [
                    r
                    for r in cpu
                    if r["family"] in ("cpu_simd", "cpu_glm") and r["kernel"] not in COPIES
                ]
                for row in refs:
                    with self.subTest(case=case, layout=layout, kernel=row["kernel"]):
                        self.assertTrue(bar_at(ax, row["family"], row["kernel"]))
                kernels = [t.get_text() for t in ax.get_xticklabels()]
                alone = set(kernels) - {r["kernel"] for r in refs}
                with self.subTest(case=case, layout=layout, alone=sorted(alone)):
                    if alone:
                        self.assertIn("no CPU reference", ax.get_title())
                    else:
                        self.assertNotIn("no CPU reference", ax.get_title())

    def test_padded_3d_says_why_it_has_no_cpu_reference(self):
        rendered = self.runs["one count"]
        titles = [ax.get_title() for ax in rendered.figures["throughput-padded.png"].axes]
        self.assertIn("no CPU reference in padded for 3D", titles[0])
        self.assertIn("cpu_glm on packed 3D", titles[0])
        self.assertNotIn("no CPU reference", titles[1])  # 2D padded has cpu_glm

    def test_the_headline_comes_first_with_every_kernel_of_the_best_variant_table(self):
        for case, rendered in self.runs.items():
            with self.subTest(case=case):
                names = list(rendered.figures)
                self.assertEqual(names[0], "headline.png")
                text = rendered.text
                self.assertLess(text.index("## Context"), text.index("](headline.png)"))
                self.assertLess(text.index("](headline.png)"), text.index("## How to read"))
                rows = table_rows(section(text, "## Best variant per kernel against the ceilings"))
                kernels = {r["kernel"] for r in rows} - set(COPIES)
                fig = rendered.figures["headline.png"]
                self.assertEqual(len(fig.axes), 2)
                shown = {t.get_text() for t in fig.axes[0].get_yticklabels()}
                self.assertLessEqual(kernels, shown)
                for ax in fig.axes:  # the rows are shared: both sides draw every kernel
                    bars = [p for c in ax.containers for p in c.patches]
                    self.assertEqual(len(bars), len(kernels))

    def test_sections_fit_the_run(self):
        for case, rendered in self.runs.items():
            text = rendered.text
            with self.subTest(case=case):
                sweep = len(rendered.counts) > 1
                self.assertEqual("## Point-count sweep" in text, sweep)
                self.assertEqual("`--sweep`" in text, not sweep)
                cpu = "| cpu_" in text
                self.assertEqual("`--no-cpu`" in section(text, "## Not in this run"), not cpu)
                self.assertIn("`--plain`", section(text, "## Not in this run"))
                self.assertNotIn("## Against a plain shader", text)
                # Each sweep column is a point count of the run.
                if sweep:
                    rows = table_rows(section(text, "## Point-count sweep (gpu, Gpoints/s)"))
                    self.assertEqual(
                        sorted(rows[0])[: len(rendered.counts)],
                        sorted(f"{n:,}" for n in rendered.counts),
                    )


class Headline(unittest.TestCase):
    def test_one_figure_serves_every_report(self):
        bars = [
            plots.HeadlineBar("mat3", "A", 0.9, 0.5, "soa"),
            plots.HeadlineBar("mat3", "B", 0.7, 0.0, "packed"),
            plots.HeadlineBar("complex", "A", 1.1, math.nan, "soa"),
        ]
        fig = plots.headline_figure(bars, "title")
        try:
            self.assertEqual(picture_faults(fig), [])
            self.assertEqual([t.get_text() for t in fig.legends[0].get_texts()], ["A", "B"])
            self.assertEqual(
                [t.get_text() for t in fig.axes[0].get_yticklabels()], ["mat3", "complex"]
            )
            # The error of complex on A has no bound: no bar, but its value is not drawn as 0.
            errors = [p.get_width() for c in fig.axes[1].containers for p in c.patches]
            self.assertEqual(sorted(errors), [0.0, 0.5])
        finally:
            plots.pyplot().close(fig)

    def test_error_fraction(self):
        self.assertEqual(plots.error_fraction(1.0, 4.0), 0.25)
        self.assertTrue(math.isnan(plots.error_fraction(1.0, 0.0)))
        self.assertTrue(math.isnan(plots.error_fraction(math.nan, 4.0)))


if __name__ == "__main__":
    unittest.main()
