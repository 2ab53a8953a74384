"""A restricted formula grammar for matrix entries read from a user's file.

Matrix entries given as text (``"2*(c1*a1 - c2*a2)"``) are read by a small
tokenizer and recursive-descent parser of our own, which builds the sympy
expression directly with sympy's constructors.  Nothing from the text ever
reaches ``eval``, ``exec``, ``sympify`` or ``parse_expr`` (CONTRACT.md section 6).

Grammar (Python's precedence and associativity)::

    formula := sum END
    sum     := product (('+' | '-') product)*
    product := unary (('*' | '/') unary)*
    unary   := ('+' | '-') unary | power
    power   := atom ['**' unary]          right-associative: 2**3**2 = 2**9
    atom    := NUMBER | NAME | '(' sum ')'

so ``-a**2`` is ``-(a**2)``, ``a/b*c`` is ``(a/b)*c`` and ``2**-1`` is 1/2.

Numbers
    ``12``, ``0.5``, ``.5``, ``5.``, ``2.5e4``, ``1E-3``.  All are kept exact:
    integers as :class:`sympy.Integer`, decimals as the :class:`sympy.Rational`
    of their decimal digits (``"0.1"`` is exactly 1/10), so ``"0.5*c1"`` equals
    ``sympy.Rational(1, 2)*c1`` and symbolic comparison stays exact.  A literal
    has at most 400 significant digits and an exponent ``|e| <= 400``.
Names
    ASCII letters, digits and ``_``, starting with a letter: the symbols of
    CONTRACT.md section 6 (``M``, ``Ix``, ``a1``, ``cg2``, ``eX1``, ``dx1_2``,
    ``cc2_3``, ...).  Names starting with ``_``, containing ``__`` or equal to a
    Python keyword are refused.  Every name is a plain ``sympy.Symbol(name)``
    (no assumptions, so it compares equal to the symbols of
    :mod:`ridecomfort.derive.parameters`); ``E``, ``I`` and ``pi`` are symbols too,
    not constants.

Everything else is a :class:`~ridecomfort.exceptions.FormulaError` whose
message gives the 1-based column and what was expected: attribute access,
calls, brackets, strings, commas, ``=``, ``//``, ``%``, ``^`` ("use ** for
powers"), an empty formula, unbalanced parentheses, more than
:data:`MAX_LENGTH` characters, more than :data:`MAX_DEPTH` nested levels
(parentheses, unary signs and right-hand sides of ``**`` each count one), a numeric
exponent larger than :data:`MAX_EXPONENT` in size, a number of more than
:data:`MAX_NUMBER_BITS` bits, and a division by zero.
"""

from __future__ import annotations

import keyword
from collections.abc import Collection, Mapping
from dataclasses import dataclass
from typing import TYPE_CHECKING

from ..exceptions import FormulaError

if TYPE_CHECKING:
    import sympy

__all__ = [
    "parse_formula",
    "MAX_LENGTH",
    "MAX_DEPTH",
    "MAX_EXPONENT",
    "MAX_NUMBER_BITS",
]

#: Longest formula accepted, in characters.
MAX_LENGTH = 2000
#: Deepest nesting of parentheses, unary signs and powers accepted.
MAX_DEPTH = 64
#: Largest size of a numeric exponent, ``|e|`` in ``x**e`` (and in ``x**a**b`` after merging).
MAX_EXPONENT = 100
#: Largest size of an exact number (numerator or denominator), in bits.
MAX_NUMBER_BITS = 4096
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


@dataclass(frozen=True)
class _Token:
    kind: str  # "num", "name", "op", "end"
    text: str
    pos: int  # 0-based index into the formula


def _excerpt(text: str) -> str:
    return repr(text if len(text) <= 60 else text[:57] + "...")


def _fail(text: str, pos: int, message: str) -> FormulaError:
    if pos >= len(text):
        where = "at the end"
    else:
        where = f"column {pos + 1}"
    err = FormulaError(f"formula {_excerpt(text)}, {where}: {message}")
    err.position = pos
    err.text = text
    return err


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


