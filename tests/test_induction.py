"""``induction``: the paper's sequence of vehicles, its claims, the closed-form induction step."""

from __future__ import annotations

import json
from dataclasses import replace

import pytest
import sympy as sp

import ridecomfort.derive.assembly
import ridecomfort.derive.energy
from ridecomfort.exceptions import InputError
from ridecomfort.teaching.induction import (
    CLAIMS,
    axle_order,
    closed_form_increment,
    coordinate_keys,
    element_symbols,
    generic_vehicle,
    walk,
)

S = sp.Symbol


@pytest.fixture(scope="module")
def default():
    return walk()


def statuses(report, claim: str) -> list[str]:
    return [next(c.status for c in s.claims if c.id == claim) for s in report.steps]


def claim(step, cid: str):
    return next(c for c in step.claims if c.id == cid)


def expanded_equal(a, b) -> bool:
    return (sp.Matrix(a) - sp.Matrix(b)).applyfunc(sp.expand).is_zero_matrix


# -- the generic vehicles --------


def test_axle_order_is_the_papers():
    assert axle_order(2) == [1, 2]
    assert axle_order(3) == [1, 3, 2]
    assert axle_order(4) == [1, 3, 2, 4]
    assert axle_order(6) == [1, 3, 5, 2, 4, 6]


def test_generic_vehicle_signs_and_symbols():
    v = generic_vehicle(4, 2)
    assert [a.number for a in v.axles] == [1, 3, 2, 4]
    assert [a.x > 0 for a in v.axles] == [True, True, False, False]
    assert (v.n, v.p, v.m) == (2, 3, 8)
    B = ridecomfort.derive.assembly.assemble(v, symbolic=True).B
    # no damper is zero, so every one is a symbol
    assert {S("k1"), S("k4"), S("kg3"), S("bc2")} <= B.free_symbols
    plane = generic_vehicle(3, 1, kind="multi_point", model="plane", unsprung=False)
    assert (plane.n, plane.p, plane.m) == (2, 2, 0)
    with pytest.raises(InputError, match="axles"):
        generic_vehicle(7, 0)
    with pytest.raises(InputError, match="kind"):
        generic_vehicle(2, 1, kind="two_point")


def test_coordinate_keys_follow_axle_numbers():
    keys, inputs = coordinate_keys(generic_vehicle(3, 1))
    assert keys[:4] == (("a", 1, "z"), ("body", "z"), ("body", "roll"), ("body", "pitch"))
    assert keys[4:] == (("w", 1, "L"), ("w", 1, "R"), ("w", 3, "L"), ("w", 3, "R"),
                        ("w", 2, "L"), ("w", 2, "R"))
    assert inputs[2] == ("h", 3, "L")


# -- the default walk: the paper's route ---------------------------------------------------------


def test_default_route_and_verdict(default):
    assert default.ok
    assert [s.label for s in default.steps] == [
        "4 wheels, 0 one-point added masses, reduced model",
        "4 wheels, 1 one-point added mass, reduced model",
        "4 wheels, 2 one-point added masses, reduced model",
        "4 wheels, 2 one-point added masses, unsprung masses",
        "6 wheels, 2 one-point added masses, unsprung masses",
        "8 wheels, 2 one-point added masses, unsprung masses",
    ]
    assert [s.paper for s in default.steps] == ["eq. (5)", "", "eq. (6)", "", "", "eqs. (7)-(9)"]
    counts = default.counts()
    assert counts["FAIL"] == 0 and counts["COND"] == 0
    assert statuses(default, "unchanged") == ["N/A", "N/A", "N/A", "PASS", "PASS", "PASS"]
    assert statuses(default, "increment") == ["N/A", "PASS", "PASS", "N/A", "PASS", "PASS"]
    assert statuses(default, "formal_derived") == ["PASS"] * 6
    assert statuses(default, "c33_diagonal") == ["N/A"] * 3 + ["PASS"] * 3
    assert default.summary().endswith("every claim that should hold holds")


def test_base_case_is_eq5(default):
    c1, c2, a1, a2, b1, b2 = sp.symbols("c1 c2 a1 a2 b1 b2")
    eq5 = sp.Matrix([[2 * (c1 + c2), 0, 2 * (c1 * a1 - c2 * a2)],
                     [0, 2 * (c1 * b1**2 + c2 * b2**2), 0],
                     [2 * (c1 * a1 - c2 * a2), 0, 2 * (c1 * a1**2 + c2 * a2**2)]])
    assert expanded_equal(default.steps[0].derived.C, eq5)


