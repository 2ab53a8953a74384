"""The restricted formula grammar: what it accepts, what it refuses, never executing anything."""

from __future__ import annotations

import ast
import builtins
from unittest import mock

import pytest
import sympy
from hypothesis import assume, given, note
from hypothesis import strategies as st

from ridecomfort.exceptions import FormulaError, InputError
from ridecomfort.io.formula import MAX_DEPTH, MAX_EXPONENT, MAX_LENGTH, parse_formula

S = sympy.Symbol
c1, c2, a1, a2, b1, b2, x, y, z = sympy.symbols("c1 c2 a1 a2 b1 b2 x y z")


# -- accepted grammar ------------------------------------------------------------

ACCEPTED = [
    ("2*(c1 + c2)", 2 * c1 + 2 * c2),
    ("2*(c1*a1 - c2*a2)", 2 * a1 * c1 - 2 * a2 * c2),
    ("2*(c1*b1**2 + c2*b2**2)", 2 * c1 * b1**2 + 2 * c2 * b2**2),
    ("x - y - z", x - y - z),                       # left-associative
    ("x - (y - z)", x - y + z),
    ("x / y / z", x / (y * z)),                     # left-associative
    ("x / y * z", x * z / y),
    ("x + y * z", x + y * z),                       # * binds tighter than +
    ("(x + y) * z", x * z + y * z),
    ("x ** 2 ** 3", x**8),                          # right-associative
    ("(x ** 2) ** 3", x**6),
    ("2 ** 3 ** 2", sympy.Integer(512)),
    ("-x ** 2", -(x**2)),                           # ** binds tighter than unary minus
    ("(-x) ** 2", x**2),
    ("-2 ** 2", sympy.Integer(-4)),
    ("2 ** -1", sympy.Rational(1, 2)),              # unary minus on the right of **
    ("x * -y", -x * y),
    ("- - x", x),
    ("+x", x),
    ("-(-(x))", x),
    ("x**(1/2)", sympy.sqrt(x)),
    ("  x\t+\ny  ", x + y),
    ("0", sympy.Integer(0)),
    ("007", sympy.Integer(7)),
]


@pytest.mark.parametrize(("text", "expected"), ACCEPTED)
def test_accepted_grammar(text, expected):
    got = parse_formula(text)
    assert sympy.expand(got - expected) == 0
    assert got == expected or sympy.expand(got) == sympy.expand(expected)


EXACT_NUMBERS = [
    ("12", sympy.Integer(12)),
    ("0.5", sympy.Rational(1, 2)),
    (".5", sympy.Rational(1, 2)),
    ("5.", sympy.Integer(5)),
    ("0.1", sympy.Rational(1, 10)),
    ("2.5e4", sympy.Integer(25000)),
    ("2.5E+4", sympy.Integer(25000)),
    ("1e-3", sympy.Rational(1, 1000)),
    ("1.25e-1", sympy.Rational(1, 8)),
    ("0.1 + 0.2", sympy.Rational(3, 10)),            # exact, not 0.30000000000000004
    ("1/3", sympy.Rational(1, 3)),
    ("123456789012345678901234567890", sympy.Integer(123456789012345678901234567890)),
]


@pytest.mark.parametrize(("text", "expected"), EXACT_NUMBERS)
def test_numbers_are_exact(text, expected):
    got = parse_formula(text)
    assert got == expected
    assert isinstance(got, sympy.Rational)  # Integer is a Rational: never a Float


def test_decimal_coefficient_compares_exactly():
    assert parse_formula("0.5*c1") == sympy.Rational(1, 2) * c1
    assert parse_formula("0.5*c1") - c1 / 2 == 0


def test_names_are_plain_symbols_not_constants():
    # E, I, pi, oo, N, S, Q would be constants or functions under sympify.
    for name in ("E", "I", "pi", "oo", "N", "S", "Q", "zoo", "nan"):
        got = parse_formula(name)
        assert got == S(name)
        assert got.is_Symbol
        assert got.assumptions0 == S(name).assumptions0


