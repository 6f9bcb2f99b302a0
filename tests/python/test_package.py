"""The tools as a package: `pip install .` into a fresh virtual environment gives one command,
`rotbench-tools`, whose subcommands are every command module of the package, each the same
program as the checkout's, at the version CMakeLists.txt declares; `--help` lists them in one
line each, and each has its own."""
from __future__ import annotations

import os
import re
import shutil
import subprocess
import sys
import tempfile
import tomllib
import unittest

import fixtures as fx
from rotbench_tools import __main__ as commands

PYPROJECT = os.path.join(fx.REPO, "pyproject.toml")


def cmake_version() -> str:
    with open(os.path.join(fx.REPO, "CMakeLists.txt"), encoding="utf-8") as f:
        found = re.search(r"project\(rotbench VERSION ([0-9.]+)", f.read())
    return found.group(1) if found else ""


class Package(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        with open(PYPROJECT, "rb") as f:
            cls.project = tomllib.load(f)["project"]
        cls.tmp = tempfile.TemporaryDirectory()
        # What pip reads, copied: a build leaves build/ and *.egg-info beside its sources.
        source = os.path.join(cls.tmp.name, "source")
        for path in ("pyproject.toml", "tools", os.path.join("docs", "tools.md")):
            copy = shutil.copytree if os.path.isdir(os.path.join(fx.REPO, path)) else shutil.copy
            os.makedirs(os.path.dirname(os.path.join(source, path)), exist_ok=True)
            copy(os.path.join(fx.REPO, path), os.path.join(source, path))
        venv = os.path.join(cls.tmp.name, "venv")
        # Debian's numpy, scipy and matplotlib, and its setuptools to build with: no index.
        subprocess.run(
            [fx.PYTHON, "-m", "venv", "--system-site-packages", venv], check=True, timeout=120
        )
        cls.bin = os.path.join(venv, "bin")
        env = dict(os.environ)
        env.pop("PYTHONPATH", None)  # the installed package, not the checkout's
        cls.env = env
        cls.install = subprocess.run(
            [os.path.join(cls.bin, "pip"), "install", "--no-index", "--no-build-isolation"]
            + ["--disable-pip-version-check", "--quiet", source],
            capture_output=True,
            text=True,
            timeout=300,
            env=env,
        )

    @classmethod
    def tearDownClass(cls):
        cls.tmp.cleanup()

    def installed(self, *argv):
        """The installed `rotbench-tools ARGV...`, away from the checkout's package."""
        return subprocess.run(
            [os.path.join(self.bin, "rotbench-tools"), *argv],
            capture_output=True,
            text=True,
            timeout=60,
            env=self.env,
        )

    def test_installs_offline(self):
        self.assertEqual(self.install.returncode, 0, self.install.stdout + self.install.stderr)

    def test_version_is_the_one_of_cmakelists(self):
        self.assertEqual(self.project["version"], cmake_version())

    def test_the_package_installs_one_command(self):
        self.assertEqual(self.project["scripts"], {"rotbench-tools": "rotbench_tools.__main__:run"})
        self.assertTrue(os.access(os.path.join(self.bin, "rotbench-tools"), os.X_OK))
        scripts = {f for f in os.listdir(self.bin) if f.startswith("rotbench")}
        self.assertEqual(scripts, {"rotbench-tools"})

    def test_every_command_of_the_package_is_a_subcommand(self):
        folder = os.path.join(fx.TOOLS, "rotbench_tools")
        modules = set()
        for name in os.listdir(folder):
            with open(os.path.join(folder, name), encoding="utf-8") as f:
                if name.endswith(".py") and "\nrun = rj.command(" in f.read():
                    modules.add(name[:-3])
        self.assertEqual(modules, {module for module, _ in commands.COMMANDS.values()})

    def test_help_lists_every_command_in_one_line_and_each_has_its_own(self):
        listed = self.installed("--help")
        self.assertEqual(listed.returncode, 0, listed.stderr)
        for name, (_, line) in commands.COMMANDS.items():
            self.assertEqual(
                [row for row in listed.stdout.splitlines() if row.split()[:1] == [name]],
                [f"  {name:<{max(map(len, commands.COMMANDS))}}  {line}"],
            )
            own = fx.run_tool(name, "--help")
            self.assertEqual(own.returncode, 0, own.stderr)
            self.assertTrue(own.stdout.startswith(f"usage: rotbench-tools {name} "), own.stdout)

    def test_the_docs_table_every_command(self):
        with open(os.path.join(fx.REPO, "docs", "tools.md"), encoding="utf-8") as f:
            rows = [line for line in f if line.startswith("| `")]
        for name in commands.COMMANDS:
            self.assertTrue(any(f"`{name}`" in row.split(" | ")[0] for row in rows), name)

    def test_an_unknown_command_is_one_line_and_exit_2(self):
        for argv in (["no-such-command"], []):
            result = self.installed(*argv)
            self.assertEqual(result.returncode, 2, result.stderr)
            self.assertEqual(len(result.stderr.splitlines()), 1, result.stderr)
            self.assertTrue(result.stderr.startswith("rotbench-tools: "), result.stderr)
            self.assertIn("--help", result.stderr)

    def test_installed_compare_judges_as_the_checkout_does(self):
        specs = fx.suite(kernels=("mat3",), families=("gpu",), layouts=("soa",))
        base = fx.write(os.path.join(self.tmp.name, "base.json"), fx.build(specs, seed=1)[0])
        slow = fx.build(specs, seed=2, slow={"mat3": 0.5})[0]
        new = fx.write(os.path.join(self.tmp.name, "new.json"), slow)
        installed = self.installed("compare", base, new)
        checkout = fx.run_tool("compare", base, new)
        self.assertEqual(installed.returncode, 1, installed.stderr)  # mat3 at half its speed
        self.assertEqual(installed.returncode, checkout.returncode)
        self.assertEqual(installed.stdout, checkout.stdout)

    def test_installed_tool_reports_bad_input_in_one_line(self):
        missing = os.path.join(self.tmp.name, "missing.json")
        result = self.installed("report", missing, "--out", self.tmp.name)
        fx.assert_bad_input(self, result, missing)
        self.assertTrue(result.stderr.startswith("rotbench-tools report: "), result.stderr)


if __name__ == "__main__":
    sys.exit(unittest.main())
