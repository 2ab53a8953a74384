"""The cross-check sees what the formal side takes from the paper; what catches the rest.

Issue 11.  The formal side writes the paper's formulas (the lever rule, eq. 1,
the axle positions' signs, the half tracks' signs, the load vector); the energy
side writes the elements' geometry and lets Lagrange's equation find the
rates.  Each error below is planted, one at a time, on the formal side, and
the cross-check must name exactly the entries it spoils: the entries that
depend on the spoiled quantity, found here from the unspoiled formal
matrices by substitution, without the cross-check's own machinery.

What the two sides still share is the description as read from the file
(:mod:`ridecomfort.model`).  An error planted there reaches both sides and
the cross-check cannot see it (shown); the reference model of
``reference_model.py``, which reads the file itself, does.
"""

from __future__ import annotations

import numpy as np
import pytest
import sympy as sp
from numpy.testing import assert_allclose
from reference_model import reference

import ridecomfort.derive.assembly as assembly
import ridecomfort.derive.parameters as params
import ridecomfort.model.reader as reader
from ridecomfort import Vehicle
from ridecomfort.derive.crosscheck import COMPARED, crosscheck
from ridecomfort.derive.family import random_vehicle_dict
from ridecomfort.examples import example_names, load_example

#: A reduced 2-axle car with a lever on the front spring and finite tires.
REDUCED = {
    "name": "reduced car", "model": "spatial", "unsprung": False,
    "body": {"mass": 1200.0, "roll_inertia": 450.0, "pitch_inertia": 1800.0},
    "axle": [
        {"x": 1.2, "half_track": 0.75, "spring": 3.0e4, "damper": 2.0e3, "tire": 2.0e5,
         "lever_ratio": 0.8, "damper_lever_ratio": 0.9},
        {"x": -1.5, "half_track": 0.72, "spring": 2.6e4, "damper": 1.8e3, "tire": 2.2e5},
    ],
    "added_mass": [{"kind": "one_point", "mass": 80.0, "x": 0.3, "y": 0.35, "spring": 4e4,
                    "damper": 900.0}],
}
#: The same with unsprung masses.
UNSPRUNG = {**REDUCED, "name": "car", "unsprung": True,
            "axle": [{**a, "unsprung_mass": 40.0 + 5 * k, "tire_damping": 50.0}
                     for k, a in enumerate(REDUCED["axle"])]}


def _vehicle(d: dict) -> Vehicle:
    return Vehicle.from_dict(d)        # a fresh Vehicle: no matrices kept from an earlier call


def _entries(vehicle: Vehicle, change: dict) -> set[tuple[str, str, str]]:
    """(matrix, row, col) of the formal entries that a substitution of symbols changes."""
    s = assembly.assemble(vehicle, symbolic=True)
    out = set()
    for name in COMPARED:
        mat = s.F if name == "F" else s.matrix(name)
        cols = s.dof if name in ("M", "B", "C") else ("F",) if name == "F" else s.inputs
        for i in range(mat.shape[0]):
            for j in range(mat.shape[1]):
                e = sp.S(mat[i, j])
                if sp.expand(e.xreplace(change) - e) != 0:
                    out.add((name, s.dof[i], cols[j]))
    return out


def _named(report) -> set[tuple[str, str, str]]:
    return {(m.matrix, m.row, m.col) for m in report.mismatches}


def _spoil_parameters(monkeypatch, spoil) -> None:
    """The formal side gets its parameters through `spoil` (the energy side never sees them)."""
    real = assembly.parameters
    monkeypatch.setattr(assembly, "parameters", lambda v, **kw: spoil(real(v, **kw)))


def _both(vehicle_dict: dict, expected: set) -> None:
    for symbolic in (False, True):
        report = crosscheck(_vehicle(vehicle_dict), symbolic=symbolic)
        assert not report.agree
        assert _named(report) == expected, symbolic


def test_the_unspoiled_vehicles_agree():
    for d in (REDUCED, UNSPRUNG):
        for symbolic in (False, True):
            assert crosscheck(_vehicle(d), symbolic=symbolic).agree


def test_lever_ratio_not_squared(monkeypatch):
    c1, x = sp.symbols("c1 spoiled")
    expected = _entries(_vehicle(UNSPRUNG), {c1: x})
    monkeypatch.setattr(params, "wheel_rate", lambda spring, lever: spring * lever)
    _both(UNSPRUNG, expected)
    assert ("C", "body.z", "body.z") in expected and ("C", "w1L.z", "w1L.z") in expected


def test_series_formula_replaced_by_a_sum(monkeypatch):
    c1, c2, x, y = sp.symbols("c1 c2 spoiled1 spoiled2")
    expected = _entries(_vehicle(REDUCED), {c1: x, c2: y})
    monkeypatch.setattr(params, "series_rate", lambda wheel, tire: wheel + tire)
    _both(REDUCED, expected)
    assert ("Kh", "body.z", "h2R") in expected


def test_rear_axle_position_with_the_wrong_sign(monkeypatch):
    a2 = sp.Symbol("a2")
    expected = _entries(_vehicle(REDUCED), {a2: -a2})

    def spoil(P):
        from dataclasses import replace

        rear = replace(P.axles[1], x=-P.axles[1].x)            # +a2 where -a2 is due
        return replace(P, axles=(P.axles[0], rear))

    _spoil_parameters(monkeypatch, spoil)
    _both(REDUCED, expected)
    assert ("C", "body.z", "body.pitch") in expected and ("Bh", "body.pitch", "h2L") in expected


