"""Text, Markdown, LaTeX and Jupyter forms of an :class:`~ridecomfort.teaching.explain.Explanation`.

The renderers of :mod:`ridecomfort.teaching.explain`, one function per form;
the :class:`Explanation` methods (``to_text``, ``to_markdown``, ``to_latex``,
``_repr_latex_``, ``_repr_html_``) call them.  Symbols are written as the
paper writes them with the names of the vehicle's parameter table
(:attr:`Explanation.names`); lines of the text form are at most 100
characters.
"""

from __future__ import annotations

import html
import textwrap
from typing import TYPE_CHECKING

from ..io.formats import (
    entry_text,
    html_matrix,
    latex_bmatrix,
    latex_expr,
    latex_text,
    matrix_text,
)
from .elements import _ordinal

if TYPE_CHECKING:
    from .explain import Explanation, Submatrix

__all__ = ["BLOCKS", "layout_lines", "grid_lines", "symbol_lines", "submatrix_lines", "text",
           "markdown", "latex", "repr_latex", "repr_html"]

_MATRIX_TITLES = {"M": "inertia matrix M", "B": "damping matrix B", "C": "stiffness matrix C"}
#: The paper's 3 x 3 submatrices by (row block, column block), row by row.
BLOCKS = ((1, 1), (1, 2), (1, 3), (2, 1), (2, 2), (2, 3), (3, 1), (3, 2), (3, 3))
_SIZE_LETTER = {1: "n", 2: "p", 3: "m"}
_WIDTH = 100


# -- text ------------------------------------------------------------------------------------


def _rows_of(ex: Explanation, block: int) -> dict[tuple, list[str]]:
    """The DOF names of one block, grouped by element (an added mass, an axle), in order."""
    out: dict[tuple, list[str]] = {}
    for c in ex.coordinates:
        if c.block == block:
            out.setdefault(c.key[:2], []).append(c.name)
    return out


def layout_lines(ex: Explanation) -> list[str]:
    """The block layout: n, p, m and which element gives which rows."""
    v = ex.vehicle
    lines = ["Block layout, paper eq. (4): q = [ added masses (n) | body (p) | wheels (m) ]"]
    rows: list[tuple[str, str]] = []
    for (_, i), names in _rows_of(ex, 1).items():
        am = v.added_masses[i - 1]
        what = "one spring" if am.kind == "one_point" else f"{len(am.mounts)} mounts"
        c = v.carriers[i - 1]
        if c is not None:      # a mass on a mass (issue 14)
            what += f", carried by added mass {c + 1} ({v.added_masses[c].name})"
        size = len(names)
        rows.append((", ".join(names),
                     f"added mass {i} ({am.name}) on {what}: {size} row{'s' * (size > 1)}"))
    own = "bounce, roll, pitch" if v.spatial else "bounce, pitch"
    lines.append(f"  n = {ex.n}  added-mass DOF: one-point mass 1 row (bounce), "
                 f"multi-point {v.p} ({own})" if ex.n else
                 "  n = 0  added-mass DOF: no added masses, block 1 is empty")
    lines += _columns(rows, "      ")
    body = "bounce, roll, pitch" if v.spatial else "bounce, pitch (plane: no roll)"
    lines.append(f"  p = {ex.p}  body DOF ({v.model} model): {body}")
    lines.append("      " + ", ".join(c.name for c in ex.coordinates if c.block == 2))
    if ex.m:
        per = 2 if v.spatial else 1
        solid = any(a.solid for a in v.axles)
        lines.append(f"  m = {ex.m}  wheel DOF (unsprung masses): {per} per axle, axles "
                     "as listed" + (", left (y = +b) then right" if v.spatial else ""))
        if solid:
            lines.append("         a solid axle has its beam's bounce and roll instead")
        listed = {ax.number: j for j, ax in enumerate(v.axles)}
        rows = []
        for (_, number), names in _rows_of(ex, 3).items():
            j = listed[number]
            where = "ahead of" if v.axles[j].x >= 0 else "behind"
            kind = "solid axle" if v.axles[j].solid else "axle"
            rows.append((", ".join(names),
                         f"{kind} {number} (listed {_ordinal(j + 1)}), {where} the CG"))
        lines += _columns(rows, "      ")
    else:
        lines.append("  m = 0  wheel DOF: reduced model (unsprung = false), springs in "
                     "series with the tires (eq. 1)")
    bars = [a.number for a in v.axles if a.anti_roll and v.spatial]
    if bars:               # issue 14: elements without coordinates of their own
        lines += _wrap_items("  ", [f"anti-roll bar{'s' * (len(bars) > 1)} on axle"
                                    f"{'s' * (len(bars) > 1)} {', '.join(map(str, bars))}:",
                                    "no coordinates of their own; each resists the body's roll",
                                    "against its axle's wheels (a solid axle: its beam)"],
                             " ", "", "      ")
    lines.append(f"  C [n+p+m, n+p+m] = [{ex.n_dof}, {ex.n_dof}]")
    return lines


