"""The formal side's parameters: the paper's rates and symbols, from the description.

The block rules of :mod:`ridecomfort.derive.assembly` are written in the
paper's quantities, and this module is where they come from.  It holds the
paper's formulas for them, which the energy side never sees (it writes the
lever's geometry and the tire in series instead), so the cross-check proves
these formulas as it proves the block rules:

- the lever rule of the paper's Fig. 3b: a spring c_r at l on an arm whose
  wheel is at L moves by (l/L) times the wheel, so its rate at the wheel is
  ``c_w = c_r (l/L)²``, and likewise ``k_w = k_r (l_k/L)²`` for the damper;
- the paper's eq. (1): in the reduced model the suspension spring in series
  with the tire, ``c_Σ = c_g c_w / (c_g + c_w)`` (Fig. 3a), which with the
  lever is ``c_g c_r l² / (c_g L² + c_r l²)`` (Fig. 3b); a rigid tire gives
  ``c_Σ = c_w``;
- the axle positions as the paper writes them, ``a_j`` ahead of the CG and
  ``-a_j`` behind it (a_j > 0), and the wheels of axle j at ``y = ±b_j``
  (left +, as y points to the left);
- beyond the paper: the anti-roll bar's rate at the wheels by the same
  lever rule, ``k_s = k_a (l_a/L)²``.

Symbolic mode replaces every parameter by the paper's symbol (CONTRACT.md
section 6; plain sympy symbols, so ``sympy.Symbol("c1")`` compares equal):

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
gravity                       ``g``
anti-roll bar of axle j       ``ks{j}``, rate at the wheels, N m/rad
solid axle j                  ``mb{j}``, ``Ib{j}`` (beam), ``s{j}`` (spring half track)
============================  =========================================

and :attr:`Parameters.definitions` gives each of them in the description's
symbols (:mod:`ridecomfort.model.symbols`): ``c1 = cr1*i1**2`` (or eq. 1),
``a2 = -x2``, ``k1 = i1**2*kr1``, ``M = M``, ...  The symbolic cross-check
substitutes these definitions into the formal matrices and compares them with
the energy side's, which is written in the description's symbols: what it
proves is the block pattern *and* these formulas.  ``j`` is the axle's
``number``; a damping of 0 means no damper and stays 0.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

from ..model.symbols import symbolic_vehicle
from ..model.vehicle import Axle, Vehicle

__all__ = ["Parameters", "AxleParameters", "AddedParameters", "MountParameters", "parameters",
           "wheel_rate", "damper_rate", "series_rate", "bar_rate"]


def wheel_rate(spring: Any, lever_ratio: Any) -> Any:
    """The lever rule of the paper's Fig. 3b: ``c_w = c_r (l/L)²``, N/m at the wheel."""
    return spring * lever_ratio**2


def damper_rate(damper: Any, lever_ratio: Any) -> Any:
    """The same for the damper: ``k_w = k_r (l_k/L)²``, N s/m at the wheel."""
    return damper * lever_ratio**2


def bar_rate(anti_roll: Any, lever_ratio: Any) -> Any:
    """The anti-roll bar's rate at the wheels, ``k_s = k_a (l_a/L)²`` (the lever rule), N m/rad."""
    return anti_roll * lever_ratio**2


def series_rate(wheel: Any, tire: Any) -> Any:
    """Paper eq. (1): the wheel rate in series with the tire, ``c_Σ = c_g c_w / (c_g + c_w)``.

    A rigid tire (``tire = inf``) gives ``c_Σ = c_w``.
    """
    if isinstance(tire, float) and math.isinf(tire):
        return wheel
    return tire * wheel / (tire + wheel)


def _axle_rates(a: Axle, unsprung: bool) -> tuple[Any, Any]:
    """(c, k) of one axle per wheel: wheel rates (eq. 1 in the reduced model)."""
    c = wheel_rate(a.spring, a.lever_ratio)
    if not unsprung:
        c = series_rate(c, a.tire)
    return c, damper_rate(a.damper, a.damper_lever_ratio)


