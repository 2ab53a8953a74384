"""The paper's printed matrices, checked entry by entry against the energy derivation.

The paper prints parts of its stiffness matrix for three vehicles: eq. (5),
the whole C of the 4-wheel reduced model; eq. (6), ``[c11]``, ``[c21]``,
``[c12]`` and part of ``[c22]`` with two seats on single springs; eqs. (7) to
(9), the first column of ``[c22]``, the start of ``[c33]``, ``[c32]`` and
``[c23]`` of the 8-wheel model with unsprung masses; and a table of the
submatrix sizes.  They are transcribed as printed in
``ridecomfort/data/paper-printed.json`` (shipped with the package, read by
:mod:`ridecomfort.teaching.printed`), with the vehicle each matches, and
:func:`check_paper` compares every printed entry with
:func:`ridecomfort.derive.energy.derive_system` of that vehicle, exactly:

``agrees``
    the printed entry equals the derived one (the difference expands to 0);
``agrees in part``
    a member printed only in part (``"cc1*eY1 + ... + ..."``): every printed
    term is a term of the derived member; the rest is elided;
``differs``
    with the derived entry and a one-line reading of the difference, e.g.
    ``printed cc1*eY1 where the derivation has cc1*eY1**2 (a factor eY1
    short)``;
``not printed``
    the paper's dots or a blank cell.

The data file also lists the differences that are the paper's own misprints,
each with its reading.  Reporting them is the point of the check, so they do
not make it fail: the report is ``ok`` (``ridecomfort paper`` exits 0) when
every difference is a documented misprint and every documented misprint is
still found.  Any other difference (a transcription or a derivation gone
wrong) makes it fail (exit 1).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

from ..exceptions import InputError
from ..model.vehicle import Vehicle
from .printed import load_printed, paper_vehicle, validate_printed

__all__ = ["PrintedEntry", "PrintedMatrix", "SizeEntry", "PaperReport", "check_paper",
           "reading"]

NOT_PRINTED = "..."
_MARK = {"agrees": "=", "agrees in part": "~", "differs": "X", "not printed": "."}
_PLURAL = {"agrees": "agree", "agrees in part": "agree in part", "differs": "differ",
           "not printed": "not printed"}


@dataclass(frozen=True)
class PrintedEntry:
    """One entry of a printed matrix and its comparison.

    Attributes
    ----------
    row, col : int
        0-based within the block.
    row_dof, col_dof : str
        DOF names of the matching vehicle.
    printed : str
        As transcribed (``"..."`` when not printed).
    derived : sympy expression
        From the energies.
    status : {"agrees", "agrees in part", "differs", "not printed"}
    reading : str
        What differs, or what is elided ("" when it agrees).
    misprint : str
        The data file's reading when this is a documented misprint, else "".
    """

    row: int
    col: int
    row_dof: str
    col_dof: str
    printed: str
    derived: Any
    status: str
    reading: str = ""
    misprint: str = ""

    def to_dict(self) -> dict[str, Any]:
        return {"row": self.row + 1, "col": self.col + 1, "row_dof": self.row_dof,
                "col_dof": self.col_dof, "printed": self.printed, "derived": str(self.derived),
                "status": self.status, "reading": self.reading, "misprint": self.misprint}


@dataclass(frozen=True)
class PrintedMatrix:
    """A matrix or submatrix as the paper prints it, entry by entry against the derivation."""

    id: str
    equation: str
    title: str
    vehicle: str
    about: str
    block: str | None
    rows: tuple[str, ...]
    cols: tuple[str, ...]
    entries: tuple[PrintedEntry, ...]
    note: str = ""

    @property
    def name(self) -> str:
        return f"[{self.block}]" if self.block else "C"

    def counts(self) -> dict[str, int]:
        out = dict.fromkeys(_MARK, 0)
        for e in self.entries:
            out[e.status] += 1
        return out

    def grid(self) -> list[str]:
        """One line per row: = agrees, ~ agrees in part, X differs, . not printed."""
        lines = []
        for r in range(len(self.rows)):
            marks = [_MARK[e.status] for e in self.entries if e.row == r]
            lines.append(" ".join(marks))
        return lines


@dataclass(frozen=True)
class SizeEntry:
    """One line of the paper's size table: ``[c33] = [m, m]``."""

    index: int
    block: str
    printed: tuple[str, str]
    derived: tuple[str, str]
    status: str
    reading: str = ""
    misprint: str = ""

    def to_dict(self) -> dict[str, Any]:
        return {"item": self.index, "block": self.block, "printed": list(self.printed),
                "derived": list(self.derived), "status": self.status, "reading": self.reading,
                "misprint": self.misprint}


