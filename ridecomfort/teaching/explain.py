"""The block layout of a vehicle's M, B, C and where each member comes from.

A teaching view of the paper's eqs. (4) and (10): the coordinates are split
into three blocks (1: the n added-mass DOF, 2: the p body DOF, 3: the m wheel
DOF), so each matrix is a 3 x 3 grid of submatrices ``[c11] ... [c33]`` with
the paper's sizes ``[c11] = [n, n]``, ``[c12] = [n, p]``, ... and
``C [n+p+m, n+p+m]``.  :func:`explain` says which element gives which rows,
shows each non-zero submatrix of M, B and C symbolically (CONTRACT.md section 6
symbols), and traces every member back to an element of the vehicle.

Provenance is read from the symbols alone.  Each energy term of CONTRACT.md
section 5 belongs to one element (a suspension spring, a tire, a seat spring,
a mount, a mass), so every term of an expanded matrix entry holds exactly one
*rate* symbol (a stiffness, a damping or an inertia) and any number of
*geometry* symbols (positions, half tracks, offsets).  The rate symbol names
the element: ``cc2*eY2`` comes from the spring ``cc2`` of added mass 2, at the
lever ``eY2``.  The symbol table is built from
:func:`ridecomfort.derive.parameters.parameters`, element by element, so it knows
the vehicle's own names ("driver seat").

Display: :class:`Explanation` renders as text, Markdown and LaTeX, and in
Jupyter as HTML (``_repr_html_``) or LaTeX (``_repr_latex_``).
The renderers of a whole :class:`~ridecomfort.model.system.LinearSystem`
(:func:`~ridecomfort.io.formats.system_html`,
:func:`~ridecomfort.io.formats.system_latex_display`) are in
:mod:`ridecomfort.io.formats`.
"""

from __future__ import annotations

import html
import re
import textwrap
from dataclasses import dataclass
from typing import Any

from ..io.formats import html_matrix, latex_bmatrix, latex_expr, latex_name, latex_text
from ..model.system import LinearSystem
from ..model.vehicle import Vehicle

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
]

#: Kinds of symbol: a rate names the element a term comes from.
RATE_KINDS = ("stiffness", "damping", "inertia")
_MATRIX_TITLES = {"M": "inertia matrix M", "B": "damping matrix B", "C": "stiffness matrix C"}
_BLOCKS = ((1, 1), (1, 2), (1, 3), (2, 1), (2, 2), (2, 3), (3, 1), (3, 2), (3, 3))
_SIZE_LETTER = {1: "n", 2: "p", 3: "m"}
_WIDTH = 100


@dataclass(frozen=True)
class SymbolRole:
    """What one symbol of CONTRACT.md section 6 stands for in a vehicle.

    Attributes
    ----------
    symbol : sympy.Symbol
    element : str
        ``"body"``, ``"axle 3"``, ``"added mass 1 (driver seat)"``,
        ``"mount 2 of added mass 2 (power unit)"``.
    role : str
        ``"suspension spring"``, ``"tire"``, ``"spring"``, ``"position eY"``, ...
    kind : {"stiffness", "damping", "inertia", "geometry"}
    note : str
        A remark shown in the symbol list (the reduced model's c_Σ).
    """

    symbol: Any
    element: str
    role: str
    kind: str
    note: str = ""

    @property
    def source(self) -> str:
        """``"spring cc1 of added mass 1 (driver seat)"``."""
        return f"{self.role} {self.symbol} of {self.element}"


@dataclass(frozen=True)
class Coordinate:
    """One generalized coordinate: 0-based index, DOF name, paper block, what it is."""

    index: int
    name: str
    block: int
    source: str


@dataclass(frozen=True)
class Term:
    """One term of an expanded matrix entry and the element it comes from.

    ``rate`` is None when the term holds no rate symbol or more than one (it
    cannot be traced to a single element; never the case for a valid model).
    """

    value: Any
    rate: SymbolRole | None
    geometry: tuple[SymbolRole, ...]

    @property
    def source(self) -> str:
        return self.rate.source if self.rate is not None else "no single element"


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


