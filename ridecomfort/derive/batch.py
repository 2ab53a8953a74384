"""Vectorised assembly and natural frequencies over many parameter sets of one topology.

A design study varies the numbers of one vehicle (springs, masses,
positions) while its topology (axles, model, added masses and their mounts)
stays fixed.  :class:`Topology` compiles that topology once; its
:meth:`~Topology.assemble` fills M, B, C, Kh, Bh for ``n_sets`` parameter
sets at once by the paper's block rules (eqs. 4-10), written over a leading
batch axis, and :meth:`~Topology.frequencies` gives the undamped natural
frequencies from ``C v = w^2 M v`` for every set.

The rules are those of :mod:`ridecomfort.derive.assembly`, with a body point at
(x, y) entering through its row ``G(x, y) = [1, -y, x]`` (plane: ``[1, x]``),
the gradient of ``w = z - y*roll + x*pitch`` (C-2).  Over the wheels w,
the one-point masses i and the mounts k of the multi-point masses, with
spring (or damper) rate c at body point (x, y)::

    [c22] = sum c G(x, y)^T G(x, y)          (paper eqs. 5-7: zz = sum c,
                                              z-roll = -sum c y, ... pitch-pitch = sum c x^2)
    [c11] = cc_i (one-point);  sum_k cc_k g_k^T g_k,  g_k = [1, -dy_k, dx_k]   (eq. 6)
    [c12] = -cc_i G(eX_i, eY_i);  -sum_k cc_k g_k^T G(eX + dx_k, eY + dy_k)    (eq. 6)
    [c32] = -c_w G(x_w, y_w) per wheel row;  [c33] = diag(c_w + c_g)           (eqs. 8, 9)

``[c21] = [c12]^T``, ``[c23] = [c32]^T``; B likewise with the dampers; M is
diagonal (eq. 10).  Road inputs: ``kh3 = diag(c_g)``, ``bh3 = diag(k_g)``
with unsprung masses; in the reduced model the column of a wheel in
``kh2`` is ``c_Sigma G(x_w, y_w)^T`` and in ``bh2`` ``k_w G(x_w, y_w)^T``.

Parameters are named by the symbols of CONTRACT.md section 6 (``"c1"``, ``"M"``,
``"cc2_3"``, ``"eX1"``, ...), with their meaning there: ``c{j}`` is the
wheel-rate spring (lever ratio applied; c_Sigma of eq. 1 in the reduced
model), ``a{j}`` the axle's distance from the CG (its sign is the
topology's).  A damper that is 0 in the vehicle is no parameter.  This
module shares nothing with :mod:`ridecomfort.derive.energy`; it is tested against
:func:`ridecomfort.derive.assembly.assemble` and :func:`scipy.linalg.eigh`.
"""

from __future__ import annotations

import os
from collections.abc import Mapping
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass
from typing import Any

import numpy as np

from ..exceptions import InputError
from ..model.vehicle import Vehicle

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

#: Parameter sets per work item of :meth:`Topology.frequencies`.
_CHUNK = 1024


@dataclass(frozen=True, eq=False)
class BatchSystem:
    """``M q'' + B q' + C q = Kh h + Bh h'`` for each of ``n_sets`` parameter sets.

    Attributes
    ----------
    M : ndarray, shape (n_sets, n_dof, n_dof), kg and kg m²
    B : ndarray, shape (n_sets, n_dof, n_dof), N s/m, N m s/rad
    C : ndarray, shape (n_sets, n_dof, n_dof), N/m, N m/rad
    Kh : ndarray, shape (n_sets, n_dof, n_inputs), N/m
    Bh : ndarray, shape (n_sets, n_dof, n_inputs), N s/m
    dof, inputs : tuple of str
        CONTRACT.md section 4 order.
    """

    M: np.ndarray
    B: np.ndarray
    C: np.ndarray
    Kh: np.ndarray
    Bh: np.ndarray
    dof: tuple[str, ...]
    inputs: tuple[str, ...]

    @property
    def n_sets(self) -> int:
        """Number of parameter sets."""
        return self.M.shape[0]


