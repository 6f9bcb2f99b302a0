"""`rotbench run --memory staged` against `--memory mapped` through the real binary, with the
validation layer on (any message fails the run): the path a discrete GPU takes, device-local
arrays copied from and to staging buffers around each run, forced on lavapipe's unified memory.
Each run's JSON says which memory it used; both hold the same cases, every one written and
within its bound, with the same errors, and the dumped outputs are the same bits.

usage: test_memory.py ROTBENCH_BINARY
"""
import glob
import json
import os
import subprocess
import sys
import tempfile
import unittest

import numpy as np

BINARY = sys.argv.pop(1) if len(sys.argv) > 1 else "build/release/rotbench"
# Not a multiple of any workgroup's points; point kernels in every layout and two catalogue ones.
POINTS = 10007
KERNELS = ("copy", "quat_sandwich", "mat4", "copy2", "complex", "quat_to_mat3", "slerp")


def run(folder, memory):
    """One run with --memory MEMORY, its JSON and dump in folder; returns the parsed JSON."""
    os.makedirs(folder)
    out = os.path.join(folder, "run.json")
    result = subprocess.run(
        [BINARY, "run", "--memory", memory, "--kernels", ",".join(KERNELS)]
        + ["--points", str(POINTS), "--repetitions", "1", "--no-cpu", "--validation"]
        + ["--benchmark_min_time=0.001", "--json", out, "--dump", os.path.join(folder, "dump")],
        capture_output=True,
        text=True,
        timeout=600,
    )
    assert result.returncode == 0, result.stderr[-2000:]
    with open(out, encoding="utf-8") as handle:
        return json.load(handle)


def cases(doc):
    return {b["name"]: b for b in doc["benchmarks"] if b.get("run_type") == "iteration"}


class StagedMemory(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.TemporaryDirectory()
        cls.dirs = {m: os.path.join(cls.tmp.name, m) for m in ("mapped", "staged")}
        cls.docs = {m: run(d, m) for m, d in cls.dirs.items()}

    @classmethod
    def tearDownClass(cls):
        cls.tmp.cleanup()

    def test_the_context_names_the_memory_and_the_timestamp_period(self):
        for memory, doc in self.docs.items():
            self.assertEqual(doc["context"]["rotbench_memory"], memory)
            self.assertGreater(float(doc["context"]["rotbench_timestamp_period_ns"]), 0)

    def test_both_runs_hold_the_same_cases_within_their_bounds(self):
        mapped, staged = (cases(self.docs[m]) for m in ("mapped", "staged"))
        self.assertEqual(sorted(mapped), sorted(staged))
        kernels = {name.split("/")[1] for name in mapped}
        self.assertEqual(kernels, set(KERNELS))
        for name, case in staged.items():
            with self.subTest(case=name):
                self.assertFalse(case.get("error_occurred"), case.get("error_message"))
                self.assertLessEqual(case["max_err_eps"], case["error_bound_eps"])
                self.assertEqual(case["max_err_eps"], mapped[name]["max_err_eps"])

    def test_the_outputs_are_the_same_bits(self):
        found = sorted(
            os.path.relpath(path, self.dirs["mapped"])
            for path in glob.glob(os.path.join(self.dirs["mapped"], "dump", "*", "output*.npy"))
        )
        self.assertGreaterEqual(len(found), len(KERNELS))
        for path in found:
            with self.subTest(output=path):
                mapped, staged = (np.load(os.path.join(self.dirs[m], path)) for m in self.dirs)
                self.assertEqual(mapped.shape, staged.shape)
                self.assertEqual(mapped.tobytes(), staged.tobytes())


if __name__ == "__main__":
    unittest.main()
