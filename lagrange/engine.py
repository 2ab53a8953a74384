"""Lagrange's equation for linear mass-spring-damper systems, by reading coefficients.

For a kinetic energy T, potential energy Pi and Rayleigh dissipation function
R that are quadratic forms (Pi: plus a linear part) in the coordinates q,
their rates q', and given input coordinates h, h' (e.g. road heights),
Lagrange's equation

    d/dt(dT/dq') - dT/dq + dPi/dq + dR/dq' = 0                  (paper, CONTRACT.md 5)

gives the linear equations ``M q'' + B q' + C q = F + Kh h + Bh h'`` with

    T  = 1/2 q'^T M q'
    Pi = 1/2 q^T C q  - q^T Kh h  - q^T F  + (terms in h only)
    R  = 1/2 q'^T B q' - q'^T Bh h' + (terms in h' only)

so the matrices are read straight off the coefficients of the expanded
energies: the coefficient of ``x_i**2`` is half a diagonal entry, that of
``x_i*x_j`` (i != j) a whole off-diagonal entry, that of a linear ``q_i`` in
Pi is ``-F_i`` (the rules: :mod:`lagrange._rules`).  No derivative, ``subs``,
``simplify`` or linear solve is needed.  The energies are expanded by the
dict polynomials of :mod:`lagrange.polynomial`, and each entry is built once
as a canonical sympy expression.  Measured on a 23-DOF vehicle (8 wheels, 12
added-mass DOF, all parameters symbolic): about 14 ms, against 2.5 s for
``sympy.physics.mechanics.LagrangesMethod`` (dampers as forces) to form its
equations and 4.7 s to the matrices (``benchmarks/symbolic.py``).

:func:`linearize` reads the same coefficients off the second-order Taylor
polynomials of the energies instead, and ``massless`` coordinates are
eliminated afterwards by static condensation (:mod:`lagrange.condense`).
Energies written in the numeric algebra (:mod:`lagrange.algebra`) go to
:mod:`lagrange.numeric`, which applies the same rules to float Hessians.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Any

from ._rules import QD, rule
from .eom import LinearEOM, Recovery
from .exceptions import (
    InvalidNumberError,
    MasslessError,
    MassMatrixError,
    NotLinearError,
    NotSmoothError,
)

__all__ = ["derive", "linearize"]

#: Seed and number of random positive parameter draws for the symbolic tests
#: of M (positive definite) and of the stiffness of massless coordinates (regular).
_MASS_SEED = 20240611
_MASS_DRAWS = 3

_TARGETS = ("M", "B", "C", "Kh", "Bh", "F")


def derive(T: Any, Pi: Any, R: Any, q: Sequence[Any], qdot: Sequence[Any] | None = None, *,
           h: Sequence[Any] = (), hdot: Sequence[Any] | None = None,
           massless: Sequence[Any] | None = None) -> LinearEOM:
    """Linear equations of motion from the energies, by Lagrange's equation.

    Applies ``d/dt(dT/dq') - dT/dq + dPi/dq + dR/dq' = 0`` (CONTRACT.md section 5,
    the paper's Lagrange equation) and returns the coefficients of
    ``M q'' + B q' + C q = F + Kh h + Bh h'``.  The energies are expanded once and
    the matrices read off the coefficients of their quadratic forms; a term of Pi
    linear in q is a constant generalized force ``F = -dPi/dq`` (gravity:
    ``Pi = m g z`` gives ``F_z = -m g``, N).

    Parameters
    ----------
    T, Pi, R : sympy expression (or number), or numeric-algebra expressions
        Kinetic energy (J), potential energy (J) and Rayleigh dissipation
        function (W).  Anything that is not a state variable is a constant
        parameter.  T must be a quadratic form in the rates q' (no q, no h, no
        q'·h', no term linear in q'); Pi a polynomial of degree 2 in (q, h);
        R a quadratic form in (q', h').  Terms that do not enter the
        equations (in h and h' alone, constants) are ignored.  Written with
        :class:`lagrange.NumericAlgebra` variables, the matrices come out as
        float ndarrays without sympy (:mod:`lagrange.numeric`).
    q : sequence of sympy.Symbol, of dynamicsymbols (functions of t), or numeric variables
        The generalized coordinates, massless ones included.
    qdot : sequence, optional
        Their rates, as they appear in T and R, one per coordinate (massless
        ones included: their rates must not appear).  Required for plain
        symbols; for dynamicsymbols it defaults to ``[qi.diff(t) for qi in q]``
        and, if given, must equal that.
    h, hdot : sequence, optional
        Input coordinates (prescribed motions) and their rates, same rules.
    massless : sequence, optional
        Coordinates of q with no inertia and no damping (a wheel node between a
        spring and a tire): eliminated by static condensation,
        ``C_qq - C_qy C_yy^-1 C_yq`` and likewise for Kh and F
        (:mod:`lagrange.condense`; symbolic entries in the canonical form
        described there: per group of eliminated nodes one fraction by
        ``sympy.cancel``).  They are passed inside `q` (their rates inside
        `qdot`, so that a term of T or R in them is recognised and refused).
        The result keeps the other coordinates, in q's order, and gives the
        eliminated ones as ``recovery``.

    Returns
    -------
    LinearEOM

    Raises
    ------
    CoordinateError
        Bad q, qdot, h, hdot, massless (type, repeats, lengths, not the rates of q).
    NotLinearError
        A term of degree 3 or more in the state (a cubic spring), a
        non-polynomial function of it (``cos(q)``: use :func:`linearize`), or
        a term of R linear in q' (a constant velocity force).
    KineticEnergyError
        T depends on q or h, couples q' with h' (the equations would need h''),
        or has a term linear in q'.
    EnergyFormError
        A term of Pi with a velocity, or of R with a coordinate, that would
        enter the equations.  Such a term can give linear equations, but a
        potential that depends on velocities (or a dissipation function on
        positions) is almost always a slip, e.g. ``x1`` written for ``x1'``.
    MassMatrixError
        M (of the kept coordinates) is singular or not positive definite.
        With numbers this is decided (Cholesky factorisation in double
        precision).  With symbols, every parameter is drawn 3 times uniformly
        from [0.5, 2] (fixed seed) and M must be positive definite (all
        leading principal minors > 0) at each draw: a failure is proof, a pass
        is evidence, not proof.
    MasslessError
        A massless coordinate with a term of T or R in its rate, or whose
        stiffness block C_yy is singular: with numbers decided (exactly for
        exact numbers, by the numerical rank for floats); with symbols, the
        determinant is identically zero, or C_yy is singular at one of 3 random
        positive draws as for M.
    InvalidNumberError
        nan, an infinity (``oo``, ``-oo``, ``zoo``), a complex number or a
        Float beyond double range anywhere in an energy, or float
        coefficients whose product or sum overflows.

    See Also
    --------
    linearize : the same from non-polynomial (exact) kinematics.

    Examples
    --------
    A mass on a spring under gravity:

    >>> import sympy as sp
    >>> x, v, m, k, g = sp.symbols("x v m k g")
    >>> eom = derive(m*v**2/2, k*x**2/2 + m*g*x, 0, [x], [v])
    >>> eom.M, eom.C, eom.F
    (Matrix([[m]]), Matrix([[k]]), Matrix([[-g*m]]))
    """
    if _numeric(q):
        from .numeric import derive_numeric

        return derive_numeric(T, Pi, R, q, qdot, h=h, hdot=hdot, massless=massless)
    return _symbolic(T, Pi, R, q, qdot, h, hdot, massless=massless, order=None, about=None)


def linearize(T: Any, Pi: Any, R: Any, q: Sequence[Any], qdot: Sequence[Any] | None = None, *,
              h: Sequence[Any] = (), hdot: Sequence[Any] | None = None,
              about: Any = None, massless: Sequence[Any] | None = None) -> LinearEOM:
    """Linear equations of motion of smooth energies, about a point.

    Each energy is replaced by its second-order Taylor polynomial in the
    deviations ``dq = q - about``, q', h, h' about ``q = about``, q' = 0,
    h = 0, h' = 0, and the equations are read off as by :func:`derive`::

        E(about + dq, q', h, h') = E0 + grad E . x + 1/2 x^T (Hess E) x + O(|x|^3)

    with x = (dq, q', h, h').  So ``M`` is T's Hessian in q' at the point,
    ``C`` and ``-Kh`` Pi's Hessian blocks, ``F = -dPi/dq`` its gradient
    (the force that the point is not in equilibrium under: zero at a static
    equilibrium), ``B`` and ``-Bh`` R's.  Energies may use any twice
    differentiable sympy function of the state (``sin``, ``cos``, ``sqrt``,
    ``atan2``, powers), so exact kinematics can be written as they are.  For
    energies that are already polynomials of degree 2, ``linearize(...,
    about=None)`` equals :func:`derive`.

    Only the terms of each energy are differentiated, each in the state
    variables it holds (products drop what is beyond second order as they
    are formed; a function's derivatives are taken by sympy in its own
    arguments once and evaluated at the point), never a Hessian of the
    whole energy.

    Parameters
    ----------
    T, Pi, R, q, qdot, h, hdot, massless
        As for :func:`derive`; the coordinates of the result are the
        deviations from `about`.
    about : sequence or dict, optional
        The point: one value per coordinate of q (massless ones included), or
        ``{coordinate: value}`` with 0 for the others; numbers or sympy
        expressions of the parameters (m, rad).  Default: q = 0.  For
        numeric-algebra energies the point is where the variables were made
        (``NumericAlgebra.variables(names, at=...)``) and `about` must be
        None or equal to it.

    Returns
    -------
    LinearEOM

    Raises
    ------
    NotSmoothError
        An energy holds a function that is not twice differentiable at the
        point (``sqrt(x)`` or ``abs(x)`` at x = 0, ``1/x`` at 0), is not real
        there (``sqrt(x - 1)`` at x = 0), or cannot be differentiated
        (an undefined function); the message names it.
    LagrangeError
        As for :func:`derive`, except that terms of degree 3 or more and
        non-polynomial functions are expanded instead of refused.

    Examples
    --------
    A pendulum, T = m l² θ'²/2, Pi = -m g l cos θ:

    >>> import sympy as sp
    >>> th, om, m, g, l = sp.symbols("theta omega m g l")
    >>> eom = linearize(m*l**2*om**2/2, -m*g*l*sp.cos(th), 0, [th], [om])
    >>> eom.M, eom.C, eom.F
    (Matrix([[l**2*m]]), Matrix([[g*l*m]]), Matrix([[0]]))
    """
    if _numeric(q):
        from .numeric import derive_numeric

        return derive_numeric(T, Pi, R, q, qdot, h=h, hdot=hdot, massless=massless,
                              linear=True, about=about)
    return _symbolic(T, Pi, R, q, qdot, h, hdot, massless=massless, order=2, about=about)


def _numeric(q: Any) -> bool:
    from .jet import Variable

    try:
        return any(isinstance(x, Variable) for x in q)
    except TypeError:
        return False


# -- the sympy path ------------------------------------------------------------

def _symbolic(T: Any, Pi: Any, R: Any, q: Any, qdot: Any, h: Any, hdot: Any, *,
              massless: Any, order: int | None, about: Any) -> LinearEOM:
    import sympy

    from ._variables import Variables
    from .condense import condense_symbolic

    v = Variables(q, qdot, h, hdot)
    energies = {name: v.prepare(name, expr) for name, expr in (("T", T), ("Pi", Pi), ("R", R))}
    v.check_names(energies.values())
    ys = v.massless(massless)
    n, nh = len(v.q), len(v.h)
    terms = _Terms({s: i for i, s in v.internal.items()}, v, order=order,
                   about=v.about(about) if order is not None else None)
    main = _acc()
    groups = _Groups(ys)
    for name, expr in energies.items():
        place = _Placer(name, v, terms, ys)
        if ys and name == "Pi":
            # each term of Pi is read alone, to know which eliminated node it belongs to
            for arg in sympy.Add.make_args(expr):
                poly = terms.poly(name, arg)
                acc = groups.acc_of(poly)
                for coeff, mono in terms.items(name, poly):
                    place(coeff, mono, main if acc is None else acc)
            continue
        for coeff, mono in terms.items(name, terms.poly(name, expr)):
            place(coeff, mono, main)

    kept = tuple(i for i in range(n) if i not in ys)
    shapes = {"M": (n, n), "B": (n, n), "C": (n, n), "Kh": (n, nh), "Bh": (n, nh), "F": (n, 1)}
    full = {key: terms.matrix(main[key], *shapes[key]) for key in _TARGETS}
    recovery = None
    if ys:
        parts = [(sorted(members), {key: terms.matrix(acc[key], *shapes[key])
                                    for key in ("C", "Kh", "F")})
                 for members, acc in groups.parts()]
        reduced, recovery = condense_symbolic(full, parts, kept, ys, v, draws=_draws)
        full.update(reduced)
        M = full["M"].extract(list(kept), list(kept))
        B = full["B"].extract(list(kept), list(kept))
        Bh = full["Bh"].extract(list(kept), list(range(nh)))
    else:
        M, B, Bh = full["M"], full["B"], full["Bh"]
    kq = tuple(v.q[i] for i in kept)
    evaluator = terms.evaluator(main["M"], n)
    if evaluator is not None and ys:
        params, at = evaluator
        evaluator = (params, lambda draw: at(draw)[list(kept)][:, list(kept)])
    _check_mass(M, kq, evaluator)
    if recovery is not None:
        recovery = Recovery(tuple(v.q[i] for i in ys), kq, v.h, *recovery)
    return LinearEOM(M, B, full["C"], full["Kh"], Bh, full["F"], kq,
                     tuple(v.qdot[i] for i in kept), v.h, v.hdot, v.t, recovery)


def _acc() -> dict:
    return {key: {} for key in _TARGETS}


class _Groups:
    """The eliminated coordinates, grouped by the terms of Pi that join them.

    Two massless coordinates are in one group when a term of Pi (as written,
    before expansion) holds both, directly or through a chain of terms; a
    term holding one goes, whole, to its group (the elements attached to that
    node), so its condensed stiffness comes out as one fraction.
    """

    def __init__(self, ys: tuple):
        self.ys = frozenset(ys)
        self.parent = {y: y for y in ys}
        self.accs: dict = {}
        self.pending: list = []

    def _find(self, y: int) -> int:
        while self.parent[y] != y:
            self.parent[y] = self.parent[self.parent[y]]
            y = self.parent[y]
        return y

    def acc_of(self, poly: dict) -> dict | None:
        """The accumulator for a term of Pi (None: it holds no massless coordinate)."""
        touched = {k for mono, _ in poly for k in mono if k in self.ys}
        if not touched:
            return None
        first, *rest = touched
        for y in rest:
            a, b = self._find(first), self._find(y)
            if a != b:
                self.parent[b] = a
        acc = _acc()
        self.pending.append((first, acc))
        return acc

    def parts(self) -> list:
        """``[(members, acc)]``, one per group; a massless coordinate in no term is alone."""
        groups: dict = {}
        for y in self.parent:
            groups.setdefault(self._find(y), (set(), _acc()))[0].add(y)
        for first, acc in self.pending:
            into = groups[self._find(first)][1]
            for key, entries in acc.items():
                for ij, cs in entries.items():
                    into[key].setdefault(ij, []).extend(cs)
        return [groups[root] for root in sorted(groups)]


# -- placing a coefficient --------------------------------------------------

class _Placer:
    """Puts the terms ``coeff * prod(mono)`` of one energy where :func:`rule` says.

    A coefficient is a ``(param ids, number)`` pair of :class:`_Terms`
    (``terms.sympy_of(coeff)`` shows it in messages).  The rule of a monomial
    is looked up once per call of derive.
    """

    def __init__(self, name: str, v: Any, terms: _Terms, massless: tuple):
        from .polynomial import exact_product

        self.name, self.v, self.terms, self.massless = name, v, terms, massless
        self.rules: dict = {}
        self.times = exact_product

    def __call__(self, coeff: tuple, mono: tuple[int, ...], acc: dict) -> None:
        r = self.rules.get(mono)
        stride = self.v.stride
        if r is None:
            r = self.rules[mono] = rule(self.name, tuple(k // stride for k in mono))
        action = r.action
        if action == "ignore":
            return
        if action == "error":
            raise r.error(r.message + self.show(coeff, mono))
        if self.massless and r.target in ("M", "B", "Bh"):
            self._massless(coeff, mono)
        params, number = coeff
        if number.__class__ is float and not math.isfinite(number):
            self._overflow(coeff, mono)
        i = mono[0] % stride
        if action == "force":
            acc["F"].setdefault((i, 0), []).append((params, -number))
            return
        entries = acc[r.target]
        j = mono[1] % stride
        if action == "rhs":
            entries.setdefault((i, j), []).append((params, -number))
        elif i == j:                    # 1/2 x^T A x: x_i**2 holds A_ii/2
            doubled = self.times(2, number)
            if doubled.__class__ is float and not math.isfinite(doubled):
                self._overflow((params, doubled), mono)
            entries.setdefault((i, i), []).append((params, doubled))
        else:                           # ... and x_i x_j (i < j) holds A_ij
            entries.setdefault((i, j), []).append(coeff)
            entries.setdefault((j, i), []).append(coeff)

    def show(self, coeff: tuple, mono: tuple) -> str:
        return self.v.show(self.terms.sympy_of(coeff), mono)

    def _massless(self, coeff: tuple, mono: tuple) -> None:
        v = self.v
        hit = [k for k in mono if k // v.stride == QD and k % v.stride in self.massless]
        if hit:
            y = v.q[hit[0] % v.stride]
            what = "inertia (a term of T" if self.name == "T" else "damping (a term of R"
            raise MasslessError(f"massless: coordinate {y} has {what} in its rate), got term "
                                f"{self.show(coeff, mono)}")

    def _overflow(self, coeff: tuple, mono: tuple) -> None:
        raise InvalidNumberError(f"{self.name}: a float coefficient overflows double precision "
                                 f"(or is not finite), got term "
                                 f"{self.show((coeff[0], 1), mono)} times {coeff[1]}")


# -- the tests of M and of C_yy ---------------------------------------------------

def _draws(params: Sequence[Any]):
    """The random positive parameter values of the symbolic tests: 3 draws from [0.5, 2]."""
    import numpy as np

    rng = np.random.default_rng(_MASS_SEED)
    for _ in range(_MASS_DRAWS if params else 1):
        yield {s: rng.uniform(0.5, 2.0) for s in params}


def _check_mass(M: Any, q: tuple, numeric: Any = None) -> None:
    """Refuse an M that is singular or not positive definite (see :func:`derive`).

    `numeric`, if given, is ``(symbols, evaluate)`` from
    :meth:`_Terms.evaluator`: M's parameters and a function that evaluates M
    at ``{symbol: float}`` from its terms, much faster than ``xreplace``
    entry by entry.
    """
    import numpy as np
    import sympy

    n = M.shape[0]
    for i in range(n):
        if M[i, i] == 0:
            raise MassMatrixError(f"M: coordinate {q[i]} has no inertia (T has no term in "
                                  f"its rate squared), so M is singular")
    if numeric is not None:
        params, evaluate = numeric
    else:
        params, evaluate = sorted(M.free_symbols, key=str), None
        nonzero = [(i, j, M[i, j]) for i in range(n) for j in range(n) if M[i, j] != 0]
    for draw in _draws(params):
        if evaluate is not None:
            A = evaluate(draw)
        else:
            vals = {s: sympy.Float(x) for s, x in draw.items()}
            A = np.zeros((n, n))
            for i, j, e in nonzero:
                try:
                    A[i, j] = float(e.xreplace(vals) if params else e)
                except TypeError:
                    raise MassMatrixError(f"M[{i}, {j}]: must be a real number for positive "
                                          f"parameters, got {e}") from None
        at = f" at {({str(s): float(draw[s]) for s in params})}" if params else ""
        check_positive_definite(A, at)


def check_positive_definite(A: Any, at: str = "") -> None:
    """Cholesky of a float M, or MassMatrixError naming the first leading minor <= 0."""
    import numpy as np

    try:
        np.linalg.cholesky(A)
    except np.linalg.LinAlgError:
        n = A.shape[0]
        k = next((k for k in range(1, n + 1) if np.linalg.det(A[:k, :k]) <= 0), n)
        raise MassMatrixError(
            f"M: must be positive definite, got leading principal minor {k} = "
            f"{np.linalg.det(A[:k, :k]):.6g}{at}") from None


# -- the terms of the energies -----------------------------------------------

class _Terms:
    """The energies' terms by the dict polynomials of :mod:`lagrange.polynomial`.

    A coefficient is ``(param ids, number)`` until :meth:`add` turns a list
    of them into one canonical sympy expression.
    """

    def __init__(self, index: dict, v: Any, *, order: int | None = None,
                 about: dict | None = None):
        from .polynomial import BadNumber, Expander

        self.v = v
        try:
            self.expander = Expander(index, order=order, about=about)
        except BadNumber as exc:
            raise InvalidNumberError(f"about: {exc.reason}, got {exc.factor}") from None

    def poly(self, name: str, expr: Any) -> dict:
        """The expanded energy `name`, with the errors of the expander named."""
        from .polynomial import BadNumber, NonPolynomial, NotSmooth

        v = self.v
        try:
            return self.expander.poly(expr)
        except NonPolynomial as exc:
            raise NotLinearError(f"{name}: must be a polynomial (quadratic form) in the state "
                                 f"variables, got factor {v.shown(exc.factor)} (for smooth "
                                 f"energies use lagrange.linearize)") from None
        except NotSmooth as exc:
            raise NotSmoothError(f"{name}: {v.shown(exc.factor)} {exc.reason}, in term "
                                 f"{v.shown(_term_with(expr, exc.factor))}") from None
        except BadNumber as exc:
            raise InvalidNumberError(f"{name}: {exc.reason}, got {v.shown(exc.factor)} in term "
                                     f"{v.shown(_term_with(expr, exc.factor))}") from None
        except OverflowError:
            raise InvalidNumberError(f"{name}: a product of an integer or rational with a "
                                     f"float overflows double precision; write the large "
                                     f"number as a sympy Float") from None

    @staticmethod
    def items(name: str, poly: dict):
        """``(coeff, mono)`` for each term of `poly` with a state variable in it."""
        for (mono, params), n in poly.items():
            if mono and n != 0:
                yield (params, n), mono

    def add(self, xs: list, where: str = "") -> Any:
        """The sum of coefficients `xs` as one sympy expression."""
        terms: dict = {}
        for key, n in xs:
            terms[key] = terms.get(key, 0) + n
        for n in terms.values():
            if type(n) is float and not math.isfinite(n):
                raise InvalidNumberError(f"{where}: the sum of the energies' float "
                                         f"coefficients overflows double precision, got {n}")
        return self.expander.coefficient(terms)

    def matrix(self, entries: dict, rows: int, cols: int) -> Any:
        """An ImmutableMatrix from ``{(i, j): [coeff, ...]}``."""
        import sympy

        zero = sympy.S.Zero
        data = [self.add(entries[(i, j)], f"entry ({i}, {j})") if (i, j) in entries else zero
                for i in range(rows) for j in range(cols)]
        return sympy.ImmutableMatrix(rows, cols, data)

    def sympy_of(self, coeff: tuple) -> Any:
        """One coefficient as a sympy expression."""
        return self.add([coeff])

    def evaluator(self, entries: dict, n: int) -> Any:
        """``(symbols, f)``: the parameters of these matrix entries, sorted by
        name, and ``f({symbol: float}) -> ndarray (n, n)``.

        ``f`` sums ``number * prod(values)`` over each entry's terms in
        floats.  None when a parameter factor is not a plain Symbol (``1/L``,
        ``sqrt(2)``): those go through sympy in :func:`_check_mass`.
        """
        import numpy as np

        params = self.expander.params
        flat = [(i * n + j, float(num), [params[k] for k in key])
                for (i, j), cs in entries.items() for key, num in cs if num != 0]
        symbols = {f for _, _, factors in flat for f in factors}
        if not all(f.is_Symbol for f in symbols):
            return None

        def at(values: dict) -> np.ndarray:
            A = np.zeros(n * n)
            for pos, num, factors in flat:
                for f in factors:
                    num *= values[f]
                A[pos] += num
            return A.reshape(n, n)

        return sorted(symbols, key=str), at


def _term_with(expr: Any, factor: Any) -> Any:
    """The first term of `expr` (as an Add) that holds `factor`, for messages."""
    import sympy

    for arg in sympy.Add.make_args(expr):
        if arg.has(factor):
            return arg
    return expr

