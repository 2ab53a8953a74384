"""The comfort report: ISO 2631-1 figures at the seats and body points of a vehicle on a road.

Two ways to the same figures, which must agree:

Frequency domain (``method="frequency"``, random ISO 8608 roads)
    Exact for a stationary Gaussian response.  For each point's acceleration
    channel y (:mod:`ridecomfort.dynamics.channels`) the one-sided PSD to the road at
    speed v is ``S_y(f) = sum_j |sum_t H_yt(f) F_tj(f)|^2``, with ``H_yt`` the
    frequency response from track t to y with the wheelbase filter
    (:func:`ridecomfort.dynamics.frequency.road_frequency_response`) and ``F`` a
    square root of the temporal cross-spectral matrix of the two tracks,
    ``S_r = F F^T = G(f) [[1, rho], [rho, 1]]``, ``G(f) = Gd(f/v)/v``,
    rho the left/right coherence of the road (ISO 8608:2016, Annex C:
    n = f/v).  Then (ISO 2631-1:1997, 6.1 with the weighting of Annex A)

        a_w^2 = integral_{0.5 Hz}^{80 Hz} |W(f)|^2 S_y(f) df

    with W the weighting of the axis (:data:`AXIS_WEIGHTINGS`: Wk for
    vertical acceleration at a seat or a body point, We for the roll and
    pitch accelerations at a seat).  The road of :func:`ridecomfort.road.iso8608`
    has its PSD on ``[n_min, n_max]`` only (ISO 8608's own band, 0.011 to
    2.83 cycles/m by default), so the integral runs over
    ``[0.5, 80] Hz`` intersected with ``[n_min v, n_max v]``; that the
    simulated road carries exactly this spectrum is what makes the two
    methods comparable.  The part of ``|W|^2 S_y`` of the road band that
    lies outside 0.5-80 Hz is reported as ``out_of_band`` (a fraction of
    the in-band mean square).

    Integration grid: composite Simpson's rule in ``u = ln f`` (the
    integrand ``|W|^2 S_y f``) on every segment between the band edges and
    the road's band edges (where ``S_y`` jumps), with
    ``points_per_decade`` starting at 200 and doubled until the largest
    relative change of any ``a_w^2`` is below ``rtol`` (1e-6); the grid
    used and the last change are kept in :class:`FrequencyGrid`.  Simpson's
    error falls 16-fold per doubling, so the last change bounds the error of
    the finer grid by about 1/15 of it.

    VDV over a duration T: for a Gaussian stationary signal
    ``E[a_w^4] = 3 sigma^4`` and ``VDV^4 = int a_w^4 dt -> 3 a_w^4 T``, so

        VDV = 3^(1/4) a_w T^(1/4)                  (:func:`gaussian_vdv`)

    Crest factor and MTVV need a time history: not given (``nan``).

Time domain (``method="time"``, any road)
    :func:`ridecomfort.dynamics.simulate.simulate` on the road at the same speed (the
    vehicle starts at rest, in static equilibrium), the channel weighted by
    :func:`ridecomfort.comfort.apply_weighting` (exact FFT, at rest before
    the record: ``periodic=False``), the first ``settle`` seconds dropped
    and a_w, MTVV (1 s), VDV, peak and crest factor taken on the next T
    seconds (:mod:`ridecomfort.comfort.metrics`, ISO 2631-1 6.1-6.3).  On a
    stationary road (an ISO 8608 road, a sine) ``settle`` defaults to
    :func:`settling_time`: the time for the slowest pole of the vehicle and
    of the weighting to decay by 1e-3 (plus, for a sine that starts at
    ``s0``, the time until it reaches the last axle), which leaves the start
    transient below 1e-6 of the mean square; on a transient road (bump,
    pothole, ramp, measured profile) the record starts at t = 0
    (``settle = 0``): the event is the signal.

Statistical error of the time domain
    A mean-square estimate over T of a Gaussian process with one-sided PSD
    S has relative variance ``1/(B_e T)``, with the effective (statistical)
    bandwidth ``B_e = (int S df)^2 / int S^2 df`` (Bendat and Piersol,
    Random Data, 4th ed., 2010, sec. 8.2.2 and eq. 8.112).  So

        std(a_w)/a_w ~ 1 / (2 sqrt(B_e T))

    and, with ``E[x^4 y^4] = sigma^8 (9 + 72 r^2 + 24 r^4)`` for two samples
    of correlation r, ``var(mean a_w^4)/(3 sigma^4)^2 = (1/(9T)) int (72 r^2
    + 24 r^4) dtau <= 48/(9 B_e T)`` since ``int r^2 dtau = 1/(2 B_e)`` and
    ``r^4 <= r^2``:

        std(VDV)/VDV <= (1/4) sqrt(48/9) / sqrt(B_e T) = 0.577 / sqrt(B_e T).

    Both are reported (``a_w_rel_std``, ``vdv_rel_std``) for random roads,
    with ``B_e`` of the weighted PSD.  The harmonic-superposition road of
    :func:`ridecomfort.road.iso8608` has deterministic line amplitudes, so
    for records shorter than its period these Gaussian values are its error
    too (the amplitude fluctuation a Gaussian process adds is of relative
    size ``B_e / (lines per Hz)``, negligible) and for a record of whole
    periods its error vanishes; they are upper bounds in between.

Comfort (ISO 2631-1:1997, 8.2 and Annex C): each axis has its comfort
multiplying factor k (:data:`ridecomfort.comfort.COMFORT_FACTORS`: seat
surface z 1, rx 0.63 m/rad, ry 0.40 m/rad; floor z 1), the point's total
value is ``a_v = (sum k^2 a_w^2)^(1/2)`` and its reactions are every Annex C
band a_v falls in (:func:`ridecomfort.comfort.comfort_reactions`).
"""

