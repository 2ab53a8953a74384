"""Static condensation: eliminating massless coordinates from the equations.

A coordinate y with no inertia and no damping (a wheel node between a
suspension spring and a tire, with no unsprung mass) is in static
equilibrium at every instant.  Split ``q = (q, y)``; the rows of y read
``C_yq q + C_yy y = F_y + Kh_y h`` (no M, B or Bh there, by definition), so

    y = Gq q + Gh h + g0,   Gq = -C_yy^-1 C_yq,  Gh = C_yy^-1 Kh_y,  g0 = C_yy^-1 F_y

and the kept rows become ``M q'' + B q' + C' q = F' + Kh' h + Bh h'`` with the
Schur complements

    C'  = C_qq - C_qy C_yy^-1 C_yq
    Kh' = Kh_q - C_qy C_yy^-1 Kh_y
    F'  = F_q  - C_qy C_yy^-1 F_y

(a spring c_r from q to y and a tire c_g from y to the road h give
``C' = Kh' = c_r c_g / (c_r + c_g)``: two springs in series, the paper's
eq. (1)).

**Canonical form of symbolic entries.**  The terms of Pi (as written, the
arguments of its top-level sum) that hold a massless coordinate are the
elements attached to it; massless coordinates that share such terms form a
group, condensed together.  Each entry of C', Kh', F' is

    (the entry of the terms that hold no massless coordinate, expanded as by derive)
    + sum over groups g of  cancel(entry of g's terms - its Schur correction)

so a group's contribution is one fraction ``p/q`` put over one denominator by
``sympy.cancel`` (numerator and denominator expanded, no common factor; a
polynomial if the division is exact); every entry of the recovery map is
``cancel`` of its value too.  A group is usually one node, so a body on n
wheels gets a sum of n series rates, ``sum_j c_j c_gj/(c_j + c_gj)``, rather
than one fraction over the product of n denominators.  Numbers (no symbol)
are left as sympy computes them.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from typing import Any

from .exceptions import MasslessError

__all__ = ["canonical", "condense_symbolic", "condense_numeric"]


def canonical(e: Any) -> Any:
    """A condensed symbolic entry in its canonical form: ``sympy.cancel(e)``.

    One fraction of expanded polynomials without common factors (a
    polynomial when it divides out); an entry without symbols is returned as is.
    """
    import sympy

    e = sympy.sympify(e)
    return sympy.cancel(e) if e.free_symbols else e


def condense_symbolic(full: dict, parts: Sequence[tuple[list, dict]], kept: Sequence[int],
                      ys: Sequence[int], v: Any, *,
                      draws: Callable[[Sequence[Any]], Any]) -> tuple[dict, tuple]:
    """Eliminate the massless coordinates `ys` from sympy matrices.

    Parameters
    ----------
    full : dict of str to ImmutableMatrix
        ``C`` (n, n), ``Kh`` (n, nh), ``F`` (n, 1) of the terms that hold no
        massless coordinate (all coordinates, massless rows zero).
    parts : sequence of (members, dict)
        One per group: its massless coordinates (positions in q) and the
        ``C``, ``Kh``, ``F`` of its own terms (same shapes).
    kept, ys : sequence of int
        Positions in q of the kept coordinates (in order) and of the massless
        ones (in the order of the recovery map).
    v : Variables
        For the names in messages.
    draws : callable
        ``draws(params)`` yields ``{symbol: float}`` positive test values.

    Returns
    -------
    reduced : dict
        ``C`` (k, k), ``Kh`` (k, nh), ``F`` (k, 1) of the kept coordinates.
    recovery : tuple
        ``(Gq, Gh, g0)``, shapes (len(ys), k), (len(ys), nh), (len(ys), 1).
    """
    import sympy

    nh = full["Kh"].shape[1]
    where = {i: r for r, i in enumerate(kept)}
    row_of_y = {y: r for r, y in enumerate(ys)}
    extra: dict = {"C": {}, "Kh": {}, "F": {}}
    Gq = sympy.zeros(len(ys), len(kept))
    Gh = sympy.zeros(len(ys), nh)
    g0 = sympy.zeros(len(ys), 1)
    frac = _Fractions()
    for members, mats in parts:
        C, Kh, F = mats["C"], mats["Kh"], mats["F"]
        touched = [i for i in kept
                   if any(C[i, j] != 0 for j in members) or any(C[i, j] != 0 for j in kept)
                   or any(Kh[i, k] != 0 for k in range(nh)) or F[i, 0] != 0]
        Cyy = C.extract(members, members)
        _check_regular(Cyy, [v.q[y] for y in members], draws)
        # C_yy^-1 = adj(C_yy) / det(C_yy): every entry below is (polynomial) / det
        det = Cyy[0, 0] if len(members) == 1 else sympy.expand(Cyy.det(method="berkowitz"))
        adj = sympy.ones(1, 1) if len(members) == 1 else Cyy.adjugate(method="berkowitz")
        rhs = (C.extract(members, touched).row_join(Kh.extract(members, list(range(nh))))
               .row_join(F.extract(members, [0])))
        X = (adj * rhs).applyfunc(sympy.expand)             # C_yy^-1 rhs = X / det
        corr = (C.extract(touched, members) * X).applyfunc(sympy.expand)
        t = len(touched)
        for a, i in enumerate(touched):
            for b, j in enumerate(touched):
                frac.add(extra["C"], (where[i], where[j]), C[i, j] * det - corr[a, b], det)
            for k in range(nh):
                frac.add(extra["Kh"], (where[i], k), Kh[i, k] * det - corr[a, t + k], det)
            frac.add(extra["F"], (where[i], 0), F[i, 0] * det - corr[a, t + nh], det)
        for r, y in enumerate(members):
            row = row_of_y[y]
            for b, j in enumerate(touched):
                Gq[row, where[j]] = frac(-X[r, b], det)
            for k in range(nh):
                Gh[row, k] = frac(X[r, t + k], det)
            g0[row, 0] = frac(X[r, t + nh], det)

    reduced = {}
    for key in ("C", "Kh", "F"):
        cols = list(kept) if key == "C" else list(range(full[key].shape[1]))
        base = full[key].extract(list(kept), cols)
        out = sympy.Matrix(base)
        for (i, j), pieces in extra[key].items():
            out[i, j] = sympy.Add(base[i, j], *pieces)
        reduced[key] = sympy.ImmutableMatrix(out)
    return reduced, (sympy.ImmutableMatrix(Gq), sympy.ImmutableMatrix(Gh),
                     sympy.ImmutableMatrix(g0))


class _Fractions:
    """``p/q`` (polynomials) in the canonical form of :func:`canonical`, within one call.

    The core of ``sympy.cancel`` (cancellation in sympy's polynomial ring
    over the symbols of p and q) without its preprocessing, which costs 15x
    more here; the tests check that the two agree.  Results are remembered
    for the call (the left and right wheels of an axle give the same ones).
    """

    def __init__(self) -> None:
        self.memo: dict = {}

    def __call__(self, p: Any, q: Any) -> Any:
        import sympy

        p = sympy.expand(p)
        if p == 0:
            return sympy.S.Zero
        if not (p.free_symbols or q.free_symbols):
            return p / q
        out = self.memo.get((p, q))
        if out is None:
            from sympy.polys.rings import sring

            _, (P, Q) = sring((p, q))
            P, Q = P.cancel(Q)
            out = self.memo[(p, q)] = P.as_expr() / Q.as_expr()
        return out

    def add(self, into: dict, ij: tuple, p: Any, q: Any) -> None:
        """Append ``p/q`` to the pieces of entry `ij` unless it is 0."""
        e = self(p, q)
        if e != 0:
            into.setdefault(ij, []).append(e)


def _no_stiffness(name: Any) -> MasslessError:
    return MasslessError(f"massless: coordinate {name} has no stiffness (no term of Pi in it), "
                         f"so its static position is undetermined")


def _singular(names: list, why: str) -> MasslessError:
    return MasslessError(f"massless: the stiffness block C_yy of {[str(n) for n in names]} "
                         f"must be regular, got {why}")


def _check_regular(Cyy: Any, names: list, draws: Callable[[Sequence[Any]], Any]) -> None:
    """Refuse a singular C_yy (see :func:`lagrange.derive`, MasslessError)."""
    import numpy as np
    import sympy

    m = Cyy.shape[0]
    for r in range(m):
        if all(Cyy[r, c] == 0 for c in range(m)):
            raise _no_stiffness(names[r])
    params = sorted(Cyy.free_symbols, key=str)
    if not params:
        if all(e.is_Rational for e in Cyy):
            if Cyy.det() == 0:
                raise _singular(names, "determinant 0")
            return
        _check_rank(np.array(Cyy.tolist(), dtype=float), names)
        return
    if sympy.expand(Cyy.det(method="berkowitz")) == 0:
        raise _singular(names, "a determinant that is identically 0")
    for draw in draws(params):
        # exact rationals where the entries allow: sqrt(c**2) - c is then exactly 0
        vals = {s: sympy.Rational(round(x * 2**20), 2**20) for s, x in draw.items()}
        at = f" at {({str(s): float(x) for s, x in vals.items()})}"
        A = Cyy.xreplace(vals)
        if all(e.is_Rational for e in A):
            if A.det() == 0:
                raise _singular(names, f"determinant 0{at}")
            continue
        _check_rank(np.array(A.evalf().tolist(), dtype=float), names, at)


def _check_rank(A: Any, names: list, at: str = "") -> None:
    import numpy as np

    rank = np.linalg.matrix_rank(A)
    if rank < A.shape[0]:
        raise _singular(names, f"numerical rank {rank} < {A.shape[0]}{at}")


def condense_numeric(C: Any, Kh: Any, F: Any, kept: Sequence[int], ys: Sequence[int],
                     names: Sequence[Any]) -> tuple:
    """Eliminate the massless coordinates `ys` from float matrices.

    Parameters
    ----------
    C : ndarray, shape (n, n)
    Kh : ndarray, shape (n, nh)
    F : ndarray, shape (n, 1)
    kept, ys : sequence of int
        Positions of the kept and of the massless coordinates.
    names : sequence
        The coordinates, for messages.

    Returns
    -------
    tuple of ndarray
        ``(C', Kh', F', Gq, Gh, g0)`` with the shapes of :class:`lagrange.Recovery`;
        C' symmetric exactly (the mean of the solve's result and its transpose).
    """
    import numpy as np

    kept, ys = list(kept), list(ys)
    Cy = C[ys]
    Cyy = Cy[:, ys]
    empty = ~Cyy.any(axis=1)
    if empty.any():
        raise _no_stiffness(names[ys[int(np.flatnonzero(empty)[0])]])
    _check_rank(Cyy, [names[y] for y in ys])
    Cky = C[kept][:, ys]
    rhs = np.hstack([Cy[:, kept], Kh[ys], F[ys]])
    X = np.linalg.solve(Cyy, rhs)
    k, nh = len(kept), Kh.shape[1]
    corr = Cky @ X
    Cs = C[kept][:, kept] - corr[:, :k]
    Cs = 0.5 * (Cs + Cs.T)           # the Schur complement is symmetric: keep it so exactly
    return (Cs, Kh[kept] - corr[:, k:k + nh],
            F[kept] - corr[:, k + nh:], 0.0 - X[:, :k], X[:, k:k + nh] + 0.0,
            X[:, k + nh:] + 0.0)
