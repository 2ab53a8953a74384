"""A file of matrices to check against: ``ridecomfort check --against MATRICES``.

The matrices of ``M q'' + B q' + C q = Kh h + Bh h'`` (C-1) from a paper, from
another program or from this one, in any of these formats:

=========  ==================================  =======================================
format     recognised by                       read by
=========  ==================================  =======================================
JSON       ``.json``                           this module (the keys below)
TOML       ``.toml``                           this module (the keys below)
LaTeX      ``.tex``, ``.latex``                :mod:`ridecomfort.io.latex`
CSV        ``.csv``, or a directory of them    :mod:`ridecomfort.io.exports`
NumPy      ``.npz``                            :mod:`ridecomfort.io.exports`
MATLAB     ``.mat`` (v6, v7; not v4, v7.3)      :mod:`ridecomfort.io.exports`
=========  ==================================  =======================================

Any other name is recognised by its content: a zip archive is ``.npz``, a
``MATLAB`` header is ``.mat``, ``\begin{`` is LaTeX, else JSON and then TOML.
Every format arrives at the same keys, all optional but at least one matrix::

    {
      "source": "paper eq. (5), transcribed as printed",   # free text
      "note": "...",                                        # free text
      "dof": ["body.z", "body.roll", "body.pitch"],         # names of the rows
      "inputs": ["h1L", "h1R", "h2L", "h2R"],               # names of Kh/Bh columns
      "M": [[...], ...], "B": [...], "C": [...],            # square, n_dof rows
      "Kh": [...], "Bh": [...],                             # n_dof rows, n_inputs columns
      "method": "formal", "symbolic": false,                # as ridecomfort matrices
      "sizes": {"n": 0, "p": 3, "m": 0}                     #   --format json writes them
    }

so the output of ``ridecomfort matrices --format json`` reads back as it is.
A matrix is a list of rows; an entry is a number or a formula string in the
restricted grammar of :mod:`ridecomfort.io.formula` (``"2*(c1*a1 - c2*a2)"``,
names of CONTRACT.md section 6).  An entry that the source does not give (a
printed ``...``) is written ``"..."`` (or ``null`` in JSON): it is *missing*,
not zero.  The report of ``ridecomfort check --format json`` lists
disagreements, not matrices: it is refused with a message saying so.

``dof`` names the rows (and the columns of M, B, C) in the file's order;
:func:`align` reorders the matrices to a vehicle's order with it.  Without
``dof`` the rows are taken to be in the vehicle's own order (CONTRACT.md section 4).

Every matrix is returned as a :class:`sympy.ImmutableMatrix`, also when all
its entries are numbers: numbers are kept exact (``0.1`` is 1/10, as in a
formula; a binary double is read from its shortest decimal form), so one type
serves symbolic and numeric checks alike; :meth:`MatrixFile.as_array` gives
floats.  A missing entry is ``sympy.nan`` in the matrix and False in
:meth:`MatrixFile.known`, so a comparison that forgot the mask reports it as
a disagreement, never as agreement.

Limits (issue 12: a hostile file gives one clear error, in bounded time and memory)
    ==========================  ========================================================
    :data:`MAX_FILE_BYTES`      10 MB read at most, of a file, a device or a pipe: at
                                most that many bytes plus one are read, whatever the
                                file system says the size is
    :data:`MAX_NESTING`         16 levels of brackets in JSON or TOML, counted before
                                the parser runs (a matrices file needs 3)
    :data:`MAX_DIMENSION`       1000 rows or columns of a matrix
    :data:`MAX_ENTRIES`         100000 entries in all
    :data:`MAX_FILE_TERMS`      50000 terms in all once the formulas are expanded
    formulas                    the limits of :mod:`ridecomfort.io.formula`
    :data:`MAX_PROBLEMS`        20 problems listed, then how many more there are
    ==========================  ========================================================

Shapes are checked before any entry is parsed: against each other and, when
the caller gives the DOF (and input) names the matrices must describe,
against those, so a wrong-size matrix is refused at once.  A file in which
every entry is ``"..."`` gives nothing to compare and is refused.

Problems are reported together, one line each, starting with the key's path
with 1-based indices, as in vehicle files: ``C[2][3]: formula 'c1 ^ 2',
column 4: unexpected '^': use ** for powers``.
"""

