"""The paper's sequence of vehicles: generic vehicles, the route, coordinates matched by element.

The paper (section 2) solves the 4-wheel case, then 6 and 8 wheels, without
and then with one, two or more added masses.  This module builds that
sequence: :func:`generic_vehicle` (every parameter a symbol of CONTRACT.md
section 6, distinct and non-zero), :func:`route` (what each step adds, an
:class:`Addition`), and the bookkeeping that compares one step with the
next: :func:`coordinate_keys` names every row and column by its element, so
:func:`embed` can place the previous step's matrices at the new step's
coordinates (a new front axle's wheels are listed before the rear ones, so
rows move; they are matched by axle number and side, not by position).

The route is the one the paper's printed equations take: the 4-wheel reduced
model (eq. 5), one and then two added masses (eq. 6), then the unsprung
masses and the third and fourth axle (eqs. 7-9).  Axles are listed in the
paper's order: its odd-numbered axles in front, the even ones behind, front
ones first (1, 2; then 1, 3, 2; then 1, 3, 2, 4), so the wheel rows of
eqs. (8) and (9) come out as printed.

Beyond the paper (issue 14), each as a step of its own after the paper's
route: an axle turned solid (its two wheels become a beam with bounce and
roll: the step replaces one element by another, so coordinates leave as
well as arrive), an anti-roll bar on an axle, and a seat carried by an added
mass (a seat on a cab).  Solid axles come before the bars, so a bar's step
adds the bar alone whatever its axle is.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

from ..exceptions import InputError
from ..model.system import MATRIX_NAMES, LinearSystem
from ..model.vehicle import Vehicle
from .elements import coordinates, input_keys

__all__ = ["MODELS", "KINDS", "UNSPRUNG", "AXLES", "ADDED", "CARRIED", "Addition", "axle_order",
           "generic_vehicle", "coordinate_keys", "embed", "route", "SQUARE", "check_choice",
           "check_range", "check_numbers", "removed_keys", "extras_label", "axle_elements",
           "embed_matrix"]

#: The models, added-mass kinds and routes through the unsprung masses a walk can take.
MODELS = ("spatial", "plane")
KINDS = ("one_point", "multi_point")
UNSPRUNG = ("both", "yes", "no")
#: The square matrices; the others (Kh, Bh) have a column per road input.
SQUARE = ("M", "B", "C")

_X = {1: 2.9, 3: 1.5, 5: 0.6, 2: -1.6, 4: -2.9, 6: -4.1}
_SEATS = ((1.8, 0.45), (-0.9, -0.45), (0.4, 0.3), (-2.0, 0.0))
#: The axle counts and added-mass counts the generic vehicles have (both ends included).
AXLES = (2, max(_X))
ADDED = (0, len(_SEATS))
_MOUNTS = ((0.4, 0.3), (0.4, -0.3), (-0.5, 0.35), (-0.5, -0.35))
#: At most this many carried seats (each a step); where a seat stands on a carrier that turns.
CARRIED = 4
_ON = ((0.25, 0.3), (-0.2, -0.25), (0.1, -0.3), (-0.3, 0.2))


def axle_order(count: int) -> list[int]:
    """The paper's axle numbers in listed order: odd ones (front) then even ones (rear).

    >>> axle_order(2), axle_order(3), axle_order(4)
    ([1, 2], [1, 3, 2], [1, 3, 2, 4])
    """
    numbers = range(1, count + 1)
    return [j for j in numbers if j % 2] + [j for j in numbers if not j % 2]


def check_choice(value: Any, name: str, allowed: tuple[str, ...]) -> str:
    """`value` if it is one of `allowed`, else ``name: expected 'a' or 'b', got ...``."""
    if not isinstance(value, str) or value not in allowed:
        raise InputError(f"{name}: expected " + " or ".join(repr(a) for a in allowed)
                         + f", got {value!r}")
    return value


def check_range(value: Any, name: str, bounds: tuple[int, int]) -> tuple[int, int]:
    """``(lo, hi)`` of whole numbers with ``bounds[0] <= lo <= hi <= bounds[1]``.

    Raises
    ------
    InputError
        ``axles: need 2 <= lo <= hi <= 6 (a pair of whole numbers), got (1, 3)``.
    """
    low, high = bounds
    ok = isinstance(value, tuple | list) and len(value) == 2 and all(
        isinstance(x, int) and not isinstance(x, bool) for x in value)
    if not ok or not low <= value[0] <= value[1] <= high:
        raise InputError(f"{name}: need {low} <= lo <= hi <= {high} (a pair of whole numbers), "
                         f"got {value!r}")
    return int(value[0]), int(value[1])


def check_numbers(value: Any, name: str, allowed: tuple[int, ...], what: str) -> tuple[int, ...]:
    """`value` as a tuple of whole numbers, each one of `allowed`, none twice.

    Raises
    ------
    InputError
        ``bars: expected axle numbers among 1, 2, 3 (each once), got (4,)``.
    """
    ok = isinstance(value, tuple | list) and all(
        isinstance(x, int) and not isinstance(x, bool) for x in value)
    if not ok or any(x not in allowed for x in value) or len(set(value)) != len(value):
        have = ", ".join(map(str, allowed)) or "none"
        raise InputError(f"{name}: expected {what} among {have} (each once), got {value!r}")
    return tuple(int(x) for x in value)


def _count(value: Any, name: str, bounds: tuple[int, int], what: str) -> int:
    lo, hi = bounds
    if isinstance(value, bool) or not isinstance(value, int) or not lo <= value <= hi:
        raise InputError(f"{name}: the generic vehicles have {lo} to {hi} {what}, got {value!r}")
    return value


def generic_vehicle(axles: int, added: int, *, kind: str = "one_point", unsprung: bool = True,
                    model: str = "spatial", solid: tuple[int, ...] = (),
                    bars: tuple[int, ...] = (), carried: tuple[int, ...] = ()) -> Vehicle:
    """A vehicle of the paper's class with distinct, non-zero parameters.

    Built with :meth:`Vehicle.from_dict`; its numbers only set the signs (front
    axles at x = a_j > 0, rear ones at x = -a_j) and that no damper is 0, so
    in symbolic mode every parameter is a symbol of CONTRACT.md section 6.

    Parameters
    ----------
    axles : int, 2 to 6
        Numbered as in the paper and listed in :func:`axle_order`.
    added : int, 0 to 4
        Added masses, all of `kind`: ``"one_point"`` (a seat on one spring)
        or ``"multi_point"`` (a unit on four mounts, the paper's Fig. 2 right).
    unsprung : bool
        Wheel DOF (True) or the reduced model of eq. (1).
    model : {"spatial", "plane"}
    solid : tuple of int, optional
        Numbers of the axles that are solid (beam) axles: spatial model with
        unsprung masses only (issue 14).
    bars : tuple of int, optional
        Numbers of the axles with an anti-roll bar: spatial model only.
    carried : tuple of int, optional
        One more one-point seat per entry, carried by the added mass of that
        1-based index (an earlier one: a seat on a cab, or on a carried seat);
        on a one-point carrier it stands at its CG (CONTRACT.md section 3).  At
        most :data:`CARRIED`.

    Raises
    ------
    InputError
        A count out of range, an unknown kind or model, an element the model
        cannot have (``axles: ..., got 7``; ``solid: ...``).

    Examples
    --------
    >>> v = generic_vehicle(3, 1)
    >>> [a.number for a in v.axles], v.dof[:2]
    ([1, 3, 2], ('a1.z', 'body.z'))
    >>> cab = generic_vehicle(2, 1, kind="multi_point", solid=(2,), bars=(1,), carried=(1,))
    >>> cab.carriers, cab.dof[3], cab.dof[-2:]
    ((None, 0), 'a2.z', ('axle2.z', 'axle2.roll'))
    """
    _count(axles, "axles", AXLES, "axles")
    _count(added, "added", ADDED, "added masses")
    check_choice(kind, "kind", KINDS)
    check_choice(model, "model", MODELS)
    spatial = model == "spatial"
    numbers = tuple(sorted(axle_order(axles)))
    solid = check_numbers(solid, "solid", numbers, "axle numbers")
    bars = check_numbers(bars, "bars", numbers, "axle numbers")
    if solid and not (spatial and unsprung):
        got = f"model {model!r}" if not spatial else "the reduced model (no unsprung masses)"
        raise InputError(f"solid: a solid axle needs the spatial model with unsprung masses, got "
                         f"{got}")
    if bars and not spatial:
        raise InputError(f"bars: an anti-roll bar acts in roll, the spatial model only, got model "
                         f"{model!r}")
    if not isinstance(carried, tuple | list) or len(carried) > CARRIED:
        raise InputError(f"carried: at most {CARRIED} carried seats (a tuple of added-mass "
                         f"indices), got {carried!r}")
    for k, c in enumerate(carried):
        if isinstance(c, bool) or not isinstance(c, int) or not 1 <= c <= added + k:
            which = f"1 to {added + k}" if added + k else "there is none"
            raise InputError(f"carried[{k}]: expected the 1-based index of an earlier added "
                             f"mass to carry the seat ({which}), got {c!r}")
    axle_list = []
    for j in axle_order(axles):
        d: dict[str, Any] = {"number": j, "x": _X[j], "spring": 2.0e5 + 1.0e4 * j,
                             "damper": 1.2e4 + 500.0 * j, "tire": 1.0e6 + 1.0e5 * j}
        if spatial:
            d["half_track"] = 0.8 + 0.02 * j
        if unsprung:
            d.update(tire_damping=400.0 + 10.0 * j, unsprung_mass=400.0 + 20.0 * j)
        if j in solid:
            del d["unsprung_mass"]
            d.update(kind="solid", axle_mass=900.0 + 50.0 * j, axle_roll_inertia=350.0 + 10.0 * j,
                     spring_half_track=0.55 + 0.01 * j)
        if j in bars:
            d["anti_roll"] = 3.0e4 + 2.0e3 * j
        axle_list.append(d)
    masses = []
    for i in range(1, added + 1):
        x, y = _SEATS[i - 1]
        d = {"kind": kind, "x": x}
        if spatial:
            d["y"] = y
        if kind == "one_point":
            d.update(name=f"seat {i}", mass=80.0 + 5.0 * i, spring=5.0e4 + 1.0e3 * i,
                     damper=1.0e3 + 50.0 * i)
        else:
            d.update(name=f"unit {i}", mass=500.0 + 50.0 * i, pitch_inertia=150.0 + 10.0 * i)
            if spatial:
                d["roll_inertia"] = 50.0 + 5.0 * i
            mounts = []
            for dx, dy in _MOUNTS:
                mt = {"dx": dx, "spring": 3.0e5, "damper": 800.0}
                if spatial:
                    mt["dy"] = dy
                mounts.append(mt)
            d["mount"] = mounts
        masses.append(d)
    for k, c in enumerate(carried):
        i = added + k + 1
        carrier = masses[c - 1]
        x, y = _ON[k] if carrier["kind"] == "multi_point" else (0.0, 0.0)
        d = {"name": f"seat {i}", "kind": "one_point", "on": carrier["name"], "x": x,
             "mass": 70.0 + 5.0 * i, "spring": 4.0e4 + 1.0e3 * i, "damper": 800.0 + 50.0 * i}
        if spatial:
            d["y"] = y
        masses.append(d)
    body = {"mass": 6000.0 + 2000.0 * axles, "pitch_inertia": 2.0e4 * axles}
    if spatial:
        body["roll_inertia"] = 4000.0 + 1000.0 * axles
    wheels = 2 * axles if spatial else axles
    what = "one-point" if kind == "one_point" else "multi-point"
    name = (f"{wheels}-wheel generic vehicle, {added} {what} added mass"
            f"{'es' if added != 1 else ''}, " + ("unsprung masses" if unsprung else "reduced")
            + extras_label(solid, bars, carried, masses))
    return Vehicle.from_dict({"name": name, "model": model, "unsprung": unsprung, "body": body,
                              "axle": axle_list, "added_mass": masses})


def axle_elements(solid: tuple[int, ...], bars: tuple[int, ...]) -> list[str]:
    """``["solid axle 2", "bars on axles 1, 2"]``: the axles' elements beyond the paper."""
    parts = []
    if solid:
        parts.append(f"solid axle{'s' * (len(solid) > 1)} {', '.join(map(str, solid))}")
    if bars:
        parts.append(f"bar{'s' * (len(bars) > 1)} on axle{'s' * (len(bars) > 1)} "
                     f"{', '.join(map(str, bars))}")
    return parts


def extras_label(solid: tuple[int, ...], bars: tuple[int, ...], carried: tuple[int, ...],
                 masses: list[dict]) -> str:
    """``", solid axle 2, bars on axles 1, 2, seat 3 on unit 1"``: the elements beyond the paper."""
    parts = axle_elements(solid, bars)
    first = len(masses) - len(carried)
    for k, c in enumerate(carried):
        parts.append(f"{masses[first + k]['name']} on {masses[c - 1]['name']}")
    return "".join(f", {p}" for p in parts)


# -- what a step adds ----------------------------------------------------------------------


@dataclass(frozen=True)
class Addition:
    """What one step adds: an element, named as the symbol table's owners are, or the wheels.

    ``kind`` is ``"axle"`` (``index``: the axle's number), ``"mass"`` (the added
    mass's 1-based index, on the body or carried), ``"bar"`` (the anti-roll bar
    of axle ``index``), ``"solid"`` (axle ``index`` becomes a solid axle: the beam
    replaces its independent wheels), or ``"unsprung"``: the model gains the
    wheel DOF, which is no single element.
    """

    kind: str
    index: int = 0

    @property
    def owner(self) -> tuple:
        """The owner key of the element's symbols (:class:`~.elements.SymbolRole`)."""
        return ("axle" if self.kind == "solid" else self.kind, self.index)

    @property
    def is_element(self) -> bool:
        return self.kind != "unsprung"

    @property
    def replaces(self) -> bool:
        """The step replaces an element of the previous vehicle by this one (a solid axle)."""
        return self.kind == "solid"


def route(axles: tuple[int, int], added: tuple[int, int], unsprung: str, *,
          solid: tuple[int, ...] = (), bars: tuple[int, ...] = (),
          carried: tuple[int, ...] = ()) -> list[dict]:
    """The sequence of (axles, added, unsprung, solid, bars, carried) with what each step adds.

    Added masses first (at the smallest axle count), then with ``unsprung =
    "both"`` the unsprung masses, then one axle at a time; then, beyond the
    paper, each axle of `solid` made solid, each bar of `bars`, each carried
    seat of `carried`, one step each.
    """
    lo_a, hi_a = axles
    lo_m, hi_m = added
    start_unsprung = unsprung == "yes"
    none: dict[str, tuple] = {"solid": (), "bars": (), "carried": ()}
    steps = [{"axles": lo_a, "added": lo_m, "unsprung": start_unsprung, "element": None, **none}]
    for k in range(lo_m + 1, hi_m + 1):
        steps.append({"axles": lo_a, "added": k, "unsprung": start_unsprung,
                      "element": Addition("mass", k), **none})
    if unsprung == "both":
        steps.append({"axles": lo_a, "added": hi_m, "unsprung": True,
                      "element": Addition("unsprung"), **none})
    for k in range(lo_a + 1, hi_a + 1):
        new_number = [j for j in axle_order(k) if j not in axle_order(k - 1)][0]
        steps.append({"axles": k, "added": hi_m, "unsprung": steps[-1]["unsprung"],
                      "element": Addition("axle", new_number), **none})
    last = steps[-1]
    for key, items, kind in (("solid", solid, "solid"), ("bars", bars, "bar"),
                             ("carried", carried, "mass")):
        for k, item in enumerate(items):
            index = hi_m + k + 1 if kind == "mass" else item
            last = {**last, key: tuple(items[:k + 1]), "element": Addition(kind, index)}
            steps.append(last)
    return steps


# -- coordinates matched by element ----------------------------------------------------------


def coordinate_keys(vehicle: Vehicle) -> tuple[tuple, tuple]:
    """Keys naming each DOF and each road input by element, not by position.

    Added-mass DOF ``("a", i, d)``, body ``("body", d)``, wheel ``("w", number,
    side)`` with the axle's ``number``; inputs ``("h", number, side)``
    (:func:`ridecomfort.teaching.elements.coordinates`).
    """
    return tuple(c.key for c in coordinates(vehicle)), input_keys(vehicle)


def embed(old: LinearSystem, old_keys: tuple, new: LinearSystem, new_keys: tuple, *,
          removed: tuple = ()) -> dict:
    """The old matrices placed at the new coordinates (zeros elsewhere).

    Parameters
    ----------
    old, new : LinearSystem
        Symbolic systems of two steps.
    old_keys, new_keys : (tuple, tuple)
        Their :func:`coordinate_keys`; every old key is a new one, or in `removed`.
    removed : tuple, optional
        Keys of old coordinates that the new system no longer has (a solid axle's
        step removes its wheels): their rows and columns are left out.

    Raises
    ------
    InputError
        An old coordinate or input that the new system does not have and that is
        not in `removed`.

    Returns
    -------
    dict of str to sympy.Matrix
        M, B, C, Kh, Bh of `old`, shaped as `new`'s.
    """
    return {name: embed_matrix(old.matrix(name), old_keys, new_keys,
                               new.matrix(name).shape, square=name in SQUARE, removed=removed)
            for name in MATRIX_NAMES}


def embed_matrix(mat: Any, old_keys: tuple, new_keys: tuple, shape: tuple[int, int], *,
                 square: bool, removed: tuple = ()) -> Any:
    """One matrix of :func:`embed`: `mat` at the new coordinates, in a zero matrix of `shape`.

    `square`: its columns are coordinates (M, B, C), else road inputs (Kh, Bh).
    """
    import sympy

    at = {k: i for i, k in enumerate(new_keys[0])}
    at_input = {k: i for i, k in enumerate(new_keys[1])}
    lost = [k for k in old_keys[0] if k not in at and k not in removed] + \
        [k for k in old_keys[1] if k not in at_input]
    if lost:
        raise InputError(f"old_keys: every coordinate of the old system must be one of the new "
                         f"system's, got {lost[0]!r} that is not")
    rows = [at.get(k) for k in old_keys[0]]
    cols = rows if square else [at_input[k] for k in old_keys[1]]
    grid = sympy.zeros(*shape)
    for r in range(mat.shape[0]):
        for c in range(mat.shape[1]):
            if rows[r] is not None and cols[c] is not None:
                grid[rows[r], cols[c]] = mat[r, c]
    return grid


def removed_keys(old_keys: tuple, new_keys: tuple) -> tuple:
    """The old coordinates' keys that the new system does not have (in the old order)."""
    have = set(new_keys[0])
    return tuple(k for k in old_keys[0] if k not in have)
