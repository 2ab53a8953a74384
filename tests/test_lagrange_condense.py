"""Massless coordinates: static condensation by lagrange.derive(..., massless=[...])."""

import numpy as np
import pytest
import sympy as sp
from hypothesis import assume, given, settings
from hypothesis import strategies as st

from lagrange import CoordinateError, MasslessError, Recovery, derive

half = sp.Rational(1, 2)
zs, y, y1, y2, vs, vy, vy1, vy2, h, hd, h2, hd2 = sp.symbols(
    "zs y y1 y2 vs vy vy1 vy2 h hd h2 hd2")
ms, cr, cg, r, ks, g, f0 = sp.symbols("m_s c_r c_g r k_s g f0")


def quarter_car(lever=1, gravity=0):
    """Body zs on a spring c_r (deflection lever*(y - zs)) to a massless wheel node y,
    a tire c_g from y to the road h, a damper k_s from the body to the road (the paper's
    reduced model)."""
    T = half * ms * vs**2
    Pi = half * cr * (lever * (y - zs)) ** 2 + half * cg * (y - h) ** 2 + gravity * ms * g * zs
    R = half * ks * (vs - hd) ** 2
    return T, Pi, R


def reduced(lever=1, gravity=0):
    return derive(*quarter_car(lever, gravity), [zs, y], [vs, vy], h=[h], hdot=[hd],
                  massless=[y])


# -- the paper's formulas --------------------------------------------------------------

def test_series_spring_is_eq_1_exactly():
    eom = reduced()
    series = cr * cg / (cr + cg)                     # paper eq. (1)
    assert eom.C[0, 0] == series                     # structurally: the canonical form
    assert eom.Kh[0, 0] == series
    assert eom.q == (zs,) and eom.qdot == (vs,) and eom.C.shape == (1, 1)
    assert eom.M == sp.Matrix([[ms]]) and eom.B == sp.Matrix([[ks]])
    assert eom.Bh == sp.Matrix([[ks]]) and eom.F == sp.Matrix([[0]])


def test_lever_gives_the_fig_3b_form():
    eom = reduced(lever=r)
    wheel = cr * r**2 * cg / (cr * r**2 + cg)
    assert eom.C[0, 0] == wheel and eom.Kh[0, 0] == wheel


def test_recovery_of_the_wheel_node_and_the_tire_force():
    eom = reduced(gravity=1)
    rec = eom.recovery
    assert isinstance(rec, Recovery) and rec.y == (y,) and rec.q == (zs,) and rec.h == (h,)
    # independent: the row of y, dPi/dy = 0, solved by sympy
    Pi = quarter_car(gravity=1)[1]
    y_of = sp.solve(sp.diff(Pi, y), y)[0]
    got = rec.Gq[0, 0] * zs + rec.Gh[0, 0] * h + rec.g0[0, 0]
    assert sp.cancel(got - y_of) == 0
    assert rec.Gq[0, 0] == cr / (cr + cg) and rec.Gh[0, 0] == cg / (cr + cg)
    # the tire force c_g (y - h) at a body position: the series spring times (zs - h)
    tire = sp.cancel(cg * (rec(sp.Matrix([zs]), [h])[0, 0] - h))
    assert sp.cancel(tire - cr * cg / (cr + cg) * (zs - h)) == 0
    # gravity acts on the body only, so F is the weight and the node follows C q_s = F
    assert eom.F == sp.Matrix([[-ms * g]])


def test_force_on_a_massless_node_is_condensed():
    # a preload f0 on the node (Pi = -f0 y) reaches the body through the spring
    T, Pi, R = quarter_car()
    eom = derive(T, Pi - f0 * y, R, [zs, y], [vs, vy], h=[h], hdot=[hd], massless=[y])
    assert eom.F[0, 0] == cr * f0 / (cr + cg)
    assert eom.recovery.g0[0, 0] == f0 / (cr + cg)


def test_a_body_on_two_reduced_wheels_is_a_sum_of_series_springs():
    # bounce and pitch, wheels at x = a (front) and -b (rear): one fraction per wheel
    z, th, dz, dth, m, J, a, b = sp.symbols("z theta dz dtheta m J a b")
    c1, c2, cg1, cg2 = sp.symbols("c1 c2 cg1 cg2")
    T = half * m * dz**2 + half * J * dth**2
    Pi = (half * c1 * (y1 - z - a * th) ** 2 + half * cg1 * (y1 - h) ** 2
          + half * c2 * (y2 - z + b * th) ** 2 + half * cg2 * (y2 - h2) ** 2)
    eom = derive(T, Pi, 0, [z, th, y1, y2], [dz, dth, vy1, vy2], h=[h, h2], hdot=[hd, hd2],
                 massless=[y1, y2])
    s1, s2 = c1 * cg1 / (c1 + cg1), c2 * cg2 / (c2 + cg2)
    assert eom.C[0, 0] == s1 + s2
    assert sp.cancel(eom.C[0, 1] - (a * s1 - b * s2)) == 0
    assert sp.cancel(eom.C[1, 1] - (a**2 * s1 + b**2 * s2)) == 0
    assert eom.Kh == sp.Matrix([[s1, s2], [a * s1, -b * s2]]).applyfunc(sp.cancel)
    assert eom.recovery.y == (y1, y2)
    assert eom.recovery.Gq.shape == (2, 2) and eom.recovery.Gh.shape == (2, 2)


