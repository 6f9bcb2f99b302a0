"""Runs a declared sweep: each setting of a sweep file (scripts/sweeps/*.toml) as one
`rotbench run` per device, once per round, so that the drift of a shared machine between
processes falls on every setting alike.

Usage: rotbench-tools sweep SWEEP.toml --rotbench ROTBENCH --out DIR [--rounds N]
                            [--set KEY=VALUE ...] [--plan] [-- RUN-ARGUMENTS ...]

A sweep file holds:
    rounds = 3                 # how often each setting runs (--rounds overrides)
    order = "rotate"           # "declared" (the default) or "rotate": round r starts r - 1 runs on
    run = ["--no-cpu", ...]    # the arguments of every run
    [values]                   # placeholders' defaults, which --set KEY=VALUE overrides
    [[setting]]
    name = "{device_path}-wg{wg}"        # the file: DIR/[folder/]NAME-rROUND.json
    folder = "floor"                     # optional
    devices = "lavapipes"                # optional: "default", "lavapipes", "all", a device's
                                         # spelling ("Mesa 25.0.7") or a list of them
    run = ["--workgroup-size", "{wg}"]   # this setting's arguments, after the sweep's
    env = { LP_NUM_THREADS = "0" }       # optional
    each = { wg = [64, 256] }            # optional: every combination, or a list of tables
    once = true                          # optional: one run after the rounds: NAME.json
    jit = true                           # optional: once, with the JIT code captured
                                         # (rotbench-tools codegen's capture): NAME.json
                                         # holds its counts

Placeholders in names, arguments and env (an argument that is one placeholder of a list of
strings becomes those arguments): the keys of `each` and `[values]`, `{device}` ("Mesa
25.0.7"), `{device_path}` ("Mesa-25.0.7"), `{point_kernels}` and `{record_kernels}` (`rotbench
kernels --names points|records`). Devices are those `rotbench devices --json` lists (one
spelling, rotbench-tools devices); a sweep naming one this machine lacks stops before any run.
RUN-ARGUMENTS go to every run but the JIT captures.

The runs go to DIR/.sweep-partial first; the committed runs of each folder (its *.json) are
replaced only when every run of the sweep completed. A sweep interrupted or failed keeps its
finished runs there, and the same sweep run again goes on from them; any other sweep refuses to
start until that folder is removed. --plan prints the runs and starts none. Bad input: one stderr
line, exit status 2; a run that fails: exit status 1.
"""
from __future__ import annotations

import dataclasses
import glob
import itertools
import json
import os
import re
import shlex
import shutil
import string
import subprocess
import sys
import tomllib

from rotbench_tools import codegen
from rotbench_tools import devices as device_list
from rotbench_tools import rotbench_json as rj

PROG = "rotbench-tools sweep"
PARTIAL = ".sweep-partial"
SWEEP_KEYS = {"rounds", "order", "run", "values", "setting"}
SETTING_KEYS = {"name", "folder", "devices", "run", "env", "each", "once", "jit"}
SELECTORS = ("default", "lavapipes", "all")
COMPONENT = re.compile(r"^[A-Za-z0-9][A-Za-z0-9._-]*$")


@dataclasses.dataclass(frozen=True)
class Job:
    """One process of the sweep: where its JSON goes (relative to DIR), how it runs."""

    path: str
    argv: tuple
    env: tuple  # (NAME, VALUE) pairs set on top of the environment
    round: int  # 0: once, after the rounds
    jit: bool

    def shell(self, rotbench: str, out: str, extra: list) -> str:
        words = [f"{k}={v}" for k, v in self.env] + [rotbench, "run", *self.argv]
        words += ["--json", os.path.join(out, self.path)] + ([] if self.jit else extra)
        if self.jit:
            words = [PROG, "(jit capture)"] + words
        return " ".join(shlex.quote(w) for w in words)


