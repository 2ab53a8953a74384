"""Text, Markdown, LaTeX and JSON forms of an induction walk (:class:`.InductionReport`).

The renderers of :mod:`ridecomfort.teaching.induction`, one function per
form; the report's methods (``to_text``, ``to_markdown``, ``to_latex``,
``to_dict``, ``to_json``) call them.  Text lines are at most 100 characters;
symbols in Markdown and LaTeX are written as the paper writes them, with the
names of each step's parameter table.  The HTML page is
:func:`ridecomfort.teaching.html.induction_page`.
"""

from __future__ import annotations

import json
import textwrap
from typing import TYPE_CHECKING, Any

from ..io.formats import latex_expr, latex_text, matrix_text
from ..model.system import MATRIX_NAMES
from .claims import CLAIMS, STATUS_LEGEND, STATUSES
from .elements import symbol_names, symbol_table
from .sequence import axle_elements

if TYPE_CHECKING:
    from .increment import Change
    from .induction import InductionReport, Step

__all__ = ["to_dict", "to_json", "text", "brief_text", "title", "beyond", "step_text", "markdown",
           "latex"]

_WIDTH = 100


# -- renderers -------------------------------------------------------------
def to_dict(report: InductionReport) -> dict[str, Any]:
    """The JSON object of ``ridecomfort induction --format json``."""
    steps = []
    for s in report.steps:
        steps.append({
            "step": s.index, "label": s.label, "adds": s.added, "paper": s.paper,
            "sizes": {"n": s.vehicle.n, "p": s.vehicle.p, "m": s.vehicle.m},
            "dof": list(s.vehicle.dof), "new_dof": list(s.new_dof),
            "new_inputs": list(s.new_inputs), "removed_dof": list(s.removed_dof),
            "renamed": [list(r) for r in s.renamed],
            "changes": [c.to_dict() for c in s.changes],
            "C": [[str(v) for v in row] for row in s.derived.C.tolist()]
            if s.index == 1 else None,
            "claims": [c.to_dict() for c in s.claims],
            "vehicle": s.vehicle.to_dict(),
        })
    return {"ok": report.ok, "settings": report.settings, "counts": report.counts(),
            "summary": report.summary(), "steps": steps}


def to_json(report: InductionReport) -> str:
    return json.dumps(to_dict(report), indent=2)


def text(report: InductionReport, *, brief: bool = False) -> str:
    """The walk as text; `brief`: per step only what changes and the claims not PASS (a
    verdict on the same evidence as at an earlier step is not repeated)."""
    if brief:
        return brief_text(report)
    out = [*_wrap(title(report), "", "  "), "", *textwrap.wrap(
        "Each step's M, B, C, Kh, Bh are derived from the energies (Lagrange's equation) "
        "and assembled by the block pattern; the claims are checked on the derived "
        "matrices.", _WIDTH), "", "Claims [where the paper makes them]:"]
    width = max(len(c) for c in CLAIMS)
    for cid, (statement, source) in CLAIMS.items():
        out += _wrap(f"{cid:<{width}}  {statement} [{source}]", "  ", " " * (width + 4))
    out += ["", *textwrap.wrap("Status: " + STATUS_LEGEND + ".", _WIDTH,
                               subsequent_indent="  ")]
    for s in report.steps:
        out += ["", *step_text(report, s, width)]
    out += ["", report.summary()]
    return "\n".join(out) + "\n"


def brief_text(report: InductionReport) -> str:
    width = max(len(c) for c in CLAIMS)
    out = [*_wrap(title(report), "", "  "), ""]
    first: dict[tuple[str, str, str], int] = {}      # (claim, verdict, evidence) -> step
    for s in report.steps:
        v = s.vehicle
        out += _wrap(f"step {s.index}: {s.label} (n = {v.n}, p = {v.p}, m = {v.m})"
                     + (f", the paper's {s.paper}" if s.paper else ""), "", "  ")
        if s.added:
            new = f"; new coordinates {', '.join(s.new_dof)}" if s.new_dof else ""
            if s.removed_dof:
                new += f"; removed {', '.join(s.removed_dof)}"
            out += _wrap(f"adds {s.added}{new}", "  ", "    ")
            changed = s.changed_blocks()
            out += _wrap("; ".join(f"Δ{m} {', '.join(changed[m])}" for m in MATRIX_NAMES
                                   if m in changed), "  ", "    ")
        counts: dict[str, int] = {}
        for c in s.claims:
            counts[c.status] = counts.get(c.status, 0) + 1
        out.append("  claims: " + ", ".join(f"{counts[k]} {k}" for k in
                                            STATUSES if k in counts))
        for c in s.claims:
            if c.status in ("FAIL", "COND"):
                said = first.get((c.id, c.status, c.evidence))
                if said is not None:       # the same verdict on the same evidence: once
                    out.append(f"    {c.status:<4}  {c.id:<{width}}  as at step {said}")
                    continue
                first[c.id, c.status, c.evidence] = s.index
                cond = f"; holds only {c.condition}" if c.status == "COND" else ""
                out += _wrap(f"{c.status:<4}  {c.id:<{width}}  {c.evidence}{cond}", "    ",
                             " " * (width + 12))
    out += ["", report.summary()]
    return "\n".join(out) + "\n"


