"""Formulas as HTML: matrix members read as mathematics, built from the sympy expression tree.

Symbols are written as the paper writes them (``cg1`` -> c<sub>g1</sub>):
with the names of the vehicle's parameter table when a page has one
(:class:`~ridecomfort.teaching.elements.SymbolName`, by
:func:`ridecomfort.teaching.elements.symbol_table`), otherwise as
:func:`ridecomfort.io.formats.latex_name` writes a bare symbol; both come from
the one table of names, :data:`ridecomfort.io.formats.NOTATION`.  Powers are
superscripts, quotients stacked fractions.  Not MathML: sympy's presentation
MathML uses elements that browsers implementing MathML Core ignore
(``mfenced``), and plain HTML reads the same in every browser, prints, copies
as text and can be checked with :mod:`html.parser`.  Nothing read from a
user's file is parsed: the expressions come from the derivations.
"""

from __future__ import annotations

import html
import math
from collections.abc import Mapping
from typing import Any

from ..elements import SymbolName

__all__ = ["Formulas", "formula_html", "symbol_html", "esc"]

MINUS = "\u2212"
TIMES = "\u00d7"
NNBSP = "\u202f"   # narrow no-break space: between the factors of a product
_KEEP = 8192      # formulas a writer remembers


def esc(text: Any) -> str:
    """Text for HTML, quotes included."""
    return html.escape(str(text), quote=True)


def _bare_name(symbol: Any) -> SymbolName | None:
    """A symbol that no table names, written as :func:`~ridecomfort.io.formats.latex_name` does."""
    return SymbolName.of(symbol)


def _name_html(symbol: Any, name: SymbolName | None) -> str:
    if name is None:
        return f"<var>{esc(symbol)}</var>"
    sub = f"<sub>{esc(name.sub)}</sub>" if name.sub else ""
    return f"<var>{esc(name.base)}{sub}</var>"


def _number_html(value: float | int) -> str:
    if isinstance(value, int):
        return f"{MINUS}{-value}" if value < 0 else str(value)
    if math.isnan(value):
        return "NaN"
    if math.isinf(value):
        return ("" if value > 0 else MINUS) + "∞"
    text = f"{value:.6g}"
    sign = ""
    if text.startswith("-"):
        sign, text = MINUS, text[1:]
    if "e" in text:
        mantissa, _, exponent = text.partition("e")
        power = int(exponent)
        exp = f"{MINUS}{-power}" if power < 0 else str(power)
        head = "" if mantissa == "1" else f"{mantissa}{NNBSP}{TIMES}{NNBSP}"
        return f"{sign}{head}10<sup>{exp}</sup>"
    return sign + text


def _frac(top: str, bottom: str) -> str:
    return f'<span class="frac"><span>{top}</span><span>{bottom}</span></span>'


