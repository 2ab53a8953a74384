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

    ``(spatial, unsprung, ((kind, has a bar) of each axle), ((kind, mount count,
    carrier) of each added mass, in order))``, the arguments of
    :class:`_Layout`, which is given nothing else.  The block sizes n, p, m,
    the DOF and input names (CONTRACT.md section 4: by position, kind and side)
    and every member's place follow from it.
    """
    spatial = vehicle.spatial
    return (spatial, vehicle.unsprung,
            tuple((a.kind, spatial and a.anti_roll != 0) for a in vehicle.axles),
            tuple((am.kind, len(am.mounts), c)
                  for am, c in zip(vehicle.added_masses, vehicle.carriers, strict=True)))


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
    ``levers[0] = 1``, then the lever arms of the rules in the order the
    layout asks for them.  A point vector ``G`` holds lever numbers: its z
    column is lever 0, so ``place(..., G, sign=-1)`` places ``-G``.  The
    elements are numbered as :func:`_rates` lists them, the levers as
    :func:`_levers` does: the groups, in order,

    1. the wheel springs of the independent axles (body points [1, -y, x]);
    2. the springs of the solid axles, two each (body points, beam points [1, -y]);
    3. with unsprung masses the tires: of the independent wheels, then the
       solid axles' two each (beam points [1, -y]);
    4. the anti-roll bars (spatial model; the twist vector of the rules);
    5. the one-point added masses' springs (points of their carriers);
    6. the mounts of the multi-point masses (own points, then carrier points).
    """

    def __init__(self, spatial: bool, unsprung: bool, axles: tuple[tuple[str, bool], ...],
                 added: tuple[tuple[str, int, int | None], ...]):
        self.p = p = 3 if spatial else 2
        widths = [1 if kind == "one_point" else p for kind, _, _ in added]
        first = np.concatenate([[0], np.cumsum(widths)]).astype(int)
        self.n = n = int(first[-1])
        sides = 2 if spatial else 1
        W = len(axles) * sides                                      # wheels (road inputs)
        body = n + np.arange(p)
        # the wheel block: a row per wheel of an independent axle, (z, roll) per solid one
        wheel_rows: list[np.ndarray] = []
        at = n + p
        for kind, _ in axles:
            size = 2 if kind == "solid" else sides
            wheel_rows.append(at + np.arange(size) if unsprung else np.zeros(0, int))
            at += size if unsprung else 0
        self.m = m = at - n - p
        self.size = N = n + p + m
        self.n_inputs = W
        self._c: list[tuple] = []        # (element, position in C, sign, lever i, lever j)
        self._road: list[tuple] = []     # (element, position in Kh, sign, lever i, lever j)
        self.count = 0                   # elements
        self.levers = 1                  # levers[0] is the 1
        self.dof: tuple[str, ...] = ()   # names, set by _layout from a vehicle of the topology
        self.inputs: tuple[str, ...] = ()

        def elements(count: int) -> np.ndarray:
            start = self.count
            self.count += count
            return np.arange(start, self.count)

        def rows(count: int, width: int) -> np.ndarray:
            """Lever numbers of `count` point vectors [1, -y, x][:width]: (count, width)."""
            start = self.levers
            self.levers += count * (width - 1)
            G = np.zeros((count, width), dtype=int)                 # z: levers[0] = 1
            G[:, 1:] = np.arange(start, self.levers).reshape(count, width - 1)
            return G

        def carrier(c: int | None) -> np.ndarray:
            """The rows of an added mass's carrier: the body, or another added mass."""
            return body if c is None else first[c] + np.arange(widths[c])

        inputs = np.arange(W).reshape(len(axles), sides)            # each axle's input columns
        independent = [j for j, (kind, _) in enumerate(axles) if kind != "solid"]
        solid = [j for j, (kind, _) in enumerate(axles) if kind == "solid"]
        # 1. the independent wheels' springs, axle by axle, left (y = +b) then right
        cols = inputs[independent].ravel()
        e = elements(len(cols))
        G = rows(len(cols), p)                                      # [1, -y_w, x_w]
        self.c22(e, G, body)
        if unsprung:
            r = np.concatenate([wheel_rows[j] for j in independent]).astype(int) \
                if independent else np.zeros(0, int)
            self.place(e, r, body, G, sign=-1)                      # [c32] (eq. 9)
            self.place(e, r, body, G, sign=-1, mirror=True)         # [c23] = [c32]^T
            self.diag(e, r)                                         # [c33]: c_w ...
        else:                                                       # kh2: c_S [1, -y, x]
            self.road(e[:, None], np.broadcast_to(body, G.shape), cols[:, None], G, 0)
        # 2. the solid axles' springs at y = ±s: body points and beam points [1, -y]
        for j in solid:
            e2 = elements(2)
            Gs, gs = rows(2, p), rows(2, 2)
            own = np.broadcast_to(wheel_rows[j], (2, 2))
            at_body = np.broadcast_to(body, (2, p))
            self.c22(e2, Gs, body)                                  # [c22]
            self.outer(e2, own, own, gs, gs)                        # [c33] of the beam
            self.outer(e2, own, at_body, gs, Gs, sign=-1)           # [c32]
            self.outer(e2, at_body, own, Gs, gs, sign=-1)           # [c23]
        # 3. the tires, with unsprung masses
        if unsprung:
            t = elements(len(cols))
            self.diag(t, r)                                         # [c33]: ... + c_g (eq. 8)
            self.road(t, r, cols, 0, 0)                             # kh3 = diag(c_g)
            for j in solid:
                t2 = elements(2)
                gt = rows(2, 2)                                     # beam points [1, -y_b]
                own = np.broadcast_to(wheel_rows[j], (2, 2))
                self.outer(t2, own, own, gt, gt)                    # [c33] of the beam
                self.road(t2[:, None], own, inputs[j][:, None], gt, 0)       # kh3
        # 4. the anti-roll bars: the twist, as a vector over the rows (and the inputs)
        roll = n + 1 if spatial else None
        for j, (kind, bar) in enumerate(axles):
            if not bar:
                continue
            e4 = elements(1)
            if kind == "solid":                                     # body roll - beam roll
                self.twist(e4, [(roll, 0, 1), (wheel_rows[j][1], 0, -1)])
                continue
            q = rows(1, 2)[0, 1]                                    # lever 1/(2 b_j)
            if unsprung:                                            # roll + (zL - zR)/(2b)
                wl, wr = wheel_rows[j]
                self.twist(e4, [(roll, 0, 1), (wl, q, 1), (wr, q, -1)])
            else:                                                   # roll + (hL - hR)/(2b)
                self.twist(e4, [(roll, 0, 1)], [(inputs[j][0], q, 1), (inputs[j][1], q, -1)])
        # 5. the one-point masses, each on its carrier
        for k, (kind, _, c) in enumerate(added):
            if kind != "one_point":
                continue
            rc = carrier(c)
            e5 = elements(1)
            G = rows(1, len(rc))                                    # [1, -eY, eX] of the carrier
            row = np.array([first[k]])
            self.diag(e5, row)                                      # [c11] = cc_i (eq. 6)
            self.place(e5, row, rc, G, sign=-1)                     # [c12] -cc [1, -eY, eX]
            self.place(e5, row, rc, G, sign=-1, mirror=True)        # [c21] = [c12]^T
            self.c22(e5, G, rc)                                     # the carrier's block
        # 6. the mounts of the multi-point masses, each mass on its carrier
        for k, (kind, count, c) in enumerate(added):
            if kind != "multi_point":
                continue
            rc = carrier(c)
            e6 = elements(count)
            g = rows(count, p)                                      # own point [1, -dy, dx]
            G = rows(count, len(rc))                                # carrier point [1, -Y, X]
            own = np.broadcast_to(first[k] + np.arange(p), (count, p))
            on = np.broadcast_to(rc, (count, len(rc)))
            self.outer(e6, own, own, g, g)                          # [c11] of the mount
            self.outer(e6, own, on, g, G, sign=-1)                  # [c12]
            self.outer(e6, on, own, G, g, sign=-1)                  # [c21]
            self.c22(e6, G, rc)
        self.wheel_rows = wheel_rows
        c, road = _join(self._c), _join(self._road)
        del self._c, self._road
        self.c_elem, self.c_pos = c[:2]
        self.road_elem, self.road_pos = road[:2]
        # the factors' sign, lever i, lever j: C's members, then Kh's
        self.sign, self.i, self.j = (np.concatenate(q) for q in zip(c[2:], road[2:], strict=True))
        self.split = len(self.c_pos)
        # numeric: each member's place in the (element, position) arrays
        self.c_flat = self.c_elem * N**2 + self.c_pos
        self.road_flat = self.road_elem * (N * W) + self.road_pos

    # -- the submatrix rules, for a group of elements at once ---------------------
    def c22(self, e: np.ndarray, G: np.ndarray, rows: np.ndarray) -> None:
        """[c22] members of springs at points G = [1, -y, x] of a carrier (eqs. 5-7).

        zz 1, z-roll -y, z-pitch x, roll-roll y², roll-pitch -x y, pitch-pitch x².
        """
        r = np.broadcast_to(rows, G.shape)
        self.outer(e, r, r, G, G)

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

    def road(self, e, rows, cols, a, b) -> None:
        """Road members ``a_i b_j`` (lever numbers) at (rows_i, input cols_j) of Kh."""
        pos = np.asarray(rows) * self.n_inputs + np.asarray(cols)
        self._road.append(_member(e, pos, 1, a, b))

    def twist(self, e, q: list[tuple], h: list[tuple] = ()) -> None:
        """An element of rate k over a twist ``v = Σ sign lever dof (+ Σ sign lever h)``:
        members ``k v_q v_qᵀ`` in C and ``-k v_q v_hᵀ`` in Kh (Pi = 1/2 k v²)."""
        for r1, l1, s1 in q:
            for r2, l2, s2 in q:
                self._c.append(_member(e, r1 * self.size + r2, s1 * s2, l1, l2))
            for c2, l2, s2 in h:
                self._road.append(_member(e, r1 * self.n_inputs + c2, -s1 * s2, l1, l2))


