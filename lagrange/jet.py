"""Second-order jets with float coefficients: the numeric algebra's numbers.

A :class:`Jet` is a function of named variables known to second order about
a point x0 (where each :class:`Variable` was made):

    f(x0 + dx) = c + sum_k g_k dx_k + sum_t s_t (u_t . dx)(v_t . dx) + O(|dx|^3)

``c`` is a float, ``g`` a sparse gradient ``{variable id: float}``, and the
second-order part is kept as a list ``H`` of rank-one products
``(s_t, u_t, v_t)`` of sparse linear forms (dicts), not as a Hessian: the
square of a deflection ``(zw - w)**2`` is one entry whatever its length, and
:mod:`lagrange.numeric` turns all of them into one dense Hessian with two
matrix products.  Arithmetic is truncated second-order arithmetic (products
and functions drop what is beyond second order), which is exact for the
polynomials of degree 2 that :func:`lagrange.derive` takes and is what
:func:`lagrange.linearize` needs.

A jet remembers, in ``note``, the first thing that was dropped: a product
of degree 3 or more (``("degree", ...)``) or a non-polynomial function
(``("function", ...)``), so that :func:`lagrange.derive` can refuse it as
the sympy path does, and a function that is not twice differentiable or not
real at the point (``("bad", ...)``), which both refuse.  The degree test is
exact for the gradient part and structural for the second-order part: a
product whose cubic terms cancel exactly is still counted as cubic.

Numbers mixed in may be Python or numpy ints and floats; complex numbers,
booleans and other objects (a sympy expression) are refused at once.
nan and infinities pass through the arithmetic and are refused by
:func:`lagrange.derive` / :func:`lagrange.linearize` with the term they are
in.  No sympy is imported.
"""

from __future__ import annotations

import itertools
import math
import numbers
import os
import secrets
from typing import Any

from .exceptions import InvalidNumberError, LagrangeError, NotSmoothError

__all__ = ["Jet", "Variable", "jet_sum", "as_jet"]

def _fresh_ids() -> None:
    """Variable ids from a random start, new in every process (forks included), so that
    variables unpickled from another process never take the id of a local one."""
    global _IDS
    _IDS = itertools.count(secrets.randbits(40) << 24)


_IDS = itertools.count()
_fresh_ids()
os.register_at_fork(after_in_child=_fresh_ids)

# note severities
_DROPPED, _BAD = 1, 2


def _merge_notes(n1: Any, n2: Any) -> Any:
    if n2 is None:
        return n1
    if n1 is None or n2[0] > n1[0]:
        return n2
    return n1


def _nonzero(d: dict) -> bool:
    return any(d.values())


def _H_nonzero(H: list) -> bool:
    return any(s and _nonzero(u) and _nonzero(v) for s, u, v in H)


def _real(o: Any, what: str = "a number") -> float:
    """A number mixed into a jet, as a float (numbers only; bool and complex refused)."""
    if isinstance(o, bool) or not isinstance(o, numbers.Real):
        if isinstance(o, numbers.Complex):
            raise InvalidNumberError(f"numeric algebra: {what} must be real, got {o!r}")
        raise LagrangeError(f"numeric algebra: {what} must be a real number or a numeric "
                            f"variable expression, got {type(o).__name__} {o!r}")
    try:
        return float(o)
    except OverflowError:
        raise InvalidNumberError(f"numeric algebra: {what} must be within double range, "
                                 f"got {o!r}") from None


