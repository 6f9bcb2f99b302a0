"""rotbench-tools landings: the gate's reference, held in a git history it verifies.

Each test builds a small git repository of its own, records landings in it as
scripts/record-landing.sh does (on top of the landed commit, touching results/baseline/ only),
and runs the real script in it: its exit status, its stdout and its one stderr line.
"""
from __future__ import annotations

import json
import os
import subprocess
import tempfile
import unittest

import fixtures as fx

LEDGER = "results/baseline/landings.json"
GIT_ENV = {
    "GIT_AUTHOR_NAME": "t",
    "GIT_AUTHOR_EMAIL": "t@example.invalid",
    "GIT_COMMITTER_NAME": "t",
    "GIT_COMMITTER_EMAIL": "t@example.invalid",
    "GIT_CONFIG_GLOBAL": os.devnull,
    "GIT_CONFIG_SYSTEM": os.devnull,
}


class Repository(unittest.TestCase):
    """A repository with one code commit, and the tools to land, record and gate in it."""

    def setUp(self):
        self.tmp = tempfile.TemporaryDirectory()
        self.addCleanup(self.tmp.cleanup)
        self.root = self.tmp.name
        self.specs = fx.suite(kernels=("mat3", "quat_fast"), layouts=("soa", "packed"))
        self.git("init", "-q", "-b", "main")
        self.land_code("first")

    # ---------------------------------------------------------------- git and files

    def git(self, *args) -> str:
        result = subprocess.run(
            ["git", *args],
            cwd=self.root,
            capture_output=True,
            text=True,
            env=dict(os.environ, **GIT_ENV),
        )
        self.assertEqual(result.returncode, 0, result.stderr)
        return result.stdout.strip()

    def write(self, name, doc) -> str:
        path = os.path.join(self.root, name)
        os.makedirs(os.path.dirname(path), exist_ok=True)
        with open(path, "w", encoding="utf-8") as handle:
            handle.write(doc if isinstance(doc, str) else json.dumps(doc))
        return path

    def land_code(self, text) -> str:
        """A commit that changes code, as a landing's work does; returns its hash."""
        self.write("src/kernel.txt", text)
        self.git("add", "-A")
        self.git("commit", "-q", "-m", f"code {text}")
        return self.git("rev-parse", "HEAD")

    def side(self, more=None, context=None, name="side"):
        """A side's count and JIT files, `more` a factor on a kernel's counts."""
        counts = fx.counts(self.specs, more=more, context=context)
        jit = fx.jit_counts(self.specs, more=more)
        out = os.path.join(self.root, "..", f"{os.path.basename(self.root)}-{name}")
        os.makedirs(out, exist_ok=True)
        return (
            fx.write(os.path.join(out, "counts.json"), counts),
            fx.write(os.path.join(out, "jit.json"), jit),
        )

    def verdict(self, regressions=()) -> str:
        rows = [
            {"name": name, "regressions": ["counts MORE"], "checks": {}} for name in regressions
        ]
        rows.append({"name": "gpu/mat3/soa/1048576", "regressions": [], "checks": {}})
        summary = f"compare: 5 benchmarks, {len(regressions)} regressions"
        path = os.path.join(self.root, "..", f"{os.path.basename(self.root)}-verdict.json")
        return fx.write(path, {"summary": summary, "checks": [], "rows": rows})

    def landings(self, *args):
        return subprocess.run(
            [*fx.tool_command("landings"), *map(str, args)],
            cwd=self.root,
            capture_output=True,
            text=True,
            env=dict(fx.tool_env(), **GIT_ENV),
            timeout=60,
        )

    def record_only(self, commit, more=None, *extra):
        """`rotbench-tools landings record` of `commit`, gated against the newest landing with a
        verdict of no regression, without committing the ledger it writes."""
        counts, jit = self.side(more)
        return self.landings(
            "record", "--commit", commit, "--counts", counts, "--jit", jit,
            "--against", self.reference(), "--verdict", self.verdict(), *extra,
        )  # fmt: skip

    def record(self, more=None, regressions=(), accept=None, status=0, context=None):
        """Record HEAD as record-landing.sh does: gated against the newest landing (where there
        is one), then committed on top of it. Returns the recorded commit."""
        head = self.git("rev-parse", "HEAD")
        counts, jit = self.side(more, context)
        args = ["record", "--commit", head, "--counts", counts, "--jit", jit]
        if os.path.exists(os.path.join(self.root, LEDGER)):
            args += ["--against", self.reference(), "--verdict", self.verdict(regressions)]
        if accept:
            args += ["--accept", accept]
        result = self.landings(*args)
        self.assertEqual(result.returncode, status, result.stdout + result.stderr)
        if status == 0:
            self.git("add", LEDGER)
            self.git("commit", "-q", "-m", f"Record the landing of {head[:12]}")
        return head, result

    def reference(self) -> str:
        result = self.landings("reference")
        self.assertEqual(result.returncode, 0, result.stderr)
        return result.stdout.strip()

    def assert_broken(self, problem):
        """`reference` refuses the ledger: exit 2, one stderr line naming the problem."""
        result = self.landings("reference")
        self.assertEqual(result.returncode, 2, result.stdout + result.stderr)
        self.assertEqual(len(result.stderr.splitlines()), 1, result.stderr)
        self.assertIn(problem, result.stderr)
        return result


