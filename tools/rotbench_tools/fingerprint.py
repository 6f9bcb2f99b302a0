"""The fingerprint of what a report ran: named digests of a release build and of the scripts.

Usage:
    rotbench-tools fingerprint [--build build/release] [--report NAME]
                               [--reports results/reports.toml] [--out FILE]

A fingerprint is a JSON object of named digests, read from a build folder and the checkout it
was configured from:
  spirv/<kernel>/<build>  each SPIR-V module cmake/Shaders.cmake compiled for a kernel
                          (build: default, descriptors, subgroup_uniform, vector_descriptors,
                          float16, plain, compute_only), the sha256 of its .spv;
  host/<source>           the machine code of one object file of the rotbench program (the
                          runner, the Vulkan host, the suite, the command line): its allocated
                          sections but for unwind tables, without debug information, with each
                          instruction's and relocation's target named by symbol or content
                          rather than by offset, the source and build folders, the commit in
                          string constants and the embedded SPIR-V arrays and their registry
                          (named above) left out, and the CPU references below taken out;
  cpu/<kernel>            a point kernel's CPU reference, the functions of
                          src/kernels/point_kernels.cpp named by its `.reference` (the function
                          and the apply_batch loop of it);
  tool/<path>             the git blob hash of each script and Python module a report's command
                          runs (the scripts it names, the modules `rotbench_tool` runs and those
                          they import).
The digests are of content, not of time or place: two clean builds of one commit give one
fingerprint, and an edit that changes no machine code, SPIR-V or script (a comment, a
rename of a file-local name) changes none of them.

With --report NAME it writes the part that report ran (results/reports.toml's `fingerprint`):
the SPIR-V of the kernels its runs name, the CPU references of the kernels its cpu_glm and
cpu_simd families ran, every host object, and the tools of its command, with the commit its
runs name. Without it, it prints the whole build's fingerprint. scripts/reports.sh writes each
report's after making it; rotbench-tools index compares it with the current build's.
"""
from __future__ import annotations

import glob
import hashlib
import json
import os
import re
import struct
import subprocess
import sys
import tomllib

from rotbench_tools import rotbench_json as rj

PROG = "rotbench-tools fingerprint"
PROGRAM = "rotbench"  # the program every report runs
FINGERPRINT = "FINGERPRINT.toml"  # a report's, in its folder (results/reports.toml)
SPIRV_DIR = "generated/rotbench/spirv"  # under the build folder (cmake/Shaders.cmake)
COMMIT_HEADER = "generated/rotbench_git_commit.hpp"
POINT_TABLE = "src/kernels/point_kernels.cpp"
# The object that holds the checkout's path (its length is compiled into the code using it): it
# says where a build was made, not what it runs.
CHECKOUT_PATHS = "src/vk/checkout_paths.cpp"
# The builds cmake/Shaders.cmake makes of a kernel besides its default one, as name suffixes.
BUILDS = (
    "descriptors",
    "subgroup_uniform",
    "vector_descriptors",
    "float16",
    "plain",
    "compute_only",
)
# The families that ran a point kernel's CPU reference (src/suite/families.hpp).
CPU_REFERENCE_FAMILIES = ("cpu_glm", "cpu_simd")
# The data cmake/Shaders.cmake generates from the SPIR-V, by symbol: each module's words and
# the registry of their names and sizes (rotbench/spirv/registry.h).
EMBEDDED_SPIRV = re.compile(r"\d+spirv_\w+|9generated6kSpirvE")
# Allocated sections that are not the program's code or data: unwind tables and notes.
SKIPPED_SECTIONS = re.compile(r"\.eh_frame|\.note|\.group")

SHF_ALLOC, SHF_EXECINSTR, SHF_MERGE, SHF_STRINGS = 0x2, 0x4, 0x10, 0x20
SHT_SYMTAB, SHT_RELA, SHT_NOBITS, SHT_GROUP = 2, 4, 8, 17
STT_OBJECT, STT_FUNC, STT_SECTION = 1, 2, 3
# x86-64 relocations relative to the place they patch (PC32, PLT32, GOTPCREL, PC64,
# GOTPCRELX, REX_GOTPCRELX): their target is the end of the instruction plus the addend.
PC_RELATIVE = {2, 4, 9, 24, 41, 42}


