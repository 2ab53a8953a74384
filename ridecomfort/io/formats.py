"""Matrices for people (text), for machines (JSON) and for papers (LaTeX).

Structural zeros.  A derivation that sums terms (the energy side's
expansion, a condensation) leaves round-off where the pattern has no
member: ``-5.8e-16`` beside entries of ``1e5``.  The displays for people and
papers (text, LaTeX, HTML) show a numeric entry as ``0`` when

    |a_ij| <= ZERO_RTOL * max(max_k |a_ik|, max_k |a_kj|),

that is below :data:`ZERO_RTOL` (64 machine epsilons, 1.4e-14) of the largest
entry of its row and of its column: far below any member the plausible
ranges of the vehicle file allow (their ratios stay above 1e-13), far above
the round-off of a sum of a few dozen terms.  The JSON, npz, mat and CSV
exports keep every number as computed.
"""

from __future__ import annotations

import html
import re
from collections.abc import Mapping
from typing import TYPE_CHECKING, Any

import numpy as np

from .names import MATRIX_NAMES

if TYPE_CHECKING:
    from ..model.system import LinearSystem

__all__ = ["ZERO_RTOL", "structural_zeros", "entry_text", "matrix_text", "system_text",
           "system_json", "system_latex", "latex_name", "latex_parts", "NOTATION",
           "latex_expr", "latex_bmatrix", "latex_text", "html_entry", "html_matrix", "system_html",
           "system_latex_display"]

#: Relative size below which a numeric entry is shown as 0 (module docstring).
ZERO_RTOL = 64 * float(np.finfo(float).eps)

MATRIX_TITLES = {
    "M": "inertia matrix M",
    "B": "damping matrix B",
    "C": "stiffness matrix C",
    "Kh": "road-height input matrix Kh",
    "Bh": "road-rate input matrix Bh",
}


def entry_text(value: Any) -> str:
    """One entry: sympy's ``str()`` for expressions, ``%.6g`` for numbers (exact 0 as ``0``)."""
    if isinstance(value, int | float | np.floating | np.integer):
        v = float(value)
        return "0" if v == 0 else f"{v:.6g}"
    return str(value)


def structural_zeros(mat) -> Any:
    """A numeric matrix with its round-off at structural zeros set to 0 (module docstring).

    Symbolic matrices (sympy) come back unchanged.

    Returns
    -------
    ndarray (a copy) or the matrix given
    """
    if not isinstance(mat, np.ndarray) or mat.dtype.kind not in "fi" or mat.size == 0:
        return mat
    a = np.asarray(mat, dtype=float)
    mag = np.abs(a)
    if a.ndim == 1:
        scale = np.full(a.shape, mag.max())
    else:
        scale = np.maximum(mag.max(axis=1, keepdims=True), mag.max(axis=0, keepdims=True))
    return np.where(mag <= ZERO_RTOL * scale, 0.0, a)


def _grid(mat) -> list[list[Any]]:
    rows, cols = mat.shape
    return [[mat[i, j] for j in range(cols)] for i in range(rows)]


def matrix_text(mat, rows: tuple[str, ...], cols: tuple[str, ...],
                row_breaks: tuple[int, ...] = (), col_breaks: tuple[int, ...] = ()) -> str:
    """A matrix as a table with row and column names and block rules.

    ``row_breaks`` and ``col_breaks`` are the indices before which a rule is
    drawn (the block boundaries n | p | m).
    """
    cells = [[entry_text(v) for v in row] for row in _grid(structural_zeros(mat))]
    name_w = max([len(r) for r in rows] + [1])
    widths = [max([len(c)] + [len(cells[i][j]) for i in range(len(rows))])
              for j, c in enumerate(cols)]

    def line(label: str, items: list[str]) -> str:
        parts = []
        for j, item in enumerate(items):
            if j in col_breaks and j > 0:
                parts.append("|")
            parts.append(item.rjust(widths[j]))
        return f"{label.ljust(name_w)}  " + " ".join(parts)

    out = [line("", list(cols))]
    rule_len = len(out[0])
    for i, r in enumerate(rows):
        if i in row_breaks and i > 0:
            out.append("-" * rule_len)
        out.append(line(r, cells[i]))
    return "\n".join(s.rstrip() for s in out)


