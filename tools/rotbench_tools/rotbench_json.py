"""Load and validate rotbench's Google Benchmark 1.7.1 JSON (see docs/benchmark-json.md).

rotbench-tools compare and rotbench-tools report both import this module so that they accept
and reject exactly the same files, find a benchmark's copy ceiling the same way, and compute the
fraction of ceiling the same way. Everything a user can get wrong about an input file surfaces as
BadInput, which the scripts print as one line and turn into exit status 2.
"""
from __future__ import annotations

import argparse
import json
import math
import os
import re
import socket
import stat
import sys
import tempfile
from dataclasses import dataclass, field
from typing import Callable, Iterable, Optional, Sequence

import numpy as np

#: The context key naming each dimension's copy kernel, the memory-bandwidth ceiling of the
#: benchmarks of that `dim`: a JSON object {"3": "copy", "2": "copy2"} the suite writes from its
#: kernel table (src/suite/context.cpp), so that no tool restates which kernel is a ceiling.
CEILINGS_KEY = "rotbench_ceilings"

#: Counters every iteration entry must carry: throughput, shape and the accuracy verdict.
#: The contract promises more (rms_err_eps, e2e_seconds, ...); those stay optional so a
#: missing optional counter degrades a report cell instead of rejecting the file.
REQUIRED_COUNTERS = (
    "bytes_per_second",
    "points_per_second",
    "dim",
    "points",
    "max_err_eps",
    "error_bound_eps",
)

#: The layout field of the catalogue's benchmarks (`gpu/<kernel>/record/<points>`):
#: per-element kernels with no copy ceiling of their own, kept apart in Run.records so that the
#: gate and the point-kernel report never pair them with one.
RECORD_LAYOUT = "record"
RECORD_REQUIRED_COUNTERS = (
    "bytes_per_second",
    "points_per_second",
    "points",
    "max_err_eps",
    "error_bound_eps",
)

#: A catalogue kernel's compute-only build (`rotbench run --rooflines`): its output is a sum per
#: invocation, so it has a rate but no error.
COMPUTE_ONLY_FAMILY = "gpu_compute"
COMPUTE_ONLY_REQUIRED_COUNTERS = ("bytes_per_second", "points_per_second", "points")

#: Rates that divide other rates: zero, negative or non-finite values would make every
#: derived ratio meaningless, so they are rejected up front.
POSITIVE_COUNTERS = ("bytes_per_second", "points_per_second")

#: Keys Google Benchmark writes next to the counters; everything else numeric is a counter.
_STANDARD_KEYS = frozenset(
    {
        "name",
        "family_index",
        "per_family_instance_index",
        "run_name",
        "run_type",
        "repetitions",
        "repetition_index",
        "threads",
        "iterations",
        "real_time",
        "cpu_time",
        "time_unit",
        "aggregate_name",
        "aggregate_unit",
        "error_occurred",
        "error_message",
        "label",
        "big_o",
        "rms",
        "complexity_n",
    }
)

#: The exact costs of a case in a `rotbench run --count-instructions` file: callgrind's
#: instructions and its estimated cycles per point of one run.
COUNT_COUNTERS = ("instructions_per_point", "estimated_cycles_per_point")

#: What counts depend on besides the code: the CPU, and the instruction set it showed the
#: process (valgrind shows AVX2 where the machine has AVX-512, and llvmpipe compiles for it).
COUNT_CONTEXT_KEYS = ("rotbench_cpu_model", "rotbench_isa")


class BadInput(Exception):
    """A problem with an input file (or output path) that the user has to fix.

    The message always starts with the offending path so that a single stderr line is
    enough to act on, which is what CI logs need.
    """

    def __init__(self, path: str, problem: str):
        super().__init__(f"{path}: {problem}")


@dataclass(frozen=True)
class Key:
    """The identity of a benchmark parsed from `<family>/<kernel>/<layout>/<points>[/...]`.

    `suffix` keeps whatever Google Benchmark appended (`manual_time`, `real_time`,
    `threads:N`, ...) so two variants of one workload never collapse into one.
    """

    family: str
    kernel: str
    layout: str
    points: int
    suffix: str = ""


