"""Formal assembly of M, B, C by the paper's block pattern (eqs. 4-10).

The matrices are filled without writing or differentiating an energy: each
submatrix ``[c11] ... [c33]`` has a closed-form rule whose members are sums
over the wheels, the one-point added masses and the mounts of the multi-point
added masses, and the blocks are then arranged into C (paper eq. 4)::

        | [c11]  [c12]    0   |      n  added-mass DOF
    C = | [c21]  [c22]  [c23] |      p  body DOF (z, roll, pitch; plane: z, pitch)
        |   0    [c32]  [c33] |      m  wheel DOF (0 in the reduced model)

M is arranged the same way (eq. 10) and is block-diagonal; B "develops in the
manner shown for the matrix of elasticity C" (paper, section 2): the same
rules with the dampers in place of the springs.  The rules, with a body point
at (x, y) moving by w = z - y·roll + x·pitch (C-2):

``[c22]`` (paper eqs. 5, 6, 7), sums over wheels w at (x_w, y_w) with wheel
rate c_w, one-point masses i at (eX_i, eY_i) with spring cc_i, and mounts k of
multi-point masses at body point (X_k, Y_k) = (eX + dx_k, eY + dy_k)::

    zz  = Σ c_w        + Σ cc_i           + Σ cc_k
    zφ  = -Σ c_w y_w   - Σ cc_i eY_i      - Σ cc_k Y_k
    zθ  = Σ c_w x_w    + Σ cc_i eX_i      + Σ cc_k X_k
    φφ  = Σ c_w y_w²   + Σ cc_i eY_i²     + Σ cc_k Y_k²
    φθ  = -Σ c_w x_w y_w - Σ cc_i eX_i eY_i - Σ cc_k X_k Y_k
    θθ  = Σ c_w x_w²   + Σ cc_i eX_i²     + Σ cc_k X_k²

With the left and right wheels of axle j at y = ±b_j, the odd sums cancel and
the 4-wheel reduced model gives the paper's eq. (5): 2(c1 + c2), 2(c1 a1 -
c2 a2), 2(c1 b1² + c2 b2²), 2(c1 a1² + c2 a2²).

``[c11]`` (eq. 6) is block-diagonal over the added masses: ``cc_i`` for a
one-point mass; for a multi-point mass with mount offsets (dx_k, dy_k)::

    Σ cc_k [[1, -dy, dx], [-dy, dy², -dx dy], [dx, -dx dy, dx²]]

``[c12]`` (eq. 6): a one-point mass's row is ``[-cc_i, cc_i eY_i, -cc_i eX_i]``;
a multi-point mass's rows are ``-Σ cc_k [1, -dy_k, dx_k]ᵀ [1, -Y_k, X_k]``.
``[c21] = [c12]ᵀ``; ``[c13] = [c31]ᵀ = 0``.

``[c32]`` (eq. 9): the row of a wheel at (x_w, y_w) is
``[-c_w, c_w y_w, -c_w x_w]``; ``[c23] = [c32]ᵀ``.  ``[c33]`` (eq. 8) is
diagonal: ``c_w + c_g``.

Road inputs: with unsprung masses ``kh3 = diag(c_g)`` and ``bh3 = diag(k_g)``;
in the reduced model the column of a wheel in ``kh2`` is
``c_Σ [1, -y_w, x_w]`` and in ``bh2`` ``k_w [1, -y_w, x_w]``.

The plane model drops the roll row and column and has one wheel per axle at
y = 0.

Each element (a wheel's spring and damper, a tire, a one-point mass's
spring, a mount) places its members by these rules; every matrix is then the
sum of the members weighted by the element rates - the sums the paper's
members are made of.  Where a member goes, and which lever arms its factor
multiplies (the entries of the vectors [1, -y, x] above), depend only on the
vehicle's topology: the model, unsprung masses or not, the number of axles,
and the kind and mount count of each added mass.  That layout is worked out
once per topology and shared; a new vehicle only multiplies its own lever
arms and weights the members by its own rates.  A numeric vehicle keeps its
matrices (vehicles are immutable), so assembling it again copies them.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from ..model.system import LinearSystem
from ..model.vehicle import Vehicle
from .parameters import Parameters, parameters

__all__ = ["assemble"]


def assemble(vehicle: Vehicle, *, symbolic: bool = False) -> LinearSystem:
    """Fill M, B, C, Kh, Bh by the paper's block pattern.

    Parameters
    ----------
    vehicle : Vehicle
        A validated description.
    symbolic : bool, optional
        Entries as sympy expressions in the symbols of CONTRACT.md section 6
        (default False: float arrays).

    Returns
    -------
    LinearSystem
        ``M q'' + B q' + C q = Kh h + Bh h'`` with ``method="formal"``.

    Notes
    -----
    Paper eqs. (4)-(10); the rules are in this module's docstring.  Every
    element (a wheel's spring and damper, a tire, a one-point mass's spring,
    a mount) places its members by those rules; a matrix is then the sum of
    its elements' members weighted by their rates, the sums the paper's
    members are made of.  The places are worked out once per topology, the
    numeric matrices once per vehicle: a repeated assembly copies them.
    """
    if symbolic:
        layout = _layout(vehicle)
        par = parameters(vehicle, symbolic=True)
        M, B, C, Kh, Bh, F = (_to_sympy(a) for a in _fill(layout, par))
        values, definitions = dict(par.values), dict(par.definitions)
    else:
        kept = vehicle.__dict__.get(_CACHE)
        if kept is None:  # a Vehicle is immutable: its matrices are filled once
            layout = _layout(vehicle)
            kept = vehicle.__dict__[_CACHE] = layout, _fill(layout, parameters(vehicle))
        layout, matrices = kept
        M, B, C, Kh, Bh, F = (a.copy() for a in matrices)
        values, definitions = {}, {}
    # the names and block sizes follow from the topology, as the layout does (CONTRACT.md section 4)
    return LinearSystem(M=M, B=B, C=C, Kh=Kh, Bh=Bh, dof=layout.dof, inputs=layout.inputs,
                        n=layout.n, p=layout.p, m=layout.m, method="formal", values=values,
                        vehicle=vehicle, F=F, definitions=definitions)


_CACHE = "_formal_matrices"


def _topology(vehicle: Vehicle) -> tuple:
    """All of the description a layout depends on: every field but the numbers.

    ``(spatial, unsprung, axle count, ((kind, mount count) of each added
    mass, in order))``, the arguments of :class:`_Layout`, which is given
    nothing else.  The block sizes n, p, m, the DOF and input names (CONTRACT.md
    section 4: by position, kind and side) and every member's place follow
    from it.
    """
    return (vehicle.spatial, vehicle.unsprung, len(vehicle.axles),
            tuple((am.kind, len(am.mounts)) for am in vehicle.added_masses))


_LAYOUTS: dict[tuple, _Layout] = {}   # by topology; started over past _MAX_LAYOUTS
_MAX_LAYOUTS = 256


def _layout(vehicle: Vehicle) -> _Layout:
    """The layout of the vehicle's topology, shared by every vehicle that has it."""
    topology = _topology(vehicle)
    layout = _LAYOUTS.get(topology)
    if layout is None:
        layout = _Layout(*topology)
        layout.dof, layout.inputs = vehicle.dof, vehicle.inputs  # the topology's (CONTRACT.md §4)
        if len(_LAYOUTS) >= _MAX_LAYOUTS:
            _LAYOUTS.clear()
        _LAYOUTS[topology] = layout
    return layout


