"""The cross-check: block pattern = Lagrange, and a checker that can fail."""

from __future__ import annotations

import json
from dataclasses import replace
from importlib import resources

import numpy as np
import pytest
import sympy as sp
from hypothesis import given, settings
from strategies import vehicles

from ridecomfort import Vehicle, examples, loads
from ridecomfort.cli import main
from ridecomfort.derive.assembly import assemble
from ridecomfort.derive.crosscheck import (
    check_against,
    compare,
    crosscheck,
    substitute_definitions,
)
from ridecomfort.derive.energy import derive_system
from ridecomfort.derive.family import random_vehicles
from ridecomfort.examples import example_names, load_example
from ridecomfort.io.matrixfile import loads_matrices, read_matrices

# -- agreement -------------------------------------------------------------------

@pytest.mark.parametrize("name", example_names())
@pytest.mark.parametrize("symbolic", [False, True])
def test_examples_agree(name, symbolic):
    report = crosscheck(load_example(name), symbolic=symbolic)
    assert report.agree, [str(m) for m in report.mismatches]
    assert sum(report.compared.values()) > 0


@settings(max_examples=40)
@given(vehicles(min_axles=2, max_axles=4, max_added=3))
def test_random_4_to_8_wheel_vehicles_agree(v):
    report = crosscheck(v)
    assert report.agree, [str(m) for m in report.mismatches]
    assert report.max_deviation < 1e-12


@settings(max_examples=10)
@given(vehicles(min_axles=5, max_axles=6, max_added=2))
def test_five_and_six_axles_agree(v):
    report = crosscheck(v)
    assert report.agree, [str(m) for m in report.mismatches]


@settings(max_examples=8)
@given(vehicles(min_axles=2, max_axles=4, max_added=2))
def test_random_vehicles_agree_symbolically(v):
    report = crosscheck(v, symbolic=True)
    assert report.agree, [str(m) for m in report.mismatches]


def test_seeded_family_agrees_and_is_reproducible():
    names = [v.to_toml() for v in random_vehicles(5, seed=3)]
    assert names == [v.to_toml() for v in random_vehicles(5, seed=3)]
    for v in random_vehicles(20, seed=11, axles=(2, 6)):
        assert crosscheck(v).agree


# -- the checker can fail and names what is wrong -----------------------------------

BLOCKS = [(r, c) for r in (1, 2, 3) for c in (1, 2, 3)]


def _entry_in_block(system, r: int, c: int) -> tuple[int, int]:
    rows, cols = system.block_slice(r), system.block_slice(c)
    # an off-diagonal entry where possible, so symmetry does not hide the plant
    i = rows.stop - 1
    j = cols.start
    return i, j


def _plant(system, matrix: str, i: int, j: int):
    mat = system.matrix(matrix)
    if system.symbolic:
        new = sp.Matrix(mat)
        new[i, j] = new[i, j] + sp.Rational(1, 1000) * sp.Symbol("M")
        new = sp.ImmutableMatrix(new)
    else:
        new = np.array(mat, dtype=float)
        scale = np.sqrt(abs(system.C[i, i] if matrix in ("C", "Kh") else
                            system.B[i, i] if matrix in ("B", "Bh") else system.M[i, i]))
        new[i, j] += 1e-6 * max(scale * scale, 1.0)
    return replace(system, **{matrix: new})


@pytest.mark.parametrize("side", ["formal", "derived"])
@pytest.mark.parametrize("matrix", ["M", "B", "C"])
@pytest.mark.parametrize(("r", "c"), BLOCKS)
def test_a_planted_wrong_entry_is_named(side, matrix, r, c):
    v = load_example("truck-8-wheel")
    formal, derived = assemble(v), derive_system(v)
    i, j = _entry_in_block(formal, r, c)
    if side == "formal":
        formal = _plant(formal, matrix, i, j)
    else:
        derived = _plant(derived, matrix, i, j)
    report = compare(formal, derived)
    assert not report.agree
    assert [(m.matrix, m.block, m.row, m.col) for m in report.mismatches] == [
        (matrix, f"{matrix.lower()}{r}{c}", v.dof[i], v.dof[j])]


@pytest.mark.parametrize("matrix", ["Kh", "Bh"])
@pytest.mark.parametrize("row_block", [2, 3])
def test_a_planted_wrong_road_entry_is_named(matrix, row_block):
    v = load_example("car")
    formal, derived = assemble(v), derive_system(v)
    i = formal.block_slice(row_block).start
    report = compare(_plant(formal, matrix, i, 1), derived)
    assert [(m.matrix, m.block, m.row, m.col) for m in report.mismatches] == [
        (matrix, f"{matrix.lower()}{row_block}", v.dof[i], v.inputs[1])]


