"""Assertions for another tool's test suite: its M, B, C against this project's derivation.

A MATLAB model, a multibody code or a student's own derivation writes the
matrices of ``M q'' + B q' + C q = Kh h + Bh h'`` for a vehicle;
:func:`assert_matches_derivation` compares them entry by entry with the
matrices Lagrange's equation gives from the vehicle's energies (the energy
side of the cross-check, :func:`ridecomfort.derive.crosscheck.check_against`)
and fails with the cross-check's report: the matrix, the paper's block, the
row and column DOF, the value given and the value derived.

The matrices may come as numbers (numpy arrays, lists of rows), as sympy
matrices or formula strings in the paper's symbols (CONTRACT.md section 6:
``c1``, ``a2``, ``cc1``, ...; compared exactly), or as a file in any format
:func:`ridecomfort.read_matrices` reads (JSON, TOML, LaTeX, ``.npz``,
``.mat``, CSV).  Any of M, B, C, Kh, Bh may be given; ``None`` or ``"..."``
for an entry not given.  Rows in another order than the vehicle's are named
with `dof` (and the road-input columns with `inputs`).
"""

from __future__ import annotations

import os
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

# sympy, the energy side and the report are imported here rather than at the first call:
# the first example of a hypothesis test would pay for them and miss its deadline.
import sympy  # noqa: F401

from ..cli.check import report_text
from ..derive import energy  # noqa: F401  (check_against derives through it)
from ..derive.crosscheck import DEFAULT_RTOL, CrosscheckReport, check_against
from ..derive.parameters import parameters
from ..exceptions import InputError
from ..io.matrixfile import MATRIX_KEYS, MatrixFile, matrices_from_dict, read_matrices
from ..model.vehicle import Vehicle, load

__all__ = ["assert_matches_derivation"]

#: What the report calls matrices given as Python objects.
GIVEN = "the matrices given"


def assert_matches_derivation(
    vehicle: Vehicle | Mapping[str, Any] | str | os.PathLike,
    matrices: Any,
    *,
    rtol: float = DEFAULT_RTOL,
    dof: Sequence[str] | None = None,
    inputs: Sequence[str] | None = None,
) -> CrosscheckReport:
    """Fail unless `matrices` are the vehicle's M, B, C (Kh, Bh) as Lagrange's equation gives them.

    Parameters
    ----------
    vehicle : Vehicle, mapping or path
        The vehicle the matrices are claimed to describe: a
        :class:`~ridecomfort.Vehicle`, a mapping shaped like the TOML file
        (what :func:`ridecomfort.testing.vehicle_dicts` draws), or the path
        of a vehicle file.
    matrices : mapping, object with attributes, MatrixFile or path
        A mapping with any of the keys ``"M"``, ``"B"``, ``"C"``, ``"Kh"``,
        ``"Bh"`` (and optionally ``"dof"``, ``"inputs"``): each a 2-D numpy
        array, a list of rows, or a sympy matrix, in kg, kg m², N s/m, N/m
        and their rotational counterparts (CONTRACT.md section 2); an object
        with such attributes (a :class:`~ridecomfort.LinearSystem`, or the
        user's own); a :class:`~ridecomfort.MatrixFile`; or the path of a
        matrices file in any format :func:`ridecomfort.read_matrices` reads.
    rtol : float, optional
        Tolerance of a numeric comparison, scaled per entry by
        ``sqrt(d_i d_j)`` (the cross-check's rule; default 1e-9).  Formulas
        compare exactly.
    dof : sequence of str, optional
        The DOF names of the rows, in the order the matrices give them
        (default: the vehicle's order, ``vehicle.dof``).
    inputs : sequence of str, optional
        The road-input names of the columns of Kh and Bh, likewise.

    Returns
    -------
    CrosscheckReport
        The agreeing report (``compared`` says how many entries of each
        matrix were compared).

    Raises
    ------
    AssertionError
        An entry differs; the message is the report of ``ridecomfort check
        --against``, each disagreement on one line:
        ``C[body.z, body.pitch] in [c22]: given 4762, derived 4752``.
    InputError
        The matrices cannot be compared: a wrong size, a name that is not
        the vehicle's, a formula outside the grammar, no matrix at all.

    Examples
    --------
    >>> import ridecomfort as rc
    >>> car = rc.load_example("car")
    >>> ours = rc.assemble(car)
    >>> assert_matches_derivation(car, {"M": ours.M, "C": ours.C}).compared
    {'M': 64, 'C': 64}
    >>> wrong = ours.C.copy()
    >>> wrong[1, 3] += 10.0
    >>> try:
    ...     assert_matches_derivation(car, {"C": wrong})
    ... except AssertionError as failure:
    ...     print(str(failure).splitlines()[-3])
      C[body.z, body.pitch] in [c22]: given 4762, derived 4752
    """
    v = _vehicle(vehicle)
    names = {s.name for s in parameters(v, symbolic=True).values}
    if isinstance(matrices, MatrixFile):
        given, label = matrices, matrices.path or GIVEN
    elif isinstance(matrices, str | os.PathLike):
        given = read_matrices(matrices, allowed_names=names, dof=v.dof, inputs=v.inputs)
        label = str(matrices)
    else:
        data = _keys(matrices)
        if dof is not None:
            data["dof"] = list(dof)
        if inputs is not None:
            data["inputs"] = list(inputs)
        given = matrices_from_dict(data, allowed_names=names, dof=v.dof, inputs=v.inputs,
                                   source=GIVEN)
        label = GIVEN
    report = check_against(v, given, rtol=rtol)
    if not report.agree:
        raise AssertionError(report_text(report, v.name, ("given", "derived"),
                                         against=label).rstrip("\n"))
    return report