class Jet:
    """A function of the variables to second order; see the module docstring.

    Attributes
    ----------
    c : float
        The value at the point.
    g : dict of int to float
        The gradient, by variable id (do not modify: dicts are shared).
    H : list of (float, dict, dict)
        The second-order part, ``sum s (u . dx)(v . dx)``.
    note : tuple or None
        What was dropped or found not smooth (see the module docstring).
    """

    __slots__ = ("c", "g", "H", "note")

    def __init__(self, c: float, g: dict, H: list, note: Any = None):
        self.c = c
        self.g = g
        self.H = H
        self.note = note

    def __repr__(self) -> str:
        return f"Jet(c={self.c!r}, g={self.g!r}, H=<{len(self.H)} products>)"

    # -- sums ------------------------------------------------------------------

    def __add__(self, o: Any) -> Jet:
        cls = o.__class__
        if cls is not Jet and cls is not Variable and not isinstance(o, Jet):
            return Jet(self.c + (o if cls is float or cls is int else _real(o)), self.g,
                       self.H, self.note)
        g = self.g.copy()
        get = g.get
        for k, x in o.g.items():
            g[k] = get(k, 0.0) + x
        note = self.note if o.note is None else _merge_notes(self.note, o.note)
        return Jet(self.c + o.c, g, self.H + o.H if o.H else self.H, note)

    __radd__ = __add__

    def __neg__(self) -> Jet:
        return Jet(-self.c, {k: -x for k, x in self.g.items()},
                   [(-s, u, v) for s, u, v in self.H], self.note)

    def __pos__(self) -> Jet:
        return self

    def __sub__(self, o: Any) -> Jet:
        cls = o.__class__
        if cls is not Jet and cls is not Variable and not isinstance(o, Jet):
            return Jet(self.c - (o if cls is float or cls is int else _real(o)), self.g,
                       self.H, self.note)
        g = self.g.copy()
        get = g.get
        for k, x in o.g.items():
            g[k] = get(k, 0.0) - x
        H = self.H + [(-s, u, v) for s, u, v in o.H] if o.H else self.H
        note = self.note if o.note is None else _merge_notes(self.note, o.note)
        return Jet(self.c - o.c, g, H, note)

    def __rsub__(self, o: Any) -> Jet:
        return (-self).__add__(o)

    # -- products --------------------------------------------------------------

    def _scaled(self, k: float) -> Jet:
        g, H = self.g, self.H
        return Jet(self.c * k, {i: x * k for i, x in g.items()} if g else g,
                   [(s * k, u, v) for s, u, v in H] if H else H, self.note)

    def __mul__(self, o: Any) -> Jet:
        cls = o.__class__
        if cls is not Jet and cls is not Variable and not isinstance(o, Jet):
            return self._scaled(o if cls is float else _real(o))
        a, b = self, o
        if not a.g and not a.H:
            return b._scaled(a.c)._with(a.note)
        if not b.g and not b.H:
            return a._scaled(b.c)._with(b.note)
        ac, bc = a.c, b.c
        g = {i: ac * x for i, x in b.g.items()} if ac else {}
        if bc:
            get = g.get
            for i, x in a.g.items():
                g[i] = get(i, 0.0) + bc * x
        H = [(ac * s, u, v) for s, u, v in b.H] if ac else []
        if bc and a.H:
            H += [(bc * s, u, v) for s, u, v in a.H]
        if a.g and b.g:
            H.append((1.0, a.g, b.g))
        note = _merge_notes(a.note, b.note)
        ah, bh = a.H and _H_nonzero(a.H), b.H and _H_nonzero(b.H)
        if (ah and (bh or _nonzero(b.g))) or (bh and _nonzero(a.g)):
            note = _merge_notes(note, (_DROPPED, "degree", (a, b)))
        return Jet(ac * bc, g, H, note)

    __rmul__ = __mul__

    def _with(self, note: Any) -> Jet:
        if note is not None:
            self.note = _merge_notes(self.note, note)
        return self

    def __truediv__(self, o: Any) -> Jet:
        if type(o) is not Jet and not isinstance(o, Jet):
            return self._scaled(1.0 / _real(o))
        return self * o._reciprocal()

    def __rtruediv__(self, o: Any) -> Jet:
        return self._reciprocal()._scaled(_real(o))

    def _reciprocal(self) -> Jet:
        c = self.c
        if not self.g and not self.H:
            if c == 0:
                raise InvalidNumberError("numeric algebra: division by zero")
            return Jet(1.0 / c, {}, [], self.note)
        if c == 0:
            return self._bad("1/", "is not defined where its argument is 0")
        return self._apply("1/", 1.0 / c, -1.0 / c**2, 2.0 / c**3)

    def __pow__(self, n: Any) -> Jet:
        if n.__class__ is not int or n != 2:
            if isinstance(n, Jet):
                return _exp(n * _log(self))
            n = _real(n, "an exponent")
        if n == 2:
            c = self.c
            H = [(2.0 * c * s, u, v) for s, u, v in self.H] if c and self.H else []
            if self.g:
                H.append((1.0, self.g, self.g))
            note = self.note
            if self.H and _H_nonzero(self.H):
                note = _merge_notes(note, (_DROPPED, "degree", (self, self)))
            return Jet(c * c, {i: 2.0 * c * x for i, x in self.g.items()} if c else {}, H,
                       note)
        if n == int(n) and n >= 0:
            out: Jet = Jet(1.0, {}, [], self.note)
            for _ in range(int(n)):
                out = out * self
            return out
        c = self.c
        if not self.g and not self.H:
            if c < 0 or (c == 0 and n < 0):
                raise InvalidNumberError(f"numeric algebra: {c!r}**{n!r} is not a real number")
            return Jet(c**n, {}, [], self.note)
        if c < 0 and n != int(n):
            return self._bad(f"**{n:g} of ", f"is not real where its argument is {c!r} < 0")
        if c == 0 and (n < 2 and n != int(n) or n < 0):
            return self._bad(f"**{n:g} of ", "is not twice differentiable where its "
                                             "argument is 0")
        if c == 0:
            return self._apply(f"**{n:g} of ", 0.0, 0.0, n * (n - 1) * 0.0 ** (n - 2))
        return self._apply(f"**{n:g} of ", c**n, n * c ** (n - 1), n * (n - 1) * c ** (n - 2))

    def __rpow__(self, a: Any) -> Jet:
        a = _real(a, "a base")
        if a <= 0:
            return self._bad(f"{a!r}**", "is not real (or not smooth) for a base <= 0")
        return _exp(self._scaled(math.log(a)))

    # -- functions -------------------------------------------------------------

    def _apply(self, name: str, f0: float, f1: float, f2: float) -> Jet:
        """``f(self)`` to second order, from f and its derivatives at ``self.c``."""
        H = [(f1 * s, u, v) for s, u, v in self.H] if f1 and self.H else []
        if f2 and self.g:
            H.append((0.5 * f2, self.g, self.g))
        note = self.note
        if _nonzero(self.g) or (self.H and _H_nonzero(self.H)):
            note = _merge_notes(note, (_DROPPED, "function", name, (self,)))
        return Jet(f0, {i: f1 * x for i, x in self.g.items()} if f1 else {}, H, note)

    def _bad(self, name: str, reason: str) -> Jet:
        """A jet marked as not smooth at the point: derive and linearize refuse it."""
        return Jet(math.nan, {}, [], _merge_notes(self.note, (_BAD, "bad", name, (self,),
                                                               reason)))

    def variables(self) -> set:
        """The ids of the variables this jet depends on (gradient or second order)."""
        out = set(self.g)
        for _, u, v in self.H:
            out.update(u)
            out.update(v)
        return out