@dataclass
class Benchmark:
    """All iteration entries of one run_name, indexed by repetition_index."""

    run_name: str
    key: Key
    source: str
    reps: dict = field(default_factory=dict)  # repetition_index -> {counter: float}
    is_ceiling: bool = False  # a copy kernel: the yardstick, not a subject

    @property
    def family(self) -> str:
        return self.key.family

    @property
    def kernel(self) -> str:
        return self.key.kernel

    @property
    def layout(self) -> str:
        return self.key.layout

    @property
    def points(self) -> int:
        return self.key.points

    @property
    def dim(self) -> int:
        return int(self.reps[min(self.reps)]["dim"])

    def samples(self, counter: str) -> np.ndarray:
        """Per-repetition values in repetition order; NaN where the counter is absent."""
        return np.array(
            [self.reps[i].get(counter, math.nan) for i in sorted(self.reps)], dtype=float
        )

    def median(self, counter: str) -> float:
        values = self.samples(counter)
        return float(np.median(values)) if values.size else math.nan

    def worst(self, counter: str) -> float:
        """The largest value over repetitions; NaN if any repetition is NaN.

        Accuracy counters are measured once per benchmark and repeated in every entry, so
        this is just "the" value, but taking the max keeps a disagreeing entry visible.
        """
        values = self.samples(counter)
        if values.size == 0 or np.isnan(values).any():
            return math.nan
        return float(values.max())

    def process_medians(self, counter: str) -> np.ndarray:
        """The median of the counter in each process that measured it."""
        return self.medians_by_process(
            np.array([self.reps[i].get(counter, math.nan) for i in sorted(self.reps)], dtype=float)
        )

    def medians_by_process(self, values: np.ndarray) -> np.ndarray:
        """The median of `values` (one per repetition, in repetition order) over each process's
        repetitions (rotbench-tools merge-runs records each repetition's `process_index`; a file
        without it is one process), in process order."""
        process = np.array([self.reps[i].get("process_index", 0.0) for i in sorted(self.reps)])
        return np.array(
            [np.median(values[process == p]) for p in sorted(set(process.tolist()))], dtype=float
        )

    def cv_percent(self, counter: str = "points_per_second") -> float:
        """Coefficient of variation over repetitions, in percent (NaN below 2 repetitions)."""
        values = self.samples(counter)
        if values.size < 2 or not np.isfinite(values).all() or values.mean() == 0:
            return math.nan
        return float(values.std(ddof=1) / values.mean() * 100.0)


@dataclass
class Run:
    """One benchmark output file: its context, its benchmarks and its failed benchmarks."""

    path: str
    context: dict
    benchmarks: dict  # run_name -> Benchmark
    failed: dict  # Key -> (run_name, error_message), benchmarks that called SkipWithError
    records: dict = field(default_factory=dict)  # run_name -> Benchmark, the catalogue
    ceilings: dict = field(default_factory=dict)  # dim -> the copy kernel of that dimension
    # A journal (FILE.partial) of a run that did not complete: what it holds, in words.
    partial: Optional[str] = None

    def find(
        self,
        family: str,
        kernel: str,
        layout: str,
        points: int,
        dim: Optional[int] = None,
        suffix: Optional[str] = None,
    ) -> Optional[Benchmark]:
        """The benchmark with these coordinates, preferring the same name suffix."""
        matches = [
            b
            for b in self.benchmarks.values()
            if (b.family, b.kernel, b.layout, b.points) == (family, kernel, layout, points)
            and (dim is None or b.dim == dim)
        ]
        same_suffix = [b for b in matches if b.key.suffix == suffix]
        chosen = same_suffix or sorted(matches, key=lambda b: b.run_name)
        return chosen[0] if chosen else None

    def ceiling_of(self, bench: Benchmark) -> Optional[Benchmark]:
        """The copy/copy2 benchmark of the same family, layout and points with equal dim."""
        kernel = self.ceilings[bench.dim]
        return self.find(
            bench.family, kernel, bench.layout, bench.points, dim=bench.dim, suffix=bench.key.suffix
        )

    def require_ceilings(self, benches: Iterable[Benchmark]) -> None:
        """Reject the file if a benchmark's ceiling is absent: every ratio needs one."""
        for bench in benches:
            if self.ceiling_of(bench) is not None:
                continue
            kernel = self.ceilings[bench.dim]
            want = f"{bench.family}/{kernel}/{bench.layout}/{bench.points}"
            failure = self._failure_of(bench.family, kernel, bench.layout, bench.points)
            if failure:
                raise BadInput(
                    self.path, f"ceiling {failure[0]} of {bench.run_name} " f"failed: {failure[1]}"
                )
            raise BadInput(
                self.path,
                f"{bench.run_name} has no ceiling benchmark {want} "
                f"(dim {bench.dim}) in the same file",
            )

    def _failure_of(self, family, kernel, layout, points):
        for key, failure in sorted(self.failed.items(), key=lambda kv: kv[1][0]):
            if (key.family, key.kernel, key.layout, key.points) == (family, kernel, layout, points):
                return failure
        return None

    def select(self, families: Optional[Sequence[str]] = None) -> dict:
        """Benchmarks whose family is in `families` (all when None), by run_name."""
        return {
            name: b
            for name, b in self.benchmarks.items()
            if families is None or b.family in families
        }

    def context_str(self, key: str) -> str:
        """A context value as text, '' when absent, so callers can fall back cleanly."""
        value = self.context.get(key)
        return "" if value is None else str(value).strip()

    def declared(self) -> dict:
        """The kernels declared in files (`rotbench run --kernel-file`), not rotbench's own:
        name -> {declaration, shader, shader_sha256, spirv_sha256}."""
        text = self.context_str("rotbench_kernel_files")
        try:
            found = json.loads(text) if text else {}
        except ValueError:
            raise BadInput(self.path, "its context's rotbench_kernel_files is not JSON")
        return found if isinstance(found, dict) else {}

    def kernel_label(self, kernel: str) -> str:
        """The kernel's name as a table shows it: a declared kernel marked as one."""
        return f"{kernel} (declared)" if kernel in self.declared() else kernel