def _member(e, pos, sign: int, i, j) -> tuple[np.ndarray, ...]:
    """Flat (element, position, sign, lever i, lever j) arrays, broadcast together."""
    return tuple(np.ravel(a) for a in np.broadcast_arrays(e, pos, sign, i, j))


def _join(parts: list[tuple]) -> tuple[np.ndarray, ...]:
    if not parts:
        return tuple(np.zeros(0, int) for _ in range(5))
    return tuple(np.concatenate([q[k] for q in parts]) for k in range(5))


# -- a vehicle's numbers, in the layout's order ----------------------------------------
def _groups(par: Parameters) -> tuple[list, list, list, list]:
    """The independent axles, the solid ones, the one-point and the multi-point masses."""
    independent = [a for a in par.axles if a.kind != "solid"]
    solid = [a for a in par.axles if a.kind == "solid"]
    one = [am for am in par.added if am.kind == "one_point"]
    multi = [am for am in par.added if am.kind == "multi_point"]
    return independent, solid, one, multi


def _rates(par: Parameters) -> tuple[list[Any], list[Any]]:
    """Springs (N/m, N m/rad) and dampers (N s/m) of the elements, numbered as in the layout.

    The groups of :class:`_Layout`: the independent wheels' springs and dampers,
    the solid axles' (two each), with unsprung masses the tires, the
    anti-roll bars (no damper), the one-point masses, the mounts.
    """
    per_axle = 2 if par.spatial else 1
    independent, solid, one, multi = _groups(par)
    wheels = [a for a in independent for _ in range(per_axle)]
    beams = [a for a in solid for _ in range(2)]
    mounts = [mt for am in multi for mt in am.mounts]
    bars = [a for a in par.axles if a.bar]
    springs = [a.c for a in wheels] + [a.c for a in beams]
    dampers = [a.k for a in wheels] + [a.k for a in beams]
    if par.unsprung:
        springs += [a.cg for a in wheels] + [a.cg for a in beams]
        dampers += [a.kg for a in wheels] + [a.kg for a in beams]
    springs += [a.ks for a in bars]
    dampers += [0 for _ in bars]
    springs += [am.cc for am in one] + [mt.cc for mt in mounts]
    dampers += [am.bc for am in one] + [mt.bc for mt in mounts]
    return springs, dampers


