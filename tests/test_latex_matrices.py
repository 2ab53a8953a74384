r"""Matrices read from LaTeX: the paper's notation, the file's structure, the same safe limits."""

from __future__ import annotations

import builtins
from unittest import mock

import pytest
import sympy
from hypothesis import given
from hypothesis import strategies as st

from ridecomfort.derive.assembly import assemble
from ridecomfort.derive.crosscheck import check_against
from ridecomfort.derive.parameters import parameters
from ridecomfort.examples import example_names, load_example
from ridecomfort.exceptions import FormulaError, InputError
from ridecomfort.io.formats import latex_name, system_latex
from ridecomfort.io.formula import Node
from ridecomfort.io.latex import latex_formula, latex_matrices, parse_latex_entry, symbol_name
from ridecomfort.io.matrixfile import align, loads_matrices, read_matrices
from ridecomfort.model.vehicle import Vehicle

S = sympy.Symbol
c1, c2, a1, a2, b1, b2, cc1, cc2 = sympy.symbols("c1 c2 a1 a2 b1 b2 cc1 cc2")
eX1, eY1, eY2, cg1, mu1 = sympy.symbols("eX1 eY1 eY2 cg1 mu1")


def _symbols(example: str) -> set[str]:
    return {s.name for s in parameters(load_example(example), symbolic=True).values}


# -- names: the inverse of latex_name ------------------------------------------------------


@pytest.mark.parametrize(("base", "sub", "name"), [
    ("c", "1", "c1"), ("c", "g1", "cg1"), ("e", "Y1", "eY1"), ("m", "u1", "mu1"),
    ("I", "xa1", "Ixa1"), ("I", "x", "Ix"), ("cc", "1,2", "cc1_2"), ("cc", "1, 2", "cc1_2"),
    ("dx", "1 2", "dx1_2"), ("dx1", "2", "dx1_2"), ("M", "", "M"), ("bc", "10,12", "bc10_12"),
])
def test_symbol_name(base, sub, name):
    assert symbol_name(base, sub) == name


@pytest.mark.parametrize("example", example_names())
def test_latex_name_then_the_reader_is_the_identity_on_every_symbol(example):
    names = _symbols(example)
    assert names
    for name in names:
        for allowed in (None, names):
            tex = latex_name(S(name))
            assert latex_formula(tex, allowed_names=allowed) == S(name), tex
            assert latex_formula(f"2{tex}^{{2}}", allowed_names=allowed) == 2 * S(name) ** 2
        # sympy's own LaTeX of the symbol reads back too (cc_{1}, dx_{1 2}, \mu_{1})
        assert latex_formula(sympy.latex(S(name)), allowed_names=names) == S(name)


# -- the grammar of an entry --------------------------------------------------------------------

ACCEPTED = [
    (r"2(c_1 + c_2)", 2 * c1 + 2 * c2),
    (r"2(c_1a_1 - c_2a_2)", 2 * a1 * c1 - 2 * a2 * c2),                 # eq. (5)
    (r"2(c_1b_1^2 + c_2b_2^2)", 2 * c1 * b1**2 + 2 * c2 * b2**2),
    (r"cc_1e_{Y1}", cc1 * eY1),                                        # eq. (6)
    (r"- (cc_1e_{Y1} + cc_2e_{Y2})", -cc1 * eY1 - cc2 * eY2),
    (r"2c_1a_1", 2 * c1 * a1),
    (r"c_1 a_1", c1 * a1),
    (r"c_{1} \cdot a_{1}", c1 * a1),
    (r"c_1 \times a_1", c1 * a1),
    (r"c_1 * a_1", c1 * a1),
    (r"e_{Y1}^2", eY1**2),
    (r"e_{Y1}^{2}", eY1**2),
    (r"e_{Y1}^{-1}", 1 / eY1),
    (r"\frac{c_1}{2}", c1 / 2),
    (r"\dfrac{c_1 c_{g1}}{c_1 + c_{g1}}", c1 * cg1 / (c1 + cg1)),
    (r"\frac12 c_1", c1 / 2),                       # \frac's arguments: one character each
    (r"\frac1{c_1}", 1 / c1),
    (r"\left( c_1 + c_2 \right)^{2}", (c1 + c2) ** 2),
    (r"\bigl[ c_1 + c_2 \bigr] a_1", (c1 + c2) * a1),
    (r"\left\{ c_1 \right\}", c1),
    (r"{c_1}", c1),
    (r"2\,c_1 \; a_1 \quad", 2 * c1 * a1),
    (r"a_1/c_1c_2", a1 / (c1 * c2)),                # juxtaposition binds tighter than /
    (r"a_1 \div c_1", a1 / c1),
    (r"m_{u1}", mu1),
    (r"\mathrm{cc}_1", cc1),
    (r"\sqrt{c_1}", sympy.sqrt(c1)),
    (r"0.5 c_1", c1 / 2),
    (r"1.5 \times 10^{5}", sympy.Integer(150000)),
    (r"2.5 \cdot 10^{-3}", sympy.Rational(1, 400)),
    (r"1.5e5", sympy.Integer(150000)),
    (r"-\frac{1}{2}", sympy.Rational(-1, 2)),
    (r"a_1^2b_1", a1**2 * b1),
    (r"a^23", None),                                 # LaTeX: a^{2}3 -> refused below
    ("c_1 \u2212 c_2 \u00b7 a_1", c1 - c2 * a1),     # pasted from a PDF
    (r"0", sympy.Integer(0)),
]


