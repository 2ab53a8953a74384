"""The files of :mod:`ridecomfort.io.exports` read back, and the same formats from other tools.

``ridecomfort check --against PATH`` reads them through
:func:`ridecomfort.io.matrixfile.read_matrices`.  It accepts, besides the
files :mod:`ridecomfort.io.exports` writes:

- a ``.npz`` or ``.mat`` file with any of the keys of a matrices file
  (:mod:`ridecomfort.io.matrixfile`); a MATLAB file's names may be a cell array
  of char vectors or a char matrix (rows padded with blanks).  Object arrays
  and pickles are refused (``allow_pickle=False``); every array's header (shape,
  type) is read and checked before its data; a MATLAB file is read by the
  bounded reader :mod:`ridecomfort.io.matlab` (scipy's ``loadmat`` can crash on a
  broken file), its compressed variables inflated at most
  :data:`MAX_INFLATED_BYTES`; MATLAB format 4 and v7.3 (HDF5) are refused with
  the option to save them readably (``save -v7``);
- a single CSV file of one matrix, laid out as above, or plain numbers
  without names (rows and columns then in the vehicle's order), e.g. from
  MATLAB's ``writematrix``.  The matrix is named by the top-left cell, or by
  the file name (``C.csv``, ``kh.csv``); ``,``, ``;`` or tab separate the cells
  (the first of them found in the first line), a UTF-8 byte-order mark is
  skipped, lines starting with ``#`` are comments, ``...`` marks an entry not
  given, and an empty cell is an error (write 0);
- a directory holding some of ``M.csv`` ... ``Bh.csv``; rows (and columns)
  may come in another order in each file, as long as they name the same DOF.
"""

from __future__ import annotations

import csv
import io
import re
import zipfile
import zlib
from pathlib import Path
from typing import Any

import numpy as np

from ..exceptions import InputError
from .matrixfile import MATRIX_KEYS, MAX_DIMENSION, MAX_FILE_BYTES, read_capped
from .matrixtype import SQUARE_KEYS

__all__ = [
    "npz_matrices",
    "mat_matrices",
    "csv_matrices",
    "csv_directory_matrices",
    "MAX_INFLATED_BYTES",
]

#: Most bytes a compressed MATLAB file may inflate to.
MAX_INFLATED_BYTES = 50_000_000
#: Most arrays (variables) read from one .npz or .mat file.
MAX_ARRAYS = 32
#: Longest name (DOF, input) or text read from a binary file, in characters.
MAX_NAME_CHARS = 10_000

_NAME_KEYS = ("dof", "inputs")
_TEXT_KEYS = ("method", "source", "note")


# -- checks shared by the binary formats ------------------------------------------------


def _reason(exc: BaseException, limit: int = 160) -> str:
    """An exception's message for an error line, cut to `limit` characters."""
    text = " ".join(str(exc).split()) or exc.__class__.__name__
    return text if len(text) <= limit else text[:limit - 3] + "..."


def _check_numeric(source: str, key: str, shape: tuple[int, ...], kind: str) -> None:
    if kind == "O":
        raise InputError(f"{source}: {key}: an object array; refused (reading it would need "
                         "pickle): save numbers as a float array")
    if kind == "c":
        raise InputError(f"{source}: {key}: complex numbers; the matrices are real")
    if kind not in "fiu":
        raise InputError(f"{source}: {key}: expected an array of numbers, got dtype kind "
                         f"{kind!r}")
    if len(shape) != 2:
        raise InputError(f"{source}: {key}: expected a 2-D array, got shape {shape}")
    if max(shape) > MAX_DIMENSION or min(shape) < 1:
        raise InputError(f"{source}: {key}: shape {shape}; each side must be 1 to "
                         f"{MAX_DIMENSION}")


def _rows(array: np.ndarray) -> list[list[Any]]:
    """Python numbers (float, or int for integer arrays) by rows."""
    if array.dtype.kind == "f":
        array = array.astype(float)
    return array.tolist()


# -- .npz --------------------------------------------------------------------------------


def _npz_header(fp, source: str, key: str) -> tuple[tuple[int, ...], np.dtype]:
    fmt = np.lib.format
    try:
        version = fmt.read_magic(fp)
        if version == (1, 0):
            shape, _, dtype = fmt.read_array_header_1_0(fp)
        elif version == (2, 0):
            shape, _, dtype = fmt.read_array_header_2_0(fp)
        else:
            raise ValueError(f"array format version {version} is not read")
    except ValueError as exc:
        raise InputError(f"{source}: {key}: not a readable .npy array ({_reason(exc)})") from None
    return tuple(shape), dtype


