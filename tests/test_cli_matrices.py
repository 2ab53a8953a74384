"""``ridecomfort matrices`` and ``ridecomfort example``: formats and exit codes."""

from __future__ import annotations

import json
import subprocess
import sys

import numpy as np
import pytest
from numpy.testing import assert_allclose

from ridecomfort.cli import main
from ridecomfort.derive.assembly import assemble
from ridecomfort.examples import example_names, example_text, load_example


def run(capsys, *argv):
    code = main(list(argv))
    out, err = capsys.readouterr()
    return code, out, err


def test_default_is_the_truck_with_block_rules(capsys):
    code, out, err = run(capsys, "matrices")
    assert code == 0 and err == ""
    assert out.startswith("8-wheel truck\n")
    assert "n = 5 added-mass DOF, p = 3 body DOF, m = 8 wheel DOF (16 x 16)" in out
    header = next(line for line in out.splitlines() if line.strip().startswith("a1.z"))
    assert header.count("|") == 2  # the boundaries n | p | m
    assert "w4R.z" in header and "body.pitch" in header


def test_json_numbers_match_the_assembly(capsys):
    code, out, _ = run(capsys, "matrices", "--example", "car", "--format", "json")
    assert code == 0
    data = json.loads(out)
    s = assemble(load_example("car"))
    assert data["dof"] == list(s.dof) and data["inputs"] == list(s.inputs)
    assert data["sizes"] == {"n": 1, "p": 3, "m": 4}
    for name in ("M", "B", "C", "Kh", "Bh"):
        assert_allclose(np.array(data[name]), s.matrix(name), rtol=1e-15)


def test_json_symbolic_strings_in_sympy_form(capsys):
    code, out, _ = run(capsys, "matrices", "--example", "paper-4-wheel", "--symbolic",
                       "--format", "json")
    assert code == 0
    data = json.loads(out)
    c = data["C"]
    # rows 2..4 are the body; [c22] pitch-bounce member of eq. (5) plus the seats
    assert c[2][4] == "2*a1*c1 - 2*a2*c2 + cc1*eX1 + cc2*eX2"
    assert c[0][0] == "cc1" and c[0][1] == "0"
    assert data["Kh"][2] == ["c1", "c1", "c2", "c2"]


def test_latex_has_bmatrix(capsys):
    code, out, _ = run(capsys, "matrices", "--example", "paper-4-wheel", "--symbolic",
                       "--format", "latex")
    assert code == 0
    assert out.count("\\begin{bmatrix}") == 5
    assert "2 a_{1} c_{1} - 2 a_{2} c_{2}" in out


def test_file_argument(tmp_path, capsys):
    f = tmp_path / "bus.toml"
    f.write_text(example_text("bus"))
    code, out, _ = run(capsys, "matrices", str(f), "--format", "json")
    assert code == 0 and json.loads(out)["sizes"] == {"n": 2, "p": 3, "m": 6}


@pytest.mark.parametrize(("argv", "needle"), [
    (["matrices", "--example", "nope"], "unknown example 'nope'"),
    (["matrices", "missing.toml"], "missing.toml: cannot read"),
    (["matrices", "--format", "xml"], "invalid choice: 'xml'"),
    (["matrices", "--method", "guess"], "invalid choice: 'guess'"),
    (["matrices", "x.toml", "--example", "car"], "either FILE or --example"),
    (["nonsense"], "invalid choice"),
])
def test_usage_errors_exit_2_with_one_line(capsys, argv, needle):
    try:
        code = main(argv)
    except SystemExit as exc:  # argparse's own usage errors
        code = exc.code
    err = capsys.readouterr().err
    assert code == 2
    assert needle in err and "Traceback" not in err
    assert len([line for line in err.splitlines() if "error" in line]) == 1


def test_bad_vehicle_file_exit_2_no_traceback(tmp_path):
    f = tmp_path / "bad.toml"
    f.write_text(example_text("car").replace("tire = 200000.0", "tire = -3.0", 1))
    proc = subprocess.run([sys.executable, "-m", "ridecomfort", "matrices", str(f)],
                          capture_output=True, text=True)
    assert proc.returncode == 2
    assert proc.stderr.strip() == "ridecomfort: error: axle[1].tire: must be > 0, got -3.0"
    assert proc.stdout == ""


