"""The energy derivation of a vehicle against hand-derived references.

References are written here from the physics (CONTRACT.md section 5) or copied
from the paper (eqs. 5 and 6), independently of ridecomfort.derive.assembly.
The energy side works in the description's symbols (cr1 the spring at its
axis, i1 its lever ratio, x2 the signed position, ...); the references in the
paper's symbols are turned into those by the paper's definitions, written
here by hand (the lever rule c = cr i², eq. (1), a = |x|).
"""

import numpy as np
import pytest
import sympy as sp
from hypothesis import given, settings
from numpy.testing import assert_allclose
from strategies import vehicles
from sympy.physics.mechanics import LagrangesMethod, dynamicsymbols

from ridecomfort import LinearSystem, Vehicle
from ridecomfort.derive.energy import Energies, derive_system, energies, equations
from ridecomfort.examples import example_names, load_example

S = sp.symbols
MATS = ("M", "B", "C", "Kh", "Bh")


def exact_equal(a, b, defs=None):
    """Equal as rational functions, after substituting the paper's symbols `defs` in `b`."""
    a, b = sp.Matrix(a), sp.Matrix(b)
    if defs:
        b = b.xreplace(defs)
    assert a.shape == b.shape
    diff = (a - b).applyfunc(lambda e: sp.cancel(sp.together(sp.expand(e))))
    assert diff == sp.zeros(*a.shape), diff


def series(c, cg):
    """Paper eq. (1), by hand."""
    return c * cg / (c + cg)


def close(actual, expected):
    """Relative to the largest entry of the reference: these are well-scaled sums."""
    expected = np.asarray(expected, dtype=float)
    scale = max(np.abs(expected).max(), 1.0)
    assert_allclose(actual, expected, rtol=0, atol=1e-12 * scale)


# -- vehicles -------------------------------------------------------------------

def plane_reduced():
    return Vehicle.from_dict({
        "model": "plane", "unsprung": False,
        "body": {"mass": 1200.0, "pitch_inertia": 1800.0},
        "axle": [
            {"x": 1.2, "spring": 3.0e4, "damper": 2.0e3, "tire": 2.0e5, "lever_ratio": 0.8,
             "damper_lever_ratio": 0.9},
            {"x": -1.5, "spring": 2.6e4, "damper": 1.8e3, "tire": 2.2e5},
        ],
    })


def plane_unsprung():
    return Vehicle.from_dict({
        "model": "plane", "unsprung": True,
        "body": {"mass": 600.0, "pitch_inertia": 900.0},
        "axle": [
            {"x": 1.1, "spring": 2.0e4, "damper": 1.5e3, "tire": 1.8e5, "tire_damping": 40.0,
             "unsprung_mass": 40.0},
            {"x": -1.4, "spring": 1.8e4, "damper": 1.2e3, "tire": 1.8e5, "tire_damping": 0.0,
             "unsprung_mass": 35.0, "lever_ratio": 0.7},
        ],
    })


def spatial_reduced(added=()):
    return Vehicle.from_dict({
        "model": "spatial", "unsprung": False,
        "body": {"mass": 1100.0, "roll_inertia": 450.0, "pitch_inertia": 1600.0},
        "axle": [
            {"x": 1.1, "half_track": 0.74, "spring": 2.5e4, "damper": 1.8e3, "tire": 2.0e5},
            {"x": -1.5, "half_track": 0.73, "spring": 2.2e4, "damper": 1.5e3, "tire": 2.0e5},
        ],
        "added_mass": list(added),
    })


SEATS = [
    {"kind": "one_point", "mass": 90.0, "x": 0.1, "y": 0.37, "spring": 5.7e4, "damper": 1350.0},
    {"kind": "one_point", "mass": 85.0, "x": -0.75, "y": -0.37, "spring": 5.4e4,
     "damper": 1280.0},
]

POWER_UNIT = {
    "kind": "multi_point", "mass": 250.0, "roll_inertia": 12.0, "pitch_inertia": 20.0,
    "x": 1.1, "y": 0.05,
    "mount": [
        {"dx": 0.25, "dy": 0.30, "spring": 2.0e5, "damper": 500.0},
        {"dx": 0.25, "dy": -0.30, "spring": 2.1e5, "damper": 500.0},
        {"dx": -0.20, "dy": 0.28, "spring": 1.6e5, "damper": 0.0},
        {"dx": -0.22, "dy": -0.28, "spring": 1.5e5, "damper": 450.0},
    ],
}


