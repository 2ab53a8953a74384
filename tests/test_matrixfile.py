"""The matrices file of ``check --against``: reading, validation, reordering, shipped examples."""

from __future__ import annotations

import json
from importlib import resources

import numpy as np
import pytest
import sympy

from ridecomfort.exceptions import InputError
from ridecomfort.io.matrixfile import (
    MatrixFile,
    align,
    loads_matrices,
    matrices_from_dict,
    read_matrices,
)

S = sympy.Symbol
c1, c2, a1, a2, b1, b2 = sympy.symbols("c1 c2 a1 a2 b1 b2")
R = sympy.Rational


def _write(tmp_path, name, content):
    path = tmp_path / name
    if isinstance(content, (dict, list)):
        content = json.dumps(content)
    if isinstance(content, bytes):
        path.write_bytes(content)
    else:
        path.write_text(content, encoding="utf-8")
    return path


# -- good files -------------------------------------------------------------------

GOOD = {
    "source": "hand-made",
    "note": "two DOF, two inputs",
    "dof": ["body.z", "body.pitch"],
    "inputs": ["h1", "h2"],
    "M": [[1200, 0], [0, 1800.5]],
    "B": [["k1 + k2", "k1*a1 - k2*a2"], ["k1*a1 - k2*a2", "k1*a1**2 + k2*a2**2"]],
    "C": [[0.1, "..."], [None, "2.5e4*c1"]],
    "Kh": [["c1", "c2"], ["c1*a1", "-c2*a2"]],
    "Bh": [[1, 2], [3, 4]],
}


def _check_good(mf: MatrixFile):
    k1, k2 = S("k1"), S("k2")
    assert mf.given == ("M", "B", "C", "Kh", "Bh")
    assert mf.dof == ("body.z", "body.pitch")
    assert mf.inputs == ("h1", "h2")
    assert mf.source == "hand-made" and mf.note == "two DOF, two inputs"
    assert mf.n_dof == 2 and mf.n_inputs == 2
    assert mf.M == sympy.ImmutableMatrix([[1200, 0], [0, R(3601, 2)]])
    assert isinstance(mf.M, sympy.ImmutableMatrix)
    assert mf.M[1, 1] == R(3601, 2) and mf.M[1, 1].is_Rational  # exact, not a Float
    assert mf.B[1, 1] == k1 * a1**2 + k2 * a2**2
    assert mf.C[0, 0] == R(1, 10)
    assert mf.C[1, 1] == 25000 * c1
    assert mf.C[0, 1] is sympy.nan and mf.C[1, 0] is sympy.nan
    assert mf.missing == {"M": frozenset(), "B": frozenset(), "C": frozenset({(0, 1), (1, 0)}),
                          "Kh": frozenset(), "Bh": frozenset()}
    assert mf.known("C").tolist() == [[True, False], [False, True]]
    assert mf.known("M").all()
    assert mf.Kh[1, 1] == -c2 * a2
    assert mf.Bh == sympy.ImmutableMatrix([[1, 2], [3, 4]])
    assert mf.free_symbols == {k1, k2, a1, a2, c1, c2}


def test_read_json(tmp_path):
    mf = read_matrices(_write(tmp_path, "m.json", GOOD))
    _check_good(mf)
    assert mf.path == str(tmp_path / "m.json")


TOML_GOOD = """
source = "hand-made"
note = "two DOF, two inputs"
dof = ["body.z", "body.pitch"]
inputs = ["h1", "h2"]
M = [[1200, 0], [0, 1_800.5]]
B = [["k1 + k2", "k1*a1 - k2*a2"], ["k1*a1 - k2*a2", "k1*a1**2 + k2*a2**2"]]
C = [[0.1, "..."], ["...", "2.5e4*c1"]]
Kh = [["c1", "c2"], ["c1*a1", "-c2*a2"]]
Bh = [[1, 2], [3, 4]]
"""


def test_read_toml(tmp_path):
    _check_good(read_matrices(_write(tmp_path, "m.toml", TOML_GOOD)))


