"""The paper's induction argument, step by step, with its claims checked.

The paper (section 2) solves the 4-wheel case, then 6 and 8 wheels, without
and then with one, two or more added masses, and observes that "inertia,
elastic and damping matrix form their members in a certain order and they
are subject to relatively symmetrical relations", so that M, B, C can be
filled without deriving the equations again.  :func:`walk` makes that
argument something one can watch and check:

- a sequence of generic vehicles (:func:`generic_vehicle`, built with
  :meth:`Vehicle.from_dict`; every parameter becomes a symbol of CONTRACT.md
  section 6), growing one element at a time;
- at each step the matrices from the energies (:mod:`ridecomfort.derive.energy`,
  Lagrange's equation) and from the block pattern
  (:func:`ridecomfort.derive.assembly.assemble`), and the increment from the previous
  step, block by block: the new rows and columns and the old members that
  gain terms;
- the paper's structural claims (:data:`CLAIMS`), each PASS or FAIL with its
  evidence, checked on the derived matrices; a claim that holds only under a
  condition (a one-point mass, the spatial model) is marked COND with a
  counter-example where the condition is not met.

The route is the one the paper's printed equations take: the 4-wheel reduced
model (eq. 5), one and then two added masses (eq. 6), then the unsprung
masses and the third and fourth axle (eqs. 7-9).  Added masses come first so
that the claim "[c11], [c12], [c21] retain their members when axles and
unsprung masses are added" is tested with added masses present.  Axles are
listed in the paper's order: its odd-numbered axles in front, the even ones
behind, front ones first (1, 2; then 1, 3, 2; then 1, 3, 2, 4), so the wheel
rows of eqs. (8) and (9) come out as printed; the increment is matched by
element (axle number and side), not by row position, since a new front
axle's wheels are listed before the rear ones.

The induction step in general.  T, Π and R are sums over the elements
(CONTRACT.md section 5), each term a quadratic form in the coordinates that one
element touches, so adding an element (an axle, an added mass) adds exactly
its own terms to M, B, C, Kh, Bh.  :func:`closed_form_increment` writes that
increment in the paper's block form from the new element's symbols alone
(an axle: ``Δ[c22] = 2 c_j [[1, 0, x_j], [0, b_j², 0], [x_j, 0, x_j²]]``, new
rows ``-c_j [1, ∓b_j, x_j]`` of ``[c32]``, new diagonal ``c_j + cg_j`` of
``[c33]``; an added mass: ``Σ_k cc_k v_k v_kᵀ``, ``-Σ_k cc_k v_k u_kᵀ``,
``Σ_k cc_k u_k u_kᵀ`` for ``[c11]``, ``[c12]``, ``[c22]``).  Each step checks
that the derived and the assembled increments both equal it exactly; since
its parameters are free symbols, the identity holds for every value of them,
and since nothing of the rest of the vehicle enters it, for every vehicle the
new element can be added to.  Together with the base case (the first step,
formal = derived) that is the induction.
"""

from __future__ import annotations

import json
import re
import textwrap
from dataclasses import dataclass, field
from typing import Any

from ..exceptions import InputError
from ..model.system import LinearSystem
from ..model.vehicle import Vehicle

__all__ = [
    "CLAIMS",
    "ClaimResult",
    "Change",
    "Step",
    "InductionReport",
    "axle_order",
    "generic_vehicle",
    "closed_form_increment",
    "coordinate_keys",
    "walk",
]

_MATS = ("M", "B", "C", "Kh", "Bh")
_SQUARE = ("M", "B", "C")
_WIDTH = 100

#: The claims checked at every step: id -> (statement, where the paper makes it).
CLAIMS = {
    "sizes": ("[c11] = [n, n], [c12] = [n, p], [c21] = [p, n], [c22] = [p, p], [c13] = [n, m], "
              "[c23] = [p, m], [c31] = [m, n], [c32] = [m, p], [c33] = [m, m]; "
              "C [n+p+m, n+p+m]", "size table after eq. (9)"),
    "c22_3x3": ("[c22] has dimension 3 x 3 (3 DOF of the main body)", "text after eq. (9)"),
    "c21_c12T": ("[c21] = [c12]^T", "eq. (6)"),
    "c32_c23T": ("[c32] = [c23]^T", "eq. (9)"),
    "c13_c31_zero": ("[c31] and [c13] have only zero members", "text after eq. (7)"),
    "c33_diagonal": ("[c33] is square with members only on the main diagonal", "eq. (8)"),
    "c11_diagonal": ("[c11], like [c33], has members only on the main diagonal",
                     "eq. (6), text before eq. (8)"),
    "unchanged": ("[c11], [c12], [c21] retain their members when axles and unsprung masses "
                  "are added", "text before eq. (7)"),
    "absent_n0": ("[c11], [c12], [c21], [c31], [c13] are absent without added masses",
                  "text after eq. (9)"),
    "absent_m0": ("[c13], [c31], [c32], [c33] receive no members without unsprung masses",
                  "text after eq. (6)"),
    "m_block_diagonal": ("M is block-diagonal: [m11], [m22], [m33]; the other inertial "
                         "submatrices have only zero members", "text after eq. (10)"),
    "m_diagonal": ("M is diagonal (each coordinate at its body's centre of gravity)",
                   "not printed; CONTRACT.md section 5"),
    "m_like_c": ("M [n+p+m, n+p+m], formed in the manner of C: the same submatrix sizes",
                 "text after eq. (10)"),
    "b_like_c": ("B develops in the manner of C: B = C with dampers in place of springs "
                 "(c -> k, cg -> kg, cc -> bc); Bh = Kh likewise", "end of section 2"),
    "formal_derived": ("the block pattern fills M, B, C, Kh, Bh as Lagrange's equation "
                       "gives them", "aim of the paper, section 2"),
    "increment": ("the step adds a closed-form increment in the new element's symbols alone; "
                  "assembled and derived increments both equal it", "the induction step"),
}

_STATUS_LEGEND = ("PASS holds; FAIL does not hold where it should (exit status 1); COND holds "
                  "only under a condition that is not met here (counter-example shown); N/A "
                  "nothing to check at this step")


# -- the generic vehicles ---------------------------------------------------------


def axle_order(count: int) -> list[int]:
    """The paper's axle numbers in listed order: odd ones (front) then even ones (rear).

    >>> axle_order(2), axle_order(3), axle_order(4)
    ([1, 2], [1, 3, 2], [1, 3, 2, 4])
    """
    numbers = range(1, count + 1)
    return [j for j in numbers if j % 2] + [j for j in numbers if not j % 2]


_X = {1: 2.9, 3: 1.5, 5: 0.6, 2: -1.6, 4: -2.9, 6: -4.1}
_SEATS = ((1.8, 0.45), (-0.9, -0.45), (0.4, 0.3), (-2.0, 0.0))