class Sweep:
    def __init__(self, path: str, overrides: dict, rotbench: str):
        self.path = path
        try:
            with open(path, "rb") as handle:
                self.doc = tomllib.load(handle)
        except OSError as err:
            raise rj.BadInput(path, f"cannot read: {err.strerror or err}") from None
        except tomllib.TOMLDecodeError as err:
            raise rj.BadInput(path, f"not TOML: {err}") from None
        self.rotbench = rotbench
        self._kernels: dict = {}
        self._devices = None
        unknown = set(self.doc) - SWEEP_KEYS
        if unknown:
            self.bad(f"unknown key '{sorted(unknown)[0]}' (keys: {', '.join(sorted(SWEEP_KEYS))})")
        self.values = {k: value_of(path, k, v) for k, v in self.doc.get("values", {}).items()}
        for key, value in overrides.items():
            if key not in self.values:
                self.bad(f"--set {key}: the sweep declares no such value ({self.value_names()})")
            self.values[key] = shlex.split(value) if isinstance(self.values[key], list) else value
        self.order = self.doc.get("order", "declared")
        if self.order not in ("declared", "rotate"):
            self.bad(f'order must be "declared" or "rotate", not \'{self.order}\'')
        self.settings = self.doc.get("setting", [])
        if not isinstance(self.settings, list) or not self.settings:
            self.bad("declares no [[setting]]")

    def bad(self, message: str):
        raise rj.BadInput(self.path, message)

    def value_names(self) -> str:
        return ", ".join(sorted(self.values)) or "none"

    def rounds(self, override) -> int:
        rounds = self.doc.get("rounds", 1) if override is None else override
        if not isinstance(rounds, int) or isinstance(rounds, bool) or rounds < 1:
            self.bad(f"rounds must be a whole number of at least 1, not '{rounds}'")
        return rounds

    def devices(self) -> list:
        """(spelling, default?, lavapipe?) of every device the binary lists, in its order."""
        if self._devices is None:
            self._devices = device_list.described(self.rotbench)
        return self._devices

    def select(self, where: str, selector) -> list:
        if selector is None:
            return [None]  # no --device: the run's own default
        names = [selector] if isinstance(selector, str) else selector
        if not isinstance(names, list) or not all(isinstance(n, str) for n in names):
            self.bad(f"{where}: devices must be a string or a list of strings")
        listed = self.devices()
        chosen = []
        for name in names:
            if name == "all":
                chosen += [d for d, _, _ in listed]
            elif name == "default":
                chosen += [d for d, default, _ in listed if default]
            elif name == "lavapipes":
                chosen += [d for d, _, lavapipe in listed if lavapipe]
            elif any(name == d for d, _, _ in listed):
                chosen.append(name)
            else:
                spelled = ", ".join(d for d, _, _ in listed) or "none"
                self.bad(
                    f"{where}: device '{name}' is not on this machine ({self.rotbench} devices "
                    f"lists: {spelled}; or one of {', '.join(SELECTORS)})"
                )
        if not chosen:
            self.bad(f"{where}: devices '{selector}' selects no device on this machine")
        return chosen

    def kernels(self, table: str) -> str:
        if table not in self._kernels:
            result = subprocess.run(
                [self.rotbench, "kernels", "--names", table],
                capture_output=True,
                text=True,
                timeout=60,
            )
            if result.returncode != 0:
                raise rj.BadInput(self.rotbench, f"kernels --names {table} failed")
            self._kernels[table] = result.stdout.strip()
        return self._kernels[table]

    def fill(self, where: str, template, values: dict) -> str:
        if not isinstance(template, (str, int, float)) or isinstance(template, bool):
            self.bad(f"{where}: '{template}' is not a string or a number")
        text = str(template)
        try:
            fields = [f for _, f, _, _ in string.Formatter().parse(text) if f is not None]
        except ValueError as err:
            self.bad(f"{where}: '{text}': {err}")
        lookup = dict(values)
        for field in fields:
            if isinstance(lookup.get(field), list):
                self.bad(f"{where}: '{{{field}}}' is a list: it takes a whole argument of its own")
            if field in lookup:
                continue
            if field in ("point_kernels", "record_kernels"):
                lookup[field] = self.kernels(field.split("_")[0] + "s")
            else:
                known = ", ".join(sorted(set(lookup) | {"point_kernels", "record_kernels"}))
                self.bad(f"{where}: '{{{field}}}' names no value (there are: {known})")
        return text.format_map(lookup)

    def arguments(self, where: str, templates: list, values: dict) -> list:
        """Each argument filled in; an argument that is one placeholder of a list becomes the
        list's arguments."""
        argv = []
        for template in templates:
            name = template[1:-1] if isinstance(template, str) else None
            if name and template == "{" + name + "}" and isinstance(values.get(name), list):
                argv += values[name]
            else:
                argv.append(self.fill(where, template, values))
        return argv

    def rows(self, where: str, each) -> list:
        """The setting's combinations: a table of lists (every combination) or a list of tables."""
        if each is None:
            return [{}]
        if isinstance(each, dict):
            if not all(isinstance(v, list) and v for v in each.values()):
                self.bad(f"{where}: each key of 'each' needs a list of at least one value")
            keys = list(each)
            return [dict(zip(keys, combo)) for combo in itertools.product(*each.values())]
        if isinstance(each, list) and each and all(isinstance(r, dict) for r in each):
            if any(set(r) != set(each[0]) for r in each):
                self.bad(f"{where}: every table of 'each' needs the same keys")
            return each
        self.bad(f"{where}: 'each' must be a table of lists or a list of tables")

    def runs(self, rounds: int) -> list:
        """Every run in the order it runs: each round's, then the once-only ones."""
        per_round, once = [], []
        common = self.doc.get("run", [])
        if not isinstance(common, list):
            self.bad("run must be a list of arguments")
        for number, setting in enumerate(self.settings, 1):
            where = f"setting {number}"
            if not isinstance(setting, dict) or "name" not in setting:
                self.bad(f"{where} has no name")
            unknown = set(setting) - SETTING_KEYS
            if unknown:
                known = ", ".join(sorted(SETTING_KEYS))
                self.bad(f"{where}: unknown key '{sorted(unknown)[0]}' (keys: {known})")
            where = f"setting '{setting['name']}'"
            own = setting.get("run", [])
            env = setting.get("env", {})
            if not isinstance(own, list) or not isinstance(env, dict):
                self.bad(f"{where}: run must be a list and env a table")
            jit = bool(setting.get("jit", False))
            single = jit or bool(setting.get("once", False))
            for device in self.select(where, setting.get("devices")):
                for row in self.rows(where, setting.get("each")):
                    values = dict(self.values)
                    values.update({k: value_of(self.path, k, v) for k, v in row.items()})
                    if device is not None:
                        values.update(device=device, device_path=device_list.path_spelling(device))
                    argv = self.arguments(where, common + own, values)
                    if device is not None:
                        argv = ["--device", device] + argv
                    name = self.fill(where, setting["name"], values)
                    folder = self.fill(where, setting.get("folder", ""), values)
                    for part in (name, folder):
                        if part and not COMPONENT.match(part):
                            self.bad(f"{where}: '{part}' is not one plain path component")
                    pairs = tuple((k, self.fill(where, v, values)) for k, v in env.items())
                    stem = os.path.join(folder, name)
                    if single:
                        once.append(Job(stem + ".json", tuple(argv), pairs, 0, jit))
                    else:
                        per_round.append((stem, tuple(argv), pairs))
        runs = []
        for r in range(1, rounds + 1):
            turn = (r - 1) % len(per_round) if self.order == "rotate" and per_round else 0
            for stem, argv, pairs in per_round[turn:] + per_round[:turn]:
                runs.append(Job(f"{stem}-r{r}.json", argv, pairs, r, False))
        runs += once
        paths = [job.path for job in runs]
        repeated = sorted({p for p in paths if paths.count(p) > 1})
        if repeated:
            self.bad(f"two runs write {repeated[0]}: give the settings' names their placeholders")
        return runs


