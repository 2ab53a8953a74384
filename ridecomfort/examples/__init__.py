"""The built-in example vehicles, shipped as TOML files in this package.

``paper-4-wheel``  the paper's eqs. (5)-(6) case: reduced model, two one-point masses
``car``            2 axles, unsprung masses, a driver seat
``bus``            3 axles, air springs, two seats
``truck-8-wheel``  4 axles in the paper's order 1, 3, 2, 4; seat, power unit on 4 mounts, cargo
``half-car``       the plane model (bounce, pitch)
``car-anti-roll``  ``car`` with front and rear anti-roll bars
``bus-solid-axle`` ``bus`` with a solid (beam) drive axle
``truck-cab``      2 solid axles with bars, a cab on 4 mounts, a driver seat on the cab
"""

from __future__ import annotations

from importlib import resources

from ..exceptions import InputError
from ..model.vehicle import Vehicle, loads

__all__ = ["EXAMPLES", "example_names", "example_text", "load_example"]

#: Name -> one-line description, in the order ``example --list`` shows them.
EXAMPLES = {
    "paper-4-wheel": "the paper's eqs. (5)-(6): reduced model, 4 wheels, two seats on springs",
    "car": "two-axle car with unsprung masses and a driver seat",
    "bus": "three-axle coach on air springs, driver and passenger seats",
    "truck-8-wheel": "the paper's 8-wheel truck (axles 1, 3, 2, 4): seat, 4-mount power "
    "unit, cargo",
    "half-car": "plane half car (bounce, pitch) with unsprung masses and a seat",
    "car-anti-roll": "the two-axle car with front and rear anti-roll bars",
    "bus-solid-axle": "the three-axle coach with a solid (beam) drive axle",
    "truck-cab": "two-axle truck on solid axles with bars, a cab on 4 mounts, a seat in the cab",
}


def example_names() -> tuple[str, ...]:
    """Names of the built-in examples."""
    return tuple(EXAMPLES)


def example_text(name: str) -> str:
    """The TOML text of example `name`, to start a file from."""
    if name not in EXAMPLES:
        raise InputError(f"--example: unknown example {name!r}; expected one of "
                         f"{', '.join(EXAMPLES)}")
    return resources.files(__name__).joinpath(f"{name}.toml").read_text(encoding="utf-8")


def load_example(name: str) -> Vehicle:
    """The built-in example `name` as a validated :class:`~ridecomfort.model.vehicle.Vehicle`."""
    return loads(example_text(name), source=f"example {name}")
