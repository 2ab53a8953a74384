"""Measured road profiles: a CSV file of distance and heights, interpolated."""

from __future__ import annotations

import csv
import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from ..exceptions import InputError
from .limits import PROFILE_DISTANCE, PROFILE_HEIGHT, PROFILE_SPACING, show
from .profiles import Profile, _asarray
from .tracks import Road

__all__ = ["MAX_CSV_BYTES", "Measured", "profile_problem", "read_profile_csv"]


@dataclass(frozen=True, eq=False)
class Measured(Profile):
    """A measured profile, interpolated; the end values are held outside it.

    Attributes
    ----------
    distance : ndarray, shape (N,), m
        Strictly increasing.
    heights : ndarray, shape (N,), m
    interp : {"linear", "cubic"}
        Linear (continuous, slope piecewise constant) or a not-a-knot cubic
        spline (continuous slope).  Outside [distance[0], distance[-1]] the
        height is held at the end value and the slope is 0.
    """

    distance: np.ndarray
    heights: np.ndarray
    interp: str = "linear"
    _spline: Any = field(default=None, repr=False, compare=False)

    def __post_init__(self):
        d = np.asarray(self.distance, dtype=float)
        if d.ndim != 1 or d.size < 2 or np.shape(self.heights) != d.shape:
            raise InputError(f"measured profile: distance and heights must be 1-D arrays of the "
                             f"same length >= 2, got shapes {np.shape(d)} and "
                             f"{np.shape(self.heights)}")
        problem = profile_problem(d, np.asarray(self.heights, dtype=float))
        if problem is not None:
            raise InputError(f"measured profile: point {problem[0] + 1}: {problem[1]}")
        if self.interp == "cubic":
            from scipy.interpolate import CubicSpline

            object.__setattr__(self, "_spline", CubicSpline(self.distance, self.heights))

    @property
    def feature(self) -> float:
        """The smallest spacing of the points, m."""
        return float(np.min(np.diff(self.distance)))

    def height(self, s) -> np.ndarray:
        s = _asarray(s)
        if self._spline is None:
            return np.interp(s, self.distance, self.heights)
        c = np.clip(s, self.distance[0], self.distance[-1])
        return self._spline(c)

    def slope(self, s) -> np.ndarray:
        s = _asarray(s)
        inside = (s >= self.distance[0]) & (s <= self.distance[-1])
        if self._spline is None:
            d = np.diff(self.distance)
            seg = np.diff(self.heights) / d
            i = np.clip(np.searchsorted(self.distance, s, side="right") - 1, 0, seg.size - 1)
            return np.where(inside, seg[i], 0.0)
        c = np.clip(s, self.distance[0], self.distance[-1])
        return np.where(inside, self._spline(c, 1), 0.0)



# -- measured profiles ---------------------------------------------------------

#: Largest CSV road file read, bytes (about a million points: the rows become
#: Python objects of about ten times their text while they are read).
MAX_CSV_BYTES = 20_000_000


def profile_problem(distance: np.ndarray, heights: np.ndarray) -> tuple[int, str] | None:
    """The first point that breaks a rule of a measured profile, and the rule; None if none.

    Distances within :data:`~ridecomfort.road.limits.PROFILE_DISTANCE`,
    strictly increasing by at least the smallest
    :data:`~ridecomfort.road.limits.PROFILE_SPACING` (a closer pair would
    make a slope of ``dh/1e-300``), heights within
    :data:`~ridecomfort.road.limits.PROFILE_HEIGHT`.
    """
    for limit, values, what in ((PROFILE_DISTANCE, distance, "distance"),
                                (PROFILE_HEIGHT, heights, "height")):
        bad = np.flatnonzero(~((values >= limit.low) & (values <= limit.high)))
        if bad.size:
            return int(bad[0]), (f"{what} must be a finite number from {limit.text()}, got "
                                 f"{show(float(values.flat[bad[0]]))}")
    step = np.diff(distance)
    bad = np.flatnonzero(~(step >= PROFILE_SPACING.low))
    if bad.size:
        k = int(bad[0])
        if step[k] <= 0:
            return k + 1, (f"distance must increase, got {show(float(distance[k + 1]))} after "
                           f"{show(float(distance[k]))}")
        return k + 1, (f"distance must increase by at least {PROFILE_SPACING.low:g} m "
                       f"({PROFILE_SPACING.name}), got {show(float(distance[k + 1]))} after "
                       f"{show(float(distance[k]))}")
    return None


def read_profile_csv(path: str | Path, *, interp: str = "linear") -> Road:
    """A measured road from a CSV file: distance (m), left height (m)[, right height (m)].

    A first row that is not numeric is taken as a header.  With two columns
    the one profile is used for both tracks.

    Raises
    ------
    InputError
        The file cannot be read; a row has the wrong number of columns, a
        value that is not a finite number; the distance does not strictly
        increase; fewer points than the interpolation needs (linear 2,
        cubic 4).
    """
    if interp not in ("linear", "cubic"):
        raise InputError(f"csv interp: expected one of linear, cubic, got {interp!r}")
    from ..model.vehicle import read_text_capped

    p = Path(path)
    text = read_text_capped(path, MAX_CSV_BYTES, "road file")
    rows = [(i, r) for i, r in enumerate(csv.reader(text.splitlines()), start=1)
            if r and any(c.strip() for c in r) and not r[0].lstrip().startswith("#")]
    if rows:
        try:
            float(rows[0][1][0])
        except ValueError:
            rows = rows[1:]  # header
    data: list[list[float]] = []
    ncol = None
    for line, r in rows:
        cells = [c.strip() for c in r]
        if ncol is None:
            ncol = len(cells)
            if ncol not in (2, 3):
                raise InputError(f"{path} line {line}: expected 2 or 3 columns (distance, "
                                 f"left[, right]), got {ncol}")
        if len(cells) != ncol:
            raise InputError(f"{path} line {line}: expected {ncol} columns, got {len(cells)}")
        vals = []
        for c in cells:
            try:
                v = float(c)
            except ValueError:
                raise InputError(f"{path} line {line}: not a number, got {c!r}") from None
            if not math.isfinite(v):
                raise InputError(f"{path} line {line}: must be a finite number, got {c!r}")
            vals.append(v)
        data.append(vals)
    need = 4 if interp == "cubic" else 2
    if len(data) < need:
        raise InputError(f"{path}: {interp} interpolation needs at least {need} points, "
                         f"got {len(data)}")
    arr = np.array(data)
    d = arr[:, 0]
    for col in range(1, arr.shape[1]):
        problem = profile_problem(d, arr[:, col])
        if problem is not None:
            raise InputError(f"{path} line {rows[problem[0]][0]}: {problem[1]}")
    left = Measured(d, arr[:, 1].copy(), interp)
    right = Measured(d, arr[:, 2].copy(), interp) if arr.shape[1] == 3 else left
    return Road(left, right, description=f"measured profile {p.name} ({interp})")