@pytest.mark.parametrize("side", ["formal", "derived"])
@pytest.mark.parametrize("block", ["c12", "c22", "c32", "b33", "m11"])
def test_a_planted_symbolic_entry_is_named(side, block):
    v = load_example("car")
    formal, derived = assemble(v, symbolic=True), derive_system(v, symbolic=True)
    r, c = int(block[1]), int(block[2])
    i, j = _entry_in_block(formal, r, c)
    name = block[0].upper()
    if side == "formal":
        formal = _plant(formal, name, i, j)
    else:
        derived = _plant(derived, name, i, j)
    report = compare(formal, derived)
    assert [(m.matrix, m.block, m.row, m.col) for m in report.mismatches] == [
        (name, block, v.dof[i], v.dof[j])]
    assert str(report.mismatches[0].formal) != str(report.mismatches[0].derived)


def test_tolerance_is_scaled_per_entry():
    """A deviation of 1e-6 relative to an entry's own scale is caught, 1e-13 is not."""
    v = load_example("truck-8-wheel")
    formal, derived = assemble(v), derive_system(v)
    i, j = v.dof.index("body.pitch"), v.dof.index("a1.z")
    scale = np.sqrt(formal.C[i, i] * formal.C[j, j])
    for rel, caught in ((1e-6, True), (1e-13, False)):
        C = formal.C.copy()
        C[i, j] += rel * scale
        assert compare(replace(formal, C=C), derived).agree is not caught


def test_third_opinion_sympy_lagranges_method():
    """sympy's own LagrangesMethod on the same energies gives the same M, B, C."""
    from sympy.physics.mechanics import LagrangesMethod, dynamicsymbols

    from ridecomfort.derive.energy import energies

    for name in ("half-car", "paper-4-wheel"):
        v = load_example(name)
        E = energies(v, symbolic=True)
        qs = dynamicsymbols(" ".join(f"q{k}" for k in range(len(E.q))))
        qs = qs if isinstance(qs, list) else [qs]
        t = dynamicsymbols._t
        sub = {**{a: b for a, b in zip(E.q, qs, strict=True)},
               **{a: b.diff(t) for a, b in zip(E.qdot, qs, strict=True)},
               **{h: 0 for h in (*E.h, *E.hdot)}}
        L = (E.T - E.Pi).xreplace(sub)
        R = E.R.xreplace(sub)
        lm = LagrangesMethod(L, qs, forcelist=None)
        # Rayleigh dissipation as generalized forces -dR/dq'
        qd = [q.diff(t) for q in qs]
        lm = LagrangesMethod(L, qs)
        lm.form_lagranges_equations()
        eqs = lm.eom + sp.Matrix([R.diff(v_) for v_ in qd])
        qdd = [q.diff(t, 2) for q in qs]
        Mm = eqs.jacobian(qdd)
        Bm = eqs.jacobian(qd)
        Cm = eqs.jacobian(qs)
        # the massless wheel nodes of a reduced model: eliminated here by hand, the
        # Schur complement of C (they carry no mass and no damping)
        n = len(v.dof)
        kept, nodes = slice(0, n), slice(n, len(qs))
        assert Mm[:, nodes] == sp.zeros(len(qs), len(qs) - n) and Bm[:, nodes].is_zero_matrix
        Cm = Cm[kept, kept] - Cm[kept, nodes] * Cm[nodes, nodes].inv() * Cm[nodes, kept]
        s = substitute_definitions(assemble(v, symbolic=True))
        for ours, theirs in ((s.M, Mm[kept, kept]), (s.B, Bm[kept, kept]), (s.C, Cm)):
            diff = (sp.Matrix(ours) - theirs).applyfunc(lambda e: sp.cancel(sp.together(e)))
            assert diff == sp.zeros(*ours.shape)


# -- research validation: --against ------------------------------------------------

def _data(name: str) -> str:
    return str(resources.files(examples).joinpath(name))


def _paper_4_wheel_without_seats() -> Vehicle:
    d = load_example("paper-4-wheel").to_dict()
    del d["added_mass"]
    return Vehicle.from_dict(d)


