"""A restricted formula grammar for matrix entries read from a user's file.

Matrix entries given as text (``"2*(c1*a1 - c2*a2)"``) are read by a small
tokenizer and recursive-descent parser of our own into a tree of
:class:`Node` objects (:mod:`ridecomfort.io.formula_syntax`); the tree is
checked against the allowed names (here) and the limits below
(:mod:`ridecomfort.io.formula_limits`) and only then built into a sympy
expression with sympy's constructors (here).  Nothing from
the text ever reaches ``eval``, ``exec``, ``sympify`` or ``parse_expr``
(CONTRACT.md section 6).  The LaTeX reader (:mod:`ridecomfort.io.latex`)
builds the same tree from a paper's notation and goes through the same checks.

Grammar (Python's precedence and associativity)::

    formula := sum END
    sum     := product (('+' | '-') product)*
    product := unary (('*' | '/') unary)*
    unary   := ('+' | '-') unary | power
    power   := atom ['**' unary]          right-associative: 2**3**2 = 2**9
    atom    := NUMBER | NAME | '(' sum ')'

so ``-a**2`` is ``-(a**2)``, ``a/b*c`` is ``(a/b)*c`` and ``2**-1`` is 1/2.
An exponent is a number (``c1**2``, ``x**(1/2)``, ``2**-1``): a matrix entry
is a polynomial, or a ratio of polynomials, in the parameters, and a symbolic
exponent would make its expanded size unbounded.

Numbers
    ``12``, ``0.5``, ``.5``, ``5.``, ``2.5e4``, ``1E-3``.  All are kept exact:
    integers as :class:`sympy.Integer`, decimals as the :class:`sympy.Rational`
    of their decimal digits (``"0.1"`` is exactly 1/10), so ``"0.5*c1"`` equals
    ``sympy.Rational(1, 2)*c1`` and symbolic comparison stays exact.  A literal
    has at most :data:`MAX_DIGITS` significant digits and an exponent
    ``|e| <= 400``.
Names
    ASCII letters, digits and ``_``, starting with a letter: the symbols of
    CONTRACT.md section 6 (``M``, ``Ix``, ``a1``, ``cg2``, ``eX1``, ``dx1_2``,
    ``cc2_3``, ...).  Names starting with ``_``, containing ``__`` or equal to a
    Python keyword are refused.  Every name is a plain ``sympy.Symbol(name)``
    (no assumptions, so it compares equal to the symbols of
    :mod:`ridecomfort.derive.parameters`); ``E``, ``I`` and ``pi`` are symbols too,
    not constants.  A caller that knows the names in use (the cross-check knows
    the vehicle's symbols) passes them as `allowed_names`: any other name is
    refused, with the allowed ones and the closest match (``'ccl'``: did you
    mean ``'cc1'``?).

Limits, checked on the tree before sympy sees it (each refusal names its limit)
    ==========================  ==========================================================
    :data:`MAX_LENGTH`          2000 characters of text
    :data:`MAX_DEPTH`           64 nested levels (parentheses, signs, exponents)
    :data:`MAX_NODES`           1000 numbers, names and operations in the tree
    :data:`MAX_EXPONENT`        100: ``|e|`` of an exponent
    :data:`MAX_DEGREE`          100: total degree after expansion, exponents multiplied
                                along each path (``((2*a1)**100)**100`` has 10000)
    :data:`MAX_TERMS`           1000 terms after expansion, estimated from above
                                (a sum of t terms to the power k gives up to
                                C(t + k - 1, k)), so ``expand`` stays fast
    :data:`MAX_NUMBER_BITS`     4096 bits of any exact number, also of the coefficients
                                the expansion can make
    ==========================  ==========================================================

Everything else is a :class:`~ridecomfort.exceptions.FormulaError` whose
message gives the 1-based column and what was expected: attribute access,
calls, brackets, strings, commas, ``=``, ``//``, ``%``, ``^`` ("use ** for
powers"), an empty formula, unbalanced parentheses, a limit above, and a
division by zero.
"""

from __future__ import annotations

import difflib
from collections.abc import Collection, Mapping
from typing import TYPE_CHECKING, Any

from .formula_limits import (
    MAX_DEGREE,
    MAX_EXPONENT,
    MAX_NODES,
    MAX_NUMBER_BITS,
    MAX_TERMS,
    TreeSize,
    measure,
)
from .formula_syntax import (
    MAX_DEPTH,
    MAX_DIGITS,
    MAX_LENGTH,
    MAX_LITERAL_EXPONENT,
    InfixParser,
    Node,
    exact_number,
    exact_number_at,
    formula_error,
    parse_tree,
)

if TYPE_CHECKING:
    import sympy

__all__ = [
    "parse_formula",
    "parse_tree",
    "build",
    "exact_number",
    "check_names",
    "closest_name",
    "InfixParser",
    "formula_error",
    "Node",
    "TreeSize",
    "MAX_LENGTH",
    "MAX_DEPTH",
    "MAX_NODES",
    "MAX_EXPONENT",
    "MAX_DEGREE",
    "MAX_TERMS",
    "MAX_NUMBER_BITS",
    "MAX_DIGITS",
    "MAX_LITERAL_EXPONENT",
    "measure",
    "exact_number_at",
    "unknown_name_message",
]


_fail = formula_error


# -- names -----------------------------------------------------------------------------


