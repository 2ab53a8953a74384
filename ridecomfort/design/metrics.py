"""What a sweep computes at each point: modes, damped modes, comfort, the static state, peaks.

A metric is a small value (sent to the workers of a cluster with its road and
options) with one protocol, :class:`Metric`: its columns with their units,
read off the vehicle's own values, and :meth:`Metric.evaluate` over a list of
vehicles and their systems (formal assembly).  :data:`METRICS` maps the
names of ``ridecomfort sweep --metric`` to them.  Each uses the library's
own function:

==============  ============================================================  ==========
``modes``       undamped natural frequencies, by mode (tracked)               Hz
``damping``     damped frequency, natural frequency and damping ratio,        Hz, Hz, -
                by mode (tracked)
``a_w``         ISO 2631-1 a_w at the seats (:func:`~ridecomfort.comfort.     m/s²
                comfort_report`, exact frequency domain on an ISO 8608 road)
``static``      wheel loads and the body's static attitude                    N, m, rad
                (:func:`~ridecomfort.dynamics.static.static_state`)
``peak:CH``     largest magnitude and r.m.s. of a channel over the run, and   its unit
                ``lift_off`` (1: a wheel's tire force went below zero, the
                linear model no longer physical there; 0: not)
                (:func:`~ridecomfort.dynamics.simulate.simulate`)
==============  ============================================================  ==========

The modes of many points are computed together by
:func:`ridecomfort.derive.batch.batch_modes` (the vehicles' M, B, C stacked);
a tracked metric returns them by rank together with their mass-weighted
shapes, and :mod:`ridecomfort.design.sweep` gives each mode its name.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np

if TYPE_CHECKING:
    from ..model.system import LinearSystem
    from ..model.vehicle import Vehicle

__all__ = ["Metric", "Modes", "Damping", "Comfort", "Static", "Peak"]


class Metric:
    """The protocol of a sweep's metric.

    Rules for a subclass:

    1. ``name``: the ``--metric`` word; ``tracked``: whether its values are
       per mode (then ``quantities``: (name, unit) per mode, and ``frequency``:
       the index of the one whose equal values make a degenerate group).
    2. :meth:`columns` gives (names, units) from the vehicle's own values
       (untracked metrics; a tracked one's columns are made from its labels).
    3. :meth:`evaluate` gives ``values`` shaped (n_vehicles, n_columns), or
       for a tracked metric (n_vehicles, n_modes, n_quantities) and the
       mass-weighted shapes (n_vehicles, n_dof, n_modes), modes by rank.
    4. It is picklable (sent to the workers of a cluster).
    """

    name = ""
    tracked = False
    quantities: tuple[tuple[str, str], ...] = ()
    #: The quantity whose equal values make modes a degenerate group (tracked).
    frequency = 0

    def columns(self, vehicle: Vehicle,
                system: LinearSystem) -> tuple[tuple[str, ...], tuple[str, ...]]:
        raise NotImplementedError  # pragma: no cover

    def evaluate(self, vehicles: list[Vehicle],
                 systems: list[LinearSystem]) -> tuple[np.ndarray, np.ndarray | None]:
        raise NotImplementedError  # pragma: no cover

    def __str__(self) -> str:
        return self.name


def _stack(systems: list, names: tuple[str, ...]) -> list[np.ndarray]:
    return [np.stack([np.asarray(getattr(s, k), dtype=float) for s in systems]) for k in names]


@dataclass(frozen=True)
class Modes(Metric):
    """Undamped natural frequencies ``C v = w^2 M v``, Hz, by mode."""

    name = "modes"
    tracked = True
    quantities = (("f", "Hz"),)

    def evaluate(self, vehicles: list[Vehicle],
                 systems: list[LinearSystem]) -> tuple[np.ndarray, np.ndarray | None]:
        from ..derive.batch import batch_modes

        M, C = _stack(systems, ("M", "C"))
        bm = batch_modes(M, None, C, damped=False)
        return bm.undamped_hz[:, :, None], bm.shapes


@dataclass(frozen=True)
class Damping(Metric):
    """Damped modes (eigenvalues of -L, paper eq. 3): fd, fn in Hz and the damping ratio."""

    name = "damping"
    tracked = True
    quantities = (("fd", "Hz"), ("fn", "Hz"), ("zeta", ""))
    frequency = 1

    def evaluate(self, vehicles: list[Vehicle],
                 systems: list[LinearSystem]) -> tuple[np.ndarray, np.ndarray | None]:
        from ..derive.batch import batch_modes

        M, B, C = _stack(systems, ("M", "B", "C"))
        bm = batch_modes(M, B, C)
        assert bm.damped_hz is not None and bm.natural_hz is not None \
            and bm.damping_ratio is not None          # given B, batch_modes fills them
        return np.stack([bm.damped_hz, bm.natural_hz, bm.damping_ratio], axis=2), \
            bm.damped_shapes


@dataclass(frozen=True)
class Comfort(Metric):
    """ISO 2631-1 a_w (vertical, Wk) at the seats or given points, m/s².

    Attributes
    ----------
    road : Road
    speed : float, m/s
    points : tuple, optional
        :class:`~ridecomfort.comfort.MassPoint` or
        :class:`~ridecomfort.dynamics.channels.BodyPoint` values (default:
        the report's, the seats).
    method : {"frequency", "time"} or None
        Default: the report's (frequency on an ISO 8608 road).
    """

    road: Any
    speed: float
    points: tuple | None = None
    method: str | None = None
    name = "a_w"

    def _report(self, vehicle, system):
        from ..comfort import comfort_report

        return comfort_report(system, self.road, vehicle=vehicle, speed=self.speed,
                              method=self.method,
                              points=list(self.points) if self.points else None)

    def columns(self, vehicle: Vehicle,
                system: LinearSystem) -> tuple[tuple[str, ...], tuple[str, ...]]:
        r = self._report(vehicle, system)
        return (tuple(f"a_w:{p.point.name}" for p in r.points),
                tuple(p.axis("z").unit for p in r.points))

    def evaluate(self, vehicles: list[Vehicle],
                 systems: list[LinearSystem]) -> tuple[np.ndarray, np.ndarray | None]:
        return np.array([[p.axis("z").a_w for p in self._report(v, s).points]
                         for v, s in zip(vehicles, systems, strict=True)]), None


_ATTITUDE = (("body.z", "m"), ("body.roll", "rad"), ("body.pitch", "rad"))


@dataclass(frozen=True)
class Static(Metric):
    """The static state under gravity: every wheel load (N), the body's sag and attitude."""

    name = "static"

    def columns(self, vehicle: Vehicle,
                system: LinearSystem) -> tuple[tuple[str, ...], tuple[str, ...]]:
        loads = tuple(f"load:w{h[1:]}" for h in vehicle.inputs)
        att = [(f"static:{d}", u) for d, u in _ATTITUDE if d in vehicle.dof]
        return loads + tuple(a for a, _ in att), ("N",) * len(loads) + tuple(u for _, u in att)

    def evaluate(self, vehicles: list[Vehicle],
                 systems: list[LinearSystem]) -> tuple[np.ndarray, np.ndarray | None]:
        from ..dynamics.static import static_state

        rows = []
        for v in vehicles:
            st = static_state(v, warn=False)
            rows.append(list(st.wheel_loads.values())
                        + [st.deflection[d] for d, _ in _ATTITUDE if d in v.dof])
        return np.array(rows, dtype=float), None


@dataclass(frozen=True)
class Peak(Metric):
    """Largest magnitude and r.m.s. of one channel over a simulated run, in its unit.

    A lift-off (:class:`~ridecomfort.exceptions.LiftOffWarning` of the run) is
    a column, ``lift_off`` = 1, not a warning per point.

    Attributes
    ----------
    channel : str
        A channel name (:mod:`ridecomfort.dynamics.channels`): ``body.z:acc``,
        ``w1L:travel``, ``body@x=1.2,y=0.4:acc``, ...
    road : Road
    speed : float, m/s
    duration : float, s
    dt : float, s
    """

    channel: str
    road: Any
    speed: float
    duration: float
    dt: float = 1e-3
    name = "peak"

    def _response(self, vehicle, system):
        """The run, and whether a wheel lifted off in it (its warning caught, not shown)."""
        import warnings

        from ..dynamics.simulate import simulate
        from ..exceptions import LiftOffWarning

        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always", LiftOffWarning)
            resp = simulate(system, self.road, vehicle=vehicle, speed=self.speed,
                            duration=self.duration, dt=self.dt, channels=[self.channel])
        for w in caught:
            if not issubclass(w.category, LiftOffWarning):
                warnings.warn_explicit(w.message, w.category, w.filename, w.lineno)
        return resp, any(issubclass(w.category, LiftOffWarning) for w in caught)

    def columns(self, vehicle: Vehicle,
                system: LinearSystem) -> tuple[tuple[str, ...], tuple[str, ...]]:
        unit = self._response(vehicle, system)[0].units[0]
        return (f"peak:{self.channel}", f"rms:{self.channel}", "lift_off"), (unit, unit, "")

    def evaluate(self, vehicles: list[Vehicle],
                 systems: list[LinearSystem]) -> tuple[np.ndarray, np.ndarray | None]:
        rows = []
        for v, s in zip(vehicles, systems, strict=True):
            resp, lifted = self._response(v, s)
            y = resp.values[0]
            rows.append((float(np.max(np.abs(y))), float(np.sqrt(np.mean(y**2))),
                         float(lifted)))
        return np.array(rows, dtype=float), None
