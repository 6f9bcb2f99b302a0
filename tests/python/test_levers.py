"""rotbench-tools levers: one row per setting over its rounds, a column per kernel, layout and point
count, and rates from the device time or, with --e2e, from submit to fence."""
from __future__ import annotations

import os
import re
import tempfile
import unittest

import numpy as np

import fixtures as fx

POINTS = (1 << 10, 1 << 14)
SPECS = fx.suite(kernels=("quat_fast",), families=("gpu",), layouts=("soa",), points=POINTS)
BPP = fx.BYTES_PER_POINT[("soa", 3)]


class Levers(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.TemporaryDirectory()
        self.addCleanup(self.tmp.cleanup)
        # Two settings of two rounds each; every process draws its own samples.
        self.samples, paths = {}, []
        for seed, (setting, scale) in enumerate([("batch1", 1.0), ("batch16", 2.5)] * 2):
            doc, samples = fx.build(SPECS, seed=seed, scale=scale)
            path = os.path.join(self.tmp.name, f"{setting}-r{seed // 2 + 1}.json")
            paths.append(fx.write(path, doc))
            self.samples.setdefault(setting, []).append(samples)
        self.paths = paths

    def table(self, *flags):
        out = os.path.join(self.tmp.name, "LEVERS.md")
        result = fx.run_tool("levers", *self.paths, "--out", out, *flags)
        self.assertEqual(result.returncode, 0, result.stderr)
        with open(out, encoding="utf-8") as handle:
            text = handle.read()

        def cells(line):
            return [cell.strip() for cell in line.strip().strip("|").split("|")]

        lines = text.splitlines()
        header = cells(next(line for line in lines if line.startswith("| setting")))
        rows = {cells(line)[0]: cells(line) for line in lines if re.match(r"^\| batch", line)}
        return header, rows

    def expected(self, setting, kernel, points, e2e):
        name = fx.Spec("gpu", kernel, "soa", points).run_name
        rates = []
        for samples in self.samples[setting]:
            bps = samples[name]
            if e2e:  # the fixture's e2e_seconds per repetition
                rates.append(points / np.median(points * BPP / bps * 3) * 1e-9)
            else:
                rates.append(np.median(bps / BPP) * 1e-9)
        return float(np.median(rates))

    def check(self, e2e):
        header, rows = self.table(*(["--e2e"] if e2e else []))
        for kernel in ("copy", "quat_fast"):
            for points in POINTS:
                column = header.index(f"{kernel} soa {points:,} Gpoint/s [range] (% copy)")
                for setting, row in rows.items():
                    got = float(row[column].split()[0])
                    self.assertAlmostEqual(
                        got, self.expected(setting, kernel, points, e2e), places=3
                    )

    def test_a_column_per_point_count_from_the_device_time(self):
        self.check(e2e=False)

    def test_e2e_rates_from_submit_to_fence(self):
        self.check(e2e=True)


if __name__ == "__main__":
    unittest.main()
