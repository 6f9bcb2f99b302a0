"""rotbench-tools compare, run as CI runs it: a subprocess, real exit codes, real stderr."""
from __future__ import annotations

import copy
import json
import os
import re
import tempfile
import unittest

import fixtures as fx

ALL_FAMILIES = ("gpu", "cpu_simd", "cpu_glm", "cpu_copy")


COLUMNS = ("counts", "throughput", "fraction", "accuracy")


def table(stdout: str) -> dict:
    """run_name -> {column: verdict, column + ' text': cell, 'regression': text} from the
    printed table; a verdict is the first word of its cell."""
    rows = {}
    lines = stdout.splitlines()
    start = next(i for i, line in enumerate(lines) if line.startswith("benchmark "))
    for line in lines[start + 2 :]:
        if line.startswith("legend:"):
            break
        cells = re.split(r"\s{2,}", line.strip())
        row = {"regression": cells[-1]}
        for column, cell in zip(COLUMNS, cells[1:]):
            row[column] = cell.split()[0]
            row[column + " text"] = cell
        rows[cells[0]] = row
    return rows


def change_of(cell: str) -> float:
    """The relative change, in percent, that a throughput or fraction cell shows."""
    return float(re.search(r" ([+-][0-9.]+)% ", cell).group(1))


class CompareCase(unittest.TestCase):
    """Writes fixture documents into a temp folder and runs rotbench-tools compare on them."""

    def setUp(self):
        self.tmp = tempfile.TemporaryDirectory()
        self.addCleanup(self.tmp.cleanup)

    def path(self, name):
        return os.path.join(self.tmp.name, name)

    def compare(self, base_doc, new_doc, *args):
        base = fx.write(self.path("base.json"), base_doc)
        new = fx.write(self.path("new.json"), new_doc)
        return fx.run_tool("compare", base, new, *args)

    def assert_gate(self, result, status, slower=(), accuracy=(), raw=(), more=()):
        """Exit status and exactly the expected regressions: `slower` on the fraction, `raw`
        on throughput (names, or SUITE for the geometric-mean row), `more` on the counts."""
        self.assertEqual(result.returncode, status, result.stdout + result.stderr)
        self.assertEqual(result.stderr, "")
        rows = table(result.stdout)
        for name, row in rows.items():
            expected = {
                "fraction": "SLOWER" if name in slower else None,
                "accuracy": "ACCURACY" if name in accuracy else None,
                "throughput": "SLOWER" if name in raw else None,
                "counts": "MORE" if name in more else None,
            }
            for column, verdict in expected.items():
                got = row.get(column, "-")
                if verdict:
                    self.assertEqual(got, verdict, f"{name} {column}: {row}")
                else:
                    self.assertIn(
                        got, ("ok", "-", "faster", "same", "fewer"), f"{name} {column}: {row}"
                    )
        cases = len([name for name in rows if name != SUITE])
        regressions = len(set(slower) | set(accuracy) | set(raw) | set(more))
        self.assertRegex(
            result.stdout.splitlines()[-1],
            rf"^compare: {cases} benchmarks, {regressions} regressions?\b",
        )
        return rows


SUITE = "all cases (geometric mean)"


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
        new["benchmarks"] = [
            e
            for e in new["benchmarks"]
            if not (e["run_name"] == copy_name and e.get("repetition_index", 0) >= 3)
        ]
        self.assert_gate(
            self.compare(base, new),
            1,
            slower={run_name("gpu", "mat3")},
            raw={run_name("gpu", "mat3")},
        )

    def test_process_drift_without_a_change_passes(self):
        # Four processes a side whose throughput drifts by 15% (sigma) between processes, all
        # benchmarks of a process alike: the raw verdict judges process medians, not the 40
        # repetitions as if independent.
        specs = fx.suite(families=ALL_FAMILIES)
        for seeds in ((1, 2), (3, 4), (5, 6), (7, 8)):
            with self.subTest(seeds=seeds):
                base, _ = fx.build(specs, reps=40, processes=4, drift=0.15, seed=seeds[0])
                new, _ = fx.build(specs, reps=40, processes=4, drift=0.15, seed=seeds[1])
                self.assert_gate(self.compare(base, new), 0)