from __future__ import annotations

import json
import re
import tomllib
from collections.abc import Callable, Collection, Mapping, Sequence
from dataclasses import dataclass, field, replace
from decimal import Decimal
from pathlib import Path
from typing import Any

from ..exceptions import FormulaError, InputError
from .names import MATRIX_NAMES

__all__ = [
    "MatrixFile",
    "read_matrices",
    "loads_matrices",
    "matrices_from_dict",
    "align",
    "read_capped",
    "MATRIX_KEYS",
    "MISSING",
    "FORMATS",
    "MAX_FILE_BYTES",
    "MAX_NESTING",
    "MAX_DIMENSION",
    "MAX_ENTRIES",
    "MAX_FILE_TERMS",
    "MAX_PROBLEMS",
]

#: The matrices a file may hold, in C-1 order.
MATRIX_KEYS = MATRIX_NAMES
_SQUARE = ("M", "B", "C")
_TEXT_KEYS = ("source", "note")
_INFO_KEYS = ("method", "symbolic", "sizes")
_ALL_KEYS = (*MATRIX_KEYS, "dof", "inputs", *_TEXT_KEYS, *_INFO_KEYS)

#: How an entry that the source does not give is written (JSON also takes null).
MISSING = "..."

#: Largest file read, in bytes.
MAX_FILE_BYTES = 10_000_000
#: Deepest nesting of brackets and braces in a JSON or TOML file.
MAX_NESTING = 16
#: Most rows or columns of one matrix.
MAX_DIMENSION = 1000
#: Most entries in a file, all matrices together.
MAX_ENTRIES = 100_000
#: Most terms of the expanded formulas of a file, all entries together.
MAX_FILE_TERMS = 50_000
#: Most problems listed in one error (the rest are counted).
MAX_PROBLEMS = 20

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


# -- reading: the raw keys --------------------------------------------------------------


def _is_text(value: Any) -> bool:
    """A string from the file (numbers arrive as Decimal, int or float)."""
    return isinstance(value, str)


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


#: Strings and comments (skipped), and the brackets that nest, in JSON and TOML text.
_NESTING_TOKENS = re.compile(
    r'"""[\s\S]*?"""' r"|'''[\s\S]*?'''" r'|"(?:[^"\\\n]|\\.)*"' r"|'[^'\n]*'|#[^\n]*|[\[\]{}]")


def _check_nesting(text: str, source: str) -> None:
    """Refuse brackets nested deeper than MAX_NESTING before a recursive parser sees them."""
    depth = 0
    for match in _NESTING_TOKENS.finditer(text):
        ch = match.group()
        if ch in "[{":
            depth += 1
            if depth > MAX_NESTING:
                line = text.count("\n", 0, match.start()) + 1
                raise InputError(f"{source}: brackets nested deeper than {MAX_NESTING} levels "
                                 f"(line {line}); a matrices file needs 3")
        elif ch in "]}":
            depth = max(depth - 1, 0)


def _parse_json(text: str):
    # numbers as Decimal: exact, with no digit limit, and at C speed (a str subclass
    # would be 20 times slower on a 10 MB file)
    return json.loads(text, parse_float=Decimal, parse_int=Decimal,
                      parse_constant=_NonFinite, object_pairs_hook=_json_pairs)


def _parse_toml(text: str):
    return tomllib.loads(text, parse_float=Decimal)


def _text(data: bytes, source: str) -> str:
    try:
        return data.decode("utf-8")
    except UnicodeDecodeError as exc:
        raise InputError(f"{source}: cannot read the matrices file (UnicodeDecodeError: "
                         f"{exc})") from None


