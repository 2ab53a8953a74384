"""``explain``: the block layout, the submatrices and the provenance of every member."""

from __future__ import annotations

import pytest
import sympy as sp

from ridecomfort import Vehicle
from ridecomfort.derive.assembly import assemble
from ridecomfort.derive.energy import derive_system
from ridecomfort.derive.parameters import parameters
from ridecomfort.examples import example_names, load_example
from ridecomfort.exceptions import InputError
from ridecomfort.io.formats import latex_name, system_html, system_latex_display
from ridecomfort.teaching.explain import attribute, explain, symbol_table

S = sp.Symbol


@pytest.fixture(scope="module")
def truck():
    return explain(load_example("truck-8-wheel"))


# -- the symbol table ---------------------------------------------------------------


def test_symbol_table_covers_every_symbol_of_every_example():
    for name in example_names():
        v = load_example(name)
        table = symbol_table(v)
        system = assemble(v, symbolic=True)
        used = set()
        for mat in ("M", "B", "C", "Kh", "Bh"):
            used |= system.matrix(mat).free_symbols
        assert used <= set(table), (name, used - set(table))


def test_symbol_roles_name_the_vehicles_elements():
    table = symbol_table(load_example("truck-8-wheel"))
    cc1 = table[S("cc1")]
    assert (cc1.element, cc1.role, cc1.kind) == ("added mass 1 (driver seat)", "spring",
                                                  "stiffness")
    assert cc1.source == "spring cc1 of added mass 1 (driver seat)"
    assert table[S("cc2_3")].element == "mount 3 of added mass 2 (power unit)"
    assert table[S("eY2")].kind == "geometry"
    # the paper's numbering: the second listed axle is axle 3
    assert table[S("c3")].element == "axle 3" and table[S("mu3")].kind == "inertia"
    assert table[S("a2")].role == "position x = -a2"
    reduced = symbol_table(load_example("paper-4-wheel"))
    assert "eq. (1)" in reduced[S("c1")].note
    assert S("cg1") not in reduced and S("mu1") not in reduced


def test_a_term_with_two_rates_is_not_attributed():
    table = symbol_table(load_example("paper-4-wheel"))
    assert attribute(S("c1") * S("cc1"), table).rate is None
    t = attribute(S("cc2") * S("eY2"), table)
    assert t.source == "spring cc2 of added mass 2 (rear passenger seat)"
    assert [g.symbol for g in t.geometry] == [S("eY2")]


# -- provenance --------------------------------------------------------------------------


@pytest.mark.parametrize("name", ["paper-4-wheel", "car", "half-car", "truck-8-wheel"])
def test_every_member_is_traced_to_one_element_and_the_shares_add_up(name):
    ex = explain(load_example(name))
    assert ex.submatrices
    for s in ex.submatrices:
        for e in s.entries:
            assert all(t.rate is not None for t in e.terms), (s.name, e.row, e.col)
            assert sp.expand(sp.Add(*[t.value for t in e.terms]) - e.value) == 0
        shares: dict = {}
        for _, items in s.by_element():
            for e, share in items:
                shares[e.row, e.col] = shares.get((e.row, e.col), 0) + share
        for e in s.entries:
            assert sp.expand(shares[e.row, e.col] - e.value) == 0


def test_the_cargo_share_is_what_removing_the_cargo_removes():
    """Provenance checked against physics: drop added mass 3 (cargo, the last one)."""
    full = load_example("truck-8-wheel")
    data = full.to_dict()
    data["added_mass"] = data["added_mass"][:2]
    without = derive_system(Vehicle.from_dict(data), symbolic=True)
    ex = explain(full)
    defs = parameters(full, symbolic=True).definitions     # the paper's symbols, defined
    keep = [full.dof.index(d) for d in without.dof]
    for s in (ex.submatrix("c22"), ex.submatrix("c12")):
        cargo = {(e.row, e.col): share for src, items in s.by_element()
                 if "added mass 3 (cargo)" in src for e, share in items}
        assert cargo  # the cargo spring does reach these blocks
        for e in s.entries:
            if e.row not in without.dof:
                continue  # the cargo's own row
            i, j = without.dof.index(e.row), without.dof.index(e.col)
            full_value = ex.system.C[keep[i], keep[j]]
            share = sp.S(cargo.get((e.row, e.col), 0))
            assert sp.expand((full_value - share).xreplace(defs) - without.C[i, j]) == 0