def fraction_of_ceiling(bench: Benchmark, ceiling: Benchmark) -> np.ndarray:
    """Per-repetition bytes/s divided by the ceiling's bytes/s at the same repetition_index.

    Throughput of one process drifts up to 2x between processes on shared machines, but a
    kernel and its copy ceiling measured in the same process drift together; the ratio
    cancels that. When the repetition sets differ there is no pairing, so each repetition
    is divided by the ceiling's median instead.
    """
    if bench.reps.keys() == ceiling.reps.keys():
        order = sorted(bench.reps)
        return np.array(
            [
                bench.reps[i]["bytes_per_second"] / ceiling.reps[i]["bytes_per_second"]
                for i in order
            ],
            dtype=float,
        )
    return bench.samples("bytes_per_second") / ceiling.median("bytes_per_second")


# --------------------------------------------------------------------------- loading


def read_json(path: str):
    """Parse a file as JSON, turning every way it can fail into a one-line BadInput."""
    try:
        with open(path, "rb") as handle:
            raw = handle.read()
    except FileNotFoundError:
        raise BadInput(path, "no such file") from None
    except IsADirectoryError:
        raise BadInput(path, "is a directory, expected a JSON file") from None
    except OSError as err:
        raise BadInput(path, f"cannot read: {err.strerror or err}") from None
    if not raw.strip():
        raise BadInput(path, "empty file, expected Google Benchmark JSON")
    try:
        text = raw.decode("utf-8")
    except UnicodeDecodeError:
        raise BadInput(path, "not UTF-8 text, expected Google Benchmark JSON") from None
    try:
        return json.loads(text)
    except json.JSONDecodeError as err:
        raise BadInput(path, _describe_json_error(text, err)) from None
    except (RecursionError, ValueError) as err:
        raise BadInput(path, f"not valid JSON: {err}") from None


def _describe_json_error(text: str, err: json.JSONDecodeError) -> str:
    """Tell a truncated file (interrupted benchmark run) apart from one that is not JSON."""
    if err.pos >= len(text.rstrip()) or err.msg.startswith("Unterminated string"):
        return f"truncated JSON (input ends at line {err.lineno} column {err.colno})"
    if not text.lstrip().startswith(("{", "[")):
        return "not JSON (expected Google Benchmark JSON output)"
    return f"not valid JSON: {err.msg} at line {err.lineno} column {err.colno}"