def grid_lines(ex: Explanation) -> list[str]:
    """The 3 x 3 grid of submatrices with their sizes (paper's size table)."""
    sizes = {1: ex.n, 2: ex.p, 3: ex.m}
    nonzero = {s.name for s in ex.submatrices if s.matrix == "C"}
    cells = {}
    for i, j in BLOCKS:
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
                                       for i, j in BLOCKS], ", ", "", "    ")
    for mat in ("M", "B", "C"):
        zeros = ex.zero_blocks(mat)
        if zeros:
            lines.append(f"  zero in {mat}: " + ", ".join(f"[{z}]" for z in zeros))
    empty = ex.empty_blocks()
    if empty:
        lines.append("  empty (a size is 0): " + ", ".join(f"[{z}]" for z in empty))
    return lines


def symbol_lines(ex: Explanation) -> list[str]:
    """Each element with its symbols (CONTRACT.md section 6)."""
    by_element: dict[str, list[str]] = {}
    for r in ex.symbols.values():
        note = f" ({r.note})" if r.note else ""
        by_element.setdefault(r.element, []).append(f"{r.symbol} {r.role}{note}")
    lines = ["Symbols (CONTRACT.md section 6), element by element:"]
    for el, items in by_element.items():
        lines += _wrap_items(f"{el}: ", items, ", ", "  ", "      ")
    return lines


def submatrix_lines(ex: Explanation, s: Submatrix) -> list[str]:
    """One submatrix: its grid (or its members, when the grid is too wide), by element."""
    rows, cols = s.shape
    head = f"[{s.name}] {rows} x {cols}, rows {_span(s.rows)}, columns {_span(s.cols)}"
    lines = [head]
    grid = matrix_text(s.value, s.rows, s.cols)
    if max(len(line) for line in grid.splitlines()) <= _WIDTH - 2 and \
            not ex.shown_as_transpose(s):
        lines += ["  " + line for line in grid.splitlines()]
    if ex.shown_as_transpose(s):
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
    for source, items in ex.by_element(s):
        lines += _wrap_items(f"{source}: ", [f"({e.row}, {e.col}) {t}"
                                             for e, t in items], "; ", "    ", "        ")
    return lines


def text(ex: Explanation) -> str:
    """The explanation as plain text."""
    head = f"{ex.name}: {ex.model} model, " + (
        "with unsprung masses" if ex.unsprung else "reduced (no unsprung masses)")
    parts = [head, "\n".join(layout_lines(ex)), "\n".join(grid_lines(ex)),
             "\n".join(symbol_lines(ex))]
    for mat in ("M", "B", "C"):
        subs = [s for s in ex.shown() if s.matrix == mat]
        if not subs:
            continue
        block = [f"{mat}: {_MATRIX_TITLES[mat]} ({ex.system.method} assembly)"]
        for s in subs:
            block += ["", *submatrix_lines(ex, s)]
        parts.append("\n".join(block))
    return "\n\n".join(parts) + "\n"


