"""Elements beyond the paper: anti-roll bars, solid axles, masses on masses (issue 14).

Each is a block rule of the formal side and energy terms of the energy side;
the cross-check (numeric, symbolic, exact kinematics) and the reference model
read from the file (tests/reference_model.py) cover them, hand-derived members
pin the rules down, and planted errors in the new rules are named.
"""

from __future__ import annotations

import copy
import math
from dataclasses import replace

import numpy as np
import pytest
import sympy as sp
from hypothesis import given, settings
from numpy.testing import assert_allclose
from reference_model import reference
from strategies import vehicle_dicts

import ridecomfort.derive.assembly as assembly
import ridecomfort.derive.parameters as params
from ridecomfort import Vehicle, VehicleSpecError
from ridecomfort.derive.crosscheck import COMPARED, crosscheck
from ridecomfort.derive.family import random_vehicle_dict
from ridecomfort.dynamics.static import static_state
from ridecomfort.examples import load_example

NEW = ("car-anti-roll", "bus-solid-axle", "truck-cab")


def _car(**changes) -> dict:
    d = load_example("car").to_dict()
    for path, value in changes.items():
        where = d
        keys = path.split(".")
        for k in keys[:-1]:
            where = where[int(k)] if isinstance(where, list) else where[k]
        where[keys[-1]] = value
    return d


def _solid(d: dict, j: int = 1) -> dict:
    a = d["axle"][j]
    a.pop("unsprung_mass", None)
    a.update(kind="solid", axle_mass=90.0, axle_roll_inertia=25.0, spring_half_track=0.5)
    return d


CAB = [
    {"name": "cab", "kind": "multi_point", "mass": 300.0, "roll_inertia": 80.0,
     "pitch_inertia": 120.0, "x": 1.0, "y": 0.0,
     "mount": [{"dx": 0.4, "dy": 0.5, "spring": 1e5, "damper": 800.0},
               {"dx": 0.4, "dy": -0.5, "spring": 1e5},
               {"dx": -0.4, "dy": 0.5, "spring": 1.2e5, "damper": 600.0},
               {"dx": -0.4, "dy": -0.5, "spring": 1.2e5}]},
    {"name": "seat", "kind": "one_point", "mass": 90.0, "x": 0.2, "y": 0.3, "spring": 5e4,
     "damper": 1e3, "on": "cab"},
    {"name": "cushion", "kind": "one_point", "mass": 10.0, "x": 0.0, "y": 0.0,
     "spring": 2e4, "on": "seat"},
]


def _with_cab(d: dict) -> dict:
    d["added_mass"] = d.get("added_mass", []) + copy.deepcopy(CAB)
    return d


VARIANTS = {
    "bars": lambda: _car(**{"axle.0.anti_roll": 2e4, "axle.1.anti_roll": 8e3,
                            "axle.1.anti_roll_lever_ratio": 0.7}),
    "bars-reduced": lambda: {**Vehicle.from_dict(_car()).to_dict(), "unsprung": False,
                             "axle": [{k: v for k, v in a.items()
                                       if k not in ("unsprung_mass", "tire_damping")}
                                      | {"anti_roll": 1.5e4, "tire": t}
                                      for a, t in zip(_car()["axle"], (2e5, math.inf),
                                                      strict=True)]},
    "solid": lambda: _solid(_car()),
    "solid-bar": lambda: _solid(_car(**{"axle.1.anti_roll": 5e3})),
    "cab": lambda: _with_cab(_car()),
    "all": lambda: _with_cab(_solid(_car(**{"axle.0.anti_roll": 2e4, "axle.1.anti_roll": 5e3}))),
}


# -- the cross-check, and the reference read from the file ------------------------------

@pytest.mark.parametrize("name", NEW)
def test_the_new_examples_agree_every_way(name):
    v = load_example(name)
    for symbolic in (False, True):
        r = crosscheck(v, symbolic=symbolic)
        assert r.agree and r.total > 0, (symbolic, [str(m) for m in r.mismatches[:3]])
    assert crosscheck(v, kinematics="exact").agree