def _check_npz_array(source: str, key: str, shape: tuple[int, ...], dtype: np.dtype) -> None:
    kind = dtype.kind
    if key in MATRIX_KEYS:
        _check_numeric(source, key, shape, kind)
    elif key in _NAME_KEYS:
        if kind not in "US" or len(shape) != 1 or shape[0] > MAX_DIMENSION:
            raise InputError(f"{source}: {key}: expected a 1-D array of strings, got dtype "
                             f"{dtype.str!r} and shape {shape}")
    elif key in _TEXT_KEYS:
        if kind not in "US" or shape != ():
            raise InputError(f"{source}: {key}: expected a string, got dtype {dtype.str!r} "
                             f"and shape {shape}")
    elif key == "sizes":
        if kind not in "iu" or shape != (3,):
            raise InputError(f"{source}: sizes: expected 3 integers n, p, m, got dtype "
                             f"{dtype.str!r} and shape {shape}")
    elif key == "symbolic":
        if kind != "b" or shape != ():
            raise InputError(f"{source}: symbolic: expected a 0-d bool, got dtype "
                             f"{dtype.str!r} and shape {shape}")
    if kind in "US" and dtype.itemsize > 4 * MAX_NAME_CHARS:
        raise InputError(f"{source}: {key}: strings of more than {MAX_NAME_CHARS} characters")


def _text_value(value: Any, source: str, key: str) -> str:
    if isinstance(value, bytes):
        try:
            return value.decode("utf-8")
        except UnicodeDecodeError:
            raise InputError(f"{source}: {key}: not UTF-8 text") from None
    return str(value)


def npz_matrices(data: bytes, *, source: str, stem: str = "") -> dict[str, Any]:
    """The keys of a matrices file from the bytes of a ``.npz`` archive.

    Each array's header is read and checked (shape, dtype: numbers for the
    matrices, strings for the names, no objects) before its data; the data is
    read with ``allow_pickle=False``.  Unknown keys are passed on to be
    refused by name.
    """
    try:
        archive = zipfile.ZipFile(io.BytesIO(data))
    except (zipfile.BadZipFile, ValueError, NotImplementedError, RuntimeError, OSError) as exc:
        raise InputError(f"{source}: not a .npz (zip) archive ({_reason(exc)})") from None
    out: dict[str, Any] = {}
    with archive:
        infos = archive.infolist()
        if len(infos) > MAX_ARRAYS:
            raise InputError(f"{source}: holds {len(infos)} arrays, at most {MAX_ARRAYS} read")
        for info in infos:
            if not info.filename.endswith(".npy") or info.is_dir():
                raise InputError(f"{source}: {info.filename}: not a .npy array")
            key = info.filename[:-4]
            if key in out:
                raise InputError(f"{source}: {key}: given twice")
            known = key in MATRIX_KEYS or key in (*_NAME_KEYS, *_TEXT_KEYS, "sizes",
                                                    "symbolic")
            if not known:
                out[key] = None  # refused by name with the keys that are read
                continue
            try:
                with archive.open(info) as fp:  # the header first: shape and type
                    shape, dtype = _npz_header(fp, source, key)
                _check_npz_array(source, key, shape, dtype)
                with archive.open(info) as fp:  # then the data, as large as the header says
                    array = np.lib.format.read_array(fp, allow_pickle=False)
            except InputError:
                raise
            except (zipfile.BadZipFile, zlib.error, OSError, EOFError, ValueError,
                    NotImplementedError, RuntimeError) as exc:
                raise InputError(f"{source}: {key}: cannot be read ({_reason(exc)})") from None
            out[key] = _npz_value(array, key, source)
    return out


def _npz_value(array: np.ndarray, key: str, source: str) -> Any:
    if key in MATRIX_KEYS:
        return _rows(array)
    if key in _NAME_KEYS:
        return [_text_value(v, source, f"{key}[{i + 1}]") for i, v in enumerate(array.tolist())]
    if key in _TEXT_KEYS:
        return _text_value(array.item(), source, key)
    if key == "sizes":
        n, p, m = (int(v) for v in array.tolist())
        return {"n": n, "p": p, "m": m}
    return bool(array.item())


# -- .mat --------------------------------------------------------------------------------

_MAT_NUMERIC = {"double", "single", "int8", "uint8", "int16", "uint16", "int32", "uint32",
                "int64", "uint64", "sparse"}


def _mat_names(var, source: str) -> list[str]:
    """A cell array of char vectors, or a char matrix (rows padded with blanks), as names."""
    key = var.name
    if var.cls == "char":
        return [row.rstrip() for row in var.value]
    if var.cls != "cell" or len(var.shape) != 2 or min(var.shape) > 1:
        hint = " (a MATLAB string array: save the names as a cell array of char vectors, " \
            "{'body.z', ...})" if var.cls in ("opaque", "object") else ""
        raise InputError(f"{source}: {key}: expected a 1 x n cell array of char vectors, got "
                         f"class {var.cls} of size {'x'.join(map(str, var.shape))}{hint}")
    names = []
    for i, item in enumerate(var.value, start=1):
        if item.cls != "char" or len(item.value) > 1:
            raise InputError(f"{source}: {key}{{{i}}}: expected a char vector, got class "
                             f"{item.cls}")
        names.append(item.value[0] if item.value else "")
    return names