def generic_vehicle(axles: int, added: int, *, kind: str = "one_point", unsprung: bool = True,
                    model: str = "spatial") -> Vehicle:
    """A vehicle of the paper's class with distinct, non-zero parameters.

    Built with :meth:`Vehicle.from_dict`; its numbers only set the signs (front
    axles at x = a_j > 0, rear ones at x = -a_j) and that no damper is 0, so
    in symbolic mode every parameter is a symbol of CONTRACT.md section 6.

    Parameters
    ----------
    axles : int, 2 to 6
        Numbered as in the paper and listed in :func:`axle_order`.
    added : int, 0 to 4
        Added masses, all of `kind`: ``"one_point"`` (a seat on one spring)
        or ``"multi_point"`` (a unit on four mounts, the paper's Fig. 2 right).
    unsprung : bool
        Wheel DOF (True) or the reduced model of eq. (1).
    model : {"spatial", "plane"}
    """
    if not 2 <= axles <= 6:
        raise InputError(f"axles: the generic vehicles have 2 to 6 axles, got {axles}")
    if not 0 <= added <= len(_SEATS):
        raise InputError(f"added: the generic vehicles have 0 to {len(_SEATS)} added masses, "
                         f"got {added}")
    if kind not in ("one_point", "multi_point"):
        raise InputError(f"kind: expected 'one_point' or 'multi_point', got {kind!r}")
    spatial = model == "spatial"
    axle_list = []
    for j in axle_order(axles):
        d: dict[str, Any] = {"number": j, "x": _X[j], "spring": 2.0e5 + 1.0e4 * j,
                             "damper": 1.2e4 + 500.0 * j, "tire": 1.0e6 + 1.0e5 * j}
        if spatial:
            d["half_track"] = 0.8 + 0.02 * j
        if unsprung:
            d.update(tire_damping=400.0 + 10.0 * j, unsprung_mass=400.0 + 20.0 * j)
        axle_list.append(d)
    masses = []
    for i in range(1, added + 1):
        x, y = _SEATS[i - 1]
        d = {"kind": kind, "x": x}
        if spatial:
            d["y"] = y
        if kind == "one_point":
            d.update(name=f"seat {i}", mass=80.0 + 5.0 * i, spring=5.0e4 + 1.0e3 * i,
                     damper=1.0e3 + 50.0 * i)
        else:
            d.update(name=f"unit {i}", mass=500.0 + 50.0 * i, pitch_inertia=150.0 + 10.0 * i)
            if spatial:
                d["roll_inertia"] = 50.0 + 5.0 * i
            mounts = []
            for dx, dy in ((0.4, 0.3), (0.4, -0.3), (-0.5, 0.35), (-0.5, -0.35)):
                mt = {"dx": dx, "spring": 3.0e5, "damper": 800.0}
                if spatial:
                    mt["dy"] = dy
                mounts.append(mt)
            d["mount"] = mounts
        masses.append(d)
    body = {"mass": 6000.0 + 2000.0 * axles, "pitch_inertia": 2.0e4 * axles}
    if spatial:
        body["roll_inertia"] = 4000.0 + 1000.0 * axles
    wheels = 2 * axles if spatial else axles
    what = "one-point" if kind == "one_point" else "multi-point"
    name = (f"{wheels}-wheel generic vehicle, {added} {what} added mass"
            f"{'es' if added != 1 else ''}, " + ("unsprung masses" if unsprung else "reduced"))
    return Vehicle.from_dict({"name": name, "model": model, "unsprung": unsprung, "body": body,
                              "axle": axle_list, "added_mass": masses})


# -- coordinates matched by element ------------------------------------------------------


def coordinate_keys(vehicle: Vehicle) -> tuple[tuple, tuple]:
    """Keys naming each DOF and each road input by element, not by position.

    Added-mass DOF ``("a", i, d)``, body ``("body", d)``, wheel ``("w", number,
    side)`` with the axle's ``number``; inputs ``("h", number, side)``.
    """
    dof = []
    for name in vehicle.dof:
        head, _, d = name.partition(".")
        if head == "body":
            dof.append(("body", d))
        elif head.startswith("a"):
            dof.append(("a", int(head[1:]), d))
    if vehicle.unsprung:
        dof += [("w", vehicle.axles[w.axle].number, w.side) for w in vehicle.wheels]
    inputs = tuple(("h", vehicle.axles[w.axle].number, w.side) for w in vehicle.wheels)
    return tuple(dof), inputs


def _embed(old: LinearSystem, old_keys: tuple, new: LinearSystem, new_keys: tuple) -> dict:
    """The old matrices placed at the new coordinates (zeros elsewhere)."""
    import sympy

    rows = [new_keys[0].index(k) for k in old_keys[0]]
    cols = [new_keys[1].index(k) for k in old_keys[1]]
    out = {}
    for name in _MATS:
        mat = old.matrix(name)
        shape = new.matrix(name).shape
        ci = rows if name in _SQUARE else cols
        grid = sympy.zeros(*shape)
        for r in range(mat.shape[0]):
            for c in range(mat.shape[1]):
                grid[rows[r], ci[c]] = mat[r, c]
        out[name] = grid
    return out


# -- the closed form of one step ---------------------------------------------------------


@dataclass(frozen=True)
class _Element:
    """What one step adds: an axle (its number), an added mass (its index), or the wheels."""

    kind: str  # "axle", "mass", "unsprung"
    index: int = 0


def _sym(name: str):
    import sympy

    return sympy.Symbol(name)


def element_symbols(vehicle: Vehicle, kind: str, index: int) -> frozenset:
    """The CONTRACT.md section 6 symbols of axle number `index` or added mass `index`."""
    if kind == "axle":
        names = [f"{p}{index}" for p in ("a", "b", "c", "k", "cg", "kg", "mu")]
    else:
        am = vehicle.added_masses[index - 1]
        names = [f"{p}{index}" for p in ("m", "Ixa", "Iya", "eX", "eY", "cc", "bc")]
        for k in range(1, len(am.mounts) + 1):
            names += [f"{p}{index}_{k}" for p in ("dx", "dy", "cc", "bc")]
    return frozenset(_sym(n) for n in names)


