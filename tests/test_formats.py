"""Structural zeros in the displays of matrices (text, LaTeX, HTML); exports keep every number."""

import numpy as np
import sympy

from ridecomfort.derive.energy import derive_system
from ridecomfort.examples import load_example
from ridecomfort.io.formats import (
    ZERO_RTOL,
    html_matrix,
    matrix_latex,
    matrix_text,
    structural_zeros,
    system_json,
    system_text,
)


def test_round_off_below_the_row_and_column_scale_is_shown_as_zero():
    a = np.array([[1e5, -2.33e-14, 3.0], [-2.33e-14, 2e4, 1e-6], [3.0, 1e-6, 1e-9]])
    z = structural_zeros(a)
    assert z[0, 1] == z[1, 0] == 0.0
    # kept: small against the matrix, not against its own row and column
    assert z[2, 2] == 1e-9 and z[1, 2] == 1e-6 and z[0, 2] == 3.0
    assert a[0, 1] == -2.33e-14          # a copy: the matrix itself is unchanged
    # the rule's edge: exactly ZERO_RTOL of the scale is zero, twice that is not
    b = np.array([[1.0, ZERO_RTOL], [2 * ZERO_RTOL, 1.0]])
    assert structural_zeros(b).tolist() == [[1.0, 0.0], [2 * ZERO_RTOL, 1.0]]
    sym = sympy.Matrix([[sympy.Symbol("c1"), 0]])
    assert structural_zeros(sym) is sym


def test_the_displays_show_zero_and_the_json_keeps_the_number():
    a = np.array([[6600.0, -1.16573e-14], [-1.16573e-14, 1049.04]])
    names = ("a2.z", "a2.roll")
    assert "e-14" not in matrix_text(a, names, names)
    assert "10^{-14}" not in matrix_latex(a) and "e-14" not in html_matrix(a, names, names)
    truck = derive_system(load_example("truck-8-wheel"))   # the energy side leaves round-off
    C = np.asarray(truck.matrix("C"), dtype=float)
    assert ((C != 0) & (structural_zeros(C) == 0)).any()
    assert "e-1" not in system_text(truck)
    assert np.asarray(system_json(truck)["C"]).tolist() == C.tolist()
