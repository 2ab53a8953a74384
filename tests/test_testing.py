"""ridecomfort.testing: the strategies draw every element, the assertion names every wrong entry."""

from __future__ import annotations

import doctest
import math
import subprocess
import sys

import numpy as np
import pytest
import sympy as sp
from hypothesis import Phase, given, settings
from hypothesis import find as _find
from hypothesis import strategies as st

import ridecomfort.testing
import ridecomfort.testing.assertions
import ridecomfort.testing.strategies
from ridecomfort import Vehicle, assemble, load_example
from ridecomfort.cli import main
from ridecomfort.exceptions import InputError
from ridecomfort.model.schema import TABLES
from ridecomfort.model.vehicle import loads
from ridecomfort.testing import (
    assert_matches_derivation,
    vehicle_dicts,
    vehicle_tomls,
    vehicles,
)

# -- the package -------------------------------------------------------------------------------


def test_without_hypothesis_the_import_error_names_the_extra():
    code = ("import sys; sys.modules['hypothesis'] = None\n"
            "try:\n    import ridecomfort.testing\n"
            "except ImportError as exc:\n    print(exc)\n")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         check=True).stdout
    assert out.strip() == ("ridecomfort.testing needs hypothesis, which is not installed: "
                           "pip install 'ridecomfort[testing]'")


@pytest.mark.parametrize("module", [ridecomfort.testing.assertions,
                                    ridecomfort.testing.strategies], ids=lambda m: m.__name__)
def test_docstring_examples(module):
    result = doctest.testmod(module, optionflags=doctest.NORMALIZE_WHITESPACE)
    assert result.attempted > 0 and result.failed == 0


# -- the strategies draw every element of the description ----------------------------------------


def find(strategy, condition):
    """The first example drawn that meets `condition` (no shrinking: only that one exists)."""
    return _find(strategy, condition, settings=settings(phases=[Phase.generate],
                                                        max_examples=2000, database=None))


def _tables(d: dict):
    """(table, key) of every key a description mapping holds, as schema.TABLES names them."""
    yield from (("", k) for k in d if not isinstance(d[k], dict | list))
    yield from (("body", k) for k in d["body"])
    for a in d["axle"]:
        yield from (("axle", k) for k in a)
    for m in d.get("added_mass", ()):
        yield from ((f"added_mass {m['kind']}", k) for k in m)
        for mt in m.get("mount", ()):
            yield from (("mount", k) for k in mt)


EVERY_KEY = sorted({(t, k.name) for t, keys in TABLES.items() for k in keys})


@pytest.mark.parametrize("table, key", EVERY_KEY, ids=[f"{t or 'top'}.{k}" for t, k in EVERY_KEY])
def test_every_key_of_the_schema_is_drawn(table, key):
    find(vehicle_dicts(), lambda d: (table, key) in set(_tables(d)))


@pytest.mark.parametrize("what, holds", [
    ("a rigid tire", lambda d: any(a.get("tire") == math.inf for a in d["axle"])),
    ("no gravity", lambda d: d.get("gravity") == 0.0),
    ("a plane multi-point mass", lambda d: d["model"] == "plane" and any(
        m["kind"] == "multi_point" for m in d.get("added_mass", ()))),
    ("axles numbered out of order", lambda d: [a.get("number") for a in d["axle"]][:2] == [2, 1]),
    ("a zero damper", lambda d: any(a["damper"] == 0.0 for a in d["axle"])),
    ("4 axles", lambda d: len(d["axle"]) == 4),
    ("a non-ASCII name", lambda d: not d.get("name", "").isascii()),
])
def test_the_cases_that_matter_are_drawn(what, holds):
    find(vehicle_dicts(), holds)


@given(vehicle_dicts(min_axles=3, max_axles=3, model="plane", unsprung=False, max_added=1,
                     kind="multi_point", levers=False, rigid_tires=False, gravity=0.0,
                     numbered=False, named=False, max_mounts=2))
def test_the_options_are_honoured(d):
    assert d["model"] == "plane" and d["unsprung"] is False and d["gravity"] == 0.0
    assert len(d["axle"]) == 3 and "name" not in d
    for a in d["axle"]:
        assert {"lever_ratio", "damper_lever_ratio", "number"}.isdisjoint(a)
        assert math.isfinite(a["tire"])
    for m in d.get("added_mass", ()):
        assert m["kind"] == "multi_point" and len(m["mount"]) == 2 and "name" not in m


@given(vehicle_dicts(model="spatial", unsprung=True, elements=False, max_added=3))
def test_the_papers_elements_only(d):
    assert all({"anti_roll", "anti_roll_lever_ratio", "kind"}.isdisjoint(a) for a in d["axle"])
    assert all("on" not in m for m in d.get("added_mass", ()))


def test_an_unknown_option_is_an_error_at_once():
    with pytest.raises(TypeError, match="max_axle"):
        vehicles(max_axle=3)
    with pytest.raises(TypeError):
        vehicle_tomls(spatial=True)


