"""Every command of the README's "Using it" block, run through the real binary, does what its
comment says. Each runs as written but small: at 1Ki points, one repetition of 10 ms, where it
names a point count or runs every case; --quick keeps its sizes and repetitions and runs two of
its kernels (copy, quat_fast); outputs go to a temporary folder. Each one's seconds are
printed, so a command that grew slow shows here before a reader finds it.

usage: test_readme_commands.py ROTBENCH_BINARY README.md
"""
import json
import os
import re
import shlex
import subprocess
import sys
import tempfile
import time

SMALL = "1Ki"
results = []


def check(name, problem):
    print(f"{name}: {'ok' if not problem else 'FAIL: ' + str(problem)}")
    results.append(not problem)


def readme_commands(readme):
    """(arguments after the binary, comment) of each line of the "Using it" sh block."""
    with open(readme, encoding="utf-8") as f:
        text = f.read()
    block = re.search(r"## Using it\s+```sh\n(.*?)```", text, flags=re.S).group(1)
    commands = []
    for line in block.splitlines():
        code, _, comment = line.partition("#")
        words = shlex.split(code)
        if words and words[0] == "build/release/rotbench":
            commands.append((words[1:], comment.strip()))
    return commands


def small(args, tmp):
    """The command at a small size, its outputs in `tmp`."""
    out = list(args)
    for flag, name in (("--json", "out.json"), ("--dump", "dump"), ("--out", "claims")):
        if flag in out:
            out[out.index(flag) + 1] = os.path.join(tmp, name)
    if "--quick" in out and "--kernels" not in out:
        out += ["--kernels", "copy,quat_fast"]
    if out[0] == "run" and "--quick" not in out:
        if "--points" in out:
            out[out.index("--points") + 1] = SMALL
        else:
            out += ["--points", SMALL]
        out += ["--repetitions", "1", "--benchmark_min_time=0.01"]
    if out[0] == "claims":
        out.append("--quick")
    return out


def families_and_kernels(stdout):
    """{(family, kernel)} of the table a run prints: rows "[family/]kernel layout points ...",
    the family gpu unnamed."""
    cases = set()
    for line in stdout.splitlines():
        words = line.split()
        if len(words) > 3 and words[2].isdigit() and re.fullmatch(r"[a-z0-9_/]+", words[0]):
            family, _, kernel = words[0].rpartition("/")
            cases.add((family or "gpu", kernel))
    return cases


def what_it_says(args, comment, r, tmp):
    """ "" if the run did what the README's comment says, else the problem."""
    if r.returncode != 0:
        return f"exit {r.returncode}: {r.stderr.strip()[-300:]}"
    text = r.stdout + r.stderr
    cases = families_and_kernels(text)
    if args[0] == "devices":
        return "" if "llvmpipe" in text and "runs" in text else "no device listed"
    if args[0] == "kernels":
        need = ("mat3", "quat_fast", "slerp", "FLOPs")
        return "" if all(n in text for n in need) else f"not both tables: {need}"
    if args[0] == "claims":
        folder = os.path.join(tmp, "claims")
        want = ("claims.json", "mandelbrot.png", "julia.png", "quat_julia.png")
        missing = [w for w in want if not os.path.exists(os.path.join(folder, w))]
        if missing:
            return f"no {missing}"
        with open(os.path.join(folder, "claims.json")) as f:
            doc = json.load(f)
        keys = ("composition_drift", "interpolation", "gimbal_lock", "means")
        return "" if all(k in doc for k in keys) else f"claims.json lacks one of {keys}"
    if args[0] == "mean":
        methods = [line.split()[0] for line in r.stdout.splitlines() if " mean (" in line]
        return "" if methods == ["chordal", "karcher"] else f"means printed: {methods}"
    if "--json" in args:
        with open(os.path.join(tmp, "out.json")) as f:
            doc = json.load(f)
        driver = doc["context"].get("rotbench_driver_info", "")
        names = {b["run_name"] for b in doc["benchmarks"]}
        # 'quat_*' also selects the catalogue's quat_ kernels, whose records have no layout.
        wrong = [n for n in names if n.startswith("gpu/") and not re.search("/(soa|record)/", n)]
        if "--device" in args and args[args.index("--device") + 1] not in driver:
            return f"ran on {driver}"
        return f"not soa: {wrong[:3]}" if wrong else ""
    if "--dump" in args:
        found = [n for _, _, files in os.walk(os.path.join(tmp, "dump")) for n in files]
        return "" if any(n.endswith(".npy") for n in found) else "no .npy dumped"
    if "--plain" in args:
        return "" if ("gpu_plain", "quat_fast") in cases else f"no plain shader case: {cases}"
    if "--count-instructions" in args:
        return "" if "instructions" in text else "no instruction counts printed"
    if "--kernels" in args and "pp_*" in args[args.index("--kernels") + 1]:
        kernels = {k for _, k in cases}
        return "" if {"pp_mat3", "slerp", "quat_chain"} <= kernels else f"catalogue: {kernels}"
    if "--quick" in args:
        return "" if cases else "no case ran"
    families = {f for f, _ in cases}
    return "" if {"gpu", "cpu_simd", "cpu_glm"} <= families else f"families {families}"


def main():
    binary, readme = os.path.abspath(sys.argv[1]), sys.argv[2]
    commands = readme_commands(readme)
    check("the README shows commands", "" if len(commands) >= 8 else commands)
    env = dict(os.environ, XDG_RUNTIME_DIR=os.environ.get("XDG_RUNTIME_DIR", "/tmp"))
    for args, comment in commands:
        with tempfile.TemporaryDirectory() as tmp:
            run = small(args, tmp)
            start = time.monotonic()
            r = subprocess.run(
                [binary, *run], capture_output=True, text=True, timeout=900, env=env, cwd=tmp
            )
            seconds = time.monotonic() - start
            name = (
                f"rotbench {shlex.join(args)}  # {comment} ({seconds:.0f} s as {shlex.join(run)})"
            )
            check(name, what_it_says(args, comment, r, tmp))
    failed = results.count(False)
    print(f"readme commands: {len(results) - failed} passed, {failed} failed")
    sys.exit(1 if failed else 0)


if __name__ == "__main__":
    main()
