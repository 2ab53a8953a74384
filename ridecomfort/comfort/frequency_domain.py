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
integrand ``|W|^2 S_y f``) between the band edges and the road's band
edges (where ``S_y`` jumps), with ``points_per_decade`` starting at
:data:`GRID_START_PER_DECADE` (200) and doubled until the largest
relative change of any ``a_w^2`` is below ``rtol`` (:data:`GRID_RTOL`,
1e-6; :func:`ridecomfort.dynamics.quadrature.log_simpson`); the grid
used and the last change are kept in :class:`FrequencyGrid`.  Simpson's
error falls 16-fold per doubling, so the last change bounds the error of
the finer grid by about 1/15 of it.  A segment that ends at an edge of the
road's band stops :data:`EDGE_MARGIN` (1e-12, relative) short of it, so
that the road's PSD, evaluated at ``n = f/v``, is never 0 at the end node
by round-off (which made the rule first order and the refinement run to
its limit at 19 of 399 speeds).  Should the limit
(:data:`GRID_MAX_PER_DECADE`) still be reached, the report keeps the
achieved change and a warning says so.

VDV over a duration T: for a Gaussian stationary signal
``E[a_w^4] = 3 sigma^4`` and ``VDV^4 = int a_w^4 dt -> 3 a_w^4 T``, so

    VDV = 3^(1/4) a_w T^(1/4)                  (:func:`gaussian_vdv`)

Crest factor and MTVV need a time history: not given (``nan``).
"""

from __future__ import annotations

import math
import warnings
from collections.abc import Sequence

import numpy as np

from ..dynamics import limits
from ..dynamics.channels import BodyPoint
from ..dynamics.quadrature import log_simpson
from ..exceptions import ComputationError, InputError, RideComfortWarning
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


#: Relative distance by which a segment that ends at an edge of the road's band
#: stops short of it: the integrand is evaluated at ``n = f/v``, and ``(n_max v)/v``
#: may round to one ulp above n_max, where the PSD is 0 (a jump at the very node
#: Simpson's rule weights, which made its error first order).  The integral
#: misses at most this fraction of a segment's width of a bounded integrand.
EDGE_MARGIN = 1e-12


def _road_band(road, speed: float) -> tuple[float, float]:
    """The road's band in Hz, ``[n_min v, n_max v]``, just inside its edges (EDGE_MARGIN)."""
    spec = road.spectrum
    lo = getattr(spec, "n_min", None)
    hi = getattr(spec, "n_max", None)
    return ((lo * speed * (1 + EDGE_MARGIN) if lo else 0.0),
            (hi * speed * (1 - EDGE_MARGIN) if hi and math.isfinite(hi) else math.inf))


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
        Refinement limit; reaching it without convergence keeps the result
        and warns with the achieved change (the error bound).

    Returns
    -------
    ComfortReport
        ``method="frequency"``; crest factor, peak and MTVV ``nan``.

    Raises
    ------
    InputError
        A road without a spectrum, a speed or duration outside its plausible
        range, a bad band or point; a road whose band does not meet `band`
        at this speed (a_w would be 0 by construction).
    ComputationError
        A result is not finite.

    Warns
    -----
    RideComfortWarning
        The grid reached `max_points_per_decade` before the change fell
        below `rtol`; the report keeps the achieved change
        (:attr:`FrequencyGrid.rel_change`, an error bound of about 1/15 of it).
    """
    vehicle = report_vehicle(system, vehicle)
    if getattr(road, "spectrum", None) is None:
        raise InputError("frequency method: needs a random road with a spectrum (iso8608); "
                         "a deterministic road has no PSD, use the time method")
    v = limits.SPEED.check("speed", speed)
    T = limits.DURATION.check("duration", duration)
    lo, hi = _band(band)
    system = report_system(system, vehicle)
    pts = resolve_points(vehicle, points)
    channels, weightings = report_channels(pts)
    r_lo, r_hi = _road_band(road, v)
    f_lo, f_hi = max(lo, r_lo), min(hi, r_hi)
    if not f_lo < f_hi:
        raise InputError(f"speed: at {v:g} m/s the road's band ({r_lo:.3g}-{r_hi:.3g} Hz) does "
                         f"not meet the band {lo:g}-{hi:g} Hz of the figures, so a_w would be 0 "
                         f"by construction; use a higher speed or a road band that reaches it")
    outside = [(a, b) for a, b in ((r_lo, min(lo, r_hi)), (max(hi, r_lo), r_hi))
               if a < b and math.isfinite(b) and a > 0]

    def integrand(f):
        return _weighted_psd(system, vehicle, road, f, v, channels, weightings)

    quad = log_simpson(integrand, [(f_lo, f_hi)], rtol=rtol, start=GRID_START_PER_DECADE,
                       max_per_decade=max_points_per_decade, label="comfort integral")
    ms, f, psd, ppd, change = quad.values, quad.freqs, quad.integrand, \
        quad.points_per_decade, quad.rel_change
    if not quad.converged:
        warnings.warn(RideComfortWarning(
            f"frequency method: the a_w integral changed by {change:.2g} on the last doubling "
            f"at {ppd} points per decade (asked {rtol:g}); its error is about {change / 15:.1g} "
            f"of a_w²"), stacklevel=2)
    oob = np.zeros(len(channels))
    if outside:
        oob = log_simpson(integrand, outside, rtol=math.inf, start=ppd,
                          max_per_decade=ppd).values
    with np.errstate(divide="ignore", invalid="ignore"):
        out_frac = np.where(ms > 0, oob / np.where(ms > 0, ms, 1.0), 0.0)
    if not (np.isfinite(ms).all() and np.isfinite(oob).all()):
        raise ComputationError("frequency method: the a_w integral is not finite (on valid "
                               "input; please report this with the vehicle and the road)")
    a_w = np.sqrt(np.clip(ms, 0.0, None))
    Be = effective_bandwidth(f, psd)
    units = channel_units(system, vehicle, channels)
    values = {}
    for k, ch in enumerate(channels):
        values[str(ch)] = dict(a_w=float(a_w[k]), vdv=gaussian_vdv(float(a_w[k]), T),
                          mtvv=math.nan, peak=math.nan, crest_factor=math.nan,
                          **statistical_errors(float(Be[k]), T))
    edges = sorted({x for seg in [(f_lo, f_hi)] + outside for x in seg})
    grid = FrequencyGrid(band_hz=(f_lo, f_hi), breakpoints_hz=tuple(edges),
                         points_per_decade=ppd, points=int(f.size), rel_change=change,
                         out_of_band=tuple(float(x) for x in out_frac))
    return ComfortReport(
        method="frequency", vehicle=vehicle.name, road=road.description, speed=v, duration=T,
        points=tuple(point_figures(p, values, units) for p in pts), grid=grid, record=None,
        channels=tuple(map(str, channels)), freqs_hz=f, weighted_psd=psd, t=np.zeros(0),
        weighted=np.zeros((len(channels), 0)))


