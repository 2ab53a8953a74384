r"""Matrices in LaTeX, as ``matrices --format latex`` writes them and as papers print them.

``ridecomfort check --against eq5.tex`` reads the ``bmatrix`` (``pmatrix``,
``Bmatrix``, ``matrix``, ``smallmatrix``, their starred forms, ``array``)
environments of a LaTeX text, so a matrix copied from a paper's source checks
directly.  The entries are read by a parser of our own into the tree of
:mod:`ridecomfort.io.formula` and go through the same checks and limits
(names, size, depth, expanded degree and terms, number bits): nothing reaches
``eval``, ``sympify`` or ``parse_expr``.

The file
    Text outside the matrix environments is ignored (``\[``, ``$$``, equation
    numbers such as ``\quad (5)``, prose).  ``%`` starts a comment; these
    comments carry information (``matrices --format latex`` writes the
    first three)::

        % q = [a1.z, body.z, body.pitch]       the rows' DOF names (also "% dof = [...]")
        % h = [h1, h2]                         Kh/Bh column names (also "% inputs = [...]")
        % blocks: n = 1, p = 2, m = 0          block sizes
        % ridecomfort: C                       names the next matrix

    A matrix is named by ``NAME =`` just before its environment (``C =``,
    ``K_h =``, ``K_{h} =``, ``\mathbf{C} =``, ``[C] =``, also with ``\left[``
    between ``=`` and ``\begin``), or by a ``% ridecomfort: NAME`` comment above
    it; names are ``M``, ``B``, ``C``, ``Kh`` (``K_h``) and ``Bh`` (``B_h``).  A
    file holding a single unnamed matrix takes its name from the file name
    (``C.tex``, ``kh.tex``).  Anything else is refused with how to name it;
    so is a block such as ``[c_{11}] =`` and an unknown name such as ``K``
    (here C is the stiffness and B the damping matrix).
Rows and cells
    ``\\`` ends a row (with an optional ``[2pt]``), ``&`` a cell; ``\hline``
    and the rules of booktabs are skipped; a final ``\\`` is allowed.  A cell
    that holds only dots (``\dots``, ``\ldots``, ``\cdots``, ``\vdots``,
    ``\ddots``, ``...``, ``…``) is an entry the source does not print; a cell
    that mixes dots and a formula is refused (it is neither given nor absent).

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

import bisect
import re
from collections.abc import Collection, Mapping
from dataclasses import dataclass
from fractions import Fraction
from typing import TYPE_CHECKING, Any

from ..exceptions import FormulaError, InputError
from .formula import InfixParser, Node, build, exact_number, formula_error
from .matrixfile import MAX_ENTRIES

if TYPE_CHECKING:
    import sympy

__all__ = [
    "latex_matrices",
    "parse_latex_entry",
    "latex_formula",
    "symbol_name",
    "LatexCell",
    "MATRIX_ENVIRONMENTS",
    "MAX_LATEX_LENGTH",
]

#: Environments read as matrices.
MATRIX_ENVIRONMENTS = ("bmatrix", "pmatrix", "Bmatrix", "matrix", "smallmatrix", "array",
                       "bmatrix*", "pmatrix*", "Bmatrix*", "matrix*")
#: Environments that look like matrices but are something else.
_REFUSED_ENVIRONMENTS = {"vmatrix": "a determinant", "Vmatrix": "a norm",
                         "vmatrix*": "a determinant", "Vmatrix*": "a norm"}
#: Longest entry accepted, in characters (LaTeX is wordier than a formula).
MAX_LATEX_LENGTH = 4000

#: Matrix labels (letters of ``NAME =`` without braces, bold and ``_``) -> matrix.
_LABELS = {"M": "M", "B": "B", "C": "C", "Kh": "Kh", "Bh": "Bh"}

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
    for bad, good in _UNICODE.items():
        text = text.replace(bad, good)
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
    for bad, good in _UNICODE.items():
        text = text.replace(bad, good)
    return build(tree, text, symbols=symbols, allowed_names=allowed)[0]


@dataclass(frozen=True)
class LatexCell:
    """One cell of a matrix environment, parsed when the matrices file reads its entries.

    Attributes
    ----------
    text : str
        The cell's LaTeX.
    line : int
        1-based line of the file where the cell starts.
    """

    text: str
    line: int

    def tree(self, allowed: Collection[str] | None) -> tuple[Node | None, str]:
        """(the formula tree or None for dots, the text it was read from)."""
        text = self.text.strip()
        for bad, good in _UNICODE.items():
            text = text.replace(bad, good)
        try:
            return parse_latex_entry(text, allowed), text
        except FormulaError as exc:
            raise FormulaError(f"(line {self.line}) {exc}") from None


# -- the file --------------------------------------------------------------------------------


_BEGIN = re.compile(r"\\begin\s*\{\s*([A-Za-z]+\*?)\s*\}")
_END_OR_BEGIN = re.compile(r"\\(begin|end)\s*\{\s*([A-Za-z]+\*?)\s*\}")
_RULES = re.compile(r"\\(?:hline|toprule|midrule|bottomrule|cline\s*\{[^{}]*\}|"
                    r"hdashline|noalign\s*\{[^{}]*\})")
_LABEL = re.compile(
    r"(?:\\(?:mathbf|boldsymbol|bm|mathrm|mathit|mathsf|text|textbf)\s*\{\s*)?"
    r"(\[)?\s*([A-Za-z]+)\s*(?:_\s*(\{[^{}]*\}|[A-Za-z0-9]))?\s*(\])?\s*\}?\s*"
    r"(?:_\s*(\{[^{}]*\}|[A-Za-z0-9]))?\s*\]?\s*=\s*$")
_OPENERS = re.compile(r"(?:\\left\s*(?:\[|\(|\\\{|\\lbrack)|\\big[gl]?\s*[\[(]|\[|\()\s*$")
_COMMENT_INFO = (
    ("dof", re.compile(r"^\s*(?:q|dof)\s*=\s*\[(.*)\]\s*$")),
    ("inputs", re.compile(r"^\s*(?:h|inputs)\s*=\s*\[(.*)\]\s*$")),
    ("sizes", re.compile(r"^\s*blocks\s*:\s*n\s*=\s*(\d+)\s*,\s*p\s*=\s*(\d+)\s*,\s*m\s*=\s*"
                         r"(\d+)\s*$")),
    ("name", re.compile(r"^\s*ridecomfort\s*:\s*(\S+)\s*$")),
)


_ESCAPE_OR_COMMENT = re.compile(r"\\.|%[^\n]*", re.S)


def _strip_comments(text: str) -> tuple[str, list[tuple[int, str]]]:
    """The text with comments blanked (same length and lines), and the comments with positions."""
    parts, comments, last = [], [], 0
    for m in _ESCAPE_OR_COMMENT.finditer(text):
        if m.group().startswith("%"):
            comments.append((m.start(), m.group()[1:]))
            parts += [text[last:m.start()], " " * (m.end() - m.start())]
            last = m.end()
    parts.append(text[last:])
    return "".join(parts), comments


class _Lines:
    """Line numbers of positions in a text, by bisection (a file may have many cells)."""

    def __init__(self, text: str):
        self.starts = [0] + [m.end() for m in re.finditer("\n", text)]

    def __call__(self, pos: int) -> int:
        return bisect.bisect_right(self.starts, pos)


def _label_of(before: str) -> tuple[str | None, str | None]:
    """(matrix name, label text) of ``NAME =`` ending `before`, (None, None) if none."""
    stripped = _OPENERS.sub("", before.rstrip())
    m = _LABEL.search(stripped[-200:])
    if m is None:
        return None, None
    letters = m.group(2)
    sub = (m.group(3) or m.group(5) or "").strip("{} ")
    label = letters + sub
    return _LABELS.get(label), m.group(0).rstrip("= \t\n")


def _environment_body(clean: str, start: int, env: str, source: str,
                      line_of: _Lines) -> tuple[int, int]:
    """(start, end) of the body of the environment begun before `start`; refuses nesting."""
    m_iter = _END_OR_BEGIN.finditer(clean, start)
    for m in m_iter:
        kind, name = m.group(1), m.group(2)
        if kind == "begin":
            raise InputError(f"{source}: line {line_of(m.start())}: \\begin{{{name}}} inside "
                             f"a {env}: an entry is a formula, not an environment")
        if name != env:
            raise InputError(f"{source}: line {line_of(m.start())}: \\end{{{name}}} closes "
                             f"a \\begin{{{env}}}")
        return start, m.start()
    raise InputError(f"{source}: line {line_of(start)}: \\begin{{{env}}} is not closed")


def _skip_argument(clean: str, i: int, open_ch: str, close_ch: str) -> int:
    """Past an optional ``{...}`` or ``[...]`` argument at `i` (after spaces)."""
    j = i
    while j < len(clean) and clean[j] in " \t\n":
        j += 1
    if j < len(clean) and clean[j] == open_ch:
        end = clean.find(close_ch, j)
        if end >= 0:
            return end + 1
    return i


_SPLITTERS = re.compile(r"\\\\|\\.|[{}&]", re.S)


def _split(body: str, offset: int, line_of: _Lines) -> list[list[LatexCell]]:
    """Rows of cells of an environment's body, split at '\\\\' and '&' outside braces."""
    rows: list[list[LatexCell]] = []
    row: list[LatexCell] = []
    depth, start, resume = 0, 0, 0
    for m in _SPLITTERS.finditer(body):
        if m.start() < resume:  # inside the [2pt] after a \\
            continue
        tok = m.group()
        if tok == "{":
            depth += 1
        elif tok == "}":
            depth -= 1
        elif depth == 0 and tok in ("&", "\\\\"):
            row.append(LatexCell(body[start:m.start()], line_of(offset + start)))
            start = m.end()
            if tok == "\\\\":
                rows.append(row)
                row = []
                start = resume = _skip_argument(body, m.end(), "[", "]")
    row.append(LatexCell(body[start:], line_of(offset + start)))
    rows.append(row)
    if rows and len(rows[-1]) == 1 and not rows[-1][0].text.strip():
        rows.pop()  # after a final \\
    return rows