def read_journal(path: str, text: str) -> Optional[tuple]:
    """A `rotbench run --json FILE` journal (FILE.partial, bench/output/journal.hpp) as (document,
    description), or None when the text is not one. Its last line may be cut by a kill."""
    first, _, rest = text.partition("\n")
    try:
        identity = json.loads(first)
    except ValueError:
        return None
    if not isinstance(identity, dict) or "rotbench_journal" not in identity:
        return None
    try:
        context = json.loads(identity["context"] + "]}")["context"]
    except (KeyError, TypeError, ValueError):
        raise BadInput(path, "journal without the context of its run") from None
    entries, cases = [], 0
    for line in rest.split("\n"):
        try:
            case = json.loads(line)
            entries += json.loads("[" + case["runs"] + "]")
            cases += 1
        except (KeyError, TypeError, ValueError):
            continue  # the line a kill cut, or an empty one
    total = identity.get("cases", "?")
    description = (
        f"`{path}` is the journal of a run that did not complete: {cases} of {total} cases, "
        f"started {identity.get('started', '?')}"
    )
    return {"context": context, "benchmarks": entries}, description


def partial_notes(runs: Iterable[Optional[Run]]) -> str:
    """A report's warning that some of its inputs are journals of unfinished runs ('' if none)."""
    notes = [f"- {run.partial}" for run in runs if run is not None and run.partial]
    return "**Partial results.**\n\n" + "\n".join(notes) if notes else ""


def load_run(path: str, journal_ok: bool = False) -> Run:
    """Read and validate one rotbench output file (benchmark shape, names, counters); with
    journal_ok, the journal of an unfinished run too (Run.partial says so)."""
    partial = None
    try:
        with open(path, "rb") as handle:
            journal = read_journal(path, handle.read().decode("utf-8", "replace"))
    except OSError:
        journal = None  # read_json says why
    if journal and not journal_ok:
        raise BadInput(path, "is the journal of a run that did not complete, not its results")
    if journal:
        doc, partial = journal
    else:
        doc = read_json(path)
    if not isinstance(doc, dict):
        raise BadInput(
            path,
            f"top level is a JSON {_json_type(doc)}, expected an object "
            "with 'context' and 'benchmarks'",
        )
    entries = doc.get("benchmarks")
    if not isinstance(entries, list):
        raise BadInput(path, "no 'benchmarks' list (not Google Benchmark JSON output)")
    if not entries:
        raise BadInput(path, "'benchmarks' list is empty")
    context = doc.get("context", {})
    if not isinstance(context, dict):
        raise BadInput(path, "'context' is not an object")
    benchmarks, failed = _parse_entries(path, entries)
    records = {name: b for name, b in benchmarks.items() if b.layout == RECORD_LAYOUT}
    benchmarks = {name: b for name, b in benchmarks.items() if b.layout != RECORD_LAYOUT}
    if not benchmarks and not failed and not records:
        raise BadInput(
            path,
            "no iteration entries, only aggregates (run without "
            "--benchmark_report_aggregates_only)",
        )
    ceilings = _ceilings(path, context) if benchmarks else {}
    for bench in benchmarks.values():
        bench.is_ceiling = bench.kernel in ceilings.values()
        if bench.dim not in ceilings:
            raise BadInput(
                path,
                f"{bench.run_name}: context {CEILINGS_KEY} names no copy kernel "
                f"of dim {bench.dim}",
            )
    return Run(
        path=path,
        context=context,
        benchmarks=benchmarks,
        failed=failed,
        records=records,
        ceilings=ceilings,
        partial=partial,
    )


def _ceilings(path: str, context: dict) -> dict:
    text = context.get(CEILINGS_KEY)
    if not isinstance(text, str):
        raise BadInput(path, f"context has no {CEILINGS_KEY} (not written by rotbench run)")
    try:
        value = json.loads(text)
        return {int(dim): str(kernel) for dim, kernel in value.items()}
    except (ValueError, AttributeError, TypeError):
        raise BadInput(
            path, f"context {CEILINGS_KEY} is not a JSON object of dim to " f"kernel: {text!r}"
        ) from None


def load_runs(paths: Sequence[str], journal_ok: bool = False) -> list:
    return [load_run(path, journal_ok) for path in paths]


