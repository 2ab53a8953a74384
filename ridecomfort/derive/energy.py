"""The energy side: T, Pi, R written from the vehicle's physical elements, then Lagrange.

This side shares only the vehicle description with the formal block
assembly: the numbers as the file gives them (a spring at its own axis, its
lever ratio, the tire, the positions; :mod:`ridecomfort.model.vehicle`), in
symbolic mode renamed by :mod:`ridecomfort.model.symbols`.  It computes no
rate and writes no matrix entry: each element is written as it is built, and
:func:`lagrange.derive` applies Lagrange's equation

    d/dt(dT/dq') - dT/dq + dPi/dq + dR/dq' = 0

to the sum of their energies (CONTRACT.md section 5).

Kinematics.  A point at (x, y) of a rigid body with bounce z, roll phi and
pitch theta rises by ``w = z - y*phi + x*theta`` (C-2; plane model
``z + x*theta``).  With ``kinematics="exact"`` the body is turned by true
rotations, roll about x and then pitch about y, so the point rises by
``w = z + x sin(theta) - y sin(phi) cos(theta)``, and the equations are the
linearisation (:func:`lagrange.linearize`) about the rest state, which must
give the same matrices (a test).

Elements (:class:`Element`), each with its energy:

- a mass: ``T = 1/2 m z'^2`` (+ ``1/2 I phi'^2 + 1/2 I theta'^2``) and its
  weight ``Pi = m g z`` (z of its CG; g from the file, 0 for none);
- a one-point added mass's spring from its CG to the body point below,
  ``Pi = 1/2 cc (w - z_i)^2``, ``R = 1/2 bc (w' - z_i')^2``; a mount of a
  multi-point mass between its own point and the body point under it
  (each written as its compression: positive when the mass moves down);
- a suspension spring on the lever of the paper's Fig. 3b: an arm pivoted on
  the body at the wheel's body point, the wheel at length L along it, the
  spring at l.  A wheel travel u = z_w - w turns the arm by u/L (small
  angles), so the spring, at l, is compressed by ``(l/L) u``:
  ``Pi = 1/2 c_r ((l/L)(z_w - w))^2``; the damper at its own l_k likewise,
  ``R = 1/2 k_r ((l_k/L)(z_w' - w'))^2``.  The rate at the wheel is not
  written anywhere: it is the coefficient Lagrange's equation finds;
- the tire between the wheel and the road, ``Pi = 1/2 c_g (z_w - h)^2``,
  ``R = 1/2 k_g (z_w' - h')^2``;
- reduced model (no unsprung masses): the same lever spring between the body
  point and a wheel node y that has no mass and no damper, and the tire from
  y to the road, ``Pi = 1/2 c_r ((l/L)(y - w))^2 + 1/2 c_g (y - h)^2``; the
  node is eliminated by static condensation (``massless`` in
  :func:`lagrange.derive`), which is where the paper's eq. (1) comes from.
  The damper acts from the body point, through its lever, straight to the
  road, ``R = 1/2 k_r ((l_k/L)(h' - w'))^2``, as in the paper's model; a
  rigid tire (``tire = inf``) puts the node on the road:
  ``Pi = 1/2 c_r ((l/L)(h - w))^2``.

A wheel of axle j sits at x_j and, in the spatial model, at y = +b_j (left)
and y = -b_j (right), y pointing to the left (CONTRACT.md section 2).
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any, NamedTuple

from ..model.symbols import symbolic_vehicle
from ..model.system import MATRIX_NAMES, LinearSystem
from ..model.vehicle import Vehicle

__all__ = ["Element", "Energies", "energies", "derive_system", "equations", "KINEMATICS"]

#: How body points move: small angles (C-2), or true rotations linearised.
KINEMATICS = ("small", "exact")


class Element(NamedTuple):
    """One physical element and what it contributes to the energies.

    Attributes
    ----------
    label : str
        Where it is: ``"axle 2 left suspension spring"``, ``"tire w2L"``, ...
    kind : {"spring", "damper"}
    wheel : str or None
        The wheel it belongs to (``"w2L"``), for tires and suspension elements.
    role : str
        ``"suspension"``, ``"tire"``, ``"seat"`` (a one-point mass's spring),
        ``"mount"``, ``"anti-roll"`` (a bar: rate in N m/rad, its twist in rad).
    rate : number or sympy expression
        Its stiffness (N/m) or damping (N s/m) at its own axis.
    deflection : sympy expression or lagrange jet
        Its compression (spring) or compression rate (damper) in the state
        variables, positive when it shortens: Pi gets ``1/2 rate deflection**2``.
        A sympy expression (symbolic) or a jet of :mod:`lagrange` (numeric);
        :meth:`at` evaluates either.
    """

    label: str
    kind: str
    wheel: str | None
    role: str
    rate: Any
    deflection: Any

    def at(self, values: Mapping[Any, float]) -> float:
        """The compression at a state: ``values`` maps the variables (the Energies'
        ``q``, ``h``, ...) to numbers; variables not given are 0 in the numeric
        algebra and must all be given in the symbolic one.  Exact for the linear
        deflections of a small-angle model."""
        d = self.deflection
        if isinstance(d, int | float):
            return float(d)
        if hasattr(d, "xreplace"):                           # sympy
            return float(d.xreplace(dict(values)))
        by_id = {x.id: val for x, val in values.items()}     # a lagrange jet
        return d.c + sum(g * by_id.get(k, 0.0) for k, g in d.g.items())


@dataclass(frozen=True)
class Energies:
    """A vehicle's energies and the variables they are written in.

    Attributes
    ----------
    T : sympy expression, J
        Kinetic energy, in the rates ``qdot``.
    Pi : sympy expression, J
        Potential energy of the springs, tires and weights, in ``q`` and ``h``.
    R : sympy expression, W
        Rayleigh dissipation function (half the dissipated power), in ``qdot``
        and ``hdot``.
    q, qdot : tuple of sympy.Symbol
        Coordinates named as the vehicle's DOF (``body.z``, ...), CONTRACT.md
        section 4 order, then the massless wheel nodes of a reduced model
        (``w1L.z``, ...), and their rates (``body.z'``, ...).
    h, hdot : tuple of sympy.Symbol
        Road heights under the wheels (``h1L``, ...) and their rates.
    massless : tuple of sympy.Symbol
        The wheel nodes of a reduced model with finite tires (eliminated).
    elements : tuple of Element
        The springs and dampers the energies are made of (``Pi`` and ``R``
        are their sums, plus the weights).
    values : dict of sympy.Symbol to float
        The vehicle's number for each parameter symbol (empty when numeric).
    kinematics : str
        ``"small"`` or ``"exact"`` (module docstring).
    """

    T: Any
    Pi: Any
    R: Any
    q: tuple
    qdot: tuple
    h: tuple
    hdot: tuple
    massless: tuple = ()
    elements: tuple[Element, ...] = ()
    values: dict = field(default_factory=dict, repr=False)
    kinematics: str = "small"


def energies(vehicle: Vehicle, *, symbolic: bool = False, kinematics: str = "small") -> Energies:
    """T, Pi and R of a vehicle, written from its elements (module docstring).

    One writer for both algebras of :mod:`lagrange`: with ``symbolic`` the
    variables are sympy Symbols and the parameters the description's symbols
    (:mod:`ridecomfort.model.symbols`); without, the variables are
    :mod:`lagrange`'s numeric variables (second-order jets, no sympy) and the
    parameters the file's numbers.

    Parameters
    ----------
    vehicle : Vehicle
    symbolic : bool, optional
        Write the numbers of the file as the description's symbols
        (default False: numbers, SI units).
    kinematics : {"small", "exact"}, optional
        Body points by the small-angle rule C-2 (default), or by true
        rotations (to be linearised; :func:`derive_system` does it).

    Returns
    -------
    Energies
    """
    from lagrange import NUMERIC, SYMBOLIC

    from ..exceptions import InputError

    if kinematics not in KINEMATICS:
        raise InputError(f"kinematics: expected one of {', '.join(KINEMATICS)}, "
                         f"got {kinematics!r}")
    if symbolic:
        ns = SYMBOLIC
        v, values = symbolic_vehicle(vehicle)
    else:
        ns, v, values = NUMERIC, vehicle, {}
    half = ns.half
    spatial = v.model == "spatial"
    exact = kinematics == "exact"
    nodes = [] if v.unsprung else [
        f"w{j}{side}.z" for j, a in enumerate(v.axles, start=1)
        for side in (("L", "R") if spatial else ("",)) if not _rigid(a.tire)]
    names = list(vehicle.dof) + nodes
    q = ns.variables(names)
    qdot = ns.variables([f"{n}'" for n in names])
    h = ns.variables(vehicle.inputs)
    hdot = ns.variables([f"{n}'" for n in vehicle.inputs])
    pos = dict(zip(names, q, strict=True))
    vel = dict(zip(names, qdot, strict=True))
    road_of = dict(zip(vehicle.inputs, zip(h, hdot, strict=True), strict=True))
    T: list = []
    Pi: list = []
    R: list = []
    elements: list[Element] = []

    def point(body: str, x: Any, y: Any) -> tuple[Any, Any]:
        """Rise of the point (x, y) of a rigid body, and its rate (C-2, or exact).

        A one-point added mass has no rotation: every point of it rises with its z.
        """
        z, zd = pos[f"{body}.z"], vel[f"{body}.z"]
        if f"{body}.pitch" not in pos:
            return z, zd
        th, thd = pos[f"{body}.pitch"], vel[f"{body}.pitch"]
        if not spatial:
            if not exact:
                return z + x * th, zd + x * thd
            return z + x * ns.sin(th), zd + x * ns.cos(th) * thd
        ph, phd = pos[f"{body}.roll"], vel[f"{body}.roll"]
        if not exact:
            return z - y * ph + x * th, zd - y * phd + x * thd
        s_th, c_th, s_ph, c_ph = ns.sin(th), ns.cos(th), ns.sin(ph), ns.cos(ph)
        rise = z + x * s_th - y * s_ph * c_th
        rate = zd + x * c_th * thd - y * c_ph * c_th * phd + y * s_ph * s_th * thd
        return rise, rate

    def beam(axle: str, y: Any) -> tuple[Any, Any]:
        """Rise of the point at y of a solid axle's beam (bounce z_a, roll phi_a), and its rate."""
        z, zd = pos[f"{axle}.z"], vel[f"{axle}.z"]
        ph, phd = pos[f"{axle}.roll"], vel[f"{axle}.roll"]
        if not exact:
            return z - y * ph, zd - y * phd
        return z - y * ns.sin(ph), zd - y * ns.cos(ph) * phd

    def mass(dof: str, m: Any, roll: Any = None, pitch: Any = None) -> None:
        T.append(half * m * vel[f"{dof}.z"] ** 2)
        if roll is not None and spatial:
            T.append(half * roll * vel[f"{dof}.roll"] ** 2)
        if pitch is not None:
            T.append(half * pitch * vel[f"{dof}.pitch"] ** 2)
        if v.gravity != 0:
            Pi.append(v.gravity * m * pos[f"{dof}.z"])      # its weight: m g z of its CG

    def spring(label: str, role: str, wheel: str | None, c: Any, d: Any) -> None:
        Pi.append(half * c * d**2)
        elements.append(Element(label, "spring", wheel, role, c, d))

    def damper(label: str, role: str, wheel: str | None, k: Any, dv: Any) -> None:
        if k == 0:
            return                                           # no damper
        R.append(half * k * dv**2)
        elements.append(Element(label, "damper", wheel, role, k, dv))

    def solid_axle(j: int, ax: Any) -> None:
        """A beam with bounce and roll: springs and dampers at ±s, tires at ±b, its bar."""
        axle = f"axle{j}"
        T.append(half * ax.axle_mass * vel[f"{axle}.z"] ** 2)
        T.append(half * ax.axle_roll_inertia * vel[f"{axle}.roll"] ** 2)
        if v.gravity != 0:
            Pi.append(v.gravity * ax.axle_mass * pos[f"{axle}.z"])
        for side, sign in (("L", 1), ("R", -1)):
            where, wheel = f"axle {j} {'left' if sign > 0 else 'right'}", f"w{j}{side}"
            s, b = sign * ax.spring_half_track, sign * ax.half_track
            w, wd = point("body", ax.x, s)
            u, ud = beam(axle, s)
            spring(f"{where} suspension spring", "suspension", wheel, ax.spring,
                   ax.lever_ratio * (u - w))
            damper(f"{where} suspension damper", "suspension", wheel, ax.damper,
                   ax.damper_lever_ratio * (ud - wd))
            road, road_d = road_of[f"h{j}{side}"]
            t, td = beam(axle, b)
            spring(f"{where} tire", "tire", wheel, ax.tire, road - t)
            damper(f"{where} tire damping", "tire", wheel, ax.tire_damping, road_d - td)
        if ax.anti_roll != 0:
            # on a beam the bar's links sit on the beam: it resists the relative roll
            twist = pos["body.roll"] - pos[f"{axle}.roll"]
            spring(f"axle {j} anti-roll bar", "anti-roll", None, ax.anti_roll,
                   ax.anti_roll_lever_ratio * twist)

    mass("body", v.body.mass, v.body.roll_inertia, v.body.pitch_inertia)

    carriers = vehicle.carriers
    for i, am in enumerate(v.added_masses, start=1):
        a = f"a{i}"
        # its carrier: the body, or the added mass it stands on (x, y from that one's CG)
        on = "body" if carriers[i - 1] is None else f"a{carriers[i - 1] + 1}"
        what = "" if on == "body" else f" (on added mass {carriers[i - 1] + 1})"
        if am.kind == "one_point":
            mass(a, am.mass)
            w, wd = point(on, am.x, am.y)
            # the mass sits on its spring: compressed when it moves down relative to the carrier
            spring(f"added mass {i} spring{what}", "seat", None, am.spring, w - pos[f"{a}.z"])
            damper(f"added mass {i} damper{what}", "seat", None, am.damper,
                   wd - vel[f"{a}.z"])
            continue
        mass(a, am.mass, am.roll_inertia, am.pitch_inertia)
        for k, mt in enumerate(am.mounts, start=1):
            own, own_d = point(a, mt.dx, mt.dy)
            bx, by = am.x + mt.dx, (am.y + mt.dy) if spatial else None
            w, wd = point(on, bx, by)
            spring(f"added mass {i} mount {k} spring{what}", "mount", None, mt.spring, w - own)
            damper(f"added mass {i} mount {k} damper{what}", "mount", None, mt.damper,
                   wd - own_d)

    for j, ax in enumerate(v.axles, start=1):
        if ax.solid:
            solid_axle(j, ax)
            continue
        sides = (("L", ax.half_track), ("R", -ax.half_track)) if spatial else (("", None),)
        travel = {}
        for side, y in sides:
            wheel = f"w{j}{side}"
            where = f"axle {j}" + {"L": " left", "R": " right", "": ""}[side]
            road, road_d = road_of[f"h{j}{side}"]
            w, wd = point("body", ax.x, y)
            if v.unsprung:
                zw, zwd = pos[f"{wheel}.z"], vel[f"{wheel}.z"]
                mass(wheel, ax.unsprung_mass)
                # the lever of Fig. 3b: the spring at l sees (l/L) of the wheel travel
                spring(f"{where} suspension spring", "suspension", wheel, ax.spring,
                       ax.lever_ratio * (zw - w))
                damper(f"{where} suspension damper", "suspension", wheel, ax.damper,
                       ax.damper_lever_ratio * (zwd - wd))
                spring(f"{where} tire", "tire", wheel, ax.tire, road - zw)
                damper(f"{where} tire damping", "tire", wheel, ax.tire_damping, road_d - zwd)
                travel[side] = zw - w
                continue
            # reduced model: a massless wheel node y between the spring's lever and the tire
            node = road if _rigid(ax.tire) else pos[f"{wheel}.z"]
            spring(f"{where} suspension spring", "suspension", wheel, ax.spring,
                   ax.lever_ratio * (node - w))
            if not _rigid(ax.tire):
                spring(f"{where} tire", "tire", wheel, ax.tire, road - node)
            damper(f"{where} suspension damper", "suspension", wheel, ax.damper,
                   ax.damper_lever_ratio * (road_d - wd))
            travel[side] = road - w                # the bar acts body to road here
        if spatial and ax.anti_roll != 0:
            # the bar is twisted by the difference of the two wheels' travels over the track
            twist = (travel["L"] - travel["R"]) / (2 * ax.half_track)
            spring(f"axle {j} anti-roll bar", "anti-roll", None, ax.anti_roll,
                   ax.anti_roll_lever_ratio * twist)

    massless = tuple(pos[n] for n in nodes)
    return Energies(ns.sum(T), ns.sum(Pi), ns.sum(R), q, qdot, h, hdot, massless,
                    tuple(elements), dict(values), kinematics)


def _rigid(tire: Any) -> bool:
    return isinstance(tire, float) and math.isinf(tire)


def _eom(E: Energies):
    """The linear equations of the energies (linearised for exact kinematics)."""
    from lagrange import derive, linearize

    how = linearize if E.kinematics == "exact" else derive
    return how(E.T, E.Pi, E.R, E.q, E.qdot, h=E.h, hdot=E.hdot, massless=E.massless or None)


def derive_system(vehicle: Vehicle, *, symbolic: bool = False,
                  kinematics: str = "small") -> LinearSystem:
    """``M q'' + B q' + C q = F + Kh h + Bh h'`` of a vehicle from its energies (Lagrange).

    Parameters
    ----------
    vehicle : Vehicle
    symbolic : bool, optional
        Entries in the description's symbols (sympy ImmutableMatrix) instead
        of numbers (float ndarray, SI units; no sympy).  Default False.
    kinematics : {"small", "exact"}, optional
        Body points by C-2, or by true rotations linearised (module docstring).

    Returns
    -------
    LinearSystem
        ``method="lagrange"``, DOF and inputs in CONTRACT.md section 4 order;
        ``values`` maps each symbol to the vehicle's number (symbolic only).
    """
    E = energies(vehicle, symbolic=symbolic, kinematics=kinematics)
    eom = _eom(E)
    mats = {name: getattr(eom, name) for name in (*MATRIX_NAMES, "F")}
    if not symbolic:
        mats["F"] = mats["F"].reshape(-1)
    return LinearSystem(**mats, dof=vehicle.dof, inputs=vehicle.inputs, n=vehicle.n,
                        p=vehicle.p, m=vehicle.m, method="lagrange", values=E.values,
                        vehicle=vehicle)


def equations(vehicle: Vehicle, *, symbolic: bool = True) -> tuple:
    """The differential equations of motion, one ``sympy.Eq`` per DOF, in DOF order.

    Each reads ``sum_j (M_ij q_j'' + B_ij q_j' + C_ij q_j) = F_i + sum_k (Kh_ik h_k +
    Bh_ik h_k')`` with the coordinates and road heights as functions of time
    ``t`` named as the vehicle's DOF and inputs (``body.z(t)``, ``h1L(t)``, ...).

    Parameters
    ----------
    vehicle : Vehicle
    symbolic : bool, optional
        Coefficients in the description's symbols (default True) or numbers.

    Returns
    -------
    tuple of sympy.Eq, length vehicle.n + vehicle.p + vehicle.m
    """
    return _eom(energies(vehicle, symbolic=symbolic)).equations()
