"""A restricted formula grammar for matrix entries read from a user's file.

Matrix entries given as text (``"2*(c1*a1 - c2*a2)"``) are read by a small
tokenizer and recursive-descent parser of our own into a tree of
:class:`Node` objects; the tree is checked against the limits below and only
then built into a sympy expression with sympy's constructors.  Nothing from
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
import keyword
import math
from collections.abc import Collection, Mapping
from dataclasses import dataclass
from fractions import Fraction
from typing import TYPE_CHECKING, Any

from ..exceptions import FormulaError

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
]

#: Longest formula accepted, in characters.
MAX_LENGTH = 2000
#: Deepest nesting of parentheses, unary signs and powers accepted.
MAX_DEPTH = 64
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
#: Largest number of significant digits of a number literal.
MAX_DIGITS = 400
#: Largest size of the exponent of a number literal, ``|e|`` in ``1.5e<e>``.
MAX_LITERAL_EXPONENT = 400

_WHITESPACE = " \t\r\n"
_ASCII_LETTERS = frozenset("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ")
_DIGITS = frozenset("0123456789")
_NAME_CHARS = _ASCII_LETTERS | _DIGITS | {"_"}

#: Characters that are not in the grammar, with the reason given to the user.
_REFUSED = {
    ".": "attribute access is not allowed",
    "[": "brackets are not allowed",
    "]": "brackets are not allowed",
    "{": "braces are not allowed",
    "}": "braces are not allowed",
    "'": "strings are not allowed",
    '"': "strings are not allowed",
    ",": "commas are not allowed: one formula per entry",
    "=": "'=' is not allowed: a formula is an expression",
    "%": "the remainder operator is not allowed",
    "^": "use ** for powers",
    ":": "':' is not allowed (no lambdas, slices or annotations)",
    ";": "';' is not allowed: one formula per entry",
}


# -- the tree ------------------------------------------------------------------------


@dataclass(frozen=True)
class Node:
    """One node of a parsed formula.

    Attributes
    ----------
    kind : str
        ``"num"`` (an exact number), ``"name"``, ``"add"`` (a sum of `args`),
        ``"mul"`` (a product of `args`), ``"neg"`` (minus ``args[0]``), ``"inv"``
        (1 / ``args[0]``) or ``"pow"`` (``args[0]`` to the power ``args[1]``).
    args : tuple of Node
        The operands, in the order of the text.
    value : fractions.Fraction or str or None
        The number of a ``"num"``, the name of a ``"name"``.
    pos : int
        0-based index in the text of the token the node stands for (the
        operator of an operation), for error messages.
    """

    kind: str
    args: tuple[Node, ...] = ()
    value: Any = None
    pos: int = 0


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


def _excerpt(text: str) -> str:
    return repr(text if len(text) <= 60 else text[:57] + "...")


def formula_error(text: str, pos: int, message: str, what: str = "formula") -> FormulaError:
    """``formula 'c1 ^ 2', column 4: message``, with ``position`` and ``text`` attributes."""
    if pos >= len(text):
        where = "at the end"
    else:
        where = f"column {pos + 1}"
    err = FormulaError(f"{what} {_excerpt(text)}, {where}: {message}")
    err.position = pos
    err.text = text
    return err


_fail = formula_error


@dataclass(frozen=True)
class _Token:
    kind: str  # "num", "name", "op", "end"
    text: str
    pos: int  # 0-based index into the formula


def _describe(tok: _Token) -> str:
    if tok.kind == "end":
        return "the end of the formula"
    if tok.kind == "name":
        return f"name {tok.text!r}"
    if tok.kind == "num":
        return f"number {tok.text!r}"
    return repr(tok.text)


def _tokenize(text: str) -> list[_Token]:
    """Split `text` into numbers, names and operators; refuse anything else."""
    tokens: list[_Token] = []
    i, n = 0, len(text)
    while i < n:
        ch = text[i]
        if ch in _WHITESPACE:
            i += 1
            continue
        start = i
        if ch in _DIGITS or (ch == "." and i + 1 < n and text[i + 1] in _DIGITS):
            while i < n and text[i] in _DIGITS:
                i += 1
            if i < n and text[i] == ".":
                i += 1
                while i < n and text[i] in _DIGITS:
                    i += 1
            if i < n and text[i] in "eE":
                j = i + 1
                if j < n and text[j] in "+-":
                    j += 1
                if j < n and text[j] in _DIGITS:
                    i = j
                    while i < n and text[i] in _DIGITS:
                        i += 1
                else:
                    raise _fail(text, i, f"expected an operator after number {text[start:i]!r}, "
                                f"or the digits of an exponent, got {text[i:j + 1]!r}")
            if i < n and (text[i] in _NAME_CHARS or text[i] == "."):
                hint = " (write 2*c1, not 2c1)" if text[i] in _ASCII_LETTERS else ""
                raise _fail(text, i, f"expected an operator after number {text[start:i]!r}, "
                            f"got {text[i]!r}{hint}")
            tokens.append(_Token("num", text[start:i], start))
            continue
        if ch in _NAME_CHARS:
            while i < n and text[i] in _NAME_CHARS:
                i += 1
            name = text[start:i]
            if name.startswith("_"):
                raise _fail(text, start, f"names must start with a letter, got {name!r}")
            if "__" in name:
                raise _fail(text, start, f"names may not contain '__', got {name!r}")
            if keyword.iskeyword(name):
                raise _fail(text, start, f"{name!r} is a Python keyword, not allowed as a name")
            tokens.append(_Token("name", name, start))
            continue
        if ch == "*":
            if text.startswith("**", i):
                tokens.append(_Token("op", "**", i))
                i += 2
            else:
                tokens.append(_Token("op", "*", i))
                i += 1
            continue
        if ch == "/":
            if text.startswith("//", i):
                raise _fail(text, i, "'//' is not allowed: use / for division")
            tokens.append(_Token("op", "/", i))
            i += 1
            continue
        if ch in "+-()":
            tokens.append(_Token("op", ch, i))
            i += 1
            continue
        if ch in _REFUSED:
            raise _fail(text, i, f"unexpected {ch!r}: {_REFUSED[ch]}")
        if ch.isalpha():
            raise _fail(text, i, f"unexpected character {ch!r}: names use ASCII letters, "
                        "digits and '_'")
        raise _fail(text, i, f"unexpected character {ch!r}")
    tokens.append(_Token("end", "", n))
    return tokens


def exact_number(literal: str) -> Fraction:
    """The exact value of a decimal literal (``"12"``, ``"0.1"``, ``"2.5e4"``).

    Raises
    ------
    FormulaError
        More than :data:`MAX_DIGITS` significant digits, or an exponent larger
        than :data:`MAX_LITERAL_EXPONENT` in size; ``ValueError`` for text that
        is not a decimal literal.
    """
    mantissa, _, exp_text = literal.lower().partition("e")
    int_part, _, frac_part = mantissa.partition(".")
    sign = -1 if int_part.startswith("-") else 1
    int_part = int_part.lstrip("+-")
    if len(exp_text.lstrip("+-")) > 6:
        raise _fail(literal, 0, f"number {literal[:20]!r} has an exponent larger than "
                    f"{MAX_LITERAL_EXPONENT} in size")
    exponent = int(exp_text) if exp_text else 0
    if abs(exponent) > MAX_LITERAL_EXPONENT:
        raise _fail(literal, 0, f"number {literal!r} has an exponent larger than "
                    f"{MAX_LITERAL_EXPONENT} in size")
    digits = (int_part + frac_part).lstrip("0") or "0"
    if len(digits) > MAX_DIGITS:
        raise _fail(literal, 0, f"number {literal[:20]!r}... has more than {MAX_DIGITS} digits")
    if not digits.isdigit() or not (int_part + frac_part).isascii():
        raise ValueError(f"not a decimal literal: {literal!r}")
    exponent -= len(frac_part)
    value = sign * int(digits)
    if exponent >= 0:
        return Fraction(value * 10**exponent)
    return Fraction(value, 10 ** (-exponent))


class InfixParser:
    """The operator levels shared by the formula and the LaTeX grammars.

    ``sum := product (('+' | '-') product)*``, ``product := unary (('*' | '/')
    unary)*``, ``unary := ('+' | '-') unary | operand``, building :class:`Node`
    trees with nesting counted against :data:`MAX_DEPTH`.  A subclass sets
    ``tokens`` (each with ``kind``, ``text`` and ``pos``; operators have kind
    ``"op"``, and ``*`` and ``/`` stand for every product and quotient sign of
    its notation), ``text`` and ``what`` (the word errors start with), and
    implements :meth:`operand`, the level below ``unary``.
    """

    what = "formula"
    tokens: list
    text: str

    def __init__(self) -> None:
        self.i = 0
        self.depth = -1  # the formula's own level is not nesting

    @property
    def tok(self):
        return self.tokens[self.i]

    def at(self, *ops: str) -> bool:
        return self.tok.kind == "op" and self.tok.text in ops

    def fail(self, tok, message: str) -> FormulaError:
        return _fail(self.text, tok.pos, message, self.what)

    def enter(self, tok) -> None:
        """Count one level of nesting (a parenthesis, a sign or a power's right side)."""
        self.depth += 1
        if self.depth > MAX_DEPTH:
            raise self.fail(tok, f"nesting deeper than {MAX_DEPTH} levels")

    def operand(self) -> Node:
        raise NotImplementedError

    def sum(self) -> Node:
        first = self.product()
        terms = [first]
        pos = self.tok.pos
        while self.at("+", "-"):
            op = self.tok
            self.i += 1
            right = self.product()
            terms.append(right if op.text == "+" else Node("neg", (right,), pos=op.pos))
        return first if len(terms) == 1 else Node("add", tuple(terms), pos=pos)

    def product(self) -> Node:
        first = self.unary()
        factors = [first]
        pos = self.tok.pos
        while self.at("*", "/"):
            op = self.tok
            self.i += 1
            right = self.unary()
            factors.append(right if op.text == "*" else Node("inv", (right,), pos=op.pos))
        return first if len(factors) == 1 else Node("mul", tuple(factors), pos=pos)

    def unary(self) -> Node:
        tok = self.tok
        self.enter(tok)
        try:
            if self.at("+", "-"):
                self.i += 1
                operand = self.unary()
                return operand if tok.text == "+" else Node("neg", (operand,), pos=tok.pos)
            return self.operand()
        finally:
            self.depth -= 1


class _Parser(InfixParser):
    def __init__(self, text: str):
        super().__init__()
        self.text = text
        self.tokens = _tokenize(text)

    # -- grammar ---------------------------------------------------------------
    def parse(self) -> Node:
        if self.tok.kind == "end":
            raise self.fail(self.tok, "empty formula: expected a number or a name")
        tree = self.sum()
        tok = self.tok
        if tok.kind != "end":
            raise self.fail(tok, self.after_operand(tok))
        return tree

    def after_operand(self, tok: _Token) -> str:
        """Message for a token that cannot follow a complete operand."""
        got = _describe(tok)
        if tok.text == "(":
            return "expected an operator, got '(': calls are not allowed (write c1*(...))"
        if tok.text == ")":
            return "unmatched ')'"
        if tok.kind in ("name", "num"):
            return f"expected an operator (+ - * / **), got {got} (write a*b, not a b)"
        return f"expected an operator (+ - * / **), got {got}"

    def operand(self) -> Node:
        return self.power()

    def power(self) -> Node:
        base = self.atom()
        if not self.at("**"):
            return base
        op = self.tok
        self.i += 1
        exponent = self.unary()
        return Node("pow", (base, exponent), pos=op.pos)

    def atom(self) -> Node:
        tok = self.tok
        if tok.kind == "num":
            self.i += 1
            return Node("num", value=exact_number_at(self.text, tok.text, tok.pos), pos=tok.pos)
        if tok.kind == "name":
            self.i += 1
            return Node("name", value=tok.text, pos=tok.pos)
        if tok.text == "(":
            self.i += 1
            if self.at(")"):
                raise self.fail(self.tok, "empty parentheses: expected a number, a name or '('")
            tree = self.sum()
            if not self.at(")"):
                if self.tok.kind == "end":
                    raise self.fail(self.tok, f"expected ')' to close the '(' at column "
                                    f"{tok.pos + 1}, got the end of the formula")
                raise self.fail(self.tok, self.after_operand(self.tok))
            self.i += 1
            return tree
        raise self.fail(tok, f"expected a number, a name or '(', got {_describe(tok)}")


def exact_number_at(text: str, literal: str, pos: int) -> Fraction:
    """:func:`exact_number` with errors placed at `pos` of `text`."""
    try:
        return exact_number(literal)
    except FormulaError as exc:
        reason = str(exc).split(": ", 1)[1]
        raise _fail(text, pos, reason) from None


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


# -- limits ------------------------------------------------------------------------------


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
    value = Fraction(value)
    return str(value.numerator) if value.denominator == 1 else f"{float(value):g}"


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


def parse_tree(text: str) -> Node:
    """Read one formula of the restricted grammar into its tree, checking only the syntax.

    Raises
    ------
    FormulaError
        As :func:`parse_formula` for the grammar, the length and the nesting.
    """
    if not isinstance(text, str):
        raise FormulaError(f"formula: expected a string, got {type(text).__name__}")
    if len(text) > MAX_LENGTH:
        raise FormulaError(f"formula {_excerpt(text)}: is {len(text)} characters long, "
                           f"at most {MAX_LENGTH} allowed")
    return _Parser(text).parse()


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