from __future__ import annotations

import math
import re
import warnings
from collections.abc import Iterable, Sequence
from dataclasses import dataclass

import numpy as np

from ..dynamics.fit import vehicle_of
from ..exceptions import ComputationError, InputError, RideComfortError
from ..model.validate import finite, positive
from .metrics import (
    COMFORT_FACTORS,
    VibrationEvaluation,
    comfort_reactions,
    crest_factor,
    mtvv,
    vdv,
    vibration_total_value,
    weighted_rms,
)
from .weighting import WEIGHTINGS, apply_weighting, weighting

__all__ = [
    "AXIS_WEIGHTINGS",
    "ISO2631_BAND_HZ",
    "AxisComfort",
    "ComfortPoint",
    "ComfortReport",
    "FrequencyGrid",
    "PointComfort",
    "SpeedSweep",
    "TimeRecord",
    "comfort_points",
    "comfort_report",
    "effective_bandwidth",
    "frequency_comfort",
    "gaussian_vdv",
    "parse_point",
    "settling_time",
    "speed_sweep",
    "time_comfort",
]

#: Frequency range of ISO 2631-1:1997 for health, comfort and perception (clause 1), Hz.
ISO2631_BAND_HZ = (0.5, 80.0)

#: The weighting of each axis of a point (ISO 2631-1:1997, Table 1 and 8.2.2):
#: vertical acceleration Wk, rotational (roll rx, pitch ry) acceleration We.
AXIS_WEIGHTINGS = {"z": "Wk", "rx": "We", "ry": "We"}

#: Relative amplitude the start transient decays to before a stationary record begins.
SETTLE_DECAY = 1e-3

_METHODS = ("frequency", "time")
_VDV_GAUSSIAN = 3.0 ** 0.25


# --------------------------------------------------------------------------- points

@dataclass(frozen=True)
class ComfortPoint:
    """A place where the comfort figures are taken and the channels measured there.

    Attributes
    ----------
    name : str
        ``"a1"`` (an added mass), ``"body"`` (the body CG) or
        ``"body:x=1.2,y=0.4"`` (a body point, m from the CG).
    description : str
        ``"driver seat"``, ``"body CG"``, ``"body point x=1.2 m, y=0.4 m"``.
    position : str
        Key of :data:`~ridecomfort.comfort.COMFORT_FACTORS`: ``"seat_surface"``
        for a one-point added mass (a seat), ``"floor"`` otherwise.
    axes : tuple of str
        ``("z",)``, with ``"rx"``, ``"ry"`` when rotations are evaluated.
    channels : tuple of str
        The acceleration channel of each axis (``a1.z:acc``,
        ``body@x=1.2,y=0.4:acc``, ``body.roll:acc``, ``body.pitch:acc``).
    """

    name: str
    description: str
    position: str
    axes: tuple[str, ...]
    channels: tuple[str, ...]


def _num(text: float) -> str:
    return f"{text:g}"


_BODY = re.compile(r"^body(?:[:@](?P<args>.*))?$")


def _body_point(text: str, vehicle, where: str) -> tuple[float, float]:
    m = _BODY.match(text)
    args = m.group("args") if m else None
    if args is None or not args.strip():
        return 0.0, 0.0
    vals: dict[str, float] = {}
    for item in args.split(","):
        key, eq, val = item.partition("=")
        key = key.strip().lower()
        if not eq or key not in ("x", "y") or key in vals:
            raise InputError(f"{where}: expected body:x=X[,y=Y] (m from the body CG), got "
                             f"{text!r}")
        vals[key] = finite(f"{where}: {key}", val.strip())
    if "x" not in vals:
        raise InputError(f"{where}: x is required in {text!r}, e.g. body:x=1.2,y=0.4")
    if not vehicle.spatial and vals.get("y", 0.0) != 0.0:
        raise InputError(f"{where}: the plane model has no roll, so a body point needs y = 0, "
                         f"got {text!r}")
    return vals["x"], vals.get("y", 0.0)


def _rotations(prefix: str, vehicle) -> tuple[tuple[str, ...], tuple[str, ...]]:
    if vehicle.spatial:
        return ("rx", "ry"), (f"{prefix}.roll:acc", f"{prefix}.pitch:acc")
    return ("ry",), (f"{prefix}.pitch:acc",)