@pytest.mark.parametrize("example", ["paper-4-wheel", "car", "bus", "truck-8-wheel", "half-car"])
def test_every_spec_symbol_name_of_the_examples(example):
    """Each CONTRACT.md section 6 symbol the examples use reads back as that very symbol."""
    from ridecomfort.derive.parameters import parameters
    from ridecomfort.examples import load_example

    symbols = parameters(load_example(example), symbolic=True).values
    assert symbols
    for sym in symbols:
        assert parse_formula(sym.name) == sym
        assert parse_formula(f"2*{sym.name}**2") == 2 * sym**2


@pytest.mark.parametrize("name", [
    "M", "Ix", "Iy", "a1", "a12", "b3", "c1", "k4", "cg2", "kg2", "mu2", "m1", "Ixa1", "Iya2",
    "eX1", "eY2", "cc1", "bc1", "dx1_2", "dy2_4", "cc2_3", "bc10_12",
])
def test_spec_section_6_name_patterns(name):
    assert parse_formula(name) == S(name)
    assert parse_formula(f"-{name}") == -S(name)


# -- symbols and allowed names ------------------------------------------------------


def test_symbols_mapping_is_used():
    pos = sympy.Symbol("c1", positive=True)
    got = parse_formula("c1**2 + c1", symbols={"c1": pos})
    assert got == pos**2 + pos
    assert got != c1**2 + c1


def test_symbols_mapping_keys_are_the_allowed_names():
    with pytest.raises(FormulaError, match=r"column 6: unknown name 'c3': expected one of "
                       r"a1, c1$"):
        parse_formula("c1 + c3", symbols={"c1": c1, "a1": a1})


def test_allowed_names_without_mapping():
    assert parse_formula("c1*a1", allowed_names={"c1", "a1"}) == c1 * a1
    with pytest.raises(FormulaError, match=r"unknown name 'x'.*expected one of a1, c1"):
        parse_formula("c1*x", allowed_names=["c1", "a1"])


def test_allowed_names_extend_a_mapping():
    pos = sympy.Symbol("c1", positive=True)
    got = parse_formula("c1 + a1", symbols={"c1": pos}, allowed_names={"c1", "a1"})
    assert got == pos + a1


def test_allowed_names_lists_a_few_in_natural_order():
    names = [f"c{i}" for i in range(1, 40)]
    with pytest.raises(FormulaError) as info:
        parse_formula("q", allowed_names=names)
    assert str(info.value).endswith(": expected one of c1, c2, c3, c4, c5, c6, c7, c8, c9, c10, "
                                    "c11, c12, c13, c14, c15, c16, c17, c18, c19, c20, c21, c22, "
                                    "c23, c24, ... (39 names)")


def test_a_typo_is_bad_input_with_the_closest_name():
    names = ["M", "Ix", "Iy", "a1", "a2", "cc1", "cc2", "eY1", "eX1"]
    with pytest.raises(FormulaError, match=r"^formula 'ccl\*eY1', column 1: unknown name 'ccl' "
                       r"\(did you mean 'cc1'\?\): expected one of Ix, Iy, M, a1, a2, cc1, cc2, "
                       r"eX1, eY1$"):
        parse_formula("ccl*eY1", allowed_names=names)


def test_no_names_allowed():
    assert parse_formula("2*3", allowed_names=()) == 6
    with pytest.raises(FormulaError, match="no names are allowed"):
        parse_formula("c1", allowed_names=())


# -- refused -----------------------------------------------------------------------

