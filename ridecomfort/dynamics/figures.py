"""What an engineer reads off a frequency response: its true peak, and its r.m.s. over a band.

Peak.

A frequency response sampled on a grid shows its largest *sample*; a
lightly damped resonance can peak well above it between two points (on 200
log-spaced points over two decades a peak of damping ratio 0.05 is missed by
up to a few per cent).  :func:`refine_peak` takes the largest sample and its
two neighbours, fits a parabola to ``ln |H|`` in ``ln f`` (exact for a
Gaussian-shaped peak, close for a resonance), evaluates ``|H|`` there, and
then maximises ``|H|`` itself over the bracket between the two neighbours
(Brent's bounded method, :func:`scipy.optimize.minimize_scalar`, in ``ln f``
to a relative frequency tolerance of 1e-10).  The best of the sample, the
parabola's vertex and the maximisation is the peak: never lower than the
largest sample.  A largest sample at an end of the grid is reported as it
is, flagged ``at_edge``: the peak may lie outside the band asked for.

Band r.m.s.  The r.m.s. of a channel on an ISO 8608 road over a band of
several decades, integrated in ln f to a tolerance (:func:`band_rms`).
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import numpy as np

from ..exceptions import ComputationError, InputError
from ..model.system import LinearSystem
from ..model.vehicle import Vehicle
from .limits import FREQUENCY

__all__ = ["BandRMS", "Peak", "band_rms", "refine_peak"]


@dataclass(frozen=True)
class Peak:
    """The largest ``|H|`` of a channel.

    Attributes
    ----------
    frequency_hz : float, Hz
    magnitude : float
        ``|H|`` there, in the channel's unit per metre.
    at_edge : bool
        The largest sample is an end of the grid (not refined).
    sample_hz, sample_magnitude : float
        The largest sample of the grid, for comparison.
    """

    frequency_hz: float
    magnitude: float
    at_edge: bool
    sample_hz: float
    sample_magnitude: float

    def to_dict(self) -> dict:
        return {"frequency_hz": self.frequency_hz, "magnitude": self.magnitude,
                "at_edge": self.at_edge, "largest_sample": {"frequency_hz": self.sample_hz,
                                                            "magnitude": self.sample_magnitude}}


def refine_peak(magnitude_at: Callable[[np.ndarray], np.ndarray], freqs, magnitude) -> Peak:
    """The peak of ``|H|`` refined between the grid points (module docstring).

    Parameters
    ----------
    magnitude_at : callable
        ``magnitude_at(f)``: ``|H|`` at a 1-D array of frequencies (Hz).
    freqs : array_like, shape (n,), Hz
        The grid, ascending, > 0.
    magnitude : array_like, shape (n,)
        ``|H|`` on the grid.

    Returns
    -------
    Peak
    """
    from scipy.optimize import minimize_scalar

    f = np.asarray(freqs, dtype=float)
    y = np.asarray(magnitude, dtype=float)
    k = int(np.argmax(y))
    best_f, best_y = float(f[k]), float(y[k])
    if k == 0 or k == f.size - 1 or not best_y > 0:
        return Peak(best_f, best_y, True, best_f, best_y)
    u = np.log(f[k - 1:k + 2])
    candidates = [(best_y, best_f)]
    side = y[k - 1:k + 2]
    if np.all(side > 0):
        ly = np.log(side)
        denom = (u[0] - u[1]) * (u[0] - u[2]) * (u[1] - u[2])
        a = (u[2] * (ly[1] - ly[0]) + u[1] * (ly[0] - ly[2]) + u[0] * (ly[2] - ly[1])) / denom
        b = (u[2]**2 * (ly[0] - ly[1]) + u[1]**2 * (ly[2] - ly[0])
             + u[0]**2 * (ly[1] - ly[2])) / denom
        if a < 0:
            vertex = min(max(-b / (2 * a), u[0]), u[2])
            fv = math.exp(vertex)
            candidates.append((float(magnitude_at(np.array([fv]))[0]), fv))
    res = minimize_scalar(lambda x: -float(magnitude_at(np.array([math.exp(x)]))[0]),
                          bounds=(float(u[0]), float(u[2])), method="bounded",
                          options={"xatol": 1e-10})
    if np.isfinite(res.fun):
        candidates.append((-float(res.fun), math.exp(float(res.x))))
    top_y, top_f = max(candidates)
    return Peak(top_f, top_y, False, float(f[k]), float(y[k]))


@dataclass(frozen=True, eq=False)
class BandRMS:
    """R.m.s. of outputs to an ISO 8608 road over a band, integrated to a tolerance.

    Attributes
    ----------
    rms : ndarray, shape (n_outputs,)
        ``sqrt(int_fmin^fmax S_y df)`` in each output's unit.
    outputs, units : tuple of str
    band_hz : (float, float)
    points_per_decade : int
        Of the final grid (Simpson's rule in ln f).
    rel_change : float
        Largest relative change of a mean square on the last doubling (the
        error of the result is about 1/15 of it).
    converged : bool
    """

    rms: np.ndarray
    outputs: tuple[str, ...]
    units: tuple[str, ...]
    band_hz: tuple[float, float]
    points_per_decade: int
    rel_change: float
    converged: bool


def band_rms(system: LinearSystem, fmin: float, fmax: float, *, speed: float,
             road_class: str, vehicle: Vehicle | None = None, tracks: str = "isotropic",
             track_width: float | None = None, outputs: Any = "displacement",
             rtol: float = 1e-6) -> BandRMS:
    """The r.m.s. of :func:`iso8608_response` over [fmin, fmax], converged to `rtol`.

    The response PSD falls off as a power of f over the decades of a road
    spectrum, so a fixed linear grid misjudges it (a linear 8001-point grid
    over 0.001-50 Hz gives 1.8 times the r.m.s.); here it is integrated by
    Simpson's rule in ln f, doubled until the mean squares change by less
    than `rtol` (:func:`ridecomfort.dynamics.quadrature.log_simpson`).

    Parameters
    ----------
    system, speed, road_class, vehicle, tracks, track_width, outputs
        As :func:`iso8608_response`.
    fmin, fmax : float, Hz
        ``0 < fmin < fmax``.
    rtol : float

    Returns
    -------
    BandRMS

    Warns
    -----
    RideComfortWarning
        The refinement limit was reached first; the result keeps the
        achieved change.
    """
    import warnings

    from ..exceptions import RideComfortWarning
    from .frequency import iso8608_response
    from .quadrature import log_simpson

    fmin, fmax = FREQUENCY.check("fmin", fmin), FREQUENCY.check("fmax", fmax)
    if not fmin < fmax:
        raise InputError(f"fmin: must be < fmax, got fmin={fmin:g}, fmax={fmax:g}")
    shape: dict[str, Any] = {}

    def psd(f):
        r = iso8608_response(system, f, speed=speed, road_class=road_class, vehicle=vehicle,
                             tracks=tracks, track_width=track_width, outputs=outputs)
        shape.update(outputs=r.outputs, units=r.units)
        return r.psd

    quad = log_simpson(psd, [(fmin, fmax)], rtol=rtol, start=100, max_per_decade=102400,
                       label="r.m.s. integral")
    if not quad.converged:
        warnings.warn(RideComfortWarning(
            f"band r.m.s.: the integral changed by {quad.rel_change:.2g} on the last doubling "
            f"(asked {rtol:g}); its error is about {quad.rel_change / 15:.1g} of the mean "
            "square"), stacklevel=2)
    ms = np.clip(quad.values, 0.0, None)
    if not np.isfinite(ms).all():
        raise ComputationError("band r.m.s.: the integral is not finite (on valid input; "
                               "please report this with the vehicle)")
    return BandRMS(np.sqrt(ms), shape["outputs"], shape["units"], (fmin, fmax),
                   quad.points_per_decade, quad.rel_change, quad.converged)
