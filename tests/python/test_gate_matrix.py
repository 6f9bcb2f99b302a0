"""bench/gate_matrix.py on hand-made rounds: what it tallies as caught, by which verdict, and of
how many trials that made the verdict."""
from __future__ import annotations

import json
import os
import tempfile
import unittest

import fixtures as fx

CONFIGS = {
    "command": "bash scripts/measure-gate.sh",
    "configs": [
        {"name": "unchanged", "affected": "-", "flags": ""},
        {"name": "kernel-5pct", "affected": "quat_fast", "flags": "--slow-kernel quat_fast"},
    ],
}
ALL = ["counts", "throughput", "fraction", "accuracy"]


def row(name, regressions=(), instr=0.0):
    return {
        "name": name,
        "regressions": list(regressions),
        "checks": {"counts": {"verdict": "same", "instr": instr, "cycles": 0.0, "jit": 0.0}},
    }


def trial(rows, checks=None):
    doc = {"summary": "", "rows": rows}
    if checks is not None:
        doc["checks"] = checks
    return doc


def table_row(markdown, name):
    line = next(line for line in markdown.splitlines() if line.startswith(f"| {name} |"))
    return [cell.strip() for cell in line.strip("|").split("|")]


class GateMatrix(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.TemporaryDirectory()
        self.addCleanup(self.tmp.cleanup)

    def write(self, name, doc):
        with open(os.path.join(self.tmp.name, name), "w") as f:
            json.dump(doc, f)

    def render(self):
        out = os.path.join(self.tmp.name, "DETECTION.md")
        result = fx.run_script("gate_matrix.py", self.tmp.name, "--out", out)
        self.assertEqual(result.returncode, 0, result.stdout + result.stderr)
        with open(out) as f:
            return f.read()

    def test_trials_of_counts_count_only_the_verdicts_they_made(self):
        self.write("configs.json", CONFIGS)
        quat = "gpu/quat_fast/soa/1048576/manual_time"
        mat3 = "gpu/mat3/soa/1048576/manual_time"
        # Round 1 timed everything: counts and throughput caught the injection, and throughput
        # flagged mat3 too. Round 2 judged counts and accuracy alone: counts caught it.
        self.write("r1-unchanged.json", trial([row(quat, instr=0.002), row(mat3)]))
        self.write(
            "r1-kernel-5pct.json",
            trial(
                [row(quat, ["counts MORE", "throughput SLOWER"]), row(mat3, ["throughput SLOWER"])]
            ),
        )
        self.write("r2-unchanged.json", trial([row(quat, instr=-0.004), row(mat3)], ALL))
        self.write(
            "r2-kernel-5pct.json",
            trial([row(quat, ["counts MORE"]), row(mat3)], ["counts", "accuracy"]),
        )
        text = self.render()
        # name, flags, trials, gate failed, caught, by counts/throughput/fraction/accuracy, other
        self.assertEqual(
            table_row(text, "kernel-5pct")[2:],
            ["2", "2/2", "2/2", "2/2", "1/1", "0/1", "0/2", "1"],
        )
        self.assertEqual(
            table_row(text, "unchanged")[2:], ["2", "0/2", "-", "-", "-", "-", "-", "0"]
        )
        # The largest count change between unchanged sides, by the points of the case.
        self.assertIn("- at 2^20 points: instr 0.400%, cycles 0.000%, jit 0.000%.", text)
        self.assertIn("kernel-5pct: gpu/mat3/soa/1048576 (throughput SLOWER)", text)
        self.assertIn("- r1: timed every side", text)
        self.assertIn("- r2: timed the unchanged side alone", text)

    def test_a_config_without_trials_is_bad_input(self):
        self.write("configs.json", CONFIGS)
        self.write("r1-unchanged.json", trial([]))
        out = os.path.join(self.tmp.name, "DETECTION.md")
        result = fx.run_script("gate_matrix.py", self.tmp.name, "--out", out)
        fx.assert_bad_input(self, result, self.tmp.name)
        self.assertIn("no trials of kernel-5pct", result.stderr)
        self.assertFalse(os.path.exists(out))


if __name__ == "__main__":
    unittest.main()