class Variable(Jet):
    """A named variable: value `at` (the expansion point), gradient 1 in itself.

    Made by :meth:`lagrange.NumericAlgebra.variables`; ids are unique in the
    process, so variables of different calls never mix.
    """

    __slots__ = ("name", "id")

    def __init__(self, name: str, at: float = 0.0):
        vid = next(_IDS)
        c = at if at.__class__ is float else _real(at, f"the point of {name}")
        if not math.isfinite(c):
            raise InvalidNumberError(f"at: the point of {name} must be finite, got {c!r}")
        self.c, self.g, self.H, self.note = c, {vid: 1.0}, [], None
        self.name = name if name.__class__ is str else str(name)
        self.id = vid

    def __repr__(self) -> str:
        return f"Variable({self.name!r}, at={self.c!r})"

    def __str__(self) -> str:
        return self.name

    def __mul__(self, o: Any) -> Jet:
        if o.__class__ is float:
            return Jet(self.c * o, {self.id: o}, [], None)
        return Jet.__mul__(self, o)

    __rmul__ = __mul__


def as_jet(x: Any, what: str) -> Jet:
    """`x` as a jet: a jet itself, or a real number as a constant (`what` names it)."""
    if isinstance(x, Jet):
        return x
    if isinstance(x, bool) or not isinstance(x, numbers.Real):
        raise LagrangeError(f"{what}: must be a real number or an expression of the numeric "
                            f"algebra's variables, got {type(x).__name__} {x!r}")
    return Jet(_real(x, what), {}, [], None)


def jet_sum(terms: Any) -> Any:
    """The sum of jets and numbers, accumulated in place (faster than repeated ``+``)."""
    c = 0.0
    g: dict = {}
    H: list = []
    note = None
    get = g.get
    any_jet = False
    for t in terms:
        cls = t.__class__
        if cls is not Jet and cls is not Variable and not isinstance(t, Jet):
            c += t if cls is float else _real(t)
            continue
        any_jet = True
        c += t.c
        for k, x in t.g.items():
            g[k] = get(k, 0.0) + x
        if t.H:
            H += t.H
        if t.note is not None:
            note = _merge_notes(note, t.note)
    return Jet(c, g, H, note) if any_jet else c


# -- the functions of the algebra (numbers or jets) ----------------------------------

def _function(name: str, f: Any, d1: Any, d2: Any, domain: Any = None) -> Any:
    """A function of one argument for numbers (``f``) and jets (value and derivatives).

    `domain(c)` returns a reason (str) when f is not smooth or not real at c.
    """
    def apply(x: Any) -> Any:
        jet = isinstance(x, Jet)
        if not jet or (not x.g and not x.H):       # a number: no derivative needed
            c = x.c if jet else _real(x, f"the argument of {name}")
            try:
                value = f(c)
            except (ValueError, ZeroDivisionError, OverflowError):
                raise InvalidNumberError(f"numeric algebra: {name}({c!r}) is not a real "
                                         f"number") from None
            return Jet(value, {}, [], x.note) if jet else value
        c = x.c
        why = domain(c) if domain else None
        if why:
            return x._bad(name, why)
        return x._apply(name, f(c), d1(c), d2(c))

    apply.__name__ = name
    apply.__doc__ = f"``{name}`` of a number, or of a jet to second order."
    return apply