def test_the_third_axle_increment_written_out(default):
    """Axle 3 (front, listed second) added to the 4-wheel model with two seats."""
    s = default.steps[4]
    assert s.added == "axle 3 (ahead of the CG, listed 2nd)"
    assert s.new_dof == ("w2L.z", "w2R.z") and s.new_inputs == ("h2L", "h2R")
    assert s.renamed == (("w2L.z", "w3L.z"), ("w2R.z", "w3R.z"))
    c3, a3, b3, cg3 = sp.symbols("c3 a3 b3 cg3")
    got = {(c.row, c.col): (c.kind, c.delta) for c in s.changes if c.matrix == "C"}
    want = {
        ("body.z", "body.z"): ("gains", 2 * c3),
        ("body.z", "body.pitch"): ("gains", 2 * a3 * c3),
        ("body.roll", "body.roll"): ("gains", 2 * b3**2 * c3),
        ("body.pitch", "body.pitch"): ("gains", 2 * a3**2 * c3),
        ("w2L.z", "body.z"): ("new", -c3), ("w2L.z", "body.roll"): ("new", b3 * c3),
        ("w2L.z", "body.pitch"): ("new", -a3 * c3), ("w2L.z", "w2L.z"): ("new", c3 + cg3),
        ("w2R.z", "body.z"): ("new", -c3), ("w2R.z", "body.roll"): ("new", -b3 * c3),
        ("w2R.z", "body.pitch"): ("new", -a3 * c3), ("w2R.z", "w2R.z"): ("new", c3 + cg3),
    }
    assert set(got) == set(want)
    for key, (kind, value) in want.items():
        assert got[key][0] == kind and sp.expand(got[key][1] - value) == 0, key
    assert {c.block for c in s.changes if c.matrix == "C"} == {"c22", "c32", "c33"}
    m = [(c.row, c.delta) for c in s.changes if c.matrix == "M"]
    assert m == [("w2L.z", S("mu3")), ("w2R.z", S("mu3"))]


def test_adding_the_unsprung_masses(default):
    """[c22] keeps its symbols (c_j changes meaning); Kh moves from the body to the wheels."""
    s = default.steps[3]
    assert not any(c.block in ("c11", "c12", "c22") for c in s.changes)
    kh = [c for c in s.changes if c.matrix == "Kh"]
    lost = [c for c in kh if c.kind == "loses"]
    assert {c.block for c in lost} == {"kh2"} and len(lost) == 12
    assert next(c for c in lost if (c.row, c.col) == ("body.z", "h1L")).old == S("c1")
    assert {c.block for c in kh if c.kind == "new"} == {"kh3"}
    assert "Kh[body.z, h1L] = 0 (was c1)" in [c.text() for c in kh]


# -- the closed form, written out by hand --------


def test_closed_form_of_a_rear_axle():
    v = generic_vehicle(4, 0)  # axle 4 is at x = -a4
    cf = closed_form_increment(v, "axle", 4)
    c4, a4, b4, cg4, k4, mu4 = sp.symbols("c4 a4 b4 cg4 k4 mu4")
    body = [v.dof.index(d) for d in ("body.z", "body.roll", "body.pitch")]
    d22 = 2 * c4 * sp.Matrix([[1, 0, -a4], [0, b4**2, 0], [-a4, 0, a4**2]])
    assert expanded_equal(cf["C"].extract(body, body), d22)
    wl, wr = v.dof.index("w4L.z"), v.dof.index("w4R.z")
    assert expanded_equal(cf["C"].extract([wl, wr], body),
                          sp.Matrix([[-c4, c4 * b4, c4 * a4], [-c4, -c4 * b4, c4 * a4]]))
    assert cf["C"][wl, wl] == c4 + cg4 and cf["C"][wl, wr] == 0
    assert cf["M"][wl, wl] == mu4 and cf["B"][body[0], body[0]] == 2 * k4
    assert cf["Kh"][wl, v.inputs.index("h4L")] == cg4
    # nothing else
    assert cf["C"].free_symbols == {c4, a4, b4, cg4}


