"""Validators for arguments: each returns the cleaned value or raises InputError."""

from __future__ import annotations

import math
from typing import Any

from ..exceptions import InputError

__all__ = ["finite", "positive"]


def positive(where: str, value: Any, *, unit: str | None = None) -> float:
    """`value` as a finite float > 0.

    Raises
    ------
    InputError
        ``"speed: must be a finite number > 0 (m/s), got -1.0"``.
    """
    u = f" ({unit})" if unit else ""
    try:
        v = float(value)
    except (TypeError, ValueError):
        raise InputError(f"{where}: must be a number > 0{u}, got {value!r}") from None
    if not (math.isfinite(v) and v > 0):
        raise InputError(f"{where}: must be a finite number > 0{u}, got {v!r}")
    return v


def finite(what: str, text: Any, *, unit: str | None = None) -> float:
    """`text` (a string or number from the user) as a finite float.

    `what` heads the message and names the value, e.g. ``"--speed: START"``.

    Raises
    ------
    InputError
        ``"--speed: START must be a number (m/s), got 'fast'"``, ``"... must be
        a finite number (m/s), got 'inf'"``.
    """
    u = f" ({unit})" if unit else ""
    try:
        v = float(text)
    except (TypeError, ValueError):
        raise InputError(f"{what} must be a number{u}, got {text!r}") from None
    if not math.isfinite(v):
        raise InputError(f"{what} must be a finite number{u}, got {text!r}")
    return v
