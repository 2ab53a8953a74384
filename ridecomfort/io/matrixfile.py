"""A file of matrices to check against: ``ridecomfort check --against MATRICES``.

The file is JSON or TOML (by extension ``.json`` / ``.toml``; any other name
is tried as JSON, then as TOML) with these keys, all optional but at least one
matrix::

    {
      "source": "paper eq. (5), transcribed as printed",   # free text
      "note": "...",                                        # free text
      "dof": ["body.z", "body.roll", "body.pitch"],         # names of the rows
      "inputs": ["h1L", "h1R", "h2L", "h2R"],               # names of Kh/Bh columns
      "M": [[...], ...], "B": [...], "C": [...],            # square, n_dof rows
      "Kh": [...], "Bh": [...]                              # n_dof rows, n_inputs columns
    }

of ``M q'' + B q' + C q = Kh h + Bh h'`` (C-1).  A matrix is a list of
rows; an entry is a number or a formula string in the restricted grammar of
:mod:`ridecomfort.io.formula` (``"2*(c1*a1 - c2*a2)"``, names of CONTRACT.md
section 6).  An entry that the source does not give (a printed ``...``) is
written ``"..."`` (or ``null`` in JSON): it is *missing*, not zero.

``dof`` names the rows (and the columns of M, B, C) in the file's order;
:func:`align` reorders the matrices to a vehicle's order with it.  Without
``dof`` the rows are taken to be in the vehicle's own order (CONTRACT.md section 4).

Every matrix is returned as a :class:`sympy.ImmutableMatrix`, also when all
its entries are numbers: numbers are kept exact (``0.1`` is 1/10, as in a
formula), so one type serves symbolic and numeric checks alike;
:meth:`MatrixFile.as_array` gives floats.  A missing entry is ``sympy.nan``
in the matrix and False in :meth:`MatrixFile.known`, so a comparison that
forgot the mask reports it as a disagreement, never as agreement.

Problems are reported together, one line each, starting with the key's path
with 1-based indices, as in vehicle files: ``C[2][3]: formula 'c1 ^ 2',
column 4: unexpected '^': use ** for powers``.
"""

from __future__ import annotations

import json
import re
import tomllib
from collections.abc import Collection, Mapping, Sequence
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any

from ..exceptions import FormulaError, InputError

__all__ = [
    "MatrixFile",
    "read_matrices",
    "loads_matrices",
    "matrices_from_dict",
    "align",
    "MATRIX_KEYS",
    "MISSING",
]

#: The matrices a file may hold, in C-1 order.
MATRIX_KEYS = ("M", "B", "C", "Kh", "Bh")
_SQUARE = ("M", "B", "C")
_TEXT_KEYS = ("source", "note")
_ALL_KEYS = (*MATRIX_KEYS, "dof", "inputs", *_TEXT_KEYS)

#: How an entry that the source does not give is written (JSON also takes null).
MISSING = "..."

#: Largest file read, in bytes.
MAX_FILE_BYTES = 10_000_000

_NUMBER = re.compile(r"[+-]?(\d+\.?\d*|\.\d+)([eE][+-]?\d+)?")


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


# -- reading -------------------------------------------------------------------


class _Literal(str):
    """The text of a number as written in the file (kept exact)."""


def _is_text(value: Any) -> bool:
    """A string from the file, not the text of a number."""
    return isinstance(value, str) and not isinstance(value, _Literal)


class _NonFinite:
    def __init__(self, text: str):
        self.text = text


def _json_pairs(pairs):
    out: dict = {}
    for k, v in pairs:
        if k in out:
            raise InputError(f"{k}: duplicate key")
        out[k] = v
    return out


def _parse_json(text: str):
    return json.loads(text, parse_float=_Literal, parse_int=_Literal,
                      parse_constant=_NonFinite, object_pairs_hook=_json_pairs)


def _parse_toml(text: str):
    return tomllib.loads(text, parse_float=lambda s: _Literal(s.replace("_", "")))


def loads_matrices(
    text: str,
    *,
    format: str = "json",
    symbols: Mapping[str, Any] | None = None,
    allowed_names: Collection[str] | None = None,
    source_name: str = "<string>",
) -> MatrixFile:
    """Read a matrices file from text; see :func:`read_matrices`.

    Parameters
    ----------
    text : str
    format : {"json", "toml", "auto"}
        ``"auto"`` tries JSON, then TOML.
    symbols, allowed_names
        Passed to :func:`~ridecomfort.io.formula.parse_formula` for every entry.
    source_name : str
        Named in syntax errors.
    """
    if format not in ("json", "toml", "auto"):
        raise InputError(f"format: expected 'json', 'toml' or 'auto', got {format!r}")
    data = None
    errors = []
    if format in ("json", "auto"):
        try:
            data = _parse_json(text)
        except InputError as exc:
            raise InputError(f"{source_name}: {exc}") from None
        except (json.JSONDecodeError, RecursionError) as exc:
            errors.append(f"not valid JSON: {exc}")
    if data is None and format in ("toml", "auto"):
        try:
            data = _parse_toml(text)
        except (tomllib.TOMLDecodeError, RecursionError) as exc:
            errors.append(f"not valid TOML: {exc}")
    if data is None:
        raise InputError(f"{source_name}: " + "; ".join(errors))
    return matrices_from_dict(data, symbols=symbols, allowed_names=allowed_names)