@dataclass(frozen=True)
class AxleParameters:
    """One axle's values, per wheel: numbers (SI) or sympy expressions.

    Attributes
    ----------
    x : signed position, m.  b : half track, m (None in the plane model).
    c, k : wheel-rate spring and damper (reduced model: c_Σ and k_w), N/m, N s/m.
    cg, kg : tire stiffness and damping (unsprung model only, else None).
    mu : unsprung mass per wheel, kg (independent axles of the unsprung model, else None).
    kind : {"independent", "solid"}
    ks : anti-roll bar rate at the wheels, N m/rad (0: none; spatial model).
    bar : bool, whether the axle has a bar (the topology's, whatever the numbers).
    s : spring half track of a solid axle, m (else None).
    mb, Ib : beam mass (kg) and roll inertia (kg m²) of a solid axle (else None).
    """

    x: Any
    b: Any
    c: Any
    k: Any
    cg: Any
    kg: Any
    mu: Any
    kind: str = "independent"
    ks: Any = 0
    s: Any = None
    mb: Any = None
    Ib: Any = None
    bar: bool = False


@dataclass(frozen=True)
class MountParameters:
    """One mount: offsets dx, dy (m), spring cc (N/m), damper bc (N s/m)."""

    dx: Any
    dy: Any
    cc: Any
    bc: Any


@dataclass(frozen=True)
class AddedParameters:
    """One added mass: kind, m (kg), Ixa, Iya (kg m²), eX, eY (m), cc, bc, mounts.

    ``carrier`` is the index of the added mass that carries it (None: the body);
    ``eX``, ``eY`` are then from that mass's CG.
    """

    kind: str
    m: Any
    Ixa: Any
    Iya: Any
    eX: Any
    eY: Any
    cc: Any
    bc: Any
    mounts: tuple[MountParameters, ...]
    carrier: int | None = None


