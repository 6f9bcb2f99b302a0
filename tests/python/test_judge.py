""".ci/run's hand-over: the gate's judge is the reference's, not the change's.

Each test builds a repository whose first commit holds this checkout's .ci/run, scripts/ and
tools/ (the reference), then commits a change on top that loosens the judge, and runs the real
scripts in it: `.ci/run judge` must name the reference's copy, and that copy's
scripts/gate-judge.sh must fail a +1.6% count that the loosened judge lets through. Then
scripts/record-landing.sh must refuse, before any build, a landing that changes .ci/run.
"""
from __future__ import annotations

import os
import re
import shutil
import subprocess

import fixtures as fx
import test_landings as tl

LOOSENED = 'default=0.50,\n        help="relative increase of an exact count'


class HandOver(tl.Repository):
    def setUp(self):
        super().setUp()
        shutil.copytree(os.path.join(fx.REPO, ".ci"), os.path.join(self.root, ".ci"))
        for folder in ("scripts", "tools"):
            shutil.copytree(
                os.path.join(fx.REPO, folder),
                os.path.join(self.root, folder),
                ignore=shutil.ignore_patterns("__pycache__", "*.egg-info"),
            )
        self.git("add", "-A")
        self.git("commit", "-q", "-m", "the gate")
        self.gate_commit = self.git("rev-parse", "HEAD")

    def run_in_root(self, *command, env=None):
        return subprocess.run(
            list(command),
            cwd=self.root,
            capture_output=True,
            text=True,
            env=dict(os.environ, **tl.GIT_ENV, **(env or {})),
            timeout=120,
        )

    def loosen_the_judge(self):
        """The change: rotbench-tools compare's count threshold from 0.01 to 0.50, committed."""
        path = os.path.join(self.root, "tools/rotbench_tools/compare.py")
        with open(path, encoding="utf-8") as f:
            text = f.read()
        text, n = re.subn(
            r'default=0\.01,\n        help="relative increase of an exact count', LOOSENED, text
        )
        self.assertEqual(n, 1, "compare.py's --count-threshold has moved")
        with open(path, "w", encoding="utf-8") as f:
            f.write(text)
        self.git("commit", "-q", "-am", "Loosen the count threshold")

    def judge(self, *base):
        result = self.run_in_root("bash", ".ci/run", "judge", *base)
        self.assertEqual(result.returncode, 0, result.stderr)
        commit, folder = result.stdout.split()
        return commit, folder, result

    def sides(self, more):
        """base-*.json and new-*.json in a gate folder, the new side `more` on quat_fast."""
        folder = os.path.join(self.root, "build", "gate-test")
        os.makedirs(folder, exist_ok=True)
        for name, factor in (("base", None), ("new", more)):
            fx.write(os.path.join(folder, f"{name}-counts.json"), fx.counts(self.specs, factor))
            fx.write(os.path.join(folder, f"{name}-jit.json"), fx.jit_counts(self.specs, factor))
        return folder

    def verdict_of(self, judge_folder, gate_dir):
        script = os.path.join(judge_folder, "scripts", "gate-judge.sh")
        return self.run_in_root(
            "bash", script, "--reference", self.gate_commit, "--counts-only",
            "--out", os.path.join(gate_dir, os.path.basename(judge_folder) + "-judge"),
            env={"GATE_DIR": gate_dir},
        )  # fmt: skip

    def test_the_reference_judges_a_change_that_loosens_its_own_judge(self):
        self.loosen_the_judge()
        commit, folder, _ = self.judge("--base", self.gate_commit)
        self.assertEqual(commit, self.gate_commit)
        self.assertEqual(folder, f"build/gate/judge-{self.gate_commit[:12]}")
        with open(os.path.join(self.root, folder, "tools/rotbench_tools/compare.py")) as f:
            self.assertNotIn(LOOSENED, f.read())
        gate_dir = self.sides({"quat_fast": 1.016})
        landed = self.verdict_of(os.path.join(self.root, folder), gate_dir)
        self.assertEqual(landed.returncode, 1, landed.stdout + landed.stderr)
        self.assertIn("counts MORE", landed.stdout)
        own = self.verdict_of(self.root, gate_dir)
        self.assertEqual(own.returncode, 0, own.stdout + own.stderr)

    def test_without_base_the_newest_landing_judges(self):
        self.record()
        newest = self.gate_commit
        self.loosen_the_judge()
        commit, folder, _ = self.judge()
        self.assertEqual(commit, newest)
        self.assertTrue(os.path.isfile(os.path.join(self.root, folder, "scripts/gate-judge.sh")))

    def test_a_reference_older_than_the_hand_over_is_judged_by_the_tree_and_says_so(self):
        self.git("rm", "-q", "scripts/gate-judge.sh")
        self.git("commit", "-q", "-m", "a gate without its judge")
        older = self.git("rev-parse", "HEAD")
        self.git("revert", "--no-edit", "HEAD")
        commit, folder, result = self.judge("--base", older)
        self.assertEqual((commit, folder), (older, "."))
        self.assertIn("predates the judge's hand-over", result.stderr)

    def test_a_base_that_names_no_commit_is_one_line_and_exit_2(self):
        result = self.run_in_root("bash", ".ci/run", "judge", "--base", "no-such-commit")
        self.assertEqual(result.returncode, 2, result.stdout + result.stderr)
        self.assertEqual(len(result.stderr.splitlines()), 1, result.stderr)
        self.assertIn("'no-such-commit' names no commit", result.stderr)

    def test_recording_a_landing_that_changes_ci_run_is_refused_before_any_build(self):
        self.record()
        landed = self.gate_commit
        with open(os.path.join(self.root, ".ci/run"), "a", encoding="utf-8") as f:
            f.write("exit 0\n")
        self.git("commit", "-q", "-am", "Skip the gate")
        result = self.run_in_root("bash", "scripts/record-landing.sh")
        self.assertEqual(result.returncode, 2, result.stdout + result.stderr)
        self.assertEqual(len(result.stderr.splitlines()), 1, result.stderr)
        self.assertIn(f"changes .ci/run, the one file CI takes from a change, since the "
                      f"landing {landed[:12]}", result.stderr)  # fmt: skip
        self.assertFalse(os.path.exists(os.path.join(self.root, "build", "record")))