class BadBuild(Exception):
    pass


def sha256(data: bytes) -> str:
    return hashlib.sha256(data).hexdigest()


# --- ELF object files -------------------------------------------------------------------------


class Elf:
    """The sections, symbols and relocations of a 64-bit little-endian relocatable object."""

    def __init__(self, path: str):
        with open(path, "rb") as f:
            self.data = data = f.read()
        if data[:4] != b"\x7fELF" or data[4] != 2 or data[5] != 1:
            raise BadBuild(f"{path}: not a 64-bit little-endian ELF object")
        (shoff,) = struct.unpack_from("<Q", data, 0x28)
        shentsize, shnum, shstrndx = struct.unpack_from("<HHH", data, 0x3A)
        self.sections = []
        for i in range(shnum):
            fields = struct.unpack_from("<IIQQQQIIQQ", data, shoff + i * shentsize)
            self.sections.append(
                dict(
                    zip(
                        (
                            "name",
                            "type",
                            "flags",
                            "addr",
                            "offset",
                            "size",
                            "link",
                            "info",
                            "align",
                            "entsize",
                        ),
                        fields,
                    )
                )
            )
        names = self.sections[shstrndx]
        for s in self.sections:
            s["name"] = self._string(names, s["name"])
        self.symbols = []
        for s in self.sections:
            if s["type"] == SHT_SYMTAB:
                strings = self.sections[s["link"]]
                for at in range(s["offset"], s["offset"] + s["size"], 24):
                    name, info, _, shndx, value, size = struct.unpack_from("<IBBHQQ", data, at)
                    self.symbols.append(
                        {
                            "name": self._string(strings, name),
                            "type": info & 0xF,
                            "shndx": shndx,
                            "value": value,
                            "size": size,
                        }
                    )
        self.relocations = {}  # section index -> [(offset, type, symbol, addend)]
        for s in self.sections:
            if s["type"] == SHT_RELA:
                relocs = self.relocations.setdefault(s["info"], [])
                for at in range(s["offset"], s["offset"] + s["size"], 24):
                    offset, info, addend = struct.unpack_from("<QQq", data, at)
                    relocs.append((offset, info & 0xFFFFFFFF, info >> 32, addend))
                relocs.sort()
        self.by_section = {}  # section index -> its sized functions and objects, by address
        for sym in self.symbols:
            if sym["type"] in (STT_FUNC, STT_OBJECT) and sym["size"]:
                self.by_section.setdefault(sym["shndx"], []).append(sym)
        for syms in self.by_section.values():
            syms.sort(key=lambda s: (s["value"], s["name"]))

    def _string(self, table: dict, at: int) -> str:
        start = table["offset"] + at
        return self.data[start : self.data.index(b"\0", start)].decode(errors="replace")

    def content(self, index: int) -> bytes:
        s = self.sections[index]
        return b"" if s["type"] == SHT_NOBITS else self.data[s["offset"] : s["offset"] + s["size"]]

    def covering(self, index: int, offset: int):
        for sym in self.by_section.get(index, []):
            if sym["value"] <= offset < sym["value"] + sym["size"]:
                return sym
        return None


class Normalizer:
    """Replaces what names a place or a time (the source and build folders, the commit) in the
    strings of a build, so that they compare across folders and commits."""

    def __init__(self, sources: list, build: str, commit: str):
        self.pairs = [(build, "<build>")] if build else []
        self.pairs += [(source, "<source>") for source in sources if source]
        if commit:
            self.pairs.append((commit, "<commit>"))

    def __call__(self, text: str) -> str:
        for place, token in self.pairs:
            text = text.replace(place, token)
        return text


