"""The numeric algebra: energies written once, derived through sympy and through jets."""

import subprocess
import sys

import numpy as np
import pytest
import sympy as sp
from hypothesis import assume, given, settings
from hypothesis import strategies as st

import lagrange
from lagrange import (
    NUMERIC,
    SYMBOLIC,
    CoordinateError,
    EnergyFormError,
    KineticEnergyError,
    LagrangeError,
    MasslessError,
    MassMatrixError,
    NotLinearError,
    NotSmoothError,
    derive,
    linearize,
)

KEYS = ("M", "B", "C", "Kh", "Bh", "F")


def as_float(A):
    return np.array(sp.Matrix(A).tolist(), dtype=float).reshape(sp.Matrix(A).shape)


def assert_same(num, sym, rtol=1e-12):
    """Every matrix of two LinearEOM equal to round-off, relative to each matrix's scale."""
    for key in KEYS:
        a, b = getattr(num, key), as_float(getattr(sym, key))
        assert isinstance(a, np.ndarray) and a.dtype == float, key
        assert a.shape == b.shape, key
        scale = max(np.abs(b).max(initial=0.0), 1e-300)
        np.testing.assert_allclose(a, b, rtol=rtol, atol=rtol * scale, err_msg=key)


def variables(ns, n, nh):
    q = ns.variables([f"x{i}" for i in range(n)])
    qd = ns.variables([f"v{i}" for i in range(n)])
    h = ns.variables([f"h{i}" for i in range(nh)])
    hd = ns.variables([f"hd{i}" for i in range(nh)])
    return q, qd, h, hd


# -- one writer, two algebras --------------------------------------------------------

def quarter_car(ns, p, q, qd, h, hd, *, gravity=True):
    """Body and wheel on a spring and a tire, under gravity (p: dict of parameters)."""
    (zs, zu), (vs, vu), (r,), (rd,) = q, qd, h, hd
    T = ns.sum([ns.half * p["ms"] * vs**2, ns.half * p["mu"] * vu**2])
    Pi = ns.sum([ns.half * p["ks"] * (zs - zu) ** 2, ns.half * p["kt"] * (zu - r) ** 2]
                + ([p["ms"] * p["g"] * zs, p["mu"] * p["g"] * zu] if gravity else []))
    R = ns.sum([ns.half * p["cs"] * (vs - vu) ** 2, ns.half * p["ct"] * (vu - rd) ** 2])
    return T, Pi, R


QC = {"ms": 400.0, "mu": 45.0, "ks": 2.2e4, "kt": 1.9e5, "cs": 1500.0, "ct": 80.0,
      "g": 9.80665}


def test_quarter_car_numeric_equals_symbolic():
    qn = variables(NUMERIC, 2, 1)
    eom = derive(*quarter_car(NUMERIC, QC, *qn), *qn[:2], h=qn[2], hdot=qn[3])
    qs = variables(SYMBOLIC, 2, 1)
    sym = derive(*quarter_car(SYMBOLIC, {k: sp.Float(v) for k, v in QC.items()}, *qs),
                 *qs[:2], h=qs[2], hdot=qs[3])
    assert_same(eom, sym)
    assert eom.F.shape == (2, 1)
    np.testing.assert_allclose(eom.F[:, 0], [-400.0 * 9.80665, -45.0 * 9.80665], rtol=1e-15)
    np.testing.assert_array_equal(eom.C, [[2.2e4, -2.2e4], [-2.2e4, 2.2e4 + 1.9e5]])
    assert eom.q == qn[0] and eom.h == qn[2] and eom.recovery is None


def test_symbols_then_numbers_equal_the_numeric_path():
    qs = variables(SYMBOLIC, 2, 1)
    P = {k: sp.Symbol(k) for k in QC}
    sym = derive(*quarter_car(SYMBOLIC, P, *qs), *qs[:2], h=qs[2], hdot=qs[3])
    at = {P[k]: v for k, v in QC.items()}
    qn = variables(NUMERIC, 2, 1)
    num = derive(*quarter_car(NUMERIC, QC, *qn), *qn[:2], h=qn[2], hdot=qn[3])
    for key in KEYS:
        np.testing.assert_allclose(getattr(num, key), as_float(getattr(sym, key).xreplace(at)),
                                   rtol=1e-14)


