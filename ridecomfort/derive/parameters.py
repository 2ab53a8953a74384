"""The parameters of a vehicle, as numbers or as the symbols of CONTRACT.md section 6.

This is the description seen element by element (body, axle, added mass,
mount), with the derived per-wheel rates of section 3 already applied: it is
what both derivations start from, and it holds no matrix entry.

Symbolic mode keeps the file's topology and replaces every parameter by a
plain sympy symbol (no assumptions, so ``sympy.Symbol("c1")`` compares equal):

============================  =========================================
parameter                     symbol
============================  =========================================
body mass, inertias           ``M``, ``Ix``, ``Iy``
axle j position               ``a{j}`` when x >= 0, ``-a{j}`` when x < 0
axle j half track             ``b{j}``
wheel-rate spring             ``c{j}`` (reduced model: c_Σ of eq. 1)
wheel-rate damper             ``k{j}``
tire stiffness, damping       ``cg{j}``, ``kg{j}``
unsprung mass per wheel       ``mu{j}``
added mass i                  ``m{i}``, ``Ixa{i}``, ``Iya{i}``
its position (signed)         ``eX{i}``, ``eY{i}``
one-point spring, damper      ``cc{i}``, ``bc{i}``
mount k of mass i             ``dx{i}_{k}``, ``dy{i}_{k}``, ``cc{i}_{k}``, ``bc{i}_{k}``
============================  =========================================

``j`` is the axle's ``number`` (its position in the list unless the file sets
it).  A damping of 0 means no damper: it stays 0, not a symbol.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

from ..model.vehicle import Vehicle

__all__ = ["Parameters", "AxleParameters", "AddedParameters", "MountParameters", "parameters"]


@dataclass(frozen=True)
class AxleParameters:
    """One axle's values, per wheel: numbers (SI) or sympy expressions.

    Attributes
    ----------
    x : signed position, m.  b : half track, m (None in the plane model).
    c, k : wheel-rate spring and damper (reduced model: c_Σ and k_w), N/m, N s/m.
    cg, kg : tire stiffness and damping (unsprung model only, else None).
    mu : unsprung mass per wheel, kg (unsprung model only, else None).
    """

    x: Any
    b: Any
    c: Any
    k: Any
    cg: Any
    kg: Any
    mu: Any


@dataclass(frozen=True)
class MountParameters:
    """One mount: offsets dx, dy (m), spring cc (N/m), damper bc (N s/m)."""

    dx: Any
    dy: Any
    cc: Any
    bc: Any


@dataclass(frozen=True)
class AddedParameters:
    """One added mass: kind, m (kg), Ixa, Iya (kg m²), eX, eY (m), cc, bc, mounts."""

    kind: str
    m: Any
    Ixa: Any
    Iya: Any
    eX: Any
    eY: Any
    cc: Any
    bc: Any
    mounts: tuple[MountParameters, ...]


@dataclass(frozen=True)
class Parameters:
    """All of a vehicle's parameters.

    Attributes
    ----------
    M, Ix, Iy : body mass (kg) and inertias (kg m²); Ix None in the plane model.
    axles : tuple of AxleParameters
    added : tuple of AddedParameters
    spatial, unsprung : bool
    values : dict of sympy.Symbol to float
        The vehicle's number for each symbol (empty in numeric mode).
    """

    M: Any
    Ix: Any
    Iy: Any
    axles: tuple[AxleParameters, ...]
    added: tuple[AddedParameters, ...]
    spatial: bool
    unsprung: bool
    symbolic: bool
    values: dict = field(default_factory=dict)


def parameters(vehicle: Vehicle, *, symbolic: bool = False) -> Parameters:
    """The vehicle's parameters, as numbers or as the symbols of CONTRACT.md section 6.

    Parameters
    ----------
    vehicle : Vehicle
    symbolic : bool, optional
        Replace every parameter by its symbol (default False: floats).

    Returns
    -------
    Parameters
    """
    spatial, unsprung = vehicle.spatial, vehicle.unsprung
    values: dict = {}
    if symbolic:
        import sympy

        def sym(name: str, value: float, sign: float = 1.0):
            s = sympy.Symbol(name)
            values[s] = value
            return -s if sign < 0 else s

        def opt(name: str, value: float):
            return sym(name, value) if value != 0 else 0
    else:
        def sym(name: str, value: float, sign: float = 1.0):
            return -value if sign < 0 else value

        def opt(name: str, value: float):
            return value

    body = vehicle.body
    M = sym("M", body.mass)
    Ix = sym("Ix", body.roll_inertia) if spatial else None
    Iy = sym("Iy", body.pitch_inertia)

    axles = []
    for a in vehicle.axles:
        j = a.number
        x = sym(f"a{j}", abs(a.x), -1.0) if a.x < 0 else sym(f"a{j}", a.x)
        b = sym(f"b{j}", a.half_track) if spatial else None
        c = sym(f"c{j}", a.wheel_spring if unsprung else a.series_spring)
        k = opt(f"k{j}", a.wheel_damper)
        cg = sym(f"cg{j}", a.tire) if unsprung else None
        kg = opt(f"kg{j}", a.tire_damping) if unsprung else None
        mu = sym(f"mu{j}", a.unsprung_mass) if unsprung else None
        axles.append(AxleParameters(x, b, c, k, cg, kg, mu))

    added = []
    for i, am in enumerate(vehicle.added_masses, start=1):
        m = sym(f"m{i}", am.mass)
        eX = sym(f"eX{i}", am.x)
        eY = sym(f"eY{i}", am.y) if spatial else None
        if am.kind == "one_point":
            added.append(AddedParameters(am.kind, m, None, None, eX, eY,
                                         sym(f"cc{i}", am.spring), opt(f"bc{i}", am.damper), ()))
            continue
        Ixa = sym(f"Ixa{i}", am.roll_inertia) if spatial else None
        Iya = sym(f"Iya{i}", am.pitch_inertia)
        mounts = tuple(
            MountParameters(
                sym(f"dx{i}_{k}", mt.dx),
                sym(f"dy{i}_{k}", mt.dy) if spatial else None,
                sym(f"cc{i}_{k}", mt.spring),
                opt(f"bc{i}_{k}", mt.damper),
            )
            for k, mt in enumerate(am.mounts, start=1)
        )
        added.append(AddedParameters(am.kind, m, Ixa, Iya, eX, eY, None, None, mounts))

    return Parameters(M, Ix, Iy, tuple(axles), tuple(added), spatial, unsprung, symbolic, values)
