"""Vectorised assembly and natural frequencies over many parameter sets of one topology.

A design study varies the numbers of one vehicle (springs, masses,
positions) while its topology (axles, model, added masses and their mounts)
stays fixed.  :class:`Topology` compiles that topology once; its
:meth:`~Topology.assemble` fills M, B, C, Kh, Bh and F for ``n_sets``
parameter sets at once, and :meth:`~Topology.frequencies` gives the undamped
natural frequencies from ``C v = w^2 M v`` for every set.

It is the formal assembly itself with a batch axis, not a second encoding of
the paper's rules: the members are placed by the same per-topology layout
(:class:`ridecomfort.derive.assembly._Layout`: which element's rate times
which product of lever arms goes where), and the rates, lever arms, masses
and loads come from the same functions of the same parameters
(:func:`ridecomfort.derive.parameters.parameters`), evaluated on arrays of
shape (n_sets,) instead of numbers.  Each entry is the sum of its members,
``rate[element] * sign * lever_i * lever_j``, over a sparse matrix that maps
members to positions.

Parameters are named by the paper's symbols (CONTRACT.md section 6:
``"c1"``, ``"M"``, ``"cc2_3"``, ``"eX1"``, ``"g"``, ...), with their meaning
there: ``c{j}`` is the wheel-rate spring (lever ratio applied; c_Sigma of
eq. 1 in the reduced model), ``a{j}`` the axle's distance from the CG (its
sign is the topology's).  A damper that is 0 in the vehicle is no
parameter.  This module shares nothing with :mod:`ridecomfort.derive.energy`;
it is tested against :func:`ridecomfort.derive.assembly.assemble` and
:func:`scipy.linalg.eigh`.
"""

from __future__ import annotations

import os
from collections.abc import Mapping
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass, replace
from typing import Any

import numpy as np

from ..exceptions import InputError
from ..model.system import MATRIX_NAMES
from ..model.vehicle import Vehicle
from .assembly import _Layout, _layout, _levers, _loads, _masses, _rates
from .parameters import Parameters, parameters

__all__ = ["BatchSystem", "Topology", "topology", "batch_assemble", "batch_frequencies"]

#: Rules per kind of parameter: (test, message) for the values of a batch.
_ROLES = {
    "inertia": (lambda a: a > 0, "must be > 0"),
    "length": (lambda a: a > 0, "must be > 0"),
    "distance": (lambda a: a >= 0, "must be >= 0"),
    "spring": (lambda a: a > 0, "must be > 0"),
    "damper": (lambda a: a >= 0, "must be >= 0"),
    "position": (lambda a: np.ones(a.shape, dtype=bool), ""),
}

#: Parameter sets per work item (and per block of the member arrays).
_CHUNK = 1024


def _role(name: str) -> str:
    """The rule a parameter keeps, from its symbol's family (CONTRACT.md section 6)."""
    stem = name.rstrip("0123456789_").rstrip("0123456789")
    if stem in ("M", "Ix", "Iy", "m", "Ixa", "Iya", "mu"):
        return "inertia"
    if stem == "b":
        return "length"
    if stem in ("a", "g"):
        return "distance"
    if stem in ("c", "cg", "cc"):
        return "spring"
    if stem in ("k", "kg", "bc"):
        return "damper"
    return "position"                                       # eX, eY, dx, dy


@dataclass(frozen=True, eq=False)
class BatchSystem:
    """``M q'' + B q' + C q = F + Kh h + Bh h'`` for each of ``n_sets`` parameter sets.

    Attributes
    ----------
    M : ndarray, shape (n_sets, n_dof, n_dof), kg and kg m²
    B : ndarray, shape (n_sets, n_dof, n_dof), N s/m, N m s/rad
    C : ndarray, shape (n_sets, n_dof, n_dof), N/m, N m/rad
    Kh : ndarray, shape (n_sets, n_dof, n_inputs), N/m
    Bh : ndarray, shape (n_sets, n_dof, n_inputs), N s/m
    F : ndarray, shape (n_sets, n_dof), N and N m
    dof, inputs : tuple of str
        CONTRACT.md section 4 order.
    """

    M: np.ndarray
    B: np.ndarray
    C: np.ndarray
    Kh: np.ndarray
    Bh: np.ndarray
    F: np.ndarray
    dof: tuple[str, ...]
    inputs: tuple[str, ...]

    @property
    def n_sets(self) -> int:
        """Number of parameter sets."""
        return self.M.shape[0]


