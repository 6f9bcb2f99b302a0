"""`rotbench claims --quick` and rotbench-tools catalogue-report end to end, with the validation
layer on: the lecture's claims hold in the measured numbers, and the report shows them.

usage: test_claims.py ROTBENCH_BINARY
"""
import json
import os
import subprocess
import sys
import tempfile
import unittest

REPO = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
BINARY = sys.argv.pop(1) if len(sys.argv) > 1 else "build/release/rotbench"
PNG_MAGIC = b"\x89PNG\r\n\x1a\n"


def run(*args, env=None):
    r = subprocess.run(list(args), capture_output=True, text=True, timeout=600, env=env)
    if r.returncode != 0:
        raise AssertionError(f"{args} exited {r.returncode}: {r.stderr[-2000:]}")
    return r


class CatalogueReport(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.tmp = tempfile.TemporaryDirectory()
        cls.out = cls.tmp.name
        run(BINARY, "claims", "--quick", "--validation", "--out", cls.out)
        cls.suite = os.path.join(cls.out, "suite.json")
        run(
            BINARY,
            "run",
            "--kernels",
            "copy,pp_*,mandelbrot",
            "--layouts",
            "packed",
            "--no-cpu",
            "--points",
            "65536",
            "--repetitions",
            "2",
            "--benchmark_min_time=0.01",  # the report is checked, not the timings it reports
            "--rooflines",
            "--validation",
            "--json",
            cls.suite,
        )
        # The JIT code of two of them and their compute-only builds, as catalogue-reports.sh
        # counts it (one element per lane, the shader cache off so that each is printed).
        jit_run = os.path.join(cls.out, "jit-run.json")
        dump = run(
            BINARY,
            "run",
            "--kernels",
            "copy,pp_quat,pp_mat3",
            "--layouts",
            "packed",
            "--no-cpu",
            "--points",
            "4096",
            "--repetitions",
            "1",
            "--benchmark_min_time=0.001",
            "--rooflines",
            "--workgroup-size",
            "256",
            "--points-per-invocation",
            "1",
            "--json",
            jit_run,
            env=dict(os.environ, GALLIVM_DEBUG="asm", MESA_SHADER_CACHE_DISABLE="true"),
        )
        dump_file = os.path.join(cls.out, "jit-dump.txt")
        with open(dump_file, "w") as f:
            f.write(dump.stderr)
        cls.jit = os.path.join(cls.out, "jit.json")
        run(
            "/usr/bin/python3",
            "-m",
            "rotbench_tools",
            "codegen",
            "--dump",
            dump_file,
            "--run",
            jit_run,
            "--json",
            cls.jit,
        )
        kernels = os.path.join(cls.out, "kernels.json")
        with open(kernels, "w") as f:
            f.write(run(BINARY, "kernels", "--json").stdout)
        run(
            "/usr/bin/python3",
            "-m",
            "rotbench_tools",
            "catalogue-report",
            cls.out,
            "--suite",
            cls.suite,
            "--kernels",
            kernels,
            "--jit",
            cls.jit,
            "--command",
            "rotbench claims --quick",
        )
        with open(os.path.join(cls.out, "claims.json")) as f:
            cls.j = json.load(f)
        with open(os.path.join(cls.out, "CATALOGUE.md")) as f:
            cls.md = f.read()

    @classmethod
    def tearDownClass(cls):
        cls.tmp.cleanup()

    def drift(self, kernel, steps, every):
        return next(
            r
            for r in self.j["composition_drift"]["rows"]
            if (r["kernel"], r["steps"], r["renormalize_every"]) == (kernel, steps, every)
        )

    def test_float_drift_grows_with_k_and_renormalisation_holds_the_group(self):
        for kernel in ("quat_chain", "complex_chain", "mat3_chain"):
            never = self.drift(kernel, 1000, 0)
            self.assertGreater(
                never["scale_drift_max"], 10 * self.drift(kernel, 1, 0)["scale_drift_max"]
            )
            self.assertLess(self.drift(kernel, 1000, 1)["scale_drift_max"], 1e-6)
            self.assertLess(never["angle_error_max_rad"], 1000 * 8 * 2**-23)  # the declared bound
        self.assertGreater(self.drift("mat3_chain", 1000, 0)["orthogonality_drift_max"], 1e-6)
        self.assertLess(self.drift("mat3_chain", 1000, 1)["orthogonality_drift_max"], 1e-6)
        # float64 chains drift about 2^29 times less.
        self.assertLess(self.drift("quat_chain_f64", 1000, 0)["scale_drift_max"], 1e-12)

    def test_slerp_is_the_reference_path_and_the_others_are_not(self):
        m = {x["method"]: x for x in self.j["interpolation"]["methods"]}
        self.assertLess(m["slerp"]["path_deviation_max_rad"], 1e-5)
        self.assertLess(m["slerp"]["speed_unevenness_max"], 1e-3)
        self.assertLess(m["nlerp"]["path_deviation_max_rad"], 0.2)  # the same arc, other speed
        self.assertGreater(m["nlerp"]["speed_unevenness_max"], 0.05)
        self.assertGreater(m["euler_lerp"]["path_deviation_max_rad"], 0.1)

    def test_gimbal_lock_is_rank_two_and_extraction_flags_it(self):
        g = self.j["gimbal_lock"]
        at90 = next(r for r in g["jacobian"] if r["theta_y_degrees"] == 90)
        self.assertLess(abs(at90["det"]), 1e-12)
        self.assertLess(at90["angle_between_x_and_z_axes_degrees"], 1e-6)
        exact = next(r for r in g["extraction"] if r["theta_y_offset_from_90_degrees_rad"] == 0)
        self.assertTrue(exact["lock"])
        self.assertEqual(exact["angles"][2], 0.0)
        far = next(r for r in g["extraction"] if r["theta_y_offset_from_90_degrees_rad"] == 0.1)
        self.assertFalse(far["lock"])
        for r in g["extraction"]:
            self.assertLess(r["matrix_error_eps"], 128)

    def test_fractals_are_pngs_and_mostly_match_float64(self):
        for f in self.j["fractals"]:
            with open(os.path.join(self.out, f["png"]), "rb") as png:
                self.assertEqual(png.read(8), PNG_MAGIC)
            self.assertLess(f["pixels_differing_from_float64"], 0.05)
            self.assertGreater(f["iterations_total"], f["width"] * f["height"])

    def table(self, heading):
        """The rows of the first table under a heading, by the kernel in its first cell."""
        section = self.md.split(f"## {heading}\n", 1)[1].split("\n## ", 1)[0]
        rows = [line.split("|")[1:-1] for line in section.splitlines() if line.startswith("| ")]
        return {r[0].strip().strip("`"): [c.strip() for c in r] for r in rows[2:]}

    def test_rooflines_hold_every_timed_kernel_and_their_serial_bound(self):
        rows = self.table("Rooflines")
        self.assertEqual(
            set(rows), {"pp_mat3", "pp_quat", "pp_axis_angle", "pp_euler", "pp_complex", "pp_mat2"}
        )
        for r in rows.values():
            copy, arithmetic, serial = (float(r[i]) for i in (5, 6, 9))
            self.assertAlmostEqual(serial, 1 / (1 / copy + 1 / arithmetic), delta=0.15)
            self.assertEqual(r[7], "bytes" if copy <= arithmetic else "arithmetic")
        # Transcendental calls apart from the FLOPs: Rodrigues' cos and sin, six for Euler.
        self.assertEqual(
            (rows["pp_axis_angle"][3], rows["pp_euler"][3], rows["pp_quat"][3]), ("2", "6", "0")
        )

    def test_comparisons_are_the_catalogue_and_roofline_ratios(self):
        catalogue, roofline = self.table("The catalogue"), self.table("Rooflines")
        section = self.md.split("## Comparisons and their basis\n", 1)[1].split("\n## ", 1)[0]
        row = next(
            [c.strip() for c in line.split("|")[1:-1]]
            for line in section.splitlines()
            if "`pp_quat` / `pp_mat3`" in line
        )
        rate = {k: float(catalogue[k][2]) for k in ("pp_quat", "pp_mat3")}
        serial = {k: float(roofline[k][9]) for k in ("pp_quat", "pp_mat3")}

        def within_rounding(cell, a, b):
            """The report's ratio (2 decimals) against a ratio of two cells rounded to 0.1:
            each cell is off by up to 0.05, which moves a / b by up to (0.05/a + 0.05/b) a/b."""
            ratio = a / b
            self.assertAlmostEqual(
                float(cell.rstrip("x")), ratio, delta=ratio * (0.05 / a + 0.05 / b) + 0.005
            )

        within_rounding(row[3], rate["pp_quat"], rate["pp_mat3"])
        within_rounding(row[6], serial["pp_quat"], serial["pp_mat3"])

    def test_jit_section_counts_the_kernels_and_their_compute_only_builds(self):
        with open(self.jit) as f:
            cases = json.load(f)["cases"]
        rows = self.table("What llvmpipe compiled")
        self.assertEqual(set(rows), {"pp_quat", "pp_mat3"})
        for kernel, r in rows.items():
            code = cases[f"gpu/{kernel}/record/4096"]
            alone = cases[f"gpu_compute/{kernel}/record/4096"]
            self.assertEqual(int(r[1]), code["total"])
            self.assertEqual(int(r[7]), alone["total"])
            # The kernel stores every output scalar of 8 lanes; its compute-only build one sum.
            self.assertGreater(code["scatter"], alone["scatter"])
        # pp_quat: 30 FLOPs per element, each an 8-lane instruction or part of an FMA.
        self.assertGreaterEqual(int(rows["pp_quat"][2]), 15)

    def test_report_has_every_section_and_the_storage_verdict(self):
        for heading in (
            "Per-point rotations",
            "Comparisons and their basis",
            "What llvmpipe compiled",
            "Composition drift",
            "Interpolation",
            "Gimbal lock",
            "Complex iteration",
        ):
            self.assertIn("## " + heading, self.md)
        self.assertIn("`pp_quat` runs at", self.md)
        self.assertRegex(self.md, r"At their rooflines \(below\) it would run at [0-9.]+x by bytes")
        self.assertIn("rotbench claims --quick", self.md)
        for png in ("drift.png", "interpolation.png"):
            with open(os.path.join(self.out, png), "rb") as f:
                self.assertEqual(f.read(8), PNG_MAGIC)


if __name__ == "__main__":
    unittest.main(verbosity=2)