def test_closed_form_of_a_seat_and_of_a_reduced_axle():
    v = generic_vehicle(2, 1, unsprung=False)
    cf = closed_form_increment(v, "mass", 1)
    cc, ex, ey = sp.symbols("cc1 eX1 eY1")
    u = sp.Matrix([1, -ey, ex])
    assert expanded_equal(cf["C"][1:, 1:], cc * u * u.T)
    assert expanded_equal(cf["C"][0, 1:], -cc * u.T)
    assert cf["C"][0, 0] == cc and cf["M"][0, 0] == S("m1")
    ax = closed_form_increment(v, "axle", 1)
    c1, a1, b1 = sp.symbols("c1 a1 b1")
    # reduced model: the road acts on the body through c_Sigma, column of h1L = c1 [1, -b1, a1]
    assert expanded_equal(ax["Kh"][1:, v.inputs.index("h1L")], c1 * sp.Matrix([1, -b1, a1]))


# -- conditional claims --------


def test_multi_point_mass_makes_c11_non_diagonal():
    r = walk(axles=(2, 2), added=(0, 1), kind="multi_point", unsprung="no")
    assert r.ok
    claim = next(c for c in r.steps[1].claims if c.id == "c11_diagonal")
    assert claim.status == "COND" and "one-point" in claim.condition
    assert "counter-example [a1.z, a1.roll] = -cc1_1*dy1_1" in claim.evidence
    assert statuses(r, "increment") == ["N/A", "PASS"]


def test_plane_model_has_p_2():
    r = walk(axles=(2, 3), added=(0, 1), model="plane", unsprung="yes")
    assert r.ok
    assert statuses(r, "c22_3x3") == ["COND"] * 3
    assert "p = 2" in claim(r.steps[0], "c22_3x3").evidence
    assert statuses(r, "increment") == ["N/A", "PASS", "PASS"]


def test_long_walk_every_axle_and_mass():
    r = walk(axles=(2, 6), added=(0, 4), unsprung="yes")
    assert r.ok and len(r.steps) == 9
    assert r.steps[-1].added.startswith("axle 6")


# -- the claims can fail --------


def _planted(original, change):
    def wrapped(vehicle, **kw):
        system = original(vehicle, **kw)
        mats = {k: sp.Matrix(system.matrix(k)) for k in ("M", "B", "C", "Kh", "Bh")}
        change(vehicle, system, mats)
        return replace(system, **{k: sp.ImmutableMatrix(v) for k, v in mats.items()})
    return wrapped


def test_a_wrong_formal_entry_fails(monkeypatch, cli):
    def wrong(vehicle, system, mats):
        if vehicle.m:
            i = system.dof.index("body.roll")
            # a wrong roll stiffness that grows with the axle count
            mats["C"][i, i] += len(vehicle.axles) * S("c1")
    monkeypatch.setattr(ridecomfort.derive.assembly, "assemble",
                        _planted(ridecomfort.derive.assembly.assemble, wrong))
    r = walk()
    assert not r.ok
    assert statuses(r, "formal_derived") == ["PASS"] * 3 + ["FAIL"] * 3
    # the derived increment still has its closed form; the assembled one does not
    assert statuses(r, "increment")[4:] == ["FAIL", "FAIL"]
    claim = next(c for c in r.steps[5].claims if c.id == "formal_derived")
    assert "C[body.roll, body.roll]" in claim.evidence
    code, out, _ = cli("induction", "--brief")
    assert code == 1 and "FAIL" in out and "claim check(s) FAILED" in out


@pytest.mark.parametrize("claim, change", [
    ("c13_c31_zero", lambda v, s, m: _symmetric(m, s, "a1.z", "w1L.z", S("cc1"))),
    ("c21_c12T", lambda v, s, m: m["C"].__setitem__((s.dof.index("body.z"), 0), S("cc2"))),
    ("c33_diagonal", lambda v, s, m: _symmetric(m, s, "w1L.z", "w1R.z", S("cg1"))),
    ("b_like_c", lambda v, s, m: m["B"].__setitem__((0, 0), S("k1"))),
    ("m_diagonal", lambda v, s, m: _symmetric(m, s, "body.z", "body.roll", S("M"), "M")),
])
def test_a_wrong_derived_entry_fails_its_claim(monkeypatch, claim, change):
    def only_last(vehicle, system, mats):
        if vehicle.n == 2 and len(vehicle.axles) == 4:
            change(vehicle, system, mats)
    monkeypatch.setattr(ridecomfort.derive.energy, "derive_system",
                        _planted(ridecomfort.derive.energy.derive_system, only_last))
    r = walk()
    assert not r.ok
    assert statuses(r, claim)[-1] == "FAIL"
    assert all(st != "FAIL" for st in statuses(r, claim)[:-1])