def _levers(par: Parameters) -> list[Any]:
    """``levers[0] = 1``, then the lever arms, in the order the layout asks for them.

    The independent wheels' body points (-y, x; left y = +b, right y = -b;
    plane: x), the solid axles' body points at ±s and beam points (-y) at ±s,
    with unsprung masses the solid axles' tire points (-y) at ±b, the bars'
    1/(2b) of independent axles, the one-point masses' points on their
    carriers (-eY, eX; none on a one-point carrier), the mounts at their own
    points (-dy, dx) and at their carriers' points (-Y, X) = (-(eY + dy), eX + dx).
    """
    spatial = par.spatial
    levers: list[Any] = [1]
    widths = [1 if am.kind == "one_point" else (3 if spatial else 2) for am in par.added]

    def point(y, x, width: int = 3 if spatial else 2) -> None:
        """-y, x of a point on a carrier of `width` rows (1: a one-point mass, no arms)."""
        if width == 1:
            return
        if spatial:
            levers.extend((-y, x))
        else:
            levers.append(x)

    independent, solid, one, multi = _groups(par)
    for a in independent:
        if spatial:
            point(a.b, a.x)
            point(-a.b, a.x)
        else:
            point(0, a.x)
    for a in solid:
        point(a.s, a.x)
        point(-a.s, a.x)
        levers.extend((-a.s, a.s))                                 # the beam at ±s
    if par.unsprung:
        for a in solid:
            levers.extend((-a.b, a.b))                             # the beam at ±b
    for a in par.axles:
        if a.bar and a.kind != "solid":
            levers.append(1 / (2 * a.b))
    rigid = 3 if spatial else 2                                    # the body's rows

    def on(am) -> int:
        return rigid if am.carrier is None else widths[am.carrier]

    for am in one:
        point(am.eY, am.eX, on(am))
    for am in multi:
        for mt in am.mounts:
            point(mt.dy, mt.dx)
        for mt in am.mounts:
            point(am.eY + mt.dy if spatial else 0, am.eX + mt.dx, on(am))
    return levers