def mat_matrices(data: bytes, *, source: str, stem: str = "") -> dict[str, Any]:
    """The keys of a matrices file from the bytes of a MATLAB ``.mat`` file (v6 or v7).

    Read by :func:`ridecomfort.io.matlab.read_mat5` (bounded, and never
    :func:`scipy.io.loadmat`, which can crash on a broken file); compressed
    variables inflate at most :data:`MAX_INFLATED_BYTES`.  Structs, objects,
    function handles, MATLAB string arrays and complex values are refused.
    """
    from .matlab import read_mat5

    out: dict[str, Any] = {}
    for var in read_mat5(data, source=source, max_inflated=MAX_INFLATED_BYTES):
        key = var.name
        if key in out:
            raise InputError(f"{source}: {key}: given twice")
        if key in MATRIX_KEYS:
            if var.cls not in _MAT_NUMERIC:
                raise InputError(f"{source}: {key}: expected a numeric matrix, got class "
                                 f"{var.cls}")
            _check_numeric(source, key, tuple(var.shape), "f")
            out[key] = _rows(var.value)
        elif key in _NAME_KEYS:
            out[key] = _mat_names(var, source)
        elif key in _TEXT_KEYS:
            if var.cls != "char":
                raise InputError(f"{source}: {key}: expected a char vector, got class {var.cls}")
            out[key] = " ".join(var.value)
        elif key == "sizes":
            flat = var.value.ravel().tolist() if var.cls in _MAT_NUMERIC else []
            if len(flat) != 3 or any(v != int(v) for v in flat):
                raise InputError(f"{source}: sizes: expected [n p m], got class {var.cls} of "
                                 f"size {'x'.join(map(str, var.shape))}")
            out[key] = dict(zip("npm", (int(v) for v in flat), strict=True))
        elif key == "symbolic":
            if var.cls != "logical" or var.value.size != 1:
                raise InputError(f"{source}: symbolic: expected true or false, got class "
                                 f"{var.cls}")
            out[key] = bool(var.value.ravel()[0])
        else:
            out[key] = None  # refused by name with the keys that are read
    return out


# -- CSV ---------------------------------------------------------------------------------

#: File names (without .csv, in any case) and the matrix they hold.
_CSV_NAMES = {k.lower(): k for k in MATRIX_KEYS}
_PLAIN_NUMBER = re.compile(r"[+-]?(\d+\.?\d*|\.\d+)([eE][+-]?\d+)?")
_NON_FINITE = {"nan", "+nan", "-nan", "inf", "+inf", "-inf", "infinity", "+infinity",
               "-infinity"}


def _cells(text: str, source: str) -> list[list[str]]:
    lines = [ln for ln in text.splitlines() if ln.strip() and not ln.lstrip().startswith("#")]
    if not lines:
        raise InputError(f"{source}: no rows: expected a CSV table of one matrix")
    delimiter = next((d for d in ",;\t" if d in lines[0]), ",")
    try:
        rows = list(csv.reader(lines, delimiter=delimiter, strict=True))
    except csv.Error as exc:
        raise InputError(f"{source}: not valid CSV ({_reason(exc)})") from None
    return [[cell.strip() for cell in row] for row in rows]


def _csv_value(cell: str) -> Any:
    if cell.lower() in _NON_FINITE:
        return float(cell.lower().replace("infinity", "inf"))
    return cell


def _csv_table(data: bytes, source: str, stem: str
               ) -> tuple[str, list[list[Any]], list[str] | None, list[str] | None]:
    """(matrix name, rows of entries, row names, column names) of one CSV file."""
    try:
        text = data.decode("utf-8-sig")
    except UnicodeDecodeError as exc:
        raise InputError(f"{source}: cannot read the CSV file (UnicodeDecodeError: "
                         f"{exc})") from None
    rows = _cells(text, source)
    widths = sorted({len(r) for r in rows})
    if len(widths) > 1:
        raise InputError(f"{source}: rows of {', '.join(map(str, widths[:-1]))} and "
                         f"{widths[-1]} cells; every row must have as many as the first "
                         f"({len(rows[0])})")
    if len(rows) > MAX_DIMENSION + 1 or widths[0] > MAX_DIMENSION + 1:
        raise InputError(f"{source}: {len(rows)} rows of {widths[0]} cells, at most "
                         f"{MAX_DIMENSION} rows or columns read")
    from_stem = _CSV_NAMES.get(stem.lower())
    plain = all(_PLAIN_NUMBER.fullmatch(c) or c.lower() in _NON_FINITE for c in rows[0])
    if plain:  # numbers only: rows and columns in the vehicle's order
        name, row_names, col_names, body = from_stem, None, None, rows
    else:
        corner = rows[0][0]
        name = corner if corner in MATRIX_KEYS else from_stem
        if corner in MATRIX_KEYS and from_stem and from_stem != corner:
            raise InputError(f"{source}: the top-left cell names {corner}, the file name "
                             f"{from_stem}")
        col_names = rows[0][1:]
        body = [row[1:] for row in rows[1:]]
        row_names = [row[0] for row in rows[1:]]
        if not body:
            raise InputError(f"{source}: a header row and no matrix rows")
    if name is None:
        raise InputError(f"{source}: which matrix is this? Put M, B, C, Kh or Bh in the "
                         "top-left cell, or name the file C.csv (M.csv, ...)")
    entries = [[_csv_value(c) for c in row] for row in body]
    return name, entries, row_names, col_names


