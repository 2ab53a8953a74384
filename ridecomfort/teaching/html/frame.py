"""The frame of the teaching pages: the document, its style and script, the block grids.

What :mod:`.induction` and :mod:`.explain` share: the document around a
page's body (a Content-Security-Policy that forbids any fetch, the inline
style sheet ``page.css`` and the one inline script ``page.js``, package data
read with :mod:`importlib.resources`), a matrix drawn to scale as a grid of
its entries with the paper's blocks outlined, the legends, a member traced
to its elements, and :func:`save`.

Colours are paired with patterns and glyphs (new: blue, hatched, ``●``;
gains: orange, dotted, ``+``), so no information is carried by red against
green.
"""

from __future__ import annotations

import base64
import functools
import hashlib
import re
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass
from importlib import resources
from pathlib import Path
from typing import Any

from .formula import TIMES, Formulas, esc

__all__ = ["MATRICES", "SQUARE", "TITLES", "LETTER", "BLOCK_WHAT", "GLYPH", "ENTRY_WORDS",
           "BLOCK_WORDS", "Cell", "page", "generator", "status_html", "tag", "slug",
           "block_name", "grid", "legend_grid", "legend_compact", "legend_status",
           "trace_html", "sources_text", "sizes", "save", "style", "script"]

MATRICES = ("C", "M", "B", "Kh", "Bh")
SQUARE = ("M", "B", "C")
TITLES = {"M": "inertia matrix M", "B": "damping matrix B", "C": "stiffness matrix C",
           "Kh": "road-height input matrix Kh", "Bh": "road-rate input matrix Bh"}
LETTER = {1: "n", 2: "p", 3: "m"}
BLOCK_WHAT = {1: "added masses", 2: "body", 3: "wheels"}
#: What each entry state draws in a grid cell (a shape, not only a colour).
GLYPH = {"member": "•", "new": "●", "gains": "+", "loses": "○", "agree": "✓",
          "differ": "✗", "zero": ""}
ENTRY_WORDS = {"member": "member", "new": "new member", "gains": "gains terms",
                "loses": "becomes 0", "removed": "removed with its coordinate",
                "agree": "agrees", "differ": "differs", "zero": "0"}
BLOCK_WORDS = {"new": "new", "grows": "+ members", "gains": "+ terms", "loses": "− members",
                "member": "", "zero": "zero", "empty": "empty", "agree": "agrees",
                "differ": "differs"}
_STATUS_GLYPH = {"PASS": "✓", "FAIL": "✗", "COND": "◐", "N/A": "–"}
_STATUS_MEANING = {
    "PASS": "holds at this step",
    "FAIL": "does not hold where it should: the walk's exit status is 1",
    "COND": "holds only under a condition that this step does not meet; the "
            "counter-example is shown",
    "N/A": "nothing to check at this step (a block is empty, or the base case)",
}

@functools.cache
def style() -> str:
    """The pages' style sheet (``page.css`` beside this module)."""
    return resources.files(__package__).joinpath("page.css").read_text(encoding="utf-8")


@functools.cache
def script() -> str:
    """The pages' one script (``page.js`` beside this module): steps, grids, the inspector."""
    return resources.files(__package__).joinpath("page.js").read_text(encoding="utf-8")


# -- the page frame ----------------------------------------------------------------------------


def page(title: str, body: str, *, generator: str) -> str:
    """The whole document: head with the CSP, styles, body, the script."""
    code = "\n" + script()
    digest = base64.b64encode(hashlib.sha256(code.encode("utf-8")).digest()).decode("ascii")
    csp = (f"default-src 'none'; style-src 'unsafe-inline'; script-src 'sha256-{digest}'; "
           "img-src data:; base-uri 'none'; form-action 'none'")
    return (
        "<!DOCTYPE html>\n"
        '<html lang="en">\n<head>\n<meta charset="utf-8">\n'
        '<meta name="viewport" content="width=device-width, initial-scale=1">\n'
        f'<meta http-equiv="Content-Security-Policy" content="{csp}">\n'
        f'<meta name="generator" content="{esc(generator)}">\n'
        f"<title>{esc(title)}</title>\n<style>\n{style()}</style>\n</head>\n<body>\n"
        f"{body}\n"
        '<aside id="inspector" hidden aria-live="polite" aria-label="Member details">'
        '<button type="button" class="close" aria-label="Close the details">×</button>'
        '<div class="inspector-body"></div></aside>\n'
        f"<script>{code}</script>\n</body>\n</html>\n"
    )


def generator() -> str:
    from ..._version import __version__

    return f"ridecomfort {__version__}"


def status_html(status: str) -> str:
    key = {"PASS": "pass", "FAIL": "fail", "COND": "cond", "N/A": "na"}.get(status, "other")
    glyph = _STATUS_GLYPH.get(status, "•")
    return f'<span class="st st-{key}">{glyph} {esc(status)}</span>'