def _json_or_toml(text: str, fmt: str, source: str) -> tuple[Any, str]:
    """The parsed document and the format it was read as."""
    _check_nesting(text, source)
    errors = []
    if fmt in ("json", "auto"):
        try:
            return _parse_json(text), "json"
        except InputError as exc:
            raise InputError(f"{source}: {exc}") from None
        except (json.JSONDecodeError, RecursionError) as exc:
            errors.append(f"not valid JSON: {exc}")
    if fmt in ("toml", "auto"):
        try:
            return _parse_toml(text), "toml"
        except (tomllib.TOMLDecodeError, RecursionError) as exc:
            errors.append(f"not valid TOML: {exc}")
        except ValueError as exc:  # int() of a literal of more than 4300 digits
            reason = "a number with too many digits" if "digits" in str(exc) else str(exc)
            errors.append(f"not valid TOML: {reason}")
    raise InputError(f"{source}: " + "; ".join(errors))


def _read_text_format(fmt: str):
    def read(data: bytes, source: str, stem: str) -> tuple[Any, str]:
        return _json_or_toml(_text(data, source), fmt, source)

    return read


def _read_latex(data: bytes, source: str, stem: str) -> tuple[Any, str]:
    from .latex import latex_matrices

    return latex_matrices(_text(data, source), source=source, stem=stem), "latex"


def _read_export(fmt: str):
    def read(data: bytes, source: str, stem: str) -> tuple[Any, str]:
        from . import exports

        reader = {"csv": exports.csv_matrices, "npz": exports.npz_matrices,
                  "mat": exports.mat_matrices}[fmt]
        return reader(data, source=source, stem=stem), fmt

    return read


#: Format name -> reader of the raw bytes into the keys of a matrices file.
_READERS: dict[str, Callable[[bytes, str, str], tuple[Any, str]]] = {
    "json": _read_text_format("json"),
    "toml": _read_text_format("toml"),
    "auto": _read_text_format("auto"),
    "latex": _read_latex,
    "csv": _read_export("csv"),
    "npz": _read_export("npz"),
    "mat": _read_export("mat"),
}

#: File name endings and the format they are read as.
FORMATS = {".json": "json", ".toml": "toml", ".tex": "latex", ".latex": "latex", ".csv": "csv",
           ".npz": "npz", ".mat": "mat"}


def _sniff(data: bytes) -> str:
    """The format of a file whose name does not tell, from its first bytes."""
    if data.startswith(b"PK\x03\x04"):
        return "npz"
    if data.startswith(b"MATLAB"):
        return "mat"
    if b"\\begin{" in data:
        return "latex"
    return "auto"


def read_capped(path: str | Path, *, limit: int | None = None,
                what: str = "matrices file") -> bytes:
    """At most `limit` bytes of a file, a device or a pipe; more is an error.

    Reads ``limit + 1`` bytes at the most (default :data:`MAX_FILE_BYTES`),
    whatever the file system reports as its size, so a device that never ends
    (``/dev/zero``) or reports size 0 is refused as well as a large file.

    Raises
    ------
    InputError
        The file cannot be read, or holds more than `limit` bytes.
    """
    limit = MAX_FILE_BYTES if limit is None else limit
    try:
        with open(path, "rb") as fh:
            data = fh.read(limit + 1)
    except OSError as exc:
        raise InputError(f"{path}: cannot read the {what} ({exc.__class__.__name__}: "
                         f"{exc.strerror or exc})") from None
    if len(data) > limit:
        raise InputError(f"{path}: more than {limit} bytes, at most {limit} read")
    return data


