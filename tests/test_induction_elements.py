"""``induction`` beyond the paper (issue 14): solid axles, anti-roll bars, seats on cabs.

Each element is a step of its own after the paper's route; the step shows
what the element adds to which block; the claims it breaks are COND with the
condition and a counter-example (only when every breaking member is the
element's); the general induction step covers it (its closed form, in its own
symbols, is the derived and the assembled increment).  Planted errors turn a
COND into a FAIL and break the induction step.
"""

from __future__ import annotations

import functools

import pytest
import sympy as sp
from repository import ROOT
from test_induction import _planted, _symmetric, claim, statuses

import ridecomfort.derive.energy
from ridecomfort.derive.assembly import assemble
from ridecomfort.examples import load_example
from ridecomfort.exceptions import InputError
from ridecomfort.teaching.claims import CLAIMS, check_vehicle
from ridecomfort.teaching.induction import (
    closed_form_increment,
    element_symbols,
    generic_vehicle,
    walk,
)

S = sp.Symbol


#: A cab on four mounts, axle 2 made solid, bars on both axles, a seat on the cab (the walk of
#: docs/induction-beyond.html: ``ridecomfort induction --kind multi_point --axles 2 --added
#: 0..1 --unsprung yes --solid 2 --bars 1,2 --carried 1``).
BEYOND = {"kind": "multi_point", "axles": (2, 2), "added": (0, 1), "unsprung": "yes",
          "solid": (2,), "bars": (1, 2), "carried": (1,)}


@functools.cache
def beyond_walk():
    """The walk of :data:`BEYOND`, made once per test run (the HTML tests show it too)."""
    return walk(**BEYOND)


@functools.cache
def example_claims(name: str) -> tuple:
    return check_vehicle(load_example(name))


@pytest.fixture(scope="module")
def beyond():
    return beyond_walk()


def test_each_element_is_a_step_of_its_own(beyond):
    assert beyond.ok
    assert [s.added for s in beyond.steps] == [
        "", "added mass 1 (unit 1, multi-point)",
        "solid axle 2: a beam with bounce and roll replaces its two wheels (springs at ±s, "
        "tires at ±b)",
        "the anti-roll bar of axle 1", "the anti-roll bar of axle 2",
        "added mass 2 (seat 2, one-point, carried by added mass 1 (unit 1))"]
    assert beyond.steps[-1].label == ("4 wheels, 1 multi-point added mass, unsprung masses, "
                                      "solid axle 2, bars on axles 1, 2, seat 2 on unit 1")
    assert all(s.paper == "" for s in beyond.steps[2:])
    assert statuses(beyond, "increment") == ["N/A"] + ["PASS"] * 5
    assert statuses(beyond, "formal_derived") == ["PASS"] * 6
    # the bars and the solid axle leave the added masses' blocks alone (the paper's claim)
    assert statuses(beyond, "unchanged")[2:5] == ["PASS"] * 3


def test_the_solid_axle_step_replaces_two_wheels_by_a_beam(beyond):
    s = beyond.steps[2]
    assert s.new_dof == ("axle2.z", "axle2.roll") and s.removed_dof == ("w2L.z", "w2R.z")
    assert s.changed_blocks()["C"] == ["[c22] gains", "[c32] new/removed", "[c33] new/removed"]
    got = {(c.row, c.col): (c.kind, c.delta) for c in s.changes if c.matrix == "C"}
    c2, s2, b2, a2, cg2 = (S(x) for x in ("c2", "s2", "b2", "a2", "cg2"))
    # the springs move from the wheels at ±b to the beam at ±s: the body's roll member
    assert got["body.roll", "body.roll"][0] == "gains"
    assert sp.expand(got["body.roll", "body.roll"][1] - 2 * c2 * (s2**2 - b2**2)) == 0
    assert got["axle2.z", "body.pitch"] == ("new", 2 * a2 * c2)
    assert got["axle2.roll", "axle2.roll"] == ("new", 2 * b2**2 * cg2 + 2 * c2 * s2**2)
    assert got["w2L.z", "w2L.z"] == ("removed", -(c2 + cg2))
    removed_m = [c for c in s.changes if c.matrix == "M" and c.kind == "removed"]
    assert [(c.row, c.old) for c in removed_m] == [("w2L.z", S("mu2")), ("w2R.z", S("mu2"))]
    inc = claim(s, "increment")
    assert "minus that of the independent wheels it replaces" in inc.evidence
    # the beam alone keeps [c33] diagonal: its springs and tires sit at ±s and ±b
    assert claim(s, "c33_diagonal").status == "PASS"


