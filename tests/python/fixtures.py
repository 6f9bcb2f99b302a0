"""Synthetic rotbench output in the exact shape Google Benchmark 1.7.1 writes.

Every number comes from a seeded generator, and build() returns the generated
per-repetition samples beside the JSON document, so tests derive their expected values
from the same samples instead of typing numbers in.
"""
from __future__ import annotations

import json
import os
import subprocess
import sys
from dataclasses import dataclass, replace

import numpy as np

REPO = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
TOOLS = os.path.join(REPO, "tools")  # the package rotbench_tools (pyproject.toml)
PYTHON = "/usr/bin/python3"

KERNEL_DIM = {
    "copy": 3,
    "copy2": 2,
    "mat3": 3,
    "quat_fast": 3,
    "quat_exact": 3,
    "complex": 2,
    "mat2": 2,
}
BYTES_PER_POINT = {
    ("padded", 3): 32,
    ("packed", 3): 24,
    ("soa", 3): 24,
    ("padded", 2): 16,
    ("packed", 2): 16,
    ("soa", 2): 16,
}
#: Ceiling bytes/s of each family, so families differ the way real runs do.
FAMILY_CEILING = {
    "gpu": 40e9,
    "gpu_plain": 40e9,
    "gpu_submit": 40e9,
    "cpu_simd": 12e9,
    "cpu_glm": 3e9,
    "cpu_copy": 15e9,
}
#: What Google Benchmark appends to the name (UseManualTime / UseRealTime).
FAMILY_SUFFIX = {
    "gpu": "/manual_time",
    "gpu_plain": "/manual_time",
    "gpu_submit": "/manual_time",
    "cpu_simd": "/real_time",
    "cpu_glm": "",
    "cpu_copy": "/real_time",
}
DEFAULT_CONTEXT = {
    "rotbench_device": "llvmpipe (LLVM 15.0.6, 256 bits)",
    "rotbench_device_type": "cpu",
    "rotbench_driver_name": "llvmpipe",
    "rotbench_driver_info": "Mesa 25.0.7 (LLVM 15.0.6)",
    "rotbench_api_version": "1.3.289",
    "rotbench_subgroup_size": "8",
    "rotbench_float_controls": "denorm-preserve",
    "rotbench_lp_num_threads": "2",
    "rotbench_cpu_model": "Synthetic CPU @ 2.1GHz",
    "rotbench_isa": "avx512f",
    "rotbench_ceilings": '{"3": "copy", "2": "copy2"}',
    "rotbench_storage": "float32",
    "rotbench_compiler": "GCC 12.2.0",
    "rotbench_build_type": "Release",
    "rotbench_git_commit": "0123456789abcdef",
    "rotbench_command": "rotbench run --json out.json --benchmark_repetitions=5",
}


@dataclass(frozen=True)
class Spec:
    """One benchmark of a synthetic run: where it sits and how it behaves."""

    family: str
    kernel: str
    layout: str = "soa"
    points: int = 1 << 20
    fraction: float = 1.0  # mean bytes/s as a fraction of the family's ceiling
    max_err: float = 0.0
    rms_err: float = 0.0
    bound: float = 0.0

    @property
    def dim(self) -> int:
        return KERNEL_DIM[self.kernel]

    @property
    def run_name(self) -> str:
        return (
            f"{self.family}/{self.kernel}/{self.layout}/{self.points}"
            f"{FAMILY_SUFFIX.get(self.family, '')}"
        )


def suite(
    kernels=("mat3", "quat_fast", "complex"),
    families=("gpu",),
    layouts=("soa",),
    points=(1 << 20,),
    seed=1,
):
    """Kernels of every family/layout/points plus the copy/copy2 ceilings they need.

    Per-kernel efficiency and errors are drawn from `seed`, so different kernels differ
    without anybody choosing their numbers.
    """
    rng = np.random.default_rng(seed)
    traits = {k: (rng.uniform(0.4, 0.9), rng.uniform(0.5, 3.0)) for k in kernels}
    specs = []
    for family in families:
        for layout in layouts:
            for n in points:
                specs += _ceilings(family, layout, n, kernels)
                if family == "cpu_copy":
                    continue
                for kernel in kernels:
                    fraction, err = traits[kernel]
                    specs.append(
                        Spec(
                            family,
                            kernel,
                            layout,
                            n,
                            fraction,
                            max_err=err,
                            rms_err=err / 4,
                            bound=4 * err,
                        )
                    )
    return specs