@pytest.mark.parametrize("variant", sorted(VARIANTS))
def test_variants_agree_and_equal_the_reference(variant):
    d = VARIANTS[variant]()
    v = Vehicle.from_dict(d)
    assert crosscheck(v).agree and crosscheck(v, symbolic=True).agree
    ref, s = reference(d), assembly.assemble(v)
    assert s.dof == ref["dof"]
    for k in COMPARED:
        want = ref[k]
        assert_allclose(s.matrix(k), want.reshape(s.matrix(k).shape), rtol=1e-10,
                        atol=1e-10 * max(np.abs(want).max(), 1.0), err_msg=k)


@given(vehicle_dicts(max_added=3))
@settings(max_examples=30)
def test_random_vehicles_with_every_element_agree(d):
    v = Vehicle.from_dict(d)
    assert crosscheck(v).agree


def test_the_families_draw_every_element():
    vs = [Vehicle.from_dict(random_vehicle_dict(np.random.default_rng(s))) for s in range(60)]
    assert any(a.anti_roll for v in vs for a in v.axles)
    assert any(a.solid for v in vs for a in v.axles)
    assert any(c is not None for v in vs for c in v.carriers)
    assert all(crosscheck(v).agree for v in vs)


# -- the rules, by hand ---------------------------------------------------------------------

def test_a_bar_adds_its_rate_to_roll_and_couples_left_and_right():
    """Pi = 1/2 ks (roll + (zL - zR)/(2b))²: ks to roll-roll, +-ks/(2b) to [c23], and a
    [c33] no longer diagonal: -ks/(4b²) between the two wheels."""
    plain = Vehicle.from_dict(_car())
    barred = Vehicle.from_dict(_car(**{"axle.0.anti_roll": 2e4,
                                       "axle.0.anti_roll_lever_ratio": 0.8}))
    ks, b = 2e4 * 0.8**2, plain.axles[0].half_track
    dC = assembly.assemble(barred).C - assembly.assemble(plain).C
    i = {n: k for k, n in enumerate(plain.dof)}
    expect = np.zeros_like(dC)
    r, L, R = i["body.roll"], i["w1L.z"], i["w1R.z"]
    for a, va in ((r, 1.0), (L, 1 / (2 * b)), (R, -1 / (2 * b))):
        for c, vc in ((r, 1.0), (L, 1 / (2 * b)), (R, -1 / (2 * b))):
            expect[a, c] = ks * va * vc
    assert_allclose(dC, expect, rtol=1e-12, atol=1e-9)
    # the bar raises the roll frequency (the car rolls at 1.6 Hz on its springs alone)
    from ridecomfort import modes

    def roll_hz(v):
        m = modes(assembly.assemble(v))
        return next(f for f, d in zip(m.undamped_hz, m.undamped_dominant, strict=True)
                    if d == "body.roll")

    assert roll_hz(plain) == pytest.approx(1.62, abs=0.01)
    assert roll_hz(barred) > roll_hz(plain) + 0.1


def test_the_plane_model_ignores_a_bar():
    d = load_example("half-car").to_dict()
    d["axle"][0]["anti_roll"] = 3e4
    v = Vehicle.from_dict(d)
    assert v.axles[0].anti_roll == 0.0
    assert np.array_equal(assembly.assemble(v).C, assembly.assemble(load_example("half-car")).C)


def test_a_solid_axle_is_a_beam_in_the_wheel_block():
    v = Vehicle.from_dict(_solid(_car()))
    assert v.dof[-2:] == ("axle2.z", "axle2.roll") and v.m == 4
    assert v.inputs == ("h1L", "h1R", "h2L", "h2R")
    s = assembly.assemble(v, symbolic=True)
    c, cg, s2, b2, mb, Ib = sp.symbols("c2 cg2 s2 b2 mb2 Ib2")
    z, roll = s.dof.index("axle2.z"), s.dof.index("axle2.roll")
    # springs at +-s, tires at +-b: 2(c + cg) in bounce, 2(c s² + cg b²) in roll, no coupling
    assert sp.expand(s.C[z, z] - 2 * (c + cg)) == 0
    assert sp.expand(s.C[roll, roll] - 2 * (c * s2**2 + cg * b2**2)) == 0
    assert s.C[z, roll] == 0
    assert s.M[z, z] == mb and s.M[roll, roll] == Ib
    g = sp.Symbol("g")
    assert s.F[z] == -g * mb and s.F[roll] == 0
    # the beam's roll rides on the body's roll through the springs at +-s
    assert sp.expand(s.C[roll, s.dof.index("body.roll")] + 2 * c * s2**2) == 0