def loads_matrices(
    text: str,
    *,
    format: str = "json",
    symbols: Mapping[str, Any] | None = None,
    allowed_names: Collection[str] | None = None,
    dof: Sequence[str] | None = None,
    inputs: Sequence[str] | None = None,
    source_name: str = "<string>",
) -> MatrixFile:
    """Read a matrices file from text; see :func:`read_matrices`.

    Parameters
    ----------
    text : str
    format : {"json", "toml", "auto", "latex", "csv"}
        ``"auto"`` tries JSON, then TOML.
    symbols, allowed_names, dof, inputs
        As for :func:`read_matrices`.
    source_name : str
        Named in syntax errors.
    """
    if format not in ("json", "toml", "auto", "latex", "csv"):
        raise InputError(f"format: expected 'json', 'toml', 'auto', 'latex' or 'csv', got "
                         f"{format!r}")
    data, fmt = _READERS[format](text.encode("utf-8"), source_name, "")
    mf = matrices_from_dict(data, symbols=symbols, allowed_names=allowed_names, dof=dof,
                            inputs=inputs, source=source_name)
    return replace(mf, format=fmt)


def read_matrices(
    path: str | Path,
    *,
    symbols: Mapping[str, Any] | None = None,
    allowed_names: Collection[str] | None = None,
    dof: Sequence[str] | None = None,
    inputs: Sequence[str] | None = None,
) -> MatrixFile:
    """Read a file of matrices to check against.

    Parameters
    ----------
    path : str or Path
        A file in one of the formats of the module docstring (by its ending,
        else by its content), or a directory of CSV files (``M.csv``, ...).
    symbols : mapping of str to sympy.Symbol, optional
        Symbols to use for the names in formulas (e.g. the vehicle's).
    allowed_names : collection of str, optional
        The only names formulas may use (default: any name, or the keys of
        `symbols` when that is given).  ``check --against`` passes the
        vehicle's symbols, so a typo is bad input, not a disagreement.
    dof, inputs : sequence of str, optional
        The DOF (and road input) names the matrices must describe, e.g. a
        vehicle's: the shapes, and the names the file gives, are checked
        against them before any entry is parsed.  The matrices are returned in
        the file's order all the same (:func:`align` reorders them).

    Returns
    -------
    MatrixFile

    Raises
    ------
    InputError
        The file cannot be read, is not valid in its format, is over a limit
        or breaks a rule; one line per problem, each starting with the key's
        path (``C[2][3]: ...``).

    Examples
    --------
    >>> from importlib.resources import files
    >>> mf = read_matrices(files("ridecomfort.examples") / "paper-eq5-printed-C.json")
    >>> mf.given, mf.dof
    (('C',), ('body.z', 'body.roll', 'body.pitch'))
    """
    if not str(path).strip():
        raise InputError("matrices file: an empty path")
    p = Path(path)
    if p.is_dir():
        from .exports import csv_directory_matrices

        data, fmt = csv_directory_matrices(p), "csv"
    else:
        raw = read_capped(p)
        fmt = FORMATS.get(p.suffix.lower()) or _sniff(raw)
        data, fmt = _READERS[fmt](raw, str(path), p.stem)
    mf = matrices_from_dict(data, symbols=symbols, allowed_names=allowed_names, dof=dof,
                            inputs=inputs, source=str(path))
    return replace(mf, path=str(path), format=fmt)


# -- validation -------------------------------------------------------------------------


def _kind(value: Any) -> str:
    if value is None:
        return "null"
    if isinstance(value, bool):
        return str(value).lower()
    if isinstance(value, _NonFinite):
        return value.text
    if isinstance(value, (Decimal, int, float)):
        return f"number {value}"
    if isinstance(value, str):
        return f"string {value[:40]!r}"
    if isinstance(value, Mapping):
        return "a table"
    if isinstance(value, (list, tuple)):
        return "a list"
    return type(value).__name__


