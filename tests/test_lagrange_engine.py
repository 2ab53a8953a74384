"""lagrange.derive on textbook systems with known equations, and its refusals."""

import pytest
import sympy as sp
from hypothesis import given, settings
from hypothesis import strategies as st
from sympy.physics.mechanics import LagrangesMethod, dynamicsymbols

from lagrange import (
    CoordinateError,
    EnergyFormError,
    KineticEnergyError,
    LagrangeError,
    LinearEOM,
    MassMatrixError,
    NotLinearError,
    derive,
)

half = sp.Rational(1, 2)
x1, x2, v1, v2 = sp.symbols("x1 x2 v1 v2")
m1, m2, k1, k2, c1, c2 = sp.symbols("m1 m2 k1 k2 c1 c2")


def zero(*shape):
    return sp.zeros(*shape)


def chain():
    """Wall - k1,c1 - m1 - k2,c2 - m2 (free end)."""
    T = half * (m1 * v1**2 + m2 * v2**2)
    Pi = half * (k1 * x1**2 + k2 * (x2 - x1) ** 2)
    R = half * (c1 * v1**2 + c2 * (v2 - v1) ** 2)
    return T, Pi, R


# -- textbook systems ----------------------------------------------------------

def test_two_mass_chain():
    eom = derive(*chain(), [x1, x2], [v1, v2])
    assert isinstance(eom, LinearEOM)
    assert eom.M == sp.Matrix([[m1, 0], [0, m2]])
    assert eom.B == sp.Matrix([[c1 + c2, -c2], [-c2, c2]])
    assert eom.C == sp.Matrix([[k1 + k2, -k2], [-k2, k2]])
    assert eom.Kh.shape == (2, 0) and eom.Bh.shape == (2, 0)
    assert isinstance(eom.M, sp.ImmutableMatrix)
    assert eom.q == (x1, x2) and eom.h == ()


def test_chain_equations_are_the_textbook_ones():
    eom = derive(*chain(), [x1, x2], [v1, v2])
    t = sp.Symbol("t")
    X1, X2 = sp.Function("x1")(t), sp.Function("x2")(t)
    eq1, eq2 = eom.equations()
    assert sp.expand(eq1.lhs - (m1 * X1.diff(t, 2) + (c1 + c2) * X1.diff(t) - c2 * X2.diff(t)
                                + (k1 + k2) * X1 - k2 * X2)) == 0
    assert sp.expand(eq2.lhs - (m2 * X2.diff(t, 2) - c2 * X1.diff(t) + c2 * X2.diff(t)
                                - k2 * X1 + k2 * X2)) == 0
    assert eq1.rhs == 0 and eq2.rhs == 0


def test_pendulum_linearised_about_the_bottom():
    # T = 1/2 m l² θ'², Pi = m g l (1 - cos θ) ≈ 1/2 m g l θ²  ->  m l² θ'' + m g l θ = 0
    th, om, m, g, L = sp.symbols("theta omega m g L")
    eom = derive(half * m * L**2 * om**2, half * m * g * L * th**2, 0, [th], [om])
    assert eom.M == sp.Matrix([[m * L**2]])
    assert eom.C == sp.Matrix([[m * g * L]])
    assert eom.B == sp.Matrix([[0]])
    # natural frequency sqrt(g / L)
    assert sp.simplify(eom.C[0, 0] / eom.M[0, 0] - g / L) == 0


def test_double_pendulum_linearised_has_coupled_inertia():
    # small angles: T = 1/2 (m1+m2) l1² a'² + m2 l1 l2 a' b' + 1/2 m2 l2² b'²
    a, b, da, db, l1, l2, g = sp.symbols("a b da db l1 l2 g")
    T = half * (m1 + m2) * l1**2 * da**2 + m2 * l1 * l2 * da * db + half * m2 * l2**2 * db**2
    Pi = half * (m1 + m2) * g * l1 * a**2 + half * m2 * g * l2 * b**2
    eom = derive(T, Pi, 0, [a, b], [da, db])
    M_ref = sp.Matrix([[(m1 + m2) * l1**2, m2 * l1 * l2], [m2 * l1 * l2, m2 * l2**2]])
    assert sp.expand(eom.M - M_ref) == zero(2, 2)
    assert sp.expand(eom.C - sp.diag((m1 + m2) * g * l1, m2 * g * l2)) == zero(2, 2)