def unknown_name_message(name: str, allowed: Collection[str]) -> str:
    """``unknown name 'ccl' (did you mean 'cc1'?): expected one of ...``."""
    some = sorted(allowed, key=_name_order)
    if not some:
        return f"unknown name {name!r}: no names are allowed here"
    close = closest_name(name, some)
    hint = f" (did you mean {close!r}?)" if close else ""
    shown = ", ".join(some[:_NAMES_SHOWN])
    rest = f", ... ({len(some)} names)" if len(some) > _NAMES_SHOWN else ""
    return f"unknown name {name!r}{hint}: expected one of {shown}{rest}"


_NAMES_SHOWN = 24
#: Characters typed for one another: ``ccl`` for ``cc1``, ``aO`` for ``a0``.
_LOOKALIKE = str.maketrans("lIOo", "1100")


def closest_name(name: str, names: Collection[str]) -> str | None:
    """The allowed name `name` was most likely meant to be, or None.

    A look-alike (``l`` for ``1``, ``O`` for ``0``) wins; otherwise the most
    similar name by :class:`difflib.SequenceMatcher` with a ratio of at least
    0.6, the first in natural order on a tie.
    """
    plain = name.translate(_LOOKALIKE)
    ordered = sorted(names, key=_name_order)
    for other in ordered:
        if other.translate(_LOOKALIKE) == plain:
            return other
    best, score = None, 0.6
    for other in ordered:
        ratio = difflib.SequenceMatcher(None, name, other).ratio()
        if ratio > score or (ratio == score and best is None):
            best, score = other, ratio
    return best


def _name_order(name: str):
    """Sort ``a2`` before ``a10``: letters, then the numbers in the name."""
    head = name.rstrip("0123456789_")
    nums = [int(p) for p in name[len(head):].split("_") if p.isdigit()]
    return (head, nums, name)


def check_names(tree: Node, text: str, allowed: Collection[str] | None) -> None:
    """Refuse the first name of `tree` (in text order) that is not in `allowed`."""
    if allowed is None:
        return
    stack = [tree]
    while stack:
        node = stack.pop()
        if node.kind == "name" and node.value not in allowed:
            raise _fail(text, node.pos, unknown_name_message(node.value, allowed))
        stack.extend(reversed(node.args))



# -- sympy -------------------------------------------------------------------------------


def build(
    tree: Node,
    text: str,
    *,
    symbols: Mapping[str, sympy.Symbol] | None = None,
    allowed_names: Collection[str] | None = None,
) -> tuple[sympy.Expr, TreeSize]:
    """Check a parsed tree (names, then limits) and build its sympy expression.

    Parameters
    ----------
    tree : Node
        From :func:`parse_tree` or the LaTeX reader.
    text : str
        The text the tree was read from (for the columns of error messages).
    symbols, allowed_names
        As for :func:`parse_formula`.

    Returns
    -------
    (sympy.Expr, TreeSize)
    """
    allowed = allowed_names
    if allowed is None and symbols is not None:
        allowed = symbols.keys()
    check_names(tree, text, allowed)
    size = measure(tree, text)
    return _to_sympy(tree, text, symbols or {}), size


def _to_sympy(tree: Node, text: str, symbols: Mapping[str, Any]):
    import sympy

    def conv(node: Node):
        kind = node.kind
        if kind == "num":
            v = node.value
            return sympy.Integer(v.numerator) if v.denominator == 1 else \
                sympy.Rational(v.numerator, v.denominator)
        if kind == "name":
            sym = symbols.get(node.value)
            return sym if sym is not None else sympy.Symbol(node.value)
        args = [conv(a) for a in node.args]
        if kind == "add":
            out = sympy.Add(*args)
        elif kind == "mul":
            out = sympy.Mul(*args)
        elif kind == "neg":
            out = sympy.Mul(-1, args[0])
        elif kind == "inv":
            if args[0].is_zero:
                raise _fail(text, node.pos, "division by zero")
            out = sympy.Pow(args[0], -1)
        else:
            out = sympy.Pow(args[0], args[1])
        if out.has(sympy.zoo, sympy.nan, sympy.oo, -sympy.oo):
            raise _fail(text, node.pos, "division by zero")
        return out

    return conv(tree)


def parse_formula(
    text: str,
    *,
    symbols: Mapping[str, sympy.Symbol] | None = None,
    allowed_names: Collection[str] | None = None,
) -> sympy.Expr:
    """Read one formula of the restricted grammar into a sympy expression.

    Parameters
    ----------
    text : str
        The formula, e.g. ``"2*(c1*a1 - c2*a2)"``; at most :data:`MAX_LENGTH`
        characters.  The grammar and the limits are in the module docstring.
    symbols : mapping of str to sympy.Symbol, optional
        The symbol to use for a name (e.g. the vehicle's own symbols).  When
        given without `allowed_names`, its keys are the allowed names.
    allowed_names : collection of str, optional
        The names a formula may use; any other name is an error that lists
        the allowed ones and the closest.  Names allowed here but not in
        `symbols` become ``sympy.Symbol(name)``.  Default: any name (plain symbols).

    Returns
    -------
    sympy.Expr
        Built with sympy's constructors; numbers are exact (Integer, Rational).

    Raises
    ------
    FormulaError
        On anything outside the grammar or over a limit, with the column and
        what was expected, e.g. ``formula 'c1 ^ 2', column 4: unexpected '^':
        use ** for powers``.  Its ``position`` attribute is the 0-based index
        of the offending character (``len(text)`` for "at the end").

    Examples
    --------
    >>> parse_formula("2*(c1*a1 - c2*a2)")
    2*a1*c1 - 2*a2*c2
    >>> parse_formula("-b1**2 + 0.5e1")
    5 - b1**2
    """
    tree = parse_tree(text)
    return build(tree, text, symbols=symbols, allowed_names=allowed_names)[0]