def closed_form_increment(vehicle: Vehicle, kind: str, index: int) -> dict:
    """The increment of M, B, C, Kh, Bh that axle or added mass `index` brings.

    Written in the paper's block form from that element's symbols alone, at
    the coordinates of `vehicle` (which contains the element).  With the body
    gradient ``u(x, y) = [1, -y, x]`` of a point (plane ``[1, x]``):

    axle number j at x_j (``a_j`` or ``-a_j``), wheels at y = ±b_j::

        Δ[c22] = c_j Σ_w u_w u_wᵀ = 2 c_j [[1, 0, x_j], [0, b_j², 0], [x_j, 0, x_j²]]
        new rows of [c32] (with unsprung masses): -c_j u_wᵀ;   [c23] = [c32]ᵀ
        new diagonal of [c33]: c_j + cg_j;   Δ[m33]: mu_j
        new columns of Kh: cg_j at the wheel's row (reduced model: c_j u_w at the body rows)

    added mass i, springs (one-point: one spring cc_i at its CG) at offsets
    (dx_k, dy_k) from its CG, own gradient ``v_k = [1, -dy_k, dx_k]`` (one-point
    ``[1]``) and body gradient ``u_k = u(eX_i + dx_k, eY_i + dy_k)``::

        new [c11] block: Σ_k cc_k v_k v_kᵀ;  new rows of [c12]: -Σ_k cc_k v_k u_kᵀ
        Δ[c22] = Σ_k cc_k u_k u_kᵀ;          Δ[m11]: m_i (Ixa_i, Iya_i)

    B is the same with the dampers (k_j, kg_j, bc); zero elsewhere.

    Parameters
    ----------
    vehicle : Vehicle
    kind : {"axle", "mass"}
    index : int
        The axle's ``number``, or the added mass's 1-based index.

    Returns
    -------
    dict of str to sympy.Matrix
        ``"M"``, ``"B"``, ``"C"``, ``"Kh"``, ``"Bh"`` at `vehicle`'s coordinates.
    """
    import sympy

    spatial = vehicle.spatial
    keys, in_keys = coordinate_keys(vehicle)
    nd, ni = len(keys), len(in_keys)
    out = {name: sympy.zeros(nd, nd if name in _SQUARE else ni) for name in _MATS}
    body = [keys.index(("body", d)) for d in (("z", "roll", "pitch") if spatial else
                                              ("z", "pitch"))]

    def grad(x, y) -> list:
        return [1, -y, x] if spatial else [1, x]

    def outer(mat: str, rows: list[int], cols: list[int], a: list, b: list, rate) -> None:
        for r, va in zip(rows, a, strict=True):
            for c, vb in zip(cols, b, strict=True):
                out[mat][r, c] += rate * va * vb

    if kind == "axle":
        ax = next(a for a in vehicle.axles if a.number == index)
        j = index
        x = _sym(f"a{j}") * (1 if ax.x >= 0 else -1)
        b = _sym(f"b{j}")
        sides = (("L", b), ("R", -b)) if spatial else (("", 0),)
        rate = {"C": _sym(f"c{j}"), "B": _sym(f"k{j}")}
        tire = {"C": _sym(f"cg{j}"), "B": _sym(f"kg{j}")}
        road = {"C": "Kh", "B": "Bh"}
        for side, y in sides:
            u = grad(x, y)
            h = in_keys.index(("h", j, side))
            for mat in ("C", "B"):
                outer(mat, body, body, u, u, rate[mat])
                if vehicle.unsprung:
                    w = keys.index(("w", j, side))
                    outer(mat, [w], body, [1], u, -rate[mat])
                    outer(mat, body, [w], u, [1], -rate[mat])
                    out[mat][w, w] += rate[mat] + tire[mat]
                    out[road[mat]][w, h] += tire[mat]
                else:
                    outer(road[mat], body, [h], u, [1], rate[mat])
            if vehicle.unsprung:
                w = keys.index(("w", j, side))
                out["M"][w, w] += _sym(f"mu{j}")
        return out

    if kind != "mass":
        raise InputError(f"closed_form_increment: kind must be 'axle' or 'mass', got {kind!r}")
    i = index
    am = vehicle.added_masses[i - 1]
    own = [keys.index(k) for k in keys if k[0] == "a" and k[1] == i]
    eX, eY = _sym(f"eX{i}"), _sym(f"eY{i}") if spatial else 0
    if am.kind == "one_point":
        springs = [([1], grad(eX, eY), _sym(f"cc{i}"), _sym(f"bc{i}"))]
        out["M"][own[0], own[0]] += _sym(f"m{i}")
    else:
        springs = []
        for k in range(1, len(am.mounts) + 1):
            dx, dy = _sym(f"dx{i}_{k}"), (_sym(f"dy{i}_{k}") if spatial else 0)
            springs.append((grad(dx, dy), grad(eX + dx, eY + dy), _sym(f"cc{i}_{k}"),
                            _sym(f"bc{i}_{k}")))
        inertia = [_sym(f"m{i}")] + ([_sym(f"Ixa{i}")] if spatial else []) + [_sym(f"Iya{i}")]
        for r, value in zip(own, inertia, strict=True):
            out["M"][r, r] += value
    for v, u, cc, bc in springs:
        for mat, rate in (("C", cc), ("B", bc)):
            outer(mat, own, own, v, v, rate)
            outer(mat, own, body, v, u, -rate)
            outer(mat, body, own, u, v, -rate)
            outer(mat, body, body, u, u, rate)
    return out


# -- results ---------------------------------------------------------------------------------


@dataclass(frozen=True)
class ClaimResult:
    """One claim at one step.

    Attributes
    ----------
    id : str
        A key of :data:`CLAIMS`.
    status : {"PASS", "FAIL", "COND", "N/A"}
    evidence : str
        What was compared and found; for FAIL and COND the counter-example.
    condition : str
        For a conditional claim, when it holds ("" otherwise).
    """

    id: str
    status: str
    evidence: str
    condition: str = ""

    @property
    def statement(self) -> str:
        return CLAIMS[self.id][0]

    @property
    def source(self) -> str:
        return CLAIMS[self.id][1]

    def to_dict(self) -> dict[str, str]:
        return {"id": self.id, "status": self.status, "statement": self.statement,
                "paper": self.source, "evidence": self.evidence, "condition": self.condition}


@dataclass(frozen=True)
class Change:
    """One entry of an increment.

    ``kind`` is ``"new"`` (a new row or column), ``"gains"`` (an old member
    gains the terms `delta`) or ``"loses"`` (an old member `old` becomes 0).
    """

    matrix: str
    block: str
    row: str
    col: str
    kind: str
    delta: Any
    old: Any = 0

    def to_dict(self) -> dict[str, str]:
        return {"matrix": self.matrix, "block": self.block, "row": self.row, "col": self.col,
                "kind": self.kind, "delta": str(self.delta), "old": str(self.old)}

    def text(self) -> str:
        """``C[w2L.z, w2L.z] = c3 + cg3``, ``C[body.z, body.z] += 2*c3``."""
        where = f"{self.matrix}[{self.row}, {self.col}]"
        if self.kind == "new":
            return f"{where} = {self.delta}"
        if self.kind == "loses":
            return f"{where} = 0 (was {self.old})"
        return f"{where} += {self.delta}"


