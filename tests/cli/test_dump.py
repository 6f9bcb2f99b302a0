"""`rotbench run --dump` end to end, with the validation layer on: every device case leaves its
input, rotation, translation, output and float64 oracle as .npy files that agree with each other.
The oracle is checked against the dumped rotation (and, for the translating mat4, translation)
applied here in numpy (an independent float64 transform), and the output against the oracle
within the kernel's error bound from `rotbench kernels`, in eps (|v| + |t|). A catalogue kernel's
case leaves its input streams, truth, output, CPU reference and per-element error with its
declaration in kernel.json; numpy recomputes the errors of three of them from the inputs.

usage: test_dump.py ROTBENCH_BINARY
"""
import json
import os
import subprocess
import sys
import tempfile
import unittest

import numpy as np

BINARY = sys.argv.pop(1) if len(sys.argv) > 1 else "build/release/rotbench"
EPS = 2.0**-23
POINTS = 1000
KERNELS = ("copy", "mat3", "mat4", "quat_fast", "copy2", "complex")
RECORD_KERNELS = ("quat_to_mat3", "so2_exp", "mat3_to_euler", "slerp")
LAYOUTS = ("padded", "soa")


def rotation_matrix(x, y, z, w):
    """The unit quaternion's rotation matrix, in float64."""
    return np.array(
        [
            [1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
            [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
            [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)],
        ]
    )


def dump(folder, kernels, *flags):
    """Runs `rotbench run --dump folder` on the kernels, validation on; returns the kernel table."""
    run = subprocess.run(
        [BINARY, "run", "--kernels", ",".join(kernels), "--points", str(POINTS)]
        + list(flags)
        + ["--repetitions", "1", "--benchmark_min_time=0.001", "--no-cpu", "--validation"]
        + ["--dump", folder],
        capture_output=True,
        text=True,
        timeout=600,
    )
    assert run.returncode == 0, run.stderr[-2000:]
    table = subprocess.run(
        [BINARY, "kernels", "--json"], capture_output=True, text=True, timeout=60, check=True
    ).stdout
    return {k["name"]: k for k in json.loads(table)}


class Dump(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.TemporaryDirectory()
        cls.dir = os.path.join(cls.tmp.name, "dump")
        cls.table = dump(cls.dir, KERNELS, "--layouts", ",".join(LAYOUTS))

    @classmethod
    def tearDownClass(cls):
        cls.tmp.cleanup()

    def load(self, kernel, layout):
        folder = os.path.join(self.dir, f"gpu_{kernel}_{layout}_{POINTS}")
        return {
            name: np.load(os.path.join(folder, f"{name}.npy"))
            for name in ("input", "output", "oracle", "rotation_xyzw", "translation", "params")
        }

    def translation(self, kernel, d):
        """What the oracle adds: the case's translation, for a translating kernel only."""
        return d["translation"] if self.table[kernel].get("translates") else np.zeros(3)

    def test_every_case_is_dumped_with_its_shapes(self):
        for kernel in KERNELS:
            dim = 2 if kernel in ("copy2", "complex") else 3
            for layout in LAYOUTS:
                with self.subTest(kernel=kernel, layout=layout):
                    d = self.load(kernel, layout)
                    self.assertEqual(d["input"].shape, (POINTS, dim))
                    self.assertEqual(d["output"].shape, (POINTS, dim))
                    self.assertEqual(d["oracle"].shape, (POINTS, dim))
                    self.assertEqual(
                        (d["input"].dtype, d["output"].dtype, d["oracle"].dtype),
                        (np.float32, np.float32, np.float64),
                    )
                    self.assertEqual(d["rotation_xyzw"].shape, (4,))
                    self.assertEqual(d["translation"].shape, (3,))
                    self.assertEqual(d["params"].shape, (4, 4))
                    self.assertAlmostEqual(
                        float(np.linalg.norm(d["rotation_xyzw"])), 1.0, places=12
                    )

    def test_the_oracle_is_the_dumped_rotation_of_the_input(self):
        for kernel in KERNELS:
            for layout in LAYOUTS:
                with self.subTest(kernel=kernel, layout=layout):
                    d = self.load(kernel, layout)
                    v = d["input"].astype(np.float64)
                    dim = v.shape[1]
                    v3 = np.hstack([v, np.zeros((POINTS, 3 - dim))])  # 2D: (x, y, 0)
                    # Copies are checked against the identity whatever rotation the case drew.
                    r = (
                        np.eye(3)
                        if kernel.startswith("copy")
                        else rotation_matrix(*d["rotation_xyzw"])
                    )
                    t = 0 if kernel.startswith("copy") else self.translation(kernel, d)
                    expected = (v3 @ r.T + t)[:, :dim]
                    scale = np.maximum(
                        np.linalg.norm(v, axis=1) + np.linalg.norm(t), np.finfo(np.float64).tiny
                    )
                    err = np.abs(d["oracle"] - expected).max(axis=1) / scale
                    self.assertLess(float(err.max()), 1e-14)

    def test_the_output_is_within_the_kernel_bound_of_the_oracle(self):
        for kernel in KERNELS:
            for layout in LAYOUTS:
                with self.subTest(kernel=kernel, layout=layout):
                    d = self.load(kernel, layout)
                    self.assertTrue(np.isfinite(d["output"]).all())  # no poison left
                    norm = np.linalg.norm(d["input"].astype(np.float64), axis=1) + np.linalg.norm(
                        self.translation(kernel, d)
                    )
                    diff = np.abs(d["output"].astype(np.float64) - d["oracle"]).max(axis=1)
                    zero = norm == 0
                    self.assertTrue((diff[zero] == 0).all())
                    worst = float((diff[~zero] / (EPS * norm[~zero])).max())
                    self.assertLessEqual(worst, self.table[kernel]["error_bound"])

    def test_only_the_translating_kernel_translates(self):
        # mat4's translation is nonzero (a seeded draw); its oracle moves the zero point there.
        d = self.load("mat4", "padded")
        self.assertGreater(float(np.linalg.norm(d["translation"])), 0.1)
        zero = np.linalg.norm(d["input"].astype(np.float64), axis=1) == 0
        self.assertTrue(zero.any())
        np.testing.assert_allclose(d["oracle"][zero], np.tile(d["translation"], (zero.sum(), 1)))


def euler_xyz(t1, t2, t3):
    """R = Rx(t1) Ry(t2) Rz(t3), intrinsic XYZ (the lecture's R = Rx Ry Rz), in float64."""
    c, s = np.cos, np.sin
    rx = np.array([[1, 0, 0], [0, c(t1), -s(t1)], [0, s(t1), c(t1)]])
    ry = np.array([[c(t2), 0, s(t2)], [0, 1, 0], [-s(t2), 0, c(t2)]])
    rz = np.array([[c(t3), -s(t3), 0], [s(t3), c(t3), 0], [0, 0, 1]])
    return rx @ ry @ rz


class RecordDump(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.TemporaryDirectory()
        cls.dir = os.path.join(cls.tmp.name, "dump")
        cls.table = dump(cls.dir, RECORD_KERNELS)

    @classmethod
    def tearDownClass(cls):
        cls.tmp.cleanup()

    def load(self, kernel):
        folder = os.path.join(self.dir, f"gpu_{kernel}_record_{POINTS}")
        with open(os.path.join(folder, "kernel.json")) as f:
            meta = json.load(f)
        arrays = {name[:-4]: np.load(os.path.join(folder, name)) for name in meta["files"]}
        return meta, arrays

    def test_every_stream_is_dumped_with_its_shape(self):
        for kernel in RECORD_KERNELS:
            with self.subTest(kernel=kernel):
                meta, d = self.load(kernel)
                k = self.table[kernel]
                self.assertEqual(meta["kernel"], kernel)
                self.assertEqual(meta["elements"], POINTS)
                self.assertEqual(meta["error_bound"], k["error_bound"])
                self.assertEqual(d["in0"].shape, (POINTS, k["scalars_in0"]))
                self.assertEqual(d["output"].shape, (POINTS, k["scalars_out"]))
                self.assertEqual(d["reference"].shape, (POINTS, k["scalars_out"]))
                self.assertEqual(d["error"].shape, (POINTS,))
                self.assertEqual("in1" in d, k["scalars_in1"] > 0)
                self.assertTrue(np.isfinite(d["output"]).all())
                self.assertLessEqual(float(d["error"].max()), k["error_bound"])

    def test_numpy_recomputes_the_errors_from_the_inputs(self):
        # Within 1e-6 eps: float64 roundings of two ways to the same matrix, 1e-13 absolute.
        # quat_to_mat3 against numpy's matrix of the exact quaternion (column-major output).
        meta, d = self.load("quat_to_mat3")
        expected = np.array([rotation_matrix(*q).T.reshape(9) for q in d["truth"]])
        err = np.abs(d["output"] - expected).max(axis=1) / EPS
        np.testing.assert_allclose(d["error"], err, rtol=1e-9, atol=1e-6)
        # so2_exp against (cos t, sin t) of the input angle.
        meta, d = self.load("so2_exp")
        t = d["in0"][:, 0]
        err = np.hypot(d["output"][:, 0] - np.cos(t), d["output"][:, 1] - np.sin(t)) / EPS
        np.testing.assert_allclose(d["error"], err, rtol=1e-9, atol=1e-6)
        # mat3_to_euler judged by the matrix of its angles, in the convention kernel.json names.
        meta, d = self.load("mat3_to_euler")
        self.assertEqual(meta["euler_order"], "XYZ")
        angles = d["output"][:, :3]
        err = [
            np.abs(euler_xyz(*a) - rotation_matrix(*q)).max() / EPS
            for a, q in zip(angles, d["truth"])
        ]
        np.testing.assert_allclose(d["error"], err, rtol=1e-9, atol=1e-6)

    def test_the_cpu_reference_is_within_the_bound_too(self):
        meta, d = self.load("quat_to_mat3")
        expected = np.array([rotation_matrix(*q).T.reshape(9) for q in d["truth"]])
        worst = float((np.abs(d["reference"] - expected).max(axis=1) / EPS).max())
        self.assertLessEqual(worst, self.table["quat_to_mat3"]["error_bound"])


if __name__ == "__main__":
    unittest.main()