class UniformSlowdowns(CompareCase):
    """A change that slows every kernel alike, the copy ceiling with them, leaves every fraction
    of copy as it was: only raw throughput and the counts can see it."""

    def test_every_kernel_twice_as_slow_is_slower_in_throughput(self):
        specs = fx.suite(families=ALL_FAMILIES)
        base, _ = fx.build(specs, seed=1)
        new, _ = fx.build(specs, seed=2, scale=0.5)
        names = set(table(self.compare(base, base).stdout)) - {SUITE}
        rows = self.assert_gate(self.compare(base, new), 1, raw=names | {SUITE})
        for name in names:
            self.assertLess(change_of(rows[name]["throughput text"]), -40.0, name)
            if rows[name]["fraction"] != "-":  # the ceilings have no fraction
                self.assertEqual(rows[name]["fraction"], "ok", name)

    def test_twice_as_slow_over_drifting_processes(self):
        specs = fx.suite(families=("gpu",), layouts=("padded", "soa"))
        base, _ = fx.build(specs, reps=40, processes=4, drift=0.15, seed=1)
        new, _ = fx.build(specs, reps=40, processes=4, drift=0.15, seed=2, scale=0.5)
        names = set(table(self.compare(base, base).stdout)) - {SUITE}
        self.assert_gate(self.compare(base, new), 1, raw=names | {SUITE})

    def test_a_fraction_that_moves_with_its_process_is_judged_per_process(self):
        # One kernel 12% below its copy in every repetition of every new process, as a kernel's
        # fraction moved between processes of one binary in the gate's matrix: pooled, the 40
        # repetitions a side give p < 0.001; the gate judges the four process medians, which
        # separate completely (p = 0.014) but stay within its 20% threshold.
        specs = fx.suite(families=("gpu",), layouts=("padded",))
        base, _ = fx.build(specs, reps=40, processes=4, drift=0.15, seed=1)
        new, _ = fx.build(specs, reps=40, processes=4, drift=0.15, seed=2, slow={"quat_fast": 0.88})
        name = run_name("gpu", "quat_fast", "padded")
        rows = self.assert_gate(
            self.compare(base, new, "--threshold", "0.20", "--alpha", "0.02"), 0
        )
        self.assertIn("n=4/4", rows[name]["fraction text"])
        self.assertLess(change_of(rows[name]["fraction text"]), -8.0)
        twice, _ = fx.build(
            specs, reps=40, processes=4, drift=0.15, seed=2, slow={"quat_fast": 0.5}
        )
        self.assert_gate(
            self.compare(base, twice, "--threshold", "0.20", "--alpha", "0.02"),
            1,
            slower={name},
            raw={name},
        )

    def test_ten_percent_uniform_is_below_the_raw_threshold(self):
        # What the timed verdicts cannot tell from drift; the counts verdict sees it (Counts).
        specs = fx.suite(families=("gpu",))
        base, _ = fx.build(specs, reps=40, processes=4, drift=0.15, seed=1)
        new, _ = fx.build(specs, reps=40, processes=4, drift=0.15, seed=2, scale=0.9)
        self.assert_gate(self.compare(base, new), 0)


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
        self.assert_gate(
            self.compare(base, new),
            1,
            slower={run_name("gpu", "mat3"), run_name("gpu", "quat_fast")},
        )

    def test_another_driver_is_a_note(self):
        doc, _ = fx.build(fx.suite(), seed=1)
        result = self.compare(doc, self.other_driver(doc))
        self.assertEqual(result.returncode, 0, result.stdout + result.stderr)
        self.assertIn(
            "note: baseline ran on llvmpipe (LLVM 15.0.6, 256 bits) / Mesa 25.0.7 "
            "(LLVM 15.0.6), new on llvmpipe (LLVM 15.0.6, 256 bits) / Mesa 22.3.6",
            result.stdout,
        )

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
        if storage is None:
            del other["context"]["rotbench_storage"]
        else:
            other["context"]["rotbench_storage"] = storage
        return other

    def test_float16_against_float32_is_bad_input(self):
        doc, _ = fx.build(fx.suite(), seed=1)
        result = self.compare(doc, self.with_storage(doc, "float16"))
        fx.assert_bad_input(self, result, self.path("new.json"))
        self.assertIn("stores points as float16", result.stderr)

    def test_a_run_without_its_storage_format_is_bad_input(self):
        doc, _ = fx.build(fx.suite(), seed=1)
        result = self.compare(doc, self.with_storage(doc, None))
        fx.assert_bad_input(self, result, self.path("new.json"))
        self.assertIn("no rotbench_storage", result.stderr)


