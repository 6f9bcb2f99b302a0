"""The sanitized build's leak checking, both ways (src/sanitizer/runtime.cpp): a run with the
validation layer on and every driver loaded reports no leak, and the same run reports a leak that
rotbench's own code makes (the test hook ROTBENCH_TEST_LEAK_BYTES), attributed to rotbench's
frame; and no suppression in force names a symbol or the file of rotbench's program.

usage: test_sanitizers.py ROTBENCH_BINARY   (a binary of the debug preset)
"""
import os
import re
import subprocess
import sys
import unittest

BINARY = sys.argv.pop(1) if len(sys.argv) > 1 else "build/debug/rotbench"
LEAK_BYTES = 4099  # a size nothing else allocates
# One case with the layer on: the driver and the layer are loaded, used and torn down.
RUN = [BINARY, "run", "--kernels", "quat_fast", "--layouts", "soa", "--points", "1Ki"]
RUN += ["--no-cpu", "--validation", "--repetitions", "1", "--benchmark_min_time=0.001"]


def run(command, **env):
    # print_suppressions: LeakSanitizer lists the suppressions that matched after its report.
    environment = dict(os.environ, LSAN_OPTIONS="print_suppressions=1", **env)
    return subprocess.run(command, capture_output=True, text=True, timeout=300, env=environment)


class LeakChecking(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.clean = run(RUN)
        cls.leaky = run(RUN, ROTBENCH_TEST_LEAK_BYTES=str(LEAK_BYTES))

    def test_a_run_with_the_layer_reports_no_leak(self):
        self.assertEqual(self.clean.returncode, 0, self.clean.stderr[-3000:])
        self.assertNotIn("LeakSanitizer", self.clean.stderr)

    def test_every_listed_device_reports_no_leak(self):
        devices = run([BINARY, "devices"])
        self.assertEqual(devices.returncode, 0, devices.stderr[-3000:])
        self.assertNotIn("LeakSanitizer", devices.stderr)

    def test_rotbench_s_own_leak_is_reported_under_the_suppressions(self):
        err = self.leaky.stderr
        self.assertNotEqual(self.leaky.returncode, 0, err[-3000:])
        self.assertIn("ERROR: LeakSanitizer: detected memory leaks", err)
        report = re.search(
            rf"Direct leak of {LEAK_BYTES} byte\(s\) in 1 object\(s\)[^\n]*\n((?:\s+#.*\n)+)", err
        )
        self.assertIsNotNone(report, err[-3000:])
        # Its first frame above the allocator is rotbench's, named with its file.
        frames = report.group(1).splitlines()
        self.assertRegex(frames[1], r"leak_on_request.*src/sanitizer/runtime\.cpp", report.group(1))
        # Nothing else leaked: the only direct leak is the one asked for.
        self.assertEqual(len(re.findall(r"^Direct leak", err, re.M)), 1, err[-3000:])

    def test_no_suppression_names_rotbench(self):
        # The suppressions in force, as LeakSanitizer lists those that matched (the layer's).
        used = re.findall(
            r"^\s*\d+\s+\d+\s+(\S+)\s*$", self.leaky.stderr.split("Suppressions used:")[-1], re.M
        )
        self.assertTrue(used, self.leaky.stderr[-3000:])
        symbols = subprocess.run(
            ["nm", "--defined-only", "--demangle", BINARY],
            capture_output=True,
            text=True,
            check=True,
        ).stdout.splitlines()
        for pattern in used:
            with self.subTest(pattern=pattern):
                self.assertNotIn(pattern, os.path.realpath(BINARY))
                named = [s for s in symbols if pattern in s]
                self.assertEqual(named, [], f"suppression {pattern} names rotbench's symbols")


if __name__ == "__main__":
    unittest.main()