# -- against an independent solve -----------------------------------------------------

def _hessian_schur(Pi, q, ys, hs):
    """C, Kh, F of the kept coordinates from sympy's own Hessian and Matrix.inv."""
    keep = [x for x in q if x not in ys]
    zero = {x: 0 for x in list(q) + list(hs)}
    C = sp.hessian(Pi, q)
    Kh = -sp.Matrix(len(q), len(hs), lambda i, j: sp.diff(Pi, q[i], hs[j]))
    F = -sp.Matrix([sp.diff(Pi, x).subs(zero) for x in q])
    k = [q.index(x) for x in keep]
    m = [q.index(x) for x in ys]
    Cyy_inv = C.extract(m, m).inv()
    Cqy = C.extract(k, m)
    return (C.extract(k, k) - Cqy * Cyy_inv * C.extract(m, k),
            Kh.extract(k, list(range(len(hs)))) - Cqy * Cyy_inv * Kh.extract(m, list(range(
                len(hs)))),
            F.extract(k, [0]) - Cqy * Cyy_inv * F.extract(m, [0]))


def _coupled():
    """Two masses on a massless bar y1-y2 joined by a spring: C_yy is a 2x2 block."""
    x1, x2, v1, v2 = sp.symbols("x1 x2 v1 v2")
    m1, m2, k1, k2, k3, k4, kt = sp.symbols("m1 m2 k1 k2 k3 k4 kt")
    T = half * m1 * v1**2 + half * m2 * v2**2
    Pi = (half * k1 * (x1 - y1) ** 2 + half * k2 * (x2 - y2) ** 2 + half * k3 * (y1 - y2) ** 2
          + half * k4 * (y1 - h) ** 2 + half * kt * (y2 - 2 * h) ** 2 + m1 * g * x1
          - f0 * y2 + half * k1 * x1 * x2)
    return T, Pi, [x1, x2, y1, y2], [v1, v2, vy1, vy2]


def test_coupled_massless_block_equals_the_hessian_schur_complement():
    T, Pi, q, qd = _coupled()
    eom = derive(T, Pi, 0, q, qd, h=[h], hdot=[hd], massless=[y1, y2])
    C, Kh, F = _hessian_schur(Pi, q, [y1, y2], [h])
    for got, want in ((eom.C, C), (eom.Kh, Kh), (eom.F, F)):
        assert got.shape == want.shape
        for a, b in zip(got, want, strict=True):
            assert sp.cancel(a - b) == 0
    # recovery: y = Gq q + Gh h + g0 solves the rows of y
    rec = eom.recovery
    ysol = sp.solve([sp.diff(Pi, y1), sp.diff(Pi, y2)], [y1, y2])
    kept = sp.Matrix(q[:2])
    got = rec.Gq * kept + rec.Gh * sp.Matrix([h]) + rec.g0
    assert sp.cancel(got[0] - ysol[y1]) == 0 and sp.cancel(got[1] - ysol[y2]) == 0


def test_numbers_are_condensed_exactly():
    vals = {sp.Symbol(s): v for s, v in (("m1", 3), ("m2", 2), ("k1", 5), ("k2", 7), ("k3", 11),
                                          ("k4", 13), ("kt", 17))} | {g: 10, f0: 19}
    T, Pi, q, qd = _coupled()
    T, Pi = T.xreplace(vals), Pi.xreplace(vals)
    eom = derive(T, Pi, 0, q, qd, h=[h], hdot=[hd], massless=[y1, y2])
    C, Kh, F = _hessian_schur(Pi, q, [y1, y2], [h])
    assert eom.C == C and eom.Kh == Kh and eom.F == F       # exact rationals
    assert all(isinstance(e, sp.Rational) for e in eom.C)
    # with floats: the same to round-off, against numpy
    Tf, Pif = T.xreplace({sp.Symbol("m1"): 3.0}), Pi * sp.Float(1.0)
    eomf = derive(Tf, Pif, 0, q, qd, h=[h], hdot=[hd], massless=[y1, y2])
    np.testing.assert_allclose(np.array(eomf.C.tolist(), float), np.array(C.tolist(), float),
                               rtol=1e-14)