class Slowdowns(CompareCase):
    def test_kernel_twice_as_slow_is_slower(self):
        specs = fx.suite(families=ALL_FAMILIES)
        base, _ = fx.build(specs, seed=1)
        new, _ = fx.build(specs, seed=2, slow={"gpu/mat3": 0.5})
        rows = self.assert_gate(
            self.compare(base, new),
            1,
            slower={run_name("gpu", "mat3")},
            raw={run_name("gpu", "mat3")},
        )
        self.assertLess(change_of(rows[run_name("gpu", "mat3")]["fraction text"]), -40.0)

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
        self.assertEqual(rows[run_name("gpu", "complex")]["fraction"], "faster")

    def test_families_filter_ignores_other_families(self):
        specs = fx.suite(families=("gpu", "cpu_simd"))
        base, _ = fx.build(specs, seed=1)
        new, _ = fx.build(specs, seed=2, slow={"cpu_simd/mat3": 0.5})
        self.assert_gate(
            self.compare(base, new),
            1,
            slower={run_name("cpu_simd", "mat3")},
            raw={run_name("cpu_simd", "mat3")},
        )
        rows = self.assert_gate(self.compare(base, new, "--families", "gpu"), 0)
        self.assertTrue(rows)
        self.assertTrue(all(name.startswith("gpu/") for name in rows if name != SUITE))

    def test_too_few_repetitions_is_flagged(self):
        specs = fx.suite()
        base, _ = fx.build(specs, reps=3, seed=1)
        new, _ = fx.build(specs, reps=3, seed=2, slow={"gpu/mat3": 0.5})
        result = self.compare(base, new)
        self.assertEqual(result.returncode, 0)  # the test cannot reach alpha with 3 vs 3
        # 1 / C(6, 3) = 0.05: a -50% drop is undecided, and the cell and a note say why.
        self.assertIn("cannot decide the fraction verdict", result.stdout)
        self.assertIn("smallest possible p is 0.05 >= 0.05", result.stdout)
        cell = table(result.stdout)[run_name("gpu", "mat3")]
        self.assertEqual(cell["fraction"], "undecided")
        self.assertIn("cannot decide: n=3/3 repetitions", cell["fraction text"])
        self.assertIn("judged over its repetitions", result.stdout)

    def test_three_processes_a_side_cannot_decide_a_doubled_time(self):
        """The gate's raw test over process medians: 3 a side can reach p = 1/20 at best."""
        specs = fx.suite()
        base, _ = fx.build(specs, reps=15, processes=3, drift=0.05, seed=1)
        new, _ = fx.build(specs, reps=15, processes=3, drift=0.05, seed=2, slow={"gpu/mat3": 0.5})
        result = self.compare(base, new, "--raw-alpha", "0.02", "--alpha", "0.02")
        self.assertEqual(result.returncode, 0, result.stdout)
        cell = table(result.stdout)[run_name("gpu", "mat3")]
        self.assertEqual(cell["throughput"], "undecided")
        self.assertIn(
            "cannot decide: n=3/3 processes, the smallest possible p is 0.05 >= 0.02",
            cell["throughput text"],
        )
        self.assertNotIn("noisy", cell["throughput text"])
        self.assertIn("cannot decide the throughput verdict", result.stdout)
        # Four a side can: 1 / C(8, 4) = 0.014.
        base, _ = fx.build(specs, reps=16, processes=4, drift=0.05, seed=1)
        new, _ = fx.build(specs, reps=16, processes=4, drift=0.05, seed=2, slow={"gpu/mat3": 0.5})
        self.assert_gate(
            self.compare(base, new, "--raw-alpha", "0.02", "--alpha", "0.02"),
            1,
            slower={run_name("gpu", "mat3")},
            raw={run_name("gpu", "mat3")},
        )


class Markdown(CompareCase):
    def test_the_summary_table_puts_regressions_first(self):
        specs = fx.suite(kernels=("mat3", "quat_fast", "complex"))
        base, _ = fx.build(specs, reps=10, seed=1)
        new, _ = fx.build(specs, reps=10, seed=2, slow={"gpu/quat_fast": 0.5})
        out = self.path("summary.md")
        result = self.compare(base, new, "--markdown", out)
        self.assertEqual(result.returncode, 1, result.stdout)
        with open(out, encoding="utf-8") as handle:
            lines = handle.read().splitlines()
        self.assertEqual(lines[0], "### " + result.stdout.strip().splitlines()[-1])
        self.assertEqual(
            lines[2], "| benchmark | counts | throughput | fraction | accuracy | regression |"
        )
        rows = [line for line in lines if line.startswith("| ") and "benchmark" not in line]
        self.assertEqual(len(rows), len(table(result.stdout)))
        self.assertTrue(rows[0].startswith(f"| **{run_name('gpu', 'quat_fast')}** |"), rows[0])
        self.assertIn("throughput SLOWER", rows[0])
        self.assertTrue(all("**" not in row for row in rows[1:]), rows)
        self.assertTrue(all(row.count(" | ") == 5 for row in rows), rows)