def target(elf: Elf, sym_index: int, addend: int, normalize: Normalizer) -> str:
    """A relocation's target by name: a symbol, the symbol covering a section offset, or the
    content of a merged string or constant, rather than an offset that moves with its
    neighbours."""
    sym = elf.symbols[sym_index]
    # A section, or a local label the assembler keeps for a merged section (.LC0: numbered
    # in the order of the file, so renumbered by any constant added before it), by offset.
    if sym["type"] != STT_SECTION and not sym["name"].startswith(".L"):
        return f"{sym['name']}{addend:+d}"
    addend += sym["value"]
    index = sym["shndx"]
    section = elf.sections[index] if index < len(elf.sections) else {"name": "?", "flags": 0}
    if section["flags"] & SHF_MERGE:
        data = elf.content(index)
        if section["flags"] & SHF_STRINGS:
            start = data.rfind(b"\0", 0, max(addend, 0)) + 1
            end = data.find(b"\0", max(addend, 0))
            text = data[start : end if end >= 0 else len(data)].decode(errors="replace")
            return f"str:{normalize(text)!r}+{addend - start}"
        size = max(section["entsize"], 1)
        base = addend - addend % size
        # A string the compiler loads as vector constants ("/work/rotbench/.deps") holds a
        # folder too.
        chunk = normalize(data[base : base + size].decode("latin-1"))
        return f"const:{chunk.encode('latin-1', 'replace').hex()}+{addend - base}"
    covering = elf.covering(index, addend)
    if covering:
        return f"{covering['name']}+{addend - covering['value']}"
    return f"{section['name']}{addend:+d}"


def _disassemble(paths: list) -> dict:
    """objdump's instructions of each object: path -> section -> [(offset, function, text)]."""
    if not paths:
        return {}
    result = subprocess.run(
        ["objdump", "-d", "-w", "--no-show-raw-insn", *paths],
        capture_output=True,
        text=True,
        errors="replace",
    )
    if result.returncode != 0:
        raise BadBuild(f"objdump failed: {result.stderr.strip()[:200]}")
    out, path, section, function = {}, None, None, ""
    heading = re.compile(r"^(\S.*):\s+file format ")
    insn = re.compile(r"^\s+([0-9a-f]+):\t(.*)$")
    for line in result.stdout.splitlines():
        if m := insn.match(line):
            out[path].setdefault(section, []).append((int(m.group(1), 16), function, m.group(2)))
        elif line.startswith("Disassembly of section "):
            section, function = line[len("Disassembly of section ") : -1], ""
        elif m := re.match(r"^[0-9a-f]+ <(.*)>:$", line):
            function = m.group(1)
        elif m := heading.match(line):
            path = m.group(1)
            out.setdefault(path, {})
    return out


# Alignment padding: its length depends on where the function starts, not on its code.
PADDING = re.compile(r"^(?:(?:data16|cs|ds)\s+)*(?:nop[wlq]?\b|xchg\s+%ax,%ax$)")


def _function_text(function: str, body: list) -> list:
    """A function's instructions [(offset, text, relocations)] without what its place in the
    file decides: alignment padding left out, jumps within it by instruction number, other
    call and jump targets and rip-relative displacements by symbol (their relocations')."""
    ordinal, kept = {}, []  # offset in the function -> the number of the instruction there
    for offset, text, relocs in body:
        ordinal[offset - body[0][0]] = len(kept)
        if not PADDING.match(text):
            kept.append((text, relocs))
    inside = re.compile(r"\b[0-9a-f]+ <" + re.escape(function) + r"(?:\+0x([0-9a-f]+))?>")

    def local(m):
        at = int(m.group(1) or "0", 16)
        return f"<@{ordinal[at]}>" if at in ordinal else f"<@?{at}>"

    lines = []
    for text, relocs in kept:
        text = inside.sub(local, text)
        if relocs:
            # The relocation names the target; objdump's guess from the unrelocated bytes
            # (`<.LC15+0x3>`) numbers labels by where other functions' constants fell.
            text = re.sub(r"\b[0-9a-f]+ <[^@>][^>]*>", "<>", text)
        text = re.sub(r"\b[0-9a-f]+ <", "<", text)
        text = re.sub(r"-?0x[0-9a-f]+\(%rip\)", "(%rip)", text)
        text = re.sub(r"\s+", " ", text.replace("#", "")).strip()
        lines.append("|".join([text, *relocs]))
    return lines


