"""The description in symbols: every number of the file as a sympy Symbol.

A renaming, not a computation: :func:`symbolic_vehicle` returns the same
:class:`~ridecomfort.model.vehicle.Vehicle` with each number the file gives
replaced by a plain symbol (no assumptions), so both derivations can write
their formulas once and run them on numbers or on symbols.  The names
(CONTRACT.md section 6, "the description's symbols"):

=================================  ==========================================
field                              symbol
=================================  ==========================================
body mass, roll and pitch inertia  ``M``, ``Ix``, ``Iy``
axle j: x (signed), half track     ``x{j}``, ``b{j}``
axle j: spring, damper             ``cr{j}``, ``kr{j}`` (at their own axes)
axle j: lever ratios               ``i{j}`` (spring), ``ik{j}`` (damper)
axle j: tire, tire damping         ``cg{j}``, ``kg{j}``
axle j: unsprung mass              ``mu{j}``
axle j: anti-roll bar, its lever   ``ka{j}``, ``ia{j}``
solid axle j: beam mass, inertia   ``mb{j}``, ``Ib{j}``
solid axle j: spring half track    ``s{j}``
added mass i                       ``m{i}``, ``Ixa{i}``, ``Iya{i}``, ``eX{i}``, ``eY{i}``
its spring and damper              ``cc{i}``, ``bc{i}``
mount k of added mass i            ``dx{i}_{k}``, ``dy{i}_{k}``, ``cc{i}_{k}``, ``bc{i}_{k}``
gravity                            ``g``
=================================  ==========================================

``j`` is the axle's ``number``.  Values that mean "no element" stay numbers:
a damping of 0 (no damper), a lever ratio of 1 (no lever), a rigid tire
(``inf``), a gravity of 0, an anti-roll rate of 0 (no bar).  A damper lever
ratio equal to the spring's is the same symbol ``i{j}``.

The formal side has its own, the paper's, symbols (``a{j}``, ``c{j}``,
``k{j}``: :mod:`ridecomfort.derive.parameters`) and defines them in these.
"""

from __future__ import annotations

import math
from dataclasses import replace
from typing import Any

from .vehicle import Vehicle

__all__ = ["symbolic_vehicle"]


def symbolic_vehicle(vehicle: Vehicle) -> tuple[Vehicle, dict[Any, float]]:
    """The vehicle with its numbers replaced by the description's symbols.

    Parameters
    ----------
    vehicle : Vehicle

    Returns
    -------
    symbolic : Vehicle
        The same description, fields holding sympy Symbols (or the numbers
        that mean "no element", see the module docstring).
    values : dict of sympy.Symbol to float
        The vehicle's number for each symbol.
    """
    import sympy

    values: dict[Any, float] = {}

    def sym(name: str, value: float | None, *, keep: tuple[float, ...] = ()) -> Any:
        if value is None:
            return None
        if math.isinf(value):
            return value
        if value in keep:
            return sympy.Integer(int(value))      # exact: no 1.0*kr1, no 0.0 terms
        s = sympy.Symbol(name)
        values[s] = value
        return s

    b = vehicle.body
    body = replace(b, mass=sym("M", b.mass), roll_inertia=sym("Ix", b.roll_inertia),
                   pitch_inertia=sym("Iy", b.pitch_inertia))
    axles = []
    for a in vehicle.axles:
        j = a.number
        lever = sym(f"i{j}", a.lever_ratio, keep=(1.0,))
        dlever = lever if a.damper_lever_ratio == a.lever_ratio else \
            sym(f"ik{j}", a.damper_lever_ratio, keep=(1.0,))
        axles.append(replace(
            a, x=sym(f"x{j}", a.x), half_track=sym(f"b{j}", a.half_track),
            spring=sym(f"cr{j}", a.spring), damper=sym(f"kr{j}", a.damper, keep=(0.0,)),
            lever_ratio=lever, damper_lever_ratio=dlever, tire=sym(f"cg{j}", a.tire),
            tire_damping=sym(f"kg{j}", a.tire_damping, keep=(0.0,)),
            unsprung_mass=sym(f"mu{j}", a.unsprung_mass),
            anti_roll=sym(f"ka{j}", a.anti_roll, keep=(0.0,)),
            anti_roll_lever_ratio=sym(f"ia{j}", a.anti_roll_lever_ratio, keep=(1.0,)),
            axle_mass=sym(f"mb{j}", a.axle_mass), axle_roll_inertia=sym(f"Ib{j}",
                                                                       a.axle_roll_inertia),
            spring_half_track=sym(f"s{j}", a.spring_half_track)))
    added = []
    for i, am in enumerate(vehicle.added_masses, start=1):
        mounts = tuple(
            replace(mt, dx=sym(f"dx{i}_{k}", mt.dx), dy=sym(f"dy{i}_{k}", mt.dy),
                    spring=sym(f"cc{i}_{k}", mt.spring),
                    damper=sym(f"bc{i}_{k}", mt.damper, keep=(0.0,)))
            for k, mt in enumerate(am.mounts, start=1))
        added.append(replace(
            am, mass=sym(f"m{i}", am.mass), x=sym(f"eX{i}", am.x), y=sym(f"eY{i}", am.y),
            spring=sym(f"cc{i}", am.spring),
            damper=sym(f"bc{i}", am.damper, keep=(0.0,)) if am.damper is not None else None,
            roll_inertia=sym(f"Ixa{i}", am.roll_inertia),
            pitch_inertia=sym(f"Iya{i}", am.pitch_inertia), mounts=mounts))
    out = replace(vehicle, body=body, axles=tuple(axles), added_masses=tuple(added),
                  gravity=sym("g", vehicle.gravity, keep=(0.0,)))
    return out, values
