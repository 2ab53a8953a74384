"""Which vehicle a system describes: the one given, else the one it was built from.

The dynamics functions that need the vehicle's geometry beside the system's
matrices (the axle positions for the wheelbase delay of CONTRACT.md section 8,
the wheel sides for the tracks, the wheel positions for derived channels)
take it as the keyword ``vehicle=``, default ``system.vehicle``
(:class:`ridecomfort.model.system.LinearSystem` keeps the
:class:`ridecomfort.model.vehicle.Vehicle` it was assembled from; a system built by
hand from matrices has none).  :func:`vehicle_of` is that default and the
check that the two belong together, in one place.
"""

from __future__ import annotations

from typing import Any

from ..exceptions import InputError

__all__ = ["vehicle_of"]


def vehicle_of(system: Any, vehicle: Any = None, *, where: str = "vehicle") -> Any:
    """The vehicle `system` describes: `vehicle`, else ``system.vehicle``; checked to fit.

    Parameters
    ----------
    system : LinearSystem
        ``M q'' + B q' + C q = Kh h + Bh h'`` (numeric or symbolic; only its
        ``inputs``, ``dof`` and ``vehicle`` are read).
    vehicle : Vehicle, optional
        The description the system was built from.  Default:
        ``system.vehicle``.
    where : str, optional
        The caller's name, the head of the error messages (``"simulate"``,
        ``"road_psd_response"``, ...).

    Returns
    -------
    Vehicle
        The vehicle given or the system's own.

    Raises
    ------
    InputError
        Neither a `vehicle` nor a ``system.vehicle``: ``"simulate: give
        vehicle=..., the description the system was built from (axle
        positions for the wheelbase delay)"``.  A vehicle whose road inputs
        or coordinates (names and order, CONTRACT.md section 4) differ from the
        system's: ``"...: the system (inputs h1, h2; 4 DOF) does not fit the
        vehicle (inputs h1L, h1R, h2L, h2R; 7 DOF)"``.  Equal counts are not
        enough (a car with unsprung masses and a reduced car with five seats
        both have 8 DOF and the inputs h1L ... h2R): the message then names
        the first coordinate that differs.
    """
    if vehicle is None:
        vehicle = getattr(system, "vehicle", None)
    if vehicle is None:
        raise InputError(f"{where}: give vehicle=..., the description the system was built "
                         f"from (axle positions for the wheelbase delay)")
    s_in, v_in = tuple(system.inputs), tuple(vehicle.inputs)
    s_dof, v_dof = tuple(system.dof), tuple(vehicle.dof)
    if s_in != v_in or s_dof != v_dof:
        detail = ""
        if s_in == v_in and len(s_dof) == len(v_dof):
            k = next(k for k, (a, b) in enumerate(zip(s_dof, v_dof, strict=True)) if a != b)
            detail = f": coordinate {k + 1} is {s_dof[k]} in the system, {v_dof[k]} in the vehicle"
        raise InputError(f"{where}: the system (inputs {', '.join(s_in)}; {len(s_dof)} DOF) does "
                         f"not fit the vehicle (inputs {', '.join(v_in)}; {len(v_dof)} DOF)"
                         f"{detail}")
    return vehicle
