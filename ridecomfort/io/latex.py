r"""Matrices in LaTeX, as ``matrices --format latex`` writes them and as papers print them.

``ridecomfort check --against eq5.tex`` reads the ``bmatrix`` (``pmatrix``,
``Bmatrix``, ``matrix``, ``smallmatrix``, their starred forms, ``array``)
environments of a LaTeX text, so a matrix copied from a paper's source checks
directly.  The entries are read by a parser of our own into the tree of
:mod:`ridecomfort.io.formula` and go through the same checks and limits
(names, size, depth, expanded degree and terms, number bits): nothing reaches
``eval``, ``sympify`` or ``parse_expr``.

The file
    Text outside the matrix environments is ignored (``\[``, ``$$``, equation
    numbers such as ``\quad (5)``, prose).  ``%`` starts a comment; these
    comments carry information (``matrices --format latex`` writes the
    first three)::

        % q = [a1.z, body.z, body.pitch]       the rows' DOF names (also "% dof = [...]")
        % h = [h1, h2]                         Kh/Bh column names (also "% inputs = [...]")
        % blocks: n = 1, p = 2, m = 0          block sizes
        % ridecomfort: C                       names the next matrix

    A matrix is named by ``NAME =`` just before its environment (``C =``,
    ``K_h =``, ``K_{h} =``, ``\mathbf{C} =``, ``[C] =``, also with ``\left[``
    between ``=`` and ``\begin``), or by a ``% ridecomfort: NAME`` comment above
    it; names are ``M``, ``B``, ``C``, ``Kh`` (``K_h``) and ``Bh`` (``B_h``).  A
    file holding a single unnamed matrix takes its name from the file name
    (``C.tex``, ``kh.tex``).  Anything else is refused with how to name it;
    so is a block such as ``[c_{11}] =`` and an unknown name such as ``K``
    (here C is the stiffness and B the damping matrix).
Rows and cells
    ``\\`` ends a row (with an optional ``[2pt]``), ``&`` a cell; ``\hline``
    and the rules of booktabs are skipped; a final ``\\`` is allowed.  A cell
    that holds only dots (``\dots``, ``\ldots``, ``\cdots``, ``\vdots``,
    ``\ddots``, ``...``, ``…``) is an entry the source does not print; a cell
    that mixes dots and a formula is refused (it is neither given nor absent).

Each cell is read in the paper's notation by :mod:`ridecomfort.io.latexentry`
(``c_1``, ``e_{Y1}^2``, ``\frac{..}{..}``, ``\cdot``, implicit products; the
grammar and the names are in its docstring).
"""

from __future__ import annotations

import bisect
import re
from collections.abc import Collection
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

from ..exceptions import FormulaError, InputError
from .latexentry import (
    MAX_LATEX_LENGTH,
    latex_formula,
    parse_latex_entry,
    plain_latex,
    symbol_name,
)
from .matrixkeys import MAX_ENTRIES

if TYPE_CHECKING:
    from .formula import Node

__all__ = [
    "latex_matrices",
    "parse_latex_entry",
    "latex_formula",
    "symbol_name",
    "LatexCell",
    "MATRIX_ENVIRONMENTS",
    "MAX_LATEX_LENGTH",
]

#: Environments read as matrices.
MATRIX_ENVIRONMENTS = ("bmatrix", "pmatrix", "Bmatrix", "matrix", "smallmatrix", "array",
                       "bmatrix*", "pmatrix*", "Bmatrix*", "matrix*")
#: Environments that look like matrices but are something else.
_REFUSED_ENVIRONMENTS = {"vmatrix": "a determinant", "Vmatrix": "a norm",
                         "vmatrix*": "a determinant", "Vmatrix*": "a norm"}

#: Matrix labels (letters of ``NAME =`` without braces, bold and ``_``) -> matrix.
_LABELS = {"M": "M", "B": "B", "C": "C", "Kh": "Kh", "Bh": "Bh"}


@dataclass(frozen=True)
class LatexCell:
    """One cell of a matrix environment, parsed when the matrices file reads its entries.

    Attributes
    ----------
    text : str
        The cell's LaTeX.
    line : int
        1-based line of the file where the cell starts.
    """

    text: str
    line: int

    def tree(self, allowed: Collection[str] | None) -> tuple[Node | None, str]:
        """(the formula tree or None for dots, the text it was read from)."""
        text = plain_latex(self.text.strip())
        try:
            return parse_latex_entry(text, allowed), text
        except FormulaError as exc:
            raise FormulaError(f"(line {self.line}) {exc}") from None


# -- the file --------------------------------------------------------------------------------


_BEGIN = re.compile(r"\\begin\s*\{\s*([A-Za-z]+\*?)\s*\}")
_END_OR_BEGIN = re.compile(r"\\(begin|end)\s*\{\s*([A-Za-z]+\*?)\s*\}")
_RULES = re.compile(r"\\(?:hline|toprule|midrule|bottomrule|cline\s*\{[^{}]*\}|"
                    r"hdashline|noalign\s*\{[^{}]*\})")
