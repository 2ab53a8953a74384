"""Expansion of an energy into terms ``number * parameters * state monomial``.

A small dict-based polynomial expander, much faster than ``sympy.expand``
for the sums of squares of linear forms that energies are.  Every symbol is a
generator: the state variables (q, q', h, h') and the parameters alike; an
object that is neither a symbol nor a sum, product or positive integer power
(``1/a``, ``sqrt(2)``, ``f(c)``) is an opaque parameter factor.  A term is
kept as ``(state, params) -> number`` with ``state`` and ``params`` sorted
tuples of generator ids (repeated for powers); numbers are Python ``int``,
``Fraction`` or ``float`` while expanding, and sympy numbers again in the
coefficients handed back.

With ``order=2`` (:func:`lagrange.linearize`) the expander computes the
second-order Taylor polynomial instead: each state variable is shifted to
its expansion point (``x -> x0 + x``), products drop the terms of degree 3
or more in the state, and a function of the state (``sin``, ``sqrt``, any
differentiable sympy function of one or more arguments) is replaced by

    f(u0 + du) = f(u0) + sum_k f_k du_k + 1/2 sum_kl f_kl du_k du_l + O(3)

with the derivatives of f evaluated at the point ``u0`` by sympy.

Parameter factors and numbers are checked once each, as they are first
met: nan, an infinity, a complex number or a Float beyond double range
raise :class:`BadNumber` (a float product that overflows is caught by the
caller, which sees the coefficients).

The coefficients are rebuilt as sympy expressions in sympy's own canonical
form (equal to ``sympy.expand`` of the same coefficient for exact numbers;
with floats the sums may be rounded in another order, a last-bit difference).  For products of
commutative Symbols, the usual case, :func:`build` sorts the arguments by a
tuple key that reproduces ``Basic.compare`` and assembles ``Mul`` and ``Add``
from them directly; a probe at first use and the tests check the result
against sympy's constructors.

That shortcut uses private sympy names (``Mul._from_args``,
``Add._from_args``, ``_hashable_content``, ``ordering_of_classes``); it is
kept because the gain is real at every size measured
(``python -m benchmarks.engine``, sympy cache cleared, both interleaved):
one entry is built 2-3x faster than by ``sympy.Add(*[sympy.Mul(...)])``
with 1-2 terms and 5-19x faster with 3 or more (public ``Add`` sorts by
``Basic.compare`` pairwise), so a whole symbolic ``derive`` is 1.3-2x faster
at 5 DOF and 2.2-2.9x at 16-35 DOF.  It pays from the first entry and the
smallest system, so no size threshold is applied; if sympy moves those
names the probe fails and the public constructors are used (same results,
slower).
"""

from __future__ import annotations

import math
from fractions import Fraction
from typing import Any

__all__ = ["BadNumber", "BuildCache", "Expander", "NonPolynomial", "NotSmooth", "build",
           "exact_product"]


class NonPolynomial(Exception):
    """Internal: a factor that is not polynomial in the state variables."""

    def __init__(self, factor: Any):
        super().__init__(str(factor))
        self.factor = factor


class BadNumber(Exception):
    """Internal: nan, an infinity, a complex number or an out-of-range Float in an energy."""

    def __init__(self, factor: Any, reason: str):
        super().__init__(f"{reason}: {factor}")
        self.factor = factor
        self.reason = reason


class NotSmooth(Exception):
    """Internal (``order=2``): a function that is not twice differentiable, or not real,
    at the expansion point."""

    def __init__(self, factor: Any, reason: str):
        super().__init__(f"{factor}: {reason}")
        self.factor = factor
        self.reason = reason


def _merge(a: tuple, b: tuple) -> tuple:
    if not a:
        return b
    if not b:
        return a
    return tuple(sorted(a + b))


def _mul(p: dict, r: dict) -> dict:
    out: dict = {}
    get = out.get
    for (s1, c1), n1 in p.items():
        for (s2, c2), n2 in r.items():
            key = (_merge(s1, s2), _merge(c1, c2))
            out[key] = get(key, 0) + n1 * n2
    return out


def _mul_truncated(p: dict, r: dict, order: int) -> dict:
    """:func:`_mul` without the terms of degree > `order` in the state."""
    out: dict = {}
    get = out.get
    for (s1, c1), n1 in p.items():
        d1 = order - len(s1)
        for (s2, c2), n2 in r.items():
            if len(s2) > d1:
                continue
            key = (_merge(s1, s2), _merge(c1, c2))
            out[key] = get(key, 0) + n1 * n2
    return out