class _Layout:
    """Where each element's members go, and which lever arms their factors multiply.

    Built from the topology (:func:`_topology`) alone, never from a number, so
    vehicles of one topology share it.  A member is (element, flat position,
    sign, lever i, lever j) and its factor is ``sign * levers[i] *
    levers[j]``, with ``levers`` the vehicle's :func:`_levers`:
    ``levers[0] = 1``, then the entries after the 1 of each body-point vector
    [1, -y, x] (plane: [1, x]) of the rules.  In the rules below a vector
    ``G`` holds those lever numbers (its z column is lever 0), so
    ``place(..., G, sign=-1)`` places ``-G``.  Elements are numbered as in
    :func:`_rates`.
    """

    def __init__(self, spatial: bool, unsprung: bool, n_axles: int,
                 added: tuple[tuple[str, int], ...]):
        self.p = p = 3 if spatial else 2
        self.n = n = sum(1 if kind == "one_point" else p for kind, _ in added)
        W = n_axles * (2 if spatial else 1)                         # wheels
        self.m = m = W if unsprung else 0
        self.size = n + p + m
        self.n_inputs = W
        body = n + np.arange(p)
        self._c: list[tuple] = []        # (element, position in C, sign, lever i, lever j)
        self._road: list[tuple] = []     # (element, position in Kh, sign, lever i, lever j)
        self.count = 0                   # elements
        self.levers = 1                  # levers[0] is the 1
        self.dof: tuple[str, ...] = ()   # names, set by _layout from a vehicle of the topology
        self.inputs: tuple[str, ...] = ()

        def elements(count: int) -> np.ndarray:
            first = self.count
            self.count += count
            return np.arange(first, self.count)

        def rows(count: int) -> np.ndarray:
            """Lever numbers of `count` body-point vectors [1, -y, x]: (count, p)."""
            first = self.levers
            self.levers += count * (p - 1)
            G = np.zeros((count, p), dtype=int)                     # z: levers[0] = 1
            G[:, 1:] = np.arange(first, self.levers).reshape(count, p - 1)
            return G

        # wheels, axle by axle, left (y = +b) then right (y = -b)
        e = elements(W)
        G = rows(W)                                                 # [1, -y_w, x_w]
        self.c22(e, G, body)
        if unsprung:
            r = n + p + np.arange(W)
            self.place(e, r, body, G, sign=-1)                      # [c32] (eq. 9)
            self.place(e, r, body, G, sign=-1, mirror=True)         # [c23] = [c32]^T
            self.diag(e, r)                                         # [c33]: c_w ...
            t = elements(W)
            self.diag(t, r)                                         # ... + c_g (eq. 8)
            self._road.append(_member(t, r * W + np.arange(W), 1, 0, 0))      # kh3
        else:                                                       # kh2: c_S [1, -y, x]
            pos = body[None, :] * W + np.arange(W)[:, None]
            self._road.append(_member(e[:, None], pos, 1, 0, G))
        # added masses in order: a one-point mass has one row, a multi-point p
        first_row, at = [], 0
        for kind, _ in added:
            first_row.append(at)
            at += 1 if kind == "one_point" else p
        one = [k for k, (kind, _) in zip(first_row, added, strict=True) if kind == "one_point"]
        if one:
            r = np.array(one)
            e = elements(len(one))
            G = rows(len(one))                                      # [1, -eY_i, eX_i]
            self.diag(e, r)                                         # [c11] = cc_i (eq. 6)
            self.place(e, r, body, G, sign=-1)                      # [c12] -cc [1, -eY, eX]
            self.place(e, r, body, G, sign=-1, mirror=True)         # [c21] = [c12]^T
            self.c22(e, G, body)
        mounts = [k for k, (kind, count) in zip(first_row, added, strict=True)
                  if kind == "multi_point" for _ in range(count)]
        if mounts:
            K = len(mounts)
            e = elements(K)
            g = rows(K)                                             # own point [1, -dy, dx]
            G = rows(K)                                             # body point [1, -Y, X]
            own = np.array(mounts)[:, None] + np.arange(p)[None, :]
            at_body = np.broadcast_to(body, (K, p))
            self.outer(e, own, own, g, g)                           # [c11] of the mount
            self.outer(e, own, at_body, g, G, sign=-1)              # [c12]
            self.outer(e, at_body, own, G, g, sign=-1)              # [c21]
            self.c22(e, G, body)
        c, road = _join(self._c), _join(self._road)
        del self._c, self._road
        self.c_elem, self.c_pos = c[:2]
        self.road_elem, self.road_pos = road[:2]
        # the factors' sign, lever i, lever j: C's members, then Kh's
        self.sign, self.i, self.j = (np.concatenate(q) for q in zip(c[2:], road[2:], strict=True))
        self.split = len(self.c_pos)
        # numeric: each member's place in the (element, position) arrays
        self.c_flat = self.c_elem * self.size**2 + self.c_pos
        self.road_flat = self.road_elem * (self.size * W) + self.road_pos

    # -- the submatrix rules, for a group of elements at once ---------------------
    def c22(self, e: np.ndarray, G: np.ndarray, body: np.ndarray) -> None:
        """[c22] members of springs at body points G = [1, -y, x] (eqs. 5-7).

        zz 1, z-roll -y, z-pitch x, roll-roll y², roll-pitch -x y, pitch-pitch x².
        """
        rows = np.broadcast_to(body, G.shape)
        self.outer(e, rows, rows, G, G)

    def outer(self, e, rows, cols, a, b, sign: int = 1) -> None:
        """Members ``sign * a_i b_j`` at (rows_i, cols_j), per element."""
        pos = rows[:, :, None] * self.size + cols[:, None, :]
        self._c.append(_member(e[:, None, None], pos, sign, a[:, :, None], b[:, None, :]))

    def place(self, e, rows, cols, G, *, sign: int, mirror: bool = False) -> None:
        """Members ``sign * G[i, j]`` at (rows_i, cols_j); with `mirror` at (cols_j, rows_i)."""
        r, c = np.asarray(rows)[:, None], np.asarray(cols)[None, :]
        pos = c * self.size + r if mirror else r * self.size + c
        self._c.append(_member(e[:, None], pos, sign, 0, G))

    def diag(self, e, rows) -> None:
        """Members 1 on the diagonal at `rows`."""
        self._c.append(_member(e, np.asarray(rows) * (self.size + 1), 1, 0, 0))


