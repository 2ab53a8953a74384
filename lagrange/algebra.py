"""Two algebras behind one namespace, so energies are written once for both.

An energy writer takes a namespace ``ns`` (an :class:`Algebra`), the
variables (made by ``ns.variables``) and the parameters (sympy Symbols for
the symbolic algebra, floats for the numeric one) and writes T, Pi, R with
ordinary operators and the functions of ``ns``:

    def energies(ns, p, z, zd, h, hd):
        T = ns.half * p.m * zd**2
        Pi = ns.sum([ns.half * p.k * (z - h)**2, p.m * p.g * z])
        R = ns.half * p.c * (zd - hd)**2
        return T, Pi, R

- :data:`SYMBOLIC` (:class:`SymbolicAlgebra`): sympy Symbols and functions;
  :func:`lagrange.derive` returns sympy matrices in the parameters' symbols.
- :data:`NUMERIC` (:class:`NumericAlgebra`): :class:`lagrange.jet.Variable`
  objects and float second-order jets; :func:`lagrange.derive` returns float
  ndarrays without importing sympy.  Variables are made at their expansion
  point (``at=``, default 0), which :func:`lagrange.linearize` uses.

For speed with the numeric algebra write each energy as one ``ns.sum`` of
its terms (not a chain of ``+``), compute a point's motion once and reuse
it, and keep parameters as plain floats (products of floats cost nothing
next to products with a jet): ``ns.half * c * (zw - w)**2`` multiplies the
jet once.
"""

from __future__ import annotations

import math
from abc import ABC, abstractmethod
from collections.abc import Iterable, Sequence
from typing import Any

from . import jet as _jet
from .exceptions import CoordinateError

__all__ = ["Algebra", "SymbolicAlgebra", "NumericAlgebra", "SYMBOLIC", "NUMERIC"]


class Algebra(ABC):
    """The namespace an energy writer uses; one subclass per algebra.

    A subclass provides, all with the same meaning in both:

    1. ``variables(names, *, at=None)``: a tuple of new variables;
    2. ``sum(terms)``: the sum of an iterable of terms;
    3. ``half`` (1/2 exactly in sympy) and ``rational(p, q)``, ``pi``;
    4. the functions ``sin, cos, tan, sqrt, exp, log, atan, asin, acos`` and
       ``atan2(y, x)``, which take numbers (parameters) as well as variable
       expressions.
    """

    name: str = ""

    @abstractmethod
    def variables(self, names: Iterable[str], *, at: Sequence[float] | None = None) -> tuple:
        """New variables called `names` (coordinates, rates or inputs).

        Parameters
        ----------
        names : iterable of str
        at : sequence of float, optional
            The expansion point, one value per name (numeric algebra only; the
            symbolic one takes its point in ``linearize(about=)``).

        Returns
        -------
        tuple
            One variable per name, in order.
        """

    @abstractmethod
    def sum(self, terms: Iterable[Any]) -> Any:
        """The sum of `terms` (numbers and expressions); 0 for none."""

    @abstractmethod
    def rational(self, p: int, q: int) -> Any:
        """p/q (exact in sympy)."""

    @property
    def half(self) -> Any:
        """1/2 (exact in sympy)."""
        return self.rational(1, 2)

    def __repr__(self) -> str:
        return f"<lagrange {self.name} algebra>"


def _sympy(name: str) -> property:
    """The sympy function `name`, imported when first used."""
    def get(self: Any) -> Any:
        import sympy

        return getattr(sympy, name)

    return property(get, doc=f"``sympy.{name}``")


class SymbolicAlgebra(Algebra):
    """sympy: plain Symbols as variables, sympy's own functions.

    The expansion point of :func:`lagrange.linearize` is its ``about``;
    ``variables(..., at=)`` is refused here, so a point is never lost.
    """

    name = "symbolic"

    def variables(self, names: Iterable[str], *, at: Sequence[float] | None = None) -> tuple:
        import sympy

        if at is not None:
            raise CoordinateError("at: sympy variables carry no point; give it to "
                                  "lagrange.linearize(..., about=)")
        return tuple(sympy.Symbol(str(n)) for n in names)

    def sum(self, terms: Iterable[Any]) -> Any:
        import sympy

        return sympy.Add(*terms)

    def rational(self, p: int, q: int) -> Any:
        import sympy

        return sympy.Rational(p, q)

    @property
    def pi(self) -> Any:
        import sympy

        return sympy.pi

    sin = _sympy("sin")
    cos = _sympy("cos")
    tan = _sympy("tan")
    sqrt = _sympy("sqrt")
    exp = _sympy("exp")
    log = _sympy("log")
    atan = _sympy("atan")
    asin = _sympy("asin")
    acos = _sympy("acos")
    atan2 = _sympy("atan2")


class NumericAlgebra(Algebra):
    """Floats and second-order jets (:mod:`lagrange.jet`); no sympy.

    ``variables(names, at=values)`` makes variables at the given point
    (default 0): every expression written with them is its second-order
    Taylor polynomial about that point, which :func:`lagrange.derive` reads
    (refusing anything that was truncated, as the sympy path does) and
    :func:`lagrange.linearize` reads as it is.  The coordinates of the
    result are the deviations from that point.

    Examples
    --------
    A pendulum of 2 kg on a 1.5 m arm, exact kinematics, about the bottom:

    >>> from lagrange import NUMERIC as ns, linearize
    >>> (th,), (om,) = ns.variables(["theta"]), ns.variables(["omega"])
    >>> eom = linearize(ns.half * 2.0 * 1.5**2 * om**2, -2.0 * 9.81 * 1.5 * ns.cos(th), 0.0,
    ...                 [th], [om])
    >>> eom.M, eom.C
    (array([[4.5]]), array([[29.43]]))
    """

    name = "numeric"
    pi = math.pi
    sin = staticmethod(_jet.sin)
    cos = staticmethod(_jet.cos)
    tan = staticmethod(_jet.tan)
    sqrt = staticmethod(_jet.sqrt)
    exp = staticmethod(_jet.exp)
    log = staticmethod(_jet.log)
    atan = staticmethod(_jet.atan)
    asin = staticmethod(_jet.asin)
    acos = staticmethod(_jet.acos)
    atan2 = staticmethod(_jet.atan2)

    def variables(self, names: Iterable[str], *, at: Sequence[float] | None = None) -> tuple:
        names = list(names)
        if at is None:
            return tuple(map(_jet.Variable, names))
        at = list(at)
        if len(at) != len(names):
            raise CoordinateError(f"at: one value per variable, expected {len(names)}, "
                                  f"got {len(at)}")
        return tuple(_jet.Variable(n, a) for n, a in zip(names, at, strict=True))

    def sum(self, terms: Iterable[Any]) -> Any:
        return _jet.jet_sum(terms)

    def rational(self, p: int, q: int) -> float:
        return p / q

    @property
    def half(self) -> float:
        return 0.5


#: The sympy algebra (stateless: one instance of each algebra is enough).
SYMBOLIC = SymbolicAlgebra()
#: The numeric algebra: float second-order jets, no sympy.
NUMERIC = NumericAlgebra()
