"""One spelling per device, from what `rotbench devices --json` reports of it: "Mesa 26.2.6" for
a Mesa driver (its upstream version, which `rotbench run --device` matches), else the driver's
first word and its version ("SwiftShader", "NVIDIA 580.95.05"). Paths spell it with dashes
("Mesa-26.2.6"). Scripts list the devices to measure with `rotbench-tools devices ROTBENCH`, so that
no script names a driver version the device list already knows.

Usage: rotbench-tools devices ROTBENCH [--default | --lavapipes] [--paths]
"""
from __future__ import annotations

import json
import re
import subprocess

from rotbench_tools import rotbench_json as rj

PROG = "rotbench-tools devices"


def spelling(driver_info: str, driver_name: str) -> str:
    mesa = re.match(r"Mesa (\d+\.\d+\.\d+)", driver_info or "")
    if mesa:
        return f"Mesa {mesa.group(1)}"
    first = (driver_name or "unknown").split()[0]
    version = (driver_info or "").split()
    return f"{first} {version[0]}" if version else first


def path_spelling(text: str) -> str:
    """[A-Za-z0-9.-] only, no leading dot: one path component, never hidden, never '..'."""
    return re.sub(r"[^A-Za-z0-9.]+", "-", text).strip("-.") or "unknown"


def of_run(run: rj.Run) -> str:
    """The spelling of the device a run measured, from its context."""
    return spelling(
        run.context_str("rotbench_driver_info"), run.context_str("rotbench_driver_name")
    )


def listed(binary: str) -> list:
    """`rotbench devices --json` of BINARY; BadInput when it cannot list them."""
    try:
        result = subprocess.run(
            [binary, "devices", "--json"], capture_output=True, text=True, timeout=120
        )
    except OSError as err:
        raise rj.BadInput(binary, f"cannot run: {err.strerror or err}") from None
    if result.returncode != 0:
        raise rj.BadInput(binary, f"devices --json exited {result.returncode}")
    try:
        return json.loads(result.stdout)
    except ValueError:
        raise rj.BadInput(binary, "devices --json printed no JSON") from None


def described(binary: str) -> list:
    """(spelling, default?, lavapipe?) of every device BINARY lists, in its order."""
    return [
        (
            spelling(d.get("driver_info", ""), d.get("driver_name", "")),
            bool(d.get("default")),
            d.get("driver_name") == "llvmpipe",
        )
        for d in listed(binary)
    ]


def main(argv) -> int:
    parser = rj.OneLineArgumentParser(prog=PROG, description=__doc__.splitlines()[0])
    parser.add_argument("binary", metavar="ROTBENCH")
    which = parser.add_mutually_exclusive_group()
    which.add_argument("--default", action="store_true", help="the device `rotbench run` takes")
    which.add_argument("--lavapipes", action="store_true", help="the Mesa CPU devices only")
    parser.add_argument("--paths", action="store_true", help="spelled for a path")
    args = parser.parse_args(argv)
    for text, default, lavapipe in described(args.binary):
        if (args.default and not default) or (args.lavapipes and not lavapipe):
            continue
        print(path_spelling(text) if args.paths else text)
    return 0


run = rj.command(PROG, main)  # rotbench-tools devices (__main__.py)
