"""rotbench-tools sweep against a stand-in for rotbench that logs each run: what a declared sweep
expands to, in what order, that the committed runs are replaced only by a complete sweep, that an
interrupted one goes on where it stopped, and that bad declarations stop before any run."""
from __future__ import annotations

import json
import os
import tempfile
import textwrap
import unittest

import fixtures as fx

# The stand-in: lists five devices, names kernels, logs every run (its arguments and the
# llvmpipe variables) and writes the run JSON it was given; STUB_FAIL_AT=N fails the Nth run of
# this log; under GALLIVM_DEBUG=asm it prints a dump for the devices whose driver prints code.
STUB = textwrap.dedent(
    """\
    #!/usr/bin/python3
    import json, os, sys
    here = os.path.dirname(os.path.abspath(__file__))
    a = sys.argv[1:]
    if a == ["--version"]:
        print(os.environ.get("STUB_VERSION", "rotbench 0.1.0 (commit stub)"))
        sys.exit(0)
    if a[:2] == ["devices", "--json"]:
        print(open(os.path.join(here, "devices.json")).read())
        sys.exit(0)
    if a[:2] == ["kernels", "--names"]:
        print({"points": "copy,quat_fast", "records": "so3_exp"}[a[2]])
        sys.exit(0)
    log = os.environ["STUB_LOG"]
    done = sum(1 for _ in open(log)) if os.path.exists(log) else 0
    if done + 1 == int(os.environ.get("STUB_FAIL_AT", "0")):
        sys.exit(3)
    env = {k: v for k, v in os.environ.items() if k.startswith(("LP_", "GALLIVM", "MESA_"))}
    out = a[a.index("--json") + 1]
    with open(log, "a") as handle:
        handle.write(json.dumps({"args": a, "env": env}) + "\\n")
    with open(out, "w") as handle:
        handle.write(open(os.path.join(here, "run.json")).read())
    device = a[a.index("--device") + 1] if "--device" in a else ""
    if env.get("GALLIVM_DEBUG") == "asm" and device != "Mesa 22.3.6":
        sys.stderr.write("rotbench: pipeline gpu/copy/soa/4096\\n"
                         "cs_co_variant:\\n     0:\\tvpgatherqd\\t(%r10,%zmm3), %ymm4 {%k2}\\n")
    """
)
DEVICES = [
    {"driver_name": "SwiftShader driver", "driver_info": "", "default": False},
    {"driver_name": "llvmpipe", "driver_info": "Mesa 22.3.6 (LLVM 15.0.6)", "default": False},
    {"driver_name": "llvmpipe", "driver_info": "Mesa 25.0.7-2~bpo12+1 (LLVM 15)", "default": False},
    {"driver_name": "llvmpipe", "driver_info": "Mesa 26.2.6-1 (LLVM 22.1.8)", "default": True},
]


