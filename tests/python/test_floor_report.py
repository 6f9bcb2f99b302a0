"""rotbench-tools floor-report: each kernel's submit-to-fence time at a small point count over the
submission floor measured in the same process, as the median and range over the rounds."""
from __future__ import annotations

import os
import re
import tempfile
import unittest

import numpy as np

import fixtures as fx

LAYOUTS = ("padded", "soa")
SPECS = fx.suite(kernels=("quat_fast",), layouts=LAYOUTS, points=(1024,)) + [
    fx.Spec("gpu_submit", "copy", layout, 1024) for layout in LAYOUTS
]


def e2e_us(samples, family, kernel, layout):
    """The fixture's e2e_seconds of each repetition, in microseconds (fixtures._counters)."""
    bps = samples[fx.Spec(family, kernel, layout, 1024).run_name]
    return np.median(1024 * fx.BYTES_PER_POINT[(layout, 3)] / bps * 3) * 1e6


class FloorReport(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.TemporaryDirectory()
        self.addCleanup(self.tmp.cleanup)
        self.samples, self.paths = {}, []
        for r in (1, 2, 3):
            # The floor two to three times as fast as the run above it, by round.
            doc, samples = fx.build(SPECS, seed=r, slow={"gpu_submit/copy": 1.5 + r / 2})
            path = os.path.join(self.tmp.name, f"mesa-25.0.7-threads-default-r{r}.json")
            self.paths.append(fx.write(path, doc))
            self.samples[r] = samples

    def test_cells_are_medians_of_the_rounds_and_ratios_within_a_process(self):
        out = os.path.join(self.tmp.name, "FLOOR.md")
        result = fx.run_tool("floor-report", *self.paths, "--out", out)
        self.assertEqual(result.returncode, 0, result.stderr)
        with open(out, encoding="utf-8") as handle:
            rows = {cells[2]: cells for cells in fx.table_rows(handle.read())}
        self.assertEqual(sorted(rows), sorted(LAYOUTS))
        for layout in LAYOUTS:
            floor = [e2e_us(self.samples[r], "gpu_submit", "copy", layout) for r in (1, 2, 3)]
            median, low, high = map(float, re.findall(r"[0-9.]+", rows[layout][5]))
            self.assertAlmostEqual(median, np.median(floor), places=0)
            self.assertAlmostEqual(low, min(floor), places=0)
            self.assertAlmostEqual(high, max(floor), places=0)
            for column, kernel in ((6, "copy"), (7, "quat_fast")):
                times = [e2e_us(self.samples[r], "gpu", kernel, layout) for r in (1, 2, 3)]
                ratio = np.median([t / f for t, f in zip(times, floor)])
                self.assertAlmostEqual(
                    float(rows[layout][column].split()[0]), np.median(times), places=0
                )
                x = float(re.search(r"\(([0-9.]+)x\)", rows[layout][column]).group(1))
                self.assertAlmostEqual(x, ratio, places=2)
                self.assertGreater(x, 1.9)

    def test_a_run_without_a_floor_is_bad_input(self):
        doc, _ = fx.build(fx.suite(kernels=("quat_fast",), points=(1024,)))
        path = fx.write(os.path.join(self.tmp.name, "no-floor.json"), doc)
        result = fx.run_tool("floor-report", path, "--out", os.path.join(self.tmp.name, "x"))
        fx.assert_bad_input(self, result, path)


if __name__ == "__main__":
    unittest.main()