@dataclass(frozen=True, eq=False)
class Step:
    """One vehicle of the sequence, what it adds to the previous one, and the claims.

    Attributes
    ----------
    index : int
        1-based.
    label : str
        ``"8 wheels, 2 one-point added masses, unsprung masses"``.
    added : str
        What this step adds (``"axle 4"``, ``"added mass 2 (seat 2)"``, ``"the
        unsprung masses"``); ``""`` for the first step.
    vehicle : Vehicle
    derived, formal : LinearSystem
        Symbolic, from the energies and from the block pattern.
    changes : tuple of Change
        The increment over the previous step (empty for the first).
    new_dof, new_inputs : tuple of str
        Coordinates and road inputs this step adds.
    renamed : tuple of (str, str)
        Old DOF names that now belong to another position (``w2L.z -> w3L.z``).
    claims : tuple of ClaimResult
    """

    index: int
    label: str
    added: str
    vehicle: Vehicle
    derived: LinearSystem
    formal: LinearSystem
    changes: tuple[Change, ...]
    new_dof: tuple[str, ...]
    new_inputs: tuple[str, ...]
    renamed: tuple[tuple[str, str], ...]
    claims: tuple[ClaimResult, ...]
    paper: str = ""

    @property
    def ok(self) -> bool:
        return all(c.status != "FAIL" for c in self.claims)

    def changed_blocks(self) -> dict[str, list[str]]:
        """Per matrix, the blocks with a change, each with 'new' and/or 'gains'."""
        out: dict[str, dict[str, set]] = {}
        for ch in self.changes:
            out.setdefault(ch.matrix, {}).setdefault(ch.block, set()).add(ch.kind)
        return {m: [f"[{b}] {'/'.join(sorted(k))}" for b, k in blocks.items()]
                for m, blocks in out.items()}


@dataclass(frozen=True, eq=False)
class InductionReport:
    """The whole walk: its steps and whether every claim that should hold holds."""

    steps: tuple[Step, ...]
    settings: dict = field(default_factory=dict)

    @property
    def ok(self) -> bool:
        return all(s.ok for s in self.steps)

    def counts(self) -> dict[str, int]:
        out = {"PASS": 0, "FAIL": 0, "COND": 0, "N/A": 0}
        for s in self.steps:
            for c in s.claims:
                out[c.status] += 1
        return out

    def summary(self) -> str:
        c = self.counts()
        verdict = "every claim that should hold holds" if self.ok else \
            f"{c['FAIL']} claim check(s) FAILED"
        return (f"{len(self.steps)} steps: {c['PASS']} PASS, {c['FAIL']} FAIL, {c['COND']} COND, "
                f"{c['N/A']} N/A; {verdict}")

    # -- renderers -------------------------------------------------------------
    def to_dict(self) -> dict[str, Any]:
        """The JSON object of ``ridecomfort induction --format json``."""
        steps = []
        for s in self.steps:
            steps.append({
                "step": s.index, "label": s.label, "adds": s.added, "paper": s.paper,
                "sizes": {"n": s.vehicle.n, "p": s.vehicle.p, "m": s.vehicle.m},
                "dof": list(s.vehicle.dof), "new_dof": list(s.new_dof),
                "new_inputs": list(s.new_inputs),
                "renamed": [list(r) for r in s.renamed],
                "changes": [c.to_dict() for c in s.changes],
                "C": [[str(v) for v in row] for row in s.derived.C.tolist()]
                if s.index == 1 else None,
                "claims": [c.to_dict() for c in s.claims],
                "vehicle": s.vehicle.to_dict(),
            })
        return {"ok": self.ok, "settings": self.settings, "counts": self.counts(),
                "summary": self.summary(), "steps": steps}

    def to_json(self) -> str:
        return json.dumps(self.to_dict(), indent=2)

    def to_text(self, *, brief: bool = False) -> str:
        """The walk as text; `brief`: per step only what changes and the claims not PASS."""
        if brief:
            return self._brief_text()
        out = [*_wrap(self._title(), "", "  "), "", *textwrap.wrap(
            "Each step's M, B, C, Kh, Bh are derived from the energies (Lagrange's equation) "
            "and assembled by the block pattern; the claims are checked on the derived "
            "matrices.", _WIDTH), "", "Claims [where the paper makes them]:"]
        width = max(len(c) for c in CLAIMS)
        for cid, (statement, source) in CLAIMS.items():
            out += _wrap(f"{cid:<{width}}  {statement} [{source}]", "  ", " " * (width + 4))
        out += ["", *textwrap.wrap("Status: " + _STATUS_LEGEND + ".", _WIDTH,
                                   subsequent_indent="  ")]
        for s in self.steps:
            out += ["", *self._step_text(s, width)]
        out += ["", self.summary()]
        return "\n".join(out) + "\n"

    def _brief_text(self) -> str:
        width = max(len(c) for c in CLAIMS)
        out = [*_wrap(self._title(), "", "  "), ""]
        for s in self.steps:
            v = s.vehicle
            out += _wrap(f"step {s.index}: {s.label} (n = {v.n}, p = {v.p}, m = {v.m})"
                         + (f", the paper's {s.paper}" if s.paper else ""), "", "  ")
            if s.added:
                new = f"; new coordinates {', '.join(s.new_dof)}" if s.new_dof else ""
                out += _wrap(f"adds {s.added}{new}", "  ", "    ")
                changed = s.changed_blocks()
                out += _wrap("; ".join(f"Δ{m} {', '.join(changed[m])}" for m in _MATS
                                       if m in changed), "  ", "    ")
            counts: dict[str, int] = {}
            for c in s.claims:
                counts[c.status] = counts.get(c.status, 0) + 1
            out.append("  claims: " + ", ".join(f"{counts[k]} {k}" for k in
                                                ("PASS", "FAIL", "COND", "N/A") if k in counts))
            for c in s.claims:
                if c.status in ("FAIL", "COND"):
                    cond = f"; holds only {c.condition}" if c.status == "COND" else ""
                    out += _wrap(f"{c.status:<4}  {c.id:<{width}}  {c.evidence}{cond}", "    ",
                                 " " * (width + 12))
        out += ["", self.summary()]
        return "\n".join(out) + "\n"

    def _title(self) -> str:
        st = self.settings
        return (f"Induction over the paper's sequence: {st.get('wheels', '')} wheels, "
                f"{st.get('added_range', '')} added masses "
                f"({st.get('kind', '').replace('_', '-')}), "
                f"{st.get('model', '')} model")

    def _step_text(self, s: Step, width: int) -> list[str]:
        from ..io.formats import matrix_text

        v = s.vehicle
        head = f"step {s.index}: {s.label} (n = {v.n}, p = {v.p}, m = {v.m}; C {len(v.dof)} x " \
               f"{len(v.dof)})" + (f", the paper's {s.paper}" if s.paper else "")
        lines = _wrap(head, "", "  ")
        lines.append("-" * min(max(len(x) for x in lines), _WIDTH))
        if not s.added:
            lines.append("  the base case, C from the energies:")
            grid = matrix_text(s.derived.C, v.dof, v.dof)
            if max(len(x) for x in grid.splitlines()) <= _WIDTH - 4:
                lines += ["    " + x for x in grid.splitlines()]
            else:
                for i, r in enumerate(v.dof):
                    for j in range(i, len(v.dof)):
                        if s.derived.C[i, j] != 0:
                            lines += _wrap(f"C[{r}, {v.dof[j]}] = {s.derived.C[i, j]}", "    ",
                                           "        ")
        else:
            lines += _wrap(f"adds {s.added}", "  ", "    ")
            if s.new_dof:
                lines.append(f"  new coordinates: {', '.join(s.new_dof)}")
            if s.new_inputs:
                lines.append(f"  new road inputs: {', '.join(s.new_inputs)}")
            if s.renamed:
                lines += _wrap("  listed in the paper's order, so these rows move: " + ", ".join(
                    f"{a} -> {b}" for a, b in s.renamed), "", "    ")
            lines += _wrap("(blocks below the diagonal are the transposes: [c21] of [c12], "
                           "[c23] of [c32])", "  ", "    ")
            changed = s.changed_blocks()
            for mat in ("M", "C", "Kh", "B", "Bh"):
                chs = [c for c in s.changes if c.matrix == mat]
                if not chs:
                    lines.append(f"  Δ{mat}: none")
                    continue
                lines.append(f"  Δ{mat}: " + ", ".join(changed[mat]))
                if mat in ("B", "Bh"):
                    spring = "C" if mat == "B" else "Kh"
                    lines += _wrap(f"the members of Δ{spring} with the dampers in place of the "
                                   "springs (claim b_like_c)", "      ", "      ")
                    continue
                for c in chs:
                    lines += _wrap(c.text(), "      ", "          ")
        lines.append("  claims:")
        for c in s.claims:
            cond = f"; holds only {c.condition}" if c.status == "COND" else ""
            lines += _wrap(f"{c.status:<4}  {c.id:<{width}}  {c.evidence}{cond}", "    ",
                           " " * (width + 12))
        return lines

    def to_markdown(self) -> str:
        from ..io.formats import latex_expr

        out = [f"# {self._title()}", "", "Status: " + _STATUS_LEGEND + ".", ""]
        for s in self.steps:
            v = s.vehicle
            out += [f"## Step {s.index}: {s.label}", "",
                    f"n = {v.n}, p = {v.p}, m = {v.m}; C {len(v.dof)} × {len(v.dof)}." +
                    (f" The paper's {s.paper}." if s.paper else ""), ""]
            if s.added:
                out.append(f"Adds {s.added}" + (f"; new coordinates {_md(s.new_dof)}"
                                                if s.new_dof else "") + ".")
                out.append("")
                for mat in ("M", "C", "Kh", "B", "Bh"):
                    chs = [c for c in s.changes if c.matrix == mat]
                    if not chs:
                        continue
                    blocks = ", ".join(s.changed_blocks()[mat])
                    if mat in ("B", "Bh"):
                        spring = "C" if mat == "B" else "Kh"
                        out += [f"Δ{mat} ({blocks}): the members of Δ{spring} with the dampers "
                                "in place of the springs.", ""]
                        continue
                    out += [f"Δ{mat} ({blocks}):", ""]
                    for c in chs:
                        out.append(f"- `{mat}[{c.row}, {c.col}]` {_md_change(c, latex_expr)}")
                    out.append("")
            out += ["| status | claim | evidence |", "|---|---|---|"]
            for c in s.claims:
                cond = f" (holds only {c.condition})" if c.condition else ""
                out.append(f"| {c.status} | {_md_cell(c.statement)}{_md_cell(cond)} "
                           f"[{c.source}] | {_md_cell(c.evidence)} |")
            out.append("")
        out.append(f"**{self.summary()}**")
        return "\n".join(out) + "\n"

    def to_latex(self) -> str:
        from ..io.formats import latex_expr, latex_text

        out = [f"% ridecomfort induction: {self._title()}"]
        for s in self.steps:
            v = s.vehicle
            out.append(f"\\paragraph{{Step {s.index}: {latex_text(s.label)}.}}")
            out.append(f"$n = {v.n}$, $p = {v.p}$, $m = {v.m}$."
                       + (f" Adds {latex_text(s.added)}." if s.added else ""))
            chs = [c for c in s.changes if c.matrix in ("M", "C")]
            if chs:
                out.append("\\begin{align*}")
                rows = []
                for c in chs:
                    op = {"new": "=", "gains": "\\mathrel{+}=", "loses": "\\mathrel{-}="}[c.kind]
                    value = c.old if c.kind == "loses" else c.delta
                    rows.append(f"{c.matrix}_{{\\texttt{{{latex_text(c.row)}}},"
                                f"\\texttt{{{latex_text(c.col)}}}}} &{op} {latex_expr(value)}")
                out.append(" \\\\\n".join(rows))
                out.append("\\end{align*}")
            out.append("\\begin{itemize}")
            for c in s.claims:
                out.append(f"  \\item \\textbf{{{c.status}}} {latex_text(c.statement)} "
                           f"({latex_text(c.source)}): {latex_text(c.evidence)}")
            out.append("\\end{itemize}")
        out.append(f"\\noindent {latex_text(self.summary())}.")
        return "\n".join(out) + "\n"