def everything():
    """Spatial, unsprung, 3 axles, lever ratios, both added-mass kinds."""
    return Vehicle.from_dict({
        "model": "spatial", "unsprung": True,
        "body": {"mass": 4000.0, "roll_inertia": 2500.0, "pitch_inertia": 9000.0},
        "axle": [
            {"x": 2.0, "half_track": 0.9, "spring": 8e4, "damper": 6e3, "tire": 8e5,
             "tire_damping": 200.0, "unsprung_mass": 120.0, "lever_ratio": 0.85},
            {"x": -1.0, "half_track": 0.95, "spring": 9e4, "damper": 5e3, "tire": 9e5,
             "unsprung_mass": 150.0, "damper_lever_ratio": 0.7},
            {"x": -2.3, "half_track": 0.95, "spring": 9e4, "tire": 9e5,
             "unsprung_mass": 150.0},
        ],
        "added_mass": [SEATS[0], POWER_UNIT, SEATS[1]],
    })


# -- the 2-DOF plane bounce-pitch model -------------------------------------------

def test_plane_reduced_bounce_pitch_numbers():
    v = plane_reduced()
    s = derive_system(v)
    assert isinstance(s, LinearSystem) and s.method == "lagrange"
    assert s.dof == ("body.z", "body.pitch") and s.inputs == ("h1", "h2")
    assert (s.n, s.p, s.m) == (0, 2, 0)
    for name in MATS:
        arr = getattr(s, name)
        assert isinstance(arr, np.ndarray) and arr.dtype == float
    # wheel rates: c_w = spring lr², series with the tire (eq. 1); damper dlr²
    cw1, cw2 = 3.0e4 * 0.8**2, 2.6e4
    c1, c2 = cw1 * 2.0e5 / (cw1 + 2.0e5), cw2 * 2.2e5 / (cw2 + 2.2e5)
    k1, k2 = 2.0e3 * 0.9**2, 1.8e3
    a1, a2 = 1.2, 1.5
    close(s.M, [[1200.0, 0], [0, 1800.0]])
    close(s.C, [[c1 + c2, c1 * a1 - c2 * a2], [c1 * a1 - c2 * a2, c1 * a1**2 + c2 * a2**2]])
    close(s.B, [[k1 + k2, k1 * a1 - k2 * a2], [k1 * a1 - k2 * a2, k1 * a1**2 + k2 * a2**2]])
    close(s.Kh, [[c1, c2], [c1 * a1, -c2 * a2]])
    close(s.Bh, [[k1, k2], [k1 * a1, -k2 * a2]])


def test_plane_reduced_bounce_pitch_symbols():
    s = derive_system(plane_reduced(), symbolic=True)
    M, Iy, a1, a2, c1, c2, k1, k2 = S("M Iy a1 a2 c1 c2 k1 k2")
    x1, x2, cr1, cr2, i1, ik1, kr1, kr2, cg1, cg2 = S("x1 x2 cr1 cr2 i1 ik1 kr1 kr2 cg1 cg2")
    # the paper's symbols in the description's: the lever rule and eq. (1), a_j = |x_j|
    defs = {a1: x1, a2: -x2, c1: series(cr1 * i1**2, cg1), c2: series(cr2, cg2),
            k1: kr1 * ik1**2, k2: kr2}
    exact_equal(s.M, [[M, 0], [0, Iy]])
    exact_equal(s.C, [[c1 + c2, c1 * a1 - c2 * a2], [c1 * a1 - c2 * a2, c1 * a1**2 + c2 * a2**2]],
                defs)
    exact_equal(s.B, [[k1 + k2, k1 * a1 - k2 * a2], [k1 * a1 - k2 * a2, k1 * a1**2 + k2 * a2**2]],
                defs)
    exact_equal(s.Kh, [[c1, c2], [c1 * a1, -c2 * a2]], defs)
    exact_equal(s.Bh, [[k1, k2], [k1 * a1, -k2 * a2]], defs)
    assert isinstance(s.C, sp.ImmutableMatrix)
    assert s.values[x2] == -1.5 and s.values[sp.Symbol("M")] == 1200.0
    assert s.values[i1] == 0.8 and s.values[ik1] == 0.9