def _exact(n: Any) -> Any:
    """A Fraction that is a whole number as an int (ints are much faster)."""
    return n.numerator if type(n) is Fraction and n.denominator == 1 else n


def exact_product(a: Any, b: Any) -> Any:
    """``a * b`` of two int, Fraction or float numbers, a whole Fraction as an int."""
    return _exact(a * b)


def _times(scale: Any, scaled: tuple[Any, dict]) -> tuple[Any, dict]:
    s = scaled[0]
    return (scale if s == 1 and type(s) is int else _exact(scale * s)), scaled[1]


def _scale(p: dict, scale: Any) -> dict:
    return {key: _exact(n * scale) for key, n in p.items()}


def _add_into(out: dict, p: dict) -> None:
    get = out.get
    for key, n in p.items():
        out[key] = get(key, 0) + n


#: Functions whose derivative sympy gives as 0 (or not at all) although they
#: jump: refused with a state argument by ``order=2``.
_STEPS = ("floor", "ceiling", "frac", "sign", "Heaviside", "DiracDelta")


class Expander:
    """Expands sympy expressions over a fixed set of state symbols.

    Parameters
    ----------
    index : dict of sympy.Symbol to int
        The state variables and their ids (ids must be >= 0).
    order : int, optional
        None (default): exact expansion, a non-polynomial factor raises
        :class:`NonPolynomial`.  2: the second-order Taylor polynomial about
        `about` (module docstring).
    about : dict of int to sympy expression, optional
        With ``order=2``: the expansion point of the state variables by id
        (parameters only; absent ids expand about 0).
    """

    def __init__(self, index: dict, *, order: int | None = None, about: dict | None = None):
        import sympy

        self.sympy = sympy
        self.index = index
        self.state = frozenset(index)
        self.param_id: dict = {}
        self.params: list = []
        self.cache = BuildCache()
        self.order = order
        self.mul = _mul if order is None else (lambda p, r: _mul_truncated(p, r, order))
        self.shift: dict = {}
        self._derivatives: dict = {}
        self._dummies: list = []
        for k, value in (about or {}).items():
            scale, p = self._scaled(sympy.sympify(value))
            p = p if scale == 1 and type(scale) is int else _scale(p, scale)
            if p:
                self.shift[k] = p

    def _param(self, x: Any) -> int:
        k = self.param_id.get(x)
        if k is None:
            if not x.is_Symbol:
                self._check_factor(x)
            k = self.param_id[x] = len(self.params)
            self.params.append(x)
        return k

    def _check_factor(self, x: Any) -> None:
        """Refuse nan, infinities, complex numbers and Floats beyond double range."""
        S = self.sympy.S
        bad = (S.NaN, S.Infinity, S.NegativeInfinity, S.ComplexInfinity)
        if x in bad or x.has(*bad):
            raise BadNumber(x, "must hold finite numbers only")
        if x.has(S.ImaginaryUnit) or (x.is_number and x.is_extended_real is False):
            raise BadNumber(x, "must be real (no complex number)")
        if x.is_Float and not math.isfinite(float(x)):
            raise BadNumber(x, "must hold numbers within double range (about 1.8e308)")

    def _number(self, x: Any) -> Any:
        """`x` as int, Fraction or float; None for a number kept as an opaque factor.

        A Float is read as a Python float only if it is one exactly (53-bit
        precision, in range): ``Float('0.1', 30)`` or ``Float('1e-400')``
        stay sympy numbers rather than losing digits or becoming 0.
        """
        if x.is_Integer:
            return int(x)
        if x.is_Rational:
            return Fraction(int(x.p), int(x.q))
        if x.is_Float:
            f = float(x)
            if math.isfinite(f) and x._prec == 53 and self.sympy.Float(f)._mpf_ == x._mpf_:
                return f
        return None

    def poly(self, e: Any) -> dict:
        """``{(state ids, param ids): number}`` of expression `e`.

        Raises
        ------
        NonPolynomial
            A factor that is not a polynomial in the state variables (``order=None``).
        NotSmooth
            A function not twice differentiable, or not real, at the point (``order=2``).
        BadNumber
            nan, an infinity, a complex number or a Float beyond double range.
        """
        scale, p = self._scaled(e)
        return p if scale == 1 and type(scale) is int else _scale(p, scale)

    def _scaled(self, e: Any) -> tuple[Any, dict]:
        """``(scale, poly)`` with ``poly(e) = scale * poly``.

        The numbers of products (sympy puts them first: the 1/2 of an
        energy) are carried as a scale instead of multiplied into every
        term, so the expansion itself stays in int arithmetic; a sum whose
        terms share one scale keeps it.
        """
        k = self.index.get(e)
        if k is not None:
            shift = self.shift.get(k)
            if shift is None:
                return 1, {((k,), ()): 1}
            return 1, {((k,), ()): 1, **shift}
        if e.is_Symbol:
            return 1, {((), (self._param(e),)): 1}
        if e.is_Number:
            n = self._number(e)
            if n is not None:
                return 1, ({((), ()): n} if n != 0 else {})
            return 1, {((), (self._param(e),)): 1}
        if e.is_Add:
            groups: dict = {}
            for a in e.args:
                scale, p = self._scaled(a)
                _add_into(groups.setdefault((type(scale), scale), {}), p)
            if len(groups) == 1:
                ((_, scale), p), = groups.items()
                return scale, p
            out: dict = {}
            for (_, scale), p in groups.items():
                _add_into(out, _scale(p, scale))
            return 1, out
        if e.is_Mul:
            args = e.args
            scale: Any = 1
            if args[0].is_Number:
                n = self._number(args[0])
                if n is not None:
                    scale, args = n, args[1:]
            scale, out = _times(scale, self._scaled(args[0]))
            mul = self.mul
            for a in args[1:]:
                s, p = self._scaled(a)
                out = mul(out, p)
                if s != 1 or type(s) is not int:
                    scale = _exact(scale * s)
            if type(scale) is int and scale != 1:
                # an int (the -1 of a difference) is cheap to multiply in, and a sum
                # whose terms then share the scale 1 keeps one group
                scale, out = 1, {key: scale * n for key, n in out.items()}
            return scale, out
        if e.is_Pow:
            base, exp = e.args
            if exp.is_Integer and exp > 0:
                n = int(exp)
                k = self.index.get(base)
                if k is not None and k not in self.shift:
                    if self.order is not None and n > self.order:
                        return 1, {}
                    return 1, {((k,) * n, ()): 1}
                if base.is_Symbol and k is None:
                    return 1, {((), (self._param(base),) * n): 1}
                scale, p = self._scaled(base)
                out = p
                for _ in range(n - 1):
                    out = self.mul(out, p)
                return _exact(scale**n), out
        if e.free_symbols & self.state:
            if self.order is None:
                raise NonPolynomial(e)
            return 1, self._taylor(e)
        return 1, {((), (self._param(e),)): 1}

    # -- order 2: functions of the state ------------------------------------------

    def _taylor(self, e: Any) -> dict:
        """The second-order Taylor polynomial of a function `e` of the state."""
        from sympy.core.function import Application, AppliedUndef

        if isinstance(e, AppliedUndef):
            raise NotSmooth(e, "is an undefined function, which has no derivatives")
        if e.is_Pow or isinstance(e, Application):
            if type(e).__name__ in _STEPS:
                raise NotSmooth(e, "is not differentiable (a step) where the state varies")
        else:
            raise NotSmooth(e, "is not a function lagrange can expand (a sympy Function or a "
                               "power)")
        call, moving = [], []
        for a in e.args:
            if a.free_symbols & self.state:
                p = self.poly(a)
                u0 = {key[1]: n for key, n in p.items() if not key[0]}
                du = {key: n for key, n in p.items() if key[0]}
                X = self._dummy(len(moving))
                moving.append((X, self.coefficient(u0), du))
                call.append(X)
            else:
                call.append(a)
        f = e.func(*call)
        at = {X: u0 for X, u0, _ in moving}
        derivs = self._derivatives.get(f)
        if derivs is None:
            xs = [X for X, _, _ in moving]
            derivs = self._derivatives[f] = (
                f, [f.diff(X) for X in xs],
                [[f.diff(xs[k], xs[m]) for m in range(k, len(xs))] for k in range(len(xs))])
        value, grad, hess = derivs
        out = self.poly(self._at(e, value, at, "value"))
        for k, (_, _, du) in enumerate(moving):
            g = self._at(e, grad[k], at, "first derivative")
            if g != 0:
                _add_into(out, self.mul(self.poly(g), du))
            for m, h in enumerate(hess[k], start=k):
                h = self._at(e, h, at, "second derivative")
                if h != 0:
                    half = h / 2 if m == k else h
                    _add_into(out, self.mul(self.mul(self.poly(half), du), moving[m][2]))
        return {key: n for key, n in out.items() if n != 0}

    def _dummy(self, k: int) -> Any:
        while len(self._dummies) <= k:
            self._dummies.append(self.sympy.Dummy(f"u{len(self._dummies)}", real=True))
        return self._dummies[k]

    def _at(self, e: Any, d: Any, at: dict, what: str) -> Any:
        """Derivative `d` of the function `e` at the point, checked finite, real, defined."""
        S = self.sympy.S
        x = d.xreplace(at)
        if x.has(S.NaN, S.ComplexInfinity, S.Infinity, S.NegativeInfinity):
            raise NotSmooth(e, f"is not twice differentiable at the point (its {what} there "
                               f"is {x})")
        if x.has(S.ImaginaryUnit) or (x.is_number and x.is_extended_real is False):
            raise NotSmooth(e, f"is not real at the point (its {what} there is {x})")
        from sympy import Derivative, DiracDelta, Heaviside, Piecewise, Subs, sign

        if x.has(Derivative, Subs, DiracDelta, Heaviside, sign, Piecewise):
            raise NotSmooth(e, f"is not twice differentiable at the point, or lagrange cannot "
                               f"decide it (its {what} there is {x})")
        return x

    def coefficient(self, terms: dict) -> Any:
        """The sympy expression of ``{param ids: number}``."""
        return build(terms, self.params, self.cache)