def test_a_bar_adds_ks_to_roll_and_couples_its_wheels(beyond):
    s = beyond.steps[3]
    assert s.new_dof == () and s.removed_dof == ()
    ks1, b1 = S("ks1"), S("b1")
    got = {(c.row, c.col): c.delta for c in s.changes}
    assert got == {("body.roll", "body.roll"): ks1, ("w1L.z", "body.roll"): ks1 / (2 * b1),
                   ("w1L.z", "w1L.z"): ks1 / (4 * b1**2), ("w1L.z", "w1R.z"): -ks1 / (4 * b1**2),
                   ("w1R.z", "body.roll"): -ks1 / (2 * b1), ("w1R.z", "w1R.z"): ks1 / (4 * b1**2)}
    assert all(c.matrix == "C" for c in s.changes)        # no damper, no mass, no road input
    c33 = claim(s, "c33_diagonal")
    assert c33.status == "COND" and c33.condition.startswith("without anti-roll bars on "
                                                             "independent axles")
    assert "counter-example [w1L.z, w1R.z] = -ks1/(4*b1**2)" in c33.evidence
    assert "in b1, ks1 only" in claim(s, "increment").evidence
    # the bar of the solid axle resists the relative roll of body and beam
    got = {(c.row, c.col): c.delta for c in beyond.steps[4].changes}
    ks2 = S("ks2")
    assert got == {("body.roll", "body.roll"): ks2, ("axle2.roll", "body.roll"): -ks2,
                   ("axle2.roll", "axle2.roll"): ks2}


def test_a_seat_on_the_cab_couples_to_the_cab_alone(beyond):
    s = beyond.steps[5]
    assert s.new_dof == ("a2.z",)
    assert s.changed_blocks() == {"M": ["[m11] new"], "B": ["[b11] gains/new"],
                                  "C": ["[c11] gains/new"]}
    blocks = {c.block for c in s.changes}
    assert blocks == {"m11", "b11", "c11"}                # nothing in [c12] or [c22]
    for cid, text in (("c11_blocks", "counter-example [a1.z, a2.z] = -cc2"),
                      ("c12_rows", "its row a2.z of [c12] is 0"),
                      ("c11_diagonal", "is carried by added mass 1 (unit 1)")):
        c = claim(s, cid)
        assert c.status == "COND" and text in c.evidence, (cid, c)
        assert "on the body" in c.condition
    inc = claim(s, "increment")
    assert inc.status == "PASS" and "added mass 2 (on added mass 1)" in inc.evidence
    assert "in bc2, cc2, eX2, eY2, m2 only" in inc.evidence       # nothing of its carrier
    # before the seat the cab alone: block-diagonal [c11], a row of [c12] per mass
    assert statuses(beyond, "c11_blocks")[:5] == ["N/A"] + ["PASS"] * 4
    assert statuses(beyond, "c12_rows")[:5] == ["N/A"] + ["PASS"] * 4


def test_a_bar_in_the_reduced_model_acts_to_the_road():
    r = walk(axles=(2, 2), added=(0, 0), unsprung="no", bars=(2,))
    assert r.ok
    got = {(c.matrix, c.row, c.col): c.delta for c in r.steps[1].changes}
    ks2, b2 = S("ks2"), S("b2")
    assert got == {("C", "body.roll", "body.roll"): ks2,
                   ("Kh", "body.roll", "h2L"): -ks2 / (2 * b2),
                   ("Kh", "body.roll", "h2R"): ks2 / (2 * b2)}
    assert claim(r.steps[1], "increment").status == "PASS"
    assert claim(r.steps[1], "c33_diagonal").status == "N/A"


