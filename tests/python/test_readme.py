"""The README's headline numbers are the committed reference runs': rotbench-readme --check."""

from __future__ import annotations

import glob
import os
import unittest

import fixtures as fx


class Headline(unittest.TestCase):
    def test_the_readme_shows_what_the_reference_runs_give(self):
        runs = sorted(glob.glob(os.path.join(fx.REPO, "results", "runs", "*.json")))
        self.assertTrue(runs)
        result = fx.run_tool(
            "readme", *runs, "--readme", os.path.join(fx.REPO, "README.md"), "--check"
        )
        self.assertEqual(result.returncode, 0, result.stderr)


if __name__ == "__main__":
    unittest.main()