@pytest.mark.parametrize("name", ["m.txt", "matrices", "m.JSON5"])
def test_other_extensions_try_json_then_toml(tmp_path, name):
    _check_good(read_matrices(_write(tmp_path, name, TOML_GOOD)))
    _check_good(read_matrices(_write(tmp_path, name, json.dumps(GOOD))))


def test_loads_and_from_dict():
    _check_good(loads_matrices(json.dumps(GOOD)))
    _check_good(loads_matrices(TOML_GOOD, format="toml"))
    _check_good(loads_matrices(TOML_GOOD, format="auto"))
    _check_good(matrices_from_dict(GOOD))


def test_python_floats_read_from_their_shortest_decimal():
    mf = matrices_from_dict({"C": [[0.1, 1e-05], [2.5e4, -3]]})
    assert mf.C == sympy.ImmutableMatrix([[R(1, 10), R(1, 100000)], [25000, -3]])


def test_only_some_matrices_and_no_names(tmp_path):
    mf = read_matrices(_write(tmp_path, "c.json", {"C": [["c1"]]}))
    assert mf.given == ("C",)
    assert mf.M is None and mf.Kh is None and mf.dof is None and mf.inputs is None
    assert mf.n_inputs is None
    with pytest.raises(KeyError, match="M is not given"):
        mf.matrix("M")
    with pytest.raises(KeyError, match="expected one of"):
        mf.matrix("X")


def test_symbols_and_allowed_names_reach_the_formulas(tmp_path):
    pos = S("c1", positive=True)
    path = _write(tmp_path, "c.json", {"C": [["2*c1"]]})
    assert read_matrices(path, symbols={"c1": pos}).C[0, 0] == 2 * pos
    with pytest.raises(InputError, match=r"^C\[1\]\[1\]: formula '2\*c1', column 3: unknown name "
                       r"'c1': expected one of a1, b1$"):
        read_matrices(path, allowed_names={"a1", "b1"})


# -- bad files ----------------------------------------------------------------------

BAD = [
    ({"C": [[1]], "D": [[1]]}, r"^D: unknown key; expected M, B, C, Kh, Bh, dof, inputs, source"),
    ({}, r"^matrices file: no matrix given; expected at least one of M, B, C, Kh, Bh$"),
    ({"dof": ["body.z"]}, r"no matrix given"),
    ({"C": [[1, 2], [3]]}, r"^C\[2\]: has 1 entries, row 1 has 2$"),
    ({"C": [[1, 2], [3, 4], [5, 6]]}, r"^C: must be square, got 3 rows of 2 entries$"),
    ({"M": [[1, 2]]}, r"^M: must be square, got 1 rows of 2 entries$"),
    ({"C": [[1, 2], [3, 4]], "Kh": [[1]]}, r"^Kh: has 1 rows, C has 2$"),
    ({"Kh": [[1, 2]], "Bh": [[1]]}, r"^Bh: has 1 columns, Kh has 2$"),
    ({"C": []}, r"^C: expected a non-empty list of rows, got an empty list$"),
    ({"C": "c1"}, r"^C: expected a non-empty list of rows, got string 'c1'$"),
    ({"C": {"a": 1}}, r"^C: expected a non-empty list of rows, got a table$"),
    ({"C": [1, 2]}, r"^C\[1\]: expected a non-empty list of entries, got number 1\n"
     r"C\[2\]: expected a non-empty list of entries, got number 2$"),
    ({"C": [[]]}, r"^C\[1\]: expected a non-empty list of entries, got an empty list$"),
    ({"C": [[True]]}, r"^C\[1\]\[1\]: expected a finite number or a formula string, got true$"),
    ({"C": [[[1]]]}, r"^C\[1\]\[1\]: expected a number or a formula string, got a list$"),
    ({"C": [[{"x": 1}]]}, r"^C\[1\]\[1\]: expected a number or a formula string, got a table$"),
    ({"C": [["c1", 0, 0], [0, "c1", 0], [0, 0, "c1 ^ 2"]]},
     r"^C\[3\]\[3\]: formula 'c1 \^ 2', column 4: unexpected '\^': use \*\* for powers$"),
    ({"C": [["c1", "__import__('os')"], [0, 1]]},
     r"^C\[1\]\[2\]: formula .*column 1: names must start with a letter"),
    ({"C": [[""]]}, r"^C\[1\]\[1\]: empty: write 0, or '...' for an entry not given$"),
    ({"C": [[1]], "dof": ["body.z", "body.roll"]},
     r"^dof: has 2 names, the matrices have rows: 1$"),
    ({"C": [[1, 0], [0, 1]], "dof": ["body.z", "body.z"]},
     r"^dof\[2\]: duplicate name 'body.z' \(also dof\[1\]\)$"),
    ({"C": [[1]], "dof": [3]}, r"^dof\[1\]: expected a non-empty string, got number 3$"),
    ({"C": [[1]], "dof": [""]}, r"^dof\[1\]: expected a non-empty string"),
    ({"C": [[1]], "dof": "body.z"}, r"^dof: expected a list of names, got string"),
    ({"C": [[1]], "inputs": ["h1"]}, r"^inputs: names the columns of Kh and Bh, but neither"),
    ({"Kh": [[1, 2]], "inputs": ["h1"]}, r"^inputs: has 1 names, Kh has columns: 2$"),
    ({"Kh": [[1, 2]], "inputs": ["h1", "h1"]}, r"^inputs\[2\]: duplicate name 'h1'"),
    ({"C": [[1]], "source": 3}, r"^source: expected a string, got number 3$"),
    ({"C": [[1]], "note": ["x"]}, r"^note: expected a string, got a list$"),
    ([[1]], r"bad.json: expected a table of keys, got a list$"),
]


