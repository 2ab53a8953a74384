"""Parameter sweeps by the file's own keys, with modes that keep their names.

:func:`sweep` evaluates a metric (:mod:`ridecomfort.design.metrics`) at
every point of a design (:mod:`ridecomfort.design.space`): each point is the
vehicle's description with the design's key paths set
(:mod:`ridecomfort.design.keys`), validated by
:meth:`~ridecomfort.model.vehicle.Vehicle.from_dict` (so every point is a
valid description, and a bad value is reported by its key path and the
point's number), assembled by the formal side, and evaluated.  The points
run in chunks, in this process or on a Dask cluster
(:func:`ridecomfort.parallel.run_chunks`); the result does not depend on the
chunking.

Mode tracking.  A mode is named by the coordinate with the largest share of
its kinetic energy at the vehicle's own values (``body.z``, ``w1L.z``; a
second mode dominated by the same coordinate is ``body.z#2``).  Each point
of the design is tracked from its parent in the design's tree (a neighbour,
computed first; the root's parent is the vehicle itself): its modes are
matched one to one to the parent's by the modal assurance criterion of the
mass-weighted shapes, ``MAC(a, b) = |u_a^H u_b|^2``, maximising the sum
(:func:`scipy.optimize.linear_sum_assignment`), and take the names of their
partners.  So a mode keeps its name when its frequency crosses another's,
where its rank changes.  ``mac_min`` of a point is the smallest MAC of its
matching: near 1 the tracking is sure; a low value (below about 0.5) means
the shapes changed too much between neighbours (a coarser grid than the
modes' change) and the names there may be swapped.  A chunk computes a
parent outside it again (the same function of the same numbers, so the same
matching wherever it runs).
"""

from __future__ import annotations

import csv
import io
import math
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np

from ..exceptions import InputError, VehicleSpecError
from .keys import KeyPath, description, with_values
from .metrics import Metric
from .space import Design

__all__ = ["SweepResult", "sweep", "evaluate_chunk", "mode_labels", "MAX_CHUNK"]

#: Most points per chunk (one Dask task).
MAX_CHUNK = 256
#: Relative difference below which two modes' frequencies are equal (a degenerate pair).
_EQUAL = 1e-7


@dataclass(frozen=True, eq=False)
class SweepResult:
    """A metric at every point of a design, one row per point.

    Attributes
    ----------
    keys : tuple of str
        The key paths varied (``axle[1].damper``), the first columns.
    key_units : tuple of str
    points : ndarray, shape (n_points, n_keys)
        The design's values, in the design's order (a grid: the last key fastest).
    metric : str
    columns : tuple of str
        The metric's columns: ``f:body.z`` (modes), ``fd:body.z``,
        ``fn:body.z``, ``zeta:body.z`` (damping), ``a_w:a1``, ``load:w1L``,
        ``peak:body.z:acc``; tracked metrics end with ``mac_min``.
    units : tuple of str
        Of each column (``""``: a ratio).
    values : ndarray, shape (n_points, n_columns)
    labels : tuple of str
        Tracked metrics: the mode names, in the order of the vehicle's own
        frequencies; empty otherwise.
    ranks : ndarray of int, shape (n_points, n_labels)
        Tracked metrics: each named mode's place (0-based) in order of
        frequency at each point.
    design : Design
    """

    keys: tuple[str, ...]
    key_units: tuple[str, ...]
    points: np.ndarray
    metric: str
    columns: tuple[str, ...]
    units: tuple[str, ...]
    values: np.ndarray
    labels: tuple[str, ...]
    ranks: np.ndarray
    design: Design

    @property
    def n_points(self) -> int:
        return self.points.shape[0]

    def column(self, name: str) -> np.ndarray:
        """One column by name, a key path or a metric column; shape (n_points,).

        Raises
        ------
        InputError
            No such column.
        """
        if name in self.keys:
            return self.points[:, self.keys.index(name)]
        if name in self.columns:
            return self.values[:, self.columns.index(name)]
        raise InputError(f"sweep result: no column {name!r}; it has "
                         f"{', '.join(self.keys + self.columns)}")

    def header(self) -> list[str]:
        """Column names with their units, ``axle[1].damper [N s/m]``, for CSV files."""
        return [f"{n} [{u}]" if u else n for n, u in
                zip(self.keys + self.columns, self.key_units + self.units, strict=True)]

    def to_csv(self) -> str:
        """CSV text: the header, then one row per point (shortest round-trip numbers)."""
        buf = io.StringIO()
        w = csv.writer(buf, lineterminator="\n")
        w.writerow(self.header())
        for p, v in zip(self.points, self.values, strict=True):
            w.writerow([repr(float(x)) for x in p] + [repr(float(x)) for x in v])
        return buf.getvalue()

    def to_dict(self) -> dict[str, Any]:
        """The JSON form: ``{"metric", "design", "keys": [{"name", "unit"}], "columns":
        [{"name", "unit"}], "labels", "rows": [{name: value}]}`` (non-finite values None)."""
        def num(x: float) -> float | None:
            return float(x) if math.isfinite(x) else None

        names = self.keys + self.columns
        return {"metric": self.metric,
                "design": {"kind": self.design.kind, "shape": list(self.design.shape),
                           "seed": self.design.seed, "points": self.n_points},
                "keys": [{"name": k, "unit": u} for k, u in zip(self.keys, self.key_units,
                                                                 strict=True)],
                "columns": [{"name": c, "unit": u} for c, u in zip(self.columns, self.units,
                                                                    strict=True)],
                "labels": list(self.labels),
                "rows": [dict(zip(names, map(num, np.concatenate([p, v])), strict=True))
                         for p, v in zip(self.points, self.values, strict=True)]}