def test_body_on_two_springs_bounce_and_pitch():
    # front spring at x = +a (k1), rear at x = -b (k2); point motion z + x θ
    z, th, dz, dth, m, J, a, b = sp.symbols("z theta dz dtheta m J a b")
    T = half * m * dz**2 + half * J * dth**2
    Pi = half * k1 * (z + a * th) ** 2 + half * k2 * (z - b * th) ** 2
    R = half * c1 * (dz + a * dth) ** 2 + half * c2 * (dz - b * dth) ** 2
    eom = derive(T, Pi, R, [z, th], [dz, dth])
    assert eom.M == sp.Matrix([[m, 0], [0, J]])
    assert eom.C == sp.Matrix([[k1 + k2, k1 * a - k2 * b],
                               [k1 * a - k2 * b, k1 * a**2 + k2 * b**2]])
    assert eom.B == sp.Matrix([[c1 + c2, c1 * a - c2 * b],
                               [c1 * a - c2 * b, c1 * a**2 + c2 * b**2]])


def test_base_excited_quarter_car():
    zs, zu, vs, vu, h, hd = sp.symbols("zs zu vs vu h hd")
    ms, mu, ks, cs, kt, ct = sp.symbols("ms mu ks cs kt ct")
    T = half * ms * vs**2 + half * mu * vu**2
    Pi = half * ks * (zs - zu) ** 2 + half * kt * (zu - h) ** 2
    R = half * cs * (vs - vu) ** 2 + half * ct * (vu - hd) ** 2
    eom = derive(T, Pi, R, [zs, zu], [vs, vu], h=[h], hdot=[hd])
    assert eom.M == sp.Matrix([[ms, 0], [0, mu]])
    assert eom.C == sp.Matrix([[ks, -ks], [-ks, ks + kt]])
    assert eom.B == sp.Matrix([[cs, -cs], [-cs, cs + ct]])
    assert eom.Kh == sp.Matrix([[0], [kt]])
    assert eom.Bh == sp.Matrix([[0], [ct]])
    eq_s, eq_u = eom.equations()
    t = sp.Symbol("t")
    H = sp.Function("h")(t)
    assert sp.expand(eq_u.rhs - (kt * H + ct * H.diff(t))) == 0


def test_numbers_give_number_matrices():
    T = half * 2.0 * v1**2 + half * 3 * v2**2
    eom = derive(T, half * 10 * x1**2 + half * 4 * (x1 - x2) ** 2, 0, [x1, x2], [v1, v2])
    assert eom.M.free_symbols == set() and eom.C.free_symbols == set()
    assert [float(e) for e in eom.M] == [2.0, 0.0, 0.0, 3.0]
    assert eom.C == sp.Matrix([[14, -4], [-4, 4]])


def test_dynamicsymbols_are_accepted():
    q1, q2 = dynamicsymbols("q1 q2")
    h = dynamicsymbols("h")
    t = dynamicsymbols._t
    T = half * (m1 * q1.diff(t) ** 2 + m2 * q2.diff(t) ** 2)
    Pi = half * (k1 * (q1 - h) ** 2 + k2 * (q2 - q1) ** 2)
    R = half * (c1 * (q1.diff(t) - h.diff(t)) ** 2 + c2 * (q2.diff(t) - q1.diff(t)) ** 2)
    eom = derive(T, Pi, R, [q1, q2], h=[h])
    assert eom.C == sp.Matrix([[k1 + k2, -k2], [-k2, k2]])
    assert eom.B == sp.Matrix([[c1 + c2, -c2], [-c2, c2]])
    assert eom.Kh == sp.Matrix([[k1], [0]]) and eom.Bh == sp.Matrix([[c1], [0]])
    assert eom.qdot == (q1.diff(t), q2.diff(t)) and eom.t == t
    eq1 = eom.equations()[0]
    assert sp.expand(eq1.lhs - (m1 * q1.diff(t, 2) + (c1 + c2) * q1.diff(t) - c2 * q2.diff(t)
                                + (k1 + k2) * q1 - k2 * q2)) == 0
    assert sp.expand(eq1.rhs - (k1 * h + c1 * h.diff(t))) == 0


