"""The matrices read from a file (:class:`MatrixFile`), and their order made a vehicle's.

A :class:`MatrixFile` is what :func:`ridecomfort.io.matrixfile.read_matrices`
returns, whatever the file's format: M, B, C, Kh, Bh as exact sympy matrices
with the entries the file leaves out marked, the rows' names when the file
gives them, and its free text.  :func:`align` reorders them to a vehicle's DOF
and input order, so they compare entry by entry with a
:class:`~ridecomfort.model.system.LinearSystem`.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field, replace
from typing import Any

from ..exceptions import InputError
from .names import MATRIX_NAMES

__all__ = ["MatrixFile", "align", "permutation", "MATRIX_KEYS", "SQUARE_KEYS", "MISSING"]

#: The matrices a file may hold, in C-1 order.
MATRIX_KEYS = MATRIX_NAMES
#: The square matrices (rows and columns are DOF).
SQUARE_KEYS = ("M", "B", "C")

#: How an entry that the source does not give is written (JSON also takes null).
MISSING = "..."


@dataclass(frozen=True, eq=False)
class MatrixFile:
    """Matrices read from a file, to be checked against a derivation.

    Attributes
    ----------
    M, B, C : sympy.ImmutableMatrix, shape (n_dof, n_dof), or None
        Inertia (kg, kg m²), damping (N s/m), stiffness (N/m) matrices, if given.
    Kh, Bh : sympy.ImmutableMatrix, shape (n_dof, n_inputs), or None
        Coefficients of the road heights h (N/m) and rates h' (N s/m), if given.
    dof : tuple of str or None
        Names of the rows in the file's order (None: the vehicle's order).
    inputs : tuple of str or None
        Names of the columns of Kh and Bh (None: the vehicle's order).
    missing : dict of str to frozenset of (int, int)
        For each given matrix, the 0-based (row, column) of the entries the
        file leaves out (``"..."``/``null``); they hold ``sympy.nan``.
    source, note : str or None
        Free text from the file.
    path : str or None
        Where the file was read from.
    method : str or None
        ``"formal"`` or ``"lagrange"`` in the output of ``ridecomfort matrices``.
    symbolic : bool or None
        The same output's flag.
    sizes : tuple of int (n, p, m) or None
        Block sizes the file states (n + p + m is its row count).
    format : str or None
        What the file was read as: ``"json"``, ``"toml"``, ``"latex"``, ``"csv"``,
        ``"npz"`` or ``"mat"``.
    """

    M: Any = None
    B: Any = None
    C: Any = None
    Kh: Any = None
    Bh: Any = None
    dof: tuple[str, ...] | None = None
    inputs: tuple[str, ...] | None = None
    missing: Mapping[str, frozenset[tuple[int, int]]] = field(default_factory=dict)
    source: str | None = None
    note: str | None = None
    path: str | None = None
    method: str | None = None
    symbolic: bool | None = None
    sizes: tuple[int, int, int] | None = None
    format: str | None = None

    @property
    def given(self) -> tuple[str, ...]:
        """Names of the matrices the file holds, in C-1 order."""
        return tuple(k for k in MATRIX_KEYS if getattr(self, k) is not None)

    @property
    def n_dof(self) -> int:
        """Number of rows of the matrices."""
        return getattr(self, self.given[0]).shape[0]

    @property
    def n_inputs(self) -> int | None:
        """Number of columns of Kh/Bh (None when neither is given)."""
        for k in ("Kh", "Bh"):
            if getattr(self, k) is not None:
                return getattr(self, k).shape[1]
        return None

    @property
    def entries_given(self) -> dict[str, int]:
        """For each given matrix, how many entries the file gives (not ``"..."``)."""
        return {k: getattr(self, k).shape[0] * getattr(self, k).shape[1]
                - len(self.missing.get(k, ())) for k in self.given}

    @property
    def free_symbols(self) -> frozenset:
        """Every sympy symbol used by the given matrices."""
        out: set = set()
        for k in self.given:
            out |= getattr(self, k).free_symbols
        return frozenset(out)

    def matrix(self, name: str):
        """The matrix called `name`; KeyError if the file does not give it."""
        if name not in MATRIX_KEYS:
            raise KeyError(f"matrix: expected one of {', '.join(MATRIX_KEYS)}, got {name!r}")
        mat = getattr(self, name)
        if mat is None:
            raise KeyError(f"matrix: {name} is not given in the file")
        return mat

    def known(self, name: str):
        """Boolean mask, shape of the matrix: True where the file gives the entry."""
        import numpy as np

        mat = self.matrix(name)
        mask = np.ones(mat.shape, dtype=bool)
        for i, j in self.missing.get(name, ()):
            mask[i, j] = False
        return mask

    def as_array(self, name: str, *, values: Mapping[Any, float] | None = None):
        """The matrix as floats, NaN where an entry is missing.

        Parameters
        ----------
        name : str
            ``"M"``, ``"B"``, ``"C"``, ``"Kh"`` or ``"Bh"``.
        values : mapping of sympy.Symbol (or its name) to float, optional
            Numbers for the symbols the formulas use.

        Raises
        ------
        InputError
            A symbol is left without a value.
        """
        import numpy as np
        import sympy

        mat = self.matrix(name)
        subs = {(sympy.Symbol(k) if isinstance(k, str) else k): sympy.Float(v)
                for k, v in (values or {}).items()}
        out = np.full(mat.shape, np.nan)
        known = self.known(name)
        for i in range(mat.shape[0]):
            for j in range(mat.shape[1]):
                if not known[i, j]:
                    continue
                entry = mat[i, j].xreplace(subs)
                if entry.free_symbols:
                    names = ", ".join(sorted(str(s) for s in entry.free_symbols))
                    raise InputError(f"{name}[{i + 1}][{j + 1}]: no value for {names}")
                try:
                    out[i, j] = float(entry)
                except TypeError:
                    raise InputError(f"{name}[{i + 1}][{j + 1}]: not a real number, got "
                                     f"{entry}") from None
        return out


# -- reordering ----------------------------------------------------------------


def permutation(have: tuple[str, ...], want: Sequence[str], key: str, what: str) -> list[int]:
    """Indices into `have` that give the names of `want`, in its order.

    Raises
    ------
    InputError
        The two do not name the same set: ``key: missing ...; not in the
        vehicle: ... (the vehicle's what: ...)``.
    """
    want = list(want)
    lacking = [d for d in want if d not in have]
    extra = [d for d in have if d not in want]
    if lacking or extra:
        parts = []
        if lacking:
            parts.append(f"missing {', '.join(lacking)}")
        if extra:
            parts.append(f"not in the vehicle: {', '.join(extra)}")
        raise InputError(f"{key}: {'; '.join(parts)} (the vehicle's {what}: "
                         f"{', '.join(want)})")
    return [have.index(d) for d in want]


def align(
    matrix_file: MatrixFile,
    dof: Sequence[str],
    inputs: Sequence[str] | None = None,
) -> MatrixFile:
    """Reorder a file's matrices to a vehicle's DOF (and input) order.

    Entry ``(i, j)`` of the result is the file's entry for DOF ``dof[i]``
    (row) and ``dof[j]`` (column of M, B, C) or input ``inputs[j]`` (column of
    Kh, Bh), so the result compares entry by entry with a
    :class:`~ridecomfort.model.system.LinearSystem` of that vehicle.

    Parameters
    ----------
    matrix_file : MatrixFile
    dof : sequence of str
        The vehicle's DOF names (``LinearSystem.dof``).
    inputs : sequence of str, optional
        The vehicle's input names (``LinearSystem.inputs``); needed only to
        reorder Kh/Bh columns of a file that names them.

    Returns
    -------
    MatrixFile
        With ``dof`` (and ``inputs`` when given) set to the vehicle's.

    Raises
    ------
    InputError
        The file's ``dof``/``inputs`` do not name the same set as the
        vehicle's (the message lists the missing and extra names), or, without
        names, the sizes differ.
    """
    import sympy

    dof = tuple(dof)
    n = matrix_file.n_dof
    if matrix_file.dof is None:
        if n != len(dof):
            raise InputError(f"matrices file: has {n} rows, the vehicle has {len(dof)} DOF "
                             f"({', '.join(dof)}); add a 'dof' list to name the rows")
        rows = list(range(n))
    else:
        rows = permutation(matrix_file.dof, dof, "dof", "DOF")

    n_in = matrix_file.n_inputs
    new_inputs = matrix_file.inputs
    cols = list(range(n_in)) if n_in is not None else []
    if inputs is not None:
        inputs = tuple(inputs)
        if n_in is not None:
            if matrix_file.inputs is None:
                if n_in != len(inputs):
                    raise InputError(f"matrices file: Kh/Bh have {n_in} columns, the vehicle "
                                     f"has {len(inputs)} inputs ({', '.join(inputs)}); add an "
                                     "'inputs' list to name them")
            else:
                cols = permutation(matrix_file.inputs, inputs, "inputs", "inputs")
        new_inputs = inputs

    out: dict[str, Any] = {}
    missing: dict[str, frozenset[tuple[int, int]]] = {}
    for key in matrix_file.given:
        mat = matrix_file.matrix(key)
        cidx = rows if key in SQUARE_KEYS else cols
        out[key] = sympy.ImmutableMatrix(
            [[mat[r, c] for c in cidx] for r in rows])
        old = matrix_file.missing.get(key, frozenset())
        missing[key] = frozenset((i, j) for i, r in enumerate(rows)
                                 for j, c in enumerate(cidx) if (r, c) in old)
    return replace(matrix_file, **out, dof=dof, inputs=new_inputs, missing=missing)
