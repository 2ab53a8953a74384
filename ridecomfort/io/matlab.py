"""A bounded reader of MATLAB 5 / 7 ``.mat`` files: the variables a matrices file needs.

Written for ``check --against``, because a file from elsewhere may be
hostile or broken: scipy's ``loadmat`` can crash the process (a segmentation
fault) on a corrupted file.  This reader is plain Python over a bytes buffer
whose every length is checked against what is left of it, so the worst a
file can do is be refused with a reason.

Read (the MATLAB 5 format of "MAT-File Format", The MathWorks, sections 1-3;
MATLAB's ``save -v6`` and ``-v7``, Octave's ``save -v7``, ``scipy.io.savemat``):

- the 128-byte header, either byte order;
- top-level variables as ``miMATRIX`` elements or ``miCOMPRESSED`` (zlib)
  ones, inflated at most `max_inflated` bytes in all;
- numeric classes (double, single, int8 ... uint64) stored in any numeric
  data type, logical, sparse (real), char (UTF-8, UTF-16 or 8-bit data)
  and cells of these (two levels at most).

Refused with the class named: complex values, structs, objects, function
handles, MATLAB strings (``opaque``); and format 4 and v7.3 (HDF5) files, with
the ``save`` option that writes a readable one.
"""

from __future__ import annotations

import struct
import zlib
from dataclasses import dataclass
from typing import Any

import numpy as np

from ..exceptions import InputError

__all__ = ["MatVariable", "read_mat5"]

#: miTYPE codes of numeric data, and their numpy type.
_NUMERIC = {1: "i1", 2: "u1", 3: "i2", 4: "u2", 5: "i4", 6: "u4", 7: "f4", 9: "f8",
            12: "i8", 13: "u8"}
_MI_MATRIX, _MI_COMPRESSED, _MI_UTF8, _MI_UTF16, _MI_UTF32 = 14, 15, 16, 17, 18
#: mxCLASS codes and their names.
_CLASSES = {1: "cell", 2: "struct", 3: "object", 4: "char", 5: "sparse", 6: "double",
            7: "single", 8: "int8", 9: "uint8", 10: "int16", 11: "uint16", 12: "int32",
            13: "uint32", 14: "int64", 15: "uint64", 16: "function_handle", 17: "opaque"}
_NUMERIC_CLASSES = {"double", "single", "int8", "uint8", "int16", "uint16", "int32", "uint32",
                    "int64", "uint64"}
_COMPLEX, _LOGICAL = 0x0800, 0x0200
#: Deepest nesting of cells read (a cell of char vectors is 2).
_MAX_LEVELS = 2
#: Most variables, and most elements of one array, read.
_MAX_VARIABLES = 64
_MAX_ELEMENTS = 10_000_000


@dataclass(frozen=True)
class MatVariable:
    """One variable of a MAT file.

    Attributes
    ----------
    name : str
    cls : str
        ``"double"``, ``"int32"``, ``"logical"``, ``"sparse"``, ``"char"``, ``"cell"``, ...
    shape : tuple of int
        MATLAB's dimensions (at least 2).
    value : ndarray, list of str, or list of MatVariable
        Numbers (a 2-D float, int or bool array; sparse ones made dense), the
        rows of a char array, or the items of a cell in MATLAB's (column) order.
    """

    name: str
    cls: str
    shape: tuple[int, ...]
    value: Any


class _Buffer:
    """Elements of a MAT file's data, every length checked against the buffer."""

    def __init__(self, data: bytes, order: str, source: str):
        self.data = data
        self.order = order
        self.source = source

    def fail(self, message: str) -> InputError:
        return InputError(f"{self.source}: not a readable MATLAB file ({message})")

    def element(self, pos: int, end: int, *, pad: bool = True) -> tuple[int, bytes, int]:
        """(type, payload, next position) of the data element at `pos`, within `end`."""
        if pos + 8 > end:
            raise self.fail(f"a data element is cut short at byte {pos}")
        mtype, nbytes = struct.unpack_from(self.order + "II", self.data, pos)
        if mtype >> 16:  # small data element: the size in the tag, 4 bytes of data
            nbytes, mtype = mtype >> 16, mtype & 0xFFFF
            if nbytes > 4:
                raise self.fail(f"a small data element of {nbytes} bytes at byte {pos}")
            return mtype, self.data[pos + 4:pos + 4 + nbytes], pos + 8
        start = pos + 8
        if nbytes > end - start:
            raise self.fail(f"a data element of {nbytes} bytes at byte {pos}, with "
                            f"{end - start} left")
        stop = start + nbytes
        return mtype, self.data[start:stop], min(stop + (-nbytes % 8 if pad else 0), end)


