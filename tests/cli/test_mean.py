"""`rotbench mean` end to end, with the validation layer on (any message fails the test).

Clustered unit quaternions, made here with numpy and scipy at several spreads, some weighted, are
written as .npy and averaged by `rotbench mean --method both --json`. The chordal mean must be
within the error bound the run prints (plus a float64 slack) of scipy's `Rotation.mean`, an
independent float64 chordal mean; the Karcher mean within 1e-5 rad of a float64 Karcher
iteration written here (scipy's as_rotvec and from_rotvec as log and exp); the other builds (the
shared-memory workgroup sum, the f64 accumulator) too. The JSON is the one the means spec gives,
its distances the rotations' angles. Flipping the sign of half the quaternions, the same
rotations, moves neither mean; the two means agree at 1 degree of spread and differ at 90.

usage: test_mean.py ROTBENCH_BINARY   (or pytest, ROTBENCH_BINARY in the environment)
"""
import json
import os
import subprocess
import sys
import tempfile
import unittest

import numpy as np
from scipy.spatial.transform import Rotation

REPO = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
BINARY = os.environ.get("ROTBENCH_BINARY", os.path.join(REPO, "build", "release", "rotbench"))
if __name__ == "__main__" and len(sys.argv) > 1:
    BINARY = sys.argv.pop(1)

COUNT = 5003  # not a multiple of any workgroup's rotations
#: (spread in degrees, weighted): the sets averaged.
SETS = ((1, False), (10, False), (10, True), (45, True), (90, False), (90, True))
SLACK = 1e-9  # rad: scipy's float64 eigenvector against the exact one, and the bound's own
KARCHER_WITHIN = 1e-5  # rad, the device's Karcher mean against the float64 one
SAME = 1e-6  # rad: a sign flip, and the two means at 1 degree


def cluster(seed: int, spread_deg: float, weighted: bool):
    """COUNT unit quaternions (x, y, z, w, float32) uniform in the ball of radius spread about a
    random centre, and float32 weights uniform in [0.25, 1.75), or None."""
    rng = np.random.default_rng(seed)
    centre = Rotation.random(random_state=seed)
    axes = rng.standard_normal((COUNT, 3))
    axes /= np.linalg.norm(axes, axis=1, keepdims=True)
    angles = np.radians(spread_deg) * np.cbrt(rng.uniform(size=COUNT))
    q = (centre * Rotation.from_rotvec(axes * angles[:, None])).as_quat().astype(np.float32)
    w = rng.uniform(0.25, 1.75, COUNT).astype(np.float32) if weighted else None
    return q, w


def angle(a, b) -> float:
    """The angle of the rotation between two quaternions (x, y, z, w), q and -q alike."""
    return float((Rotation.from_quat(a).inv() * Rotation.from_quat(b)).magnitude())


def karcher_mean(q, w, tolerance=1e-14, max_iterations=500):
    """The float64 Karcher (geodesic) mean: mu <- mu exp(sum w log(mu^-1 q) / sum w), from the
    first rotation, log and exp by scipy (as_rotvec takes the angle in [0, pi]: q and -q alike)."""
    rotations = Rotation.from_quat(np.asarray(q, dtype=np.float64))
    weights = np.ones(len(rotations)) if w is None else np.asarray(w, dtype=np.float64)
    mu = rotations[0]
    for _ in range(max_iterations):
        step = (weights[:, None] * (mu.inv() * rotations).as_rotvec()).sum(axis=0) / weights.sum()
        mu = mu * Rotation.from_rotvec(step)
        if np.linalg.norm(step) < tolerance:
            return mu.as_quat()
    raise AssertionError(f"the float64 Karcher iteration did not converge in {max_iterations}")


def chordal_mean(q, w):
    """scipy's Rotation.mean: the chordal L2 mean (Markley et al. 2007), in float64."""
    weights = None if w is None else np.asarray(w, dtype=np.float64)
    return Rotation.from_quat(np.asarray(q, dtype=np.float64)).mean(weights).as_quat()


