"""The range mini-language of the command line: ``N``, ``LO..HI`` (canonical) or ``LO:HI``.

One syntax for every option that takes a range of whole numbers
(``check --axles``, ``induction --axles`` and ``--added``): a single number
``N`` is the range ``N..N``; both ends are included.  ``LO..HI`` is the form
``--help`` and the README write; ``LO:HI`` is accepted as well (the form
``check --axles`` once required), and means the same: unlike a Python slice,
``2:4`` includes 4.

The library never sees the text: :func:`parse_range` turns it into a pair of
ints, and :func:`range_type` makes that an ``argparse`` type, so a bad range
is a usage error (one line on stderr, exit status 2).
"""

from __future__ import annotations

import argparse
import re
from collections.abc import Callable

from ..exceptions import InputError

__all__ = ["parse_range", "range_type", "format_range", "SEPARATORS"]

#: The separators accepted between LO and HI; the first is the canonical one.
SEPARATORS = ("..", ":")
_RANGE = re.compile(r"\s*([+-]?\d+)\s*(?:(\.\.|:)\s*([+-]?\d+)\s*)?")


def format_range(lo: int, hi: int) -> str:
    """The canonical form: ``"3"`` when ``lo == hi``, else ``"2..4"``.

    >>> format_range(2, 4), format_range(3, 3)
    ('2..4', '3')
    """
    return str(lo) if lo == hi else f"{lo}{SEPARATORS[0]}{hi}"


def parse_range(text: str, *, low: int, high: int, what: str) -> tuple[int, int]:
    """``(lo, hi)`` from ``N``, ``LO..HI`` or ``LO:HI``, with ``low <= lo <= hi <= high``.

    Parameters
    ----------
    text : str
        What the user wrote.
    low, high : int
        The bounds the option allows (both included).
    what : str
        The option, for the message (``"--axles"``).

    Returns
    -------
    (int, int)

    Raises
    ------
    InputError
        Not a range, or out of the bounds: ``--axles: need 2 <= LO <= HI <= 6, got '1..3'``.

    Examples
    --------
    >>> parse_range("2..4", low=2, high=6, what="--axles")
    (2, 4)
    >>> parse_range("2:4", low=2, high=6, what="--axles")
    (2, 4)
    >>> parse_range("3", low=2, high=6, what="--axles")
    (3, 3)
    """
    m = _RANGE.fullmatch(text)
    example = format_range(low, high)
    if m is None or len(text) > 40:
        raise InputError(f"{what}: expected N or LO..HI (LO:HI also accepted), e.g. {example}, "
                         f"got {text!r}")
    lo = int(m[1])
    hi = lo if m[3] is None else int(m[3])
    if not low <= lo <= hi <= high:
        raise InputError(f"{what}: need {low} <= LO <= HI <= {high}, got {text!r}")
    return lo, hi


def range_type(*, low: int, high: int, what: str) -> Callable[[str], tuple[int, int]]:
    """An ``argparse`` ``type=`` for a range option: :func:`parse_range`, usage errors.

    The option's name is in argparse's own message (``argument --axles:``), so the
    message given to argparse leaves it out.
    """
    def parse(text: str) -> tuple[int, int]:
        try:
            return parse_range(text, low=low, high=high, what=what)
        except InputError as exc:
            raise argparse.ArgumentTypeError(str(exc).partition(": ")[2]) from None

    parse.__name__ = "range"   # argparse names the type in "invalid range value"
    return parse