def registered(specs):
    """Only the benchmarks rotbench registers (src/suite/registration.cpp): scalar GLM on the packed
    3D / padded 2D layout, SIMD on soa, the CPU copy pass on every layout, no 2D packed."""

    def wanted(spec):
        if spec.dim == 2 and spec.layout == "packed":
            return False
        if spec.family == "cpu_glm":
            return spec.layout == ("packed" if spec.dim == 3 else "padded")
        if spec.family == "cpu_simd":
            return spec.layout == "soa"
        return True

    return [spec for spec in specs if wanted(spec)]


def _ceilings(family, layout, n, kernels):
    dims = sorted({KERNEL_DIM[k] for k in kernels}, reverse=True)
    return [Spec(family, "copy" if d == 3 else "copy2", layout, n) for d in dims]


def modify(specs, kernel, family="gpu", **changes):
    """The specs with `changes` applied to one kernel of one family."""
    return [replace(s, **changes) if (s.kernel, s.family) == (kernel, family) else s for s in specs]


def build(
    specs, reps=5, noise=0.02, seed=0, scale=1.0, slow=None, context=None, processes=1, drift=0.0
):
    """A Google-Benchmark-shaped document and its per-repetition bytes/s samples.

    `scale` multiplies every throughput (a slower process); `slow` maps a kernel name
    ("mat3", every family) or "family/kernel" ("gpu/mat3") to an extra factor for it; `noise`
    is the relative standard deviation of independent Gaussian noise on each repetition.
    With `processes` > 1 the repetitions come from that many processes, as
    rotbench-tools merge-runs writes them (`process_index`), each process's throughput scaled by one
    factor exp(drift * N(0, 1)) for all its benchmarks: the drift between processes that a
    shared machine shows.
    """
    rng = np.random.default_rng(seed)
    slow = slow or {}
    process_of = np.arange(reps) * processes // reps
    process_scale = np.exp(drift * rng.standard_normal(processes))
    entries, samples = [], {}
    for family_index, spec in enumerate(specs):
        factor = slow.get(f"{spec.family}/{spec.kernel}", slow.get(spec.kernel, 1.0))
        mean = FAMILY_CEILING[spec.family] * spec.fraction * scale * factor
        bps = mean * process_scale[process_of] * (1.0 + noise * rng.standard_normal(reps))
        samples[spec.run_name] = bps
        entries += _entries(spec, bps, family_index, process_of if processes > 1 else None)
    ctx = dict(DEFAULT_CONTEXT, **(context or {}))
    doc = {"context": dict(_gbench_context(), **ctx), "benchmarks": entries}
    return doc, samples


#: Counted instructions per point of each kernel in the synthetic count runs.
KERNEL_INSTRUCTIONS = {
    "copy": 40.0,
    "copy2": 28.0,
    "mat3": 50.0,
    "quat_fast": 51.0,
    "quat_exact": 51.0,
    "complex": 31.0,
    "mat2": 33.0,
}


def counts(specs, more=None, context=None):
    """A `rotbench run --count-instructions` document of the device cases of `specs`: one
    repetition each, instructions and estimated cycles per point, the ISA in the context.
    `more` maps a kernel to a factor on its counts."""
    more = more or {}
    doc, _ = build(
        [s for s in specs if s.family == "gpu"],
        reps=1,
        noise=0.0,
        context=dict(
            {"rotbench_isa": "avx2", "rotbench_instruction_counter": "callgrind (synthetic)"},
            **(context or {}),
        ),
    )
    for entry in doc["benchmarks"]:
        kernel = entry["run_name"].split("/")[1]
        instructions = KERNEL_INSTRUCTIONS[kernel] * more.get(kernel, 1.0)
        entry["instructions_per_point"] = instructions
        entry["estimated_cycles_per_point"] = 1.5 * instructions
    return doc


def jit_counts(specs, more=None, isa="avx512f"):
    """A rotbench-tools codegen --dump document of the device cases of `specs`."""
    more = more or {}
    cases = {
        f"{s.family}/{s.kernel}/{s.layout}/{s.points}": {
            "total": int(round(10 * KERNEL_INSTRUCTIONS[s.kernel] * more.get(s.kernel, 1.0)))
        }
        for s in specs
        if s.family == "gpu"
    }
    return {"context": dict(DEFAULT_CONTEXT, rotbench_isa=isa), "cases": cases}


