"""`rotbench devices --json` marks the device `rotbench run` takes without --device, and
rotbench-devices spells it as the run's context names it: one default, the newest CPU device by
API version and then Mesa version (derived here from the list itself), and a run with no
--device measures exactly it.

usage: test_devices.py ROTBENCH_BINARY
"""
import json
import os
import re
import subprocess
import sys
import tempfile

from rotbench_tools import devices


def main():
    binary = os.path.abspath(sys.argv[1])
    listed = json.loads(
        subprocess.run(
            [binary, "devices", "--json"], capture_output=True, text=True, check=True, timeout=120
        ).stdout
    )
    problems = []
    marked = [d for d in listed if d.get("default")]
    if len(marked) != 1 or not all("default" in d for d in listed):
        problems.append(f"{len(marked)} devices marked default, of {len(listed)}")

    def newness(d):
        mesa = re.search(r"Mesa (\d+)\.(\d+)\.(\d+)", d["driver_info"])
        return (d["api_version_raw"], tuple(map(int, mesa.groups())) if mesa else (0, 0, 0))

    cpus = [d for d in listed if d["type"] == "cpu"]
    newest = max(cpus, key=newness) if cpus else listed[0]
    if marked and marked[0]["index"] != newest["index"]:
        problems.append(
            f"default is #{marked[0]['index']}, the newest CPU device #{newest['index']}"
        )
    with tempfile.TemporaryDirectory() as tmp:
        out = os.path.join(tmp, "run.json")
        subprocess.run(
            [
                binary,
                "run",
                "--kernels",
                "copy",
                "--layouts",
                "soa",
                "--points",
                "1Ki",
                "--no-cpu",
                "--repetitions",
                "1",
                "--json",
                out,
            ],
            capture_output=True,
            check=True,
            timeout=300,
            cwd=tmp,
        )
        with open(out) as f:
            context = json.load(f)["context"]
    ran = devices.spelling(context["rotbench_driver_info"], context["rotbench_driver_name"])
    spelled = devices.spelling(newest["driver_info"], newest["driver_name"])
    if ran != spelled:
        problems.append(f"a run without --device ran on {ran}, the list's default is {spelled}")
    print("devices: ok" if not problems else f"devices: FAIL: {problems}")
    sys.exit(1 if problems else 0)


if __name__ == "__main__":
    main()
