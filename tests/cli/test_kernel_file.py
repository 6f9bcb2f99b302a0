"""`rotbench run --kernel-file` end to end, with the validation layer on.

The example rotor (examples/rotor3) runs as a built-in does: in every layout, checked against
the float64 oracle, its output within its declared bound of the dumped rotation applied here in
numpy (an independent float64 transform), with no CPU reference, and its results name the
declaration and the SHA-256 of its shader (hashlib's, here). A declared bound is judged by the
run: a bound the kernel breaks, and a shader that writes past its own point, each fail their
case with one line naming it, exit 1.

usage: test_kernel_file.py ROTBENCH_BINARY
"""

import hashlib
import json
import os
import subprocess
import sys
import tempfile
import unittest

import numpy as np

BINARY = sys.argv.pop(1) if len(sys.argv) > 1 else "build/release/rotbench"
REPO = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
ROTOR = os.path.join(REPO, "examples", "rotor3", "rotor3.toml")
SHADER = os.path.join(REPO, "examples", "rotor3", "rotor3.comp")
EPS = 2.0**-23
POINTS = 1000
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import bad_kernel_files  # noqa: E402  (tests/cli, beside this file)


def run(*args):
    return subprocess.run(
        [BINARY, "run", "--points", str(POINTS), "--repetitions", "1", "--validation"]
        + ["--benchmark_min_time=0.001"]  # what ran and its accuracy are checked, not its time
        + list(args),
        capture_output=True,
        text=True,
        timeout=600,
    )


def rotation_matrix(x, y, z, w):
    return np.array(
        [
            [1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
            [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
            [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)],
        ]
    )


def failures(stderr):
    """What rotbench said on stderr, without its progress lines (or a sanitizer's statistics)."""
    return [line for line in stderr.splitlines() if line.startswith("rotbench: ")]


class Rotor(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.TemporaryDirectory()
        cls.json = os.path.join(cls.tmp.name, "run.json")
        cls.dump = os.path.join(cls.tmp.name, "dump")
        r = run(
            "--kernel-file", ROTOR, "--kernels", "rotor3", "--json", cls.json, "--dump", cls.dump
        )
        assert r.returncode == 0, r.stderr[-2000:]
        with open(cls.json) as f:
            cls.results = json.load(f)
        table = subprocess.run(
            [BINARY, "kernels", "--json", "--kernel-file", ROTOR],
            capture_output=True,
            text=True,
            check=True,
        ).stdout
        cls.kernel = next(k for k in json.loads(table) if k["name"] == "rotor3")

    @classmethod
    def tearDownClass(cls):
        cls.tmp.cleanup()

    def test_its_table_entry_is_its_declaration(self):
        self.assertEqual(self.kernel["declaration"], ROTOR)
        self.assertEqual(self.kernel["params"], "quaternion")
        self.assertEqual((self.kernel["dim"], self.kernel["flops"]), (3, 41))
        self.assertEqual(self.kernel["error_bound"], 14.5)
        self.assertFalse(self.kernel["cpu_reference"])

    def test_the_results_name_what_ran(self):
        declared = json.loads(self.results["context"]["rotbench_kernel_files"])["rotor3"]
        self.assertEqual(declared["declaration"], ROTOR)
        with open(SHADER, "rb") as f:
            self.assertEqual(declared["shader_sha256"], hashlib.sha256(f.read()).hexdigest())
        self.assertEqual(len(declared["spirv_sha256"]), 64)

    def test_every_layout_runs_and_no_cpu_reference(self):
        names = {b["name"].split("/iterations")[0] for b in self.results["benchmarks"]}
        for layout in ("padded", "packed", "soa"):
            self.assertTrue(any(n.startswith(f"gpu/rotor3/{layout}/") for n in names), names)
        self.assertFalse(any(n.startswith(("cpu_glm/rotor3", "cpu_simd/rotor3")) for n in names))

    def test_the_output_is_within_its_bound_of_an_independent_rotation(self):
        for layout in ("padded", "packed", "soa"):
            with self.subTest(layout=layout):
                folder = os.path.join(self.dump, f"gpu_rotor3_{layout}_{POINTS}")
                load = lambda name: np.load(os.path.join(folder, f"{name}.npy"))  # noqa: E731
                v = load("input").astype(np.float64)
                expected = v @ rotation_matrix(*load("rotation_xyzw")).T
                err = np.abs(load("output") - expected).max(axis=1) / np.maximum(
                    np.linalg.norm(v, axis=1), np.finfo(np.float64).tiny
                )
                self.assertLess(float(err.max()) / EPS, self.kernel["error_bound"])
                self.assertGreater(float(err.max()), 0)  # it computed: not a copy


class Judged(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.TemporaryDirectory()
        self.files = bad_kernel_files.write(self.tmp.name)

    def tearDown(self):
        self.tmp.cleanup()

    def test_a_broken_bound_fails_its_case(self):
        tight = os.path.join(self.tmp.name, "tight.toml")
        with open(self.files["kgood"]) as f, open(tight, "w") as out:
            out.write(f.read() + "error_bound_eps = 0.25\n")
        r = run("--kernel-file", tight, "--kernels", "mine", "--layouts", "soa", "--no-cpu")
        self.assertEqual(r.returncode, 1, r.stderr[-2000:])
        self.assertIn(f"eps that {tight} declares", failures(r.stderr)[0])

    def test_a_shader_that_writes_past_its_point_fails(self):
        # Through the device addresses, which its store uses (a descriptor build has none set).
        r = run(
            "--kernel-file",
            self.files["kpastend"],
            "--kernels",
            "pastend",
            "--addressing",
            "device-address",
            "--no-cpu",
        )
        self.assertEqual(r.returncode, 1, r.stderr[-2000:])
        said = failures(r.stderr)
        self.assertEqual(len(said), 4, said)  # one per layout, then the count
        for line in said[:3]:
            self.assertRegex(line, r"gpu/pastend/\w+/1000 failed: 1 float was written past the end")


if __name__ == "__main__":
    unittest.main()
