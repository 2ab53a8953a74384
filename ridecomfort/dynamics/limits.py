"""Plausible ranges of the options of the time and frequency responses, declared once.

The :class:`~ridecomfort.road.limits.Limit` objects of the durations,
sample intervals, frequencies, point counts and body-point coordinates; the
speed and the road's own ranges are in :mod:`ridecomfort.road.limits`.
The command line's ``--help`` and the README's table are written from them.

Sizes inside these ranges can still be too large together (a long
duration at a small dt): that is the memory budget's business
(:mod:`ridecomfort.dynamics.resources`).
"""

from __future__ import annotations

from ..model.schema import POSITION
from ..road.limits import SPEED, Count, Limit

__all__ = ["DURATION", "STEP", "SETTLE", "FREQUENCY", "POINTS", "BODY_COORDINATE",
           "OPTION_LIMITS", "SPEED"]

#: Simulated time, the record and exposure of the comfort figures (ISO 2631-1's
#: exposures are minutes to hours; 1e6 s is 11.6 days).
DURATION = Limit("duration", "s", 1e-3, 1e6)
#: Sample interval of a time response.
STEP = Limit("sample interval", "s", 1e-6, 1.0)
#: Simulated time dropped before a comfort record.
SETTLE = Limit("settling time", "s", 0.0, 1e6)
#: Frequencies of a frequency response: ISO 2631-1's band and the wheel hop,
#: with decades to spare on either side.
FREQUENCY = Limit("frequency", "Hz", 1e-3, 1e4)
#: Frequencies of one frequency response.
POINTS = Count("frequency points", 2, 1_000_000)
#: x and y of a body point from the CG: the vehicle file's range of positions.
BODY_COORDINATE = Limit("body point x, y", "m", -POSITION.high, POSITION.high)

#: Every range of the options, in the order of the README's table.
OPTION_LIMITS = (SPEED, DURATION, STEP, SETTLE, FREQUENCY, POINTS, BODY_COORDINATE)
