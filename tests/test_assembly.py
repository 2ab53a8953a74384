"""The formal block assembly against the paper and hand-derived references."""

from __future__ import annotations

import copy
import math

import numpy as np
import pytest
import sympy as sp
from hypothesis import given, settings
from numpy.testing import assert_allclose
from strategies import vehicles

from ridecomfort import Vehicle
from ridecomfort.derive.assembly import _layout, _topology, assemble
from ridecomfort.derive.energy import derive_system
from ridecomfort.examples import example_names, load_example

S = sp.Symbol


def syms(names: str):
    return sp.symbols(names)


def exact_equal(a, b) -> bool:
    """Exact symbolic equality: the difference expands to zero."""
    if not hasattr(a, "shape") and not hasattr(b, "shape"):
        return sp.expand(a - b) == 0
    a, b = sp.Matrix(a), sp.Matrix(b)
    return a.shape == b.shape and (a - b).expand() == sp.zeros(*a.shape)


def axle(x, *, b=0.75, spring=3e4, tire=2e5, mu=40.0, **kw):
    d = {"x": x, "half_track": b, "spring": spring, "tire": tire, "unsprung_mass": mu}
    d.update(kw)
    return d


def seat(x, y, spring=4e4, damper=500.0, mass=80.0):
    return {"kind": "one_point", "mass": mass, "x": x, "y": y, "spring": spring, "damper": damper}


BODY = {"mass": 1200.0, "roll_inertia": 400.0, "pitch_inertia": 1800.0}


def four_wheel(added=(), unsprung=False):
    return Vehicle.from_dict({"unsprung": unsprung, "body": BODY,
                              "axle": [axle(1.2, damper=2e3), axle(-1.5, b=0.7, damper=1.5e3)],
                              "added_mass": list(added)})


def eight_wheel(added=(), unsprung=True):
    """The paper's Fig. 4 vehicle, axles listed 1, 3, 2, 4 with the paper's numbers."""
    axles = [axle(3.0, number=1), axle(1.5, b=0.8, number=3), axle(-2.0, b=0.9, number=2),
             axle(-3.4, b=0.9, number=4)]
    return Vehicle.from_dict({"unsprung": unsprung, "body": BODY, "axle": axles,
                              "added_mass": list(added)})


# -- the paper's printed results ------------------------------------------------

def test_paper_eq5_exactly():
    c1, c2, a1, a2, b1, b2 = syms("c1 c2 a1 a2 b1 b2")
    eq5 = sp.Matrix([
        [2 * (c1 + c2), 0, 2 * (c1 * a1 - c2 * a2)],
        [0, 2 * (c1 * b1**2 + c2 * b2**2), 0],
        [2 * (c1 * a1 - c2 * a2), 0, 2 * (c1 * a1**2 + c2 * a2**2)],
    ])
    system = assemble(four_wheel(), symbolic=True)
    assert system.C.shape == (3, 3)
    assert exact_equal(system.C, eq5)


def test_paper_eq6_blocks_exactly():
    cc1, cc2, eX1, eX2, eY1, eY2 = syms("cc1 cc2 eX1 eX2 eY1 eY2")
    system = assemble(four_wheel([seat(0.3, 0.35), seat(-0.6, -0.35)]), symbolic=True)
    c11 = sp.Matrix([[cc1, 0], [0, cc2]])
    c12 = sp.Matrix([[-cc1, cc1 * eY1, -cc1 * eX1], [-cc2, cc2 * eY2, -cc2 * eX2]])
    c21 = sp.Matrix([[-cc1, -cc2], [cc1 * eY1, cc2 * eY2], [-cc1 * eX1, -cc2 * eX2]])
    assert exact_equal(system.block("c11"), c11)
    assert exact_equal(system.block("c12"), c12)
    assert exact_equal(system.block("c21"), c21)
    assert exact_equal(system.block("c21"), system.block("c12").T)


def test_paper_c22_first_column_and_the_misprinted_member():
    c1, c2, a1, a2, cc1, cc2, eX1, eX2, eY1, eY2, b1, b2 = syms(
        "c1 c2 a1 a2 cc1 cc2 eX1 eX2 eY1 eY2 b1 b2")
    c22 = assemble(four_wheel([seat(0.3, 0.35), seat(-0.6, -0.35)]), symbolic=True).block("c22")
    first = sp.Matrix([2 * (c1 + c2) + cc1 + cc2,
                       -(cc1 * eY1 + cc2 * eY2),
                       2 * (c1 * a1 - c2 * a2) + cc1 * eX1 + cc2 * eX2])
    assert exact_equal(c22[:, 0], first)
    # The paper prints the roll-roll member as "cc1 eY1 + cc2 eY2 + ...": the
    # added masses enter with the square of their lateral offset.
    assert exact_equal(c22[1, 1], 2 * (c1 * b1**2 + c2 * b2**2) + cc1 * eY1**2 + cc2 * eY2**2)


