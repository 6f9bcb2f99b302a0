"""rotbench-tools drivers-report: one column per driver, throughput as the median of process medians
with their range, errors against bounds, and bad input refused in one line."""
from __future__ import annotations

import os
import re
import tempfile
import unittest

import numpy as np

import fixtures as fx

SPECS = fx.suite(kernels=("mat3", "quat_fast"), families=("gpu",), layouts=("soa",))


class DriversReport(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.TemporaryDirectory()
        self.addCleanup(self.tmp.cleanup)

    def path(self, name):
        return os.path.join(self.tmp.name, name)

    def report(self):
        with open(self.path("DRIVERS.md"), encoding="utf-8") as handle:
            return handle.read()

    def run_of(self, name, driver, scale, seed):
        context = {"rotbench_driver_info": f"{driver} (LLVM 15.0.6)"}
        doc, samples = fx.build(
            SPECS, reps=6, seed=seed, scale=scale, processes=3, drift=0.1, context=context
        )
        return fx.write(self.path(name), doc), samples

    def test_one_column_per_driver_with_process_medians_and_their_range(self):
        slow, slow_samples = self.run_of("a.json", "Mesa 22.3.6", 0.5, 1)
        fast, _ = self.run_of("b.json", "Mesa 25.0.7", 1.0, 2)
        result = fx.run_tool("drivers-report", slow, fast, "--out", self.tmp.name)
        self.assertEqual(result.returncode, 0, result.stderr)
        text = self.report()
        header = next(line for line in text.splitlines() if line.startswith("| kernel | Mesa"))
        self.assertEqual(header, "| kernel | Mesa 22.3.6 | Mesa 25.0.7 | clear of the spread |")
        row = next(line for line in text.splitlines() if line.startswith("| mat3 |"))
        # points/s = bytes/s / bytes per point; the report's median is over process medians.
        bps = slow_samples["gpu/mat3/soa/1048576/manual_time"]
        per_process = [np.median(bps[k * 2 : k * 2 + 2]) for k in range(3)]
        points_per_second = np.array(per_process) / fx.BYTES_PER_POINT[("soa", 3)] / 1e9
        expected = f"{np.median(points_per_second):.3g} [{min(points_per_second):.3g}-"
        self.assertIn(expected, row.split("|")[2])
        self.assertRegex(row.split("|")[2], r"\(\d+%\)")
        # Half the throughput with 10% drift: every process of one beats every process of the other.
        self.assertEqual(row.split("|")[4].strip(), "Mesa 25.0.7 > Mesa 22.3.6")

    def test_an_error_over_its_bound_is_bold(self):
        specs = fx.modify(SPECS, "mat3", max_err=9.0, bound=4.0)
        doc, _ = fx.build(specs, reps=3, context={"rotbench_driver_info": "Mesa 25.0.7"})
        path = fx.write(self.path("over.json"), doc)
        result = fx.run_tool("drivers-report", path, "--out", self.tmp.name)
        self.assertEqual(result.returncode, 0, result.stderr)
        text = self.report()
        row = next(line for line in text.splitlines() if re.match(r"\| mat3 \| 4 \|", line))
        self.assertIn("**9** (over bound)", row)

    def test_bounds_come_from_the_kernel_tables_and_a_different_recorded_one_is_named(self):
        # The run recorded 4 for mat3; the tables of the code declare 8 (a bound derived again).
        specs = fx.modify(SPECS, "mat3", max_err=6.0, bound=4.0)
        doc, _ = fx.build(specs, reps=3, context={"rotbench_driver_info": "Mesa 25.0.7"})
        path = fx.write(self.path("run.json"), doc)
        bounds = {s.kernel: s.bound for s in specs}
        table = [{"name": k, "error_bound": 8.0 if k == "mat3" else b} for k, b in bounds.items()]
        kernels = fx.write(self.path("kernels.json"), table)
        result = fx.run_tool("drivers-report", path, "--kernels", kernels, "--out", self.tmp.name)
        self.assertEqual(result.returncode, 0, result.stderr)
        text = self.report()
        accuracy = text.split("## Accuracy", 1)[1].splitlines()
        row = next(line for line in accuracy if line.startswith("| mat3 |"))
        # Held to the declared 8, so 6 is within it; the run's own 4 is named beside it.
        self.assertEqual(row.split("|")[2].strip(), "8 (run: 4)")
        self.assertNotIn("over bound", row)
        quat = next(line for line in accuracy if line.startswith("| quat_fast |"))
        self.assertNotIn("(run:", quat)
        self.assertIn("Made at commit", text.splitlines()[2])

    def test_catalogue_runs_must_match_the_drivers_one_to_one(self):
        a, _ = self.run_of("a.json", "Mesa 22.3.6", 1.0, 1)
        b, _ = self.run_of("b.json", "Mesa 25.0.7", 1.0, 2)
        result = fx.run_tool("drivers-report", a, b, "--catalogue", a, "--out", self.tmp.name)
        fx.assert_bad_input(self, result, a)


if __name__ == "__main__":
    unittest.main()