class _Reader:
    """Collects the problems of one file while its parts are read."""

    def __init__(self, symbols, allowed_names):
        self.symbols = symbols
        if allowed_names is None and symbols is not None:
            allowed_names = symbols.keys()
        self.allowed = None if allowed_names is None else frozenset(allowed_names)
        self.problems: list[str] = []
        self.count = 0
        self.shape_problems = 0
        self.terms = 0

    def fail(self, where: str, message: str, *, shape: bool = False) -> None:
        self.count += 1
        self.shape_problems += shape
        if len(self.problems) < MAX_PROBLEMS:
            self.problems.append(f"{where}: {message}")

    def raise_problems(self) -> None:
        if self.count:
            lines = list(self.problems)
            if self.count > len(lines):
                lines.append(f"... and {self.count - len(lines)} more problems")
            raise InputError("\n".join(lines))

    def entry(self, where: str, value: Any):
        """An entry's sympy value, or None when it is missing; records problems."""
        import sympy

        from .formula import build, exact_number, parse_tree

        if value is None or (_is_text(value) and value.strip() == MISSING):
            return None
        if isinstance(value, bool) or isinstance(value, _NonFinite):
            self.fail(where, f"expected a finite number or a formula string, got {_kind(value)}")
            return sympy.nan
        number = None  # the text of a number, read exactly
        if isinstance(value, Decimal):  # JSON, TOML
            if not value.is_finite():
                shown = "nan" if value.is_nan() else "-inf" if value.is_signed() else "inf"
                self.fail(where, f"expected a finite number, got {shown}")
                return sympy.nan
            number = str(value)
        elif isinstance(value, float):  # from a mapping built in Python, or a binary file
            if value != value or abs(value) == float("inf"):
                self.fail(where, f"expected a finite number, got {value}")
                return sympy.nan
            number = repr(value)
        elif isinstance(value, int):
            if value.bit_length() > 4096:
                self.fail(where, "number too large: more than 4096 bits")
                return sympy.nan
            return sympy.Integer(value)
        elif _is_text(value):
            if not value.strip():
                self.fail(where, f"empty: write 0, or '{MISSING}' for an entry not given")
                return sympy.nan
            if _NUMBER.fullmatch(value.strip()):  # a number as text (CSV): read it directly
                number = value.strip()
        try:
            if number is not None:
                exact = exact_number(number)
                return sympy.Rational(exact.numerator, exact.denominator)
            if hasattr(value, "tree"):  # a LaTeX cell, read in its own notation
                tree, text = value.tree(self.allowed)
                if tree is None:
                    return None
            elif isinstance(value, str):
                text = value
                tree = parse_tree(text)
            else:
                self.fail(where, f"expected a number or a formula string, got {_kind(value)}")
                return sympy.nan
            expr, size = build(tree, text, symbols=self.symbols, allowed_names=self.allowed)
        except FormulaError as exc:
            self.fail(where, str(exc))
            return sympy.nan
        self.terms += size.terms
        return expr

    def shape(self, key: str, raw: Any) -> tuple[int, int] | None:
        """(rows, columns) of a list of rows, or None after recording a problem."""
        if not isinstance(raw, list) or not raw:
            got = "an empty list" if isinstance(raw, list) else _kind(raw)
            self.fail(key, f"expected a non-empty list of rows, got {got}", shape=True)
            return None
        if len(raw) > MAX_DIMENSION:
            self.fail(key, f"has {len(raw)} rows, at most {MAX_DIMENSION} read", shape=True)
            return None
        width = None
        ok = True
        for r, row in enumerate(raw, start=1):
            if not isinstance(row, list) or not row:
                got = "an empty list" if isinstance(row, list) else _kind(row)
                self.fail(f"{key}[{r}]", f"expected a non-empty list of entries, got {got}",
                          shape=True)
                ok = False
                continue
            if width is None:
                width = len(row)
            elif len(row) != width:
                self.fail(f"{key}[{r}]", f"has {len(row)} entries, row 1 has {width}", shape=True)
                ok = False
        if not ok:
            return None
        if width > MAX_DIMENSION:
            self.fail(key, f"has {width} columns, at most {MAX_DIMENSION} read", shape=True)
            return None
        if key in _SQUARE and len(raw) != width:
            self.fail(key, f"must be square, got {len(raw)} rows of {width} entries", shape=True)
            return None
        return len(raw), width

    def matrix(self, key: str, raw: list):
        """(ImmutableMatrix, missing set) of a list of rows whose shape is checked."""
        import sympy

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
        if len(raw) > MAX_DIMENSION:
            self.fail(key, f"has {len(raw)} names, at most {MAX_DIMENSION} read")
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
            self.fail(key, f"has {len(raw)} names, {what} {count}", shape=True)
            ok = False
        return tuple(str(n) for n in raw) if ok else None

    def against(self, key: str, have: tuple[str, ...] | None, count: int,
                want: Sequence[str], what: str) -> None:
        """Rows (or columns) named `have`, or `count` of them unnamed, against `want`."""
        want = tuple(want)
        if have is None:
            if count != len(want):
                if what == "DOF":
                    self.fail(key, f"has {count} rows, the vehicle has {len(want)} DOF "
                              f"({', '.join(want)}); add a 'dof' list to name the rows", shape=True)
                else:
                    self.fail(key, f"has {count} columns, the vehicle has {len(want)} inputs "
                              f"({', '.join(want)}); add an 'inputs' list to name them", shape=True)
            return
        try:
            _permutation(have, want, "dof" if what == "DOF" else "inputs", what)
        except InputError as exc:
            where, _, message = str(exc).partition(": ")
            self.fail(where, message, shape=True)

    def sizes(self, raw: Any, n_dof: int | None) -> tuple[int, int, int] | None:
        if not isinstance(raw, Mapping) or set(raw) != {"n", "p", "m"}:
            keys = f" with keys {', '.join(map(str, raw))}" if isinstance(raw, Mapping) else ""
            self.fail("sizes", f"expected a table of n, p and m, got {_kind(raw)}{keys}")
            return None
        out = []
        for k in ("n", "p", "m"):
            v = raw[k]
            if isinstance(v, Decimal) and v.is_finite() and v == v.to_integral_value() \
                    and abs(v) <= MAX_DIMENSION:
                v = int(v)
            if isinstance(v, bool) or not isinstance(v, int) or not 0 <= v <= MAX_DIMENSION:
                self.fail(f"sizes.{k}", f"expected a whole number >= 0, got {_kind(raw[k])}")
                return None
            out.append(v)
        if n_dof is not None and sum(out) != n_dof:
            self.fail("sizes", f"n + p + m = {sum(out)}, the matrices have {n_dof} rows")
            return None
        return tuple(out)


