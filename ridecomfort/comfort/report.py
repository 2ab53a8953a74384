"""The comfort report: ISO 2631-1 figures at the seats and body points of a vehicle on a road.

Two ways to the same figures, which must agree:

=============================  ===============================================================
:mod:`.frequency_domain`       ``method="frequency"``, random ISO 8608 roads: exact for a
                               stationary Gaussian response, ``a_w^2 = int |W|^2 S_y df``
:mod:`.time_domain`            ``method="time"``, any road: a simulated, weighted record
=============================  ===============================================================

:func:`comfort_report` picks one (the frequency domain on a random road),
:func:`speed_sweep` repeats it over speeds.  Where the figures are taken is
:mod:`.points`; what a report holds, the statistical error of a time-domain
record and the comfort evaluation (Annex C) are :mod:`.results`.
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence

import numpy as np

from ..dynamics.channels import BodyPoint
from ..dynamics.limits import SPEED
from ..dynamics.resources import progress
from ..exceptions import InputError
from .frequency_domain import frequency_comfort
from .points import ComfortPoint, MassPoint, resolve_points
from .results import DURATION, ComfortReport, SpeedSweep, report_system, report_vehicle
from .time_domain import time_comfort

__all__ = ["METHODS", "comfort_report", "speed_sweep"]

#: The two ways of :func:`comfort_report`.
METHODS = ("frequency", "time")


def comfort_report(system, road, *, vehicle=None, speed: float, method: str | None = None,
                   duration: float = DURATION,
                   points: Sequence[ComfortPoint | MassPoint | BodyPoint] | None = None,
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
    vehicle = report_vehicle(system, vehicle)
    if method is None:
        method = "frequency" if getattr(road, "spectrum", None) is not None else "time"
    if method not in METHODS:
        raise InputError(f"method: expected one of {', '.join(METHODS)}, got {method!r}")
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
    vehicle = report_vehicle(system, vehicle)
    try:
        vs = np.array([SPEED.check("speed", s) for s in speeds], dtype=float)
    except TypeError:
        raise InputError(f"speeds: expected an iterable of speeds in m/s, got {speeds!r}") \
            from None
    if vs.size == 0:
        raise InputError("speeds: at least one speed is needed")
    system = report_system(system, vehicle)
    points = options.pop("points", None)
    pts = resolve_points(vehicle, points)
    reports = []
    for k, s in enumerate(vs):
        reports.append(comfort_report(system, road, vehicle=vehicle, speed=float(s), points=pts,
                                      **options))
        progress(f"speed {k + 1} of {vs.size}", (k + 1) / vs.size)
    return SpeedSweep(speeds=vs, reports=tuple(reports))