# -- the 4-DOF plane half car with unsprung masses ------------------------------------

def test_plane_half_car_with_unsprung_masses():
    s = derive_system(plane_unsprung(), symbolic=True)
    assert s.dof == ("body.z", "body.pitch", "w1.z", "w2.z") and (s.n, s.p, s.m) == (0, 2, 2)
    M, Iy, a1, a2, c1, c2, k1, k2, cg1, cg2, kg1, mu1, mu2 = S(
        "M Iy a1 a2 c1 c2 k1 k2 cg1 cg2 kg1 mu1 mu2")
    x1, x2, cr1, cr2, i2, kr1, kr2 = S("x1 x2 cr1 cr2 i2 kr1 kr2")
    # the rear lever ratio 0.7 carries spring and damper: c2 = cr2 i2², k2 = kr2 i2²
    defs = {a1: x1, a2: -x2, c1: cr1, c2: cr2 * i2**2, k1: kr1, k2: kr2 * i2**2}
    exact_equal(s.M, sp.diag(M, Iy, mu1, mu2))
    exact_equal(s.C, [
        [c1 + c2, c1 * a1 - c2 * a2, -c1, -c2],
        [c1 * a1 - c2 * a2, c1 * a1**2 + c2 * a2**2, -c1 * a1, c2 * a2],
        [-c1, -c1 * a1, c1 + cg1, 0],
        [-c2, c2 * a2, 0, c2 + cg2],
    ], defs)
    exact_equal(s.B, [
        [k1 + k2, k1 * a1 - k2 * a2, -k1, -k2],
        [k1 * a1 - k2 * a2, k1 * a1**2 + k2 * a2**2, -k1 * a1, k2 * a2],
        [-k1, -k1 * a1, k1 + kg1, 0],           # rear tire damping 0: no kg2
        [-k2, k2 * a2, 0, k2],
    ], defs)
    exact_equal(s.Kh, [[0, 0], [0, 0], [cg1, 0], [0, cg2]])
    exact_equal(s.Bh, [[0, 0], [0, 0], [kg1, 0], [0, 0]])
    assert s.values[i2] == 0.7 and s.values[cr2] == 1.8e4
    # the weights: F = -g [M, 0, mu1, mu2]
    g = sp.Symbol("g")
    exact_equal(s.F, [[-g * M], [0], [-g * mu1], [-g * mu2]])


# -- the paper's eq. (5) and eq. (6) ---------------------------------------------------

def test_paper_eq5_spatial_reduced_two_axles():
    s = derive_system(spatial_reduced(), symbolic=True)
    M, Ix, Iy, a1, a2, b1, b2, c1, c2 = S("M Ix Iy a1 a2 b1 b2 c1 c2")
    defs = _paper_defs_spatial_reduced()
    exact_equal(s.C, [
        [2 * (c1 + c2), 0, 2 * (c1 * a1 - c2 * a2)],
        [0, 2 * (c1 * b1**2 + c2 * b2**2), 0],
        [2 * (c1 * a1 - c2 * a2), 0, 2 * (c1 * a1**2 + c2 * a2**2)],
    ], defs)
    exact_equal(s.M, sp.diag(M, Ix, Iy))
    # road: wheel (x, +-b) pushes w = z - y roll + x pitch
    exact_equal(s.Kh, [[c1, c1, c2, c2], [-c1 * b1, c1 * b1, -c2 * b2, c2 * b2],
                       [c1 * a1, c1 * a1, -c2 * a2, -c2 * a2]], defs)


def _paper_defs_spatial_reduced() -> dict:
    """c_j of eq. (1) for a spring and a tire in series (no lever), a_j = |x_j|."""
    a1, a2, c1, c2 = S("a1 a2 c1 c2")
    x1, x2, cr1, cr2, cg1, cg2 = S("x1 x2 cr1 cr2 cg1 cg2")
    return {a1: x1, a2: -x2, c1: series(cr1, cg1), c2: series(cr2, cg2)}