def test_terms_in_inputs_alone_and_constants_are_ignored():
    h, hd = sp.symbols("h hd")
    T = half * m1 * v1**2 + 7 * hd**2 + 3
    Pi = half * k1 * (x1 - h) ** 2 + 5 * h + 11
    R = half * c1 * (v1 - hd) ** 2
    eom = derive(T, Pi, R, [x1], [v1], h=[h], hdot=[hd])
    assert eom.C == sp.Matrix([[k1]]) and eom.Kh == sp.Matrix([[k1]])
    assert eom.B == sp.Matrix([[c1]]) and eom.Bh == sp.Matrix([[c1]])


# -- a third opinion: sympy's own LagrangesMethod ---------------------------------

def test_agrees_with_sympy_lagranges_method():
    zs, zu, th = dynamicsymbols("zs zu th")
    h = dynamicsymbols("h")
    t = dynamicsymbols._t
    ms, mu, J, ks, kt, a, kp = sp.symbols("ms mu J ks kt a kp")
    T = half * ms * zs.diff(t) ** 2 + half * J * th.diff(t) ** 2 + half * mu * zu.diff(t) ** 2
    Pi = (half * ks * (zs + a * th - zu) ** 2 + half * kt * (zu - h) ** 2
          + half * kp * (zs - a * th) ** 2)
    q = [zs, th, zu]
    lm = LagrangesMethod(T - Pi, q)
    lm.form_lagranges_equations()
    M_ref = lm.mass_matrix
    F = lm.forcing                       # = -(C q - Kh h)
    C_ref = -F.jacobian(q)
    Kh_ref = F.jacobian([h])
    eom = derive(T, Pi, 0, q, h=[h])
    assert sp.expand(eom.M - M_ref) == zero(3, 3)
    assert sp.expand(eom.C - C_ref) == zero(3, 3)
    assert sp.expand(eom.Kh - Kh_ref) == zero(3, 1)


def test_symbol_assumptions_are_kept():
    m, k = sp.symbols("m k", positive=True)
    eom = derive(half * m * v1**2, half * k * x1**2, 0, [x1], [v1])
    assert eom.M[0, 0] == m and eom.M[0, 0].is_positive
    assert eom.C[0, 0] == k and eom.C[0, 0].is_positive


# -- refusals ------------------------------------------------------------------

def test_cubic_spring_is_not_linear():
    T, Pi, R = chain()
    with pytest.raises(NotLinearError, match=r"Pi: must be quadratic.*x1\*\*4"):
        derive(T, Pi + k1 * x1**4 / 4, R, [x1, x2], [v1, v2])


def test_linear_term_of_pi_is_a_constant_force():
    # gravity m g x on the first mass: F = -dPi/dq = (-m1 g, 0); C, M, B unchanged
    g = sp.Symbol("g")
    T, Pi, R = chain()
    eom = derive(T, Pi + m1 * g * x1, R, [x1, x2], [v1, v2])
    plain = derive(T, Pi, R, [x1, x2], [v1, v2])
    assert eom.F == sp.Matrix([[-m1 * g], [0]])
    assert isinstance(eom.F, sp.ImmutableMatrix) and eom.F.shape == (2, 1)
    assert (eom.M, eom.B, eom.C) == (plain.M, plain.B, plain.C)
    assert plain.F == sp.zeros(2, 1)
    # the static deflection C q_s = F of the chain: both masses sag by m1 g / k1
    qs = eom.C.LUsolve(eom.F)
    assert sp.simplify(qs - sp.Matrix([-m1 * g / k1, -m1 * g / k1])) == sp.zeros(2, 1)
    # the equations carry F on the right-hand side
    t = sp.Symbol("t")
    eq1 = eom.equations()[0]
    assert sp.expand(eq1.rhs + m1 * g) == 0 and sp.Function("x1")(t) in eq1.lhs.atoms(
        sp.Function)


def test_linear_terms_of_r_and_t_are_refused():
    T, Pi, R = chain()
    with pytest.raises(NotLinearError, match=r"^R: a term linear in q' .*got term 3\*v2$"):
        derive(T, Pi, R + 3 * v2, [x1, x2], [v1, v2])
    with pytest.raises(KineticEnergyError,
                       match=r"^T: must be a quadratic form .*got term m1\*v1$"):
        derive(T + m1 * v1, Pi, R, [x1, x2], [v1, v2])