def test_paper_eq7_eq8_eq9_for_eight_wheels():
    c1, c2, c3, c4 = syms("c1 c2 c3 c4")
    a1, a2, a3, a4 = syms("a1 a2 a3 a4")
    b1, b3 = syms("b1 b3")
    cg1, cg2, cg3, cg4 = syms("cg1 cg2 cg3 cg4")
    cc1, cc2, eX1, eX2, eY1, eY2 = syms("cc1 cc2 eX1 eX2 eY1 eY2")
    system = assemble(eight_wheel([seat(2.0, 0.5), seat(-1.0, -0.4)]), symbolic=True)
    assert (system.n, system.p, system.m) == (2, 3, 8)
    assert system.C.shape == (13, 13)
    eq7 = sp.Matrix([2 * (c1 + c2 + c3 + c4) + cc1 + cc2,
                     -(cc1 * eY1 + cc2 * eY2),
                     2 * (c1 * a1 + c3 * a3 - c2 * a2 - c4 * a4) + cc1 * eX1 + cc2 * eX2])
    assert exact_equal(system.block("c22")[:, 0], eq7)
    c33 = system.block("c33")
    eq8 = [c1 + cg1, c1 + cg1, c3 + cg3, c3 + cg3, c2 + cg2, c2 + cg2, c4 + cg4, c4 + cg4]
    assert exact_equal(c33, sp.diag(*eq8))
    c32 = system.block("c32")
    assert exact_equal(c32[:, 0], sp.Matrix([-c1, -c1, -c3, -c3, -c2, -c2, -c4, -c4]))
    assert exact_equal(c32[:4, 1], sp.Matrix([c1 * b1, -c1 * b1, c3 * b3, -c3 * b3]))
    assert exact_equal(system.block("c23"), c32.T)
    assert exact_equal(system.block("c23")[0, :5], sp.Matrix([[-c1, -c1, -c3, -c3, -c2]]))


def test_truck_example_wheel_rows_follow_the_papers_axle_order():
    system = assemble(load_example("truck-8-wheel"), symbolic=True)
    c = syms("c1 c3 c2 c4")
    cg = syms("cg1 cg3 cg2 cg4")
    diag = [ci + gi for ci, gi in zip(c, cg, strict=True) for _ in range(2)]
    assert exact_equal(system.block("c33"), sp.diag(*diag))


def test_c11_c12_unchanged_when_axles_and_unsprung_masses_are_added():
    masses = [seat(0.3, 0.35), seat(-0.6, -0.35)]
    small = assemble(four_wheel(masses), symbolic=True)
    big = assemble(eight_wheel(masses), symbolic=True)
    for name in ("c11", "c12", "c21", "m11", "b11", "b12"):
        assert exact_equal(small.block(name), big.block(name)), name


@pytest.mark.parametrize("name", example_names())
def test_block_claims_on_every_example(name):
    v = load_example(name)
    s = assemble(v, symbolic=True)
    size = v.n + v.p + v.m
    for mat in (s.M, s.B, s.C):
        assert mat.shape == (size, size)
    assert s.block("c11").shape == (v.n, v.n)
    assert s.block("c12").shape == (v.n, v.p)
    assert s.block("c22").shape == (v.p, v.p)
    assert s.block("c32").shape == (v.m, v.p)
    assert s.block("c33").shape == (v.m, v.m)
    assert exact_equal(s.block("c21"), s.block("c12").T)
    assert exact_equal(s.block("c23"), s.block("c32").T)
    # the paper's claims, with the conditions the elements beyond the paper set
    coupled_wheels = any(a.solid or a.anti_roll for a in v.axles)
    carried = [i for i, c in enumerate(v.carriers) if c is not None]
    for letter in "cbm":
        assert all(e == 0 for e in s.block(f"{letter}13"))
        assert all(e == 0 for e in s.block(f"{letter}31"))
        c33 = s.block(f"{letter}33")
        diagonal = all(c33[i, j] == 0 for i in range(v.m) for j in range(v.m) if i != j)
        # [c33] is diagonal without anti-roll bars and solid axles (M's always is)
        assert diagonal or (letter != "m" and coupled_wheels)
    if not coupled_wheels:
        assert all(s.C[i, j] == 0 for i in range(v.n + v.p, size) for j in range(v.n + v.p, size)
                   if i != j)
    # a carried mass is coupled to its carrier, not to the body: its [c12] row is zero
    rows = [i for i, name in enumerate(v.dof) if name.split(".")[0] in
            {f"a{k + 1}" for k in carried}]
    for r in rows:
        assert all(e == 0 for e in s.C[r, v.n:v.n + v.p])
    # M is block-diagonal and diagonal
    assert all(s.M[i, j] == 0 for i in range(size) for j in range(size) if i != j)