_LABEL = re.compile(
    r"(?:\\(?:mathbf|boldsymbol|bm|mathrm|mathit|mathsf|text|textbf)\s*\{\s*)?"
    r"(\[)?\s*([A-Za-z]+)\s*(?:_\s*(\{[^{}]*\}|[A-Za-z0-9]))?\s*(\])?\s*\}?\s*"
    r"(?:_\s*(\{[^{}]*\}|[A-Za-z0-9]))?\s*\]?\s*=\s*$")
_OPENERS = re.compile(r"(?:\\left\s*(?:\[|\(|\\\{|\\lbrack)|\\big[gl]?\s*[\[(]|\[|\()\s*$")
_COMMENT_INFO = (
    ("dof", re.compile(r"^\s*(?:q|dof)\s*=\s*\[(.*)\]\s*$")),
    ("inputs", re.compile(r"^\s*(?:h|inputs)\s*=\s*\[(.*)\]\s*$")),
    ("sizes", re.compile(r"^\s*blocks\s*:\s*n\s*=\s*(\d+)\s*,\s*p\s*=\s*(\d+)\s*,\s*m\s*=\s*"
                         r"(\d+)\s*$")),
    ("name", re.compile(r"^\s*ridecomfort\s*:\s*(\S+)\s*$")),
)


_ESCAPE_OR_COMMENT = re.compile(r"\\.|%[^\n]*", re.S)


def _strip_comments(text: str) -> tuple[str, list[tuple[int, str]]]:
    """The text with comments blanked (same length and lines), and the comments with positions."""
    parts, comments, last = [], [], 0
    for m in _ESCAPE_OR_COMMENT.finditer(text):
        if m.group().startswith("%"):
            comments.append((m.start(), m.group()[1:]))
            parts += [text[last:m.start()], " " * (m.end() - m.start())]
            last = m.end()
    parts.append(text[last:])
    return "".join(parts), comments


class _Lines:
    """Line numbers of positions in a text, by bisection (a file may have many cells)."""

    def __init__(self, text: str):
        self.starts = [0] + [m.end() for m in re.finditer("\n", text)]

    def __call__(self, pos: int) -> int:
        return bisect.bisect_right(self.starts, pos)


def _label_of(before: str) -> tuple[str | None, str | None]:
    """(matrix name, label text) of ``NAME =`` ending `before`, (None, None) if none."""
    stripped = _OPENERS.sub("", before.rstrip())
    m = _LABEL.search(stripped[-200:])
    if m is None:
        return None, None
    letters = m.group(2)
    sub = (m.group(3) or m.group(5) or "").strip("{} ")
    label = letters + sub
    return _LABELS.get(label), m.group(0).rstrip("= \t\n")


def _environment_body(clean: str, start: int, env: str, source: str,
                      line_of: _Lines) -> tuple[int, int]:
    """(start, end) of the body of the environment begun before `start`; refuses nesting."""
    m_iter = _END_OR_BEGIN.finditer(clean, start)
    for m in m_iter:
        kind, name = m.group(1), m.group(2)
        if kind == "begin":
            raise InputError(f"{source}: line {line_of(m.start())}: \\begin{{{name}}} inside "
                             f"a {env}: an entry is a formula, not an environment")
        if name != env:
            raise InputError(f"{source}: line {line_of(m.start())}: \\end{{{name}}} closes "
                             f"a \\begin{{{env}}}")
        return start, m.start()
    raise InputError(f"{source}: line {line_of(start)}: \\begin{{{env}}} is not closed")


def _skip_argument(clean: str, i: int, open_ch: str, close_ch: str) -> int:
    """Past an optional ``{...}`` or ``[...]`` argument at `i` (after spaces)."""
    j = i
    while j < len(clean) and clean[j] in " \t\n":
        j += 1
    if j < len(clean) and clean[j] == open_ch:
        end = clean.find(close_ch, j)
        if end >= 0:
            return end + 1
    return i


_SPLITTERS = re.compile(r"\\\\|\\.|[{}&]", re.S)


def _split(body: str, offset: int, line_of: _Lines) -> list[list[LatexCell]]:
    """Rows of cells of an environment's body, split at '\\\\' and '&' outside braces."""
    rows: list[list[LatexCell]] = []
    row: list[LatexCell] = []
    depth, start, resume = 0, 0, 0
    for m in _SPLITTERS.finditer(body):
        if m.start() < resume:  # inside the [2pt] after a \\
            continue
        tok = m.group()
        if tok == "{":
            depth += 1
        elif tok == "}":
            depth -= 1
        elif depth == 0 and tok in ("&", "\\\\"):
            row.append(LatexCell(body[start:m.start()], line_of(offset + start)))
            start = m.end()
            if tok == "\\\\":
                rows.append(row)
                row = []
                start = resume = _skip_argument(body, m.end(), "[", "]")
    row.append(LatexCell(body[start:], line_of(offset + start)))
    rows.append(row)
    if rows and len(rows[-1]) == 1 and not rows[-1][0].text.strip():
        rows.pop()  # after a final \\
    return rows