class Formulas:
    """Writes members as HTML with the symbols named by one table; remembers what it wrote.

    Parameters
    ----------
    names : mapping of sympy.Symbol to SymbolName, optional
        How the paper writes each symbol (a page's parameter tables); a symbol
        not in it is written as :func:`ridecomfort.io.formats.latex_name` writes it.
    """

    def __init__(self, names: Mapping[Any, SymbolName] | None = None):
        self.names = dict(names or {})
        self._done: dict[Any, str] = {}

    def symbol(self, symbol: Any) -> str:
        """``<var>c<sub>g2</sub></var>``."""
        name = self.names.get(symbol)
        return _name_html(symbol, name if name is not None else _bare_name(symbol))

    def __call__(self, value: Any) -> str:
        """:func:`formula_html` with this writer's names."""
        import numpy as np
        import sympy

        if isinstance(value, bool) or isinstance(value, str | bytes):
            raise TypeError(f"formula_html: expected a sympy expression or a number, got "
                            f"{type(value).__name__}")
        if isinstance(value, int | np.integer):
            return _number_html(int(value))
        if isinstance(value, float | np.floating):
            return _number_html(float(value))
        if not isinstance(value, sympy.Basic):
            raise TypeError(f"formula_html: expected a sympy expression or a number, got "
                            f"{type(value).__name__}")
        return self._expr(value)

    def math(self, value: Any) -> str:
        """The formula in its ``<span class="math">``."""
        return f'<span class="math">{self(value)}</span>'

    def value(self, value: Any) -> str:
        """A formula, or the text of what is not one (a cross-check's value)."""
        try:
            return self.math(value)
        except TypeError:
            return esc(value)

    # -- the expression tree ------------------------------------------------------------
    def _expr(self, e: Any) -> str:
        done = self._done.get(e)
        if done is None:
            if len(self._done) >= _KEEP:
                self._done.clear()
            done = self._done[e] = self._write(e)
        return done

    def _write(self, e: Any) -> str:
        import sympy

        if e.is_Integer:
            return _number_html(int(e))
        if e.is_Rational:
            sign = MINUS if e < 0 else ""
            return sign + _frac(str(abs(e.p)), str(e.q))
        if e.is_Float:
            return _number_html(float(e))
        if e.is_Symbol:
            return self.symbol(e)
        if e.is_Add:
            out = ""
            for k, term in enumerate(e.as_ordered_terms()):
                if term.could_extract_minus_sign():
                    out += (f" {MINUS} " if k else MINUS) + self._expr(-term)
                else:
                    out += (" + " if k else "") + self._expr(term)
            return out
        if e.is_Mul:
            return self._product(e)
        if e.is_Pow:
            base, exp = e.as_base_exp()
            if exp.could_extract_minus_sign():
                return _frac("1", self._power(base, -exp))
            return self._power(base, exp)
        if isinstance(e, sympy.Function) or e.is_Function:
            name = getattr(e.func, "__name__", str(e.func))
            return f"{esc(name)}({', '.join(self._expr(a) for a in e.args)})"
        return esc(e)

    def _product(self, e: Any) -> str:
        if e.could_extract_minus_sign():
            return MINUS + self._expr(-e)
        coeff, rest = e.as_coeff_Mul()
        num: list[str] = []
        den: list[str] = []
        if coeff != 1:
            if coeff.is_Rational and coeff.q != 1:
                if coeff.p != 1:
                    num.append(str(coeff.p))
                den.append(str(coeff.q))
            else:
                num.append(self._expr(coeff))
        for f in rest.as_ordered_factors():
            base, exp = f.as_base_exp()
            if f.is_Pow and exp.could_extract_minus_sign():
                den.append(self._power(base, -exp))
            else:
                num.append(self._factor(f))
        top = NNBSP.join(num) or "1"
        return _frac(top, NNBSP.join(den)) if den else top

    def _factor(self, f: Any) -> str:
        """A factor of a product, in parentheses when it is a sum."""
        if f.is_Add:
            return f"({self._expr(f)})"
        return self._expr(f)

    def _power(self, base: Any, exp: Any) -> str:
        import sympy

        if exp == 1:
            return self._factor(base) if not base.is_Mul else f"({self._expr(base)})"
        if exp == sympy.Rational(1, 2):
            return f'√<span class="rad">{self._expr(base)}</span>'
        simple = base.is_Symbol or (base.is_Integer and base >= 0) or base.is_Function
        b = self._expr(base) if simple else f"({self._expr(base)})"
        return f"{b}<sup>{self._expr(exp)}</sup>"


_BARE = Formulas()


def symbol_html(symbol: Any) -> str:
    """A symbol of CONTRACT.md section 6 as the paper writes it, in HTML.

    A bare symbol is written as :func:`ridecomfort.io.formats.latex_name`
    gives it (``eY1`` -> e<sub>Y1</sub>, ``cg2`` -> c<sub>g2</sub>, ``cc1_2``
    -> cc<sub>1,2</sub>); a name it leaves alone is written as it is.  The
    pages write a vehicle's symbols with the names of its parameter table
    (:class:`Formulas`), which are the same.

    Parameters
    ----------
    symbol : sympy.Symbol

    Returns
    -------
    str
        ``<var>c<sub>g2</sub></var>``.

    Examples
    --------
    >>> import sympy
    >>> symbol_html(sympy.Symbol("cg2"))
    '<var>c<sub>g2</sub></var>'
    """
    return _BARE.symbol(symbol)


def formula_html(value: Any) -> str:
    """A matrix member (sympy expression or number) as HTML mathematics.

    Walks the expression tree: sums with true minus signs, products as
    juxtaposed factors (numbers first), powers as ``<sup>``, negative powers
    and non-integer rationals as stacked fractions (``<span class="frac">``),
    square roots with a bar, functions as ``name(args)``; floats to six
    significant digits with ``× 10<sup>k</sup>``.

    Parameters
    ----------
    value : sympy.Basic, int or float
        Never a string: nothing is parsed.

    Returns
    -------
    str
        An HTML fragment (no enclosing element).

    Raises
    ------
    TypeError
        `value` is a string or another type that is not a number or a sympy expression.

    Examples
    --------
    >>> import sympy
    >>> a1, c1 = sympy.symbols("a1 c1")
    >>> formula_html(2*a1*c1 - c1)
    '2\u202f<var>a<sub>1</sub></var>\u202f<var>c<sub>1</sub></var> \u2212 <var>c<sub>1</sub></var>'
    """
    return _BARE(value)