def _wrap(text: str, indent: str, sub: str | None = None) -> list[str]:
    return textwrap.wrap(text, _WIDTH, initial_indent=indent,
                         subsequent_indent=indent if sub is None else sub,
                         break_on_hyphens=False, break_long_words=False)


def _md(names) -> str:
    return ", ".join(f"`{n}`" for n in names)


def _md_change(c: Change, latex_expr) -> str:
    if c.kind == "new":
        return f"$= {latex_expr(c.delta)}$ (new)"
    if c.kind == "loses":
        return f"$= 0$ (was ${latex_expr(c.old)}$)"
    return f"$\\mathrel{{+}}= {latex_expr(c.delta)}$"


def _md_cell(text: str) -> str:
    return text.replace("|", "\\|")


# -- the checks --------------------------------------------------------------------------------


def _is_zero(mat) -> bool:
    import sympy

    return all(sympy.expand(v) == 0 for v in mat)


def _first_nonzero(mat, rows, cols, *, skip_diagonal: bool = False) -> str | None:
    import sympy

    for i in range(mat.shape[0]):
        for j in range(mat.shape[1]):
            if skip_diagonal and i == j:
                continue
            v = sympy.expand(mat[i, j])
            if v != 0:
                return f"[{rows[i]}, {cols[j]}] = {v}"
    return None


def _block(system: LinearSystem, name: str):
    import sympy

    return sympy.Matrix(system.block(name))


def _names(system: LinearSystem, k: int) -> tuple[str, ...]:
    return system.dof[system.block_slice(k)]


def _damper_for_spring(expr_syms) -> dict:
    """c_j -> k_j, cg_j -> kg_j, cc_i -> bc_i, cc_i_k -> bc_i_k."""
    out = {}
    for s in expr_syms:
        name = str(s)
        for pat, rep in ((r"c(\d+)", r"k\1"), (r"cg(\d+)", r"kg\1"), (r"cc(\d+)", r"bc\1"),
                         (r"cc(\d+_\d+)", r"bc\1")):
            if re.fullmatch(pat, name):
                out[s] = _sym(re.sub(pat, rep, name))
    return out


