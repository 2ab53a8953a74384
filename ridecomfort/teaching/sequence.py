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
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

from ..exceptions import InputError
from ..model.system import MATRIX_NAMES, LinearSystem
from ..model.vehicle import Vehicle
from .elements import coordinates, input_keys

__all__ = ["MODELS", "KINDS", "UNSPRUNG", "AXLES", "ADDED", "Addition", "axle_order",
           "generic_vehicle", "coordinate_keys", "embed", "route", "SQUARE", "check_choice",
           "check_range"]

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


def _count(value: Any, name: str, bounds: tuple[int, int], what: str) -> int:
    lo, hi = bounds
    if isinstance(value, bool) or not isinstance(value, int) or not lo <= value <= hi:
        raise InputError(f"{name}: the generic vehicles have {lo} to {hi} {what}, got {value!r}")
    return value


def generic_vehicle(axles: int, added: int, *, kind: str = "one_point", unsprung: bool = True,
                    model: str = "spatial") -> Vehicle:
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

    Raises
    ------
    InputError
        A count out of range, an unknown kind or model (``axles: ..., got 7``).

    Examples
    --------
    >>> v = generic_vehicle(3, 1)
    >>> [a.number for a in v.axles], v.dof[:2]
    ([1, 3, 2], ('a1.z', 'body.z'))
    """
    _count(axles, "axles", AXLES, "axles")
    _count(added, "added", ADDED, "added masses")
    check_choice(kind, "kind", KINDS)
    check_choice(model, "model", MODELS)
    spatial = model == "spatial"
    axle_list = []
    for j in axle_order(axles):
        d: dict[str, Any] = {"number": j, "x": _X[j], "spring": 2.0e5 + 1.0e4 * j,
                             "damper": 1.2e4 + 500.0 * j, "tire": 1.0e6 + 1.0e5 * j}
        if spatial:
            d["half_track"] = 0.8 + 0.02 * j
        if unsprung:
            d.update(tire_damping=400.0 + 10.0 * j, unsprung_mass=400.0 + 20.0 * j)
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
    body = {"mass": 6000.0 + 2000.0 * axles, "pitch_inertia": 2.0e4 * axles}
    if spatial:
        body["roll_inertia"] = 4000.0 + 1000.0 * axles
    wheels = 2 * axles if spatial else axles
    what = "one-point" if kind == "one_point" else "multi-point"
    name = (f"{wheels}-wheel generic vehicle, {added} {what} added mass"
            f"{'es' if added != 1 else ''}, " + ("unsprung masses" if unsprung else "reduced"))
    return Vehicle.from_dict({"name": name, "model": model, "unsprung": unsprung, "body": body,
                              "axle": axle_list, "added_mass": masses})


# -- what a step adds ----------------------------------------------------------------------


@dataclass(frozen=True)
class Addition:
    """What one step adds: an element, named as the symbol table's owners are, or the wheels.

    ``kind`` is an owner kind of :func:`ridecomfort.teaching.elements.symbol_table`
    (``"axle"``: ``index`` is the axle's number; ``"mass"``: the added mass's
    1-based index), or ``"unsprung"``: the model gains the wheel DOF, which is
    no single element.
    """

    kind: str
    index: int = 0

    @property
    def owner(self) -> tuple:
        """The owner key of the element's symbols (:class:`~.elements.SymbolRole`)."""
        return (self.kind, self.index)

    @property
    def is_element(self) -> bool:
        return self.kind != "unsprung"


def route(axles: tuple[int, int], added: tuple[int, int], unsprung: str) -> list[dict]:
    """The sequence of (axles, added, unsprung) with what each step adds.

    Added masses first (at the smallest axle count), then with ``unsprung =
    "both"`` the unsprung masses, then one axle at a time.
    """
    lo_a, hi_a = axles
    lo_m, hi_m = added
    start_unsprung = unsprung == "yes"
    steps = [{"axles": lo_a, "added": lo_m, "unsprung": start_unsprung, "element": None}]
    for k in range(lo_m + 1, hi_m + 1):
        steps.append({"axles": lo_a, "added": k, "unsprung": start_unsprung,
                      "element": Addition("mass", k)})
    if unsprung == "both":
        steps.append({"axles": lo_a, "added": hi_m, "unsprung": True,
                      "element": Addition("unsprung")})
    for k in range(lo_a + 1, hi_a + 1):
        new_number = [j for j in axle_order(k) if j not in axle_order(k - 1)][0]
        steps.append({"axles": k, "added": hi_m, "unsprung": steps[-1]["unsprung"],
                      "element": Addition("axle", new_number)})
    return steps


# -- coordinates matched by element ----------------------------------------------------------


def coordinate_keys(vehicle: Vehicle) -> tuple[tuple, tuple]:
    """Keys naming each DOF and each road input by element, not by position.

    Added-mass DOF ``("a", i, d)``, body ``("body", d)``, wheel ``("w", number,
    side)`` with the axle's ``number``; inputs ``("h", number, side)``
    (:func:`ridecomfort.teaching.elements.coordinates`).
    """
    return tuple(c.key for c in coordinates(vehicle)), input_keys(vehicle)


def embed(old: LinearSystem, old_keys: tuple, new: LinearSystem, new_keys: tuple) -> dict:
    """The old matrices placed at the new coordinates (zeros elsewhere).

    Parameters
    ----------
    old, new : LinearSystem
        Symbolic systems of two steps.
    old_keys, new_keys : (tuple, tuple)
        Their :func:`coordinate_keys`; every old key is a new one.

    Raises
    ------
    InputError
        An old coordinate or input that the new system does not have.

    Returns
    -------
    dict of str to sympy.Matrix
        M, B, C, Kh, Bh of `old`, shaped as `new`'s.
    """
    import sympy

    at = {k: i for i, k in enumerate(new_keys[0])}
    at_input = {k: i for i, k in enumerate(new_keys[1])}
    lost = [k for k in old_keys[0] if k not in at] + [k for k in old_keys[1] if k not in at_input]
    if lost:
        raise InputError(f"old_keys: every coordinate of the old system must be one of the new "
                         f"system's, got {lost[0]!r} that is not")
    rows = [at[k] for k in old_keys[0]]
    cols = [at_input[k] for k in old_keys[1]]
    out = {}
    for name in MATRIX_NAMES:
        mat = old.matrix(name)
        grid = sympy.zeros(*new.matrix(name).shape)
        ci = rows if name in SQUARE else cols
        for r in range(mat.shape[0]):
            for c in range(mat.shape[1]):
                grid[rows[r], ci[c]] = mat[r, c]
        out[name] = grid
    return out
