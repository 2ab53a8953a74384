"""Plausible ranges of the numbers a user gives about a road and a drive, declared once.

A :class:`Limit` is a closed interval with a unit: wide enough for any road
vehicle, test rig or road, narrow enough that nothing derived from the
value (a road slope ``h/l``, a temporal frequency ``v n``, a sample count
``T/dt``) overflows, loses every digit or asks for gigabytes.  Its
:meth:`Limit.check` returns the cleaned float or raises an
:class:`~ridecomfort.exceptions.InputError` naming where, the range and the
value (``--road bump: height: must be a finite number from 1e-06 to 1 m,
got 1e+300``); the help texts and the README's tables are written from the
same objects (:meth:`Limit.text`).  :class:`Count` is the same for whole
numbers.

The ranges of the road (heights, lengths, spatial frequencies, harmonic
lines, a measured profile's spacing) and the speed are here, where the
road is; the options of the time and frequency responses (durations,
sample intervals, frequencies, point counts) are in
:mod:`ridecomfort.dynamics.limits`.
"""

from __future__ import annotations

import math
import numbers
from dataclasses import dataclass
from typing import Any

from ..exceptions import InputError

__all__ = ["Limit", "Count", "show", "SPEED", "HEIGHT", "SIGNED_HEIGHT", "LENGTH", "START",
           "SPATIAL_FREQUENCY", "TRACK_WIDTH", "LINES", "SEED", "PROFILE_SPACING",
           "PROFILE_HEIGHT", "PROFILE_DISTANCE", "ROAD_LIMITS", "SAMPLES_PER_FEATURE"]


def show(value: Any) -> str:
    """A value for a message, never hundreds of digits: ``1e+300``, ``'fast'``, ``12345``."""
    if isinstance(value, bool):
        return repr(value)
    if isinstance(value, numbers.Integral):
        v = int(value)
        return str(v) if abs(v) < 10**15 else f"a {len(str(abs(v)))}-digit integer" \
            if v.bit_length() < 14000 else f"an integer of {v.bit_length()} bits"
    if isinstance(value, numbers.Real):
        return f"{float(value):g}"
    text = repr(value)
    return text if len(text) <= 60 else text[:57] + "..."


@dataclass(frozen=True)
class Limit:
    """A plausible closed interval ``low <= v <= high`` of a number, with its unit.

    Attributes
    ----------
    name : str
        What it is, for tables (``"speed"``).
    unit : str
    low, high : float
    """

    name: str
    unit: str
    low: float
    high: float

    def text(self) -> str:
        """The range for people: ``0.1 to 150 m/s``."""
        u = f" {self.unit}" if self.unit else ""
        return f"{self.low:g} to {self.high:g}{u}"

    def check(self, where: str, value: Any) -> float:
        """`value` (a number or the user's text) as a float inside the range.

        Raises
        ------
        InputError
            ``"speed: must be a finite number from 0.1 to 150 m/s, got 1e+300"``
            (or ``"... must be a number ..., got 'fast'"``).
        """
        if isinstance(value, bool):
            raise InputError(f"{where}: must be a number from {self.text()}, got {value!r}")
        try:
            v = float(value)
        except (TypeError, ValueError, OverflowError):
            raise InputError(f"{where}: must be a number from {self.text()}, got "
                             f"{show(value)}") from None
        if not (math.isfinite(v) and self.low <= v <= self.high):
            raise InputError(f"{where}: must be a finite number from {self.text()}, got "
                             f"{show(v)}")
        return v


@dataclass(frozen=True)
class Count:
    """A plausible range of a whole number (a count, a seed).

    Attributes
    ----------
    name : str
    low, high : int
    """

    name: str
    low: int
    high: int

    def text(self) -> str:
        """The range for people: ``2 to 1000000``."""
        return f"{self.low} to {self.high}"

    def check(self, where: str, value: Any) -> int:
        """`value` (an int, an integral float or numpy integer, or text) as an int in range.

        Raises
        ------
        InputError
            ``"--points: must be a whole number from 2 to 1000000, got 20000000"``.
        """
        v: Any = value
        if isinstance(v, str):
            text = v.strip()
            try:
                v = int(text) if len(text) <= 40 else None
            except ValueError:
                v = None
            if v is None:
                raise InputError(f"{where}: must be a whole number from {self.text()}, got "
                                 f"{show(value)}")
        if isinstance(v, bool) or not isinstance(v, numbers.Real) or (
                not isinstance(v, numbers.Integral)
                and not (math.isfinite(float(v)) and float(v).is_integer())):
            raise InputError(f"{where}: must be a whole number from {self.text()}, got "
                             f"{show(value)}")
        v = int(v)
        if not self.low <= v <= self.high:
            raise InputError(f"{where}: must be a whole number from {self.text()}, got "
                             f"{show(v)}")
        return v


#: Vehicle speed: a test rig's crawl to a record car.
SPEED = Limit("speed", "m/s", 0.1, 150.0)
#: Height of a bump, depth of a pothole, amplitude of a sine (> 0).
HEIGHT = Limit("height, depth, amplitude", "m", 1e-6, 1.0)
#: The step of a ramp (negative: a step down), the amplitude of a sine in Python.
SIGNED_HEIGHT = Limit("ramp height", "m", -1.0, 1.0)
#: Length of a bump, pothole or ramp, wavelength of a sine.
LENGTH = Limit("length, wavelength", "m", 1e-3, 1e4)
#: Where a shape starts along the road.
START = Limit("start", "m", -1e6, 1e6)
#: Band edges of an ISO 8608 road: wavelengths of 10 km to 1 mm.
SPATIAL_FREQUENCY = Limit("spatial frequency", "cycles/m", 1e-4, 1e3)
#: Distance between the wheel tracks of a random road (twice the schema's largest half track).
TRACK_WIDTH = Limit("track width", "m", 0.01, 20.0)
#: Harmonic lines per track of a generated road (about 100 B each while it is built).
LINES = Count("harmonic lines", 1, 1_000_000)
#: Seed of a random road or family.
SEED = Count("seed", 0, 2**32 - 1)
#: Distance between two points of a measured profile.
PROFILE_SPACING = Limit("profile spacing", "m", 1e-4, 1e4)
#: Heights of a measured profile (an elevation, not only a deviation).
PROFILE_HEIGHT = Limit("profile height", "m", -1e4, 1e4)
#: Distances of a measured profile.
PROFILE_DISTANCE = Limit("profile distance", "m", -1e7, 1e7)

#: Every range of this module, in the order of the README's table.
ROAD_LIMITS = (SPEED, HEIGHT, SIGNED_HEIGHT, LENGTH, START, SPATIAL_FREQUENCY, TRACK_WIDTH, LINES,
               SEED, PROFILE_SPACING, PROFILE_HEIGHT, PROFILE_DISTANCE)

#: Samples per shortest feature of the road (a bump's length, the shortest
#: wavelength) a time response needs: a cubic through h and h' at both ends of
#: a sample interval holds a sine of k samples per period to
#: ``(2 pi/k)^4/384`` of its amplitude, 0.31 % for k = 6.
SAMPLES_PER_FEATURE = 6
