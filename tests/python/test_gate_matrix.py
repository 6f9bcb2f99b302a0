"""rotbench-tools gate-matrix on hand-made rounds: what it tallies as caught, by which verdict,
and of how many trials that made the verdict."""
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


class MatrixCase(unittest.TestCase):
    """A temp folder of trials and rotbench-tools gate-matrix run over it."""

    def setUp(self):
        self.tmp = tempfile.TemporaryDirectory()
        self.addCleanup(self.tmp.cleanup)

    def write(self, name, doc):
        with open(os.path.join(self.tmp.name, name), "w") as f:
            json.dump(doc, f)

    def render(self):
        out = os.path.join(self.tmp.name, "DETECTION.md")
        result = fx.run_tool("gate-matrix", self.tmp.name, "--out", out)
        self.assertEqual(result.returncode, 0, result.stdout + result.stderr)
        with open(out) as f:
            return f.read()


class GateMatrix(MatrixCase):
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
        result = fx.run_tool("gate-matrix", self.tmp.name, "--out", out)
        fx.assert_bad_input(self, result, self.tmp.name)
        self.assertIn("no trials of kernel-5pct", result.stderr)
        self.assertFalse(os.path.exists(out))


def landing_trial(named=True, caught=("counts",), third_refused=True, landed_judge=True):
    """One round of scripts/measure-landings.sh; landed_judge None: a round older than the
    loosened-judge scenario."""
    doc = {
        "reference": "54c7969101856d78a1c69ab6d9a7ee93a98e8e3c",
        "committed-slowdown": {
            "reference named": named,
            "gate failed": bool(caught),
            "caught": list(caught),
            "other cases flagged": [],
            "record refused": True,
        },
        "unchanged": {"counts agree": True, "creep passed": True},
        "creep": {
            "record 0": 0,
            "creep 1": 0,
            "record 1": 0,
            "creep 2": 0,
            "record 2": 0,
            "creep 3": 1 if third_refused else 0,
            "record 3": 2 if third_refused else 0,
        },
    }
    if landed_judge is not None:
        doc["loosened-judge"] = {
            "reference": "1111111111111111111111111111111111111111",
            "landed judge used": landed_judge,
            "landed judge failed": landed_judge,
            "caught": ["counts"] if landed_judge else [],
            "other cases flagged": [],
            "own judge passed": True,
        }
    return doc


class LandingScenarios(MatrixCase):
    def test_each_property_is_tallied_over_the_trials(self):
        self.write("configs.json", CONFIGS)
        self.write("r1-unchanged.json", trial([row("gpu/mat3/soa/1048576/manual_time")]))
        self.write(
            "r1-kernel-5pct.json", trial([row("gpu/quat_fast/soa/1048576", ["counts MORE"])])
        )
        landings = os.path.join(self.tmp.name, "landings")
        os.makedirs(landings)
        for r, doc in enumerate(
            [
                landing_trial(landed_judge=None),
                landing_trial(named=False, caught=(), landed_judge=False),
                landing_trial(),
            ],
            start=1,
        ):
            with open(os.path.join(landings, f"r{r}.json"), "w") as f:
                json.dump(doc, f)
        # Round 10 sorts after round 9, not after round 1.
        with open(os.path.join(landings, "r10.json"), "w") as f:
            json.dump(landing_trial(third_refused=False), f)
        out = os.path.join(self.tmp.name, "DETECTION.md")
        result = fx.run_tool("gate-matrix", self.tmp.name, "--out", out, "--landings", landings)
        self.assertEqual(result.returncode, 0, result.stdout + result.stderr)
        with open(out) as f:
            text = f.read()
        self.assertIn("## Against the landed code", text)
        self.assertIn("bash scripts/measure-landings.sh 4", text)
        rows = {
            cells[1]: cells[2:]
            for cells in (
                [c.strip() for c in line.strip("|").split("|")]
                for line in text.split("## Against the landed code")[1].splitlines()
                if line.startswith(("| committed", "| creep", "| loosened"))
            )
        }
        self.assertEqual(
            rows[next(k for k in rows if k.startswith("the gate names"))], ["4", "3/4"]
        )
        self.assertEqual(
            rows[next(k for k in rows if k.startswith("the gate fails"))], ["4", "3/4"]
        )
        self.assertEqual(rows[next(k for k in rows if k.startswith("landing 3"))], ["4", "3/4"])
        self.assertEqual(
            rows[next(k for k in rows if k.startswith("landings 1 and 2"))], ["4", "4/4"]
        )
        # The loosened-judge scenario is tallied over the three rounds that measured it.
        self.assertEqual(rows[next(k for k in rows if "hands the change" in k)], ["3", "2/3"])
        self.assertEqual(rows[next(k for k in rows if "own judge passes" in k)], ["3", "3/3"])


if __name__ == "__main__":
    unittest.main()
