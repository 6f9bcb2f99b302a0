"""rotbench as a dependency: `cmake --install` of a build into a temporary prefix, then
tests/consumer/ configured and built against that prefix alone and run on lavapipe.

Usage: test_consumer.py BUILD_DIR VERSION GENERATOR DRIVER_LIST

It checks the installed tree (cmake/Install.cmake), that the installed rotbench prints VERSION
and reads no driver list but the one ROTBENCH_DRIVERS names (never the checkout's DRIVER_LIST),
that the consumer's shader, compiled by rotbench_add_shader, keeps the bounds the installed
docs state (consumer.cpp), and that rotbench_add_kernel_test holds the consumer's declared kernel
to its bound: passing where it keeps it, failing, naming the bound, where it does not.
"""

import json
import os
import subprocess
import sys
import tempfile
import unittest

HERE = os.path.dirname(os.path.abspath(__file__))
SOURCE = os.path.dirname(os.path.dirname(HERE))
SPIRV_MAGIC = 0x07230203


def run(*command, env=None):
    result = subprocess.run(command, capture_output=True, text=True, env=env)
    if result.returncode != 0:
        raise AssertionError(
            f"{' '.join(command)} exited {result.returncode}:\n{result.stdout}\n{result.stderr}"
        )
    return result.stdout


class InstalledPrefix(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.TemporaryDirectory(prefix="rotbench-consumer-")
        cls.prefix = os.path.join(cls.tmp.name, "prefix")
        run("cmake", "--install", BUILD, "--prefix", cls.prefix)

    @classmethod
    def tearDownClass(cls):
        cls.tmp.cleanup()

    def installed(self, *parts):
        return os.path.join(self.prefix, *parts)

    def test_tree(self):
        for program in ("rotbench", "rotbench_trig_search", "rotbench_worst_case"):
            self.assertTrue(os.access(self.installed("bin", program), os.X_OK), program)
        library = sorted(
            f for f in os.listdir(os.path.join(SOURCE, "shaders/lib")) if f.endswith(".glsl")
        )
        self.assertEqual(sorted(os.listdir(self.installed("share/rotbench/glsl"))), library)
        self.assertEqual(
            sorted(os.listdir(self.installed("share/doc/rotbench"))), ["reference.md", "trig.md"]
        )
        for name in ("rotbenchConfig.cmake", "rotbenchConfigVersion.cmake", "rotbenchShader.cmake"):
            self.assertTrue(os.path.isfile(self.installed("share/rotbench/cmake", name)), name)

    def test_version(self):
        out = run(self.installed("bin/rotbench"), "--version")
        self.assertRegex(out, rf"^rotbench {VERSION.replace('.', '[.]')} \(commit [0-9a-z-]+\)$")

    def test_version_file_takes_only_the_same_minor_version(self):
        def configure(wanted):
            project = os.path.join(self.tmp.name, f"wants-{wanted}")
            os.makedirs(project, exist_ok=True)
            with open(os.path.join(project, "CMakeLists.txt"), "w") as f:
                f.write(
                    "cmake_minimum_required(VERSION 3.25)\nproject(wants NONE)\n"
                    f"find_package(rotbench {wanted} REQUIRED)\n"
                )
            command = ["cmake", "-S", project, "-B", os.path.join(project, "build")]
            command.append(f"-DCMAKE_PREFIX_PATH={self.prefix}")
            return subprocess.run(command, capture_output=True, text=True)

        major, minor, _ = VERSION.split(".")
        self.assertEqual(configure(f"{major}.{minor}").returncode, 0)
        later = configure(f"{major}.{int(minor) + 1}")
        self.assertNotEqual(later.returncode, 0)
        self.assertIn(f"version: {VERSION}", later.stderr)

    def devices(self, drivers):
        """The installed rotbench's `devices --json`, ROTBENCH_DRIVERS set to `drivers` (None:
        unset)."""
        env = {k: v for k, v in os.environ.items() if not k.startswith(("ROTBENCH_", "VK_"))}
        if drivers is not None:
            env["ROTBENCH_DRIVERS"] = drivers
        command = [self.installed("bin/rotbench"), "devices", "--json"]
        return subprocess.run(command, capture_output=True, text=True, env=env)

    def device_count(self, drivers):
        result = self.devices(drivers)
        self.assertEqual(result.returncode, 0, result.stderr)
        return len(json.loads(result.stdout))

    def test_reads_only_the_driver_list_it_is_given(self):
        # With no ROTBENCH_DRIVERS, as with an empty one: the loader's drivers alone, not the
        # checkout's list.
        alone = self.device_count(None)
        self.assertGreater(alone, 0)
        self.assertEqual(alone, self.device_count(""))
        if os.path.isfile(DRIVERS):
            with open(DRIVERS) as f:
                listed = json.load(f)
            if listed:
                self.assertGreater(self.device_count(DRIVERS), alone)
        # The list it reads: the one ROTBENCH_DRIVERS names, else the prefix's. A list it
        # cannot parse shows which it read.
        broken = os.path.join(self.tmp.name, "broken.json")
        with open(broken, "w") as f:
            f.write("not a driver list\n")
        result = self.devices(broken)
        self.assertNotEqual(result.returncode, 0)
        self.assertIn(f"cannot read the driver list '{broken}'", result.stderr)
        prefix_list = self.installed("share/rotbench/drivers.json")
        os.symlink(broken, prefix_list)
        try:
            result = self.devices(None)
            self.assertNotEqual(result.returncode, 0)
            self.assertIn(f"cannot read the driver list '{prefix_list}'", result.stderr)
        finally:
            os.remove(prefix_list)

    def test_consumer_keeps_the_documented_bounds(self):
        build = os.path.join(self.tmp.name, "consumer")
        run(
            "cmake",
            "-S",
            HERE,
            "-B",
            build,
            "-G",
            GENERATOR,
            f"-DCMAKE_PREFIX_PATH={self.prefix}",
            # Only the prefix: not rotbench's build tree through the user package registry.
            "-DCMAKE_FIND_USE_PACKAGE_REGISTRY=OFF",
        )
        run("cmake", "--build", build)
        with open(os.path.join(build, "rotbench_spirv/consumer.spv"), "rb") as f:
            self.assertEqual(int.from_bytes(f.read(4), "little"), SPIRV_MAGIC)
        env = dict(os.environ, XDG_RUNTIME_DIR=os.environ.get("XDG_RUNTIME_DIR", "/tmp"))
        out = run(
            os.path.join(build, "rotbench_consumer"), self.installed("share/doc/rotbench"), env=env
        )
        print(out)
        for function in ("portable_sin", "portable_atan2", "quat_rotate_fast"):
            self.assertRegex(out, rf"{function} +max .*: ok")
        # Its declared kernel through rotbench_add_kernel_test: kept, and the tight one broken.
        tests = subprocess.run(
            ["ctest", "--test-dir", build, "-V"], capture_output=True, text=True, env=env
        )
        self.assertEqual(tests.returncode, 0, tests.stdout[-3000:])
        self.assertRegex(tests.stdout, r"consumer_rotate \.+ +Passed")
        self.assertRegex(tests.stdout, r"gpu/consumer_tight/\w+/4096 failed: max error .* exceeds")


if __name__ == "__main__":
    BUILD, VERSION, GENERATOR, DRIVERS = sys.argv[1:5]
    del sys.argv[1:5]
    unittest.main(verbosity=2)
