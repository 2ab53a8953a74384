"""lagrange.linearize: second-order Taylor expansion of smooth energies about a point."""

import pytest
import sympy as sp
from hypothesis import given, settings
from hypothesis import strategies as st

from lagrange import CoordinateError, NotSmoothError, derive, linearize

half = sp.Rational(1, 2)
th, om, m, g, arm, k = sp.symbols("theta omega m g l k")


def pendulum():
    return half * m * arm**2 * om**2, -m * g * arm * sp.cos(th), 0


def test_pendulum_about_the_bottom():
    eom = linearize(*pendulum(), [th], [om])
    assert eom.M == sp.Matrix([[m * arm**2]])
    assert eom.C == sp.Matrix([[m * g * arm]])
    assert eom.F == sp.Matrix([[0]])


def test_pendulum_about_other_points():
    top = linearize(*pendulum(), [th], [om], about=[sp.pi])
    assert top.C == sp.Matrix([[-m * g * arm]]) and top.F == sp.Matrix([[0]])   # unstable
    side = linearize(*pendulum(), [th], [om], about={th: sp.pi / 2})
    assert side.C == sp.Matrix([[0]])
    assert side.F == sp.Matrix([[-m * g * arm]])        # -dPi/dθ = -m g l sin θ: not at rest
    a = sp.Symbol("a")
    anywhere = linearize(*pendulum(), [th], [om], about=[a])
    assert anywhere.C == sp.Matrix([[g * arm * m * sp.cos(a)]])
    assert anywhere.F == sp.Matrix([[-g * arm * m * sp.sin(a)]])


def test_spring_at_an_angle():
    # a mass at (a + x, b + y) on a spring of free length L0 anchored at the origin
    x, y, vx, vy, a, b, L0 = sp.symbols("x y vx vy a b L0", positive=True)
    length = sp.sqrt((a + x) ** 2 + (b + y) ** 2)
    Pi = half * k * (length - L0) ** 2
    eom = linearize(half * m * (vx**2 + vy**2), Pi, 0, [x, y], [vx, vy])
    ell = sp.sqrt(a**2 + b**2)
    n = sp.Matrix([a, b]) / ell
    # axial stiffness k n n^T plus the geometric stiffness of the preload k (ell - L0)
    C_ref = k * n * n.T + k * (ell - L0) / ell * (sp.eye(2) - n * n.T)
    F_ref = -k * (ell - L0) * n
    assert sp.simplify(eom.C - C_ref) == sp.zeros(2, 2)
    assert sp.simplify(eom.F - F_ref) == sp.zeros(2, 1)
    # independent: sympy's Hessian at the point
    at0 = {x: 0, y: 0}
    assert sp.simplify(eom.C - sp.hessian(Pi, [x, y]).subs(at0)) == sp.zeros(2, 2)


def _rigid_point(z, roll, pitch, x, y, hz=0):
    """Height change of the body point (x, y, hz) under z and true rotations
    Ry(-pitch) Rx(-roll): the paper's axes, so that w = z - y roll + x pitch to first order."""
    X = sp.Matrix([x, y, hz])
    Rx = sp.Matrix([[1, 0, 0], [0, sp.cos(-roll), -sp.sin(-roll)],
                    [0, sp.sin(-roll), sp.cos(-roll)]])
    Ry = sp.Matrix([[sp.cos(-pitch), 0, sp.sin(-pitch)], [0, 1, 0],
                    [-sp.sin(-pitch), 0, sp.cos(-pitch)]])
    return z + (Ry * Rx * X)[2] - hz


def test_true_rotation_linearises_to_the_small_angle_form():
    z, ro, pi_, vz, vr, vp = sp.symbols("z roll pitch vz vroll vpitch")
    zw, vw, hh, hhd = sp.symbols("zw vw h hd")
    M, Ix, Iy, c, cgr, kd, x0, y0 = sp.symbols("M Ix Iy c c_g k_d x0 y0")
    T = half * M * vz**2 + half * Ix * vr**2 + half * Iy * vp**2 + half * m * vw**2
    q, qd = [z, ro, pi_, zw], [vz, vr, vp, vw]
    exact = _rigid_point(z, ro, pi_, x0, y0)
    small = z - y0 * ro + x0 * pi_
    rate = vz - y0 * vr + x0 * vp         # the rate of w at the point (first order suffices)

    def energies(w):
        return T, half * c * (zw - w) ** 2 + half * cgr * (zw - hh) ** 2, half * kd * (vw - rate
                                                                                       ) ** 2

    lin = linearize(*energies(exact), q, qd, h=[hh], hdot=[hhd])
    ref = derive(*energies(small), q, qd, h=[hh], hdot=[hhd])
    for key in ("M", "B", "C", "Kh", "Bh", "F"):
        assert sp.expand(getattr(lin, key) - getattr(ref, key)) == sp.zeros(
            *getattr(ref, key).shape), key


def test_gravity_on_a_raised_point_destabilises_roll():
    # a mass m at height hz above the roll axis: Pi = m g w(0, 0, hz) ≈ m g (z - hz roll²/2)
    z, ro, vz, vr, hz, kr = sp.symbols("z roll vz vroll h_z k_r")
    T = half * m * vz**2 + half * m * hz**2 * vr**2
    Pi = m * g * _rigid_point(z, ro, 0, 0, 0, hz) + half * k * z**2 + half * kr * ro**2
    eom = linearize(T, Pi, 0, [z, ro], [vz, vr])
    assert eom.C == sp.Matrix([[k, 0], [0, kr - g * hz * m]])
    assert eom.F == sp.Matrix([[-g * m], [0]])


