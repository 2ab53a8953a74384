"""The induction page: the walk over the paper's sequence as one self-contained HTML page.

:func:`induction_page` shows an :class:`~ridecomfort.teaching.induction.InductionReport`
(the paper's sequence 4 -> 6 -> 8 wheels, 0 -> 1 -> 2 added masses, section
2): a step selector; per step the 3 x 3 block grids of C, M, B (and the road
matrices Kh, Bh) drawn to scale with n, p, m, the blocks that are new or gain
members highlighted by colour *and* pattern *and* label; every member with
its formula and the element it comes from (on hover, focus or click, and in
a list that needs no script); every claim with its PASS / FAIL / COND / N/A
verdict and its evidence or counter-example; and a table of the claims over
all steps.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Any

from ..elements import symbol_table
from ..elements import terms as traced_terms
from ..induction_render import beyond
from .formula import TIMES, Formulas, esc
from .frame import (
    ENTRY_WORDS,
    MATRICES,
    SQUARE,
    TITLES,
    Cell,
    generator,
    grid,
    legend_compact,
    legend_grid,
    legend_status,
    page,
    sizes,
    slug,
    sources_text,
    status_html,
    tag,
    trace_html,
)

__all__ = ["induction_page"]


def induction_page(report: Any, *, title: str | None = None) -> str:
    """The induction walk as one self-contained HTML page.

    Parameters
    ----------
    report : InductionReport
        From :func:`ridecomfort.teaching.induction.walk`; read through its ``steps``
        (each with ``vehicle``, ``derived``, ``changes``, ``claims``, ...),
        ``settings``, ``counts()`` and ``summary()``.
    title : str, optional
        The page's title; default from the walk's settings.

    Returns
    -------
    str
        The HTML document.  Per step: C, M, B (and Kh, Bh) as grids of the
        derived matrices (those the claims are checked on, paper section 2),
        each member traced to its element by the symbols of CONTRACT.md section 6;
        the increment over the previous step; the claims.

    Examples
    --------
    >>> from ridecomfort.teaching.induction import walk
    >>> page = induction_page(walk(axles=(2, 2), added=(0, 1), unsprung="no"))
    >>> page.startswith("<!DOCTYPE html>") and 'id="step-2"' in page
    True
    """
    steps = tuple(report.steps)
    tables = [symbol_table(s.vehicle) for s in steps]
    fm = Formulas({sym: role.name for table in tables for sym, role in table.items()})
    st = dict(getattr(report, "settings", {}) or {})
    kind = str(st.get("kind", "")).replace("_", "-")
    heading = title or "The induction argument, step by step"
    what = ", ".join(x for x in (
        f"{st['wheels']} wheels" if st.get("wheels") else "",
        f"{st['added_range']} added masses" + (f" ({kind})" if kind else "")
        if st.get("added_range") else "",
        f"{st['model']} model" if st.get("model") else "") if x) + beyond(st)
    body = ['<a class="skip" href="#steps">Skip to the steps</a>', "<header>",
            f"<h1>{esc(heading)}</h1>",
            f'<p class="lead">The paper\'s sequence of vehicles{": " + esc(what) if what else ""}'
            ". At each step M, B, C, Kh, Bh are derived from the energies by Lagrange's "
            "equation and assembled by the block pattern; the grids show the derived matrices "
            "and what the step adds, and the paper's claims are checked on them.</p>",
            f"<p><strong>{esc(report.summary())}</strong></p>",
            '<ul class="toc"><li><a href="#steps">Steps</a></li><li><a href="#overview">'
            'Claims at every step</a></li><li><a href="#how">How to read this page</a></li>'
            "</ul>", "</header>", '<main id="main">',
            '<nav class="steps" id="steps" aria-labelledby="steps-h">',
            '<h2 id="steps-h">Steps</h2><ol>']
    for s in steps:
        body.append(f'<li><a class="tab" id="tab-{s.index}" href="#step-{s.index}">'
                    f'<span class="n">{s.index}</span>{esc(s.label)}</a></li>')
    body += ["</ol>", '<div class="tools"><button type="button" id="all-steps" hidden '
             'aria-pressed="false">Show all steps</button>'
             '<span id="step-status" class="muted" aria-live="polite"></span></div>', "</nav>"]
    previous, old_table = None, {}
    for s, table in zip(steps, tables, strict=True):
        body.append(_step_html(s, previous, len(steps), table, fm, old_table))
        previous, old_table = s, table
    body.append(_overview_html(steps))
    body += ['<section id="how"><h2>How to read this page</h2>',
             "<p>Each matrix is drawn entry by entry, to scale: its rows and columns are split "
             "into the paper's blocks, n added-mass, p body and m wheel coordinates (eq. 4), so "
             "the block [c<sub>ij</sub>] is a rectangle of its true size. Point at, focus or "
             "click an entry to see its formula and the element it comes from; every entry is "
             "also listed under <em>Members</em> in each step.</p>",
             legend_grid(), "<h3>Verdicts of the claims</h3>", legend_status(),
             "<p>Keyboard: <kbd>Tab</kbd> reaches the step tabs, <kbd>←</kbd> <kbd>→</kbd> "
             "<kbd>Home</kbd> <kbd>End</kbd> choose a step; in a grid the arrow keys move from "
             "entry to entry and <kbd>Esc</kbd> closes the details. Without the script all "
             "steps are shown one after the other.</p></section>"]
    body += ["</main>", f"<footer>Generated by {esc(generator())}: "
             "<code>ridecomfort induction --format html</code>. Self-contained: no network "
             "access is needed to view it.</footer>"]
    return page(heading, "\n".join(body), generator=generator())




def _changes_by_entry(step: Any) -> dict[tuple[str, str, str], Any]:
    """(matrix, row, col) -> Change; a change listed for (r, c) of a symmetric matrix is also
    the change of (c, r) (the walk lists the blocks on and above the diagonal; the claims
    c21_c12T and c32_c23T check the symmetry)."""
    out: dict[tuple[str, str, str], Any] = {}
    for ch in step.changes:
        out[ch.matrix, ch.row, ch.col] = ch
    for ch in step.changes:
        if ch.matrix in SQUARE:
            out.setdefault((ch.matrix, ch.col, ch.row), ch)
    return out


def _block_states(step: Any, previous: Any, matrix: str, by_entry: Mapping) -> dict[str, str]:
    """Each block of `matrix` at `step`: new, grows, loses, member or zero."""
    import sympy

    sysn = step.derived
    square = matrix in SQUARE
    mat = sysn.matrix(matrix)
    rows = sysn.dof
    cols = sysn.dof if square else sysn.inputs
    kinds: dict[str, set[str]] = {}
    has: dict[str, bool] = {}
    for i in range(mat.shape[0]):
        for j in range(mat.shape[1]):
            name = sysn.block_name(matrix, i, j)
            has.setdefault(name, False)
            if mat[i, j] != 0:
                has[name] = True
            ch = by_entry.get((matrix, rows[i], cols[j]))
            if ch is not None:
                kinds.setdefault(name, set()).add(ch.kind)
    before: dict[str, bool] = {}
    if previous is not None:
        old = previous.derived
        omat = old.matrix(matrix)
        for i in range(omat.shape[0]):
            for j in range(omat.shape[1]):
                name = old.block_name(matrix, i, j)
                before[name] = before.get(name, False) or sympy.expand(omat[i, j]) != 0
    out = {}
    for name, nonzero in has.items():
        k = kinds.get(name, set())
        if previous is not None and nonzero and not before.get(name, False):
            out[name] = "new"
        elif k - {"gains", "loses"}:
            out[name] = "grows"       # new members (new rows or columns)
        elif "gains" in k:
            out[name] = "gains"       # old members gain terms
        elif "loses" in k:
            out[name] = "loses"
        else:
            out[name] = "member" if nonzero else "zero"
    return out


def _step_html(s: Any, previous: Any, total: int, table: Mapping, fm: Formulas,
               old_table: Mapping) -> str:
    sysn = s.derived
    n, p, m = sizes(sysn)
    pre = f"s{s.index}"
    by_entry = _changes_by_entry(s)
    out = [f'<section class="step" id="step-{s.index}">',
           f"<h2>Step {s.index} of {total}: {esc(s.label)}</h2>",
           f'<p class="facts">n = {n}, p = {p}, m = {m}: C is {sysn.n_dof} {TIMES} '
           f"{sysn.n_dof}" + (f"; the paper's {esc(s.paper)}" if s.paper else "") + ".</p>"]
    if s.added:
        facts = [f"Adds <strong>{esc(s.added)}</strong>."]
        if s.new_dof:
            facts.append("New coordinates: " + ", ".join(f"<code>{esc(d)}</code>"
                                                         for d in s.new_dof) + ".")
        if s.new_inputs:
            facts.append("New road inputs: " + ", ".join(f"<code>{esc(d)}</code>"
                                                         for d in s.new_inputs) + ".")
        removed = getattr(s, "removed_dof", ())
        if removed:
            facts.append("Removed coordinates: " + ", ".join(f"<code>{esc(d)}</code>"
                                                             for d in removed)
                         + " (their members are listed below as removed).")
        if s.renamed:
            facts.append("Listed in the paper's order, so these rows move: " + ", ".join(
                f"<code>{esc(a)}</code> → <code>{esc(b)}</code>" for a, b in s.renamed) + ".")
        out.append(f"<p>{' '.join(facts)}</p>")
    else:
        out.append("<p>The base case: every member below is derived from the energies.</p>")
    nav = []
    if s.index > 1:
        nav.append(f'<a class="goto" href="#step-{s.index - 1}" data-step="{s.index - 1}">'
                   f"← step {s.index - 1}</a>")
    if s.index < total:
        nav.append(f'<a class="goto" href="#step-{s.index + 1}" data-step="{s.index + 1}">'
                   f"step {s.index + 1} →</a>")
    out.append(f'<div class="stepnav">{"".join(nav)}</div>')
    grids: dict[str, str] = {}
    members: dict[str, list[str]] = {}
    for mat in MATRICES:
        grids[mat], members[mat] = _step_matrix(s, previous, mat, table, fm, by_entry, pre)
    out.append(legend_compact())
    out.append('<div class="grids">' + "".join(grids[k] for k in SQUARE[::-1]) + "</div>")
    out.append('<details class="road"><summary>Road inputs: Kh and Bh</summary>'
               '<div class="grids">' + grids["Kh"] + grids["Bh"] + "</div></details>")
    out.append(_changes_html(s, table, fm, pre, old_table))
    out.append(_claims_html(s, pre))
    out.append(f"<h3>Members at step {s.index}</h3>")
    for mat in MATRICES:
        items = members[mat]
        out.append(f'<details class="members"><summary>{esc(TITLES[mat])}: {len(items)} '
                   f'non-zero members</summary><ul class="members">{"".join(items)}</ul>'
                   "</details>")
    out.append("</section>")
    return "\n".join(out)


def _step_matrix(s: Any, previous: Any, mat: str, table: Mapping, fm: Formulas,
                 by_entry: Mapping, pre: str) -> tuple[str, list[str]]:
    """The grid of one matrix at one step and the list items of its members."""
    sysn = s.derived
    square = mat in SQUARE
    value = sysn.matrix(mat)
    rows = sysn.dof
    cols = sysn.dof if square else sysn.inputs
    states = _block_states(s, previous, mat, by_entry)
    cells: dict[tuple[int, int], Cell] = {}
    items: list[str] = []
    for i in range(value.shape[0]):
        for j in range(value.shape[1]):
            x = value[i, j]
            ch = by_entry.get((mat, rows[i], cols[j]))
            if x == 0 and (ch is None or ch.kind != "loses"):
                continue
            block = sysn.block_name(mat, i, j)
            where = f"{mat}[{rows[i]}, {cols[j]}]"
            state = ch.kind if ch is not None else "member"
            ident = f"{pre}-{mat}-{i}-{j}"
            if x == 0:     # linked to the change, listed at its own (row, col)
                ident = _lost_id(pre, mat, rows.index(ch.row), cols.index(ch.col))
                cells[i, j] = Cell("loses", f"{where}, block [{block}]: becomes 0",
                                    f"{where} = 0 (was {ch.old})", f"#{ident}")
                continue
            terms = traced_terms(x, table)
            words = ENTRY_WORDS.get(state, state)
            change = ""
            if ch is not None and state == "gains":
                change = f" gains {fm.math(ch.delta)}"
            title = f"{where} = {x} ({words}); " + sources_text(terms)
            cells[i, j] = Cell(state, f"{where}, block [{block}]: {words}", title, f"#{ident}")
            badge = tag(state, words) if state != "member" else ""
            items.append(f'<li id="{ident}"><span class="where">{esc(where)}</span> '
                         f'<span class="muted">[{esc(block)}]</span> = {fm.math(x)}{badge}{change}'
                         f"{trace_html(terms, fm)}</li>")
    caption = (f"{esc(TITLES[mat])}, {len(rows)} {TIMES} {len(cols)}")
    drawn = grid(matrix=mat, ident=f"{pre}-{mat}", rows=rows, cols=cols,
                 row_sizes=sizes(sysn), col_sizes=sizes(sysn) if square else None,
                 cells=cells, block_state=states, caption=caption)
    return drawn, items


def _lost_id(pre: str, mat: str, i: int, j: int) -> str:
    """The id of the change that makes entry (i, j) of `mat` 0."""
    return f"{pre}-d{mat}-{i}-{j}"


def _changes_html(s: Any, table: Mapping, fm: Formulas, pre: str, old_table: Mapping) -> str:
    if not s.added:
        return ""
    out = [f"<h3>What step {s.index} adds</h3>",
           "<p class=\"muted\">Entry by entry, the derived matrices minus those of the previous "
           "step (blocks on and above the diagonal; the others are their transposes).</p>"]
    mats = list(dict.fromkeys([*MATRICES, *(c.matrix for c in s.changes)]))
    sysn = s.derived
    for mat in mats:
        chs = [c for c in s.changes if c.matrix == mat]
        if not chs:
            out.append(f"<h4>Δ{esc(mat)}: no change</h4>")
            continue
        blocks: dict[str, set[str]] = {}
        for c in chs:
            blocks.setdefault(c.block, set()).add(c.kind)
        head = ", ".join(f"[{esc(b)}] {esc('/'.join(sorted(k)))}" for b, k in blocks.items())
        out.append(f"<h4>Δ{esc(mat)}: {head}</h4><ul class=\"changes\">")
        cols = sysn.dof if mat in SQUARE else sysn.inputs
        for c in chs:
            where = f"{c.matrix}[{c.row}, {c.col}]"
            if c.kind == "loses":
                ident = f' id="{_lost_id(pre, mat, sysn.dof.index(c.row), cols.index(c.col))}"' \
                    if c.row in sysn.dof and c.col in cols else ""
                out.append(f'<li{ident}><span class="where">{esc(where)}</span> = 0 '
                           f"(was {fm.math(c.old)}){tag('loses', 'becomes 0')}</li>")
                continue
            if c.kind == "removed":     # a coordinate the step removes: not in the grids
                out.append(f'<li><span class="where">{esc(where)}</span> removed (was '
                           f"{fm.math(c.old)}){tag('removed', ENTRY_WORDS['removed'])}"
                           f"{trace_html(traced_terms(c.old, old_table), fm)}</li>")
                continue
            op = "=" if c.kind == "new" else "+="
            terms = traced_terms(c.delta, table)
            out.append(f'<li><span class="where">{esc(where)}</span> {op} {fm.math(c.delta)}'
                       f"{tag(c.kind, ENTRY_WORDS.get(c.kind, c.kind))}"
                       f"{trace_html(terms, fm)}</li>")
        out.append("</ul>")
    return "\n".join(out)


def _claims_html(s: Any, pre: str) -> str:
    out = [f"<h3>Claims at step {s.index}</h3>", '<div class="scroll"><table class="data">',
           '<tr><th scope="col">verdict</th><th scope="col">claim</th><th scope="col">the '
           'paper says</th><th scope="col">evidence or counter-example</th></tr>']
    for c in s.claims:
        cond = (f'<br><span class="muted">holds only {esc(c.condition)}</span>'
                if c.condition and c.status == "COND" else "")
        out.append(f'<tr id="{pre}-claim-{slug(c.id)}"><td>{status_html(c.status)}</td>'
                   f"<td><code>{esc(c.id)}</code></td><td>{esc(c.statement)} "
                   f'<span class="muted">[{esc(c.source)}]</span></td>'
                   f"<td>{esc(c.evidence)}{cond}</td></tr>")
    out.append("</table></div>")
    return "\n".join(out)


def _overview_html(steps: Sequence[Any]) -> str:
    ids: dict[str, Any] = {}
    for s in steps:
        for c in s.claims:
            ids.setdefault(c.id, c)
    out = ['<section id="overview"><h2>Claims at every step</h2>',
           '<div class="scroll"><table class="data"><tr><th scope="col">claim</th>'
           + "".join(f'<th scope="col"><a href="#step-{s.index}">step {s.index}</a></th>'
                     for s in steps) + "</tr>"]
    for cid, first in ids.items():
        cells = []
        for s in steps:
            hit = next((c for c in s.claims if c.id == cid), None)
            cells.append("<td></td>" if hit is None else
                         f'<td><a href="#s{s.index}-claim-{slug(cid)}" '
                         f'title="{esc(hit.evidence)}">{status_html(hit.status)}</a></td>')
        out.append(f'<tr><th scope="row"><code>{esc(cid)}</code><br><span class="muted">'
                   f"{esc(first.statement)}</span></th>{''.join(cells)}</tr>")
    out.append("</table></div></section>")
    return "\n".join(out)

