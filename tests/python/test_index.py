"""rotbench-tools index: a report is current while the files it measured are as at the clean commit
its runs name and its Mesa package is the one setup.sh pins; stale otherwise, saying why; the
plan orders reports after what they read. In a scratch git repository, through the CLI."""
from __future__ import annotations

import os
import subprocess
import tempfile
import unittest

import fixtures as fx

GIT_ENV = {
    "GIT_AUTHOR_NAME": "t",
    "GIT_AUTHOR_EMAIL": "t@example.com",
    "GIT_COMMITTER_NAME": "t",
    "GIT_COMMITTER_EMAIL": "t@example.com",
}

REPORTS = """
[measured]
device = ["shaders", "src/kernels"]

[[report]]
name = "reference"
pages = ["results/ref/REPORT.md"]
question = "Which is fastest?"
command = "bash scripts/reference-reports.sh"
runs = ["results/ref/*.json"]
measured = "device"
minutes = 16

[[report]]
name = "catalogue"
pages = ["results/catalogue/CATALOGUE.md"]
question = "Does the catalogue hold its bounds?"
command = "bash scripts/catalogue-reports.sh"
runs = ["results/catalogue/*.json"]
measured = "device"
after = ["reference"]
minutes = 18

[[report]]
name = "old"
archived = true
pages = ["results/archive/old/OLD.md"]
question = "What did we try?"
command = "bash scripts/old.sh"
commit = "OLD_COMMIT"
runs = ["results/archive/old/*.json"]
measured = "device"
conclusion = "It did not pay."

[[input]]
path = "results/baseline/"
what = "the gate's ledger"
"""