def _breaks(system: LinearSystem) -> tuple[int, ...]:
    return tuple(sorted({b for b in (system.n, system.n + system.p) if 0 < b < system.n_dof}))


def system_text(system: LinearSystem, names: tuple[str, ...] = MATRIX_NAMES) -> str:
    """Each matrix with its DOF names and the block boundaries n | p | m visible."""
    breaks = _breaks(system)
    kind = "symbolic" if system.symbolic else "numeric"
    head = (f"{system.method} assembly, {kind}: n = {system.n} added-mass DOF, "
            f"p = {system.p} body DOF, m = {system.m} wheel DOF "
            f"({system.n_dof} x {system.n_dof})")
    parts = [head]
    for name in names:
        mat = system.matrix(name)
        cols = system.dof if name in ("M", "B", "C") else system.inputs
        col_breaks = breaks if name in ("M", "B", "C") else ()
        parts.append(f"{name}: {MATRIX_TITLES[name]}\n"
                     + matrix_text(mat, system.dof, cols, breaks, col_breaks))
    return "\n\n".join(parts) + "\n"


def _json_entry(value: Any, symbolic: bool) -> Any:
    if symbolic:
        return str(value)
    return float(value)


def system_json(system: LinearSystem) -> dict[str, Any]:
    """The JSON object of ``ridecomfort matrices --format json``.

    Keys ``dof``, ``inputs``, ``sizes`` ({"n", "p", "m"}), ``method``,
    ``symbolic`` and ``M``, ``B``, ``C``, ``Kh``, ``Bh`` as lists of rows:
    numbers, or with symbolic entries strings in sympy's ``str()`` form.
    """
    out: dict[str, Any] = {
        "method": system.method,
        "symbolic": system.symbolic,
        "dof": list(system.dof),
        "inputs": list(system.inputs),
        "sizes": {"n": system.n, "p": system.p, "m": system.m},
    }
    for name in MATRIX_NAMES:
        out[name] = [[_json_entry(v, system.symbolic) for v in row]
                     for row in _grid(system.matrix(name))]
    return out


def _latex_entry(value: Any, digits: int = 6) -> str:
    if isinstance(value, int | float | np.floating | np.integer):
        v = float(value)
        if v == 0:
            return "0"
        mant, _, exp = f"{v:.{digits}g}".partition("e")
        return f"{mant} \\times 10^{{{int(exp)}}}" if exp else mant
    return latex_expr(value)


def matrix_latex(mat, digits: int = 6) -> str:
    """A ``bmatrix`` environment; numbers to `digits` significant digits."""
    rows = [" & ".join(_latex_entry(v, digits) for v in row)
            for row in _grid(structural_zeros(mat))]
    return "\\begin{bmatrix}\n" + " \\\\\n".join(rows) + "\n\\end{bmatrix}"


#: Significant digits of the numbers of ``matrices --format latex``: 12, so that the
#: file reads back within 5e-13 of each entry (``check --against`` agrees at its rtol).
LATEX_DIGITS = 12


def system_latex(system: LinearSystem) -> str:
    """M, B, C, Kh, Bh as LaTeX ``bmatrix`` equations, with the DOF order as a comment.

    Symbols are written as the paper writes them (:func:`latex_name`: ``c_{g1}``,
    ``e_{Y1}``), numbers to :data:`LATEX_DIGITS` significant digits; the comments
    ``% q = [...]`` and ``% h = [...]`` name the rows and the road inputs, so
    :mod:`ridecomfort.io.latex` reads the text back.
    """
    parts = [f"% q = [{', '.join(system.dof)}]", f"% h = [{', '.join(system.inputs)}]",
             f"% blocks: n = {system.n}, p = {system.p}, m = {system.m}"]
    for name in MATRIX_NAMES:
        tex = "K_h" if name == "Kh" else "B_h" if name == "Bh" else name
        parts.append(f"\\[\n{tex} = {matrix_latex(system.matrix(name), LATEX_DIGITS)}\n\\]")
    return "\n".join(parts) + "\n"


# -- LaTeX and HTML of symbols, matrices and systems (also Jupyter's displays) --------

