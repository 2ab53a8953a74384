"""Symbols as the paper writes them: one table of names (io.formats.NOTATION) for every writer.

``matrices --format latex`` (:func:`ridecomfort.io.formats.latex_name`), the
teaching output (:class:`ridecomfort.teaching.elements.SymbolName`, the names
of the parameter table) and the HTML pages write every symbol of both sets of
CONTRACT.md section 6 the same way, and the LaTeX reader
(:mod:`ridecomfort.io.latex`, whose ``symbol_name`` is the inverse) reads each
back: for every symbol of every example and of the walk's generic vehicles
with every element, and for whole symbolic matrices of the new examples.
"""

from __future__ import annotations

import re

import pytest
import sympy as sp
from repository import ROOT

from ridecomfort.derive.assembly import assemble
from ridecomfort.derive.energy import derive_system
from ridecomfort.derive.parameters import parameters
from ridecomfort.examples import example_names, load_example
from ridecomfort.io.formats import NOTATION, latex_name, latex_parts, system_latex
from ridecomfort.io.latex import latex_formula, latex_matrices, symbol_name
from ridecomfort.model.symbols import symbolic_vehicle
from ridecomfort.teaching.elements import SymbolName, symbol_table
from ridecomfort.teaching.html import symbol_html
from ridecomfort.teaching.sequence import generic_vehicle

S = sp.Symbol

#: The new symbols and the description's, as the brief of issue 14 asks them written.
WRITTEN = {"ks1": "k_{s1}", "mb1": "m_{b1}", "Ib1": "I_{b1}", "s1": "s_{1}", "g": "g",
           "cr1": "c_{r1}", "kr1": "k_{r1}", "i1": "i_{1}", "ik1": "i_{k1}", "ka1": "k_{a1}",
           "ia1": "i_{a1}", "x1": "x_{1}", "cg2": "c_{g2}", "cc1_2": "cc_{1,2}",
           "dy3_4": "dy_{3,4}", "Ixa2": "I_{xa2}", "Ix": "I_{x}", "M": "M", "eY2": "e_{Y2}",
           "mu3": "m_{u3}", "a12": "a_{12}", "bc10_12": "bc_{10,12}"}


def vehicles():
    out = [(name, load_example(name)) for name in example_names()]
    out.append(("generic, every element", generic_vehicle(
        4, 2, kind="multi_point", solid=(2,), bars=(1, 3), carried=(1, 3))))
    out.append(("generic, seats on a seat", generic_vehicle(2, 2, bars=(1, 2), carried=(1, 3))))
    return out


VEHICLES = vehicles()


def both_sets(vehicle) -> tuple[set, set]:
    """The paper's symbols (the formal side's) and the description's (the energy side's)."""
    paper = set(parameters(vehicle, symbolic=True).values)
    description = set(symbolic_vehicle(vehicle)[1])
    return paper, description


@pytest.mark.parametrize(("name", "tex"), list(WRITTEN.items()))
def test_the_symbols_are_written_as_the_paper_writes_them(name, tex):
    assert latex_name(S(name)) == tex
    assert SymbolName.of(name).latex == tex
    parts = latex_parts(name)
    assert symbol_name(*parts) == name           # the reader's inverse


@pytest.mark.parametrize("name", ["w1", "h1L", "x", "cc", "Ix2", "M1", "g3", "c1_2", "ks1_2",
                                  "k_s1", ""])
def test_names_the_table_does_not_know_are_left_alone(name):
    assert latex_parts(name) is None
    assert latex_name(name) == name
    assert SymbolName.of(name) is None


@pytest.mark.parametrize(("label", "vehicle"), VEHICLES, ids=[n for n, _ in VEHICLES])
def test_every_symbol_renders_and_reads_back(label, vehicle):
    paper, description = both_sets(vehicle)
    allowed = {str(s) for s in paper | description}
    for s in paper | description:
        parts = latex_parts(s)
        assert parts is not None, (label, s)              # the table knows every symbol
        tex = latex_name(s)
        assert symbol_name(*parts) == str(s)
        for names in (None, allowed):
            assert latex_formula(tex, allowed_names=names) == s, (label, tex)
            assert latex_formula(f"2{tex}^{{2}}", allowed_names=names) == 2 * s**2
    # the teaching table names every paper symbol the same way, and the pages show it so
    table = symbol_table(vehicle)
    assert set(table) == paper
    for s, role in table.items():
        assert role.name == SymbolName.of(s) and role.name.latex == latex_name(s), (label, s)
        sub = f"<sub>{role.name.sub}</sub>" if role.name.sub else ""
        assert symbol_html(s) == f"<var>{role.name.base}{sub}</var>"


def test_the_table_covers_every_kind_of_symbol():
    """Every kind of symbol the examples and the walk have (by its letters) is in NOTATION,
    and every entry of NOTATION is used by some vehicle: no dead rows."""
    used = set()
    for _, vehicle in VEHICLES:
        paper, description = both_sets(vehicle)
        for s in paper | description:
            used.add(str(s).rstrip("0123456789").rstrip("_").rstrip("0123456789"))
    assert used == set(NOTATION), (used ^ set(NOTATION))


@pytest.mark.parametrize("name", ["car-anti-roll", "bus-solid-axle", "truck-cab"])
@pytest.mark.parametrize("method", ["formal", "lagrange"])
def test_symbolic_matrices_in_latex_read_back(name, method):
    """``matrices --symbolic --format latex`` of the new examples, both symbol sets, read by
    the LaTeX reader entry by entry: the same matrices exactly."""
    vehicle = load_example(name)
    system = assemble(vehicle, symbolic=True) if method == "formal" else \
        derive_system(vehicle, symbolic=True)
    allowed = {str(s) for matrix in ("M", "B", "C", "Kh", "Bh")
               for s in system.matrix(matrix).free_symbols}
    read = latex_matrices(system_latex(system))
    assert read["dof"] == list(system.dof)
    for matrix in ("M", "B", "C", "Kh", "Bh"):
        value = system.matrix(matrix)
        rows = read[matrix]
        assert (len(rows), len(rows[0])) == value.shape
        for i, row in enumerate(rows):
            for j, cell in enumerate(row):
                got = latex_formula(cell.text, allowed_names=allowed)
                assert sp.expand(got - value[i, j]) == 0, (matrix, i, j, cell.text)


def test_the_readme_table_is_the_notation():
    """The README's table of symbols (Conventions) writes each as NOTATION does, and lists
    every kind of symbol NOTATION knows."""

    text = (ROOT / "README.md").read_text(encoding="utf-8")
    start = text.index("| symbol | LaTeX (j, i = 1, k = 2) |")
    rows = text[start:text.index("\n\n", start)].splitlines()[2:]
    seen = set()
    for row in rows:
        names, tex = (re.findall(r"`([^`]*)`", cell) for cell in row.strip("|").split("|")[:2])
        assert len(names) == len(tex), row
        for name, want in zip(names, tex, strict=True):
            symbol = name.replace("{j}", "1").replace("{i}_{k}", "1_2").replace("{i}", "1")
            assert latex_name(symbol) == want, (row, symbol)
            seen.add(symbol.rstrip("0123456789_").rstrip("0123456789"))
    assert seen == set(NOTATION)
