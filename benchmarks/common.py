"""Timing, tables and the environment record shared by the benchmarks.

The machines these run on are shared and noisy, so every figure is the
median of repeated runs, candidates that are compared are run interleaved
(round-robin, so a burst of load hits all of them alike), and every claim is
a ratio of two medians measured in the same run.
"""

from __future__ import annotations

import math
import os
import platform
import statistics
import time
from collections.abc import Callable, Sequence
from dataclasses import asdict, dataclass, field
from typing import Any

import numpy as np

__all__ = ["Timing", "Table", "Target", "Section", "median_time", "interleaved", "per_call",
           "loglog_slope", "format_table", "environment", "fmt_time", "fmt_ratio"]


@dataclass(frozen=True)
class Timing:
    """Wall-clock times of repeated runs, s."""

    samples: tuple[float, ...]

    @property
    def median(self) -> float:
        return statistics.median(self.samples)

    @property
    def spread(self) -> float:
        """(max - min) / median of the samples."""
        return (max(self.samples) - min(self.samples)) / self.median if self.median else 0.0

    def to_dict(self) -> dict[str, Any]:
        return {"median_s": self.median, "samples_s": list(self.samples)}


@dataclass
class Table:
    """A printed table; ``rows`` hold numbers or strings."""

    title: str
    columns: list[str]
    rows: list[list[Any]] = field(default_factory=list)
    notes: list[str] = field(default_factory=list)


@dataclass(frozen=True)
class Target:
    """A target of the issue and what this run measured against it."""

    name: str
    target: str
    measured: str
    met: bool
    note: str = ""


@dataclass
class Section:
    """One benchmark's results."""

    name: str
    title: str
    tables: list[Table] = field(default_factory=list)
    targets: list[Target] = field(default_factory=list)
    data: dict[str, Any] = field(default_factory=dict)
    checks: dict[str, bool] = field(default_factory=dict)
    seconds: float = 0.0

    def to_dict(self) -> dict[str, Any]:
        return {"name": self.name, "title": self.title, "seconds": self.seconds,
                "tables": [asdict(t) for t in self.tables],
                "targets": [asdict(t) for t in self.targets],
                "checks": dict(self.checks), "data": self.data}


def median_time(fn: Callable[[], Any], *, repeats: int, setup: Callable[[], Any] | None = None,
                warmup: bool = False) -> Timing:
    """Time `fn` `repeats` times (``setup`` runs untimed before each)."""
    if warmup:
        if setup:
            setup()
        fn()
    out = []
    for _ in range(repeats):
        if setup:
            setup()
        t0 = time.perf_counter()
        fn()
        out.append(time.perf_counter() - t0)
    return Timing(tuple(out))


def interleaved(candidates: dict[str, Callable[[], Any]], *, repeats: int,
                setup: Callable[[], Any] | None = None,
                skip: Sequence[str] = ()) -> dict[str, Timing]:
    """Time several candidates round-robin, `repeats` rounds; ``setup`` before each call."""
    times: dict[str, list[float]] = {k: [] for k in candidates if k not in skip}
    for _ in range(repeats):
        for name in times:
            if setup:
                setup()
            t0 = time.perf_counter()
            candidates[name]()
            times[name].append(time.perf_counter() - t0)
    return {k: Timing(tuple(v)) for k, v in times.items()}


def per_call(fn: Callable[[], Any], *, min_time: float = 0.05, repeats: int = 7) -> Timing:
    """Time per call of a fast `fn`: each sample loops until `min_time` has passed."""
    fn()
    t0 = time.perf_counter()
    fn()
    once = max(time.perf_counter() - t0, 1e-7)
    number = max(1, int(min_time / once))
    out = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        for _ in range(number):
            fn()
        out.append((time.perf_counter() - t0) / number)
    return Timing(tuple(out))


def loglog_slope(sizes: Sequence[float], values: Sequence[float]) -> float:
    """Least-squares slope of log(value) against log(size): the growth exponent."""
    pts = [(math.log(s), math.log(v)) for s, v in zip(sizes, values, strict=True)
           if s > 0 and v is not None and v > 0 and math.isfinite(v)]
    if len(pts) < 2:
        return math.nan
    x = np.array([p[0] for p in pts])
    y = np.array([p[1] for p in pts])
    return float(np.polyfit(x, y, 1)[0])


def fmt_time(s: float | None) -> str:
    """A duration with a unit that keeps three significant figures."""
    if s is None or not math.isfinite(s):
        return "-"
    if s >= 1.0:
        return f"{s:.3g} s"
    if s >= 1e-3:
        return f"{s * 1e3:.3g} ms"
    return f"{s * 1e6:.3g} us"


def fmt_ratio(r: float | None) -> str:
    if r is None or not math.isfinite(r):
        return "-"
    return f"{r:.3g}x" if r < 1000 else f"{r:.0f}x"


def format_table(table: Table) -> str:
    """Plain-text table with aligned columns (markdown-compatible pipes)."""
    cells = [[str(c) for c in table.columns]] + [[_cell(v) for v in row] for row in table.rows]
    widths = [max(len(r[k]) for r in cells) for k in range(len(table.columns))]
    lines = [f"### {table.title}", ""]
    for i, row in enumerate(cells):
        lines.append("| " + " | ".join(c.rjust(w) if i and k else c.ljust(w)
                                        for k, (c, w) in enumerate(zip(row, widths, strict=True)))
                     + " |")
        if i == 0:
            lines.append("|" + "|".join("-" * (w + 2) for w in widths) + "|")
    lines += [""] + [f"{n}" for n in table.notes]
    return "\n".join(lines).rstrip() + "\n"


def _cell(v: Any) -> str:
    if isinstance(v, float):
        return f"{v:.3g}"
    return str(v)


def environment() -> dict[str, Any]:
    """Versions, CPU and load: what a figure depends on."""
    import scipy
    import sympy

    import ridecomfort

    cpu = platform.processor() or ""
    try:
        with open("/proc/cpuinfo") as fh:
            for line in fh:
                if line.startswith("model name"):
                    cpu = line.split(":", 1)[1].strip()
                    break
    except OSError:
        pass
    usable = len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else os.cpu_count()
    return {
        "date": time.strftime("%Y-%m-%d %H:%M:%S %Z"),
        "python": platform.python_version(),
        "platform": platform.platform(),
        "cpu": cpu,
        "cpu_count": os.cpu_count(),
        "usable_cpus": usable,
        "load_average": list(os.getloadavg()) if hasattr(os, "getloadavg") else None,
        "ridecomfort": ridecomfort.__version__,
        "numpy": np.__version__,
        "scipy": scipy.__version__,
        "sympy": sympy.__version__,
        "OPENBLAS_CORETYPE": os.environ.get("OPENBLAS_CORETYPE"),
        "OPENBLAS_L2_SIZE": os.environ.get("OPENBLAS_L2_SIZE"),
    }