class _Checker:
    """The claims for one step."""

    def __init__(self, step_vehicle: Vehicle, derived: LinearSystem, formal: LinearSystem,
                 recipe: dict, previous: tuple | None, element: _Element | None):
        self.v = step_vehicle
        self.d = derived
        self.f = formal
        self.recipe = recipe
        self.prev = previous  # (vehicle, derived, formal) of the previous step
        self.element = element

    def all(self) -> tuple[ClaimResult, ...]:
        return tuple(getattr(self, f"claim_{cid}")() for cid in CLAIMS)

    # each returns a ClaimResult -------------------------------------------------
    def claim_sizes(self) -> ClaimResult:
        r = self.recipe
        p = 3 if r["model"] == "spatial" else 2
        n = r["added"] * (1 if r["kind"] == "one_point" else p)
        m = (2 if r["model"] == "spatial" else 1) * r["axles"] if r["unsprung"] else 0
        sizes = {1: n, 2: p, 3: m}
        bad = []
        for i in (1, 2, 3):
            for j in (1, 2, 3):
                shape = self.d.block(f"c{i}{j}").shape
                if shape != (sizes[i], sizes[j]):
                    bad.append(f"[c{i}{j}] is {shape[0]} x {shape[1]}, expected "
                               f"{sizes[i]} x {sizes[j]}")
        total = n + p + m
        if self.d.C.shape != (total, total):
            bad.append(f"C is {self.d.C.shape[0]} x {self.d.C.shape[1]}, expected {total} x "
                       f"{total}")
        what = f"{r['added']} {r['kind'].replace('_', '-')} mass" + \
            ("es" if r["added"] > 1 else "") if r["added"] else "no added masses"
        m_from = f"{r['axles']} axles x {2 if p == 3 else 1} wheels" if r["unsprung"] else \
            "reduced"
        ev = f"C is {total} x {total}: n = {n} ({what}), p = {p} ({r['model']}), m = {m} ({m_from})"
        return ClaimResult("sizes", "FAIL" if bad else "PASS", "; ".join(bad) or ev)

    def claim_c22_3x3(self) -> ClaimResult:
        shape = self.d.block("c22").shape
        cond = "in the spatial model (body bounce, roll, pitch)"
        if shape == (3, 3):
            return ClaimResult("c22_3x3", "PASS", "[c22] is 3 x 3", cond)
        if self.v.spatial:
            return ClaimResult("c22_3x3", "FAIL", f"[c22] is {shape[0]} x {shape[1]}", cond)
        return ClaimResult("c22_3x3", "COND", f"plane model: p = {self.v.p} (bounce, pitch; no "
                           f"roll), [c22] is {shape[0]} x {shape[1]}", cond)

    def _transpose(self, cid: str, upper: str, lower: str) -> ClaimResult:
        a, b = _block(self.d, upper), _block(self.d, lower)
        if a.shape[0] == 0 or a.shape[1] == 0:
            return ClaimResult(cid, "N/A", f"[{upper}] is empty ({a.shape[0]} x {a.shape[1]})")
        diff = (b - a.T)
        bad = _first_nonzero(diff, _names(self.d, int(lower[1])), _names(self.d, int(lower[2])))
        if bad:
            return ClaimResult(cid, "FAIL", f"[{lower}] - [{upper}]^T has {bad}")
        return ClaimResult(cid, "PASS", f"{a.shape[0] * a.shape[1]} members of [{upper}] equal "
                           f"those of [{lower}] transposed")

    def claim_c21_c12T(self) -> ClaimResult:
        return self._transpose("c21_c12T", "c12", "c21")

    def claim_c32_c23T(self) -> ClaimResult:
        return self._transpose("c32_c23T", "c23", "c32")

    def claim_c13_c31_zero(self) -> ClaimResult:
        a, b = _block(self.d, "c13"), _block(self.d, "c31")
        if 0 in a.shape:
            return ClaimResult("c13_c31_zero", "N/A", f"[c13] is empty ({a.shape[0]} x "
                               f"{a.shape[1]})")
        bad = _first_nonzero(a, _names(self.d, 1), _names(self.d, 3)) or \
            _first_nonzero(b, _names(self.d, 3), _names(self.d, 1))
        if bad:
            return ClaimResult("c13_c31_zero", "FAIL", f"non-zero member {bad}")
        return ClaimResult("c13_c31_zero", "PASS", f"all {2 * a.shape[0] * a.shape[1]} members "
                           "are 0: no spring joins an added mass to a wheel")

    def _diagonal(self, cid: str, name: str, k: int, cond: str = "") -> ClaimResult:
        a = _block(self.d, name)
        if 0 in a.shape:
            return ClaimResult(cid, "N/A", f"[{name}] is empty", cond)
        bad = _first_nonzero(a, _names(self.d, k), _names(self.d, k), skip_diagonal=True)
        if not bad:
            diag = ", ".join(str(a[i, i]) for i in range(min(a.shape[0], 4)))
            more = ", ..." if a.shape[0] > 4 else ""
            return ClaimResult(cid, "PASS", f"{a.shape[0]} x {a.shape[1]}, off-diagonal "
                               f"members 0; diagonal {diag}{more}", cond)
        return ClaimResult(cid, "FAIL", f"off-diagonal member {bad}", cond)

    def claim_c33_diagonal(self) -> ClaimResult:
        return self._diagonal("c33_diagonal", "c33", 3)

    def claim_c11_diagonal(self) -> ClaimResult:
        cond = "for one-point added masses, as in the paper's examples"
        res = self._diagonal("c11_diagonal", "c11", 1, cond)
        multi = [i for i, am in enumerate(self.v.added_masses, 1) if am.kind == "multi_point"]
        if res.status == "FAIL" and multi:
            own = "bounce, roll and pitch" if self.v.spatial else "bounce and pitch"
            return ClaimResult("c11_diagonal", "COND", f"added mass {multi[0]} is multi-point: "
                               f"its mounts couple its own {own}; counter-example "
                               + res.evidence.replace("off-diagonal member ", ""), cond)
        return res

    def claim_unchanged(self) -> ClaimResult:
        if self.prev is None or self.element is None or self.element.kind == "mass":
            why = "the base case" if self.prev is None else "this step adds an added mass"
            return ClaimResult("unchanged", "N/A", why)
        old = self.prev[1]
        if old.n == 0:
            return ClaimResult("unchanged", "N/A", "no added masses: [c11], [c12], [c21] empty")
        bad = []
        for name in ("c11", "c12", "c21"):
            a, b = _block(old, name), _block(self.d, name)
            if a.shape != b.shape:
                bad.append(f"[{name}] was {a.shape}, is {b.shape}")
                continue
            hit = _first_nonzero(b - a, _names(self.d, int(name[1])), _names(self.d, int(name[2])))
            if hit:
                bad.append(f"[{name}] changed by {hit}")
        if bad:
            return ClaimResult("unchanged", "FAIL", "; ".join(bad))
        size = sum(_block(old, k).shape[0] * _block(old, k).shape[1] for k in ("c11", "c12",
                                                                               "c21"))
        return ClaimResult("unchanged", "PASS", f"all {size} members equal those of step "
                           f"{self.recipe['index'] - 1}")

    def claim_absent_n0(self) -> ClaimResult:
        if self.v.n:
            return ClaimResult("absent_n0", "N/A", f"n = {self.v.n}")
        shapes = [self.d.block(k).shape for k in ("c11", "c12", "c21", "c31", "c13")]
        if any(s[0] * s[1] for s in shapes):
            return ClaimResult("absent_n0", "FAIL", f"shapes {shapes}")
        return ClaimResult("absent_n0", "PASS", "n = 0: each has no rows or no columns")

    def claim_absent_m0(self) -> ClaimResult:
        if self.v.m:
            return ClaimResult("absent_m0", "N/A", f"m = {self.v.m}")
        shapes = [self.d.block(k).shape for k in ("c13", "c31", "c32", "c33")]
        if any(s[0] * s[1] for s in shapes):
            return ClaimResult("absent_m0", "FAIL", f"shapes {shapes}")
        return ClaimResult("absent_m0", "PASS", "reduced model: m = 0, each has no rows or no "
                           "columns")

    def claim_m_block_diagonal(self) -> ClaimResult:
        bad = []
        for name in ("m12", "m13", "m21", "m23", "m31", "m32"):
            hit = _first_nonzero(_block(self.d, name), _names(self.d, int(name[1])),
                                 _names(self.d, int(name[2])))
            if hit:
                bad.append(f"[{name}] {hit}")
        if bad:
            return ClaimResult("m_block_diagonal", "FAIL", "; ".join(bad))
        return ClaimResult("m_block_diagonal", "PASS", "[m12], [m13], [m21], [m23], [m31], [m32] "
                           "are zero")

    def claim_m_diagonal(self) -> ClaimResult:
        hit = _first_nonzero(self.d.M, self.d.dof, self.d.dof, skip_diagonal=True)
        if hit:
            return ClaimResult("m_diagonal", "FAIL", f"off-diagonal {hit}")
        return ClaimResult("m_diagonal", "PASS", "diagonal " + ", ".join(
            str(self.d.M[i, i]) for i in range(self.d.M.shape[0])))

    def claim_m_like_c(self) -> ClaimResult:
        bad = [f"[m{i}{j}] {self.d.block(f'm{i}{j}').shape} vs [c{i}{j}] "
               f"{self.d.block(f'c{i}{j}').shape}" for i in (1, 2, 3) for j in (1, 2, 3)
               if self.d.block(f"m{i}{j}").shape != self.d.block(f"c{i}{j}").shape]
        if bad or self.d.M.shape != self.d.C.shape:
            return ClaimResult("m_like_c", "FAIL", "; ".join(bad) or "M and C differ in size")
        return ClaimResult("m_like_c", "PASS", f"M {self.d.M.shape[0]} x {self.d.M.shape[1]}, "
                           "every [m_ij] the size of [c_ij]")

    def claim_b_like_c(self) -> ClaimResult:
        import sympy

        C, Kh = sympy.Matrix(self.d.C), sympy.Matrix(self.d.Kh)
        subs = _damper_for_spring(C.free_symbols | Kh.free_symbols)
        bad = _first_nonzero(C.xreplace(subs) - sympy.Matrix(self.d.B), self.d.dof, self.d.dof)
        bad_h = _first_nonzero(Kh.xreplace(subs) - sympy.Matrix(self.d.Bh), self.d.dof,
                               self.d.inputs)
        if bad or bad_h:
            return ClaimResult("b_like_c", "FAIL", f"B - C(dampers) has {bad or bad_h}")
        pairs = ", ".join(f"{a}->{b}" for a, b in sorted(subs.items(), key=lambda t: str(t[0]))[:6])
        return ClaimResult("b_like_c", "PASS", f"C with {pairs}{', ...' if len(subs) > 6 else ''}"
                           f" ({len(subs)} symbols) equals B entry by entry; Kh likewise Bh")

    def claim_formal_derived(self) -> ClaimResult:
        from ..derive.crosscheck import compare

        report = compare(self.f, self.d)
        if report.agree:
            return ClaimResult("formal_derived", "PASS", f"{sum(report.compared.values())} "
                               "entries of M, B, C, Kh, Bh, F agree exactly")
        m = report.mismatches[0]
        return ClaimResult("formal_derived", "FAIL", f"{len(report.mismatches)} differ, e.g. "
                           f"{m.matrix}[{m.row}, {m.col}] formal {m.formal}, derived {m.derived}")

    def claim_increment(self) -> ClaimResult:
        if self.prev is None:
            return ClaimResult("increment", "N/A", "the base case")
        if self.element.kind == "unsprung":
            return ClaimResult("increment", "N/A", "this step changes the model (new wheel DOF "
                               "for every axle), it adds no single element")
        el = self.element
        closed = closed_form_increment(self.v, el.kind, el.index)
        own = element_symbols(self.v, el.kind, el.index)
        pv, pd, pf = self.prev
        keys_new, keys_old = coordinate_keys(self.v), coordinate_keys(pv)
        old_d, old_f = _embed(pd, keys_old, self.d, keys_new), _embed(pf, keys_old, self.f,
                                                                      keys_new)
        bad, extra = [], set()
        for name in _MATS:
            cols = self.v.dof if name in _SQUARE else self.v.inputs
            extra |= closed[name].free_symbols - own
            for who, new, old in (("derived", self.d, old_d), ("formal", self.f, old_f)):
                delta = sympy_matrix(new.matrix(name)) - old[name]
                hit = _first_nonzero(delta - closed[name], self.v.dof, cols)
                if hit:
                    bad.append(f"{who} Δ{name} - closed form: {hit}")
        if bad or extra:
            return ClaimResult("increment", "FAIL", "; ".join(bad) or
                               f"closed form uses {sorted(map(str, extra))}")
        used = sorted({str(s) for name in _MATS for s in closed[name].free_symbols})
        what = f"axle {el.index}" if el.kind == "axle" else f"added mass {el.index}"
        return ClaimResult("increment", "PASS", f"ΔM, ΔB, ΔC, ΔKh, ΔBh derived = assembled = "
                           f"closed form of {what}, in {', '.join(used)} only")