def object_digests(path: str, insns: dict, normalize: Normalizer, groups) -> dict:
    """Digests of one object file: "" for the whole but the functions `groups` names (a
    function name -> group name or None), and one per named group."""
    elf = Elf(path)
    # Each function's instructions apart, in the order of their names: the compiler may
    # emit the functions of a file in another order when one of them changes.
    parts, functions = {"": []}, {}
    index_of = {s["name"]: i for i, s in enumerate(elf.sections)}
    for name, lines in insns.items():
        index = index_of.get(name)
        if index is None:
            raise BadBuild(f"{path}: objdump names a section {name} the object has not")
        relocs = elf.relocations.get(index, [])
        ends = [o for o, _, _ in lines[1:]] + [elf.sections[index]["size"]]
        r = 0
        for (offset, function, text), end in zip(lines, ends):
            group = groups(function) or ""
            body = functions.setdefault(group, {}).setdefault((name, function), [])
            named = []
            while r < len(relocs) and relocs[r][0] < end:
                at, kind, sym, addend = relocs[r]
                if at >= offset:
                    adjust = end - at if kind in PC_RELATIVE else 0
                    named.append(
                        f"{at - offset}:{kind}:{target(elf, sym, addend + adjust, normalize)}"
                    )
                r += 1
            body.append((offset, text, named))
    for group, by_name in functions.items():
        lines = parts.setdefault(group, [])
        for (section, function), body in sorted(by_name.items()):
            lines.append(f"{section} <{function}>:")
            lines += _function_text(function, body)
    for index, s in enumerate(elf.sections):
        flags = s["flags"]
        if not flags & SHF_ALLOC or flags & SHF_EXECINSTR or SKIPPED_SECTIONS.match(s["name"]):
            continue
        parts[""] += sorted(_data_section(elf, index, normalize))  # by symbol, not address
    comment = index_of.get(".comment")  # the compiler that made it
    if comment is not None:
        parts[""].append(elf.content(comment).hex())
    return {group: sha256("\n".join(lines).encode()) for group, lines in parts.items()}


def _data_section(elf: Elf, index: int, normalize: Normalizer) -> list:
    s = elf.sections[index]
    name, data = s["name"], elf.content(index)
    if s["type"] == SHT_NOBITS:
        return [f"{name}|bss|{s['size']}"]
    if s["flags"] & SHF_MERGE:
        # Merged strings and constants count where they are used: each reference names the
        # content it reaches (target()), so a constant one function adds changes that one.
        return []
    # Split at the symbols of the section, so that an object that moves keeps its digest; the
    # SPIR-V arrays (spirv_<name>, digested from their .spv) and their registry (the names and
    # sizes of those arrays, rotbench::generated::kSpirv) are left out.
    cuts = sorted(
        {0, len(data)}
        | {
            b
            for sym in elf.by_section.get(index, [])
            for b in (sym["value"], sym["value"] + sym["size"])
        }
    )
    relocs = elf.relocations.get(index, [])
    lines = []
    for begin, end in zip(cuts, cuts[1:]):
        if begin >= len(data):
            break
        sym = elf.covering(index, begin)
        label = sym["name"] if sym else "-"
        if sym and EMBEDDED_SPIRV.search(label):
            continue
        entry = [name, label, data[begin:end].hex()]
        for at, kind, target_sym, addend in relocs:
            if begin <= at < end:
                entry.append(f"{at - begin}:{kind}:{target(elf, target_sym, addend, normalize)}")
        lines.append("|".join(entry))
    return lines


# --- the build ---------------------------------------------------------------------------------


def cache_value(build: str, key: str) -> str:
    try:
        with open(os.path.join(build, "CMakeCache.txt"), encoding="utf-8") as f:
            for line in f:
                if line.startswith(key + ":"):
                    return line.split("=", 1)[1].strip()
    except OSError:
        pass
    return ""