@pytest.mark.parametrize(("text", "expected"), [a for a in ACCEPTED if a[1] is not None])
def test_accepted_entries(text, expected):
    got = latex_formula(text)
    assert sympy.expand(got - expected) == 0, got


def test_numbers_are_exact():
    got = latex_formula(r"0.1 + 0.2")
    assert got == sympy.Rational(3, 10) and got.is_Rational


def test_runs_of_letters_are_split_into_the_names_in_use():
    names = {"M", "c1", "cc1", "eY1", "a1"}
    assert latex_formula(r"Mc_1", allowed_names=names) == S("M") * c1
    assert latex_formula(r"cc_1", allowed_names=names) == cc1        # the name, not c c_1
    assert latex_formula(r"cc1eY1", allowed_names=names) == cc1 * eY1  # plain, as in text
    assert latex_formula(r"Ma_1", allowed_names=names) == S("M") * a1


def test_dots_only_is_an_entry_not_printed():
    for text in (r"\dots", r"\ldots", r"\cdots \cdots", r"\vdots", r"\ddots", "...", "\u2026"):
        assert parse_latex_entry(text) is None


REFUSED = [
    (r"c_1 \dots", r"column 5: dots inside a formula: an entry is either written out or only "
     r"dots"),
    (r"2(c_1 + c_2) + cc_1 + \dots", r"dots inside a formula"),
    (r"c_12", r"column 4: a number \('2'\) right after a factor is not read: .*c_12 is c_1 "
     r"times 2 in LaTeX \(write c_\{12\}\)"),
    (r"12\,000", r"a number \('000'\) right after a factor"),
    (r"a^23", r"a number \('3'\) right after a factor"),
    (r"c_1^T", r"the exponent must be a number"),
    (r"c_1^{c_2}", r"the exponent must be a number"),
    (r"|c_1|", r"column 1: unexpected '\|': absolute values are not allowed"),
    (r"c_1 = 2", r"unexpected '=': an entry is an expression"),
    (r"c_1'", r"a prime"),
    (r"\alpha!", r"unexpected '!'"),
    (r"\foo", r"column 1: unknown command \\foo"),
    (r"\frac{1}", r"expected '\{' after \\frac"),
    (r"\sqrt[3]{c_1}", r"only square roots"),
    (r"(c_1", r"at the end: expected '\)' to close the '\(' at column 1"),
    (r"(c_1]", r"expected '\)', got '\]'"),
    (r"c_1)", r"unmatched '\)'"),
    (r"c_1 +", r"at the end: expected a number, a name or '\(', got the end of the entry"),
    (r"c_{1+2}", r"subscript: expected letters and digits, got '\+'"),
    (r"c_", r"a '_' without a subscript"),
    (r"c_{1", r"a '\{' of the subscript is not closed"),
    (r"c_1 \\ c_2", r"'\\\\' ends a row"),
    (r"1,5", r"commas are not allowed"),
    (r"", r"empty entry: write 0, or \\dots"),
    (r"c_1 / (c_2 - c_2)", r"division by zero"),
    (r"\frac{1}{0}", r"division by zero"),
]


@pytest.mark.parametrize(("text", "message"), REFUSED)
def test_refused_entries(text, message):
    with pytest.raises(FormulaError, match=message) as info:
        latex_formula(text)
    assert "\n" not in str(info.value)


