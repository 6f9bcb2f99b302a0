"""The README's headline numbers are the committed drivers' runs': rotbench-tools readme --check."""

from __future__ import annotations

import glob
import os
import unittest

import fixtures as fx


class Headline(unittest.TestCase):
    def test_the_readme_shows_what_the_drivers_runs_give(self):
        runs = sorted(glob.glob(os.path.join(fx.REPO, "results", "drivers", "*.json")))
        runs = [run for run in runs if not run.endswith("-catalogue.json")]
        self.assertTrue(runs)
        result = fx.run_tool(
            "readme",
            *runs,
            "--readme",
            os.path.join(fx.REPO, "README.md"),
            "--command",
            "bash scripts/driver-reports.sh",  # as scripts/driver-reports.sh gives it
            "--check",
        )
        self.assertEqual(result.returncode, 0, result.stderr)


if __name__ == "__main__":
    unittest.main()