def _sympy_number(n: Any) -> Any:
    import sympy

    if isinstance(n, int):
        return sympy.Integer(n)
    if isinstance(n, Fraction):
        return sympy.Rational(n.numerator, n.denominator)
    return sympy.Float(n)


def build(terms: dict, params: list, cache: BuildCache | None = None) -> Any:
    """``sum(number * prod(params[i] for i in key))`` as a canonical sympy expression.

    When every factor is a commutative Symbol (the usual case) the canonical
    ``Mul`` and ``Add`` are put together directly, in sympy's own argument
    order, instead of through their general ``flatten``; otherwise, or if
    that shortcut does not reproduce sympy's result on a probe (see
    :func:`_shortcut_ok`), the ordinary constructors are used.

    Parameters
    ----------
    terms : dict
        ``{param ids: number}``, numbers ``int``, ``Fraction`` or ``float``.
    params : list
        The parameter factors, by id.
    cache : BuildCache, optional
        Kept by the caller between calls over the same `params`.
    """
    import sympy

    items = [(key, n) for key, n in terms.items() if n != 0]
    if not items:
        return sympy.S.Zero
    if _shortcut_ok() and all(params[i].is_Symbol and params[i].is_commutative
                              for key, _ in items for i in key):
        return _build_fast(items, params, BuildCache() if cache is None else cache)
    return sympy.Add(*[sympy.Mul(_sympy_number(n), *[params[i] for i in key])
                       for key, n in items])


