"""Road profiles: height and slope of each wheel track as functions of distance.

A :class:`Road` holds one :class:`Profile` per track (``left``, ``right``).
A profile is continuous in the distance ``s`` (m) and gives its height
``height(s)`` (m) and slope ``slope(s) = dh/ds`` (m/m), both vectorised over
``s``.  Built in:

=============  ==============================================================
``bump``       cosine bump, ``h = H/2 (1 - cos 2 pi (s - s0)/l)`` on [s0, s0 + l]
``pothole``    the same, downwards (depth D: ``h = -D/2 (1 - cos ...)``)
``sine``       ``h = A sin 2 pi (s - s0)/lambda`` for s >= s0, 0 before
``ramp``       a smoothed step: ``h = H/2 (1 - cos pi (s - s0)/l)`` on [s0, s0 + l], H after
``iso8608``    random road of class A-H by harmonic superposition (ISO 8608:2016)
``csv``        a measured profile (distance, left[, right]), interpolated
``flat``       h = 0
=============  ==============================================================

Wheels and speed (SPEC.md section 8): a wheel on axle j, with the frontmost
axle at x_f, sees the road point ``s = v t - (x_f - x_j)``, and
``h' = v dh/ds``.  A wheel on the left side runs on the left track, one on
the right side on the right track; a wheel of the plane model (one wheel per
axle, the vehicle's centre line) sees the mean of the two tracks,
``(h_left + h_right)/2``, the part of the road that excites bounce and pitch.

ISO 8608 roads
--------------
The displacement PSD of ISO 8608:2016 with waviness w = 2,
``Gd(n) = Gd(n0) (n/n0)**-2``, ``n0 = 0.1`` cycles/m, with ``Gd(n0)`` the
geometric mean of the class (:data:`ISO8608_CLASSES`; each class spans a
factor 4, from half to twice its mean).  A track is the sum of N harmonic
lines at ``n_i = n_min + (i - 1/2) dn``, ``dn = (n_max - n_min)/N``, with
amplitude ``sqrt(2 Gd(n_i) dn)`` and a random phase (seeded), so its one-sided
PSD is Gd on [n_min, n_max] and its variance ``sum Gd(n_i) dn``, the integral
``Gd(n0) n0**2 (1/n_min - 1/n_max)``.  It repeats every ``1/dn`` m.

The two tracks are ``identical``, ``independent`` (independent phases), or
``isotropic`` (default): the coherence of an isotropic road surface, whose
two-dimensional spectrum makes the cross-spectral density of two parallel
tracks a distance B apart, for w = 2,

    G_LR(n) = rho(n) Gd(n),   rho(n) = 2 pi n B K1(2 pi n B)

(Dodds and Robson, "The description of road surface roughness", J. Sound
Vib. 31 (1973) 175-183; Cebon, Handbook of Vehicle-Road Interaction, 1999,
ch. 3), K1 the modified Bessel function of the second kind; ``rho`` falls
from 1 at long wavelengths to 0 at short ones and the magnitude-squared
coherence is ``rho**2``.  It is generated from the Cholesky factor of the
2 x 2 spectral matrix (Shinozuka and Jan, J. Sound Vib. 25 (1972) 111-128):
the right track is ``rho`` times the left track's lines plus, with amplitude
``sqrt(2 (1 - rho**2) Gd dn)``, independent lines at the frequencies shifted
by ``dn/2`` (the double-indexed frequencies of Deodatis, "Simulation of
ergodic multivariate stochastic processes", J. Eng. Mech. 122 (1996)
778-787), so both tracks have deterministic amplitudes and every sample
road has the target PSDs and cross-spectral density, not only their mean
over seeds.  Its period is ``2/dn``.
"""

from __future__ import annotations

import csv
import math
from collections.abc import Mapping
from dataclasses import dataclass, field
from functools import cached_property
from pathlib import Path
from typing import Any

import numpy as np

from .exceptions import InputError
from .validate import finite, positive

__all__ = [
    "Profile",
    "Flat",
    "Bump",
    "Pothole",
    "Sine",
    "Ramp",
    "Harmonic",
    "Measured",
    "SumProfile",
    "Road",
    "Iso8608Spectrum",
    "ISO8608_CLASSES",
    "ISO8608_N0",
    "TRACK_MODES",
    "ROAD_SHAPES",
    "iso8608_psd",
    "isotropic_coherence",
    "iso8608",
    "read_profile_csv",
    "parse_road",
    "road_help",
    "wheel_offsets",
    "wheel_tracks",
    "wheel_inputs",
]

