"""rotbench-tools report, run as a subprocess on synthetic runs; expected numbers come from the
fixture's generated samples, computed here independently of the script."""
from __future__ import annotations

import glob
import os
import re
import tempfile
import unittest

import numpy as np

import fixtures as fx

from rotbench_tools import grouping, markdown
from rotbench_tools import rotbench_json as rj  # pure helpers; the reports are run as CLIs

FAMILIES = ("gpu", "cpu_simd", "cpu_glm", "cpu_copy")
KERNELS = ("mat3", "quat_fast", "complex")
LAYOUTS = ("padded", "soa")
POINTS = (1 << 16, 1 << 20)
LARGEST = max(POINTS)
SLUG = "Mesa-25.0.7"  # the folder of a run on it: the device as rotbench-tools devices spells it
OLD_DRIVER = {
    "rotbench_device": "llvmpipe (LLVM 14.0.6, 256 bits)",
    "rotbench_driver_info": "Mesa 22.3.6 (LLVM 14.0.6)",
}
PNG_MAGIC = b"\x89PNG\r\n\x1a\n"


def run_specs():
    """A full run, except that scalar GLM skipped the largest point count (as it may)."""
    return [
        s
        for s in fx.suite(kernels=KERNELS, families=FAMILIES, layouts=LAYOUTS, points=POINTS)
        if not (s.family == "cpu_glm" and s.points == LARGEST)
    ]


def md_tables(text: str, heading: str) -> list:
    """The tables under a Markdown heading, each a list of {header: cell} rows."""
    section = text.split(heading + "\n", 1)[1]
    section = re.split(r"\n#{1,3} ", section, maxsplit=1)[0]
    tables, current = [], []
    for line in section.splitlines() + [""]:
        if line.startswith("|"):
            current.append(
                [c.strip().replace("\\|", "|") for c in re.split(r"(?<!\\)\|", line.strip())[1:-1]]
            )
        elif current:
            header, rows = current[0], current[2:]
            tables.append([dict(zip(header, row)) for row in rows])
            current = []
    return tables


def number(cell: str) -> float:
    return float(cell.rstrip("\u00d7"))


