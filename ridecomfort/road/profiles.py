"""Road profiles of one track: height and slope as functions of distance.

A profile is continuous in the distance ``s`` (m) and gives its height
``height(s)`` (m) and slope ``slope(s) = dh/ds`` (m/m), both vectorised over
``s``, and both on a uniform grid in one pass (:meth:`Profile.grid`).  The
shapes of this module:

=============  ==============================================================
``Flat``       h = 0
``Bump``       cosine bump, ``h = H/2 (1 - cos 2 pi (s - s0)/l)`` on [s0, s0 + l]
``Pothole``    the same, downwards (depth D: ``h = -D/2 (1 - cos ...)``)
``Sine``       ``h = A sin 2 pi (s - s0)/lambda`` for s >= s0, 0 before
``Ramp``       a smoothed step: ``h = H/2 (1 - cos pi (s - s0)/l)`` on [s0, s0 + l], H after
=============  ==============================================================

Random roads (ISO 8608) are in :mod:`ridecomfort.road.iso8608`, measured
profiles in :mod:`ridecomfort.road.measured`; profiles add up
(:class:`SumProfile`, ``a + b``).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .limits import HEIGHT, LENGTH, SIGNED_HEIGHT, START, Limit

__all__ = ["Profile", "Flat", "Bump", "Pothole", "Sine", "Ramp", "SumProfile"]


def _asarray(s) -> np.ndarray:
    return np.asarray(s, dtype=float)


def _check(profile, limits: dict[str, Limit]) -> None:
    """Validate a shape's parameters where it is made, each against its plausible range.

    ``Bump.length: must be a finite number from 0.001 to 10000 m, got 0.0``
    (:mod:`ridecomfort.road.limits`).
    """
    name = type(profile).__name__
    for key, limit in limits.items():
        object.__setattr__(profile, key, limit.check(f"{name}.{key}", getattr(profile, key)))


# -- profiles of one track -----------------------------------------------------

class Profile:
    """Height of one track as a function of distance.

    Subclasses implement ``height(s)`` (m) and ``slope(s)`` (dh/ds, m/m),
    vectorised: ``s`` an array of distances in m, the result the same shape,
    and :attr:`feature`, the shortest distance over which the profile
    changes (a time response must sample it finely enough:
    :data:`ridecomfort.road.limits.SAMPLES_PER_FEATURE`).
    """

    @property
    def feature(self) -> float:
        """The shortest feature of the profile, m (``inf`` for a level road).

        A bump's, pothole's or ramp's length, a sine's wavelength, the
        shortest wavelength of a random road, the smallest spacing of a
        measured profile.
        """
        return math.inf

    def height(self, s) -> np.ndarray:  # pragma: no cover - interface
        raise NotImplementedError

    def slope(self, s) -> np.ndarray:  # pragma: no cover - interface
        raise NotImplementedError

    def height_grid(self, start: float, step: float, count: int) -> np.ndarray:
        """Height at ``start + step * k``, k = 0 ... count - 1 (faster for some profiles)."""
        return self.height(start + step * np.arange(count))

    def slope_grid(self, start: float, step: float, count: int) -> np.ndarray:
        """Slope at ``start + step * k``, k = 0 ... count - 1."""
        return self.slope(start + step * np.arange(count))

    def grid(self, start: float, step: float, count: int) -> tuple[np.ndarray, np.ndarray]:
        """Height and slope at ``start + step * k`` (one pass for profiles that can)."""
        return self.height_grid(start, step, count), self.slope_grid(start, step, count)

    def __add__(self, other: Profile) -> Profile:
        if not isinstance(other, Profile):
            return NotImplemented
        return SumProfile.of(self, other)


@dataclass(frozen=True)
class Flat(Profile):
    """A level road, h = 0."""

    def height(self, s) -> np.ndarray:
        return np.zeros_like(_asarray(s))

    def slope(self, s) -> np.ndarray:
        return np.zeros_like(_asarray(s))


def _cosine_bump(s, height: float, length: float, start: float):
    s = _asarray(s)
    u = (s - start) / length
    inside = np.flatnonzero((u >= 0.0) & (u <= 1.0))
    arg = 2.0 * math.pi * u.flat[inside]     # cos and sin only on the bump itself
    h = np.zeros(u.shape)
    dh = np.zeros(u.shape)
    h.flat[inside] = 0.5 * height * (1.0 - np.cos(arg))
    dh.flat[inside] = math.pi * height / length * np.sin(arg)
    return h, dh


def _cosine_bump_grid(start: float, step: float, count: int, height: float, length: float,
                      s0: float) -> tuple[np.ndarray, np.ndarray]:
    """:func:`_cosine_bump` at ``start + step * k``, evaluated only near the bump's support."""
    h, dh = np.zeros(count), np.zeros(count)
    # one sample of margin each side (the mask decides); clipped in float before floor, so a
    # bump far outside the grid never asks for an integer of an overflowed quotient
    lo = max(0, math.floor(min(max((s0 - start) / step, -1.0), count + 1.0)) - 1)
    hi = min(count, math.ceil(min(max((s0 + length - start) / step, -2.0), count + 1.0)) + 2)
    if lo < hi:
        h[lo:hi], dh[lo:hi] = _cosine_bump(start + step * np.arange(lo, hi), height, length, s0)
    return h, dh


