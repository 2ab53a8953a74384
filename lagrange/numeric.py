"""The numeric path of :func:`lagrange.derive` and :func:`lagrange.linearize`: no sympy.

The energies arrive as :class:`lagrange.jet.Jet` objects (written with the
variables of :class:`lagrange.NumericAlgebra`).  For each energy the
gradient and the rank-one products ``s (u . x)(v . x)`` of its second-order
part become one dense gradient ``g`` and Hessian

    Hess = A + A^T,   A = U^T diag(s) V

(U, V: the linear forms u, v as rows, over the variables in the order
q, q', h, h'), two matrix products in numpy.  The blocks of g and Hess are
then read by the rules of :mod:`lagrange._rules`, the same as the sympy
path's per term: ``M = Hess_T[q', q']``, ``C = Hess_Pi[q, q]``,
``Kh = -Hess_Pi[q, h]``, ``F = -g_Pi[q]``, ``B = Hess_R[q', q']``,
``Bh = -Hess_R[q', h']``; a block whose rule is an error must be zero.
Every coefficient must be finite (nan, infinities and overflows refused,
with the term they are in).

Speed (``python -m benchmarks.engine``): the 16-DOF, 8-input truck example
is written with the numeric algebra in 0.2-0.3 ms and derived here in
0.12-0.18 ms, some 20x faster than the sympy path with float coefficients.
That is 1600-2500 vehicles per second and core for the energy side, so no
batch form (a vector of vehicles per jet coefficient) is built: a family
campaign gets its throughput from running vehicles in parallel processes,
and vehicles of one family need not share a topology.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from functools import cache
from itertools import chain, repeat
from operator import attrgetter, is_
from typing import Any

import numpy as np

from ._rules import HD, QD, H, Q, rule
from .eom import LinearEOM, Recovery
from .exceptions import (
    CoordinateError,
    InvalidNumberError,
    LagrangeError,
    MasslessError,
    MassMatrixError,
)
from .jet import Jet, Variable, as_jet, describe

__all__ = ["derive_numeric"]

_PAIRS = tuple((a, b) for a in range(4) for b in range(a, 4))
_NAMES = ("T", "Pi", "R")


def derive_numeric(T: Any, Pi: Any, R: Any, q: Sequence[Any], qdot: Sequence[Any] | None, *,
                   h: Sequence[Any] = (), hdot: Sequence[Any] | None = None,
                   massless: Sequence[Any] | None = None, linear: bool = False,
                   about: Any = None) -> LinearEOM:
    """:func:`lagrange.derive` (``linear=False``) or :func:`lagrange.linearize` on jets.

    Returns a :class:`LinearEOM` of float ndarrays (``F`` shape (n, 1)).
    """
    q, qdot, h, hdot = _variables(q, qdot, h, hdot)
    n, nh = len(q), len(h)
    order = q + qdot + h + hdot
    pos = {x.id: i for i, x in enumerate(order)}
    if linear:
        _check_about(about, q)
    ys = _massless(massless, q) if massless is not None else ()
    N = 2 * n + 2 * nh
    energies = []
    for name, E in zip(_NAMES, (T, Pi, R), strict=True):
        if E.__class__ is not Jet:
            E = as_jet(E, name)
        if E.note is not None and (E.note[0] > 1 or not linear):
            cls, why = describe(E.note, {x.id: x.name for x in order})
            raise cls(f"{name}: {why}")
        energies.append(E)
    out: dict = {}
    with np.errstate(all="ignore"):     # non-finite results are refused by name below
        G, Hs = _dense(energies, pos, N)
        _read(G, Hs, n, nh, out, order)
    for name, E in zip(_NAMES, energies, strict=True):
        if not math.isfinite(E.c):
            raise InvalidNumberError(f"{name}: must be finite, got the constant term {E.c!r}")
    M, B, C, Kh, Bh, F = (out[k] for k in ("M", "B", "C", "Kh", "Bh", "F"))
    recovery = None
    if ys:
        kept = [i for i in range(n) if i not in ys]
        _check_massless(M, B, Bh, ys, q, qdot, hdot)
        C, Kh, F, Gq, Gh, g0 = _condense(C, Kh, F, kept, ys, q)
        for key, A in (("C", C), ("Kh", Kh), ("F", F)):
            if not np.isfinite(A).all():
                raise InvalidNumberError(f"{key}: the condensed entries overflow double "
                                         f"precision")
        M, B, Bh = M[kept][:, kept], B[kept][:, kept], Bh[kept]
        q, qdot = tuple(q[i] for i in kept), tuple(qdot[i] for i in kept)
        recovery = Recovery(tuple(order[i] for i in ys), q, h, Gq, Gh, g0)
    if not M.diagonal().all():
        x = q[int(np.flatnonzero(M.diagonal() == 0)[0])]
        raise MassMatrixError(f"M: coordinate {x} has no inertia (T has no term in "
                              f"its rate squared), so M is singular")
    from .engine import check_positive_definite

    check_positive_definite(M)
    return LinearEOM(M, B, C, Kh, Bh, F, q, qdot, h, hdot, None, recovery)


def _condense(C: Any, Kh: Any, F: Any, kept: list, ys: tuple, q: tuple) -> tuple:
    from .condense import condense_numeric

    return condense_numeric(C, Kh, F, kept, ys, q)


# -- variables -------------------------------------------------------------------

def _seq(name: str, xs: Any) -> tuple:
    if isinstance(xs, str) or not hasattr(xs, "__iter__"):
        raise CoordinateError(f"{name}: must be a sequence of numeric variables, got {xs!r}")
    xs = tuple(xs)
    if not all(map(isinstance, xs, repeat(Variable))):
        bad = next(x for x in xs if not isinstance(x, Variable))
        raise CoordinateError(f"{name}: must be variables of one algebra (here "
                              f"NumericAlgebra.variables), got {bad!r}")
    return xs


def _variables(q: Any, qdot: Any, h: Any, hdot: Any) -> tuple:
    q, h = _seq("q", q), _seq("h", h)
    if not q:
        raise CoordinateError("q: at least one coordinate needed, got none")
    rates = []
    for name, of, xs, dots in (("qdot", "q", q, qdot), ("hdot", "h", h, hdot)):
        if dots is None:
            if xs:
                raise CoordinateError(f"{name}: required (one rate variable per {of})")
            rates.append(())
            continue
        dots = _seq(name, dots)
        if len(dots) != len(xs):
            raise CoordinateError(f"{name}: one rate per {of}, expected {len(xs)}, "
                                  f"got {len(dots)}")
        rates.append(dots)
    qdot, hdot = rates
    every = q + qdot + h + hdot
    if len(set(map(_ID, every))) != len(every):
        seen: set = set()
        dup = next(x for x in every if x.id in seen or seen.add(x.id))
        raise CoordinateError(f"q, qdot, h, hdot: each variable once, got {dup} twice")
    rest = qdot + h + hdot
    if any(map(_C, rest)):
        x = next(x for x in rest if x.c != 0)
        name = "qdot" if x in qdot else "h" if x in h else "hdot"
        raise CoordinateError(f"{name}: the rates and inputs are expanded about 0, got "
                              f"{x} made at {x.c!r}")
    return q, qdot, h, hdot


_ID = attrgetter("id")
_C = attrgetter("c")


def _check_about(about: Any, q: tuple) -> None:
    if about is None:
        return
    if isinstance(about, dict):
        values = {x: about.get(x, 0.0) for x in q}
        bad = [k for k in about if k not in values]
        if bad:
            raise CoordinateError(f"about: keys must be coordinates q, got {bad[0]!r}")
    else:
        about = list(about)
        if len(about) != len(q):
            raise CoordinateError(f"about: one value per coordinate, expected {len(q)}, "
                                  f"got {len(about)}")
        values = dict(zip(q, about, strict=True))
    for x, a in values.items():
        if not math.isclose(float(a), x.c, rel_tol=1e-12, abs_tol=1e-300):
            raise CoordinateError(f"about[{x}]: numeric energies are expanded where their "
                                  f"variables were made (NumericAlgebra.variables(..., at=)), "
                                  f"{x} at {x.c!r}, got {a!r}")


def _massless(massless: Any, q: tuple) -> tuple:
    if massless is None:
        return ()
    if isinstance(massless, str) or not hasattr(massless, "__iter__"):
        raise CoordinateError(f"massless: must be a sequence of coordinates, got {massless!r}")
    where = {x.id: i for i, x in enumerate(q)}
    out = []
    for y in massless:
        if not isinstance(y, Variable) or y.id not in where:
            raise CoordinateError(f"massless: each must be one of the coordinates q, got {y!r}")
        out.append(where[y.id])
    if len(set(out)) != len(out):
        raise CoordinateError("massless: each coordinate once")
    if len(out) == len(q):
        raise CoordinateError("massless: at least one coordinate must keep its mass, got "
                              "all of q")
    return tuple(out)


# -- from a jet to a dense gradient and Hessian -------------------------------------

def _unknown(name: str) -> LagrangeError:
    return LagrangeError(f"{name}: depends on a variable that is not among q, qdot, h, hdot "
                         f"(a variable of another call, or one left out)")


def _forms(forms: tuple, pos: dict, N: int, name: str) -> np.ndarray:
    """The linear forms (dicts) as the rows of a dense (len(forms), N) array."""
    lens = list(map(len, forms))
    total = sum(lens)
    try:
        cols = np.fromiter(map(pos.__getitem__, chain.from_iterable(forms)), np.intp, total)
    except KeyError:
        raise _unknown(name) from None
    vals = np.fromiter(chain.from_iterable(map(dict.values, forms)), float, total)
    U = np.zeros((len(forms), N))
    U[np.repeat(np.arange(len(forms)), lens), cols] = vals
    return U


def _dense(energies: list, pos: dict, N: int) -> tuple:
    """``(G, Hs)``: gradients (3, N) and Hessians (3, N, N) of T, Pi, R over q, q', h, h'.

    The linear forms of all three energies are put in one array U (and V),
    and each Hessian is ``A + A^T`` with ``A = U_e^T diag(s_e) V_e`` over the
    energy's own rows.
    """
    G = np.zeros((3, N))
    for e, E in enumerate(energies):
        if E.g:
            try:
                idx = np.fromiter(map(pos.__getitem__, E.g), np.intp, len(E.g))
            except KeyError:
                raise _unknown(_NAMES[e]) from None
            G[e, idx] = np.fromiter(E.g.values(), float, len(E.g))
    terms = [t for E in energies for t in E.H]
    if not terms:
        return G, np.zeros((3, N, N))
    s, us, vs = zip(*terms, strict=True)
    try:
        U = _forms(us, N, pos)
        V = U if all(map(is_, us, vs)) else _forms(vs, N, pos)
    except KeyError:
        e = next(e for e, E in enumerate(energies)
                 if any(k not in pos for _, u, v in E.H for k in (*u, *v)))
        raise _unknown(_NAMES[e]) from None
    W = V * np.array(s)[:, None]
    A = np.empty((3, N, N))
    a = 0
    for e, E in enumerate(energies):
        b = a + len(E.H)
        np.matmul(U[a:b].T, W[a:b], out=A[e])
        a = b
    return G, A + A.transpose(0, 2, 1)


def _forms(forms: tuple, N: int, pos: dict) -> np.ndarray:
    """The linear forms (dicts) as the rows of a dense (len(forms), N) array (KeyError:
    a variable not in `pos`)."""
    lens = list(map(len, forms))
    total = sum(lens)
    cols = np.fromiter(map(pos.__getitem__, chain.from_iterable(forms)), np.intp, total)
    vals = np.fromiter(chain.from_iterable(map(dict.values, forms)), float, total)
    U = np.zeros(len(forms) * N)
    U[np.repeat(np.arange(0, len(forms) * N, N), lens) + cols] = vals
    return U.reshape(len(forms), N)


# -- reading the blocks by the rules ------------------------------------------------

@cache
def _plan(n: int, nh: int) -> tuple:
    """What to check and read in the gradients and Hessians of T, Pi, R (by :func:`rule`).

    ``(g_forbidden, h_forbidden, reads)``: flat indices into G (3, N) and Hs
    (3, N, N) of the entries that must be zero, and ``(target, sign, energy,
    rows, cols)`` slices to read (cols None: a gradient).
    """
    N = 2 * n + 2 * nh
    span = {Q: slice(0, n), QD: slice(n, 2 * n), H: slice(2 * n, 2 * n + nh),
            HD: slice(2 * n + nh, N)}
    gmask = np.zeros((3, N), bool)
    hmask = np.zeros((3, N, N), bool)
    reads = []
    for e, name in enumerate(_NAMES):
        for a in range(4):
            r = rule(name, (a,))
            if r.action == "error":
                gmask[e, span[a]] = True
            elif r.action == "force":
                reads.append((r.target, -1.0, e, span[a], None))
        for a, b in _PAIRS:
            r = rule(name, (a, b))
            if r.action == "error":
                hmask[e, span[a], span[b]] = True
                hmask[e, span[b], span[a]] = True
            elif r.action in ("square", "rhs"):
                reads.append((r.target, 1.0 if r.action == "square" else -1.0, e, span[a],
                              span[b]))
    return gmask, hmask, np.flatnonzero(gmask), np.flatnonzero(hmask), tuple(reads)


def _read(G: np.ndarray, Hs: np.ndarray, n: int, nh: int, out: dict, order: tuple) -> None:
    if not math.isfinite(G.sum() + Hs.sum()):
        for e, name in enumerate(_NAMES):
            _not_finite(name, G[e], Hs[e], order)
    gmask, hmask, gbad, hbad, reads = _plan(n, nh)
    if G.ravel()[gbad].any() or Hs.ravel()[hbad].any():
        for e, name in enumerate(_NAMES):
            _refuse(name, G[e], Hs[e], gmask[e], hmask[e], n, order)
    for target, sign, e, rows, cols in reads:
        if cols is None:
            out[target] = 0.0 - G[e, rows].reshape(-1, 1)
        elif sign > 0:
            out[target] = Hs[e, rows, cols].copy()
        else:
            out[target] = 0.0 - Hs[e, rows, cols]


def _term(coeff: float, xs: Sequence[Any]) -> str:
    """A term for messages: ``2.5*x**2``, ``-1*x*y``."""
    if len(xs) == 2 and xs[0] is xs[1]:
        return f"{coeff:.6g}*{xs[0]}**2"
    return f"{coeff:.6g}*" + "*".join(str(x) for x in xs)


def _first(mask: np.ndarray) -> tuple:
    return tuple(int(k[0]) for k in np.nonzero(mask))


def _not_finite(name: str, g: np.ndarray, Hess: np.ndarray, order: tuple) -> None:
    """Raise for the first coefficient that is not finite (none: the sum overflowed)."""
    if np.isfinite(g).all() and np.isfinite(Hess).all():
        return
    bad = ~np.isfinite(g)
    if bad.any():
        (i,) = _first(bad)
        raise InvalidNumberError(f"{name}: coefficients must be finite (a parameter is nan or "
                                 f"infinite, or a product overflows), got term "
                                 f"{_term(g[i], [order[i]])}")
    i, j = _first(np.triu(~np.isfinite(Hess)))
    c = Hess[i, j] / (2 if i == j else 1)
    raise InvalidNumberError(f"{name}: coefficients must be finite (a parameter is nan or "
                             f"infinite, or a product overflows), got term "
                             f"{_term(c, [order[i], order[j]])}")


def _kind(k: int, n: int, nh: int) -> int:
    return Q if k < n else QD if k < 2 * n else H if k < 2 * n + nh else HD


def _refuse(name: str, g: np.ndarray, Hess: np.ndarray, gmask: np.ndarray,
            hmask: np.ndarray, n: int, order: tuple) -> None:
    """Raise for the first entry that a rule forbids (none in this energy: return)."""
    nh = (len(g) - 2 * n) // 2
    bad = gmask & (g != 0)
    if bad.any():
        (i,) = _first(bad)
        r = rule(name, (_kind(i, n, nh),))
        raise r.error(r.message + _term(g[i], [order[i]]))
    bad = np.triu(hmask & (Hess != 0))
    if not bad.any():
        return
    i, j = _first(bad)
    r = rule(name, tuple(sorted((_kind(i, n, nh), _kind(j, n, nh)))))
    c = Hess[i, j] / (2 if i == j else 1)
    raise r.error(r.message + _term(c, [order[i], order[j]]))


def _check_massless(M: Any, B: Any, Bh: Any, ys: tuple, q: tuple, qdot: tuple,
                    hdot: tuple) -> None:
    rows = list(ys)
    if not (M[rows].any() or B[rows].any() or Bh[rows].any()):
        return
    for y in ys:
        for what, A, cols, energy in (("inertia", M, qdot, "T"), ("damping", B, qdot, "R"),
                                      ("damping", Bh, hdot, "R")):
            row = A[y]
            if row.any():
                j = int(np.nonzero(row)[0][0])
                c = row[j] / (2 if A is not Bh and j == y else 1)
                c = -c if A is Bh else c
                raise MasslessError(f"massless: coordinate {q[y]} has {what} (a term of "
                                    f"{energy} in its rate), got term "
                                    f"{_term(c, [qdot[y], cols[j]])}")