class Counts(CompareCase):
    """Exact counts fail on any increase beyond 1%, with no statistics."""

    def setUp(self):
        super().setUp()
        self.specs = fx.suite(layouts=("padded", "soa"))
        self.timed, _ = fx.build(self.specs, reps=10, seed=1)

    def gate(self, base_counts, new_counts, base_jit=None, new_jit=None):
        args = [
            "--counts",
            fx.write(self.path("base-counts.json"), base_counts),
            fx.write(self.path("new-counts.json"), new_counts),
        ]
        if base_jit is not None:
            args += [
                "--jit",
                fx.write(self.path("base-jit.json"), base_jit),
                fx.write(self.path("new-jit.json"), new_jit),
            ]
        return self.compare(self.timed, self.timed, *args)

    def kernel_rows(self, kernel):
        return {run_name("gpu", kernel, layout) for layout in ("padded", "soa")}

    def test_unchanged_counts_pass(self):
        doc = fx.counts(self.specs)
        rows = self.assert_gate(self.gate(doc, doc), 0)
        self.assertEqual(rows[run_name("gpu", "mat3")]["counts"], "same")

    def test_two_percent_more_instructions_is_a_regression(self):
        result = self.gate(fx.counts(self.specs), fx.counts(self.specs, more={"quat_fast": 1.02}))
        rows = self.assert_gate(result, 1, more=self.kernel_rows("quat_fast"))
        self.assertIn("instr 52.02 +2.00%", rows[run_name("gpu", "quat_fast")]["counts text"])

    def test_every_kernel_slowed_alike_is_caught_by_counts(self):
        # The copy ceiling too: what the fraction of copy cancels.
        slower = {kernel: 1.1 for kernel in fx.KERNEL_INSTRUCTIONS}
        result = self.gate(fx.counts(self.specs), fx.counts(self.specs, more=slower))
        names = set(table(result.stdout)) - {SUITE}
        self.assert_gate(result, 1, more=names)

    def test_half_a_percent_is_within_the_threshold(self):
        result = self.gate(fx.counts(self.specs), fx.counts(self.specs, more={"mat3": 1.005}))
        self.assert_gate(result, 0)

    def test_fewer_instructions_pass(self):
        result = self.gate(fx.counts(self.specs), fx.counts(self.specs, more={"complex": 0.9}))
        rows = self.assert_gate(result, 0)
        self.assertEqual(rows[run_name("gpu", "complex")]["counts"], "fewer")

    def test_more_jit_instructions_is_a_regression(self):
        doc = fx.counts(self.specs)
        result = self.gate(
            doc, doc, fx.jit_counts(self.specs), fx.jit_counts(self.specs, more={"mat3": 1.05})
        )
        rows = self.assert_gate(result, 1, more=self.kernel_rows("mat3"))
        self.assertIn("jit 525 +5.00%", rows[run_name("gpu", "mat3")]["counts text"])

    def test_a_file_without_counts_is_bad_input(self):
        timed = fx.write(self.path("timed.json"), self.timed)
        counted = fx.write(self.path("counted.json"), fx.counts(self.specs))
        result = self.compare(self.timed, self.timed, "--counts", counted, timed)
        fx.assert_bad_input(self, result, timed)
        self.assertIn("has no instructions_per_point", result.stderr)

    def test_counts_of_another_instruction_set_are_bad_input(self):
        other = fx.counts(self.specs, context={"rotbench_isa": "avx512f"})
        result = self.gate(fx.counts(self.specs), other)
        fx.assert_bad_input(self, result, self.path("new-counts.json"))
        self.assertIn("rotbench_isa 'avx512f'", result.stderr)

    def test_counts_of_another_cpu_are_bad_input(self):
        other = fx.counts(self.specs, context={"rotbench_cpu_model": "Other CPU"})
        result = self.gate(fx.counts(self.specs), other)
        fx.assert_bad_input(self, result, self.path("new-counts.json"))
        self.assertIn("rotbench_cpu_model 'Other CPU'", result.stderr)

    def test_counts_of_other_cases_name_the_missing_ones(self):
        fewer = fx.counts([s for s in self.specs if s.kernel != "complex"])
        result = self.gate(fx.counts(self.specs), fewer)
        fx.assert_bad_input(self, result, self.path("new-counts.json"))
        self.assertIn("lacks 2 benchmarks of", result.stderr)
        self.assertIn("gpu/complex/padded/1048576", result.stderr)