# -- the symbol table --------------------------------------------------------------


def _ordinal(k: int) -> str:
    suffix = "th" if 10 <= k % 100 <= 20 else {1: "st", 2: "nd", 3: "rd"}.get(k % 10, "th")
    return f"{k}{suffix}"


def symbol_table(vehicle: Vehicle) -> dict:
    """Every symbol of the vehicle (CONTRACT.md section 6) with its element and role.

    Parameters
    ----------
    vehicle : Vehicle

    Returns
    -------
    dict of sympy.Symbol to SymbolRole
        In the order body, axles as listed, added masses (each followed by its mounts).
    """
    from ..derive.parameters import parameters

    P = parameters(vehicle, symbolic=True)
    out: dict = {}

    def put(value: Any, element: str, role: str, kind: str, note: str = "") -> None:
        if value is None or value == 0:
            return
        for s in value.free_symbols:
            out[s] = SymbolRole(s, element, role, kind, note)

    put(P.M, "body", "mass", "inertia")
    put(P.Ix, "body", "roll inertia", "inertia")
    put(P.Iy, "body", "pitch inertia", "inertia")
    reduced = not P.unsprung
    for a, ax in zip(P.axles, vehicle.axles, strict=True):
        el = f"axle {ax.number}"
        put(a.x, el, f"position x = {a.x}", "geometry")
        put(a.b, el, "half track", "geometry")
        put(a.c, el, "suspension spring", "stiffness",
            "c_Σ of eq. (1): wheel rate in series with the tire" if reduced else "wheel rate")
        put(a.k, el, "damper", "damping")
        put(a.cg, el, "tire", "stiffness")
        put(a.kg, el, "tire damping", "damping")
        put(a.mu, el, "unsprung mass", "inertia")
        put(a.ks, el, "anti-roll bar", "stiffness", "its rate at the wheels, N m/rad")
        put(a.s, el, "spring half track of the solid axle", "geometry")
        put(a.mb, el, "solid axle's beam mass", "inertia")
        put(a.Ib, el, "solid axle's beam roll inertia", "inertia")
    for i, (a, am) in enumerate(zip(P.added, vehicle.added_masses, strict=True), start=1):
        el = f"added mass {i} ({am.name})"
        if am.on is not None:
            el += f" on {am.on}"
        put(a.m, el, "mass", "inertia")
        put(a.Ixa, el, "roll inertia", "inertia")
        put(a.Iya, el, "pitch inertia", "inertia")
        put(a.eX, el, "position eX", "geometry")
        put(a.eY, el, "position eY", "geometry")
        put(a.cc, el, "spring", "stiffness")
        put(a.bc, el, "damper", "damping")
        for k, mt in enumerate(a.mounts, start=1):
            mel = f"mount {k} of {el}"
            put(mt.dx, mel, "offset dx", "geometry")
            put(mt.dy, mel, "offset dy", "geometry")
            put(mt.cc, mel, "spring", "stiffness")
            put(mt.bc, mel, "damper", "damping")
    put(P.g, "gravity", "gravity", "geometry")    # in the load vector F only
    return out


def attribute(term: Any, table: dict) -> Term:
    """The element a single term (a product) comes from.

    Parameters
    ----------
    term : sympy expression
        One term of an expanded entry, e.g. ``cc2*eY2``.
    table : dict
        From :func:`symbol_table`.
    """
    roles = [table[s] for s in sorted(term.free_symbols, key=str) if s in table]
    rates = [r for r in roles if r.kind in RATE_KINDS]
    geometry = tuple(r for r in roles if r.kind == "geometry")
    return Term(term, rates[0] if len(rates) == 1 else None, geometry)


def _terms(value: Any, table: dict) -> tuple[Term, ...]:
    import sympy

    expanded = sympy.expand(value)
    if expanded == 0:
        return ()
    return tuple(attribute(t, table) for t in sympy.Add.make_args(expanded))


# -- the explanation ------------------------------------------------------------------