def test_unchanged_claim_fails_when_an_axle_touches_c12(monkeypatch):
    def touch(vehicle, system, mats):
        if len(vehicle.axles) == 3:
            _symmetric(mats, system, "a1.z", "body.z", S("c3"))
    monkeypatch.setattr(ridecomfort.derive.energy, "derive_system",
                        _planted(ridecomfort.derive.energy.derive_system, touch))
    r = walk()
    assert statuses(r, "unchanged")[4] == "FAIL"
    assert "[c12] changed by [a1.z, body.z]" in claim(r.steps[4], "unchanged").evidence


def _symmetric(mats, system, a, b, value, name="C"):
    i, j = system.dof.index(a), system.dof.index(b)
    mats[name][i, j] += value
    mats[name][j, i] += value


# -- output formats and the command line --------


def test_text_and_brief(default):
    text = default.to_text()
    for cid in CLAIMS:
        assert cid in text
    assert "C[w2L.z, w2L.z] = c3 + cg3" in text and "C[body.z, body.z] += 2*c3" in text
    assert max(len(line) for line in text.splitlines()) <= 100
    brief = default.to_text(brief=True)
    assert "ΔC [c22] gains, [c32] new, [c33] new" in brief
    assert brief.rstrip().endswith("every claim that should hold holds")


def test_json_markdown_latex(default, cli):
    code, out, _ = cli("induction", "--axles", "2", "--added", "0..1", "--format", "json")
    assert code == 0
    data = json.loads(out)
    assert data["ok"] is True and len(data["steps"]) == 3
    assert data["steps"][0]["C"][0][0] == "2*c1 + 2*c2"
    ch = {(c["row"], c["col"]): c for c in data["steps"][1]["changes"] if c["matrix"] == "C"}
    assert ch["a1.z", "body.roll"] == {"matrix": "C", "block": "c12", "row": "a1.z",
                                       "col": "body.roll", "kind": "new", "delta": "cc1*eY1",
                                       "old": "0"}
    md = default.to_markdown()
    assert "| status | claim | evidence |" in md and "$= c_{3} + c_{g3}$ (new)" in md
    tex = default.to_latex()
    assert "\\begin{align*}" in tex and "\\textbf{PASS}" in tex


def test_cli_ranges_and_errors(cli):
    code, out, _ = cli("induction", "--axles", "3:3", "--added", "2", "--brief")
    assert code == 0 and "6 wheels" in out and "4 wheels" not in out
    for bad in (("--axles", "1..3"), ("--axles", "2..x"), ("--added", "0..9"),
                ("--kind", "rigid")):
        code, out, err = cli("induction", *bad)
        assert code == 2 and out == "" and err.count("\n") == 1
    with pytest.raises(InputError, match=r"^unsprung: "):
        walk(unsprung="maybe")


def test_one_range_syntax_for_check_and_induction(cli):
    """``check --axles``, ``induction --axles`` and ``--added`` read ranges with one parser."""
    import doctest

    import ridecomfort.cli.ranges as ranges

    assert doctest.testmod(ranges).failed == 0
    for text, want in (("3", (3, 3)), ("2..4", (2, 4)), ("2:4", (2, 4)), (" 2 .. 4 ", (2, 4))):
        assert ranges.parse_range(text, low=2, high=6, what="--axles") == want
    for bad in ("2..", "..4", "2-4", "2..4..5", "two", "4..2", "1..3", "2..7", ""):
        with pytest.raises(InputError, match=r"^--axles: "):
            ranges.parse_range(bad, low=2, high=6, what="--axles")
    # the same text, the same steps, whichever separator
    outs = {cli("induction", "--axles", a, "--added", b, "--brief", "--unsprung", "no")[1]
            for a, b in (("2..3", "1"), ("2:3", "1:1"), ("2:3", "1..1"))}
    assert len(outs) == 1 and "6 wheels" in outs.pop()
    for args in (("--axles", "2:3"), ("--axles", "2..3"), ("--axles", "3")):
        code, out, err = cli("check", "--family", "2", *args)
        assert code == 0 and "AGREE" in out, err
    for command, bad in (("check", "1..3"), ("check", "2-3"), ("induction", "4:2")):
        code, out, err = cli(command, "--family", "2", "--axles", bad) if command == "check" \
            else cli(command, "--axles", bad)
        assert code == 2 and out == "" and err.count("\n") == 1 and "--axles" in err


# -- the closed form is the formal side's own rule ----------------------------------------