REFUSED = [
    ("", r"at the end: empty formula"),
    ("   ", r"at the end: empty formula"),
    ("a.b", r"column 2: unexpected '\.': attribute access is not allowed"),
    ("c1.real", r"column 3: unexpected '\.': attribute access"),
    ("f(x)", r"column 2: expected an operator, got '\(': calls are not allowed"),
    ("c1 (c2)", r"column 4: .*calls are not allowed"),
    ("lambda: 0", r"column 1: 'lambda' is a Python keyword"),
    ("lambda x: x", r"'lambda' is a Python keyword"),
    ("__import__('os').system('x')", r"column 1: names must start with a letter, got '__import__'"),
    ("__class__", r"names must start with a letter"),
    ("_c1", r"names must start with a letter, got '_c1'"),
    ("c1__x", r"names may not contain '__'"),
    ("None", r"'None' is a Python keyword"),
    ("import", r"'import' is a Python keyword"),
    ("[c1]", r"column 1: unexpected '\[': brackets are not allowed"),
    ("c1[0]", r"column 3: unexpected '\[': brackets"),
    ("{c1}", r"braces are not allowed"),
    ("'c1'", r"column 1: unexpected \"'\": strings are not allowed"),
    ('"c1"', r"strings are not allowed"),
    ("c1, c2", r"column 3: unexpected ',': commas are not allowed"),
    ("c1 = 2", r"column 4: unexpected '=': '=' is not allowed"),
    ("c1 == 2", r"'=' is not allowed"),
    ("c1 // 2", r"column 4: '//' is not allowed: use / for division"),
    ("c1 % 2", r"column 4: unexpected '%'"),
    ("c1 ^ 2", r"column 4: unexpected '\^': use \*\* for powers"),
    ("c1 @ c2", r"column 4: unexpected character '@'"),
    ("c1 & c2", r"unexpected character '&'"),
    ("~c1", r"unexpected character '~'"),
    ("c1 < c2", r"unexpected character '<'"),
    ("c1; c2", r"unexpected ';'"),
    ("c1 # comment", r"unexpected character '#'"),
    ("φ", r"column 1: unexpected character 'φ': names use ASCII letters"),
    ("c１", r"unexpected character '１'"),   # a fullwidth digit
    ("(c1", r"at the end: expected '\)' to close the '\(' at column 1"),
    ("((c1 + c2)", r"at the end: expected '\)' to close the '\(' at column 1"),
    ("c1)", r"column 3: unmatched '\)'"),
    ("(c1))", r"column 5: unmatched '\)'"),
    (")", r"column 1: expected a number, a name or '\(', got '\)'"),
    ("()", r"column 2: empty parentheses"),
    ("c1 +", r"at the end: expected a number, a name or '\(', got the end of the formula"),
    ("c1 + * c2", r"column 6: expected a number, a name or '\(', got '\*'"),
    ("c1 *** 2", r"column 6: expected a number, a name or '\(', got '\*'"),
    ("* c1", r"column 1: expected a number, a name or '\('"),
    ("c1 c2", r"column 4: expected an operator .* got name 'c2' \(write a\*b"),
    ("2 3", r"column 3: expected an operator .* got number '3'"),
    ("2c1", r"column 2: expected an operator after number '2', got 'c' \(write 2\*c1"),
    ("2eX1", r"column 2: expected an operator after number '2'"),
    ("1e", r"column 2: expected an operator after number '1'"),
    ("1.2.3", r"column 4: expected an operator after number '1.2', got '\.'"),
    ("1_000", r"column 2: expected an operator after number '1'"),
    ("1e401", r"exponent larger than 400"),
    ("1/0", r"column 2: division by zero"),
    ("c1/(c2 - c2)", r"column 3: division by zero"),
    ("0**-1", r"column 2: division by zero"),
    ("9**9**9**9", r"column 5: exponent 387420489 is larger than 100"),
    # a number of 30 digits is shown by its size, not spelled out (issue 12, G7)
    ("2**2**2**99", r"column 5: exponent a number of 30 digits is larger than 100"),
    ("c1**101", r"column 3: exponent 101 is larger than 100"),
    ("((c1**10)**10)**10", r"column 15: expands to degree 1000, over the degree limit 100"),
    ("x ** -y ** 2", r"column 3: the exponent must be a number"),
    ("c1**c2", r"column 3: the exponent must be a number"),
    ("c1**(2**(1/2))", r"column 3: the exponent must be a number"),
    ("(2**100)*(2**100)**40", r"number too large"),
]


@pytest.mark.parametrize(("text", "message"), REFUSED)
def test_refused_with_position_and_reason(text, message):
    with pytest.raises(FormulaError, match=message) as info:
        parse_formula(text)
    err = info.value
    assert isinstance(err, InputError) and isinstance(err, ValueError)
    assert str(err).startswith("formula ")
    assert "\n" not in str(err)
    assert 0 <= err.position <= len(text)