@given(vehicle_tomls())
def test_the_files_drawn_read_back(text):
    v = loads(text)
    assert loads(v.to_toml()) == v


# -- the assertion -----------------------------------------------------------------------------


def _shown(failure: pytest.ExceptionInfo) -> list[str]:
    return [line.strip() for line in str(failure.value).splitlines()]


@given(vehicles(max_added=2))
def test_the_formal_assembly_passes_as_arrays(vehicle):
    s = assemble(vehicle)
    report = assert_matches_derivation(vehicle, {k: getattr(s, k) for k in ("M", "B", "C", "Kh",
                                                                            "Bh")})
    assert report.agree and report.compared["C"] == len(vehicle.dof) ** 2


@given(vehicles(max_axles=3, max_added=2), st.data())
def test_one_wrong_entry_is_named_with_both_values(vehicle, data):
    s = assemble(vehicle)
    name = data.draw(st.sampled_from(["M", "B", "C", "Kh", "Bh"]))
    mat = getattr(s, name).copy()
    i = data.draw(st.integers(0, mat.shape[0] - 1))
    j = data.draw(st.integers(0, mat.shape[1] - 1))
    scale = max(float(np.abs(mat).max()), 1.0)
    mat[i, j] += 1e-3 * scale
    cols = vehicle.dof if name in ("M", "B", "C") else vehicle.inputs
    with pytest.raises(AssertionError) as failure:
        assert_matches_derivation(vehicle, {name: mat})
    lines = _shown(failure)
    assert lines[-1] == "DISAGREE"
    wrong = [line for line in lines if line.startswith(f"{name}[")]
    assert len(wrong) == 1
    assert wrong[0].startswith(f"{name}[{vehicle.dof[i]}, {cols[j]}] in [")
    given_, derived = wrong[0].split(": given ")[1].split(", derived ")
    assert float(given_) == pytest.approx(mat[i, j], rel=1e-9)
    assert float(derived) == pytest.approx(getattr(s, name)[i, j], rel=1e-9, abs=1e-9 * scale)


def test_the_paper_symbols_compare_exactly_and_a_misprint_is_named():
    v = load_example("paper-4-wheel")
    s = assemble(v, symbolic=True)
    report = assert_matches_derivation(v, {"C": s.C, "M": s.M})
    assert report.symbolic and report.compared == {"M": 25, "C": 25}
    eY1, cc1 = sp.symbols("eY1 cc1")
    misprint = s.C.as_mutable()
    misprint[3, 3] = misprint[3, 3] - cc1 * eY1**2 + cc1 * eY1  # the paper's eq. (6)
    with pytest.raises(AssertionError) as failure:
        assert_matches_derivation(v, {"C": misprint})
    assert any(line.startswith("C[body.roll, body.roll] in [c22]: given ")
               for line in _shown(failure))


def test_rows_in_another_order_and_entries_not_given():
    v = load_example("half-car")
    s = assemble(v)
    order = list(reversed(v.dof))
    idx = [v.dof.index(d) for d in order]
    c = s.C[np.ix_(idx, idx)].tolist()
    c[0][1] = None  # not given
    report = assert_matches_derivation(v, {"C": c}, dof=order)
    assert report.compared == {"C": 24} and report.skipped == {"C": 1}
    c[0][2] *= 1.01
    with pytest.raises(AssertionError) as failure:
        assert_matches_derivation(v, {"C": c}, dof=order)
    assert f"C[{order[0]}, {order[2]}] in [" in str(failure.value)


def test_a_system_object_and_a_mapping_vehicle():
    d = load_example("car").to_dict()
    assert assert_matches_derivation(d, assemble(Vehicle.from_dict(d))).agree


@pytest.mark.parametrize("fmt, name", [("json", "car.json"), ("latex", "car.tex"),
                                       ("npz", "car.npz"), ("mat", "car.mat"), ("csv", "car")])
def test_a_file_in_every_format(tmp_path, capsys, fmt, name):
    path = tmp_path / name
    assert main(["matrices", "--example", "car", "--format", fmt, "-o", str(path)]) == 0
    capsys.readouterr()
    report = assert_matches_derivation(load_example("car"), path)
    assert report.compared == {"M": 64, "B": 64, "C": 64, "Kh": 32, "Bh": 32}


def test_what_cannot_be_compared_is_bad_input():
    v = load_example("car")
    with pytest.raises(InputError, match="C: has 2 rows, the vehicle has 8 DOF"):
        assert_matches_derivation(v, {"C": np.eye(2)})
    with pytest.raises(InputError, match="unknown name 'ccl'"):
        assert_matches_derivation(v, {"C": [["ccl"] * 8] * 8})
    with pytest.raises(InputError, match="expected a 2-D matrix"):
        assert_matches_derivation(v, {"C": np.zeros(8)})
    with pytest.raises(InputError, match="expected a mapping, a path"):
        assert_matches_derivation(v, 42)
    with pytest.raises(InputError, match="no matrix given"):
        assert_matches_derivation(v, {})
