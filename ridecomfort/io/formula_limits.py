"""The limits of a formula tree: what it would expand to, checked before sympy sees it.

:func:`measure` walks a tree of :class:`~ridecomfort.io.formula_syntax.Node`
objects once and bounds from above what expanding it would make: numbers,
names and operations (:data:`MAX_NODES`), the size of an exponent
(:data:`MAX_EXPONENT`), the total degree (:data:`MAX_DEGREE`, exponents
multiplied along each path), the number of terms (:data:`MAX_TERMS`, a sum of
t terms to the power k gives up to C(t + k - 1, k)) and the bits of any exact
number (:data:`MAX_NUMBER_BITS`), so ``sympy.expand`` stays fast on whatever a
file holds (issue 12).  The table of all limits is in :mod:`ridecomfort.io.formula`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from fractions import Fraction

from .formula_syntax import MAX_DEPTH, Node
from .formula_syntax import formula_error as _fail

__all__ = [
    "TreeSize",
    "measure",
    "MAX_NODES",
    "MAX_EXPONENT",
    "MAX_DEGREE",
    "MAX_TERMS",
    "MAX_NUMBER_BITS",
]

#: Largest tree: numbers, names and operations.
MAX_NODES = 1000
#: Largest size of an exponent, ``|e|`` in ``x**e``.
MAX_EXPONENT = 100
#: Largest total degree of the expanded formula (exponents multiply along a path).
MAX_DEGREE = 100
#: Largest number of terms of the expanded formula (an upper estimate).
MAX_TERMS = 1000
#: Largest size of an exact number (numerator or denominator), in bits.
MAX_NUMBER_BITS = 4096


@dataclass(frozen=True)
class TreeSize:
    """What a tree would expand to, as checked against the limits.

    Attributes
    ----------
    nodes, depth : int
        Numbers, names and operations; deepest path.
    degree : fractions.Fraction
        Total degree after expansion (an upper bound).
    terms : int
        Terms after expansion (an upper bound).
    bits : int
        Size of the largest number the expansion can make (an upper bound).
    constant : fractions.Fraction or None
        The exact value when the tree holds no name.
    """

    nodes: int
    depth: int
    degree: Fraction
    terms: int
    bits: int
    constant: Fraction | None


def _bits(value: Fraction) -> int:
    return max(abs(value.numerator).bit_length(), value.denominator.bit_length())


def _terms_of_power(terms: int, k: int) -> int:
    """Upper bound of the terms of (a sum of `terms` terms) ** k: C(terms + k - 1, k)."""
    if terms <= 1 or k == 0:
        return 1
    if k > MAX_TERMS or terms > MAX_TERMS:
        return MAX_TERMS + 1
    return min(math.comb(terms + k - 1, k), MAX_TERMS + 1)


def measure(tree: Node, text: str) -> TreeSize:
    """Check `tree` against the limits of the module docstring; its sizes.

    Raises
    ------
    FormulaError
        At the node where a limit is first exceeded, naming the limit.
    """
    count = [0]

    def visit(node: Node, level: int) -> tuple:
        # (nodes, depth, degree, terms, bits, constant): plain tuples, this runs per node
        count[0] += 1
        if count[0] > MAX_NODES:
            raise _fail(text, node.pos, f"more than {MAX_NODES} numbers, names and operations: "
                        f"over the size limit")
        if level > MAX_DEPTH:
            raise _fail(text, node.pos, f"nesting deeper than {MAX_DEPTH} levels")
        kind = node.kind
        if kind == "num":
            return (1, 1, 0, 1, _bits(node.value), node.value)
        if kind == "name":
            return (1, 1, 1, 1, 0, None)
        size = _combine(node, [visit(a, level + 1) for a in node.args], text)
        if size[2] > MAX_DEGREE:
            raise _fail(text, node.pos, f"expands to degree {_show_number(size[2])}, over "
                        f"the degree limit {MAX_DEGREE}")
        if size[3] > MAX_TERMS:
            raise _fail(text, node.pos, f"expands to more than {MAX_TERMS} terms, over the "
                        "term limit")
        if size[4] > MAX_NUMBER_BITS:
            raise _fail(text, node.pos, f"number too large: more than {MAX_NUMBER_BITS} bits")
        return size

    nodes, depth, degree, terms, bits, constant = visit(tree, 0)
    return TreeSize(nodes, depth, Fraction(degree), terms, bits, constant)


def _show_number(value) -> str:
    """A number for a message: in full up to 15 digits, else its size (never hundreds)."""
    value = Fraction(value)
    if value.denominator == 1:
        n = value.numerator
        if abs(n) < 10**15:
            return str(n)
        bits = abs(n).bit_length()
        if bits < 14000:                            # str() is exact below its 4300-digit cap
            return f"a number of {len(str(abs(n)))} digits"
        return f"a number of about {int(bits * 0.30103) + 1} digits"
    try:
        return f"{float(value):g}"
    except OverflowError:
        return "a number beyond double range"


def _combine(node: Node, parts: list[tuple], text: str) -> tuple:
    """The sizes of an operation from those of its operands (see :class:`TreeSize`)."""
    nodes = 1 + sum(p[0] for p in parts)
    depth = 1 + max(p[1] for p in parts)
    kind = node.kind
    consts = [p[5] for p in parts]
    known = None not in consts
    if kind == "add":
        constant = sum(consts) if known else None
        bits = _bits(constant) if known else max(p[4] for p in parts) + len(parts).bit_length()
        return (nodes, depth, max(p[2] for p in parts),
                min(sum(p[3] for p in parts), MAX_TERMS + 1), bits, constant)
    if kind == "mul":
        terms = 1
        for p in parts:
            terms = min(terms * p[3], MAX_TERMS + 1)
        if known:
            constant = Fraction(1)
            for c in consts:
                constant *= c
            return (nodes, depth, 0, 1, _bits(constant), constant)
        return (nodes, depth, sum(p[2] for p in parts), terms,
                sum(p[4] for p in parts) + terms.bit_length(), None)
    inner = parts[0]
    if kind == "neg":
        return (nodes, depth, inner[2], inner[3], inner[4], -inner[5] if known else None)
    if kind == "inv":
        if known and inner[5] == 0:
            raise _fail(text, node.pos, "division by zero")
        return (nodes, depth, inner[2], inner[3], inner[4], 1 / inner[5] if known else None)
    if kind == "pow":
        base, exp = parts
        e = exp[5]
        if e is None:
            raise _fail(text, node.pos, "the exponent must be a number (a matrix entry is a "
                        "polynomial or a ratio of polynomials in the parameters)")
        if abs(e) > MAX_EXPONENT:
            raise _fail(text, node.pos, f"exponent {_show_number(e)} is larger than "
                        f"{MAX_EXPONENT} in size")
        k = math.floor(abs(e))
        if base[5] is not None:
            if base[5] == 0 and e < 0:
                raise _fail(text, node.pos, "division by zero (0 to a negative power)")
            if e.denominator == 1:
                if base[4] * k > MAX_NUMBER_BITS:
                    raise _fail(text, node.pos, f"number too large: more than "
                                f"{MAX_NUMBER_BITS} bits")
                constant = base[5] ** int(e)
                return (nodes, depth, 0, 1, _bits(constant), constant)
        e_size = abs(e) if e.denominator != 1 else abs(e.numerator)
        bits = base[4] * max(k, 1) + k * max(base[3] - 1, 0).bit_length()
        return (nodes, depth, base[2] * e_size, _terms_of_power(base[3], k), bits, None)
    raise AssertionError(f"unknown node kind {kind!r}")

