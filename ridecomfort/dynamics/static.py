"""The static state: the equilibrium under the weights, ``C q_s = F`` (h = 0).

Every motion the other modules compute is a deviation from this state; here
is the state itself: the static deflection of every coordinate, the force in
every spring, mount and tire, and the static wheel loads.

Wheel loads.  The road carries, under wheel k, ``N_k = dPi/dh_k`` at the
static state (the compression of the tire, or in the reduced model of the
element the wheel stands on).  With Pi's quadratic form this is
``N = -Kh^T q_s`` (h = 0).  Two balances follow from the physics and are
checked, not assumed: a uniform lift of the road by 1 m moves the whole
vehicle rigidly by 1 m (``C u = Kh 1``), so ``sum N_k = -u^T F``, the total
weight; a rigid pitch (roll) gives the moment balance about the body CG,
``sum x_k N_k = sum x_m m g`` (``sum y_k N_k = sum y_m m g``).  A negative
wheel load means the linear model holds that wheel down (the CG outside the
support, or a spring too soft for its share of the weight): it is reported.

Element forces.  Each spring, mount and tire of the energy side
(:func:`ridecomfort.derive.energy.energies`) at the static state, with the
massless wheel nodes of a reduced model from the recovery map of the
condensation: the force is ``rate * compression`` at the element's own axis
(N; compression positive), the compression in m.
"""

from __future__ import annotations

import warnings
from dataclasses import dataclass
from typing import Any

import numpy as np

from ..exceptions import ComputationError, LiftOffWarning
from ..model.vehicle import Vehicle

__all__ = ["ElementForce", "StaticState", "static_state"]


@dataclass(frozen=True)
class ElementForce:
    """One spring's (mount's, tire's) static state.

    Attributes
    ----------
    label : str
        ``"axle 1 left suspension spring"``, ``"axle 1 left tire"``, ...
    role : {"suspension", "tire", "seat", "mount", "anti-roll"}
    wheel : str or None
    compression : float, m (an anti-roll bar: its twist, rad)
        At the element's own axis, positive when shortened.
    force : float, N (an anti-roll bar: its moment, N m)
        ``rate * compression``, positive in compression.
    """

    label: str
    role: str
    wheel: str | None
    compression: float
    force: float

    def to_dict(self) -> dict[str, Any]:
        return {"label": self.label, "role": self.role, "wheel": self.wheel,
                "compression_m": self.compression, "force_N": self.force}


@dataclass(frozen=True)
class StaticState:
    """A vehicle at rest under its weight on a level road.

    Attributes
    ----------
    vehicle : Vehicle
    deflection : dict of str to float
        ``q_s`` per coordinate (m, rad), positive up (and by C-2's signs).
    wheel_loads : dict of str to float
        Per wheel (``w1L``, ...), N, positive when the road pushes up.
    total_weight : float, N
        Of every mass in the model (unsprung masses included when modelled).
    element_forces : tuple of ElementForce
    balance : dict of str to float
        Relative residuals of the checks of the module docstring:
        ``"force"`` (sum of loads against the weight), ``"pitch moment"``,
        ``"roll moment"`` (spatial).
    """

    vehicle: Vehicle
    deflection: dict[str, float]
    wheel_loads: dict[str, float]
    total_weight: float
    element_forces: tuple[ElementForce, ...]
    balance: dict[str, float]

    @property
    def negative_loads(self) -> tuple[str, ...]:
        """The wheels whose static load is below zero."""
        return tuple(w for w, n in self.wheel_loads.items() if n < 0)

    @property
    def sag(self) -> float:
        """Static deflection of the body CG, m (negative: down)."""
        return self.deflection["body.z"]

    def to_dict(self) -> dict[str, Any]:
        """The JSON object of ``ridecomfort static --format json``."""
        return {"vehicle": self.vehicle.name, "total_weight": self.total_weight,
                "wheel_loads": dict(self.wheel_loads),
                "wheel_load_shares": {w: n / self.total_weight for w, n in
                                      self.wheel_loads.items()} if self.total_weight else {},
                "negative_loads": list(self.negative_loads),
                "deflection": dict(self.deflection),
                "element_forces": [e.to_dict() for e in self.element_forces],
                "balance": dict(self.balance)}


