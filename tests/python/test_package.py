"""The tools as a package: `pip install .` into a fresh virtual environment gives every console
script pyproject.toml declares, each the same program as the checkout's module, at the version
CMakeLists.txt declares."""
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

    def test_installs_offline(self):
        self.assertEqual(self.install.returncode, 0, self.install.stdout + self.install.stderr)

    def test_version_is_the_one_of_cmakelists(self):
        self.assertEqual(self.project["version"], cmake_version())

    def test_every_console_script_is_a_module_of_the_package(self):
        for script, target in self.project["scripts"].items():
            module, function = target.split(":")
            self.assertEqual(function, "run", script)
            self.assertEqual(script, "rotbench-" + module.split(".")[-1].replace("_", "-"))
            self.assertTrue(os.access(os.path.join(self.bin, script), os.X_OK), script)

    def test_every_command_of_the_package_is_a_console_script(self):
        folder = os.path.join(fx.TOOLS, "rotbench_tools")
        commands = set()
        for name in os.listdir(folder):
            with open(os.path.join(folder, name), encoding="utf-8") as f:
                if name.endswith(".py") and "\nrun = rj.console_script(" in f.read():
                    commands.add(f"rotbench_tools.{name[:-3]}:run")
        self.assertEqual(commands, set(self.project["scripts"].values()))

    def test_installed_compare_judges_as_the_checkout_does(self):
        specs = fx.suite(kernels=("mat3",), families=("gpu",), layouts=("soa",))
        base = fx.write(os.path.join(self.tmp.name, "base.json"), fx.build(specs, seed=1)[0])
        slow = fx.build(specs, seed=2, slow={"mat3": 0.5})[0]
        new = fx.write(os.path.join(self.tmp.name, "new.json"), slow)
        installed = subprocess.run(
            [os.path.join(self.bin, "rotbench-compare"), base, new],
            capture_output=True,
            text=True,
            timeout=60,
            env=self.env,
        )
        checkout = fx.run_tool("compare", base, new)
        self.assertEqual(installed.returncode, 1, installed.stderr)  # mat3 at half its speed
        self.assertEqual(installed.returncode, checkout.returncode)
        self.assertEqual(installed.stdout, checkout.stdout)

    def test_installed_tool_reports_bad_input_in_one_line(self):
        missing = os.path.join(self.tmp.name, "missing.json")
        result = subprocess.run(
            [os.path.join(self.bin, "rotbench-report"), missing, "--out", self.tmp.name],
            capture_output=True,
            text=True,
            timeout=60,
            env=self.env,
        )
        fx.assert_bad_input(self, result, missing)
        self.assertTrue(result.stderr.startswith("rotbench-report: "), result.stderr)


if __name__ == "__main__":
    sys.exit(unittest.main())
