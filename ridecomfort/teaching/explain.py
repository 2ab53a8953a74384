"""The block layout of a vehicle's M, B, C and where each member comes from.

A teaching view of the paper's eqs. (4) and (10): the coordinates are split
into three blocks (1: the n added-mass DOF, 2: the p body DOF, 3: the m wheel
DOF), so each matrix is a 3 x 3 grid of submatrices ``[c11] ... [c33]`` with
the paper's sizes ``[c11] = [n, n]``, ``[c12] = [n, p]``, ... and
``C [n+p+m, n+p+m]``.  :func:`explain` says which element gives which rows,
shows each non-zero submatrix of M, B and C symbolically (CONTRACT.md section 6
symbols), and traces every member back to an element of the vehicle.

Provenance is read from the symbols and the formal side's parameter table
(:mod:`ridecomfort.teaching.elements`): every term of an expanded member
holds exactly one rate symbol, and the table says which element's it is
(``cc2*eY2`` comes from the spring ``cc2`` of added mass 2, at the lever
``eY2``), with the vehicle's own names ("driver seat").

Display: :class:`Explanation` renders as text, Markdown and LaTeX, and in
Jupyter as HTML (``_repr_html_``) or LaTeX (``_repr_latex_``), by the
functions of :mod:`ridecomfort.teaching.explain_render`; the HTML page is
:func:`ridecomfort.teaching.html.explain_page`.  The renderers of a whole
:class:`~ridecomfort.model.system.LinearSystem` are in :mod:`ridecomfort.io.formats`.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property
from typing import Any

from ..exceptions import InputError, UnknownNameError
from ..model.system import LinearSystem
from ..model.vehicle import Vehicle
from . import explain_render as _render
from .elements import (
    RATE_KINDS,
    Coordinate,
    SymbolRole,
    Term,
    attribute,
    coordinates,
    symbol_names,
    symbol_table,
    terms,
)
from .explain_render import BLOCKS

__all__ = [
    "SymbolRole",
    "Coordinate",
    "Term",
    "Entry",
    "Submatrix",
    "Explanation",
    "symbol_table",
    "attribute",
    "explain",
    "BLOCK_NAMES",
    "RATE_KINDS",
]

#: The paper's submatrix names of M, B and C: ``m11`` ... ``c33``.
BLOCK_NAMES = tuple(f"{mat}{i}{j}" for mat in "mbc" for i, j in BLOCKS)


@dataclass(frozen=True)
class Entry:
    """A non-zero member of a submatrix: row and column DOF names, value, terms."""

    row: str
    col: str
    value: Any
    terms: tuple[Term, ...]


@dataclass(frozen=True)
class Submatrix:
    """One of the paper's submatrices ``[c22]``, ``[m11]``, ``[b32]`` ...

    Attributes
    ----------
    name : str
        ``"c22"``.
    matrix : str
        ``"M"``, ``"B"`` or ``"C"``.
    value : sympy.ImmutableMatrix
    rows, cols : tuple of str
        DOF names.
    entries : tuple of Entry
        The non-zero members; of a diagonal block only those on or above the
        diagonal (the block is symmetric).
    transpose_of : str or None
        ``"c12"`` for ``[c21]`` when ``[c21] = [c12]ᵀ``.
    """

    name: str
    matrix: str
    value: Any
    rows: tuple[str, ...]
    cols: tuple[str, ...]
    entries: tuple[Entry, ...]
    transpose_of: str | None = None

    @property
    def shape(self) -> tuple[int, int]:
        return (len(self.rows), len(self.cols))

    def by_element(self) -> list[tuple[str, list[tuple[Entry, Any]]]]:
        """Each element's share of each member, in first-seen order.

        Returns a list of ``(source, [(entry, share), ...])`` where `share` is
        the sum of the entry's terms that come from that element.
        """
        import sympy

        groups: dict[str, dict[tuple[str, str], list]] = {}
        entries: dict[tuple[str, str], Entry] = {}
        for e in self.entries:
            entries[e.row, e.col] = e
            for t in e.terms:
                groups.setdefault(t.source, {}).setdefault((e.row, e.col), []).append(t.value)
        return [(source, [(entries[key], sympy.Add(*values)) for key, values in shares.items()])
                for source, shares in groups.items()]


@dataclass(frozen=True, eq=False)
class Explanation:
    """The block layout of a vehicle and its M, B, C submatrices with provenance.

    Build it with :func:`explain`.  Render with :meth:`to_text`,
    :meth:`to_markdown`, :meth:`to_latex`; Jupyter shows :meth:`_repr_html_`.

    Attributes
    ----------
    name, model : str
    unsprung : bool
    n, p, m : int
        Block sizes (paper eq. 4): added-mass DOF, body DOF, wheel DOF.
    coordinates : tuple of Coordinate
    symbols : dict of sympy.Symbol to SymbolRole
    system : LinearSystem
        The symbolic system explained (formal assembly unless told otherwise).
    submatrices : tuple of Submatrix
        The non-zero submatrices of M, B, C, in that order, row by row.
    """

    name: str
    model: str
    unsprung: bool
    n: int
    p: int
    m: int
    coordinates: tuple[Coordinate, ...]
    symbols: dict
    system: LinearSystem
    submatrices: tuple[Submatrix, ...]
    vehicle: Vehicle
    only: tuple[str, ...] = ()

    @property
    def n_dof(self) -> int:
        return self.n + self.p + self.m

    @cached_property
    def names(self) -> dict:
        """Each symbol's LaTeX as the paper writes it, from the parameter table."""
        return symbol_names(self.symbols)

    def submatrix(self, name: str) -> Submatrix:
        """A non-zero submatrix by the paper's name.

        Raises
        ------
        UnknownNameError
            (also a KeyError) `name` is zero or empty for this vehicle.
        """
        for s in self.submatrices:
            if s.name == str(name).lower():
                return s
        raise UnknownNameError(f"submatrix: {name!r} is zero or empty for this vehicle; non-zero: "
                       f"{', '.join(s.name for s in self.submatrices)}")

    def zero_blocks(self, matrix: str) -> list[str]:
        """Names of the submatrices of `matrix` that have entries, all zero."""
        nonzero = {s.name for s in self.submatrices}
        sizes = {1: self.n, 2: self.p, 3: self.m}
        return [f"{matrix.lower()}{i}{j}" for i, j in BLOCKS
                if sizes[i] and sizes[j] and f"{matrix.lower()}{i}{j}" not in nonzero]

    def empty_blocks(self) -> list[str]:
        """Names of the submatrices with no entries (a block size is 0)."""
        sizes = {1: self.n, 2: self.p, 3: self.m}
        return [f"c{i}{j}" for i, j in BLOCKS if not (sizes[i] and sizes[j])]

    def shown(self) -> tuple[Submatrix, ...]:
        """The submatrices to show (all non-zero ones, or those named in `only`)."""
        if not self.only:
            return self.submatrices
        return tuple(s for s in self.submatrices if s.name in self.only)

    def shown_as_transpose(self, s: Submatrix) -> bool:
        """Show `s` as the transpose of a block shown above it."""
        return s.transpose_of is not None and any(t.name == s.transpose_of for t in self.shown())

    def by_element(self, s: Submatrix) -> list[tuple[str, list[tuple[Entry, Any]]]]:
        """The members of `s` grouped by element, in the order of the symbol table."""
        order = {r.source: k for k, r in enumerate(self.symbols.values())}
        return sorted(s.by_element(), key=lambda g: order.get(g[0], len(order)))


    # -- the forms (explain_render) ---------------------------------------------------
    def layout_lines(self) -> list[str]:
        """The block layout: n, p, m and which element gives which rows."""
        return _render.layout_lines(self)

    def grid_lines(self) -> list[str]:
        """The 3 x 3 grid of submatrices with their sizes (paper's size table)."""
        return _render.grid_lines(self)

    def symbol_lines(self) -> list[str]:
        """Each element with its symbols (CONTRACT.md section 6)."""
        return _render.symbol_lines(self)

    def submatrix_lines(self, s: Submatrix) -> list[str]:
        """One submatrix as text, its members by element."""
        return _render.submatrix_lines(self, s)

    def to_text(self) -> str:
        """The explanation as plain text."""
        return _render.text(self)

    def to_markdown(self) -> str:
        """The explanation as Markdown with LaTeX math (renders in a notebook)."""
        return _render.markdown(self)

    def to_latex(self) -> str:
        """The explanation as a LaTeX fragment (amsmath), ready for a paper."""
        return _render.latex(self)

    def _repr_latex_(self) -> str:
        return _render.repr_latex(self)

    def _repr_html_(self) -> str:
        return _render.repr_html(self)