# -- hand-derived references ----------------------------------------------------

def test_plane_bounce_pitch_two_dof():
    m, iy, a, b = 1200.0, 1800.0, 1.1, 1.6
    c1, c2, t1, t2 = 3.0e4, 2.5e4, 2.0e5, 1.8e5
    v = Vehicle.from_dict({"model": "plane", "unsprung": False,
                           "body": {"mass": m, "pitch_inertia": iy},
                           "axle": [{"x": a, "spring": c1, "tire": t1, "damper": 900.0},
                                    {"x": -b, "spring": c2, "tire": t2, "damper": 700.0}]})
    s = assemble(v)
    k1, k2 = c1 * t1 / (c1 + t1), c2 * t2 / (c2 + t2)  # paper eq. (1)
    assert s.dof == ("body.z", "body.pitch")
    assert_allclose(s.M, [[m, 0], [0, iy]], rtol=1e-15)
    assert_allclose(s.C, [[k1 + k2, k1 * a - k2 * b], [k1 * a - k2 * b, k1 * a**2 + k2 * b**2]],
                    rtol=1e-14)
    assert_allclose(s.B, [[1600.0, 900 * a - 700 * b], [900 * a - 700 * b,
                                                        900 * a**2 + 700 * b**2]], rtol=1e-14)
    assert_allclose(s.Kh, [[k1, k2], [k1 * a, -k2 * b]], rtol=1e-14)
    assert_allclose(s.Bh, [[900.0, 700.0], [900 * a, -700 * b]], rtol=1e-14)


def test_plane_half_car_four_dof_with_levers():
    m, iy, a, b = 1000.0, 1500.0, 1.2, 1.4
    v = Vehicle.from_dict({
        "model": "plane", "unsprung": True, "body": {"mass": m, "pitch_inertia": iy},
        "axle": [
            {"x": a, "spring": 4e4, "lever_ratio": 0.8, "damper": 3000.0,
             "damper_lever_ratio": 0.9, "tire": 3e5, "tire_damping": 50.0,
             "unsprung_mass": 70.0},
            {"x": -b, "spring": 3e4, "damper": 2000.0, "tire": 2.8e5, "unsprung_mass": 60.0},
        ]})
    s = assemble(v)
    k1, k2 = 4e4 * 0.64, 3e4
    d1, d2 = 3000.0 * 0.81, 2000.0
    t1, t2 = 3e5, 2.8e5
    assert s.dof == ("body.z", "body.pitch", "w1.z", "w2.z")
    assert s.inputs == ("h1", "h2")
    assert_allclose(s.M, np.diag([m, iy, 70.0, 60.0]), rtol=1e-15)
    C = [[k1 + k2, k1 * a - k2 * b, -k1, -k2],
         [k1 * a - k2 * b, k1 * a**2 + k2 * b**2, -k1 * a, k2 * b],
         [-k1, -k1 * a, k1 + t1, 0],
         [-k2, k2 * b, 0, k2 + t2]]
    B = [[d1 + d2, d1 * a - d2 * b, -d1, -d2],
         [d1 * a - d2 * b, d1 * a**2 + d2 * b**2, -d1 * a, d2 * b],
         [-d1, -d1 * a, d1 + 50.0, 0],
         [-d2, d2 * b, 0, d2]]
    assert_allclose(s.C, C, rtol=1e-14, atol=1e-14 * np.max(np.abs(C)))
    assert_allclose(s.B, B, rtol=1e-14, atol=1e-14 * np.max(np.abs(B)))
    assert_allclose(s.Kh, [[0, 0], [0, 0], [t1, 0], [0, t2]], rtol=1e-15)
    assert_allclose(s.Bh, [[0, 0], [0, 0], [50.0, 0], [0, 0]], rtol=1e-15)