def read_matrices(
    path: str | Path,
    *,
    symbols: Mapping[str, Any] | None = None,
    allowed_names: Collection[str] | None = None,
) -> MatrixFile:
    """Read a file of matrices (JSON or TOML) to check against.

    Parameters
    ----------
    path : str or Path
        ``.json`` is read as JSON, ``.toml`` as TOML, anything else as JSON
        and then TOML.  The format is in the module docstring.
    symbols : mapping of str to sympy.Symbol, optional
        Symbols to use for the names in formulas (e.g. the vehicle's).
    allowed_names : collection of str, optional
        The only names formulas may use (default: any name, or the keys of
        `symbols` when that is given).

    Returns
    -------
    MatrixFile

    Raises
    ------
    InputError
        The file cannot be read, is not valid JSON/TOML, or breaks a rule; one
        line per problem, each starting with the key's path (``C[2][3]: ...``).
    """
    p = Path(path)
    try:
        size = p.stat().st_size
        if size > MAX_FILE_BYTES:
            raise InputError(f"{path}: file of {size} bytes, at most {MAX_FILE_BYTES} read")
        text = p.read_text(encoding="utf-8")
    except (OSError, UnicodeDecodeError) as exc:
        raise InputError(f"{path}: cannot read the matrices file ({exc.__class__.__name__}: "
                         f"{getattr(exc, 'strerror', None) or exc})") from None
    fmt = {".json": "json", ".toml": "toml"}.get(p.suffix.lower(), "auto")
    mf = loads_matrices(text, format=fmt, symbols=symbols, allowed_names=allowed_names,
                        source_name=str(path))
    return replace(mf, path=str(path))


def _kind(value: Any) -> str:
    if value is None:
        return "null"
    if isinstance(value, bool):
        return str(value).lower()
    if isinstance(value, _NonFinite):
        return value.text
    if isinstance(value, (_Literal, int, float)):
        return f"number {value}"
    if isinstance(value, str):
        return f"string {value[:40]!r}"
    if isinstance(value, Mapping):
        return "a table"
    if isinstance(value, (list, tuple)):
        return "a list"
    return type(value).__name__


class _Reader:
    def __init__(self, symbols, allowed_names):
        self.symbols = symbols
        self.allowed = allowed_names
        self.problems: list[str] = []

    def fail(self, where: str, message: str) -> None:
        self.problems.append(f"{where}: {message}")

    def entry(self, where: str, value: Any):
        """An entry's sympy value, or None when it is missing; records problems."""
        import sympy

        from .formula import parse_formula

        if value is None or (_is_text(value) and value.strip() == MISSING):
            return None
        if isinstance(value, bool) or isinstance(value, _NonFinite):
            self.fail(where, f"expected a finite number or a formula string, got {_kind(value)}")
            return sympy.nan
        if isinstance(value, float):  # from a mapping built in Python
            value = _Literal(repr(value))
        if isinstance(value, int) and not isinstance(value, bool):
            if value.bit_length() > 4096:
                self.fail(where, "number too large: more than 4096 bits")
                return sympy.nan
            return sympy.Integer(value)
        if isinstance(value, _Literal):
            if not _NUMBER.fullmatch(value):
                self.fail(where, f"expected a finite number, got {value}")
                return sympy.nan
        elif not isinstance(value, str):
            self.fail(where, f"expected a number or a formula string, got {_kind(value)}")
            return sympy.nan
        try:
            return parse_formula(str(value), symbols=self.symbols,
                                 allowed_names=self.allowed)
        except FormulaError as exc:
            self.fail(where, str(exc))
            return sympy.nan

    def matrix(self, key: str, raw: Any):
        """(ImmutableMatrix, missing set), or None after recording a problem."""
        import sympy

        if not isinstance(raw, list) or not raw:
            got = "an empty list" if isinstance(raw, list) else _kind(raw)
            self.fail(key, f"expected a non-empty list of rows, got {got}")
            return None
        width = None
        ok = True
        for r, row in enumerate(raw, start=1):
            if not isinstance(row, list) or not row:
                got = "an empty list" if isinstance(row, list) else _kind(row)
                self.fail(f"{key}[{r}]", f"expected a non-empty list of entries, got {got}")
                ok = False
                continue
            if width is None:
                width = len(row)
            elif len(row) != width:
                self.fail(f"{key}[{r}]", f"has {len(row)} entries, row 1 has {width}")
                ok = False
        if not ok:
            return None
        if key in _SQUARE and len(raw) != width:
            self.fail(key, f"must be square, got {len(raw)} rows of {width} entries")
            return None
        rows = []
        missing = set()
        for r, row in enumerate(raw):
            out_row = []
            for c, value in enumerate(row):
                e = self.entry(f"{key}[{r + 1}][{c + 1}]", value)
                if e is None:
                    missing.add((r, c))
                    e = sympy.nan
                out_row.append(e)
            rows.append(out_row)
        return sympy.ImmutableMatrix(rows), frozenset(missing)

    def names(self, key: str, raw: Any, count: int | None, what: str) -> tuple[str, ...] | None:
        if not isinstance(raw, list):
            self.fail(key, f"expected a list of names, got {_kind(raw)}")
            return None
        seen: dict[str, int] = {}
        ok = True
        for i, name in enumerate(raw, start=1):
            if not _is_text(name) or not name.strip():
                self.fail(f"{key}[{i}]", f"expected a non-empty string, got {_kind(name)}")
                ok = False
            elif name in seen:
                self.fail(f"{key}[{i}]", f"duplicate name {name!r} (also {key}[{seen[name]}])")
                ok = False
            else:
                seen[name] = i
        if ok and count is not None and len(raw) != count:
            self.fail(key, f"has {len(raw)} names, {what} {count}")
            ok = False
        return tuple(raw) if ok else None


