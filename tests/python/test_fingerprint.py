"""rotbench-tools fingerprint and the index's rule by it: a report is current while what it ran (its
fingerprint) is what the build runs. Against the release build (build/release, or
$ROTBENCH_BUILD) and real SPIR-V and objects: an edited copy of the sources is compiled into a
temporary folder by the build's own commands (its glslangValidator command from build.ninja,
its compile command from compile_commands.json), and the index judges the committed reports'
runs against the build's fingerprint with those digests in place."""
from __future__ import annotations

import json
import os
import shlex
import shutil
import subprocess
import tempfile
import unittest

import fixtures as fx
from rotbench_tools import fingerprint as fp

BUILD = os.environ.get("ROTBENCH_BUILD", os.path.join(fx.REPO, "build", "release"))
BUILT = os.path.isfile(os.path.join(BUILD, fp.SPIRV_DIR, "quat_fast.spv")) and os.path.isfile(
    os.path.join(BUILD, "compile_commands.json")
)
REPORTS = ("reference", "drivers", "catalogue")
RUNNER = "src/runner/kernel_run.cpp"


def edit(root: str, path: str, old: str, new: str) -> None:
    full = os.path.join(root, path)
    with open(full, encoding="utf-8") as f:
        text = f.read()
    if old not in text:
        raise AssertionError(f"{path} has no {old!r}")
    with open(full, "w", encoding="utf-8") as f:
        f.write(text.replace(old, new, 1))