def test_paper_c22_roll_member_traced(truck):
    c = explain(load_example("paper-4-wheel")).submatrix("c22")
    roll = next(e for e in c.entries if (e.row, e.col) == ("body.roll", "body.roll"))
    sources = {str(t.value): t.source for t in roll.terms}
    assert sources == {
        "2*b1**2*c1": "suspension spring c1 of axle 1",
        "2*b2**2*c2": "suspension spring c2 of axle 2",
        "cc1*eY1**2": "spring cc1 of added mass 1 (driver seat)",
        "cc2*eY2**2": "spring cc2 of added mass 2 (rear passenger seat)",
    }


def test_truck_wheel_rows_come_from_the_paper_axles(truck):
    c32 = truck.submatrix("c32")
    rows = {e.row: {t.rate.element for t in e.terms} for e in c32.entries}
    assert rows["w1L.z"] == {"axle 1"} and rows["w2L.z"] == {"axle 3"}
    assert rows["w3R.z"] == {"axle 2"} and rows["w4R.z"] == {"axle 4"}
    pitch = {e.row: e.value for e in c32.entries if e.col == "body.pitch"}
    assert pitch["w2L.z"] == -S("a3") * S("c3") and pitch["w3L.z"] == S("a2") * S("c2")


# -- layout and grid ---------------------------------------------------------------------------


def test_truck_layout_and_grid(truck):
    assert (truck.n, truck.p, truck.m) == (5, 3, 8)
    src = {c.name: c.source for c in truck.coordinates}
    assert src["a2.roll"] == "added mass 2 (power unit), multi-point on 4 mounts: roll"
    assert src["w2L.z"] == "axle 3 (listed 2nd), left wheel: bounce"
    assert [c.block for c in truck.coordinates] == [1] * 5 + [2] * 3 + [3] * 8
    text = truck.to_text()
    assert "[c13] 5 x 8 zero" in text and "[c31] 8 x 5 zero" in text
    assert "a2.z, a2.roll, a2.pitch  added mass 2 (power unit) on 4 mounts: 3 rows" in text
    assert "w2L.z, w2R.z  axle 3 (listed 2nd), ahead of the CG" in text
    assert "C [n+p+m, n+p+m] = [16, 16]" in text
    assert truck.zero_blocks("M") == ["m12", "m13", "m21", "m23", "m31", "m32"]
    assert truck.zero_blocks("C") == ["c13", "c31"]
    assert [s.name for s in truck.submatrices if s.matrix == "C"] == \
        ["c11", "c12", "c21", "c22", "c23", "c32", "c33"]
    assert truck.submatrix("c21").transpose_of == "c12"
    with pytest.raises(KeyError, match="zero or empty"):
        truck.submatrix("c13")


def test_reduced_model_has_empty_wheel_blocks():
    ex = explain(load_example("paper-4-wheel"))
    assert ex.m == 0 and ex.empty_blocks() == ["c13", "c23", "c31", "c32", "c33"]
    assert "m = 0  wheel DOF: reduced model" in ex.to_text()


def test_text_lines_fit_and_only_filter(truck):
    assert max(len(line) for line in truck.to_text().splitlines()) <= 100
    only = explain(load_example("truck-8-wheel"), only=["c32"])
    text = only.to_text()
    assert "[c32] 8 x 3" in text and "[c22]" not in text.split("Symbols")[1]
    # [c32] shown on its own is printed in full, not as the transpose of [c23]
    assert "-a3*c3" in text and "= [c23]" not in text
    with pytest.raises(InputError, match=r"^only: "):
        explain(load_example("car"), only=["x22"])


def test_lagrange_method_gives_the_same_blocks():
    v = load_example("car")
    a, b = explain(v), explain(v, method="lagrange")
    assert [s.name for s in a.submatrices] == [s.name for s in b.submatrices]
    defs = parameters(v, symbolic=True).definitions        # the energy side: cr1, i1, x2, ...
    for s, t in zip(a.submatrices, b.submatrices, strict=True):
        assert (s.value.xreplace(defs) - t.value).applyfunc(sp.expand).is_zero_matrix


# -- LaTeX, Markdown, Jupyter ----------------------------------------------------------------


def test_latex_names_follow_the_paper():
    assert [latex_name(S(n)) for n in ("eY1", "cg2", "cc2_3", "dx1_4", "Ixa2", "Iy", "mu3",
                                       "a1", "cc1", "M")] == \
        ["e_{Y1}", "c_{g2}", "cc_{2,3}", "dx_{1,4}", "I_{xa2}", "I_{y}", "m_{u3}", "a_{1}",
         "cc_{1}", "M"]