# -- markdown --------------------------------------------------------------------------------


def markdown(ex: Explanation) -> str:
    """The explanation as Markdown with LaTeX math (renders in a notebook)."""
    out = [f"# {ex.name}", "",
           f"{ex.model} model, " + ("with unsprung masses" if ex.unsprung else
                                      "reduced (no unsprung masses)") + ".", "",
           "## Block layout (paper eq. 4)", "",
           "| block | size | coordinates | from |", "|---|---|---|---|"]
    for c in ex.coordinates:
        size = {1: f"n = {ex.n}", 2: f"p = {ex.p}", 3: f"m = {ex.m}"}[c.block]
        out.append(f"| {c.block} | {size} | `{c.name}` | {c.source} |")
    out += ["", f"$C\\,[n+p+m, n+p+m] = [{ex.n_dof}, {ex.n_dof}]$", "",
            "## Submatrices", ""]
    sizes = {1: ex.n, 2: ex.p, 3: ex.m}
    nonzero = {s.name for s in ex.submatrices if s.matrix == "C"}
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
    for r in ex.symbols.values():
        by_element.setdefault(r.element, []).append(f"${r.name.latex}$ {r.role}")
    for el, items in by_element.items():
        out.append(f"- **{el}**: " + ", ".join(items))
    for mat in ("M", "B", "C"):
        subs = [s for s in ex.shown() if s.matrix == mat]
        if not subs:
            continue
        out += ["", f"## {mat}: {_MATRIX_TITLES[mat]}"]
        for s in subs:
            out += ["", f"### $[{_block_tex(s.name)}]$, {s.shape[0]} × {s.shape[1]}", ""]
            if ex.shown_as_transpose(s):
                out.append(f"$[{_block_tex(s.name)}] = [{_block_tex(s.transpose_of)}]^T$")
                continue
            out += [f"Rows {_md_names(s.rows)}; columns {_md_names(s.cols)}.", "",
                    "$$", f"[{_block_tex(s.name)}] = {latex_bmatrix(s.value, ex.names)}", "$$", "",
                    "Members by element:", ""]
            for source, items in ex.by_element(s):
                out.append(f"- {source}: " + "; ".join(
                    f"`({e.row}, {e.col})` ${latex_expr(t, ex.names)}$" for e, t in items))
    return "\n".join(out) + "\n"


# -- LaTeX -----------------------------------------------------------------------------------


def latex(ex: Explanation) -> str:
    """The explanation as a LaTeX fragment (amsmath), ready for a paper."""
    out = [f"% ridecomfort explain: {ex.name}",
           f"% q = [{', '.join(c.name for c in ex.coordinates)}]",
           "\\paragraph{Block layout (eq. 4).}",
           f"$n = {ex.n}$ added-mass, $p = {ex.p}$ body and $m = {ex.m}$ wheel "
           f"coordinates; $C\\,[n+p+m, n+p+m] = [{ex.n_dof}, {ex.n_dof}]$.",
           "\\begin{itemize}"]
    for c in ex.coordinates:
        out.append(f"  \\item \\texttt{{{latex_text(c.name)}}} (block {c.block}): "
                   f"{latex_text(c.source)}")
    out.append("\\end{itemize}")
    for mat in ("M", "B", "C"):
        subs = [s for s in ex.shown() if s.matrix == mat]
        if not subs:
            continue
        out.append(f"\\paragraph{{{mat}: {_MATRIX_TITLES[mat]}.}}")
        for s in subs:
            if ex.shown_as_transpose(s):
                out.append(f"\\[ [{_block_tex(s.name)}] = [{_block_tex(s.transpose_of)}]^T "
                           "\\]")
                continue
            out.append(f"\\[\n[{_block_tex(s.name)}] = {latex_bmatrix(s.value, ex.names)}\n\\]")
            out.append("\\begin{itemize}")
            for source, items in ex.by_element(s):
                out.append(f"  \\item {latex_text(source)}: " + "; ".join(
                    f"\\texttt{{({latex_text(e.row)}, {latex_text(e.col)})}} "
                    f"${latex_expr(t, ex.names)}$" for e, t in items))
            out.append("\\end{itemize}")
    return "\n".join(out) + "\n"