#: How the paper writes each kind of symbol, for both sets of CONTRACT.md section 6 (the
#: paper's and the description's): the letters of the name -> (base, subscript letters).  The
#: index follows the subscript letters (``cg2`` -> ``c_{g2}``), a mount's with a comma
#: (``cc2_3`` -> ``cc_{2,3}``).  The one table of these names: ``matrices --format latex``,
#: the teaching output and its pages all write a symbol by it, and the LaTeX reader
#: (:func:`ridecomfort.io.latex.symbol_name`) is its inverse, joining base and subscript.
#: It is here because io is the lowest layer: it knows names, not vehicles, so the
#: writers above it (teaching, cli) use it and nothing here imports them.
NOTATION: dict[str, tuple[str, str]] = {
    # the paper's symbols (the formal side's)
    "M": ("M", ""), "Ix": ("I", "x"), "Iy": ("I", "y"), "g": ("g", ""),
    "a": ("a", ""), "b": ("b", ""), "c": ("c", ""), "k": ("k", ""),
    "cg": ("c", "g"), "kg": ("k", "g"), "mu": ("m", "u"),
    "ks": ("k", "s"), "s": ("s", ""), "mb": ("m", "b"), "Ib": ("I", "b"),
    "m": ("m", ""), "Ixa": ("I", "xa"), "Iya": ("I", "ya"), "eX": ("e", "X"), "eY": ("e", "Y"),
    "cc": ("cc", ""), "bc": ("bc", ""), "dx": ("dx", ""), "dy": ("dy", ""),
    # the description's symbols (the energy side's), where they differ
    "x": ("x", ""), "cr": ("c", "r"), "kr": ("k", "r"), "i": ("i", ""), "ik": ("i", "k"),
    "ka": ("k", "a"), "ia": ("i", "a"),
}
#: Letters that name one symbol without an index; and those that also take a mount's index.
_UNINDEXED = frozenset({"M", "Ix", "Iy", "g"})
_MOUNT = frozenset({"cc", "bc", "dx", "dy"})
_SYMBOL_NAME = re.compile(r"([A-Za-z]+)(?:(\d+)(?:_(\d+))?)?")


def latex_parts(symbol: Any) -> tuple[str, str] | None:
    """How the paper writes a symbol, as (base, subscript): ``cg2`` -> ``("c", "g2")``.

    Read from :data:`NOTATION`; ``cc2_3`` -> ``("cc", "2,3")``, ``M`` -> ``("M", "")``.
    None for a name the table does not know (it is then written as it is).

    Examples
    --------
    >>> latex_parts("ks1"), latex_parts("cc2_3"), latex_parts("Iy"), latex_parts("w1")
    (('k', 's1'), ('cc', '2,3'), ('I', 'y'), None)
    """
    g = _SYMBOL_NAME.fullmatch(str(symbol))
    if g is None or g[1] not in NOTATION:
        return None
    letters, index, mount = g[1], g[2], g[3]
    if (index is None) != (letters in _UNINDEXED) or (mount is not None and letters not in _MOUNT):
        return None
    base, sub = NOTATION[letters]
    return base, sub + (index or "") + (f",{mount}" if mount is not None else "")


def latex_name(symbol: Any) -> str:
    """The paper's way of writing a symbol: ``eY1`` -> ``e_{Y1}``, ``ks2`` -> ``k_{s2}``.

    By :data:`NOTATION` (:func:`latex_parts`); a name it does not know is written as it is.

    Examples
    --------
    >>> [latex_name(s) for s in ("cg2", "cc1_2", "mb1", "cr1", "M", "Ix")]
    ['c_{g2}', 'cc_{1,2}', 'm_{b1}', 'c_{r1}', 'M', 'I_{x}']
    """
    parts = latex_parts(symbol)
    if parts is None:
        return str(symbol)
    base, sub = parts
    return f"{base}_{{{sub}}}" if sub else base


def latex_expr(value: Any, names: Mapping[Any, str] | None = None) -> str:
    """LaTeX of an entry, with the symbols written as in the paper.

    `names` maps symbols to their LaTeX (a caller that knows them, e.g. from the
    parameter table); a symbol it does not name is written by :func:`latex_name`.
    """
    import sympy

    if not isinstance(value, sympy.Basic):
        value = sympy.sympify(value)
    given = names or {}
    tex = {s: given.get(s) or latex_name(s) for s in value.free_symbols}
    return sympy.latex(value, symbol_names=tex)