def tag(kind: str, text: str | None = None) -> str:
    cls = re.sub(r"[^a-z0-9]+", "-", kind.lower())
    return f'<span class="tag t-{cls}">{esc(text if text is not None else kind)}</span>'


def slug(text: str) -> str:
    return re.sub(r"[^A-Za-z0-9_-]+", "-", text).strip("-") or "x"


# -- the block grid ----------------------------------------------------------------------------


@dataclass(frozen=True)
class Cell:
    """One non-zero (or changed) entry of a grid: its state, its words, its target."""

    state: str
    label: str          # short, for the inspector and screen readers
    title: str          # long plain text, the browser's tooltip without the script
    href: str = ""


def _blocks(sizes: Sequence[int]) -> list[tuple[int, int, int]]:
    """(block index 1.., first index, size) of consecutive blocks."""
    out, start = [], 0
    for k, size in enumerate(sizes, start=1):
        out.append((k, start, size))
        start += size
    return out


def block_name(matrix: str, i: int, j: int | None) -> str:
    """The paper's submatrix name: ``c23``; the road matrices by row block only: ``kh3``."""
    return f"{matrix.lower()}{i}" + ("" if j is None else str(j))


def grid(*, matrix: str, ident: str, rows: Sequence[str], cols: Sequence[str],
          row_sizes: Sequence[int], col_sizes: Sequence[int] | None,
          cells: Mapping[tuple[int, int], Cell], block_state: Mapping[str, str],
          caption: str, col_label: str = "inputs") -> str:
    """The entries of one matrix drawn to scale, blocks outlined and highlighted.

    `col_sizes` None: a road matrix, its columns one block of inputs.
    """
    nr, nc = len(rows), len(cols)
    rblocks = _blocks(row_sizes)
    cblocks = _blocks(col_sizes) if col_sizes is not None else [(0, 0, nc)]
    # Explicitly placed: the corner, the block labels (row 1, column 1); the block outlines
    # are absolutely positioned on their grid lines, so they take no cells.  Everything
    # else (column names, then each row's name and entries) flows into place in order.
    out = [f'<figure class="matrix" id="{ident}">',
           f"<figcaption>{caption}</figcaption>",
           f'<div class="grid" role="group" aria-label="{esc(matrix)}: {nr} by {nc} entries" '
           f'data-matrix="{esc(matrix)}" data-cols="{nc}" style="--rows:{nr};--cols:{nc}">',
           '<div class="corner"></div>']
    for bj, start, size in cblocks:
        if size:
            label = (f"{LETTER[bj]} = {size}" if size > 1 else f"{LETTER[bj]}={size}") if bj \
                else f"{col_label} ({size})"
            out.append(f'<div class="bh" style="grid-column:{start + 3}/{start + size + 3}">'
                       f"{esc(label)}</div>")
    for bi, start, size in rblocks:
        if size:
            label = f"{LETTER[bi]} = {size}" if size > 1 else f"{LETTER[bi]}={size}"
            out.append(f'<div class="bv" style="grid-row:{start + 3}/{start + size + 3}">'
                       f"{esc(label)}</div>")
    for bi, r0, rs in rblocks:
        for bj, c0, cs in cblocks:
            if not (rs and cs):
                continue
            bname = block_name(matrix, bi, bj or None)
            state = block_state.get(bname, "zero")
            out.append(f'<div class="blk b-{state}" data-block="{bname}" style="grid-area:'
                       f'{r0 + 3}/{c0 + 3}/{r0 + rs + 3}/{c0 + cs + 3}"></div>')
    out += [f'<div class="cn">{esc(name)}</div>' for name in cols]
    for i in range(nr):
        out.append(f'<div class="rn">{esc(rows[i])}</div>')
        for j in range(nc):
            cell = cells.get((i, j))
            if cell is None:
                out.append('<span class="c"></span>')
                continue
            attrs = (f'class="c e-{cell.state}" aria-label="{esc(cell.label)}" '
                     f'title="{esc(cell.title)}"')
            glyph = GLYPH.get(cell.state, "◆")
            if cell.href:
                out.append(f'<a {attrs} href="{cell.href}">{glyph}</a>')
            else:
                out.append(f"<span {attrs}>{glyph}</span>")
    out.append("</div>")
    out.append(_size_table(matrix, row_sizes, col_sizes, block_state, nc))
    out.append("</figure>")
    return "\n".join(out)


