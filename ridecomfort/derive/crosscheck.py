"""The cross-check: the formal block assembly against the energy derivation.

Both derivations start from the vehicle description as read from the file
and share nothing else, so agreement entry by entry proves the paper's
pattern, and the formulas the formal side takes from the paper (the lever
rule, eq. (1), the axle positions' signs, the load vector), for that vehicle;
a disagreement is reported by matrix, the paper's block name, row and column
DOF names and both values.  M, B, C, Kh, Bh and the load vector F (the
weights) are compared.

Symbolic mode.  The formal side is written in the paper's symbols (``c1``,
``a2``, ...) and the energy side in the description's (``cr1``, ``i1``,
``x2``, ...; :mod:`ridecomfort.model.symbols`).  The formal side defines
its symbols in the description's (:attr:`Parameters.definitions
<ridecomfort.derive.parameters.Parameters>`: ``c1 = cr1*i1**2``, ``a2 =
-x2``); those definitions are substituted and each difference must vanish
exactly (``sympy.expand``, then ``sympy.cancel`` for the rational entries of
eq. (1)).  What is proved is the block pattern *with* the paper's formulas.
For display, definitions that only rename a symbol (``c1 = cr1`` without a
lever or a tire in series, ``a2 = -x2``) are undone in the values shown.

Tolerance (numeric mode).  The rows of M, B, C carry different units (N/m,
N m/rad, ...), so one absolute tolerance cannot serve them all.  Entry (i, j)
of a square matrix A is compared as::

    |A_formal[i, j] - A_derived[i, j]| <= rtol * sqrt(d_i) * sqrt(d_j)

where ``d_i = min(|A_formal[i, i]|, |A_derived[i, i]|)``: for a symmetric
positive semi-definite matrix ``|A_ij| <= sqrt(A_ii A_jj)``, so this is a
relative tolerance on the scale the entry can have, in its own units.  The
smaller of the two diagonals is taken, so a wrong diagonal entry (however
large) cannot widen the tolerance of its row, and the square roots are taken
before the product, so no scale overflows.  The road matrices use ``d_i`` of
C (for Kh) or B (for Bh) for row i and the column's largest magnitude on the
derived side for column j; F uses ``d_i`` of C times the largest magnitude of
the derived F.  A scale is never taken below machine epsilon times the
matrix's largest scale (an entry of 1e-300 N s/m beside dampers of 1e3 is
round-off, not a member).  Non-finite entries never agree.  Both sides sum a
handful of terms in double precision, so the default ``rtol = 1e-9`` leaves
six orders of magnitude above round-off and still catches any wrong member;
``rtol`` must lie in [1e-15, 1e-3].  A comparison of no entries at all is
not an agreement (``agree`` is False, ``compared`` all 0).
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, field, replace
from typing import Any

import numpy as np

from ..exceptions import InputError
from ..model.system import MATRIX_NAMES, LinearSystem
from ..model.vehicle import Vehicle

__all__ = ["Mismatch", "CrosscheckReport", "compare", "crosscheck", "check_against",
           "substitute_definitions", "in_paper_symbols", "check_rtol", "DEFAULT_RTOL",
           "RTOL_RANGE", "COMPARED"]

DEFAULT_RTOL = 1e-9
#: The tolerances accepted: above round-off, below what would hide a wrong member.
RTOL_RANGE = (1e-15, 1e-3)
#: What a cross-check compares: the matrices and the load vector.
COMPARED = (*MATRIX_NAMES, "F")
_EPS = float(np.finfo(float).eps)


@dataclass(frozen=True)
class Mismatch:
    """One disagreeing entry.

    Attributes
    ----------
    matrix : str
        ``"M"``, ``"B"``, ``"C"``, ``"Kh"``, ``"Bh"`` or ``"F"``.
    block : str
        The paper's submatrix name: ``"c22"``, ``"b32"``, ``"m11"``, ``"kh3"``, ``"f2"``.
    row, col : str
        DOF name of the row; DOF or input name of the column (``"F"`` for F).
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
        where = f"{self.matrix}[{self.row}]" if self.matrix == "F" else \
            f"{self.matrix}[{self.row}, {self.col}]"
        return f"{where} ({self.block}): formal {_show(self.formal)}, derived {_show(self.derived)}"