def test_paper_eq6_two_one_point_masses():
    s = derive_system(spatial_reduced(SEATS), symbolic=True)
    assert s.dof[:2] == ("a1.z", "a2.z") and (s.n, s.p, s.m) == (2, 3, 0)
    cc1, cc2, eX1, eX2, eY1, eY2 = S("cc1 cc2 eX1 eX2 eY1 eY2")
    a1, a2, b1, b2, c1, c2 = S("a1 a2 b1 b2 c1 c2")
    defs = _paper_defs_spatial_reduced()
    c12 = [[-cc1, cc1 * eY1, -cc1 * eX1], [-cc2, cc2 * eY2, -cc2 * eX2]]
    exact_equal(s.block("c11"), sp.diag(cc1, cc2))
    exact_equal(s.block("c12"), c12)
    exact_equal(s.block("c21"), sp.Matrix(c12).T)
    # the paper's printed first column of [c22]
    exact_equal(s.block("c22")[:, 0], [[2 * (c1 + c2) + cc1 + cc2],
                                        [-(cc1 * eY1 + cc2 * eY2)],
                                        [2 * (c1 * a1 - c2 * a2) + cc1 * eX1 + cc2 * eX2]], defs)
    # and the rest, from Pi = 1/2 cc (z_i - z + eY roll - eX pitch)²
    c22 = s.block("c22")
    exact_equal([[c22[1, 1]]], [[2 * (c1 * b1**2 + c2 * b2**2) + cc1 * eY1**2 + cc2 * eY2**2]],
                defs)
    exact_equal([[c22[1, 2]]], [[-(cc1 * eX1 * eY1 + cc2 * eX2 * eY2)]])
    exact_equal([[c22[2, 2]]], [[2 * (c1 * a1**2 + c2 * a2**2) + cc1 * eX1**2 + cc2 * eX2**2]],
                defs)
    m1, m2 = S("m1 m2")
    exact_equal(s.block("m11"), sp.diag(m1, m2))
    exact_equal(s.Kh[:2, :], sp.zeros(2, 4))


# -- a multi-point mass ------------------------------------------------------------------

def test_multi_point_mass_blocks():
    v = spatial_reduced([POWER_UNIT])
    s = derive_system(v)
    assert s.dof[:3] == ("a1.z", "a1.roll", "a1.pitch")
    eX, eY = POWER_UNIT["x"], POWER_UNIT["y"]
    # mount k: Pi = 1/2 cc (g_k . q_a - G_k . q_body)², with g = [1, -dy, dx] on the
    # mass's own DOF and G = [1, -(eY + dy), eX + dx] on the body's
    c11 = np.zeros((3, 3))
    c12 = np.zeros((3, 3))
    c22_mounts = np.zeros((3, 3))
    b11 = np.zeros((3, 3))
    for mt in POWER_UNIT["mount"]:
        g = np.array([1.0, -mt["dy"], mt["dx"]])
        G = np.array([1.0, -(eY + mt["dy"]), eX + mt["dx"]])
        c11 += mt["spring"] * np.outer(g, g)
        c12 -= mt["spring"] * np.outer(g, G)
        c22_mounts += mt["spring"] * np.outer(G, G)
        b11 += mt["damper"] * np.outer(g, g)
    close(s.block("c11"), c11)
    close(s.block("c12"), c12)
    close(s.block("c21"), c12.T)
    close(s.block("b11"), b11)
    close(s.block("m11"), np.diag([250.0, 12.0, 20.0]))
    body_only = derive_system(spatial_reduced())
    close(s.block("c22"), body_only.C + c22_mounts)


# -- symbols and numbers agree --------------------------------------------------------

@pytest.mark.parametrize("make", [plane_reduced, plane_unsprung, everything])
def test_symbolic_equals_numeric_after_substitution(make):
    v = make()
    sym = derive_system(v, symbolic=True)
    num = derive_system(v)
    assert sym.values
    subs = {k: sp.Float(val) for k, val in sym.values.items()}
    for name in MATS:
        a = np.array(getattr(sym, name).xreplace(subs).tolist(), dtype=float)
        close(a, getattr(num, name))


# -- structure ------------------------------------------------------------------------