_REPORT_KEYS = {"agree", "mismatches"}


def matrices_from_dict(
    data: Any,
    *,
    symbols: Mapping[str, Any] | None = None,
    allowed_names: Collection[str] | None = None,
    dof: Sequence[str] | None = None,
    inputs: Sequence[str] | None = None,
    source: str = "matrices file",
) -> MatrixFile:
    """Validate a mapping with the keys of a matrices file into a MatrixFile.

    Entries may be numbers (int, float: a float is read from its shortest
    decimal form, ``0.1`` as 1/10), formula strings, ``"..."`` or None
    (missing).  The shapes (and, with `dof` and `inputs`, the sizes and names
    against a vehicle's) are checked before any entry is parsed.  See
    :func:`read_matrices`; `source` names the file in file-level errors.
    """
    if not isinstance(data, Mapping):
        if data is None:
            raise InputError(f"{source}: holds null, not a table of matrices; expected keys "
                             "such as \"C\": [[...], ...] (as 'ridecomfort matrices --format "
                             "json' writes)")
        raise InputError(f"{source}: expected a table of keys, got {_kind(data)}")
    if _REPORT_KEYS <= set(data) and not any(k in data for k in MATRIX_KEYS):
        raise InputError(f"{source}: is a report of 'ridecomfort check --format json', which "
                         "lists disagreements, not matrices; check against the output of "
                         "'ridecomfort matrices --format json' instead")
    rd = _Reader(symbols, allowed_names)
    for key in data:
        if key not in _ALL_KEYS:
            hint = " (here C is the stiffness matrix and B the damping matrix)" \
                if key == "K" else ""
            rd.fail(str(key), f"unknown key; expected {', '.join(_ALL_KEYS)}{hint}")

    # 1. shapes, names and sizes: no entry is parsed yet
    shapes: dict[str, tuple[int, int]] = {}
    for key in MATRIX_KEYS:
        if key in data:
            got = rd.shape(key, data[key])
            if got is not None:
                shapes[key] = got
    if not any(k in data for k in MATRIX_KEYS):
        rd.fail("matrices file", f"no matrix given; expected at least one of "
                f"{', '.join(MATRIX_KEYS)}", shape=True)
    total = sum(r * c for r, c in shapes.values())
    if total > MAX_ENTRIES:
        rd.fail("matrices file", f"has {total} entries, at most {MAX_ENTRIES} read", shape=True)

    n_dof = None
    first = None
    for key, (rows, _) in shapes.items():
        if n_dof is None:
            n_dof, first = rows, key
        elif rows != n_dof:
            rd.fail(key, f"has {rows} rows, {first} has {n_dof}", shape=True)
    if "Kh" in shapes and "Bh" in shapes and shapes["Kh"][1] != shapes["Bh"][1]:
        rd.fail("Bh", f"has {shapes['Bh'][1]} columns, Kh has {shapes['Kh'][1]}", shape=True)

    names: dict[str, tuple[str, ...] | None] = {}
    if "dof" in data:
        names["dof"] = rd.names("dof", data["dof"], n_dof, "the matrices have rows:")
    road = [k for k in ("Kh", "Bh") if k in data]
    n_in = shapes[road[0]][1] if road and road[0] in shapes else None
    if "inputs" in data:
        if not road:
            rd.fail("inputs", "names the columns of Kh and Bh, but neither is given")
        names["inputs"] = rd.names("inputs", data["inputs"], n_in,
                                   f"{road[0] if road else 'Kh'} has columns:")
    if dof is not None and n_dof is not None and names.get("dof", ()) is not None:
        rd.against(first, names.get("dof"), n_dof, dof, "DOF")
    if inputs is not None and n_in is not None and names.get("inputs", ()) is not None:
        rd.against(road[0], names.get("inputs"), n_in, inputs, "inputs")

    info: dict[str, Any] = {}
    for key in _TEXT_KEYS:
        if key in data:
            if _is_text(data[key]):
                info[key] = str(data[key])
            else:
                rd.fail(key, f"expected a string, got {_kind(data[key])}")
    if "method" in data:
        if _is_text(data["method"]) and data["method"].strip():
            info["method"] = str(data["method"])
        else:
            rd.fail("method", f"expected a string, got {_kind(data['method'])}")
    if "symbolic" in data:
        if isinstance(data["symbolic"], bool):
            info["symbolic"] = data["symbolic"]
        else:
            rd.fail("symbolic", f"expected true or false, got {_kind(data['symbolic'])}")
    if "sizes" in data:
        info["sizes"] = rd.sizes(data["sizes"], n_dof)
    if rd.shape_problems:  # do not parse what cannot be compared
        rd.raise_problems()

    # 2. the entries (the problems above, if any, are listed with theirs)
    found = {}
    missing = {}
    for key in shapes:
        found[key], missing[key] = rd.matrix(key, data[key])
    if rd.terms > MAX_FILE_TERMS:
        rd.fail("matrices file", f"the formulas expand to more than {MAX_FILE_TERMS} terms "
                "in all, over the file's term limit")
    rd.raise_problems()
    if all(len(missing[k]) == shapes[k][0] * shapes[k][1] for k in shapes):
        raise InputError(f"{source}: every entry is '{MISSING}' (not given): nothing to "
                         "compare")
    return MatrixFile(**found, dof=names.get("dof"), inputs=names.get("inputs"),
                      missing=missing, **info)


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
