"""rotbench-tools plain-report: rotbench / plain per driver, kernel and layout, as the median and
range over the rounds of ratios of medians taken in one process, and the best build round by
round."""
from __future__ import annotations

import os
import re
import tempfile
import unittest

import numpy as np

import fixtures as fx

SPECS = fx.suite(kernels=("quat_fast",), families=("gpu", "gpu_plain"), layouts=("padded", "soa"))
ADDRESSINGS = {"device-address": 0.8, "vector-descriptors": 1.1}  # rotbench's speed vs plain


def variant(addressing):
    return {"rotbench_variant": f"workgroup_size=layout-default addressing={addressing}"}


class PlainReport(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.TemporaryDirectory()
        self.addCleanup(self.tmp.cleanup)
        self.samples, self.paths = {}, []
        seed = 0
        for r in (1, 2, 3):
            for addressing, factor in ADDRESSINGS.items():
                seed += 1
                doc, samples = fx.build(
                    SPECS, seed=seed, slow={"gpu/quat_fast": factor}, context=variant(addressing)
                )
                path = os.path.join(self.tmp.name, f"mesa-25.0.7-{addressing}-r{r}.json")
                self.paths.append(fx.write(path, doc))
                self.samples[(addressing, r)] = samples

    def ratio(self, addressing, r, layout):
        samples = self.samples[(addressing, r)]
        mine = samples[fx.Spec("gpu", "quat_fast", layout).run_name]
        plain = samples[fx.Spec("gpu_plain", "quat_fast", layout).run_name]
        return float(np.median(mine) / np.median(plain))

    def test_cells_are_medians_and_ranges_of_the_rounds(self):
        out = os.path.join(self.tmp.name, "PLAIN.md")
        result = fx.run_tool("plain-report", *self.paths, "--out", out)
        self.assertEqual(result.returncode, 0, result.stderr)
        with open(out, encoding="utf-8") as handle:
            text = handle.read()
        rows = {(cells[1], cells[2]): cells for cells in fx.table_rows(text)}
        for layout in ("padded", "soa"):
            cells = rows[("quat_fast", layout)]
            for column, addressing in ((4, "device-address"), (5, "vector-descriptors")):
                ratios = [self.ratio(addressing, r, layout) for r in (1, 2, 3)]
                median, low, high = map(float, re.findall(r"[0-9.]+", cells[column]))
                self.assertAlmostEqual(median, np.median(ratios), places=2)
                self.assertAlmostEqual(low, min(ratios), places=2)
                self.assertAlmostEqual(high, max(ratios), places=2)
            best = [max(self.ratio(a, r, layout) for a in ADDRESSINGS) for r in (1, 2, 3)]
            self.assertAlmostEqual(float(cells[6].split()[0]), np.median(best), places=2)
        self.assertIn("at least as fast", text)

    def test_a_run_without_plain_cases_is_bad_input(self):
        doc, _ = fx.build(fx.suite(kernels=("quat_fast",)), context=variant("descriptors"))
        path = fx.write(os.path.join(self.tmp.name, "no-plain.json"), doc)
        result = fx.run_tool("plain-report", path, "--out", os.path.join(self.tmp.name, "x"))
        fx.assert_bad_input(self, result, path)


if __name__ == "__main__":
    unittest.main()
