"""The syntax of the restricted formula grammar: tokens, the parser, exact numbers.

The grammar and the limits are described in :mod:`ridecomfort.io.formula`, the
public face of the formula reader; this module reads text into the tree of
:class:`Node` objects and enforces the limits that bound the reading itself:
:data:`MAX_LENGTH` characters, :data:`MAX_DEPTH` nested levels, and number
literals of at most :data:`MAX_DIGITS` digits and an exponent up to
:data:`MAX_LITERAL_EXPONENT`.  The limits of what a tree would expand to are
in :mod:`ridecomfort.io.formula_limits`.  :class:`InfixParser` holds the
operator levels that the LaTeX reader (:mod:`ridecomfort.io.latexentry`)
shares.
"""

from __future__ import annotations

import keyword
from dataclasses import dataclass
from fractions import Fraction
from typing import Any

from ..exceptions import FormulaError

__all__ = [
    "Node",
    "InfixParser",
    "formula_error",
    "exact_number",
    "exact_number_at",
    "parse_tree",
    "MAX_LENGTH",
    "MAX_DEPTH",
    "MAX_DIGITS",
    "MAX_LITERAL_EXPONENT",
]

#: Longest formula accepted, in characters.
MAX_LENGTH = 2000
#: Deepest nesting of parentheses, unary signs and powers accepted.
MAX_DEPTH = 64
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