def test_rigid_tire_in_the_reduced_model_is_the_wheel_rate():
    v = Vehicle.from_dict({"unsprung": False, "body": BODY,
                           "axle": [{"x": 1.0, "half_track": 0.7, "spring": 2e4,
                                     "lever_ratio": 0.5},
                                    {"x": -1.0, "half_track": 0.7, "spring": 2e4,
                                     "tire": math.inf}]})
    s = assemble(v)
    assert_allclose(s.C[0, 0], 2 * (2e4 * 0.25) + 2 * 2e4, rtol=1e-15)


def test_multi_point_mass_four_mounts_by_hand():
    """A power unit on four mounts over the body CG, plane of symmetry y = 0."""
    cc, dx, dy = 1e5, 0.4, 0.3
    mounts = [{"dx": sx * dx, "dy": sy * dy, "spring": cc} for sx in (1, -1) for sy in (1, -1)]
    v = Vehicle.from_dict({"unsprung": False, "body": BODY,
                           "axle": [axle(1.2), axle(-1.5)],
                           "added_mass": [{"kind": "multi_point", "mass": 200.0,
                                           "roll_inertia": 10.0, "pitch_inertia": 15.0,
                                           "x": 0.0, "y": 0.0, "mount": mounts}]})
    s = assemble(v)
    # symmetric layout at the body CG: each DOF of the unit couples only to the same body DOF
    k = np.diag([4 * cc, 4 * cc * dy**2, 4 * cc * dx**2])
    assert_allclose(s.block("c11"), k, rtol=1e-14, atol=1e-9)
    assert_allclose(s.block("c12"), -k, rtol=1e-14, atol=1e-9)
    assert_allclose(s.M[:3, :3], np.diag([200.0, 10.0, 15.0]), rtol=1e-15)


# -- properties of every valid vehicle ----------------------------------------------

def rigid_motion(v: Vehicle, z0: float, roll0: float, pitch0: float):
    """q for the whole vehicle moving as one rigid body, and the road under it."""
    def w(x, y):
        return z0 - y * roll0 + x * pitch0

    def where(i):     # a carried mass's position is from its carrier's CG
        am, c = v.added_masses[i], v.carriers[i]
        x0, y0 = (0.0, 0.0) if c is None else where(c)
        return x0 + am.x, y0 + (am.y if v.spatial else 0.0)

    q = []
    for i, am in enumerate(v.added_masses):
        x, y = where(i)
        if am.kind == "one_point":
            q.append(w(x, y))
        else:
            q += [w(x, y), roll0, pitch0] if v.spatial else [w(x, y), pitch0]
    q += [z0, roll0, pitch0] if v.spatial else [z0, pitch0]
    h = [w(wh.x, wh.y) for wh in v.wheels]
    if v.unsprung:
        for j, a in enumerate(v.axles):
            q += [w(a.x, 0.0), roll0] if a.solid else [w(wh.x, wh.y) for wh in v.wheels
                                                         if wh.axle == j]
    return np.array(q), np.array(h)


@settings(max_examples=60)
@given(vehicles())
def test_rigid_ground_motion_is_a_static_solution(v):
    """Lifting and tilting the road plane moves the vehicle rigidly: C q = Kh h.

    A uniform road lift moves every coordinate with it, with no spring
    deflected; this ties C to Kh through physics, not through the pattern.
    """
    s = assemble(v)
    q, h = rigid_motion(v, 0.013, 0.021, -0.017)
    lhs, rhs = s.C @ q, s.Kh @ h
    scale = np.max(np.abs(s.C)) * np.max(np.abs(q))
    assert_allclose(lhs, rhs, rtol=0, atol=1e-12 * scale)
    # and the same for the damper rates
    assert_allclose(s.B @ q, s.Bh @ h, rtol=0, atol=1e-12 * np.max(np.abs(s.B)) * np.max(abs(q)))


@settings(max_examples=60)
@given(vehicles())
def test_mass_and_stiffness_symmetric_positive_definite(v):
    s = assemble(v)
    for mat in (s.M, s.B, s.C):
        assert_allclose(mat, mat.T, rtol=0, atol=0)
    np.linalg.cholesky(s.M)
    np.linalg.cholesky(s.C)
    assert np.all(np.linalg.eigvalsh(s.B) > -1e-9 * max(1.0, np.max(np.abs(s.B))))
    assert s.M.shape == (v.n + v.p + v.m,) * 2
    assert s.dof == v.dof and s.inputs == v.inputs