class Index(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.TemporaryDirectory()
        self.addCleanup(self.tmp.cleanup)
        self.root = self.tmp.name
        self.git("init", "-q")
        for path, text in {
            "shaders/a.comp": "void main() {}\n",
            "src/kernels/table.cpp": "// table\n",
            "docs/notes.md": "notes\n",
            "scripts/setup.sh": 'fetch x "sid" "mesa-vulkan-drivers=26.2.6-1" 1\n',
            "scripts/old.sh": "echo the old experiment\n",
        }.items():
            self.write(path, text)
        # The archived experiment's code, then its leaving: what made it stays in history.
        self.old = self.commit("code")
        self.git("rm", "-q", "scripts/old.sh")
        self.reports = REPORTS.replace("OLD_COMMIT", self.old)
        self.write("results/reports.toml", self.reports)
        self.write("results/archive/old/NOTES.md", "# The old experiment\n")
        self.commit("reports")

    def git(self, *args):
        return subprocess.run(
            ["git", *args],
            cwd=self.root,
            check=True,
            capture_output=True,
            text=True,
            env=dict(os.environ, **GIT_ENV),
        ).stdout.strip()

    def write(self, path, text):
        full = os.path.join(self.root, path)
        os.makedirs(os.path.dirname(full), exist_ok=True)
        with open(full, "w", encoding="utf-8") as f:
            f.write(text)

    def commit(self, message):
        self.git("add", "-A")
        self.git("commit", "-q", "-m", message)
        return self.git("rev-parse", "--short=12", "HEAD")

    def run_of(self, folder, commit, driver="Mesa 26.2.6-1 (LLVM 22.1.8)", package=None):
        specs = fx.suite(kernels=("mat3",), families=("gpu",), layouts=("soa",))
        context = {"rotbench_git_commit": commit, "rotbench_driver_info": driver}
        if package:
            context["rotbench_driver_package"] = package
        doc, _ = fx.build(specs, reps=3, context=context)
        os.makedirs(os.path.join(self.root, "results", folder), exist_ok=True)
        fx.write(os.path.join(self.root, "results", folder, "run.json"), doc)

    def serve(self, version):
        """What `apt-cache policy mesa-vulkan-drivers` answers the index: apt's candidate."""
        fake = os.path.join(self.root, ".bin", "apt-cache")
        self.write(".bin/apt-cache", f"#!/bin/sh\necho '  Candidate: {version}'\n")
        os.chmod(fake, 0o755)

    def index(self, *args):
        path = os.path.join(self.root, ".bin") + os.pathsep + os.environ["PATH"]
        result = subprocess.run(
            [*fx.tool_command("index"), *args],
            cwd=self.root,
            capture_output=True,
            text=True,
            env=dict(fx.tool_env(), PATH=path, **GIT_ENV),
            timeout=60,
        )
        return result

    def states(self):
        result = self.index()
        self.assertEqual(result.returncode, 0, result.stderr)
        with open(os.path.join(self.root, "results", "README.md"), encoding="utf-8") as f:
            rows = [line for line in f if line.startswith("| ") and ": [" in line]
        return {row.split(":")[0][2:]: row.rstrip(" |\n").rsplit(" | ", 1)[1] for row in rows}

    def test_current_then_stale_when_a_measured_file_changes(self):
        code = self.git("rev-parse", "--short=12", "HEAD")
        self.run_of("ref", code)
        self.run_of("catalogue", code)
        self.commit("measure")
        self.assertEqual(self.states(), {"reference": "current", "catalogue": "current"})
        self.write("docs/notes.md", "more notes\n")  # not measured: still current
        self.commit("docs")
        self.assertEqual(self.states()["reference"], "current")
        self.write("shaders/a.comp", "void main() { }\n")
        self.commit("shader")
        self.assertEqual(self.states()["reference"], "stale: changed since: shaders")

    def test_a_dirty_commit_and_another_mesa_package_are_stale(self):
        code = self.git("rev-parse", "--short=12", "HEAD")
        self.run_of("ref", code + "-dirty")
        self.run_of("catalogue", code, driver="Mesa 26.2.6-2 (LLVM 22.1.8)")
        self.commit("measure")
        states = self.states()
        self.assertIn("uncommitted changes", states["reference"])
        self.assertIn(
            "ran on Mesa 26.2.6-2; scripts/setup.sh installs 26.2.6-1", states["catalogue"]
        )

    def test_the_system_mesa_is_current_while_apt_serves_the_package_it_ran_on(self):
        code = self.git("rev-parse", "--short=12", "HEAD")
        system = "Mesa 22.3.6 (LLVM 15.0.6)"  # no Debian revision: the run names its package
        self.run_of("ref", code, driver=system, package="mesa-vulkan-drivers 22.3.6-1+deb12u2")
        self.run_of("catalogue", code, driver=system)
        self.write(".gitignore", ".bin/\n")
        self.commit("measure")
        self.serve("22.3.6-1+deb12u2")
        states = self.states()
        self.assertEqual(states["reference"], "current")
        self.assertEqual(
            states["catalogue"],
            "stale: its runs on the system's Mesa 22.3.6 name no mesa-vulkan-drivers package",
        )
        self.serve("22.3.6-1+deb12u3")  # a security update: a fresh machine gets another
        self.assertEqual(
            self.states()["reference"],
            "stale: ran on mesa-vulkan-drivers 22.3.6-1+deb12u2; a fresh machine gets "
            "22.3.6-1+deb12u3",
        )

    def test_archived_reports_keep_their_conclusion_apart(self):
        self.states()
        with open(os.path.join(self.root, "results", "README.md"), encoding="utf-8") as f:
            text = f.read()
        archived = text.split("## Archived experiments", 1)[1]
        self.assertIn("### old", archived)
        self.assertIn("It did not pay.", text)
        self.assertIn("[NOTES.md](archive/old/NOTES.md)", archived)
        again = f"git worktree add ../old {self.old} && cd ../old && bash scripts/old.sh"
        self.assertIn(f"Made at {self.old}: `{again}` (", archived)
        self.assertIn("`results/baseline/`: the gate's ledger", text)

    def test_an_archived_report_needs_its_commit_and_its_notes(self):
        self.write("results/reports.toml", self.reports.replace(f'commit = "{self.old}"\n', ""))
        result = self.index()
        fx.assert_bad_input(self, result, "results/reports.toml")
        self.assertIn("archived report 'old' names no commit", result.stderr)
        self.write("results/reports.toml", self.reports)
        os.unlink(os.path.join(self.root, "results/archive/old/NOTES.md"))
        result = self.index()
        fx.assert_bad_input(self, result, "results/reports.toml")
        self.assertIn("has no results/archive/old/NOTES.md", result.stderr)

    def test_check_fails_on_an_archived_report_this_history_cannot_make_again(self):
        self.states()
        self.commit("index")
        self.assertEqual(self.index("--check").returncode, 0)
        for old, new, says in [
            (self.old, "0" * 12, f"its commit {'0' * 12} is not in this history"),
            (
                "bash scripts/old.sh",
                "bash scripts/older.sh",
                f"its commit {self.old} has no scripts/older.sh",
            ),
        ]:
            self.write("results/reports.toml", self.reports.replace(old, new))
            result = self.index("--check")
            self.assertEqual(result.returncode, 1, result.stdout + result.stderr)
            self.assertIn(f"rotbench-tools index: old: archived: {says}", result.stdout)
            self.index()
            with open(os.path.join(self.root, "results", "README.md"), encoding="utf-8") as f:
                self.assertIn(f"Not from this history: {says}.", f.read())

    def test_check_fails_on_an_index_that_is_not_what_the_tree_gives(self):
        code = self.git("rev-parse", "--short=12", "HEAD")
        self.run_of("ref", code)
        self.run_of("catalogue", code)
        self.states()
        self.commit("measure and index")
        self.assertEqual(self.index("--check").returncode, 0)
        self.write("src/kernels/table.cpp", "// table, changed\n")
        result = self.index("--check")
        self.assertEqual(result.returncode, 1, result.stdout)
        self.assertIn("stale reports: reference, catalogue", result.stdout)

    def test_a_report_outside_its_place_in_the_layout_is_refused(self):
        for old, new, named in [
            ('"results/archive/old/OLD.md"', '"results/old/OLD.md"', "results/old/OLD.md"),
            ('"results/ref/REPORT.md"', '"results/archive/ref/REPORT.md"', "archive/ref"),
            ('path = "results/baseline/"', 'path = "results/worst.json"', "results/worst.json"),
        ]:
            self.write("results/reports.toml", self.reports.replace(old, new))
            fx.assert_bad_input(self, self.index(), named)

    def test_plan_puts_each_report_after_what_it_reads(self):
        result = self.index("--plan", "catalogue", "reference")
        self.assertEqual(result.returncode, 0, result.stderr)
        names = [line.split("\t")[0] for line in result.stdout.splitlines()]
        self.assertEqual(names, ["reference", "catalogue"])
        everything = self.index("--plan").stdout.splitlines()
        self.assertEqual([line.split("\t")[0] for line in everything], ["reference", "catalogue"])
        fx.assert_bad_input(self, self.index("--plan", "nosuch"), "results/reports.toml")

    def test_plan_without_names_is_the_stale_reports_and_those_that_read_them(self):
        code = self.git("rev-parse", "--short=12", "HEAD")
        self.run_of("ref", code)
        self.run_of("catalogue", code)
        self.commit("measure")
        result = self.index("--plan")
        self.assertEqual(result.returncode, 0, result.stderr)
        self.assertEqual(result.stdout, "")  # every report current: nothing to remake
        self.run_of("ref", code + "-dirty")  # stale; the catalogue reads it, so comes after
        plan = [line.split("\t")[0] for line in self.index("--plan").stdout.splitlines()]
        self.assertEqual(plan, ["reference", "catalogue"])
        self.run_of("ref", code)
        self.run_of("catalogue", code + "-dirty")  # stale; nothing reads it
        plan = [line.split("\t")[0] for line in self.index("--plan").stdout.splitlines()]
        self.assertEqual(plan, ["catalogue"])

    def test_without_a_build_it_judges_by_the_tree_and_says_so(self):
        code = self.git("rev-parse", "--short=12", "HEAD")
        self.run_of("ref", code)
        self.run_of("catalogue", code)
        self.commit("measure")
        self.write("src/kernels/table.cpp", "// table, changed\n")
        result = self.index("--check")
        self.assertIn("reference: judged by the tree rule: it has no fingerprint", result.stderr)
        self.assertIn("rotbench-tools index: reference: changed since: src/kernels", result.stdout)
        self.write(
            "results/reports.toml",
            self.reports.replace(
                "minutes = 16\n", 'minutes = 16\nfingerprint = "results/ref/FINGERPRINT.toml"\n'
            ),
        )
        self.write("results/ref/FINGERPRINT.toml", 'commits = ["%s"]\n[digests]\n' % code)
        result = self.index("--check", "--build", "build/none")
        self.assertIn("reference: judged by the tree rule: no build at build/none", result.stderr)
        self.assertIn("rotbench-tools index: reference: changed since: src/kernels", result.stdout)


if __name__ == "__main__":
    unittest.main()
