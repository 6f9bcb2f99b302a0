"""A run killed with SIGKILL at any point loses neither an existing results file nor the cases it
finished, and `--resume` completes it into the file an uninterrupted run would have written.

usage: test_interrupt.py ROTBENCH_BINARY

rotbench writes --json FILE.tmp and renames it over FILE only when the run completes, and keeps
each finished case in FILE.partial as it finishes (bench/output/journal.hpp). So a kill must leave
FILE byte for byte as it was and FILE.partial readable, and `run ... --resume` must then write FILE
with the same entries, in the same order, with the same accuracy, as an uninterrupted run; only
the timings may differ. The kill lands while the device is being opened, while a case runs
(once the journal holds one case, and three), and in the middle of a journal line (the test hook
ROTBENCH_TEST_KILL_DURING_JOURNAL=K writes half of the K-th case's line and kills the process).
A journal that keeps a case is refused, in one line, by a run without --resume, and by a
--resume of another command, build or device.
"""
import json
import os
import signal
import subprocess
import sys
import tempfile
import time

from fixtures import journal_line  # tests/python, on PYTHONPATH (tests/CMakeLists.txt)
from rotbench_tools import rotbench_json as rj


# Six cases, each about half a second here (two repetitions of 0.1 s of device time, a third of
# the wall time at 64Ki points, where Google Benchmark's default would take 0.5 s): a kill can
# land between and inside them.
ARGS = ["run", "--kernels", "copy,quat_fast", "--layouts", "soa,padded", "--points", "64Ki"]
ARGS += ["--no-cpu", "--repetitions", "2", "--benchmark_min_time=0.1"]
# What does not depend on timing: the entry's identity and the accuracy counters.
STABLE = ("name", "run_type", "aggregate_name", "repetitions", "repetition_index", "error_occurred")
STABLE += ("max_err_eps", "rms_err_eps", "error_bound_eps", "bytes_per_point", "points", "dim")
SYSTEM_LAVAPIPE = "/usr/share/vulkan/icd.d/lvp_icd.x86_64.json"


def run(binary, extra, path, env=None, check=True):
    r = subprocess.run(
        [binary] + ARGS + ["--json", path] + extra,
        capture_output=True,
        text=True,
        timeout=600,
        env=dict(os.environ, **(env or {})),
    )
    if check and r.returncode != 0:
        raise SystemExit(f"rotbench exited {r.returncode}: {r.stderr.strip()[-500:]}")
    return r


def stable(doc):
    return [{k: e.get(k) for k in STABLE} for e in doc["benchmarks"]]


def same_as_uninterrupted(path, reference):
    """'' when FILE equals the uninterrupted run's apart from timings, else what differs."""
    doc = json.load(open(path))
    if os.path.exists(path + ".partial"):
        return "the journal is still there after the run completed"
    got, want = stable(doc), stable(reference)
    if [e["name"] for e in got] != [e["name"] for e in want]:
        return f"entries {[e['name'] for e in got]} != {[e['name'] for e in want]}"
    for g, w in zip(got, want):
        if g != w:
            return f"{g['name']}: {g} != {w}"
    if "rotbench_resumed" not in doc["context"]:
        return "the context does not say the run was resumed"
    return ""


def kill_after(binary, path, delay=None, cases=None):
    """Start a run and kill it with SIGKILL after `delay` seconds, or once its journal holds
    `cases` finished cases (the kill then lands while the next case runs, whatever the speed
    of the build: an ASan build on a loaded machine is many times slower)."""
    p = subprocess.Popen(
        [binary] + ARGS + ["--json", path], stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL
    )
    if delay is not None:
        time.sleep(delay)
    else:
        deadline = time.monotonic() + 300
        while p.poll() is None and time.monotonic() < deadline:
            try:
                if open(path + ".partial", "rb").read().count(b"\n") >= 1 + cases:
                    break
            except FileNotFoundError:
                pass
            time.sleep(0.01)
    p.send_signal(signal.SIGKILL)
    p.wait(timeout=60)