def _number(text: str, tok: _Token):
    """The exact sympy number of a decimal literal (Integer or Rational)."""
    import sympy

    lit = tok.text
    mantissa, _, exp_text = lit.lower().partition("e")
    int_part, _, frac_part = mantissa.partition(".")
    exponent = int(exp_text) if exp_text else 0
    if abs(exponent) > MAX_LITERAL_EXPONENT:
        raise _fail(text, tok.pos, f"number {lit!r} has an exponent larger than "
                    f"{MAX_LITERAL_EXPONENT} in size")
    digits = (int_part + frac_part).lstrip("0") or "0"
    if len(digits) > 400:
        raise _fail(text, tok.pos, f"number {lit[:20]!r}... has more than 400 digits")
    exponent -= len(frac_part)
    value = int(digits)
    if exponent >= 0:
        return sympy.Integer(value * 10**exponent)
    return sympy.Rational(value, 10 ** (-exponent))


class _Parser:
    def __init__(self, text: str, symbols: Mapping[str, sympy.Symbol] | None,
                 allowed: Collection[str] | None):
        self.text = text
        self.tokens = _tokenize(text)
        self.i = 0
        self.depth = -1  # the formula's own level is not nesting
        self.symbols = symbols
        self.allowed = allowed

    # -- token helpers ---------------------------------------------------------
    @property
    def tok(self) -> _Token:
        return self.tokens[self.i]

    def at(self, *ops: str) -> bool:
        return self.tok.kind == "op" and self.tok.text in ops

    def fail(self, tok: _Token, message: str) -> FormulaError:
        return _fail(self.text, tok.pos, message)

    def enter(self, tok: _Token) -> None:
        """Count one level of nesting (a parenthesis, a sign or a power's right side)."""
        self.depth += 1
        if self.depth > MAX_DEPTH:
            raise self.fail(tok, f"nesting deeper than {MAX_DEPTH} levels")

    # -- grammar ---------------------------------------------------------------
    def parse(self):
        if self.tok.kind == "end":
            raise self.fail(self.tok, "empty formula: expected a number or a name")
        expr = self.sum()
        tok = self.tok
        if tok.kind != "end":
            raise self.fail(tok, self.after_operand(tok))
        return expr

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

    def sum(self):
        import sympy

        left = self.product()
        while self.at("+", "-"):
            op = self.tok
            self.i += 1
            right = self.product()
            left = sympy.Add(left, right if op.text == "+" else sympy.Mul(-1, right))
        return left

    def product(self):
        import sympy

        left = self.unary()
        while self.at("*", "/"):
            op = self.tok
            self.i += 1
            right = self.unary()
            if op.text == "*":
                left = sympy.Mul(left, right)
            else:
                if right.is_zero:
                    raise self.fail(op, "division by zero")
                left = sympy.Mul(left, sympy.Pow(right, -1))
            self.check_finite(op, left)
        return left

    def unary(self):
        import sympy

        tok = self.tok
        self.enter(tok)
        try:
            if self.at("+", "-"):
                self.i += 1
                operand = self.unary()
                return operand if tok.text == "+" else sympy.Mul(-1, operand)
            return self.power()
        finally:
            self.depth -= 1

    def power(self):
        import sympy

        base = self.atom()
        if not self.at("**"):
            return base
        op = self.tok
        self.i += 1
        exponent = self.unary()
        self.check_power(op, base, exponent)
        result = sympy.Pow(base, exponent)
        self.check_finite(op, result)
        if isinstance(result, sympy.Pow) and result.exp.is_Number:
            if abs(result.exp) > MAX_EXPONENT:
                raise self.fail(op, f"exponent {result.exp} is larger than {MAX_EXPONENT} in size")
        return result

    def atom(self):
        tok = self.tok
        if tok.kind == "num":
            self.i += 1
            return _number(self.text, tok)
        if tok.kind == "name":
            self.i += 1
            return self.symbol(tok)
        if tok.text == "(":
            self.i += 1
            if self.at(")"):
                raise self.fail(self.tok, "empty parentheses: expected a number, a name or '('")
            expr = self.sum()
            if not self.at(")"):
                if self.tok.kind == "end":
                    raise self.fail(self.tok, f"expected ')' to close the '(' at column "
                                    f"{tok.pos + 1}, got the end of the formula")
                raise self.fail(self.tok, self.after_operand(self.tok))
            self.i += 1
            return expr
        raise self.fail(tok, f"expected a number, a name or '(', got {_describe(tok)}")

    # -- checks ----------------------------------------------------------------
    def symbol(self, tok: _Token):
        import sympy

        name = tok.text
        if self.symbols is not None and name in self.symbols:
            if self.allowed is None or name in self.allowed:
                return self.symbols[name]
        allowed = self.allowed
        if allowed is None and self.symbols is not None:
            allowed = self.symbols.keys()
        if allowed is not None and name not in allowed:
            some = sorted(allowed)
            listed = ", ".join(some[:8]) + (", ..." if len(some) > 8 else "")
            hint = f"expected one of {listed}" if some else "no names are allowed here"
            raise self.fail(tok, f"unknown name {name!r}: {hint}")
        return sympy.Symbol(name)

    def check_power(self, op: _Token, base, exponent) -> None:
        if exponent.is_Number:
            if abs(exponent) > MAX_EXPONENT:
                raise self.fail(op, f"exponent {exponent} is larger than {MAX_EXPONENT} in size")
            if base.is_Number:
                if base.is_zero and exponent.is_negative:
                    raise self.fail(op, "division by zero (0 to a negative power)")
                bits = max(abs(base.p).bit_length(), abs(base.q).bit_length())
                if bits * abs(exponent) > MAX_NUMBER_BITS:
                    raise self.fail(op, f"number too large: more than {MAX_NUMBER_BITS} bits")

    def check_finite(self, op: _Token, expr) -> None:
        import sympy

        if expr.has(sympy.zoo, sympy.nan, sympy.oo, -sympy.oo):
            raise self.fail(op, "division by zero")
        if expr.is_Number and expr.is_Rational:
            bits = max(abs(expr.p).bit_length(), abs(expr.q).bit_length())
            if bits > MAX_NUMBER_BITS:
                raise self.fail(op, f"number too large: more than {MAX_NUMBER_BITS} bits")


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
        characters.  The grammar is in the module docstring.
    symbols : mapping of str to sympy.Symbol, optional
        The symbol to use for a name (e.g. the vehicle's own symbols).  When
        given without `allowed_names`, its keys are the allowed names.
    allowed_names : collection of str, optional
        The names a formula may use; any other name is an error that lists
        some allowed ones.  Names allowed here but not in `symbols` become
        ``sympy.Symbol(name)``.  Default: any name (plain symbols).

    Returns
    -------
    sympy.Expr
        Built with sympy's constructors; numbers are exact (Integer, Rational).

    Raises
    ------
    FormulaError
        On anything outside the grammar, with the column and what was expected,
        e.g. ``formula 'c1 ^ 2', column 4: unexpected '^': use ** for powers``.
        Its ``position`` attribute is the 0-based index of the offending
        character (``len(text)`` for "at the end") when the grammar is broken.

    Examples
    --------
    >>> parse_formula("2*(c1*a1 - c2*a2)")
    2*a1*c1 - 2*a2*c2
    >>> parse_formula("-b1**2 + 0.5e1")
    5 - b1**2
    """
    if not isinstance(text, str):
        raise FormulaError(f"formula: expected a string, got {type(text).__name__}")
    if len(text) > MAX_LENGTH:
        raise FormulaError(f"formula {_excerpt(text)}: is {len(text)} characters long, "
                           f"at most {MAX_LENGTH} allowed")
    return _Parser(text, symbols, allowed_names).parse()