@unittest.skipUnless(BUILT, "needs the release build (cmake --build --preset release)")
class Fingerprint(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        behind = fp.out_of_date(BUILD)  # its objects must be of the sources the test edits
        if behind:
            raise unittest.SkipTest(f"the build is behind the sources: {behind}")
        cls.source = fp.cache_value(BUILD, "CMAKE_HOME_DIRECTORY")
        cls.build = os.path.abspath(BUILD)
        cls.full = fp.build_fingerprint(BUILD)
        with open(os.path.join(BUILD, "compile_commands.json"), encoding="utf-8") as f:
            cls.compile = {e["file"]: e for e in json.load(f)}

    def setUp(self):
        self.tmp = tempfile.mkdtemp()
        self.addCleanup(shutil.rmtree, self.tmp)
        self.copy = os.path.join(self.tmp, "source")
        for folder in ("shaders", "src"):
            shutil.copytree(os.path.join(self.source, folder), os.path.join(self.copy, folder))
        self.generated = os.path.join(self.tmp, "generated")  # the headers cmake generates
        shutil.copytree(os.path.join(self.build, "generated"), self.generated)
        self.spirv_headers = os.path.join(self.tmp, fp.SPIRV_DIR)

    # --- compiling the copy as the build does ----------------------------------------------

    def spirv(self, module: str) -> str:
        """The sha256 of `module` compiled from the copy by the build's glslangValidator
        command; its embedded header too, into the copy of generated/ (`generated`)."""
        header = os.path.join(self.build, fp.SPIRV_DIR, f"{module}.h")
        commands = subprocess.run(
            ["ninja", "-C", BUILD, "-t", "commands", os.path.join(fp.SPIRV_DIR, f"{module}.h")],
            capture_output=True,
            text=True,
            check=True,
        ).stdout
        line = next(c for c in commands.splitlines() if f"-o {header}" in c)
        out = os.path.join(self.tmp, f"{module}.spv")
        for step in line.split(" && "):
            if "glslangValidator" not in step:
                continue
            args = [a.replace(self.source, self.copy) for a in shlex.split(step)]
            if "--vn" in args:  # the header the program embeds
                args[args.index("-o") + 1] = os.path.join(self.spirv_headers, f"{module}.h")
                args[args.index("--depfile") + 1] = os.path.join(self.tmp, f"{module}.h.d")
            else:
                args[args.index("-o") + 1] = out
            subprocess.run(args, check=True, capture_output=True)
        with open(out, "rb") as f:
            return fp.sha256(f.read())

    def modules_of(self, shader: str) -> list:
        """The SPIR-V modules the build compiles from shaders/kernels/<shader>."""
        text = subprocess.run(
            ["ninja", "-C", BUILD, "-t", "commands", "rotbench_shaders"],
            capture_output=True,
            text=True,
            check=True,
        ).stdout
        found = set()
        for step in text.replace(" && ", "\n").splitlines():
            if step.rstrip().endswith(f"/shaders/kernels/{shader}") and "--vn" not in step:
                out = shlex.split(step)[shlex.split(step).index("-o") + 1]
                found.add(os.path.basename(out)[: -len(".spv")])
        return sorted(found)

    def host(self, src: str) -> dict:
        """The digests of `src` compiled from the copy by compile_commands.json's command."""
        entry = self.compile[os.path.join(self.source, src)]
        args = shlex.split(entry["command"]) if "command" in entry else list(entry["arguments"])
        out = os.path.join(self.tmp, os.path.basename(src) + ".o")
        kept, skip = [], False
        for a in args:
            if skip:
                skip = False
            elif a in ("-MT", "-MF"):
                skip = True
            elif a != "-MD":
                a = a.replace(os.path.join(self.build, "generated"), self.generated)
                kept.append(
                    a.replace(os.path.join(self.source, "src"), os.path.join(self.copy, "src"))
                )
        kept[kept.index("-o") + 1] = out
        subprocess.run(kept, cwd=entry["directory"], check=True, capture_output=True)
        normalize = fp.Normalizer([self.copy, self.source], self.build, fp.build_commit(BUILD))
        return fp.object_fingerprint(out, src, None, normalize, fp.cpu_references(self.copy))

    # --- the index on the committed reports' runs --------------------------------------------

    def states(self, current: dict, then=None) -> dict:
        """The index's states of the committed reports in a scratch tree: their runs, each with
        a fingerprint made from the build and scripts as they are, judged against `current`
        after then(scratch tree)."""
        scratch = os.path.join(self.tmp, "tree")
        for folder in ("results", "scripts", "tools"):
            shutil.copytree(os.path.join(fx.REPO, folder), os.path.join(scratch, folder))
        reports = {r.name: r for r in _load(os.path.join(scratch, "results", "reports.toml"))}
        cwd = os.getcwd()
        os.chdir(scratch)
        try:
            for name in REPORTS:
                r = reports[name]
                tools = fp.tool_digests(".", r.command)
                doc = {
                    "commits": fp.ran(r.runs)[2],
                    "digests": fp.report_part(self.full, tools, r.runs),
                }
                with open(r.fingerprint, "w", encoding="utf-8") as f:
                    f.write(fp.dumps(doc))
        finally:
            os.chdir(cwd)
        if then:
            then(scratch)
        built = os.path.join(self.tmp, "current.json")
        with open(built, "w", encoding="utf-8") as f:
            f.write(fp.dumps({"commits": [], "digests": current}))
        bin_dir = os.path.join(self.tmp, "bin")  # apt serves the system Mesa the drivers ran
        os.makedirs(bin_dir)
        with open(os.path.join(bin_dir, "apt-cache"), "w", encoding="utf-8") as f:
            f.write("#!/bin/sh\necho '  Candidate: 22.3.6-1+deb12u2'\n")
        os.chmod(os.path.join(bin_dir, "apt-cache"), 0o755)
        result = subprocess.run(
            [*fx.tool_command("index"), "--check", "--fingerprint", built],
            cwd=scratch,
            capture_output=True,
            text=True,
            env=dict(fx.tool_env(), PATH=bin_dir + os.pathsep + os.environ["PATH"]),
            timeout=120,
        )
        self.assertIn("stale reports:", result.stdout, result.stderr)
        stale = {}
        for line in result.stdout.splitlines():
            name, _, why = line.removeprefix("rotbench-tools index: ").partition(": ")
            if name in REPORTS:
                stale[name] = why
        for name in REPORTS:
            self.assertNotIn(f"{name}: judged by the tree rule", result.stderr)
        return {name: stale.get(name, "current") for name in REPORTS}

    def with_spirv(self, modules: dict) -> dict:
        """The build's fingerprint with these modules' digests in place."""
        current = dict(self.full)
        for key in current:
            if key.startswith("spirv/"):
                kernel, build = key.split("/")[1:]
                module = kernel if build == "default" else f"{kernel}_{build}"
                current[key] = modules.get(module, current[key])
        return current

    # --- the tests -----------------------------------------------------------------------------

    def test_the_fingerprint_is_read_again_the_same_and_names_each_part(self):
        self.assertEqual(fp.build_fingerprint(BUILD), self.full)
        for key in (
            "spirv/quat_fast/default",
            "spirv/quat_fast/descriptors",
            "cpu/quat_fast",
            f"host/{RUNNER}",
            "host/src/kernels/point_kernels.cpp",
        ):
            self.assertIn(key, self.full)
        self.assertEqual(self.spirv("quat_fast"), self.full["spirv/quat_fast/default"])

    def test_a_comment_in_a_kernel_and_in_the_runner_leaves_every_report_current(self):
        edit(
            self.copy,
            "shaders/kernels/quat_fast.comp",
            "// t = 2 u x v",
            "// (a remark)\n// t = 2 u x v",
        )
        edit(self.copy, "shaders/lib/points.glsl", "\n", "\n// a remark on the point loop\n")
        edit(self.copy, RUNNER, "\n", "\n// A remark on the runner, and a second line of it.\n")
        modules = {m: self.spirv(m) for m in ("quat_fast", "quat_fast_descriptors", "copy")}
        for module, digest in modules.items():
            kernel = module.removesuffix("_descriptors")
            build = "descriptors" if module.endswith("_descriptors") else "default"
            self.assertEqual(digest, self.full[f"spirv/{kernel}/{build}"], module)
        host = self.host(RUNNER)
        self.assertEqual(host, {f"host/{RUNNER}": self.full[f"host/{RUNNER}"]})
        current = self.with_spirv(modules)
        current.update(host)
        self.assertEqual(self.states(current), {name: "current" for name in REPORTS})

    def test_a_change_to_quat_fasts_formula_stales_the_reports_that_ran_it(self):
        edit(
            self.copy,
            "shaders/kernels/quat_fast.comp",
            "return quat_rotate_fast(pc.params[0], v);",
            "return 2.0 * quat_rotate_fast(pc.params[0], v);",
        )
        modules = {m: self.spirv(m) for m in self.modules_of("quat_fast.comp")}
        self.assertIn("quat_fast_descriptors", modules)
        self.assertNotEqual(modules["quat_fast"], self.full["spirv/quat_fast/default"])
        # The program embeds the SPIR-V (src/kernels/spirv.cpp, with the registry of the
        # modules' sizes): its code and data but those are as they were.
        embedding = "src/kernels/spirv.cpp"
        self.assertEqual(
            self.host(embedding), {f"host/{embedding}": self.full[f"host/{embedding}"]}
        )
        states = self.states(self.with_spirv(modules))
        self.assertEqual(states["catalogue"], "current")  # it ran the catalogue's kernels
        for name in ("reference", "drivers"):
            self.assertEqual(states[name], "SPIR-V of quat_fast (padded, packed, soa) differs")

    def test_a_change_to_a_cpu_reference_stales_the_reports_that_compared_against_it(self):
        edit(
            self.copy,
            "src/kernels/point_kernels.cpp",
            "return Lib{}.quat_rotate_fast(p[0], v);",
            "return Lib{}.quat_rotate_fast(p[0], v) * 0.5F;",
        )
        table = "src/kernels/point_kernels.cpp"
        host = self.host(table)
        self.assertEqual(host[f"host/{table}"], self.full[f"host/{table}"])
        self.assertNotEqual(host["cpu/quat_fast"], self.full["cpu/quat_fast"])
        self.assertEqual(host["cpu/mat3"], self.full["cpu/mat3"])
        current = dict(self.full)
        current.update(host)
        states = self.states(current)
        # Only the reference report ran the CPU families (cpu_glm, cpu_simd); the others ran
        # the device alone (--no-cpu).
        self.assertEqual(states["reference"], "CPU reference of quat_fast differs")
        self.assertEqual(states["drivers"], "current")
        self.assertEqual(states["catalogue"], "current")

    def test_a_change_to_a_report_script_stales_that_report(self):
        tools = fp.tool_digests(fx.REPO, "bash scripts/reference-reports.sh")
        for path in (
            "scripts/reference-reports.sh",
            "scripts/report-env.sh",
            "tools/rotbench_tools/report.py",
            "tools/rotbench_tools/rotbench_json.py",
        ):
            self.assertIn(f"tool/{path}", tools)

        def change(tree):  # after the fingerprints were made
            edit(tree, "scripts/reference-reports.sh", "--repetitions 5", "--repetitions 7")

        states = self.states(dict(self.full), change)
        self.assertEqual(states["reference"], "scripts/reference-reports.sh differs")
        self.assertEqual(states["drivers"], "current")
        self.assertEqual(states["catalogue"], "current")


def _load(path: str) -> list:
    from rotbench_tools import index

    return index.load(path)[0]


if __name__ == "__main__":
    unittest.main()