def test_numeric_massless_condensation_is_eq_1():
    ns = NUMERIC
    (zs, y), (vs, vy), (r,), (rd,) = variables(ns, 2, 1)
    cr, cg, ks, m, g = 3.0e4, 2.5e5, 1800.0, 450.0, 9.81
    T = ns.half * m * vs**2
    Pi = ns.sum([ns.half * cr * (0.8 * (y - zs)) ** 2, ns.half * cg * (y - r) ** 2, m * g * zs,
                 -120.0 * y])
    R = ns.half * ks * (vs - rd) ** 2
    eom = derive(T, Pi, R, [zs, y], [vs, vy], h=[r], hdot=[rd], massless=[y])
    series = cr * 0.64 * cg / (cr * 0.64 + cg)
    np.testing.assert_allclose(eom.C, [[series]], rtol=1e-14)
    np.testing.assert_allclose(eom.Kh, [[series]], rtol=1e-14)
    np.testing.assert_allclose(eom.F, [[-m * g + 120.0 * cr * 0.64 / (cr * 0.64 + cg)]],
                               rtol=1e-14)
    rec = eom.recovery
    assert rec.y == (y,) and rec.q == (zs,)
    # recovery against a direct solve of dPi/dy = 0 at a state
    zs0, r0 = 0.013, -0.004
    y0 = (cr * 0.64 * zs0 + cg * r0 + 120.0) / (cr * 0.64 + cg)
    np.testing.assert_allclose(rec([zs0], [r0]), [y0], rtol=1e-14)
    assert eom.M.shape == (1, 1) and eom.Bh.shape == (1, 1)


def xy(ns):
    """Coordinates x, y, rates v, w, an input hd0 with rate hd0 (names as in the messages)."""
    return (ns.variables(["x", "y"]), ns.variables(["v", "w"]), ns.variables(["h0"]),
            ns.variables(["hd0"]))


def test_numeric_refusals_mirror_the_symbolic_ones():
    ns = NUMERIC
    (x, y), (v, w), (r,), (rd,) = xy(ns)
    T = ns.half * 2.0 * (v**2 + w**2)
    Pi = ns.half * 3.0 * (x**2 + y**2)
    q, qd = [x, y], [v, w]
    cases = [
        (NotLinearError, r"^Pi: must be quadratic .*degree 3 or more in x$", T, Pi + x**3, 0.0),
        (NotLinearError, r"^Pi: must be quadratic .*in x, y$", T, Pi + x * y * x, 0.0),
        (NotLinearError, r"^Pi: must be a polynomial .*cos\(an expression in y\).*linearize",
         T, Pi + ns.cos(y), 0.0),
        (KineticEnergyError, r"^T: must not depend on the coordinates q, got term 1\*x\*v$",
         T + x * v, Pi, 0.0),
        (KineticEnergyError, r"^T: must be a quadratic form .*got term 5\*w$", T + 5.0 * w, Pi,
         0.0),
        (KineticEnergyError, r"need h''\), got term 1\*v\*hd0$", T + v * rd, Pi, 0.0),
        (EnergyFormError, r"^Pi: must not depend on the velocities .*got term 1\*y\*w$",
         T, Pi + y * w, 0.0),
        (EnergyFormError, r"^R: must not depend on the coordinates .*got term 1\*x\*v$",
         T, Pi, x * v),
        (NotLinearError, r"^R: a term linear in q' .*got term 3\*w$", T, Pi, 3.0 * w),
        (MassMatrixError, r"^M: must be positive definite", T + 5.0 * v * w, Pi, 0.0),
        (MassMatrixError, r"^M: coordinate y has no inertia", ns.half * v**2, Pi, 0.0),
    ]
    for cls, msg, TT, PP, RR in cases:
        with pytest.raises(cls, match=msg):
            derive(TT, PP, RR, q, qd, h=[r], hdot=[rd])
    # linearize accepts what was truncated, not what is not smooth
    linearize(T, Pi + ns.cos(y) + x**3, 0.0, q, qd, h=[r], hdot=[rd])
    with pytest.raises(NotSmoothError, match=r"^Pi: sqrt\(an expression in x\) is not twice"):
        linearize(T, Pi + ns.sqrt(x), 0.0, q, qd, h=[r], hdot=[rd])
    with pytest.raises(NotSmoothError, match=r"not real at -1.0"):
        linearize(T, Pi + ns.sqrt(x - 1.0), 0.0, q, qd, h=[r], hdot=[rd])