def test_unknown_names_name_the_closest():
    with pytest.raises(FormulaError, match=r"unknown name 'cgl' \(did you mean 'cg1'\?\): "
                       r"expected one of"):
        latex_formula(r"c_{gl}", allowed_names=_symbols("car"))


# -- the same limits as formulas ------------------------------------------------------------------

_SUM15 = " + ".join(f"x_{{{i}}}" for i in range(15))

LIMITS = [
    (r"\left(\left(\left(2a_1\right)^{100}\right)^{100}\right)^{100}",
     r"expands to degree 10000, over the degree limit 100"),
    (rf"\left({_SUM15}\right)^{{100}}", r"expands to more than 1000 terms, over the term limit"),
    (r"\frac{1}{(a + b + c)^{100}}", r"more than 1000 terms"),
    ("{" * 100 + "c_1" + "}" * 100, r"nesting deeper than 64 levels"),
    ("-" * 100 + "c_1", r"nesting deeper than 64 levels"),
    ("c_1^{" * 70 + "2" + "}" * 70, r"nesting deeper than 64 levels"),
    ("+".join(["1"] * 1001), r"over the size limit"),
    ("c_1 + " * 1000 + "c_1", r"is 6003 characters long, at most 4000 allowed"),
    (r"c_1^{101}", r"exponent 101 is larger than 100"),
]


@pytest.mark.parametrize(("text", "message"), LIMITS)
def test_the_limits_of_formulas_hold_for_latex(text, message):
    with pytest.raises(FormulaError, match=message):
        latex_formula(text)


def _forbid(*args, **kwargs):
    raise AssertionError(f"executed: {args!r}")


_TEXTS = list(r"0123456789.+-*/^_{}()[]&\ ,") + [
    r"\frac", r"\cdot", r"\left(", r"\right)", r"\dots", "c", "a", "e", "Y", r"\mu", r"\sqrt",
    "__import__", "'", "%"]


@given(st.lists(st.sampled_from(_TEXTS), max_size=25).map("".join))
def test_random_latex_gives_a_tree_or_a_formula_error_and_runs_nothing(text):
    with mock.patch.object(builtins, "eval", _forbid), \
            mock.patch.object(builtins, "exec", _forbid), \
            mock.patch("sympy.parsing.sympy_parser.parse_expr", _forbid):
        try:
            out = latex_formula(text)
        except FormulaError:
            return
    assert isinstance(out, sympy.Basic)


def test_a_tree_is_the_formula_modules_tree():
    tree = parse_latex_entry(r"2c_1")
    assert isinstance(tree, Node) and tree.kind == "mul"
    assert [a.kind for a in tree.args] == ["num", "name"]


# -- the file: environments, names, rows ----------------------------------------------------------


def test_matrices_named_by_equals_by_a_comment_and_the_dof_comment():
    text = r"""
    % q = [body.z, body.pitch]
    % h = [h1, h2]
    \[ M = \begin{bmatrix} M & 0 \\ 0 & I_y \end{bmatrix} \]
    % ridecomfort: C
    \begin{pmatrix}
      2(c_1 + c_2) & 2(c_1a_1 - c_2a_2) \\[2pt] \hline
      2(c_1a_1 - c_2a_2) & \dots \\
    \end{pmatrix}
    $$\mathbf{K}_{h} = \left[\begin{array}{cc} c_1 & c_2 \\ c_1 a_1 & -c_2 a_2 \end{array}\right]$$
    """
    mf = loads_matrices(text, format="latex")
    assert mf.given == ("M", "C", "Kh") and mf.format == "latex"
    assert mf.dof == ("body.z", "body.pitch") and mf.inputs == ("h1", "h2")
    assert mf.C[0, 1] == 2 * c1 * a1 - 2 * c2 * a2 and mf.missing["C"] == {(1, 1)}
    assert mf.Kh[1, 1] == -c2 * a2 and mf.M[1, 1] == S("Iy")


@pytest.mark.parametrize("label", ["C =", "[C] =", r"\mathbf{C} =", r"\boldsymbol{C}=",
                                   r"C = \left[", "B_h =", "B_{h} =", r"\mathbf{B}_h ="])
def test_labels(label):
    name = "Bh" if "B" in label else "C"
    got = latex_matrices(label + r"\begin{bmatrix} 1 \end{bmatrix}")
    assert list(got) == [name]