class Reference(Repository):
    def test_no_ledger_says_how_to_start_one(self):
        result = self.assert_broken("records no landing")
        self.assertIn("record-landing.sh", result.stderr)

    def test_the_reference_is_the_newest_landing_and_says_why(self):
        first, _ = self.record()
        self.assertEqual(self.reference(), first)
        second_code = self.land_code("second")
        # Work on top of the landing does not move the reference: only a record does.
        self.land_code("third, not landed")
        self.assertEqual(self.reference(), first)
        self.git("reset", "-q", "--hard", second_code)
        second, _ = self.record()
        self.assertEqual(self.reference(), second)
        stderr = self.landings("reference").stderr
        self.assertIn(f"reference {second[:12]}: the newest of 2 landings", stderr)
        self.assertIn(f"creep anchor {first[:12]} (the first landing recorded)", stderr)

    def test_a_rewritten_landing_is_found(self):
        first, _ = self.record()
        self.land_code("second")
        self.record()
        self.land_code("third")
        path = os.path.join(self.root, LEDGER)
        with open(path, encoding="utf-8") as handle:
            ledger = json.load(handle)
        ledger["landings"][0]["counts"]["gpu/mat3/soa/1048576"]["instr"] *= 2
        self.write(LEDGER, ledger)
        self.git("commit", "-q", "-am", "a third code change that also edits the ledger")
        self.assert_broken(f"changed landing 0 ({first[:12]})")

    def test_a_landing_recorded_beside_other_changes_is_refused(self):
        self.record()
        self.land_code("second")
        result = self.record_only(self.git("rev-parse", "HEAD"))
        self.assertEqual(result.returncode, 0, result.stderr)
        self.write("src/kernel.txt", "changed in the recording commit")
        self.git("commit", "-q", "-am", "record and change code at once")
        self.assert_broken("changes src/kernel.txt")

    def test_a_landing_not_recorded_on_top_of_its_commit_is_refused(self):
        self.record()
        landed = self.land_code("second")
        result = self.record_only(landed)
        self.assertEqual(result.returncode, 0, result.stderr)
        with open(os.path.join(self.root, LEDGER), encoding="utf-8") as handle:
            ledger = handle.read()
        self.git("checkout", "-q", LEDGER)
        self.land_code("third")
        self.write(LEDGER, ledger)
        self.git("commit", "-q", "-am", "record the commit before last")
        self.assert_broken(f"records {landed[:12]}, which is not its parent")

    def test_recording_anything_but_head_is_refused(self):
        self.record()
        older = self.git("rev-parse", "HEAD~1")
        counts, jit = self.side()
        result = self.landings("record", "--commit", older, "--counts", counts, "--jit", jit)
        fx.assert_bad_input(self, result, LEDGER)
        self.assertIn("is not HEAD", result.stderr)

    def test_counts_made_more_by_hand_are_found(self):
        """An entry whose counts grew, with a verdict of no regression and no acceptance."""
        self.record()
        self.land_code("second")
        result = self.record_only(
            self.git("rev-parse", "HEAD"), {"quat_fast": 1.05}, "--threshold", "1"
        )
        self.assertEqual(result.returncode, 0, result.stderr)
        self.git("commit", "-q", "-am", "record")
        self.assert_broken("counts MORE than")