def default_builds() -> tuple:
    """The chordal and Karcher builds `rotbench kernels --json` marks default."""
    r = subprocess.run([BINARY, "kernels", "--json"], capture_output=True, text=True, check=True)
    table = [k for k in json.loads(r.stdout) if k.get("table") == "reductions" and k["default"]]
    return tuple(next(k["name"] for k in table if k["mean"] == m) for m in ("chordal", "karcher"))


def validation_lines(stderr: str) -> list:
    """The validation layer's messages as rotbench prints them (src/vk/context.cpp), and its count
    of them; not the sanitized build's leak summary, which names the layer's library."""
    return [
        line
        for line in stderr.splitlines()
        if line.startswith("rotbench: validation: ") or "validation messages" in line
    ]


def mean(folder: str, name: str, q, w, *extra) -> dict:
    """`rotbench mean --method both --validation --json` on q (and w); its JSON."""
    rotations = os.path.join(folder, f"{name}.npy")
    np.save(rotations, q)
    args = [BINARY, "mean", "--rotations", rotations]
    if w is not None:
        weights = os.path.join(folder, f"{name}-weights.npy")
        np.save(weights, w)
        args += ["--weights", weights]
    out = os.path.join(folder, f"{name}.json")
    args += ["--method", "both", "--validation", "--json", out, *extra]
    r = subprocess.run(args, capture_output=True, text=True, timeout=600)
    assert r.returncode == 0, f"{args} exited {r.returncode}: {r.stderr[-2000:]}"
    assert not validation_lines(r.stderr), validation_lines(r.stderr)
    with open(out, encoding="utf-8") as f:
        doc = json.load(f)
    doc["methods"] = {m["method"]: m for m in doc["methods"]}
    return doc


