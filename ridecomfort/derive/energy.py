"""The vehicle's energies T, Pi, R (CONTRACT.md section 5) and the equations they give.

This is the energy side of the cross-check: it shares only the vehicle
description (:mod:`ridecomfort.model.vehicle`, :mod:`ridecomfort.derive.parameters`) with
the formal block assembly, and writes no matrix entry itself.  The energies
are written straight from the physics and handed to :func:`lagrange.derive`,
which applies Lagrange's equation

    d/dt(dT/dq') - dT/dq + dPi/dq + dR/dq' = 0

A body point at (x, y) moves by ``w(x, y) = z - y*roll + x*pitch`` (C-2;
plane model ``z + x*pitch``), an added multi-point mass i by
``w_i(dx, dy) = z_i - dy*roll_i + dx*pitch_i``.  With these:

- T = 1/2 M z'^2 + 1/2 Ix roll'^2 + 1/2 Iy pitch'^2
  + sum 1/2 m_i z_i'^2 (+ 1/2 Ixa_i roll_i'^2 + 1/2 Iya_i pitch_i'^2) + sum 1/2 mu_j zw_j'^2
- one-point mass i at (eX, eY): Pi = 1/2 cc (z_i - w(eX, eY))^2, R = 1/2 bc (z_i' - w'(eX, eY))^2
- multi-point mass i, mount k: Pi = 1/2 cc_k (w_i(dx, dy) - w(eX + dx, eY + dy))^2, R likewise
- wheel at (x_j, +-b_j) with unsprung mass: Pi = 1/2 c (zw - w)^2 + 1/2 cg (zw - h)^2,
  R = 1/2 k (zw' - w')^2 + 1/2 kg (zw' - h')^2
- wheel, reduced model (paper eq. 1, c = c_Sigma): Pi = 1/2 c (w - h)^2, R = 1/2 k (w' - h')^2

Parameters are those of :func:`ridecomfort.derive.parameters.parameters` (lever
ratios and eq. (1) already applied); zero dampers are left out.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

from ..model.system import LinearSystem
from ..model.vehicle import Vehicle
from .parameters import parameters

__all__ = ["Energies", "energies", "derive_system", "equations"]


@dataclass(frozen=True)
class Energies:
    """A vehicle's energies and the variables they are written in.

    Attributes
    ----------
    T : sympy expression, J
        Kinetic energy, in the rates ``qdot``.
    Pi : sympy expression, J
        Potential energy of the springs and tires, in ``q`` and the road heights ``h``.
    R : sympy expression, W
        Rayleigh dissipation function (half the dissipated power), in ``qdot`` and ``hdot``.
    q, qdot : tuple of sympy.Symbol
        Coordinates named as the vehicle's DOF (``body.z``, ...), CONTRACT.md section 4
        order, and their rates (``body.z'``, ...).
    h, hdot : tuple of sympy.Symbol
        Road heights under the wheels (``h1L``, ...) and their rates (``h1L'``, ...).
    values : dict of sympy.Symbol to float
        The vehicle's number for each parameter symbol (empty when numeric).
    """

    T: Any
    Pi: Any
    R: Any
    q: tuple
    qdot: tuple
    h: tuple
    hdot: tuple
    values: dict = field(default_factory=dict, repr=False)


def energies(vehicle: Vehicle, *, symbolic: bool = False) -> Energies:
    """T, Pi and R of a vehicle, written from CONTRACT.md section 5.

    Parameters
    ----------
    vehicle : Vehicle
    symbolic : bool, optional
        Write the parameters as the symbols of CONTRACT.md section 6 (default
        False: numbers, SI units).

    Returns
    -------
    Energies
    """
    import sympy

    P = parameters(vehicle, symbolic=symbolic)
    half = sympy.Rational(1, 2) if symbolic else 0.5
    spatial = P.spatial
    q = tuple(sympy.Symbol(name) for name in vehicle.dof)
    qdot = tuple(sympy.Symbol(f"{name}'") for name in vehicle.dof)
    h = tuple(sympy.Symbol(name) for name in vehicle.inputs)
    hdot = tuple(sympy.Symbol(f"{name}'") for name in vehicle.inputs)
    pos = dict(zip(vehicle.dof, q, strict=True))
    vel = dict(zip(vehicle.dof, qdot, strict=True))
    T: list = []
    Pi: list = []
    R: list = []

    def point(x_of: dict, prefix: str, x: Any, y: Any) -> Any:
        """Vertical motion (or its rate) of the point (x, y) of a rigid body."""
        out = x_of[f"{prefix}.z"] + x * x_of[f"{prefix}.pitch"]
        if spatial:
            out = out - y * x_of[f"{prefix}.roll"]
        return out

    def spring(c: Any, k: Any, d: Any, dv: Any) -> None:
        """A spring c and damper k across a deflection d (rate dv)."""
        Pi.append(half * c * d**2)
        if k != 0:
            R.append(half * k * dv**2)

    T.append(half * P.M * vel["body.z"] ** 2)
    if spatial:
        T.append(half * P.Ix * vel["body.roll"] ** 2)
    T.append(half * P.Iy * vel["body.pitch"] ** 2)

    for i, a in enumerate(P.added, start=1):
        name = f"a{i}"
        T.append(half * a.m * vel[f"{name}.z"] ** 2)
        if a.kind == "one_point":
            spring(a.cc, a.bc,
                   pos[f"{name}.z"] - point(pos, "body", a.eX, a.eY),
                   vel[f"{name}.z"] - point(vel, "body", a.eX, a.eY))
            continue
        if spatial:
            T.append(half * a.Ixa * vel[f"{name}.roll"] ** 2)
        T.append(half * a.Iya * vel[f"{name}.pitch"] ** 2)
        for mt in a.mounts:
            bx = a.eX + mt.dx
            by = a.eY + mt.dy if spatial else None
            spring(mt.cc, mt.bc,
                   point(pos, name, mt.dx, mt.dy) - point(pos, "body", bx, by),
                   point(vel, name, mt.dx, mt.dy) - point(vel, "body", bx, by))

    for j, ax in enumerate(P.axles, start=1):
        sides = (("L", ax.b), ("R", -ax.b)) if spatial else (("", None),)
        for side, y in sides:
            road, road_rate = _road(h, hdot, vehicle, f"h{j}{side}")
            w, wv = point(pos, "body", ax.x, y), point(vel, "body", ax.x, y)
            if not P.unsprung:
                spring(ax.c, ax.k, w - road, wv - road_rate)
                continue
            zw, zwv = pos[f"w{j}{side}.z"], vel[f"w{j}{side}.z"]
            T.append(half * ax.mu * zwv**2)
            spring(ax.c, ax.k, zw - w, zwv - wv)
            spring(ax.cg, ax.kg, zw - road, zwv - road_rate)

    return Energies(sympy.Add(*T), sympy.Add(*Pi), sympy.Add(*R), q, qdot, h, hdot,
                    dict(P.values))


def _road(h: tuple, hdot: tuple, vehicle: Vehicle, name: str) -> tuple:
    """The road height symbol called `name` and its rate."""
    k = vehicle.inputs.index(name)
    return h[k], hdot[k]


def derive_system(vehicle: Vehicle, *, symbolic: bool = False) -> LinearSystem:
    """``M q'' + B q' + C q = Kh h + Bh h'`` of a vehicle from its energies (Lagrange).

    Parameters
    ----------
    vehicle : Vehicle
    symbolic : bool, optional
        Entries in the symbols of CONTRACT.md section 6 (sympy ImmutableMatrix)
        instead of numbers (float ndarray, SI units).  Default False.

    Returns
    -------
    LinearSystem
        ``method="lagrange"``, DOF and inputs in CONTRACT.md section 4 order;
        ``values`` maps each symbol to the vehicle's number (symbolic only).
    """
    import numpy as np

    from lagrange import derive

    E = energies(vehicle, symbolic=symbolic)
    eom = derive(E.T, E.Pi, E.R, E.q, E.qdot, h=E.h, hdot=E.hdot)
    mats = {name: getattr(eom, name) for name in ("M", "B", "C", "Kh", "Bh")}
    if not symbolic:
        mats = {name: np.array(mat.tolist(), dtype=float).reshape(mat.shape)
                for name, mat in mats.items()}
    return LinearSystem(**mats, dof=vehicle.dof, inputs=vehicle.inputs, n=vehicle.n,
                        p=vehicle.p, m=vehicle.m, method="lagrange", values=E.values,
                        vehicle=vehicle)


def equations(vehicle: Vehicle, *, symbolic: bool = True) -> tuple:
    """The differential equations of motion, one ``sympy.Eq`` per DOF, in DOF order.

    Each reads ``sum_j (M_ij q_j'' + B_ij q_j' + C_ij q_j) = sum_k (Kh_ik h_k + Bh_ik h_k')``
    with the coordinates and road heights as functions of time ``t`` named
    as the vehicle's DOF and inputs (``body.z(t)``, ``h1L(t)``, ...).

    Parameters
    ----------
    vehicle : Vehicle
    symbolic : bool, optional
        Coefficients in the symbols of CONTRACT.md section 6 (default True) or numbers.

    Returns
    -------
    tuple of sympy.Eq, length vehicle.n + vehicle.p + vehicle.m
    """
    from lagrange import derive

    E = energies(vehicle, symbolic=symbolic)
    return derive(E.T, E.Pi, E.R, E.q, E.qdot, h=E.h, hdot=E.hdot).equations()