@pytest.mark.parametrize(("content", "message"), BAD)
def test_bad_files_name_the_key(tmp_path, content, message):
    with pytest.raises(InputError, match=message):
        read_matrices(_write(tmp_path, "bad.json", content))


BAD_TEXT = [
    ("bad.json", '{"C": [[NaN]]}', r"^C\[1\]\[1\]: expected a finite number .*got NaN$"),
    ("bad.json", '{"C": [[-Infinity]]}', r"got -Infinity$"),
    ("bad.json", '{"C": [[1e401]]}', r"^C\[1\]\[1\]: formula '1E\+401', column 1: number "
     r"'1E\+401' has an exponent larger than 400"),
    ("bad.toml", "C = [[-inf]]", r"^C\[1\]\[1\]: expected a finite number, got -inf$"),
    ("bad.json", '{"C": [[1]], "C": [[2]]}', r"bad.json: C: duplicate key$"),
    ("bad.json", '{"C": [[1]]', r"bad.json: not valid JSON"),
    ("bad.json", "[" * 100000 + "]" * 100000, r"bad.json: brackets nested deeper than 16 levels "
     r"\(line 1\); a matrices file needs 3$"),
    ("bad.toml", "C = [[1]\n", r"bad.toml: not valid TOML"),
    ("bad.toml", "C = [[inf]]", r"^C\[1\]\[1\]: expected a finite number, got inf$"),
    ("bad.toml", "C = [[nan]]", r"^C\[1\]\[1\]: expected a finite number, got nan$"),
    ("bad.toml", "C = [[true]]", r"^C\[1\]\[1\]: expected a finite number or a formula string, "
     r"got true$"),
    ("bad.toml", "C = [[1]]\n[dof]\nx = 1", r"^dof: expected a list of names, got a table$"),
    ("bad.txt", "C = [[1]", r"bad.txt: not valid JSON.*; not valid TOML"),
    ("bad.json", b"\xff\xfe{", r"bad.json: cannot read the matrices file \(UnicodeDecodeError"),
]