@dataclass(frozen=True, eq=False)
class Topology:
    """A vehicle's topology, compiled for batches of parameter sets.

    Build with :func:`topology`.

    Attributes
    ----------
    dof, inputs : tuple of str
    n, p, m : int
        Block sizes (added masses, body, wheels; paper eq. 4).
    names : tuple of str
        The parameters of a set, CONTRACT.md section 6 symbols.
    defaults : dict of str to float
        The vehicle's own value of each parameter (used for names a batch omits).
    roles : dict of str to str
        ``"inertia"``, ``"length"``, ``"distance"``, ``"spring"``, ``"damper"``
        or ``"position"``: decides the rule a value must keep (> 0, >= 0, any).
    """

    dof: tuple[str, ...]
    inputs: tuple[str, ...]
    n: int
    p: int
    m: int
    names: tuple[str, ...]
    defaults: dict
    roles: dict
    _layout: _Layout
    _symbolic: Parameters
    _sums: tuple  # sparse (positions x members) matrices: C's members, Kh's members
    _columns: dict  # sympy.Symbol -> column of the parameter matrix

    @property
    def n_dof(self) -> int:
        return self.n + self.p + self.m

    # -- the parameter matrix ------------------------------------------------------
    def parameter_matrix(self, values: Mapping[str, Any] | None = None) -> np.ndarray:
        """Validated parameter sets as a matrix, shape (n_sets, len(names)).

        Parameters
        ----------
        values : mapping of str to float or 1-D array_like, optional
            Values per parameter name; scalars apply to every set, arrays
            (all of one length n_sets) give one value per set; omitted names
            keep the vehicle's value.  With only scalars (or none) n_sets = 1.

        Returns
        -------
        ndarray
            Columns in the order of :attr:`names`.

        Raises
        ------
        InputError
            An unknown name, a non-finite value, a value that breaks its
            rule (masses, springs, half tracks > 0; dampers, distances >= 0),
            arrays of different lengths or more than one dimension.
        """
        values = {} if values is None else values
        if not isinstance(values, Mapping):
            raise InputError(f"values: must be a mapping of parameter name to values, got "
                             f"{type(values).__name__}")
        unknown = [k for k in values if k not in self.defaults]
        if unknown:
            raise InputError(f"values[{unknown[0]!r}]: not a parameter of this vehicle; "
                             f"expected one of {', '.join(self.names)}")
        arrays = {}
        n_sets = None
        for name, raw in values.items():
            try:
                a = np.asarray(raw, dtype=float)
            except (TypeError, ValueError):
                raise InputError(f"values[{name!r}]: must be a number or a 1-D array of "
                                 f"numbers, got {type(raw).__name__}") from None
            if a.ndim > 1:
                raise InputError(f"values[{name!r}]: must be a number or a 1-D array, got "
                                 f"shape {a.shape}")
            if a.ndim == 1:
                if n_sets is not None and a.shape[0] != n_sets:
                    raise InputError(f"values[{name!r}]: every array must have the same "
                                     f"length, got {a.shape[0]} and {n_sets}")
                n_sets = a.shape[0]
            test, rule = _ROLES[self.roles[name]]
            bad = ~np.isfinite(a) | ~test(a)
            if bad.any():
                got = np.atleast_1d(a)[np.atleast_1d(bad)][0]
                raise InputError(f"values[{name!r}]: {rule or 'must be finite'}, got {got}")
            arrays[name] = a
        n_sets = 1 if n_sets is None else n_sets
        if n_sets == 0:
            raise InputError("values: the arrays are empty (no parameter set)")
        P = np.empty((n_sets, len(self.names)))
        for k, name in enumerate(self.names):
            P[:, k] = arrays.get(name, self.defaults[name])
        return P

    # -- the formal assembly, with a batch axis --------------------------------------
    def _parameters(self, P: np.ndarray) -> Parameters:
        """The formal side's parameters, each an array over the sets (n_sets,)."""
        column = {s: P[:, k] for s, k in self._columns.items()}

        def value(expr: Any) -> Any:
            if expr is None or isinstance(expr, int | float) or expr == 0:
                return expr if expr is None else float(expr)
            if expr.is_Symbol:
                return column[expr]
            return -column[-expr]                           # -a{j}: an axle behind the CG

        def each(obj: Any) -> Any:
            if isinstance(obj, tuple):
                return tuple(each(x) for x in obj)
            fields = {f: getattr(obj, f) for f in obj.__dataclass_fields__}
            return replace(obj, **{f: each(v) if isinstance(v, tuple) or hasattr(
                v, "__dataclass_fields__") else value(v) for f, v in fields.items()
                if f not in ("kind", "carrier", "bar")})

        s = self._symbolic
        return replace(s, M=value(s.M), Ix=value(s.Ix), Iy=value(s.Iy), g=value(s.g),
                       axles=each(s.axles), added=each(s.added), symbolic=False,
                       values={}, definitions={})

    def _matrices(self, P: np.ndarray, which: tuple[str, ...]) -> dict[str, np.ndarray]:
        """The requested matrices for the sets of P, by the layout's members."""
        lay, S = self._layout, P.shape[0]
        N, k, split = lay.size, lay.n_inputs, lay.split
        par = self._parameters(P)
        out: dict[str, np.ndarray] = {}
        if "M" in which:
            diag = np.stack(np.broadcast_arrays(*(np.asarray(x, dtype=float) + np.zeros(S)
                                                  for x in _masses(par))), axis=1)
            M = np.zeros((S, N, N))
            M.reshape(S, -1)[:, ::N + 1] = diag
            out["M"] = M
        if "F" in which:
            out["F"] = np.stack([np.asarray(x, dtype=float) + np.zeros(S)
                                 for x in _loads(par)], axis=1)
        springs, dampers = _rates(par)
        rates = np.array([[np.asarray(r, dtype=float) + np.zeros(S) for r in rs]
                          for rs in (springs, dampers)])            # (2, elements, S)
        levers = np.stack([np.asarray(x, dtype=float) + np.zeros(S) for x in _levers(par)])
        factor = lay.sign[:, None] * levers[lay.i] * levers[lay.j]  # (members, S)
        c_sum, road_sum = self._sums
        for name, r, elem, f, sums, cols in (
                ("C", rates[0], lay.c_elem, factor[:split], c_sum, N),
                ("B", rates[1], lay.c_elem, factor[:split], c_sum, N),
                ("Kh", rates[0], lay.road_elem, factor[split:], road_sum, k),
                ("Bh", rates[1], lay.road_elem, factor[split:], road_sum, k)):
            if name in which:
                out[name] = np.asarray(sums @ (r[elem] * f)).T.reshape(S, N, cols)
        return out

    # -- public ---------------------------------------------------------------------
    def assemble(self, values: Mapping[str, Any] | None = None) -> BatchSystem:
        """M, B, C, Kh, Bh and F for every parameter set, by the formal assembly.

        Parameters
        ----------
        values : mapping of str to float or 1-D array_like, optional
            As :meth:`parameter_matrix`.

        Returns
        -------
        BatchSystem
        """
        P = self.parameter_matrix(values)
        mats = self._matrices(P, (*MATRIX_NAMES, "F"))
        return BatchSystem(**mats, dof=self.dof, inputs=self.inputs)

    def _frequencies(self, P: np.ndarray) -> np.ndarray:
        mats = self._matrices(P, ("M", "C"))
        d = 1.0 / np.sqrt(np.diagonal(mats["M"], axis1=1, axis2=2))
        A = mats["C"] * d[:, :, None] * d[:, None, :]
        w2 = np.clip(np.linalg.eigvalsh(A), 0.0, None)
        return np.sqrt(w2) / (2 * np.pi)

    def frequencies(self, values: Mapping[str, Any] | None = None, *,
                    workers: int | None = None) -> np.ndarray:
        """Undamped natural frequencies of every parameter set, Hz, ascending.

        Solves ``C v = w^2 M v`` (CONTRACT.md section 7) as the standard symmetric
        problem ``(D C D) u = w^2 u`` with ``D = M^(-1/2)`` (M is diagonal,
        paper eq. 10), by :func:`numpy.linalg.eigvalsh` over the batch.

        Parameters
        ----------
        values : mapping of str to float or 1-D array_like, optional
            As :meth:`parameter_matrix`.
        workers : int, optional
            Threads that share the batch in chunks of 1024 sets (numpy's
            LAPACK calls release the GIL); default the usable CPU count.

        Returns
        -------
        ndarray, shape (n_sets, n_dof), Hz
            ``w / 2 pi`` per set, ascending (round-off below 0 in ``w^2`` is
            clipped to 0).
        """
        P = self.parameter_matrix(values)
        if workers is None:
            workers = len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") \
                else (os.cpu_count() or 1)
        if int(workers) != workers or workers < 1:
            raise InputError(f"workers: must be an integer >= 1, got {workers!r}")
        N = P.shape[0]
        if workers == 1 or N <= _CHUNK:
            return self._frequencies(P)
        out = np.empty((N, self.n_dof))
        starts = range(0, N, _CHUNK)

        def work(start: int) -> None:
            out[start:start + _CHUNK] = self._frequencies(P[start:start + _CHUNK])

        with ThreadPoolExecutor(max_workers=int(workers)) as pool:
            for _ in pool.map(work, starts):
                pass
        return out