@pytest.mark.parametrize("name", example_names())
def test_examples_symmetric_positive_definite(name):
    v = load_example(name)
    s = derive_system(v)
    assert s.dof == v.dof and s.inputs == v.inputs
    assert (s.n, s.p, s.m) == (v.n, v.p, v.m)
    assert s.M.shape == (len(v.dof),) * 2 and s.Kh.shape == (len(v.dof), len(v.inputs))
    for mat in (s.M, s.B, s.C):
        assert_allclose(mat, mat.T, rtol=0, atol=0)
    assert np.linalg.eigvalsh(s.M).min() > 0
    assert np.linalg.eigvalsh(s.C).min() > 0
    assert np.linalg.eigvalsh(s.B).min() > -1e-9 * np.abs(s.B).max()


def test_everything_symbolic_symmetric():
    s = derive_system(everything(), symbolic=True)
    for mat in (s.M, s.B, s.C):
        assert mat == mat.T
    assert s.M.is_diagonal()


def test_static_road_lift_lifts_the_body():
    # a uniform road rise h raises every coordinate by h: C 1 = Kh 1 (no spring stretched)
    for v in (everything(), plane_reduced(), spatial_reduced(SEATS)):
        s = derive_system(v)
        ones = np.zeros(len(v.dof))
        for i, d in enumerate(v.dof):
            ones[i] = 1.0 if d.endswith(".z") else 0.0
        close(s.C @ ones, s.Kh @ np.ones(len(v.inputs)))
        close(s.B @ ones, s.Bh @ np.ones(len(v.inputs)))


# -- the energies themselves -------------------------------------------------------------

def test_energies_of_the_reduced_plane_model():
    """The springs in series with the tires through massless wheel nodes; weights m g z."""
    E = energies(plane_reduced(), symbolic=True)
    assert isinstance(E, Energies)
    z, th, dz, dth, y1, y2 = S("body.z body.pitch body.z' body.pitch' w1.z w2.z")
    h1, h2, dh1, dh2 = S("h1 h2 h1' h2'")
    M, Iy, g, x1, x2, cr1, cr2, i1, ik1, kr1, kr2, cg1, cg2 = S(
        "M Iy g x1 x2 cr1 cr2 i1 ik1 kr1 kr2 cg1 cg2")
    half = sp.Rational(1, 2)
    assert E.q == (z, th, y1, y2) and E.massless == (y1, y2)
    assert E.h == (h1, h2) and E.hdot == (dh1, dh2)
    assert sp.expand(E.T - half * (M * dz**2 + Iy * dth**2)) == 0
    # the lever of Fig. 3b on the spring, the tire from the node to the road
    assert sp.expand(E.Pi - g * M * z - half * (
        cr1 * (i1 * (y1 - z - x1 * th)) ** 2 + cg1 * (h1 - y1) ** 2
        + cr2 * (y2 - z - x2 * th) ** 2 + cg2 * (h2 - y2) ** 2)) == 0
    # the damper from the body point, through its lever, to the road
    assert sp.expand(E.R - half * (kr1 * (ik1 * (dh1 - dz - x1 * dth)) ** 2
                                   + kr2 * (dh2 - dz - x2 * dth) ** 2)) == 0


def test_zero_dampers_leave_no_damping():
    v = Vehicle.from_dict({
        "model": "plane", "unsprung": False, "body": {"mass": 1000.0, "pitch_inertia": 1500.0},
        "axle": [{"x": 1.0, "spring": 2e4}, {"x": -1.2, "spring": 2e4}],
    })
    s = derive_system(v, symbolic=True)
    assert s.B == sp.zeros(2, 2) and s.Bh == sp.zeros(2, 2)
    assert energies(v).R == 0
    # rigid tire: c_Sigma = c_w
    assert derive_system(v).C[0, 0] == pytest.approx(4e4, rel=1e-15)


# -- the equations of motion -------------------------------------------------------------

