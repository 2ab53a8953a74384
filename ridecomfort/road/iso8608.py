"""ISO 8608 random roads by harmonic superposition.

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

import math
from collections.abc import Mapping
from dataclasses import dataclass
from functools import cached_property

import numpy as np

from ..exceptions import InputError
from ..model.validate import finite
from .limits import LINES, SEED, SPATIAL_FREQUENCY, TRACK_WIDTH
from .profiles import Flat, Profile, _asarray
from .tracks import DEFAULT_TRACK_WIDTH, TRACKS, Road

__all__ = ["Harmonic", "Iso8608Spectrum", "ISO8608_BAND", "ISO8608_CLASSES", "ISO8608_LINES",
           "ISO8608_N0", "TRACK_MODES", "iso8608_psd",
           "isotropic_coherence", "iso8608"]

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
#: Default band of a generated road, cycles/m: wavelengths of 91 m to 0.35 m.
ISO8608_BAND = (0.011, 2.83)
#: Default number of harmonic lines per track of a generated road.
ISO8608_LINES = 2000

_CHUNK = 250_000  # elements of one (points x lines) block in Harmonic: stays in cache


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

    @property
    def feature(self) -> float:
        """The shortest wavelength of the lines, m."""
        top = float(np.max(self.frequencies)) if self.frequencies.size else 0.0
        return 1.0 / top if top > 0 else math.inf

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


# -- ISO 8608 -----------------------------------------------------------------

def _road_class(road_class: str) -> str:
    c = str(road_class).strip().upper()
    if c not in ISO8608_CLASSES:
        raise InputError(f"iso8608 class: expected one of {', '.join(ISO8608_CLASSES)}, "
                         f"got {road_class!r}")
    return c


def _tracks(tracks: str, track_width: float) -> tuple[str, float]:
    """The left/right relation and the track width B, checked (iso8608 messages)."""
    if tracks not in TRACK_MODES:
        raise InputError(f"iso8608 tracks: expected one of {', '.join(TRACK_MODES)}, "
                         f"got {tracks!r}")
    return tracks, TRACK_WIDTH.check("iso8608 track_width", track_width)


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

    width = finite("track_width:", track_width, unit="m")
    if not width > 0:
        raise InputError(f"track_width: must be > 0 (m), got {track_width!r}")
    n = _asarray(n)
    x = 2.0 * math.pi * np.abs(n) * width
    out = np.ones_like(x)
    pos = x > 0
    out[pos] = x[pos] * k1(x[pos])
    return out


@dataclass(frozen=True)
class Iso8608Spectrum:
    """The spectrum an :func:`iso8608` road was generated from, or an ISO 8608 class alone.

    Attributes
    ----------
    road_class : str
        ``"A"`` ... ``"H"``.
    n_min, n_max : float, cycles/m
        Band of the harmonic lines; ``0`` and ``inf`` for the unbounded
        spectrum of :meth:`unbounded`.
    lines : int
        Harmonic lines per track of the generated road (0: not generated).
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

    @classmethod
    def unbounded(cls, road_class: str, *, tracks: str = "isotropic",
                  track_width: float = DEFAULT_TRACK_WIDTH) -> Iso8608Spectrum:
        """The class's ``Gd(n)`` at every n > 0 (no band), with the left/right coherence.

        The spectrum of the standard itself rather than of a generated road:
        :func:`ridecomfort.dynamics.frequency.iso8608_response` integrates it
        over the band the caller asks for.

        Raises
        ------
        InputError
            An unknown class or track relation, a track width that is not a
            finite number > 0 m.
        """
        tracks, width = _tracks(tracks, track_width)
        return cls(_road_class(road_class), 0.0, math.inf, 0, tracks, width)

    @property
    def gd0(self) -> float:
        """Gd(n0), m³."""
        return ISO8608_CLASSES[self.road_class]

    def psd(self, n) -> np.ndarray:
        """Gd(n) of each track inside [n_min, n_max], 0 outside, m³ (inf at n = 0)."""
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
        """R.m.s. height of a track over the band, ``sqrt(Gd(n0) n0² (1/n_min - 1/n_max))``, m.

        ``inf`` for an unbounded spectrum (``n_min = 0``).
        """
        if self.n_min <= 0:
            return math.inf
        return math.sqrt(self.gd0 * ISO8608_N0**2 * (1.0 / self.n_min - 1.0 / self.n_max))


def iso8608(road_class: str, *, seed: int = 0, tracks: str = "isotropic",
            track_width: float = DEFAULT_TRACK_WIDTH, n_min: float = ISO8608_BAND[0],
            n_max: float = ISO8608_BAND[1], lines: int = ISO8608_LINES,
            track: str = "both") -> Road:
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
        B, the distance between the tracks, for ``"isotropic"`` (default
        :data:`DEFAULT_TRACK_WIDTH`, 1.5 m; a vehicle's own is
        :func:`ridecomfort.road.track_width`).
    n_min, n_max : float, cycles/m, optional
        Band of the lines (default :data:`ISO8608_BAND`, 0.011 to 2.83
        cycles/m, wavelengths of 91 m to 0.35 m).
    lines : int, optional
        Number of harmonic lines N per track (default :data:`ISO8608_LINES`, 2000); the profile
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
    tracks, track_width = _tracks(tracks, track_width)
    if track not in TRACKS:
        raise InputError(f"iso8608 track: expected one of {', '.join(TRACKS)}, got {track!r}")
    n_min = SPATIAL_FREQUENCY.check("iso8608 n_min", n_min)
    n_max = SPATIAL_FREQUENCY.check("iso8608 n_max", n_max)
    if not n_max > n_min:
        raise InputError(f"iso8608 n_max: must be > n_min = {n_min:g}, got {n_max:g}")
    if isinstance(lines, str) or isinstance(seed, str):
        raise InputError(f"iso8608 {'lines' if isinstance(lines, str) else 'seed'}: must be a "
                         f"whole number, got {lines if isinstance(lines, str) else seed!r}")
    lines = LINES.check("iso8608 lines", lines)
    seed = SEED.check("iso8608 seed", seed)
    spec = Iso8608Spectrum(c, n_min, n_max, int(lines), tracks, track_width)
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