def test_swapped_half_track_sign(monkeypatch):
    b1 = sp.Symbol("b1")
    expected = _entries(_vehicle(UNSPRUNG), {b1: -b1})

    def spoil(P):
        from dataclasses import replace

        return replace(P, axles=(replace(P.axles[0], b=-P.axles[0].b), P.axles[1]))

    _spoil_parameters(monkeypatch, spoil)
    _both(UNSPRUNG, expected)
    # the odd members only: left and right wheel rows of [c32], not b1² in [c22]
    assert ("C", "w1L.z", "body.roll") in expected
    assert ("C", "body.roll", "body.roll") not in expected


def test_gravity_missing_from_an_added_mass(monkeypatch):
    real = assembly._loads

    def spoil(par):
        rows = real(par)
        rows[0] = 0                                            # a1.z: no weight
        return rows

    monkeypatch.setattr(assembly, "_loads", spoil)
    _both(UNSPRUNG, {("F", "a1.z", "F")})


# -- what the sides share: the description as read, caught by the reference model --------

def _compare_with_reference(d: dict, vehicle: Vehicle) -> None:
    ref = reference(d)
    s = assembly.assemble(vehicle)
    assert s.dof == ref["dof"] and s.inputs == ref["inputs"]
    for name in COMPARED:
        want = ref[name]
        scale = max(np.abs(want).max(), 1.0)
        assert_allclose(s.F if name == "F" else s.matrix(name), want, rtol=1e-10,
                        atol=1e-10 * scale, err_msg=name)


@pytest.mark.parametrize("name", example_names())
def test_examples_equal_the_reference_read_from_the_file(name):
    from importlib import resources

    from ridecomfort import examples

    text = resources.files(examples).joinpath(f"{name}.toml").read_text(encoding="utf-8")
    _compare_with_reference(__import__("tomllib").loads(text), load_example(name))


@pytest.mark.parametrize("seed", range(8))
def test_random_vehicles_equal_the_reference(seed):
    d = random_vehicle_dict(np.random.default_rng(seed), axles=(2, 4), max_added=3)
    _compare_with_reference(d, Vehicle.from_dict(d))


def test_a_reader_that_drops_the_lever_ratio_fools_the_cross_check_not_the_reference(
        monkeypatch):
    real = reader._Parser.number

    def drop_lever(self, data, path, table, key, **kw):
        if key == "lever_ratio":
            return 1.0
        return real(self, data, path, table, key, **kw)

    monkeypatch.setattr(reader._Parser, "number", drop_lever)
    v = _vehicle(UNSPRUNG)
    assert v.axles[0].lever_ratio == 1.0
    assert crosscheck(v).agree                  # both sides read the same wrong description
    with pytest.raises(AssertionError):
        _compare_with_reference(UNSPRUNG, v)


def test_a_reader_that_swaps_left_and_right_fools_the_cross_check_not_the_reference(
        monkeypatch):
    real = reader._Parser.number

    def mirror(self, data, path, table, key, **kw):
        v = real(self, data, path, table, key, **kw)
        return -v if key == "y" and v is not None else v       # seats moved to the other side

    monkeypatch.setattr(reader._Parser, "number", mirror)
    v = _vehicle(UNSPRUNG)
    assert crosscheck(v).agree
    with pytest.raises(AssertionError):
        _compare_with_reference(UNSPRUNG, v)


def _symbols_give_the_numbers(v: Vehicle) -> bool:
    """The energy side's symbolic matrices, at the symbols' values, are its numeric ones."""
    from ridecomfort.derive.energy import derive_system

    sym, num = derive_system(v, symbolic=True).numeric(), derive_system(v)
    return all(np.allclose(getattr(sym, k), getattr(num, k), rtol=1e-12,
                           atol=1e-12 * max(np.abs(getattr(num, k)).max(), 1.0))
               for k in COMPARED)


def test_a_renaming_slip_fools_the_symbolic_cross_check_not_the_numbers(monkeypatch):
    """Two numbers under one name (axle 2's spring called cr1) pass the symbolic cross-check,
    which only sees names; evaluated at the symbols' values the matrices are wrong."""
    import ridecomfort.model.symbols as symbols

    for name in example_names():
        assert _symbols_give_the_numbers(load_example(name)), name
    real = symbols.symbolic_vehicle

    def slip(vehicle):
        from dataclasses import replace

        sv, values = real(vehicle)
        a2 = replace(sv.axles[1], spring=sv.axles[0].spring)         # named cr1 too
        values[sv.axles[0].spring] = vehicle.axles[1].spring
        return replace(sv, axles=(sv.axles[0], a2, *sv.axles[2:])), values

    monkeypatch.setattr(symbols, "symbolic_vehicle", slip)
    import ridecomfort.derive.energy as energy
    import ridecomfort.derive.parameters as parameters_module

    monkeypatch.setattr(energy, "symbolic_vehicle", slip)
    monkeypatch.setattr(parameters_module, "symbolic_vehicle", slip)
    v = _vehicle(UNSPRUNG)
    assert crosscheck(v, symbolic=True).agree
    assert not _symbols_give_the_numbers(v)