def test_paper_eq5_as_printed_agrees():
    report = check_against(_paper_4_wheel_without_seats(), read_matrices(
        _data("paper-eq5-printed-C.json")))
    assert report.agree and report.symbolic
    assert report.compared == {"C": 9}


def test_paper_4_wheel_as_printed_finds_the_misprint():
    report = check_against(load_example("paper-4-wheel"),
                           read_matrices(_data("paper-4-wheel-printed-C.json")))
    assert not report.agree
    assert [(m.matrix, m.block, m.row, m.col) for m in report.mismatches] == [
        ("C", "c22", "body.roll", "body.roll")]
    m = report.mismatches[0]
    eY1, eY2, cc1, cc2 = sp.symbols("eY1 eY2 cc1 cc2")
    assert sp.expand(m.derived - m.formal) == sp.expand(
        cc1 * eY1**2 + cc2 * eY2**2 - cc1 * eY1 - cc2 * eY2)
    assert report.skipped["C"] > 0


def test_numeric_file_in_another_row_order():
    v = load_example("half-car")
    s = assemble(v)
    order = list(reversed(v.dof))
    idx = [v.dof.index(d) for d in order]
    data = {"dof": order, "C": s.C[np.ix_(idx, idx)].tolist(), "M": s.M[np.ix_(idx, idx)].tolist()}
    assert check_against(v, loads_matrices(json.dumps(data), format="json")).agree
    data["C"][0][2] *= 1.001
    report = check_against(v, loads_matrices(json.dumps(data), format="json"))
    assert [(m.row, m.col) for m in report.mismatches] == [(order[0], order[2])]


# -- the command -------------------------------------------------------------------

def run(capsys, *argv):
    code = main(list(argv))
    out, err = capsys.readouterr()
    return code, out, err


def test_check_default_truck(capsys):
    code, out, _ = run(capsys, "check")
    assert code == 0
    assert out.startswith("8-wheel truck: formal block assembly against the energy derivation")
    assert out.rstrip().endswith("AGREE")
    assert out.count("entries compared: agree") == 6      # M, B, C, Kh, Bh and F


def test_check_json_and_exit_1_on_disagreement(capsys, tmp_path):
    code, out, _ = run(capsys, "check", "--example", "car", "--format", "json")
    data = json.loads(out)
    assert code == 0 and data["agree"] is True and data["mismatches"] == []
    assert data["compared"] == {"M": 64, "B": 64, "C": 64, "Kh": 32, "Bh": 32, "F": 8}
    code, out, _ = run(capsys, "check", "--example", "paper-4-wheel", "--against",
                       _data("paper-4-wheel-printed-C.json"), "--format", "json")
    assert code == 1
    data = json.loads(out)
    assert data["agree"] is False
    assert data["mismatches"][0].keys() == {"matrix", "block", "row", "col", "formal", "derived"}
    assert data["mismatches"][0]["block"] == "c22"


def test_check_against_bad_file_exit_2(capsys, tmp_path):
    f = tmp_path / "m.json"
    rows = [[0] * 8 for _ in range(8)]  # the car's 8 DOF: a wrong size is refused first
    rows[0][0] = "__import__('os')"
    f.write_text(json.dumps({"C": rows}))
    code, _, err = run(capsys, "check", "--example", "car", "--against", str(f))
    assert code == 2 and "C[1][1]" in err and "Traceback" not in err


def test_family_command(capsys):
    code, out, _ = run(capsys, "check", "--family", "6", "--seed", "2")
    assert code == 0
    assert "AGREE: all 6 vehicles" in out


def test_family_names_the_smallest_failing_vehicle(capsys, monkeypatch):
    import ridecomfort.derive.assembly as asm

    real = asm.assemble

    def broken(vehicle, *, symbolic=False):
        s = real(vehicle, symbolic=symbolic)
        if len(vehicle.axles) < 4:
            return s
        C = s.C.copy()
        C[-1, -1] *= 1.01
        return replace(s, C=C)

    monkeypatch.setattr(asm, "assemble", broken)
    code, out, _ = run(capsys, "check", "--family", "12", "--seed", "5")
    assert code == 1
    assert "DISAGREE" in out
    toml = out.split("one (vehicle", 1)[1].split("\n", 2)[2].split("\n# ", 1)[0]
    smallest = loads(toml)
    assert len(smallest.axles) == 4
    fails = [v for v in random_vehicles(12, seed=5) if len(v.axles) >= 4]
    assert len(smallest.dof) == min(len(v.dof) for v in fails)