@settings(max_examples=15)
@given(vehicles(max_axles=3, max_added=2))
def test_symbolic_equals_numeric_after_substitution(v):
    num = assemble(v)
    sym = assemble(v, symbolic=True).numeric()
    for name in ("M", "B", "C", "Kh", "Bh"):
        a, b = getattr(num, name), getattr(sym, name)
        assert_allclose(b, a, rtol=1e-12, atol=1e-12 * max(1.0, np.max(np.abs(a))))


def test_total_vertical_mass_and_stiffness():
    """Every mass appears once on the diagonal; the wheels' vertical rates add up."""
    v = load_example("truck-8-wheel")
    s = assemble(v)
    z = [i for i, d in enumerate(s.dof) if d.endswith(".z")]
    total = v.body.mass + sum(a.mass for a in v.added_masses) + sum(
        a.unsprung_mass for a in v.axles for _ in range(2))
    assert_allclose(np.trace(s.M[np.ix_(z, z)]), total, rtol=1e-15)
    # the road forces of a unit lift are the tire rates
    assert_allclose(s.Kh.sum(), 2 * sum(a.tire for a in v.axles), rtol=1e-15)


# -- one layout per topology -------------------------------------------------------

def mixed(model: str = "spatial", unsprung: bool = True) -> dict:
    """Every kind of element: 3 axles, a seat, a power unit on 4 mounts, a second seat."""
    spatial = model == "spatial"

    def side(d: dict, **spatial_only) -> dict:
        return {**d, **spatial_only} if spatial else d

    def wheel_axle(x: float, b: float, spring: float) -> dict:
        d = side({"x": x, "spring": spring, "damper": 1.5e3, "tire": 2.2e5}, half_track=b)
        if unsprung:
            d.update(unsprung_mass=45.0, tire_damping=80.0)
        return d

    corners = ((0.4, 0.3), (-0.4, -0.3), (0.4, -0.3), (-0.4, 0.3))
    mounts = [side({"dx": dx, "spring": 1e5 + 1e4 * k, "damper": 300.0 + 50 * k}, dy=dy)
              for k, (dx, dy) in enumerate(corners)]
    unit = side({"kind": "multi_point", "mass": 250.0, "pitch_inertia": 20.0, "x": 1.1,
                 "mount": mounts}, roll_inertia=12.0, y=0.1)
    body = side({"mass": 1500.0, "pitch_inertia": 2200.0}, roll_inertia=500.0)
    return {"model": model, "unsprung": unsprung, "body": body,
            "axle": [wheel_axle(1.3, 0.75, 3e4), wheel_axle(-0.9, 0.8, 2.5e4),
                     wheel_axle(-1.8, 0.8, 2.8e4)],
            "added_mass": [seat(0.3, 0.35), unit, seat(-0.6, -0.4, spring=5e4)]}


def strip_plane(d: dict) -> dict:
    """`seat` always sets y; the plane model has none."""
    if d["model"] == "plane":
        for am in d["added_mass"]:
            am.pop("y", None)
    return d


def build(d: dict) -> Vehicle:
    return Vehicle.from_dict(strip_plane(copy.deepcopy(d)))


def assert_matches_energy_derivation(s, v: Vehicle, what: str = "") -> None:
    """The formal matrices against the Lagrange derivation (an independent reference)."""
    ref = derive_system(v)
    assert s.dof == ref.dof == v.dof and s.inputs == ref.inputs == v.inputs, what
    assert (s.n, s.p, s.m) == (v.n, v.p, v.m), what
    for name in ("M", "B", "C", "Kh", "Bh"):
        a, r = getattr(s, name), getattr(ref, name)
        assert_allclose(a, r, rtol=1e-12, atol=1e-12 * np.max(np.abs(r)),
                        err_msg=f"{what}: {name}")


#: Fields of `mixed` that are numbers, not topology: geometry first.
NUMBERS = [("axle", 0, "x"), ("axle", 1, "half_track"), ("added_mass", 0, "x"),
           ("added_mass", 0, "y"), ("added_mass", 1, "x"), ("added_mass", 1, "y"),
           ("added_mass", 1, "mount", 2, "dx"), ("added_mass", 1, "mount", 2, "dy"),
           ("added_mass", 2, "y"), ("axle", 2, "spring"), ("axle", 1, "tire"),
           ("added_mass", 1, "mount", 0, "damper"), ("added_mass", 0, "spring"),
           ("added_mass", 1, "pitch_inertia"), ("axle", 0, "unsprung_mass"),
           ("body", "mass")]