@dataclass(frozen=True, eq=False)
class PaperReport:
    """Every printed matrix of the paper against the derivation.

    Attributes
    ----------
    matrices : tuple of PrintedMatrix
    sizes : tuple of SizeEntry
    unexplained : tuple of str
        Differences that are not documented misprints, and documented
        misprints that were not found; empty when `ok`.
    """

    matrices: tuple[PrintedMatrix, ...]
    sizes: tuple[SizeEntry, ...]
    sizes_vehicle: str
    unexplained: tuple[str, ...]

    @property
    def ok(self) -> bool:
        return not self.unexplained

    def counts(self) -> dict[str, int]:
        out = dict.fromkeys(_MARK, 0)
        for m in self.matrices:
            for k, v in m.counts().items():
                out[k] += v
        return out

    def differences(self) -> list[tuple[str, str]]:
        """(where, reading) of every difference, entries and size lines."""
        out = []
        for m in self.matrices:
            for e in m.entries:
                if e.status == "differs":
                    out.append((f"{m.equation} {m.name}[{e.row + 1},{e.col + 1}]", e.reading))
        for s in self.sizes:
            if s.status == "differs":
                out.append((f"size table line {s.index}", s.reading))
        return out

    def summary(self) -> str:
        c = self.counts()
        diffs = self.differences()
        documented = sum(1 for m in self.matrices for e in m.entries
                         if e.status == "differs" and e.misprint) + \
            sum(1 for s in self.sizes if s.status == "differs" and s.misprint)
        printed = c["agrees"] + c["agrees in part"] + c["differs"]
        verdict = ("the only differences are the documented misprints" if self.ok else
                   f"{len(self.unexplained)} unexplained")
        return (f"{len(self.matrices)} printed matrices, {printed} entries printed: "
                f"{c['agrees']} agree, {c['agrees in part']} agree in part, {c['differs']} "
                f"differ, {c['not printed']} not printed; size table: "
                f"{sum(s.status == 'agrees' for s in self.sizes)} of {len(self.sizes)} lines "
                f"agree; {len(diffs)} differences, {documented} documented misprints: {verdict}")

    def to_dict(self) -> dict[str, Any]:
        """The JSON object of ``ridecomfort paper --format json``."""
        return {
            "ok": self.ok, "summary": self.summary(), "counts": self.counts(),
            "unexplained": list(self.unexplained),
            "matrices": [{
                "id": m.id, "equation": m.equation, "title": m.title, "vehicle": m.vehicle,
                "vehicle_about": m.about, "block": m.block, "rows": list(m.rows),
                "cols": list(m.cols), "counts": m.counts(), "note": m.note,
                "entries": [e.to_dict() for e in m.entries]} for m in self.matrices],
            "sizes": {"vehicle": self.sizes_vehicle, "lines": [s.to_dict() for s in self.sizes]},
        }

    def to_text(self) -> str:
        import textwrap

        def wrap(text: str, indent: str, sub: str) -> list[str]:
            return textwrap.wrap(text, 100, initial_indent=indent, subsequent_indent=sub,
                                 break_on_hyphens=False, break_long_words=False)

        out = ["The paper's printed matrices against the energy derivation (exact, symbolic)",
               "marks: = agrees, ~ agrees in part (printed in part), X differs, . not printed"]
        seen: set[str] = set()
        for m in self.matrices:
            c = m.counts()
            shape = f"{len(m.rows)} x {len(m.cols)}"
            printed = len(m.entries) - c["not printed"]
            out.append("")
            out += wrap(f"{m.equation}, {m.name}: {m.title}", "", "  ")
            about = "" if m.vehicle in seen else f" ({m.about})"
            seen.add(m.vehicle)
            out += wrap(f"vehicle: {m.vehicle}{about}", "  ", "    ")
            counts = ", ".join(f"{v} {k if v == 1 else _PLURAL[k]}" for k, v in c.items()
                               if v and k != "not printed")
            out += wrap(f"{shape}, rows {m.rows[0]} .. {m.rows[-1]}, columns {m.cols[0]} .. "
                        f"{m.cols[-1]}; {printed} of {len(m.entries)} printed: {counts}",
                        "  ", "    ")
            out += ["    " + line for line in m.grid()]
            for e in m.entries:
                if e.status == "differs":
                    tag = "documented misprint" if e.misprint else "NOT a documented misprint"
                    out += wrap(f"X [{e.row + 1},{e.col + 1}] ({e.row_dof}, {e.col_dof}) "
                                f"differs ({tag}): printed {e.printed}; derived {e.derived}",
                                "  ", "      ")
                    out += wrap(f"reading: {e.reading}", "      ", "        ")
                    if e.misprint:
                        out += wrap(f"the paper's misprint: {e.misprint}", "      ", "        ")
                elif e.status == "agrees in part":
                    out += wrap(f"~ [{e.row + 1},{e.col + 1}] ({e.row_dof}, {e.col_dof}) printed "
                                f"{e.printed}; {e.reading}", "  ", "      ")
        out.append("")
        out += wrap(f"size table after eq. (9), vehicle {self.sizes_vehicle}:", "", "  ")
        for s in self.sizes:
            line = (f"  [{s.block}] = [{', '.join(s.printed)}]: {s.status}"
                    + ("" if s.status == "agrees" else f", derived [{', '.join(s.derived)}]"))
            out.append(line)
            if s.status == "differs":
                out += wrap(f"reading: {s.reading}", "      ", "        ")
                if s.misprint:
                    out += wrap(f"the paper's misprint: {s.misprint}", "      ", "        ")
        if self.unexplained:
            out += ["", "UNEXPLAINED:"]
            for u in self.unexplained:
                out += wrap(u, "  ", "    ")
        out.append("")
        out += wrap(self.summary(), "", "")
        return "\n".join(out) + "\n"


