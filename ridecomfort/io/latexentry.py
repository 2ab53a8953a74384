r"""One matrix entry in LaTeX, in the paper's notation, read into the formula tree.

:func:`parse_latex_entry` reads a cell of a matrix environment (found by
:mod:`ridecomfort.io.latex`) into the tree of :mod:`ridecomfort.io.formula`,
which then goes through the same checks and limits as a formula (names,
size, depth, expanded degree and terms, number bits): nothing reaches
``eval``, ``sympify`` or ``parse_expr``.

Grammar of an entry (LaTeX math; juxtaposition binds tighter than ``\cdot``,
``\times``, ``*`` and ``/``, so ``a/bc`` is a/(b c))::

    entry    := sum END
    sum      := product (('+' | '-') product)*
    product  := signed (('\cdot' | '\times' | '*' | '/' | '\div') signed)*
    signed   := ('+' | '-') signed | juxt
    juxt     := power power*          a power after the first may not be a number
    power    := atom ('^' script)*
    script   := '{' sum '}' | one digit | one letter
    atom     := NUMBER | name | '(' sum ')' | '[' sum ']' | '{' sum '}' | '\{' sum '\}'
              | '\frac' '{' sum '}' '{' sum '}' | '\sqrt' '{' sum '}'
    name     := LETTERS DIGITS* ['_' sub]  |  '\mathrm{' LETTERS DIGITS* '}' ['_' sub]
              | a Greek letter command (``\mu`` is the symbol ``mu``, as sympy writes it)
    sub      := one letter or digit | '{' letters, digits, ',' and spaces '}'

``\dfrac`` and ``\tfrac`` are ``\frac``; ``\left``, ``\right``, ``\bigl``,
``\Big`` ... and the spacing ``\,`` ``\;`` ``\:`` ``\!`` ``\ `` ``~`` ``\quad``
are skipped; ``−``, ``·`` and ``×`` (pasted from a PDF) are ``-``, ``\cdot``
and ``\times``.  Numbers are exact decimals (``2.5``, ``1.5 \times 10^{5}``,
also ``1.5e5``); two numbers side by side (``12\,000``, or ``c_12``, which
LaTeX prints as c₁2) are refused, as are primes, ``|``, ``=``, ``!`` and
unknown commands.

Names (the inverse of :func:`ridecomfort.io.formats.latex_name`, in
:func:`symbol_name`): the letters, then the subscript with its commas and
spaces made ``_`` between two numbers: ``c_1`` is ``c1``, ``c_{g1}`` ``cg1``,
``e_{Y1}`` ``eY1``, ``m_{u1}`` ``mu1``, ``I_{xa1}`` ``Ixa1``, ``I_x`` ``Ix``,
``cc_{1,2}`` ``cc1_2`` (and sympy's own ``dx_{1 2}`` ``dx1_2``).  ``cc_1`` is
the symbol ``cc1`` (not c times c₁), as the paper means it; when the caller
gives the allowed names, a run of letters that is not a name is split into
names (``Mc_1`` is M c₁), and ``2c_1a_1``, ``c_1 a_1``, ``cc_1e_{Y1}`` are
products.
"""

from __future__ import annotations

import re
from collections.abc import Collection, Mapping
from dataclasses import dataclass
from fractions import Fraction
from typing import TYPE_CHECKING

from ..exceptions import FormulaError
from .formula import InfixParser, Node, build, exact_number, formula_error

if TYPE_CHECKING:
    import sympy

__all__ = [
    "parse_latex_entry",
    "latex_formula",
    "plain_latex",
    "symbol_name",
    "MAX_LATEX_LENGTH",
]

#: Longest entry accepted, in characters (LaTeX is wordier than a formula).
MAX_LATEX_LENGTH = 4000

_GREEK = frozenset(
    "alpha beta gamma delta epsilon varepsilon zeta eta theta vartheta iota kappa lambda mu nu "
    "xi pi varpi rho varrho sigma varsigma tau upsilon phi varphi chi psi omega Gamma Delta "
    "Theta Lambda Xi Pi Sigma Upsilon Phi Psi Omega".split())