def build_commit(build: str) -> str:
    try:
        with open(os.path.join(build, COMMIT_HEADER), encoding="utf-8") as f:
            found = re.search(r'ROTBENCH_GIT_COMMIT "([^"]*)"', f.read())
    except OSError:
        return ""
    return found.group(1) if found else ""


def ninja_inputs(build: str, output: str) -> list:
    """The explicit and implicit inputs ninja's build.ninja names for `output`."""
    result = subprocess.run(
        ["ninja", "-C", build, "-t", "query", output], capture_output=True, text=True
    )
    if result.returncode != 0:
        raise BadBuild(f"{build}: ninja knows no {output}")
    found, explicit = [], False
    for line in result.stdout.splitlines():
        if line.strip() == "input:" or line.strip().startswith("input: "):
            explicit = True
        elif line.strip() == "outputs:":
            explicit = False
        elif explicit and not line.strip().startswith("||"):
            found.append(line.strip().removeprefix("| "))
    return found


def program_objects(build: str, program: str = PROGRAM) -> list:
    """The object files linked into `program`, relative to the build folder: its own and those
    of the static libraries it links (ninja's inputs)."""

    def inputs(output: str) -> list:
        return ninja_inputs(build, output)

    objects, todo, seen = [], [program], set()
    while todo:
        for item in inputs(todo.pop()):
            if item in seen:
                continue
            seen.add(item)
            if item.endswith(".o"):
                objects.append(item)
            elif item.endswith(".a") and not os.path.isabs(item):
                todo.append(item)
    return sorted(objects)


def out_of_date(build: str) -> str:
    """ "" where the build is of the files as they are now: each object of the program is newer
    than every file it was compiled from (ninja's deps log), each SPIR-V module than every file
    glslangValidator read (its depfile), and build.ninja than the project's CMake files and the
    kernel tables they read; else the first
    that is not. What `ninja` would remake, without the CMake re-run that a dry run stops at."""
    made_from = {}
    objects = program_objects(build)
    result = subprocess.run(
        ["ninja", "-C", build, "-t", "deps", *objects], capture_output=True, text=True
    )
    output = None
    for line in result.stdout.splitlines():
        if not line.strip():
            continue
        if not line.startswith(" "):
            output = line.split(":")[0]
            made_from[output] = []
            if "deps not found" in line:
                return f"{output} was never built"
        elif output:
            made_from[output].append(line.strip())
    for depfile in glob.glob(os.path.join(os.path.abspath(build), SPIRV_DIR, "*.h.d")):
        with open(depfile, encoding="utf-8") as f:
            text = f.read().replace("\\\n", " ")
        made_from[depfile[: -len(".h.d")] + ".spv"] = text.split(":", 1)[-1].split()
    # The project's CMake files and the tables they read; not the unpacked drivers' list
    # (.deps/), which a new driver rewrites without changing what is compiled.
    source = cache_value(build, "CMAKE_HOME_DIRECTORY").rstrip("/") + "/"
    made_from["build.ninja"] = [
        i
        for i in ninja_inputs(build, "build.ninja")
        if i.startswith(source) and not i.startswith(source + ".deps/")
    ]
    stamps = {}

    def mtime(path: str) -> int:
        full = path if os.path.isabs(path) else os.path.join(build, path)
        if full not in stamps:
            try:
                stamps[full] = os.stat(full).st_mtime_ns
            except OSError:
                stamps[full] = -1
        return stamps[full]

    for output, inputs in sorted(made_from.items()):
        made = mtime(output)
        if made < 0:
            return f"{output} was never built"
        for path in inputs:
            at = mtime(path)
            if at < 0 or at > made:
                why = "is gone" if at < 0 else "is newer"
                shown = os.path.relpath(output, build) if os.path.isabs(output) else output
                return f"{path} {why} than {shown}"
    return ""


def object_source(obj: str) -> str:
    """src/CMakeFiles/rotbench_core.dir/runner/kernel_run.cpp.o -> src/runner/kernel_run.cpp."""
    m = re.match(r"(.*?)/?CMakeFiles/[^/]+\.dir/(.*)\.o$", obj)
    return os.path.join(m.group(1), m.group(2)) if m else obj


