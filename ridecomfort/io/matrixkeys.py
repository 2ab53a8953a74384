"""The keys of a matrices file validated into a :class:`~ridecomfort.io.matrixtype.MatrixFile`.

Every format arrives here as a mapping of the keys of
:mod:`ridecomfort.io.matrixfile` (``M`` ... ``Bh``, ``dof``, ``inputs``,
``source``, ``note``, ``method``, ``symbolic``, ``sizes``).
:func:`matrices_from_dict` checks the shapes (and, given a vehicle's DOF and
input names, the sizes and names against them) before any entry is parsed,
then reads each entry, a number or a formula of :mod:`ridecomfort.io.formula`
(or a LaTeX cell), exactly, and lists all problems together, one line each,
starting with the key's path with 1-based indices (``C[2][3]: ...``), up to
:data:`MAX_PROBLEMS`.  The limits on sizes (:data:`MAX_DIMENSION`,
:data:`MAX_ENTRIES`, :data:`MAX_FILE_TERMS`) are checked here.
"""

from __future__ import annotations

import re
from collections.abc import Collection, Mapping, Sequence
from decimal import Decimal
from typing import Any

from ..exceptions import FormulaError, InputError
from .matrixtype import MATRIX_KEYS, MISSING, SQUARE_KEYS, MatrixFile, permutation

__all__ = [
    "matrices_from_dict",
    "NonFinite",
    "KEYS",
    "MAX_DIMENSION",
    "MAX_ENTRIES",
    "MAX_FILE_TERMS",
    "MAX_PROBLEMS",
]

_TEXT_KEYS = ("source", "note")
_INFO_KEYS = ("method", "symbolic", "sizes")
#: Every key a matrices file may hold.
KEYS = (*MATRIX_KEYS, "dof", "inputs", *_TEXT_KEYS, *_INFO_KEYS)

#: Most rows or columns of one matrix.
MAX_DIMENSION = 1000
#: Most entries in a file, all matrices together.
MAX_ENTRIES = 100_000
#: Most terms of the expanded formulas of a file, all entries together.
MAX_FILE_TERMS = 50_000
#: Most problems listed in one error (the rest are counted).
MAX_PROBLEMS = 20

_NUMBER = re.compile(r"[+-]?(\d+\.?\d*|\.\d+)([eE][+-]?\d+)?")


def _is_text(value: Any) -> bool:
    """A string from the file (numbers arrive as Decimal, int or float)."""
    return isinstance(value, str)


class NonFinite:
    """A JSON ``NaN``, ``Infinity`` or ``-Infinity``, kept as its text to be refused by name."""

    def __init__(self, text: str):
        self.text = text



def _kind(value: Any) -> str:
    if value is None:
        return "null"
    if isinstance(value, bool):
        return str(value).lower()
    if isinstance(value, NonFinite):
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
        if isinstance(value, bool) or isinstance(value, NonFinite):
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
            number = repr(float(value))  # a numpy float64 too (its repr names its type)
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
        if key in SQUARE_KEYS and len(raw) != width:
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
            permutation(have, want, "dof" if what == "DOF" else "inputs", what)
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
        if key not in KEYS:
            hint = " (here C is the stiffness matrix and B the damping matrix)" \
                if key == "K" else ""
            rd.fail(str(key), f"unknown key; expected {', '.join(KEYS)}{hint}")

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