def _vehicle(vehicle: Any) -> Vehicle:
    if isinstance(vehicle, Vehicle):
        return vehicle
    if isinstance(vehicle, Mapping):
        return Vehicle.from_dict(vehicle)
    if isinstance(vehicle, str | os.PathLike):
        return load(Path(vehicle))
    raise InputError(f"vehicle: expected a Vehicle, a mapping or a path, got "
                     f"{type(vehicle).__name__}")


def _keys(matrices: Any) -> dict[str, Any]:
    """The keys of a matrices file from a mapping or an object with matrix attributes."""
    if isinstance(matrices, Mapping):
        data = dict(matrices)
    else:
        data = {k: getattr(matrices, k) for k in (*MATRIX_KEYS, "dof", "inputs")
                if getattr(matrices, k, None) is not None}
        if not any(k in data for k in MATRIX_KEYS):
            raise InputError(f"matrices: expected a mapping, a path, a MatrixFile or an object "
                             f"with attributes M, B, C, Kh, Bh, got {type(matrices).__name__}")
    for k in MATRIX_KEYS:
        if k in data and data[k] is not None:
            data[k] = _rows(data[k], k)
        elif k in data:
            del data[k]
    for k in ("dof", "inputs"):
        if k in data and data[k] is not None:
            data[k] = [str(name) for name in data[k]]
    return data


def _rows(matrix: Any, key: str) -> list[list[Any]]:
    """A matrix as lists of rows of numbers, formula strings and None (entries not given)."""
    shape = getattr(matrix, "shape", None)
    if shape is not None:
        if len(shape) != 2:
            raise InputError(f"{key}: expected a 2-D matrix, got shape {tuple(shape)}")
        rows = [[matrix[i, j] for j in range(shape[1])] for i in range(shape[0])]
    elif isinstance(matrix, Sequence) and not isinstance(matrix, str):
        rows = [list(row) if isinstance(row, Sequence) and not isinstance(row, str) else row
                for row in matrix]
    else:
        raise InputError(f"{key}: expected a matrix (array, list of rows, sympy matrix), got "
                         f"{type(matrix).__name__}")
    return [[_entry(e) for e in row] if isinstance(row, list) else row for row in rows]


def _entry(value: Any) -> Any:
    """A number as a Python number, a sympy expression as its formula text (read back exactly)."""
    if hasattr(value, "dtype") and hasattr(value, "item"):  # a numpy scalar
        return value.item()
    if value is None or isinstance(value, bool | int | float | str):
        return value
    if hasattr(value, "free_symbols") and hasattr(value, "is_Number"):  # sympy
        if value.is_Integer:
            return int(value)
        if value.is_Float:
            return float(value)
        return str(value)
    return value