def cpu_references(source: str) -> dict:
    """kernel -> the name of its CPU reference function, from the point kernel table."""
    try:
        with open(os.path.join(source, POINT_TABLE), encoding="utf-8") as f:
            text = f.read()
    except OSError:
        return {}
    refs, name = {}, None
    for m in re.finditer(r'\.name = "([^"]+)"|\.reference = (\w+)', text):
        if m.group(1):
            name = m.group(1)
        elif name:
            refs[name] = m.group(2)
    return refs


def spirv_modules(build: str) -> dict:
    """SPIR-V module name -> sha256 of its .spv."""
    modules = {}
    for path in sorted(glob.glob(os.path.join(build, SPIRV_DIR, "*.spv"))):
        with open(path, "rb") as f:
            modules[os.path.basename(path)[: -len(".spv")]] = sha256(f.read())
    return modules


def kernel_builds(modules, kernel: str) -> dict:
    """The SPIR-V modules of a kernel: build ("default", "descriptors", ...) -> module name."""
    found = {"default": kernel} if kernel in modules else {}
    for build in BUILDS:
        if f"{kernel}_{build}" in modules:
            found[build] = f"{kernel}_{build}"
    return found


def build_fingerprint(build: str) -> dict:
    """Every digest of a build but the tools': spirv/, host/ and cpu/."""
    if not os.path.isfile(os.path.join(build, "build.ninja")):
        raise BadBuild(f"{build}: no build (no build.ninja)")
    source = cache_value(build, "CMAKE_HOME_DIRECTORY")
    normalize = Normalizer([source], os.path.abspath(build), build_commit(build))
    modules = spirv_modules(build)
    if not modules:
        raise BadBuild(f"{build}: no SPIR-V under {SPIRV_DIR}")
    digests = {}
    kernels = {m for m in modules if not any(m.endswith("_" + b) for b in BUILDS)}
    for kernel in sorted(kernels):
        for b, module in kernel_builds(modules, kernel).items():
            digests[f"spirv/{kernel}/{b}"] = modules[module]
    # A module whose name ends like a build but has no kernel of that name is its own kernel.
    named = {m for k in kernels for m in kernel_builds(modules, k).values()}
    for module in sorted(set(modules) - named):
        digests[f"spirv/{module}/default"] = modules[module]
    refs = cpu_references(source)
    objects = program_objects(build)
    if not objects:
        raise BadBuild(f"{build}: ninja names no object of {PROGRAM}")
    paths = [os.path.join(build, o) for o in objects]
    missing = [p for p in paths if not os.path.isfile(p)]
    if missing:
        raise BadBuild(f"{build}: not built ({os.path.relpath(missing[0], build)} missing)")
    insns = _disassemble(paths)
    for obj, path in zip(objects, paths):
        if object_source(obj) != CHECKOUT_PATHS:
            digests.update(object_fingerprint(path, object_source(obj), insns, normalize, refs))
    return dict(sorted(digests.items()))


def object_fingerprint(path: str, src: str, insns: dict, normalize: Normalizer, refs: dict):
    """The digests of one object file compiled from `src`: host/<src>, and cpu/<kernel> for
    the CPU references `refs` names where it is the point kernel table."""
    mangled = {}  # a reference's source name as mangled names spell it -> its kernels
    for kernel, fn in refs.items():
        mangled.setdefault(f"{len(fn)}{fn}", []).append(kernel)

    def group(function: str):
        kernels = [k for m, ks in mangled.items() if m in function for k in ks]
        return "cpu:" + ",".join(sorted(kernels)) if kernels else None

    if insns is None:
        insns = _disassemble([path])
    parts = object_digests(
        path, insns.get(path, {}), normalize, group if src == POINT_TABLE else (lambda f: None)
    )
    digests = {f"host/{src}": parts.pop("")}
    for name, digest in sorted(parts.items()):
        # A function of several kernels' references (one reference, two kernels) counts for
        # each of them.
        for kernel in name.removeprefix("cpu:").split(","):
            key = f"cpu/{kernel}"
            digests[key] = sha256((digests.get(key, "") + digest).encode())
    return digests