@pytest.mark.parametrize(("name", "text", "message"), BAD_TEXT)
def test_bad_text(tmp_path, name, text, message):
    with pytest.raises(InputError, match=message):
        read_matrices(_write(tmp_path, name, text))


def test_missing_file(tmp_path):
    with pytest.raises(InputError, match=r"nope.json: cannot read the matrices file "
                       r"\(FileNotFoundError"):
        read_matrices(tmp_path / "nope.json")


def test_all_problems_are_reported_together(tmp_path):
    content = {"C": [["c1", "c1 ^ 2"], ["a.b", 0]], "Kh": [[1], [2]], "extra": 1,
               "inputs": ["h1", "h1"]}
    with pytest.raises(InputError) as info:
        read_matrices(_write(tmp_path, "bad.json", content))
    lines = str(info.value).splitlines()
    # the keys and names first (checked before any entry is parsed), then the entries
    assert [line.split(":")[0] for line in lines] == ["extra", "inputs[2]", "C[1][2]", "C[2][1]"]


def test_bad_format_name():
    with pytest.raises(InputError, match="format: expected 'json', 'toml', 'auto', 'latex' or "
                       "'csv', got 'yaml'"):
        loads_matrices("{}", format="yaml")


# -- align -----------------------------------------------------------------------------


def _general(n, m, prefix):
    return sympy.ImmutableMatrix(n, m, lambda i, j: S(f"{prefix}{i}{j}"))


def test_align_reorders_rows_and_columns():
    C = [[f"c{i}{j}" for j in range(3)] for i in range(3)]
    Kh = [[f"k{i}{j}" for j in range(2)] for i in range(3)]
    C[0][2] = "..."
    mf = matrices_from_dict({"C": C, "Kh": Kh, "dof": ["body.pitch", "body.z", "body.roll"],
                             "inputs": ["h2", "h1"]})
    out = align(mf, ["body.z", "body.roll", "body.pitch"], ["h1", "h2"])
    file_index = {"body.pitch": 0, "body.z": 1, "body.roll": 2}
    order = [file_index[d] for d in ("body.z", "body.roll", "body.pitch")]
    for i, r in enumerate(order):
        for j, c in enumerate(order):
            expected = sympy.nan if (r, c) == (0, 2) else S(f"c{r}{c}")
            assert out.C[i, j] == expected
        assert out.Kh[i, 0] == S(f"k{r}1") and out.Kh[i, 1] == S(f"k{r}0")
    assert out.missing["C"] == {(2, 1)}
    assert not out.known("C")[2, 1] and out.known("C").sum() == 8
    assert out.dof == ("body.z", "body.roll", "body.pitch")
    assert out.inputs == ("h1", "h2")
    assert out.missing["Kh"] == frozenset()


def test_align_identity_without_names():
    mf = matrices_from_dict({"C": [["c1", 0], [0, "c2"]], "Kh": [[1, 2], [3, 4]]})
    out = align(mf, ["body.z", "body.pitch"], ["h1", "h2"])
    assert out.C == mf.C and out.Kh == mf.Kh
    assert out.dof == ("body.z", "body.pitch") and out.inputs == ("h1", "h2")


def test_align_names_missing_and_extra_dof():
    mf = matrices_from_dict({"C": [[1, 0], [0, 1]], "dof": ["body.z", "a1.z"]})
    with pytest.raises(InputError, match=r"^dof: missing body.pitch; not in the vehicle: a1.z "
                       r"\(the vehicle's DOF: body.z, body.pitch\)$"):
        align(mf, ["body.z", "body.pitch"])
    with pytest.raises(InputError, match=r"^dof: missing body.roll \(the vehicle's DOF"):
        align(mf, ["body.z", "a1.z", "body.roll"])