def load_counts(path: str) -> Run:
    """A `rotbench run --count-instructions` file: a run whose every benchmark has the
    COUNT_COUNTERS and whose context names the CPU and instruction set they were counted on."""
    run = load_run(path)
    for bench in list(run.benchmarks.values()) + list(run.records.values()):
        missing = [c for c in COUNT_COUNTERS if math.isnan(bench.worst(c))]
        if missing:
            raise BadInput(
                path,
                f"{bench.run_name} has no {', '.join(missing)} (not a "
                "`rotbench run --count-instructions` file)",
            )
    for key in COUNT_CONTEXT_KEYS:
        if not run.context_str(key):
            raise BadInput(path, f"context has no {key}, which counts depend on")
    return run


@dataclass
class JitCounts:
    """Static instruction counts of each case's JIT code (rotbench-tools codegen --dump)."""

    path: str
    context: dict
    cases: dict  # run name without Google Benchmark's suffix -> {class: count, "total": n}

    def context_str(self, key: str) -> str:
        value = self.context.get(key)
        return "" if value is None else str(value).strip()


def load_jit_counts(path: str) -> JitCounts:
    doc = read_json(path)
    if not isinstance(doc, dict) or not isinstance(doc.get("cases"), dict) or not doc["cases"]:
        raise BadInput(path, "no 'cases' object (not a rotbench-tools codegen --dump file)")
    for name, counts in doc["cases"].items():
        if not isinstance(counts, dict) or not isinstance(counts.get("total"), int):
            raise BadInput(path, f"case {name!r} has no integer 'total'")
    context = doc.get("context", {})
    if not isinstance(context, dict):
        raise BadInput(path, "'context' is not an object")
    return JitCounts(path, context, doc["cases"])


def case_name(run_name: str) -> str:
    """`<family>/<kernel>/<layout>/<points>` of a run name, without what Google Benchmark
    appends (`/iterations:1`, `/manual_time`, ...)."""
    return "/".join(run_name.split("/")[:4])


def case_points(run_name: str) -> int:
    """The points of a run name's case (`<family>/<kernel>/<layout>/<points>`), 0 without them."""
    parts = run_name.split("/")
    return int(parts[3]) if len(parts) > 3 and parts[3].isdigit() else 0


def _json_type(value) -> str:
    return {
        list: "array",
        str: "string",
        int: "number",
        float: "number",
        bool: "boolean",
        type(None): "null",
    }.get(type(value), type(value).__name__)


def _parse_entries(path: str, entries: list):
    """Group iteration entries by run_name; skip aggregates; collect failed benchmarks."""
    benchmarks: dict = {}
    failed: dict = {}
    for position, entry in enumerate(entries):
        if not isinstance(entry, dict):
            raise BadInput(path, f"benchmarks[{position}] is not an object")
        run_name = entry.get("run_name")
        if not isinstance(run_name, str) or not run_name:
            raise BadInput(path, f"benchmarks[{position}] has no run_name")
        run_type = entry.get("run_type")
        if run_type == "aggregate":
            continue
        if run_type != "iteration":
            raise BadInput(
                path,
                f"{run_name}: run_type is {run_type!r}, expected " "'iteration' or 'aggregate'",
            )
        key = parse_name(path, run_name)
        if entry.get("error_occurred"):
            message = str(entry.get("error_message") or "error_occurred").replace("\n", " ")
            failed[key] = (run_name, message)
            continue
        bench = benchmarks.setdefault(run_name, Benchmark(run_name, key, path))
        _add_repetition(path, bench, entry)
    for key, (run_name, _) in failed.items():
        benchmarks.pop(run_name, None)  # a benchmark that failed once is not trustworthy
    return benchmarks, failed


def parse_name(path: str, run_name: str) -> Key:
    """Split `<family>/<kernel>/<layout>/<points>[/suffix...]`, rejecting other names."""
    parts = run_name.split("/")
    if len(parts) < 4 or not all(parts[:3]) or not parts[3].isdigit():
        raise BadInput(
            path, f"benchmark name {run_name!r} is not " "<family>/<kernel>/<layout>/<points>"
        )
    return Key(parts[0], parts[1], parts[2], int(parts[3]), "/".join(parts[4:]))


