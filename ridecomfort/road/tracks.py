"""A road (one profile per wheel track) and what each wheel of a vehicle sees.

axle at x_f, sees the road point ``s = v t - (x_f - x_j)``, and
``h' = v dh/ds``.  A wheel on the left side runs on the left track, one on
the right side on the right track; a wheel of the plane model (one wheel per
axle, the vehicle's centre line) sees the mean of the two tracks,
``(h_left + h_right)/2``, the part of the road that excites bounce and pitch.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from ..exceptions import InputError
from .limits import SPEED
from .profiles import Flat, Profile, _asarray

if TYPE_CHECKING:
    from .iso8608 import Iso8608Spectrum

__all__ = ["Road", "TRACKS", "DEFAULT_TRACK_WIDTH", "track_width", "wheel_offsets",
           "wheel_tracks", "wheel_inputs"]

# -- the road ------------------------------------------------------------------

#: Where a profile lies: under both tracks, or under one (the other flat).
TRACKS = ("both", "left", "right")
#: Distance between the two wheel tracks, m, where no vehicle gives one (the
#: isotropic coherence of :mod:`ridecomfort.road.iso8608` needs it).
DEFAULT_TRACK_WIDTH = 1.5


@dataclass(frozen=True)
class Road:
    """A road: one profile per wheel track.

    Attributes
    ----------
    left, right : Profile
        The left (y > 0) and right track.
    description : str
    spectrum : Iso8608Spectrum or None
        Set for an :func:`iso8608` road, for spectral (frequency-domain) use.
    """

    left: Profile
    right: Profile
    description: str = ""
    spectrum: Iso8608Spectrum | None = None

    @classmethod
    def on(cls, profile: Profile, track: str = "both", description: str = "") -> Road:
        """`profile` on the ``"left"``, ``"right"`` or ``"both"`` tracks (the other flat)."""
        if track not in TRACKS:
            raise InputError(f"track: expected one of {', '.join(TRACKS)}, got {track!r}")
        left = profile if track in ("both", "left") else Flat()
        right = profile if track in ("both", "right") else Flat()
        return cls(left, right, description)

    @classmethod
    def flat(cls) -> Road:
        return cls(Flat(), Flat(), "flat")

    @property
    def feature(self) -> float:
        """The shortest feature of either track, m (:attr:`Profile.feature`).

        For a random road also the shortest wavelength of its spectrum,
        ``1/n_max``, whatever the profiles say.
        """
        short = min(self.left.feature, self.right.feature)
        n_max = getattr(self.spectrum, "n_max", None)
        if n_max and math.isfinite(n_max) and n_max > 0:
            short = min(short, 1.0 / n_max)
        return short

    def track(self, side: str) -> Profile:
        """The profile a wheel on `side` runs on: ``"L"``, ``"R"``, or ``""`` (plane: the mean)."""
        if side == "L":
            return self.left
        if side == "R":
            return self.right
        return _Mean(self.left, self.right)

    def __add__(self, other: Road) -> Road:
        if not isinstance(other, Road):
            return NotImplemented
        desc = " + ".join(d for d in (self.description, other.description) if d)
        return Road(self.left + other.left, self.right + other.right, desc)


@dataclass(frozen=True)
class _Mean(Profile):
    a: Profile
    b: Profile

    @property
    def feature(self) -> float:
        return min(self.a.feature, self.b.feature)

    def height(self, s) -> np.ndarray:
        if self.a is self.b:
            return self.a.height(s)
        return 0.5 * (self.a.height(s) + self.b.height(s))

    def slope(self, s) -> np.ndarray:
        if self.a is self.b:
            return self.a.slope(s)
        return 0.5 * (self.a.slope(s) + self.b.slope(s))

    def height_grid(self, start: float, step: float, count: int) -> np.ndarray:
        if self.a is self.b:
            return self.a.height_grid(start, step, count)
        return 0.5 * (self.a.height_grid(start, step, count)
                      + self.b.height_grid(start, step, count))

    def slope_grid(self, start: float, step: float, count: int) -> np.ndarray:
        if self.a is self.b:
            return self.a.slope_grid(start, step, count)
        return 0.5 * (self.a.slope_grid(start, step, count)
                      + self.b.slope_grid(start, step, count))


# -- wheels --------------------------------------------------------------------

def track_width(vehicle) -> float:
    """The distance between a vehicle's wheel tracks: twice the mean half track of its axles, m.

    :data:`DEFAULT_TRACK_WIDTH` for the plane model, which has no half
    tracks (there the width only sets the coherence of the two tracks whose
    mean its wheels see).  The default B of an isotropic ISO 8608 road for
    this vehicle.
    """
    halves = [a.half_track for a in vehicle.axles if a.half_track is not None]
    return 2.0 * float(np.mean(halves)) if halves else DEFAULT_TRACK_WIDTH


def wheel_offsets(vehicle) -> np.ndarray:
    """Distance of each road input behind the front axle, ``x_f - x_j``, m.

    Shape (n_inputs,), in the vehicle's input order (``h1L``, ``h1R``, ...):
    the wheel sees ``s = v t - offset`` (CONTRACT.md section 8), so its input is
    the front input delayed by ``offset / v``.
    """
    xf = max(a.x for a in vehicle.axles)
    return np.array([xf - w.x for w in vehicle.wheels], dtype=float)


def wheel_tracks(vehicle) -> tuple[str, ...]:
    """The track of each road input: ``"L"``, ``"R"``, or ``""`` (plane model: the mean)."""
    return tuple(w.side for w in vehicle.wheels)


def wheel_inputs(road: Road, vehicle, speed: float, t) -> tuple[np.ndarray, np.ndarray]:
    """Road height and its rate under every wheel.

    ``h_j(t) = road_j(v t - (x_f - x_j))``, ``h'_j(t) = v road_j'(v t - (x_f - x_j))``
    (CONTRACT.md section 8), left wheels on the left track, right wheels on the
    right, plane-model wheels on the mean of the two.

    Parameters
    ----------
    road : Road
    vehicle : Vehicle
    speed : float, m/s
        v (> 0).
    t : array_like, shape (n_t,), s

    Returns
    -------
    h : ndarray, shape (n_inputs, n_t), m
    hdot : ndarray, shape (n_inputs, n_t), m/s
    """
    v = SPEED.check("speed", speed)
    t = np.atleast_1d(_asarray(t))
    offsets = wheel_offsets(vehicle)
    sides = wheel_tracks(vehicle)
    h = np.empty((offsets.size, t.size))
    hd = np.empty_like(h)
    step = (t[-1] - t[0]) / (t.size - 1) if t.size > 1 else 0.0
    uniform = t.size > 1 and step > 0 and bool(
        np.all(np.abs(t - (t[0] + step * np.arange(t.size))) <= 1e-9 * step))
    for i, (d, side) in enumerate(zip(offsets, sides, strict=True)):
        prof = road.track(side)
        if uniform:  # equally spaced distances: fast path of harmonic (ISO 8608) roads
            h[i], slope = prof.grid(v * t[0] - d, v * step, t.size)
            hd[i] = v * slope
        else:
            s = v * t - d
            h[i] = prof.height(s)
            hd[i] = v * prof.slope(s)
    return h, hd