def test_equations_one_per_dof():
    v = plane_unsprung()
    eqs = equations(v)
    assert len(eqs) == len(v.dof) and all(isinstance(e, sp.Eq) for e in eqs)
    t = sp.Symbol("t")
    z, th, w1 = (sp.Function(n)(t) for n in ("body.z", "body.pitch", "w1.z"))
    h1 = sp.Function("h1")(t)
    mu1, cr1, kr1, cg1, kg1, x1, g = S("mu1 cr1 kr1 cg1 kg1 x1 g")
    # wheel 1: mu1 w'' + kr1 (w' - z' - x1 th') + kg1 w' + cr1 (w - z - x1 th) + cg1 w
    #          = -g mu1 + cg1 h1 + kg1 h1'
    lhs = (mu1 * w1.diff(t, 2) + kr1 * (w1.diff(t) - z.diff(t) - x1 * th.diff(t))
           + kg1 * w1.diff(t) + cr1 * (w1 - z - x1 * th) + cg1 * w1)
    assert sp.expand(eqs[2].lhs - lhs) == 0
    assert sp.expand(eqs[2].rhs - (-g * mu1 + cg1 * h1 + kg1 * h1.diff(t))) == 0
    numeric = equations(v, symbolic=False)
    assert not any(e.free_symbols - {t} for e in numeric)


# -- a third opinion: sympy's LagrangesMethod on the same energies ------------------------

def test_lagranges_method_agrees_on_a_half_car():
    v = plane_unsprung()
    E = energies(v, symbolic=True)
    t = dynamicsymbols._t
    qf = [sp.Function(f"q{i}")(t) for i in range(len(E.q))]
    hf = [sp.Function(f"r{i}")(t) for i in range(len(E.h))]
    rep = {**dict(zip(E.q, qf, strict=True)),
           **dict(zip(E.qdot, [f.diff(t) for f in qf], strict=True)),
           **dict(zip(E.h, hf, strict=True)),
           **dict(zip(E.hdot, [f.diff(t) for f in hf], strict=True))}
    lm = LagrangesMethod((E.T - E.Pi).xreplace(rep), qf)
    lm.form_lagranges_equations()
    s = derive_system(v, symbolic=True)
    exact_equal(s.M, lm.mass_matrix)
    exact_equal(s.C, -lm.forcing.jacobian(qf))
    exact_equal(s.Kh, lm.forcing.jacobian(hf))
    # damping: the generalized force -dR/dq' by plain differentiation
    R = E.R
    exact_equal(s.B, sp.Matrix([[sp.diff(R, a, b) for b in E.qdot] for a in E.qdot]))
    exact_equal(s.Bh, sp.Matrix([[-sp.diff(R, a, b) for b in E.hdot] for a in E.qdot]))


# -- exact kinematics and the two algebras -------------------------------------------------

@pytest.mark.parametrize("name", example_names())
def test_exact_kinematics_linearise_to_the_small_angle_form(name):
    """True rotations (w = z + x sin(pitch) - y sin(roll) cos(pitch)) linearised about rest
    give the matrices of C-2, in numbers and (for the smaller examples) in symbols."""
    v = load_example(name)
    small, exact = derive_system(v), derive_system(v, kinematics="exact")
    for k in (*MATS, "F"):
        close(getattr(exact, k), getattr(small, k))
    if len(v.dof) <= 9:
        s, e = derive_system(v, symbolic=True), derive_system(v, symbolic=True,
                                                               kinematics="exact")
        for k in (*MATS, "F"):
            exact_equal(getattr(e, k), getattr(s, k))


def test_exact_kinematics_are_not_quadratic():
    """The exact energies hold sines and cosines: derive alone refuses them, linearize reads."""
    from lagrange import NotLinearError, derive

    v = load_example("car")
    E = energies(v, symbolic=True, kinematics="exact")
    assert E.Pi.has(sp.sin) and E.Pi.has(sp.cos)
    with pytest.raises(NotLinearError):
        derive(E.T, E.Pi, E.R, E.q, E.qdot, h=E.h, hdot=E.hdot)
    with pytest.raises(NotLinearError):
        N = energies(v, kinematics="exact")
        derive(N.T, N.Pi, N.R, N.q, N.qdot, h=N.h, hdot=N.hdot)


@given(vehicles(max_added=2))
@settings(max_examples=15)
def test_the_numeric_algebra_gives_the_symbolic_path_at_the_numbers(v):
    """One energy writer, two algebras: the numeric matrices (no sympy) are the symbolic
    ones evaluated at the vehicle's numbers, to round-off."""
    num = derive_system(v)
    sym = derive_system(v, symbolic=True).numeric()
    for k in (*MATS, "F"):
        close(getattr(num, k), getattr(sym, k))