def latex_matrices(text: str, *, source: str = "<latex>", stem: str = "") -> dict[str, Any]:
    r"""The keys of a matrices file from a LaTeX text (module docstring).

    Only the structure is read here (environments, names, rows, cells, the
    ``% q = [...]`` comments); the cells are :class:`LatexCell` objects that
    :func:`ridecomfort.io.matrixfile.matrices_from_dict` parses once the
    shapes are checked.

    Raises
    ------
    InputError
        No matrix environment, an unnamed matrix where a name is needed, an
        unknown name or a block, a name given twice, an environment not closed.
    """
    text = text.replace("\r\n", "\n")
    clean, comments = _strip_comments(text)
    line_of = _Lines(text)
    out: dict[str, Any] = {}
    names_at: list[tuple[int, str, int]] = []
    for pos, body in comments:
        for key, pattern in _COMMENT_INFO:
            m = pattern.match(body)
            if not m:
                continue
            line = line_of(pos)
            if key == "name":
                names_at.append((pos, m.group(1), line))
            elif key in out:
                raise InputError(f"{source}: line {line}: a second '% {body.strip()}' comment")
            elif key == "sizes":
                out["sizes"] = dict(zip("npm", (int(g) for g in m.groups()), strict=True))
            else:
                out[key] = [name.strip() for name in m.group(1).split(",")]
    found = []
    for m in _BEGIN.finditer(clean):
        env = m.group(1)
        if env in _REFUSED_ENVIRONMENTS:
            raise InputError(f"{source}: line {line_of(m.start())}: a {env} is "
                             f"{_REFUSED_ENVIRONMENTS[env]}, not a matrix: use bmatrix or "
                             "pmatrix")
        if env not in MATRIX_ENVIRONMENTS:
            continue
        body_start = m.end()
        if env == "array":
            body_start = _skip_argument(clean, body_start, "{", "}")
        elif env.endswith("*"):
            body_start = _skip_argument(clean, body_start, "[", "]")
        start, end = _environment_body(clean, body_start, env, source, line_of)
        found.append((m.start(), env, start, end))
    if not found:
        raise InputError(f"{source}: no matrix: expected a bmatrix, pmatrix, matrix or array "
                         "environment")
    named: list[tuple[str | None, int, int, int]] = []
    previous_end = 0
    for begin, _env, start, end in found:
        line = line_of(begin)
        name, label = _label_of(clean[previous_end:begin])
        if label is not None and name is None:
            hint = " (here C is the stiffness matrix and B the damping matrix)" \
                if label.strip("[]{} \\").startswith("K") and "h" not in label else ""
            block = re.fullmatch(r"\[?\s*([cmbk])\s*_\s*\{?\s*(\d)\s*,?\s*(\d)\s*\}?\s*\]?",
                                 label.strip())
            if block:
                raise InputError(f"{source}: line {line}: {label} is a block of a matrix; "
                                 "give the whole matrix (M, B, C, Kh or Bh), with '\\dots' "
                                 "for the entries the source does not print")
            raise InputError(f"{source}: line {line}: the matrix {label!r}: expected M, B, C, "
                             f"K_h or B_h{hint}")
        comment = [c for c in names_at if previous_end <= c[0] < begin]
        if comment:
            cname = _LABELS.get(comment[-1][1].replace("_", "").replace("{", "").replace("}",
                                                                                          ""))
            if cname is None:
                raise InputError(f"{source}: line {comment[-1][2]}: '% ridecomfort: "
                                 f"{comment[-1][1]}': expected M, B, C, Kh or Bh")
            if name is not None and cname != name:
                raise InputError(f"{source}: line {line}: named {name} by '=' and {cname} by "
                                 "its comment")
            name = cname
        named.append((name, line, start, end))
        previous_end = end
    if len(named) == 1 and named[0][0] is None:
        by_stem = {k.lower(): k for k in _LABELS}.get(stem.lower())
        if by_stem is None:
            raise InputError(f"{source}: line {named[0][1]}: which matrix is this? Write "
                             "'C = ' before \\begin, a comment '% ridecomfort: C' above it, or "
                             "name the file C.tex (M, B, C, Kh or Bh)")
        named[0] = (by_stem, *named[0][1:])
    for name, line, start, end in named:
        if name is None:
            raise InputError(f"{source}: line {line}: a matrix without a name among several: "
                             "write 'C = ' before \\begin, or a comment '% ridecomfort: C' "
                             "above it")
        if name in out:
            raise InputError(f"{source}: line {line}: {name} is given twice")
        body = _RULES.sub(lambda m: " " * len(m.group()), clean[start:end])
        if body.count("&") > MAX_ENTRIES:  # before a cell is made
            raise InputError(f"{source}: line {line}: {name} has more than {MAX_ENTRIES} "
                             f"cells, at most {MAX_ENTRIES} entries read")
        out[name] = _split(body, start, line_of)
    return out