@pytest.mark.parametrize(("text", "stem", "message"), [
    (r"\begin{bmatrix} 1 \end{bmatrix}", "eq5", r"line 1: which matrix is this\? Write 'C = ' "
     r"before \\begin, a comment '% ridecomfort: C' above it, or name the file C.tex"),
    (r"C = \begin{bmatrix} 1 \end{bmatrix} \begin{bmatrix} 2 \end{bmatrix}", "",
     r"a matrix without a name among several"),
    (r"[c_{11}] = \begin{bmatrix} cc_1 \end{bmatrix}", "", r"\[c_\{11\}\] is a block of a "
     r"matrix; give the whole matrix"),
    (r"K = \begin{bmatrix} 1 \end{bmatrix}", "", r"the matrix 'K': expected M, B, C, K_h or B_h "
     r"\(here C is the stiffness matrix and B the damping matrix\)"),
    (r"L = \begin{bmatrix} 1 \end{bmatrix}", "", r"the matrix 'L': expected M, B, C"),
    (r"C = \begin{vmatrix} 1 \end{vmatrix}", "", r"a vmatrix is a determinant, not a matrix"),
    (r"C = \begin{bmatrix} 1 ", "", r"line 1: \\begin\{bmatrix\} is not closed"),
    (r"C = \begin{bmatrix} 1 \end{pmatrix}", "", r"\\end\{pmatrix\} closes a \\begin\{bmatrix\}"),
    (r"C = \begin{bmatrix} \begin{matrix} 1 \end{matrix} \end{bmatrix}", "",
     r"inside a bmatrix: an entry is a formula, not an environment"),
    (r"C = \begin{bmatrix} 1 \end{bmatrix} C = \begin{bmatrix} 1 \end{bmatrix}", "",
     r"C is given twice"),
    ("% ridecomfort: K\n\\begin{bmatrix} 1 \\end{bmatrix}", "", r"'% ridecomfort: K': "
     r"expected M, B, C, Kh or Bh"),
    ("% ridecomfort: M\nC = \\begin{bmatrix} 1 \\end{bmatrix}", "", r"named C by '=' and M by "
     r"its comment"),
    ("no matrix here", "", r"no matrix: expected a bmatrix, pmatrix, matrix or array"),
    ("% q = [a]\n% q = [b]\nC = \\begin{bmatrix} 1 \\end{bmatrix}", "", r"line 2: a second"),
])
def test_bad_files(text, stem, message):
    with pytest.raises(InputError, match=message):
        latex_matrices(text, source="x.tex", stem=stem)


def test_a_single_unnamed_matrix_takes_the_file_name(tmp_path):
    (tmp_path / "kh.tex").write_text(r"$\begin{bmatrix} c_{g1} & 0 \end{bmatrix}$")
    mf = read_matrices(tmp_path / "kh.tex")
    assert mf.given == ("Kh",) and mf.Kh[0, 0] == cg1


def test_cell_errors_name_the_entry_and_the_line(tmp_path):
    (tmp_path / "C.tex").write_text("\\begin{bmatrix}\n c_1 & 0 \\\\\n 0 & c_2 ^^ 2\n"
                                    "\\end{bmatrix}\n")
    with pytest.raises(InputError, match=r"^C\[2\]\[2\]: \(line 3\) latex 'c_2 \^\^ 2', "
                       r"column 6: expected a superscript"):
        read_matrices(tmp_path / "C.tex")


def test_comments_and_escaped_percent():
    got = latex_matrices(r"C = \begin{bmatrix} c_1 % & 5 \\ " + "\n" + r"\end{bmatrix} \% 5")
    assert [[cell.text.strip() for cell in row] for row in got["C"]] == [["c_1"]]


def test_a_file_of_latex_is_recognised_by_its_content(tmp_path):
    (tmp_path / "eq.txt").write_text(r"C = \begin{bmatrix} c_1 \end{bmatrix}")
    assert read_matrices(tmp_path / "eq.txt").format == "latex"


def test_wrong_sizes_are_refused_before_any_cell_is_parsed(monkeypatch):
    import ridecomfort.io.latex as latex

    monkeypatch.setattr(latex, "parse_latex_entry", lambda *a, **k: pytest.fail("parsed"))
    with pytest.raises(InputError, match=r"C: has 2 rows, the vehicle has 3 DOF"):
        loads_matrices(r"C = \begin{bmatrix} 1 & 2 \\ 3 & 4 \end{bmatrix}", format="latex",
                       dof=["body.z", "body.roll", "body.pitch"])