def _gbench_context():
    return {
        "date": "2025-06-01T12:00:00+00:00",
        "host_name": "ci",
        "executable": "rotbench",
        "num_cpus": 2,
        "mhz_per_cpu": 2096,
        "cpu_scaling_enabled": False,
        "caches": [],
        "load_avg": [0.1, 0.2, 0.3],
        "library_build_type": "release",
    }


def _counters(spec, bps):
    bpp = BYTES_PER_POINT[(spec.layout, spec.dim)]
    return {
        "bytes_per_second": bps,
        "points_per_second": bps / bpp,
        "flops_per_second": bps / bpp * 20,
        "dim": spec.dim,
        "points": spec.points,
        "bytes_per_point": bpp,
        "flops_per_point": 20,
        "max_err_eps": spec.max_err,
        "rms_err_eps": spec.rms_err,
        "max_abs_err": spec.max_err * 2.0**-23,
        "max_norm_err_eps": spec.max_err / 2,
        "error_bound_eps": spec.bound,
        "e2e_seconds": spec.points * bpp / bps * 3,
    }


def _entries(spec, bps, family_index, process_of=None):
    """R iteration entries then mean/median/stddev/cv aggregates, as libbenchmark does."""
    common = {
        "family_index": family_index,
        "per_family_instance_index": 0,
        "run_name": spec.run_name,
        "repetitions": len(bps),
        "threads": 1,
    }
    out = []
    for index, value in enumerate(bps):
        out.append(
            dict(
                {
                    "name": spec.run_name,
                    **common,
                    "run_type": "iteration",
                    "repetition_index": index,
                    "iterations": 100,
                    "real_time": spec.points / value * 1e9,
                    "cpu_time": 1e3,
                    "time_unit": "ns",
                },
                **_counters(spec, float(value)),
            )
        )
        if process_of is not None:
            out[-1]["process_index"] = int(process_of[index])
    spread = float(np.std(bps, ddof=1)) if len(bps) > 1 else 0.0
    stats = {"mean": np.mean(bps), "median": np.median(bps), "stddev": spread}
    for name, value in stats.items():
        counters = _counters(spec, float(value) if name != "stddev" else 1.0)
        if name == "stddev":  # libbenchmark takes the stddev of every counter: zeros/NaN
            counters = {k: (float("nan") if k == "max_abs_err" else 0.0) for k in counters}
            counters["bytes_per_second"] = float(value)
        out.append(
            dict(
                {
                    "name": f"{spec.run_name}_{name}",
                    **common,
                    "run_type": "aggregate",
                    "aggregate_name": name,
                    "aggregate_unit": "time",
                    "iterations": len(bps),
                    "real_time": 1.0,
                    "cpu_time": 1.0,
                    "time_unit": "ns",
                },
                **counters,
            )
        )
    return out


#: The means' reductions, as src/means/reductions.cpp declares them (`rotbench kernels --json`,
#: table "reductions"): name, mean, workgroup sum, accumulator, default.
REDUCTIONS = (
    ("chordal_sum", "chordal", "subgroup", "f32", False),
    ("chordal_sum_shared", "chordal", "shared", "f32", False),
    ("chordal_sum_per_subgroup", "chordal", "per_subgroup", "f32", True),
    ("chordal_sum_f64", "chordal", "subgroup", "f64", False),
    ("karcher_step", "karcher", "subgroup", "f32", False),
    ("karcher_step_shared", "karcher", "shared", "f32", False),
    ("karcher_step_per_subgroup", "karcher", "per_subgroup", "f32", True),
    ("karcher_step_f64", "karcher", "subgroup", "f64", False),
)
MEAN_SPREADS = (1, 10, 30, 60, 90)
MEAN_KINDS = ((False, False), (True, False), (False, True))  # (weighted, antipodal)