def test_markdown_latex_and_jupyter_forms():
    ex = explain(load_example("paper-4-wheel"))
    md = ex.to_markdown()
    assert "| block | size | coordinates | from |" in md
    assert "cc_{1} e_{Y1}^{2}" in md and "$[c_{21}] = [c_{12}]^T$" in md
    tex = ex.to_latex()
    assert "\\begin{bmatrix}" in tex and "\\texttt{body.roll}" in tex
    rl = ex._repr_latex_()
    assert rl.startswith("$$") and rl.endswith("$$") and "\\begin{bmatrix}" in rl
    h = ex._repr_html_()
    assert "<table>" in h and "\\(cc_{1} e_{Y1}^{2}\\)" in h


def test_linear_system_displays_in_jupyter():
    sym = assemble(load_example("car"), symbolic=True)
    rl = sym._repr_latex_()
    assert rl == system_latex_display(sym)
    assert rl.startswith("$$") and rl.endswith("$$") and "K_h = \\begin{bmatrix}" in rl
    assert "%" not in rl  # a TeX comment would swallow the rest of the line in MathJax
    h = sym._repr_html_()
    assert h == system_html(sym)
    assert h.count("<table>") == 5 and "\\(c_{g1}\\)" in h
    assert "border-left: 2px solid" in h  # the block rules n | p | m
    num = assemble(load_example("car"))._repr_html_()
    assert "<td>" in num and "\\(" not in num  # numbers as text, no math
    assert f">{load_example('car').body.mass:.6g}</td>" in num


# -- the command line ------------------------------------------------------------------------


def test_cli_default_is_the_truck(cli):
    code, out, err = cli("explain")
    assert code == 0 and err == ""
    assert out.startswith("8-wheel truck: spatial model, with unsprung masses\n")
    assert "spring cc1 of added mass 1 (driver seat): (a1.z, a1.z) cc1" in out


def test_cli_formats_and_blocks(cli):
    code, out, _ = cli("explain", "--example", "paper-4-wheel", "--format", "markdown",
                       "--block", "c22")
    assert code == 0 and "### $[c_{22}]$, 3 × 3" in out and "[m_{11}]" not in out
    code, out, _ = cli("explain", "--example", "half-car", "--format", "latex")
    assert code == 0 and out.startswith("% ridecomfort explain: half car")


def test_cli_errors_are_one_line(cli, tmp_path):
    code, out, err = cli("explain", "--block", "c44")
    assert code == 2 and out == "" and err.count("\n") == 1 and "--block" in err
    f = tmp_path / "v.toml"
    f.write_text("model = 'spatial'\n")
    code, _, err = cli("explain", str(f), "--example", "car")
    assert code == 2 and "either FILE or --example" in err
    code, _, err = cli("explain", str(f))
    assert code == 2 and "body" in err and "Traceback" not in err


# -- the symbol table is the parameter table's -------------------------------------------


def test_roles_are_where_the_symbols_stand_in_the_parameter_table():
    """Element and quantity come from the record and the field, not from the symbol's name."""
    from ridecomfort.teaching.elements import QUANTITIES

    v = load_example("truck-8-wheel")
    P = parameters(v, symbolic=True)
    table = symbol_table(v)
    seen = set()
    for j, (a, ax) in enumerate(zip(P.axles, v.axles, strict=True)):
        for q in QUANTITIES["axle"]:
            value = getattr(a, q.field, None)
            for s in getattr(value, "free_symbols", ()):
                assert (table[s].owner, table[s].quantity, table[s].kind) == \
                    (("axle", ax.number), q.field, q.kind), (j, q.field)
                seen.add(s)
    for i, am in enumerate(P.added, start=1):
        for mt in am.mounts:
            for q in QUANTITIES["mount"]:
                for s in getattr(getattr(mt, q.field), "free_symbols", ()):
                    assert table[s].owner == ("mass", i) and table[s].quantity == q.field
                    seen.add(s)
    assert len(seen) > 40
    # the damper beside each spring, as the formal side pairs them (B in the manner of C)
    c3 = table[S("c3")]
    assert c3.damper == S("k3") and table[S("cg3")].damper == S("kg3")
    assert table[S("cc2_3")].damper == S("bc2_3")


def test_the_papers_way_of_writing_each_symbol():
    """The table's names are the paper's: as io.formats writes every symbol (one table)."""
    known = 0
    for name in example_names():
        for s, role in symbol_table(load_example(name)).items():
            assert role.name.latex == latex_name(s), (name, s)
            known += 1
    assert known > 60


def test_a_zero_submatrix_is_an_unknown_name():
    from ridecomfort.exceptions import UnknownNameError

    ex = explain(load_example("paper-4-wheel"))
    with pytest.raises(UnknownNameError, match=r"^submatrix: 'c33' is zero or empty"):
        ex.submatrix("c33")
    with pytest.raises(InputError, match=r"^method: expected 'formal' or 'lagrange'"):
        explain(load_example("car"), method="energy")