def test_too_long():
    ok = "+".join(["c1"] * 667)  # 2000 characters
    assert len(ok) == MAX_LENGTH
    assert parse_formula(ok) == 667 * c1
    with pytest.raises(FormulaError, match=r"is 2003 characters long, at most 2000 allowed"):
        parse_formula(ok + "+c1")
    with pytest.raises(FormulaError, match="characters long"):
        parse_formula("(" * 10000)


def test_nesting_limit_without_recursion_error():
    deep_ok = "(" * MAX_DEPTH + "c1" + ")" * MAX_DEPTH
    assert parse_formula(deep_ok) == c1
    assert parse_formula("-" * MAX_DEPTH + "c1") == c1
    too_deep = "(" * (MAX_DEPTH + 1) + "c1" + ")" * (MAX_DEPTH + 1)
    with pytest.raises(FormulaError, match=f"column {MAX_DEPTH + 2}: nesting deeper than "
                       f"{MAX_DEPTH} levels"):
        parse_formula(too_deep)
    with pytest.raises(FormulaError, match="nesting deeper"):
        parse_formula("-" * (MAX_DEPTH + 1) + "c1")
    for text in ("(" * 1999, "-" * 1998 + "c1", "c1" + "**c1" * 499, "-(" * 999):
        with pytest.raises(FormulaError, match="nesting deeper"):
            parse_formula(text)


def test_exponent_limit_is_inclusive():
    assert parse_formula(f"c1**{MAX_EXPONENT}") == c1**MAX_EXPONENT
    assert parse_formula(f"c1**-{MAX_EXPONENT}") == c1**-MAX_EXPONENT
    assert parse_formula("2**100") == 2**100
    assert parse_formula("c1**(3-1)") == c1**2  # an exponent that is a number is fine


# -- limits on the tree (issue 12: formula bombs) -----------------------------------------

_SUM15 = "(" + " + ".join(f"x{i}" for i in range(15)) + ")"

BOMBS = [
    ("(((2*a1)**100)**100)**100", r"column 15: expands to degree 10000, over the degree limit 100"),
    (f"{_SUM15}**100", r"expands to more than 1000 terms, over the term limit"),
    (f"1/{_SUM15}**100", r"expands to more than 1000 terms, over the term limit"),
    ("(a + b + c)**100", r"expands to more than 1000 terms"),
    ("((a + b)**10)**10", r"expands to more than 1000 terms"),
    ("(a + b)**50*(c + d)**50", r"expands to more than 1000 terms"),
    ("(x*y)**60", r"column 6: expands to degree 120, over the degree limit 100"),
    ("x**60*y**41", r"expands to degree 101"),
    ("1+" * 999 + "1", r"more than 1000 numbers, names and operations: over the size limit"),
    ("c1*(2**100)**40*(2**100)**2", r"column 3: number too large: more than 4096 bits"),
    ("(2*c1 + 3)**100*(2**100)**39", r"column 16: number too large"),
]


@pytest.mark.parametrize(("text", "message"), BOMBS)
def test_formula_bombs_are_refused_on_the_tree_naming_the_limit(text, message):
    with pytest.raises(FormulaError, match=message):
        parse_formula(text)


def test_size_just_inside_the_limits_is_read():
    a, b, c, d = sympy.symbols("a b c d")
    assert parse_formula("(a + b)**100") == (a + b) ** 100  # 101 terms
    assert len(sympy.expand(parse_formula("(a + b + c + d)**5")).args) == 56
    assert parse_formula("x**60*y**40") == x**60 * y**40  # degree 100
    assert parse_formula("1+" * 998 + "1") == 999  # 999 numbers and one sum