def reductions():
    """The "reductions" entries of `rotbench kernels --json`, as the list form marks them."""
    out = []
    for name, mean, workgroup_sum, accumulator, default in REDUCTIONS:
        chordal = mean == "chordal"
        out.append(
            {
                "name": name,
                "table": "reductions",
                "mean": mean,
                "formula": "w q q^T, its 10 distinct entries summed"
                if chordal
                else "(w log(mu^-1 q), w) summed; mu <- mu exp(sum w v / sum w)",
                "glsl": "chordal_term" if chordal else "karcher_term",
                "shader": "chordal_sum.comp" if chordal else "karcher_step.comp",
                "defines": {"shared": "ROTBENCH_REDUCE_SHARED"}.get(workgroup_sum, "")
                or {"f64": "ROTBENCH_ACCUMULATE_DOUBLE"}.get(accumulator, ""),
                "workgroup_sum": workgroup_sum,
                "accumulator": accumulator,
                "sum_size": 10 if chordal else 4,
                "flops": 24 if chordal else 47,
                "transcendentals": 0 if chordal else 1,
                "bytes_per_rotation": 16,
                "bytes_per_weight": 4,
                "default": default,
                "error_bound_why": "derived for each set: 2 asin(2 |dM| / (gap - 2 |dM|))"
                if chordal
                else "measured, not derived: the iteration's fixed point moves with each step's "
                "log and atan2 error",
            }
        )
    return out


def means(seed=3, rates=None, skipped=(), counts=(1024, 16384, 65536), reps=3):
    """A claims.json "means" section (the means spec, section 2) drawn from `seed`: every set
    of MEAN_SPREADS x MEAN_KINDS, and the throughput of each build of REDUCTIONS not in
    `skipped` at each count. `rates` maps a build to its rotations per second (default: drawn);
    the 60-degree antipodal set's chordal bound is null (Infinity) and the 90-degree plain set's
    chordal error is over its bound, so that both show."""
    rng = np.random.default_rng(seed)
    rates = dict(rates or {})
    sets = []
    for spread in MEAN_SPREADS:
        theta = np.radians(spread)
        for weighted, antipodal in MEAN_KINDS:
            chordal_error = float(rng.uniform(1, 5) * 1e-7)
            bound = chordal_error * float(rng.uniform(3, 30))
            if spread == 90 and not (weighted or antipodal):
                bound = chordal_error / 2
            apart = float(theta**3 * rng.uniform(0.01, 0.05))
            sets.append(
                {
                    "spread_deg": spread,
                    "weighted": weighted,
                    "antipodal": antipodal,
                    "chordal": {
                        "kernel": "chordal_sum_per_subgroup",
                        "error_rad": chordal_error,
                        "error_bound_rad": None if (spread, antipodal) == (60, True) else bound,
                    },
                    "karcher": {
                        "kernel": "karcher_step_per_subgroup",
                        "error_rad": float(rng.uniform(1, 5) * 1e-7),
                        "iterations": int(rng.integers(3, 12)),
                        "converged": spread != 90 or not antipodal,
                        "oracle_iterations": int(rng.integers(5, 20)),
                    },
                    "chordal_to_karcher_rad": apart,
                    "device_chordal_to_karcher_rad": apart + float(rng.uniform(-1, 1) * 1e-7),
                    "naive_error_rad": float(rng.uniform(0.5, 2.5))
                    if antipodal
                    else apart * float(rng.uniform(0.5, 2)),
                }
            )
    rows = []
    copy_rate = 2e9  # bytes/s of the copy kernel
    for name, mean, workgroup_sum, accumulator, _ in REDUCTIONS:
        if name in skipped:
            continue
        rate = rates.setdefault(name, float(rng.uniform(0.5, 2.0) * 1e8))
        error = float(rng.uniform(1, 5) * (1e-13 if accumulator == "f64" else 1e-7))
        for n in counts:
            median = n / rate
            low, high = median * (1 - rng.uniform(0, 0.05)), median * (1 + rng.uniform(0, 0.05))
            rows.append(
                {
                    "kernel": name,
                    "mean": mean,
                    "workgroup_sum": workgroup_sum,
                    "accumulator": accumulator,
                    "rotations": n,
                    "bytes_read": 16 * n,
                    "seconds_median": median,
                    "seconds_min": low,
                    "seconds_max": high,
                    "rotations_per_second": n / median,
                    "copy_seconds_median": 24 * n / copy_rate,
                    "copy_points": n,
                    "fraction_of_copy": (16 * n / median) / copy_rate,
                    "error_rad": error * (1 + 0.1 * np.log2(n / counts[0])),
                }
            )
    return {
        "rotations": 4096,
        "tolerance_rad": 1e-6,
        "max_iterations": 50,
        "sets": sets,
        "throughput": {
            "repetitions": reps,
            "rows": rows,
            "rotations": list(counts),
            "skipped": [
                {"kernel": k, "reason": f"device 'llvmpipe' lacks shaderFloat64, which {k} needs"}
                for k in skipped
            ],
        },
    }