def _numbers(buf: _Buffer, mtype: int, payload: bytes, count: int, what: str) -> np.ndarray:
    code = _NUMERIC.get(mtype)
    if code is None:
        raise buf.fail(f"{what}: data of type {mtype}, not numbers")
    dtype = np.dtype(buf.order + code)
    if len(payload) != count * dtype.itemsize:
        raise buf.fail(f"{what}: {len(payload)} bytes of data for {count} values")
    return np.frombuffer(payload, dtype=dtype, count=count)


def _text(buf: _Buffer, mtype: int, payload: bytes, what: str) -> str:
    codecs = {_MI_UTF8: "utf-8", 1: "latin-1", 2: "latin-1",
              _MI_UTF16: "utf-16-le" if buf.order == "<" else "utf-16-be",
              4: "utf-16-le" if buf.order == "<" else "utf-16-be",
              _MI_UTF32: "utf-32-le" if buf.order == "<" else "utf-32-be"}
    if mtype not in codecs:
        raise buf.fail(f"{what}: text of data type {mtype}")
    try:
        return payload.decode(codecs[mtype])
    except UnicodeDecodeError as exc:
        raise buf.fail(f"{what}: text that does not decode ({exc.reason})") from None


def _matrix(buf: _Buffer, payload_start: int, end: int, level: int) -> MatVariable:
    """The array in the miMATRIX element whose sub-elements are data[payload_start:end]."""
    mtype, flags_bytes, pos = buf.element(payload_start, end)
    if mtype != 6 or len(flags_bytes) != 8:
        raise buf.fail("an array without its flags")
    flags, _nzmax = struct.unpack(buf.order + "II", flags_bytes)
    cls = _CLASSES.get(flags & 0xFF)
    if cls is None:
        raise buf.fail(f"an array of unknown class {flags & 0xFF}")
    mtype, dims_bytes, pos = buf.element(pos, end)
    if mtype != 5 or len(dims_bytes) < 8 or len(dims_bytes) % 4:
        raise buf.fail("an array without its dimensions")
    shape = struct.unpack(buf.order + f"{len(dims_bytes) // 4}i", dims_bytes)
    if min(shape) < 0:
        raise buf.fail(f"negative dimensions {shape}")
    count = int(np.prod(shape, dtype=object))
    if count > _MAX_ELEMENTS:
        raise buf.fail(f"an array of {count} elements")
    mtype, name_bytes, pos = buf.element(pos, end)
    if mtype != 1:
        raise buf.fail("an array without its name")
    name = _text(buf, 1, name_bytes, "a name")
    what = name or "a cell item"
    if cls in ("struct", "object", "function_handle", "opaque"):
        return MatVariable(name, cls, shape, None)  # refused by the caller, by class
    if flags & _COMPLEX:
        raise InputError(f"{buf.source}: {what}: complex numbers; the matrices are real")
    if cls == "cell":
        if level >= _MAX_LEVELS:
            raise buf.fail(f"{what}: cells nested deeper than {_MAX_LEVELS}")
        if count > (end - pos) // 8:
            raise buf.fail(f"{what}: a cell of {count} items in {end - pos} bytes")
        items = []
        for _ in range(count):
            mtype, item, nxt = buf.element(pos, end)
            if mtype != _MI_MATRIX:
                raise buf.fail(f"{what}: a cell item of data type {mtype}")
            items.append(_matrix(buf, pos + 8, pos + 8 + len(item), level + 1))
            pos = nxt
        return MatVariable(name, cls, shape, items)
    if cls == "char":
        mtype, payload, pos = buf.element(pos, end)
        text = _text(buf, mtype, payload, what)
        rows, cols = shape[0], count // shape[0] if shape[0] else 0
        if len(text) != count:
            raise buf.fail(f"{what}: {len(text)} characters for {count}")
        grid = [text[j * rows:(j + 1) * rows] for j in range(cols)]  # column-major
        return MatVariable(name, cls, shape, ["".join(col[i] for col in grid)
                                              for i in range(rows)])
    if len(shape) != 2:
        raise InputError(f"{buf.source}: {what}: expected a 2-D array, got dimensions {shape}")
    if cls == "sparse":
        if flags & _LOGICAL:
            raise InputError(f"{buf.source}: {what}: a logical sparse array, not numbers")
        rows, cols = shape
        mtype, ir, pos = buf.element(pos, end)
        mtype_jc, jc, pos = buf.element(pos, end)
        mtype_pr, pr, pos = buf.element(pos, end)
        jc = _numbers(buf, mtype_jc, jc, cols + 1, f"{what} (column starts)").astype(np.int64)
        nnz = int(jc[-1])
        if jc[0] != 0 or np.any(np.diff(jc) < 0):
            raise buf.fail(f"{what}: the column starts are not in order")
        size = np.dtype(_NUMERIC.get(mtype, "i4")).itemsize
        ir = _numbers(buf, mtype, ir[:nnz * size], nnz, f"{what} (rows)").astype(np.int64)
        values = _numbers(buf, mtype_pr, pr, nnz, f"{what} (values)").astype(float)
        if nnz and (ir.min() < 0 or ir.max() >= rows):
            raise buf.fail(f"{what}: a row index out of range")
        dense = np.zeros((rows, cols))
        for j in range(cols):
            dense[ir[jc[j]:jc[j + 1]], j] = values[jc[j]:jc[j + 1]]
        return MatVariable(name, cls, shape, dense)
    mtype, payload, pos = buf.element(pos, end)
    values = _numbers(buf, mtype, payload, count, what).reshape(shape, order="F")
    if flags & _LOGICAL:
        return MatVariable(name, "logical", shape, values.astype(bool))
    return MatVariable(name, cls, shape, values)