def test_tree_sizes():
    from ridecomfort.io.formula import build, parse_tree

    text = "2*(c1*b1**2 + c2*b2**2) + cc1*eY1**2/(c1 + 1)"
    expr, size = build(parse_tree(text), text)
    assert expr == 2 * (c1 * b1**2 + c2 * b2**2) + S("cc1") * S("eY1") ** 2 / (c1 + 1)
    assert size.degree == 1 + 2 + 1  # cc1*eY1**2 over a denominator of degree 1
    assert size.terms == 2 + 2       # 2*(two terms) + cc1*eY1**2 * (c1 + 1) expanded
    assert size.nodes == 23 and size.depth == 6
    assert size.constant is None
    assert build(parse_tree("2**10/4"), "2**10/4")[1].constant == 256


def test_not_a_string():
    for bad in (None, 3, b"c1", ["c1"]):
        with pytest.raises(FormulaError, match="expected a string"):
            parse_formula(bad)


# -- never executed -----------------------------------------------------------------

TRICKY = [
    "__import__('os').system('x')",
    "lambda: 0",
    "a.b",
    "(" * 10000,
    "9**9**9**9",
    "open('/tmp/ridecomfort-pwned', 'w')",
    "exec('1')",
    "eval('1')",
    "().__class__.__bases__[0].__subclasses__()",
    "c1.__class__",
    "[x for x in ()]",
    "{}",
    "c1 if c2 else c1",
    "Symbol('x')",
    "sympify('x')",
    "c1\x00",
    "\\u0063",
    "c1 + \u202ec2",
    "1e9999999999",
    "1" * 1999,
    "2**2**2**2**2**2**2",
]


class _Executed(AssertionError):
    pass


def _forbid(*args, **kwargs):
    raise _Executed(f"called with {args!r}")


def _no_execution():
    """Patch eval, exec and sympy's string parser so that any call fails the test."""
    return (
        mock.patch.object(builtins, "eval", _forbid),
        mock.patch.object(builtins, "exec", _forbid),
        mock.patch("sympy.parsing.sympy_parser.parse_expr", _forbid),
        mock.patch("sympy.parsing.sympy_parser.eval_expr", _forbid),
    )


def _parse_outcome(text: str):
    """parse_formula's result, or its FormulaError; any other exception fails the test."""
    patches = _no_execution()
    for p in patches:
        p.start()
    try:
        return parse_formula(text)
    except FormulaError as exc:
        return exc
    finally:
        for p in patches:
            p.stop()


@pytest.mark.parametrize("text", TRICKY)
def test_tricky_strings_are_refused_without_execution(text, tmp_path):
    out = _parse_outcome(text)
    assert isinstance(out, FormulaError), (text, out)
    assert not (tmp_path / "ridecomfort-pwned").exists()


def test_the_patches_do_catch_sympify():
    """The guard above would notice a parser that handed text to sympify."""
    patches = _no_execution()
    for p in patches:
        p.start()
    try:
        with pytest.raises(_Executed):
            sympy.sympify("c1 + 1")
    finally:
        for p in patches:
            p.stop()


ALPHABET = list("0123456789.eE+-*/() _abcxMIk^%,[]'\"=:@;\\\t\n") + ["**", "//", "__", "c1", "a1"]


@given(st.lists(st.sampled_from(ALPHABET), max_size=30).map("".join))
def test_random_grammar_like_text_gives_an_expression_or_a_formula_error(text):
    out = _parse_outcome(text)
    assert isinstance(out, (sympy.Basic, FormulaError))
    if isinstance(out, FormulaError):
        assert 0 <= out.position <= len(text)
        assert str(out).startswith("formula ")


@given(st.text(max_size=40))
def test_random_unicode_text_gives_an_expression_or_a_formula_error(text):
    out = _parse_outcome(text)
    assert isinstance(out, (sympy.Basic, FormulaError))


# -- precedence against two references: the tree itself, and Python's own parser ------

NAMES = ["c1", "a2", "b1", "eX1", "dx1_2", "cc2_3", "Ix", "mu2", "M"]
NUMBERS = ["1", "2", "3", "7", "0.5", "1.25", "2.5e1", "4E-1"]
EXPONENTS = ["1", "2", "3", "0.5", "-1", "-2"]
PREC = {"+": 1, "-": 1, "*": 2, "/": 2, "neg": 3, "pos": 3, "**": 4}