def test_numeric_massless_refusals():
    ns = NUMERIC
    (x, y), (v, w), (r,), (rd,) = xy(ns)
    T = ns.half * 2.0 * v**2
    Pi = ns.half * 3.0 * (x - y) ** 2 + ns.half * 5.0 * (y - r) ** 2
    args = ([x, y], [v, w])
    with pytest.raises(MasslessError, match=r"^massless: coordinate y has inertia .*0.5\*w\*\*2"):
        derive(T + ns.half * w**2, Pi, 0.0, *args, h=[r], hdot=[rd], massless=[y])
    with pytest.raises(MasslessError, match=r"coordinate y has damping .*got term -7\*w\*hd0"):
        derive(T, Pi, -7.0 * w * rd, *args, h=[r], hdot=[rd], massless=[y])
    with pytest.raises(MasslessError, match=r"coordinate y has no stiffness"):
        derive(T, ns.half * x**2, 0.0, *args, h=[r], hdot=[rd], massless=[y])
    z, = ns.variables(["z"])
    zd, = ns.variables(["zd"])
    with pytest.raises(MasslessError, match=r"C_yy of \['y', 'z'\] must be regular"):
        derive(T, ns.half * x**2 + ns.half * 4.0 * (y - z) ** 2, 0.0, [x, y, z], [v, w, zd],
               massless=[y, z])
    with pytest.raises(CoordinateError, match="massless: each must be one of the coordinates"):
        derive(T, Pi, 0.0, *args, h=[r], hdot=[rd], massless=[r])


def test_bad_numeric_variables():
    ns = NUMERIC
    (x, _), (v, _), _, _ = xy(ns)
    T, Pi = ns.half * v**2, ns.half * x**2
    with pytest.raises(CoordinateError, match="qdot: required"):
        derive(T, Pi, 0.0, [x])
    with pytest.raises(CoordinateError, match="each variable once"):
        derive(T, Pi, 0.0, [x], [x])
    with pytest.raises(CoordinateError, match="must be variables of one algebra"):
        derive(T, Pi, 0.0, [x], [sp.Symbol("v")])
    other, = ns.variables(["other"])
    with pytest.raises(LagrangeError, match="^Pi: depends on a variable that is not among q"):
        derive(T, Pi + other * x, 0.0, [x], [v])
    with pytest.raises(LagrangeError, match="^Pi: must be a real number"):
        derive(T, "x**2", 0.0, [x], [v])
    moved, = ns.variables(["moved'"], at=[1.0])
    with pytest.raises(CoordinateError, match=r"qdot: the rates and inputs are expanded about 0"):
        derive(ns.half * moved**2, Pi, 0.0, [x], [moved])
    with pytest.raises(CoordinateError, match=r"about\[x\]: numeric energies are expanded where"):
        linearize(T, Pi, 0.0, [x], [v], about=[0.5])
    with pytest.raises(CoordinateError, match="at: one value per variable"):
        ns.variables(["a", "b"], at=[1.0])
    with pytest.raises(CoordinateError, match="at: sympy variables carry no point"):
        SYMBOLIC.variables(["a"], at=[1.0])


def test_numeric_derive_does_not_import_sympy():
    code = ("import sys, lagrange as L\n"
            "ns = L.NUMERIC\n"
            "(x, y), (v, w) = ns.variables(['x', 'y']), ns.variables(['v', 'w'])\n"
            "T = ns.sum([ns.half * 2.0 * v**2, ns.half * w**2])\n"
            "Pi = ns.sum([ns.half * 3.0 * (x - y)**2, ns.half * x**2, 9.81 * y])\n"
            "e = L.derive(T, Pi, ns.half * (v - w)**2, [x, y], [v, w], massless=None)\n"
            "e = L.linearize(T, Pi + ns.cos(x), 0.0, [x, y], [v, w])\n"
            "assert 'sympy' not in sys.modules, 'sympy imported'\n"
            "print(e.C.tolist())\n")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         check=False)
    assert out.returncode == 0, out.stderr
    assert out.stdout.strip() == "[[3.0, -3.0], [-3.0, 3.0]]"


