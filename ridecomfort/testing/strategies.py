"""Hypothesis strategies that draw valid vehicle descriptions (CONTRACT.md section 3).

Every element the description supports is drawn: 2 or more axles (any range),
both models (``spatial``: bounce, roll, pitch; ``plane``: bounce, pitch), with
and without unsprung masses, lever ratios for the spring and for the damper,
zero and non-zero dampers, tires elastic, rigid (``inf``) or left out in the
reduced model and with or without tire damping on unsprung masses, axle
numbers other than the position in the file, one-point added masses (a seat
on one spring) and multi-point ones (a power unit on 3-5 mounts, plane 2-5),
free-text names, and gravity (standard, another planet's, none, or the
default); and the elements beyond the paper (CONTRACT.md sections 3 and 5):
anti-roll bars with their lever ratios, solid (beam) axles, and added masses
carried by other added masses.  Every option can be fixed instead of drawn.

Related values are drawn together (an axle's data in one go, a mass with its
mounts), so a failing example shrinks to a small vehicle: 2 axles, no added
mass, no lever, default gravity.  The numbers stay within the ranges of a road
vehicle and keep the matrices well conditioned (spring rates 1e3-1e6 N/m,
masses 5-30000 kg), well inside the plausible ranges the file reader accepts,
so a property test of another tool fails on that tool's errors, not on
round-off.

Examples
--------
>>> from hypothesis import given
>>> from ridecomfort.testing import vehicles
>>> @given(vehicles(model="plane", max_added=0))
... def test_bounce_and_pitch(vehicle):
...     assert vehicle.dof[:2] == ("body.z", "body.pitch")
>>> test_bounce_and_pitch()
"""

from __future__ import annotations

import inspect
import math
from typing import Any

from hypothesis import assume
from hypothesis import strategies as st

from ..model.vehicle import Vehicle

__all__ = ["vehicles", "vehicle_dicts", "vehicle_tomls", "axle_dicts", "added_mass_dicts",
           "GRAVITIES"]

#: The gravities drawn when the `gravity` option is left to the strategy: none, the Moon's,
#: standard (ISO 80000-3) and a rounded one; a description may also leave it out (standard).
GRAVITIES = (0.0, 1.62, 9.80665, 9.81)

_MODELS = ("spatial", "plane")
_KINDS = ("one_point", "multi_point")
#: Free-text names: letters, digits, spaces, punctuation and non-ASCII text (°, ä, ², quotes).
_NAME = st.text(st.characters(min_codepoint=32, max_codepoint=0x17F,
                              exclude_categories=("Cc", "Cs")), max_size=24)


def _scaled(lo: float, hi: float) -> st.SearchStrategy[float]:
    return st.floats(min_value=lo, max_value=hi, allow_nan=False, allow_infinity=False)


def _damping(lo: float, hi: float) -> st.SearchStrategy[float]:
    """0 (no damper) or a value in [lo, hi]."""
    return st.one_of(st.just(0.0), _scaled(lo, hi))


@st.composite
def axle_dicts(draw, *, spatial: bool, unsprung: bool, lever: bool = True,
               rigid_tires: bool = True, bar: bool = True) -> dict[str, Any]:
    """One ``[[axle]]`` table.

    Parameters
    ----------
    spatial, unsprung : bool
        The vehicle's model and whether its wheels have unsprung masses.
    lever : bool, optional
        Draw lever ratios (the spring's, and sometimes a separate damper's).
    rigid_tires : bool, optional
        In the reduced model, a tire may be rigid (``inf``) or left out (the
        same); else it is elastic whenever it is given.
    bar : bool, optional
        In the spatial model, sometimes an anti-roll bar (N m/rad), with a
        lever ratio of its own when `lever` is set.
    """
    d: dict[str, Any] = {
        "x": draw(_scaled(-5.0, 5.0)),
        "spring": draw(_scaled(1e3, 1e6)),
        "damper": draw(_damping(10.0, 5e4)),
    }
    if spatial:
        d["half_track"] = draw(_scaled(0.3, 1.3))
    if lever and draw(st.booleans()):
        d["lever_ratio"] = draw(_scaled(0.4, 1.5))
        if draw(st.booleans()):
            d["damper_lever_ratio"] = draw(_scaled(0.4, 1.5))
    if unsprung:
        d["tire"] = draw(_scaled(5e4, 3e6))
        d["unsprung_mass"] = draw(_scaled(10.0, 800.0))
        if draw(st.booleans()):
            d["tire_damping"] = draw(_damping(1e-3, 2e3))
    elif not rigid_tires:
        d["tire"] = draw(_scaled(5e4, 3e6))
    elif draw(st.booleans()):
        d["tire"] = draw(st.one_of(st.just(math.inf), _scaled(5e4, 3e6)))
    if spatial and bar and draw(st.booleans()):
        d["anti_roll"] = draw(_scaled(1e3, 3e5))
        if lever and draw(st.booleans()):
            d["anti_roll_lever_ratio"] = draw(_scaled(0.4, 1.5))
    return d