def _member(e, pos, sign: int, i, j) -> tuple[np.ndarray, ...]:
    """Flat (element, position, sign, lever i, lever j) arrays, broadcast together."""
    return tuple(np.ravel(a) for a in np.broadcast_arrays(e, pos, sign, i, j))


def _join(parts: list[tuple]) -> tuple[np.ndarray, ...]:
    if not parts:
        return tuple(np.zeros(0, int) for _ in range(5))
    return tuple(np.concatenate([q[k] for q in parts]) for k in range(5))


# -- a vehicle's numbers, in the layout's order ----------------------------------------
def _rates(par: Parameters) -> tuple[list[Any], list[Any]]:
    """Springs (N/m) and dampers (N s/m) of the elements, numbered as in the layout.

    The wheels (their springs and dampers), then with unsprung masses the
    tires, then the one-point masses' springs, then the mounts.
    """
    per_axle = 2 if par.spatial else 1
    wheels = [a for a in par.axles for _ in range(per_axle)]
    one = [am for am in par.added if am.kind == "one_point"]
    mounts = [mt for am in par.added if am.kind == "multi_point" for mt in am.mounts]
    springs = [a.c for a in wheels]
    dampers = [a.k for a in wheels]
    if par.unsprung:
        springs += [a.cg for a in wheels]
        dampers += [a.kg for a in wheels]
    springs += [am.cc for am in one] + [mt.cc for mt in mounts]
    dampers += [am.bc for am in one] + [mt.bc for mt in mounts]
    return springs, dampers