def _coordinates(vehicle: Vehicle) -> tuple[Coordinate, ...]:
    names = {"z": "bounce", "roll": "roll", "pitch": "pitch"}
    out: list[Coordinate] = []
    dof = vehicle.dof
    k = 0
    for i, am in enumerate(vehicle.added_masses, start=1):
        kind = "one-point" if am.kind == "one_point" else \
            f"multi-point on {len(am.mounts)} mounts"
        for d in (("z",) if am.kind == "one_point" else
                  (("z", "roll", "pitch") if vehicle.spatial else ("z", "pitch"))):
            out.append(Coordinate(k, dof[k], 1, f"added mass {i} ({am.name}), {kind}: "
                                  f"{names[d]}"))
            k += 1
    for d in ("z", "roll", "pitch") if vehicle.spatial else ("z", "pitch"):
        out.append(Coordinate(k, dof[k], 2, f"main body: {names[d]}"))
        k += 1
    if vehicle.unsprung:
        for w in vehicle.wheels:
            ax = vehicle.axles[w.axle]
            side = {"L": "left", "R": "right", "": "the"}[w.side]
            out.append(Coordinate(k, dof[k], 3, f"axle {ax.number} (listed "
                                  f"{_ordinal(w.axle + 1)}), {side} wheel: bounce"))
            k += 1
    return tuple(out)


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

    def submatrix(self, name: str) -> Submatrix:
        """A non-zero submatrix by the paper's name; KeyError if it is zero or empty."""
        for s in self.submatrices:
            if s.name == name.lower():
                return s
        raise KeyError(f"submatrix: {name!r} is zero or empty for this vehicle; non-zero: "
                       f"{', '.join(s.name for s in self.submatrices)}")

    def zero_blocks(self, matrix: str) -> list[str]:
        """Names of the submatrices of `matrix` that have entries, all zero."""
        nonzero = {s.name for s in self.submatrices}
        sizes = {1: self.n, 2: self.p, 3: self.m}
        return [f"{matrix.lower()}{i}{j}" for i, j in _BLOCKS
                if sizes[i] and sizes[j] and f"{matrix.lower()}{i}{j}" not in nonzero]

    def empty_blocks(self) -> list[str]:
        """Names of the submatrices with no entries (a block size is 0)."""
        sizes = {1: self.n, 2: self.p, 3: self.m}
        return [f"c{i}{j}" for i, j in _BLOCKS if not (sizes[i] and sizes[j])]

    def shown(self) -> tuple[Submatrix, ...]:
        """The submatrices to show (all non-zero ones, or those named in `only`)."""
        if not self.only:
            return self.submatrices
        return tuple(s for s in self.submatrices if s.name in self.only)

    def _as_transpose(self, s: Submatrix) -> bool:
        """Show `s` as the transpose of a block shown above it."""
        return s.transpose_of is not None and any(t.name == s.transpose_of for t in self.shown())

    # -- text ------------------------------------------------------------------
    def layout_lines(self) -> list[str]:
        """The block layout: n, p, m and which element gives which rows."""
        v = self.vehicle
        lines = ["Block layout, paper eq. (4): q = [ added masses (n) | body (p) | wheels (m) ]"]
        rows: list[tuple[str, str]] = []
        k = 0
        for i, am in enumerate(v.added_masses, start=1):
            size = 1 if am.kind == "one_point" else v.p
            what = "one spring" if am.kind == "one_point" else f"{len(am.mounts)} mounts"
            rows.append((", ".join(v.dof[k:k + size]),
                         f"added mass {i} ({am.name}) on {what}: {size} row{'s' * (size > 1)}"))
            k += size
        own = "bounce, roll, pitch" if v.spatial else "bounce, pitch"
        lines.append(f"  n = {self.n}  added-mass DOF: one-point mass 1 row (bounce), "
                     f"multi-point {v.p} ({own})" if self.n else
                     "  n = 0  added-mass DOF: no added masses, block 1 is empty")
        lines += _columns(rows, "      ")
        body = "bounce, roll, pitch" if v.spatial else "bounce, pitch (plane: no roll)"
        lines.append(f"  p = {self.p}  body DOF ({v.model} model): {body}")
        lines.append("      " + ", ".join(v.dof[k:k + v.p]))
        k += v.p
        if self.m:
            per = 2 if v.spatial else 1
            lines.append(f"  m = {self.m}  wheel DOF (unsprung masses): {per} per axle, axles "
                         "as listed" + (", left (y = +b) then right" if v.spatial else ""))
            rows = []
            for j, ax in enumerate(v.axles):
                where = "ahead of" if ax.x >= 0 else "behind"
                rows.append((", ".join(v.dof[k:k + per]),
                             f"axle {ax.number} (listed {_ordinal(j + 1)}), {where} the CG"))
                k += per
            lines += _columns(rows, "      ")
        else:
            lines.append("  m = 0  wheel DOF: reduced model (unsprung = false), springs in "
                         "series with the tires (eq. 1)")
        lines.append(f"  C [n+p+m, n+p+m] = [{self.n_dof}, {self.n_dof}]")
        return lines

    def grid_lines(self) -> list[str]:
        """The 3 x 3 grid of submatrices with their sizes (paper's size table)."""
        sizes = {1: self.n, 2: self.p, 3: self.m}
        nonzero = {s.name for s in self.submatrices if s.matrix == "C"}
        cells = {}
        for i, j in _BLOCKS:
            name = f"c{i}{j}"
            r, c = sizes[i], sizes[j]
            if not (r and c):
                state = "empty"
            elif name in nonzero:
                state = ""
            else:
                state = "zero"
            cells[i, j] = f"[{name}] {r} x {c}" + (f" {state}" if state else "")
        w = max(len(v) for v in cells.values())
        head = " " * 9 + "".join(f"{_SIZE_LETTER[j]} = {sizes[j]}".ljust(w + 2)
                                 for j in (1, 2, 3))
        lines = ["Submatrices of C (paper eq. 4; M by eq. 10 and B in the manner of C have "
                 "the same sizes):", head.rstrip()]
        for i in (1, 2, 3):
            row = f"  {_SIZE_LETTER[i]} = {sizes[i]:<3}" + "".join(
                cells[i, j].ljust(w + 2) for j in (1, 2, 3))
            lines.append(row.rstrip())
        lines += _wrap_items("  sizes: ", [f"[c{i}{j}] = [{_SIZE_LETTER[i]}, {_SIZE_LETTER[j]}]"
                                           for i, j in _BLOCKS], ", ", "", "    ")
        for mat in ("M", "B", "C"):
            zeros = self.zero_blocks(mat)
            if zeros:
                lines.append(f"  zero in {mat}: " + ", ".join(f"[{z}]" for z in zeros))
        empty = self.empty_blocks()
        if empty:
            lines.append("  empty (a size is 0): " + ", ".join(f"[{z}]" for z in empty))
        return lines

    def symbol_lines(self) -> list[str]:
        """Each element with its symbols (CONTRACT.md section 6)."""
        by_element: dict[str, list[str]] = {}
        for r in self.symbols.values():
            note = f" ({r.note})" if r.note else ""
            by_element.setdefault(r.element, []).append(f"{r.symbol} {r.role}{note}")
        lines = ["Symbols (CONTRACT.md section 6), element by element:"]
        for el, items in by_element.items():
            lines += _wrap_items(f"{el}: ", items, ", ", "  ", "      ")
        return lines

    def submatrix_lines(self, s: Submatrix) -> list[str]:
        from ..io.formats import entry_text, matrix_text

        rows, cols = s.shape
        head = f"[{s.name}] {rows} x {cols}, rows {_span(s.rows)}, columns {_span(s.cols)}"
        lines = [head]
        grid = matrix_text(s.value, s.rows, s.cols)
        if max(len(line) for line in grid.splitlines()) <= _WIDTH - 2 and \
                not self._as_transpose(s):
            lines += ["  " + line for line in grid.splitlines()]
        if self._as_transpose(s):
            lines.append(f"  = [{s.transpose_of}]ᵀ (the same members, transposed)")
            return lines
        if max(len(line) for line in grid.splitlines()) > _WIDTH - 2:
            sym = " (symmetric: members on and above the diagonal)" if s.name[1] == s.name[2] \
                else ""
            lines.append(f"  non-zero members{sym}:")
            for e in s.entries:
                lines += textwrap.wrap(f"({e.row}, {e.col}) = {entry_text(e.value)}",
                                       _WIDTH - 4, initial_indent="    ",
                                       subsequent_indent="        ", break_on_hyphens=False)
        lines.append("  members by element:")
        for source, items in self.by_element(s):
            lines += _wrap_items(f"{source}: ", [f"({e.row}, {e.col}) {t}"
                                                 for e, t in items], "; ", "    ", "        ")
        return lines

    def by_element(self, s: Submatrix) -> list[tuple[str, list[tuple[Entry, Any]]]]:
        """The members of `s` grouped by element, in the order of the symbol table."""
        order = {r.source: k for k, r in enumerate(self.symbols.values())}
        return sorted(s.by_element(), key=lambda g: order.get(g[0], len(order)))

    def to_text(self) -> str:
        """The explanation as plain text."""
        head = f"{self.name}: {self.model} model, " + (
            "with unsprung masses" if self.unsprung else "reduced (no unsprung masses)")
        parts = [head, "\n".join(self.layout_lines()), "\n".join(self.grid_lines()),
                 "\n".join(self.symbol_lines())]
        for mat in ("M", "B", "C"):
            subs = [s for s in self.shown() if s.matrix == mat]
            if not subs:
                continue
            block = [f"{mat}: {_MATRIX_TITLES[mat]} ({self.system.method} assembly)"]
            for s in subs:
                block += ["", *self.submatrix_lines(s)]
            parts.append("\n".join(block))
        return "\n\n".join(parts) + "\n"

    # -- markdown ------------------------------------------------------------------
    def to_markdown(self) -> str:
        """The explanation as Markdown with LaTeX math (renders in a notebook)."""
        out = [f"# {self.name}", "",
               f"{self.model} model, " + ("with unsprung masses" if self.unsprung else
                                          "reduced (no unsprung masses)") + ".", "",
               "## Block layout (paper eq. 4)", "",
               "| block | size | coordinates | from |", "|---|---|---|---|"]
        for c in self.coordinates:
            size = {1: f"n = {self.n}", 2: f"p = {self.p}", 3: f"m = {self.m}"}[c.block]
            out.append(f"| {c.block} | {size} | `{c.name}` | {c.source} |")
        out += ["", f"$C\\,[n+p+m, n+p+m] = [{self.n_dof}, {self.n_dof}]$", "",
                "## Submatrices", ""]
        sizes = {1: self.n, 2: self.p, 3: self.m}
        nonzero = {s.name for s in self.submatrices if s.matrix == "C"}
        out.append("| | " + " | ".join(f"{_SIZE_LETTER[j]} = {sizes[j]}" for j in (1, 2, 3))
                   + " |")
        out.append("|---|---|---|---|")
        for i in (1, 2, 3):
            cells = []
            for j in (1, 2, 3):
                r, c = sizes[i], sizes[j]
                state = "empty" if not (r and c) else ("" if f"c{i}{j}" in nonzero else "zero")
                cells.append(f"$[c_{{{i}{j}}}]$ {r} × {c}" + (f" ({state})" if state else ""))
            out.append(f"| **{_SIZE_LETTER[i]} = {sizes[i]}** | " + " | ".join(cells) + " |")
        out += ["", "## Symbols (CONTRACT.md section 6)", ""]
        by_element: dict[str, list[str]] = {}
        for r in self.symbols.values():
            by_element.setdefault(r.element, []).append(f"${latex_name(r.symbol)}$ {r.role}")
        for el, items in by_element.items():
            out.append(f"- **{el}**: " + ", ".join(items))
        for mat in ("M", "B", "C"):
            subs = [s for s in self.shown() if s.matrix == mat]
            if not subs:
                continue
            out += ["", f"## {mat}: {_MATRIX_TITLES[mat]}"]
            for s in subs:
                out += ["", f"### $[{_block_tex(s.name)}]$, {s.shape[0]} × {s.shape[1]}", ""]
                if self._as_transpose(s):
                    out.append(f"$[{_block_tex(s.name)}] = [{_block_tex(s.transpose_of)}]^T$")
                    continue
                out += [f"Rows {_md_names(s.rows)}; columns {_md_names(s.cols)}.", "",
                        "$$", f"[{_block_tex(s.name)}] = {latex_bmatrix(s.value)}", "$$", "",
                        "Members by element:", ""]
                for source, items in self.by_element(s):
                    out.append(f"- {source}: " + "; ".join(
                        f"`({e.row}, {e.col})` ${latex_expr(t)}$" for e, t in items))
        return "\n".join(out) + "\n"

    # -- latex --------------------------------------------------------------------
    def to_latex(self) -> str:
        """The explanation as a LaTeX fragment (amsmath), ready for a paper."""
        out = [f"% ridecomfort explain: {self.name}",
               f"% q = [{', '.join(c.name for c in self.coordinates)}]",
               "\\paragraph{Block layout (eq. 4).}",
               f"$n = {self.n}$ added-mass, $p = {self.p}$ body and $m = {self.m}$ wheel "
               f"coordinates; $C\\,[n+p+m, n+p+m] = [{self.n_dof}, {self.n_dof}]$.",
               "\\begin{itemize}"]
        for c in self.coordinates:
            out.append(f"  \\item \\texttt{{{latex_text(c.name)}}} (block {c.block}): "
                       f"{latex_text(c.source)}")
        out.append("\\end{itemize}")
        for mat in ("M", "B", "C"):
            subs = [s for s in self.shown() if s.matrix == mat]
            if not subs:
                continue
            out.append(f"\\paragraph{{{mat}: {_MATRIX_TITLES[mat]}.}}")
            for s in subs:
                if self._as_transpose(s):
                    out.append(f"\\[ [{_block_tex(s.name)}] = [{_block_tex(s.transpose_of)}]^T "
                               "\\]")
                    continue
                out.append(f"\\[\n[{_block_tex(s.name)}] = {latex_bmatrix(s.value)}\n\\]")
                out.append("\\begin{itemize}")
                for source, items in self.by_element(s):
                    out.append(f"  \\item {latex_text(source)}: " + "; ".join(
                        f"\\texttt{{({latex_text(e.row)}, {latex_text(e.col)})}} "
                        f"${latex_expr(t)}$" for e, t in items))
                out.append("\\end{itemize}")
        return "\n".join(out) + "\n"

    # -- Jupyter ------------------------------------------------------------------
    def _repr_latex_(self) -> str:
        parts = [f"\\text{{{latex_text(self.name)}: }} n = {self.n},\\ p = {self.p},\\ "
                 f"m = {self.m}"]
        for s in self.shown():
            if self._as_transpose(s):
                parts.append(f"[{_block_tex(s.name)}] = [{_block_tex(s.transpose_of)}]^T")
            else:
                parts.append(f"[{_block_tex(s.name)}] = {latex_bmatrix(s.value)}")
        return "$$\\begin{gathered}\n" + " \\\\\n".join(parts) + "\n\\end{gathered}$$"

    def _repr_html_(self) -> str:
        esc = html.escape
        out = [f"<h3>{esc(self.name)}</h3>",
               f"<p>{esc(self.model)} model; n = {self.n} added-mass, p = {self.p} body, "
               f"m = {self.m} wheel DOF; C [{self.n_dof}, {self.n_dof}]</p>",
               "<table><tr><th>block</th><th>coordinate</th><th>from</th></tr>"]
        for c in self.coordinates:
            out.append(f"<tr><td>{c.block}</td><td><code>{esc(c.name)}</code></td>"
                       f"<td>{esc(c.source)}</td></tr>")
        out.append("</table>")
        for s in self.shown():
            out.append(f"<h4>[{esc(s.name)}] {s.shape[0]} &times; {s.shape[1]}</h4>")
            if self._as_transpose(s):
                out.append(f"<p>= [{esc(s.transpose_of)}]<sup>T</sup></p>")
                continue
            out.append(html_matrix(s.value, s.rows, s.cols))
            out.append("<ul>")
            for source, items in self.by_element(s):
                out.append(f"<li>{esc(source)}: " + "; ".join(
                    f"<code>({esc(e.row)}, {esc(e.col)})</code> \\({esc(latex_expr(t))}\\)"
                    for e, t in items) + "</li>")
            out.append("</ul>")
        return "\n".join(out)