class Sweep(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.TemporaryDirectory()
        self.dir = self.tmp.name
        self.rotbench = os.path.join(self.dir, "rotbench")
        with open(self.rotbench, "w") as handle:
            handle.write(STUB)
        os.chmod(self.rotbench, 0o755)
        fx.write(os.path.join(self.dir, "devices.json"), DEVICES)
        doc, _ = fx.build([fx.Spec("gpu", "copy", "soa", 4096)], reps=1)
        fx.write(os.path.join(self.dir, "run.json"), doc)
        self.log = os.path.join(self.dir, "log.jsonl")
        self.out = os.path.join(self.dir, "out")
        self.env = {}

    def tearDown(self):
        self.tmp.cleanup()

    def sweep(self, text, *args):
        path = os.path.join(self.dir, "sweep.toml")
        with open(path, "w") as handle:
            handle.write(textwrap.dedent(text))
        old = dict(os.environ)
        os.environ.update(STUB_LOG=self.log, **self.env)
        try:
            return fx.run_tool("sweep", path, "--rotbench", self.rotbench, "--out", self.out, *args)
        finally:
            os.environ.clear()
            os.environ.update(old)

    def runs(self):
        if not os.path.exists(self.log):
            return []
        with open(self.log) as handle:
            return [json.loads(line) for line in handle]

    def files(self, folder=""):
        return sorted(f for f in os.listdir(os.path.join(self.out, folder)) if f.endswith(".json"))

    LAVAPIPES_TWICE = """\
        rounds = 2
        [[setting]]
        name = "{device_path}"
        devices = "lavapipes"
        """

    def test_expands_every_combination_and_row_round_after_round(self):
        result = self.sweep(
            """\
            rounds = 2
            run = ["--no-cpu"]
            [values]
            shape = ["--workgroup-size", "256"]
            [[setting]]
            name = "{device_path}-wg{wg}-ppi{ppi}"
            devices = "Mesa 25.0.7"
            run = ["--workgroup-size", "{wg}", "--points-per-invocation", "{ppi}"]
            each = { wg = [64, 512], ppi = [1, 16] }
            [[setting]]
            name = "{device_path}-{lever}"
            devices = "lavapipes"
            run = ["{shape}", "{flags}"]
            each = [{ lever = "plain", flags = [] },
                    { lever = "f16", flags = ["--storage", "float16"] }]
            env = { LP_NUM_THREADS = "1" }
            """
        )
        self.assertEqual(result.returncode, 0, result.stderr)
        runs = self.runs()
        self.assertEqual(len(runs), 2 * (4 + 3 * 2))
        first = runs[0]["args"]
        self.assertEqual(first[:3], ["run", "--device", "Mesa 25.0.7"])
        self.assertEqual(
            first[3:8], ["--no-cpu", "--workgroup-size", "64", "--points-per-invocation", "1"]
        )
        f16 = runs[5]["args"]  # Mesa 22.3.6's second row: the list values spliced in
        self.assertEqual(f16[:3], ["run", "--device", "Mesa 22.3.6"])
        self.assertEqual(f16[3:8], ["--no-cpu", "--workgroup-size", "256", "--storage", "float16"])
        self.assertEqual(runs[5]["env"].get("LP_NUM_THREADS"), "1")
        self.assertNotIn("LP_NUM_THREADS", runs[0]["env"])
        # round 1 completes before round 2 starts, in the declared order each time
        names = [os.path.basename(r["args"][r["args"].index("--json") + 1]) for r in runs]
        self.assertEqual(names[0], "Mesa-25.0.7-wg64-ppi1-r1.json")
        self.assertEqual(names[10], "Mesa-25.0.7-wg64-ppi1-r2.json")
        self.assertTrue(all(n.endswith("-r1.json") for n in names[:10]))
        self.assertEqual(len(self.files()), 20)
        self.assertFalse(os.path.exists(os.path.join(self.out, ".sweep-partial")))

    def test_rotate_turns_the_order_by_one_each_round(self):
        result = self.sweep(
            """\
            rounds = 3
            order = "rotate"
            [[setting]]
            name = "{device_path}"
            devices = "all"
            """
        )
        self.assertEqual(result.returncode, 0, result.stderr)
        devices = [r["args"][2] for r in self.runs()]
        listed = ["SwiftShader", "Mesa 22.3.6", "Mesa 25.0.7", "Mesa 26.2.6"]
        self.assertEqual(devices[:4], listed)
        self.assertEqual(devices[4:8], listed[1:] + listed[:1])
        self.assertEqual(devices[8:], listed[2:] + listed[:2])

    def test_default_device_and_kernel_lists_and_set(self):
        result = self.sweep(
            """\
            run = ["--kernels", "{point_kernels}", "--points", "{points}"]
            [values]
            points = "1Mi"
            [[setting]]
            name = "{device_path}"
            devices = "default"
            once = true
            """,
            "--set",
            "points=64Ki",
            "--",
            "--benchmark_min_time=0.1",
        )
        self.assertEqual(result.returncode, 0, result.stderr)
        (run,) = self.runs()
        args = run["args"]
        self.assertEqual(
            args[:7],
            ["run", "--device", "Mesa 26.2.6", "--kernels", "copy,quat_fast", "--points", "64Ki"],
        )
        self.assertEqual(args[-1], "--benchmark_min_time=0.1")  # RUN-ARGUMENTS go last
        self.assertEqual(self.files(), ["Mesa-26.2.6.json"])  # once: no round in the name

    def test_an_interrupted_sweep_keeps_the_committed_runs_and_goes_on(self):
        sweep = self.LAVAPIPES_TWICE
        os.makedirs(self.out)
        old = os.path.join(self.out, "kept-from-before.json")
        fx.write(old, {"old": True})
        self.env = {"STUB_FAIL_AT": "4"}
        result = self.sweep(sweep)
        self.assertEqual(result.returncode, 1, result.stderr)
        self.assertIn("exited 3", result.stderr)
        self.assertEqual(self.files(), ["kept-from-before.json"])  # nothing replaced yet
        self.assertEqual(len(self.runs()), 3)
        self.env = {}
        result = self.sweep(sweep)
        self.assertEqual(result.returncode, 0, result.stderr)
        self.assertIn("going on with 3 of 6 runs done", result.stderr)
        self.assertEqual(len(self.runs()), 6)  # only the three left ran
        self.assertEqual(len(self.files()), 6)
        self.assertNotIn("kept-from-before.json", self.files())  # the sweep owns its folder

    def test_a_partial_sweep_of_another_plan_or_build_is_not_mixed_in(self):
        sweep = self.LAVAPIPES_TWICE
        self.env = {"STUB_FAIL_AT": "2"}
        self.assertEqual(self.sweep(sweep).returncode, 1)
        self.env = {}
        result = self.sweep(sweep, "--rounds", "3")
        fx.assert_bad_input(self, result, ".sweep-partial")
        self.env = {"STUB_VERSION": "rotbench 0.1.0 (commit other)"}
        fx.assert_bad_input(self, self.sweep(sweep), ".sweep-partial")
        self.assertEqual(len(self.runs()), 1)

    def test_jit_captures_count_once_and_skip_a_driver_that_prints_none(self):
        result = self.sweep(
            """\
            [[setting]]
            name = "{device_path}"
            folder = "jit"
            devices = "lavapipes"
            run = ["--kernels", "copy"]
            jit = true
            """,
            "--",
            "--not-for-captures",
        )
        self.assertEqual(result.returncode, 0, result.stderr)
        self.assertEqual(self.files("jit"), ["Mesa-25.0.7.json", "Mesa-26.2.6.json"])
        self.assertIn("jit/Mesa-22.3.6.json not written", result.stderr)
        for run in self.runs():
            self.assertEqual(run["env"]["GALLIVM_DEBUG"], "asm")
            self.assertNotIn("--not-for-captures", run["args"])
            self.assertIn("--points-per-invocation", run["args"])
        with open(os.path.join(self.out, "jit", "Mesa-25.0.7.json")) as handle:
            counts = json.load(handle)["cases"]["gpu/copy/soa/4096"]
        self.assertEqual(counts["gather"], 1)

    def test_bad_declarations_stop_before_any_run(self):
        cases = {
            'rounds = 1\n[[setting]]\nname = "a"\ndevices = "Mesa 9.9.9"\n': "device 'Mesa 9.9.9'",
            'colour = 1\n[[setting]]\nname = "a"\n': "unknown key 'colour'",
            '[[setting]]\nname = "a"\nrun = ["{nope}"]\n': "'{nope}' names no value",
            '[[setting]]\nname = "a"\ndevices = "lavapipes"\n': "two runs write a-r1.json",
            '[[setting]]\nname = "../a"\n': "not one plain path component",
            'rounds = 0\n[[setting]]\nname = "a"\n': "rounds must be",
            "rounds = 1\n": "declares no [[setting]]",
            "rounds = [": "not TOML",
        }
        for text, message in cases.items():
            with self.subTest(text=text):
                result = self.sweep(text)
                fx.assert_bad_input(self, result, "sweep.toml")
                self.assertIn(message, result.stderr)
        result = self.sweep('[values]\nn = "1"\n[[setting]]\nname = "a"\n', "--set", "m=2")
        self.assertIn("--set m", result.stderr)
        self.assertEqual(result.returncode, 2)
        self.assertEqual(self.runs(), [])

    def test_every_committed_sweep_is_a_valid_declaration(self):
        folder = os.path.join(fx.REPO, "scripts", "sweeps")
        sweeps = sorted(f for f in os.listdir(folder) if f.endswith(".toml"))
        self.assertIn("drivers.toml", sweeps)  # scripts/driver-reports.sh's
        for name in sweeps:
            with self.subTest(sweep=name):
                result = fx.run_tool(
                    "sweep",
                    os.path.join(folder, name),
                    "--rotbench",
                    self.rotbench,
                    "--out",
                    self.out,
                    "--plan",
                )
                self.assertEqual(result.returncode, 0, result.stderr)
                self.assertTrue(result.stdout.strip(), name)

    def test_plan_prints_the_runs_and_starts_none(self):
        result = self.sweep(
            """\
            rounds = 2
            [[setting]]
            name = "{device_path}"
            devices = ["Mesa 22.3.6", "SwiftShader"]
            env = { LP_NUM_THREADS = "0" }
            """,
            "--plan",
        )
        self.assertEqual(result.returncode, 0, result.stderr)
        lines = result.stdout.splitlines()
        self.assertEqual(len(lines), 4)
        self.assertTrue(lines[0].startswith("LP_NUM_THREADS=0 "), lines[0])
        self.assertIn("--device 'Mesa 22.3.6'", lines[0])
        self.assertIn("SwiftShader-r2.json", lines[3])
        self.assertEqual(self.runs(), [])
        self.assertFalse(os.path.exists(self.out))


if __name__ == "__main__":
    unittest.main()