def test_a_seat_on_a_cab_couples_to_the_cab_not_the_body():
    v = Vehicle.from_dict(_with_cab(_car()))
    s = assembly.assemble(v, symbolic=True)
    seat = v.dof.index("a3.z")                       # the cab is a2 (after the driver seat)
    body = [v.dof.index(n) for n in ("body.z", "body.roll", "body.pitch")]
    cab = [v.dof.index(n) for n in ("a2.z", "a2.roll", "a2.pitch")]
    cc, eX, eY = sp.symbols("cc3 eX3 eY3")
    assert all(s.C[seat, k] == 0 for k in body)       # [c12] loses the carried mass's row
    assert [sp.expand(s.C[seat, k]) for k in cab] == [-cc, cc * eY, -cc * eX]
    assert s.C[seat, v.dof.index("a4.z")] != 0        # the cushion on the seat


# -- validation ---------------------------------------------------------------------------

def _problems(d: dict) -> list[str]:
    with pytest.raises(VehicleSpecError) as info:
        Vehicle.from_dict(d)
    return list(info.value.problems)


@pytest.mark.parametrize(("change", "message"), [
    (lambda d: d.update(model="plane") or _solid(d), "axle[2].kind: 'solid' needs model"),
    (lambda d: _solid(d).update(unsprung=False), "axle[2].kind: 'solid' needs"),
    (lambda d: _solid(d)["axle"][1].update(unsprung_mass=40.0),
     "axle[2].unsprung_mass: not used by a solid axle"),
    (lambda d: d["axle"][0].update(axle_mass=80.0), "axle[1].axle_mass: only for a solid"),
    (lambda d: _solid(d)["axle"][1].pop("axle_mass"), "axle[2].axle_mass: required for a"),
    (lambda d: d["axle"][0].update(kind="beam"), "axle[1].kind: must be one of"),
    (lambda d: d["axle"][0].update(anti_roll=-1.0), "axle[1].anti_roll: must be >= 0"),
    (lambda d: d["axle"][0].update(anti_roll=1e12), "axle[1].anti_roll: must be at most"),
    (lambda d: _with_cab(d)["added_mass"][2].update(on="kab"),
     "added_mass[3].on: must name another added mass"),
    (lambda d: _with_cab(d)["added_mass"][1].update(on="cab"),
     "added_mass[2].on: an added mass cannot carry itself"),
    (lambda d: _with_cab(d)["added_mass"][1].update(on="cushion"),
     "added_mass[2].on: the carriers form a cycle"),
    (lambda d: _with_cab(d)["added_mass"][3].update(x=0.1),
     "added_mass[4].x: must be 0 on the one-point mass 'seat'"),
    (lambda d: _with_cab(d)["added_mass"][0].update(name="cab"),
     "added_mass[3].on: the name is not unique"),
    (lambda d: _with_cab(d)["added_mass"][3].update(on=3), "added_mass[4].on: must be the name"),
])
def test_bad_elements_name_their_key(change, message):
    d = _car()
    change(d)
    found = _problems(d)
    assert any(p.startswith(message) for p in found), found


def test_a_multi_point_mass_needs_a_carrier_that_turns():
    d = _with_cab(_car())
    d["added_mass"][1]["on"] = "driver seat"          # the cab on the one-point driver seat
    d["added_mass"][1]["x"] = d["added_mass"][1]["y"] = 0.0
    assert any(p.startswith("added_mass[2].on: a multi-point mass needs a carrier")
               for p in _problems(d))