def test_align_sizes_without_names():
    mf = matrices_from_dict({"C": [[1, 0], [0, 1]], "Kh": [[1], [2]]})
    with pytest.raises(InputError, match=r"has 2 rows, the vehicle has 3 DOF \(z, roll, pitch\); "
                       r"add a 'dof' list"):
        align(mf, ["z", "roll", "pitch"])
    with pytest.raises(InputError, match=r"Kh/Bh have 1 columns, the vehicle has 2 inputs "
                       r"\(h1, h2\); add an 'inputs' list"):
        align(mf, ["z", "pitch"], ["h1", "h2"])


def test_align_names_missing_inputs():
    mf = matrices_from_dict({"Bh": [[1, 2]], "inputs": ["h1L", "h9"]})
    with pytest.raises(InputError, match=r"^inputs: missing h1R; not in the vehicle: h9"):
        align(mf, ["body.z"], ["h1L", "h1R"])


# -- as_array ---------------------------------------------------------------------------


def test_as_array_with_values_and_missing_entries():
    mf = matrices_from_dict({"C": [["2*(c1 + c2)", "..."], ["c1*a1**2", 0.5]]})
    out = mf.as_array("C", values={"c1": 3.0, S("c2"): 4.0, "a1": 0.5})
    assert out[0, 0] == 14.0 and out[1, 0] == 0.75 and out[1, 1] == 0.5
    assert np.isnan(out[0, 1])
    with pytest.raises(InputError, match=r"^C\[1\]\[1\]: no value for c1, c2$"):
        mf.as_array("C")


# -- the shipped transcriptions of the paper ----------------------------------------------


def _paper_4_wheel_potential(added):
    """Π of CONTRACT.md section 5 for the 4-wheel reduced model, written here by hand."""
    z, phi, theta = sympy.symbols("z phi theta")
    zs = sympy.symbols(f"z1:{added + 1}")

    def w(x, y):  # C-2
        return z - y * phi + x * theta

    Pi = 0
    for c, x, b in ((c1, a1, b1), (c2, -a2, b2)):
        for y in (b, -b):
            Pi += c * w(x, y) ** 2 / 2
    for i, zi in enumerate(zs, start=1):
        Pi += S(f"cc{i}") * (zi - w(S(f"eX{i}"), S(f"eY{i}"))) ** 2 / 2
    return Pi, [*zs, z, phi, theta]


def _example(name):
    return resources.files("ridecomfort.examples").joinpath(name)


def _names_of(example):
    from ridecomfort.derive.parameters import parameters
    from ridecomfort.examples import load_example

    vehicle = load_example(example)
    return vehicle, {s.name for s in parameters(vehicle, symbolic=True).values}


def test_paper_eq5_file_is_the_hessian_of_the_energy():
    """Eq. (5) as printed agrees with Π: this is what ``check --against`` finds too."""
    _, names = _names_of("paper-4-wheel")
    with resources.as_file(_example("paper-eq5-printed-C.json")) as path:
        mf = read_matrices(path, allowed_names=names)
    assert mf.given == ("C",)
    assert mf.dof == ("body.z", "body.roll", "body.pitch")
    assert mf.missing == {"C": frozenset()}
    assert mf.source and "eq. (5)" in mf.source
    Pi, q = _paper_4_wheel_potential(0)
    reference = sympy.hessian(Pi, q)
    assert reference[0, 0] == 2 * c1 + 2 * c2  # the reference is not trivially empty
    assert sympy.expand(mf.C - reference) == sympy.zeros(3, 3)


def test_paper_eq6_file_printed_entries_agree_but_one_and_the_rest_is_missing():
    vehicle, names = _names_of("paper-4-wheel")
    with resources.as_file(_example("paper-4-wheel-printed-C.json")) as path:
        mf = read_matrices(path, allowed_names=names)
    assert mf.dof == tuple(vehicle.dof) == ("a1.z", "a2.z", "body.z", "body.roll", "body.pitch")
    unprinted = {(2, 3), (2, 4), (3, 4), (4, 3), (4, 4)}
    misprinted = (3, 3)  # roll-roll: the seat springs printed with eY, not eY**2
    assert mf.missing == {"C": frozenset(unprinted)}
    Pi, q = _paper_4_wheel_potential(2)
    reference = sympy.hessian(Pi, q)
    for i in range(5):
        for j in range(5):
            if (i, j) not in unprinted:
                same = sympy.expand(mf.C[i, j] - reference[i, j]) == 0
                assert same is ((i, j) != misprinted), (i, j)
    aligned = align(mf, vehicle.dof, vehicle.inputs)
    assert aligned.C == mf.C and aligned.missing == mf.missing


