"""bench/compare.py, run as CI runs it: a subprocess, real exit codes, real stderr."""
from __future__ import annotations

import copy
import json
import os
import re
import tempfile
import unittest

import fixtures as fx

ALL_FAMILIES = ("gpu", "cpu_simd", "cpu_glm", "cpu_copy")


def table(stdout: str) -> dict:
    """run_name -> {'change': float or None, 'verdict': str} parsed from the printed table."""
    rows = {}
    lines = stdout.splitlines()
    start = next(i for i, line in enumerate(lines) if line.startswith("benchmark "))
    for line in lines[start + 2:]:
        if line.startswith("legend:"):
            break
        cells = re.split(r"\s{2,}", line.strip())
        change = None if cells[3] == "-" else float(cells[3])
        rows[cells[0]] = {"change": change, "verdict": cells[5]}
    return rows


class CompareCase(unittest.TestCase):
    """Writes fixture documents into a temp folder and runs compare.py on them."""

    def setUp(self):
        self.tmp = tempfile.TemporaryDirectory()
        self.addCleanup(self.tmp.cleanup)

    def path(self, name):
        return os.path.join(self.tmp.name, name)

    def compare(self, base_doc, new_doc, *args):
        base = fx.write(self.path("base.json"), base_doc)
        new = fx.write(self.path("new.json"), new_doc)
        return fx.run_script("compare.py", base, new, *args)

    def assert_gate(self, result, status, slower=(), accuracy=()):
        """Exit status and exactly the expected regressions; every other row is benign."""
        self.assertEqual(result.returncode, status, result.stdout + result.stderr)
        self.assertEqual(result.stderr, "")
        rows = table(result.stdout)
        for name, row in rows.items():
            verdicts = set(row["verdict"].split("+"))
            self.assertEqual("SLOWER" in verdicts, name in slower, f"{name}: {row}")
            self.assertEqual("ACCURACY" in verdicts, name in accuracy, f"{name}: {row}")
            if name not in slower and name not in accuracy:
                self.assertIn(row["verdict"], ("ok", "ceiling", "faster"), name)
        regressions = len(set(slower) | set(accuracy))
        self.assertRegex(result.stdout.splitlines()[-1],
                         rf"^compare: {len(rows)} benchmarks, {regressions} regressions?\b")
        return rows


def run_name(family, kernel, layout="soa", points=1 << 20):
    return fx.Spec(family, kernel, layout, points).run_name


class SameDistribution(CompareCase):
    def test_identical_files_pass(self):
        doc, _ = fx.build(fx.suite(families=ALL_FAMILIES), seed=7)
        self.assert_gate(self.compare(doc, doc), 0)

    def test_fresh_noise_of_the_same_level_passes(self):
        specs = fx.suite(families=ALL_FAMILIES, layouts=("padded", "soa"))
        for base_seed, new_seed in ((1, 2), (3, 4), (5, 6)):
            with self.subTest(seeds=(base_seed, new_seed)):
                base, _ = fx.build(specs, reps=5, noise=0.01, seed=base_seed)
                new, _ = fx.build(specs, reps=5, noise=0.01, seed=new_seed)
                self.assert_gate(self.compare(base, new), 0)

    def test_ceiling_with_fewer_repetitions_falls_back_to_its_median(self):
        specs = fx.suite()
        base, _ = fx.build(specs, seed=1)
        new, _ = fx.build(specs, seed=2, slow={"gpu/mat3": 0.5})
        copy_name = run_name("gpu", "copy")
        new["benchmarks"] = [e for e in new["benchmarks"] if not (
            e["run_name"] == copy_name and e.get("repetition_index", 0) >= 3)]
        self.assert_gate(self.compare(base, new), 1, slower={run_name("gpu", "mat3")})

    def test_uniform_slowdown_including_ceiling_is_not_a_regression(self):
        specs = fx.suite(families=ALL_FAMILIES)
        base, _ = fx.build(specs, seed=1)
        new, _ = fx.build(specs, seed=2, scale=0.5)
        rows = self.assert_gate(self.compare(base, new), 0)
        ceilings = [r for r in rows.values() if r["verdict"] == "ceiling"]
        self.assertTrue(ceilings)
        for row in ceilings:  # the raw drop is visible, it just does not gate
            self.assertLess(row["change"], -40.0)


