"""Designs of a sweep: a grid of values, or random samples of distributions.

A :class:`Design` is a table of points (one row per point, one column per
key path) and a tree over them that the mode tracking follows, each point
with a neighbour (its parent) computed before it:

- :func:`grid`: the Cartesian product of each key's values; the tree starts
  at the grid point nearest the vehicle's own values and grows to lattice
  neighbours (one step along one axis) breadth first.
- :func:`random_design`: ``samples`` points, each key drawn from its
  distribution (:class:`Uniform`, :class:`LogUniform`, :class:`Normal`) by
  ``numpy.random.default_rng(seed)``, column by column in the keys' order;
  the tree is the minimum spanning tree of the points and the vehicle's own
  values (distances in units of each column's spread, logarithmic for a
  log-uniform key), rooted at the vehicle.

The vehicle's own values are the root of every tree (parent -1).
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass

import numpy as np

from ..exceptions import InputError
from ..model.validate import finite
from .keys import KeyPath

__all__ = ["Distribution", "Uniform", "LogUniform", "Normal", "Design", "grid",
           "random_design", "MAX_POINTS"]

#: Most points of one design.
MAX_POINTS = 10_000_000


class Distribution:
    """A distribution of one key's values (a subclass implements :meth:`sample`)."""

    log = False

    def sample(self, rng: np.random.Generator, size: int) -> np.ndarray:  # pragma: no cover
        raise NotImplementedError


def _finite(where: str, value) -> float:
    return finite(f"{where}:", value)


@dataclass(frozen=True)
class Uniform(Distribution):
    """Uniform on [low, high)."""

    low: float
    high: float

    def __post_init__(self):
        lo, hi = _finite("uniform: low", self.low), _finite("uniform: high", self.high)
        if not hi > lo:
            raise InputError(f"uniform({lo:g}, {hi:g}): needs high > low")

    def sample(self, rng: np.random.Generator, size: int) -> np.ndarray:
        return rng.uniform(self.low, self.high, size)

    def __str__(self) -> str:
        return f"uniform({self.low:g}, {self.high:g})"


@dataclass(frozen=True)
class LogUniform(Distribution):
    """Uniform in log on [low, high), 0 < low < high (springs, dampers over decades)."""

    low: float
    high: float
    log = True

    def __post_init__(self):
        lo, hi = _finite("loguniform: low", self.low), _finite("loguniform: high", self.high)
        if not 0 < lo < hi:
            raise InputError(f"loguniform({lo:g}, {hi:g}): needs 0 < low < high")

    def sample(self, rng: np.random.Generator, size: int) -> np.ndarray:
        return np.exp(rng.uniform(math.log(self.low), math.log(self.high), size))

    def __str__(self) -> str:
        return f"loguniform({self.low:g}, {self.high:g})"


@dataclass(frozen=True)
class Normal(Distribution):
    """Normal with mean `mean` and standard deviation `std` > 0 (values may break a rule)."""

    mean: float
    std: float

    def __post_init__(self):
        _finite("normal: mean", self.mean)
        if not _finite("normal: sigma", self.std) > 0:
            raise InputError(f"normal({self.mean:g}, {self.std:g}): needs sigma > 0")

    def sample(self, rng: np.random.Generator, size: int) -> np.ndarray:
        return rng.normal(self.mean, self.std, size)

    def __str__(self) -> str:
        return f"normal({self.mean:g}, {self.std:g})"


@dataclass(frozen=True, eq=False)
class Design:
    """Points of a sweep.

    Attributes
    ----------
    keys : tuple of KeyPath
    points : ndarray, shape (n_points, n_keys)
    kind : {"grid", "random"}
    shape : tuple of int
        Values per key of a grid (points in C order: the last key fastest);
        ``(n_points,)`` for a random design.
    parents : ndarray of int, shape (n_points,)
        The point each is tracked from (-1: the vehicle's own values); a
        parent always comes before its children in :attr:`order`.
    order : ndarray of int, shape (n_points,)
        The points in depth-first order of the tree (parents before
        children, a subtree's points together: a chunk of consecutive points
        needs few parents from outside it).
    seed : int or None
        Of a random design.
    described : tuple of str
        How each key was given (``"1000:4000:7"``, ``"normal(1e4, 500)"``).
    """

    keys: tuple[KeyPath, ...]
    points: np.ndarray
    kind: str
    shape: tuple[int, ...]
    parents: np.ndarray
    order: np.ndarray
    seed: int | None = None
    described: tuple[str, ...] = ()

    @property
    def n_points(self) -> int:
        return self.points.shape[0]


