"""rotbench-tools catalogue-report's Means section, run as a subprocess on the committed claims of
one device with a synthetic "means" section (fixtures.means, in the means spec's format) and the
kernel table with the reductions: a row per set, each bound as derived or not, a row per build and
count, and the default-build paragraph held to the fastest build of the rows, found here."""
from __future__ import annotations

import json
import os
import re
import tempfile
import unittest

import fixtures as fx
from test_report import md_tables
from test_report_pictures import picture_faults

from rotbench_tools import catalogue_report, plots

CLAIMS = os.path.join(fx.REPO, "results", "catalogue", "Mesa-26.2.6", "claims.json")
KERNELS = os.path.join(fx.REPO, "results", "inputs", "kernels.json")
PNG_MAGIC = b"\x89PNG\r\n\x1a\n"
HEADING = "## Means"
NAMES = {"chordal": "chordal", "karcher": "Karcher"}
#: Rotations per second: the chordal default is not the fastest build, the Karcher one is.
RATES = {
    "chordal_sum": 0.8e8,
    "chordal_sum_shared": 1.6e8,
    "chordal_sum_per_subgroup": 1.0e8,
    "chordal_sum_f64": 0.6e8,
    "karcher_step": 0.7e8,
    "karcher_step_shared": 0.5e8,
    "karcher_step_per_subgroup": 0.9e8,
}
#: The fixture's default builds (fixtures.REDUCTIONS).
CHORDAL, KARCHER = "chordal_sum_per_subgroup", "karcher_step_per_subgroup"
SKIPPED = ("karcher_step_f64",)


def write_inputs(folder: str, means: dict | None, kernels_form: str = "list") -> str:
    """DIR/claims.json (with `means` and a quat_julia picture) and a kernel table; its path."""
    os.makedirs(folder, exist_ok=True)
    with open(CLAIMS, encoding="utf-8") as f:
        claims = json.load(f)
    # The committed claims' own means and quaternion picture give way to the fixture's.
    claims.pop("means", None)
    if means is not None:
        claims["means"] = means
    claims["fractals"] = [f for f in claims["fractals"] if f["kernel"] != "quat_julia"]
    julia = next(f for f in claims["fractals"] if f["kernel"] == "julia")
    claims["fractals"].append(dict(julia, kernel="quat_julia", png="quat_julia.png"))
    fx.write(os.path.join(folder, "claims.json"), claims)
    with open(KERNELS, encoding="utf-8") as f:
        kernels = [k for k in json.load(f) if k.get("table") != "reductions"]
    table = (
        kernels + fx.reductions()
        if kernels_form == "list"
        else {"kernels": kernels, "reductions": fx.reductions()}
    )
    return fx.write(os.path.join(folder, "kernels.json"), table)


def numbers(cell: str) -> list:
    return [
        float(x) for x in re.findall(r"\d[\d,]*(?:\.\d+)?(?:e[-+]?\d+)?", cell.replace(",", ""))
    ]


def close(cell: str, value: float, digits: int = 3) -> bool:
    """Whether a cell printed with `digits` significant digits shows value."""
    return float(f"{value:.{digits}g}") == numbers(cell)[0]


