"""What one step of the induction adds: the increment entry by entry, and its closed form.

The induction step in general.  T, Π and R are sums over the elements
(CONTRACT.md section 5), each term a quadratic form in the coordinates that
one element touches, so adding an element (an axle, an added mass) adds
exactly its own terms to M, B, C, Kh, Bh.  The formal side writes the same
thing as the paper does: each element places its members by the block rules
of :mod:`ridecomfort.derive.assembly`, and a matrix is the sum of its
elements' members.

:func:`closed_form_increment` reads the new element's members off the formal
side itself: it assembles the vehicle symbolically and keeps, of every
member, the terms whose rate is the element's (the rate names the element:
:func:`ridecomfort.teaching.elements.attribute`, from the parameter table).
So the closed form is the block rules' own, not a third copy of them (the
rules are written in :mod:`ridecomfort.derive.assembly`'s code and its
docstring): an axle gives ``Δ[c22] = 2 c_j [[1, 0, x_j], [0, b_j², 0], [x_j,
0, x_j²]]``, new rows ``-c_j [1, ∓b_j, x_j]`` of ``[c32]``, a new diagonal
``c_j + cg_j`` of ``[c33]``; an added mass ``Σ_k cc_k v_k v_kᵀ``, ``-Σ_k cc_k
v_k u_kᵀ``, ``Σ_k cc_k u_k u_kᵀ`` for ``[c11]``, ``[c12]``, ``[c22]``.

Beyond the paper (issue 14) the same holds for an anti-roll bar (``ks_j``:
``ks_j t tᵀ`` with its twist ``t``), a solid axle (its springs at ±s_j between
body and beam, its tires at ±b_j) and a mass carried by a mass (its spring
between its own z and its carrier's point): :func:`closed_form_increment`
writes them out.  A solid axle's step replaces the axle's independent
wheels, so its increment is the beam's members minus the wheels' members.

An element's *own symbols* (:func:`element_symbols`) are those the parameter
table gives it (the symbols of its records: an axle's, a mass's with its
mounts, a bar's rate) and the geometry of what it attaches to where it has
none of its own (:data:`ridecomfort.teaching.elements.ATTACHED`): a bar's
lever arm is its axle's track, so ``b_j`` is the bar's.  A carried mass
needs nothing of its carrier (its position is measured from the carrier's
CG, and the carrier's coordinates are the motion of that CG), and the walk
checks that its closed form has none of the carrier's symbols.

What the walk then proves at each step (claim ``increment``): the closed
form is in the new element's symbols alone (checked against the parameter
table), and the increment of the *derived* matrices (the energy side, in
the paper's symbols) equals it exactly, as does the increment of the
assembled ones.  The parameters are free symbols, so the identity holds for
every value of them; since nothing of the rest of the vehicle enters it, for
every vehicle the element can be added to.  With the base case (formal =
derived at the first step) that is the induction.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

from ..exceptions import InputError
from ..model.system import MATRIX_NAMES, LinearSystem
from ..model.vehicle import Vehicle
from .elements import own_symbols, symbol_table, terms
from .sequence import SQUARE, coordinate_keys, embed, removed_keys

__all__ = ["Change", "changes", "closed_form_increment", "element_symbols", "owners"]


@dataclass(frozen=True)
class Change:
    """One entry of an increment.

    ``kind`` is ``"new"`` (a new row or column), ``"gains"`` (an old member
    gains the terms `delta`), ``"loses"`` (an old member `old` becomes 0) or
    ``"removed"`` (a member of a coordinate the step removes, `old`: a solid
    axle's step removes its wheels; `row`, `col` and `block` are the old system's).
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
        if self.kind == "removed":
            return f"{where} removed (was {self.old})"
        return f"{where} += {self.delta}"


def changes(old_v: Vehicle, old: LinearSystem, new_v: Vehicle, new: LinearSystem):
    """The increment of the matrices, entry by entry, with the new, moved and removed rows.

    Returns
    -------
    (tuple of Change, new DOF, new inputs, renamed (old name, new name) pairs, removed DOF)
        The changes of the blocks on and above the diagonal (11, 12, 13, 22,
        32, 33: the others are their transposes) and of Kh, Bh; then the
        members of the coordinates the step removes (kind ``"removed"``).
    """
    import sympy

    ko, kn = coordinate_keys(old_v), coordinate_keys(new_v)
    gone = removed_keys(ko, kn)
    embedded = embed(old, ko, new, kn, removed=gone)
    old_rows = set(ko[0])
    old_cols = set(ko[1])
    out = []
    for name in MATRIX_NAMES:
        delta = sympy.Matrix(new.matrix(name)) - embedded[name]
        square = name in SQUARE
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
    out += _removed(old, ko, gone)
    new_dof = tuple(n for n, k in zip(new.dof, kn[0], strict=True) if k not in old_rows)
    new_inputs = tuple(n for n, k in zip(new.inputs, kn[1], strict=True) if k not in old_cols)
    old_name = dict(zip(ko[0], old.dof, strict=True))
    renamed = tuple((old_name[k], n) for n, k in zip(new.dof, kn[0], strict=True)
                    if k in old_name and old_name[k] != n)
    return tuple(out), new_dof, new_inputs, renamed, tuple(old_name[k] for k in gone)