def _parse(text: str, allowed, where: str):
    """(expression or None, partial): None for '...'; a trailing '+ ...' marks a part."""
    from ..io.formula import parse_formula

    if not isinstance(text, str):
        raise InputError(f"{where}: expected a string, got {text!r}")
    body = text.strip()
    if body == NOT_PRINTED:
        return None, False
    partial = body.endswith(NOT_PRINTED)
    if partial:
        body = body[: -len(NOT_PRINTED)].rstrip()
        if not body.endswith("+"):
            raise InputError(f"{where}: a member printed in part ends in '+ ...', got {text!r}")
        body = body[:-1].rstrip()
    return parse_formula(body, allowed_names=allowed), partial


def _terms(expr) -> list:
    import sympy

    e = sympy.expand(expr)
    return [] if e == 0 else list(sympy.Add.make_args(e))


def _monomial(r) -> bool:
    """A product of symbols with coefficient 1 (not a number)."""
    import sympy

    if r == 1 or not r.free_symbols:
        return False
    coeff, rest = r.as_coeff_Mul()
    return coeff == 1 and all(isinstance(f, sympy.Symbol) or (
        isinstance(f, sympy.Pow) and isinstance(f.base, sympy.Symbol) and f.exp.is_Integer
        and f.exp > 0) for f in sympy.Mul.make_args(rest))