def explain(vehicle: Vehicle, *, method: str = "formal",
            only: tuple[str, ...] | list[str] = ()) -> Explanation:
    """The block layout and the traced submatrices of a vehicle's M, B, C.

    Parameters
    ----------
    vehicle : Vehicle
    method : {"formal", "lagrange"}, optional
        Whose matrices to show: the paper's block assembly (default) or the
        energy derivation.  They agree (``ridecomfort check``).
    only : str or sequence of str, optional
        Show only these submatrices (``("c22", "c32")``, or one name); default all
        non-zero ones.

    Returns
    -------
    Explanation

    Raises
    ------
    InputError
        `method` is not known, or `only` names no submatrix of the paper.

    Examples
    --------
    >>> from ridecomfort.examples import load_example
    >>> ex = explain(load_example("paper-4-wheel"), only=["c12"])
    >>> [t.source for t in ex.submatrix("c12").entries[0].terms]
    ['spring cc1 of added mass 1 (driver seat)']
    """
    import sympy

    if method == "formal":
        from ..derive.assembly import assemble

        system = assemble(vehicle, symbolic=True)
    elif method == "lagrange":
        from ..derive.energy import derive_system

        system = derive_system(vehicle, symbolic=True)
    else:
        raise InputError(f"method: expected 'formal' or 'lagrange', got {method!r}")
    if isinstance(only, str):   # one name, not its letters
        only = (only,)
    only = tuple(str(o).lower() for o in only)
    for o in only:
        if o not in BLOCK_NAMES:
            raise InputError(f"only: expected submatrix names like c22, m11 or b32, got {o!r}")
    table = symbol_table(vehicle)
    subs: list[Submatrix] = []
    for mat in ("M", "B", "C"):
        full = system.matrix(mat)
        for i, j in BLOCKS:
            ri, cj = system.block_slice(i), system.block_slice(j)
            if ri.stop == ri.start or cj.stop == cj.start:
                continue
            value = sympy.ImmutableMatrix(full[ri, cj]).applyfunc(sympy.expand)
            if value.is_zero_matrix:
                continue
            rows, cols = system.dof[ri], system.dof[cj]
            transpose_of = None
            if i > j:
                upper = sympy.ImmutableMatrix(full[cj, ri])
                if (value - upper.T).applyfunc(sympy.expand).is_zero_matrix:
                    transpose_of = f"{mat.lower()}{j}{i}"
            entries = []
            for r in range(value.shape[0]):
                for c in range(value.shape[1]):
                    if i == j and c < r:
                        continue
                    if value[r, c] != 0:
                        entries.append(Entry(rows[r], cols[c], value[r, c],
                                             terms(value[r, c], table)))
            subs.append(Submatrix(f"{mat.lower()}{i}{j}", mat, value, rows, cols,
                                  tuple(entries), transpose_of))
    return Explanation(vehicle.name, vehicle.model, vehicle.unsprung, vehicle.n, vehicle.p,
                       vehicle.m, coordinates(vehicle), table, system, tuple(subs), vehicle,
                       only)

