"""Outputs go where the user points them, and never replace what is there.

usage: test_outputs.py ROTBENCH_BINARY

Through the real binary (the Python tools' side is tests/python/test_outputs.py): a FIFO with a
reader and a symlink to it get the JSON and stay what they were; a character device node made
here (never in /dev) stays a device node; a UNIX socket gets the JSON; `--json -`, /dev/stdout
and `>(...)` send the JSON alone to stdout or the pipe, the table to stderr; a file keeps its
mode (and, as root, its owner) across a rerun, and a symlink to a file stays a link. Two runs on
the same --json: the second is refused in one line naming the first's pid, and the file then
holds the first run's cases only; after a kill -9 the lock has died with its process and
--resume goes on. SIGINT and SIGTERM end a run with one line saying how many cases the journal
keeps and the command that resumes it, exit 130 and 143, and that command completes the run.
The checks that need root (mknod, chown, another user) run as root and again as the user
`nobody`; without root they are skipped, saying so.
"""
import json
import os
import pwd
import shlex
import signal
import socket
import stat
import subprocess
import sys
import tempfile
import threading
import time

# Google Benchmark's minimum time per repetition is its default 0.5 s unless a run says: these
# runs check where the JSON goes, not what the timings are, so they time no longer than they must.
QUICK = ["run", "--kernels", "copy", "--layouts", "soa", "--points", "1Ki", "--no-cpu"]
QUICK += ["--repetitions", "2", "--benchmark_min_time=0.001"]
# Six cases, each about half a second here (two repetitions of 0.1 s of device time, a third of
# the wall time at 64Ki points): a signal or a second run lands while the first runs.
SLOW = ["run", "--kernels", "copy,quat_fast", "--layouts", "soa,padded", "--points", "64Ki"]
SLOW += ["--no-cpu", "--repetitions", "2", "--benchmark_min_time=0.1"]
ROOT = os.geteuid() == 0
results = []


def check(name, problem):
    print(f"{name}: {'ok' if not problem else 'FAIL: ' + str(problem)}")
    results.append(not problem)


def as_user(user):
    """subprocess arguments that run a program as `user` (the same pid: no runuser between)."""
    if not user:
        return {}
    uid, gid = owner(user)
    # Mesa's shader cache would otherwise say, on stderr, that it cannot write in root's HOME.
    env = dict(os.environ, MESA_SHADER_CACHE_DISABLE="true")
    return {"user": uid, "group": gid, "extra_groups": [], "env": env}


def rotbench(binary, args, user=None, **kw):
    return subprocess.run(
        [binary] + args,
        capture_output=True,
        timeout=300,
        stdin=subprocess.DEVNULL,
        **as_user(user),
        **kw,
    )


def start(binary, args, user, stderr=subprocess.DEVNULL):
    return subprocess.Popen(
        [binary] + args, stdout=subprocess.DEVNULL, stderr=stderr, **as_user(user)
    )


def owner(user):
    p = pwd.getpwnam(user)
    return p.pw_uid, p.pw_gid


def said(stderr):
    """stderr's lines but the progress lines."""
    text = stderr.decode() if isinstance(stderr, bytes) else stderr
    return [x for x in text.splitlines() if x.strip() and not x.startswith("[")]


def benchmarks(data):
    """The run names of a JSON text, or an error string."""
    try:
        return sorted({e["run_name"] for e in json.loads(data)["benchmarks"]})
    except (ValueError, KeyError, TypeError) as err:
        return f"not the run's JSON: {err}: {data[:80]!r}"


def read_in_thread(open_reader):
    """Starts a reader; returns a function that joins it and gives what it read."""
    got = {}

    def read():
        with open_reader() as f:
            got["data"] = f.read()

    t = threading.Thread(target=read, daemon=True)
    t.start()

    def join():
        t.join(60)
        return got.get("data", b"")

    return join