def _levers(par: Parameters) -> list[Any]:
    """``levers[0] = 1``, then -y, x (plane: x) of every body point, in the layout's order.

    The wheels (left y = +b, right y = -b), the one-point masses (eX, eY),
    the mounts at their own points (dx, dy), the mounts at the body points
    (X, Y) = (eX + dx, eY + dy).
    """
    spatial = par.spatial
    levers: list[Any] = [1]

    def point(y, x) -> None:
        if spatial:
            levers.extend((-y, x))
        else:
            levers.append(x)

    for a in par.axles:
        if spatial:
            point(a.b, a.x)
            point(-a.b, a.x)
        else:
            point(0, a.x)
    for am in par.added:
        if am.kind == "one_point":
            point(am.eY, am.eX)
    mounts = [(am, mt) for am in par.added if am.kind == "multi_point" for mt in am.mounts]
    for _, mt in mounts:
        point(mt.dy, mt.dx)
    for am, mt in mounts:
        point(am.eY + mt.dy if spatial else 0, am.eX + mt.dx)
    return levers


def _masses(par: Parameters) -> list[Any]:
    """Diagonal of M: [m11], [m22], [m33] (eq. 10)."""
    def body(z, roll, pitch):
        return [z, roll, pitch] if par.spatial else [z, pitch]

    diag: list[Any] = []
    for am in par.added:
        diag += [am.m] if am.kind == "one_point" else body(am.m, am.Ixa, am.Iya)
    diag += body(par.M, par.Ix, par.Iy)
    if par.unsprung:
        per_axle = 2 if par.spatial else 1
        diag += [a.mu for a in par.axles for _ in range(per_axle)]
    return diag