def parse_point(text: str, vehicle, *, rotational: bool = False) -> ComfortPoint:
    """A comfort point from its command-line form.

    Parameters
    ----------
    text : str
        ``a1`` ... ``aN`` (added mass i, its CG's vertical acceleration
        ``a{i}.z:acc``), an added mass's name (``"driver seat"``), ``body``
        (the body CG) or ``body:x=X,y=Y`` (a body point, m from the CG,
        C-2; plane model ``body:x=X``).
    vehicle : Vehicle
    rotational : bool
        Also evaluate the roll and pitch accelerations at a seat (We, ISO
        2631-1 8.2.2; of the body for a one-point seat, which does not
        rotate on its spring).  Ignored at other points, for which the
        standard gives no rotational comfort factors.

    Raises
    ------
    InputError
        An unknown point, listing what is accepted.
    """
    where = "--at"
    raw = str(text).strip()
    low = raw.lower()
    masses = vehicle.added_masses
    index = None
    m = re.fullmatch(r"a(\d+)", low)
    if m:
        index = int(m.group(1))
        if not 1 <= index <= len(masses):
            known = f"a1..a{len(masses)}" if masses else "none (the vehicle has no added masses)"
            raise InputError(f"{where}: unknown added mass {raw!r}; expected {known}, body or "
                             f"body:x=X,y=Y")
    else:
        named = [i for i, am in enumerate(masses, start=1) if am.name.strip().lower() == low]
        if named:
            index = named[0]
    if index is not None:
        am = masses[index - 1]
        seat = am.kind == "one_point"
        axes, channels = ("z",), (f"a{index}.z:acc",)
        if rotational and seat:
            rot_axes, rot_ch = _rotations("body", vehicle)
            axes, channels = axes + rot_axes, channels + rot_ch
        return ComfortPoint(f"a{index}", am.name, "seat_surface" if seat else "floor", axes,
                            channels)
    if _BODY.match(low):
        x, y = _body_point(low, vehicle, where)
        if x == 0.0 and y == 0.0:
            return ComfortPoint("body", "body CG", "floor", ("z",), ("body.z:acc",))
        if vehicle.spatial:
            name = f"body:x={_num(x)},y={_num(y)}"
            desc = f"body point x={_num(x)} m, y={_num(y)} m"
            channel = f"body@x={x!r},y={y!r}:acc"
        else:
            name = f"body:x={_num(x)}"
            desc = f"body point x={_num(x)} m"
            channel = f"body@x={x!r}:acc"
        return ComfortPoint(name, desc, "floor", ("z",), (channel,))
    names = ", ".join(repr(am.name) for am in masses)
    known = f"a1..a{len(masses)} ({names})" if masses else "no added masses"
    raise InputError(f"{where}: unknown point {raw!r}; expected an added mass ({known}), body "
                     f"or body:x=X,y=Y")


def comfort_points(vehicle, at: Iterable[str] | None = None, *,
                   rotational: bool = False) -> tuple[ComfortPoint, ...]:
    """The points of a report: those named in `at`, else every seat, else the body CG.

    Parameters
    ----------
    vehicle : Vehicle
    at : iterable of str, optional
        :func:`parse_point` forms; repeated points are listed once.  Default:
        the seats - the added masses of kind ``one_point`` whose name says
        ``seat`` - or, if no name does, every ``one_point`` mass (CONTRACT.md
        section 3), or the body CG if there is none.
    rotational : bool
        As :func:`parse_point`.
    """
    at = list(at) if at is not None else []
    if not at:
        one_point = [(f"a{i}", am.name) for i, am in enumerate(vehicle.added_masses, start=1)
                     if am.kind == "one_point"]
        seats = [key for key, name in one_point if "seat" in name.lower()]
        at = seats or [key for key, _ in one_point] or ["body"]
    points: dict[str, ComfortPoint] = {}
    for text in at:
        p = parse_point(text, vehicle, rotational=rotational)
        points.setdefault(p.name, p)
    return tuple(points.values())


# --------------------------------------------------------------------------- results

@dataclass(frozen=True)
class AxisComfort:
    """The ISO 2631-1 figures of one axis at one point.

    Attributes
    ----------
    axis : str
        ``"z"`` (vertical), ``"rx"`` (roll), ``"ry"`` (pitch).
    channel : str
        The unweighted acceleration channel.
    unit : str
        ``"m/s²"`` (``"rad/s²"`` for rotation); a_w, MTVV, peak in it, VDV
        in that unit times s^(1/4).
    weighting : str
        ``"Wk"`` or ``"We"`` (:data:`AXIS_WEIGHTINGS`).
    factor : float
        Comfort multiplying factor k (1; m/rad for rotation).
    a_w : float
        Weighted r.m.s.
    vdv : float
        Vibration dose value over the report's duration.
    mtvv, peak, crest_factor : float
        Time domain only (``nan`` in the frequency domain, and MTVV for a
        record shorter than 1 s; crest factor ``nan`` when a_w = 0).
    bandwidth_hz : float
        Effective bandwidth ``B_e`` of the weighted PSD on a random road
        (``nan`` otherwise).
    a_w_rel_std, vdv_rel_std : float
        Relative standard deviation of a time-domain a_w and VDV over the
        report's duration on a random road: ``1/(2 sqrt(B_e T))`` and the
        bound ``0.577/sqrt(B_e T)`` (module docstring); ``nan`` otherwise.
    additional_methods : tuple of str
        The criteria of ISO 2631-1 6.2 / 6.3.3 the signal exceeds (time domain).
    """

    axis: str
    channel: str
    unit: str
    weighting: str
    factor: float
    a_w: float
    vdv: float
    mtvv: float
    peak: float
    crest_factor: float
    bandwidth_hz: float
    a_w_rel_std: float
    vdv_rel_std: float
    additional_methods: tuple[str, ...] = ()