def _leaf(text: str):
    value = S(text) if text[0].isalpha() else sympy.Rational(text.lower())
    return (text, value, 5)


def _render(node, need: int, draw_paren):
    """(text, value) of a tree; parenthesised when its level is below `need`."""
    text, value, level = node
    if level < need or draw_paren():
        return f"({text})", value
    return text, value


@st.composite
def trees(draw, depth=0):
    """(text, exact value, precedence level) of a random formula with minimal parentheses."""
    if depth >= 4 or draw(st.integers(0, 2)) == 0:
        return _leaf(draw(st.sampled_from(NAMES + NUMBERS)))

    def paren():
        return draw(st.integers(0, 5)) == 0

    sp = draw(st.sampled_from(["", " "]))
    op = draw(st.sampled_from(["+", "-", "*", "/", "neg", "pos", "**"]))
    if op in ("neg", "pos"):
        t, v = _render(draw(trees(depth + 1)), 3, paren)
        return (("-" if op == "neg" else "+") + sp + t, -v if op == "neg" else v, 3)
    if op == "**":
        lt, lv = _render(draw(trees(depth + 1)), 5, paren)
        et = draw(st.sampled_from(EXPONENTS))
        ev = -sympy.Rational(et[1:]) if et[0] == "-" else _leaf(et)[1]
        return (f"{lt}{sp}**{sp}{et}", sympy.Pow(lv, ev), 4)
    p = PREC[op]
    lt, lv = _render(draw(trees(depth + 1)), p, paren)
    rt, rv = _render(draw(trees(depth + 1)), p + 1, paren)
    value = {"+": lambda: lv + rv, "-": lambda: lv - rv, "*": lambda: lv * rv,
             "/": lambda: lv / rv if rv != 0 else sympy.zoo}[op]()
    return (f"{lt}{sp}{op}{sp}{rt}", value, p)


def _from_python_ast(text: str):
    """Reference reading: Python's own parser (ast, which never runs the code) to sympy."""
    def conv(node):
        if isinstance(node, ast.Expression):
            return conv(node.body)
        if isinstance(node, ast.BinOp):
            left, right = conv(node.left), conv(node.right)
            if isinstance(node.op, ast.Add):
                return left + right
            if isinstance(node.op, ast.Sub):
                return left - right
            if isinstance(node.op, ast.Mult):
                return left * right
            if isinstance(node.op, ast.Div):
                return left / right
            if isinstance(node.op, ast.Pow):
                return left**right
        if isinstance(node, ast.UnaryOp):
            operand = conv(node.operand)
            if isinstance(node.op, ast.USub):
                return -operand
            if isinstance(node.op, ast.UAdd):
                return operand
        if isinstance(node, ast.Constant):
            return sympy.Rational(ast.get_source_segment(text, node).lower())
        if isinstance(node, ast.Name):
            return S(node.id)
        raise AssertionError(f"unexpected node {ast.dump(node)}")

    return conv(ast.parse(text, mode="eval"))


def _over_limits(expr) -> bool:
    return any(
        (p.is_Pow and p.exp.is_Number and abs(p.exp) > MAX_EXPONENT)
        or (p.is_Rational and max(abs(p.p), abs(p.q)).bit_length() > 4096)
        for p in sympy.preorder_traversal(expr)
    )


@given(trees())
def test_precedence_and_associativity_match_python(tree):
    text, value, _ = tree
    note(text)
    assume(not value.has(sympy.zoo, sympy.nan, sympy.oo))
    assume(not _over_limits(value))
    got = parse_formula(text)
    assert sympy.expand(got - value) == 0
    assert sympy.expand(got - _from_python_ast(text)) == 0


def test_division_by_zero_and_limits_in_generated_trees_are_errors():
    with pytest.raises(FormulaError, match="division by zero"):
        parse_formula("c1 / (c1 - c1)")
    with pytest.raises(FormulaError, match="expands to degree 243, over the degree limit 100"):
        parse_formula("((((c1**3)**3)**3)**3)**3 * 2")