# -- random energies through both algebras ---------------------------------------------------

@st.composite
def systems(draw):
    """A random small linear system: sizes, and energies as data for :func:`write`."""
    n = draw(st.integers(1, 3))
    nh = draw(st.integers(0, 2))
    value = st.floats(0.25, 4.0)
    coef = st.sampled_from([1.0, -1.0, 0.5, 2.0, -0.3, 1.7])

    def forms(pool, count):
        return [(draw(value), [(draw(st.sampled_from(pool)), draw(coef))
                               for _ in range(draw(st.integers(1, 3)))])
                for _ in range(count)]

    coords = [("q", i) for i in range(n)]
    inputs = [("h", i) for i in range(nh)]
    spec = {
        "n": n, "nh": nh,
        "masses": [draw(value) for _ in range(n)],
        "coupling": draw(st.floats(-0.2, 0.2)),
        "Pi": forms(coords + inputs, draw(st.integers(1, 4))),
        "R": forms([("qd", i) for i in range(n)] + [("hd", i) for i in range(nh)],
                   draw(st.integers(0, 3))),
        "linear": [(draw(st.sampled_from(coords)), draw(st.floats(-5, 5)))
                   for _ in range(draw(st.integers(0, 2)))],
        "smooth": [(draw(st.sampled_from(["sin", "cos", "sqrt", "exp", "atan2"])),
                    draw(st.sampled_from(coords)), draw(value))
                   for _ in range(draw(st.integers(0, 3)))],
        "point": [draw(st.floats(-0.5, 0.5)) for _ in range(n)],
    }
    return spec


def write(ns, spec, number, q, qd, h, hd, *, smooth=False):
    """The energies of `spec` in algebra `ns`; `number` turns a float into a parameter."""
    var = {"q": q, "qd": qd, "h": h, "hd": hd}

    def lin(terms):
        return ns.sum([number(c) * var[kind][i] for (kind, i), c in terms])

    T = [ns.half * number(mass) * v**2 for mass, v in zip(spec["masses"], qd, strict=True)]
    if len(qd) > 1:
        T.append(number(spec["coupling"]) * qd[0] * qd[1])
    Pi = [ns.half * number(k) * lin(terms) ** 2 for k, terms in spec["Pi"]]
    Pi += [number(f) * var[kind][i] for (kind, i), f in spec["linear"]]
    if smooth:
        for fn, (kind, i), k in spec["smooth"]:
            x, a = var[kind][i], number(k)
            arg = {"sin": lambda x, a: ns.sin(a * x), "cos": lambda x, a: ns.cos(x + 0.3),
                   "sqrt": lambda x, a: ns.sqrt(a + x * x), "exp": lambda x, a: ns.exp(-x),
                   "atan2": lambda x, a: ns.atan2(x + 0.2, a + x)}[fn](x, a)
            Pi.append(a * arg + ns.half * arg * arg)
    R = [ns.half * number(k) * lin(terms) ** 2 for k, terms in spec["R"]]
    return ns.sum(T), ns.sum(Pi), ns.sum(R) if R else 0


def _both(spec, fn, smooth=False):
    """`fn` (derive or linearize) on the energies of `spec`, numeric and with sympy Floats."""
    n, nh = spec["n"], spec["nh"]
    qn = variables(NUMERIC, n, nh)
    qs = variables(SYMBOLIC, n, nh)
    kw_n, kw_s = {}, {}
    if fn is linearize:     # the numeric point is where the variables are made
        qn = (NUMERIC.variables([f"x{i}" for i in range(n)], at=spec["point"]),) + qn[1:]
        kw_n = {"about": spec["point"]}
        kw_s = {"about": [sp.Float(a) for a in spec["point"]]}
    num = fn(*write(NUMERIC, spec, float, *qn, smooth=smooth), qn[0], qn[1], h=qn[2],
             hdot=qn[3], **kw_n)
    sym = fn(*write(SYMBOLIC, spec, sp.Float, *qs, smooth=smooth), qs[0], qs[1], h=qs[2],
             hdot=qs[3], **kw_s)
    return num, sym