# -- the keys of `ridecomfort matrices --format json`, and files that are not matrices -------


def test_the_keys_of_the_matrices_output_are_read():
    mf = matrices_from_dict({"method": "formal", "symbolic": False, "sizes": {"n": 1, "p": 2,
                             "m": 0}, "dof": ["a1.z", "body.z", "body.pitch"],
                             "C": [[1, 0, 0], [0, 2, 0], [0, 0, 3]]})
    assert (mf.method, mf.symbolic, mf.sizes) == ("formal", False, (1, 2, 0))
    assert mf.entries_given == {"C": 9}


@pytest.mark.parametrize(("extra", "message"), [
    ({"sizes": {"n": 1, "p": 1, "m": 0}}, r"^sizes: n \+ p \+ m = 2, the matrices have 3 rows$"),
    ({"sizes": {"n": 1, "p": 2}}, r"^sizes: expected a table of n, p and m, got a table with "
     r"keys n, p$"),
    ({"sizes": {"n": -1, "p": 4, "m": 0}}, r"^sizes.n: expected a whole number >= 0, got number "
     r"-1$"),
    ({"sizes": [1, 2, 0]}, r"^sizes: expected a table of n, p and m, got a list$"),
    ({"symbolic": "no"}, r"^symbolic: expected true or false, got string 'no'$"),
    ({"method": 3}, r"^method: expected a string, got number 3$"),
    ({"K": [[1]]}, r"^K: unknown key; .*\(here C is the stiffness matrix and B the damping "
     r"matrix\)$"),
])
def test_bad_info_keys(extra, message):
    with pytest.raises(InputError, match=message):
        matrices_from_dict({"C": [[1, 0, 0], [0, 2, 0], [0, 0, 3]], **extra})


def test_null_and_a_check_report_are_refused_with_a_reason(tmp_path):
    with pytest.raises(InputError, match=r"n.json: holds null, not a table of matrices"):
        read_matrices(_write(tmp_path, "n.json", "null"))
    report = {"agree": False, "mismatches": [{"matrix": "C", "block": "c22", "row": "body.z",
                                               "col": "body.z", "formal": 1.0, "derived": 2.0}]}
    with pytest.raises(InputError, match=r"r.json: is a report of 'ridecomfort check --format "
                       r"json', which lists disagreements, not matrices"):
        read_matrices(_write(tmp_path, "r.json", report))


def test_a_file_that_gives_no_entry_is_refused(tmp_path):
    with pytest.raises(InputError, match=r"dots.json: every entry is '...' \(not given\): "
                       r"nothing to compare$"):
        read_matrices(_write(tmp_path, "dots.json", {"C": [["...", None], [None, "..."]],
                                                     "Kh": [["..."], [None]]}))
    # one matrix left out entirely is fine when another gives entries
    mf = matrices_from_dict({"C": [["...", None], [None, "..."]], "M": [[1, 0], [0, 1]]})
    assert mf.entries_given == {"M": 4, "C": 0}


# -- sizes against the vehicle, before any entry is parsed ----------------------------------