_SPACING = frozenset({",", ";", ":", "!", " ", "quad", "qquad", "thinspace", "medspace",
                      "thickspace", "enspace", "negthinspace", "left", "right", "bigl", "bigr",
                      "Bigl", "Bigr", "biggl", "biggr", "Biggl", "Biggr", "big", "Big", "bigg",
                      "Bigg", "displaystyle", "textstyle", "scriptstyle", "nonumber", "notag"})
_DOTS = frozenset({"dots", "ldots", "cdots", "vdots", "ddots", "hdots", "dotsc", "dotsb",
                   "dotsm"})
_NAME_COMMANDS = frozenset({"mathrm", "mathit", "text", "textrm", "textit", "mathsf"})
_PRODUCT = frozenset({"cdot", "times"})
_UNICODE = {"\u2212": "-", "\u00b7": "\\cdot ", "\u22c5": "\\cdot ", "\u00d7": "\\times ",
            "\u2026": "\\dots ", "\u22ef": "\\dots ", "\u22ee": "\\dots ", "\u22f1": "\\dots ",
            "\u00a0": " "}



def plain_latex(text: str) -> str:
    """`text` with the characters pasted from a PDF made LaTeX: ``−`` ``-``, ``·`` ``\\cdot``, ...

    Error columns refer to this text, so a caller that reports them reads it too.
    """
    for bad, good in _UNICODE.items():
        text = text.replace(bad, good)
    return text


# -- names ---------------------------------------------------------------------------------


def symbol_name(base: str, subscript: str = "") -> str:
    """The project's symbol for a LaTeX name: the inverse of ``latex_name``.

    Parameters
    ----------
    base : str
        The letters (and digits) before ``_``: ``"c"``, ``"cc"``, ``"e"``.
    subscript : str
        The subscript's text without braces: ``"g1"``, ``"1,2"``, ``"Y1"``.

    Returns
    -------
    str
        The base, then the subscript with commas and spaces made ``_``
        between two numbers: ``("c", "g1")`` -> ``"cg1"``, ``("cc", "1,2")`` ->
        ``"cc1_2"``, ``("I", "xa1")`` -> ``"Ixa1"``, ``("dx", "1 2")`` ->
        ``"dx1_2"``.

    Examples
    --------
    >>> symbol_name("e", "Y1"), symbol_name("m", "u2"), symbol_name("cc", "2,3")
    ('eY1', 'mu2', 'cc2_3')
    """
    parts = [p for p in re.split(r"(?:\s|,|~|\\[,;:! ]|_)+", subscript) if p]
    out = base
    for part in parts:
        joint = "_" if out[-1:].isdigit() and part[:1].isdigit() else ""
        out += joint + part
    return out


def _segment(letters: str, allowed: Collection[str]) -> list[str] | None:
    """`letters` as a product of allowed names, fewest pieces first; None if it is not."""
    best: dict[int, list[str]] = {0: []}
    for end in range(1, len(letters) + 1):
        for start in range(end):
            if start in best and letters[start:end] in allowed:
                cand = best[start] + [letters[start:end]]
                if end not in best or len(cand) < len(best[end]):
                    best[end] = cand
    return best.get(len(letters))


def _resolve(run: str, subscript: str, allowed: Collection[str] | None) -> list[str]:
    """The names a LaTeX name stands for: one, or several for an implicit product."""
    full = symbol_name(run, subscript)
    if allowed is None or full in allowed:
        return [full]
    letters = run.rstrip("0123456789")
    digits = run[len(letters):]
    for k in range(1, len(letters)):
        tail = symbol_name(letters[k:] + digits, subscript)
        if tail in allowed:
            heads = _segment(letters[:k], allowed)
            if heads is not None:
                return heads + [tail]
    if not subscript:
        pieces = _segment(run, allowed)
        if pieces is not None:
            return pieces
    return [full]  # unknown: refused by name, with the closest allowed one


# -- one entry -----------------------------------------------------------------------------


@dataclass(frozen=True)
class _Tok:
    kind: str   # "num", "name", "sub", "op", "open", "close", "cmd", "dots", "end"
    text: str
    pos: int


def _fail(text: str, pos: int, message: str) -> FormulaError:
    return formula_error(text, pos, message, "latex")


