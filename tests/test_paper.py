"""``paper``: every printed matrix of the paper against the energy derivation."""

from __future__ import annotations

import copy
import json
from importlib import resources

import pytest
import sympy as sp

from ridecomfort.exceptions import InputError
from ridecomfort.io.formula import parse_formula
from ridecomfort.io.matrixfile import read_matrices
from ridecomfort.teaching.paper import check_paper, reading
from ridecomfort.teaching.printed import load_printed, paper_vehicle

S = sp.Symbol


@pytest.fixture(scope="module")
def data():
    return load_printed()


@pytest.fixture(scope="module")
def report(data):
    return check_paper(data)


def spec(data, mid):
    return next(m for m in data["matrices"] if m["id"] == mid)


# -- the verdict on the shipped transcription ----------------------------------------------


def test_the_only_differences_are_the_documented_misprints(report):
    assert report.ok and report.unexplained == ()
    assert report.differences() == [
        ("[c22] after eq. (6) [c22][2,2]", report.matrices[4].entries[4].reading),
        ("eq. (7) [c22][2,2]", report.matrices[5].entries[4].reading),
        ("size table line 8", report.sizes[7].reading),
    ]
    c = report.counts()
    assert (c["agrees"], c["differs"]) == (69, 2)
    assert [m.id for m in report.matrices] == ["eq5", "eq6-c11", "eq6-c21", "eq6-c12",
                                              "eq6-c22", "eq7", "eq8", "eq9-c32", "eq9-c23"]


def test_the_roll_roll_misprint_is_read(report):
    e = report.matrices[4].entries[4]
    assert (e.row_dof, e.col_dof, e.status) == ("body.roll", "body.roll", "differs")
    assert e.printed == "cc1*eY1 + cc2*eY2 + ..."
    b1, b2, c1, c2, cc1, cc2, eY1, eY2 = sp.symbols("b1 b2 c1 c2 cc1 cc2 eY1 eY2")
    assert sp.expand(e.derived - (2 * (c1 * b1**2 + c2 * b2**2) + cc1 * eY1**2
                                  + cc2 * eY2**2)) == 0
    assert e.reading == ("printed cc1*eY1 where the derivation has cc1*eY1**2 (a factor eY1 "
                         "short); printed cc2*eY2 where the derivation has cc2*eY2**2 (a "
                         "factor eY2 short)")
    assert "eY squared" in e.misprint


def test_the_size_table_misprint_is_read(report):
    last = report.sizes[7]
    assert (last.block, last.printed, last.derived) == ("c33", ("n", "m"), ("m", "m"))
    assert "size of [c13] (a block the table leaves out)" in last.reading
    assert all(s.status == "agrees" for s in report.sizes[:7])


def test_eq8_and_eq9_entries(report):
    eq8 = report.matrices[6]
    assert (len(eq8.rows), len(eq8.cols)) == (8, 8)
    assert eq8.counts() == {"agrees": 20, "agrees in part": 0, "differs": 0, "not printed": 44}
    assert eq8.grid()[4] == "= = = = . . . ."
    eq9 = report.matrices[7]
    row3 = [e for e in eq9.entries if e.row == 2]
    assert row3[1].derived == S("b3") * S("c3") and row3[1].row_dof == "w2L.z"


def test_reading_of_differences():
    c, e, k = sp.symbols("cc1 eY1 k1")
    assert reading(c * e, c * e**2) == \
        "printed cc1*eY1 where the derivation has cc1*eY1**2 (a factor eY1 short)"
    assert reading(-c * e, c * e) == \
        "printed -cc1*eY1 where the derivation has cc1*eY1 (the sign is wrong)"
    assert reading(c * e**2, c * e) == \
        "printed cc1*eY1**2 where the derivation has cc1*eY1 (an extra factor eY1)"
    assert reading(c, c + k) == "the print lacks k1"
    assert reading(c, c + k, partial=True) == "equal terms"
    assert reading(2 * k, c) == "printed 2*k1, not a term of the derivation; the print lacks cc1"
    assert reading(k, c) == "printed k1 where the derivation has cc1"


# -- the transcription agrees with the examples' transcriptions ------------------------------------


def _example_matrix(name):
    path = resources.files("ridecomfort").joinpath(f"examples/{name}")
    return read_matrices(str(path))


def test_eq5_transcribed_as_in_the_example_file(data):
    mf = _example_matrix("paper-eq5-printed-C.json")
    mine = spec(data, "eq5")["printed"]
    for r in range(3):
        for c in range(3):
            assert sp.expand(parse_formula(mine[r][c]) - mf.C[r, c]) == 0


def test_eq6_transcribed_as_in_the_example_file(data):
    """Both transcriptions agree wherever both give a whole member."""
    mf = _example_matrix("paper-4-wheel-printed-C.json")
    known = mf.known("C")
    blocks = {"c11": (0, 0), "c12": (0, 2), "c21": (2, 0), "c22": (2, 2)}
    compared = 0
    for mid, block in (("eq6-c11", "c11"), ("eq6-c12", "c12"), ("eq6-c21", "c21"),
                       ("eq6-c22", "c22")):
        r0, c0 = blocks[block]
        for r, row in enumerate(spec(data, mid)["printed"]):
            for c, text in enumerate(row):
                if "..." in text or not known[r0 + r, c0 + c]:
                    continue
                assert sp.expand(parse_formula(text) - mf.C[r0 + r, c0 + c]) == 0, (mid, r, c)
                compared += 1
    assert compared == 4 + 6 + 6 + 3


