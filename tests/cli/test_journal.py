"""What `rotbench run ... --resume` makes of a journal edited or damaged: it refuses, in one line
naming the journal's line, what it could not have written for this run, and goes on with what a
kill leaves; it never writes a results file that an uninterrupted run could not have written.

usage: test_journal.py ROTBENCH_BINARY docs/bad-input.md

The journal is a real one (bench/output/journal.hpp): a run killed by the test hook
ROTBENCH_TEST_KILL_DURING_JOURNAL=4 halfway through its fifth line. The corruption table is the
journal table of docs/bad-input.md, each row an edit below by its number: its exit code and one
stderr line containing its text. Then a property: seeded random single-byte edits (a byte changed,
removed or added anywhere) give exit 2 with one line and the journal kept as it was, or exit 0
with the file an uninterrupted run writes (each case once, its own repetitions and aggregates);
never another exit, a crash, a sanitizer report or a hang.
"""
import json
import os
import random
import re
import subprocess
import sys
import tempfile
import time

from fixtures import journal_line  # tests/python, on PYTHONPATH (tests/CMakeLists.txt)

ARGS = ["run", "--kernels", "copy,quat_fast,mat3,complex", "--layouts", "soa", "--points", "1Ki"]
ARGS += ["--no-cpu", "--repetitions", "2", "--benchmark_min_time=0.001"]
# A --resume costs about 0.07 s when refused, 0.3 s when it runs (2 cores; an ASan build more):
# 1000 edits take about a minute.
EDITS = int(os.environ.get("ROTBENCH_JOURNAL_EDITS", "1000"))
SEED = 20240501
ROW = re.compile(r"^\|\s*(\d+)\s*\|\s*(.+?)\s*\|\s*(\d+)\s*\|\s*(.+?)\s*\|\s*$")
SECTION = "## Journals that --resume refuses or goes on with"
PROGRESS = re.compile(r"^\[\d+/\d+( done)?\] ")
FORBIDDEN = ("Sanitizer", "terminate called", "Segmentation", "core dumped", "json.exception")
COPY = "gpu/copy/soa/1024"


def fields(line):
    """A journal line's fields, without its checksum."""
    out = json.loads(line)
    del out["fnv1a"]
    return out


def edit_line(lines, index, change):
    """`lines` with line `index` (0 is the identity) changed by `change` and signed again."""
    out = list(lines)
    f = fields(out[index])
    change(f)
    out[index] = journal_line(f)
    return out


def edit_context(lines, change):
    """The identity's context (the head of the file) as JSON, changed by `change`."""

    def head(f):
        doc = json.loads(f["context"] + "]}")
        change(doc)
        f["context"] = json.dumps(doc, indent=2)[: -len("\n}")][: -len("[]")] + "[\n"

    return edit_line(lines, 0, head)


def edit_runs(lines, index, change):
    """Line `index`'s runs as JSON, changed by `change`."""

    def runs(f):
        entries = json.loads("[" + f["runs"] + "]")
        change(entries)
        f["runs"] = ",\n".join(json.dumps(e, indent=2) for e in entries)

    return edit_line(lines, index, runs)


def set_key(key, value):
    return lambda f: f.__setitem__(key, value)


def whole(lines, torn):
    return "".join(x + "\n" for x in lines) + torn