def _positive_mass(spec):
    masses = spec["masses"]
    return len(masses) < 2 or masses[0] * masses[1] > spec["coupling"] ** 2


@settings(max_examples=60, deadline=None)
@given(systems())
def test_random_quadratic_energies_give_the_same_matrices(spec):
    assume(_positive_mass(spec))
    num, sym = _both(spec, derive)
    assert_same(num, sym)


@settings(max_examples=40, deadline=None)
@given(systems())
def test_random_smooth_energies_linearise_the_same(spec):
    assume(_positive_mass(spec))
    num, sym = _both(spec, linearize, smooth=True)
    assert_same(num, sym, rtol=1e-11)


def test_generic_writer_with_both_algebras_matches_hand_values():
    # one spec worked by hand: Pi = 1/2*2*(x0 - 0.5 h0)^2 + 3 x0, T = 1/2*4 v0^2
    spec = {"n": 1, "nh": 1, "masses": [4.0], "coupling": 0.0,
            "Pi": [(2.0, [(("q", 0), 1.0), (("h", 0), -0.5)])], "R": [], "linear": [
                (("q", 0), 3.0)], "smooth": [], "point": [0.0]}
    num, sym = _both(spec, derive)
    np.testing.assert_array_equal(num.M, [[4.0]])
    np.testing.assert_array_equal(num.C, [[2.0]])
    np.testing.assert_array_equal(num.Kh, [[1.0]])
    np.testing.assert_array_equal(num.F, [[-3.0]])
    assert_same(num, sym)


# -- the jets themselves --------------------------------------------------------------------

def test_jet_functions_against_sympy_derivatives():
    ns = NUMERIC
    x0, y0 = 0.3, -0.7
    x, y = ns.variables(["x", "y"], at=[x0, y0])
    X, Y = sp.symbols("x y")
    cases = [(ns.sin(2.0 * x + y), sp.sin(2 * X + Y)), (ns.cos(x * y), sp.cos(X * Y)),
             (ns.sqrt(1.0 + x * x + y), sp.sqrt(1 + X**2 + Y)), (ns.exp(x - y), sp.exp(X - Y)),
             (ns.log(2.0 + x), sp.log(2 + X)), (ns.atan2(y, x), sp.atan2(Y, X)),
             (ns.tan(x), sp.tan(X)), (ns.atan(y), sp.atan(Y)), (ns.asin(x), sp.asin(X)),
             (ns.acos(x * 0.5), sp.acos(X / 2)), (x**2.5, X**2.5), (1.0 / (x - 2.0), 1 / (X - 2)),
             (y**-2, Y**-2), (2.0**x, 2**X), ((x + 1.0) ** y, (X + 1) ** Y), (x / y, X / Y)]
    for jet, expr in cases:
        at = {X: x0, Y: y0}
        assert jet.c == pytest.approx(float(expr.subs(at)), rel=1e-13), expr
        for var, s in ((x, X), (y, Y)):
            assert jet.g.get(var.id, 0.0) == pytest.approx(float(expr.diff(s).subs(at)),
                                                           rel=1e-12, abs=1e-14), expr
        Hs = np.array([[float(expr.diff(a, b).subs(at)) for b in (X, Y)] for a in (X, Y)])
        Hj = np.zeros((2, 2))
        ids = {x.id: 0, y.id: 1}
        for s, u, v in jet.H:
            uu, vv = np.zeros(2), np.zeros(2)
            for k, c in u.items():
                uu[ids[k]] = c
            for k, c in v.items():
                vv[ids[k]] = c
            Hj += s * (np.outer(uu, vv) + np.outer(vv, uu))
        np.testing.assert_allclose(Hj, Hs, rtol=1e-11, atol=1e-13, err_msg=str(expr))


