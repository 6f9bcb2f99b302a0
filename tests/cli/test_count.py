"""`rotbench run --count-instructions`: exact counts that repeat, and that grow with the work.

usage: test_count.py ROTBENCH_BINARY

The same command counted in two processes gives the same instructions per point to within 0.1%
and the same estimated cycles to within 1% (callgrind counts, it does not time). Dispatching every
point twice (the gate's --slow-extra-work 1.0 hook) adds the device work again: the count grows by
at least half (the device work is most of a run at 2^16 points) and at most doubles (the host's
part of a run is not repeated). Half the points again for every kernel (--slow-kernel all) adds
half the device work.
"""
import json
import os
import subprocess
import sys
import tempfile
import unittest

BINARY = None
CASE = "gpu/copy/soa/65536"


def count(tmp, name, *extra):
    path = os.path.join(tmp, name + ".json")
    cmd = [
        BINARY,
        "run",
        "--count-instructions",
        "--kernels",
        "copy",
        "--layouts",
        "soa",
        "--points",
        "64Ki",
        "--no-cpu",
        "--json",
        path,
        *extra,
    ]
    result = subprocess.run(
        cmd,
        capture_output=True,
        text=True,
        timeout=300,
        env=dict(os.environ, XDG_RUNTIME_DIR="/tmp"),
    )
    if result.returncode != 0:
        raise AssertionError(f"{' '.join(cmd)}: exit {result.returncode}: {result.stderr}")
    with open(path, encoding="utf-8") as handle:
        doc = json.load(handle)
    entry = next(e for e in doc["benchmarks"] if e["run_name"].startswith(CASE))
    return doc["context"], entry, result.stdout


class CountInstructions(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.TemporaryDirectory()
        cls.runs = {
            name: count(cls.tmp.name, name, *extra)
            for name, extra in (
                ("first", ()),
                ("second", ()),
                ("twice", ("--slow-kernel", "copy", "--slow-extra-work", "1.0")),
                ("all", ("--slow-kernel", "all", "--slow-extra-work", "0.5")),
            )
        }

    @classmethod
    def tearDownClass(cls):
        cls.tmp.cleanup()

    def counts(self, name):
        entry = self.runs[name][1]
        return entry["instructions_per_point"], entry["estimated_cycles_per_point"]

    def test_counts_repeat_between_processes(self):
        # Instructions to 0.1%; the cache simulation sees the order in which lavapipe's threads
        # interleave, which the machine's load moves (0.3% seen with the tests running beside
        # it), so the estimated cycles to the gate's 1%.
        for first, second, tolerance in zip(
            self.counts("first"), self.counts("second"), (1e-3, 1e-2)
        ):
            self.assertGreater(first, 0)
            self.assertLess(abs(second / first - 1), tolerance, (first, second))

    def test_estimated_cycles_exceed_instructions(self):
        # Every instruction is one L1 access at least, and misses cost more.
        instructions, cycles = self.counts("first")
        self.assertGreater(cycles, instructions)

    def test_twice_the_device_work_counts_up_to_twice(self):
        ratio = self.counts("twice")[0] / self.counts("first")[0]
        self.assertGreater(ratio, 1.5)
        self.assertLess(ratio, 2.05)

    def test_half_again_for_every_kernel_adds_half_the_device_work(self):
        ratio = self.counts("all")[0] / self.counts("first")[0]
        self.assertGreater(ratio, 1.25)
        self.assertLess(ratio, 1.55)

    def test_the_context_says_what_was_counted(self):
        context, entry, table = self.runs["first"]
        self.assertIn("callgrind", context["rotbench_instruction_counter"])
        self.assertIn(context["rotbench_isa"], ("avx2", "sse4.2"))  # valgrind has no AVX-512
        self.assertEqual(entry["max_err_eps"], 0.0)  # the copy still checked, exactly
        self.assertIn("instr/point", table)
        self.assertIn("slow-extra-work", self.runs["twice"][0]["rotbench_test_hooks"])


if __name__ == "__main__":
    BINARY = sys.argv.pop(1)
    unittest.main()