def test_closed_forms_of_the_new_elements():
    v = generic_vehicle(2, 1, kind="multi_point", solid=(2,), bars=(1,), carried=(1,))
    body = [v.dof.index(d) for d in ("body.z", "body.roll", "body.pitch")]
    beam = [v.dof.index(d) for d in ("axle2.z", "axle2.roll")]
    c2, s2, a2, b2, cg2, mb2, Ib2 = (S(x) for x in ("c2", "s2", "a2", "b2", "cg2", "mb2", "Ib2"))
    solid = closed_form_increment(v, "axle", 2)
    assert solid["C"].extract(body, body) == sp.Matrix(
        [[2 * c2, 0, -2 * a2 * c2], [0, 2 * c2 * s2**2, 0], [-2 * a2 * c2, 0, 2 * a2**2 * c2]])
    assert solid["C"].extract(beam, body) == sp.Matrix(
        [[-2 * c2, 0, 2 * a2 * c2], [0, -2 * c2 * s2**2, 0]])
    assert solid["C"].extract(beam, beam) == sp.diag(2 * c2 + 2 * cg2,
                                                     2 * c2 * s2**2 + 2 * b2**2 * cg2)
    assert solid["M"].extract(beam, beam) == sp.diag(mb2, Ib2)
    assert solid["Kh"].extract(beam, [2, 3]) == sp.Matrix([[cg2, cg2], [-b2 * cg2, b2 * cg2]])
    assert element_symbols(v, "bar", 1) == {S("ks1"), S("b1")}
    seat = closed_form_increment(v, "mass", 2)
    cab = [v.dof.index(d) for d in ("a1.z", "a1.roll", "a1.pitch", "a2.z")]
    cc2, eX2, eY2 = S("cc2"), S("eX2"), S("eY2")
    u = sp.Matrix([1, -eY2, eX2, -1])
    assert seat["C"].extract(cab, cab) == cc2 * u * u.T
    assert seat["C"].free_symbols == {cc2, eX2, eY2}
    everything = sum((closed_form_increment(v, *o)["C"] for o in
                      (("axle", 1), ("axle", 2), ("bar", 1), ("mass", 1), ("mass", 2))),
                     sp.zeros(len(v.dof), len(v.dof)))
    assert (everything - sp.Matrix(assemble(v, symbolic=True).C)).applyfunc(
        sp.expand).is_zero_matrix


@pytest.mark.parametrize("name, cond", [
    ("car-anti-roll", {"c33_diagonal"}),
    ("bus-solid-axle", set()),
    ("truck-cab", {"c11_diagonal", "c11_blocks", "c12_rows"}),
])
def test_every_claim_on_the_new_examples(name, cond):
    """Each claim checked on the examples: none fails, and these (and no others) are COND."""
    results = example_claims(name)
    assert [c.id for c in results] == list(CLAIMS)
    assert not [c for c in results if c.status == "FAIL"]
    assert {c.id for c in results if c.status == "COND"} == cond
    assert {c.id for c in results if c.status == "N/A"} >= {"unchanged", "increment"}


# -- a COND only where the element is the exception: planted errors ------------------------


def test_a_wheel_coupling_that_is_not_a_bar_fails(monkeypatch):
    def couple(vehicle, system, mats):
        if vehicle.axles[0].anti_roll:
            _symmetric(mats, system, "w1L.z", "w1R.z", S("cg1"))
    monkeypatch.setattr(ridecomfort.derive.energy, "derive_system",
                        _planted(ridecomfort.derive.energy.derive_system, couple))
    r = walk(axles=(2, 2), added=(0, 0), unsprung="yes", bars=(1,))
    assert statuses(r, "c33_diagonal") == ["PASS", "FAIL"]
    assert statuses(r, "increment") == ["N/A", "FAIL"]


def test_a_join_of_two_masses_on_the_body_fails(monkeypatch):
    def join(vehicle, system, mats):
        if vehicle.n == 2:
            _symmetric(mats, system, "a1.z", "a2.z", S("cc2"))
    monkeypatch.setattr(ridecomfort.derive.energy, "derive_system",
                        _planted(ridecomfort.derive.energy.derive_system, join))
    r = walk(axles=(2, 2), added=(0, 2), unsprung="no")
    assert statuses(r, "c11_blocks")[-1] == "FAIL"
    assert statuses(r, "c11_diagonal")[-1] == "FAIL"


def test_a_seat_on_the_body_without_its_row_fails(monkeypatch):
    def drop(vehicle, system, mats):
        if vehicle.n == 1:
            for k in range(1, 4):
                _symmetric(mats, system, "a1.z", system.dof[k], -mats["C"][0, k])
    monkeypatch.setattr(ridecomfort.derive.energy, "derive_system",
                        _planted(ridecomfort.derive.energy.derive_system, drop))
    r = walk(axles=(2, 2), added=(0, 1), unsprung="no")
    assert claim(r.steps[1], "c12_rows").status == "FAIL"


def test_a_removed_wheel_touched_by_another_element_fails(monkeypatch):
    """The solid axle's step: what leaves must be the replaced axle's alone."""
    def touch(vehicle, system, mats):
        if vehicle.n == 1 and not vehicle.axles[1].solid:
            _symmetric(mats, system, "a1.z", "w2L.z", S("cc1"))
    monkeypatch.setattr(ridecomfort.derive.energy, "derive_system",
                        _planted(ridecomfort.derive.energy.derive_system, touch))
    r = walk(axles=(2, 2), added=(1, 1), unsprung="yes", solid=(2,))
    inc = claim(r.steps[1], "increment")
    assert inc.status == "FAIL" and "of a removed coordinate outside axle 2" in inc.evidence