# -- round trips and the paper ---------------------------------------------------------------------


@pytest.mark.parametrize("name", example_names())
def test_matrices_format_latex_reads_back_exactly(name):
    vehicle = load_example(name)
    system = assemble(vehicle, symbolic=True)
    mf = align(loads_matrices(system_latex(system), format="latex",
                              allowed_names=_symbols(name)), vehicle.dof, vehicle.inputs)
    assert mf.dof == system.dof and mf.inputs == system.inputs and mf.sizes == (
        system.n, system.p, system.m)
    for k in ("M", "B", "C", "Kh", "Bh"):
        assert (mf.matrix(k) - system.matrix(k)).expand() == sympy.zeros(*system.matrix(k).shape)
    assert check_against(vehicle, mf).agree


@pytest.mark.parametrize("name", ["car", "truck-8-wheel"])
def test_numeric_latex_reads_back_within_the_tolerance(name):
    vehicle = load_example(name)
    report = check_against(vehicle, loads_matrices(system_latex(assemble(vehicle)),
                                                   format="latex"))
    assert report.agree and not report.symbolic
    assert report.max_deviation < 1e-11  # 12 significant digits


#: The paper's eq. (5) as its source prints it (the seed text of the paper).
EQ5 = (r"$$\begin{bmatrix} 2(c_1 + c_2) & 0 & 2(c_1a_1 - c_2a_2) \\ 0 & 2(c_1b_1^2 + "
       r"c_2b_2^2) & 0 \\ 2(c_1a_1 - c_2a_2) & 0 & 2(c_1a_1^2 + c_2a_2^2) \end{bmatrix} "
       r"\quad (5)$$")


def _paper_4_wheel_without_seats() -> Vehicle:
    d = load_example("paper-4-wheel").to_dict()
    del d["added_mass"]
    return Vehicle.from_dict(d)


def test_the_papers_eq5_checks_directly(tmp_path, cli):
    vehicle = _paper_4_wheel_without_seats()
    (tmp_path / "C.tex").write_text(EQ5 + "\n")
    report = check_against(vehicle, read_matrices(tmp_path / "C.tex"))
    assert report.agree and report.symbolic and report.compared == {"C": 9}
    (tmp_path / "car.toml").write_text(vehicle.to_toml())
    (tmp_path / "eq5.tex").write_text("% ridecomfort: C\n" + EQ5)
    status, out, err = cli("check", str(tmp_path / "car.toml"), "--against",
                           str(tmp_path / "eq5.tex"))
    assert (status, err) == (0, "") and "C      9 entries compared: agree" in out


def test_the_papers_eq6_blocks_as_one_matrix_find_the_misprint():
    """Eq. (6): [c11], [c12], [c21] as printed; [c22] printed in part (the rest dots)."""
    text = r"""
    % q = [a1.z, a2.z, body.z, body.roll, body.pitch]
    C = \begin{bmatrix}
    cc_1 & 0 & -cc_1 & cc_1e_{Y1} & -cc_1e_{X1} \\
    0 & cc_2 & -cc_2 & cc_2e_{Y2} & -cc_2e_{X2} \\
    -cc_1 & -cc_2 & 2(c_1 + c_2) + cc_1 + cc_2 & \dots & \dots \\
    cc_1e_{Y1} & cc_2e_{Y2} & - (cc_1e_{Y1} + cc_2e_{Y2}) &
        2(c_1b_1^2 + c_2b_2^2) + cc_1e_{Y1} + cc_2e_{Y2} & \dots \\
    -cc_1e_{X1} & -cc_2e_{X2} & 2(c_1a_1 - c_2a_2) + cc_1e_{X1} + cc_2e_{X2} & \dots & \dots
    \end{bmatrix}
    """
    vehicle = load_example("paper-4-wheel")
    report = check_against(vehicle, loads_matrices(text, format="latex",
                                                   allowed_names=_symbols("paper-4-wheel")))
    assert report.compared == {"C": 20} and report.skipped == {"C": 5}
    assert [(m.row, m.col) for m in report.mismatches] == [("body.roll", "body.roll")]
    m = report.mismatches[0]
    assert sympy.expand(m.derived - m.formal) == sympy.expand(
        cc1 * eY1**2 + cc2 * eY2**2 - cc1 * eY1 - cc2 * eY2)
