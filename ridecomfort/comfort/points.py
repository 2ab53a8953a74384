"""Where comfort is evaluated: a seat (an added mass) or a point of the body, and its channels.

A place is a small value: :class:`MassPoint` (added mass i, ``a1``) or
:class:`ridecomfort.dynamics.channels.BodyPoint` (``body@x=1.2,y=0.4``; the
CG at x = y = 0).  :func:`comfort_point` turns a place into a
:class:`ComfortPoint` for a vehicle: the axes evaluated there, the
acceleration channel of each (:class:`~ridecomfort.dynamics.channels.Channel`),
and the point's position for the comfort multiplying factors of ISO
2631-1:1997, 8.2 (``seat_surface`` for a one-point added mass, a seat;
``floor`` otherwise).  The text forms people type (``--at a1``, ``--at
"driver seat"``) are read by the command line (:mod:`ridecomfort.cli.points`).

Each axis has its weighting (:data:`AXIS_WEIGHTINGS`, ISO 2631-1:1997,
Table 1 and 8.2.2): vertical acceleration Wk, the roll (rx) and pitch (ry)
accelerations at a seat We.
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence
from dataclasses import dataclass

from ..dynamics.channels import BodyPoint, Channel
from ..exceptions import InputError

__all__ = ["AXIS_WEIGHTINGS", "ComfortPoint", "MassPoint", "comfort_point", "comfort_points"]

#: The weighting of each axis of a point (ISO 2631-1:1997, Table 1 and 8.2.2).
#:
#: Vertical acceleration Wk, rotational (roll rx, pitch ry) acceleration We.
AXIS_WEIGHTINGS = {"z": "Wk", "rx": "We", "ry": "We"}


@dataclass(frozen=True)
class MassPoint:
    """Added mass number `number` (1-based, file order; CONTRACT.md section 4): ``a1``, ``a2``...

    Its CG's vertical acceleration is the coordinate ``a{i}.z`` (one-point
    and multi-point masses alike).
    """

    number: int

    def __post_init__(self):
        n = self.number
        if isinstance(n, bool) or not isinstance(n, int) or n < 1:
            raise InputError(f"point: an added mass number must be a whole number >= 1, got "
                             f"{n!r}")

    def __str__(self) -> str:
        return f"a{self.number}"


@dataclass(frozen=True)
class ComfortPoint:
    """A place where the comfort figures are taken and the channels measured there.

    Attributes
    ----------
    name : str
        ``"a1"`` (an added mass), ``"body"`` (the body CG) or
        ``"body@x=1.2,y=0.4"`` (a body point, m from the CG): ``str(place)``.
    description : str
        ``"driver seat"``, ``"body CG"``, ``"body point x=1.2 m, y=0.4 m"``.
    position : str
        Key of :data:`~ridecomfort.comfort.COMFORT_FACTORS`: ``"seat_surface"``
        for a one-point added mass (a seat), ``"floor"`` otherwise.
    axes : tuple of str
        ``("z",)``, with ``"rx"``, ``"ry"`` when rotations are evaluated.
    channels : tuple of Channel
        The acceleration channel of each axis (``a1.z:acc``,
        ``body@x=1.2,y=0.4:acc``, ``body.roll:acc``, ``body.pitch:acc``).
    place : MassPoint or BodyPoint
        What the point was made from.
    """

    name: str
    description: str
    position: str
    axes: tuple[str, ...]
    channels: tuple[Channel, ...]
    place: MassPoint | BodyPoint


def _rotations(vehicle) -> tuple[tuple[str, ...], tuple[Channel, ...]]:
    """The body's rotational axes and their acceleration channels (roll only if spatial)."""
    axes = (("rx", "body.roll"), ("ry", "body.pitch")) if vehicle.spatial else \
        (("ry", "body.pitch"),)
    return tuple(a for a, _ in axes), tuple(Channel.dof(d, "acc") for _, d in axes)


def _masses(vehicle) -> str:
    masses = vehicle.added_masses
    return f"a1..a{len(masses)}" if masses else "none (the vehicle has no added masses)"


