"""Validated coordinates q, q', h, h' of the sympy path, and the symbols used inside."""

from __future__ import annotations

from collections.abc import Iterable
from typing import Any

from ._rules import HD, KIND_NAMES, QD, H, Q
from .exceptions import CoordinateError, LagrangeError

__all__ = ["Variables"]


class Variables:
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
        groups = ((Q, q), (QD, qdot), (H, h), (HD, hdot))
        self.user = {kind * self.stride + k: x for kind, xs in groups for k, x in enumerate(xs)}
        if self.dynamic:
            self.internal = {i: sympy.Symbol(f"_lagrange_{KIND_NAMES[i // self.stride]}{i}")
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

    def massless(self, massless: Any) -> tuple[int, ...]:
        """Positions in q of the `massless` coordinates, in their order (see :func:`derive`)."""
        if massless is None:
            return ()
        ys = _as_tuple("massless", massless)
        where = {x: i for i, x in enumerate(self.q)}
        out = []
        for y in ys:
            if y not in where:
                raise CoordinateError(f"massless: each must be one of the coordinates q, "
                                      f"got {y!r}")
            out.append(where[y])
        if len(set(out)) != len(out):
            raise CoordinateError(f"massless: each coordinate once, got {list(ys)}")
        if len(out) == len(self.q):
            raise CoordinateError("massless: at least one coordinate must keep its mass, "
                                  "got all of q")
        return tuple(out)

    def about(self, about: Any) -> dict:
        """``{internal id: value}`` of the expansion point (see :func:`linearize`)."""
        import sympy

        if about is None:
            return {}
        if isinstance(about, dict):
            where = {x: i for i, x in enumerate(self.q)}
            bad = [k for k in about if k not in where]
            if bad:
                raise CoordinateError(f"about: keys must be coordinates q, got {bad[0]!r}")
            values = {where[k]: x for k, x in about.items()}
        else:
            xs = _as_tuple("about", about)
            if len(xs) != len(self.q):
                raise CoordinateError(f"about: one value per coordinate, expected "
                                      f"{len(self.q)}, got {len(xs)}")
            values = dict(enumerate(xs))
        state = set(self.user.values()) | set(self.internal.values())
        out = {}
        for i, x in values.items():
            if isinstance(x, bool) or not isinstance(x, sympy.Basic | int | float):
                raise CoordinateError(f"about[{self.q[i]}]: must be a number or a sympy "
                                      f"expression of the parameters, got {x!r}")
            x = sympy.sympify(x)
            if x.has(*state):
                raise CoordinateError(f"about[{self.q[i]}]: must not depend on the state "
                                      f"variables, got {x}")
            if x != 0:
                out[Q * self.stride + i] = x
        return out


    def shown(self, expr: Any) -> str:
        """An expression in the internal symbols, in the user's own variables."""
        import sympy

        e = sympy.sympify(expr).xreplace({s: self.user[i] for i, s in self.internal.items()})
        # a Float beyond double range would print all its 400 digits
        return str(e.xreplace({f: sympy.Float(f, 6) for f in e.atoms(sympy.Float)
                               if abs(f) >= 1e16}))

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

