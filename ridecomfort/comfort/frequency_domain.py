"""Comfort on a random road, exactly in the frequency domain (``method="frequency"``).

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

with W the weighting of the axis
(:data:`ridecomfort.comfort.points.AXIS_WEIGHTINGS`: Wk for
vertical acceleration at a seat or a body point, We for the roll and
pitch accelerations at a seat).  The road of :func:`ridecomfort.road.iso8608`
has its PSD on ``[n_min, n_max]`` only (ISO 8608's own band, 0.011 to
2.83 cycles/m by default), so the integral runs over
``[0.5, 80] Hz`` intersected with ``[n_min v, n_max v]``; that the
simulated road carries exactly this spectrum is what makes the two
methods comparable.  The part of ``|W|^2 S_y`` of the road band that
lies outside 0.5-80 Hz is reported as ``out_of_band`` (a fraction of
the in-band mean square).  ``S_y`` is
:func:`ridecomfort.dynamics.frequency.road_psd_response` (``F`` its
:func:`~ridecomfort.dynamics.frequency.spectral_factor`).

Integration grid: composite Simpson's rule in ``u = ln f`` (the
integrand ``|W|^2 S_y f``) on every segment between the band edges and
the road's band edges (where ``S_y`` jumps), with
``points_per_decade`` starting at :data:`GRID_START_PER_DECADE` (200)
and doubled until the largest relative change of any ``a_w^2`` is below
``rtol`` (:data:`GRID_RTOL`, 1e-6); the grid
used and the last change are kept in :class:`FrequencyGrid`.  Simpson's
error falls 16-fold per doubling, so the last change bounds the error of
the finer grid by about 1/15 of it.

VDV over a duration T: for a Gaussian stationary signal
``E[a_w^4] = 3 sigma^4`` and ``VDV^4 = int a_w^4 dt -> 3 a_w^4 T``, so

    VDV = 3^(1/4) a_w T^(1/4)                  (:func:`gaussian_vdv`)

Crest factor and MTVV need a time history: not given (``nan``).
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np

from ..dynamics.channels import BodyPoint
from ..exceptions import ComputationError, InputError
from ..model.validate import positive
from .points import ComfortPoint, MassPoint, report_channels, resolve_points
from .results import (
    DURATION,
    ComfortReport,
    FrequencyGrid,
    channel_units,
    effective_bandwidth,
    gaussian_vdv,
    point_figures,
    report_system,
    report_vehicle,
    statistical_errors,
)
from .weighting import weighting

__all__ = ["ISO2631_BAND_HZ", "frequency_comfort"]

#: Frequency range of ISO 2631-1:1997 for health, comfort and perception (clause 1), Hz.
ISO2631_BAND_HZ = (0.5, 80.0)
#: Grid refinement of the a_w integral: first points per decade, the default
#: convergence (largest relative change of an a_w² between doublings) and limit.
GRID_START_PER_DECADE = 200
GRID_RTOL = 1e-6
GRID_MAX_PER_DECADE = 51200


def _band(band) -> tuple[float, float]:
    try:
        lo, hi = (float(b) for b in band)
    except (TypeError, ValueError):
        raise InputError(f"band: expected (f_lo, f_hi) in Hz, got {band!r}") from None
    if not (math.isfinite(lo) and math.isfinite(hi) and 0 < lo < hi):
        raise InputError(f"band: must satisfy 0 < f_lo < f_hi (Hz), got {band!r}")
    return lo, hi


def _spectrum_track(road) -> str | None:
    """Which tracks of a random road carry its spectrum: "both", "left", "right" or None."""
    from ..road import Flat

    left, right = not isinstance(road.left, Flat), not isinstance(road.right, Flat)
    return {(True, True): "both", (True, False): "left", (False, True): "right"}.get(
        (left, right))


def _weighted_psd(system, vehicle, road, f, speed, channels, weightings) -> np.ndarray:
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
        W2[:, k] = np.abs(weighting(weightings[str(ch)], f)) ** 2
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


def frequency_comfort(system, road, *, vehicle=None, speed: float, duration: float = DURATION,
                      points: Sequence[ComfortPoint | MassPoint | BodyPoint] | None = None,
                      band: tuple[float, float] = ISO2631_BAND_HZ, rtol: float = GRID_RTOL,
                      max_points_per_decade: int = GRID_MAX_PER_DECADE) -> ComfortReport:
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
        T of the VDV (default :data:`~ridecomfort.comfort.results.DURATION`, 60 s).
    points : sequence of ComfortPoint, MassPoint or BodyPoint, optional
        Default :func:`~ridecomfort.comfort.points.comfort_points` (the
        seats, else the body CG).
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

    Raises
    ------
    InputError
        A road without a spectrum, a speed or duration that is not a finite
        number > 0, a bad band or point.
    ComputationError
        The integral did not converge within `max_points_per_decade`.
    """
    vehicle = report_vehicle(system, vehicle)
    if getattr(road, "spectrum", None) is None:
        raise InputError("frequency method: needs a random road with a spectrum (iso8608); "
                         "a deterministic road has no PSD, use the time method")
    v = positive("speed", speed)
    T = positive("duration", duration)
    lo, hi = _band(band)
    system = report_system(system, vehicle)
    pts = resolve_points(vehicle, points)
    channels, weightings = report_channels(pts)
    r_lo, r_hi = _road_band(road, v)
    f_lo, f_hi = max(lo, r_lo), min(hi, r_hi)
    inside = [(f_lo, f_hi)] if f_lo < f_hi else []
    outside = [(a, b) for a, b in ((r_lo, min(lo, r_hi)), (max(hi, r_lo), r_hi))
               if a < b and math.isfinite(b) and a > 0]
    ppd, prev, change = GRID_START_PER_DECADE, None, math.inf
    while True:
        f, w = _grid(inside, ppd)
        psd = _weighted_psd(system, vehicle, road, f, v, channels, weightings) if f.size else \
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
        oob = wo @ _weighted_psd(system, vehicle, road, fo, v, channels, weightings)
    with np.errstate(divide="ignore", invalid="ignore"):
        out_frac = np.where(ms > 0, oob / np.where(ms > 0, ms, 1.0), 0.0)
    a_w = np.sqrt(np.clip(ms, 0.0, None))
    Be = effective_bandwidth(f, psd) if f.size else np.full(len(channels), np.nan)
    units = channel_units(system, vehicle, channels)
    values = {}
    for k, ch in enumerate(channels):
        values[str(ch)] = dict(a_w=float(a_w[k]), vdv=gaussian_vdv(float(a_w[k]), T),
                          mtvv=math.nan, peak=math.nan, crest_factor=math.nan,
                          **statistical_errors(float(Be[k]), T))
    edges = sorted({x for seg in inside + outside for x in seg})
    grid = FrequencyGrid(band_hz=(f_lo, f_hi), breakpoints_hz=tuple(edges),
                         points_per_decade=ppd, points=int(f.size), rel_change=change,
                         out_of_band=tuple(float(x) for x in out_frac))
    return ComfortReport(
        method="frequency", vehicle=vehicle.name, road=road.description, speed=v, duration=T,
        points=tuple(point_figures(p, values, units) for p in pts), grid=grid, record=None,
        channels=tuple(map(str, channels)), freqs_hz=f, weighted_psd=psd, t=np.zeros(0),
        weighted=np.zeros((len(channels), 0)))