@dataclass(frozen=True)
class Bump(Profile):
    """Cosine bump: ``h = H/2 (1 - cos 2 pi (s - s0)/l)`` on [s0, s0 + l], else 0.

    Attributes
    ----------
    peak : float, m
        H, the crest height (> 0).
    length : float, m
        l, its length along the road (> 0).
    start : float, m
        s0, where it begins (default 0).
    """

    peak: float
    length: float
    start: float = 0.0

    def __post_init__(self):
        _check(self, {"peak": HEIGHT, "length": LENGTH, "start": START})

    @property
    def feature(self) -> float:
        return self.length

    def height(self, s) -> np.ndarray:
        return _cosine_bump(s, self.peak, self.length, self.start)[0]

    def slope(self, s) -> np.ndarray:
        return _cosine_bump(s, self.peak, self.length, self.start)[1]

    def grid(self, start: float, step: float, count: int) -> tuple[np.ndarray, np.ndarray]:
        return _cosine_bump_grid(start, step, count, self.peak, self.length, self.start)


@dataclass(frozen=True)
class Pothole(Profile):
    """The cosine bump downwards: ``h = -D/2 (1 - cos 2 pi (s - s0)/l)`` on [s0, s0 + l].

    Attributes
    ----------
    depth : float, m
        D (> 0).
    length, start : float, m
    """

    depth: float
    length: float
    start: float = 0.0

    def __post_init__(self):
        _check(self, {"depth": HEIGHT, "length": LENGTH, "start": START})

    @property
    def feature(self) -> float:
        return self.length

    def height(self, s) -> np.ndarray:
        return _cosine_bump(s, -self.depth, self.length, self.start)[0]

    def slope(self, s) -> np.ndarray:
        return _cosine_bump(s, -self.depth, self.length, self.start)[1]

    def grid(self, start: float, step: float, count: int) -> tuple[np.ndarray, np.ndarray]:
        return _cosine_bump_grid(start, step, count, -self.depth, self.length, self.start)


@dataclass(frozen=True)
class Sine(Profile):
    """``h = A sin 2 pi (s - s0)/lambda`` for s >= s0, 0 before (continuous at s0).

    Attributes
    ----------
    amplitude : float, m
    wavelength : float, m
    start : float, m
    """

    amplitude: float
    wavelength: float
    start: float = 0.0

    def __post_init__(self):
        _check(self, {"amplitude": SIGNED_HEIGHT, "wavelength": LENGTH, "start": START})

    @property
    def feature(self) -> float:
        return self.wavelength

    def height(self, s) -> np.ndarray:
        s = _asarray(s)
        arg = 2.0 * math.pi * (s - self.start) / self.wavelength
        return np.where(s >= self.start, self.amplitude * np.sin(arg), 0.0)

    def slope(self, s) -> np.ndarray:
        s = _asarray(s)
        k = 2.0 * math.pi / self.wavelength
        arg = k * (s - self.start)
        return np.where(s >= self.start, self.amplitude * k * np.cos(arg), 0.0)


@dataclass(frozen=True)
class Ramp(Profile):
    """A smoothed step (half cosine): 0 before s0, ``H/2 (1 - cos pi (s - s0)/l)``, H after s0 + l.

    Attributes
    ----------
    step : float, m
        H, the step (negative: a step down).
    length : float, m
        l, the transition length (> 0).
    start : float, m
    """

    step: float
    length: float
    start: float = 0.0

    def __post_init__(self):
        _check(self, {"step": SIGNED_HEIGHT, "length": LENGTH, "start": START})

    @property
    def feature(self) -> float:
        return self.length

    def height(self, s) -> np.ndarray:
        s = _asarray(s)
        u = np.clip((s - self.start) / self.length, 0.0, 1.0)
        return 0.5 * self.step * (1.0 - np.cos(math.pi * u))

    def slope(self, s) -> np.ndarray:
        s = _asarray(s)
        u = (s - self.start) / self.length
        inside = (u >= 0.0) & (u <= 1.0)
        return np.where(inside, 0.5 * math.pi * self.step / self.length
                        * np.sin(math.pi * u), 0.0)


@dataclass(frozen=True)
class SumProfile(Profile):
    """The sum of several profiles (a bump on a random road, ...)."""

    terms: tuple[Profile, ...]

    @classmethod
    def of(cls, *profiles: Profile) -> Profile:
        terms: list[Profile] = []
        for p in profiles:
            if isinstance(p, SumProfile):
                terms.extend(p.terms)
            elif not isinstance(p, Flat):
                terms.append(p)
        if not terms:
            return Flat()
        if len(terms) == 1:
            return terms[0]
        return cls(tuple(terms))

    @property
    def feature(self) -> float:
        return min(p.feature for p in self.terms)

    def height(self, s) -> np.ndarray:
        return sum((p.height(s) for p in self.terms), np.zeros_like(_asarray(s)))

    def slope(self, s) -> np.ndarray:
        return sum((p.slope(s) for p in self.terms), np.zeros_like(_asarray(s)))

    def height_grid(self, start: float, step: float, count: int) -> np.ndarray:
        return sum((p.height_grid(start, step, count) for p in self.terms), np.zeros(count))

    def slope_grid(self, start: float, step: float, count: int) -> np.ndarray:
        return sum((p.slope_grid(start, step, count) for p in self.terms), np.zeros(count))

    def grid(self, start: float, step: float, count: int) -> tuple[np.ndarray, np.ndarray]:
        h, dh = np.zeros(count), np.zeros(count)
        for p in self.terms:
            a, b = p.grid(start, step, count)
            h += a
            dh += b
        return h, dh