def test_several_problems_on_one_line(tmp_path, capsys):
    f = tmp_path / "bad.toml"
    f.write_text(example_text("car").replace("tire = 200000.0", "tire = -3.0")
                 .replace("mass = 1250.0", "mass = 0.0"))
    code, _, err = run(capsys, "matrices", str(f))
    assert code == 2
    assert len(err.strip().splitlines()) == 1
    assert "body.mass: must be > 0, got 0.0" in err and "axle[2].tire" in err


def test_example_list_and_print(capsys):
    code, out, _ = run(capsys, "example", "--list")
    assert code == 0
    vehicles = out.split("\n\n")[0].splitlines()[1:]  # then the paper's transcriptions
    assert [line.split()[0] for line in vehicles] == list(example_names())
    code, out, _ = run(capsys, "example", "half-car")
    assert code == 0 and out == example_text("half-car")


def test_help_has_examples(capsys):
    with pytest.raises(SystemExit) as info:
        main(["matrices", "--help"])
    assert info.value.code == 0
    assert "examples:" in capsys.readouterr().out


@pytest.mark.parametrize("symbolic", [[], ["--symbolic"]])
def test_lagrange_method_prints_the_same_matrices(capsys, symbolic):
    code, formal, _ = run(capsys, "matrices", "--example", "bus", "--format", "json", *symbolic)
    assert code == 0
    code, derived, _ = run(capsys, "matrices", "--example", "bus", "--format", "json",
                           "--method", "lagrange", *symbolic)
    assert code == 0
    a, b = json.loads(formal), json.loads(derived)
    assert (a["method"], b["method"]) == ("formal", "lagrange")
    if symbolic:   # the formal side's symbols, defined in the description's
        from ridecomfort.derive.parameters import parameters
        from ridecomfort.examples import load_example

        defs = parameters(load_example("bus"), symbolic=True).definitions
    for name in ("M", "B", "C", "Kh", "Bh"):
        if symbolic:
            import sympy

            # sympy's own str() output
            diff = sympy.Matrix(a[name]).xreplace(defs) - sympy.Matrix(b[name])
            assert diff.applyfunc(lambda e: sympy.cancel(sympy.expand(e))) == \
                sympy.zeros(*diff.shape)
        else:
            x, y = np.array(a[name]), np.array(b[name])
            assert_allclose(x, y, rtol=1e-12, atol=1e-12 * np.abs(x).max())


def test_equations_text_and_latex(capsys):
    code, out, _ = run(capsys, "equations", "--example", "half-car")
    assert code == 0
    rows = [line for line in out.splitlines() if line.startswith("[")]
    v = load_example("half-car")
    assert [r.split("]")[0][1:] for r in rows] == list(v.dof)
    wheel = rows[v.dof.index("w1.z")]
    # the energy side in the description's symbols: the spring cr1 at its axis, x1 signed,
    # and the weight of the wheel on the right
    assert wheel.startswith("[w1.z]  mu1*w1.z''")
    assert wheel.endswith("= -g*mu1 + cg1*h1 + kg1*h1'")
    assert "(cg1 + cr1)*w1.z" in wheel and "cr1*x1*body.pitch" in wheel
    code, out, _ = run(capsys, "equations", "--example", "half-car", "--format", "latex")
    assert code == 0
    assert out.count("&=") == len(v.dof) and "\\begin{align}" in out
    assert "m_{1} \\ddot{z}_{a1}" in out
    code, out, _ = run(capsys, "equations", "--example", "half-car", "--numeric")
    assert code == 0 and "95*a1.z''" in out


# -- outputs that travel: every format back through check --against ---------------------------

_FILES = {"json": "m.json", "latex": "m.tex", "npz": "m.npz", "mat": "m.mat", "csv": "m-csv"}


_FORMATS = [(fmt, []) for fmt in _FILES] + [(fmt, ["--symbolic"]) for fmt in ("json", "latex",
                                                                              "csv")]


@pytest.mark.parametrize("name", example_names())
@pytest.mark.parametrize(("fmt", "symbolic"), _FORMATS,
                         ids=[f"{f}-{'symbolic' if s else 'numeric'}" for f, s in _FORMATS])
def test_every_output_checks_back_against_the_derivation(cli, tmp_path, name, fmt, symbolic):
    """npz and mat hold numbers; the other formats also formulas."""
    path = str(tmp_path / _FILES[fmt])
    status, out, err = cli("matrices", "--example", name, *symbolic, "--format", fmt, "-o", path)
    assert (status, err) == (0, "")
    assert out.endswith(f"written to {path}\n") or f"written to {path} (M.csv" in out
    status, out, err = cli("check", "--example", name, "--against", path)
    assert (status, err) == (0, ""), out
    assert out.rstrip().endswith("AGREE")
    assert ("exact, symbolic" in out) == bool(symbolic)
    assert out.count("entries compared: agree") == 5


