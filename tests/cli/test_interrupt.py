"""A run killed with SIGKILL at any point leaves an existing results file intact and readable.

usage: test_interrupt.py ROTBENCH_BINARY

rotbench writes --json to FILE.tmp and renames it over FILE only after a complete run, so a
kill before the rename must leave FILE byte for byte as it was. The kill lands at several
moments: while the device is being opened, while cases run, and late in the run.
"""
import json
import os
import signal
import subprocess
import sys
import tempfile
import time


def main():
    binary = sys.argv[1]
    failures = 0
    with tempfile.TemporaryDirectory() as tmp:
        path = os.path.join(tmp, "results.json")
        # A complete earlier run is the file to protect.
        subprocess.run(
            [
                binary,
                "run",
                "--points",
                "4096",
                "--kernels",
                "copy",
                "--no-cpu",
                "--repetitions",
                "1",
                "--json",
                path,
            ],
            check=True,
            capture_output=True,
            timeout=300,
        )
        before = open(path, "rb").read()
        json.loads(before)
        for delay in (0.05, 0.5, 1.5, 3.0):
            p = subprocess.Popen(
                [binary, "run", "--points", "1Mi", "--repetitions", "3", "--json", path],
                stdout=subprocess.DEVNULL,
                stderr=subprocess.DEVNULL,
            )
            time.sleep(delay)
            p.send_signal(signal.SIGKILL)
            p.wait(timeout=60)
            after = open(path, "rb").read()
            ok = after == before
            json.loads(after)
            print(f"kill -9 after {delay} s: results file {'intact' if ok else 'CHANGED'}")
            failures += not ok
    print(f"interrupt: {4 - failures} passed, {failures} failed")
    sys.exit(1 if failures else 0)


if __name__ == "__main__":
    main()