class ReportCase(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.TemporaryDirectory()
        self.addCleanup(self.tmp.cleanup)
        self.out = os.path.join(self.tmp.name, "results")

    def path(self, name):
        return os.path.join(self.tmp.name, name)

    def report(self, *paths, extra=()):
        return fx.run_tool("report", *paths, "--out", self.out, *extra)

    def read(self, *parts):
        with open(os.path.join(self.out, *parts), encoding="utf-8") as handle:
            return handle.read()


class SingleDriver(ReportCase):
    """One run: the report's files, tables and numbers."""

    @classmethod
    def setUpClass(cls):
        cls.cls_tmp = tempfile.TemporaryDirectory()
        cls.doc, cls.samples = fx.build(run_specs(), reps=5, noise=0.03, seed=5)
        cls.json = fx.write(os.path.join(cls.cls_tmp.name, "run.json"), cls.doc)
        cls.cls_out = os.path.join(cls.cls_tmp.name, "results")
        cls.result = fx.run_tool("report", cls.json, "--out", cls.cls_out)
        with open(os.path.join(cls.cls_out, SLUG, "REPORT.md"), encoding="utf-8") as handle:
            cls.text = handle.read()

    @classmethod
    def tearDownClass(cls):
        cls.cls_tmp.cleanup()

    def gpu_rows(self, layout="soa"):
        tables = md_tables(self.text, f"### {layout}, {markdown.points_text(LARGEST)} points")
        return {row["kernel"]: row for row in tables[0]}

    def test_succeeds_quietly(self):
        self.assertEqual(self.result.returncode, 0, self.result.stderr)
        self.assertEqual(self.result.stderr, "")

    def test_writes_report_and_readable_pngs_beside_it(self):
        folder = os.path.join(self.cls_out, SLUG)
        pngs = sorted(os.path.basename(p) for p in glob.glob(os.path.join(folder, "*.png")))
        self.assertGreaterEqual(len(pngs), 4)  # throughput per layout, device-vs-cpu, accuracy
        linked = re.findall(r"!\[[^\]]+\]\(([^)]+)\)", self.text)
        self.assertEqual(sorted(linked), pngs)
        for name in pngs:
            with open(os.path.join(folder, name), "rb") as handle:
                data = handle.read()
            self.assertTrue(data.startswith(PNG_MAGIC), name)
            self.assertGreater(len(data), 10_000, name)
        leftovers = [f for f in os.listdir(folder) if f.endswith(".tmp")]
        self.assertEqual(leftovers, [])

    def test_title_command_and_context(self):
        context = self.doc["context"]
        self.assertIn(context["rotbench_device"], self.text.splitlines()[0])
        self.assertIn(context["rotbench_driver_info"], self.text.splitlines()[0])
        self.assertIn(context["rotbench_command"], self.text)
        for key in (
            "rotbench_api_version",
            "rotbench_cpu_model",
            "rotbench_lp_num_threads",
            "rotbench_compiler",
            "rotbench_build_type",
            "rotbench_git_commit",
            "date",
        ):
            self.assertIn(f"| {context[key]} |", self.text, key)

    def test_tables_contain_every_kernel(self):
        for layout in LAYOUTS:
            rows = self.gpu_rows(layout)
            self.assertEqual(set(rows), set(KERNELS) | {"copy", "copy2"})

    def test_percent_of_device_copy_is_the_per_repetition_ratio(self):
        for kernel in KERNELS:
            spec = fx.Spec("gpu", kernel, "soa", LARGEST)
            ceiling = fx.Spec("gpu", "copy" if spec.dim == 3 else "copy2", "soa", LARGEST)
            expected = np.median(self.samples[spec.run_name] / self.samples[ceiling.run_name])
            shown = number(self.gpu_rows()[kernel]["% of device copy"])
            self.assertAlmostEqual(shown, expected * 100, delta=0.05 + 1e-9, msg=kernel)

    def test_percent_of_cpu_copy_and_speedup_vs_simd(self):
        for kernel in KERNELS:
            spec = fx.Spec("gpu", kernel, "soa", LARGEST)
            cpu_copy = fx.Spec("cpu_copy", "copy" if spec.dim == 3 else "copy2", "soa", LARGEST)
            simd = fx.Spec("cpu_simd", kernel, "soa", LARGEST)
            row = self.gpu_rows()[kernel]
            gpu = np.median(self.samples[spec.run_name])
            self.assertAlmostEqual(
                number(row["% of CPU copy pass"]),
                gpu / np.median(self.samples[cpu_copy.run_name]) * 100,
                delta=0.05 + 1e-9,
            )
            self.assertAlmostEqual(
                number(row["\u00d7 cpu_simd"]),
                gpu / np.median(self.samples[simd.run_name]),
                delta=0.005 + 1e-9,
            )

    def test_missing_counterpart_is_an_em_dash(self):
        for row in self.gpu_rows().values():
            self.assertEqual(row["\u00d7 cpu_glm"], "\u2014")  # no cpu_glm at LARGEST

    def test_sweep_table_has_every_point_count(self):
        for layout in LAYOUTS:
            rows = {row["kernel"]: row for row in md_tables(self.text, f"### {layout}")[0]}
            for kernel in KERNELS:
                for points in POINTS:
                    spec = fx.Spec("gpu", kernel, layout, points)
                    bpp = fx.BYTES_PER_POINT[(layout, spec.dim)]
                    expected = np.median(self.samples[spec.run_name] / bpp) / 1e9
                    shown = float(rows[kernel][f"{points:,}"])
                    self.assertAlmostEqual(shown, expected, delta=expected * 5e-4)

    def test_errors_and_bounds_come_from_the_counters(self):
        specs = {(s.family, s.kernel, s.layout, s.points): s for s in run_specs()}
        for kernel, row in self.gpu_rows().items():
            spec = specs[("gpu", kernel, "soa", LARGEST)]
            self.assertAlmostEqual(
                number(row["max err (eps\u00b7|v|)"]),
                spec.max_err,
                delta=abs(spec.max_err) * 0.01 + 1e-12,
            )
            self.assertAlmostEqual(
                number(row["bound"]), spec.bound, delta=abs(spec.bound) * 0.01 + 1e-12
            )

    def median_pps(self, spec) -> float:
        return float(
            np.median(self.samples[spec.run_name] / fx.BYTES_PER_POINT[(spec.layout, spec.dim)])
        )

    def test_best_variant_is_the_fastest_layout_against_the_fastest_cpu_reference(self):
        rows = {
            row["kernel"]: row
            for row in md_tables(self.text, "## Best variant per kernel against the ceilings")[0]
        }
        specs = run_specs()
        for kernel in KERNELS:
            gpu = [s for s in specs if (s.family, s.kernel, s.points) == ("gpu", kernel, LARGEST)]
            best = max(gpu, key=self.median_pps)
            cpu = [
                s
                for s in specs
                if s.family in ("cpu_simd", "cpu_glm")
                and s.kernel == kernel
                and s.points == LARGEST
            ]
            best_cpu = max(cpu, key=self.median_pps)
            row = rows[kernel]
            self.assertEqual(row["best layout"], best.layout, kernel)
            self.assertEqual(row["best CPU reference"], f"{best_cpu.family} {best_cpu.layout}")
            self.assertAlmostEqual(
                number(row["device \u00d7 CPU"]),
                self.median_pps(best) / self.median_pps(best_cpu),
                delta=0.006,
            )

    def test_no_comparison_with_a_single_driver(self):
        self.assertFalse(os.path.exists(os.path.join(self.cls_out, "comparison")))
        self.assertNotIn("comparison/REPORT.md", self.text)


class Behaviour(ReportCase):
    def test_comparison_appears_with_two_drivers(self):
        specs = run_specs()
        new = fx.write(self.path("new.json"), fx.build(specs, seed=1)[0])
        old = fx.write(self.path("old.json"), fx.build(specs, seed=2, context=OLD_DRIVER)[0])
        result = self.report(new, old)
        self.assertEqual(result.returncode, 0, result.stderr)
        comparison = self.read("comparison", "REPORT.md")
        for slug in (SLUG, "Mesa-22.3.6"):
            self.assertIn("](../comparison/REPORT.md)", self.read(slug, "REPORT.md"))
            self.assertIn(f"](../{slug}/REPORT.md)", comparison)
        rows = md_tables(comparison, f"### soa, {markdown.points_text(LARGEST)} points")[0]
        self.assertEqual({r["kernel"] for r in rows}, set(KERNELS) | {"copy", "copy2"})
        self.assertTrue(glob.glob(os.path.join(self.out, "comparison", "*.png")))

    def test_context_names_the_version_that_made_the_run(self):
        doc = fx.build(fx.suite(), seed=1)[0]
        doc["context"]["rotbench_version"] = "0.1.0"
        run = fx.write(self.path("run.json"), doc)
        result = self.report(run)
        self.assertEqual(result.returncode, 0, result.stderr)
        self.assertIn("| rotbench version | 0.1.0 |", self.read(SLUG, "REPORT.md"))

    def test_command_option_overrides_context(self):
        run = fx.write(self.path("run.json"), fx.build(fx.suite(), seed=1)[0])
        result = self.report(run, extra=("--command", "rotbench run --only gpu"))
        self.assertEqual(result.returncode, 0, result.stderr)
        text = self.read(SLUG, "REPORT.md")
        self.assertIn("rotbench run --only gpu", text)
        self.assertNotIn(fx.DEFAULT_CONTEXT["rotbench_command"], text)

    def test_existing_report_survives_failed_generation(self):
        folder = os.path.join(self.out, SLUG)
        os.makedirs(folder)
        with open(os.path.join(folder, "REPORT.md"), "w", encoding="utf-8") as handle:
            handle.write("previous report\n")
        good = fx.write(self.path("good.json"), fx.build(fx.suite(), seed=1)[0])
        with open(good, encoding="utf-8") as handle:
            text = handle.read()
        truncated = self.path("truncated.json")
        with open(truncated, "w", encoding="utf-8") as handle:
            handle.write(text[: len(text) // 3])
        fx.assert_bad_input(self, self.report(good, truncated), truncated)
        self.assertEqual(self.read(SLUG, "REPORT.md"), "previous report\n")
        self.assertEqual(os.listdir(folder), ["REPORT.md"])  # no plots, no temp files

    def test_bad_inputs(self):
        good = fx.build(fx.suite(), seed=1)[0]
        no_ceiling = dict(
            good,
            benchmarks=[
                e for e in good["benchmarks"] if not e["run_name"].startswith("gpu/copy2/")
            ],
        )
        no_device = dict(
            good, context={k: v for k, v in good["context"].items() if k != "rotbench_device"}
        )
        cases = {
            "empty": "",
            "not-json": "<html>",
            "missing-ceiling": no_ceiling,
            "no-device": no_device,
            "wrong-schema": {"benchmarks": [{"name": "x"}]},
        }
        for name, content in cases.items():
            with self.subTest(name):
                path = self.path(f"{name}.json")
                if isinstance(content, str):
                    with open(path, "w", encoding="utf-8") as handle:
                        handle.write(content)
                else:
                    fx.write(path, content)
                fx.assert_bad_input(self, self.report(path), path)
        missing = self.path("missing.json")
        fx.assert_bad_input(self, self.report(missing), missing)
        self.assertFalse(os.path.exists(self.out))

    def test_counterparts_follow_the_registered_layouts(self):
        specs = fx.registered(
            fx.suite(kernels=KERNELS, families=FAMILIES, layouts=("padded", "packed", "soa"))
        )
        doc, samples = fx.build(specs, seed=3)
        result = self.report(fx.write(self.path("run.json"), doc))
        self.assertEqual(result.returncode, 0, result.stderr)
        text = self.read(SLUG, "REPORT.md")
        points = markdown.points_text(specs[0].points)
        packed = {r["kernel"]: r for r in md_tables(text, f"### packed, {points} points")[0]}
        soa = {r["kernel"]: r for r in md_tables(text, f"### soa, {points} points")[0]}
        for kernel in ("mat3", "quat_fast"):
            gpu, glm = (fx.Spec(f, kernel, "packed").run_name for f in ("gpu", "cpu_glm"))
            expected = np.median(samples[gpu]) / np.median(samples[glm])
            self.assertAlmostEqual(
                number(packed[kernel]["\u00d7 cpu_glm"]), expected, delta=0.005 + 1e-9
            )
            self.assertEqual(packed[kernel]["\u00d7 cpu_simd"], "\u2014")
            self.assertEqual(soa[kernel]["\u00d7 cpu_glm"], "\u2014")
            self.assertNotEqual(soa[kernel]["\u00d7 cpu_simd"], "\u2014")

    def test_plain_shader_section_is_the_ratio_of_medians_in_each_layout(self):
        specs = fx.suite(kernels=("quat_fast",), families=("gpu", "gpu_plain"), layouts=("padded",))
        doc, samples = fx.build(specs, seed=4, slow={"gpu_plain/quat_fast": 1.3})
        result = self.report(fx.write(self.path("run.json"), doc))
        self.assertEqual(result.returncode, 0, result.stderr)
        rows = md_tables(self.read(SLUG, "REPORT.md"), "## Against a plain shader")[0]
        row = next(r for r in rows if r["kernel"] == "quat_fast")
        gpu, plain = (fx.Spec(f, "quat_fast", "padded").run_name for f in ("gpu", "gpu_plain"))
        expected = np.median(samples[gpu]) / np.median(samples[plain])
        self.assertAlmostEqual(number(row["rotbench / plain"]), expected, delta=0.005 + 1e-9)
        self.assertLess(expected, 1)  # the plain shader was made faster

    def test_failed_benchmark_is_listed_not_fatal(self):
        doc = fx.build(fx.suite(), seed=1)[0]
        name = fx.Spec("gpu", "mat3").run_name
        run = fx.write(self.path("run.json"), fx.fail(doc, name, "VK_ERROR_DEVICE_LOST"))
        result = self.report(run)
        self.assertEqual(result.returncode, 0, result.stderr)
        text = self.read(SLUG, "REPORT.md")
        self.assertIn("## Failed benchmarks", text)
        self.assertIn("VK_ERROR_DEVICE_LOST", text)


class JournalReport(unittest.TestCase):
    """A report made from the journal of an unfinished run (FILE.partial): the cases it holds,
    the one a kill cut left out, and a note at the top that says so."""

    def test_a_journal_is_reported_as_partial(self):
        specs = fx.suite(kernels=("mat3", "quat_fast"), families=("gpu",), layouts=("soa",))
        doc, _ = fx.build(specs)
        with tempfile.TemporaryDirectory() as tmp:
            journal = fx.write_journal(os.path.join(tmp, "run.json.partial"), doc, cut=True)
            result = fx.run_tool("report", journal, "--out", tmp)
            self.assertEqual(result.returncode, 0, result.stderr)
            text = open(glob.glob(os.path.join(tmp, "*", "REPORT.md"))[0]).read()
        cases = len({e["run_name"] for e in doc["benchmarks"]})
        self.assertIn("**Partial results.**", text)
        self.assertIn(f"{cases - 1} of {cases + 1} cases", text)
        # The journal holds copy and mat3; quat_fast's line is the one the kill cut.
        self.assertEqual([s.kernel for s in specs], ["copy", "mat3", "quat_fast"])
        self.assertIn("| mat3 | 3 |", text)
        self.assertNotIn("| quat_fast |", text)

    def test_compare_refuses_a_journal(self):
        doc, _ = fx.build(fx.suite(kernels=("mat3",), families=("gpu",), layouts=("soa",)))
        with tempfile.TemporaryDirectory() as tmp:
            journal = fx.write_journal(os.path.join(tmp, "run.json.partial"), doc)
            good = fx.write(os.path.join(tmp, "run.json"), doc)
            result = fx.run_tool("compare", journal, good)
        fx.assert_bad_input(self, result, journal)


class Slugs(unittest.TestCase):
    def test_slug_drops_parenthesised_detail_and_odd_characters(self):
        group = grouping.Group("llvmpipe (LLVM 15.0.6, 256 bits)", "Mesa 25.0.7 (LLVM 15.0.6)")
        nvidia = grouping.Group("NVIDIA GeForce RTX 4090", "550.54.14")
        grouping.assign_slugs([group, nvidia])  # groups with no run to spell the device from
        self.assertEqual(group.slug, "llvmpipe-mesa-25.0.7")
        self.assertEqual(nvidia.slug, "nvidia-geforce-rtx-4090-550.54.14")
        for slug in (group.slug, nvidia.slug):
            self.assertRegex(slug, r"^[a-z0-9][a-z0-9.-]*$")

    def test_a_run_is_filed_under_its_device_as_rotbench_devices_spells_it(self):
        specs = fx.suite(kernels=("mat3",), families=("gpu",), layouts=("soa",))
        with tempfile.TemporaryDirectory() as tmp:
            paths = []
            for bits in (256, 512):  # one Mesa, two devices (LP_NATIVE_VECTOR_WIDTH)
                context = {"rotbench_device": f"llvmpipe (LLVM 15.0.6, {bits} bits)"}
                doc, _ = fx.build(specs, context=context)
                paths.append(fx.write(os.path.join(tmp, f"{bits}.json"), doc))
            groups = grouping.group_runs(rj.load_runs(paths))
        self.assertEqual([g.slug for g in groups], ["Mesa-25.0.7", "llvmpipe-mesa-25.0.7"])

    def test_colliding_slugs_stay_distinct(self):
        groups = [
            grouping.Group("llvmpipe (LLVM 15.0.6, 256 bits)", "Mesa 25.0.7"),
            grouping.Group("llvmpipe (LLVM 19.1.7, 256 bits)", "Mesa 25.0.7"),
            grouping.Group("../comparison", ""),
        ]
        grouping.assign_slugs(groups)
        slugs = [g.slug for g in groups]
        self.assertEqual(len(set(slugs)), 3)
        self.assertNotIn("comparison", slugs)


if __name__ == "__main__":
    unittest.main()