def explain(vehicle: Vehicle, *, method: str = "formal",
            only: tuple[str, ...] | list[str] = ()) -> Explanation:
    """The block layout and the traced submatrices of a vehicle's M, B, C.

    Parameters
    ----------
    vehicle : Vehicle
    method : {"formal", "lagrange"}, optional
        Whose matrices to show: the paper's block assembly (default) or the
        energy derivation.  They agree (``ridecomfort check``).
    only : sequence of str, optional
        Show only these submatrices (``("c22", "c32")``); default all non-zero ones.

    Returns
    -------
    Explanation

    Raises
    ------
    InputError
        `method` is not known, or `only` names no submatrix of the paper.
    """
    import sympy

    from ..exceptions import InputError

    if method == "formal":
        from ..derive.assembly import assemble

        system = assemble(vehicle, symbolic=True)
    elif method == "lagrange":
        from ..derive.energy import derive_system

        system = derive_system(vehicle, symbolic=True)
    else:
        raise InputError(f"method: expected 'formal' or 'lagrange', got {method!r}")
    only = tuple(str(o).lower() for o in only)
    for o in only:
        if not re.fullmatch(r"[mbc][123][123]", o):
            raise InputError(f"--block: expected a name like c22, m11 or b32, got {o!r}")
    table = symbol_table(vehicle)
    subs: list[Submatrix] = []
    for mat in ("M", "B", "C"):
        full = system.matrix(mat)
        for i, j in _BLOCKS:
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
                                             _terms(value[r, c], table)))
            subs.append(Submatrix(f"{mat.lower()}{i}{j}", mat, value, rows, cols,
                                  tuple(entries), transpose_of))
    return Explanation(vehicle.name, vehicle.model, vehicle.unsprung, vehicle.n, vehicle.p,
                       vehicle.m, _coordinates(vehicle), table, system, tuple(subs), vehicle,
                       only)


