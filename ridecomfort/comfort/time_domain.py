"""Comfort from a simulated time history (``method="time"``, any road).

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

The statistical error of such a record on a random road is in
:mod:`ridecomfort.comfort.results`.
"""

from __future__ import annotations

import math
import warnings
from collections.abc import Sequence

import numpy as np

from ..dynamics import limits
from ..dynamics.channels import BodyPoint
from ..dynamics.statespace import state_form
from ..exceptions import InputError, RideComfortError, RideComfortWarning
from ..model.validate import positive
from .frequency_domain import ISO2631_BAND_HZ, frequency_comfort
from .metrics import MTVV_TAU, VibrationEvaluation, crest_factor, mtvv, vdv, weighted_rms
from .points import ComfortPoint, MassPoint, report_channels, resolve_points
from .results import (
    DURATION,
    ComfortReport,
    TimeRecord,
    channel_units,
    effective_bandwidth,
    point_figures,
    report_system,
    report_vehicle,
    statistical_errors,
)
from .weighting import WEIGHTINGS, apply_weighting

__all__ = ["SETTLE_DECAY", "TIME_STEP", "SAMPLES_PER_BAND_EDGE", "check_time_step",
           "record_step", "settling_time", "time_comfort"]

#: Relative amplitude the start transient decays to before a stationary record begins.
SETTLE_DECAY = 1e-3
#: Default sample interval of the simulated record, s (400 Hz: its Nyquist
#: frequency, 200 Hz, is well above the 80 Hz of ISO 2631-1's band).
TIME_STEP = 0.0025
#: Samples per period of the highest frequency of ISO 2631-1's band (80 Hz) a record
#: needs: fs >= 2.5 x 80 Hz = 200 Hz, a Nyquist frequency 25 % above the band.
SAMPLES_PER_BAND_EDGE = 2.5


def check_time_step(dt, *, where: str = "dt") -> float:
    """A sample interval that resolves ISO 2631-1's band: ``1/dt >= 2.5 x 80 Hz``.

    Raises
    ------
    InputError
        ``"dt: must be <= 0.005 s to resolve ISO 2631-1's band up to 80 Hz (at least 2.5
        samples per period), got 1"``; also a dt outside
        :data:`ridecomfort.dynamics.limits.STEP`.
    """
    step = limits.STEP.check(where, dt)
    largest = 1.0 / (SAMPLES_PER_BAND_EDGE * ISO2631_BAND_HZ[1])
    if step > largest * (1 + 1e-12):
        raise InputError(f"{where}: must be <= {largest:g} s to resolve ISO 2631-1's band up to "
                         f"{ISO2631_BAND_HZ[1]:g} Hz (at least {SAMPLES_PER_BAND_EDGE:g} samples "
                         f"per period), got {step:g}")
    return step


def record_step(road, speed: float, dt: float | None = None, *, where: str = "dt") -> float:
    """The sample interval of a time-domain record: `dt` checked, or the default.

    The default is :data:`TIME_STEP`, made finer where the road needs it: at
    most the largest dt that samples the road's shortest feature 6 times
    (:func:`ridecomfort.dynamics.simulate.check_sampling`), e.g. 0.00059 s
    for the default ISO 8608 band at 100 m/s.  A given `dt` must resolve the
    band (:func:`check_time_step`) and the road.
    """
    from ..dynamics.simulate import check_sampling, largest_step

    if dt is None:
        fine = largest_step(road, speed)
        if fine >= TIME_STEP:
            return TIME_STEP
        unit = 10.0 ** (math.floor(math.log10(fine)) - 1)    # two significant digits, down
        return math.floor(fine / unit) * unit
    step = check_time_step(dt, where=where)
    check_sampling(road, speed, step, where=where)
    return step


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
    rate = float(np.min(-state_form(system).poles.real))
    if not rate > 0:
        raise InputError("settling time: the system has an undamped or unstable mode, so a "
                         "random-road response never settles")
    return rate


def settling_time(system, *, weightings: Sequence[str] = ("Wk",),
                  decay: float = SETTLE_DECAY) -> float:
    """Time for the slowest pole of the vehicle and of the weightings to decay by `decay`, s.

    ``ln(1/decay) / r`` with r the smallest ``-Re(pole)`` of the system
    (:attr:`ridecomfort.dynamics.statespace.StateForm.poles`, the poles the
    modes are taken from) and of the weighting filters' denominators (Wk: the 0.4 Hz
    Butterworth high-pass, r = 2 pi 0.4 / sqrt(2) = 1.78 1/s).

    Parameters
    ----------
    system : LinearSystem
        Numeric.
    weightings : sequence of str
    decay : float
        In (0, 1); default :data:`SETTLE_DECAY`.
    """
    decay = positive("decay", decay)
    if not decay < 1.0:
        raise InputError(f"decay: must be < 1 (a relative amplitude), got {decay!r}")
    unknown = [w for w in weightings if w not in WEIGHTINGS]
    if unknown:
        raise InputError(f"weightings: expected names of {', '.join(WEIGHTINGS)}, got "
                         f"{unknown[0]!r}")
    rate = min([_system_rate(system)] + [_weighting_rate(w) for w in weightings])
    return float(math.log(1.0 / decay) / rate)


