"""The ``--at`` mini-language: where the comfort figures are taken, as typed on the command line.

======================  ============================================================
``a1``, ``a2``, ...     added mass i (:class:`~ridecomfort.comfort.points.MassPoint`)
``NAME``                an added mass by its name, e.g. ``"driver seat"`` (any case)
``body``                the body CG
``body@x=X,y=Y``        a body point, m from the CG (plane model ``body@x=X``): the
                        canonical form, the same as in a ``--channel``
                        (``body@x=1.2,y=0.4:acc``)
``body:x=X,y=Y``        the same point, the older ``--at`` form (still read)
======================  ============================================================

The text becomes a typed place here, once; the library takes the place
(:func:`ridecomfort.comfort.points.comfort_point`).  A body point's text is
read by :meth:`ridecomfort.dynamics.channels.BodyPoint.parse`, the parser of
channel names, so the two options share one syntax.
"""

from __future__ import annotations

import re
from collections.abc import Iterable

from ..comfort.points import ComfortPoint, MassPoint, comfort_point, comfort_points
from ..dynamics.channels import BodyPoint
from ..exceptions import InputError

__all__ = ["AT_HELP", "parse_place", "parse_point", "parse_points"]

#: The accepted ``--at`` forms, for ``--help``.
AT_HELP = """\
  a1, a2, ...          an added mass (its CG's vertical acceleration)
  NAME                 an added mass by its name, e.g. "driver seat"
  body                 the body CG
  body@x=X,y=Y         a body point, m from the CG (plane model: body@x=X), as in
                       --channel; the older form body:x=X,y=Y is read too"""

_MASS = re.compile(r"a(\d+)")


def parse_place(text: str, vehicle, *, where: str = "--at") -> MassPoint | BodyPoint:
    """The place `text` names on `vehicle` (module docstring).

    Raises
    ------
    InputError
        Text of none of the forms, naming the accepted ones and the
        vehicle's added masses; a bad body point.
    """
    raw = str(text).strip()
    low = raw.lower()
    m = _MASS.fullmatch(low)
    if m and int(m.group(1)) >= 1:
        return MassPoint(int(m.group(1)))
    masses = vehicle.added_masses
    named = [i for i, am in enumerate(masses, start=1) if am.name.strip().lower() == low]
    if named:
        return MassPoint(named[0])
    if low == "body":
        return BodyPoint(0.0, 0.0)
    if low.startswith("body@"):
        return BodyPoint.parse(raw, where=where)
    if low.startswith("body:"):  # the older --at form
        return BodyPoint.parse("body@" + raw[len("body:"):], where=where)
    return _unknown(raw, vehicle, where)


def _unknown(raw: str, vehicle, where: str):
    masses = vehicle.added_masses
    names = ", ".join(repr(am.name) for am in masses)
    known = f"a1..a{len(masses)} ({names})" if masses else "no added masses"
    raise InputError(f"{where}: unknown point {raw!r}; expected an added mass ({known}), body "
                     f"or body@x=X,y=Y")


def parse_point(text: str, vehicle, *, rotational: bool = False,
                where: str = "--at") -> ComfortPoint:
    """The comfort point `text` names: :func:`parse_place`, then ``comfort_point``."""
    return comfort_point(vehicle, parse_place(text, vehicle, where=where),
                         rotational=rotational, where=where)


def parse_points(texts: Iterable[str] | None, vehicle, *,
                 rotational: bool = False) -> tuple[ComfortPoint, ...]:
    """The points of repeated ``--at`` options (none: the library's default points)."""
    places = [parse_place(t, vehicle) for t in texts] if texts else None
    return comfort_points(vehicle, places, rotational=rotational, where="--at")