def check(results, name, problem):
    print(f"{name}: {'ok' if not problem else 'FAIL: ' + problem}")
    results.append(not problem)


def journal_cases(path):
    """The cases a journal holds, as the report scripts read it."""
    return len({b for b in rj.load_run(path, journal_ok=True).benchmarks})


def main():
    binary = sys.argv[1]
    results = []
    with tempfile.TemporaryDirectory() as tmp:
        path = os.path.join(tmp, "results.json")
        run(binary, [], path)
        reference = json.load(open(path))
        before = open(path, "rb").read()

        for when in ({"delay": 0.05}, {"cases": 1}, {"cases": 3}):
            what = f"after {when['delay']} s" if "delay" in when else f"after case {when['cases']}"
            kill_after(binary, path, **when)
            intact = open(path, "rb").read() == before
            check(results, f"kill -9 {what}: results file intact", "" if intact else "changed")
            if "delay" in when:
                # Killed while the device was being opened: no case finished, and a fresh run
                # may overwrite a journal that holds none (the run's lock made it empty).
                journal = path + ".partial"
                empty = not os.path.exists(journal) or os.path.getsize(journal) == 0
                empty = empty or journal_cases(journal) == 0
                check(results, f"kill -9 {what}: no case kept", "" if empty else "a case kept")
                continue
            print(f"    the journal holds {journal_cases(path + '.partial')} finished case(s)")
            r = run(binary, [], path, check=False)
            refused = r.returncode == 2 and "add --resume" in r.stderr
            check(
                results, "a run without --resume refuses the journal", "" if refused else r.stderr
            )
            run(binary, ["--resume"], path)
            check(results, f"kill -9 {what}, --resume", same_as_uninterrupted(path, reference))
            before = open(path, "rb").read()  # the file the next kill must leave as it is

        for k in (1, 3):
            run(binary, [], path, env={"ROTBENCH_TEST_KILL_DURING_JOURNAL": str(k)}, check=False)
            cut = not open(path + ".partial", "rb").read().endswith(b"\n")
            check(
                results, f"kill -9 inside journal line {k}: the line is cut", "" if cut else "whole"
            )
            run(binary, ["--resume"], path)
            check(
                results,
                f"kill -9 inside journal line {k}, --resume",
                same_as_uninterrupted(path, reference),
            )

        # Journals of another command, build or device.
        run(binary, [], path, env={"ROTBENCH_TEST_KILL_DURING_JOURNAL": "2"}, check=False)
        journal = path + ".partial"
        original = open(journal).read()
        refusals = [
            (["--resume", "--seed", "2"], {}, "another command"),
            (["--resume"], {"VK_DRIVER_FILES": SYSTEM_LAVAPIPE}, "another device"),
        ]
        for extra, env, says in refusals:
            r = run(binary, extra, path, env=env, check=False)
            ok = r.returncode == 2 and says in r.stderr and len(r.stderr.strip().splitlines()) == 1
            check(results, f"--resume refuses a journal of {says}", "" if ok else r.stderr.strip())
        first, _, rest = original.partition("\n")
        identity = json.loads(first)
        del identity["fnv1a"]  # its checksum made again: the build is what differs
        identity["build"] = "0000000 0"
        with open(journal, "w") as f:
            f.write(journal_line(identity) + "\n" + rest)
        r = run(binary, ["--resume"], path, check=False)
        ok = r.returncode == 2 and "another build" in r.stderr
        check(
            results, "--resume refuses a journal of another build", "" if ok else r.stderr.strip()
        )
        unchanged = open(journal).read().partition("\n")[2] == rest
        check(results, "a refused journal is kept as it was", "" if unchanged else "changed")

    failed = results.count(False)
    print(f"interrupt: {len(results) - failed} passed, {failed} failed")
    sys.exit(1 if failed else 0)


if __name__ == "__main__":
    main()