def _removed(old: LinearSystem, keys: tuple, gone: tuple) -> list[Change]:
    """The old members in the rows of the removed coordinates (on and above the diagonal of
    each block, as :func:`changes` lists them; the column of a removed coordinate in another
    row is the transpose of one of these)."""
    if not gone:
        return []
    at = {k: i for i, k in enumerate(keys[0])}
    rows = sorted(at[k] for k in gone)
    out = []
    for name in MATRIX_NAMES:
        mat = old.matrix(name)
        square = name in SQUARE
        cols = old.dof if square else old.inputs
        for i in rows:
            for j in range(mat.shape[1]):
                if square and j < i and j in rows:
                    continue
                if mat[i, j] != 0:
                    out.append(Change(name, old.block_name(name, i, j), old.dof[i], cols[j],
                                      "removed", -mat[i, j], mat[i, j]))
    return out


# -- the closed form of one element ------------------------------------------------------------


def owners(vehicle: Vehicle) -> tuple[tuple, ...]:
    """The elements a step can add to `vehicle`, as owner keys: ``("axle", 3)``, ``("bar", 1)``,
    ``("mass", 1)``."""
    return _known(symbol_table(vehicle))


def _known(table: dict) -> tuple[tuple, ...]:
    return tuple(dict.fromkeys(r.owner for r in table.values() if r.owner[0] != "body"))


def _owner(kind: Any, index: Any, table: dict) -> tuple:
    """The owner key ``(kind, index)``, checked against the vehicle's symbol table."""
    known = _known(table)
    kinds = tuple(dict.fromkeys(k for k, _ in known))
    if kind not in kinds:
        raise InputError("kind: expected " + " or ".join(repr(k) for k in kinds)
                         + f", got {kind!r}")
    if (kind, index) not in known:
        have = ", ".join(str(i) for k, i in known if k == kind)
        raise InputError(f"index: expected one of {have} (the {kind} elements of this "
                         f"vehicle), got {index!r}")
    return (kind, index)


def element_symbols(vehicle: Vehicle, kind: str, index: int) -> frozenset:
    """The own symbols (CONTRACT.md section 6) of axle `index`, its bar, or added mass `index`.

    From the parameter table (:func:`ridecomfort.teaching.elements.own_symbols`):
    the symbols its owner column gives the element, a multi-point mass's mounts
    included, and the geometry it attaches to (a bar: its axle's half track).

    Raises
    ------
    InputError
        `kind` is not an element kind of the vehicle, or it has no such `index`.

    Examples
    --------
    >>> from ridecomfort.teaching.sequence import generic_vehicle
    >>> sorted(map(str, element_symbols(generic_vehicle(2, 0, bars=(2,)), "bar", 2)))
    ['b2', 'ks2']
    """
    table = symbol_table(vehicle)
    return own_symbols(table, _owner(kind, index, table))