# -- bad input ------------------------------------------------------------------------------


@pytest.mark.parametrize("kwargs, match", [
    ({"bars": (3,)}, r"^bars: expected axle numbers among 1, 2 \(each once\), got \(3,\)"),
    ({"bars": (1, 1)}, r"^bars: expected axle numbers"),
    ({"solid": (1,), "unsprung": "no"}, r"^solid: a solid axle needs the spatial model with "
     r"unsprung masses, got the reduced model"),
    ({"solid": (1,), "model": "plane", "unsprung": "yes"}, r"^solid: .* got model 'plane'"),
    ({"bars": (1,), "model": "plane"}, r"^bars: an anti-roll bar acts in roll, the spatial "
     r"model only"),
    ({"carried": (2,)}, r"^carried\[0\]: expected the 1-based index of an earlier added mass "
     r"to carry the seat \(1 to 1\), got 2"),
    ({"carried": (1, 1, 1, 1, 1)}, r"^carried: at most 4"),
    ({"bars": "1"}, r"^bars: expected axle numbers"),
])
def test_the_options_name_their_parameter(kwargs, match):
    with pytest.raises(InputError, match=match):
        walk(**{"axles": (2, 2), "added": (0, 1), **kwargs})


def test_the_command_line_takes_the_elements(cli):
    code, out, err = cli("induction", "--axles", "2", "--added", "0", "--bars", "1", "--brief")
    assert code == 0 and "adds the anti-roll bar of axle 1" in out
    assert "COND  c33_diagonal" in out
    code, out, err = cli("induction", "--axles", "2", "--added", "0", "--bars", "1,3")
    assert code == 2 and err.startswith("ridecomfort: error: --bars: expected axle numbers")
    code, out, err = cli("induction", "--solid", "two")
    assert code == 2 and "argument --solid: expected whole numbers separated by commas" in err
    code, out, err = cli("induction", "--axles", "2", "--added", "0", "--carried", "1")
    assert code == 2 and err.startswith("ridecomfort: error: --carried: ") and "none" in err
    assert "Traceback" not in err


def test_the_readme_table_of_conditional_claims():
    """The README's table: each claim COND on the example it names, with that counter-example
    in its evidence and the condition it states."""
    import re

    text = (ROOT / "README.md").read_text(encoding="utf-8")
    start = text.index("| claim | holds only | counter-example")
    rows = text[start:text.index("\n\n", start)].splitlines()[2:]
    assert len(rows) == 4
    for row in rows:
        cells = row.strip("|").split("|")
        cid = re.findall(r"`([^`]*)`", cells[0])[0].rstrip(":")
        example, counter = re.findall(r"`([^`]*)`", cells[2])[:2]
        [result] = [c for c in example_claims(example) if c.id == cid]
        assert result.status == "COND" and counter in result.evidence, (row, result)
        assert cells[1].strip().split(" (")[0] in result.condition, (row, result.condition)


def test_the_forms_show_the_removed_members(beyond):
    import json

    data = json.loads(beyond.to_json())
    step = data["steps"][2]
    assert step["removed_dof"] == ["w2L.z", "w2R.z"] and step["new_dof"] == ["axle2.z",
                                                                             "axle2.roll"]
    assert {"matrix": "C", "block": "c33", "row": "w2L.z", "col": "w2L.z", "kind": "removed",
            "delta": "-c2 - cg2", "old": "c2 + cg2"} in step["changes"]
    assert data["settings"]["solid"] == [2] and data["settings"]["carried"] == [1]
    md = beyond.to_markdown()
    assert "removed coordinates `w2L.z`, `w2R.z`" in md
    assert "removed with its coordinate (was $c_{1}" not in md        # axle 2's, not axle 1's
    assert "removed with its coordinate (was $c_{2} + c_{g2}$)" in md
    assert "k_{s1}" in md and "m_{b2}" in md and "I_{b2}" in md and "s_{2}" in md
    tex = beyond.to_latex()
    assert "M_{\\texttt{w2L.z},\\texttt{w2L.z}} &\\mathrel{-}= m_{u2}" in tex
    text = beyond.to_text()
    assert "removed coordinates: w2L.z, w2R.z" in text
    assert "C[w2L.z, w2L.z] removed (was c2 + cg2)" in text
    assert max(len(line) for line in text.splitlines()) <= 100