#: ISO 8608:2016 road classes: geometric mean of Gd(n0), m³ (m² per cycle/m),
#: at n0 = 0.1 cycles/m, waviness w = 2.  Class k (A = 0) has 16e-6 * 4**k;
#: its bounds are half and twice the mean (A has no lower, H no upper bound).
ISO8608_CLASSES: Mapping[str, float] = {
    c: 16e-6 * 4.0**k for k, c in enumerate("ABCDEFGH")
}
#: Reference spatial frequency of ISO 8608, cycles/m.
ISO8608_N0 = 0.1
#: How the two tracks of a random road relate.
TRACK_MODES = ("identical", "independent", "isotropic")

_CHUNK = 250_000  # elements of one (points x lines) block in Harmonic: stays in cache


def _asarray(s) -> np.ndarray:
    return np.asarray(s, dtype=float)


# -- profiles of one track -----------------------------------------------------

class Profile:
    """Height of one track as a function of distance.

    Subclasses implement ``height(s)`` (m) and ``slope(s)`` (dh/ds, m/m),
    vectorised: ``s`` an array of distances in m, the result the same shape.
    """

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
    lo = max(0, math.floor((s0 - start) / step) - 1)    # one sample of margin each side;
    hi = min(count, math.ceil((s0 + length - start) / step) + 2)   # the mask decides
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