def test_vehicles_match_the_papers_cases(data):
    eq5 = paper_vehicle("4-wheel", data)
    assert (eq5.n, eq5.p, eq5.m) == (0, 3, 0)
    fig4 = paper_vehicle("8-wheel-2-seats", data)
    assert [a.number for a in fig4.axles] == [1, 3, 2, 4] and (fig4.n, fig4.m) == (2, 8)
    assert all(am.kind == "one_point" for am in fig4.added_masses)


# -- the check can fail ----------------------------------------------------------------------------


def test_a_wrong_transcription_is_unexplained(data):
    bad = copy.deepcopy(data)
    spec(bad, "eq8")["printed"][2][2] = "c3 + cg2"
    r = check_paper(bad)
    assert not r.ok and len(r.unexplained) == 1
    assert r.unexplained[0].startswith("eq. (8) [c33][3,3] (w2L.z, w2L.z): differs, not a "
                                       "documented misprint: printed cg2 where the "
                                       "derivation has cg3")


def test_an_undocumented_misprint_and_a_vanished_one(data):
    bad = copy.deepcopy(data)
    del spec(bad, "eq7")["misprints"]
    spec(bad, "eq6-c22")["printed"][1][1] = "cc1*eY1**2 + cc2*eY2**2 + ..."
    r = check_paper(bad)
    assert not r.ok
    assert any("eq. (7) [c22][2,2]" in u and "not a documented misprint" in u
               for u in r.unexplained)
    assert any("[c22] after eq. (6) [c22][2,2]" in u and "documented as a misprint, but "
               "agrees in part" in u for u in r.unexplained)
    part = r.matrices[4].entries[4]
    assert part.status == "agrees in part" and part.reading == "elided: 2*b1**2*c1 + 2*b2**2*c2"


def test_size_table_checked(data):
    bad = copy.deepcopy(data)
    bad["sizes"]["printed"][1] = ["c12", "n", "m"]
    r = check_paper(bad)
    assert not r.ok and r.sizes[1].status == "differs"
    assert "[n, m] is the size of [c13]" in r.sizes[1].reading


@pytest.mark.parametrize("change, message", [
    (lambda d: spec(d, "eq5")["printed"][0].__setitem__(0, "2*(c1 + c9)"), "c9"),
    (lambda d: spec(d, "eq5")["printed"][0].__setitem__(0, "c1 ^ 2"), "use \\*\\* for powers"),
    (lambda d: spec(d, "eq5").__setitem__("block", "c44"), "block"),
    (lambda d: spec(d, "eq5").__setitem__("vehicle", "bike"), "vehicle"),
    (lambda d: spec(d, "eq8")["printed"].append(["0"] * 9), "the block is 8 x 8"),
    (lambda d: spec(d, "eq5")["printed"][0].__setitem__(0, "c1 + ..."), None),
    (lambda d: spec(d, "eq5")["printed"][0].__setitem__(0, "c1 ..."), "ends in"),
    (lambda d: d["sizes"].__setitem__("values", {"n": 3, "m": 8}), "n = 2"),
    (lambda d: d.pop("sizes"), "sizes: required"),
])
def test_bad_transcriptions_are_input_errors(data, change, message):
    bad = copy.deepcopy(data)
    change(bad)
    if message is None:  # a valid partial member: a difference, not an input error
        assert not check_paper(bad).ok
        return
    with pytest.raises(InputError, match=message):
        check_paper(bad)


# -- the command line ------------------------------------------------------------------------


def test_cli_text_and_json(cli):
    code, out, err = cli("paper")
    assert code == 0 and err == ""
    assert "eq. (5), C: the simplest case" in out
    assert " ".join(out.split()).endswith("the only differences are the documented misprints")
    assert max(len(line) for line in out.splitlines()) <= 100
    code, out, _ = cli("paper", "--format", "json")
    obj = json.loads(out)
    assert code == 0 and obj["ok"] is True and obj["unexplained"] == []
    e = obj["matrices"][4]["entries"][4]
    assert (e["row"], e["col"], e["status"]) == (2, 2, "differs") and e["misprint"]
    assert obj["sizes"]["lines"][7]["printed"] == ["n", "m"]


def test_cli_data_file(cli, tmp_path, data):
    bad = copy.deepcopy(data)
    spec(bad, "eq9-c32")["printed"][0][1] = "-c1*b1"
    f = tmp_path / "mine.json"
    f.write_text(json.dumps(bad))
    code, out, _ = cli("paper", "--data", str(f))
    assert code == 1 and "UNEXPLAINED:" in out and "the sign is wrong" in out
    f.write_text("{not json")
    code, out, err = cli("paper", "--data", str(f))
    assert code == 2 and out == "" and "not valid JSON" in err
    code, _, err = cli("paper", "--data", str(tmp_path / "missing.json"))
    assert code == 2 and "cannot read" in err