# -- sympy's canonical order, as a sort key ----------------------------------------
#
# ``Mul`` and ``Add`` keep their arguments sorted by ``Basic.compare``: the
# class (by sympy's ``ordering_of_classes``, else by name), then the length
# of the hashable content, then the content item by item.  ``_sort_key``
# turns that comparison into a tuple, so a term's key is computed once
# instead of in every one of the O(n log n) comparisons of a sort; the keys
# of factors and numbers are cached.  ``_shortcut_ok`` checks the result
# against sympy's own constructors before the shortcut is used.

_CLASS_KEYS: dict = {}


def _class_key(cls: type) -> tuple:
    """The rank of a class in ``Basic.compare`` (sympy's ``_cmp_name``)."""
    k = _CLASS_KEYS.get(cls)
    if k is None:
        from sympy.core.basic import ordering_of_classes

        name = cls.__name__
        if name in ordering_of_classes:
            k = (ordering_of_classes.index(name), "")
        else:
            k = (len(ordering_of_classes) + 1, name)
        _CLASS_KEYS[cls] = k
    return k


_BASIC: list = []


def _basic() -> type:
    """``sympy.Basic``, imported at first use (``import lagrange`` does not load sympy)."""
    if not _BASIC:
        from sympy import Basic

        _BASIC.append(Basic)
    return _BASIC[0]


