"""Runs grouped by device and driver, as every report folder holds them: a Group's runs, its
benchmarks' counterparts (the copy ceiling, the CPU references), and its folder's slug."""
from __future__ import annotations

import re
from dataclasses import dataclass, field
from typing import Optional

import numpy as np

from rotbench_tools import rotbench_json as rj
from rotbench_tools import devices
from rotbench_tools.markdown import natural_key

COMPARISON_DIR = "comparison"


FAMILY_ORDER = ("gpu", "cpu_simd", "cpu_glm", "cpu_copy", "cpu_gather")


CPU_REFERENCES = ("cpu_simd", "cpu_glm")  # the families a device kernel is measured against


LAYOUT_ORDER = ("padded", "packed", "soa")


COPY_FAMILY_ORDER = ("gpu", "cpu_gather", "cpu_copy")  # the device, then the two CPU copies


@dataclass
class Group:
    """The runs of one device + driver: they share one report folder."""

    device: str
    driver: str
    runs: list = field(default_factory=list)
    slug: str = ""
    table: dict = field(default_factory=dict)  # the kernel tables (kernel_table.load): bounds

    def entries(self) -> list:
        """(benchmark, run) pairs; a run_name given by several files comes from the last."""
        chosen = {}
        for run in self.runs:
            for name, bench in run.benchmarks.items():
                chosen[name] = (bench, run)
        return list(chosen.values())

    def find(self, family, kernel, layout, points, dim, prefer: Optional[rj.Run] = None):
        """A counterpart benchmark, preferring the same file (same process, same drift)."""
        runs = ([prefer] if any(run is prefer for run in self.runs) else []) + self.runs[::-1]
        for run in runs:
            bench = run.find(family, kernel, layout, points, dim=dim)
            if bench is not None:
                return bench
        return None

    @property
    def primary(self) -> str:
        """The family the report is about: the device if it ran, else the best CPU one."""
        families = {bench.family for bench, _ in self.entries()}
        ranked = [f for f in FAMILY_ORDER if f in families] + sorted(families)
        return ranked[0] if ranked else "gpu"

    def layouts(self) -> list:
        present = {bench.layout for bench, _ in self.entries()}
        ordered = [layout for layout in LAYOUT_ORDER if layout in present]
        return ordered + sorted(present - set(LAYOUT_ORDER))

    def workload_points(self, layout: str) -> int:
        """The largest point count of a layout, taken from the primary family if it has one."""
        mine = [b.points for b, _ in self.entries() if b.layout == layout]
        primary = [
            b.points for b, _ in self.entries() if b.layout == layout and b.family == self.primary
        ]
        return max(primary or mine)

    def ceiling(self, dim: int) -> str:
        """The copy kernel of a dimension, as the group's runs name it."""
        return self.runs[0].ceilings[dim]

    def at(self, family: str, layout: str, points: Optional[int] = None) -> list:
        """(benchmark, run) pairs of a family and layout (and points), in table order."""
        pairs = [
            (b, r)
            for b, r in self.entries()
            if b.family == family and b.layout == layout and (points is None or b.points == points)
        ]
        return sorted(pairs, key=lambda pair: kernel_order(pair[0]))


def kernel_order(bench: rj.Benchmark):
    """3D before 2D, each ceiling before its kernels, then by name."""
    return (-bench.dim, not bench.is_ceiling, bench.kernel, bench.points, bench.run_name)


def short_name(text: str) -> str:
    """Drop parenthesised detail: 'llvmpipe (LLVM 15.0.6, 256 bits)' -> 'llvmpipe'."""
    return re.sub(r"\s*\([^)]*\)", "", text).strip() or text.strip()


def slugify(text: str) -> str:
    """Lowercase [a-z0-9.-] only, no leading dots (no hidden folders, no '..')."""
    slug = re.sub(r"[^a-z0-9.]+", "-", text.lower())
    return re.sub(r"-{2,}", "-", slug).strip("-.") or "unknown"


def driver_of(run: rj.Run) -> str:
    return run.context_str("rotbench_driver_info") or run.context_str("rotbench_driver_name")


def group_runs(runs: list) -> list:
    """Group runs by (device, driver) in first-seen order and give each a unique slug."""
    groups = {}
    for run in runs:
        device, driver = run.context_str("rotbench_device"), driver_of(run)
        if not device:
            raise rj.BadInput(run.path, "context has no rotbench_device (not a rotbench run?)")
        if not driver:
            raise rj.BadInput(
                run.path, "context has no rotbench_driver_info or rotbench_driver_name"
            )
        groups.setdefault((device, driver), Group(device, driver)).runs.append(run)
    assign_slugs(list(groups.values()))
    return list(groups.values())


def assign_slugs(groups: list) -> None:
    """The device as rotbench-tools devices spells it ("Mesa-26.2.6", the spelling of every path of
    results/); `<device>-<driver>` without parenthesised detail where two groups share it or a
    group has no run to read it from; fuller or numbered on collision."""
    taken = {COMPARISON_DIR}
    for group in groups:
        spelled = [devices.path_spelling(devices.of_run(group.runs[0]))] if group.runs else []
        candidates = spelled + [
            slugify(f"{short_name(group.device)} {short_name(group.driver)}"),
            slugify(f"{group.device} {group.driver}"),
        ]
        slug = next((c for c in candidates if c not in taken), None)
        number = 2
        while slug is None:
            slug = f"{candidates[0]}-{number}" if f"{candidates[0]}-{number}" not in taken else None
            number += 1
        taken.add(slug)
        group.slug = slug


def comparison_sets(groups: list) -> list:
    """(device short name, groups) for every device that ran under more than one driver."""
    by_device = {}
    for group in groups:
        by_device.setdefault(short_name(group.device), []).append(group)
    return [
        (name, sorted(members, key=lambda g: natural_key(g.driver)))
        for name, members in by_device.items()
        if len(members) > 1
    ]


def pct_of_copy(bench: rj.Benchmark, run: rj.Run) -> float:
    """Median of per-repetition bytes/s over the same-family copy ceiling, in percent."""
    return float(np.median(rj.fraction_of_ceiling(bench, run.ceiling_of(bench)))) * 100.0
