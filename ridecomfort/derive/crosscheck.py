"""The cross-check: the formal block assembly against the energy derivation.

Both derivations start from the same vehicle description and share nothing
else, so agreement entry by entry proves the paper's pattern for that
vehicle; a disagreement is reported by matrix, the paper's block name, row
and column DOF names and both values.

Tolerance (numeric mode).  The rows of M, B, C carry different units (N/m,
N m/rad, ...), so one absolute tolerance cannot serve them all.  Entry (i, j)
of a square matrix A is compared as::

    |A_formal[i, j] - A_derived[i, j]| <= rtol * sqrt(d_i * d_j)

where ``d_i = max(|A_formal[i, i]|, |A_derived[i, i]|)``: for a symmetric
positive semi-definite matrix ``|A_ij| <= sqrt(A_ii A_jj)``, so this is a
relative tolerance on the scale the entry can have, in its own units.  The
road matrices use ``d_i`` of C (for Kh) or B (for Bh) for row i and the
column's largest magnitude for column j.  Both sides sum a handful of terms
in double precision, so the default ``rtol = 1e-9`` leaves six orders of
magnitude above round-off and still catches any wrong member.  A scale is
never taken below machine epsilon times the matrix's largest scale (an entry
of 1e-300 N s/m beside dampers of 1e3 is round-off, not a member); where all
scales are 0 the comparison is exact.  Symbolic mode is exact: the difference must
expand to zero.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from ..model.system import LinearSystem
from ..model.vehicle import Vehicle

__all__ = ["Mismatch", "CrosscheckReport", "compare", "crosscheck", "check_against",
           "DEFAULT_RTOL"]

DEFAULT_RTOL = 1e-9
_EPS = float(np.finfo(float).eps)
MATRICES = ("M", "B", "C", "Kh", "Bh")


@dataclass(frozen=True)
class Mismatch:
    """One disagreeing entry.

    Attributes
    ----------
    matrix : str
        ``"M"``, ``"B"``, ``"C"``, ``"Kh"`` or ``"Bh"``.
    block : str
        The paper's submatrix name: ``"c22"``, ``"b32"``, ``"m11"``, ``"kh3"``.
    row, col : str
        DOF name of the row; DOF or input name of the column.
    formal, derived : float or sympy expression
        The two values (``formal`` is the user's value with ``--against``).
    """

    matrix: str
    block: str
    row: str
    col: str
    formal: Any
    derived: Any

    def to_dict(self) -> dict[str, Any]:
        def conv(v):
            return float(v) if isinstance(v, int | float | np.floating | np.integer) else str(v)

        return {"matrix": self.matrix, "block": self.block, "row": self.row, "col": self.col,
                "formal": conv(self.formal), "derived": conv(self.derived)}

    def __str__(self) -> str:
        return (f"{self.matrix}[{self.row}, {self.col}] ({self.block}): "
                f"formal {_show(self.formal)}, derived {_show(self.derived)}")


@dataclass(frozen=True)
class CrosscheckReport:
    """The result of comparing two systems entry by entry.

    Attributes
    ----------
    agree : bool
    mismatches : tuple of Mismatch
    compared : dict of str to int
        How many entries of each matrix were compared.
    symbolic : bool
    rtol : float
        The numeric tolerance used (see the module docstring).
    max_deviation : float
        Largest ``|difference| / sqrt(d_i d_j)`` seen (numeric mode; 0 symbolic),
        to be read against `rtol`.
    skipped : dict of str to int
        Entries not compared because the source leaves them out (``--against``).
    """

    agree: bool
    mismatches: tuple[Mismatch, ...]
    compared: Mapping[str, int]
    symbolic: bool
    rtol: float = DEFAULT_RTOL
    max_deviation: float = 0.0
    skipped: Mapping[str, int] = field(default_factory=dict)

    def by_matrix(self) -> dict[str, int]:
        counts = dict.fromkeys(self.compared, 0)
        for m in self.mismatches:
            counts[m.matrix] += 1
        return counts

    def to_dict(self) -> dict[str, Any]:
        """The JSON object of ``ridecomfort check --format json``."""
        return {"agree": self.agree, "mismatches": [m.to_dict() for m in self.mismatches]}


def _show(v: Any) -> str:
    if isinstance(v, int | float | np.floating | np.integer):
        return f"{float(v):.10g}"
    return str(v)


def compare(formal: LinearSystem, derived: LinearSystem, *, rtol: float = DEFAULT_RTOL,
            matrices: tuple[str, ...] = MATRICES, known: Mapping[str, Any] | None = None
            ) -> CrosscheckReport:
    """Compare two systems of the same vehicle entry by entry.

    Parameters
    ----------
    formal, derived : LinearSystem
        Same DOF and inputs, both numeric or both symbolic.
    rtol : float, optional
        Numeric tolerance, scaled per entry as the module docstring says.
    matrices : tuple of str, optional
        Which of M, B, C, Kh, Bh to compare.
    known : mapping of str to bool ndarray, optional
        Per matrix, where `formal` has a value; other entries are skipped.

    Returns
    -------
    CrosscheckReport
    """
    if formal.dof != derived.dof or formal.inputs != derived.inputs:
        raise ValueError(f"compare: the systems have different coordinates: {formal.dof} "
                         f"against {derived.dof}")
    symbolic = formal.symbolic or derived.symbolic
    mismatches: list[Mismatch] = []
    compared: dict[str, int] = {}
    skipped: dict[str, int] = {}
    worst = 0.0
    for name in matrices:
        a, b = formal.matrix(name), derived.matrix(name)
        cols = formal.dof if name in ("M", "B", "C") else formal.inputs
        mask = np.ones((len(formal.dof), len(cols)), dtype=bool)
        if known is not None and name in known:
            mask = np.asarray(known[name], dtype=bool)
        if symbolic:
            bad = _symbolic_differences(a, b, mask)
        else:
            bad, dev = _numeric_differences(name, a, b, formal, derived, rtol, mask)
            worst = max(worst, dev)
        compared[name] = int(mask.sum())
        skipped[name] = int(mask.size - mask.sum())
        mismatches += [Mismatch(name, formal.block_name(name, i, j), formal.dof[i], cols[j],
                                a[i, j], b[i, j]) for i, j in bad]
    return CrosscheckReport(not mismatches, tuple(mismatches), compared, symbolic, rtol,
                            worst, skipped)


def _symbolic_differences(a, b, mask) -> list[tuple[int, int]]:
    import sympy

    def differ(x, y) -> bool:
        x, y = sympy.sympify(x), sympy.sympify(y)
        return x != y and sympy.expand(x - y) != 0   # equal forms need no expansion

    rows, cols = a.shape
    return [(i, j) for i in range(rows) for j in range(cols)
            if mask[i, j] and differ(a[i, j], b[i, j])]


def _diag_scale(name: str, x: LinearSystem, y: LinearSystem) -> np.ndarray:
    return np.maximum(np.abs(np.diag(x.matrix(name))), np.abs(np.diag(y.matrix(name))))


def _numeric_differences(name: str, a, b, x: LinearSystem, y: LinearSystem,
                         rtol: float, mask) -> tuple[list[tuple[int, int]], float]:
    a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    if name in ("M", "B", "C"):
        d = _diag_scale(name, x, y)
        scale = np.sqrt(np.outer(d, d))
    else:
        d = _diag_scale("C" if name == "Kh" else "B", x, y)
        col = np.maximum(np.abs(a).max(axis=0, initial=0), np.abs(b).max(axis=0, initial=0))
        scale = np.sqrt(np.outer(d, col))
    scale = np.maximum(scale, _EPS * scale.max(initial=0.0))
    diff = np.abs(a - b)
    bad = (~(diff <= rtol * scale) | ~np.isfinite(a) | ~np.isfinite(b)) & mask
    with np.errstate(divide="ignore", invalid="ignore"):
        ratio = np.where(scale > 0, diff / np.where(scale > 0, scale, 1.0), np.inf * (diff > 0))
    ratio = ratio[mask & np.isfinite(ratio)]
    worst = float(ratio.max()) if ratio.size else 0.0
    return [(int(i), int(j)) for i, j in zip(*np.nonzero(bad), strict=True)], worst


def crosscheck(vehicle: Vehicle, *, symbolic: bool = False,
               rtol: float = DEFAULT_RTOL) -> CrosscheckReport:
    """Formal block assembly against the energy derivation, entry by entry.

    Parameters
    ----------
    vehicle : Vehicle
    symbolic : bool, optional
        Compare in the symbols of CONTRACT.md section 6, exactly (default: numbers).
    rtol : float, optional
        Numeric tolerance (module docstring).

    Returns
    -------
    CrosscheckReport
    """
    from .assembly import assemble
    from .energy import derive_system

    formal = assemble(vehicle, symbolic=symbolic)
    derived = derive_system(vehicle, symbolic=symbolic)
    return compare(formal, derived, rtol=rtol)


def check_against(vehicle: Vehicle, matrix_file, *,
                  rtol: float = DEFAULT_RTOL) -> CrosscheckReport:
    """Matrices from a paper or another program against the energy derivation.

    Research validation: the user's matrices (a
    :class:`~ridecomfort.io.matrixfile.MatrixFile`) take the place of the formal
    side.  With formulas (any symbol of CONTRACT.md section 6) the comparison is
    exact against the symbolic derivation; with numbers only it is numeric
    with the tolerance of the module docstring.  Entries the file leaves out
    (``"..."``) are skipped and counted in ``skipped``.

    Parameters
    ----------
    vehicle : Vehicle
        The vehicle the matrices are claimed to describe.
    matrix_file : MatrixFile
        From :func:`ridecomfort.io.matrixfile.read_matrices`; rows in any order
        when it names them with ``dof``.
    rtol : float, optional

    Returns
    -------
    CrosscheckReport
        ``formal`` in each mismatch is the file's value.
    """
    from dataclasses import replace

    from ..io.matrixfile import align
    from .energy import derive_system

    given = align(matrix_file, vehicle.dof, vehicle.inputs)
    symbolic = bool(given.free_symbols)
    derived = derive_system(vehicle, symbolic=symbolic)
    names = given.given
    if symbolic:
        mats = {k: given.matrix(k) for k in names}
    else:
        mats = {k: np.nan_to_num(given.as_array(k), nan=0.0) for k in names}
    for k in names:
        want = derived.matrix(k).shape
        if mats[k].shape != want:
            from ..exceptions import InputError

            raise InputError(f"{k}: the file's matrix is {mats[k].shape[0]} x "
                             f"{mats[k].shape[1]}, the vehicle's is {want[0]} x {want[1]}")
    user = replace(derived, **mats, method="given")
    known = {k: given.known(k) for k in names}
    return compare(user, derived, rtol=rtol, matrices=names, known=known)