def test_exact_lever_with_a_massless_wheel_node():
    # Fig. 3b: an arm of length L pivoted on the body at height 0, the wheel node y at its
    # end, the spring at distance s along it: the spring shortens by s sin(phi), with
    # sin(phi) = (y - zs)/L; the tire c_g joins y to the road h
    zs, y, vs, vy, h, hd = sp.symbols("zs y vs vy h hd")
    cr, cg, L, s = sp.symbols("c_r c_g L s", positive=True)
    phi = sp.asin((y - zs) / L)
    Pi = half * cr * (s * sp.sin(phi)) ** 2 + half * cg * (y - h) ** 2
    eom = linearize(half * m * vs**2, Pi, 0, [zs, y], [vs, vy], h=[h], hdot=[hd], massless=[y])
    r = s / L
    assert sp.cancel(eom.C[0, 0] - cr * r**2 * cg / (cr * r**2 + cg)) == 0
    assert sp.cancel(eom.Kh[0, 0] - cr * r**2 * cg / (cr * r**2 + cg)) == 0
    assert eom.recovery.y == (y,)


# -- polynomial energies: linearize is derive ---------------------------------------------

_X = sp.symbols("x0:3")
_V = sp.symbols("v0:3")
_P = sp.symbols("p0:4")


@st.composite
def _quadratic(draw, variables):
    """A polynomial of degree <= 2 in the variables, parameter coefficients."""
    terms = []
    for _ in range(draw(st.integers(1, 5))):
        c = draw(st.sampled_from([1, -2, sp.Rational(3, 2), 5])) * draw(st.sampled_from(_P))
        mono = draw(st.lists(st.sampled_from(variables), min_size=0, max_size=2))
        terms.append(c * sp.Mul(*mono))
    a, b = draw(st.sampled_from(variables)), draw(st.sampled_from(variables))
    terms.append(draw(st.sampled_from(_P)) * (a - 2 * b) ** 2)
    return sp.Add(*terms)


@settings(max_examples=25, deadline=None)
@given(_quadratic(_X))
def test_linearize_of_a_quadratic_energy_is_derive(Pi):
    T = sum(half * p * v**2 for p, v in zip((1, 2, 3), _V, strict=True))
    R = half * _P[0] * (_V[0] - _V[1]) ** 2
    a, b = derive(T, Pi, R, _X, _V), linearize(T, Pi, R, _X, _V)
    for key in ("M", "B", "C", "F", "Kh", "Bh"):
        assert sp.srepr(getattr(a, key)) == sp.srepr(getattr(b, key)), key


def test_linearize_shifts_a_quadratic_energy():
    # Pi = k/2 (x - d)^2 about x = a: C = k, F = -k (a - d)
    x, v, d, a = sp.symbols("x v d a")
    eom = linearize(half * m * v**2, half * k * (x - d) ** 2, 0, [x], [v], about=[a])
    assert eom.C == sp.Matrix([[k]])
    assert sp.expand(eom.F[0, 0] + k * (a - d)) == 0


# -- refusals ---------------------------------------------------------------------------

@pytest.mark.parametrize("energy, point, message", [
    (sp.sqrt(th), 0, r"sqrt\(theta\) is not twice differentiable at the point"),
    (sp.Abs(th), 0, r"Abs\(theta\) is not twice differentiable at the point"),
    (1 / th, 0, r"1/theta is not twice differentiable"),
    (sp.sqrt(th - 1), 0, r"sqrt\(theta - 1\) is not real at the point"),
    (sp.log(th), 0, r"log\(theta\) is not twice differentiable"),
    (sp.Function("f")(th), 0, r"f\(theta\) is an undefined function"),
    (sp.floor(th), 0, r"floor\(theta\) is not differentiable"),
    (sp.Max(th, 1), 1, r"Max\(1, theta\) is not twice differentiable"),
])
def test_not_smooth_at_the_point_is_refused(energy, point, message):
    with pytest.raises(NotSmoothError, match="^Pi: " + message):
        linearize(half * m * om**2, k * energy, 0, [th], [om], about=[point])


def test_smooth_away_from_the_kink_is_accepted():
    # |x - 1| is smooth at x = 0, its square is (x - 1)^2
    x, v = sp.symbols("x v")
    eom = linearize(half * m * v**2, half * k * sp.Abs(x - 1) ** 2, 0, [x], [v])
    assert eom.C == sp.Matrix([[k]]) and eom.F == sp.Matrix([[k]])
    eom = linearize(half * m * v**2, k * sp.Max(x, 1) ** 2, 0, [x], [v], about=[2])
    assert eom.C == sp.Matrix([[2 * k]])


def test_bad_points():
    with pytest.raises(CoordinateError, match="about: one value per coordinate"):
        linearize(*pendulum(), [th], [om], about=[0, 1])
    with pytest.raises(CoordinateError, match=r"about\[theta\]: must not depend on the state"):
        linearize(*pendulum(), [th], [om], about=[om])
    with pytest.raises(CoordinateError, match="about: keys must be coordinates"):
        linearize(*pendulum(), [th], [om], about={om: 1})
    with pytest.raises(CoordinateError, match=r"about\[theta\]: must be a number"):
        linearize(*pendulum(), [th], [om], about=["1"])