@pytest.mark.parametrize("model", ["spatial", "plane"])
@pytest.mark.parametrize("unsprung", [True, False])
def test_vehicles_of_one_topology_share_the_layout_not_the_numbers(model, unsprung):
    base_dict = mixed(model, unsprung)
    base = build(base_dict)
    first = assemble(base)  # builds the topology's layout, if no test did before
    for path in NUMBERS:
        d = strip_plane(copy.deepcopy(base_dict))
        *where, key = path
        table = d
        for step in where:
            table = table[step]
        if key not in table:  # plane: no y, dy, half_track; reduced: no unsprung mass
            continue
        table[key] = table[key] * 1.1 + 0.05
        v = Vehicle.from_dict(d)
        assert _topology(v) == _topology(base)
        assert _layout(v) is _layout(base)
        s = assemble(v)
        assert_matches_energy_derivation(s, v, f"{path}")
        assert any(not np.array_equal(getattr(s, k), getattr(first, k))
                   for k in ("M", "B", "C", "Kh", "Bh")), path


def test_vehicles_of_different_topology_never_share_a_layout():
    base = mixed()
    unit = base["added_mass"][1]
    three_seats = copy.deepcopy(base)   # n = 3 as for one multi-point mass, other kinds
    three_seats["added_mass"] = [base["added_mass"][0]] * 3
    one_unit = copy.deepcopy(base)
    one_unit["added_mass"] = [unit]
    more_mounts = copy.deepcopy(base)
    more_mounts["added_mass"][1]["mount"].append({"dx": 0.0, "dy": 0.1, "spring": 9e4})
    four_three = copy.deepcopy(base)    # 3 + 4 mounts against 4 + 3: same n, same count
    four_three["added_mass"] = [unit, {**unit, "mount": unit["mount"][:3]}]
    three_four = copy.deepcopy(base)
    three_four["added_mass"] = [{**unit, "mount": unit["mount"][:3]}, unit]
    more_axles = copy.deepcopy(base)
    more_axles["axle"].append({**base["axle"][2], "x": -2.6})
    reordered = copy.deepcopy(base)     # unit, seat, seat
    reordered["added_mass"][:2] = reordered["added_mass"][1::-1]
    no_added = copy.deepcopy(base)
    del no_added["added_mass"]
    variants = {"base": base, "plane": mixed("plane"), "reduced": mixed(unsprung=False),
                "plane reduced": mixed("plane", False), "three seats": three_seats,
                "one unit": one_unit, "more mounts": more_mounts, "4+3 mounts": four_three,
                "3+4 mounts": three_four, "more axles": more_axles, "reordered": reordered,
                "no added mass": no_added}
    vehicles = {name: build(d) for name, d in variants.items()}
    topologies = {_topology(v) for v in vehicles.values()}
    assert len(topologies) == len(vehicles)
    layouts = [_layout(v) for v in vehicles.values()]
    assert len({id(layout) for layout in layouts}) == len(vehicles)
    for name, v in vehicles.items():
        assert_matches_energy_derivation(assemble(v), v, name)


def test_names_symbols_and_returned_arrays_are_each_vehicles_own():
    d = mixed()
    renamed = copy.deepcopy(d)
    renamed["name"] = "another vehicle"
    renamed["added_mass"][0]["name"] = "driver"
    for a, number in zip(renamed["axle"], (3, 1, 2), strict=True):
        a["number"] = number
    v, w = build(d), build(renamed)
    assert _topology(v) == _topology(w)
    assemble(v)
    s = assemble(w)
    assert s.dof == w.dof and s.inputs == w.inputs
    c33 = assemble(w, symbolic=True).block("c33")
    assert exact_equal(c33[0, 0], S("c3") + S("cg3"))
    assert exact_equal(c33[2, 2], S("c1") + S("cg1"))
    # a kept vehicle hands out copies: changing one system leaves the next alone
    for name in ("M", "B", "C", "Kh", "Bh"):
        getattr(s, name)[...] = -1.0
    assert_matches_energy_derivation(assemble(w), w, "after changing a returned system")