@dataclass(frozen=True)
class PointComfort:
    """The figures of one point: its axes, total value and comfort reactions.

    Attributes
    ----------
    point : ComfortPoint
    axes : tuple of AxisComfort
        In the order of ``point.axes``.
    a_v : float, m/s²
        ``(sum k^2 a_w^2)^(1/2)`` over the axes (ISO 2631-1 6.5, eq. (10));
        a_w of the vertical axis when it is the only one (k = 1).
    reactions : tuple of str
        Every Annex C band a_v falls in.
    """

    point: ComfortPoint
    axes: tuple[AxisComfort, ...]
    a_v: float
    reactions: tuple[str, ...]

    def axis(self, name: str = "z") -> AxisComfort:
        """The figures of one axis (``"z"``, ``"rx"``, ``"ry"``)."""
        for a in self.axes:
            if a.axis == name:
                return a
        raise InputError(f"axis: expected one of {', '.join(a.axis for a in self.axes)}, "
                         f"got {name!r}")


@dataclass(frozen=True)
class FrequencyGrid:
    """The integration grid of a frequency-domain report.

    Attributes
    ----------
    band_hz : tuple of float
        ``(f_lo, f_hi)``: ISO 2631-1's 0.5-80 Hz met with the road's band.
    breakpoints_hz : tuple of float
        Segment ends (band and road-band edges), ascending.
    points_per_decade : int
        Of the final grid (Simpson's rule in ln f on every segment).
    points : int
        Frequencies of the final in-band grid.
    rel_change : float
        Largest relative change of an ``a_w^2`` from the grid with half the
        points (the convergence check; the finer grid's error is about
        1/15 of it).
    out_of_band : tuple of float
        Per channel, ``int |W|^2 S_y df`` over the road's band outside
        ``band_hz`` relative to the in-band value.
    """

    band_hz: tuple[float, float]
    breakpoints_hz: tuple[float, ...]
    points_per_decade: int
    points: int
    rel_change: float
    out_of_band: tuple[float, ...]


@dataclass(frozen=True)
class TimeRecord:
    """How a time-domain report was simulated.

    Attributes
    ----------
    dt : float, s
        Sample interval (``fs = 1/dt``).
    settle : float, s
        Simulated time dropped before the record.
    samples : int
        Samples of the evaluated record (``duration / dt``).
    integrator : str
        :func:`ridecomfort.dynamics.simulate.simulate` method.
    """

    dt: float
    settle: float
    samples: int
    integrator: str

    @property
    def fs(self) -> float:
        """Sampling rate, Hz."""
        return 1.0 / self.dt


@dataclass(frozen=True, eq=False)
class ComfortReport:
    """The comfort figures of a vehicle on a road at one speed.

    Attributes
    ----------
    method : {"frequency", "time"}
    vehicle : str
    road : str
        Description of the road.
    speed : float, m/s
    duration : float, s
        T of the VDV (and the record length in the time domain).
    points : tuple of PointComfort
    grid : FrequencyGrid or None
        Frequency domain.
    record : TimeRecord or None
        Time domain.
    channels : tuple of str
        The channels of the series below, in order.
    freqs_hz : ndarray, shape (n_freq,)
        Frequency domain: the in-band grid (empty in the time domain).
    weighted_psd : ndarray, shape (n_freq, n_channels), (m/s²)²/Hz
        ``|W|^2 S_y`` on that grid.
    t : ndarray, shape (n_t,), s
        Time domain: sample times of the record (from ``settle``; empty in
        the frequency domain).
    weighted : ndarray, shape (n_channels, n_t), m/s²
        The weighted accelerations of the record.
    """

    method: str
    vehicle: str
    road: str
    speed: float
    duration: float
    points: tuple[PointComfort, ...]
    grid: FrequencyGrid | None
    record: TimeRecord | None
    channels: tuple[str, ...]
    freqs_hz: np.ndarray
    weighted_psd: np.ndarray
    t: np.ndarray
    weighted: np.ndarray

    def point(self, name: str) -> PointComfort:
        """The figures of one point by its name (``"a1"``, ``"body"``, ...)."""
        for p in self.points:
            if p.point.name == name:
                return p
        raise InputError(f"point: expected one of "
                         f"{', '.join(p.point.name for p in self.points)}, got {name!r}")


@dataclass(frozen=True, eq=False)
class SpeedSweep:
    """Comfort reports of one vehicle and road at several speeds.

    Attributes
    ----------
    speeds : ndarray, shape (n_speeds,), m/s
    reports : tuple of ComfortReport
        One per speed.
    """

    speeds: np.ndarray
    reports: tuple[ComfortReport, ...]

    def values(self, point: str, field: str = "a_w", axis: str = "z") -> np.ndarray:
        """One figure of one point and axis against speed, shape (n_speeds,)."""
        return np.array([getattr(r.point(point).axis(axis), field) for r in self.reports])


# --------------------------------------------------------------------------- helpers

def gaussian_vdv(a_w: float, duration: float) -> float:
    """VDV of a stationary Gaussian signal: ``3^(1/4) a_w T^(1/4)``.

    ``VDV^4 = int_0^T a_w(t)^4 dt`` (ISO 2631-1 6.3.2) tends to
    ``E[a_w^4] T = 3 a_w^4 T`` since the fourth moment of a zero-mean
    Gaussian variable is 3 sigma^4.

    Parameters
    ----------
    a_w : float, m/s²
    duration : float, s

    Returns
    -------
    float, m/s^1.75
    """
    return float(_VDV_GAUSSIAN * a_w * duration ** 0.25)