def test_nonpolynomial_energy_is_refused():
    th, om, m, g, L = sp.symbols("theta omega m g L")
    with pytest.raises(NotLinearError, match=r"got factor cos\(theta\) \(for smooth "
                                             r"energies use lagrange.linearize\)"):
        derive(half * m * L**2 * om**2, m * g * L * (1 - sp.cos(th)), 0, [th], [om])


def test_kinetic_energy_depending_on_q_is_refused():
    T, Pi, R = chain()
    with pytest.raises(KineticEnergyError, match="T: must not depend on the coordinates"):
        derive(T + half * m1 * x1 * v1**2, Pi, R, [x1, x2], [v1, v2])
    with pytest.raises(KineticEnergyError, match="T: must not depend on the coordinates"):
        derive(T + x2**2, Pi, R, [x1, x2], [v1, v2])


def test_kinetic_energy_coupling_input_rate_is_refused():
    h, hd = sp.symbols("h hd")
    T, Pi, R = chain()
    with pytest.raises(KineticEnergyError, match="need h''"):
        derive(T + m1 * v1 * hd, Pi, R, [x1, x2], [v1, v2], h=[h], hdot=[hd])


def test_potential_with_velocity_and_rayleigh_with_coordinate_are_refused():
    T, Pi, R = chain()
    with pytest.raises(EnergyFormError, match="Pi: must not depend on the velocities"):
        derive(T, Pi + k1 * x1 * v2, R, [x1, x2], [v1, v2])
    with pytest.raises(EnergyFormError, match="R: must not depend on the coordinates"):
        derive(T, Pi, R + c1 * x1 * v1, [x1, x2], [v1, v2])


def test_mass_matrix_not_positive_definite_numbers():
    with pytest.raises(MassMatrixError, match="positive definite"):
        derive(half * 1.0 * v1**2 + 3.0 * v1 * v2 + half * v2**2, half * x1**2 + half * x2**2,
               0, [x1, x2], [v1, v2])
    with pytest.raises(MassMatrixError, match="positive definite"):
        derive(-half * v1**2, half * x1**2, 0, [x1], [v1])


def test_mass_matrix_not_positive_definite_for_positive_symbols():
    # M = [[m, 2m], [2m, m]]: det = -3 m² < 0 for every m > 0
    T = half * m1 * (v1**2 + v2**2) + 2 * m1 * v1 * v2
    with pytest.raises(MassMatrixError, match="leading principal minor 2"):
        derive(T, half * k1 * (x1**2 + x2**2), 0, [x1, x2], [v1, v2])


def test_mass_check_from_the_terms_equals_the_check_through_sympy():
    """The fast evaluation of M (floats from the terms) draws and decides as xreplace does."""
    from lagrange.engine import _check_mass

    # indefinite for some draws only: M = [[m1, 1.2 m2], [1.2 m2, m1 + c1]] with symbols
    T = half * m1 * v1**2 + sp.Rational(6, 5) * m2 * v1 * v2 + half * (m1 + c1) * v2**2
    with pytest.raises(MassMatrixError) as fast:
        derive(T, half * k1 * (x1**2 + x2**2), 0, [x1, x2], [v1, v2])
    M = sp.Matrix([[m1, sp.Rational(6, 5) * m2], [sp.Rational(6, 5) * m2, m1 + c1]])
    with pytest.raises(MassMatrixError) as slow:
        _check_mass(M, (x1, x2))
    assert str(fast.value) == str(slow.value)
    assert " at {'c1': " in str(fast.value)


def test_coordinate_without_inertia_is_refused():
    with pytest.raises(MassMatrixError, match="x2 has no inertia"):
        derive(half * m1 * v1**2, half * k1 * (x1 - x2) ** 2, 0, [x1, x2], [v1, v2])


def test_bad_coordinates():
    T, Pi, R = chain()
    with pytest.raises(CoordinateError, match="qdot: required"):
        derive(T, Pi, R, [x1, x2])
    with pytest.raises(CoordinateError, match="qdot: one rate per q"):
        derive(T, Pi, R, [x1, x2], [v1])
    with pytest.raises(CoordinateError, match="twice"):
        derive(T, Pi, R, [x1, x2], [v1, x1])
    with pytest.raises(CoordinateError, match="at least one"):
        derive(T, Pi, R, [], [])
    with pytest.raises(CoordinateError, match="must be sympy Symbols"):
        derive(T, Pi, R, [x1, x2 + 1], [v1, v2])
    q1 = dynamicsymbols("q1")
    with pytest.raises(CoordinateError, match="time derivatives"):
        derive(T, Pi, R, [q1], [v1])


