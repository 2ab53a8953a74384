"""This project as the oracle of another project's test suite.

A verification suite of another tool (a MATLAB model, a multibody code, a
student's own derivation) draws valid vehicles with the hypothesis strategies
and asserts that its matrices are the ones Lagrange's equation gives::

    from hypothesis import given
    from ridecomfort.testing import assert_matches_derivation, vehicles

    @given(vehicles(model="plane", max_added=0))
    def test_my_half_car(vehicle):
        assert_matches_derivation(vehicle, my_half_car_matrices(vehicle))

====================  ===========================================================
:mod:`.strategies`    :func:`vehicles`, :func:`vehicle_dicts`, :func:`vehicle_tomls`:
                      valid vehicles, every element of the description drawn
:mod:`.assertions`    :func:`assert_matches_derivation`: a user's M, B, C (Kh, Bh)
                      against the derivation, failing with the cross-check's report
====================  ===========================================================

Needs hypothesis (``pip install 'ridecomfort[testing]'``); without it,
importing this package raises an ImportError that says so.
"""

from __future__ import annotations

try:
    import hypothesis  # noqa: F401
except ImportError as exc:  # pragma: no cover - tested in a subprocess
    raise ImportError("ridecomfort.testing needs hypothesis, which is not installed: "
                      "pip install 'ridecomfort[testing]'") from exc

from .assertions import assert_matches_derivation
from .strategies import (
    GRAVITIES,
    added_mass_dicts,
    axle_dicts,
    vehicle_dicts,
    vehicle_tomls,
    vehicles,
)

__all__ = [
    "assert_matches_derivation",
    "vehicles",
    "vehicle_dicts",
    "vehicle_tomls",
    "axle_dicts",
    "added_mass_dicts",
    "GRAVITIES",
]