@dataclass(frozen=True, eq=False)
class Harmonic(Profile):
    """A sum of harmonic lines, ``h = sum_i a_i cos(2 pi n_i s + phi_i)``.

    Attributes
    ----------
    frequencies : ndarray, shape (N,), cycles/m
    amplitudes : ndarray, shape (N,), m
    phases : ndarray, shape (N,), rad
    """

    frequencies: np.ndarray
    amplitudes: np.ndarray
    phases: np.ndarray

    def _eval(self, s, derivative: bool) -> np.ndarray:
        s = _asarray(s)
        flat = s.reshape(-1)
        out = np.empty_like(flat)
        k = 2.0 * math.pi * self.frequencies
        weights = -self.amplitudes * k if derivative else self.amplitudes
        step = max(1, _CHUNK // max(1, k.size))
        for lo in range(0, flat.size, step):
            arg = np.multiply.outer(flat[lo:lo + step], k)
            arg += self.phases
            (np.sin if derivative else np.cos)(arg, out=arg)
            out[lo:lo + step] = arg @ weights
        return out.reshape(s.shape)

    def height(self, s) -> np.ndarray:
        return self._eval(s, False)

    def slope(self, s) -> np.ndarray:
        return self._eval(s, True)

    @cached_property
    def _runs(self) -> list[tuple[int, int]]:
        """Index ranges of lines with equally spaced frequencies."""
        f = self.frequencies
        runs, lo = [], 0
        for i in range(1, f.size):
            if i - lo >= 2 and abs((f[i] - f[i - 1]) - (f[lo + 1] - f[lo])) > \
                    1e-9 * abs(f[lo + 1] - f[lo]):
                runs.append((lo, i))
                lo = i
        runs.append((lo, f.size))
        return runs

    def _grid(self, start: float, step: float, count: int, derivative: bool) -> np.ndarray:
        """Sum on an equally spaced grid by the chirp z-transform (Bluestein), blocks of 4096.

        For lines ``n_i = n_0 + i dn``: ``h_k = Re[e^(2 pi i n_0 k ds) sum_i x_i w^(i k)]``
        with ``x_i = a_i e^(i (2 pi n_i s_0 + phi_i))`` and ``w = e^(2 pi i dn ds)``
        (agrees with the direct sum to about 1e-11 of the amplitude).
        """
        from scipy.signal import czt

        out = np.zeros(count)
        block = 4096
        for lo, hi in self._runs:
            n = self.frequencies[lo:hi]
            amp = self.amplitudes[lo:hi] * (2j * math.pi * n if derivative else 1.0)
            if hi - lo < 16:
                s = start + step * np.arange(count)
                sub = Harmonic(n, self.amplitudes[lo:hi], self.phases[lo:hi])
                out += sub._eval(s, derivative)
                continue
            dn = (n[-1] - n[0]) / (n.size - 1)
            w = np.exp(2j * math.pi * dn * step)
            k = np.arange(min(block, count))
            for b in range(0, count, block):
                m = min(block, count - b)
                s0 = start + step * b
                x = amp * np.exp(1j * (2.0 * math.pi * n * s0 + self.phases[lo:hi]))
                X = czt(x, m=m, w=w, a=1.0)
                out[b:b + m] += np.real(np.exp(2j * math.pi * n[0] * step * k[:m]) * X)
        return out

    def height_grid(self, start: float, step: float, count: int) -> np.ndarray:
        if count < 64:
            return super().height_grid(start, step, count)
        return self._grid(float(start), float(step), int(count), False)

    def slope_grid(self, start: float, step: float, count: int) -> np.ndarray:
        if count < 64:
            return super().slope_grid(start, step, count)
        return self._grid(float(start), float(step), int(count), True)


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
        if self.interp == "cubic":
            from scipy.interpolate import CubicSpline

            object.__setattr__(self, "_spline", CubicSpline(self.distance, self.heights))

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


# -- ISO 8608 -----------------------------------------------------------------

def _road_class(road_class: str) -> str:
    c = str(road_class).strip().upper()
    if c not in ISO8608_CLASSES:
        raise InputError(f"iso8608 class: expected one of {', '.join(ISO8608_CLASSES)}, "
                         f"got {road_class!r}")
    return c


def iso8608_psd(n, road_class: str) -> np.ndarray:
    """One-sided displacement PSD of an ISO 8608 class, ``Gd(n) = Gd(n0) (n/n0)**-2``.

    Parameters
    ----------
    n : array_like, cycles/m
        Spatial frequencies (> 0).
    road_class : str
        ``"A"`` ... ``"H"``.

    Returns
    -------
    ndarray, m³ (m² per cycle/m)
        ISO 8608:2016, waviness w = 2, Gd(n0) the class's geometric mean.
    """
    gd0 = ISO8608_CLASSES[_road_class(road_class)]
    n = _asarray(n)
    with np.errstate(divide="ignore"):
        return gd0 * (n / ISO8608_N0) ** -2.0


def isotropic_coherence(n, track_width: float) -> np.ndarray:
    """Coherence function of two parallel tracks of an isotropic road, w = 2.

    ``rho(n) = 2 pi n B K1(2 pi n B)``: the ratio of the (real) cross-spectral
    density of the two tracks to their common PSD (Dodds and Robson 1973).
    The magnitude-squared coherence is ``rho**2``.

    Parameters
    ----------
    n : array_like, cycles/m
    track_width : float, m
        B, the distance between the two wheel tracks (> 0).

    Returns
    -------
    ndarray, same shape as `n`, in [0, 1]
    """
    from scipy.special import k1

    n = _asarray(n)
    x = 2.0 * math.pi * np.abs(n) * float(track_width)
    out = np.ones_like(x)
    pos = x > 0
    out[pos] = x[pos] * k1(x[pos])
    return out


@dataclass(frozen=True)
class Iso8608Spectrum:
    """The spectrum an :func:`iso8608` road was generated from.

    Attributes
    ----------
    road_class : str
        ``"A"`` ... ``"H"``.
    n_min, n_max : float, cycles/m
        Band of the harmonic lines.
    lines : int
    tracks : {"identical", "independent", "isotropic"}
    track_width : float, m
        B of the isotropic coherence.
    """

    road_class: str
    n_min: float
    n_max: float
    lines: int
    tracks: str
    track_width: float

    @property
    def gd0(self) -> float:
        """Gd(n0), m³."""
        return ISO8608_CLASSES[self.road_class]

    def psd(self, n) -> np.ndarray:
        """Gd(n) of each track inside [n_min, n_max], 0 outside, m³."""
        n = _asarray(n)
        inside = (n >= self.n_min) & (n <= self.n_max)
        g = iso8608_psd(np.where(inside, n, 1.0), self.road_class)
        return np.where(inside, g, 0.0)

    def coherence(self, n) -> np.ndarray:
        """The coherence function rho(n) = G_LR / Gd between the tracks (1, 0 or isotropic)."""
        n = _asarray(n)
        if self.tracks == "identical":
            return np.ones_like(n)
        if self.tracks == "independent":
            return np.zeros_like(n)
        return isotropic_coherence(n, self.track_width)

    def cross_psd(self, n) -> np.ndarray:
        """Cross-spectral density G_LR(n) = rho(n) Gd(n) of the two tracks, m³ (real)."""
        return self.coherence(n) * self.psd(n)

    def rms(self) -> float:
        """R.m.s. height of a track over the band, ``sqrt(Gd(n0) n0² (1/n_min - 1/n_max))``, m."""
        return math.sqrt(self.gd0 * ISO8608_N0**2 * (1.0 / self.n_min - 1.0 / self.n_max))


def iso8608(road_class: str, *, seed: int = 0, tracks: str = "isotropic",
            track_width: float = 1.5, n_min: float = 0.011, n_max: float = 2.83,
            lines: int = 2000, track: str = "both") -> Road:
    """A random road of ISO 8608 class `road_class` by harmonic superposition.

    Parameters
    ----------
    road_class : str
        ``"A"`` (very good) ... ``"H"`` (very poor).
    seed : int, optional
        Seed of the random phases (``numpy.random.default_rng``).
    tracks : {"isotropic", "identical", "independent"}, optional
        How the left and right tracks relate (module docstring).
    track_width : float, m, optional
        B, the distance between the tracks, for ``"isotropic"`` (default 1.5).
    n_min, n_max : float, cycles/m, optional
        Band of the lines (default 0.011 to 2.83 cycles/m, wavelengths of
        91 m to 0.35 m).
    lines : int, optional
        Number of harmonic lines N per track (default 2000); the profile
        repeats every ``N/(n_max - n_min)`` m.
    track : {"both", "left", "right"}, optional
        Put the random profile on both tracks (related by `tracks`) or on
        one only (the other flat).

    Returns
    -------
    Road
        With ``spectrum`` set to its :class:`Iso8608Spectrum`.
    """
    c = _road_class(road_class)
    if tracks not in TRACK_MODES:
        raise InputError(f"iso8608 tracks: expected one of {', '.join(TRACK_MODES)}, "
                         f"got {tracks!r}")
    if track not in _TRACKS:
        raise InputError(f"iso8608 track: expected one of {', '.join(_TRACKS)}, got {track!r}")
    n_min, n_max, track_width = float(n_min), float(n_max), float(track_width)
    if not (math.isfinite(n_min) and n_min > 0):
        raise InputError(f"iso8608 n_min: must be > 0, got {n_min!r}")
    if not (math.isfinite(n_max) and n_max > n_min):
        raise InputError(f"iso8608 n_max: must be > n_min = {n_min!r}, got {n_max!r}")
    if isinstance(lines, bool) or not isinstance(lines, int | np.integer) or lines < 1:
        raise InputError(f"iso8608 lines: must be a whole number >= 1, got {lines!r}")
    if not (math.isfinite(track_width) and track_width > 0):
        raise InputError(f"iso8608 track_width: must be > 0, got {track_width!r}")
    spec = Iso8608Spectrum(c, float(n_min), float(n_max), int(lines), tracks, float(track_width))
    dn = (spec.n_max - spec.n_min) / spec.lines
    n = spec.n_min + (np.arange(spec.lines) + 0.5) * dn
    amp = np.sqrt(2.0 * iso8608_psd(n, c) * dn)
    rng = np.random.default_rng(seed)
    phi = rng.uniform(0.0, 2.0 * math.pi, spec.lines)
    psi = rng.uniform(0.0, 2.0 * math.pi, spec.lines)
    left = Harmonic(n, amp, phi)
    if tracks == "identical":
        right: Profile = left
    elif tracks == "independent":
        right = Harmonic(n, amp, psi)
    else:
        # common part: rho times the left lines; own part on the lines shifted by dn/2
        # (Deodatis 1996), so the right track's amplitudes are deterministic too
        n2 = n + 0.5 * dn
        rho = isotropic_coherence(n, spec.track_width)
        rho2 = isotropic_coherence(n2, spec.track_width)
        amp2 = np.sqrt(2.0 * iso8608_psd(n2, c) * dn * np.clip(1.0 - rho2**2, 0.0, None))
        right = Harmonic(np.concatenate([n, n2]), np.concatenate([rho * amp, amp2]),
                         np.concatenate([phi, psi]))
    desc = f"iso8608 class {c}, seed {seed}, {tracks} tracks"
    if track == "left":
        return Road(left, Flat(), description=desc + ", left track only", spectrum=spec)
    if track == "right":
        return Road(Flat(), left, description=desc + ", right track only", spectrum=spec)
    return Road(left, right, description=desc, spectrum=spec)


# -- measured profiles ---------------------------------------------------------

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
    p = Path(path)
    try:
        text = p.read_text(encoding="utf-8")
    except (OSError, UnicodeDecodeError) as exc:
        raise InputError(f"{path}: cannot read the road file ({exc.__class__.__name__}: "
                         f"{getattr(exc, 'strerror', None) or exc})") from None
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
    bad = np.nonzero(np.diff(d) <= 0)[0]
    if bad.size:
        k = int(bad[0])
        raise InputError(f"{path} line {rows[k + 1][0]}: distance must increase, got "
                         f"{float(d[k + 1])!r} after {float(d[k])!r}")
    left = Measured(d, arr[:, 1].copy(), interp)
    right = Measured(d, arr[:, 2].copy(), interp) if arr.shape[1] == 3 else left
    return Road(left, right, description=f"measured profile {p.name} ({interp})")


# -- the road ------------------------------------------------------------------

_TRACKS = ("both", "left", "right")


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
        if track not in _TRACKS:
            raise InputError(f"track: expected one of {', '.join(_TRACKS)}, got {track!r}")
        left = profile if track in ("both", "left") else Flat()
        right = profile if track in ("both", "right") else Flat()
        return cls(left, right, description)

    @classmethod
    def flat(cls) -> Road:
        return cls(Flat(), Flat(), "flat")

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

def wheel_offsets(vehicle) -> np.ndarray:
    """Distance of each road input behind the front axle, ``x_f - x_j``, m.

    Shape (n_inputs,), in the vehicle's input order (``h1L``, ``h1R``, ...):
    the wheel sees ``s = v t - offset`` (SPEC.md section 8), so its input is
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
    (SPEC.md section 8), left wheels on the left track, right wheels on the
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
    v = positive("speed", speed, unit="m/s")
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


# -- the command-line form -----------------------------------------------------

# parameter kinds: "pos" number > 0, "num" any finite number, "nonneg" >= 0,
# "int" whole number >= 0, "posint" >= 1, "class", "track", "tracks", "interp", "path"
_P = tuple[str, Any]  # (kind, default); default _REQUIRED for required
_REQUIRED = object()

#: Shape -> {parameter: (kind, default)} for :func:`parse_road`.
ROAD_SHAPES: Mapping[str, Mapping[str, _P]] = {
    "bump": {"height": ("pos", _REQUIRED), "length": ("pos", _REQUIRED),
             "start": ("num", 0.0), "track": ("track", "both")},
    "pothole": {"depth": ("pos", _REQUIRED), "length": ("pos", _REQUIRED),
                "start": ("num", 0.0), "track": ("track", "both")},
    "sine": {"amplitude": ("pos", _REQUIRED), "wavelength": ("pos", _REQUIRED),
             "start": ("num", 0.0), "track": ("track", "both")},
    "ramp": {"height": ("num", _REQUIRED), "length": ("pos", _REQUIRED),
             "start": ("num", 0.0), "track": ("track", "both")},
    "iso8608": {"class": ("class", _REQUIRED), "seed": ("int", 0),
                "tracks": ("tracks", "isotropic"), "track_width": ("pos", None),
                "n_min": ("pos", 0.011), "n_max": ("pos", 2.83), "lines": ("posint", 2000),
                "track": ("track", "both")},
    "csv": {"file": ("path", _REQUIRED), "interp": ("interp", "linear"),
            "track": ("track", "both")},
    "flat": {},
}

_UNITS = {"height": "m", "depth": "m", "length": "m", "start": "m", "amplitude": "m",
          "wavelength": "m", "track_width": "m", "n_min": "cycles/m", "n_max": "cycles/m"}


def road_help() -> str:
    """The accepted shapes and parameters, for ``--help``."""
    lines = []
    for shape, params in ROAD_SHAPES.items():
        parts = []
        for name, (_kind, default) in params.items():
            unit = f" {_UNITS[name]}" if name in _UNITS else ""
            if default is _REQUIRED:
                parts.append(f"{name}{unit}")
            elif default is None:
                parts.append(f"[{name}{unit}]")
            else:
                parts.append(f"[{name}={default}]")
        lines.append(f"  {shape}:{','.join(parts)}" if parts else f"  {shape}")
    return "\n".join(lines)


def _value(shape: str, name: str, kind: str, text: str) -> Any:
    where = f"--road {shape}: {name}"
    if kind in ("pos", "num", "nonneg"):
        v = finite(f"{where}:", text)
        if kind == "pos" and not v > 0:
            raise InputError(f"{where}: must be > 0, got {text!r}")
        if kind == "nonneg" and not v >= 0:
            raise InputError(f"{where}: must be >= 0, got {text!r}")
        return v
    if kind in ("int", "posint"):
        try:
            v = int(text)
        except ValueError:
            raise InputError(f"{where}: must be a whole number, got {text!r}") from None
        low = 1 if kind == "posint" else 0
        if v < low:
            raise InputError(f"{where}: must be >= {low}, got {text!r}")
        return v
    choices = {"class": tuple(ISO8608_CLASSES), "track": _TRACKS, "tracks": TRACK_MODES,
               "interp": ("linear", "cubic")}.get(kind)
    if choices is not None:
        v = text.upper() if kind == "class" else text.lower()
        if v not in choices:
            raise InputError(f"{where}: expected one of {', '.join(choices)}, got {text!r}")
        return v
    if not text:
        raise InputError(f"{where}: must not be empty")
    return text  # path


def parse_road(spec: str, *, track_width: float | None = None) -> Road:
    """A road from its command-line form, ``shape:name=value,name=value``.

    ``bump:height=0.05,length=0.5,start=1.0,track=left``; ``track`` is
    ``left``, ``right`` or ``both`` (default).  Shapes and their parameters:
    :data:`ROAD_SHAPES` (also :func:`road_help`).  Values are numbers or
    words, never evaluated.

    Parameters
    ----------
    spec : str
    track_width : float, m, optional
        Default B of an ``iso8608`` road with isotropic tracks when the spec
        does not give ``track_width`` (the caller's vehicle track; else 1.5).

    Raises
    ------
    InputError
        An unknown shape or parameter, a missing or bad value, listing what
        is accepted.
    """
    text = str(spec).strip()
    shape, _, rest = text.partition(":")
    shape = shape.strip().lower()
    if shape not in ROAD_SHAPES:
        raise InputError(f"--road: unknown shape {shape!r}; expected one of "
                         f"{', '.join(ROAD_SHAPES)}")
    params = ROAD_SHAPES[shape]
    given: dict[str, str] = {}
    for item in (p for p in rest.split(",") if p.strip()) if rest.strip() else ():
        name, eq, val = item.partition("=")
        name = name.strip().lower()
        if not eq:
            raise InputError(f"--road {shape}: expected name=value, got {item.strip()!r}")
        if name not in params:
            accepted = ", ".join(params) or "no parameters"
            raise InputError(f"--road {shape}: unknown parameter {name!r}; expected {accepted}")
        if name in given:
            raise InputError(f"--road {shape}: parameter {name!r} given twice")
        given[name] = val.strip()
    values: dict[str, Any] = {}
    for name, (kind, default) in params.items():
        if name in given:
            values[name] = _value(shape, name, kind, given[name])
        elif default is _REQUIRED:
            raise InputError(f"--road {shape}: missing {name}; {shape} takes "
                             f"{', '.join(params)}")
        else:
            values[name] = default
    desc = text
    tr = values.get("track", "both")
    if shape == "flat":
        return Road.flat()
    if shape == "bump":
        prof: Profile = Bump(values["height"], values["length"], values["start"])
    elif shape == "pothole":
        prof = Pothole(values["depth"], values["length"], values["start"])
    elif shape == "sine":
        prof = Sine(values["amplitude"], values["wavelength"], values["start"])
    elif shape == "ramp":
        prof = Ramp(values["height"], values["length"], values["start"])
    elif shape == "iso8608":
        if values["n_max"] <= values["n_min"]:
            raise InputError(f"--road iso8608: n_max must be > n_min = {values['n_min']}, "
                             f"got {values['n_max']}")
        tw = values["track_width"] or track_width or 1.5
        return iso8608(values["class"], seed=values["seed"], tracks=values["tracks"],
                       track_width=tw, n_min=values["n_min"], n_max=values["n_max"],
                       lines=values["lines"], track=tr)
    else:  # csv
        road = read_profile_csv(values["file"], interp=values["interp"])
        if tr == "both":
            return road
        return Road.on(road.left, tr, desc)
    return Road.on(prof, tr, desc)

