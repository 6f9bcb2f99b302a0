"""Runs every row of docs/bad-input.md through the real programs.

usage: test_bad_input.py ROTBENCH_BINARY docs/bad-input.md

Each row must exit with its code and print exactly one stderr line containing its text; no row
may crash, hang or print a sanitizer report or a Python traceback. A row whose command begins
with `nobody` runs as that user (runuser); it, and a row that names a device node only root can
make, is skipped when the test does not run as root.
"""
import fcntl
import os
import re
import shlex
import stat
import subprocess
import sys
import tempfile

import numpy as np

import bad_kernel_files
import fixtures  # tests/python, on PYTHONPATH (tests/CMakeLists.txt)

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.dirname(os.path.dirname(HERE))

ROW = re.compile(r"^\|\s*(\d+)\s*\|\s*`(.+)`\s*\|\s*(\d+)\s*\|\s*(.+?)\s*\|\s*$")
PROGRESS = re.compile(r"^\[\d+/\d+( done)?\] ")
FORBIDDEN = ("Sanitizer", "Traceback", "terminate called", "Segmentation", "core dumped")


def write_files(tmp):
    """The input files the table names, built from the synthetic-run fixtures."""
    specs = fixtures.suite(kernels=("mat3", "complex"))
    good, _ = fixtures.build(specs)
    other, _ = fixtures.build(
        fixtures.suite(kernels=("quat_fast",), layouts=("padded",), points=(4096,))
    )
    noceiling = dict(good, benchmarks=[b for b in good["benchmarks"] if "/copy" not in b["name"]])
    files = {
        name: os.path.join(tmp, name + ".json")
        for name in (
            "good",
            "other",
            "empty",
            "truncated",
            "notjson",
            "schema",
            "noceiling",
            "counts",
            "counts512",
        )
    }
    fixtures.write(files["good"], good)
    fixtures.write(files["counts"], fixtures.counts(specs))
    fixtures.write(files["counts512"], fixtures.counts(specs, context={"rotbench_isa": "avx512f"}))
    fixtures.write(files["other"], other)
    fixtures.write(files["noceiling"], noceiling)
    text = open(files["good"]).read()
    open(files["empty"], "w").close()
    with open(files["truncated"], "w") as f:
        f.write(text[: len(text) // 2])
    with open(files["notjson"], "w") as f:
        f.write("median 12.5 ms\n")
    with open(files["schema"], "w") as f:
        f.write('{"context": {}, "runs": []}\n')
    # A journal (FILE.partial) of an unfinished run of another command, and a file in its place
    # that is not one.
    files["journaled"] = os.path.join(tmp, "journaled.json")
    files["journal"] = files["journaled"] + ".partial"
    fixtures.write_journal(files["journal"], good)
    files["notjournal"] = os.path.join(tmp, "notjournal.json")
    with open(files["notjournal"] + ".partial", "w") as f:
        f.write("median 12.5 ms\n")
    files["missing"] = os.path.join(tmp, "missing.json")
    files["notdir"] = os.path.join(tmp, "notdir")
    open(files["notdir"], "w").close()
    files["tmp"] = tmp
    files.update(bad_kernel_files.write(tmp))
    files.update(write_npy(tmp))
    # Outputs: a FIFO, a device only root may write and a full one (made here, never in /dev;
    # without root, FIFOs and no full device), and a results file and a --dump folder that
    # another run holds, in a folder the user nobody can write in.
    os.chmod(tmp, 0o755)
    shared = os.path.join(tmp, "shared")
    os.mkdir(shared)
    os.chmod(shared, 0o777)
    files["fifo"] = os.path.join(tmp, "fifo")
    os.mkfifo(files["fifo"], 0o666)
    os.chmod(files["fifo"], 0o666)
    files["private"] = os.path.join(tmp, "private")
    if os.geteuid() == 0:
        os.mknod(files["private"], 0o600 | stat.S_IFCHR, os.makedev(1, 3))
        files["full"] = os.path.join(tmp, "full")
        os.mknod(files["full"], 0o666 | stat.S_IFCHR, os.makedev(1, 7))
        os.chmod(files["full"], 0o666)
    else:
        os.mkfifo(files["private"], 0o600)
    files["locked"] = os.path.join(shared, "locked.json")
    files["lockeddump"] = os.path.join(shared, "dump")
    os.mkdir(files["lockeddump"])
    os.chmod(files["lockeddump"], 0o777)
    held = [os.open(files["locked"] + ".partial", os.O_WRONLY | os.O_CREAT)]
    held.append(os.open(files["lockeddump"], os.O_RDONLY | os.O_DIRECTORY))
    for fd in held:
        fcntl.flock(fd, fcntl.LOCK_EX)
    files["held"] = held  # open, and so locked, until the test ends
    files["pid"] = str(os.getpid())
    return files


def write_npy(tmp):
    """The sets of rotations and weights of the `rotbench mean` rows: an empty set (shape (0, 4)),
    eight unit quaternions, and their weights with weight 3 negative, weight 5 NaN, or all zero."""
    q = np.zeros((8, 4), dtype=np.float32)
    q[:, 3] = 1
    q[::2] = [0.6, 0.0, 0.0, 0.8]  # a rotation of 2 atan(3/4) about x
    negative = np.ones(8, dtype=np.float32)
    negative[3] = -1
    nan = np.ones(8, dtype=np.float32)
    nan[5] = np.nan
    arrays = {
        "npyempty": np.zeros((0, 4), dtype=np.float32),
        "npyrotations": q,
        "npynegative": negative,
        "npynan": nan,
        "npyzero": np.zeros(8, dtype=np.float32),
    }
    files = {}
    for name, array in arrays.items():
        files[name] = os.path.join(tmp, name + ".npy")
        np.save(files[name], array)
    return files


def main():
    binary, table = sys.argv[1], sys.argv[2]
    rows = [m.groups() for m in map(ROW.match, open(table)) if m]
    assert len(rows) >= 25, f"{table} has {len(rows)} rows"
    failures = 0
    with tempfile.TemporaryDirectory() as tmp:
        files = write_files(tmp)
        for number, command, code, says in rows:
            for key, path in files.items():
                if isinstance(path, str):
                    command = command.replace("{" + key + "}", path)
                    says = says.replace("{" + key + "}", path)
            words = shlex.split(command)
            user = words.pop(0) if words[0] == "nobody" else None
            if "{" in command or (user and os.geteuid() != 0):
                print(f"row {number}: skipped (needs root): {command}")
                continue
            env = dict(os.environ)
            if user:
                env["MESA_SHADER_CACHE_DISABLE"] = "true"  # nobody has no home to keep it in
            while "=" in words[0]:
                key, value = words.pop(0).split("=", 1)
                env[key] = value
            program = {
                "rotbench": [binary],
                "compare": ["/usr/bin/python3", "-m", "rotbench_tools", "compare"],
                "report": ["/usr/bin/python3", "-m", "rotbench_tools", "report"],
                "worst_case": [os.path.join(os.path.dirname(binary), "rotbench_worst_case")],
            }[words[0]]
            try:
                r = subprocess.run(
                    (["runuser", "-u", user, "--"] if user else []) + program + words[1:],
                    env=env,
                    capture_output=True,
                    text=True,
                    timeout=300,
                    stdin=subprocess.DEVNULL,
                )
            except subprocess.TimeoutExpired:
                print(f"row {number}: FAIL: hung: {command}")
                failures += 1
                continue
            lines = [x for x in r.stderr.splitlines() if x.strip() and not PROGRESS.match(x)]
            problems = []
            if r.returncode != int(code):
                problems.append(f"exit {r.returncode}, want {code}")
            if len(lines) != 1:
                problems.append(f"{len(lines)} stderr lines, want 1")
            if says not in r.stderr:
                problems.append(f"stderr lacks {says!r}")
            if any(f in r.stderr + r.stdout for f in FORBIDDEN):
                problems.append("crash, sanitizer report or traceback")
            status = "ok" if not problems else "FAIL: " + "; ".join(problems)
            print(f"row {number}: {status}: {command}")
            print(f"    -> exit {r.returncode}: {r.stderr.strip()[:300]}")
            failures += bool(problems)
    print(f"bad input: {len(rows) - failures} passed, {failures} failed")
    sys.exit(1 if failures else 0)


if __name__ == "__main__":
    main()