def streams(binary, tmp, user, who):
    """A FIFO with a reader, a symlink to it, a socket, and a device node."""
    fifo = os.path.join(tmp, "fifo")
    os.mkfifo(fifo)
    os.chmod(fifo, 0o666)
    for name, path in (("a FIFO", fifo), ("a symlink to a FIFO", os.path.join(tmp, "to-fifo"))):
        if path != fifo:
            os.symlink(fifo, path)
        join = read_in_thread(lambda: open(fifo, "rb"))
        r = rotbench(binary, QUICK + ["--json", path], user)
        data = join()
        names = benchmarks(data)
        ok = r.returncode == 0 and isinstance(names, list) and names
        check(f"{who}: --json {name} with a reader: the JSON arrives", "" if ok else names)
        kept = stat.S_ISFIFO(os.stat(fifo).st_mode) and (path == fifo or os.path.islink(path))
        check(f"{who}: --json {name}: still a FIFO (and a link)", "" if kept else "replaced")

    sock_path = os.path.join(tmp, "sock")
    server = socket.socket(socket.AF_UNIX, socket.SOCK_STREAM)
    server.bind(sock_path)
    os.chmod(sock_path, 0o666)
    server.listen(1)

    def accept():
        conn, _ = server.accept()
        return conn.makefile("rb")

    join = read_in_thread(accept)
    r = rotbench(binary, QUICK + ["--json", sock_path], user)
    data = join()
    server.close()
    names = benchmarks(data)
    ok = r.returncode == 0 and isinstance(names, list) and names
    check(f"{who}: --json a listening UNIX socket: the JSON arrives", "" if ok else names)
    kept = stat.S_ISSOCK(os.stat(sock_path).st_mode)
    check(f"{who}: --json a socket: still a socket", "" if kept else "replaced")

    if not ROOT:
        print(f"{who}: skipped the device node: mknod needs root")
        return
    node = os.path.join(tmp, "null")
    os.mknod(node, 0o666 | stat.S_IFCHR, os.makedev(1, 3))
    os.chmod(node, 0o666)
    r = rotbench(binary, QUICK + ["--json", node], user)
    st = os.stat(node)
    ok = r.returncode == 0 and stat.S_ISCHR(st.st_mode) and st.st_rdev == os.makedev(1, 3)
    check(f"{who}: --json a character device: still the device node", "" if ok else r.stderr)
    full = os.path.join(tmp, "full")
    os.mknod(full, 0o666 | stat.S_IFCHR, os.makedev(1, 7))
    os.chmod(full, 0o666)
    r = rotbench(binary, QUICK + ["--json", full], user)
    lines = said(r.stderr)
    ok = r.returncode == 1 and len(lines) == 1 and "No space left on device" in lines[0]
    ok = ok and stat.S_ISCHR(os.stat(full).st_mode)
    check(f"{who}: --json a full device: one line, exit 1, the node kept", "" if ok else lines)
    private = os.path.join(tmp, "private")
    os.mknod(private, 0o600 | stat.S_IFCHR, os.makedev(1, 3))
    if user:
        r = rotbench(binary, QUICK + ["--json", private], user)
        lines = said(r.stderr)
        ok = r.returncode == 2 and len(lines) == 1 and "Permission denied" in lines[0]
        check(f"{who}: --json a device only root may write: refused, exit 2", "" if ok else lines)


def stdout_paths(binary, tmp, user, who):
    """`-`, /dev/stdout and a process substitution: the JSON alone, the table on stderr."""
    for path in ("-", "/dev/stdout"):
        r = rotbench(binary, QUICK + ["--json", path], user)
        names = benchmarks(r.stdout)
        ok = r.returncode == 0 and isinstance(names, list) and b"median ms" in r.stderr
        check(
            f"{who}: --json {path}: JSON alone on stdout, the table on stderr", "" if ok else names
        )
    kept = os.path.islink("/dev/stdout")
    check(f"{who}: /dev/stdout is still this machine's link", "" if kept else "replaced")
    out = os.path.join(tmp, "substituted")
    line = shlex.join([binary] + QUICK) + f" --json >(cat > {shlex.quote(out)})"
    r = subprocess.run(["bash", "-c", line], capture_output=True, timeout=300, **as_user(user))
    deadline = time.monotonic() + 30
    while not os.path.exists(out) and time.monotonic() < deadline:
        time.sleep(0.05)
    time.sleep(0.2)
    names = benchmarks(open(out, "rb").read()) if os.path.exists(out) else "nothing written"
    ok = r.returncode == 0 and isinstance(names, list) and b"median ms" in r.stdout
    check(f"{who}: --json >(...): the JSON through the pipe", "" if ok else names)


def files(binary, tmp, user, who):
    """A file's mode and owner kept; a symlink to a file stays a link."""
    path = os.path.join(tmp, "mode.json")
    with open(path, "w") as f:
        f.write("{}\n")
    os.chmod(path, 0o640)
    if user:
        os.chown(path, *owner(user))
    r = rotbench(binary, QUICK + ["--json", path], user)
    st = os.stat(path)
    ok = r.returncode == 0 and stat.S_IMODE(st.st_mode) == 0o640
    check(f"{who}: a results file of mode 0640 keeps it", "" if ok else oct(st.st_mode))
    if ROOT and not user:
        uid, gid = owner("nobody")
        os.chown(path, uid, gid)
        r = rotbench(binary, QUICK + ["--json", path])
        st = os.stat(path)
        ok = r.returncode == 0 and (st.st_uid, st.st_gid) == (uid, gid)
        check(f"{who}: another user's results file keeps its owner", "" if ok else st)
    target = os.path.join(tmp, "target.json")
    link = os.path.join(tmp, "link.json")
    os.symlink("target.json", link)
    r = rotbench(binary, QUICK + ["--json", link], user)
    ok = (
        r.returncode == 0
        and os.path.islink(link)
        and isinstance(benchmarks(open(target).read()), list)
    )
    check(
        f"{who}: --json a symlink to a file: the file written, the link kept",
        "" if ok else r.stderr,
    )