class _Columns:
    """Column indices into the parameter matrix of a batch, with signs."""

    def __init__(self, names: list[str]):
        self.names = names
        self.index: dict[str, int] = {}
        self.roles: dict[str, str] = {}

    def ref(self, expr: Any, role: str) -> tuple[int, float]:
        """(column, sign) of a parameter; column -1 is the constant 0."""
        if expr is None or expr == 0:
            return -1, 0.0
        sign = 1.0
        if not expr.is_Symbol:
            expr, sign = -expr, -1.0
            if not expr.is_Symbol:
                raise AssertionError(f"batch: unexpected parameter form {-expr}")
        name = str(expr)
        if name not in self.index:
            self.index[name] = len(self.names)
            self.names.append(name)
            self.roles[name] = role
        return self.index[name], sign


@dataclass(frozen=True)
class _Field:
    """One quantity per element (wheel, mass, mount): a signed sum of parameter columns.

    ``col`` and ``sign`` have shape (n_terms, n_elements); most quantities
    are one parameter (one term), a mount's body position two (``eX + dx``).
    """

    col: np.ndarray
    sign: np.ndarray

    def of(self, P: np.ndarray) -> np.ndarray:
        """Values, shape (n_sets, n_elements)."""
        return (P[:, self.col] * self.sign).sum(axis=1)


def _field(cols: _Columns, exprs: list, role: str, *, signs: list | None = None) -> _Field:
    refs = [cols.ref(e, role) for e in exprs]
    sign = [s for _, s in refs] if signs is None else [s * t for (_, s), t in
                                                         zip(refs, signs, strict=True)]
    return _Field(np.array([[c for c, _ in refs]], dtype=np.intp).reshape(1, len(refs)),
                  np.array([sign], dtype=float).reshape(1, len(refs)))