class CountsAlone(CompareCase):
    """--checks counts,accuracy judges two count files by themselves (the matrix's trials of
    counts): their timings, valgrind's, are never judged."""

    def gate(self, specs, base_more=None, new_more=None, *extra):
        base = fx.write(self.path("base-counts.json"), fx.counts(specs, more=base_more))
        new = fx.write(self.path("new-counts.json"), fx.counts(specs, more=new_more))
        return fx.run_tool(
            "compare", base, new, "--counts", base, new, "--checks", "counts,accuracy", *extra
        )

    def test_more_instructions_fail_and_time_is_not_judged(self):
        specs = fx.suite(layouts=("padded", "soa"))
        result = self.gate(specs, None, {"quat_fast": 1.05})
        names = {run_name("gpu", "quat_fast", layout) for layout in ("padded", "soa")}
        rows = self.assert_gate(result, 1, more=names)
        self.assertNotIn(SUITE, rows)
        for row in rows.values():
            self.assertEqual((row["throughput"], row["fraction"]), ("-", "-"), row)

    def test_an_accuracy_regression_in_the_count_files_fails(self):
        specs = fx.suite(layouts=("soa",))
        target = next(s for s in specs if s.kernel == "mat3")
        base = fx.write(self.path("base-counts.json"), fx.counts(specs))
        new = fx.write(
            self.path("new-counts.json"),
            fx.counts(fx.modify(specs, "mat3", max_err=target.bound * 2)),
        )
        result = fx.run_tool(
            "compare", base, new, "--counts", base, new, "--checks", "counts,accuracy"
        )
        self.assert_gate(result, 1, accuracy={run_name("gpu", "mat3")})

    def test_an_unknown_verdict_is_bad_input(self):
        result = self.gate(fx.suite(layouts=("soa",)), None, None, "--checks", "counts,speed")
        self.assertEqual(result.returncode, 2, result.stdout + result.stderr)
        self.assertEqual(len(result.stderr.strip().splitlines()), 1, result.stderr)
        self.assertIn("unknown verdict 'speed'", result.stderr)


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
        self.assertEqual(table(result.stdout)[name]["accuracy"], "ERROR")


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
        no_ceiling = dict(
            good, benchmarks=[e for e in good["benchmarks"] if e["run_name"] != copy_name]
        )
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
            "bad-name": json.dumps(
                dict(
                    good, benchmarks=[dict(good["benchmarks"][0], run_name="BM_Foo", name="BM_Foo")]
                )
            ),
        }

    def test_each_bad_new_file(self):
        base = fx.write(self.path("base.json"), self.good())
        for name, text in self.bad_documents().items():
            with self.subTest(name):
                new = self.write_text(f"{name}.json", text)
                result = fx.run_tool("compare", base, new)
                fx.assert_bad_input(self, result, new)
                self.assertEqual(result.stdout, "")

    def test_missing_files(self):
        good = fx.write(self.path("good.json"), self.good())
        missing = self.path("does-not-exist.json")
        for args in ((missing, good), (good, missing)):
            with self.subTest(args=args):
                fx.assert_bad_input(self, fx.run_tool("compare", *args), missing)

    def test_directory_instead_of_file(self):
        good = fx.write(self.path("good.json"), self.good())
        fx.assert_bad_input(self, fx.run_tool("compare", self.tmp.name, good), self.tmp.name)

    def test_missing_ceiling_in_baseline(self):
        good = self.good()
        copy_name = run_name("gpu", "copy2")
        broken = dict(
            good, benchmarks=[e for e in good["benchmarks"] if e["run_name"] != copy_name]
        )
        base = fx.write(self.path("base.json"), broken)
        new = fx.write(self.path("new.json"), good)
        fx.assert_bad_input(self, fx.run_tool("compare", base, new), base)

    def test_other_benchmark_sets_name_the_missing_ones(self):
        good = self.good()
        name = run_name("gpu", "quat_fast")
        fewer = dict(good, benchmarks=[e for e in good["benchmarks"] if e["run_name"] != name])
        base = fx.write(self.path("base.json"), good)
        new = fx.write(self.path("new.json"), fewer)
        result = fx.run_tool("compare", base, new)
        fx.assert_bad_input(self, result, new)
        self.assertIn(f"lacks 1 benchmark of {base}: {name}", result.stderr)

    def test_usage_error_is_one_line(self):
        result = fx.run_tool("compare", "only-one.json")
        self.assertEqual(result.returncode, 2)
        self.assertEqual(len(result.stderr.splitlines()), 1, result.stderr)


if __name__ == "__main__":
    unittest.main()
