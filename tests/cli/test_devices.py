"""`rotbench devices --json` marks the device `rotbench run` takes without --device, and
rotbench-tools devices spells it as the run's context names it: one default, the newest CPU
device by API version and then Mesa version (derived here from the list itself), and a run with no
--device measures exactly it. Each run's context names the Debian package of its driver: the
system's lavapipe as dpkg has it installed, an unpacked driver as .deps/drivers.json lists it.

usage: test_devices.py ROTBENCH_BINARY
"""
import json
import os
import re
import subprocess
import sys
import tempfile

from rotbench_tools import devices

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))


def run_context(binary, flags):
    """The JSON context of a one-case run with the flags."""
    with tempfile.TemporaryDirectory() as tmp:
        out = os.path.join(tmp, "run.json")
        command = [binary, "run", "--kernels", "copy", "--layouts", "soa", "--points", "1Ki"]
        command += ["--no-cpu", "--repetitions", "1", "--benchmark_min_time=0.001", "--json", out]
        command += flags
        subprocess.run(command, capture_output=True, check=True, timeout=300, cwd=tmp)
        with open(out) as f:
            return json.load(f)["context"]


def expected_package(context):
    """The package a run's driver came from, found here without rotbench: the unpacked driver
    whose name begins the driver_info (or the device's name), else the system's Mesa by dpkg."""
    listing = os.environ.get("ROTBENCH_DRIVERS") or os.path.join(ROOT, ".deps", "drivers.json")
    unpacked = []
    if os.path.exists(listing):
        with open(listing) as f:
            unpacked = json.load(f)
    info, device = context["rotbench_driver_info"], context["rotbench_device"]
    for d in unpacked:
        if info.startswith(d["name"]) or device.startswith(d["name"]):
            return f"{d['deb']} {d['package']}"
    if context["rotbench_driver_info"].startswith("Mesa "):
        version = subprocess.run(
            ["dpkg-query", "-W", "-f=${Version}", "mesa-vulkan-drivers"],
            capture_output=True,
            text=True,
            check=True,
        ).stdout
        return f"mesa-vulkan-drivers {version}"
    return None


def package_problems(context):
    named, wanted = context.get("rotbench_driver_package"), expected_package(context)
    if named != wanted:
        return [f"a run on {context['rotbench_device']} names package {named}, not {wanted}"]
    return []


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
    context = run_context(binary, [])
    ran = devices.spelling(context["rotbench_driver_info"], context["rotbench_driver_name"])
    spelled = devices.spelling(newest["driver_info"], newest["driver_name"])
    if ran != spelled:
        problems.append(f"a run without --device ran on {ran}, the list's default is {spelled}")
    problems += package_problems(context)
    system = [d for d in listed if re.fullmatch(r"Mesa \d+\.\d+\.\d+ \(.*\)", d["driver_info"])]
    if system:  # the system's lavapipe: no Debian revision in its driver_info
        problems += package_problems(run_context(binary, ["--device", str(system[0]["index"])]))
    print("devices: ok" if not problems else f"devices: FAIL: {problems}")
    sys.exit(1 if problems else 0)


if __name__ == "__main__":
    main()