def test_sum_and_operators_agree():
    ns = NUMERIC
    x, y = ns.variables(["x", "y"])
    terms = [2.0 * x, -y, 0.5 * (x - y) ** 2, 3, np.float64(1.5) * x * y]
    a, b = ns.sum(terms), sum(terms)
    assert a.c == b.c == 3.0
    assert a.g == b.g
    assert ns.sum([1.0, 2]) == 3.0
    assert repr(x) == "Variable('x', at=0.0)" and str(x) == "x"
    assert lagrange.Variable is type(x)


def test_numeric_equations_carry_the_force_and_the_recovery_checks_its_input():
    qn = variables(NUMERIC, 2, 1)
    eom = derive(*quarter_car(NUMERIC, QC, *qn), *qn[:2], h=qn[2], hdot=qn[3])
    t = sp.Symbol("t")
    eq_s, eq_u = eom.equations()
    zs, zu, r = (sp.Function(n)(t) for n in ("x0", "x1", "h0"))
    assert sp.expand(eq_s.lhs - (400.0 * zs.diff(t, 2) + 1500.0 * (zs - zu).diff(t)
                                 + 2.2e4 * (zs - zu))) == 0
    assert sp.expand(eq_s.rhs + 400.0 * 9.80665) == 0
    assert sp.expand(eq_u.rhs - (-45.0 * 9.80665 + 1.9e5 * r + 80.0 * r.diff(t))) == 0
    ns = NUMERIC
    (x, y), (v, w), _, _ = variables(ns, 2, 0)
    red = derive(ns.half * v**2, ns.half * (x - y) ** 2 + ns.half * y**2, 0.0, [x, y], [v, w],
                 massless=[y])
    np.testing.assert_allclose(red.recovery([2.0]), [1.0], rtol=1e-15)
    with pytest.raises(CoordinateError, match="Recovery: 1 coordinates and 0 inputs needed"):
        red.recovery([1.0, 2.0])


def test_numeric_exact_lever_with_a_massless_node_linearises_to_fig_3b():
    # the arm of length L pivoted on the body, the wheel node y at its end, the spring at s
    ns = NUMERIC
    L, s, cr, cg, m = 0.5, 0.35, 4.0e4, 2.0e5, 400.0
    (zs, y), (vs, vy), (r,), (rd,) = (ns.variables(["zs", "y"]), ns.variables(["vs", "vy"]),
                                      ns.variables(["r"]), ns.variables(["rd"]))
    phi = ns.asin((y - zs) / L)
    Pi = ns.sum([ns.half * cr * (s * ns.sin(phi)) ** 2, ns.half * cg * (y - r) ** 2])
    eom = linearize(ns.half * m * vs**2, Pi, 0.0, [zs, y], [vs, vy], h=[r], hdot=[rd],
                    massless=[y])
    k = cr * (s / L) ** 2
    np.testing.assert_allclose(eom.C, [[k * cg / (k + cg)]], rtol=1e-13)
    np.testing.assert_allclose(eom.Kh, [[k * cg / (k + cg)]], rtol=1e-13)
    with pytest.raises(NotLinearError, match="asin"):
        derive(ns.half * m * vs**2, Pi, 0.0, [zs, y], [vs, vy], h=[r], hdot=[rd], massless=[y])


def _child_variable_id(_):
    return NUMERIC.variables(["x"])[0].id


def test_numeric_results_pickle_and_ids_differ_between_processes():
    import multiprocessing
    import pickle

    ns = NUMERIC
    (x, y), (v, w) = ns.variables(["x", "y"]), ns.variables(["v", "w"])
    eom = derive(ns.half * v**2, ns.half * (x - y) ** 2 + ns.half * y**2 + x, 0.0, [x, y],
                 [v, w], massless=[y])
    back = pickle.loads(pickle.dumps(eom))
    np.testing.assert_array_equal(back.C, eom.C)
    assert back.q[0].id == x.id and back.recovery.y[0].name == "y"
    # a forked worker draws its variable ids afresh: they cannot meet the parent's
    with multiprocessing.get_context("fork").Pool(1) as pool:
        child = pool.map(_child_variable_id, [0])[0]
    here = ns.variables(["x"])[0].id
    assert abs(child - here) > 2**20