def _stationary_start(road, vehicle, speed: float) -> float | None:
    """When every wheel is on the stationary part of the road, s; None for a transient road."""
    from ..road import Flat, Harmonic, Sine, wheel_offsets

    def _flat(profile) -> bool:
        return isinstance(profile, Flat)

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


def time_comfort(system, road, *, vehicle=None, speed: float, duration: float = DURATION,
                 points: Sequence[ComfortPoint | MassPoint | BodyPoint] | None = None,
                 dt: float | None = None,
                 settle: float | None = None, method: str = "exact") -> ComfortReport:
    """The comfort figures from a simulated time history (module docstring).

    Parameters
    ----------
    system : LinearSystem or None
        None: :func:`ridecomfort.derive.assembly.assemble`.
    road : Road
        Any road (:mod:`ridecomfort.road`).
    vehicle : Vehicle, optional
        Default: ``system.vehicle``, the description the system was built from.
    speed : float, m/s
    duration : float, s
        T, the evaluated record (after `settle`).
    points : sequence of ComfortPoint, MassPoint or BodyPoint, optional
        Default :func:`~ridecomfort.comfort.points.comfort_points`.
    dt : float, s, optional
        Sample interval of the simulation: at most 0.005 s (200 Hz,
        :func:`check_time_step`) and fine enough for the road; default
        :data:`TIME_STEP`, 0.0025 s (400 Hz: the Nyquist frequency 200 Hz is
        well above the 80 Hz of the band), finer on a road that needs it
        (:func:`record_step`).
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
        the road's spectrum); ``lift_off`` the wheels whose total tire force
        went below zero in the simulated run (:attr:`Response.lift_off`).

    Warns
    -----
    LiftOffWarning
        As :func:`ridecomfort.dynamics.simulate.simulate`.
    """
    vehicle = report_vehicle(system, vehicle)
    from ..dynamics.simulate import check_memory, simulate

    v = limits.SPEED.check("speed", speed)
    T = limits.DURATION.check("duration", duration)
    step = record_step(road, v, dt)
    if step > T:
        raise InputError(f"dt: must be <= duration = {T:g} s, got {step:g}")
    system = report_system(system, vehicle)
    pts = resolve_points(vehicle, points)
    channels, weightings = report_channels(pts)
    names = tuple(map(str, channels))
    if settle is None:
        start = _stationary_start(road, vehicle, v)
        settle = 0.0 if start is None else start + settling_time(
            system, weightings=tuple(dict.fromkeys(weightings.values())))
    else:
        settle = limits.SETTLE.check("settle", settle)
    n0 = int(round(settle / step))
    n = int(round(T / step))
    settle = n0 * step
    check_memory(n0 + n + 1, system=system, n_channels=len(channels) + len(system.inputs),
                 method=method, extra=64.0 * len(channels) * (n0 + n))
    res = simulate(system, road, vehicle=vehicle, speed=v, duration=(n0 + n) * step, dt=step,
                   method=method, channels=channels)
    fs = 1.0 / step
    weighted = np.empty((len(channels), n))
    for k, ch in enumerate(names):
        full = apply_weighting(weightings[ch], res.values[k], fs, method="fft", periodic=False)
        weighted[k] = full[n0:n0 + n]
    errors = {ch: statistical_errors(math.nan, T) for ch in names}
    if getattr(road, "spectrum", None) is not None:
        try:
            ref = frequency_comfort(system, road, vehicle=vehicle, speed=v, duration=T,
                                    points=pts, band=(1e-3, 0.5 * fs))
        except RideComfortError as exc:
            warnings.warn(f"time comfort: the statistical error of a_w and VDV could not be "
                          f"estimated from the road's spectrum ({exc}); it is nan",
                          RideComfortWarning, stacklevel=2)
        else:
            for k, ch in enumerate(names):
                errors[ch] = statistical_errors(float(effective_bandwidth(ref.freqs_hz,
                                                               ref.weighted_psd[:, k])), T)
    values = {}
    for k, ch in enumerate(names):
        x = weighted[k]
        a_w = weighted_rms(x)
        peak = float(np.max(np.abs(x)))
        ev = VibrationEvaluation(
            weighting=weightings[ch], fs=fs, duration=n * step, a_w=a_w, peak=peak,
            crest_factor=crest_factor(x), mtvv=mtvv(x, fs) if n * step >= MTVV_TAU else math.nan,
            vdv=vdv(x, fs), tau=MTVV_TAU)
        values[ch] = dict(a_w=a_w, vdv=ev.vdv, mtvv=ev.mtvv, peak=peak,
                          crest_factor=ev.crest_factor, additional_methods=ev.additional_methods,
                          **errors[ch])
    units = channel_units(system, vehicle, channels)
    record = TimeRecord(dt=step, settle=settle, samples=n, integrator=method)
    return ComfortReport(
        method="time", vehicle=vehicle.name, road=road.description, speed=v, duration=n * step,
        points=tuple(point_figures(p, values, units) for p in pts), grid=None, record=record,
        channels=names, freqs_hz=np.zeros(0), weighted_psd=np.zeros((0, len(channels))),
        t=res.t[n0:n0 + n], weighted=weighted, lift_off=dict(res.lift_off))


