"""scripts/committed-tree.sh, sourced as every script that writes into results/ sources it: a
tree with uncommitted changes is refused before any work, unless --allow-dirty."""
from __future__ import annotations

import os
import shutil
import subprocess
import tempfile
import unittest

import fixtures as fx

SCRIPT = """set -euo pipefail
cd "$(dirname "$0")/.."
source scripts/committed-tree.sh "$@"
set -- "${script_args[@]}"
echo "measuring with: $*"
"""


class CommittedTree(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.TemporaryDirectory()
        self.addCleanup(self.tmp.cleanup)
        self.root = self.tmp.name
        os.makedirs(os.path.join(self.root, "scripts"))
        shutil.copy(os.path.join(fx.REPO, "scripts", "committed-tree.sh"), self.path("scripts"))
        with open(self.path("scripts", "measure.sh"), "w") as handle:
            handle.write(SCRIPT)
        with open(self.path("kernel.glsl"), "w") as handle:
            handle.write("landed\n")
        for args in (["init", "-q"], ["add", "-A"], ["commit", "-q", "-m", "landed"]):
            self.git(*args)

    def path(self, *names):
        return os.path.join(self.root, *names)

    def git(self, *args):
        env = dict(
            os.environ,
            GIT_AUTHOR_NAME="t",
            GIT_AUTHOR_EMAIL="t@example.invalid",
            GIT_COMMITTER_NAME="t",
            GIT_COMMITTER_EMAIL="t@example.invalid",
        )
        subprocess.run(["git", *args], cwd=self.root, check=True, env=env)

    def measure(self, *args):
        return subprocess.run(
            ["bash", self.path("scripts", "measure.sh"), *args],
            capture_output=True,
            text=True,
            timeout=30,
        )

    def test_a_clean_tree_runs_with_its_arguments(self):
        result = self.measure("--points", "1Mi")
        self.assertEqual(result.returncode, 0, result.stderr)
        self.assertEqual(result.stdout, "measuring with: --points 1Mi\n")

    def test_an_untracked_file_is_not_a_change_of_the_code(self):
        with open(self.path("notes.txt"), "w") as handle:
            handle.write("scratch\n")
        self.assertEqual(self.measure().returncode, 0)

    def test_a_changed_output_or_document_is_not_a_change_of_the_code(self):
        # What the report scripts rewrite as they go: the next script still measures.
        for name in ("results/REPORT.md", "docs/reference.md", "README.md"):
            os.makedirs(os.path.dirname(self.path(name)) or self.root, exist_ok=True)
            with open(self.path(name), "w") as handle:
                handle.write("made\n")
        self.git("add", "-A")
        self.git("commit", "-q", "-m", "outputs")
        for name in ("results/REPORT.md", "docs/reference.md", "README.md"):
            with open(self.path(name), "a") as handle:
                handle.write("remade\n")
        self.assertEqual(self.measure().returncode, 0, self.measure().stderr)

    def test_a_changed_file_is_refused_in_one_line(self):
        with open(self.path("kernel.glsl"), "a") as handle:
            handle.write("changed\n")
        result = self.measure("--points", "1Mi")
        self.assertEqual(result.returncode, 2)
        self.assertEqual(result.stdout, "")
        self.assertEqual(len(result.stderr.splitlines()), 1, result.stderr)
        self.assertIn("measure.sh: the tree has uncommitted changes", result.stderr)
        self.assertIn("--allow-dirty", result.stderr)
        allowed = self.measure("--allow-dirty", "--points", "1Mi")
        self.assertEqual(allowed.returncode, 0, allowed.stderr)
        self.assertEqual(allowed.stdout, "measuring with: --points 1Mi\n")