class Mean(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.TemporaryDirectory()
        cls.sets, cls.runs, cls.flipped = {}, {}, {}
        for seed, (spread, weighted) in enumerate(SETS):
            q, w = cluster(100 + seed, spread, weighted)
            cls.sets[(spread, weighted)] = (q, w)
            cls.runs[(spread, weighted)] = mean(cls.tmp.name, f"set{seed}", q, w)
            if spread in (10, 90) and not weighted:
                signs = np.where(np.arange(COUNT) % 2 == 1, -1, 1).astype(np.float32)
                cls.flipped[(spread, weighted)] = mean(
                    cls.tmp.name, f"flipped{seed}", q * signs[:, None], w
                )

    @classmethod
    def tearDownClass(cls):
        cls.tmp.cleanup()

    def test_the_json_is_the_specified_one(self):
        for (spread, weighted), doc in self.runs.items():
            with self.subTest(spread=spread, weighted=weighted):
                self.assertEqual(doc["rotations"], COUNT)
                self.assertEqual(doc["weighted"], weighted)
                self.assertTrue(doc["device"]["name"] and doc["device"]["driver_info"])
                self.assertEqual(set(doc["methods"]), {"chordal", "karcher"})
                chordal, karcher = doc["methods"]["chordal"], doc["methods"]["karcher"]
                self.assertEqual((chordal["kernel"], karcher["kernel"]), default_builds())
                self.assertEqual((chordal["iterations"], chordal["converged"]), (1, True))
                self.assertTrue(karcher["converged"], karcher)
                self.assertLess(karcher["last_step_rad"], 1e-6)  # the default --tolerance
                self.assertIsNone(karcher["error_bound_rad"])  # not derived
                for m in (chordal, karcher):
                    for q in (m["mean"], m["oracle_mean"]):
                        self.assertAlmostEqual(float(np.linalg.norm(q)), 1.0, delta=1e-6)
                        self.assertGreaterEqual(q[3], 0.0)  # w >= 0
                    self.assertGreater(m["device_seconds"], 0)
                    self.assertAlmostEqual(
                        m["error_rad"],
                        angle(m["mean"], m["oracle_mean"]),
                        delta=1e-9,
                        msg=f"{m['method']}: error_rad is not the angle of the rotation between "
                        "mean and oracle_mean (the angle its bound bounds)",
                    )
                self.assertAlmostEqual(
                    doc["chordal_to_karcher_rad"],
                    angle(chordal["mean"], karcher["mean"]),
                    delta=1e-9,
                    msg="chordal_to_karcher_rad is not the angle of the rotation between the means",
                )

    def test_the_chordal_mean_is_within_its_bound_of_scipys(self):
        for (spread, weighted), doc in self.runs.items():
            q, w = self.sets[(spread, weighted)]
            scipy_mean = chordal_mean(q, w)
            chordal = doc["methods"]["chordal"]
            error = angle(chordal["mean"], scipy_mean)
            bound = chordal["error_bound_rad"]
            print(
                f"chordal, {spread} deg{', weighted' if weighted else ''}: {error:.3g} rad "
                f"from scipy's mean, bound {bound}"
            )
            with self.subTest(spread=spread, weighted=weighted):
                self.assertIsNotNone(bound, "a cluster within 90 degrees has a wide eigengap")
                self.assertLessEqual(error, bound + SLACK)
                # rotbench's own float64 oracle is scipy's mean.
                self.assertLess(angle(chordal["oracle_mean"], scipy_mean), SLACK)

    def test_the_karcher_mean_is_the_float64_iterations(self):
        for (spread, weighted), doc in self.runs.items():
            q, w = self.sets[(spread, weighted)]
            reference = karcher_mean(q, w)
            karcher = doc["methods"]["karcher"]
            error = angle(karcher["mean"], reference)
            print(
                f"Karcher, {spread} deg{', weighted' if weighted else ''}: {error:.3g} rad "
                f"from the float64 iteration, {karcher['iterations']} iterations"
            )
            with self.subTest(spread=spread, weighted=weighted):
                self.assertLess(error, KARCHER_WITHIN)
                self.assertLess(angle(karcher["oracle_mean"], reference), SLACK)

    def test_flipping_the_sign_of_half_the_quaternions_changes_neither_mean(self):
        for key, flipped in self.flipped.items():
            for method in ("chordal", "karcher"):
                with self.subTest(spread=key[0], method=method):
                    moved = angle(
                        self.runs[key]["methods"][method]["mean"],
                        flipped["methods"][method]["mean"],
                    )
                    self.assertLess(moved, SAME)

    def test_every_build_holds_to_the_same_references(self):
        q, w = self.sets[(45, True)]
        scipy_mean, reference = chordal_mean(q, w), karcher_mean(q, w)
        for workgroup_sum, accumulator, suffix in (
            ("subgroup", "f32", ""),
            ("shared", "f32", "_shared"),
            ("per_subgroup", "f32", "_per_subgroup"),
            ("subgroup", "f64", "_f64"),
        ):
            with self.subTest(workgroup_sum=workgroup_sum, accumulator=accumulator):
                doc = mean(
                    self.tmp.name,
                    f"build-{workgroup_sum}-{accumulator}",
                    q,
                    w,
                    "--workgroup-sum",
                    workgroup_sum,
                    "--accumulator",
                    accumulator,
                )
                chordal, karcher = doc["methods"]["chordal"], doc["methods"]["karcher"]
                self.assertEqual(chordal["kernel"], "chordal_sum" + suffix)
                self.assertEqual(karcher["kernel"], "karcher_step" + suffix)
                self.assertLessEqual(
                    angle(chordal["mean"], scipy_mean), chordal["error_bound_rad"] + SLACK
                )
                self.assertLess(angle(karcher["mean"], reference), KARCHER_WITHIN)

    def apart(self, key) -> float:
        """The angle between the device's chordal and Karcher means of a set."""
        methods = self.runs[key]["methods"]
        return angle(methods["chordal"]["mean"], methods["karcher"]["mean"])

    def test_the_means_agree_at_1_degree_and_differ_at_90(self):
        q, w = self.sets[(1, False)]
        self.assertLess(self.apart((1, False)), SAME)
        self.assertLess(angle(chordal_mean(q, w), karcher_mean(q, w)), SAME)
        for weighted in (False, True):
            q, w = self.sets[(90, weighted)]
            float64 = angle(chordal_mean(q, w), karcher_mean(q, w))
            device = self.apart((90, weighted))
            print(
                f"90 deg{', weighted' if weighted else ''}: chordal to Karcher {float64:.3g} rad "
                f"in float64, {device:.3g} rad on the device"
            )
            self.assertGreater(float64, 0)
            self.assertGreater(device, 0)


if __name__ == "__main__":
    unittest.main(verbosity=2)