# Each row of docs/bad-input.md's journal table: the journal's text from its whole lines and the
# cut last one.
JOURNALS = {
    94: lambda lines, torn: whole(lines, torn),
    95: lambda lines, torn: whole(lines[:2], lines[2][: len(lines[2]) // 2]),
    96: lambda lines, torn: whole(lines[:2] + [lines[2][: len(lines[2]) // 2]] + lines[3:], torn),
    97: lambda lines, torn: whole(
        [lines[0], lines[1][:10] + ("0" if lines[1][10] != "0" else "1") + lines[1][11:]]
        + lines[2:],
        torn,
    ),
    98: lambda lines, torn: whole([lines[0][:200] + "\0\0\0" + lines[0][203:]] + lines[1:], torn),
    99: lambda lines, torn: whole(edit_line(lines, 0, set_key("context", "not json")), torn),
    100: lambda lines, torn: whole(edit_context(lines, lambda d: d.update(context=[])), torn),
    101: lambda lines, torn: whole(
        edit_context(lines, lambda d: d["context"].pop("rotbench_device")), torn
    ),
    102: lambda lines, torn: whole(
        edit_line(lines, 1, set_key("case", "gpu/nonexistent/soa/1024")), torn
    ),
    103: lambda lines, torn: whole(edit_line(lines, 1, set_key("runs", "not json")), torn),
    104: lambda lines, torn: whole(lines + [lines[1]], ""),
    105: lambda lines, torn: whole(edit_line(lines, 1, set_key("runs", 7)), torn),
    106: lambda lines, torn: whole(edit_line(lines, 0, set_key("cases", "7")), torn),
    107: lambda lines, torn: whole(
        edit_line(lines, 1, set_key("runs", fields(lines[2])["runs"])), torn
    ),
    108: lambda lines, torn: whole(edit_runs(lines, 1, lambda e: e.pop(1)), torn),
    109: lambda lines, torn: whole(
        edit_runs(lines, 1, lambda e: e[0].update(real_time="fast")), torn
    ),
    110: lambda lines, torn: whole(edit_line(lines, 0, set_key("build", "0000000 0")), torn),
    111: lambda lines, torn: whole(
        [json.dumps(dict(fields(lines[0]), rotbench_journal=1))] + lines[1:], torn
    ),
    112: lambda lines, torn: whole(edit_line(lines, 0, set_key("rotbench_journal", 3)), torn),
    113: lambda lines, torn: "",
    114: lambda lines, torn: lines[0][:60],
    115: lambda lines, torn: whole([lines[0].replace('"fnv1a"', '"fnv1b"', 1)] + lines[1:], torn),
}


def run(binary, path, extra=(), env=None):
    try:
        return subprocess.run(
            [binary] + ARGS + ["--json", path] + list(extra),
            capture_output=True,
            text=True,
            errors="replace",
            timeout=120,
            env=dict(os.environ, **(env or {})),
            stdin=subprocess.DEVNULL,
        )
    except subprocess.TimeoutExpired:
        return None


def shape(doc):
    """What an uninterrupted run fixes: each entry's name, type and repetition, in order."""
    keys = ("name", "run_name", "run_type", "aggregate_name", "repetitions", "repetition_index")
    return [tuple(e.get(k) for k in keys) for e in doc["benchmarks"]]


def outcome(r, path, journal_text, want_shape):
    """'' when a --resume ended as it may, else what is wrong."""
    if r is None:
        return "hung"
    lines = [x for x in r.stderr.splitlines() if x.strip() and not PROGRESS.match(x)]
    if any(f in r.stderr + r.stdout for f in FORBIDDEN):
        return f"crash or sanitizer report: {r.stderr.strip()[-300:]}"
    if r.returncode == 2:
        if len(lines) != 1:
            return f"{len(lines)} stderr lines, want 1: {lines}"
        if open(path + ".partial", "rb").read() != journal_text:
            return "a refused journal was changed"
        return ""
    if r.returncode != 0:
        return f"exit {r.returncode}: {r.stderr.strip()[-300:]}"
    try:
        doc = json.load(open(path))
    except ValueError as e:
        return f"exit 0 with a results file that is not JSON: {e}"
    if shape(doc) != want_shape:
        return "exit 0 with a results file an uninterrupted run could not have written"
    if os.path.exists(path + ".partial"):
        return "the journal is still there after the run completed"
    return ""


def make_journal(binary, path):
    """The whole lines of a real journal and its cut last line."""
    if os.path.exists(path + ".partial"):
        os.remove(path + ".partial")  # a refused one is kept
    run(binary, path, env={"ROTBENCH_TEST_KILL_DURING_JOURNAL": "4"})
    text = open(path + ".partial", encoding="utf-8").read()
    *lines, torn = text.split("\n")
    assert len(lines) == 4 and torn and fields(lines[1])["case"] == COPY, text[:300]
    return lines, torn


def resume(binary, path, journal_text, want_shape):
    if os.path.exists(path):
        os.remove(path)
    with open(path + ".partial", "wb") as f:
        f.write(journal_text)
    r = run(binary, path, ["--resume"])
    return r, outcome(r, path, journal_text, want_shape)


def corruption_table(binary, table, path, want_shape):
    text = open(table).read()
    assert SECTION in text, f"{table} has no section {SECTION!r}"
    rows = [m.groups() for m in map(ROW.match, text.split(SECTION)[1].splitlines()) if m]
    numbers = {int(n) for n, *_ in rows}
    assert numbers == set(JOURNALS), f"{table}'s journal rows {sorted(numbers)} != the test's"
    failures = 0
    for number, what, code, says in rows:
        lines, torn = make_journal(binary, path)  # each row a journal of this build
        text = JOURNALS[int(number)](lines, torn).encode("utf-8")
        r, problem = resume(binary, path, text, want_shape)
        problems = [problem] if problem else []
        if r is not None and r.returncode != int(code):
            problems.append(f"exit {r.returncode}, want {code}")
        if r is not None and says.replace("\\|", "|") not in r.stderr:
            problems.append(f"stderr lacks {says!r}")
        status = "ok" if not problems else "FAIL: " + "; ".join(problems)
        print(f"row {number}: {status}: {what}")
        if r is not None:
            print(f"    -> exit {r.returncode}: {r.stderr.strip().splitlines()[-1:]}")
        failures += bool(problems)
    return len(rows), failures


def single_byte_edits(binary, path, want_shape):
    lines, torn = make_journal(binary, path)
    base = whole(lines, torn).encode("utf-8")
    rng = random.Random(SEED)
    failures, codes = 0, {}
    start = time.monotonic()
    for i in range(EDITS):
        at = rng.randrange(len(base))
        how = rng.choice(("change", "change", "remove", "add"))
        byte = bytes([rng.randrange(256)])
        if how == "change":
            byte = bytes([(base[at] + rng.randrange(1, 256)) % 256])
            text = base[:at] + byte + base[at + 1 :]
        elif how == "remove":
            text = base[:at] + base[at + 1 :]
        else:
            text = base[:at] + byte + base[at:]
        r, problem = resume(binary, path, text, want_shape)
        code = r.returncode if r is not None else "hung"
        codes[code] = codes.get(code, 0) + 1
        if problem:
            failures += 1
            print(f"edit {i} ({how} byte {at} to {byte!r}): FAIL: {problem}")
    took = time.monotonic() - start
    print(f"{EDITS} single-byte edits (seed {SEED}) in {took:.0f} s: exits {codes}")
    return EDITS, failures


def main():
    binary, table = sys.argv[1], sys.argv[2]
    with tempfile.TemporaryDirectory() as tmp:
        path = os.path.join(tmp, "results.json")
        r = run(binary, path)
        assert r is not None and r.returncode == 0, r and r.stderr[-300:]
        want_shape = shape(json.load(open(path)))
        rows, failed = corruption_table(binary, table, path, want_shape)
        edits, edits_failed = single_byte_edits(binary, path, want_shape)
    print(
        f"journal: {rows - failed} of {rows} rows passed; "
        f"{edits - edits_failed} of {edits} edits passed"
    )
    sys.exit(1 if failed or edits_failed else 0)


if __name__ == "__main__":
    main()
