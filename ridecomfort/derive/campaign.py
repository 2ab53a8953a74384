"""Verification campaigns: the cross-check of a random family, in chunks, anywhere.

:func:`check_family` cross-checks vehicles 0 ... N-1 of the random family
of a seed (:mod:`ridecomfort.derive.family`: vehicle k has its own generator,
spawned from the seed by k), in chunks of consecutive indices.  A chunk needs
only ``(start, count, seed, ...)``, so it runs in this process or as a Dask
task on any worker (:func:`ridecomfort.parallel.run_chunks`), and returns a
summary: per class of vehicle (model, wheels, axle count) the count, the
agreements, the largest scaled deviation and the largest DOF count; the
number of failures; the smallest failing vehicles (by DOF count, then
index) with their TOML and disagreements, and the first failing indices.
Merging these is order-free (sums, maxima, the smallest of the smallest), so
the result is the same for every chunking and every cluster: the serial run
is the one-worker case of the same rule.

A vehicle whose cross-check raises (a bug: the family's vehicles are valid)
is a failure too, its error message in place of the disagreements, rather
than the end of the campaign.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable
from dataclasses import asdict, dataclass
from typing import Any

from ..exceptions import InputError
from .crosscheck import DEFAULT_RTOL, check_rtol, crosscheck
from .family import check_seed, family_vehicle

__all__ = ["ClassSummary", "Failure", "CampaignResult", "check_family", "check_chunk",
           "KEEP_FAILURES", "KEEP_INDICES"]

#: Smallest failing vehicles kept with their TOML.
KEEP_FAILURES = 5
#: First failing indices kept.
KEEP_INDICES = 100
#: Most vehicles per chunk (a chunk is one Dask task: about a second of work).
MAX_CHUNK = 1000
#: Most vehicles of one campaign.
MAX_VEHICLES = 10**9


@dataclass(frozen=True)
class ClassSummary:
    """The vehicles of one class in a campaign.

    Attributes
    ----------
    model : {"spatial", "plane"}
    wheels : {"unsprung", "reduced"}
    axles : int
    count, agree : int
        Vehicles checked, and those that agree.
    max_deviation : float
        Largest scaled deviation (numeric; 0 symbolic; ``inf`` when a check
        raised, ``null`` in JSON).
    max_dof : int
    """

    model: str
    wheels: str
    axles: int
    count: int
    agree: int
    max_deviation: float
    max_dof: int


@dataclass(frozen=True)
class Failure:
    """A failing vehicle of a campaign.

    Attributes
    ----------
    index : int
        0-based place in the family (``check --family`` prints ``index + 1``).
    n_dof : int
    toml : str
        Its description, to reproduce it (:func:`ridecomfort.loads`).
    problems : tuple of str
        The disagreements (``C[body.z, body.z] (c22): formal ..., derived ...``),
        or the error the check raised.
    """

    index: int
    n_dof: int
    toml: str
    problems: tuple[str, ...]


@dataclass(frozen=True)
class CampaignResult:
    """The cross-check of a random family (module docstring).

    Attributes
    ----------
    count, seed : int
    axles : (int, int)
    max_added : int
    symbolic : bool
    rtol : float
    classes : tuple of ClassSummary
        Sorted by (model, wheels, axles).
    failed : int
    failures : tuple of Failure
        The :data:`KEEP_FAILURES` smallest failing vehicles, smallest first.
    failing_indices : tuple of int
        The first :data:`KEEP_INDICES` failing indices (0-based), ascending.
    seconds : float
        Wall time (not part of the comparison of two results).
    workers : int
        Workers of the cluster (1 for this process).
    """

    count: int
    seed: int
    axles: tuple[int, int]
    max_added: int
    symbolic: bool
    rtol: float
    classes: tuple[ClassSummary, ...]
    failed: int
    failures: tuple[Failure, ...]
    failing_indices: tuple[int, ...]
    seconds: float = 0.0
    workers: int = 1

    @property
    def agree(self) -> bool:
        """Every vehicle agrees."""
        return self.failed == 0

    @property
    def smallest_failure(self) -> Failure | None:
        """The failing vehicle with the fewest DOF (the lowest index among those)."""
        return self.failures[0] if self.failures else None

    def outcome(self) -> dict[str, Any]:
        """Everything but the wall time and the worker count: equal for equal campaigns."""
        d = self.to_dict()
        del d["seconds"], d["workers"]
        return d

    def to_dict(self) -> dict[str, Any]:
        """The JSON form (``check --family --format json``)."""
        smallest = self.smallest_failure
        return {"agree": self.agree, "vehicles": self.count, "seed": self.seed,
                "axles": list(self.axles), "max_added": self.max_added,
                "symbolic": self.symbolic, "rtol": self.rtol, "failed": self.failed,
                "classes": [dict(asdict(c), max_deviation=c.max_deviation
                                 if math.isfinite(c.max_deviation) else None)
                            for c in self.classes],
                "smallest_failure": smallest.toml if smallest else None,
                "failures": [{"vehicle": f.index + 1, "n_dof": f.n_dof, "toml": f.toml,
                              "problems": list(f.problems)} for f in self.failures],
                "failing_vehicles": [k + 1 for k in self.failing_indices],
                "seconds": self.seconds, "workers": self.workers}


def check_chunk(start: int, count: int, seed: int, axles: tuple[int, int], max_added: int,
                symbolic: bool, rtol: float) -> dict[str, Any]:
    """Cross-check vehicles ``start ... start + count - 1`` of a family: one chunk's summary.

    A plain mapping (cheap to send from a worker): ``classes`` ``{(model,
    wheels, axles): [count, agree, max_deviation, max_dof]}``, ``failed``,
    ``failures`` (the smallest few as tuples ``(n_dof, index, toml,
    problems)``) and ``indices`` (the first failing ones).
    """
    classes: dict[tuple[str, str, int], list] = {}
    failures: list[tuple[int, int, str, tuple[str, ...]]] = []
    indices: list[int] = []
    failed = 0
    for k in range(start, start + count):
        vehicle = family_vehicle(k, seed=seed, axles=axles, max_added=max_added)
        try:
            report = crosscheck(vehicle, symbolic=symbolic, rtol=rtol)
            ok, dev = report.agree, report.max_deviation
            problems = tuple(str(m) for m in report.mismatches)
        except Exception as exc:  # noqa: BLE001 - a crash is a finding of the campaign
            ok, dev = False, math.inf
            problems = (f"the cross-check raised {exc.__class__.__name__}: {exc}",)
        key = (vehicle.model, "unsprung" if vehicle.unsprung else "reduced", len(vehicle.axles))
        row = classes.setdefault(key, [0, 0, 0.0, 0])
        row[0] += 1
        row[1] += bool(ok)
        row[2] = max(row[2], dev)
        row[3] = max(row[3], len(vehicle.dof))
        if not ok:
            failed += 1
            if len(indices) < KEEP_INDICES:
                indices.append(k)
            failures.append((len(vehicle.dof), k, vehicle.to_toml(), problems))
            failures.sort(key=lambda f: f[:2])
            del failures[KEEP_FAILURES:]
    return {"classes": classes, "failed": failed, "failures": failures, "indices": indices}


def _merge(parts: list[dict[str, Any]]) -> dict[str, Any]:
    classes: dict[tuple[str, str, int], list] = {}
    failures: list = []
    indices: list[int] = []
    for part in parts:
        for key, (n, ok, dev, dof) in part["classes"].items():
            row = classes.setdefault(key, [0, 0, 0.0, 0])
            row[0] += n
            row[1] += ok
            row[2] = max(row[2], dev)
            row[3] = max(row[3], dof)
        failures += part["failures"]
        indices += part["indices"]
    failures.sort(key=lambda f: f[:2])
    return {"classes": classes, "failed": sum(p["failed"] for p in parts),
            "failures": failures[:KEEP_FAILURES], "indices": sorted(indices)[:KEEP_INDICES]}


def _chunk_size(count: int, workers: int) -> int:
    """About 8 chunks per worker (balance, progress), at most :data:`MAX_CHUNK` vehicles."""
    return max(1, min(MAX_CHUNK, math.ceil(count / (8 * workers))))


def check_family(count: int, *, seed: int = 0, axles: tuple[int, int] = (2, 4),
                 max_added: int = 3, symbolic: bool = False, rtol: float = DEFAULT_RTOL,
                 client: Any = None, chunk_size: int | None = None,
                 progress: Callable[[int, int], None] | None = None) -> CampaignResult:
    """Cross-check vehicles 0 ... count-1 of the random family `seed` (module docstring).

    Parameters
    ----------
    count : int
        Vehicles, >= 1.
    seed : int, optional
        The family's seed, >= 0 (:func:`ridecomfort.derive.family.vehicle_rng`).
    axles : (int, int), optional
        Smallest and largest axle count (default 2 to 4).
    max_added : int, optional
        Largest number of added masses per vehicle (default 3).
    symbolic : bool, optional
        Compare exactly (sympy) instead of numerically.
    rtol : float, optional
        Numeric tolerance (:mod:`ridecomfort.derive.crosscheck`).
    client : distributed.Client, optional
        Run the chunks on this Dask cluster; default: in this process.
    chunk_size : int, optional
        Vehicles per chunk; default about 8 chunks per worker, at most 1000.
        The result does not depend on it.
    progress : callable, optional
        ``progress(done, total)`` in vehicles, after each chunk.

    Returns
    -------
    CampaignResult

    Raises
    ------
    InputError
        A count, seed, axle range or chunk size out of range.

    Examples
    --------
    >>> from ridecomfort.derive.campaign import check_family
    >>> result = check_family(4, seed=1)
    >>> result.agree, sum(c.count for c in result.classes)
    (True, 4)
    """
    count = _whole(count, "count", 1, MAX_VEHICLES)
    seed = check_seed(seed)
    lo, hi = (_whole(a, "axles", 2, 12) for a in axles)
    if lo > hi:
        raise InputError(f"axles: need LO <= HI, got {axles!r}")
    max_added = _whole(max_added, "max_added", 0, 50)
    rtol = check_rtol(rtol)
    workers = 1
    if client is not None:
        workers = max(1, len(client.scheduler_info().get("workers", {})))
    size = _chunk_size(count, workers) if chunk_size is None else \
        _whole(chunk_size, "chunk_size", 1, MAX_VEHICLES)
    chunks = [(start, min(size, count - start), seed, (lo, hi), max_added, bool(symbolic), rtol)
              for start in range(0, count, size)]
    from ..parallel import run_chunks

    t0 = time.perf_counter()
    parts = run_chunks(check_chunk, chunks, client=client, sizes=[c[1] for c in chunks],
                       progress=progress)
    seconds = time.perf_counter() - t0
    merged = _merge(parts)
    classes = tuple(ClassSummary(m, u, a, *row)
                    for (m, u, a), row in sorted(merged["classes"].items()))
    failures = tuple(Failure(k, dof, toml, problems)
                     for dof, k, toml, problems in merged["failures"])
    return CampaignResult(count, seed, (lo, hi), max_added, bool(symbolic), rtol, classes,
                          merged["failed"], failures, tuple(merged["indices"]),
                          seconds=seconds, workers=workers)


def _whole(value: Any, where: str, lo: int, hi: int) -> int:
    if isinstance(value, bool) or not isinstance(value, int) or not lo <= value <= hi:
        raise InputError(f"{where}: must be a whole number from {lo} to {hi}, got {value!r}")
    return int(value)