def title(report: InductionReport) -> str:
    st = report.settings
    return (f"Induction over the paper's sequence: {st.get('wheels', '')} wheels, "
            f"{st.get('added_range', '')} added masses "
            f"({st.get('kind', '').replace('_', '-')}), "
            f"{st.get('model', '')} model" + beyond(st))


def beyond(settings: dict) -> str:
    """``"; beyond the paper: solid axle 2, bars on axles 1, 2, a seat on added mass 1"``."""
    solid, bars, carried = (tuple(settings.get(k, ())) for k in ("solid", "bars", "carried"))
    parts = axle_elements(solid, bars) + [f"a seat on added mass {c}" for c in carried]
    return "; beyond the paper: " + ", ".join(parts) if parts else ""


def step_text(report: InductionReport, s: Step, width: int) -> list[str]:
    """One step in full: the base case's C, or the increment; the claims."""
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
        if s.removed_dof:
            lines.append(f"  removed coordinates: {', '.join(s.removed_dof)} (their members "
                         "are listed as removed)")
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


def markdown(report: InductionReport) -> str:
    out = [f"# {title(report)}", "", "Status: " + STATUS_LEGEND + ".", ""]
    for s in report.steps:
        v = s.vehicle
        names = _names(s)
        out += [f"## Step {s.index}: {s.label}", "",
                f"n = {v.n}, p = {v.p}, m = {v.m}; C {len(v.dof)} × {len(v.dof)}." +
                (f" The paper's {s.paper}." if s.paper else ""), ""]
        if s.added:
            out.append(f"Adds {s.added}" + (f"; new coordinates {_md(s.new_dof)}"
                                            if s.new_dof else "")
                       + (f"; removed coordinates {_md(s.removed_dof)}" if s.removed_dof
                          else "") + ".")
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
                    out.append(f"- `{mat}[{c.row}, {c.col}]` {_md_change(c, names)}")
                out.append("")
        out += ["| status | claim | evidence |", "|---|---|---|"]
        for c in s.claims:
            cond = f" (holds only {c.condition})" if c.condition else ""
            out.append(f"| {c.status} | {_md_cell(c.statement)}{_md_cell(cond)} "
                       f"[{c.source}] | {_md_cell(c.evidence)} |")
        out.append("")
    out.append(f"**{report.summary()}**")
    return "\n".join(out) + "\n"


def latex(report: InductionReport) -> str:
    out = [f"% ridecomfort induction: {title(report)}"]
    for s in report.steps:
        v = s.vehicle
        out.append(f"\\paragraph{{Step {s.index}: {latex_text(s.label)}.}}")
        out.append(f"$n = {v.n}$, $p = {v.p}$, $m = {v.m}$."
                   + (f" Adds {latex_text(s.added)}." if s.added else ""))
        chs = [c for c in s.changes if c.matrix in ("M", "C")]
        names = _names(s)
        if chs:
            out.append("\\begin{align*}")
            rows = []
            for c in chs:
                op = {"new": "=", "gains": "\\mathrel{+}=", "loses": "\\mathrel{-}=",
                      "removed": "\\mathrel{-}="}[c.kind]
                value = c.old if c.kind in ("loses", "removed") else c.delta
                rows.append(f"{c.matrix}_{{\\texttt{{{latex_text(c.row)}}},"
                            f"\\texttt{{{latex_text(c.col)}}}}} &{op} {latex_expr(value, names)}")
            out.append(" \\\\\n".join(rows))
            out.append("\\end{align*}")
        out.append("\\begin{itemize}")
        for c in s.claims:
            out.append(f"  \\item \\textbf{{{c.status}}} {latex_text(c.statement)} "
                       f"({latex_text(c.source)}): {latex_text(c.evidence)}")
        out.append("\\end{itemize}")
    out.append(f"\\noindent {latex_text(report.summary())}.")
    return "\n".join(out) + "\n"


def _wrap(text: str, indent: str, sub: str | None = None) -> list[str]:
    return textwrap.wrap(text, _WIDTH, initial_indent=indent,
                         subsequent_indent=indent if sub is None else sub,
                         break_on_hyphens=False, break_long_words=False)


def _md(names) -> str:
    return ", ".join(f"`{n}`" for n in names)


def _md_change(c: Change, names: dict) -> str:
    if c.kind == "new":
        return f"$= {latex_expr(c.delta, names)}$ (new)"
    if c.kind == "loses":
        return f"$= 0$ (was ${latex_expr(c.old, names)}$)"
    if c.kind == "removed":
        return f"removed with its coordinate (was ${latex_expr(c.old, names)}$)"
    return f"$\\mathrel{{+}}= {latex_expr(c.delta, names)}$"


def _names(s: Step) -> dict:
    """The LaTeX of the step's symbols, from its vehicle's parameter table."""
    return symbol_names(symbol_table(s.vehicle))


def _md_cell(text: str) -> str:
    return text.replace("|", "\\|")