def effective_bandwidth(freqs_hz, psd) -> np.ndarray:
    """Statistical bandwidth ``B_e = (int S df)^2 / int S^2 df`` of one-sided PSDs, Hz.

    Bendat and Piersol, Random Data (2010), eq. 8.112: a mean-square
    estimate over T of a Gaussian signal with PSD S has relative variance
    ``1/(B_e T)``.  Trapezoidal rule on the given grid.

    Parameters
    ----------
    freqs_hz : array_like, shape (n_freq,), Hz
    psd : array_like, shape (n_freq,) or (n_freq, n_channels)

    Returns
    -------
    ndarray, shape () or (n_channels,), Hz (``nan`` where the PSD is zero)
    """
    from scipy.integrate import trapezoid

    f = np.asarray(freqs_hz, dtype=float)
    S = np.asarray(psd, dtype=float)
    num = trapezoid(S, f, axis=0) ** 2
    den = trapezoid(S * S, f, axis=0)
    with np.errstate(divide="ignore", invalid="ignore"):
        return np.where(den > 0, num / np.where(den > 0, den, 1.0), np.nan)


def _section_rate(f: float, q: float) -> float:
    """Slowest decay rate (1/s) of a 2nd-order section ``s^2 + s w/q + w^2``."""
    w = 2.0 * math.pi * f
    if q > 0.5:
        return w / (2.0 * q)
    return w * (1.0 / (2.0 * q) - math.sqrt(1.0 / (4.0 * q * q) - 1.0))


def _weighting_rate(name: str) -> float:
    p = WEIGHTINGS[name]
    rates = [_section_rate(p.f1, 1 / math.sqrt(2)), _section_rate(p.f2, 1 / math.sqrt(2))]
    if math.isfinite(p.f4):
        rates.append(_section_rate(p.f4, p.q4))
    if math.isfinite(p.f6):
        rates.append(_section_rate(p.f6, p.q6))
    return min(rates)


def _system_rate(system) -> float:
    """Slowest decay rate (1/s) of the vehicle: the smallest ``-Re`` of the poles of eq. (3)."""
    from ..dynamics.statespace import state_form

    rate = float(np.min(-state_form(system).poles.real))
    if not rate > 0:
        raise InputError("settling time: the system has an undamped or unstable mode, so a "
                         "random-road response never settles")
    return rate


def settling_time(system, *, weightings: Sequence[str] = ("Wk",),
                  decay: float = SETTLE_DECAY) -> float:
    """Time for the slowest pole of the vehicle and of the weightings to decay by `decay`, s.

    ``ln(1/decay) / r`` with r the smallest ``-Re(pole)`` of the system's
    state matrix and of the weighting filters' denominators (Wk: the 0.4 Hz
    Butterworth high-pass, r = 2 pi 0.4 / sqrt(2) = 1.78 1/s).

    Parameters
    ----------
    system : LinearSystem
        Numeric.
    weightings : sequence of str
    decay : float
        In (0, 1); default :data:`SETTLE_DECAY`.
    """
    rate = min([_system_rate(system)] + [_weighting_rate(w) for w in weightings])
    return float(math.log(1.0 / decay) / rate)


def _band(band) -> tuple[float, float]:
    try:
        lo, hi = (float(b) for b in band)
    except (TypeError, ValueError):
        raise InputError(f"band: expected (f_lo, f_hi) in Hz, got {band!r}") from None
    if not (math.isfinite(lo) and math.isfinite(hi) and 0 < lo < hi):
        raise InputError(f"band: must satisfy 0 < f_lo < f_hi (Hz), got {band!r}")
    return lo, hi


def _weighting_names(points) -> dict[str, str]:
    out: dict[str, str] = {}
    for p in points:
        for axis, ch in zip(p.axes, p.channels, strict=True):
            out.setdefault(ch, AXIS_WEIGHTINGS[axis])
    return out


def _points(vehicle, points) -> tuple[ComfortPoint, ...]:
    if points is None:
        return comfort_points(vehicle)
    out = []
    for p in points:
        out.append(p if isinstance(p, ComfortPoint) else parse_point(p, vehicle))
    if not out:
        raise InputError("points: at least one point is needed")
    return tuple(out)


def _flat(profile) -> bool:
    from ..road import Flat

    return isinstance(profile, Flat)


def _spectrum_track(road) -> str | None:
    """Which tracks of a random road carry its spectrum: "both", "left", "right" or None."""
    left, right = not _flat(road.left), not _flat(road.right)
    return {(True, True): "both", (True, False): "left", (False, True): "right"}.get(
        (left, right))


def _weighted_psd(system, vehicle, road, f, speed, channels, names) -> np.ndarray:
    """``|W|^2 S_y`` at f for every channel, shape (n_freq, n_channels).

    ``S_y`` from :func:`ridecomfort.dynamics.frequency.road_psd_response`
    (the road's spectrum on the tracks that carry it, its spectral factor).
    """
    from ..dynamics.frequency import road_psd_response

    track = _spectrum_track(road)
    if track is None:
        return np.zeros((f.size, len(channels)))
    S = road_psd_response(system, f, speed=speed, spectrum=road.spectrum, vehicle=vehicle,
                          outputs=list(channels), track=track).psd
    W2 = np.empty_like(S)
    for k, ch in enumerate(channels):
        W2[:, k] = np.abs(weighting(names[ch], f)) ** 2
    return W2 * S