# -- LaTeX and HTML helpers -------------------------------------------------------------

def _block_tex(name: str) -> str:
    return f"{name[0]}_{{{name[1:]}}}"


def _wrap_items(head: str, items: list[str], sep: str, indent: str, sub: str) -> list[str]:
    """Lines of at most _WIDTH characters, breaking between items (within one only if it is
    too long for a line of its own)."""
    lines: list[str] = []
    line = indent + head
    for k, item in enumerate(items):
        piece = item + (sep.rstrip() if k < len(items) - 1 else "")
        if len(line) + len(piece) + 1 <= _WIDTH or not line.strip():
            line += ("" if line.endswith(" ") or not line.strip() else " ") + piece
            continue
        lines.append(line.rstrip())
        if len(sub) + len(piece) <= _WIDTH:
            line = sub + piece
            continue
        parts = textwrap.wrap(piece, _WIDTH, initial_indent=sub, subsequent_indent=sub + "    ",
                              break_on_hyphens=False, break_long_words=False)
        lines += parts[:-1]
        line = parts[-1]
    lines.append(line.rstrip())
    return lines


def _columns(rows: list[tuple[str, str]], indent: str) -> list[str]:
    width = max([len(a) for a, _ in rows] + [0])
    return [f"{indent}{a.ljust(width)}  {b}" for a, b in rows]


def _md_names(names: tuple[str, ...]) -> str:
    return ", ".join(f"`{n}`" for n in names)


def _span(names: tuple[str, ...]) -> str:
    return names[0] if len(names) == 1 else f"{names[0]} .. {names[-1]}"