def static_state(vehicle: Vehicle, *, warn: bool = True) -> StaticState:
    """The static equilibrium of a vehicle under its weight (module docstring).

    Parameters
    ----------
    vehicle : Vehicle
    warn : bool, optional
        Issue a :class:`~ridecomfort.exceptions.LiftOffWarning` for a negative
        static wheel load (default True).

    Returns
    -------
    StaticState

    Raises
    ------
    ComputationError
        The stiffness matrix is singular (cannot happen for a valid
        description) or a result is not finite.
    """
    from lagrange import derive

    from ..derive.energy import energies

    E = energies(vehicle)
    eom = derive(E.T, E.Pi, E.R, E.q, E.qdot, h=E.h, hdot=E.hdot, massless=E.massless or None)
    C, Kh = np.asarray(eom.C, dtype=float), np.asarray(eom.Kh, dtype=float)
    F = np.asarray(eom.F, dtype=float).reshape(-1)
    try:
        qs = np.linalg.solve(C, F)
    except np.linalg.LinAlgError:
        raise ComputationError("static: the stiffness matrix is singular; please report this "
                               "with the vehicle file") from None
    kept = tuple(eom.q)
    at: dict[Any, float] = dict(zip(kept, qs.tolist(), strict=True))
    if E.massless:
        ys = np.asarray(eom.recovery(list(qs)), dtype=float).reshape(-1)
        at.update(zip(E.massless, ys.tolist(), strict=True))
    at.update({s: 0.0 for s in E.h})
    loads = -Kh.T @ qs
    wheels = [name[1:] for name in vehicle.inputs]
    wheel_loads = {f"w{w}": float(n) for w, n in zip(wheels, loads, strict=True)}

    forces = []
    for el in E.elements:
        if el.kind != "spring":
            continue
        d = el.at(at)
        forces.append(ElementForce(el.label, el.role, el.wheel, d, float(el.rate) * d))

    weight, x_moment, y_moment = _weights(vehicle)
    xs = np.array([a.x for a in vehicle.axles for _ in range(2 if vehicle.spatial else 1)])
    ys_w = np.array([s * a.half_track for a in vehicle.axles for s in (1.0, -1.0)]) \
        if vehicle.spatial else np.zeros(len(xs))
    scale = max(weight, np.abs(loads).max(initial=0.0), 1e-300)
    length = max(np.abs(xs).max(initial=0.0), 1.0)
    balance = {"force": abs(loads.sum() - weight) / scale,
               "pitch moment": abs(xs @ loads - x_moment) / (scale * length)}
    if vehicle.spatial:
        balance["roll moment"] = abs(ys_w @ loads - y_moment) / (scale * length)
    values = np.concatenate([qs, loads, [f.force for f in forces]])
    if not np.all(np.isfinite(values)):
        raise ComputationError("static: a result is not finite; please report this with the "
                               "vehicle file")
    state = StaticState(vehicle, dict(zip(vehicle.dof, qs.tolist(), strict=True)), wheel_loads,
                        weight, tuple(forces), balance)
    if warn and state.negative_loads:
        warnings.warn(LiftOffWarning(
            f"static: negative wheel load at {', '.join(state.negative_loads)} (the CG is "
            f"outside the support, or a spring is too soft for its share): the linear model "
            f"holds {'these wheels' if len(state.negative_loads) > 1 else 'this wheel'} down"),
            stacklevel=2)
    return state


def _weights(vehicle: Vehicle) -> tuple[float, float, float]:
    """Total weight (N) of the masses in the model, and its moments x m g, y m g about the CG.

    A mass carried by another has its position from its carrier's CG, so the
    positions are summed along the chain of carriers.  A one-point mass moves
    as a point and takes no moment: what it carries loads it at its own point
    (the description requires x = y = 0 there), so the weight of a mass whose
    chain passes through one-point masses reaches the body at the point of the
    last of them (the nearest the body), and its moment is taken there.
    """
    g = vehicle.gravity
    added = vehicle.added_masses
    parts = [(vehicle.body.mass, 0.0, 0.0)]

    def where(i: int) -> tuple[float, float]:
        """The absolute (x, y) of added mass i's CG."""
        c = vehicle.carriers[i]
        x0, y0 = (0.0, 0.0) if c is None else where(c)
        return x0 + added[i].x, y0 + (added[i].y or 0.0)

    def load_point(i: int) -> tuple[float, float]:
        point, k = where(i), i
        while k is not None:
            if added[k].kind == "one_point":
                point = where(k)
            k = vehicle.carriers[k]
        return point

    parts += [(am.mass, *load_point(i)) for i, am in enumerate(added)]
    if vehicle.unsprung:
        for a in vehicle.axles:
            if a.solid:
                parts.append((a.axle_mass, a.x, 0.0))
                continue
            for y in ((a.half_track, -a.half_track) if vehicle.spatial else (0.0,)):
                parts.append((a.unsprung_mass, a.x, y))
    return (g * sum(m for m, _, _ in parts), g * sum(m * x for m, x, _ in parts),
            g * sum(m * y for m, _, y in parts))
