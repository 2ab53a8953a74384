"""The built-in example vehicles, shipped as TOML files in this package.

``paper-4-wheel``  the paper's eqs. (5)-(6) case: reduced model, two one-point masses
``car``            2 axles, unsprung masses, a driver seat
``bus``            3 axles, air springs, two seats
``truck-8-wheel``  4 axles in the paper's order 1, 3, 2, 4; seat, power unit on 4 mounts, cargo
``half-car``       the plane model (bounce, pitch)
``car-anti-roll``  ``car`` with front and rear anti-roll bars
``bus-solid-axle`` ``bus`` with a solid (beam) drive axle
``truck-cab``      2 solid axles with bars, a cab on 4 mounts, a driver seat on the cab
``paper-eq5``      the paper's eq. (5) case: ``paper-4-wheel`` without its seats

and the paper's printed matrices, transcribed as printed (JSON files beside
them, read by :func:`ridecomfort.read_matrices`), each with the example it is
for, so that ``ridecomfort check --example paper-eq5 --against paper:eq5``
needs nothing but the installed package:

``paper:eq5``      eq. (5): C of the 4-wheel body, for ``paper-eq5`` (all 9 entries agree)
``paper:eq6``      eq. (6) and the printed part of ``[c22]``, for ``paper-4-wheel`` (the
                   roll-roll member is the paper's misprint)
"""

from __future__ import annotations

import contextlib
from collections.abc import Iterator
from dataclasses import dataclass
from importlib import resources
from pathlib import Path

from ..exceptions import InputError
from ..model.vehicle import Vehicle, loads

__all__ = ["EXAMPLES", "TRANSCRIPTIONS", "Transcription", "example_names", "example_text",
           "load_example", "transcription", "transcription_file"]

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
    "paper-eq5": "the paper's eq. (5): 'paper-4-wheel' without its seats (for paper:eq5)",
}

#: How a transcription is named on the command line: ``paper:eq5``.
PAPER_PREFIX = "paper:"


@dataclass(frozen=True)
class Transcription:
    """A matrix the paper prints, transcribed as printed, and the example it is for.

    Attributes
    ----------
    name : str
        ``"eq5"``, named ``paper:eq5`` on the command line.
    file : str
        The JSON file in this package (the keys of a matrices file).
    example : str
        The built-in vehicle whose matrices it prints.
    about : str
        One line for ``example --list``.
    """

    name: str
    file: str
    example: str
    about: str


#: Name -> the paper's printed matrices shipped with the package, in the paper's order.
TRANSCRIPTIONS = {t.name: t for t in (
    Transcription("eq5", "paper-eq5-printed-C.json", "paper-eq5",
                  "eq. (5) as printed: C of the 4-wheel body, no added masses"),
    Transcription("eq6", "paper-4-wheel-printed-C.json", "paper-4-wheel",
                  "eq. (6) and the printed part of [c22]: C with two seats"),
)}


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


def transcription(name: str) -> Transcription:
    """The shipped transcription `name` (``"eq5"`` or ``"paper:eq5"``).

    Raises
    ------
    InputError
        No such transcription; the message lists them.
    """
    key = name[len(PAPER_PREFIX):] if name.startswith(PAPER_PREFIX) else name
    if key not in TRANSCRIPTIONS:
        known = ", ".join(PAPER_PREFIX + k for k in TRANSCRIPTIONS)
        raise InputError(f"unknown paper transcription {PAPER_PREFIX + key!r}; expected one of "
                         f"{known}")
    return TRANSCRIPTIONS[key]


@contextlib.contextmanager
def transcription_file(name: str) -> Iterator[Path]:
    """A path of the shipped transcription `name` while the context lasts.

    Examples
    --------
    >>> from ridecomfort import read_matrices
    >>> with transcription_file("paper:eq5") as path:
    ...     read_matrices(path).dof
    ('body.z', 'body.roll', 'body.pitch')
    """
    t = transcription(name)
    with resources.as_file(resources.files(__name__).joinpath(t.file)) as path:
        yield path