def mode_labels(shapes: np.ndarray, dof: tuple[str, ...]) -> tuple[str, ...]:
    """Names of modes: the dominant coordinate by kinetic-energy share, ``#2``... on repeats.

    Parameters
    ----------
    shapes : ndarray, shape (n_dof, n_modes)
        Mass-weighted (``|u_i|^2`` is coordinate i's share).
    dof : tuple of str
    """
    dominant = np.argmax(np.abs(shapes) ** 2, axis=0)
    seen: dict[str, int] = {}
    out = []
    for i in dominant:
        name = dof[int(i)]
        seen[name] = seen.get(name, 0) + 1
        out.append(name if seen[name] == 1 else f"{name}#{seen[name]}")
    return tuple(out)


def _clusters(freq: np.ndarray) -> np.ndarray:
    """Label of each mode's group of (numerically) equal frequencies, 0, 1, ... by rank."""
    out = np.zeros(freq.size, dtype=np.int64)
    for k in range(1, freq.size):
        same = abs(freq[k] - freq[k - 1]) <= _EQUAL * max(abs(freq[k]), abs(freq[k - 1]))
        out[k] = out[k - 1] + (not same)
    return out


def _match(shapes: np.ndarray, parent: np.ndarray, freq: np.ndarray,
           parent_freq: np.ndarray) -> tuple[np.ndarray, float]:
    """Partner (index of the parent's mode) of each mode by MAC, and the smallest MAC.

    Modes of equal frequency (a symmetric vehicle's left and right wheel hop)
    have no shape of their own, only a plane of shapes: between groups the
    MAC is summed over the group (the projection on its plane), divided by
    the smaller group's size, so two such planes that coincide match with 1.
    """
    from scipy.optimize import linear_sum_assignment

    mac = np.abs(shapes.conj().T @ parent) ** 2           # unit columns
    a, g = _clusters(freq), _clusters(parent_freq)
    if a[-1] < a.size - 1 or g[-1] < g.size - 1:          # some equal frequencies
        A = (a[:, None] == np.arange(a[-1] + 1)).astype(float)    # mode -> group
        G = (g[:, None] == np.arange(g[-1] + 1)).astype(float)
        summed = A.T @ mac @ G
        size = np.minimum.outer(A.sum(axis=0), G.sum(axis=0))
        mac = (summed / size)[a][:, g]
    rows, cols = linear_sum_assignment(-mac)
    perm = np.empty(shapes.shape[1], dtype=np.int64)
    perm[rows] = cols
    return perm, float(mac[rows, cols].min()) if rows.size else 1.0


