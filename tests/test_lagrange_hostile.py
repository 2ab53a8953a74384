"""Hostile numbers (issue 12): nan, infinities, complex numbers, overflows in an energy."""

import math

import pytest
import sympy as sp

from lagrange import NUMERIC, InvalidNumberError, LagrangeError, derive, linearize

half = sp.Rational(1, 2)
x, y, v, w, h, hd = sp.symbols("x y v w h hd")
m, k, c = sp.symbols("m k c")


def system(T=0, Pi=0, R=0):
    """A two-mass system with extra terms added to T, Pi or R."""
    return (half * m * (v**2 + w**2) + T, half * k * (x**2 + (x - y) ** 2) + Pi,
            half * c * (v - hd) ** 2 + R)


HOSTILE = [sp.nan, sp.oo, -sp.oo, sp.zoo, sp.I, 1 + 2j, float("nan"), float("inf"),
           sp.Float("1e400"), 3 + sp.I]


@pytest.mark.parametrize("bad", HOSTILE, ids=str)
@pytest.mark.parametrize("where", ["T", "Pi", "R"])
def test_hostile_number_in_an_energy_is_refused_with_its_term(bad, where):
    terms = {"T": bad * m * v * w, "Pi": bad * k * x * y, "R": bad * c * v**2}
    T, Pi, R = system(**{where: terms[where]})
    for fn in (derive, linearize):
        with pytest.raises(InvalidNumberError, match=f"^{where}: ") as err:
            fn(T, Pi, R, [x, y], [v, w], h=[h], hdot=[hd])
        shown = str(err.value)
        # the message names the offending term (or the energy that sympy collapsed to nan)
        assert "term" in shown or "nan" in shown


@pytest.mark.parametrize("bad", [sp.nan, sp.I, sp.zoo, float("inf")], ids=str)
def test_hostile_number_in_a_term_that_does_not_enter_the_equations(bad):
    # a term in the inputs alone is ignored, but nan there is still refused
    T, Pi, R = system(Pi=bad * h**2 + 0 * x)
    with pytest.raises(InvalidNumberError, match="^Pi: "):
        derive(T, Pi, R, [x, y], [v, w], h=[h], hdot=[hd])


def test_hostile_number_inside_a_function_and_in_the_point():
    T, Pi, R = system(Pi=k * sp.cos(sp.I * x + 1))
    with pytest.raises(LagrangeError, match="^Pi: "):
        linearize(T, Pi, R, [x, y], [v, w], h=[h], hdot=[hd])
    T, Pi, R = system()
    for point in (sp.nan, sp.oo, sp.I):
        with pytest.raises(InvalidNumberError, match="^about: "):
            linearize(T, Pi, R, [x, y], [v, w], h=[h], hdot=[hd], about=[point, 0])


def test_floats_that_overflow_in_products():
    # sympy multiplies Floats without overflow: 1e200 * (1e200)**2 is a Float beyond double
    T, Pi, R = system(Pi=1e200 * k * (1e200 * x) ** 2)
    with pytest.raises(InvalidNumberError, match=r"^Pi: must hold numbers within double range"):
        derive(T, Pi, R, [x, y], [v, w], h=[h], hdot=[hd])
    # the expander's own float products: 1e200 * 1e200 inside one term
    T, Pi, R = system(Pi=1e200 * x * (1e200 * x + y))
    with pytest.raises(InvalidNumberError, match=r"^Pi: a float coefficient overflows .*x\*\*2"):
        derive(T, Pi, R, [x, y], [v, w], h=[h], hdot=[hd])
    # doubling a diagonal coefficient of 1.5e308
    T, Pi, R = system(Pi=1.5e308 * x**2)
    with pytest.raises(InvalidNumberError, match=r"overflows"):
        derive(T, Pi, R, [x, y], [v, w], h=[h], hdot=[hd])


def test_large_exact_numbers_are_fine():
    # exact integers do not overflow: 10**400 stays exact
    T, Pi, R = system(Pi=sp.Integer(10) ** 400 * k * x**2)
    eom = derive(T, Pi, R, [x, y], [v, w], h=[h], hdot=[hd])
    assert eom.C[0, 0] == 2 * k + 2 * sp.Integer(10) ** 400 * k


# -- the numeric algebra ------------------------------------------------------------------

def numeric(extra=None, where="Pi"):
    ns = NUMERIC
    X, Y = ns.variables(["x", "y"])
    V, W = ns.variables(["v", "w"])
    H, HD = ns.variables(["h"]), ns.variables(["hd"])
    T = ns.half * 2.0 * (V**2 + W**2)
    Pi = ns.half * 3.0 * (X**2 + (X - Y) ** 2)
    R = ns.half * 0.5 * (V - HD[0]) ** 2
    parts = {"T": T, "Pi": Pi, "R": R}
    if extra is not None:
        parts[where] = parts[where] + extra(X, Y, V, W, H[0])
    return parts["T"], parts["Pi"], parts["R"], [X, Y], [V, W], H, HD


@pytest.mark.parametrize("bad", [math.nan, math.inf, -math.inf])
@pytest.mark.parametrize("where, term", [
    ("T", lambda b, X, Y, V, W, H: b * V * W),
    ("Pi", lambda b, X, Y, V, W, H: b * X * Y),
    ("Pi", lambda b, X, Y, V, W, H: b * X),
    ("Pi", lambda b, X, Y, V, W, H: b * H**2),      # in the inputs alone: still refused
    ("R", lambda b, X, Y, V, W, H: b * V**2),
])
def test_numeric_nan_and_infinities_are_refused_in_derive(bad, where, term):
    T, Pi, R, q, qd, hh, hhd = numeric(lambda *a: term(bad, *a), where)
    for fn in (derive, linearize):
        with pytest.raises(InvalidNumberError, match=f"^{where}: coefficients must be finite"
                                                     r".*got term"):
            fn(T, Pi, R, q, qd, h=hh, hdot=hhd)


def test_numeric_overflow_in_parameter_products_is_refused():
    T, Pi, R, q, qd, hh, hhd = numeric(lambda X, Y, V, W, H: (1e200 * 1e200) * X**2)
    with pytest.raises(InvalidNumberError, match=r"^Pi: coefficients must be finite"):
        derive(T, Pi, R, q, qd, h=hh, hdot=hhd)
    T, Pi, R, q, qd, hh, hhd = numeric(lambda X, Y, V, W, H: 1e200 * (1e200 * X) ** 2)
    with pytest.raises(InvalidNumberError, match=r"x\*\*2"):
        derive(T, Pi, R, q, qd, h=hh, hdot=hhd)


def test_numeric_complex_and_non_numbers_are_refused_at_once():
    ns = NUMERIC
    X, = ns.variables(["x"])
    for bad in (1 + 2j, complex(0, 1)):
        with pytest.raises(InvalidNumberError, match="must be real"):
            bad * X
        with pytest.raises(InvalidNumberError, match="must be real"):
            X + bad
    with pytest.raises(LagrangeError, match="must be a real number or a numeric variable"):
        sp.Symbol("k") * X
    with pytest.raises(InvalidNumberError, match="within double range"):
        10**400 * X
    with pytest.raises(InvalidNumberError, match=r"sqrt\(-1.0\) is not a real number"):
        ns.sqrt(-1.0)
    with pytest.raises(InvalidNumberError, match=r"must be finite"):
        ns.variables(["x"], at=[math.nan])