def test_energy_must_be_an_expression_not_text():
    with pytest.raises(LagrangeError, match="T: must be a sympy expression"):
        derive("m1*v1**2/2", half * k1 * x1**2, 0, [x1], [v1])


def test_every_refusal_is_a_value_error():
    for cls in (CoordinateError, NotLinearError, KineticEnergyError, EnergyFormError,
                MassMatrixError):
        assert issubclass(cls, ValueError)


def test_non_commutative_parameters_are_refused():
    # the expander keeps a term's parameters sorted, which would merge K*L with L*K
    K, L = sp.symbols("K L", commutative=False)
    with pytest.raises(LagrangeError, match="^Pi: .*commutative.*non-commutative K$"):
        derive(half * m1 * v1**2, half * (K * L + L * K) * x1**2, 0, [x1], [v1])


def test_unknown_time_function_is_refused():
    q1 = dynamicsymbols("q1")
    f = dynamicsymbols("f")
    t = dynamicsymbols._t
    with pytest.raises(LagrangeError, match="neither a coordinate"):
        derive(half * m1 * q1.diff(t) ** 2, half * k1 * (q1 - f) ** 2, 0, [q1])


# -- the polynomial reader -------------------------------------------------------

def test_fast_coefficient_builder_is_sympys_canonical_form():
    from fractions import Fraction

    from lagrange.polynomial import BuildCache, _build_fast, _shortcut_ok, build

    assert _shortcut_ok()
    a, b, c, d = sp.symbols("a b c d")
    params = [d, b, a, c]
    terms = {(0, 1): Fraction(1, 2), (2, 2, 3): -3, (): 4, (1,): 1, (0, 0, 1, 3): 2.25,
             (3,): Fraction(-7, 5)}
    slow = sp.Add(*[sp.Mul(n if not isinstance(n, Fraction) else sp.Rational(n.numerator,
                                                                             n.denominator),
                           *[params[i] for i in key]) for key, n in terms.items()])
    fast = _build_fast(list(terms.items()), params, BuildCache())
    assert fast == slow and fast.args == slow.args
    assert build({(0,): 0}, params) == 0


_POOL = (sp.symbols("a b c B a1 a10 a2 x_{1} k_{t1} m") + (sp.Symbol("a", positive=True),
         sp.Symbol("b", real=True), sp.Symbol("z", nonnegative=True), sp.Dummy("d")))


@st.composite
def _coefficient_terms(draw):
    """``{param ids: number}`` over a few symbols of the pool, as an energy coefficient."""
    params = draw(st.lists(st.sampled_from(_POOL), min_size=1, max_size=6, unique=True))
    number = st.one_of(
        st.integers(-4, 4).filter(bool),
        st.fractions(min_value=-3, max_value=3, max_denominator=6).filter(bool),
        st.sampled_from([1.0, -1.0, 0.5, 2.25, -1e-3, 3.0]),
    )
    key = st.lists(st.integers(0, len(params) - 1), max_size=4).map(lambda k: tuple(sorted(k)))
    terms = draw(st.dictionaries(key, number, min_size=1, max_size=8))
    return terms, params


@settings(max_examples=300)
@given(_coefficient_terms())
def test_fast_builder_matches_add_and_mul_on_random_coefficients(data):
    # the sort keys of lagrange.polynomial must order terms exactly as Basic.compare
    from fractions import Fraction

    from lagrange.polynomial import BuildCache, _build_fast

    terms, params = data

    def number(n):
        return sp.Rational(n.numerator, n.denominator) if isinstance(n, Fraction) else n

    slow = sp.Add(*[sp.Mul(number(n), *[params[i] for i in key]) for key, n in terms.items()])
    cache = BuildCache()
    fast = _build_fast(list(terms.items()), params, cache)
    assert fast == slow
    assert sp.srepr(fast) == sp.srepr(slow)
    # and again from a warm cache, as inside one derive
    assert sp.srepr(_build_fast(list(terms.items()), params, cache)) == sp.srepr(slow)