def _segment_grid(a: float, b: float, ppd: int) -> tuple[np.ndarray, np.ndarray]:
    """Frequencies and Simpson weights (for ``int g df``) of ``[a, b]`` uniform in ln f."""
    n = max(2, 2 * math.ceil(0.5 * ppd * math.log10(b / a)))
    u = np.linspace(math.log(a), math.log(b), n + 1)
    h = (u[-1] - u[0]) / n
    w = np.ones(n + 1)
    w[1:-1:2] = 4.0
    w[2:-1:2] = 2.0
    f = np.exp(u)
    f[0], f[-1] = a, b
    return f, w * h / 3.0 * f


def _grid(segments, ppd: int) -> tuple[np.ndarray, np.ndarray]:
    fs, ws = [], []
    for a, b in segments:
        f, w = _segment_grid(a, b, ppd)
        fs.append(f)
        ws.append(w)
    if not fs:
        return np.zeros(0), np.zeros(0)
    return np.concatenate(fs), np.concatenate(ws)


def _road_band(road, speed: float) -> tuple[float, float]:
    spec = road.spectrum
    lo = getattr(spec, "n_min", None)
    hi = getattr(spec, "n_max", None)
    return (lo * speed if lo else 0.0), (hi * speed if hi else math.inf)


# --------------------------------------------------------------------------- frequency domain

def _axis_figures(point: ComfortPoint, values: dict, units: dict) -> PointComfort:
    axes = []
    for axis, ch in zip(point.axes, point.channels, strict=True):
        fac = COMFORT_FACTORS[point.position][axis]
        axes.append(AxisComfort(axis=axis, channel=ch, unit=units[ch], weighting=fac.weighting,
                                factor=fac.k, **values[ch]))
    a_v = vibration_total_value({a.axis: a.a_w for a in axes}, point=point.position).a_v
    return PointComfort(point=point, axes=tuple(axes), a_v=a_v, reactions=comfort_reactions(a_v))


def _units(system, vehicle, channels) -> dict[str, str]:
    from ..dynamics.channels import channel_matrices

    cm = channel_matrices(system, vehicle, list(channels))
    return dict(zip(cm.names, cm.units, strict=True))


def _vehicle(system, vehicle):
    """The vehicle given, else the one `system` was built from; checked to fit `system`."""
    if system is None:
        if vehicle is None:
            raise InputError("comfort: give vehicle=..., the vehicle to assemble when system "
                             "is None")
        return vehicle
    return vehicle_of(system, vehicle, where="comfort")


def _system(system, vehicle):
    if system is None:
        from ..derive.assembly import assemble

        system = assemble(vehicle)
    if getattr(system, "symbolic", False):
        system = system.numeric()
    return system


def frequency_comfort(system, road, *, vehicle=None, speed: float, duration: float = 60.0,
                      points: Sequence[ComfortPoint | str] | None = None,
                      band: tuple[float, float] = ISO2631_BAND_HZ, rtol: float = 1e-6,
                      max_points_per_decade: int = 51200) -> ComfortReport:
    """The comfort figures on a random road, exactly in the frequency domain.

    ``a_w^2 = int_band |W(f)|^2 S_y(f) df`` per channel and
    ``VDV = 3^(1/4) a_w T^(1/4)`` (module docstring).

    Parameters
    ----------
    system : LinearSystem or None
        The vehicle's equations (None: :func:`ridecomfort.derive.assembly.assemble`).
    road : Road
        A random road with a ``spectrum`` (:func:`ridecomfort.road.iso8608`):
        its PSD, band and left/right coherence are used; a road on one track
        only leaves the other flat.
    vehicle : Vehicle, optional
        Default: ``system.vehicle``, the description the system was built from.
    speed : float, m/s
    duration : float, s
        T of the VDV (default 60 s).
    points : sequence of ComfortPoint or str, optional
        Default :func:`comfort_points` (the seats, else the body CG).
    band : (float, float), Hz
        Integration band, default ISO 2631-1's 0.5-80 Hz.
    rtol : float
        Convergence of the grid refinement (largest relative change of an
        ``a_w^2`` between successive doublings).
    max_points_per_decade : int
        Refinement limit; reaching it without convergence is an error.

    Returns
    -------
    ComfortReport
        ``method="frequency"``; crest factor, peak and MTVV ``nan``.
    """
    vehicle = _vehicle(system, vehicle)
    if getattr(road, "spectrum", None) is None:
        raise InputError("frequency method: needs a random road with a spectrum (iso8608); "
                         "a deterministic road has no PSD, use the time method")
    v = positive("speed", speed)
    T = positive("duration", duration)
    lo, hi = _band(band)
    system = _system(system, vehicle)
    pts = _points(vehicle, points)
    names = _weighting_names(pts)
    channels = tuple(names)
    r_lo, r_hi = _road_band(road, v)
    f_lo, f_hi = max(lo, r_lo), min(hi, r_hi)
    inside = [(f_lo, f_hi)] if f_lo < f_hi else []
    outside = [(a, b) for a, b in ((r_lo, min(lo, r_hi)), (max(hi, r_lo), r_hi))
               if a < b and math.isfinite(b) and a > 0]
    ppd, prev, change = 200, None, math.inf
    while True:
        f, w = _grid(inside, ppd)
        psd = _weighted_psd(system, vehicle, road, f, v, channels, names) if f.size else \
            np.zeros((0, len(channels)))
        ms = w @ psd if f.size else np.zeros(len(channels))
        if prev is not None:
            scale = max(float(np.max(ms)), 1e-300)
            change = float(np.max(np.abs(ms - prev) / np.maximum(ms, 1e-12 * scale)))
            if change < rtol:
                break
        if 2 * ppd > max_points_per_decade:
            raise ComputationError(f"frequency method: the a_w integral did not converge to "
                             f"rtol={rtol:g} with {ppd} points per decade (last change "
                             f"{change:.3g})")
        prev, ppd = ms, 2 * ppd
    oob = np.zeros(len(channels))
    if outside:
        fo, wo = _grid(outside, ppd)
        oob = wo @ _weighted_psd(system, vehicle, road, fo, v, channels, names)
    with np.errstate(divide="ignore", invalid="ignore"):
        out_frac = np.where(ms > 0, oob / np.where(ms > 0, ms, 1.0), 0.0)
    a_w = np.sqrt(np.clip(ms, 0.0, None))
    Be = effective_bandwidth(f, psd) if f.size else np.full(len(channels), np.nan)
    units = _units(system, vehicle, channels)
    values = {}
    for k, ch in enumerate(channels):
        values[ch] = dict(a_w=float(a_w[k]), vdv=gaussian_vdv(float(a_w[k]), T),
                          mtvv=math.nan, peak=math.nan, crest_factor=math.nan,
                          **_errors(float(Be[k]), T))
    edges = sorted({x for seg in inside + outside for x in seg})
    grid = FrequencyGrid(band_hz=(f_lo, f_hi), breakpoints_hz=tuple(edges),
                         points_per_decade=ppd, points=int(f.size), rel_change=change,
                         out_of_band=tuple(float(x) for x in out_frac))
    return ComfortReport(
        method="frequency", vehicle=vehicle.name, road=road.description, speed=v, duration=T,
        points=tuple(_axis_figures(p, values, units) for p in pts), grid=grid, record=None,
        channels=channels, freqs_hz=f, weighted_psd=psd, t=np.zeros(0),
        weighted=np.zeros((len(channels), 0)))