def value_of(path: str, key: str, value):
    """A placeholder's value: a string (numbers spelled as TOML spells them) or a list of them."""
    if isinstance(value, list) and all(isinstance(v, (str, int, float)) for v in value):
        return [str(v) for v in value]
    if isinstance(value, (str, int, float)) and not isinstance(value, bool):
        return str(value)
    raise rj.BadInput(path, f"value '{key}' must be a string, a number or a list of them")


def start(out: str, plan: dict) -> str:
    """The staging folder: new, or the one this same plan left unfinished."""
    partial = os.path.join(out, PARTIAL)
    plan_path = os.path.join(partial, "plan.json")
    if os.path.isdir(partial):
        try:
            with open(plan_path, encoding="utf-8") as handle:
                left = json.load(handle)
        except (OSError, ValueError):
            left = None
        if left != plan:
            raise rj.BadInput(
                partial,
                "holds the runs of another sweep, or of another build: remove it to start over",
            )
        done = sum(1 for job in plan["runs"] if os.path.exists(os.path.join(partial, job[0])))
        print(f"{PROG}: going on with {done} of {len(plan['runs'])} runs done", file=sys.stderr)
        return partial
    os.makedirs(partial)
    rj.write_atomic(plan_path, (json.dumps(plan, indent=1) + "\n").encode())
    return partial


