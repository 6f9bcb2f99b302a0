"""rotbench-tools copy-fraction: each rotation's % of the copy kernel of its layout in the same
process, as the median and range over the rounds, whether it reaches 95%, and the JIT counts
beside it."""
from __future__ import annotations

import os
import re
import tempfile
import unittest

import numpy as np

import fixtures as fx

SPECS = fx.suite(kernels=("quat_fast", "mat3"), layouts=("padded", "soa"))


class CopyFraction(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.TemporaryDirectory()
        self.addCleanup(self.tmp.cleanup)
        self.samples, self.paths = {}, []
        for r in (1, 2, 3):
            doc, samples = fx.build(SPECS, seed=r, slow={"gpu/mat3": 0.9 + r / 100})
            self.paths.append(fx.write(os.path.join(self.tmp.name, f"mesa-25.0.7-r{r}.json"), doc))
            self.samples[r] = samples
        self.jit = fx.write(
            os.path.join(self.tmp.name, "jit.json"), fx.jit_counts(SPECS, more={"mat3": 1.25})
        )

    def pct(self, r, kernel, layout):
        """Median over repetitions of bytes/s over copy's, paired by repetition."""
        mine = self.samples[r][fx.Spec("gpu", kernel, layout).run_name]
        copy = self.samples[r][fx.Spec("gpu", "copy", layout).run_name]
        return float(np.median(mine / copy)) * 100

    def test_cells_are_medians_of_the_rounds_beside_the_jit_counts(self):
        out = os.path.join(self.tmp.name, "COPY-FRACTION.md")
        result = fx.run_tool("copy-fraction", *self.paths, "--jit", self.jit, "--out", out)
        self.assertEqual(result.returncode, 0, result.stderr)
        with open(out, encoding="utf-8") as handle:
            text = handle.read()
        rows = {(cells[1], cells[2]): cells for cells in fx.table_rows(text)}
        self.assertEqual(len(rows), 4)
        below = 0
        for (kernel, layout), cells in rows.items():
            pcts = [self.pct(r, kernel, layout) for r in (1, 2, 3)]
            median, low, high = map(float, re.findall(r"[0-9.]+", cells[4]))
            self.assertAlmostEqual(median, np.median(pcts), delta=0.5)
            self.assertAlmostEqual(low, min(pcts), delta=0.5)
            self.assertAlmostEqual(high, max(pcts), delta=0.5)
            self.assertEqual(cells[5], "yes" if np.median(pcts) >= 95 else "no")
            below += np.median(pcts) < 95
            instructions = round(
                10 * fx.KERNEL_INSTRUCTIONS[kernel] * (1.25 if kernel == "mat3" else 1.0)
            )
            copy = 10 * fx.KERNEL_INSTRUCTIONS["copy"]
            self.assertEqual(cells[6], f"{instructions} ({copy:.0f})")
            self.assertEqual(cells[7], f"{100 * copy / instructions:.0f}%")
        self.assertIn(f"{below} of 4 below 95%", text)

    def test_a_run_without_its_copy_case_is_bad_input(self):
        doc, _ = fx.build([s for s in SPECS if s.kernel != "copy"])
        path = fx.write(os.path.join(self.tmp.name, "no-copy.json"), doc)
        result = fx.run_tool("copy-fraction", path, "--out", os.path.join(self.tmp.name, "x"))
        fx.assert_bad_input(self, result, path)


if __name__ == "__main__":
    unittest.main()