def _errors(Be: float, T: float) -> dict[str, float]:
    if not (math.isfinite(Be) and Be > 0):
        return dict(bandwidth_hz=math.nan, a_w_rel_std=math.nan, vdv_rel_std=math.nan)
    root = math.sqrt(Be * T)
    return dict(bandwidth_hz=Be, a_w_rel_std=0.5 / root,
                vdv_rel_std=0.25 * math.sqrt(48.0 / 9.0) / root)


# --------------------------------------------------------------------------- time domain

def _stationary_start(road, vehicle, speed: float) -> float | None:
    """When every wheel is on the stationary part of the road, s; None for a transient road."""
    from ..road import Harmonic, Sine, wheel_offsets

    starts = []
    for prof in (road.left, road.right):
        if _flat(prof) or isinstance(prof, Harmonic):
            starts.append(-math.inf)
        elif isinstance(prof, Sine):
            starts.append(prof.start)
        else:
            return None
    if all(_flat(p) for p in (road.left, road.right)):
        return None
    s0 = max(starts)
    if s0 == -math.inf:
        return 0.0
    return max(0.0, (s0 + float(np.max(wheel_offsets(vehicle)))) / speed)


def time_comfort(system, road, *, vehicle=None, speed: float, duration: float = 60.0,
                 points: Sequence[ComfortPoint | str] | None = None, dt: float = 0.0025,
                 settle: float | None = None, method: str = "exact") -> ComfortReport:
    """The comfort figures from a simulated time history (module docstring).

    Parameters
    ----------
    system : LinearSystem or None
        None: :func:`ridecomfort.derive.assembly.assemble`.
    road : Road
        Any road (:func:`ridecomfort.road.parse_road`).
    vehicle : Vehicle, optional
        Default: ``system.vehicle``, the description the system was built from.
    speed : float, m/s
    duration : float, s
        T, the evaluated record (after `settle`).
    points : sequence of ComfortPoint or str, optional
        Default :func:`comfort_points`.
    dt : float, s
        Sample interval of the simulation (default 0.0025 s, 400 Hz: the
        Nyquist frequency 200 Hz is well above the 80 Hz of the band).
    settle : float, s, optional
        Simulated time dropped before the record; default
        :func:`settling_time` (plus the arrival of a sine at the last axle)
        on a stationary road, 0 on a transient one.
    method : {"exact", "rk45", "dop853"}
        :func:`ridecomfort.dynamics.simulate.simulate` method.

    Returns
    -------
    ComfortReport
        ``method="time"``; on a random road also the Gaussian statistical
        error of a_w and VDV for the record length (from the weighted PSD of
        the road's spectrum).
    """
    vehicle = _vehicle(system, vehicle)
    from ..dynamics.simulate import simulate

    v = positive("speed", speed)
    T = positive("duration", duration)
    step = positive("dt", dt)
    if step > T:
        raise InputError(f"dt: must be <= duration = {T!r} s, got {dt!r}")
    system = _system(system, vehicle)
    pts = _points(vehicle, points)
    names = _weighting_names(pts)
    channels = tuple(names)
    if settle is None:
        start = _stationary_start(road, vehicle, v)
        settle = 0.0 if start is None else start + settling_time(
            system, weightings=tuple(set(names.values())))
    else:
        try:
            settle = float(settle)
        except (TypeError, ValueError):
            raise InputError(f"settle: must be a number >= 0 (s), got {settle!r}") from None
        if not (math.isfinite(settle) and settle >= 0):
            raise InputError(f"settle: must be a finite number >= 0 (s), got {settle!r}")
    n0 = int(round(settle / step))
    n = int(round(T / step))
    settle = n0 * step
    res = simulate(system, road, vehicle=vehicle, speed=v, duration=(n0 + n) * step, dt=step,
                   method=method, channels=channels)
    fs = 1.0 / step
    weighted = np.empty((len(channels), n))
    for k, ch in enumerate(channels):
        full = apply_weighting(names[ch], res.values[k], fs, method="fft", periodic=False)
        weighted[k] = full[n0:n0 + n]
    errors = {ch: _errors(math.nan, T) for ch in channels}
    if getattr(road, "spectrum", None) is not None:
        try:
            ref = frequency_comfort(system, road, vehicle=vehicle, speed=v, duration=T,
                                    points=pts, band=(1e-3, 0.5 * fs))
        except RideComfortError as exc:
            warnings.warn(f"time comfort: the statistical error of a_w and VDV could not be "
                          f"estimated from the road's spectrum ({exc}); it is nan",
                          RuntimeWarning, stacklevel=2)
        else:
            for k, ch in enumerate(channels):
                errors[ch] = _errors(float(effective_bandwidth(ref.freqs_hz,
                                                               ref.weighted_psd[:, k])), T)
    values = {}
    for k, ch in enumerate(channels):
        x = weighted[k]
        a_w = weighted_rms(x)
        peak = float(np.max(np.abs(x)))
        ev = VibrationEvaluation(
            weighting=names[ch], fs=fs, duration=n * step, a_w=a_w, peak=peak,
            crest_factor=crest_factor(x), mtvv=mtvv(x, fs) if n * step >= 1.0 else math.nan,
            vdv=vdv(x, fs), tau=1.0)
        values[ch] = dict(a_w=a_w, vdv=ev.vdv, mtvv=ev.mtvv, peak=peak,
                          crest_factor=ev.crest_factor, additional_methods=ev.additional_methods,
                          **errors[ch])
    units = _units(system, vehicle, channels)
    record = TimeRecord(dt=step, settle=settle, samples=n, integrator=method)
    return ComfortReport(
        method="time", vehicle=vehicle.name, road=road.description, speed=v, duration=n * step,
        points=tuple(_axis_figures(p, values, units) for p in pts), grid=None, record=record,
        channels=channels, freqs_hz=np.zeros(0), weighted_psd=np.zeros((0, len(channels))),
        t=res.t[n0:n0 + n], weighted=weighted)