def test_expected_sizes_are_checked_before_the_entries(tmp_path, monkeypatch):
    import ridecomfort.io.formula as formula

    def never(*args, **kwargs):
        raise AssertionError("an entry was parsed")

    monkeypatch.setattr(formula, "parse_tree", never)
    big = [["c1"] * 40 for _ in range(40)]
    with pytest.raises(InputError, match=r"^C: has 40 rows, the vehicle has 3 DOF \(body.z, "
                       r"body.roll, body.pitch\); add a 'dof' list to name the rows$"):
        matrices_from_dict({"C": big}, dof=["body.z", "body.roll", "body.pitch"])
    with pytest.raises(InputError, match=r"^dof: missing body.roll; not in the vehicle: a1.z"):
        matrices_from_dict({"C": [["c1", 0], [0, "c1"]], "dof": ["body.z", "a1.z"]},
                           dof=["body.z", "body.roll"])
    with pytest.raises(InputError, match=r"^Kh: has 1 columns, the vehicle has 2 inputs \(h1, "
                       r"h2\); add an 'inputs' list"):
        matrices_from_dict({"Kh": [["c1"], ["c1"]]}, dof=["body.z", "body.pitch"],
                           inputs=["h1", "h2"])
    with pytest.raises(InputError, match=r"^inputs: missing h2; not in the vehicle: h9"):
        matrices_from_dict({"Kh": [["c1", "c1"]], "inputs": ["h1", "h9"]}, dof=["body.z"],
                           inputs=["h1", "h2"])


def test_sizes_over_the_limits_are_refused_before_parsing():
    from ridecomfort.io.matrixfile import MAX_DIMENSION, MAX_ENTRIES

    with pytest.raises(InputError, match=f"^C: has {MAX_DIMENSION + 1} rows, at most "
                       f"{MAX_DIMENSION} read$"):
        matrices_from_dict({"C": [[0]] * (MAX_DIMENSION + 1)})
    n = int(MAX_ENTRIES**0.5) + 1
    with pytest.raises(InputError, match=f"has {n * n} entries, at most {MAX_ENTRIES} read"):
        matrices_from_dict({"C": [[0] * n for _ in range(n)]})


def test_many_problems_are_listed_up_to_a_bound():
    from ridecomfort.io.matrixfile import MAX_PROBLEMS

    with pytest.raises(InputError) as info:
        matrices_from_dict({"C": [["x ^ 2"] * 30 for _ in range(30)]})
    lines = str(info.value).splitlines()
    assert len(lines) == MAX_PROBLEMS + 1
    assert lines[-1] == f"... and {900 - MAX_PROBLEMS} more problems"


def test_the_formulas_of_a_file_share_one_term_budget():
    from ridecomfort.io.matrixfile import MAX_FILE_TERMS

    entry = "(a1 + a2 + a3 + a4 + a5 + a6 + a7 + a8 + a9 + a10)**3"  # 220 terms, under 1000
    n = int((MAX_FILE_TERMS / 220) ** 0.5) + 1
    with pytest.raises(InputError, match=f"the formulas expand to more than {MAX_FILE_TERMS} "
                       "terms in all"):
        matrices_from_dict({"C": [[entry] * n for _ in range(n)]})


# -- hostile files: bounded reads, nesting, huge numbers -------------------------------------


@pytest.mark.skipif(not __import__("os").path.exists("/dev/zero"), reason="no /dev/zero")
def test_a_device_is_read_only_up_to_the_cap():
    with pytest.raises(InputError, match=r"^/dev/zero: more than 10000000 bytes, at most "
                       r"10000000 read$"):
        read_matrices("/dev/zero")


def test_a_pipe_is_read_and_capped(tmp_path, monkeypatch):
    import os
    import threading

    import ridecomfort.io.matrixfile as mfmod

    fifo = tmp_path / "pipe"
    if not hasattr(os, "mkfifo"):
        pytest.skip("no named pipes")
    os.mkfifo(fifo)

    def writer(data):
        with open(fifo, "wb") as fh:
            try:
                fh.write(data)
            except BrokenPipeError:
                pass

    t = threading.Thread(target=writer, args=(b'{"C": [["c1"]]}',))
    t.start()
    assert read_matrices(fifo).C[0, 0] == c1
    t.join()
    monkeypatch.setattr(mfmod, "MAX_FILE_BYTES", 1000)
    t = threading.Thread(target=writer, args=(b" " * 5000 + b'{"C": [[1]]}',))
    t.start()
    with pytest.raises(InputError, match="more than 1000 bytes"):
        mfmod.read_matrices(fifo)
    t.join()


