"""A file of matrices to check against: ``ridecomfort check --against MATRICES``.

The matrices of ``M q'' + B q' + C q = Kh h + Bh h'`` (C-1) from a paper, from
another program or from this one, in any of these formats:

=========  ==================================  ========================================
format     recognised by                       read by
=========  ==================================  ========================================
JSON       ``.json``                           this module (the keys below)
TOML       ``.toml``                           this module (the keys below)
LaTeX      ``.tex``, ``.latex``                :mod:`ridecomfort.io.latex`
CSV        ``.csv``, or a directory of them    :mod:`ridecomfort.io.readback`
NumPy      ``.npz``                            :mod:`ridecomfort.io.readback`
MATLAB     ``.mat`` (v6, v7; not v4, v7.3)      :mod:`ridecomfort.io.readback`
=========  ==================================  ========================================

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

The parts, by concern: this module reads a file's bytes (capped) and turns
each format into the keys above; :mod:`ridecomfort.io.matrixkeys` validates
the keys into a :class:`MatrixFile` (shapes, names, entries, the size
limits); :mod:`ridecomfort.io.matrixtype` holds :class:`MatrixFile` and
:func:`align`.  Their public names are importable from here as well.
"""

from __future__ import annotations

import json
import re
import tomllib
from collections.abc import Callable, Collection, Mapping, Sequence
from dataclasses import replace
from decimal import Decimal
from pathlib import Path
from typing import Any

from ..exceptions import InputError
from .matrixkeys import (
    MAX_DIMENSION,
    MAX_ENTRIES,
    MAX_FILE_TERMS,
    MAX_PROBLEMS,
    NonFinite,
    matrices_from_dict,
)
from .matrixtype import MATRIX_KEYS, MISSING, MatrixFile, align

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

#: Largest file read, in bytes.
MAX_FILE_BYTES = 10_000_000
#: Deepest nesting of brackets and braces in a JSON or TOML file.
MAX_NESTING = 16


# -- reading: the raw keys --------------------------------------------------------------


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
                      parse_constant=NonFinite, object_pairs_hook=_json_pairs)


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
        from . import readback

        reader = {"csv": readback.csv_matrices, "npz": readback.npz_matrices,
                  "mat": readback.mat_matrices}[fmt]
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
        from .readback import csv_directory_matrices

        data, fmt = csv_directory_matrices(p), "csv"
    else:
        raw = read_capped(p)
        fmt = FORMATS.get(p.suffix.lower()) or _sniff(raw)
        data, fmt = _READERS[fmt](raw, str(path), p.stem)
    mf = matrices_from_dict(data, symbols=symbols, allowed_names=allowed_names, dof=dof,
                            inputs=inputs, source=str(path))
    return replace(mf, path=str(path), format=fmt)