def _add_repetition(path: str, bench: Benchmark, entry: dict) -> None:
    index = entry.get("repetition_index", len(bench.reps))
    if isinstance(index, bool) or not isinstance(index, int) or index < 0:
        raise BadInput(
            path, f"{bench.run_name}: repetition_index {index!r} is not a non-negative integer"
        )
    if index in bench.reps:
        raise BadInput(path, f"{bench.run_name}: repetition_index {index} appears twice")
    if bench.family == COMPUTE_ONLY_FAMILY:
        required = COMPUTE_ONLY_REQUIRED_COUNTERS
    elif bench.layout == RECORD_LAYOUT:
        required = RECORD_REQUIRED_COUNTERS
    else:
        required = REQUIRED_COUNTERS
    bench.reps[index] = _counters(path, bench.run_name, entry, required)


def _counters(path: str, run_name: str, entry: dict, required: Sequence[str]) -> dict:
    """The numeric top-level keys of an entry, checked against `required`."""
    counters = {}
    for name, value in entry.items():
        if name in _STANDARD_KEYS:
            continue
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            raise BadInput(path, f"{run_name}: counter {name!r} is not a number")
        counters[name] = float(value)
    missing = [name for name in required if name not in counters]
    if missing:
        raise BadInput(
            path,
            f"{run_name}: missing counter{'s' if len(missing) > 1 else ''} "
            f"{', '.join(missing)}",
        )
    for name in POSITIVE_COUNTERS:
        if not (math.isfinite(counters[name]) and counters[name] > 0):
            raise BadInput(
                path,
                f"{run_name}: {name} is {counters[name]!r}, expected a positive finite rate",
            )
    if required is REQUIRED_COUNTERS and counters["dim"] not in (2.0, 3.0):
        raise BadInput(path, f"{run_name}: dim is {counters['dim']!r}, expected 2 or 3")
    return counters


# --------------------------------------------------------------------------- writing


FD_PATHS = re.compile(r"^/(dev/fd|proc/self/fd|proc/thread-self/fd)/(\d+)$")
STD_PATHS = {"/dev/stdin": 0, "/dev/stdout": 1, "/dev/stderr": 2}


def output_target(path: str):
    """Where an output path leads, as rotbench's own programs see it (src/report/output.hpp):
    ("file", FILE) for a regular file or a new path, the symlinks it names followed; ("fd", N)
    for `-` (stdout), /dev/stdout, /dev/fd/N and the like; ("stream", PATH) for a character or
    block device, a FIFO or a socket, or a symlink to one."""
    if path == "-":
        return "fd", 1
    p = path
    for _ in range(40):
        match = FD_PATHS.match(p)
        if p in STD_PATHS or match:
            return "fd", STD_PATHS[p] if p in STD_PATHS else int(match.group(2))
        try:
            st = os.lstat(p)
        except OSError:
            break  # a new file (also where a dangling link points)
        if stat.S_ISLNK(st.st_mode):
            p = os.path.join(os.path.dirname(p), os.readlink(p))
            continue
        if stat.S_ISDIR(st.st_mode):
            raise BadInput(path, "is a folder, not a file")
        if not stat.S_ISREG(st.st_mode):
            return "stream", p
        break
    return "file", p


_stdout_fd = 1  # where `-` writes (route_stdout_to_stderr moves it)
OUTPUT_OPTIONS = ("--out", "--json", "--markdown", "--readme")


def route_stdout_to_stderr(argv: Sequence[str]) -> None:
    """When an output option of `argv` names stdout (`-`, /dev/stdout): the process's stdout
    becomes its stderr, so that what a tool prints stays out of the data, and the output goes to
    the original stdout."""
    global _stdout_fd
    for i, arg in enumerate(argv):
        name, eq, value = arg.partition("=")
        if name not in OUTPUT_OPTIONS or (not eq and i + 1 >= len(argv)):
            continue
        try:
            if output_target(value if eq else argv[i + 1]) != ("fd", 1):
                continue
        except BadInput:
            continue
        if _stdout_fd == 1:
            sys.stdout.flush()
            _stdout_fd = os.dup(1)
            os.dup2(2, 1)
        return