def sympy_matrix(mat):
    import sympy

    return sympy.Matrix(mat)


# -- the walk ---------------------------------------------------------------------------------


def _route(axles: tuple[int, int], added: tuple[int, int], unsprung: str) -> list[dict]:
    """The sequence of (axles, added, unsprung) with what each step adds."""
    lo_a, hi_a = axles
    lo_m, hi_m = added
    start_unsprung = unsprung == "yes"
    steps = [{"axles": lo_a, "added": lo_m, "unsprung": start_unsprung, "element": None}]
    for k in range(lo_m + 1, hi_m + 1):
        steps.append({"axles": lo_a, "added": k, "unsprung": start_unsprung,
                      "element": _Element("mass", k)})
    if unsprung == "both":
        steps.append({"axles": lo_a, "added": hi_m, "unsprung": True,
                      "element": _Element("unsprung")})
    for k in range(lo_a + 1, hi_a + 1):
        new_number = [j for j in axle_order(k) if j not in axle_order(k - 1)][0]
        steps.append({"axles": k, "added": hi_m, "unsprung": steps[-1]["unsprung"],
                      "element": _Element("axle", new_number)})
    return steps


def _paper_reference(r: dict) -> str:
    if r["model"] != "spatial" or r["kind"] != "one_point":
        return ""
    if r["axles"] == 2 and r["added"] == 0 and not r["unsprung"]:
        return "eq. (5)"
    if r["axles"] == 2 and r["added"] == 2 and not r["unsprung"]:
        return "eq. (6)"
    if r["axles"] == 4 and r["added"] == 2 and r["unsprung"]:
        return "eqs. (7)-(9)"
    return ""