def _reorder_columns(name: str, entries, rows: list[str], cols: list[str], source: str):
    """Square matrices: the columns put in the order of the rows (same names, any order)."""
    if len(set(cols)) != len(cols):
        raise InputError(f"{source}: the columns of {name} name a DOF twice: {', '.join(cols)}")
    return _conform(entries, cols, rows, f"{source}: the columns of {name} are", rows=False,
                    cols=True, other="its rows are")


def csv_matrices(data: bytes, *, source: str, stem: str = "") -> dict[str, Any]:
    """The keys of a matrices file from one CSV file holding one matrix (module docstring)."""
    name, entries, rows, cols = _csv_table(data, source, stem)
    out: dict[str, Any] = {}
    if rows is not None:
        out["dof"] = rows
        if name in SQUARE_KEYS:
            entries = _reorder_columns(name, entries, rows, cols, source)
        else:
            out["inputs"] = cols
    out[name] = entries
    return out


def _conform(entries, have: list[str], want: list[str], what: str, *, rows: bool,
             cols: bool, other: str = "the first file has"):
    """Rows and/or columns named `have` put in the order `want` (the same names)."""
    if sorted(have) != sorted(want):
        raise InputError(f"{what} {', '.join(have)}; {other} {', '.join(want)}")
    if have == want:
        return entries
    index = [have.index(w) for w in want]
    if rows:
        entries = [entries[i] for i in index]
    if cols:
        entries = [[row[j] for j in index] for row in entries]
    return entries


def csv_directory_matrices(path: str | Path) -> dict[str, Any]:
    """The keys of a matrices file from a directory of ``M.csv`` ... ``Bh.csv``.

    Other files in the directory are left alone.  All files together are read
    at most :data:`~ridecomfort.io.matrixfile.MAX_FILE_BYTES`.  Files that name
    their rows may order them differently; they are put in the order of the
    first file (M, B, C, Kh, Bh order).
    """
    directory = Path(path)
    try:
        files = sorted((p for p in directory.iterdir()
                        if p.suffix.lower() == ".csv" and p.stem.lower() in _CSV_NAMES),
                       key=lambda p: MATRIX_KEYS.index(_CSV_NAMES[p.stem.lower()]))
    except OSError as exc:
        raise InputError(f"{path}: cannot read the directory ({exc.strerror or exc})") from None
    if not files:
        raise InputError(f"{path}: a directory without M.csv, B.csv, C.csv, Kh.csv or Bh.csv")
    seen = [_CSV_NAMES[p.stem.lower()] for p in files]
    twice = {k for k in seen if seen.count(k) > 1}
    if twice:
        raise InputError(f"{path}: more than one file for {', '.join(sorted(twice))} (names "
                         "differ only in case)")
    out: dict[str, Any] = {}
    budget = MAX_FILE_BYTES
    dof = inputs = None
    named = None
    for p in files:
        data = read_capped(p, limit=budget, what="CSV file")
        budget -= len(data)
        name, entries, rows, cols = _csv_table(data, str(p), p.stem)
        if named is None:
            named = rows is not None
        elif named != (rows is not None):
            raise InputError(f"{p}: names its rows and columns and {files[0].name} does not, or "
                             "the other way round: name them in all files or in none")
        if rows is not None:
            if name in SQUARE_KEYS:
                entries = _reorder_columns(name, entries, rows, cols, str(p))
            dof = dof or rows
            entries = _conform(entries, rows, dof, f"{p}: rows", rows=True,
                               cols=name in SQUARE_KEYS)
            if name not in SQUARE_KEYS:
                inputs = inputs or cols
                entries = _conform(entries, cols, inputs, f"{p}: columns", rows=False,
                                   cols=True)
        out[name] = entries
    if dof is not None:
        out["dof"] = dof
    if inputs is not None:
        out["inputs"] = inputs
    return out