def test_the_closed_form_follows_the_block_rules(monkeypatch):
    """A wrong rule for axle 3's own members moves the closed form with it: it is read off the
    assembly, not written a third time, and the derived increment then disagrees with it."""
    def wrong(vehicle, system, mats):
        if any(a.number == 3 for a in vehicle.axles):
            _symmetric(mats, system, "body.z", "body.roll", S("c3") * S("b3"))
    monkeypatch.setattr(ridecomfort.derive.assembly, "assemble",
                        _planted(ridecomfort.derive.assembly.assemble, wrong))
    v = generic_vehicle(3, 0)
    cf = closed_form_increment(v, "axle", 3)
    z, roll = v.dof.index("body.z"), v.dof.index("body.roll")
    assert cf["C"][z, roll] == S("b3") * S("c3")      # the planted member is the rule's now
    r = walk(axles=(2, 3), added=(0, 0), unsprung="yes")
    claim = next(c for c in r.steps[1].claims if c.id == "increment")
    assert claim.status == "FAIL"
    assert "derived ΔC - closed form: [body.z, body.roll] = -b3*c3" in claim.evidence
    assert "formal" not in claim.evidence.replace("closed form", "")  # assembled = closed form


def test_the_closed_form_must_be_in_the_elements_symbols(monkeypatch):
    """A member of axle 3 at a lever of axle 1 is not a closed form in axle 3's symbols."""
    def foreign(vehicle, system, mats):
        if any(a.number == 3 for a in vehicle.axles):
            _symmetric(mats, system, "body.z", "body.pitch", S("c3") * S("a1"))
    monkeypatch.setattr(ridecomfort.derive.assembly, "assemble",
                        _planted(ridecomfort.derive.assembly.assemble, foreign))
    r = walk(axles=(2, 3), added=(0, 0), unsprung="yes")
    claim = next(c for c in r.steps[1].claims if c.id == "increment")
    assert claim.status == "FAIL"
    assert claim.evidence.startswith("the closed form of axle 3 uses a1, not its own symbols")


def test_element_symbols_come_from_the_parameter_table():
    from ridecomfort.derive.parameters import parameters

    v = generic_vehicle(3, 2, kind="multi_point")
    P = parameters(v, symbolic=True)
    axle3 = P.axles[[a.number for a in v.axles].index(3)]
    fields = (axle3.x, axle3.b, axle3.c, axle3.k, axle3.cg, axle3.kg, axle3.mu)
    assert element_symbols(v, "axle", 3) == frozenset().union(*(f.free_symbols for f in fields))
    unit = P.added[1]
    want = {unit.m, unit.Ixa, unit.Iya, unit.eX, unit.eY}
    want |= {x for mt in unit.mounts for x in (mt.dx, mt.dy, mt.cc, mt.bc)}
    assert element_symbols(v, "mass", 2) == frozenset(want) and len(want) == 21
    for kind, index, match in (("wheel", 1, r"^kind: expected 'axle' or 'mass'"),
                               ("axle", 4, r"^index: expected one of 1, 3, 2 \(the axle"),
                               ("mass", 0, r"^index: ")):
        with pytest.raises(InputError, match=match):
            closed_form_increment(v, kind, index)


@pytest.mark.parametrize("kwargs, match", [
    ({"axles": 3}, r"^axles: need 2 <= lo <= hi <= 6 \(a pair of whole numbers\), got 3"),
    ({"axles": (3, 2)}, r"^axles: need"),
    ({"added": (0, 1.5)}, r"^added: need 0 <= lo <= hi <= 4"),
    ({"added": (True, 1)}, r"^added: "),
    ({"kind": "rigid"}, r"^kind: expected 'one_point' or 'multi_point', got 'rigid'"),
    ({"model": None}, r"^model: expected 'spatial' or 'plane', got None"),
])
def test_walk_names_its_parameters(kwargs, match):
    with pytest.raises(InputError, match=match):
        walk(**kwargs)


def test_claims_and_embeddings_refuse_what_they_do_not_know():
    from ridecomfort.derive.assembly import assemble
    from ridecomfort.teaching.claims import ClaimResult
    from ridecomfort.teaching.sequence import embed

    with pytest.raises(InputError, match=r"^id: expected one of sizes, "):
        ClaimResult("c44_diagonal", "PASS", "")
    with pytest.raises(InputError, match=r"^status: expected one of PASS, FAIL, COND, N/A"):
        ClaimResult("sizes", "OK", "")
    big, small = generic_vehicle(3, 1), generic_vehicle(2, 1)
    with pytest.raises(InputError, match=r"^old_keys: every coordinate of the old system"):
        embed(assemble(big, symbolic=True), coordinate_keys(big),
              assemble(small, symbolic=True), coordinate_keys(small))