class Gated(Repository):
    def test_a_regression_is_refused_unless_accepted_and_the_acceptance_is_printed(self):
        self.record()
        self.land_code("slower")
        _, result = self.record(
            more={"quat_fast": 1.03}, regressions=["gpu/quat_fast/soa/1048576"], status=2
        )
        self.assertIn("refusing to record", result.stderr)
        self.assertIn("the gate fails it against", result.stderr)
        self.assertIn("--accept REASON", result.stderr)
        self.assertEqual(len(result.stderr.splitlines()), 1)
        slower, _ = self.record(
            more={"quat_fast": 1.03},
            regressions=["gpu/quat_fast/soa/1048576"],
            accept="a branch that every input takes now",
        )
        self.assertEqual(self.reference(), slower)
        stderr = self.landings("reference").stderr
        self.assertIn("accepted with a regression: a branch that every input takes now", stderr)
        self.assertIn(f"creep anchor {slower[:12]} (accepted: a branch", stderr)

    def test_three_landings_of_0_8_percent_fail_at_the_third(self):
        self.record()
        for step in (1, 2, 3):
            self.land_code(f"creep {step}")
            more = {"quat_fast": 1.008**step}
            counts, jit = self.side(more, name=f"creep{step}")
            creep = self.landings("creep", "--counts", counts, "--jit", jit)
            if step < 3:
                self.assertEqual(creep.returncode, 0, creep.stdout + creep.stderr)
                self.record(more=more)  # each step is +0.8%, below the gate's 1%
            else:
                self.assertEqual(creep.returncode, 1, creep.stdout + creep.stderr)
                self.assertIn("crept more than 2% since the anchor", creep.stdout)
                self.assertIn("gpu/quat_fast/soa/1048576: instr", creep.stdout)
                self.assertIn("+2.42%", creep.stdout)  # 1.008^3 - 1
                self.assertNotIn("gpu/mat3", creep.stdout)
                _, result = self.record(more=more, status=2)
                self.assertIn("crept more than 2%", result.stderr)

    def test_creep_on_another_machine_cannot_decide(self):
        self.record()
        counts, jit = self.side({"quat_fast": 1.1}, context={"rotbench_cpu_model": "Other CPU"})
        result = self.landings("creep", "--counts", counts, "--jit", jit)
        self.assertEqual(result.returncode, 0, result.stderr)
        self.assertIn("cannot decide", result.stdout)
        self.assertIn("rotbench_cpu_model 'Other CPU'", result.stdout)


class CheckReference(Repository):
    def test_the_ledger_must_describe_its_code(self):
        landed, _ = self.record()
        same = self.side(name="same")
        result = self.landings(
            "check-reference", "--commit", landed, "--counts", same[0], "--jit", same[1]
        )
        self.assertEqual(result.returncode, 0, result.stdout + result.stderr)
        self.assertIn("agree", result.stdout)
        for factor in (1.03, 0.97):  # more or fewer: either way not the code the ledger names
            other = self.side({"mat3": factor}, name=f"other{factor}")
            result = self.landings(
                "check-reference", "--commit", landed, "--counts", other[0], "--jit", other[1]
            )
            self.assertEqual(result.returncode, 1, result.stdout + result.stderr)
            self.assertIn("are not those of its code", result.stdout)


class Plot(Repository):
    def test_plot_writes_a_png_of_every_landing_and_the_tree(self):
        self.record()
        self.land_code("second")
        self.record(more={"mat3": 1.005})
        counts, jit = self.side({"mat3": 1.01}, name="tree")
        out = os.path.join(self.root, "history.png")
        result = self.landings("plot", "--out", out, "--counts", counts, "--jit", jit)
        self.assertEqual(result.returncode, 0, result.stderr)
        self.assertIn("over 3 points", result.stdout)
        with open(out, "rb") as handle:
            self.assertEqual(handle.read(8), b"\x89PNG\r\n\x1a\n")


if __name__ == "__main__":
    unittest.main()
