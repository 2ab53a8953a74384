"""M, B, C, Kh, Bh for other tools: NumPy ``.npz``, MATLAB ``.mat`` and CSV, both ways.

``ridecomfort matrices --format npz|mat|csv -o PATH`` writes these files, and
``ridecomfort check --against PATH`` reads them back (with the same files from
MATLAB, Adams or a colleague's code), through
:func:`ridecomfort.io.matrixfile.read_matrices`.

Layouts (the names are those of C-1: ``M q'' + B q' + C q = Kh h + Bh h'``)

``.npz`` (:func:`numpy.savez`)
    float64 arrays ``M``, ``B``, ``C`` (n_dof x n_dof) and ``Kh``, ``Bh``
    (n_dof x n_inputs); ``dof`` and ``inputs``, 1-D arrays of strings (numpy
    ``str_``, never objects, so ``numpy.load(path)`` needs no pickle);
    ``sizes``, the int64 array ``[n, p, m]``; ``method``, a 0-d string.
``.mat`` (:func:`scipy.io.savemat`, MATLAB 5 format, read by MATLAB and Octave)
    double matrices ``M``, ``B``, ``C``, ``Kh``, ``Bh``; ``dof`` and
    ``inputs``, 1 x n cell arrays of char vectors (``dof{1}`` is ``'a1.z'``);
    ``sizes = [n p m]``; ``method``, a char vector.
CSV (a directory)
    ``PATH/M.csv``, ``B.csv``, ``C.csv``, ``Kh.csv``, ``Bh.csv``, one per
    matrix.  The top-left cell is the matrix's name, the rest of the first row
    the column names (DOF, or road inputs for Kh and Bh), the first column the
    row DOF names::

        C,body.z,body.pitch
        body.z,66000.0,-10230.0
        body.pitch,-10230.0,124000.0

    Numbers are written in the shortest form that reads back to the same
    double (``repr``); symbolic entries as formulas (``2*a1*c1 - 2*a2*c2``).

Symbolic matrices go to CSV (formulas in the cells) but not to ``.npz`` or
``.mat``, which hold numbers: that is refused with a message naming the
formats that take formulas.

They are read back by :mod:`ridecomfort.io.readback`.
"""

from __future__ import annotations

import csv
from collections.abc import Callable
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from ..exceptions import InputError
from .matrixtype import MATRIX_KEYS, SQUARE_KEYS

if TYPE_CHECKING:
    from ..model.system import LinearSystem

__all__ = ["write_npz", "write_mat", "write_csv", "write_export", "EXPORTS"]


def _numeric(system: LinearSystem, fmt: str) -> dict[str, np.ndarray]:
    if system.symbolic:
        raise InputError(f"{fmt}: holds numbers, not formulas; write symbolic matrices as "
                         "JSON, LaTeX or CSV, or drop --symbolic")
    return {k: np.array(system.matrix(k), dtype=float) for k in MATRIX_KEYS}


def _open_for_writing(path: str | Path, fmt: str):
    try:
        return open(path, "wb")
    except OSError as exc:
        raise InputError(f"{path}: cannot write the {fmt} file ({exc.strerror or exc})") from None


def write_npz(system: LinearSystem, path: str | Path) -> tuple[Path, ...]:
    """Write M, B, C, Kh, Bh with their names to a NumPy ``.npz`` file at exactly `path`.

    Parameters
    ----------
    system : LinearSystem
        A numeric system (symbolic ones are refused: the file holds numbers).
    path : str or Path
        Written as given (no ``.npz`` is appended).

    Returns
    -------
    tuple of Path
        The file written.

    Examples
    --------
    >>> import numpy as np, tempfile, pathlib
    >>> from ridecomfort.derive.assembly import assemble
    >>> from ridecomfort.examples import load_example
    >>> path = pathlib.Path(tempfile.mkdtemp()) / "car.npz"
    >>> _ = write_npz(assemble(load_example("car")), path)
    >>> with np.load(path) as f:
    ...     f["C"].shape, f["dof"][:2].tolist()
    ((8, 8), ['a1.z', 'body.z'])
    """
    arrays = _numeric(system, "npz")
    arrays.update(dof=np.array(system.dof, dtype=str), inputs=np.array(system.inputs, dtype=str),
                  sizes=np.array([system.n, system.p, system.m], dtype=np.int64),
                  method=np.array(system.method, dtype=str))
    with _open_for_writing(path, "npz") as fh:
        np.savez(fh, **arrays)
    return (Path(path),)