# --------------------------------------------------------------------------- front ends

def comfort_report(system, road, *, vehicle=None, speed: float, method: str | None = None,
                   duration: float = 60.0, points: Sequence[ComfortPoint | str] | None = None,
                   **options) -> ComfortReport:
    """:func:`frequency_comfort` or :func:`time_comfort`.

    Parameters
    ----------
    method : {"frequency", "time"}, optional
        Default: ``"frequency"`` for a random road (one with a spectrum),
        ``"time"`` otherwise.
    options
        Passed on: ``band``, ``rtol`` (frequency); ``dt``, ``settle``,
        ``method`` as ``integrator`` (time).  Others are an error.
    """
    vehicle = _vehicle(system, vehicle)
    if method is None:
        method = "frequency" if getattr(road, "spectrum", None) is not None else "time"
    if method not in _METHODS:
        raise InputError(f"method: expected one of {', '.join(_METHODS)}, got {method!r}")
    allowed = {"frequency": ("band", "rtol"), "time": ("dt", "settle", "integrator")}[method]
    unknown = sorted(set(options) - set(allowed))
    if unknown:
        raise InputError(f"comfort_report: unknown option {unknown[0]!r} for the {method} "
                         f"method; expected {', '.join(allowed)}")
    if method == "frequency":
        return frequency_comfort(system, road, vehicle=vehicle, speed=speed, duration=duration,
                                 points=points, **options)
    opts = dict(options)
    if "integrator" in opts:
        opts["method"] = opts.pop("integrator")
    return time_comfort(system, road, vehicle=vehicle, speed=speed, duration=duration,
                        points=points, **opts)


def speed_sweep(system, road, *, vehicle=None, speeds: Iterable[float], **options) -> SpeedSweep:
    """:func:`comfort_report` at every speed.

    Parameters
    ----------
    speeds : iterable of float, m/s
        Each > 0.
    options
        As :func:`comfort_report` (``method``, ``duration``, ``points``, ...).
    """
    vehicle = _vehicle(system, vehicle)
    vs = np.array([positive("speed", s) for s in speeds], dtype=float)
    if vs.size == 0:
        raise InputError("speeds: at least one speed is needed")
    system = _system(system, vehicle)
    points = options.pop("points", None)
    pts = _points(vehicle, points)
    reports = tuple(comfort_report(system, road, vehicle=vehicle, speed=float(s), points=pts,
                                   **options) for s in vs)
    return SpeedSweep(speeds=vs, reports=reports)