def _size_table(matrix: str, row_sizes: Sequence[int], col_sizes: Sequence[int] | None,
                block_state: Mapping[str, str], n_cols: int) -> str:
    """The paper's size table of the blocks of one matrix, with each block's state."""
    cols = list(enumerate(col_sizes, start=1)) if col_sizes is not None else [(0, n_cols)]
    head = "".join(f'<th scope="col">{LETTER[j]} = {s}</th>' if j else
                   f'<th scope="col">inputs ({s})</th>' for j, s in cols)
    out = [f'<table class="sizes"><caption class="muted">blocks of {esc(matrix)}</caption>',
           f"<tr><td></td>{head}</tr>"]
    for i, rs in enumerate(row_sizes, start=1):
        cells = []
        for j, cs in cols:
            name = block_name(matrix, i, j or None)
            state = block_state.get(name, "zero") if rs and cs else "empty"
            words = BLOCK_WORDS.get(state, state)
            badge = tag(state, words) if state in ("new", "grows", "gains", "loses", "differ") \
                else (
                f' <span class="muted">{esc(words)}</span>' if words else "")
            cells.append(f'<td class="k-{state}">[{esc(name)}] {rs} {TIMES} {cs}{badge}</td>')
        out.append(f'<tr><th scope="row">{LETTER[i]} = {rs}</th>{"".join(cells)}</tr>')
    out.append("</table>")
    return "\n".join(out)


def legend_grid() -> str:
    swatch = "".join(
        f'<li><span class="swatch b-{s}"></span>{esc(w)}</li>' for s, w in (
            ("new", "new block: it had no members before this step (blue, hatched)"),
            ("grows", "block that gains members, or whose members gain terms (orange, dotted)"),
            ("loses", "block that loses members (violet, striped)"),
            ("member", "block with members, unchanged (grey)"),
            ("zero", "block whose members are all 0 (white)")))
    glyphs = "".join(
        f'<li><span class="glyph e-{s}">{GLYPH[s]}</span>{esc(w)}</li>' for s, w in (
            ("new", "new member (a new row or column)"),
            ("gains", "old member that gains terms"),
            ("loses", "member that becomes 0"),
            ("member", "member, unchanged")))
    return (f'<div class="grids"><div><h3>Blocks</h3><ul class="members">{swatch}</ul></div>'
            f'<div><h3>Members</h3><ul class="members">{glyphs}</ul></div></div>')


def legend_compact() -> str:
    blocks = "".join(f'<span class="key"><span class="swatch b-{s}"></span>{esc(w)}</span>'
                     for s, w in (("new", "new block"), ("grows", "gains members or terms"),
                                  ("member", "unchanged")))
    glyphs = "".join(f'<span class="key"><span class="glyph e-{s}">{GLYPH[s]}</span>'
                     f"{esc(w)}</span>" for s, w in (("new", "new member"),
                                                      ("gains", "gains terms"),
                                                      ("loses", "becomes 0"),
                                                      ("member", "unchanged")))
    return (f'<p class="legend" aria-label="Legend">{blocks}<span class="sep"></span>{glyphs}'
            '<a href="#how">legend</a></p>')


def legend_status() -> str:
    items = "".join(f"<li>{status_html(s)} {esc(m)}</li>" for s, m in _STATUS_MEANING.items())
    return f'<ul class="members">{items}</ul>'


# -- tracing members to elements ---------------------------------------------------------------


def _shares(terms: Iterable[Any]) -> list[tuple[str, Any, list[str]]]:
    """Terms grouped by the element they come from: (source, sum of its terms, geometry)."""
    import sympy

    groups: dict[str, list[Any]] = {}
    geometry: dict[str, list[Any]] = {}
    for t in terms:
        groups.setdefault(t.source, []).append(t.value)
        seen = geometry.setdefault(t.source, [])
        for g in t.geometry:
            if g not in seen:
                seen.append(g)
    return [(source, sympy.Add(*values), geometry[source]) for source, values in groups.items()]


def trace_html(terms: Iterable[Any], fm: Formulas) -> str:
    """A member's terms grouped by element, each share as a formula, with its geometry."""
    items = []
    for source, share, geo in _shares(terms):
        where = "; ".join(f"{fm.math(g.symbol)}: {esc(g.role)} of {esc(g.element)}"
                          for g in geo)
        where = f' <span class="muted">(with {where})</span>' if where else ""
        items.append(f"<li>{fm.math(share)} from {esc(source)}{where}</li>")
    return f'<ul class="src">{"".join(items)}</ul>' if items else ""


def sources_text(terms: Iterable[Any]) -> str:
    """``from spring cc1 of added mass 1 (seat 1); ...``: the elements, once each."""
    return "from " + "; ".join(dict.fromkeys(t.source for t in terms))



def sizes(system: Any) -> tuple[int, int, int]:
    """The block sizes n, p, m of a system or an explanation."""
    return (system.n, system.p, system.m)


# -- writing -----------------------------------------------------------------------------------


def save(text: str, path: str | Path) -> None:
    """Write a page (or any text output) to `path`, UTF-8.

    Raises
    ------
    InputError
        The file cannot be written: ``path: cannot write 'x/y.html': No such file or
        directory`` (the CLI's exit status 2).
    """
    from ...exceptions import InputError

    try:
        Path(path).write_text(text, encoding="utf-8")
    except OSError as exc:
        raise InputError(f"path: cannot write {str(path)!r}: {exc.strerror or exc}") from None