_X = sp.symbols("x0:3")
_V = sp.symbols("v0:3")
_H = sp.symbols("h0:2")
_HD = sp.symbols("hd0:2")


@st.composite
def _energy(draw, variables):
    """Sum of number * parameter * (linear form)**2, the forms with nested scaled sums."""
    number = st.one_of(st.sampled_from([1, -1, 2, -3, 5, 10**20]).map(sp.Integer),
                       st.tuples(st.sampled_from([1, -1, 3, 7]), st.sampled_from([2, 3, 4, 6]))
                       .map(lambda pq: sp.Rational(*pq)))
    param = st.sampled_from(_POOL)

    def coefficient():
        c = draw(number)
        for p in draw(st.lists(param, max_size=2)):
            c = c * p
        if draw(st.booleans()):
            c = c * (draw(param) + draw(number))          # a sum among the parameters
        return c

    def linear():
        e = 0
        for _ in range(draw(st.integers(1, 3))):
            t = coefficient() * draw(st.sampled_from(variables))
            if draw(st.booleans()):
                t = draw(number) * (t + coefficient() * draw(st.sampled_from(variables)))
            e = e + t
        return e

    return sum(draw(number) * draw(param) * linear() ** 2
               for _ in range(draw(st.integers(1, 3))))


@settings(max_examples=60, deadline=None)
@given(_energy(_X + _H), _energy(_V + _HD))
def test_matrices_are_sympys_own_second_derivatives(Pi, R):
    """derive equals expand(diff(...)) entry by entry, structurally (srepr), exact numbers."""
    T = sum(sp.Rational(1, 2) * m * v**2 for m, v in zip(sp.symbols("m0:3"), _V, strict=True))
    eom = derive(T, Pi, R, _X, _V, h=_H, hdot=_HD)

    def ref(E, a, b, sign=1):
        return sp.Matrix(len(a), len(b), lambda i, j: sp.expand(sign * sp.diff(E, a[i], b[j])))

    for got, want in ((eom.C, ref(Pi, _X, _X)), (eom.B, ref(R, _V, _V)),
                      (eom.Kh, ref(Pi, _X, _H, -1)), (eom.Bh, ref(R, _V, _HD, -1)),
                      (eom.M, ref(T, _V, _V))):
        for g, w in zip(got, want, strict=True):
            assert sp.srepr(g) == sp.srepr(w)


def test_numbers_that_are_not_doubles_stay_exact():
    # a 30-digit Float keeps its digits, 1e-400 is not rounded to 0; both as sympy computes them
    for f in (sp.Float("0.1", 30), sp.Float("1e-400")):
        eom = derive(half * m1 * v1**2, f * k1 * x1**2, 0, [x1], [v1])
        assert sp.srepr(eom.C[0, 0]) == sp.srepr(sp.expand(sp.diff(f * k1 * x1**2, x1, 2)))
    with pytest.raises(LagrangeError, match="^Pi: a product .* overflows double precision"):
        derive(half * m1 * v1**2, sp.Integer(10)**400 * k1 * (sp.Float(0.5) * x1 + k1 * x1)**2,
               0, [x1], [v1])


def test_without_the_private_sympy_shortcut_the_results_are_the_same(monkeypatch):
    """If sympy moves the private names the fast builder needs, derive uses Add/Mul."""
    import lagrange.polynomial as poly

    fast = derive(*chain(), [x1, x2], [v1, v2])
    monkeypatch.setattr(poly, "_SHORTCUT", [])
    monkeypatch.setattr(poly, "_class_key", lambda cls: (_ for _ in ()).throw(ImportError))
    assert poly._shortcut_ok() is False
    slow = derive(*chain(), [x1, x2], [v1, v2])
    for a, b in zip((fast.M, fast.B, fast.C), (slow.M, slow.B, slow.C), strict=True):
        assert sp.srepr(a) == sp.srepr(b)


def test_energies_with_opaque_parameter_factors():
    # 1/l and sqrt(2) are parameters that are not symbols: the slow path builds them
    L = sp.Symbol("L")
    T = half * m1 * v1**2
    Pi = half * (k1 / L) * (x1 - sp.sqrt(2) * L * x1 / 2) ** 2
    eom = derive(T, Pi, 0, [x1], [v1])
    ref = sp.expand(sp.diff(Pi, x1, 2))
    assert sp.expand(eom.C[0, 0] - ref) == 0