def reading(printed, derived, *, partial: bool = False) -> str:
    """A one-line reading of how a printed member differs from the derived one.

    Printed terms that are not terms of the derived member are paired with a
    derived term they differ from by a factor (``cc1*eY1`` against
    ``cc1*eY1**2``: "a factor eY1 short"), by the sign, or in the symbols of
    a term of the same shape (``cg2`` for ``cg3``); a complete member also
    names the derived terms the print lacks.

    >>> import sympy
    >>> c, e = sympy.symbols("cc1 eY1")
    >>> reading(c*e, c*e**2)
    'printed cc1*eY1 where the derivation has cc1*eY1**2 (a factor eY1 short)'
    """
    P, D = _terms(printed), _terms(derived)
    unmatched = [d for d in D if d not in P]
    parts = []
    for t in (t for t in P if t not in D):
        hit = None
        for d in unmatched:
            ratio = d / t
            if ratio == -1:
                hit = (d, "the sign is wrong")
            elif _monomial(ratio):
                hit = (d, f"a factor {ratio} short")
            elif _monomial(1 / ratio):
                hit = (d, f"an extra factor {1 / ratio}")
            if hit:
                break
        if hit is None:  # the same shape of term with other symbols: cg2 for cg3
            for d in unmatched:
                if d.as_coeff_Mul()[0] == t.as_coeff_Mul()[0] and \
                        len(d.free_symbols) == len(t.free_symbols):
                    hit = (d, "")
                    break
        if hit:
            unmatched.remove(hit[0])
            why = f" ({hit[1]})" if hit[1] else ""
            parts.append(f"printed {t} where the derivation has {hit[0]}{why}")
        else:
            parts.append(f"printed {t}, not a term of the derivation")
    if unmatched and not partial:
        import sympy

        parts.append(f"the print lacks {sympy.Add(*unmatched)}")
    return "; ".join(parts) or "equal terms"


def _compare_matrix(spec: dict[str, Any], data: dict, cache: dict) -> PrintedMatrix:
    import sympy

    from .explain import symbol_table

    key = spec["vehicle"]
    if key not in cache:
        v = paper_vehicle(key, data)
        cache[key] = (v, _derived(v), {str(s) for s in symbol_table(v)})
    v, system, allowed = cache[key]
    block = spec.get("block")
    if block:
        value = sympy.Matrix(system.block(block))
        rows = system.dof[system.block_slice(int(block[1]))]
        cols = system.dof[system.block_slice(int(block[2]))]
    else:
        value, rows, cols = sympy.Matrix(system.C), system.dof, system.dof
    printed = spec["printed"]
    where = f"matrices[{spec['id']}]"
    if len(printed) > value.shape[0] or any(len(r) > value.shape[1] for r in printed):
        raise InputError(f"{where}: printed {len(printed)} rows of up to "
                         f"{max(len(r) for r in printed)} entries, the block is "
                         f"{value.shape[0]} x {value.shape[1]}")
    misprints = {(m["row"] - 1, m["col"] - 1): m["reading"] for m in spec.get("misprints", [])}
    entries = []
    for r in range(value.shape[0]):
        for c in range(value.shape[1]):
            text = printed[r][c] if r < len(printed) and c < len(printed[r]) else NOT_PRINTED
            expr, partial = _parse(text, allowed, f"{where}[{r + 1}][{c + 1}]")
            derived = sympy.expand(value[r, c])
            note = misprints.get((r, c), "")
            if expr is None:
                entries.append(PrintedEntry(r, c, rows[r], cols[c], text, derived,
                                            "not printed", "", note))
                continue
            P, D = _terms(expr), _terms(derived)
            if partial:
                if all(t in D for t in P):
                    rest = sympy.Add(*[d for d in D if d not in P])
                    entries.append(PrintedEntry(r, c, rows[r], cols[c], text, derived,
                                                "agrees in part", f"elided: {rest}", note))
                    continue
            elif sympy.expand(expr - derived) == 0:
                entries.append(PrintedEntry(r, c, rows[r], cols[c], text, derived, "agrees", "",
                                            note))
                continue
            entries.append(PrintedEntry(r, c, rows[r], cols[c], text, derived, "differs",
                                        reading(expr, derived, partial=partial), note))
    spec_v = data["vehicles"][key]
    return PrintedMatrix(spec["id"], spec["equation"], spec["title"], key, spec_v["about"],
                         block, tuple(rows), tuple(cols), tuple(entries), spec.get("note", ""))