def wait_for_journal(path, lines, process):
    """Until FILE.partial holds `lines` lines (0: exists), or the run ended."""
    deadline = time.monotonic() + 300
    while process.poll() is None and time.monotonic() < deadline:
        try:
            if open(path + ".partial", "rb").read().count(b"\n") >= lines:
                return
        except (FileNotFoundError, PermissionError):
            pass
        time.sleep(0.01)


def two_runs(binary, tmp, user, who):
    """The race, on purpose; then a kill -9 and a --resume that needs no help."""
    path = os.path.join(tmp, "race.json")
    # The first run's stderr is kept: if the second is not refused, whether the first was still
    # running, and how it ended, tell a lock that failed from a first run that ended early.
    first_log = tempfile.TemporaryFile()
    first = start(binary, SLOW + ["--json", path], user, stderr=first_log)
    wait_for_journal(path, 0, first)
    running = first.poll() is None
    second = rotbench(binary, ["run", "--kernels", "mat3", "--points", "64", "--json", path], user)
    lines = said(second.stderr)
    ok = second.returncode == 2 and len(lines) == 1 and f"pid {first.pid}" in lines[0]
    first.wait(300)
    first_log.seek(0)
    first_said = said(first_log.read())[-5:]
    first_log.close()
    why = {"second said": lines, "first running when the second started": running}
    why.update({"first exit": first.returncode, "first said": first_said})
    check(f"{who}: a second run on the same --json: refused, naming the first", "" if ok else why)
    names = benchmarks(open(path).read())
    only = first.returncode == 0 and isinstance(names, list) and not any("mat3" in n for n in names)
    check(f"{who}: the file holds the first run's cases only", "" if only else names)

    run = start(binary, SLOW + ["--json", path], user)
    wait_for_journal(path, 2, run)
    run.send_signal(signal.SIGKILL)
    run.wait(60)
    r = rotbench(binary, SLOW + ["--json", path, "--resume"], user)
    ok = r.returncode == 0 and not os.path.exists(path + ".partial")
    check(f"{who}: after kill -9, --resume goes on (the lock died)", "" if ok else said(r.stderr))


def interrupts(binary, tmp, user, who):
    """SIGINT and SIGTERM: one line, the count, the command; that command completes the run."""
    path = os.path.join(tmp, "interrupted.json")
    for sig, code in ((signal.SIGINT, 130), (signal.SIGTERM, 143)):
        run = start(binary, SLOW + ["--json", path], user, stderr=subprocess.PIPE)
        wait_for_journal(path, 2, run)
        run.send_signal(sig)
        _, err = run.communicate(timeout=120)
        kept = open(path + ".partial", "rb").read().count(b"\n") - 1
        lines = said(err)
        line = next((x for x in lines if "interrupted" in x), "")
        ok = run.returncode == code and len(lines) == 1
        ok = ok and f"keeps {kept} of 6 cases; resume with: " in line
        check(f"{who}: {sig.name}: exit {code}, one line with the count", "" if ok else lines)
        resume = line.partition("resume with: ")[2]
        r = subprocess.run(["sh", "-c", resume], capture_output=True, timeout=300, **as_user(user))
        names = benchmarks(open(path).read()) if r.returncode == 0 else said(r.stderr)
        ok = isinstance(names, list) and len(names) == 6
        check(f"{who}: {sig.name}: the command it names completes the run", "" if ok else names)


def main():
    binary = sys.argv[1]
    users = [(None, "root" if os.geteuid() == 0 else "this user")]
    if ROOT:
        users.append(("nobody", "nobody"))
    else:
        print("skipped: the runs as nobody, the device nodes and the owners need root")
    for user, who in users:
        with tempfile.TemporaryDirectory() as tmp:
            if user:
                os.chmod(tmp, 0o777)
            for probe in (streams, stdout_paths, files, two_runs, interrupts):
                probe(binary, tmp, user, who)
    failed = results.count(False)
    print(f"outputs: {len(results) - failed} passed, {failed} failed")
    sys.exit(1 if failed else 0)


if __name__ == "__main__":
    main()