@pytest.mark.parametrize(("name", "text", "message"), [
    ("deep.toml", "x = " + "[" * 1000 + "]" * 1000, r"deep.toml: brackets nested deeper than 16"),
    ("deep.json", '{"C": ' + "[" * 20 + "]" * 20 + "}", r"brackets nested deeper than 16"),
    ("deep.toml", "C = [[1]]\nnote = '''" + "[" * 50 + "'''\n" + "x = " + "{a = " * 20 + "1"
     + "}" * 20, r"deep.toml: brackets nested deeper than 16 levels \(line 3\)"),
    ("big.toml", "C = [[" + "9" * 5000 + "]]", r"big.toml: not valid TOML: a number with too "
     r"many digits$"),
    ("big.json", '{"C": [[' + "9" * 5000 + "]]}", r"^C\[1\]\[1\]: formula '9999.*more than 400 "
     r"digits$"),
    ("big.toml", "C = [[" + "9" * 1500 + "]]", r"^C\[1\]\[1\]: number too large: more than 4096 "
     r"bits$"),
])
def test_hostile_text_gives_one_clear_error(tmp_path, name, text, message):
    with pytest.raises(InputError, match=message):
        read_matrices(_write(tmp_path, name, text))


def test_brackets_inside_strings_and_comments_do_not_count(tmp_path):
    toml = ('# [[[[[[[[[[[[[[[[[[[[ a comment\nsource = "[[[[[[[[[[[[[[[[[[[[ \\" [["\n'
            "note = '''\n" + "[" * 40 + "\n'''\nC = [[1]]\n")
    assert read_matrices(_write(tmp_path, "ok.toml", toml)).C[0, 0] == 1
    js = '{"source": "' + "[" * 40 + '\\" {{{{{{{{{{{{{{{{{{{", "C": [[1]]}'
    assert read_matrices(_write(tmp_path, "ok.json", js)).source.startswith("[[[")


# -- fuzz: whatever arrives, a MatrixFile or one InputError ---------------------------------

from hypothesis import given  # noqa: E402
from hypothesis import strategies as st  # noqa: E402

_LEAVES = st.one_of(st.none(), st.booleans(), st.integers(-10**5, 10**5),
                    st.floats(allow_nan=True, allow_infinity=True),
                    st.sampled_from(["...", "c1", "2*(c1 + a1)", "c1 ^ 2", "", "x**c1", "1e999",
                                     "body.z", "h1"]))
_VALUES = st.recursive(_LEAVES, lambda inner: st.one_of(
    st.lists(inner, max_size=4), st.dictionaries(st.sampled_from(
        ["M", "C", "Kh", "dof", "inputs", "sizes", "n", "p", "m", "x"]), inner, max_size=4)),
    max_leaves=20)


@given(st.dictionaries(st.sampled_from(["M", "B", "C", "Kh", "Bh", "dof", "inputs", "source",
                                        "method", "symbolic", "sizes", "agree", "K"]),
                       _VALUES, max_size=5))
def test_random_tables_give_a_matrix_file_or_one_input_error(data):
    try:
        mf = matrices_from_dict(data, dof=["body.z", "body.pitch"], inputs=["h1", "h2"])
    except InputError as exc:
        assert str(exc) and len(str(exc).splitlines()) <= 21
        return
    assert mf.given and sum(mf.entries_given.values()) > 0


@given(st.binary(max_size=300), st.sampled_from([".json", ".toml", ".tex", ".csv", ".npz",
                                                  ".mat", ".dat", ""]))
def test_random_bytes_in_any_format_give_an_input_error(tmp_path_factory, data, ending):
    path = tmp_path_factory.mktemp("fuzz") / f"C{ending}"
    path.write_bytes(data)
    try:
        read_matrices(path)
    except InputError:
        pass