# -- Jupyter ---------------------------------------------------------------------------------


def repr_latex(ex: Explanation) -> str:
    parts = [f"\\text{{{latex_text(ex.name)}: }} n = {ex.n},\\ p = {ex.p},\\ "
             f"m = {ex.m}"]
    for s in ex.shown():
        if ex.shown_as_transpose(s):
            parts.append(f"[{_block_tex(s.name)}] = [{_block_tex(s.transpose_of)}]^T")
        else:
            parts.append(f"[{_block_tex(s.name)}] = {latex_bmatrix(s.value, ex.names)}")
    return "$$\\begin{gathered}\n" + " \\\\\n".join(parts) + "\n\\end{gathered}$$"


def repr_html(ex: Explanation) -> str:
    esc = html.escape
    out = [f"<h3>{esc(ex.name)}</h3>",
           f"<p>{esc(ex.model)} model; n = {ex.n} added-mass, p = {ex.p} body, "
           f"m = {ex.m} wheel DOF; C [{ex.n_dof}, {ex.n_dof}]</p>",
           "<table><tr><th>block</th><th>coordinate</th><th>from</th></tr>"]
    for c in ex.coordinates:
        out.append(f"<tr><td>{c.block}</td><td><code>{esc(c.name)}</code></td>"
                   f"<td>{esc(c.source)}</td></tr>")
    out.append("</table>")
    for s in ex.shown():
        out.append(f"<h4>[{esc(s.name)}] {s.shape[0]} &times; {s.shape[1]}</h4>")
        if ex.shown_as_transpose(s):
            out.append(f"<p>= [{esc(s.transpose_of)}]<sup>T</sup></p>")
            continue
        out.append(html_matrix(s.value, s.rows, s.cols, names=ex.names))
        out.append("<ul>")
        for source, items in ex.by_element(s):
            out.append(f"<li>{esc(source)}: " + "; ".join(
                f"<code>({esc(e.row)}, {esc(e.col)})</code> \\({esc(latex_expr(t, ex.names))}\\)"
                for e, t in items) + "</li>")
        out.append("</ul>")
    return "\n".join(out)



def _block_tex(name: str) -> str:
    return f"{name[0]}_{{{name[1:]}}}"


def _wrap_items(head: str, items: list[str], sep: str, indent: str, sub: str) -> list[str]:
    """Lines of at most _WIDTH characters, breaking between items (within one only if it is
    too long for a line of its own)."""
    lines: list[str] = []
    line = indent + head
    if len(line) > _WIDTH:      # a head too long for one line goes on under itself
        *lines, line = textwrap.wrap(line, _WIDTH, subsequent_indent=sub,
                                     break_on_hyphens=False, break_long_words=False)
        line += " "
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
    """Two columns; a second column too long for the line goes on, under itself."""
    width = max([len(a) for a, _ in rows] + [0])
    out = []
    for a, b in rows:
        head = f"{indent}{a.ljust(width)}  "
        out += textwrap.wrap(b, _WIDTH, initial_indent=head,
                             subsequent_indent=" " * min(len(head) + 2, _WIDTH // 2),
                             break_on_hyphens=False) if len(head) + len(b) > _WIDTH else \
            [head + b]
    return out


def _md_names(names: tuple[str, ...]) -> str:
    return ", ".join(f"`{n}`" for n in names)


def _span(names: tuple[str, ...]) -> str:
    return names[0] if len(names) == 1 else f"{names[0]} .. {names[-1]}"