def topology(vehicle: Vehicle) -> Topology:
    """Compile a vehicle's topology for batches (see :class:`Topology`).

    Parameters
    ----------
    vehicle : Vehicle
        Its numbers are the defaults of every batch; its topology is fixed.

    Returns
    -------
    Topology
    """
    from scipy.sparse import csr_matrix

    lay = _layout(vehicle)
    par = parameters(vehicle, symbolic=True)
    names = tuple(str(s) for s in par.values)
    defaults = {str(s): float(v) for s, v in par.values.items()}
    N, k = lay.size, lay.n_inputs

    def sums(pos: np.ndarray, length: int):
        ones = np.ones(len(pos))
        return csr_matrix((ones, (pos, np.arange(len(pos)))), shape=(length, len(pos)))

    return Topology(dof=lay.dof, inputs=lay.inputs, n=lay.n, p=lay.p, m=lay.m, names=names,
                    defaults=defaults, roles={n: _role(n) for n in names}, _layout=lay,
                    _symbolic=par, _sums=(sums(lay.c_pos, N * N), sums(lay.road_pos, N * k)),
                    _columns={s: k for k, s in enumerate(par.values)})


def batch_assemble(vehicle: Vehicle, values: Mapping[str, Any] | None = None) -> BatchSystem:
    """M, B, C, Kh, Bh of one vehicle topology for many parameter sets.

    ``topology(vehicle).assemble(values)``; see :class:`Topology`.

    Parameters
    ----------
    vehicle : Vehicle
    values : mapping of str to float or 1-D array_like, optional
        CONTRACT.md section 6 names to values (one per set); omitted names keep
        the vehicle's value.

    Returns
    -------
    BatchSystem
    """
    return topology(vehicle).assemble(values)


def batch_frequencies(vehicle: Vehicle, values: Mapping[str, Any] | None = None, *,
                      workers: int | None = None) -> np.ndarray:
    """Undamped natural frequencies (Hz, ascending) of many parameter sets.

    ``topology(vehicle).frequencies(values, workers=workers)``; see
    :meth:`Topology.frequencies`.

    Returns
    -------
    ndarray, shape (n_sets, n_dof), Hz
    """
    return topology(vehicle).frequencies(values, workers=workers)