def _sort_key(x: Any) -> Any:
    """A key whose order is ``Basic.compare``'s, for Symbols, Numbers and their powers."""
    if isinstance(x, _basic()):
        content = x._hashable_content()
        return (_class_key(type(x)), len(content), *map(_sort_key, content))
    if isinstance(x, (str, int, bool, tuple)):
        return x
    raise TypeError(f"no sort key for {x!r}")


class BuildCache:
    """Numbers, parameter monomials and their sort keys, kept between :func:`build` calls.

    Valid for one list of parameter factors (ids are positions in it).
    """

    __slots__ = ("numbers", "factors", "monomials")

    def __init__(self):
        self.numbers: dict = {}         # (type, number) -> (sympy number, sort key)
        self.factors: dict = {}         # (param id, power) -> (factor, sort key)
        self.monomials: dict = {}       # param ids -> (sorted factors, their sort keys)


def _build_fast(items: list, params: list, cache: BuildCache) -> Any:
    from sympy import Add, Mul, Pow

    mul_key = _class_key(Mul)
    numbers, monomials = cache.numbers, cache.monomials
    out = []
    const = None
    for key, n in items:
        if not key:
            const = _sympy_number(n)
            continue
        mono = monomials.get(key)
        if mono is None:
            factors = []
            i, end = 0, len(key)
            while i < end:
                k = key[i]
                j = i + 1
                while j < end and key[j] == k:
                    j += 1
                f = cache.factors.get((k, j - i))
                if f is None:
                    x = params[k] if j - i == 1 else Pow(params[k], j - i)
                    f = cache.factors[(k, j - i)] = (x, _sort_key(x))
                factors.append(f)
                i = j
            factors.sort(key=_second)
            mono = monomials[key] = ([f[0] for f in factors], tuple(f[1] for f in factors))
        objs, fkeys = mono
        if n == 1 and type(n) is not float:     # 1 or Fraction(1): no coefficient
            if len(objs) == 1:
                out.append((objs[0], fkeys[0]))
            else:
                out.append((Mul._from_args(objs, True), (mul_key, len(objs), *fkeys)))
            continue
        nk = (type(n), n)
        num = numbers.get(nk)
        if num is None:
            v = _sympy_number(n)
            num = numbers[nk] = (v, _sort_key(v))
        out.append((Mul._from_args([num[0], *objs], True),
                    (mul_key, len(objs) + 1, num[1], *fkeys)))
    out.sort(key=_second)
    args = [t[0] for t in out]
    if const is not None:
        args.insert(0, const)
    return args[0] if len(args) == 1 else Add._from_args(args, True)


def _second(pair: tuple) -> Any:
    return pair[1]


_SHORTCUT: list = []


def _shortcut_ok() -> bool:
    """Does :func:`_build_fast` give what ``Add``/``Mul`` give, in this sympy?"""
    if not _SHORTCUT:
        import sympy

        a, b, c = sympy.symbols("a b c")
        A = sympy.Symbol("a", positive=True)
        b1 = sympy.Symbol("b_{1}")
        params = [c, a, b, A, b1]
        probes = [
            {(0, 1): 1, (1, 1, 2): Fraction(-3, 2), (): 2, (2,): -1, (0, 0, 0): 2.5},
            {(1,): 1},
            {(0, 2): Fraction(1, 2), (1, 2): 1.0},
            {(): Fraction(7, 3)},
            {(3,): 1, (1,): 1, (1, 3): -1, (3, 3): 2, (4,): Fraction(1, 2), (2, 4): 0.5,
             (0, 4): -2.25, (0, 3, 3): 3, (1, 4, 4): Fraction(5, 7), (2, 2): -1},
        ]
        ok = True
        for probe in probes:
            slow = sympy.Add(*[sympy.Mul(_sympy_number(n), *[params[i] for i in key])
                               for key, n in probe.items()])
            try:    # private sympy names (Mul._from_args, ordering_of_classes) may move
                fast = _build_fast(list(probe.items()), params, BuildCache())
            except (ImportError, AttributeError, TypeError):
                ok = False
                break
            ok = ok and fast == slow and fast.args == slow.args and type(fast) is type(slow)
        _SHORTCUT.append(ok)
    return _SHORTCUT[0]