def comfort_point(vehicle, place: MassPoint | BodyPoint | ComfortPoint, *,
                  rotational: bool = False, where: str = "point") -> ComfortPoint:
    """The comfort point of `vehicle` at `place`.

    Parameters
    ----------
    vehicle : Vehicle
    place : MassPoint, BodyPoint or ComfortPoint
        Added mass i (its CG's vertical acceleration ``a{i}.z:acc``), or a
        body point (``w = z - y roll + x pitch``, C-2; the body CG at
        ``BodyPoint(0, 0)``).  A ComfortPoint is returned as it is.
    rotational : bool
        Also evaluate the roll and pitch accelerations at a seat (We, ISO
        2631-1 8.2.2; of the body for a one-point seat, which does not
        rotate on its spring).  Ignored at other points, for which the
        standard gives no rotational comfort factors.
    where : str
        The head of the error messages (default ``"point"``).

    Raises
    ------
    InputError
        An added mass the vehicle does not have; a body point off the centre
        line (y != 0) of the plane model; anything else than a place.
    """
    if isinstance(place, ComfortPoint):
        return place
    if isinstance(place, MassPoint):
        masses = vehicle.added_masses
        if place.number > len(masses):
            raise InputError(f"{where}: unknown added mass {str(place)!r}; expected "
                             f"{_masses(vehicle)}, body or body@x=X,y=Y")
        am = masses[place.number - 1]
        seat = am.kind == "one_point"
        axes, channels = ("z",), (Channel.dof(f"{place}.z", "acc"),)
        if rotational and seat:
            rot_axes, rot_ch = _rotations(vehicle)
            axes, channels = axes + rot_axes, channels + rot_ch
        return ComfortPoint(str(place), am.name, "seat_surface" if seat else "floor", axes,
                            channels, place)
    if isinstance(place, BodyPoint):
        x, y = place.x, place.y
        if not vehicle.spatial and y != 0.0:
            raise InputError(f"{where}: the plane model has no roll, so a body point needs "
                             f"y = 0, got {str(place)!r}")
        if x == 0.0 and y == 0.0:
            return ComfortPoint("body", "body CG", "floor", ("z",),
                                (Channel.dof("body.z", "acc"),), place)
        desc = f"body point x={x:g} m" + (f", y={y:g} m" if vehicle.spatial else "")
        return ComfortPoint(str(place), desc, "floor", ("z",), (Channel.body(place, "acc"),),
                            place)
    hint = (" (text such as 'a1' or 'body@x=1.2' is read by "
            "ridecomfort.cli.points.parse_place)" if isinstance(place, str) else "")
    raise InputError(f"{where}: expected a MassPoint, a BodyPoint or a ComfortPoint, got "
                     f"{place!r}{hint}")


def comfort_points(vehicle, at: Iterable[MassPoint | BodyPoint | ComfortPoint] | None = None,
                   *, rotational: bool = False, where: str = "point"
                   ) -> tuple[ComfortPoint, ...]:
    """The points of a report: those in `at`, else every seat, else the body CG.

    Parameters
    ----------
    vehicle : Vehicle
    at : iterable of MassPoint, BodyPoint or ComfortPoint, optional
        As :func:`comfort_point`; repeated points are listed once.  Default:
        the seats - the added masses of kind ``one_point`` whose name says
        ``seat`` - or, if no name does, every ``one_point`` mass (CONTRACT.md
        section 3), or the body CG if there is none.
    rotational, where
        As :func:`comfort_point`.
    """
    at = list(at) if at is not None else []
    if not at:
        one_point = [(MassPoint(i), am.name) for i, am in
                     enumerate(vehicle.added_masses, start=1) if am.kind == "one_point"]
        seats = [p for p, name in one_point if "seat" in name.lower()]
        at = seats or [p for p, _ in one_point] or [BodyPoint(0.0, 0.0)]
    points: dict[str, ComfortPoint] = {}
    for place in at:
        p = comfort_point(vehicle, place, rotational=rotational, where=where)
        points.setdefault(p.name, p)
    return tuple(points.values())


def resolve_points(vehicle, points: Sequence[MassPoint | BodyPoint | ComfortPoint] | None
                   ) -> tuple[ComfortPoint, ...]:
    """The `points` parameter of the reports: :func:`comfort_points` by default, else each."""
    if points is None:
        return comfort_points(vehicle)
    out = tuple(comfort_point(vehicle, p, where="points") for p in points)
    if not out:
        raise InputError("points: at least one point is needed")
    return out


def report_channels(points: Sequence[ComfortPoint]) -> tuple[tuple[Channel, ...],
                                                               dict[str, str]]:
    """The distinct channels of `points` in order, and the weighting of each by its name."""
    channels: dict[str, Channel] = {}
    weightings: dict[str, str] = {}
    for p in points:
        for axis, ch in zip(p.axes, p.channels, strict=True):
            channels.setdefault(str(ch), ch)
            weightings.setdefault(str(ch), AXIS_WEIGHTINGS[axis])
    return tuple(channels.values()), weightings