def table_rows(text, first_cell="| Mesa"):
    """The cells of each row of a Markdown table in `text` that starts with `first_cell`."""
    return [
        [c.strip() for c in line.strip().strip("|").split("|")]
        for line in text.splitlines()
        if line.startswith(first_cell)
    ]


def write(path, doc):
    """Write like libbenchmark: indented, NaN/Infinity as bare tokens."""
    with open(path, "w", encoding="utf-8") as handle:
        json.dump(doc, handle, indent=2, allow_nan=True)
    return path


def journal_line(fields):
    """A journal line as rotbench writes it: the fields after the 64-bit FNV-1a of their text."""
    text = json.dumps(fields, separators=(",", ":"))[1:]
    digest = 14695981039346656037
    for byte in text.encode("utf-8"):
        digest = ((digest ^ byte) * 1099511628211) % 2**64
    return f'{{"fnv1a":"{digest:016x}",' + text


def write_journal(path, doc, arguments=("run",), cut=False):
    """Write `doc` as the journal of an unfinished `rotbench run --json` (bench/output/journal.hpp):
    the identity line, then one line per case; with `cut`, the last case's line is cut halfway,
    as a kill during its write leaves it."""
    head = json.dumps({"context": doc["context"]})[:-1] + ', "benchmarks": [\n'
    cases = {}
    for entry in doc["benchmarks"]:
        cases.setdefault(entry["run_name"].split("/manual_time")[0], []).append(entry)
    identity = {"rotbench_journal": 2, "arguments": list(arguments), "build": "0 0"}
    identity.update(device="none", cases=len(cases) + 1, started="2026-01-01T00:00:00Z")
    identity["context"] = head
    lines = [journal_line(identity)]
    for name, entries in cases.items():
        runs = ",\n".join(json.dumps(e, indent=2, allow_nan=True) for e in entries)
        lines.append(journal_line({"case": name, "runs": runs}))
    text = "\n".join(lines) + "\n"
    if cut:
        text = text[: len(text) - len(lines[-1]) // 2 - 1]
    with open(path, "w", encoding="utf-8") as handle:
        handle.write(text)
    return path


def tool_env() -> dict:
    """The environment a tool runs in from this checkout: rotbench_tools on the path, as
    `pip install .` would put it."""
    path = os.environ.get("PYTHONPATH")
    return dict(
        os.environ,
        PYTHONPATH=TOOLS + (os.pathsep + path if path else ""),
        PYTHONDONTWRITEBYTECODE="1",
    )


def tool_command(name: str) -> list:
    """`rotbench-tools NAME`, run from this checkout with Debian's Python."""
    return [PYTHON, "-m", "rotbench_tools", name]


def run_tool(name, *args, timeout=60):
    """Run `rotbench-tools NAME` as a subprocess, as CI does; returns CompletedProcess."""
    return subprocess.run(
        [*tool_command(name), *map(str, args)],
        capture_output=True,
        text=True,
        timeout=timeout,
        cwd=REPO,
        env=tool_env(),
    )


def assert_bad_input(test, result, path):
    """The bad-input contract: exit 2, exactly one stderr line naming the file, no traceback."""
    test.assertEqual(result.returncode, 2, result.stdout + result.stderr)
    test.assertTrue(result.stderr.endswith("\n"), repr(result.stderr))
    test.assertEqual(len(result.stderr.splitlines()), 1, repr(result.stderr))
    test.assertNotIn("Traceback", result.stderr)
    test.assertIn(str(path), result.stderr)


def fail(doc, run_name, message="device lost"):
    """Turn one benchmark into what SkipWithError produces: error entries, no counters."""
    out = []
    for entry in doc["benchmarks"]:
        if entry["run_name"] != run_name:
            out.append(entry)
        elif entry["run_type"] == "iteration":
            out.append(
                {
                    k: entry[k]
                    for k in (
                        "name",
                        "family_index",
                        "per_family_instance_index",
                        "run_name",
                        "run_type",
                        "repetitions",
                        "repetition_index",
                        "threads",
                    )
                }
                | {
                    "error_occurred": True,
                    "error_message": message,
                    "iterations": 1,
                    "real_time": 0.0,
                    "cpu_time": 0.0,
                    "time_unit": "ns",
                }
            )
    return dict(doc, benchmarks=out)


if __name__ == "__main__":  # handy for eyeballing: fixtures.py OUT.json
    write(sys.argv[1], build(suite(families=("gpu", "cpu_simd", "cpu_glm", "cpu_copy")))[0])