@dataclass(frozen=True)
class Parameters:
    """All of a vehicle's parameters, as the formal side uses them.

    Attributes
    ----------
    M, Ix, Iy : body mass (kg) and inertias (kg m²); Ix None in the plane model.
    g : gravity, m/s².
    axles : tuple of AxleParameters
    added : tuple of AddedParameters
    spatial, unsprung, symbolic : bool
    values : dict of sympy.Symbol to float
        The vehicle's number for each symbol (empty in numeric mode).
    definitions : dict of sympy.Symbol to sympy expression
        Each symbol in the description's symbols (module docstring; empty
        in numeric mode).
    sources : dict of sympy.Symbol to sympy.Symbol
        For each symbol, the one of the description's it stands for: ``c1``
        the spring ``cr1``, ``k1`` the damper ``kr1``, ``a2`` the position
        ``x2``, ``M`` itself (so the definitions can be solved for them).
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
    definitions: dict = field(default_factory=dict)
    g: Any = 0.0
    sources: dict = field(default_factory=dict)


def parameters(vehicle: Vehicle, *, symbolic: bool = False) -> Parameters:
    """The vehicle's parameters, as numbers or as the paper's symbols.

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
    definitions: dict = {}
    sources: dict = {}
    if symbolic:
        import sympy

        raw, _ = symbolic_vehicle(vehicle)

        def sym(name: str, value: float, definition: Any, sign: float = 1.0,
                source: Any = None):
            s = sympy.Symbol(name)
            values[s] = value
            definitions[s] = sympy.S(definition)
            sources[s] = sympy.S(definition if source is None else source)
            return -s if sign < 0 else s

        def opt(name: str, value: float, definition: Any, source: Any = None):
            return sym(name, value, definition, source=source) if value != 0 else 0
    else:
        raw = vehicle

        def sym(name: str, value: float, definition: Any, sign: float = 1.0,
                source: Any = None):
            return -value if sign < 0 else value

        def opt(name: str, value: float, definition: Any, source: Any = None):
            return value

    body, rbody = vehicle.body, raw.body
    M = sym("M", body.mass, rbody.mass)
    Ix = sym("Ix", body.roll_inertia, rbody.roll_inertia) if spatial else None
    Iy = sym("Iy", body.pitch_inertia, rbody.pitch_inertia)
    g = opt("g", vehicle.gravity, raw.gravity)

    axles = []
    for a, r in zip(vehicle.axles, raw.axles, strict=True):
        j = a.number
        # the paper's a_j > 0: x = a_j ahead of the CG, x = -a_j behind it
        x = sym(f"a{j}", -a.x, -r.x, -1.0, r.x) if a.x < 0 else sym(f"a{j}", a.x, r.x)
        b = sym(f"b{j}", a.half_track, r.half_track) if spatial else None
        c, k = _axle_rates(a, unsprung)
        c_def, k_def = _axle_rates(r, unsprung) if symbolic else (c, k)
        c = sym(f"c{j}", c, c_def, source=r.spring)
        k = opt(f"k{j}", k, k_def, source=r.damper)
        cg = sym(f"cg{j}", a.tire, r.tire) if unsprung else None
        kg = opt(f"kg{j}", a.tire_damping, r.tire_damping) if unsprung else None
        mu = sym(f"mu{j}", a.unsprung_mass, r.unsprung_mass) if unsprung and not a.solid \
            else None
        ks = 0
        if spatial and a.anti_roll != 0:
            ks = sym(f"ks{j}", bar_rate(a.anti_roll, a.anti_roll_lever_ratio),
                     bar_rate(r.anti_roll, r.anti_roll_lever_ratio), source=r.anti_roll)
        s = mb = Ib = None
        if a.solid:
            s = sym(f"s{j}", a.spring_half_track, r.spring_half_track)
            mb = sym(f"mb{j}", a.axle_mass, r.axle_mass)
            Ib = sym(f"Ib{j}", a.axle_roll_inertia, r.axle_roll_inertia)
        axles.append(AxleParameters(x, b, c, k, cg, kg, mu, a.kind, ks, s, mb, Ib,
                                    bar=spatial and a.anti_roll != 0))

    added = []
    for i, (am, r) in enumerate(zip(vehicle.added_masses, raw.added_masses, strict=True),
                                start=1):
        m = sym(f"m{i}", am.mass, r.mass)
        eX = sym(f"eX{i}", am.x, r.x)
        eY = sym(f"eY{i}", am.y, r.y) if spatial else None
        carrier = vehicle.carriers[i - 1]
        if am.kind == "one_point":
            added.append(AddedParameters(am.kind, m, None, None, eX, eY,
                                         sym(f"cc{i}", am.spring, r.spring),
                                         opt(f"bc{i}", am.damper, r.damper), (), carrier))
            continue
        Ixa = sym(f"Ixa{i}", am.roll_inertia, r.roll_inertia) if spatial else None
        Iya = sym(f"Iya{i}", am.pitch_inertia, r.pitch_inertia)
        mounts = tuple(
            MountParameters(
                sym(f"dx{i}_{k}", mt.dx, rm.dx),
                sym(f"dy{i}_{k}", mt.dy, rm.dy) if spatial else None,
                sym(f"cc{i}_{k}", mt.spring, rm.spring),
                opt(f"bc{i}_{k}", mt.damper, rm.damper),
            )
            for k, (mt, rm) in enumerate(zip(am.mounts, r.mounts, strict=True), start=1)
        )
        added.append(AddedParameters(am.kind, m, Ixa, Iya, eX, eY, None, None, mounts, carrier))

    return Parameters(M, Ix, Iy, tuple(axles), tuple(added), spatial, unsprung, symbolic,
                      values, definitions, g, sources)