@st.composite
def added_mass_dicts(draw, *, spatial: bool, kind: str | None = None,
                     max_mounts: int = 5) -> dict[str, Any]:
    """One ``[[added_mass]]`` table: a one-point mass on a spring, or a rigid one on mounts.

    Parameters
    ----------
    spatial : bool
        The vehicle's model.
    kind : {"one_point", "multi_point"}, optional
        Default: either.
    max_mounts : int, optional
        Most mounts of a multi-point mass (at least 3 spatial, 2 plane).
    """
    kind = kind or draw(st.sampled_from(_KINDS))
    d: dict[str, Any] = {"kind": kind, "mass": draw(_scaled(5.0, 3000.0)),
                         "x": draw(_scaled(-4.0, 4.0))}
    if draw(st.booleans()):
        d["name"] = draw(_NAME)
    if spatial:
        d["y"] = draw(_scaled(-1.0, 1.0))
    if kind == "one_point":
        d["spring"] = draw(_scaled(1e3, 1e7))
        d["damper"] = draw(_damping(10.0, 1e4))
        return d
    d["pitch_inertia"] = draw(_scaled(1.0, 1000.0))
    if spatial:
        d["roll_inertia"] = draw(_scaled(1.0, 1000.0))
    least = 3 if spatial else 2
    count = draw(st.integers(min_value=least, max_value=max(least, max_mounts)))
    # corners first: front-left, rear-right, front-right, rear-left, ...; then again
    signs = [(1, 1), (-1, -1), (1, -1), (-1, 1)]
    mounts = []
    for k in range(count):
        sx, sy = signs[k % 4]
        m: dict[str, Any] = {"dx": sx * draw(_scaled(0.1, 0.8)),
                             "spring": draw(_scaled(1e4, 2e6))}
        if spatial:
            m["dy"] = sy * draw(_scaled(0.1, 0.6))
        if draw(st.booleans()):
            m["damper"] = draw(_damping(1e-3, 5e3))
        mounts.append(m)
    if spatial:  # three mounts not in a line, or the mass could roll freely
        (x0, y0), (x1, y1), (x2, y2) = ((m["dx"], m["dy"]) for m in mounts[:3])
        assume(abs((x1 - x0) * (y2 - y0) - (x2 - x0) * (y1 - y0)) > 0.01)
    d["mount"] = mounts
    return d