def _cell(names: tuple[str, ...]) -> np.ndarray:
    out = np.empty((1, len(names)), dtype=object)
    for i, name in enumerate(names):
        out[0, i] = name
    return out


def write_mat(system: LinearSystem, path: str | Path) -> tuple[Path, ...]:
    """Write M, B, C, Kh, Bh with their names to a MATLAB/Octave ``.mat`` file (format 5).

    ``dof`` and ``inputs`` are cell arrays of char vectors, ``sizes`` is
    ``[n p m]``, ``method`` a char vector; the file is written at exactly
    `path`.  Symbolic systems are refused.

    Returns
    -------
    tuple of Path
        The file written.
    """
    from scipy.io import savemat

    arrays: dict[str, Any] = dict(_numeric(system, "mat"))
    arrays.update(dof=_cell(system.dof), inputs=_cell(system.inputs),
                  sizes=np.array([[system.n, system.p, system.m]], dtype=float),
                  method=system.method)
    with _open_for_writing(path, "mat") as fh:
        savemat(fh, arrays, format="5", oned_as="row")
    return (Path(path),)


def _csv_entry(value: Any, symbolic: bool) -> str:
    return str(value) if symbolic else repr(float(value))


def write_csv(system: LinearSystem, path: str | Path) -> tuple[Path, ...]:
    """Write ``M.csv``, ``B.csv``, ``C.csv``, ``Kh.csv``, ``Bh.csv`` into the directory `path`.

    The directory is created if needed.  Each file has the matrix name in its
    top-left cell, the column names in its first row and the row names in its
    first column (module docstring); numeric entries read back to the same
    doubles, symbolic ones are formulas.

    Returns
    -------
    tuple of Path
        The five files, in C-1 order.
    """
    directory = Path(path)
    try:
        directory.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise InputError(f"{path}: cannot make the directory for the CSV files "
                         f"({exc.strerror or exc}); CSV export writes one file per matrix "
                         "into a directory") from None
    written = []
    for name in MATRIX_KEYS:
        mat = system.matrix(name)
        cols = system.dof if name in SQUARE_KEYS else system.inputs
        target = directory / f"{name}.csv"
        try:
            with open(target, "w", encoding="utf-8", newline="") as fh:
                out = csv.writer(fh, lineterminator="\n")
                out.writerow([name, *cols])
                for i, row in enumerate(system.dof):
                    out.writerow([row, *(_csv_entry(mat[i, j], system.symbolic)
                                         for j in range(len(cols)))])
        except OSError as exc:
            raise InputError(f"{target}: cannot write ({exc.strerror or exc})") from None
        written.append(target)
    return tuple(written)


#: Export format -> writer(system, path) returning the files written.
EXPORTS: dict[str, Callable[[Any, str | Path], tuple[Path, ...]]] = {
    "npz": write_npz,
    "mat": write_mat,
    "csv": write_csv,
}


def write_export(system: LinearSystem, fmt: str, path: str | Path) -> tuple[Path, ...]:
    """Write `system` in export format `fmt` (``"npz"``, ``"mat"`` or ``"csv"``) at `path`."""
    if fmt not in EXPORTS:
        raise InputError(f"format: expected one of {', '.join(EXPORTS)}, got {fmt!r}")
    return EXPORTS[fmt](system, path)