@dataclass(frozen=True)
class CrosscheckReport:
    """The result of comparing two systems entry by entry.

    Attributes
    ----------
    agree : bool
        No mismatch, and at least one entry compared.
    mismatches : tuple of Mismatch
    compared : dict of str to int
        How many entries of each matrix were compared.
    symbolic : bool
    rtol : float
        The numeric tolerance used (see the module docstring).
    max_deviation : float
        Largest ``|difference| / scale`` seen (numeric mode; 0 symbolic),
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

    @property
    def total(self) -> int:
        """Entries compared, over all matrices."""
        return sum(self.compared.values())

    def by_matrix(self) -> dict[str, int]:
        counts = dict.fromkeys(self.compared, 0)
        for m in self.mismatches:
            counts[m.matrix] += 1
        return counts

    def to_dict(self) -> dict[str, Any]:
        """The JSON object of ``ridecomfort check --format json``."""
        return {"agree": self.agree, "compared": dict(self.compared),
                "skipped": dict(self.skipped), "symbolic": self.symbolic,
                "rtol": self.rtol, "max_deviation": self.max_deviation,
                "mismatches": [m.to_dict() for m in self.mismatches]}


def _show(v: Any) -> str:
    if isinstance(v, int | float | np.floating | np.integer):
        return f"{float(v):.10g}"
    return str(v)


def _check_vehicle(vehicle: Any) -> None:
    if not isinstance(vehicle, Vehicle):
        raise InputError(f"vehicle: must be a Vehicle (ridecomfort.load, load_example, "
                         f"Vehicle.from_dict), got {type(vehicle).__name__}")


def check_rtol(rtol: Any) -> float:
    """`rtol` as a float in :data:`RTOL_RANGE`, or an InputError naming the rule."""
    try:
        r = float(rtol)
    except (TypeError, ValueError):
        raise InputError(f"rtol: must be a number, got {rtol!r}") from None
    lo, hi = RTOL_RANGE
    if not (math.isfinite(r) and lo <= r <= hi):
        raise InputError(f"rtol: must be between {lo:g} and {hi:g} (round-off is about 1e-16; "
                         f"a wider tolerance would hide wrong members), got {rtol!r}")
    return r


def _column(system: LinearSystem, name: str):
    """A matrix of the comparison; F as a one-column matrix."""
    return system.matrix(name)


def compare(formal: LinearSystem, derived: LinearSystem, *, rtol: float = DEFAULT_RTOL,
            matrices: tuple[str, ...] = COMPARED, known: Mapping[str, Any] | None = None,
            display: Mapping[Any, Any] | None = None) -> CrosscheckReport:
    """Compare two systems of the same vehicle entry by entry.

    Symbolic systems that carry :attr:`~ridecomfort.model.system.LinearSystem.definitions`
    (the formal side's) are compared with those definitions substituted, so
    both are in the description's symbols; values shown in mismatches have
    the renaming definitions undone (module docstring).

    Parameters
    ----------
    formal, derived : LinearSystem
        Same DOF and inputs, both numeric or both symbolic.
    rtol : float, optional
        Numeric tolerance, scaled per entry as the module docstring says.
    matrices : tuple of str, optional
        Which of M, B, C, Kh, Bh, F to compare.
    known : mapping of str to bool ndarray, optional
        Per matrix, where `formal` has a value; other entries are skipped.
    display : mapping, optional
        A substitution applied to the values shown in mismatches (symbolic).

    Returns
    -------
    CrosscheckReport
    """
    if formal.dof != derived.dof or formal.inputs != derived.inputs:
        raise InputError(f"compare: the systems have different coordinates: {formal.dof} "
                         f"against {derived.dof}")
    rtol = check_rtol(rtol)
    symbolic = formal.symbolic or derived.symbolic
    if symbolic:
        shown = {**_renames(derived.definitions), **_renames(formal.definitions)}
        display = {**shown, **(display or {})}
        formal = _substituted(formal, formal.definitions) if formal.definitions else formal
        derived = _substituted(derived, derived.definitions) if derived.definitions else derived
    mismatches: list[Mismatch] = []
    compared: dict[str, int] = {}
    skipped: dict[str, int] = {}
    worst = 0.0
    for name in matrices:
        a, b = _column(formal, name), _column(derived, name)
        cols = formal.dof if name in ("M", "B", "C") else \
            ("F",) if name == "F" else formal.inputs
        mask = np.ones((len(formal.dof), len(cols)), dtype=bool)
        if known is not None and name in known:
            mask = np.asarray(known[name], dtype=bool).reshape(mask.shape)
        if symbolic:
            bad = _symbolic_differences(a, b, mask)
        else:
            bad, dev = _numeric_differences(name, a, b, formal, derived, rtol, mask)
            worst = max(worst, dev)
        compared[name] = int(mask.sum())
        skipped[name] = int(mask.size - mask.sum())
        for i, j in bad:
            fa, da = a[i, j], b[i, j]
            if display:
                fa, da = _shown(fa, display), _shown(da, display)
            block = formal.block_name(name, i, j)
            mismatches.append(Mismatch(name, block, formal.dof[i], cols[j], fa, da))
    total = sum(compared.values())
    return CrosscheckReport(not mismatches and total > 0, tuple(mismatches), compared,
                            symbolic, rtol, worst, skipped)


def _shown(value: Any, display: Mapping[Any, Any]) -> Any:
    import sympy

    return sympy.sympify(value).xreplace(display)


def _symbolic_differences(a, b, mask) -> list[tuple[int, int]]:
    import sympy

    def differ(x, y) -> bool:
        x, y = sympy.sympify(x), sympy.sympify(y)
        if x == y:
            return False                              # equal forms need no expansion
        if x.has(sympy.nan, sympy.zoo, sympy.oo, -sympy.oo) or \
                y.has(sympy.nan, sympy.zoo, sympy.oo, -sympy.oo):
            return True
        d = sympy.expand(x - y)
        return d != 0 and sympy.cancel(sympy.together(d)) != 0

    rows, cols = a.shape
    return [(i, j) for i in range(rows) for j in range(cols)
            if mask[i, j] and differ(a[i, j], b[i, j])]


def _diag_scale(name: str, x: LinearSystem, y: LinearSystem) -> np.ndarray:
    """min(|x_ii|, |y_ii|) where both are finite, else |y_ii| (the derived side)."""
    dx = np.abs(np.diag(np.asarray(x.matrix(name), dtype=float)))
    dy = np.abs(np.diag(np.asarray(y.matrix(name), dtype=float)))
    d = np.where(np.isfinite(dx), np.minimum(dx, dy), dy)
    return np.where(np.isfinite(d), d, 0.0)


def _numeric_differences(name: str, a, b, x: LinearSystem, y: LinearSystem,
                         rtol: float, mask) -> tuple[list[tuple[int, int]], float]:
    a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    if name in ("M", "B", "C"):
        s = np.sqrt(_diag_scale(name, x, y))
        scale = np.outer(s, s)
    else:
        s = np.sqrt(_diag_scale("B" if name == "Bh" else "C", x, y))
        finite_b = np.where(np.isfinite(b), np.abs(b), 0.0)
        col = np.sqrt(finite_b.max(axis=0, initial=0.0))
        scale = np.outer(s, col)
    scale = np.maximum(scale, _EPS * scale.max(initial=0.0))
    with np.errstate(over="ignore", invalid="ignore"):
        diff = np.abs(a - b)
        ok = np.isfinite(a) & np.isfinite(b) & (diff <= rtol * scale)
        ratio = np.where(scale > 0, diff / np.where(scale > 0, scale, 1.0),
                         np.where(diff > 0, np.inf, 0.0))
    bad = ~ok & mask
    ratio = np.where(np.isfinite(ratio), ratio, np.inf)[mask]
    worst = float(ratio.max()) if ratio.size else 0.0
    return [(int(i), int(j)) for i, j in zip(*np.nonzero(bad), strict=True)], worst


def substitute_definitions(system: LinearSystem) -> LinearSystem:
    """A symbolic formal system in the description's symbols: its definitions substituted.

    ``c1`` becomes ``cr1*i1**2`` (or eq. 1), ``a2`` becomes ``-x2``, ...; the
    result compares entry by entry with the energy side's symbolic system.
    """
    return _substituted(system, system.definitions)


def in_paper_symbols(derived: LinearSystem, parameters: Any) -> LinearSystem:
    """An energy-side symbolic system written in the paper's symbols.

    Each of the paper's symbols is defined in the description's
    (:attr:`Parameters.definitions <ridecomfort.derive.parameters.Parameters>`:
    ``c1 = cg1*cr1/(cg1 + cr1)``, ``a2 = -x2``) and stands for one of them
    (``c1`` for the spring ``cr1``); the definitions are solved for those
    (``cr1 = c1*cg1/(cg1 - c1)``), substituted into the derived matrices, and
    each entry is brought to lowest terms.  For derived matrices that follow
    the paper's pattern the result is a polynomial in the paper's symbols: the
    teaching output compares and shows it as the paper writes it.

    Parameters
    ----------
    derived : LinearSystem
        Symbolic, from :func:`ridecomfort.derive.energy.derive_system`.
    parameters : Parameters
        :func:`ridecomfort.derive.parameters.parameters` of the same vehicle, symbolic.

    Returns
    -------
    LinearSystem
        With the paper's symbols, their values and their definitions (so
        :func:`compare` takes it back to the description's symbols).
    """
    import sympy

    inverse: dict[Any, Any] = {}
    for s, d in parameters.definitions.items():
        src = parameters.sources.get(s, d)
        if d == s or src == s:
            continue
        if d == src or d == -src:
            inverse[src] = s if d == src else -s
            continue
        solved = sympy.solve(sympy.Eq(s, d), src, dict=True)
        if len(solved) != 1:
            raise InputError(f"in_paper_symbols: cannot solve {s} = {d} for {src}")
        inverse[src] = solved[0][src]

    def tidy(e: Any) -> Any:
        e = sympy.S(e).xreplace(inverse)
        return sympy.expand(sympy.cancel(sympy.together(e))) if e.free_symbols else e

    mats = {k: _column(derived, k).applyfunc(tidy) for k in COMPARED}
    return replace(derived, **mats, values=dict(parameters.values),
                   definitions=dict(parameters.definitions))


def _substituted(system: LinearSystem, definitions: Mapping[Any, Any]) -> LinearSystem:
    mats = {k: _column(system, k).xreplace(definitions) for k in COMPARED}
    return replace(system, **mats, definitions={})


def _renames(definitions: Mapping[Any, Any]) -> dict[Any, Any]:
    """The inverse of the definitions that only rename: ``cr1 -> c1``, ``x2 -> -a2``."""
    import sympy

    out: dict[Any, Any] = {}
    for s, d in definitions.items():
        if isinstance(d, sympy.Symbol) and d != s:
            out[d] = s
        elif d.is_Mul and len(d.args) == 2 and d.args[0] == -1 and d.args[1].is_Symbol:
            out[d.args[1]] = -s
    return out


def crosscheck(vehicle: Vehicle, *, symbolic: bool = False, rtol: float = DEFAULT_RTOL,
               kinematics: str = "small") -> CrosscheckReport:
    """Formal block assembly against the energy derivation, entry by entry.

    Parameters
    ----------
    vehicle : Vehicle
    symbolic : bool, optional
        Compare exactly in symbols (module docstring; default: numbers).
    rtol : float, optional
        Numeric tolerance (module docstring).
    kinematics : {"small", "exact"}, optional
        The energy side's body kinematics: C-2, or true rotations linearised.

    Returns
    -------
    CrosscheckReport
    """
    from .assembly import assemble
    from .energy import derive_system

    _check_vehicle(vehicle)
    rtol = check_rtol(rtol)
    formal = assemble(vehicle, symbolic=symbolic)
    derived = derive_system(vehicle, symbolic=symbolic, kinematics=kinematics)
    return compare(formal, derived, rtol=rtol)


def check_against(vehicle: Vehicle, matrix_file, *,
                  rtol: float = DEFAULT_RTOL) -> CrosscheckReport:
    """Matrices from a paper or another program against the energy derivation.

    Research validation: the user's matrices (a
    :class:`~ridecomfort.io.matrixfile.MatrixFile`) take the place of the formal
    side.  With formulas (the paper's symbols, CONTRACT.md section 6, or the
    description's) the comparison is exact against the symbolic derivation,
    the paper's symbols replaced by their definitions
    (:mod:`ridecomfort.derive.parameters`); with numbers only it is numeric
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
    from ..io.matrixfile import MatrixFile, align
    from .energy import derive_system
    from .parameters import parameters

    _check_vehicle(vehicle)
    if not isinstance(matrix_file, MatrixFile):
        raise InputError(f"matrix_file: must be a MatrixFile (ridecomfort.read_matrices), got "
                         f"{type(matrix_file).__name__}")
    rtol = check_rtol(rtol)
    given = align(matrix_file, vehicle.dof, vehicle.inputs)
    symbolic = bool(given.free_symbols)
    derived = derive_system(vehicle, symbolic=symbolic)
    names = given.given
    for k in names:
        want = _column(derived, k).shape
        got = given.matrix(k).shape
        if got != want:
            raise InputError(f"{k}: the file's matrix is {got[0]} x {got[1]}, the vehicle's "
                             f"is {want[0]} x {want[1]}")
    display = None
    if symbolic:
        definitions = parameters(vehicle, symbolic=True).definitions
        mats = {k: given.matrix(k).xreplace(definitions) for k in names}
        display = _renames(definitions)
    else:
        mats = {k: np.nan_to_num(given.as_array(k), nan=0.0) for k in names}
    user = replace(derived, **mats, method="given")
    known = {k: given.known(k) for k in names}
    return compare(user, derived, rtol=rtol, matrices=names, known=known, display=display)