def test_symbolic_condensation_at_numbers_equals_numeric_schur():
    T, Pi, q, qd = _coupled()
    eom = derive(T, Pi, 0, q, qd, h=[h], hdot=[hd], massless=[y1, y2])
    rng = np.random.default_rng(3)
    vals = {s: float(rng.uniform(0.5, 3)) for s in (Pi.free_symbols - set(q) - {h})}
    Cfull = np.array(sp.hessian(Pi, q).xreplace(vals).tolist(), float)
    k, m = [0, 1], [2, 3]
    want = Cfull[np.ix_(k, k)] - Cfull[np.ix_(k, m)] @ np.linalg.solve(Cfull[np.ix_(m, m)],
                                                                       Cfull[np.ix_(m, k)])
    got = np.array(eom.C.xreplace(vals).tolist(), float)
    np.testing.assert_allclose(got, want, rtol=1e-12)


# -- refusals ----------------------------------------------------------------------------

def test_massless_coordinate_with_inertia_is_refused():
    T, Pi, R = quarter_car()
    mu = sp.Symbol("mu")
    with pytest.raises(MasslessError, match=r"^massless: coordinate y has inertia .*got term "
                                            r"mu\*vy\*\*2/2$"):
        derive(T + half * mu * vy**2, Pi, R, [zs, y], [vs, vy], h=[h], hdot=[hd], massless=[y])


def test_massless_coordinate_with_damping_is_refused():
    T, Pi, R = quarter_car()
    kg = sp.Symbol("kg")
    with pytest.raises(MasslessError, match=r"coordinate y has damping .*got term "):
        derive(T, Pi, R + half * kg * (vy - hd) ** 2, [zs, y], [vs, vy], h=[h], hdot=[hd],
               massless=[y])
    # a coupling of its rate with the body's is damping too
    with pytest.raises(MasslessError, match=r"coordinate y has damping .*vs\*vy"):
        derive(T, Pi, R + kg * vs * vy, [zs, y], [vs, vy], h=[h], hdot=[hd], massless=[y])


def test_massless_coordinate_without_stiffness_is_refused():
    T, _, R = quarter_car()
    with pytest.raises(MasslessError, match=r"coordinate y has no stiffness"):
        derive(T, half * cr * zs**2, R, [zs, y], [vs, vy], h=[h], hdot=[hd], massless=[y])


def test_singular_stiffness_block_numbers_and_symbols():
    T = half * ms * vs**2
    # y1 and y2 joined to each other only: C_yy = k [[1, -1], [-1, 1]] is singular
    for k in (sp.Integer(5), sp.Float(5.0), cr):
        Pi = half * cr * zs**2 + half * k * (y1 - y2) ** 2
        with pytest.raises(MasslessError, match=r"C_yy of \['y1', 'y2'\] must be regular"):
            derive(T, Pi, 0, [zs, y1, y2], [vs, vy1, vy2], massless=[y1, y2])
    # not identically singular, but singular for every positive value: seen at the draws
    Pi = half * cr * zs**2 + half * (sp.sqrt(cg**2) - cg) * (zs - y) ** 2
    with pytest.raises(MasslessError, match=r"C_yy of \['y'\] must be regular, got .* at "
                                            r"\{'c_g': .*\}"):
        derive(T, Pi, 0, [zs, y], [vs, vy], massless=[y])


def test_bad_massless_arguments():
    T, Pi, R = quarter_car()
    args = (T, Pi, R, [zs, y], [vs, vy])
    with pytest.raises(CoordinateError, match="massless: each must be one of the coordinates"):
        derive(*args, h=[h], hdot=[hd], massless=[h])
    with pytest.raises(CoordinateError, match="massless: each coordinate once"):
        derive(*args, h=[h], hdot=[hd], massless=[y, y])
    with pytest.raises(CoordinateError, match="at least one coordinate must keep its mass"):
        derive(*args, h=[h], hdot=[hd], massless=[zs, y])
    with pytest.raises(CoordinateError, match="massless: must be a sequence"):
        derive(*args, h=[h], hdot=[hd], massless=y)


# -- the canonical form --------------------------------------------------------------------

_A = sp.symbols("a b c")


@st.composite
def _polynomial(draw):
    terms = draw(st.lists(st.tuples(st.sampled_from([1, -1, 2, -3, sp.Rational(1, 2), 5]),
                                    st.lists(st.sampled_from(_A), max_size=2)),
                          min_size=1, max_size=3))
    return sp.Add(*[k * sp.Mul(*xs) for k, xs in terms])


@settings(max_examples=40, deadline=None)
@given(_polynomial(), _polynomial(), _polynomial())
def test_condensation_fractions_are_sympy_cancel(f, g, d):
    # the ring cancellation used by condense gives exactly what sympy.cancel gives
    from lagrange.condense import _Fractions, canonical

    assume(sp.expand(d) != 0 and sp.expand(f * d) != 0)
    p, q = sp.expand(f * g), sp.expand(f * d)
    assert _Fractions()(p, q) == sp.cancel(p / q) == canonical(p / q)