_NUMBER = re.compile(r"(\d+\.?\d*|\.\d+)([eE][+-]?\d+)?")
_RUN = re.compile(r"[A-Za-z]+[0-9]*")
_COMMAND = re.compile(r"\\([A-Za-z]+|.)")


def _subscript(text: str, i: int) -> tuple[str, int]:
    """The flattened text of the subscript starting at text[i] (after '_'), and its end."""
    n = len(text)
    while i < n and text[i] in " \t\n":
        i += 1
    if i >= n:
        raise _fail(text, i, "a '_' without a subscript")
    if text[i] != "{":
        if not text[i].isascii() or not text[i].isalnum():
            raise _fail(text, i, f"expected a letter or digit as the subscript, got {text[i]!r}")
        return text[i], i + 1
    depth, j = 1, i + 1
    out = []
    while j < n and depth:
        ch = text[j]
        if ch == "{":
            depth += 1
        elif ch == "}":
            depth -= 1
        elif ch == "\\":
            m = _COMMAND.match(text, j)
            name = m.group(1) if m else ""
            if name in (",", ";", ":", "!", " ", "quad") or name in _NAME_COMMANDS:
                out.append(" ")
                j = m.end()
                continue
            raise _fail(text, j, f"subscript: expected letters and digits, got \\{name}")
        elif ch.isascii() and (ch.isalnum() or ch in " ,_~\t\n"):
            out.append(ch)
        else:
            raise _fail(text, j, f"subscript: expected letters and digits, got {ch!r}")
        j += 1
    if depth:
        raise _fail(text, i, "a '{' of the subscript is not closed")
    return "".join(out), j


def _tokens(text: str) -> list[_Tok]:
    """Split a LaTeX entry into tokens; spacing and sizing commands are dropped."""
    out: list[_Tok] = []
    i, n = 0, len(text)
    single = 0  # arguments still read as one character: ^23 is ^{2}3, \frac12 is 1/2
    while i < n:
        ch = text[i]
        if ch in " \t\r\n~":
            i += 1
            continue
        start = i
        digit = ch.isascii() and ch.isdigit() or (ch == "." and text[i + 1:i + 2].isdigit())
        if digit or (ch.isascii() and ch.isalpha()):
            kind, pattern = ("num", _NUMBER) if digit else ("name", _RUN)
            end = i + 1 if single else pattern.match(text, i).end()
            single = max(single - 1, 0)
            out.append(_Tok(kind, text[i:end], i))
            i = end
        elif ch == "." and text.startswith("...", i):
            out.append(_Tok("dots", "...", i))
            i += 3
        elif ch == "_":
            sub, i = _subscript(text, i + 1)
            out.append(_Tok("sub", sub, start))
        elif ch == "\\":
            m = _COMMAND.match(text, i)
            if m is None:
                raise _fail(text, i, "a '\\' at the end")
            name = m.group(1)
            i = m.end()
            if name in _SPACING:
                continue
            if name in _DOTS:
                out.append(_Tok("dots", "\\" + name, start))
            elif name in _PRODUCT:
                out.append(_Tok("op", "*", start))
            elif name == "div":
                out.append(_Tok("op", "/", start))
            elif name in ("{", "}"):
                out.append(_Tok("open" if name == "{" else "close", "\\" + name, start))
            elif name in _GREEK:
                out.append(_Tok("name", name, start))
            elif name in ("frac", "dfrac", "tfrac", "sqrt") or name in _NAME_COMMANDS:
                out.append(_Tok("cmd", name, start))
                single = {"sqrt": 1}.get(name, 2) if name not in _NAME_COMMANDS else 0
                continue
            elif name == "\\":
                raise _fail(text, start, "'\\\\' ends a row: it cannot stand inside an entry")
            else:
                raise _fail(text, start, f"unknown command \\{name}")
        elif ch in "+-*/^":
            out.append(_Tok("op", ch, i))
            i += 1
            if ch == "^":
                single = 1
                continue
        elif ch in "([{":
            out.append(_Tok("open", ch, i))
            i += 1
        elif ch in ")]}":
            out.append(_Tok("close", ch, i))
            i += 1
        elif ch == "'":
            raise _fail(text, i, "a prime (') is not allowed: write the name without it")
        elif ch in "|=!<>&%$#,;":
            what = {"|": "absolute values are not allowed", "=": "an entry is an expression",
                    "&": "'&' separates cells", ",": "commas are not allowed (a decimal "
                    "point is written '.')", "$": "math delimiters belong around the matrix"}
            raise _fail(text, i, f"unexpected {ch!r}" + (f": {what[ch]}" if ch in what else ""))
        else:
            raise _fail(text, i, f"unexpected character {ch!r}")
        if not out or out[-1].kind not in ("num", "name"):
            single = 0  # a group, an operator: the one-character arguments are over
    out.append(_Tok("end", "", n))
    return out