def _vehicle(data, keys, values, number: int):
    try:
        return with_values(data, keys, values)
    except VehicleSpecError as exc:
        where = ", ".join(f"{k}={v:g}" for k, v in zip(keys, values, strict=True))
        raise VehicleSpecError(f"design point {number} ({where}): {exc}") from None


def evaluate_chunk(data: Mapping[str, Any], keys: tuple[str, ...], metric: Metric,
                   rows: np.ndarray, numbers: np.ndarray, parent_rows: np.ndarray,
                   parent_of: np.ndarray) -> dict[str, np.ndarray]:
    """The metric at the points of one chunk (and the tracking of their modes).

    Parameters
    ----------
    data : mapping
        The description as the file gives it.
    keys : tuple of str
        Key paths.
    metric : Metric
    rows : ndarray, shape (k, n_keys)
        The chunk's points.
    numbers : ndarray of int, shape (k,)
        Their 1-based numbers in the design (for messages).
    parent_rows : ndarray, shape (e, n_keys)
        Parents outside the chunk (tracked metrics).
    parent_of : ndarray of int, shape (k,)
        Each point's parent: ``j < k`` a point of the chunk, ``k + i`` row i
        of `parent_rows`, -1 the description itself.

    Returns
    -------
    dict
        ``values`` (k, ...) and, tracked, ``perm`` (k, n_modes) and ``mac`` (k,).
    """
    from ..derive.assembly import assemble

    paths = tuple(KeyPath.parse(k) for k in keys)
    k = rows.shape[0]
    vehicles = [_vehicle(data, paths, r, int(n)) for r, n in zip(rows, numbers, strict=True)]
    if metric.tracked:
        vehicles += [with_values(data, paths, r) for r in parent_rows]
        if np.any(parent_of < 0):
            vehicles.append(with_values(data, (), ()))
    values, shapes = metric.evaluate(vehicles, [assemble(v) for v in vehicles])
    out: dict[str, np.ndarray] = {"values": values[:k]}
    if metric.tracked:
        assert shapes is not None                 # a tracked metric gives the mode shapes
        perm = np.empty((k, shapes.shape[2]), dtype=np.int64)
        mac = np.empty(k)
        for j in range(k):
            p = parent_of[j] if parent_of[j] >= 0 else len(vehicles) - 1
            f = values[:, :, metric.frequency]
            perm[j], mac[j] = _match(shapes[j], shapes[p], f[j], f[p])
        out["perm"], out["mac"] = perm, mac
    return out