def walk(*, axles: tuple[int, int] = (2, 4), added: tuple[int, int] = (0, 2),
         kind: str = "one_point", unsprung: str = "both", model: str = "spatial"
         ) -> InductionReport:
    """Walk the paper's sequence of vehicles and check its claims at every step.

    Parameters
    ----------
    axles : (int, int), optional
        First and last axle count, 2 <= lo <= hi <= 6 (default 2 to 4: 4 to 8 wheels).
    added : (int, int), optional
        First and last number of added masses, 0 <= lo <= hi <= 4 (default 0 to 2).
    kind : {"one_point", "multi_point"}, optional
        The kind of every added mass.
    unsprung : {"both", "yes", "no"}, optional
        ``"both"`` (default): start in the reduced model and add the unsprung
        masses before the axles (the paper's route, eqs. 5 -> 6 -> 7-9);
        ``"yes"`` or ``"no"``: one model throughout.
    model : {"spatial", "plane"}, optional

    Returns
    -------
    InductionReport
        ``ok`` is False when a claim that should hold fails.

    Raises
    ------
    InputError
        A range or an option out of bounds.
    """
    from ..derive.assembly import assemble
    from ..derive.crosscheck import in_paper_symbols
    from ..derive.energy import derive_system
    from ..derive.parameters import parameters

    lo_a, hi_a = axles
    lo_m, hi_m = added
    if not 2 <= lo_a <= hi_a <= 6:
        raise InputError(f"--axles: need 2 <= LO <= HI <= 6, got {lo_a}..{hi_a}")
    if not 0 <= lo_m <= hi_m <= len(_SEATS):
        raise InputError(f"--added: need 0 <= LO <= HI <= {len(_SEATS)}, got {lo_m}..{hi_m}")
    if unsprung not in ("both", "yes", "no"):
        raise InputError(f"--unsprung: expected yes, no or both, got {unsprung!r}")
    if model not in ("spatial", "plane"):
        raise InputError(f"--model: expected spatial or plane, got {model!r}")
    if kind not in ("one_point", "multi_point"):
        raise InputError(f"--kind: expected one_point or multi_point, got {kind!r}")
    per = 2 if model == "spatial" else 1
    settings = {"axles": [lo_a, hi_a], "added": [lo_m, hi_m], "kind": kind,
                "unsprung": unsprung, "model": model,
                "wheels": " -> ".join(str(per * k) for k in range(lo_a, hi_a + 1)),
                "added_range": " -> ".join(str(k) for k in range(lo_m, hi_m + 1))}
    steps: list[Step] = []
    previous = None
    for index, r in enumerate(_route(axles, added, unsprung), start=1):
        recipe = {**r, "kind": kind, "model": model, "index": index}
        v = generic_vehicle(r["axles"], r["added"], kind=kind, unsprung=r["unsprung"],
                            model=model)
        formal = assemble(v, symbolic=True)
        # the energies' matrices, written in the paper's symbols (c_j = c_Sigma of eq. 1, ...)
        derived = in_paper_symbols(derive_system(v, symbolic=True),
                                   parameters(v, symbolic=True))
        el = r["element"]
        checker = _Checker(v, derived, formal, recipe, previous, el)
        changes, new_dof, new_inputs, renamed = (), (), (), ()
        if previous is not None:
            changes, new_dof, new_inputs, renamed = _changes(previous[0], previous[1], v, derived)
        wheels = per * r["axles"]
        label = (f"{wheels} wheels, {r['added']} {kind.replace('_', '-')} added mass"
                 f"{'es' if r['added'] != 1 else ''}, "
                 + ("unsprung masses" if r["unsprung"] else "reduced model"))
        steps.append(Step(index, label, _describe(el, v), v, derived, formal, changes, new_dof,
                          new_inputs, renamed, checker.all(), _paper_reference(recipe)))
        previous = (v, derived, formal)
    return InductionReport(tuple(steps), settings)


def _describe(el: _Element | None, v: Vehicle) -> str:
    if el is None:
        return ""
    if el.kind == "unsprung":
        return "the unsprung masses (a wheel DOF under each spring; c_j is now the wheel rate, " \
               "no longer c_Σ of eq. 1)"
    if el.kind == "axle":
        ax = next(a for a in v.axles if a.number == el.index)
        where = "ahead of" if ax.x >= 0 else "behind"
        pos = [a.number for a in v.axles].index(el.index) + 1
        return f"axle {el.index} ({where} the CG, listed {_ordinal(pos)})"
    am = v.added_masses[el.index - 1]
    return f"added mass {el.index} ({am.name}, {am.kind.replace('_', '-')})"


def _ordinal(k: int) -> str:
    suffix = "th" if 10 <= k % 100 <= 20 else {1: "st", 2: "nd", 3: "rd"}.get(k % 10, "th")
    return f"{k}{suffix}"


def _changes(old_v: Vehicle, old: LinearSystem, new_v: Vehicle, new: LinearSystem):
    """The increment of the derived matrices, entry by entry, with the new and moved rows."""
    import sympy

    ko, kn = coordinate_keys(old_v), coordinate_keys(new_v)
    embedded = _embed(old, ko, new, kn)
    old_rows = set(ko[0])
    old_cols = set(ko[1])
    out = []
    for name in _MATS:
        delta = sympy.Matrix(new.matrix(name)) - embedded[name]
        square = name in _SQUARE
        cols = new.dof if square else new.inputs
        ckeys = kn[0] if square else kn[1]
        for i in range(delta.shape[0]):
            bi = new.block_index(i)
            for j in range(delta.shape[1]):
                if square:
                    bj = new.block_index(j)
                    # show blocks 11, 12, 13, 22, 32, 33: the others are their transposes
                    if (bi, bj) in ((2, 1), (2, 3), (3, 1)) or (bi == bj and j < i):
                        continue
                d = sympy.expand(delta[i, j])
                if d == 0:
                    continue
                is_new = kn[0][i] not in old_rows or ckeys[j] not in (old_rows if square
                                                                       else old_cols)
                was = embedded[name][i, j]
                kind = "new" if is_new else ("loses" if sympy.expand(d + was) == 0 else "gains")
                out.append(Change(name, new.block_name(name, i, j), new.dof[i], cols[j], kind,
                                  d, was))
    new_dof = tuple(n for n, k in zip(new.dof, kn[0], strict=True) if k not in old_rows)
    new_inputs = tuple(n for n, k in zip(new.inputs, kn[1], strict=True) if k not in old_cols)
    old_name = dict(zip(ko[0], old.dof, strict=True))
    renamed = tuple((old_name[k], n) for n, k in zip(new.dof, kn[0], strict=True)
                    if k in old_name and old_name[k] != n)
    return tuple(out), new_dof, new_inputs, renamed