_CLOSERS = {"(": ")", "[": "]", "{": "}", "\\{": "\\}"}


class _Parser(InfixParser):
    what = "latex"

    def __init__(self, text: str, allowed: Collection[str] | None):
        super().__init__()
        self.text = text
        self.allowed = allowed
        self.tokens = _tokens(text)

    def parse(self) -> Node | None:
        kinds = {t.kind for t in self.tokens[:-1]}
        if not kinds:
            raise self.fail(self.tok, "empty entry: write 0, or \\dots for an entry not printed")
        if "dots" in kinds:
            if kinds == {"dots"}:
                return None  # not printed
            dots = next(t for t in self.tokens if t.kind == "dots")
            raise self.fail(dots, "dots inside a formula: an entry is either written out or "
                            "only dots (not printed)")
        tree = self.sum()
        if self.tok.kind != "end":
            raise self.fail(self.tok, self.unexpected(self.tok))
        return tree

    def unexpected(self, tok: _Tok) -> str:
        if tok.kind == "close":
            return f"unmatched {tok.text!r}"
        return f"expected an operator, got {tok.text!r}"

    def operand(self) -> Node:
        return self.juxt()

    def starts_atom(self, tok: _Tok) -> bool:
        return tok.kind in ("num", "name", "cmd") or (tok.kind == "open")

    def juxt(self) -> Node:
        first = self.power()
        factors = [first]
        while self.starts_atom(self.tok):
            tok = self.tok
            if tok.kind == "num":
                raise self.fail(tok, f"a number ({tok.text!r}) right after a factor is not "
                                "read: 12\\,000 is two numbers (write 12000), c_12 is c_1 "
                                "times 2 in LaTeX (write c_{12}); write a product as 2c_1")
            factors.append(self.power())
        return first if len(factors) == 1 else Node("mul", tuple(factors), pos=first.pos)

    def power(self) -> Node:
        base = self.atom()
        while self.at("^"):
            op = self.tok
            self.i += 1
            self.enter(op)
            try:
                exponent = self.script(op)
            finally:
                self.depth -= 1
            base = Node("pow", (base, exponent), pos=op.pos)
        return base

    def script(self, op: _Tok) -> Node:
        tok = self.tok
        if tok.kind == "open" and tok.text == "{":
            return self.group()
        if tok.kind in ("num", "name"):
            return self.atom()
        raise self.fail(tok, f"expected a superscript after '^', got {tok.text or 'the end'!r}")

    def group(self) -> Node:
        """'{' sum '}' (or another bracket pair)."""
        tok = self.tok
        self.enter(tok)
        try:
            self.i += 1
            if self.tok.kind == "close":
                raise self.fail(self.tok, f"empty {tok.text}{self.tok.text}")
            tree = self.sum()
            close = _CLOSERS[tok.text]
            if self.tok.kind != "close" or self.tok.text != close:
                if self.tok.kind == "end":
                    raise self.fail(self.tok, f"expected {close!r} to close the {tok.text!r} "
                                    f"at column {tok.pos + 1}")
                raise self.fail(self.tok, f"expected {close!r}, got {self.tok.text!r}")
            self.i += 1
            return tree
        finally:
            self.depth -= 1

    def braced(self, cmd: _Tok) -> Node:
        """An argument of \\frac or \\sqrt: a braced group, or one digit or letter."""
        if self.tok.kind in ("num", "name") and len(self.tok.text) == 1:
            return self.atom()
        if not (self.tok.kind == "open" and self.tok.text == "{"):
            raise self.fail(self.tok, f"expected '{{' after \\{cmd.text}")
        return self.group()

    def atom(self) -> Node:
        tok = self.tok
        if tok.kind == "num":
            self.i += 1
            try:
                value = exact_number(tok.text)
            except FormulaError as exc:
                raise self.fail(tok, str(exc).split(": ", 1)[1]) from None
            return Node("num", value=value, pos=tok.pos)
        if tok.kind == "name":
            self.i += 1
            return self.name(tok, tok.text)
        if tok.kind == "open":
            return self.group()
        if tok.kind == "cmd":
            self.i += 1
            if tok.text in _NAME_COMMANDS:
                inner = self.tokens[self.i:self.i + 3]
                if (len(inner) == 3 and inner[0].text == "{" and inner[1].kind == "name"
                        and inner[2].text == "}"):
                    self.i += 3
                    return self.name(tok, inner[1].text)
                raise self.fail(tok, f"\\{tok.text}{{...}}: expected a name in the braces")
            if tok.text == "sqrt":
                if self.tok.kind == "open" and self.tok.text == "[":
                    raise self.fail(self.tok, "\\sqrt[n]: only square roots are read")
                return Node("pow", (self.braced(tok), Node("num", value=Fraction(1, 2),
                                                           pos=tok.pos)), pos=tok.pos)
            num = self.braced(tok)
            den = self.braced(tok)
            return Node("mul", (num, Node("inv", (den,), pos=tok.pos)), pos=tok.pos)
        if tok.kind == "end":
            raise self.fail(tok, "expected a number, a name or '(', got the end of the entry")
        raise self.fail(tok, f"expected a number, a name or '(', got {tok.text!r}")

    def name(self, tok: _Tok, run: str) -> Node:
        sub = ""
        if self.tok.kind == "sub":
            sub = self.tok.text
            self.i += 1
        names = _resolve(run, sub, self.allowed)
        nodes = tuple(Node("name", value=n, pos=tok.pos) for n in names)
        return nodes[0] if len(nodes) == 1 else Node("mul", nodes, pos=tok.pos)