class MeansSection(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.TemporaryDirectory()
        cls.folder = os.path.join(cls.tmp.name, "claims")
        cls.means = fx.means(seed=7, rates=RATES, skipped=SKIPPED)
        kernels = write_inputs(cls.folder, cls.means)
        cls.result = fx.run_tool("catalogue-report", cls.folder, "--kernels", kernels)
        with open(os.path.join(cls.folder, "CATALOGUE.md"), encoding="utf-8") as f:
            cls.text = f.read()
        cls.sets_table, cls.rate_table = md_tables(cls.text, HEADING)[:2]
        cls.section = cls.text.split(HEADING + "\n", 1)[1].split("\n## ", 1)[0]

    @classmethod
    def tearDownClass(cls):
        cls.tmp.cleanup()

    def test_succeeds_quietly(self):
        self.assertEqual(self.result.returncode, 0, self.result.stderr)
        self.assertEqual(self.result.stderr, "")

    def test_a_row_per_set_in_the_order_of_spread(self):
        sets = sorted(
            self.means["sets"], key=lambda s: (s["spread_deg"], s["antipodal"], s["weighted"])
        )
        self.assertEqual(len(self.sets_table), len(sets))
        for row, s in zip(self.sets_table, sets):
            self.assertEqual(float(row["spread (deg)"]), s["spread_deg"])
            self.assertEqual(row["weighted"], "yes" if s["weighted"] else "no")
            self.assertEqual(row["antipodal"], "yes" if s["antipodal"] else "no")
            self.assertTrue(close(row["chordal error (rad)"], s["chordal"]["error_rad"]), row)
            self.assertTrue(close(row["Karcher error (rad)"], s["karcher"]["error_rad"]), row)
            self.assertTrue(
                close(row["chordal to Karcher, float64 (rad)"], s["chordal_to_karcher_rad"]), row
            )
            self.assertTrue(
                close(row["chordal to Karcher, device (rad)"], s["device_chordal_to_karcher_rad"])
            )
            self.assertTrue(close(row["naive average's error (rad)"], s["naive_error_rad"]), row)

    def test_the_chordal_bound_is_derived_the_karcher_one_is_not(self):
        for row, s in zip(self.sets_table, sorted(self.means["sets"], key=self.order)):
            self.assertIn("not derived", row["Karcher bound"])
            bound = s["chordal"]["error_bound_rad"]
            if bound is None:  # Infinity in the C++: the eigengap is too small
                self.assertIn("none", row["chordal bound (rad)"])
            else:
                self.assertTrue(close(row["chordal bound (rad)"], bound), row)
            over = bound is not None and s["chordal"]["error_rad"] > bound
            self.assertEqual("(over bound)" in row["chordal error (rad)"], over, row)
        self.assertTrue(any("(over bound)" in r["chordal error (rad)"] for r in self.sets_table))

    @staticmethod
    def order(s):
        return (s["spread_deg"], s["antipodal"], s["weighted"])

    def test_iterations_device_and_float64_and_convergence(self):
        for row, s in zip(self.sets_table, sorted(self.means["sets"], key=self.order)):
            k = s["karcher"]
            cell = row["Karcher iterations (device / float64)"]
            self.assertTrue(cell.startswith(f"{k['iterations']} / {k['oracle_iterations']}"), cell)
            self.assertEqual("not converged" in cell, not k["converged"], cell)

    def test_a_throughput_row_per_build_and_count_and_the_skipped_builds(self):
        rows = self.means["throughput"]["rows"]
        shown = {
            (r["build"].strip("`"), int(numbers(r["rotations"])[0])): r for r in self.rate_table
        }
        self.assertEqual(set(shown), {(r["kernel"], r["rotations"]) for r in rows})
        for r in rows:
            cell = shown[(r["kernel"], r["rotations"])]
            median, low, high = numbers(cell["seconds: median (min-max)"])
            for shown_value, value in ((median, "seconds_median"), (low, "seconds_min")):
                self.assertEqual(shown_value, float(f"{r[value]:.3g}"))
            self.assertEqual(high, float(f"{r['seconds_max']:.3g}"))
            self.assertAlmostEqual(
                numbers(cell["M rotations/s"])[0], r["rotations_per_second"] * 1e-6, delta=0.05
            )
            self.assertAlmostEqual(
                numbers(cell["% of copy"])[0], r["fraction_of_copy"] * 100, delta=0.5
            )
            self.assertTrue(close(cell["error (rad)"], r["error_rad"]))
            self.assertEqual(
                (cell["workgroup sum"], cell["accumulator"]), (r["workgroup_sum"], r["accumulator"])
            )
        for s in self.means["throughput"]["skipped"]:
            self.assertIn(f"Skipped `{s['kernel']}`: {s['reason']}.", self.section)
            self.assertNotIn(s["kernel"], shown)

    def fastest(self, mean):
        """The fastest build of a mean at the largest count its builds ran at, and the rows."""
        rows = [r for r in self.means["throughput"]["rows"] if r["mean"] == mean]
        top = max(r["rotations"] for r in rows)
        at = {r["kernel"]: r for r in rows if r["rotations"] == top}
        return max(at, key=lambda k: at[k]["rotations_per_second"]), at, top

    def test_the_default_sentence_names_the_fastest_build_of_the_rows(self):
        branches = set()
        for mean, default in (("chordal", CHORDAL), ("karcher", KARCHER)):
            fastest, at, top = self.fastest(mean)
            found = re.search(
                rf"The default {NAMES[mean]} build, `(\w+)` \([^)]*\), is (not )?the fastest "
                rf"at ([\d,]+) \(2\^\d+\) rotations: (.*?)\.(?=\s|$)",
                self.section,
            )
            self.assertIsNotNone(found, mean)
            self.assertEqual(found.group(1), default)
            self.assertEqual(int(found.group(3).replace(",", "")), top)
            self.assertEqual(found.group(2) is None, fastest == default, found.group(0))
            branches.add(fastest == default)
            ratio = re.search(r"([\d.]+)x the", found.group(4)).group(1)
            if fastest == default:
                second = max(
                    (k for k in at if k != default), key=lambda k: at[k]["rotations_per_second"]
                )
                self.assertIn(f"the next, `{second}`", found.group(4))
                want = at[default]["rotations_per_second"] / at[second]["rotations_per_second"]
            else:
                self.assertIn(f"`{fastest}`", found.group(4))
                want = at[fastest]["rotations_per_second"] / at[default]["rotations_per_second"]
            self.assertEqual(ratio, f"{want:.2f}")
        self.assertEqual(branches, {True, False})  # the fixture shows both sentences

    def test_what_the_f64_accumulator_costs_and_buys(self):
        _, at, top = self.fastest("chordal")
        cost = at["chordal_sum_f64"]["seconds_median"] / at[CHORDAL]["seconds_median"]
        self.assertIn(
            f"The f64 accumulator (`chordal_sum_f64`) takes {cost:.2f}x the time of "
            f"`{CHORDAL}` at {top:,} (2^{top.bit_length() - 1}) rotations and buys an error of "
            f"{at['chordal_sum_f64']['error_rad']:.3g} rad in place of "
            f"{at[CHORDAL]['error_rad']:.3g}",
            self.section,
        )
        self.assertIn("The f64 accumulator (`karcher_step_f64`) was skipped: ", self.section)

    def test_the_claim_in_numbers(self):
        plain = sorted(
            (s for s in self.means["sets"] if not (s["weighted"] or s["antipodal"])),
            key=lambda s: s["spread_deg"],
        )
        device = max(
            max(s["chordal"]["error_rad"], s["karcher"]["error_rad"]) for s in self.means["sets"]
        )
        first = min(s["spread_deg"] for s in plain if s["chordal_to_karcher_rad"] > device)
        self.assertIn(f"{plain[0]['chordal_to_karcher_rad']:.3g} rad apart", self.section)
        self.assertIn(f"From {first:g} degrees up", self.section)
        antipodal = max(s["naive_error_rad"] for s in self.means["sets"] if s["antipodal"])
        self.assertIn(f"{antipodal:.3g} rad on the antipodal sets", self.section)

    def test_means_png_is_written_and_linked_and_quat_julia_is_listed(self):
        with open(os.path.join(self.folder, "means.png"), "rb") as f:
            self.assertEqual(f.read(8), PNG_MAGIC)
        self.assertIn("![means](means.png)", self.section)
        self.assertIn("![quat_julia](quat_julia.png)", self.text)
        self.assertIn("`quat_julia`: 1280x800, at most 256 iterations of q <- q^2 + c", self.text)
        self.assertIn("iterations of z <- z^2 + c", self.text)  # the complex ones keep theirs
        self.assertEqual([f for f in os.listdir(self.folder) if f.endswith(".tmp")], [])

    def test_the_figure_shows_every_series_it_names_on_a_log_axis(self):
        claims = {"means": self.means, "device": {"driver_info": "Mesa 26.2.6"}}
        fig = catalogue_report.means_figure(claims)
        try:
            self.assertEqual(picture_faults(fig), [])
            ax = fig.axes[0]
            self.assertEqual(ax.get_yscale(), "log")
            labels = [t.get_text() for t in ax.get_legend().get_texts()]
            self.assertEqual(len(labels), 6)  # two measures x three kinds of set
            for line in ax.get_lines():
                self.assertEqual(len(line.get_xdata()), 5)  # the five spreads
        finally:
            plots.pyplot().close(fig)


class MeansInputs(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.TemporaryDirectory()
        self.addCleanup(self.tmp.cleanup)
        self.folder = os.path.join(self.tmp.name, "claims")

    def render(self, means, *extra, kernels_form="list"):
        kernels = write_inputs(self.folder, means, kernels_form)
        result = fx.run_tool("catalogue-report", self.folder, *extra, "--kernels", kernels)
        text = ""
        if result.returncode == 0:
            with open(os.path.join(self.folder, "CATALOGUE.md"), encoding="utf-8") as f:
                text = f.read()
        return result, text

    def test_claims_of_before_the_means_have_no_means_section(self):
        result, text = self.render(None)
        self.assertEqual(result.returncode, 0, result.stderr)
        self.assertNotIn(HEADING, text)
        self.assertFalse(os.path.exists(os.path.join(self.folder, "means.png")))

    def test_the_default_is_the_fastest_when_the_rows_say_so(self):
        rates = dict(RATES, chordal_sum_per_subgroup=2.0e8)
        result, text = self.render(fx.means(seed=2, rates=rates), kernels_form="object")
        self.assertEqual(result.returncode, 0, result.stderr)
        self.assertIn(
            f"The default chordal build, `{CHORDAL}` (per_subgroup sum, f32 accumulator), is the "
            "fastest at 65,536 (2^16) rotations",
            text,
        )

    def test_a_lead_within_the_repetitions_spread_is_said_to_be(self):
        means = fx.means(seed=5, rates=dict(RATES, chordal_sum_shared=1.01e8))
        result, text = self.render(means)
        self.assertEqual(result.returncode, 0, result.stderr)
        at = {
            r["kernel"]: r
            for r in means["throughput"]["rows"]
            if r["rotations"] == max(means["throughput"]["rotations"])
        }
        clear = at["chordal_sum_shared"]["seconds_max"] < at[CHORDAL]["seconds_min"]
        sentence = re.search(
            r"The default chordal build, .*?(?:the other's fastest|of the repetitions)\.", text
        )[0]
        self.assertIn("is not the fastest", sentence)
        self.assertEqual("within the spread of the repetitions" in sentence, not clear, sentence)

    def test_without_a_kernel_table_the_default_is_the_build_the_sets_ran(self):
        write_inputs(self.folder, fx.means(seed=4, rates=RATES))
        result = fx.run_tool("catalogue-report", self.folder)
        self.assertEqual(result.returncode, 0, result.stderr)
        with open(os.path.join(self.folder, "CATALOGUE.md"), encoding="utf-8") as f:
            text = f.read()
        self.assertIn(f"The default chordal build, `{CHORDAL}` (per_subgroup sum", text)
        self.assertIn("is not the fastest", text)

    def test_a_means_section_without_sets_is_refused_in_one_line(self):
        write_inputs(self.folder, {"rotations": 4096, "sets": 3})
        result = fx.run_tool("catalogue-report", self.folder)
        fx.assert_bad_input(self, result, os.path.join(self.folder, "claims.json"))


if __name__ == "__main__":
    unittest.main()