def latex_matrices(text: str, *, source: str = "<latex>", stem: str = "") -> dict[str, Any]:
    r"""The keys of a matrices file from a LaTeX text (module docstring).

    Only the structure is read here (environments, names, rows, cells, the
    ``% q = [...]`` comments); the cells are :class:`LatexCell` objects that
    :func:`ridecomfort.io.matrixfile.matrices_from_dict` parses once the
    shapes are checked.

    Raises
    ------
    InputError
        No matrix environment, an unnamed matrix where a name is needed, an
        unknown name or a block, a name given twice, an environment not closed.
    """
    text = text.replace("\r\n", "\n")
    clean, comments = _strip_comments(text)
    line_of = _Lines(text)
    out: dict[str, Any] = {}
    names_at: list[tuple[int, str, int]] = []
    for pos, body in comments:
        for key, pattern in _COMMENT_INFO:
            m = pattern.match(body)
            if not m:
                continue
            line = line_of(pos)
            if key == "name":
                names_at.append((pos, m.group(1), line))
            elif key in out:
                raise InputError(f"{source}: line {line}: a second '% {body.strip()}' comment")
            elif key == "sizes":
                out["sizes"] = dict(zip("npm", (int(g) for g in m.groups()), strict=True))
            else:
                out[key] = [name.strip() for name in m.group(1).split(",")]
    found = []
    for m in _BEGIN.finditer(clean):
        env = m.group(1)
        if env in _REFUSED_ENVIRONMENTS:
            raise InputError(f"{source}: line {line_of(m.start())}: a {env} is "
                             f"{_REFUSED_ENVIRONMENTS[env]}, not a matrix: use bmatrix or "
                             "pmatrix")
        if env not in MATRIX_ENVIRONMENTS:
            continue
        body_start = m.end()
        if env == "array":
            body_start = _skip_argument(clean, body_start, "{", "}")
        elif env.endswith("*"):
            body_start = _skip_argument(clean, body_start, "[", "]")
        start, end = _environment_body(clean, body_start, env, source, line_of)
        found.append((m.start(), env, start, end))
    if not found:
        raise InputError(f"{source}: no matrix: expected a bmatrix, pmatrix, matrix or array "
                         "environment")
    named: list[tuple[str | None, int, int, int]] = []
    previous_end = 0
    for begin, _env, start, end in found:
        line = line_of(begin)
        name, label = _label_of(clean[previous_end:begin])
        if label is not None and name is None:
            hint = " (here C is the stiffness matrix and B the damping matrix)" \
                if label.strip("[]{} \\").startswith("K") and "h" not in label else ""
            block = re.fullmatch(r"\[?\s*([cmbk])\s*_\s*\{?\s*(\d)\s*,?\s*(\d)\s*\}?\s*\]?",
                                 label.strip())
            if block:
                raise InputError(f"{source}: line {line}: {label} is a block of a matrix; "
                                 "give the whole matrix (M, B, C, Kh or Bh), with '\\dots' "
                                 "for the entries the source does not print")
            raise InputError(f"{source}: line {line}: the matrix {label!r}: expected M, B, C, "
                             f"K_h or B_h{hint}")
        comment = [c for c in names_at if previous_end <= c[0] < begin]
        if comment:
            cname = _LABELS.get(comment[-1][1].replace("_", "").replace("{", "").replace("}",
                                                                                          ""))
            if cname is None:
                raise InputError(f"{source}: line {comment[-1][2]}: '% ridecomfort: "
                                 f"{comment[-1][1]}': expected M, B, C, Kh or Bh")
            if name is not None and cname != name:
                raise InputError(f"{source}: line {line}: named {name} by '=' and {cname} by "
                                 "its comment")
            name = cname
        named.append((name, line, start, end))
        previous_end = end
    if len(named) == 1 and named[0][0] is None:
        by_stem = {k.lower(): k for k in _LABELS}.get(stem.lower())
        if by_stem is None:
            raise InputError(f"{source}: line {named[0][1]}: which matrix is this? Write "
                             "'C = ' before \\begin, a comment '% ridecomfort: C' above it, or "
                             "name the file C.tex (M, B, C, Kh or Bh)")
        named[0] = (by_stem, *named[0][1:])
    for name, line, start, end in named:
        if name is None:
            raise InputError(f"{source}: line {line}: a matrix without a name among several: "
                             "write 'C = ' before \\begin, or a comment '% ridecomfort: C' "
                             "above it")
        if name in out:
            raise InputError(f"{source}: line {line}: {name} is given twice")
        body = _RULES.sub(lambda m: " " * len(m.group()), clean[start:end])
        if body.count("&") > MAX_ENTRIES:  # before a cell is made
            raise InputError(f"{source}: line {line}: {name} has more than {MAX_ENTRIES} "
                             f"cells, at most {MAX_ENTRIES} entries read")
        out[name] = _split(body, start, line_of)
    return out