def parse_latex_entry(text: str, allowed_names: Collection[str] | None = None) -> Node | None:
    r"""Read one LaTeX entry into the formula tree; None for an entry of dots only.

    Parameters
    ----------
    text : str
        E.g. ``r"2(c_1a_1 - c_2a_2) + cc_1e_{X1}"``; at most
        :data:`MAX_LATEX_LENGTH` characters.
    allowed_names : collection of str, optional
        The symbols in use: a run of letters that is not one of them is read
        as a product of them where it can be (module docstring).  The names
        are not checked here; :func:`ridecomfort.io.formula.build` does.

    Raises
    ------
    FormulaError
        Outside the grammar, with the column and what was expected.
    """
    if not isinstance(text, str):
        raise FormulaError(f"latex: expected a string, got {type(text).__name__}")
    if len(text) > MAX_LATEX_LENGTH:
        raise FormulaError(f"latex {text[:40]!r}...: is {len(text)} characters long, at most "
                           f"{MAX_LATEX_LENGTH} allowed")
    text = plain_latex(text)
    return _Parser(text, allowed_names).parse()


def latex_formula(
    text: str,
    *,
    symbols: Mapping[str, sympy.Symbol] | None = None,
    allowed_names: Collection[str] | None = None,
) -> sympy.Expr:
    r"""One LaTeX entry as a sympy expression, under the limits of the formula grammar.

    Examples
    --------
    >>> latex_formula(r"2(c_1a_1 - c_2a_2) + cc_1e_{X1}")
    2*a1*c1 - 2*a2*c2 + cc1*eX1
    >>> latex_formula(r"\frac{c_{g1}}{2} m_{u1}^{2}")
    cg1*mu1**2/2
    """
    allowed = allowed_names if allowed_names is not None else (
        symbols.keys() if symbols is not None else None)
    tree = parse_latex_entry(text, allowed)
    if tree is None:
        raise FormulaError(f"latex {text!r}: only dots, no formula")
    text = plain_latex(text)
    return build(tree, text, symbols=symbols, allowed_names=allowed)[0]

