"""ISO 2631-1 evaluation figures of a frequency-weighted acceleration.

All functions below except :func:`evaluate` take the *weighted* signal
``a_w(t)`` (see :func:`ridecomfort.comfort.apply_weighting`); :func:`evaluate`
weights the raw signal itself and records which weighting it used, so that a
crest factor or a VDV cannot silently be taken on the unweighted signal.

A record of ``n`` samples at rate ``fs`` lasts ``T = n/fs`` and the integrals
are sums over the samples times ``1/fs`` (exact for a periodic signal sampled
over whole periods with more than four samples per period):

- weighted r.m.s. (ISO 2631-1:1997, 6.1, eq. (1)): ``a_w = (1/T int a_w^2 dt)^(1/2)``
- running r.m.s., linear integration (6.3.1, eq. (2)):
  ``a_w(t0) = (1/tau int_{t0-tau}^{t0} a_w^2 dt)^(1/2)``, ``tau = 1 s``;
  MTVV = max over ``t0`` (eq. (4))
- vibration dose value (6.3.2, eq. (5)): ``VDV = (int_0^T a_w^4 dt)^(1/4)``,
  m/s^1.75, *not* divided by the duration
- crest factor (6.2): ``max |a_w(t)| / a_w`` of the weighted signal
- the ratios that call for the additional methods (6.3.3):
  ``MTVV/a_w > 1.5`` and ``VDV/(a_w T^(1/4)) > 1.75``; the basic method is
  normally sufficient for crest factors up to 9 (6.2)
- point vibration total value (6.5, eq. (10)): ``a_v = (sum_j k_j^2 a_wj^2)^(1/2)``
  with the multiplying factors of :data:`COMFORT_FACTORS` (clause 8) or, kept
  apart, :data:`HEALTH_FACTORS` (clause 7)
- comfort reactions in public transport (Annex C): the overlapping bands of
  :data:`COMFORT_BANDS`; :func:`comfort_reactions` reports every band a value
  falls in.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass
from types import MappingProxyType

import numpy as np
from numpy.typing import ArrayLike

from ..exceptions import InputError
from .weighting import _fs, _signal, apply_weighting

__all__ = [
    "MTVV_TAU",
    "COMFORT_BANDS",
    "COMFORT_FACTORS",
    "CREST_FACTOR_LIMIT",
    "HEALTH_FACTORS",
    "MTVV_RATIO_LIMIT",
    "VDV_RATIO_LIMIT",
    "AxisFactor",
    "ComfortBand",
    "VibrationEvaluation",
    "VibrationTotalValue",
    "comfort_reactions",
    "crest_factor",
    "evaluate",
    "mtvv",
    "running_rms",
    "vdv",
    "vibration_total_value",
    "weighted_rms",
]

#: Integration time of the running r.m.s. and the MTVV, s (ISO 2631-1:1997, 6.3.1).
MTVV_TAU = 1.0
#: Crest factor up to which the basic (r.m.s.) method is normally sufficient, ISO 2631-1 6.2.
CREST_FACTOR_LIMIT = 9.0
#: MTVV/a_w above which the additional methods are advised, ISO 2631-1 6.3.3.
MTVV_RATIO_LIMIT = 1.5
#: VDV/(a_w T^(1/4)) above which the additional methods are advised, ISO 2631-1 6.3.3.
VDV_RATIO_LIMIT = 1.75


# --------------------------------------------------------------------------- signal figures

def weighted_rms(a_w: ArrayLike) -> float:
    """Weighted r.m.s. acceleration ``a_w = (1/T int a_w(t)^2 dt)^(1/2)`` (ISO 2631-1 6.1, eq. (1)).

    Parameters
    ----------
    a_w : array_like, shape (n,), m/s^2
        Frequency-weighted acceleration, uniformly sampled.

    Returns
    -------
    float, m/s^2
    """
    x = _signal(a_w, "weighted_rms")
    return float(np.sqrt(np.mean(x * x)))


def _window(n: int, fs: float, tau: float, where: str) -> int:
    try:
        tau = float(tau)
    except (TypeError, ValueError):
        raise InputError(f"{where}: tau must be a number of seconds, got {tau!r}") from None
    if not math.isfinite(tau) or tau <= 0.0:
        raise InputError(f"{where}: tau must be a finite time > 0 s, got {tau!r}")
    window = int(round(tau * fs))
    if window < 1:
        raise InputError(f"{where}: tau*fs must be at least one sample, got {tau * fs:g}")
    if window > n:
        raise InputError(f"{where}: the record ({n / fs:g} s) is shorter than the "
                         f"integration time tau = {tau:g} s")
    return window


def running_rms(a_w: ArrayLike, fs: float, *, tau: float = MTVV_TAU) -> np.ndarray:
    """Running r.m.s. with linear integration (ISO 2631-1 6.3.1, eq. (2)).

    ``a_w(t0) = (1/tau int_{t0-tau}^{t0} a_w(t)^2 dt)^(1/2)`` over every
    window of ``N = round(tau fs)`` consecutive samples lying inside the
    record.

    Parameters
    ----------
    a_w : array_like, shape (n,), m/s^2
        Frequency-weighted acceleration.
    fs : float, Hz
        Sampling rate.
    tau : float, s
        Integration time (1 s, as the standard recommends).

    Returns
    -------
    ndarray, shape (n - N + 1,), m/s^2
        Element ``k`` is the r.m.s. of samples ``k .. k+N-1``, i.e. the
        value at ``t0 = (k + N)/fs`` for sample ``i`` taken at ``i/fs``.
    """
    x = _signal(a_w, "running_rms")
    rate = _fs(fs, "running_rms")
    window = _window(x.size, rate, tau, "running_rms")
    # Window sums from prefix sums restarted in every block of `window` samples, so that the
    # rounding of a sum is relative to the energy of the two blocks it spans and a loud event
    # does not swamp the quiet windows long after it (one global prefix sum would).
    blocks = -(-x.size // window) + 1
    squares = np.zeros(blocks * window)
    squares[: x.size] = x * x
    prefix = np.zeros((blocks, window + 1))
    prefix[:, 1:] = np.cumsum(squares.reshape(blocks, window), axis=1)
    start = np.arange(x.size - window + 1)
    block, offset = np.divmod(start, window)
    sums = prefix[block, window] - prefix[block, offset] + prefix[block + 1, offset]
    return np.sqrt(np.maximum(sums, 0.0) / window)


def mtvv(a_w: ArrayLike, fs: float, *, tau: float = MTVV_TAU) -> float:
    """Maximum transient vibration value, the largest running r.m.s. (ISO 2631-1 6.3.1, eq. (4)).

    Parameters
    ----------
    a_w : array_like, shape (n,), m/s^2
        Frequency-weighted acceleration, at least ``tau`` long.
    fs : float, Hz
        Sampling rate.
    tau : float, s
        Integration time of :func:`running_rms` (1 s).

    Returns
    -------
    float, m/s^2
    """
    return float(np.max(running_rms(a_w, fs, tau=tau)))


def vdv(a_w: ArrayLike, fs: float) -> float:
    """Fourth-power vibration dose value ``VDV = (int_0^T a_w(t)^4 dt)^(1/4)`` (ISO 2631-1 6.3.2).

    Not divided by the duration: the VDV grows as ``T^(1/4)`` for a
    stationary signal (a sinusoid of amplitude ``A`` over whole periods gives
    ``(3/8)^(1/4) A T^(1/4)``).

    Parameters
    ----------
    a_w : array_like, shape (n,), m/s^2
        Frequency-weighted acceleration.
    fs : float, Hz
        Sampling rate.

    Returns
    -------
    float, m/s^1.75
    """
    x = _signal(a_w, "vdv")
    rate = _fs(fs, "vdv")
    return float((np.sum(x ** 4) / rate) ** 0.25)


def crest_factor(a_w: ArrayLike) -> float:
    """Crest factor ``max |a_w(t)| / a_w`` of the weighted signal (ISO 2631-1 6.2).

    Parameters
    ----------
    a_w : array_like, shape (n,), m/s^2
        Frequency-weighted acceleration (the standard's crest factor is the
        weighted one; the unweighted signal gives a different number).

    Returns
    -------
    float, dimensionless
        ``nan`` for an all-zero signal.
    """
    x = _signal(a_w, "crest_factor")
    rms = math.sqrt(float(np.mean(x * x)))
    return float(np.max(np.abs(x)) / rms) if rms > 0.0 else math.nan


# --------------------------------------------------------------------------- evaluation

@dataclass(frozen=True)
class VibrationEvaluation:
    """The ISO 2631-1 figures of one weighted signal.

    Attributes
    ----------
    weighting : str
        Weighting applied to the raw signal (``"Wk"``, ...).
    fs : float, Hz
        Sampling rate.
    duration : float, s
        ``T = n/fs``.
    a_w : float, m/s^2
        Weighted r.m.s. (6.1).
    peak : float, m/s^2
        ``max |a_w(t)|``.
    crest_factor : float
        ``peak / a_w`` (``nan`` if ``a_w = 0``).
    mtvv : float, m/s^2
        Maximum of the running r.m.s. over ``tau`` (6.3.1).
    vdv : float, m/s^1.75
        Vibration dose value over the record (6.3.2).
    tau : float, s
        Integration time of the running r.m.s.
    """

    weighting: str
    fs: float
    duration: float
    a_w: float
    peak: float
    crest_factor: float
    mtvv: float
    vdv: float
    tau: float

    @property
    def mtvv_ratio(self) -> float:
        """``MTVV / a_w`` (6.3.3); ``nan`` if ``a_w = 0``."""
        return self.mtvv / self.a_w if self.a_w > 0.0 else math.nan

    @property
    def vdv_ratio(self) -> float:
        """``VDV / (a_w T^(1/4))`` (6.3.3); ``nan`` if ``a_w = 0``."""
        return self.vdv / (self.a_w * self.duration ** 0.25) if self.a_w > 0.0 else math.nan

    @property
    def additional_methods(self) -> tuple[str, ...]:
        """The criteria of 6.2 / 6.3.3 this signal exceeds (empty: the basic method suffices)."""
        reasons = []
        if self.crest_factor > CREST_FACTOR_LIMIT:
            reasons.append(f"crest factor {self.crest_factor:.3g} > {CREST_FACTOR_LIMIT:g}")
        if self.mtvv_ratio > MTVV_RATIO_LIMIT:
            reasons.append(f"MTVV/a_w = {self.mtvv_ratio:.3g} > {MTVV_RATIO_LIMIT:g}")
        if self.vdv_ratio > VDV_RATIO_LIMIT:
            reasons.append(f"VDV/(a_w T^1/4) = {self.vdv_ratio:.3g} > {VDV_RATIO_LIMIT:g}")
        return tuple(reasons)


def evaluate(name: str, signal: ArrayLike, fs: float, *, method: str = "fft",
             periodic: bool = True, tau: float = MTVV_TAU) -> VibrationEvaluation:
    """Weight a raw acceleration and compute its ISO 2631-1 figures.

    Parameters
    ----------
    name : str
        Weighting for this axis (:data:`COMFORT_FACTORS` names the one each
        axis uses).
    signal : array_like, shape (n,), m/s^2 (rad/s^2 for rotation)
        Unweighted acceleration, at least ``tau`` long.
    fs : float, Hz
        Sampling rate.
    method, periodic
        Passed to :func:`ridecomfort.comfort.apply_weighting`.
    tau : float, s
        Integration time of the running r.m.s. and MTVV.

    Returns
    -------
    VibrationEvaluation
    """
    weighted = apply_weighting(name, signal, fs, method=method, periodic=periodic)
    rate = float(fs)
    a_w = weighted_rms(weighted)
    peak = float(np.max(np.abs(weighted)))
    return VibrationEvaluation(
        weighting=name, fs=rate, duration=weighted.size / rate, a_w=a_w, peak=peak,
        crest_factor=peak / a_w if a_w > 0.0 else math.nan,
        mtvv=mtvv(weighted, rate, tau=tau), vdv=vdv(weighted, rate), tau=float(tau),
    )


# --------------------------------------------------------------------------- total value

@dataclass(frozen=True)
class AxisFactor:
    """Weighting and multiplying factor of one axis at one measuring point.

    Attributes
    ----------
    point : str
        ``"seat_surface"``, ``"seat_back"``, ``"feet"`` or ``"floor"`` (standing).
    axis : str
        ``"x"``, ``"y"``, ``"z"`` (translation) or ``"rx"``, ``"ry"``, ``"rz"``
        (rotation about them: roll, pitch, yaw), ISO 2631-1 basicentric axes.
    weighting : str
        Weighting the axis uses.
    k : float
        Multiplying factor; dimensionless for translation, m/rad for rotation.
    clause : str
        Where ISO 2631-1:1997 gives it.
    """

    point: str
    axis: str
    weighting: str
    k: float
    clause: str


def _factor_table(rows) -> MappingProxyType:
    table: dict[str, dict[str, AxisFactor]] = {}
    for point, axis, name, k, clause in rows:
        table.setdefault(point, {})[axis] = AxisFactor(point, axis, name, k, clause)
    return MappingProxyType({p: MappingProxyType(axes) for p, axes in table.items()})


#: Comfort: weighting and multiplying factor per point and axis,
#: ISO 2631-1:1997 8.2.2 (seated: seat surface translation and rotation,
#: seat back, feet) and 8.2.3 (standing, floor).  ``COMFORT_FACTORS[point][axis]``.
COMFORT_FACTORS: MappingProxyType[str, MappingProxyType[str, AxisFactor]] = _factor_table([
    ("seat_surface", "x", "Wd", 1.0, "8.2.2"),
    ("seat_surface", "y", "Wd", 1.0, "8.2.2"),
    ("seat_surface", "z", "Wk", 1.0, "8.2.2"),
    ("seat_surface", "rx", "We", 0.63, "8.2.2"),     # m/rad
    ("seat_surface", "ry", "We", 0.40, "8.2.2"),     # m/rad
    ("seat_surface", "rz", "We", 0.20, "8.2.2"),     # m/rad
    ("seat_back", "x", "Wc", 0.80, "8.2.2"),
    ("seat_back", "y", "Wd", 0.50, "8.2.2"),
    ("seat_back", "z", "Wd", 0.40, "8.2.2"),
    ("feet", "x", "Wk", 0.25, "8.2.2"),
    ("feet", "y", "Wk", 0.25, "8.2.2"),
    ("feet", "z", "Wk", 0.40, "8.2.2"),
    ("floor", "x", "Wd", 1.0, "8.2.3"),
    ("floor", "y", "Wd", 1.0, "8.2.3"),
    ("floor", "z", "Wk", 1.0, "8.2.3"),
])

#: Health, kept apart from comfort: seated person, seat surface,
#: ISO 2631-1:1997 7.2.3 (1.4 on the horizontal axes).  Not for comfort.
HEALTH_FACTORS: MappingProxyType[str, MappingProxyType[str, AxisFactor]] = _factor_table([
    ("seat_surface", "x", "Wd", 1.4, "7.2.3"),
    ("seat_surface", "y", "Wd", 1.4, "7.2.3"),
    ("seat_surface", "z", "Wk", 1.0, "7.2.3"),
])

_CRITERIA = MappingProxyType({"comfort": COMFORT_FACTORS, "health": HEALTH_FACTORS})


@dataclass(frozen=True)
class VibrationTotalValue:
    """Point vibration total value ``a_v = (sum_j k_j^2 a_wj^2)^(1/2)`` (ISO 2631-1 6.5, eq. (10)).

    Attributes
    ----------
    point : str
        Measuring point.
    criterion : str
        ``"comfort"`` or ``"health"`` (which factor table was used).
    a_v : float, m/s^2
        Total value.
    factors : tuple of AxisFactor
        The axes combined, in table order.
    a_w : tuple of float
        Weighted r.m.s. per axis, same order (m/s^2, rad/s^2 for rotation).
    """

    point: str
    criterion: str
    a_v: float
    factors: tuple[AxisFactor, ...]
    a_w: tuple[float, ...]


def vibration_total_value(a_w: Mapping[str, float], *, point: str = "seat_surface",
                          criterion: str = "comfort") -> VibrationTotalValue:
    """Combine the axes of one point: ``a_v = (sum_j k_j^2 a_wj^2)^(1/2)`` (ISO 2631-1 eq. (10)).

    Parameters
    ----------
    a_w : mapping of axis name to float
        Weighted r.m.s. of each measured axis (m/s^2; rad/s^2 for ``rx``,
        ``ry``, ``rz``), each weighted as :data:`COMFORT_FACTORS` says.
        Axes left out are not measured and contribute nothing.
    point : str
        Key of the factor table (``"seat_surface"``, ``"seat_back"``,
        ``"feet"``, ``"floor"``; health: ``"seat_surface"`` only).
    criterion : {"comfort", "health"}
        :data:`COMFORT_FACTORS` (clause 8) or :data:`HEALTH_FACTORS` (clause 7).

    Returns
    -------
    VibrationTotalValue
    """
    table = _CRITERIA.get(criterion)
    if table is None:
        raise InputError(f"vibration_total_value: criterion must be 'comfort' or 'health', "
                         f"got {criterion!r}")
    axes = table.get(point)
    if axes is None:
        raise InputError(f"vibration_total_value: point must be one of {', '.join(table)} for "
                         f"{criterion}, got {point!r}")
    if not isinstance(a_w, Mapping) or not a_w:
        raise InputError("vibration_total_value: a_w must be a non-empty mapping of axis to "
                         f"weighted r.m.s., got {a_w!r}")
    for axis, value in a_w.items():
        if axis not in axes:
            raise InputError(f"vibration_total_value: axis must be one of {', '.join(axes)} at "
                             f"{point} for {criterion}, got {axis!r}")
        if isinstance(value, bool) or not isinstance(value, int | float | np.integer | np.floating):
            raise InputError(f"vibration_total_value: a_w[{axis!r}] must be a number, "
                             f"got {value!r}")
        if not math.isfinite(value) or value < 0.0:
            raise InputError(f"vibration_total_value: a_w[{axis!r}] must be finite and >= 0, "
                             f"got {value!r}")
    used = tuple(f for name, f in axes.items() if name in a_w)
    values = tuple(float(a_w[f.axis]) for f in used)
    a_v = math.sqrt(math.fsum((f.k * v) ** 2 for f, v in zip(used, values, strict=True)))
    return VibrationTotalValue(point=point, criterion=criterion, a_v=a_v, factors=used,
                               a_w=values)


# --------------------------------------------------------------------------- comfort bands

@dataclass(frozen=True)
class ComfortBand:
    """One reaction of ISO 2631-1:1997 Annex C (public transport).

    Attributes
    ----------
    label : str
        The reaction.
    lower, upper : float, m/s^2
        Band edges (``0`` and ``inf`` for the open ends).
    lower_inclusive, upper_inclusive : bool
        Whether an edge value belongs to the band: the standard's "less than
        0.315" and "greater than 2" exclude their edge, its "0.315 to 0.63"
        includes both.
    """

    label: str
    lower: float
    upper: float
    lower_inclusive: bool = True
    upper_inclusive: bool = True

    def contains(self, value: float) -> bool:
        above = value >= self.lower if self.lower_inclusive else value > self.lower
        below = value <= self.upper if self.upper_inclusive else value < self.upper
        return above and below


#: Likely reactions to the total value in public transport, ISO 2631-1:1997
#: Annex C (C.2.3): overlapping bands, m/s^2.
COMFORT_BANDS: tuple[ComfortBand, ...] = (
    ComfortBand("not uncomfortable", 0.0, 0.315, upper_inclusive=False),
    ComfortBand("a little uncomfortable", 0.315, 0.63),
    ComfortBand("fairly uncomfortable", 0.5, 1.0),
    ComfortBand("uncomfortable", 0.8, 1.6),
    ComfortBand("very uncomfortable", 1.25, 2.5),
    ComfortBand("extremely uncomfortable", 2.0, math.inf, lower_inclusive=False),
)


def comfort_reactions(a_v: float) -> tuple[str, ...]:
    """Every Annex C reaction band a total value falls in (ISO 2631-1:1997 Annex C).

    Parameters
    ----------
    a_v : float, m/s^2
        Vibration total value (or a single weighted r.m.s.).

    Returns
    -------
    tuple of str
        One or two labels of :data:`COMFORT_BANDS`, mildest first, e.g.
        ``("a little uncomfortable", "fairly uncomfortable")`` for 0.6 m/s^2.
    """
    if isinstance(a_v, bool) or not isinstance(a_v, int | float | np.integer | np.floating):
        raise InputError(f"comfort_reactions: a_v must be a number, got {a_v!r}")
    if not math.isfinite(a_v) or a_v < 0.0:
        raise InputError(f"comfort_reactions: a_v must be finite and >= 0, got {a_v!r}")
    return tuple(band.label for band in COMFORT_BANDS if band.contains(float(a_v)))