class Machines(CompareCase):
    """A fraction of ceiling is the same on one machine only; --same-device says so."""

    def other_driver(self, doc):
        other = copy.deepcopy(doc)
        other["context"]["rotbench_driver_info"] = "Mesa 22.3.6 (LLVM 15.0.6)"
        return other

    def test_faster_copy_on_another_machine_reads_as_every_kernel_slower(self):
        # The CI machine of 2026-12-15: its copy ran 1.6x faster, the rotations hardly
        # faster, so every stored fraction "dropped"; why the gate measures both builds here.
        specs = fx.suite()
        base, _ = fx.build(specs, reps=10, noise=0.01, seed=1)
        new, _ = fx.build(specs, reps=10, noise=0.01, seed=2, slow={"gpu/copy": 1.6})
        self.assert_gate(self.compare(base, new), 1,
                         slower={run_name("gpu", "mat3"), run_name("gpu", "quat_fast")})

    def test_another_driver_is_a_note(self):
        doc, _ = fx.build(fx.suite(), seed=1)
        result = self.compare(doc, self.other_driver(doc))
        self.assertEqual(result.returncode, 0, result.stdout + result.stderr)
        self.assertIn("note: baseline ran on llvmpipe (LLVM 15.0.6, 256 bits) / Mesa 25.0.7 "
                      "(LLVM 15.0.6), new on llvmpipe (LLVM 15.0.6, 256 bits) / Mesa 22.3.6",
                      result.stdout)

    def test_same_device_refuses_another_driver(self):
        doc, _ = fx.build(fx.suite(), seed=1)
        result = self.compare(doc, self.other_driver(doc), "--same-device")
        fx.assert_bad_input(self, result, self.path("new.json"))
        self.assertIn("Mesa 22.3.6", result.stderr)
        self.assert_gate(self.compare(doc, doc, "--same-device"), 0)


class StorageFormats(CompareCase):
    """A float16 run moves half the bytes under the same case names: never judged against a
    float32 one."""

    def with_storage(self, doc, storage):
        other = copy.deepcopy(doc)
        other["context"]["rotbench_variant"] = f"workgroup_size=layout-default storage={storage}"
        return other

    def test_float16_against_float32_is_bad_input(self):
        doc, _ = fx.build(fx.suite(), seed=1)
        result = self.compare(doc, self.with_storage(doc, "float16"))
        fx.assert_bad_input(self, result, self.path("new.json"))
        self.assertIn("stores points as float16", result.stderr)

    def test_a_run_without_storage_field_is_float32(self):
        doc, _ = fx.build(fx.suite(), seed=1)
        self.assert_gate(self.compare(doc, self.with_storage(doc, "float32")), 0)


class Slowdowns(CompareCase):
    def test_kernel_twice_as_slow_is_slower(self):
        specs = fx.suite(families=ALL_FAMILIES)
        base, _ = fx.build(specs, seed=1)
        new, _ = fx.build(specs, seed=2, slow={"gpu/mat3": 0.5})
        rows = self.assert_gate(self.compare(base, new), 1, slower={run_name("gpu", "mat3")})
        self.assertLess(rows[run_name("gpu", "mat3")]["change"], -40.0)

    def test_ten_percent_slower_with_three_percent_noise_and_ten_repetitions(self):
        specs = fx.suite(families=("gpu", "cpu_simd"))
        base, _ = fx.build(specs, reps=10, noise=0.03, seed=11)
        new, _ = fx.build(specs, reps=10, noise=0.03, seed=12, slow={"gpu/quat_fast": 0.9})
        self.assert_gate(self.compare(base, new), 1, slower={run_name("gpu", "quat_fast")})

    def test_improvement_is_reported_but_passes(self):
        specs = fx.suite()
        base, _ = fx.build(specs, seed=1)
        new, _ = fx.build(specs, seed=2, slow={"gpu/complex": 1.5})
        rows = self.assert_gate(self.compare(base, new), 0)
        self.assertEqual(rows[run_name("gpu", "complex")]["verdict"], "faster")

    def test_families_filter_ignores_other_families(self):
        specs = fx.suite(families=("gpu", "cpu_simd"))
        base, _ = fx.build(specs, seed=1)
        new, _ = fx.build(specs, seed=2, slow={"cpu_simd/mat3": 0.5})
        self.assert_gate(self.compare(base, new), 1, slower={run_name("cpu_simd", "mat3")})
        rows = self.assert_gate(self.compare(base, new, "--families", "gpu"), 0)
        self.assertTrue(rows)
        self.assertTrue(all(name.startswith("gpu/") for name in rows))

    def test_too_few_repetitions_is_flagged(self):
        specs = fx.suite()
        base, _ = fx.build(specs, reps=3, seed=1)
        new, _ = fx.build(specs, reps=3, seed=2, slow={"gpu/mat3": 0.5})
        result = self.compare(base, new)
        self.assertEqual(result.returncode, 0)  # the test cannot reach alpha with 3 vs 3
        self.assertIn("cannot reach p < 0.05", result.stdout)
        self.assertEqual(table(result.stdout)[run_name("gpu", "mat3")]["verdict"], "noisy")