# --- the tools a report's command runs ---------------------------------------------------------


def tool_files(source: str, command: str) -> list:
    """The scripts and modules a command runs, relative to the checkout: the scripts it names,
    those they name in turn (outside comments), the module of each `rotbench_tool NAME` of
    scripts/tools.sh with the dispatcher that runs it (__main__.py), the rotbench_tools modules
    those import, and the kernel declarations under examples/ that they name, with their
    shaders."""
    found, todo = set(), []

    def add(path: str):
        path = os.path.normpath(path)
        if path not in found and os.path.isfile(os.path.join(source, path)):
            found.add(path)
            todo.append(path)

    def scan(text: str):
        for m in re.finditer(
            r"(?<![\w./-])((?:scripts|examples)/[\w./-]+\.(?:sh|py|toml|cjs))", text
        ):
            add(m.group(1))
        for m in re.finditer(r"\brotbench_tool\s+([a-z][\w-]*)", text):
            add(f"tools/rotbench_tools/{m.group(1).replace('-', '_')}.py")
            add("tools/rotbench_tools/__main__.py")
            add("scripts/tools.sh")

    scan(command)
    while todo:
        path = todo.pop()
        try:
            with open(os.path.join(source, path), encoding="utf-8") as f:
                text = f.read()
        except (OSError, UnicodeDecodeError):
            continue
        if path.endswith(".py") and path.startswith("tools/rotbench_tools/"):
            add("tools/rotbench_tools/__init__.py")
            for m in re.finditer(
                r"^\s*from rotbench_tools(?:\.(\w+))? import ([\w, ()]+)", text, re.M
            ):
                names = [m.group(1)] if m.group(1) else re.findall(r"\w+", m.group(2))
                for name in names:
                    add(f"tools/rotbench_tools/{name}.py")
        elif path.startswith("examples/") and path.endswith(".toml"):
            # A kernel declaration (docs/kernel-files.md): its shader, beside it, ran too.
            for m in re.finditer(r'^shader\s*=\s*"([^"/][^"]*)"', text, re.M):
                add(os.path.join(os.path.dirname(path), m.group(1)))
        elif not path.endswith(".toml"):
            scan("\n".join(line for line in text.splitlines() if not line.lstrip().startswith("#")))
    return sorted(found)


def blob_hashes(source: str, paths: list) -> dict:
    """git's blob hash of each file's content in the checkout (`git hash-object`)."""
    digests = {}
    for path in paths:
        with open(os.path.join(source, path), "rb") as f:
            data = f.read()
        digests[path] = hashlib.sha1(b"blob %d\0" % len(data) + data).hexdigest()
    return digests


def tool_digests(source: str, command: str) -> dict:
    return {f"tool/{p}": h for p, h in blob_hashes(source, tool_files(source, command)).items()}


# --- a report's part ---------------------------------------------------------------------------


def runs_of(patterns: list) -> list:
    """The files of a report's `runs` patterns, but for a fingerprint beside them."""
    return sorted(
        {
            p
            for pattern in patterns
            for p in glob.glob(pattern, recursive=True)
            if os.path.basename(p) != FINGERPRINT
        }
    )


def run_documents(patterns: list):
    """The JSON objects of a report's runs; a file that is not one is left to the reader that
    needs it (the index names a report whose runs name no commit)."""
    for path in runs_of(patterns):
        try:
            with open(path, encoding="utf-8") as f:
                doc = json.load(f)
        except (OSError, ValueError):
            continue
        if isinstance(doc, dict):
            yield doc