# -- the elements beyond the paper (issue 14) ----------------------------------------------

NEW = ("car-anti-roll", "bus-solid-axle", "truck-cab")


def _shares_by_owner(ex) -> dict:
    """Each element's members, placed in whole matrices: owner -> {"M", "B", "C": Matrix}."""
    out: dict = {}
    for s in ex.submatrices:
        for e in s.entries:
            for t in e.terms:
                assert t.rate is not None, (s.name, e.row, e.col, t.value)
                mats = out.setdefault(t.rate.owner, {m: sp.zeros(ex.n_dof, ex.n_dof)
                                                     for m in ("M", "B", "C")})
                i, j = ex.system.dof.index(e.row), ex.system.dof.index(e.col)
                mats[s.matrix][i, j] += t.value
                if s.name[1] == s.name[2] and i != j:      # a diagonal block keeps its upper half
                    mats[s.matrix][j, i] += t.value
    return out


@pytest.mark.parametrize("name", NEW)
def test_each_element_of_the_new_examples_is_traced_and_the_traces_add_up(name):
    """Per element (the body, an axle, a solid axle, a bar, an added mass, a carried one), the
    traced members use only that element's own symbols, and together they are the matrices."""
    from ridecomfort.teaching.elements import own_symbols

    ex = explain(load_example(name))
    shares = _shares_by_owner(ex)
    for mat in ("M", "B", "C"):
        total = sum((m[mat] for m in shares.values()), sp.zeros(ex.n_dof, ex.n_dof))
        assert (total - sp.Matrix(ex.system.matrix(mat))).applyfunc(sp.expand).is_zero_matrix
    for owner, mats in shares.items():
        used = set().union(*(m.free_symbols for m in mats.values()))
        assert used <= own_symbols(ex.symbols, owner), (owner, used - own_symbols(ex.symbols,
                                                                                  owner))


def _blocks_of(ex, owner) -> set[str]:
    return {s.name for s in ex.submatrices for e in s.entries for t in e.terms
            if t.rate.owner == owner}


def test_the_bar_of_each_axle_is_traced_to_its_bar():
    ex = explain(load_example("car-anti-roll"))
    for j in (1, 2):
        assert _blocks_of(ex, ("bar", j)) == {"c22", "c23", "c32", "c33"}
    c33 = ex.submatrix("c33")
    [couple] = [e for e in c33.entries if (e.row, e.col) == ("w1L.z", "w1R.z")]
    [term] = couple.terms
    assert term.source == ("rate ks1 of the anti-roll bar of axle 1 (body roll against its "
                           "wheels' travels over 2b1)")
    assert sp.expand(term.value + S("ks1") / (4 * S("b1") ** 2)) == 0


def test_the_beam_of_a_solid_axle_is_traced_to_its_springs_and_tires():
    ex = explain(load_example("bus-solid-axle"))
    assert _blocks_of(ex, ("axle", 2)) == {"m33", "b22", "b23", "b32", "b33", "c22", "c23",
                                           "c32", "c33"}
    roll = [e for e in ex.submatrix("c33").entries if (e.row, e.col) ==
            ("axle2.roll", "axle2.roll")][0]
    sources = {str(t.value): t.source for t in roll.terms}
    assert sources == {
        "2*c2*s2**2": "suspension spring c2 of solid axle 2 (body to beam at y = ±s2)",
        "2*b2**2*cg2": "tire cg2 of solid axle 2 (beam to road at y = ±b2)",
        "ks2": "rate ks2 of the anti-roll bar of axle 2 (body roll against the beam's roll)"}
    m33 = {t.source for e in ex.submatrix("m33").entries for t in e.terms}
    assert {"beam mass mb2 of solid axle 2", "beam roll inertia Ib2 of solid axle 2"} <= m33


def test_the_seat_carried_by_the_cab_is_traced_to_the_seat():
    ex = explain(load_example("truck-cab"))
    seat = ("mass", 2)
    assert _blocks_of(ex, seat) == {"m11", "b11", "c11"}          # no [c12]: not on the body
    c11 = ex.submatrix("c11")
    join = [e for e in c11.entries if (e.row, e.col) == ("a1.z", "a2.z")][0]
    assert [t.source for t in join.terms] == [
        "spring cc2 of added mass 2 (driver seat) on added mass 1 (cab)"]
    assert all(e.row != "a2.z" for e in ex.submatrix("c12").entries)
    layout = " ".join(" ".join(ex.layout_lines()).split())
    assert "carried by added mass 1 (cab)" in layout
    assert "anti-roll bars on axles 1, 2" in layout and "solid axle 2 (listed 2nd)" in layout
    assert max(len(line) for line in ex.to_text().splitlines()) <= 100
