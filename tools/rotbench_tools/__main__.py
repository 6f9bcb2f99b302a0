"""rotbench-tools: the Python tools that read the JSON a `rotbench` run writes, as one command.

Usage: rotbench-tools COMMAND [ARGUMENTS ...]
       rotbench-tools COMMAND --help     the command's own arguments
       rotbench-tools --help             the commands, one line each

Each command is a module of this package with its own argument parser and its run(); this file
only names them and hands the arguments to the one asked for. It imports that module alone, so
that the list and every command start without the others' imports (numpy, matplotlib).
"""
from __future__ import annotations

import importlib
import sys

PROG = "rotbench-tools"

# name: (module, what it does in one line), in the order --help lists them: the CI gate, the
# reports, then what both read.
COMMANDS = {
    "compare": ("compare", "the CI gate's judge: two runs, each case on four verdicts"),
    "landings": ("landings", "the gate's reference: the ledger of landed commits; creep"),
    "merge-runs": ("merge_runs", "several processes' runs of one suite as one file"),
    "gate-matrix": ("gate_matrix", "the gate's detection matrix from its trials"),
    "report": ("report", "a report per device and driver, with plots"),
    "drivers-report": ("drivers_report", "the Vulkan implementations side by side"),
    "catalogue-report": ("catalogue_report", "`rotbench claims` and the catalogue as a page"),
    "reference": ("reference", "docs/reference.md, the GPU math reference"),
    "readme": ("readme", "the README's headline table from the drivers' runs"),
    "index": ("index", "results/README.md, the index of the reports, and their state"),
    "fingerprint": ("fingerprint", "what a report ran, as named digests of a release build"),
    "sweep": ("sweep", "runs a declared sweep: every setting once per round, resumable"),
    "codegen": ("codegen", "llvmpipe's JIT code per kernel: instruction counts"),
    "devices": ("devices", "one spelling per device, from `rotbench devices --json`"),
}


def usage() -> str:
    width = max(map(len, COMMANDS))
    lines = [
        f"usage: {PROG} COMMAND [ARGUMENTS ...]",
        "",
        "rotbench's tools: everything that reads the JSON a `rotbench` run writes.",
        f"`{PROG} COMMAND --help` gives a command's own arguments.",
        "",
        "commands:",
    ]
    lines += [f"  {name:<{width}}  {line}" for name, (_, line) in COMMANDS.items()]
    return "\n".join(lines) + "\n"


def run() -> None:
    """The console script: `rotbench-tools COMMAND ARGUMENTS...` runs COMMAND's run() with
    ARGUMENTS, under the name `rotbench-tools COMMAND`."""
    argv = sys.argv[1:]
    if argv and argv[0] in ("-h", "--help"):
        sys.stdout.write(usage())
        sys.exit(0)
    if not argv or argv[0] not in COMMANDS:
        said = f"no command '{argv[0]}'" if argv else "a command is required"
        print(f"{PROG}: {said} (see --help for the commands)", file=sys.stderr)
        sys.exit(2)
    name = argv[0]
    module = importlib.import_module(f"rotbench_tools.{COMMANDS[name][0]}")
    sys.argv = [f"{PROG} {name}", *argv[1:]]
    module.run()


if __name__ == "__main__":
    run()