def latex_bmatrix(mat, names: Mapping[Any, str] | None = None) -> str:
    rows = [" & ".join(latex_expr(mat[i, j], names) for j in range(mat.shape[1]))
            for i in range(mat.shape[0])]
    return "\\begin{bmatrix}\n" + " \\\\\n".join(rows) + "\n\\end{bmatrix}"


def latex_text(text: str) -> str:
    out = text
    for a, b in (("\\", "\\textbackslash{}"), ("_", "\\_"), ("&", "\\&"), ("%", "\\%"),
                 ("#", "\\#"), ("ᵀ", "$^T$"), ("Σ", "$\\Sigma$")):
        out = out.replace(a, b)
    return out


def html_entry(value: Any, names: Mapping[Any, str] | None = None) -> str:
    import numpy as np

    if isinstance(value, int | float | np.floating | np.integer):
        v = float(value)
        return "0" if v == 0 else f"{v:.6g}"
    if value == 0:
        return "0"
    return f"\\({html.escape(latex_expr(value, names))}\\)"


def html_matrix(mat, rows, cols, row_breaks=(), col_breaks=(),
                names: Mapping[Any, str] | None = None) -> str:
    """An HTML table; a rule left of each column in `col_breaks`, above each row in `row_breaks`.

    `names`: the symbols' LaTeX, as for :func:`latex_expr`.
    """
    esc = html.escape
    mat = structural_zeros(mat)

    def style(i: int | None, j: int | None) -> str:
        rules = []
        if j is not None and j in col_breaks:
            rules.append("border-left: 2px solid")
        if i is not None and i in row_breaks:
            rules.append("border-top: 2px solid")
        return f" style=\"{'; '.join(rules)}\"" if rules else ""

    out = ["<table>", "<tr><th></th>" + "".join(
        f"<th{style(None, j)}>{esc(c)}</th>" for j, c in enumerate(cols)) + "</tr>"]
    for i, r in enumerate(rows):
        cells = "".join(f"<td{style(i, j)}>{html_entry(mat[i, j], names)}</td>"
                        for j in range(len(cols)))
        out.append(f"<tr><th{style(i, None)}>{esc(r)}</th>{cells}</tr>")
    out.append("</table>")
    return "\n".join(out)


def system_html(system: LinearSystem) -> str:
    """HTML tables of M, B, C, Kh, Bh with DOF names and the block rules n | p | m.

    Symbolic entries are LaTeX in ``\\( ... \\)`` (typeset by Jupyter's MathJax).
    """
    breaks = tuple(b for b in (system.n, system.n + system.p) if 0 < b < system.n_dof)
    titles = MATRIX_TITLES
    kind = "symbolic" if system.symbolic else "numeric"
    out = [f"<p>{html.escape(system.method)} assembly, {kind}: n = {system.n}, p = {system.p}, "
           f"m = {system.m} ({system.n_dof} &times; {system.n_dof})</p>"]
    for name in MATRIX_NAMES:
        square = name in ("M", "B", "C")
        cols = system.dof if square else system.inputs
        out.append(f"<h4>{html.escape(titles[name])}</h4>")
        out.append(html_matrix(system.matrix(name), system.dof, cols, breaks,
                                breaks if square else ()))
    return "\n".join(out)


def system_latex_display(system: LinearSystem) -> str:
    """M, B, C, Kh, Bh as one display-math string ``$$ ... $$`` for Jupyter."""
    def mat_tex(mat) -> str:
        return latex_bmatrix(mat) if system.symbolic else matrix_latex(mat)

    q = ", ".join(f"\\text{{{latex_text(d)}}}" for d in system.dof)
    parts = [f"q = [{q}]^T,\\quad n = {system.n},\\ p = {system.p},\\ m = {system.m}"]
    for name, tex in (("M", "M"), ("B", "B"), ("C", "C"), ("Kh", "K_h"), ("Bh", "B_h")):
        parts.append(f"{tex} = {mat_tex(system.matrix(name))}")
    return "$$\\begin{gathered}\n" + " \\\\\n".join(parts) + "\n\\end{gathered}$$"