def ran(patterns: list) -> tuple:
    """What a report's runs name: {kernel: [layouts]} of its device families, {kernel:
    [families]} of its CPU references, and its commits."""
    device, cpu, commits = {}, {}, set()
    for doc in run_documents(patterns):
        commit = doc.get("context", {}).get("rotbench_git_commit") or doc.get("commit")
        if commit:
            commits.add(commit)
        for b in doc.get("benchmarks", []):
            parts = b.get("name", "").split("/")
            if len(parts) < 3:
                continue
            family, kernel, layout = parts[:3]
            if family.startswith("gpu"):
                layouts = device.setdefault(kernel, [])
                if layout not in layouts:
                    layouts.append(layout)
            elif family in CPU_REFERENCE_FAMILIES:
                families = cpu.setdefault(kernel, [])
                if family not in families:
                    families.append(family)
    return device, cpu, sorted(commits)


def report_part(full: dict, tools: dict, runs: list) -> dict:
    """The digests of the full fingerprint that a report with these runs ran."""
    device, cpu, _ = ran(runs)
    part = {}
    for key, digest in full.items():
        kind, _, rest = key.partition("/")
        if kind == "spirv" and rest.split("/")[0] in device:
            part[key] = digest
        elif kind == "cpu" and rest in cpu:
            part[key] = digest
        elif kind == "host":
            part[key] = digest
    part.update(tools)
    return dict(sorted(part.items()))


HEADER = """\
# What the runs of the commits below ran, by rotbench-tools fingerprint: the SPIR-V of each kernel
# build, the machine code of each object of the program and of each CPU reference, and the git
# blob of each script and tool of the command. rotbench-tools index compares it with the release
# build's; scripts/reports.sh writes it. Generated: do not edit.
"""


def dumps(doc: dict) -> str:
    """A fingerprint as TOML: its commits and its digests, one a line, by name."""
    lines = [HEADER, "commits = [" + ", ".join(json.dumps(c) for c in doc["commits"]) + "]", ""]
    lines.append("[digests]")
    lines += [f"{json.dumps(k)} = {json.dumps(v)}" for k, v in sorted(doc["digests"].items())]
    return "\n".join(lines) + "\n"


def read(path: str) -> dict:
    """A fingerprint dumps() wrote: {"commits": [...], "digests": {name: digest}}."""
    with open(path, "rb") as f:
        doc = tomllib.load(f)
    if not isinstance(doc.get("commits"), list) or not isinstance(doc.get("digests"), dict):
        raise ValueError(f"{path}: not a fingerprint")
    return doc


def load_report(reports: str, name: str) -> dict:
    with open(reports, "rb") as f:
        doc = tomllib.load(f)
    for entry in doc.get("report", []):
        if entry.get("name") == name:
            return entry
    raise BadBuild(f"{reports}: no report {name}")


def main(argv) -> int:
    parser = rj.OneLineArgumentParser(prog=PROG, description=__doc__.splitlines()[0])
    parser.add_argument("--build", default="build/release")
    parser.add_argument("--report", help="write this report's part to its `fingerprint` file")
    parser.add_argument("--reports", default="results/reports.toml")
    parser.add_argument("--out", help="where to write (default: the report's, or stdout)")
    args = parser.parse_args(argv)
    try:
        full = build_fingerprint(args.build)
        source = cache_value(args.build, "CMAKE_HOME_DIRECTORY")
        if args.report:
            entry = load_report(args.reports, args.report)
            out = args.out or entry.get("fingerprint")
            if not out:  # judged by the files of its measured set
                print(f"{PROG}: report {args.report} keeps no fingerprint", file=sys.stderr)
                return 0
            tools = tool_digests(source, entry.get("command", ""))
            _, _, commits = ran(entry.get("runs", []))
            doc = {"commits": commits, "digests": report_part(full, tools, entry["runs"])}
        else:
            out = args.out
            doc = {"commits": [build_commit(args.build)], "digests": full}
    except BadBuild as err:
        raise rj.BadInput(args.build, str(err).removeprefix(f"{args.build}: "))
    text = dumps(doc)
    if out:
        rj.write_atomic(out, text.encode())
        print(f"{PROG}: wrote {out} ({len(doc['digests'])} digests)", file=sys.stderr)
    else:
        sys.stdout.write(text)
    return 0


run = rj.command(PROG, main)  # rotbench-tools fingerprint (__main__.py)