def _masses(par: Parameters) -> list[Any]:
    """Diagonal of M: [m11], [m22], [m33] (eq. 10); a solid axle's beam: mass, roll inertia."""
    def body(z, roll, pitch):
        return [z, roll, pitch] if par.spatial else [z, pitch]

    diag: list[Any] = []
    for am in par.added:
        diag += [am.m] if am.kind == "one_point" else body(am.m, am.Ixa, am.Iya)
    diag += body(par.M, par.Ix, par.Iy)
    if par.unsprung:
        per_axle = 2 if par.spatial else 1
        for a in par.axles:
            diag += [a.mb, a.Ib] if a.kind == "solid" else [a.mu] * per_axle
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
    origin, so its weight has no moment), ``f3 = -g mu_j`` per wheel and
    ``[-g mb_j, 0]`` per solid axle.  In the reduced model there is no f3: the
    wheels' weight is not in the model.
    """
    g = par.g
    rows: list[Any] = []
    for am in par.added:
        rows += [-g * am.m] if am.kind == "one_point" else [-g * am.m] + [0] * (
            2 if par.spatial else 1)
    rows += [-g * par.M] + [0] * (2 if par.spatial else 1)
    if par.unsprung:
        per_axle = 2 if par.spatial else 1
        for a in par.axles:
            rows += [-g * a.mb, 0] if a.kind == "solid" else [-g * a.mu] * per_axle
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