def _write_stream(kind: str, where, path: str, data: bytes) -> None:
    try:
        if kind == "fd":
            sys.stdout.flush()
            fd, close = (_stdout_fd if where == 1 else where), False
        elif stat.S_ISSOCK(os.stat(where).st_mode):
            sock = socket.socket(socket.AF_UNIX, socket.SOCK_STREAM)
            with sock:
                sock.connect(where)
                sock.sendall(data)
            return
        else:
            fd, close = os.open(where, os.O_WRONLY | os.O_NOCTTY), True
        try:
            view = memoryview(data)
            while view:
                view = view[os.write(fd, view) :]
        finally:
            if close:
                os.close(fd)
    except OSError as err:
        raise BadInput(path, f"cannot write: {err.strerror or err}") from None


def write_atomic(path: str, data: bytes) -> None:
    """Write an output where the user points it (src/report/output.hpp has the rules): a file
    beside itself and os.replace'd in, keeping an existing file's mode and owner, so readers see
    old or new, never half; a device, FIFO, socket, `-` or /dev/stdout in place, once."""
    kind, where = output_target(path)
    if kind != "file":
        _write_stream(kind, where, path, data)
        return
    folder = os.path.dirname(where) or "."
    try:
        os.makedirs(folder, exist_ok=True)
        fd, tmp = tempfile.mkstemp(dir=folder, prefix=f".{os.path.basename(where)}.", suffix=".tmp")
    except OSError as err:
        raise BadInput(folder, f"cannot create output: {err.strerror or err}") from None
    try:
        with os.fdopen(fd, "wb") as handle:
            handle.write(data)
            try:
                old = os.stat(where)
            except FileNotFoundError:
                umask = os.umask(0)
                os.umask(umask)
                os.fchmod(handle.fileno(), 0o666 & ~umask)
            else:
                try:
                    os.fchown(handle.fileno(), old.st_uid, old.st_gid)
                except PermissionError:
                    pass  # as cp keeps it where it may: another user's file becomes this user's
                os.fchmod(handle.fileno(), stat.S_IMODE(old.st_mode))
        os.replace(tmp, where)
    except BaseException as err:
        try:
            os.unlink(tmp)
        except OSError:
            pass
        if isinstance(err, OSError):
            raise BadInput(path, f"cannot write: {err.strerror or err}") from None
        raise


# --------------------------------------------------------------------------- CLI plumbing


class OneLineArgumentParser(argparse.ArgumentParser):
    """argparse prints usage plus an error over several lines; CI wants one line, exit 2."""

    def error(self, message):  # noqa: D401 - argparse API
        self.exit(2, f"{self.prog}: {message} (see --help)\n")


def split_run_arguments(argv: Sequence[str]) -> tuple:
    """A tool's own arguments and, after `--`, those it hands to `rotbench run` as they are."""
    if "--" not in argv:
        return list(argv), []
    cut = list(argv).index("--")
    return list(argv[:cut]), list(argv[cut + 1 :])


def parse_families(text: Optional[str]) -> Optional[list]:
    """`gpu,cpu_simd` -> ['gpu', 'cpu_simd']; None means every family."""
    if text is None:
        return None
    families = [part.strip() for part in text.split(",") if part.strip()]
    if not families:
        raise argparse.ArgumentTypeError("--families needs at least one family name")
    return families


def run_main(prog: str, main: Callable[[list], int]) -> None:
    """Run a script's main and exit with its status; bad input becomes one stderr line.

    Unexpected exceptions are bugs, but CI parses stderr, so they are also printed as one
    line (with the exception type) rather than a traceback.
    """
    try:
        route_stdout_to_stderr(sys.argv[1:])
        status = main(sys.argv[1:])
    except BadInput as err:
        _die(prog, str(err))
    except KeyboardInterrupt:
        _die(prog, "interrupted", status=130)
    except Exception as err:  # pragma: no cover - only reached on a bug
        _die(prog, f"internal error: {type(err).__name__}: {err}")
    sys.exit(status)


def command(prog: str, main: Callable[[list], int]) -> Callable[[], None]:
    """A command's entry point: run_main(prog, main), as `rotbench-tools NAME` calls it."""
    return lambda: run_main(prog, main)


def _die(prog: str, message: str, status: int = 2) -> None:
    one_line = re.sub(r"\s*\n\s*", " ", message).strip()
    print(f"{prog}: {one_line}", file=sys.stderr)
    sys.exit(status)
