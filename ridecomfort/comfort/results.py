"""The results of a comfort report, and the statistics both of its methods share.

:class:`ComfortReport` holds the figures of every :class:`PointComfort` (one
:class:`AxisComfort` per axis) at one speed, how they were computed
(:class:`FrequencyGrid` or :class:`TimeRecord`), and the weighted series;
:class:`SpeedSweep` one report per speed.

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
from dataclasses import dataclass
from typing import Any

import numpy as np

from ..dynamics.fit import vehicle_of
from ..exceptions import InputError
from .metrics import COMFORT_FACTORS, comfort_reactions, vibration_total_value
from .points import ComfortPoint

__all__ = [
    "DURATION",
    "AxisComfort",
    "ComfortReport",
    "FrequencyGrid",
    "PointComfort",
    "SpeedSweep",
    "TimeRecord",
    "effective_bandwidth",
    "gaussian_vdv",
]

#: Default exposure T of the VDV, and record length of the time method, s.
DURATION = 60.0

_VDV_GAUSSIAN = 3.0 ** 0.25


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
    lift_off : dict of str to float, or None
        Time domain: every wheel whose total tire force (static load +
        dynamic) went below zero in the simulated run, with the first time
        it did (s from the start of the simulation); empty if none.  None in
        the frequency domain (no time history).

    ``print(report)`` shows the figures as a table (:meth:`table`); in
    Jupyter the report displays as an HTML table.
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
    lift_off: dict[str, float] | None = None

    def table(self) -> list[dict[str, Any]]:
        """One row per point and axis: ``point, axis, weighting, unit, a_w, vdv, mtvv,
        crest_factor, a_v, reactions`` (a_v and reactions on a point's first row)."""
        rows = []
        for p in self.points:
            for k, a in enumerate(p.axes):
                rows.append({"point": p.point.name if k == 0 else "", "axis": a.axis,
                             "weighting": a.weighting, "unit": a.unit, "a_w": a.a_w,
                             "vdv": a.vdv, "mtvv": a.mtvv, "crest_factor": a.crest_factor,
                             "a_v": p.a_v if k == 0 else math.nan,
                             "reactions": ", ".join(p.reactions) if k == 0 else ""})
        return rows

    def _title(self) -> str:
        how = "frequency domain" if self.method == "frequency" else "time domain"
        return (f"ride comfort (ISO 2631-1) of {self.vehicle or 'vehicle'} at {self.speed:g} m/s "
                f"on {self.road or 'the road'}, {how}, T = {self.duration:g} s")

    def __str__(self) -> str:
        def g(x: float) -> str:
            return "-" if not math.isfinite(x) else f"{x:.4g}"

        head = ("point", "axis", "weighting", "a_w", "VDV", "MTVV", "crest", "a_v", "comfort")
        cells = [head] + [(r["point"], r["axis"], r["weighting"], f"{g(r['a_w'])} {r['unit']}",
                           g(r["vdv"]), g(r["mtvv"]), g(r["crest_factor"]), g(r["a_v"]),
                           r["reactions"]) for r in self.table()]
        widths = [max(len(c[i]) for c in cells) for i in range(len(head))]
        lines = [self._title()] + ["  " + "  ".join(c.ljust(w) for c, w in
                                                  zip(row, widths, strict=True)).rstrip()
                                   for row in cells]
        if self.lift_off:
            lines.append("lift-off: " + ", ".join(f"{w} at t = {t:.4g} s"
                                                  for w, t in self.lift_off.items()))
        return "\n".join(lines)

    def __repr__(self) -> str:
        figures = ", ".join(f"{p.point.name} a_v {p.a_v:.4g}" for p in self.points)
        return f"<ComfortReport {self.method} at {self.speed:g} m/s: {figures}>"

    def _repr_html_(self) -> str:
        """The table of :meth:`table` as HTML (Jupyter)."""
        import html

        def g(x: float) -> str:
            return "" if not math.isfinite(x) else f"{x:.4g}"

        body = "".join(
            "<tr>" + "".join(f"<td>{html.escape(str(c))}</td>" for c in (
                r["point"], r["axis"], r["weighting"], f"{g(r['a_w'])} {r['unit']}", g(r["vdv"]),
                g(r["mtvv"]), g(r["crest_factor"]), g(r["a_v"]), r["reactions"])) + "</tr>"
            for r in self.table())
        head = "".join(f"<th>{h}</th>" for h in ("point", "axis", "weighting", "a_w", "VDV",
                                                   "MTVV", "crest", "a_v", "comfort (Annex C)"))
        lift = (f"<p>lift-off: {html.escape(', '.join(self.lift_off))}</p>"
                if self.lift_off else "")
        return (f"<p>{html.escape(self._title())}</p><table><thead><tr>{head}</tr></thead>"
                f"<tbody>{body}</tbody></table>{lift}")

    def point(self, name: Any) -> PointComfort:
        """The figures of one point by its name (``"a1"``, ``"body"``, ...) or its place.

        `name` may also be the :class:`~ridecomfort.comfort.points.MassPoint`
        or :class:`~ridecomfort.dynamics.channels.BodyPoint` the point was
        made from.
        """
        for p in self.points:
            if p.point.name == name or p.point.place == name:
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

    def __repr__(self) -> str:
        return (f"<SpeedSweep {self.reports[0].method if self.reports else ''}: "
                f"{len(self.reports)} speeds {self.speeds.min():g}-{self.speeds.max():g} m/s>"
                if self.reports else "<SpeedSweep: no speeds>")

    def values(self, point: Any, field: str = "a_w", axis: str = "z") -> np.ndarray:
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
    T = nonnegative("duration", duration, unit="s")
    return float(_VDV_GAUSSIAN * float(a_w) * T ** 0.25)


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


def nonnegative(where: str, value, *, unit: str) -> float:
    """`value` as a finite float >= 0: ``settle: must be a finite number >= 0 (s), got -1``."""
    try:
        v = float(value)
    except (TypeError, ValueError):
        raise InputError(f"{where}: must be a number >= 0 ({unit}), got {value!r}") from None
    if not (math.isfinite(v) and v >= 0):
        raise InputError(f"{where}: must be a finite number >= 0 ({unit}), got {value!r}")
    return v


def point_figures(point: ComfortPoint, values: dict, units: dict) -> PointComfort:
    """A point's figures from ``values[name]`` (AxisComfort fields) and ``units[name]``."""
    axes = []
    for axis, ch in zip(point.axes, point.channels, strict=True):
        fac = COMFORT_FACTORS[point.position][axis]
        name = str(ch)
        axes.append(AxisComfort(axis=axis, channel=name, unit=units[name],
                                weighting=fac.weighting, factor=fac.k, **values[name]))
    a_v = vibration_total_value({a.axis: a.a_w for a in axes}, point=point.position).a_v
    return PointComfort(point=point, axes=tuple(axes), a_v=a_v, reactions=comfort_reactions(a_v))


def channel_units(system, vehicle, channels) -> dict[str, str]:
    """The unit of each channel by its name."""
    from ..dynamics.channels import channel_matrices

    cm = channel_matrices(system, vehicle, list(channels))
    return dict(zip(cm.names, cm.units, strict=True))


def report_vehicle(system, vehicle):
    """The vehicle given, else the one `system` was built from; checked to fit `system`."""
    if system is None:
        if vehicle is None:
            raise InputError("comfort: give vehicle=..., the vehicle to assemble when system "
                             "is None")
        return vehicle
    return vehicle_of(system, vehicle, where="comfort")


def report_system(system, vehicle):
    """`system` made numeric, or the vehicle's formal assembly when it is None."""
    if system is None:
        from ..derive.assembly import assemble

        system = assemble(vehicle)
    if getattr(system, "symbolic", False):
        system = system.numeric()
    return system


def statistical_errors(Be: float, T: float) -> dict[str, float]:
    """``B_e`` and the Gaussian relative errors of a_w and VDV over T (module docstring)."""
    if not (math.isfinite(Be) and Be > 0):
        return dict(bandwidth_hz=math.nan, a_w_rel_std=math.nan, vdv_rel_std=math.nan)
    root = math.sqrt(Be * T)
    return dict(bandwidth_hz=Be, a_w_rel_std=0.5 / root,
                vdv_rel_std=0.25 * math.sqrt(48.0 / 9.0) / root)


