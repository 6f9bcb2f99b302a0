#!/usr/bin/python3
"""The list of unpacked Vulkan implementations rotbench runs: .deps/drivers.json.

Usage: drivers.py DEPS_DIR

For every DEPS_DIR/<name>/ that scripts/setup.sh completed (a `.complete` file beside `root/`),
find the ICD manifest it unpacked, write DEPS_DIR/<name>/icd.json with the library's absolute
path (the packaged manifests name it relative to a system folder, or to their own), and list the
driver in DEPS_DIR/drivers.json:

    [{"name": "Mesa 26.2.6", "deb": "mesa-vulkan-drivers", "package": "26.2.6-1",
      "icd": "/abs/.deps/mesa-26.2.6/icd.json",
      "loader": "/abs/.deps/mesa-26.2.6/root/usr/lib64/ld-linux-x86-64.so.2",
      "library_path": "/abs/.deps/mesa-26.2.6/root/usr/lib/x86_64-linux-gnu:..."}, ...]

`loader` is empty for a driver this system's C library loads; otherwise it is the unpacked
dynamic loader that a process running that driver is started under, with `library_path` its
--library-path: the unpacked libraries first, then the system's (for rotbench's own). Written
atomically; a folder without a manifest is named in one stderr line and left out.
"""
from __future__ import annotations

import glob
import json
import os
import sys

MANIFESTS = ("usr/share/vulkan/icd.d/lvp_icd*.json", "usr/lib/chromium/vk_swiftshader_icd.json")
LOADER = "usr/lib64/ld-linux-x86-64.so.2"
SYSTEM_LIBRARIES = ("/lib/x86_64-linux-gnu", "/usr/lib/x86_64-linux-gnu")


# The Debian package each kind of folder is unpacked from (scripts/setup.sh).
DEBS = {"mesa-": "mesa-vulkan-drivers", "swiftshader": "chromium-common"}


def deb_name(folder: str) -> str:
    base = os.path.basename(folder)
    return next((deb for prefix, deb in DEBS.items() if base.startswith(prefix)), "")


def driver_name(folder: str) -> str:
    """`mesa-26.2.6` -> `Mesa 26.2.6`, `swiftshader` -> `SwiftShader`."""
    base = os.path.basename(folder)
    if base.startswith("mesa-"):
        return "Mesa " + base[len("mesa-") :]
    return {"swiftshader": "SwiftShader"}.get(base, base)


def describe(folder: str):
    root = os.path.join(folder, "root")
    found = [p for pattern in MANIFESTS for p in sorted(glob.glob(os.path.join(root, pattern)))]
    if not found:
        print(f"drivers.py: {folder}: no ICD manifest under {root}; left out", file=sys.stderr)
        return None
    with open(found[0], encoding="utf-8") as handle:
        manifest = json.load(handle)
    library = manifest["ICD"]["library_path"]
    if not os.path.isabs(library):
        library = os.path.join(os.path.dirname(found[0]), library)
    else:
        library = os.path.join(root, library.lstrip("/"))
    library = os.path.abspath(library)
    if not os.path.exists(library):
        # Mesa's manifests name the library by its installed path; it sits under root/ here.
        candidates = glob.glob(
            os.path.join(root, "usr/lib/x86_64-linux-gnu", os.path.basename(library))
        )
        library = os.path.abspath(candidates[0]) if candidates else library
    manifest["ICD"]["library_path"] = library
    icd = os.path.abspath(os.path.join(folder, "icd.json"))
    write_atomic(icd, json.dumps(manifest, indent=2) + "\n")
    loader = os.path.join(root, LOADER)
    own_libc = os.path.exists(loader)
    library_path = [
        os.path.abspath(os.path.join(root, d))
        for d in ("usr/lib/x86_64-linux-gnu", "lib/x86_64-linux-gnu")
    ] + list(SYSTEM_LIBRARIES)
    with open(os.path.join(folder, "version"), encoding="utf-8") as handle:
        package = handle.read().strip()
    return {
        "name": driver_name(folder),
        "deb": deb_name(folder),
        "package": package,
        "icd": icd,
        "loader": os.path.abspath(loader) if own_libc else "",
        "library_path": ":".join(library_path) if own_libc else "",
    }


def write_atomic(path: str, text: str) -> None:
    tmp = path + ".tmp"
    with open(tmp, "w", encoding="utf-8") as handle:
        handle.write(text)
    os.replace(tmp, path)


def main(argv) -> int:
    if len(argv) != 1:
        print("drivers.py: usage: drivers.py DEPS_DIR", file=sys.stderr)
        return 2
    deps = argv[0]
    folders = sorted(os.path.dirname(p) for p in glob.glob(os.path.join(deps, "*", ".complete")))
    drivers = [d for d in (describe(f) for f in folders) if d is not None]
    write_atomic(os.path.join(deps, "drivers.json"), json.dumps(drivers, indent=2) + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