def _derived(v: Vehicle):
    """The energy side's matrices in the paper's symbols (its vehicles: no levers, rigid tires)."""
    from ..derive.crosscheck import in_paper_symbols
    from ..derive.energy import derive_system
    from ..derive.parameters import parameters

    return in_paper_symbols(derive_system(v, symbolic=True), parameters(v, symbolic=True))


def _compare_sizes(spec: dict[str, Any], data: dict, cache: dict) -> tuple[SizeEntry, ...]:
    key = spec["vehicle"]
    if key not in cache:
        v = paper_vehicle(key, data)
        cache[key] = (v, _derived(v), set())
    v, system, _ = cache[key]
    values = {"n": v.n, "m": v.m, "p": v.p}
    for k, x in spec["values"].items():
        if values.get(k) != x:
            raise InputError(f"sizes.values.{k}: the vehicle {key!r} has {k} = {values.get(k)}, "
                             f"the transcription says {x}")
    letters = {values["n"]: "n", values["m"]: "m"}
    misprints = {m["item"]: m["reading"] for m in spec.get("misprints", [])}

    def size(token: str) -> int:
        return int(token) if token.isdigit() else values[token]

    def name(k: int) -> str:
        return letters.get(k, str(k))

    out = []
    shown = {line[0] for line in spec["printed"]}
    for index, (block, rows, cols) in enumerate(spec["printed"], start=1):
        got = system.block(block).shape
        derived = (name(got[0]), name(got[1]))
        if (size(rows), size(cols)) == got:
            out.append(SizeEntry(index, block, (rows, cols), derived, "agrees", "",
                                 misprints.get(index, "")))
            continue
        fits = [f"[c{i}{j}]" for i in (1, 2, 3) for j in (1, 2, 3)
                if system.block(f"c{i}{j}").shape == (size(rows), size(cols))]
        missing = [f for f in fits if f[1:-1] not in shown]
        because = (f"[{rows}, {cols}] is the size of {', '.join(missing or fits)}"
                   + (" (a block the table leaves out)" if missing else "")) if fits else \
            f"no block is [{rows}, {cols}]"
        out.append(SizeEntry(index, block, (rows, cols), derived, "differs",
                             f"[{block}] is [{', '.join(derived)}]; {because}",
                             misprints.get(index, "")))
    return tuple(out)


def check_paper(data: dict[str, Any] | None = None) -> PaperReport:
    """Every matrix the paper prints against the energy derivation of its vehicle.

    Parameters
    ----------
    data : dict, optional
        The transcription (default: the shipped ``ridecomfort/data/paper-printed.json``,
        :func:`ridecomfort.teaching.printed.load_printed`).

    Returns
    -------
    PaperReport
        ``ok`` when the only differences are the documented misprints.
    """
    if data is None:
        data = load_printed()
    else:
        problems = validate_printed(data)
        if problems:
            raise InputError("\n".join(f"transcription: {p}" for p in problems))
    cache: dict = {}
    matrices = tuple(_compare_matrix(spec, data, cache) for spec in data["matrices"])
    sizes = _compare_sizes(data["sizes"], data, cache)
    unexplained = []
    for m in matrices:
        for e in m.entries:
            at = f"{m.equation} {m.name}[{e.row + 1},{e.col + 1}] ({e.row_dof}, {e.col_dof})"
            if e.status == "differs" and not e.misprint:
                unexplained.append(f"{at}: differs, not a documented misprint: {e.reading}")
            elif e.status != "differs" and e.misprint:
                unexplained.append(f"{at}: documented as a misprint, but {e.status}")
    for s in sizes:
        if s.status == "differs" and not s.misprint:
            unexplained.append(f"size table line {s.index}: differs, not a documented misprint: "
                               f"{s.reading}")
        elif s.status != "differs" and s.misprint:
            unexplained.append(f"size table line {s.index}: documented as a misprint, but agrees")
    return PaperReport(matrices, sizes, data["sizes"]["vehicle"], tuple(unexplained))