def matrices_from_dict(
    data: Mapping[str, Any],
    *,
    symbols: Mapping[str, Any] | None = None,
    allowed_names: Collection[str] | None = None,
) -> MatrixFile:
    """Validate a mapping with the keys of a matrices file into a MatrixFile.

    Entries may be numbers (int, float: a float is read from its shortest
    decimal form, ``0.1`` as 1/10), formula strings, ``"..."`` or None
    (missing).  See :func:`read_matrices`.
    """
    if not isinstance(data, Mapping):
        raise InputError(f"matrices file: expected a table of keys, got {_kind(data)}")
    rd = _Reader(symbols, allowed_names)
    for key in data:
        if key not in _ALL_KEYS:
            rd.fail(str(key), f"unknown key; expected {', '.join(_ALL_KEYS)}")
    found = {}
    missing = {}
    for key in MATRIX_KEYS:
        if key in data:
            got = rd.matrix(key, data[key])
            if got is not None:
                found[key], missing[key] = got
    if not any(k in data for k in MATRIX_KEYS):
        rd.fail("matrices file", f"no matrix given; expected at least one of "
                f"{', '.join(MATRIX_KEYS)}")

    n_dof = None
    first = None
    for key, mat in found.items():
        if n_dof is None:
            n_dof, first = mat.shape[0], key
        elif mat.shape[0] != n_dof:
            rd.fail(key, f"has {mat.shape[0]} rows, {first} has {n_dof}")
    if "Kh" in found and "Bh" in found and found["Kh"].shape[1] != found["Bh"].shape[1]:
        rd.fail("Bh", f"has {found['Bh'].shape[1]} columns, Kh has {found['Kh'].shape[1]}")

    dof = inputs = None
    if "dof" in data:
        dof = rd.names("dof", data["dof"], n_dof, "the matrices have rows:")
    if "inputs" in data:
        road = [k for k in ("Kh", "Bh") if k in data]
        if not road:
            rd.fail("inputs", "names the columns of Kh and Bh, but neither is given")
        n_in = found[road[0]].shape[1] if road and road[0] in found else None
        inputs = rd.names("inputs", data["inputs"], n_in, f"{road[0] if road else 'Kh'} has "
                          "columns:")
    texts = {}
    for key in _TEXT_KEYS:
        if key in data:
            if _is_text(data[key]):
                texts[key] = str(data[key])
            else:
                rd.fail(key, f"expected a string, got {_kind(data[key])}")
    if rd.problems:
        raise InputError("\n".join(rd.problems))
    return MatrixFile(**found, dof=dof, inputs=inputs, missing=missing, **texts)


# -- reordering ----------------------------------------------------------------


def _permutation(have: tuple[str, ...], want: Sequence[str], key: str, what: str) -> list[int]:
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
        rows = _permutation(matrix_file.dof, dof, "dof", "DOF")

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
                cols = _permutation(matrix_file.inputs, inputs, "inputs", "inputs")
        new_inputs = inputs

    out: dict[str, Any] = {}
    missing: dict[str, frozenset[tuple[int, int]]] = {}
    for key in matrix_file.given:
        mat = matrix_file.matrix(key)
        cidx = rows if key in _SQUARE else cols
        out[key] = sympy.ImmutableMatrix(
            [[mat[r, c] for c in cidx] for r in rows])
        old = matrix_file.missing.get(key, frozenset())
        missing[key] = frozenset((i, j) for i, r in enumerate(rows)
                                 for j, c in enumerate(cidx) if (r, c) in old)
    return replace(matrix_file, **out, dof=dof, inputs=new_inputs, missing=missing)
