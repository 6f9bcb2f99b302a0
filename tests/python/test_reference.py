"""rotbench-tools reference, run as the lecture script runs it: docs/reference.md from the kernel
tables, each GLSL function quoted with the file and line where it is defined in shaders/lib
(checked here against the file itself), and a --repo that is no checkout refused in one line."""
from __future__ import annotations

import os
import re
import tempfile
import unittest

import fixtures as fx

KERNELS = os.path.join(fx.REPO, "results", "inputs", "kernels.json")


class Reference(unittest.TestCase):
    def test_every_quoted_function_is_where_it_says(self):
        with tempfile.TemporaryDirectory() as tmp:
            out = os.path.join(tmp, "reference.md")
            result = fx.run_tool("reference", KERNELS, "--out", out)
            self.assertEqual(result.returncode, 0, result.stderr)
            with open(out, encoding="utf-8") as f:
                text = f.read()
        places = set(re.findall(r"\(\.\./(shaders/lib/\w+\.glsl)#L(\d+)\)", text))
        self.assertGreater(len(places), 10)
        for path, line in sorted(places):
            with open(os.path.join(fx.REPO, path), encoding="utf-8") as f:
                lines = f.read().splitlines()
            # A definition starts there: a return type, a name and its parameter list.
            self.assertRegex(lines[int(line) - 1], r"^\w[\w ]* \w+\(", f"{path}:{line}")
        self.assertIn("[`quat_rotate_fast`](../shaders/lib/rotation.glsl#L", text)

    def test_a_repo_that_is_no_checkout_is_refused(self):
        with tempfile.TemporaryDirectory() as tmp:
            result = fx.run_tool("reference", KERNELS, "--repo", tmp, "--out", f"{tmp}/r.md")
            fx.assert_bad_input(self, result, os.path.join(tmp, "shaders", "lib"))


if __name__ == "__main__":
    unittest.main()