def sweep(vehicle: Any, design: Design, metric: Metric, *, client: Any = None,
          chunk_size: int | None = None,
          progress: Callable[[int, int], None] | None = None) -> SweepResult:
    """A metric at every point of a design (module docstring).

    Parameters
    ----------
    vehicle : Vehicle, mapping or path
        The description to vary: a TOML path or a mapping as the file gives
        it (recommended: keys the file leaves to their defaults keep them), or
        a :class:`~ridecomfort.model.vehicle.Vehicle` (every default written out).
    design : Design
        From :func:`~ridecomfort.design.space.grid` or
        :func:`~ridecomfort.design.space.random_design`, by key paths.
    metric : Metric
        :class:`~ridecomfort.design.metrics.Modes`, ``Damping``, ``Comfort``,
        ``Static``, ``Peak``.
    client : distributed.Client, optional
        Run the chunks on this Dask cluster.
    chunk_size : int, optional
        Points per chunk (default about 8 chunks per worker, at most
        :data:`MAX_CHUNK`); the result does not depend on it.
    progress : callable, optional
        ``progress(done, total)`` in points.

    Returns
    -------
    SweepResult

    Raises
    ------
    InputError
        A key path the description does not have; a chunk size below 1.
    VehicleSpecError
        A point that breaks a rule: ``design point 3 (axle[1].damper=-5):
        axle[1].damper: must be >= 0, got -5.0``.

    Examples
    --------
    >>> import numpy as np
    >>> from ridecomfort.examples import example_text
    >>> from ridecomfort.design import Modes, grid, sweep
    >>> import tomllib
    >>> car = tomllib.loads(example_text("car"))
    >>> r = sweep(car, grid({"axle[1].spring": [25e3, 33e3, 45e3]}), Modes())
    >>> r.labels[:2], bool(np.all(np.diff(r.column("f:body.z")) > 0))
    (('body.z', 'body.pitch'), True)
    """
    from ..derive.assembly import assemble
    from ..parallel import run_chunks

    data = description(vehicle)
    keys = design.keys
    units = tuple(k.resolve(data) for k in keys)
    texts = tuple(k.text for k in keys)
    base = with_values(data, (), ())
    base_system = assemble(base)
    if design.kind == "grid":           # each value alone first: a bad one named at once
        for j, key in enumerate(keys):
            for v in np.unique(design.points[:, j]):
                try:
                    with_values(data, (key,), (v,))
                except VehicleSpecError as exc:
                    raise VehicleSpecError(f"design: {key}={v:g}: {exc}") from None
    workers = 1 if client is None else max(1, len(client.scheduler_info().get("workers", {})))
    n = design.n_points
    if chunk_size is None:
        size = max(1, min(MAX_CHUNK, math.ceil(n / (8 * workers))))
    elif isinstance(chunk_size, bool) or not isinstance(chunk_size, int) or chunk_size < 1:
        raise InputError(f"chunk_size: must be a whole number >= 1, got {chunk_size!r}")
    else:
        size = chunk_size
    order, parents = design.order, design.parents
    chunks = []
    for lo in range(0, n, size):
        idx = order[lo:lo + size]
        where = {int(p): j for j, p in enumerate(idx)}
        outside = sorted({int(parents[p]) for p in idx if parents[p] >= 0} - set(where))
        pos = {p: len(idx) + i for i, p in enumerate(outside)}
        parent_of = np.array([-1 if parents[p] < 0 else where.get(int(parents[p]),
                                                                   pos.get(int(parents[p]), -1))
                              for p in idx], dtype=np.int64)
        chunks.append((data, texts, metric, design.points[idx], idx + 1,
                       design.points[outside].reshape(len(outside), len(keys)), parent_of))
    parts = run_chunks(evaluate_chunk, chunks, client=client,
                       sizes=[len(c[3]) for c in chunks], progress=progress)
    if not metric.tracked:
        names, col_units = metric.columns(base, base_system)
        values = np.empty((n, len(names)))
        for c, part in zip(chunks, parts, strict=True):
            values[c[4] - 1] = part["values"]
        return SweepResult(texts, units, design.points, metric.name, tuple(names),
                           tuple(col_units), values, (), np.zeros((n, 0), dtype=np.int64),
                           design)
    _, base_shapes = metric.evaluate([base], [base_system])
    assert base_shapes is not None                # a tracked metric gives the mode shapes
    labels = mode_labels(base_shapes[0], base.dof)
    n_modes = len(labels)
    nq = len(metric.quantities)
    by_rank = np.empty((n, n_modes, nq))
    perm = np.empty((n, n_modes), dtype=np.int64)
    mac = np.empty(n)
    for c, part in zip(chunks, parts, strict=True):
        at = c[4] - 1
        by_rank[at], perm[at], mac[at] = part["values"], part["perm"], part["mac"]
    label_of = np.empty((n, n_modes), dtype=np.int64)   # label of each rank, per point
    ident = np.arange(n_modes)
    for p in order:
        up = ident if parents[p] < 0 else label_of[parents[p]]
        label_of[p] = up[perm[p]]
    ranks = np.empty_like(label_of)
    np.put_along_axis(ranks, label_of, np.broadcast_to(ident, label_of.shape), axis=1)
    by_label = np.take_along_axis(by_rank, ranks[:, :, None], axis=1)
    columns = tuple(f"{q}:{lab}" for lab in labels for q, _ in metric.quantities) + ("mac_min",)
    col_units = tuple(u for _ in labels for _, u in metric.quantities) + ("",)
    values = np.concatenate([by_label.reshape(n, n_modes * nq), mac[:, None]], axis=1)
    return SweepResult(texts, units, design.points, metric.name, columns, col_units, values,
                       labels, ranks, design)