def execute(rotbench: str, job: Job, partial: str, extra: list) -> None:
    target = os.path.join(partial, job.path)
    os.makedirs(os.path.dirname(target) or ".", exist_ok=True)
    env = dict(os.environ)
    env.setdefault("XDG_RUNTIME_DIR", "/tmp")
    env.update(job.env)
    if job.jit:
        doc = codegen.captured_counts(rotbench, list(job.argv), job.path, env)
        if doc is None:
            print(f"{PROG}: {job.path} not written: the device {codegen.NO_CODE}", file=sys.stderr)
            return
        rj.write_atomic(target, (json.dumps(doc, indent=1) + "\n").encode())
        return
    cmd = [rotbench, "run", *job.argv, "--json", target, *extra]
    status = subprocess.run(cmd, env=env, stdout=subprocess.DEVNULL).returncode
    if status != 0:
        print(
            f"{PROG}: '{' '.join(cmd)}' exited {status}; the finished runs stay in {partial}, "
            "and the same sweep run again goes on from them",
            file=sys.stderr,
        )
        sys.exit(1)


def commit(out: str, partial: str, runs: list) -> None:
    """Each folder's new runs in, then its runs of before that the sweep did not make again out."""
    folders = sorted({os.path.dirname(job.path) for job in runs})
    made = set()
    for job in runs:
        source = os.path.join(partial, job.path)
        if os.path.exists(source):  # a JIT capture of a driver that prints no code makes none
            os.makedirs(os.path.join(out, os.path.dirname(job.path)), exist_ok=True)
            os.replace(source, os.path.join(out, job.path))
            made.add(os.path.normpath(os.path.join(out, job.path)))
    for folder in folders:
        for old in glob.glob(os.path.join(out, folder, "*.json")):
            if os.path.normpath(old) not in made:
                os.unlink(old)
    shutil.rmtree(partial)


def version(rotbench: str) -> str:
    try:
        result = subprocess.run([rotbench, "--version"], capture_output=True, text=True, timeout=60)
    except OSError as err:
        raise rj.BadInput(rotbench, f"cannot run: {err.strerror or err}") from None
    if result.returncode != 0:
        raise rj.BadInput(rotbench, f"--version exited {result.returncode}")
    return result.stdout.strip()


def main(argv) -> int:
    argv, extra = rj.split_run_arguments(argv)
    parser = rj.OneLineArgumentParser(prog=PROG, description=__doc__.splitlines()[0])
    parser.add_argument("sweep", metavar="SWEEP.toml")
    parser.add_argument("--rotbench", required=True)
    parser.add_argument("--out", required=True, help="the folder the runs go to")
    parser.add_argument("--rounds", type=int, help="instead of the sweep's own")
    parser.add_argument("--set", action="append", default=[], metavar="KEY=VALUE")
    parser.add_argument("--plan", action="store_true", help="print the runs, start none")
    args = parser.parse_args(argv)
    overrides = {}
    for item in args.set:
        key, eq, value = item.partition("=")
        if not eq or not key:
            parser.error(f"--set takes KEY=VALUE, not '{item}'")
        overrides[key] = value
    if not os.access(args.rotbench, os.X_OK):
        raise rj.BadInput(args.rotbench, "not an executable (build rotbench first)")
    sweep = Sweep(args.sweep, overrides, args.rotbench)
    runs = sweep.runs(sweep.rounds(args.rounds))
    if args.plan:
        for job in runs:
            print(job.shell(args.rotbench, args.out, extra))
        print(f"{PROG}: {len(runs)} runs", file=sys.stderr)
        return 0
    if os.path.exists(args.out) and not os.path.isdir(args.out):
        raise rj.BadInput(args.out, "is not a folder")
    os.makedirs(args.out, exist_ok=True)
    plan = {
        "sweep": os.path.abspath(args.sweep),
        "rotbench": version(args.rotbench),
        "extra": extra,
        "runs": [[j.path, list(j.argv), [list(p) for p in j.env], j.jit] for j in runs],
    }
    partial = start(args.out, plan)
    for number, job in enumerate(runs, 1):
        if os.path.exists(os.path.join(partial, job.path)):
            continue
        when = f"round {job.round}" if job.round else "once"
        print(f"{PROG}: run {number}/{len(runs)} ({when}): {job.path}", file=sys.stderr)
        execute(args.rotbench, job, partial, extra)
    commit(args.out, partial, runs)
    return 0


run = rj.command(PROG, main)  # rotbench-tools sweep (__main__.py)