def _sqrt_domain(c: float) -> str | None:
    if c < 0:
        return f"is not real at {c!r} < 0"
    if c == 0:
        return "is not twice differentiable at 0"
    return None


def _log_domain(c: float) -> str | None:
    return None if c > 0 else f"is not defined (or not real) at {c!r} <= 0"


def _arc_domain(c: float) -> str | None:
    return None if -1 < c < 1 else f"is not twice differentiable (or not real) at {c!r}"


def _tan_domain(c: float) -> str | None:
    return None if math.cos(c) != 0 else f"is not defined at {c!r}"


sin = _function("sin", math.sin, math.cos, lambda c: -math.sin(c))
cos = _function("cos", math.cos, lambda c: -math.sin(c), lambda c: -math.cos(c))
tan = _function("tan", math.tan, lambda c: 1 + math.tan(c) ** 2,
                lambda c: 2 * math.tan(c) * (1 + math.tan(c) ** 2), _tan_domain)
sqrt = _function("sqrt", math.sqrt, lambda c: 0.5 / math.sqrt(c),
                 lambda c: -0.25 / c / math.sqrt(c), _sqrt_domain)
_exp = _function("exp", math.exp, math.exp, math.exp)
_log = _function("log", math.log, lambda c: 1.0 / c, lambda c: -1.0 / c**2, _log_domain)
atan = _function("atan", math.atan, lambda c: 1.0 / (1 + c * c),
                 lambda c: -2.0 * c / (1 + c * c) ** 2)
asin = _function("asin", math.asin, lambda c: 1.0 / math.sqrt(1 - c * c),
                 lambda c: c / (1 - c * c) ** 1.5, _arc_domain)
acos = _function("acos", math.acos, lambda c: -1.0 / math.sqrt(1 - c * c),
                 lambda c: -c / (1 - c * c) ** 1.5, _arc_domain)
exp, log = _exp, _log


def atan2(y: Any, x: Any) -> Any:
    """``atan2(y, x)`` of numbers, or of jets to second order (rad)."""
    if not isinstance(y, Jet) and not isinstance(x, Jet):
        return math.atan2(_real(y, "the argument of atan2"), _real(x, "the argument of atan2"))
    y, x = as_jet(y, "the argument of atan2"), as_jet(x, "the argument of atan2")
    y0, x0 = y.c, x.c
    r2 = x0 * x0 + y0 * y0
    if r2 == 0:
        return (y + x)._bad("atan2", "is not defined at (0, 0)")
    # d/dy = x/r², d/dx = -y/r²; second derivatives of atan2 at (y0, x0)
    fy, fx = x0 / r2, -y0 / r2
    fyy, fxx, fxy = -2 * x0 * y0 / r2**2, 2 * x0 * y0 / r2**2, (y0 * y0 - x0 * x0) / r2**2
    dy = Jet(0.0, y.g, y.H, y.note)
    dx = Jet(0.0, x.g, x.H, x.note)
    out = jet_sum([math.atan2(y0, x0), dy * fy, dx * fx, (dy * dy) * (0.5 * fyy),
                   (dx * dx) * (0.5 * fxx), (dx * dy) * fxy])
    if _nonzero(y.g) or _nonzero(x.g) or y.H or x.H:
        out.note = _merge_notes(out.note, (_DROPPED, "function", "atan2", (y, x)))
    return out


def describe(note: tuple, names: dict) -> tuple[type, str]:
    """The exception class and message of a jet's note, with the variables' names."""
    from .exceptions import NotLinearError

    def which(jets: tuple) -> str:
        ids = set().union(*(j.variables() for j in jets))
        shown = sorted(names.get(i, "<a variable not in q, qdot, h, hdot>") for i in ids)
        return ", ".join(shown) if shown else "no variable"

    kind = note[1]
    if kind == "bad":
        _, _, fname, jets, reason = note
        return NotSmoothError, f"{fname}(an expression in {which(jets)}) {reason}"
    if kind == "degree":
        return NotLinearError, (f"must be quadratic in the state variables, got a term of "
                                f"degree 3 or more in {which(note[2])}")
    return NotLinearError, (f"must be a polynomial (quadratic form) in the state variables, "
                            f"got {note[2]}(an expression in {which(note[3])}) (for smooth "
                            f"energies use lagrange.linearize)")

