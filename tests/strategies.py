"""The suite's vehicle strategies: those the package ships for other projects' tests.

:mod:`ridecomfort.testing.strategies` draws whole vehicle descriptions (every
element the description supports); the tests import them from here.
"""

from ridecomfort.testing import added_mass_dicts, axle_dicts, vehicle_dicts, vehicles

__all__ = ["added_mass_dicts", "axle_dicts", "vehicle_dicts", "vehicles"]