def _fill(layout: _Layout, par: Parameters) -> tuple[np.ndarray, ...]:
    """M, B, C, Kh, Bh and F of a vehicle from its topology's layout and its numbers `par`.

    Each member the layout places is one triple (element, flat position,
    factor); ``rates[0, e]`` is element e's spring (N/m) and ``rates[1, e]``
    its damper (N s/m).  Then ``C[pos] = Σ rates[0, e] factor`` and
    ``B[pos] = Σ rates[1, e] factor`` over the triples at ``pos``: B is formed
    in the manner of C.  M is diagonal, :func:`_masses` (eq. 10).
    """
    N, k, count, split = layout.size, layout.n_inputs, layout.count, layout.split
    dtype = object if par.symbolic else float
    springs, dampers = _rates(par)
    rates = np.array(springs + dampers, dtype=dtype).reshape(2, count)
    M = np.zeros((N, N), dtype=dtype)
    M.reshape(-1)[::N + 1] = _masses(par)
    if par.symbolic:
        factor = _factor_terms(_levers(par), layout)
        C, B = _sums(rates, (layout.c_elem, layout.c_pos, factor[:split]), N * N)
        Kh, Bh = _sums(rates, (layout.road_elem, layout.road_pos, factor[split:]), N * k)
    else:
        levers = np.array(_levers(par), dtype=float)
        factor = layout.sign * levers[layout.i] * levers[layout.j]
        # each entry is the sum of its members, rate x factor (O(members) memory)
        c_f, road_f = factor[:split], factor[split:]
        C, B = (np.bincount(layout.c_pos, r[layout.c_elem] * c_f, minlength=N * N)
                for r in rates)
        Kh, Bh = (np.bincount(layout.road_pos, r[layout.road_elem] * road_f, minlength=N * k)
                  for r in rates)
    F = np.array(_loads(par), dtype=dtype)
    return M, B.reshape(N, N), C.reshape(N, N), Kh.reshape(N, k), Bh.reshape(N, k), F


def _loads(par: Parameters) -> list[Any]:
    """The load vector F of the weights, block by block: ``[f1; f2; f3]``.

    Gravity g acts at every mass's CG: ``f1`` is ``-g m_i`` in the z row of
    each added mass (0 in its roll and pitch rows: its CG is its point of
    reference), ``f2 = [-g M, 0, 0]`` (plane ``[-g M, 0]``: the body CG is the
    origin, so its weight has no moment), ``f3 = -g mu_j`` per wheel.  In the
    reduced model there is no f3: the wheels' weight is not in the model.
    """
    g = par.g
    rows: list[Any] = []
    for am in par.added:
        rows += [-g * am.m] if am.kind == "one_point" else [-g * am.m] + [0] * (
            2 if par.spatial else 1)
    rows += [-g * par.M] + [0] * (2 if par.spatial else 1)
    if par.unsprung:
        per_axle = 2 if par.spatial else 1
        rows += [-g * a.mu for a in par.axles for _ in range(per_axle)]
    return rows


def _factor_terms(levers: list, layout: _Layout) -> list[list[tuple]]:
    """Symbolic: each member's factor ``±lever_i lever_j`` as the factors of its monomials.

    A mount's levers are sums (``eX + dx``), so the product is multiplied out
    term by term, once for each (sign, i, j) that occurs: ``[(±1, a, b) for a
    in lever_i's terms for b in lever_j's terms]``.
    """
    import sympy

    parts = [lv.args if isinstance(lv, sympy.Add) else (lv,) for lv in levers]
    sign = {1: sympy.S.One, -1: sympy.S.NegativeOne}
    done: dict = {}
    out = []
    keys = zip(layout.sign.tolist(), layout.i.tolist(), layout.j.tolist(), strict=True)
    for key in keys:
        terms = done.get(key)
        if terms is None:
            s, i, j = key
            terms = done[key] = [(sign[s], a, b) for a in parts[i] for b in parts[j]]
        out.append(terms)
    return out


def _sums(rates: np.ndarray, triples, length: int) -> tuple[np.ndarray, np.ndarray]:
    """Symbolic: the sum of rate x factor at each position, nonzero members only.

    Every rate is a single symbol and every factor a list of monomials
    (:func:`_factor_terms`), so the products are monomials and their ``Add``
    is the expanded sum in sympy's canonical form (like terms collected).
    """
    import sympy

    elem, pos, factor = triples
    out = []
    for r in rates:
        terms: dict[int, list] = {}
        for e, q, f in zip(elem, pos, factor, strict=True):
            if r[e] != 0:
                terms.setdefault(int(q), []).extend(sympy.Mul(r[e], *t) for t in f)
        flat = np.zeros(length, dtype=object)
        for q, items in terms.items():
            flat[q] = sympy.Add(*items)
        out.append(flat)
    return out[0], out[1]


def _to_sympy(a: np.ndarray):
    import sympy

    if a.ndim == 1:
        return sympy.ImmutableMatrix(len(a), 1, [sympy.S(x) for x in a])
    rows, cols = a.shape
    return sympy.ImmutableMatrix(rows, cols, list(a.ravel()))