class Accuracy(CompareCase):
    def test_any_increase_of_max_err_is_accuracy(self):
        specs = fx.suite()
        target = next(s for s in specs if s.kernel == "complex")
        worse = fx.modify(specs, "complex", max_err=target.max_err * 1.01)
        self.assertLess(target.max_err * 1.01, target.bound)  # still within the bound
        base, _ = fx.build(specs, seed=1)
        new, _ = fx.build(worse, seed=1)
        self.assert_gate(self.compare(base, new), 1, accuracy={run_name("gpu", "complex")})

    def test_decrease_of_max_err_passes(self):
        specs = fx.suite()
        target = next(s for s in specs if s.kernel == "mat3")
        base, _ = fx.build(specs, seed=1)
        new, _ = fx.build(fx.modify(specs, "mat3", max_err=target.max_err / 2), seed=1)
        self.assert_gate(self.compare(base, new), 0)

    def test_error_above_bound_is_accuracy_even_if_unchanged(self):
        specs = fx.suite()
        target = next(s for s in specs if s.kernel == "quat_fast")
        over = fx.modify(specs, "quat_fast", max_err=target.bound * 1.5)
        base, _ = fx.build(over, seed=1)
        new, _ = fx.build(over, seed=2)
        self.assert_gate(self.compare(base, new), 1, accuracy={run_name("gpu", "quat_fast")})

    def test_failed_benchmark_in_new_is_a_regression(self):
        specs = fx.suite()
        base, _ = fx.build(specs, seed=1)
        new, _ = fx.build(specs, seed=2)
        name = run_name("gpu", "mat3")
        result = self.compare(base, fx.fail(new, name, "VK_ERROR_DEVICE_LOST"))
        self.assertEqual(result.returncode, 1, result.stdout + result.stderr)
        self.assertEqual(table(result.stdout)[name]["verdict"], "ERROR")


class BadInput(CompareCase):
    """Every malformed input: exit 2, one stderr line naming the file, no traceback."""

    def good(self, **kwargs):
        return fx.build(fx.suite(), seed=1, **kwargs)[0]

    def write_text(self, name, text):
        with open(self.path(name), "w", encoding="utf-8") as handle:
            handle.write(text)
        return self.path(name)

    def bad_documents(self):
        """name -> text of NEW.json; each is wrong in exactly one way."""
        good = self.good()
        text = json.dumps(good, indent=2)
        no_run_name = copy.deepcopy(good)
        del no_run_name["benchmarks"][3]["run_name"]
        no_counter = copy.deepcopy(good)
        del no_counter["benchmarks"][0]["bytes_per_second"]
        other_points = fx.build(fx.suite(points=(1 << 12,)), seed=1)[0]
        copy_name = run_name("gpu", "copy")
        no_ceiling = dict(good, benchmarks=[e for e in good["benchmarks"]
                                            if e["run_name"] != copy_name])
        return {
            "empty": "",
            "whitespace": " \n",
            "truncated": text[: len(text) // 2],
            "not-json": "rotbench: device lost\n",
            "top-level-list": "[]",
            "no-benchmarks": json.dumps({"context": {}}),
            "benchmarks-not-list": json.dumps({"context": {}, "benchmarks": {}}),
            "no-run-name": json.dumps(no_run_name),
            "no-counters": json.dumps(no_counter),
            "no-common-benchmarks": json.dumps(other_points),
            "missing-ceiling": json.dumps(no_ceiling),
            "bad-name": json.dumps(dict(good, benchmarks=[
                dict(good["benchmarks"][0], run_name="BM_Foo", name="BM_Foo")])),
        }

    def test_each_bad_new_file(self):
        base = fx.write(self.path("base.json"), self.good())
        for name, text in self.bad_documents().items():
            with self.subTest(name):
                new = self.write_text(f"{name}.json", text)
                result = fx.run_script("compare.py", base, new)
                fx.assert_bad_input(self, result, new)
                self.assertEqual(result.stdout, "")

    def test_missing_files(self):
        good = fx.write(self.path("good.json"), self.good())
        missing = self.path("does-not-exist.json")
        for args in ((missing, good), (good, missing)):
            with self.subTest(args=args):
                fx.assert_bad_input(self, fx.run_script("compare.py", *args), missing)

    def test_directory_instead_of_file(self):
        good = fx.write(self.path("good.json"), self.good())
        fx.assert_bad_input(self, fx.run_script("compare.py", self.tmp.name, good), self.tmp.name)

    def test_missing_ceiling_in_baseline(self):
        good = self.good()
        copy_name = run_name("gpu", "copy2")
        broken = dict(good, benchmarks=[e for e in good["benchmarks"]
                                        if e["run_name"] != copy_name])
        base = fx.write(self.path("base.json"), broken)
        new = fx.write(self.path("new.json"), good)
        fx.assert_bad_input(self, fx.run_script("compare.py", base, new), base)

    def test_usage_error_is_one_line(self):
        result = fx.run_script("compare.py", "only-one.json")
        self.assertEqual(result.returncode, 2)
        self.assertEqual(len(result.stderr.splitlines()), 1, result.stderr)


if __name__ == "__main__":
    unittest.main()