def test_the_cli_refuses_a_bad_element_with_exit_2(cli, tmp_path):
    d = _solid(_car())
    d["model"] = "plane"
    f = tmp_path / "v.toml"
    f.write_text(Vehicle.from_dict(_car()).to_toml().replace('model = "spatial"',
                                                              'model = "plane"')
                 .replace("[[axle]]\nx = -1.55", '[[axle]]\nkind = "solid"\nx = -1.55'))
    code, out, err = cli("check", str(f))
    assert code == 2 and err.startswith("ridecomfort: error: axle[2].kind: 'solid' needs")
    assert "Traceback" not in err and len(err.strip().splitlines()) == 1


# -- the static state ------------------------------------------------------------------------

@pytest.mark.parametrize("name", NEW)
def test_the_static_state_balances_with_every_element(name):
    st = static_state(load_example(name))
    assert max(st.balance.values()) < 1e-12
    assert all(n > 0 for n in st.wheel_loads.values())


# -- planted errors in the new rules -----------------------------------------------------------

def _entries(vehicle: Vehicle, change: dict) -> set:
    s = assembly.assemble(vehicle, symbolic=True)
    out = set()
    for name in COMPARED:
        mat = s.matrix(name)
        cols = s.dof if name in ("M", "B", "C") else ("F",) if name == "F" else s.inputs
        for i in range(mat.shape[0]):
            for j in range(mat.shape[1]):
                e = sp.S(mat[i, j])
                if sp.expand(e.xreplace(change) - e) != 0:
                    out.add((name, s.dof[i], cols[j]))
    return out


def _named(report) -> set:
    return {(m.matrix, m.row, m.col) for m in report.mismatches}


def test_a_bar_rate_without_its_square_is_named(monkeypatch):
    d = VARIANTS["bars"]()
    ks2, x = sp.symbols("ks2 spoiled")
    expected = _entries(Vehicle.from_dict(d), {ks2: x})
    monkeypatch.setattr(params, "bar_rate", lambda rate, lever: rate * lever)
    for symbolic in (False, True):
        assert _named(crosscheck(Vehicle.from_dict(d), symbolic=symbolic)) == expected
    assert ("C", "w2L.z", "w2R.z") in expected


def test_a_solid_axles_springs_at_the_tires_are_named(monkeypatch):
    """The beam's springs placed at the tires' half track (b) instead of their own (s)."""
    d = VARIANTS["solid"]()
    s2, b2 = sp.symbols("s2 b2")
    expected = _entries(Vehicle.from_dict(d), {s2: b2})
    real = assembly.parameters

    def spoil(v, **kw):
        P = real(v, **kw)
        return replace(P, axles=(P.axles[0], replace(P.axles[1], s=P.axles[1].b)))

    monkeypatch.setattr(assembly, "parameters", spoil)
    for symbolic in (False, True):
        assert _named(crosscheck(Vehicle.from_dict(d), symbolic=symbolic)) == expected
    assert expected and all(m == "C" or m == "B" for m, _, _ in expected)


def test_a_beam_without_its_weight_is_named(monkeypatch):
    d = VARIANTS["solid"]()
    real = assembly._loads

    def spoil(par):
        rows = real(par)
        rows[-2] = 0                                          # axle2.z
        return rows

    monkeypatch.setattr(assembly, "_loads", spoil)
    assert _named(crosscheck(Vehicle.from_dict(d))) == {("F", "axle2.z", "F")}


def test_a_carried_mass_hung_on_the_body_instead_is_named(monkeypatch):
    """The layout told the seat stands on the body, not on the cab: [c11], [c12] named."""
    d = VARIANTS["cab"]()
    real = assembly._topology
    monkeypatch.setattr(assembly, "_LAYOUTS", {})

    def spoil(v):
        spatial, unsprung, axles, added = real(v)
        seat = 2                                              # on the cab: now on the body
        return spatial, unsprung, axles, tuple(
            (k, m, None if i == seat else c) for i, (k, m, c) in enumerate(added))

    monkeypatch.setattr(assembly, "_topology", spoil)
    named = _named(crosscheck(Vehicle.from_dict(d)))
    assert ("C", "a3.z", "a2.z") in named and ("C", "a3.z", "body.z") in named
    assert {m for m, _, _ in named} <= {"B", "C"}