def read_mat5(data: bytes, *, source: str, max_inflated: int) -> list[MatVariable]:
    """The variables of a MATLAB 5 / 7 file (module docstring), in file order.

    Raises
    ------
    InputError
        Not such a file (format 4 and v7.3 with the ``save`` option to use),
        broken, or over the bounds; complex values.
    """
    if len(data) < 128 or not data.startswith(b"MATLAB"):
        raise InputError(f"{source}: not a MATLAB 5 or 7 file (MATLAB's format 4 is not "
                         "read: save it with save(..., '-v7'))")
    endian = data[126:128]
    if endian not in (b"IM", b"MI"):
        raise InputError(f"{source}: not a readable MATLAB file (no byte-order mark)")
    order = "<" if endian == b"IM" else ">"
    (version,) = struct.unpack(order + "H", data[124:126])
    if version == 0x0200 or data.startswith(b"MATLAB 7.3"):
        raise InputError(f"{source}: a MATLAB v7.3 (HDF5) file is not read; save it with "
                         "save(..., '-v7')")
    if version != 0x0100:
        raise InputError(f"{source}: not a readable MATLAB file (version {version:#06x})")
    outer = _Buffer(data, order, source)
    variables: list[MatVariable] = []
    budget = max_inflated
    pos = 128
    while pos < len(data):
        if len(variables) >= _MAX_VARIABLES:
            raise InputError(f"{source}: more than {_MAX_VARIABLES} variables")
        here = pos
        mtype, payload, pos = outer.element(pos, len(data), pad=False)
        if mtype == _MI_COMPRESSED:
            inflate = zlib.decompressobj()
            try:
                inner = inflate.decompress(payload, budget + 1)
            except zlib.error as exc:
                raise outer.fail(f"a compressed variable does not inflate: {exc}") from None
            budget -= len(inner)
            if budget < 0 or inflate.unconsumed_tail:
                raise InputError(f"{source}: compressed variables inflate to more than "
                                 f"{max_inflated} bytes, at most that read")
            buf = _Buffer(inner, order, source)
            mtype, body, _ = buf.element(0, len(inner))
            if mtype != _MI_MATRIX:
                raise buf.fail(f"a compressed element of data type {mtype}")
            variables.append(_matrix(buf, 8, 8 + len(body), 0))
        elif mtype == _MI_MATRIX:
            variables.append(_matrix(outer, here + 8, here + 8 + len(payload), 0))
        else:
            raise outer.fail(f"a top-level element of data type {mtype}")
    return variables