def _sum(a: _Field, b: _Field) -> _Field:
    return _Field(np.concatenate([a.col, b.col]), np.concatenate([a.sign, b.sign]))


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
    spatial: bool
    unsprung: bool
    _fields: dict
    _multi: tuple  # per multi-point mass: (first row, slice of its mounts)
    _one_rows: np.ndarray
    _mass_diag: _Field

    @property
    def n_dof(self) -> int:
        return self.n + self.p + self.m

    # -- the parameter matrix ------------------------------------------------------
    def parameter_matrix(self, values: Mapping[str, Any] | None = None) -> np.ndarray:
        """Validated parameter sets as a matrix, shape (n_sets, len(names) + 1).

        Parameters
        ----------
        values : mapping of str to float or 1-D array_like, optional
            Values per parameter name; scalars apply to every set, arrays
            (all of one length n_sets) give one value per set; omitted names
            keep the vehicle's value.  With only scalars (or none) n_sets = 1.

        Returns
        -------
        ndarray
            Columns in the order of :attr:`names`, then a column of zeros
            (the constant 0 of absent dampers).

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
        P = np.empty((n_sets, len(self.names) + 1))
        for k, name in enumerate(self.names):
            P[:, k] = arrays.get(name, self.defaults[name])
        P[:, -1] = 0.0
        return P

    # -- the block rules ------------------------------------------------------------
    def _rows(self, x: np.ndarray, y: np.ndarray | None) -> np.ndarray:
        """``G(x, y) = [1, -y, x]`` (plane ``[1, x]``), shape (n_sets, n_points, p)."""
        cols = [np.ones_like(x), -y, x] if self.spatial else [np.ones_like(x), x]
        return np.stack(cols, axis=-1)

    def _points(self, P: np.ndarray) -> dict:
        f = {k: fld.of(P) for k, fld in self._fields.items()}
        wy = f["wheel_y"] if self.spatial else None
        out = {"wheel_G": self._rows(f["wheel_x"], wy), **f}
        oy = f["one_y"] if self.spatial else None
        out["one_G"] = self._rows(f["one_x"], oy)
        my = f["mount_Y"] if self.spatial else None
        out["mount_G"] = self._rows(f["mount_X"], my)
        dy = f["mount_dy"] if self.spatial else None
        out["mount_g"] = self._rows(f["mount_dx"], dy)
        return out

    def _arrange(self, pts: dict, kind: str) -> np.ndarray:
        """C (kind "spring") or B (kind "damper") for every set (paper eq. 4)."""
        n, p, m = self.n, self.p, self.m
        N = pts["wheel_x"].shape[0]
        out = np.zeros((N, n + p + m, n + p + m))
        cw, cc, ck = pts[f"wheel_{kind}"], pts[f"one_{kind}"], pts[f"mount_{kind}"]
        body = slice(n, n + p)
        # [c22]: the sums of eqs. (5)-(7) over wheels, one-point masses and mounts
        rates = np.concatenate([cw, cc, ck], axis=1)
        G = np.concatenate([pts["wheel_G"], pts["one_G"], pts["mount_G"]], axis=1)
        out[:, body, body] = np.einsum("ne,nei,nej->nij", rates, G, G)
        # [c11], [c12] of the one-point masses
        rows = self._one_rows
        if rows.size:
            out[:, rows, rows] = cc
            c12 = -cc[:, :, None] * pts["one_G"]
            out[:, rows, body] = c12
            out[:, body, rows] = np.swapaxes(c12, 1, 2)
        # [c11], [c12] of the multi-point masses, summed over their mounts
        if self._multi:
            g, Gm = pts["mount_g"], pts["mount_G"]
            own = np.einsum("nk,nki,nkj->nkij", ck, g, g)
            cross = -np.einsum("nk,nki,nkj->nkij", ck, g, Gm)
            for row, mounts in self._multi:
                blk = slice(row, row + p)
                out[:, blk, blk] = own[:, mounts].sum(axis=1)
                c12 = cross[:, mounts].sum(axis=1)
                out[:, blk, body] = c12
                out[:, body, blk] = np.swapaxes(c12, 1, 2)
        # [c32], [c33] (eqs. 8, 9)
        if m:
            wheels = np.arange(n + p, n + p + m)
            c32 = -cw[:, :, None] * pts["wheel_G"]
            out[:, n + p:, body] = c32
            out[:, body, n + p:] = np.swapaxes(c32, 1, 2)
            out[:, wheels, wheels] = cw + pts[f"tire_{kind}"]
        return out

    def _road(self, pts: dict, kind: str) -> np.ndarray:
        n, p, m = self.n, self.p, self.m
        N = pts["wheel_x"].shape[0]
        k = len(self.inputs)
        out = np.zeros((N, n + p + m, k))
        if m:
            out[:, n + p + np.arange(m), np.arange(k)] = pts[f"tire_{kind}"]
        else:
            out[:, n:n + p, :] = np.swapaxes(pts[f"wheel_{kind}"][:, :, None] * pts["wheel_G"],
                                             1, 2)
        return out

    def _inertia(self, P: np.ndarray) -> np.ndarray:
        """Diagonal of M (eq. 10), shape (n_sets, n_dof)."""
        return self._mass_diag.of(P)

    # -- public ---------------------------------------------------------------------
    def assemble(self, values: Mapping[str, Any] | None = None) -> BatchSystem:
        """M, B, C, Kh, Bh for every parameter set, by the block rules.

        Parameters
        ----------
        values : mapping of str to float or 1-D array_like, optional
            As :meth:`parameter_matrix`.

        Returns
        -------
        BatchSystem
        """
        P = self.parameter_matrix(values)
        pts = self._points(P)
        diag = self._inertia(P)
        M = np.zeros((P.shape[0], self.n_dof, self.n_dof))
        idx = np.arange(self.n_dof)
        M[:, idx, idx] = diag
        return BatchSystem(M=M, B=self._arrange(pts, "damper"), C=self._arrange(pts, "spring"),
                           Kh=self._road(pts, "spring"), Bh=self._road(pts, "damper"),
                           dof=self.dof, inputs=self.inputs)

    def _frequencies(self, P: np.ndarray) -> np.ndarray:
        C = self._arrange(self._points(P), "spring")
        d = 1.0 / np.sqrt(self._inertia(P))
        A = C * d[:, :, None] * d[:, None, :]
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
    from .parameters import parameters

    par = parameters(vehicle, symbolic=True)
    spatial, unsprung = par.spatial, par.unsprung
    cols = _Columns([])
    per_axle = 2 if spatial else 1
    wheels = [(a, side) for a in par.axles for side in ((1, -1) if spatial else (1,))]
    fields = {
        "wheel_x": _field(cols, [a.x for a, _ in wheels], "distance"),
        "wheel_spring": _field(cols, [a.c for a, _ in wheels], "spring"),
        "wheel_damper": _field(cols, [a.k for a, _ in wheels], "damper"),
    }
    if spatial:
        fields["wheel_y"] = _field(cols, [a.b for a, _ in wheels], "length",
                                   signs=[side for _, side in wheels])
    if unsprung:
        fields["tire_spring"] = _field(cols, [a.cg for a, _ in wheels], "spring")
        fields["tire_damper"] = _field(cols, [a.kg for a, _ in wheels], "damper")
    one = [am for am in par.added if am.kind == "one_point"]
    fields["one_x"] = _field(cols, [am.eX for am in one], "position")
    fields["one_y"] = _field(cols, [am.eY for am in one], "position")
    fields["one_spring"] = _field(cols, [am.cc for am in one], "spring")
    fields["one_damper"] = _field(cols, [am.bc for am in one], "damper")

    # rows of the added masses, the multi-point masses' mounts, the diagonal of M
    diag: list = []
    one_rows, multi = [], []
    mount_of: list = []
    row = 0
    for am in par.added:
        if am.kind == "one_point":
            one_rows.append(row)
            diag.append((am.m, "inertia"))
            row += 1
            continue
        first = len(mount_of)
        mount_of += [(am, mt) for mt in am.mounts]
        multi.append((row, slice(first, len(mount_of))))
        diag += [(am.m, "inertia")] + ([(am.Ixa, "inertia")] if spatial else []) \
            + [(am.Iya, "inertia")]
        row += 3 if spatial else 2
    # mount positions on the body are sums of two parameters: X = eX + dx
    fields.update(_mount_fields(cols, mount_of, spatial))
    diag += [(par.M, "inertia")] + ([(par.Ix, "inertia")] if spatial else []) \
        + [(par.Iy, "inertia")]
    if unsprung:
        diag += [(a.mu, "inertia") for a in par.axles for _ in range(per_axle)]
    mass_diag = _Field(np.array([[cols.ref(e, role)[0] for e, role in diag]], dtype=np.intp),
                       np.ones((1, len(diag))))
    names = tuple(cols.names)
    by_name = {str(s): float(v) for s, v in par.values.items()}
    return Topology(dof=vehicle.dof, inputs=vehicle.inputs, n=vehicle.n, p=vehicle.p,
                    m=vehicle.m, names=names, defaults={k: by_name[k] for k in names},
                    roles=dict(cols.roles), spatial=spatial, unsprung=unsprung,
                    _fields=fields, _multi=tuple(multi),
                    _one_rows=np.array(one_rows, dtype=np.intp), _mass_diag=mass_diag)


def _mount_fields(cols: _Columns, mounts: list, spatial: bool) -> dict:
    out = {
        "mount_dx": _field(cols, [mt.dx for _, mt in mounts], "position"),
        "mount_spring": _field(cols, [mt.cc for _, mt in mounts], "spring"),
        "mount_damper": _field(cols, [mt.bc for _, mt in mounts], "damper"),
    }
    out["mount_X"] = _sum(_field(cols, [am.eX for am, _ in mounts], "position"),
                          out["mount_dx"])
    if spatial:
        out["mount_dy"] = _field(cols, [mt.dy for _, mt in mounts], "position")
        out["mount_Y"] = _sum(_field(cols, [am.eY for am, _ in mounts], "position"),
                              out["mount_dy"])
    return out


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