def _vehicle_dict(draw, *, min_axles: int = 2, max_axles: int = 4, model: str | None = None,
                  unsprung: bool | None = None, max_added: int = 2, kind: str | None = None,
                  levers: bool = True, rigid_tires: bool = True, gravity: float | None = None,
                  numbered: bool = True, named: bool = True, max_mounts: int = 5,
                  elements: bool = True) -> dict[str, Any]:
    """A valid description as a plain mapping, shaped like the TOML file.

    Parameters
    ----------
    min_axles, max_axles : int, optional
        Axle counts (2-4 by default: the paper's 4- to 8-wheel vehicles).
    model : {"spatial", "plane"}, optional
        Default: either.
    unsprung : bool, optional
        Wheels with unsprung masses (True) or the reduced model (False);
        default: either.
    max_added : int, optional
        Most added masses (0: none).
    kind : {"one_point", "multi_point"}, optional
        The kind of every added mass; default: each either.
    levers : bool, optional
        Draw lever ratios (default); False keeps every ratio 1.
    rigid_tires : bool, optional
        Allow rigid tires in the reduced model (default).
    gravity : float, optional
        m/s²; default: one of :data:`GRAVITIES` or left out (standard).
    numbered : bool, optional
        Sometimes number the axles otherwise than by position (``number``).
    named : bool, optional
        Sometimes give the vehicle and its added masses free-text names.
    max_mounts : int, optional
        Most mounts of a multi-point mass.
    elements : bool, optional
        Also the elements beyond the paper (default): anti-roll bars and a
        solid axle (spatial model; a solid axle with unsprung masses), added
        masses carried by an earlier added mass.  False: the paper's elements
        only.

    Returns
    -------
    dict
        Accepted by :meth:`ridecomfort.Vehicle.from_dict`; ``Vehicle.to_toml``
        writes it as a file.
    """
    model = model or draw(st.sampled_from(_MODELS))
    spatial = model == "spatial"
    unsprung = draw(st.booleans()) if unsprung is None else unsprung
    n_axles = draw(st.integers(min_value=min_axles, max_value=max_axles))
    axles = [draw(axle_dicts(spatial=spatial, unsprung=unsprung, lever=levers,
                             rigid_tires=rigid_tires, bar=elements)) for _ in range(n_axles)]
    xs = [a["x"] for a in axles]
    assume(max(xs) - min(xs) > 0.5)  # a wheelbase: pitch needs two axle positions
    if numbered and draw(st.booleans()):
        for a, number in zip(axles, draw(st.permutations(range(1, n_axles + 1))), strict=True):
            a["number"] = number
    body: dict[str, Any] = {"mass": draw(_scaled(200.0, 30000.0)),
                            "pitch_inertia": draw(_scaled(100.0, 3e5))}
    if spatial:
        body["roll_inertia"] = draw(_scaled(50.0, 5e4))
    n_added = draw(st.integers(min_value=0, max_value=max_added))
    added = [draw(added_mass_dicts(spatial=spatial, kind=kind, max_mounts=max_mounts))
             for _ in range(n_added)]
    if not named:
        for a in added:
            a.pop("name", None)
    if elements and spatial and unsprung and draw(st.booleans()):
        _solid(draw, axles[draw(st.integers(0, n_axles - 1))])
    if elements:
        _carried(draw, added, spatial)
    d: dict[str, Any] = {"model": model, "unsprung": unsprung, "body": body, "axle": axles}
    if named and draw(st.booleans()):
        d["name"] = draw(_NAME)
    if gravity is not None:
        d["gravity"] = gravity
    elif draw(st.booleans()):
        d["gravity"] = draw(st.sampled_from(GRAVITIES))
    if added:
        d["added_mass"] = added
    return d


def _solid(draw, axle: dict[str, Any]) -> None:
    """Make `axle` a solid beam: the mass of its two wheels, its springs inboard of its tires."""
    axle["kind"] = "solid"
    mass = axle.pop("unsprung_mass")
    axle.update(axle_mass=2 * mass, axle_roll_inertia=draw(_scaled(5.0, 500.0)),
                spring_half_track=axle["half_track"] * draw(_scaled(0.4, 0.9)))


def _carried(draw, added: list[dict[str, Any]], spatial: bool) -> None:
    """Put some added masses on an earlier one (no cycles), as the schema allows."""
    carriers: set[int] = set()
    for i, am in enumerate(added):
        if not i or not draw(st.booleans()):
            continue
        c = draw(st.integers(0, i - 1))
        carrier = added[c]
        if carrier["kind"] == "one_point" and am["kind"] == "multi_point":
            continue  # a point carries no rigid body
        if c not in carriers:  # named once, uniquely: it is referred to by its name
            carrier["name"] = f"{carrier.get('name', 'mass')} #{c + 1}"
            carriers.add(c)
        am["on"] = carrier["name"]
        if carrier["kind"] == "one_point":  # it moves as a point: what it carries sits at its CG
            am["x"] = 0.0
            if spatial:
                am["y"] = 0.0
    names = [a["name"] for a in added if "name" in a]
    assume(len(set(names)) == len(names) or not any("on" in a for a in added))


vehicle_dicts = st.composite(_vehicle_dict)


def _options(options: dict[str, Any]) -> dict[str, Any]:
    """`options` checked against :func:`vehicle_dicts` now, not at the first draw."""
    inspect.signature(_vehicle_dict).bind(None, **options)
    return options


def vehicles(**options: Any) -> st.SearchStrategy[Vehicle]:
    """Valid :class:`~ridecomfort.Vehicle` objects; the options are :func:`vehicle_dicts`'s.

    Raises
    ------
    TypeError
        An option :func:`vehicle_dicts` does not have (at once, not at the first draw).
    """
    return vehicle_dicts(**_options(options)).map(Vehicle.from_dict)


def vehicle_tomls(**options: Any) -> st.SearchStrategy[str]:
    """The TOML text of valid vehicle files, for a tool that reads files (see :func:`vehicles`)."""
    return vehicles(**options).map(Vehicle.to_toml)