def closed_form_increment(vehicle: Vehicle, kind: str, index: int) -> dict:
    """The increment of M, B, C, Kh, Bh that axle, bar or added mass `index` brings.

    The members the formal side's block rules give that element
    (:func:`ridecomfort.derive.assembly.assemble`, symbolic): of each member of
    `vehicle` (which contains the element), the terms whose rate symbol is
    the element's (:func:`ridecomfort.teaching.elements.attribute`).  With the
    body gradient ``u(x, y) = [1, -y, x]`` of a point (plane ``[1, x]``) the
    rules give, for axle number j at x_j (``a_j`` or ``-a_j``) with wheels at
    y = ±b_j::

        Δ[c22] = c_j Σ_w u_w u_wᵀ = 2 c_j [[1, 0, x_j], [0, b_j², 0], [x_j, 0, x_j²]]
        new rows of [c32] (with unsprung masses): -c_j u_wᵀ;   [c23] = [c32]ᵀ
        new diagonal of [c33]: c_j + cg_j;   Δ[m33]: mu_j
        new columns of Kh: cg_j at the wheel's row (reduced model: c_j u_w at the body rows)

    for added mass i, springs (one-point: one spring cc_i at its CG) at
    offsets (dx_k, dy_k) from its CG, own gradient ``v_k = [1, -dy_k, dx_k]``
    (one-point ``[1]``) and body gradient ``u_k = u(eX_i + dx_k, eY_i + dy_k)``::

        new [c11] block: Σ_k cc_k v_k v_kᵀ;  new rows of [c12]: -Σ_k cc_k v_k u_kᵀ
        Δ[c22] = Σ_k cc_k u_k u_kᵀ;          Δ[m11]: m_i (Ixa_i, Iya_i)

    and beyond the paper (issue 14; CONTRACT.md section 5):

    - the anti-roll bar of axle j (kind ``"bar"``), rate ks_j, resists the twist
      ``t·q``: on independent wheels ``t = e_roll + (e_wL - e_wR)/(2 b_j)``, so
      ``ΔC = ks_j t tᵀ``: ks_j in [c22] roll-roll, ``ks_j/(2 b_j)`` and
      ``-ks_j/(2 b_j)`` in [c23] at (roll, wL), (roll, wR), ``ks_j/(4 b_j²)
      [[1, -1], [-1, 1]]`` in [c33] (its off-diagonal member couples the wheels);
      in the reduced model ``t = e_roll`` in C and ``-ks_j/(2 b_j) [1, -1]`` in
      the roll row of Kh; on a solid axle ``t = e_roll - e_beamroll``;
    - a solid axle j (kind ``"axle"``), beam bounce z_a and roll φ_a, springs at
      y = ±s_j with beam gradient ``g_± = [1, ∓s_j]``, tires at ±b_j with
      ``h_± = [1, ∓b_j]``: ``Δ[c22] = 2 c_j [[1, 0, x_j], [0, s_j², 0], [x_j, 0,
      x_j²]]``, [c32] ``-c_j Σ_± g_± u_±ᵀ`` (``-2 c_j`` at (z_a, z), ``-2 c_j x_j``
      at (z_a, pitch), ``-2 c_j s_j²`` at (φ_a, roll)), [c33] ``diag(2 c_j + 2 cg_j,
      2 c_j s_j² + 2 cg_j b_j²)``, [m33] ``diag(mb_j, Ib_j)``, Kh ``cg_j h_±`` in the
      beam's rows;
    - a mass i carried by added mass c (kind ``"mass"``): as on the body, with the
      carrier's own gradient in place of the body's (``[1, -eY_i, eX_i]`` in the
      carrier's z, roll, pitch; a one-point carrier's ``[1]``): its [c11] block,
      the coupling ``-cc_i u`` between its row and the carrier's rows in [c11],
      ``cc_i u uᵀ`` in the carrier's block, and no row of [c12].

    B is the same with the dampers (k_j, kg_j, bc; a bar has none); zero elsewhere.

    Parameters
    ----------
    vehicle : Vehicle
    kind : {"axle", "bar", "mass"}
        An owner kind of the vehicle's symbol table.
    index : int
        The axle's ``number`` (an axle, its bar), or the added mass's 1-based index.

    Returns
    -------
    dict of str to sympy.Matrix
        ``"M"``, ``"B"``, ``"C"``, ``"Kh"``, ``"Bh"`` at `vehicle`'s coordinates.

    Raises
    ------
    InputError
        `kind` or `index` names no element of `vehicle`.

    Examples
    --------
    >>> from ridecomfort.teaching.sequence import generic_vehicle
    >>> v = generic_vehicle(2, 1, unsprung=False)
    >>> closed_form_increment(v, "mass", 1)["C"][0, :]
    Matrix([[cc1, -cc1, cc1*eY1, -cc1*eX1]])
    >>> bar = closed_form_increment(generic_vehicle(2, 0, bars=(1,)), "bar", 1)["C"]
    >>> bar[3:5, 3:5]
    Matrix([
    [ ks1/(4*b1**2), -ks1/(4*b1**2)],
    [-ks1/(4*b1**2),  ks1/(4*b1**2)]])
    """
    import sympy

    from ..derive.assembly import assemble

    table = symbol_table(vehicle)
    owner = _owner(kind, index, table)
    formal = assemble(vehicle, symbolic=True)

    def own(value: Any) -> Any:
        return sympy.Add(*[t.value for t in terms(value, table)
                           if t.rate is not None and t.rate.owner == owner])

    return {name: sympy.Matrix(formal.matrix(name)).applyfunc(own) for name in MATRIX_NAMES}