def _keys(spec: Mapping) -> tuple[KeyPath, ...]:
    if not isinstance(spec, Mapping) or not spec:
        raise InputError("design: give at least one key path with its values, e.g. "
                         "{'axle[1].damper': [1000, 2000]}")
    keys = tuple(k if isinstance(k, KeyPath) else KeyPath.parse(k) for k in spec)
    texts = [k.text for k in keys]
    for t in texts:
        if texts.count(t) > 1:
            raise InputError(f"{t}: given twice")
    return keys


def grid(axes: Mapping[str | KeyPath, Sequence[float] | float], *,
         nominal: Sequence[float] | None = None) -> Design:
    """Every combination of the keys' values (a full factorial grid).

    Parameters
    ----------
    axes : mapping of key path to values
        ``{"axle[1].damper": numpy.linspace(1000, 4000, 7), "body.mass": 1300}``;
        a single number is a key held at that value.
    nominal : sequence of float, optional
        The vehicle's own value of each key, where the tracking tree starts
        (default: the middle of each axis).

    Returns
    -------
    Design
    """
    keys = _keys(axes)
    values = []
    for key, raw in zip(keys, axes.values(), strict=True):
        a = np.atleast_1d(np.asarray(raw, dtype=float)) if not isinstance(raw, str) else None
        if a is None or a.ndim != 1 or a.size == 0 or not np.all(np.isfinite(a)):
            raise InputError(f"{key}: expected finite numbers, got {raw!r}")
        values.append(a)
    shape = tuple(a.size for a in values)
    count = math.prod(shape)
    if count > MAX_POINTS:
        raise InputError(f"design: {count} grid points, more than {MAX_POINTS}")
    mesh = np.meshgrid(*values, indexing="ij")
    points = np.stack([m.reshape(-1) for m in mesh], axis=1)
    if nominal is None:
        start = tuple(n // 2 for n in shape)
    else:
        start = tuple(int(np.argmin(np.abs(a - v))) for a, v in zip(values, nominal,
                                                                    strict=True))
    parents, _ = _lattice_tree(shape, start)
    return Design(keys, points, "grid", shape, parents, _preorder(parents))


def _preorder(parents: np.ndarray) -> np.ndarray:
    """The points in depth-first preorder of the tree of `parents` (roots: parent -1)."""
    children: list[list[int]] = [[] for _ in range(parents.size + 1)]     # last: the root
    for p, q in enumerate(parents.tolist()):
        children[q].append(p)
    out: list[int] = []
    stack = children[-1][::-1]
    while stack:
        p = stack.pop()
        out.append(p)
        stack.extend(children[p][::-1])
    return np.array(out, dtype=np.int64)


def _lattice_tree(shape: tuple[int, ...], start: tuple[int, ...]):
    """Breadth first over lattice neighbours from `start`; its parent is -1."""
    count = math.prod(shape)
    parents = np.full(count, -2, dtype=np.int64)
    first = int(np.ravel_multi_index(start, shape))
    parents[first] = -1
    order = [first]
    strides = [math.prod(shape[k + 1:]) for k in range(len(shape))]
    head = 0
    while head < len(order):
        p = order[head]
        head += 1
        idx = np.unravel_index(p, shape)
        for axis, stride in enumerate(strides):
            for step in (-1, 1):
                if 0 <= idx[axis] + step < shape[axis]:
                    q = p + step * stride
                    if parents[q] == -2:
                        parents[q] = p
                        order.append(q)
    return parents, np.array(order, dtype=np.int64)


def random_design(spec: Mapping[str | KeyPath, Distribution | float], *, samples: int,
                  seed: int = 0, nominal: Sequence[float] | None = None) -> Design:
    """`samples` random points, each key from its distribution (module docstring).

    Parameters
    ----------
    spec : mapping of key path to Distribution or float
        A number holds the key at that value.
    samples : int
        Points, >= 1.
    seed : int, optional
        Of ``numpy.random.default_rng``, >= 0; the keys are drawn in order.
    nominal : sequence of float, optional
        The vehicle's own values: the root of the tracking tree (default the
        mean of the samples).

    Returns
    -------
    Design
    """
    keys = _keys(spec)
    if isinstance(samples, bool) or not isinstance(samples, int | np.integer) or \
            not 1 <= samples <= MAX_POINTS:
        raise InputError(f"samples: must be a whole number from 1 to {MAX_POINTS}, "
                         f"got {samples!r}")
    if isinstance(seed, bool) or not isinstance(seed, int | np.integer) or seed < 0:
        raise InputError(f"seed: must be a whole number >= 0, got {seed!r}")
    rng = np.random.default_rng(int(seed))
    cols, logs = [], []
    for key, dist in zip(keys, spec.values(), strict=True):
        if isinstance(dist, Distribution):
            cols.append(np.asarray(dist.sample(rng, int(samples)), dtype=float))
            logs.append(dist.log)
        else:
            cols.append(np.full(int(samples), _finite(str(key), dist)))
            logs.append(False)
    points = np.stack(cols, axis=1)
    root = points.mean(axis=0) if nominal is None else np.asarray(nominal, dtype=float)
    parents, _ = _spanning_tree(points, root, np.array(logs))
    return Design(keys, points, "random", (int(samples),), parents, _preorder(parents),
                  seed=int(seed),
                  described=tuple(str(d) for d in spec.values()))


def _spanning_tree(points: np.ndarray, root: np.ndarray, logs: np.ndarray):
    """Minimum spanning tree of the points and the root (node 0), breadth first from the root.

    Dense for up to 2000 points; beyond, over the 12 nearest neighbours of
    each point plus its edge to the root (which keeps the graph connected).
    """
    from scipy.sparse import coo_matrix
    from scipy.sparse.csgraph import breadth_first_order, minimum_spanning_tree
    from scipy.spatial import cKDTree

    X = np.vstack([root[None, :], points])
    pos = np.all(X > 0, axis=0) & logs
    X = np.where(pos, np.log(np.where(pos, X, 1.0)), X)
    spread = X.std(axis=0)
    keep = spread > 0
    Z = X[:, keep] / spread[keep] if keep.any() else np.zeros((X.shape[0], 1))
    n = Z.shape[0]
    tiny = 1e-12                                   # equal points: an edge all the same
    if n <= 2001:
        from scipy.spatial.distance import cdist

        D = cdist(Z, Z) + tiny
        np.fill_diagonal(D, 0.0)
        graph = D
    else:
        dist, nbr = cKDTree(Z).query(Z, k=min(13, n))
        rows = np.repeat(np.arange(n), nbr.shape[1] - 1)
        cols = nbr[:, 1:].reshape(-1)
        w = dist[:, 1:].reshape(-1) + tiny
        to_root = np.linalg.norm(Z[1:] - Z[0], axis=1) + tiny
        rows = np.concatenate([rows, np.zeros(n - 1, dtype=int)])
        cols = np.concatenate([cols, np.arange(1, n)])
        w = np.concatenate([w, to_root])
        graph = coo_matrix((w, (rows, cols)), shape=(n, n)).tocsr()
    tree = minimum_spanning_tree(graph)
    order, pred = breadth_first_order(tree, 0, directed=False, return_predecessors=True)
    parents = pred[1:].astype(np.int64) - 1          # node 0 (the root) becomes -1
    parents[pred[1:] == 0] = -1
    return parents, order[1:].astype(np.int64) - 1