def test_the_json_on_stdout_checks_back_as_it_is(cli, tmp_path):
    status, out, _ = cli("matrices", "--example", "bus", "--method", "lagrange", "--format",
                         "json")
    assert status == 0 and {"method", "symbolic", "sizes"} <= json.loads(out).keys()
    (tmp_path / "bus.json").write_text(out)
    status, out, err = cli("check", "--example", "bus", "--against", str(tmp_path / "bus.json"))
    assert (status, err) == (0, "") and out.rstrip().endswith("AGREE")


def test_a_check_report_is_not_a_matrices_file(cli, tmp_path):
    status, out, _ = cli("check", "--example", "car", "--format", "json")
    (tmp_path / "report.json").write_text(out)
    status, _, err = cli("check", "--example", "car", "--against", str(tmp_path / "report.json"))
    assert status == 2
    assert "is a report of 'ridecomfort check --format json', which lists disagreements, not " \
        "matrices" in err


def test_another_vehicle_s_matrices_are_refused_by_size(cli, tmp_path):
    path = str(tmp_path / "truck.npz")
    assert cli("matrices", "-o", path)[0] == 0
    status, _, err = cli("check", "--example", "car", "--against", path)
    assert status == 2 and "ridecomfort: error: dof: not in the vehicle: a2.z, a2.roll" in err


def test_a_typo_in_a_formula_is_bad_input_naming_the_vehicle_s_symbols(cli, tmp_path):
    path = tmp_path / "C.json"
    rows = [["0"] * 5 for _ in range(5)]
    rows[0][0] = "ccl"
    path.write_text(json.dumps({"C": rows}))
    status, out, err = cli("check", "--example", "paper-4-wheel", "--against", str(path))
    assert (status, out) == (2, "")
    assert "C[1][1]: formula 'ccl', column 1: unknown name 'ccl' (did you mean 'cc1'?): " \
        "expected one of Ix, Iy, M, a1, a2, b1, b2, bc1, bc2, c1, c2, cc1, cc2" in err


def test_output_format_from_the_ending_of_o(cli, tmp_path):
    for ending, check in ((".npz", lambda p: np.load(p)["C"].shape == (8, 8)),
                          (".mat", lambda p: __import__("scipy.io").io.whosmat(p)),
                          (".json", lambda p: json.loads(open(p).read())["sizes"]),
                          (".tex", lambda p: "\\begin{bmatrix}" in open(p).read())):
        path = str(tmp_path / f"car{ending}")
        assert cli("matrices", "--example", "car", "-o", path)[0] == 0
        assert check(path)
    path = tmp_path / "car.txt"
    assert cli("matrices", "--example", "car", "-o", str(path))[0] == 0
    assert path.read_text().startswith("two-axle car\nformal assembly")


@pytest.mark.parametrize(("argv", "needle"), [
    (["--format", "npz"], "--format npz: writes a file; give -o PATH"),
    (["--format", "csv"], "--format csv: writes a directory; give -o PATH"),
    (["--symbolic", "-o", "x.npz"], "--format npz: holds numbers, not formulas; drop --symbolic"),
    (["--symbolic", "--format", "mat", "-o", "x"], "--format mat: holds numbers"),
    (["--format", "json", "-o", "x.npz"], "-o x.npz: the ending .npz names --format npz, not "
     "--format json"),
    (["--format", "csv", "-o", "x.csv"], "--format csv writes one file per matrix into a "
     "directory"),
    (["-o", "/nonexistent-dir/x.json"], "-o /nonexistent-dir/x.json: cannot write"),
    (["-o", "/nonexistent-dir/x.npz"], "cannot write the npz file"),
])
def test_output_usage_errors_exit_2_with_one_line(cli, argv, needle):
    status, out, err = cli("matrices", "--example", "half-car", *argv)
    assert status == 2 and out == ""
    assert needle in err and len(err.strip().splitlines()) == 1


def test_an_empty_against_path_is_an_error_not_the_plain_check(cli):
    status, out, err = cli("check", "--example", "car", "--against", "")
    assert (status, out) == (2, "") and "matrices file: an empty path" in err
