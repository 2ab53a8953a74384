"""Lagrange's equation for linear mass-spring-damper systems, by reading coefficients.

For a kinetic energy T, potential energy Pi and Rayleigh dissipation function
R that are quadratic forms in the coordinates q, their rates q', and given
input coordinates h, h' (e.g. road heights), Lagrange's equation

    d/dt(dT/dq') - dT/dq + dPi/dq + dR/dq' = 0                  (paper, CONTRACT.md 5)

gives the linear equations ``M q'' + B q' + C q = Kh h + Bh h'`` with

    T  = 1/2 q'^T M q'
    Pi = 1/2 q^T C q  - q^T Kh h  + (terms in h only)
    R  = 1/2 q'^T B q' - q'^T Bh h' + (terms in h' only)

so the matrices are read straight off the coefficients of the expanded
energies: the coefficient of ``x_i**2`` is half a diagonal entry, that of
``x_i*x_j`` (i != j) a whole off-diagonal entry.  No derivative, ``subs``,
``simplify`` or linear solve is needed.  The energies are expanded by the
dict polynomials of :mod:`lagrange.polynomial`, and each entry is built once
as a canonical sympy expression.  Measured on a 23-DOF vehicle (8 wheels, 12
added-mass DOF, all parameters symbolic): about 14 ms, against 2.5 s for
``sympy.physics.mechanics.LagrangesMethod`` (dampers as forces) to form its
equations and 4.7 s to the matrices (``benchmarks/symbolic.py``).
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence
from dataclasses import dataclass
from typing import Any

from .exceptions import (
    CoordinateError,
    EnergyFormError,
    KineticEnergyError,
    LagrangeError,
    MassMatrixError,
    NotLinearError,
)
from .polynomial import Expander, NonPolynomial, exact_product

__all__ = ["LinearEOM", "derive"]

# Kinds of state variable; a variable's id is kind * stride + index.
_Q, _QD, _H, _HD = range(4)
_KIND_NAMES = {_Q: "q", _QD: "q'", _H: "h", _HD: "h'"}

#: Seed and number of random positive parameter draws for the test of M.
_MASS_SEED = 20240611
_MASS_DRAWS = 3


@dataclass(frozen=True)
class LinearEOM:
    """Linear equations of motion ``M q'' + B q' + C q = Kh h + Bh h'``.

    Attributes
    ----------
    M : sympy.ImmutableMatrix, shape (n, n)
        Inertia matrix, symmetric positive definite (kg, kg m² in SI).
    B : sympy.ImmutableMatrix, shape (n, n)
        Damping matrix, symmetric.
    C : sympy.ImmutableMatrix, shape (n, n)
        Stiffness matrix, symmetric.
    Kh : sympy.ImmutableMatrix, shape (n, len(h))
        Coefficients of the inputs h on the right-hand side.
    Bh : sympy.ImmutableMatrix, shape (n, len(h))
        Coefficients of the input rates h' on the right-hand side.
    q, qdot, h, hdot : tuple
        The coordinates, inputs and their rates, as given to :func:`derive`
        (plain symbols, or dynamicsymbols and their time derivatives).
    t : sympy.Symbol or None
        The time variable when dynamicsymbols were given, else None.
    """

    M: Any
    B: Any
    C: Any
    Kh: Any
    Bh: Any
    q: tuple
    qdot: tuple
    h: tuple
    hdot: tuple
    t: Any = None

    @property
    def n_dof(self) -> int:
        """Number of coordinates."""
        return len(self.q)

    def equations(self, *, t: Any = None) -> tuple:
        """The equations of motion, one ``sympy.Eq`` per coordinate, in q's order.

        Row i reads ``sum_j (M_ij q_j'' + B_ij q_j' + C_ij q_j) =
        sum_k (Kh_ik h_k + Bh_ik h_k')``, written with functions of time.

        Parameters
        ----------
        t : sympy.Symbol, optional
            Time variable for coordinates given as plain symbols: coordinate
            ``x`` becomes ``Function("x")(t)``.  Default ``Symbol("t")``.
            Ignored when dynamicsymbols were given (their own t is used).

        Returns
        -------
        tuple of sympy.Eq, length n_dof
        """
        import sympy

        if self.t is not None:
            tt = self.t
            qf, hf = list(self.q), list(self.h)
        else:
            tt = sympy.Symbol("t") if t is None else t
            qf = [sympy.Function(str(s))(tt) for s in self.q]
            hf = [sympy.Function(str(s))(tt) for s in self.h]
        qd = [f.diff(tt) for f in qf]
        qdd = [f.diff(tt, 2) for f in qf]
        hd = [f.diff(tt) for f in hf]
        out = []
        for i in range(self.n_dof):
            lhs = sympy.Add(*(
                [self.M[i, j] * qdd[j] for j in range(self.n_dof) if self.M[i, j] != 0]
                + [self.B[i, j] * qd[j] for j in range(self.n_dof) if self.B[i, j] != 0]
                + [self.C[i, j] * qf[j] for j in range(self.n_dof) if self.C[i, j] != 0]))
            rhs = sympy.Add(*(
                [self.Kh[i, k] * hf[k] for k in range(len(hf)) if self.Kh[i, k] != 0]
                + [self.Bh[i, k] * hd[k] for k in range(len(hf)) if self.Bh[i, k] != 0]))
            out.append(sympy.Eq(lhs, rhs, evaluate=False))
        return tuple(out)


def derive(T: Any, Pi: Any, R: Any, q: Sequence[Any], qdot: Sequence[Any] | None = None, *,
           h: Sequence[Any] = (), hdot: Sequence[Any] | None = None) -> LinearEOM:
    """Linear equations of motion from the energies, by Lagrange's equation.

    Applies ``d/dt(dT/dq') - dT/dq + dPi/dq + dR/dq' = 0`` (CONTRACT.md section 5,
    the paper's Lagrange equation) and returns the coefficients of
    ``M q'' + B q' + C q = Kh h + Bh h'``.  The energies are expanded once and
    the matrices read off the coefficients of their quadratic forms.

    Parameters
    ----------
    T, Pi, R : sympy expression (or number)
        Kinetic energy, potential energy and Rayleigh dissipation function.
        Anything that is not a state variable is a constant parameter.
        T must be a quadratic form in the rates q' (no q, no h, no q'·h');
        Pi quadratic in (q, h), R quadratic in (q', h').  Terms that do not
        enter the equations (in h and h' alone, constants) are ignored.
    q : sequence of sympy.Symbol, or of dynamicsymbols (functions of t)
        The generalized coordinates.
    qdot : sequence of sympy.Symbol, optional
        Their rates, as they appear in T and R.  Required for plain symbols;
        for dynamicsymbols it defaults to ``[qi.diff(t) for qi in q]`` and,
        if given, must equal that.
    h, hdot : sequence, optional
        Input coordinates (prescribed motions) and their rates, same rules.

    Returns
    -------
    LinearEOM

    Raises
    ------
    CoordinateError
        Bad q, qdot, h, hdot (type, repeats, lengths, not the rates of q).
    NotLinearError
        A term of degree 3 or more in the state (a cubic spring), a
        non-polynomial function of it (``cos(q)``: linearise first), or a
        term of degree 1 in Pi or R (a constant generalized force: write the
        energies about the static equilibrium).
    KineticEnergyError
        T depends on q or h, or couples q' with h' (the equations would need h'').
    EnergyFormError
        A term of Pi with a velocity, or of R with a coordinate, that would
        enter the equations.  Such a term can give linear equations, but a
        potential that depends on velocities (or a dissipation function on
        positions) is almost always a slip, e.g. ``x1`` written for ``x1'``.
    MassMatrixError
        M is singular or not positive definite.  With numbers this is decided
        (Cholesky factorisation in double precision).  With symbols, every
        parameter is drawn 3 times uniformly from [0.5, 2] (fixed seed) and
        M must be positive definite (all leading principal minors > 0) at
        each draw: a failure is proof, a pass is evidence, not proof.
    """
    import sympy

    v = _Variables(q, qdot, h, hdot)
    energies = {name: v.prepare(name, expr) for name, expr in (("T", T), ("Pi", Pi), ("R", R))}
    v.check_names(energies.values())

    n, nh = len(v.q), len(v.h)
    acc: dict[str, dict[tuple[int, int], list]] = {k: {} for k in ("M", "B", "C", "Kh", "Bh")}
    terms = _Terms({s: i for i, s in v.internal.items()})
    for name, expr in energies.items():
        for coeff, mono in terms.of(name, expr, v):
            _place(name, coeff, mono, acc, v, terms)

    def build(key: str, rows: int, cols: int):
        entries = acc[key]
        data = [[terms.add(entries[(i, j)]) if (i, j) in entries else sympy.S.Zero
                 for j in range(cols)] for i in range(rows)]
        return sympy.ImmutableMatrix(rows, cols, [e for row in data for e in row])

    M, B, C = build("M", n, n), build("B", n, n), build("C", n, n)
    Kh, Bh = build("Kh", n, nh), build("Bh", n, nh)
    _check_mass(M, v.q, terms.evaluator(acc["M"], n))
    return LinearEOM(M, B, C, Kh, Bh, v.q, v.qdot, v.h, v.hdot, v.t)


# -- placing a coefficient --------------------------------------------------

def _place(name: str, coeff: Any, mono: tuple[int, ...], acc: dict, v: _Variables,
           terms: _Terms) -> None:
    """Put one term ``coeff * prod(mono)`` of energy `name` where it belongs.

    `coeff` is a ``(param ids, number)`` pair of :class:`_Terms`;
    ``terms.sympy_of(coeff)`` shows it in messages.
    """
    stride = v.stride
    kinds = [k // stride for k in mono]
    if name == "T":
        if _Q in kinds:
            raise KineticEnergyError(f"T: must not depend on the coordinates q, got term "
                                     f"{v.show(terms.sympy_of(coeff), mono)}")
        if _QD not in kinds:
            return                      # terms in h, h' alone do not enter the equations
        if _H in kinds:
            raise KineticEnergyError(f"T: must not depend on the inputs h, got term "
                                     f"{v.show(terms.sympy_of(coeff), mono)}")
        if len(mono) == 1:
            return                      # c*q': d/dt(c) = 0
        if len(mono) > 2:
            raise NotLinearError(f"T: must be quadratic in the rates q', got term "
                                 f"{v.show(terms.sympy_of(coeff), mono)}")
        if kinds[1] == _HD:
            raise KineticEnergyError(f"T: must not couple q' with h' (the equations would "
                                     f"need h''), got term {v.show(terms.sympy_of(coeff), mono)}")
        _square(acc["M"], coeff, mono[0] % stride, mono[1] % stride)
        return
    own, rate = (_Q, _H) if name == "Pi" else (_QD, _HD)
    other = (_QD, _HD) if name == "Pi" else (_Q, _H)
    if own not in kinds:
        return                          # terms in inputs alone do not enter the equations
    if other[0] in kinds or other[1] in kinds:
        what = "velocities q', h'" if name == "Pi" else "coordinates q, h"
        raise EnergyFormError(f"{name}: must not depend on the {what} in a term with "
                              f"{_KIND_NAMES[own]}, got term {v.show(terms.sympy_of(coeff), mono)}")
    if len(mono) == 1:
        raise NotLinearError(f"{name}: a term linear in {_KIND_NAMES[own]} is a constant "
                             f"generalized force (write the energies about the static "
                             f"equilibrium), got term {v.show(terms.sympy_of(coeff), mono)}")
    if len(mono) > 2:
        raise NotLinearError(f"{name}: must be quadratic in {_KIND_NAMES[own]}, "
                             f"{_KIND_NAMES[rate]}, got term {v.show(terms.sympy_of(coeff), mono)}")
    i, j = mono[0] % stride, mono[1] % stride
    if kinds[1] == own:
        _square(acc["C" if name == "Pi" else "B"], coeff, i, j)
    else:                               # q_i h_j: moves to the right-hand side
        acc["Kh" if name == "Pi" else "Bh"].setdefault((i, j), []).append(_times(-1, coeff))


def _square(entries: dict, coeff: Any, i: int, j: int) -> None:
    """Quadratic form 1/2 x^T A x: x_i**2 holds A_ii/2, x_i x_j (i < j) holds A_ij."""
    if i == j:
        entries.setdefault((i, i), []).append(_times(2, coeff))
    else:
        entries.setdefault((i, j), []).append(coeff)
        entries.setdefault((j, i), []).append(coeff)


def _times(k: int, coeff: tuple) -> tuple:
    """A coefficient ``(param ids, number)`` scaled by the number k."""
    return (coeff[0], exact_product(k, coeff[1]))


# -- the variables ----------------------------------------------------------

class _Variables:
    """Validated q, q', h, h' and the plain symbols used for them inside."""

    def __init__(self, q: Any, qdot: Any, h: Any, hdot: Any):
        import sympy
        from sympy.core.function import AppliedUndef

        q = _as_tuple("q", q)
        h = _as_tuple("h", h)
        if not q:
            raise CoordinateError("q: at least one coordinate needed, got none")
        every = q + h
        dynamic = [isinstance(x, AppliedUndef) for x in every]
        if any(dynamic) and not all(dynamic):
            raise CoordinateError("q, h: give all as plain symbols or all as dynamicsymbols, "
                                  f"got {list(every)}")
        self.dynamic = all(dynamic)
        self.t = None
        if self.dynamic:
            times = set()
            for x in every:
                if len(x.args) != 1 or not isinstance(x.args[0], sympy.Symbol):
                    raise CoordinateError(f"q, h: a dynamicsymbol must be a function of one "
                                          f"time symbol, got {x}")
                times.add(x.args[0])
            if len(times) > 1:
                raise CoordinateError(f"q, h: all functions of one time symbol, got "
                                      f"{sorted(map(str, times))}")
            self.t = times.pop()
            qdot = self._rates("qdot", q, qdot)
            hdot = self._rates("hdot", h, hdot)
        else:
            for name, xs in (("q", q), ("h", h)):
                for x in xs:
                    if not isinstance(x, sympy.Symbol):
                        raise CoordinateError(f"{name}: must be sympy Symbols or "
                                              f"dynamicsymbols, got {x!r}")
            qdot = self._plain_rates("qdot", "q", q, qdot)
            hdot = self._plain_rates("hdot", "h", h, hdot)
        self.q, self.qdot, self.h, self.hdot = q, qdot, h, hdot
        allv = q + qdot + h + hdot
        if len(set(allv)) != len(allv):
            seen: set = set()
            dup = next(x for x in allv if x in seen or seen.add(x))
            raise CoordinateError(f"q, qdot, h, hdot: each variable once, got {dup} twice")

        self.stride = max(len(q), len(h), 1)
        groups = ((_Q, q), (_QD, qdot), (_H, h), (_HD, hdot))
        self.user = {kind * self.stride + k: x for kind, xs in groups for k, x in enumerate(xs)}
        if self.dynamic:
            self.internal = {i: sympy.Symbol(f"_lagrange_{_KIND_NAMES[i // self.stride]}{i}")
                             for i in self.user}
            self.replace = {self.user[i]: s for i, s in self.internal.items()}
        else:
            self.internal = dict(self.user)
            self.replace = {}

    def _rates(self, name: str, xs: tuple, rates: Any) -> tuple:
        expected = tuple(x.diff(self.t) for x in xs)
        if rates is None:
            return expected
        rates = _as_tuple(name, rates)
        if rates != expected:
            raise CoordinateError(f"{name}: must be the time derivatives of the coordinates, "
                                  f"{list(expected)}, got {list(rates)}")
        return rates

    @staticmethod
    def _plain_rates(name: str, of: str, xs: tuple, rates: Any) -> tuple:
        import sympy

        if rates is None:
            if xs:
                raise CoordinateError(f"{name}: required when {of} are plain symbols "
                                      f"(one rate symbol per coordinate)")
            return ()
        rates = _as_tuple(name, rates)
        if len(rates) != len(xs):
            raise CoordinateError(f"{name}: one rate per {of}, expected {len(xs)}, "
                                  f"got {len(rates)}")
        for x in rates:
            if not isinstance(x, sympy.Symbol):
                raise CoordinateError(f"{name}: must be sympy Symbols, got {x!r}")
        return rates

    def prepare(self, name: str, expr: Any):
        """The energy as a sympy expression in the internal symbols."""
        import sympy
        from sympy.core.function import AppliedUndef

        if isinstance(expr, bool) or not isinstance(expr, sympy.Basic | int | float):
            raise LagrangeError(f"{name}: must be a sympy expression or a number, "
                                f"got {type(expr).__name__}")
        expr = sympy.S(expr) if not isinstance(expr, sympy.Basic) else expr
        if self.dynamic:
            expr = expr.xreplace(self.replace)
            left = expr.atoms(sympy.Derivative) | expr.atoms(AppliedUndef)
            if left:
                raise LagrangeError(f"{name}: depends on {sorted(map(str, left))[0]}, which "
                                    f"is neither a coordinate, an input nor a rate of one")
            if self.t in expr.free_symbols:
                raise LagrangeError(f"{name}: must not depend explicitly on time "
                                    f"{self.t} (parameters are constants)")
        odd = sorted(str(s) for s in expr.free_symbols if not s.is_commutative)
        if odd:
            raise LagrangeError(f"{name}: parameters and variables must be commutative "
                                f"symbols, got the non-commutative {odd[0]}")
        return expr

    def check_names(self, exprs: Iterable[Any]) -> None:
        """Internal names must not clash with a parameter of the user's."""
        if not self.dynamic:
            return
        names = {str(s) for s in self.internal.values()}
        for e in exprs:
            for s in e.free_symbols:
                if str(s) in names and s not in self.replace.values():
                    raise CoordinateError(f"parameters: the name {s} is reserved inside "
                                          f"lagrange, rename that parameter")

    def show(self, coeff: Any, mono: tuple[int, ...]) -> str:
        """A term in the user's own variables, for messages (`coeff` already sympy)."""
        out = coeff
        for k in mono:
            out = out * self.user[k]
        return str(out)


def _as_tuple(name: str, xs: Any) -> tuple:
    if isinstance(xs, str) or not isinstance(xs, Iterable):
        raise CoordinateError(f"{name}: must be a sequence of symbols, got {xs!r}")
    return tuple(xs)


# -- the test of M ----------------------------------------------------------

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
    rng = np.random.default_rng(_MASS_SEED)
    for _ in range(_MASS_DRAWS if params else 1):
        draw = {s: rng.uniform(0.5, 2.0) for s in params}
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
        try:
            np.linalg.cholesky(A)
        except np.linalg.LinAlgError:
            k = next((k for k in range(1, n + 1) if np.linalg.det(A[:k, :k]) <= 0), n)
            at = f" at {({str(s): float(draw[s]) for s in params})}" if params else ""
            raise MassMatrixError(
                f"M: must be positive definite, got leading principal minor {k} = "
                f"{np.linalg.det(A[:k, :k]):.6g}{at}") from None


# -- the terms of the energies -----------------------------------------------

class _Terms:
    """The energies' terms by the dict polynomials of :mod:`lagrange.polynomial`.

    A coefficient is ``(param ids, number)`` until :meth:`add` turns a list
    of them into one canonical sympy expression.
    """

    def __init__(self, index: dict):
        self.expander = Expander(index)

    def of(self, name: str, expr: Any, v: _Variables):
        """``(coeff, mono)`` for each term of energy `name` with a state variable in it."""
        try:
            poly = self.expander.poly(expr)
        except NonPolynomial as exc:
            raise _not_polynomial(name, exc.factor, v) from None
        except OverflowError:
            raise LagrangeError(f"{name}: a product of an integer or rational with a float "
                                f"overflows double precision; write the large number as a "
                                f"sympy Float") from None
        for (mono, params), n in poly.items():
            if mono and n != 0:
                yield (params, n), mono

    def add(self, xs: list) -> Any:
        """The sum of coefficients `xs` as one sympy expression."""
        terms: dict = {}
        for key, n in xs:
            terms[key] = terms.get(key, 0) + n
        return self.expander.coefficient(terms)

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


def _not_polynomial(name: str, factor: Any, v: _Variables) -> NotLinearError:
    import sympy

    shown = sympy.sympify(factor).xreplace({s: v.user[i] for i, s in v.internal.items()})
    return NotLinearError(f"{name}: must be a polynomial (quadratic form) in the state "
                          f"variables, got factor {shown} (linearise first)")
