"""Output paths as a user meets them: a folder with a space in its name, a symlink to a folder, a
disk that fills up during the run, and a read-only folder for a user who is not root.

usage: test_disk.py ROTBENCH_BINARY

A full disk is a small tmpfs (the run's journal fits, its final file does not): the run must stop
with one line naming the file and exit 1, leave the earlier results file as it was and no .tmp
behind, and a --resume once there is room must write the complete file from the journal. The
tmpfs needs root, and the read-only probe a user `nobody`; without them the test exits 77
(skipped), saying why.
"""
import json
import os
import shutil
import subprocess
import sys
import tempfile

RUN = ["run", "--kernels", "copy,quat_fast", "--layouts", "soa", "--points", "64"]
RUN += ["--repetitions", "3", "--benchmark_min_time=0.001", "--no-cpu"]


def rotbench(binary, args, user=None):
    command = [binary] + args
    if user:
        command = ["runuser", "-u", user, "--"] + command
    return subprocess.run(
        command, capture_output=True, text=True, timeout=300, stdin=subprocess.DEVNULL
    )


def lines(stderr):
    return [x for x in stderr.splitlines() if x.strip() and not x.startswith("[")]


def main():
    binary = sys.argv[1]
    results = []

    def check(name, problem):
        print(f"{name}: {'ok' if not problem else 'FAIL: ' + problem}")
        results.append(not problem)

    with tempfile.TemporaryDirectory() as tmp:
        spaced = os.path.join(tmp, "a folder")
        os.mkdir(spaced)
        r = rotbench(binary, RUN + ["--json", os.path.join(spaced, "out file.json")])
        written = r.returncode == 0 and json.load(open(os.path.join(spaced, "out file.json")))
        check("--json in a folder with spaces", "" if written else r.stderr.strip())
        link = os.path.join(tmp, "link")
        os.symlink(spaced, link)
        r = rotbench(binary, RUN + ["--dump", link])
        npy = [n for _, _, names in os.walk(spaced) for n in names if n.endswith(".npy")]
        dumped = r.returncode == 0 and npy
        check("--dump into a symlink to a folder", "" if dumped else r.stderr.strip())
        r = rotbench(binary, RUN + ["--json", link])
        refused = r.returncode == 2 and "is a folder, not a file" in r.stderr
        check("--json naming a symlink to a folder", "" if refused else r.stderr.strip())

        if os.geteuid() != 0 or shutil.which("runuser") is None:
            print("skipped: the full disk and the read-only folder need root and runuser")
            sys.exit(77)
        full = os.path.join(tmp, "full")
        os.mkdir(full)
        # Room for the earlier file and the journal (its cases' text, escaped: about 1.2 times the
        # file), not for the file beside them.
        size = os.path.getsize(os.path.join(spaced, "out file.json"))
        pages = (int(size * 1.6) + 4095) // 4096 + 1
        mount = subprocess.run(["mount", "-t", "tmpfs", "-o", f"size={pages * 4}k", "tmpfs", full])
        if mount.returncode != 0:
            print("skipped: this machine does not let root mount a tmpfs")
            sys.exit(77)
        try:
            path = os.path.join(full, "out.json")
            with open(path, "w") as f:
                f.write('{"earlier": "results"}\n')
            r = rotbench(binary, RUN + ["--json", path])
            said = lines(r.stderr)
            ok = r.returncode == 1 and len(said) == 1 and "No space left on device" in said[0]
            check("a disk that fills: one line, exit 1", "" if ok else r.stderr.strip()[-300:])
            intact = open(path).read() == '{"earlier": "results"}\n'
            check("a disk that fills: the earlier file as it was", "" if intact else "changed")
            left = sorted(os.listdir(full))
            check(
                "a disk that fills: no .tmp left",
                "" if left == ["out.json", "out.json.partial"] else str(left),
            )
            subprocess.run(["mount", "-o", "remount,size=4m", full], check=True)
            r = rotbench(binary, RUN + ["--json", path, "--resume"])
            doc = json.load(open(path)) if r.returncode == 0 else {}
            cases = {e["run_name"] for e in doc.get("benchmarks", [])}
            complete = written and cases == {e["run_name"] for e in written["benchmarks"]}
            check(
                "room again: --resume writes the file from the journal",
                "" if complete else r.stderr.strip(),
            )
        finally:
            subprocess.run(["umount", full])

        readonly = os.path.join(tmp, "readonly")
        os.mkdir(readonly, 0o555)
        os.chmod(tmp, 0o755)
        for args, says in (
            (["--json", os.path.join(readonly, "out.json")], "cannot write --json"),
            (["--dump", os.path.join(readonly, "dump")], "cannot write in --dump"),
        ):
            r = rotbench(binary, RUN + args, user="nobody")
            said = lines(r.stderr)
            ok = r.returncode == 2 and len(said) == 1 and says in said[0]
            check(f"a read-only folder, user nobody: {args[0]}", "" if ok else r.stderr.strip())

    failed = results.count(False)
    print(f"disk: {len(results) - failed} passed, {failed} failed")
    sys.exit(1 if failed else 0)


if __name__ == "__main__":
    main()
