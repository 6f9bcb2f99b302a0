"""rotbench-tools reference, run as the lecture script runs it: docs/reference.md from the kernel
tables, each GLSL function quoted with the file and line where it is defined in shaders/lib
(checked here against the file itself), and a --repo that is no checkout refused in one line.
The means' reductions (fixtures.reductions, in the kernel table's list form and in the object form
with a top-level "reductions" array) get a section: a row per build, and with --claims the error
of each mean at each spread."""
from __future__ import annotations

import json
import os
import re
import tempfile
import unittest

import fixtures as fx
from test_report import md_tables

KERNELS = os.path.join(fx.REPO, "results", "inputs", "kernels.json")
MEANS = "## Means of many rotations"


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


class Means(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.TemporaryDirectory()
        self.addCleanup(self.tmp.cleanup)
        with open(KERNELS, encoding="utf-8") as f:
            # The committed table's point and record kernels; the reductions come from the fixture.
            self.kernels = [k for k in json.load(f) if k.get("table") != "reductions"]
        self.means = fx.means(seed=11, skipped=("karcher_step_f64",))

    def reference(self, table, *extra):
        kernels = fx.write(os.path.join(self.tmp.name, "kernels.json"), table)
        out = os.path.join(self.tmp.name, "reference.md")
        result = fx.run_tool("reference", kernels, "--out", out, *extra)
        self.assertEqual(result.returncode, 0, result.stderr)
        with open(out, encoding="utf-8") as f:
            return f.read()

    def claims(self, means):
        return fx.write(os.path.join(self.tmp.name, "claims.json"), {"means": means})

    def test_a_row_per_build_in_either_form_of_the_table(self):
        reductions = fx.reductions()
        for table in (
            self.kernels + reductions,
            {"kernels": self.kernels, "reductions": [dict(k, table=None) for k in reductions]},
        ):
            text = self.reference(table)
            rows = md_tables(text, MEANS)[0]
            self.assertEqual(
                [r["build"].split("`")[1] for r in rows], [k["name"] for k in reductions]
            )
            for row, k in zip(rows, reductions):
                self.assertEqual("(default)" in row["build"], k["default"])
                self.assertEqual(row["term"], f"`{k['glsl']}`")
                self.assertEqual(
                    row["FLOPs + atan2 calls / rotation"], f"{k['flops']} + {k['transcendentals']}"
                )
                self.assertEqual(row["bytes / rotation (+ weight)"], "16 (+4)")
                self.assertEqual(row["accumulator"], k["accumulator"])
            for k in reductions:  # each bound said once per mean, and the point kernels kept
                self.assertEqual(text.count(k["error_bound_why"]), 1)
            self.assertIn("### `quat_fast`", text)
            self.assertNotIn("error (rad) at rotations, timed", text)  # no --claims

    def test_each_term_is_quoted_where_means_glsl_defines_it(self):
        text = self.reference(self.kernels + fx.reductions())
        with open(os.path.join(fx.REPO, "shaders", "lib", "means.glsl"), encoding="utf-8") as f:
            lines = f.read().splitlines()
        for fn in ("chordal_term", "karcher_term"):
            line = int(re.search(rf"\[`{fn}`\]\(\.\./shaders/lib/means\.glsl#L(\d+)\)", text)[1])
            self.assertRegex(lines[line - 1], rf"^\w+ {fn}\(")

    def test_the_claims_give_each_mean_its_error_at_each_spread(self):
        text = self.reference(self.kernels + fx.reductions(), "--claims", self.claims(self.means))
        tables = md_tables(text, MEANS)
        builds = {r["build"].split("`")[1]: r for r in tables[0]}
        largest = max(self.means["throughput"]["rotations"])
        for r in self.means["throughput"]["rows"]:
            if r["rotations"] == largest:
                cell = builds[r["kernel"]]["error (rad) at rotations, timed"]
                self.assertEqual(cell, f"{r['error_rad']:.3g} at {largest:,}")
        self.assertIn(
            "skipped: device 'llvmpipe' lacks shaderFloat64", str(builds["karcher_step_f64"])
        )
        for mean, table in zip(("chordal", "karcher"), tables[1:3]):
            self.assertEqual([float(r["spread (deg)"]) for r in table], list(fx.MEAN_SPREADS))
            for s in self.means["sets"]:
                kind = ", ".join(k for k in ("weighted", "antipodal") if s[k]) or "plain"
                row = table[fx.MEAN_SPREADS.index(s["spread_deg"])]
                cell = row[kind]
                self.assertTrue(
                    cell.replace("*", "").startswith(f"{s[mean]['error_rad']:.3g}"), cell
                )
                bound = s[mean].get("error_bound_rad")
                if mean == "karcher":
                    self.assertNotIn("bound", cell)
                elif bound is None:
                    self.assertIn("(no bound)", cell)
                else:
                    self.assertIn(f"(bound {bound:.3g})", cell)
                    self.assertEqual("(over bound)" in cell, s[mean]["error_rad"] > bound, cell)

    def test_claims_without_means_are_refused_in_one_line(self):
        claims = fx.write(os.path.join(self.tmp.name, "old.json"), {"fractals": []})
        kernels = fx.write(os.path.join(self.tmp.name, "kernels.json"), self.kernels)
        out = os.path.join(self.tmp.name, "reference.md")
        result = fx.run_tool("reference", kernels, "--out", out, "--claims", claims)
        fx.assert_bad_input(self, result, claims)


if __name__ == "__main__":
    unittest.main()
