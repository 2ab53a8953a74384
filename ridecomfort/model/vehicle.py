"""The vehicle description of CONTRACT.md section 3: what the file says, nothing derived.

A description is read from TOML (:func:`load`, :func:`loads`) or from a plain
mapping (:meth:`Vehicle.from_dict`) into frozen dataclasses.  Every rule of
the description is checked there, once, by :mod:`ridecomfort.model.reader`
against :mod:`ridecomfort.model.schema` (each key's unit, rule and plausible
range), and all problems of one description are reported together in a
single :class:`VehicleSpecError` whose lines each start with the key's
path (``axle[2].tire: must be > 0, got -3.0``).  Indices in paths are 1-based, as in the DOF names.

This is all the two derivations share: the numbers as read from the file
(springs at their own axes, lever ratios, tires, positions), the names of
the coordinates (CONTRACT.md section 4) and nothing computed from them.  A
wheel rate ``spring * lever_ratio**2`` or the series spring of the paper's
eq. (1) is the formal side's formula (:mod:`ridecomfort.derive.parameters`);
the energy side gets the same numbers from the lever's geometry and from
condensing the tire's node (:mod:`ridecomfort.derive.energy`), so the
cross-check proves them.
"""

from __future__ import annotations

import tomllib
from dataclasses import dataclass
from functools import cached_property
from pathlib import Path
from typing import Any

from ..exceptions import InputError, VehicleSpecError

__all__ = [
    "Body",
    "Axle",
    "Mount",
    "AddedMass",
    "Vehicle",
    "Wheel",
    "load",
    "loads",
]

#: The largest vehicle file read, bytes (a vehicle is a few kB; devices and pipes too).
MAX_FILE_BYTES = 1_000_000


@dataclass(frozen=True)
class Body:
    """Main sprung mass (without the added masses).

    Attributes
    ----------
    mass : float, kg
    roll_inertia : float or None, kg m²
        About x through the CG; None in the plane model.
    pitch_inertia : float, kg m²
        About y through the CG.
    """

    mass: float
    roll_inertia: float | None
    pitch_inertia: float


@dataclass(frozen=True)
class Axle:
    """One axle: two wheels (spatial) or one (plane) with identical data.

    Attributes
    ----------
    x : float, m
        Signed position ahead of the body CG.
    half_track : float or None, m
        b_j, centre plane to each wheel; None in the plane model.
    spring, damper : float, N/m and N s/m
        Suspension spring c_r and damper per wheel, at the spring's own axis.
    lever_ratio, damper_lever_ratio : float
        l/L of the paper's Fig. 3b for the spring and for the damper.
    tire, tire_damping : float, N/m and N s/m
        c_g and its damping per wheel; ``tire`` is ``inf`` for a rigid tire.
    unsprung_mass : float or None, kg
        Per wheel of an independent axle; None in the reduced model and for a
        solid axle.
    number : int
        The axle's number in symbol names (``a{number}``, ``c{number}``, ...);
        its position in the list unless the file says otherwise.
    kind : {"independent", "solid"}
        Independent wheels (a DOF each), or a solid (beam) axle with bounce
        and roll (spatial model with unsprung masses only).
    anti_roll, anti_roll_lever_ratio : float, N m/rad and 1
        The anti-roll bar's torsional rate as seen at the wheels (0: none)
        and its lever ratio (spatial model; ignored in the plane model).
    axle_mass, axle_roll_inertia : float or None, kg and kg m²
        The beam of a solid axle (None otherwise).
    spring_half_track : float or None, m
        A solid axle's springs and dampers at y = ±spring_half_track (its
        tires at ±half_track); None otherwise.
    """

    x: float
    half_track: float | None
    spring: float
    damper: float
    lever_ratio: float
    damper_lever_ratio: float
    tire: float
    tire_damping: float
    unsprung_mass: float | None
    number: int
    kind: str = "independent"
    anti_roll: float = 0.0
    anti_roll_lever_ratio: float = 1.0
    axle_mass: float | None = None
    axle_roll_inertia: float | None = None
    spring_half_track: float | None = None

    @property
    def solid(self) -> bool:
        """A solid (beam) axle."""
        return self.kind == "solid"


@dataclass(frozen=True)
class Mount:
    """One mount of a multi-point added mass, offsets from that mass's CG.

    Attributes
    ----------
    dx, dy : float, m
        Offsets; ``dy`` is None in the plane model.
    spring, damper : float, N/m and N s/m
    """

    dx: float
    dy: float | None
    spring: float
    damper: float


@dataclass(frozen=True)
class AddedMass:
    """A seat with its passenger, a power unit, cargo (paper Fig. 2).

    Attributes
    ----------
    name : str
    kind : {"one_point", "multi_point"}
    mass : float, kg
    x, y : float, m
        e_X, e_Y of the CG relative to the body CG; ``y`` None in the plane model.
    spring, damper : float or None, N/m and N s/m
        The single spring and damper of a one-point mass (None otherwise).
    roll_inertia, pitch_inertia : float or None, kg m²
        Of a multi-point mass (roll None in the plane model).
    mounts : tuple of Mount
        Of a multi-point mass; empty for a one-point mass.
    on : str or None
        The name of the added mass that carries it (a seat in a cab); None:
        the body.  Its ``x``, ``y`` are then measured from the carrier's CG.
    """

    name: str
    kind: str
    mass: float
    x: float
    y: float | None
    spring: float | None = None
    damper: float | None = None
    roll_inertia: float | None = None
    pitch_inertia: float | None = None
    mounts: tuple[Mount, ...] = ()
    on: str | None = None


@dataclass(frozen=True)
class Wheel:
    """A wheel's place: axle (0-based index), side ``"L"``/``"R"``/``""``, x, y in m."""

    axle: int
    side: str
    x: float
    y: float

    @property
    def label(self) -> str:
        return f"w{self.axle + 1}{self.side}"


@dataclass(frozen=True)
class Vehicle:
    """A validated vehicle description (CONTRACT.md section 3).

    Build it with :func:`load`, :func:`loads` or :meth:`from_dict`.
    """

    name: str
    model: str
    unsprung: bool
    body: Body
    axles: tuple[Axle, ...]
    added_masses: tuple[AddedMass, ...]
    gravity: float = 9.80665

    # -- construction -----------------------------------------------------
    @classmethod
    def from_dict(cls, data: Any) -> Vehicle:
        """Validate a mapping shaped like the TOML description.

        Raises
        ------
        VehicleSpecError
            Listing every problem found, each starting with the key's path.
        """
        from .reader import parse

        return parse(data)

    def to_dict(self) -> dict[str, Any]:
        """The description as a plain mapping that :meth:`from_dict` accepts."""
        out: dict[str, Any] = {"name": self.name, "model": self.model, "unsprung": self.unsprung,
                               "gravity": self.gravity}
        body = {"mass": self.body.mass}
        if self.body.roll_inertia is not None:
            body["roll_inertia"] = self.body.roll_inertia
        body["pitch_inertia"] = self.body.pitch_inertia
        out["body"] = body
        axles = []
        for j, a in enumerate(self.axles, start=1):
            d: dict[str, Any] = {"x": a.x}
            if a.solid:
                d["kind"] = "solid"
            if a.half_track is not None:
                d["half_track"] = a.half_track
            if a.solid:
                d["spring_half_track"] = a.spring_half_track
            d.update(spring=a.spring, damper=a.damper, lever_ratio=a.lever_ratio,
                     damper_lever_ratio=a.damper_lever_ratio, tire=a.tire)
            if self.unsprung:
                d["tire_damping"] = a.tire_damping
                if a.solid:
                    d.update(axle_mass=a.axle_mass, axle_roll_inertia=a.axle_roll_inertia)
                else:
                    d["unsprung_mass"] = a.unsprung_mass
            if a.anti_roll:
                d.update(anti_roll=a.anti_roll, anti_roll_lever_ratio=a.anti_roll_lever_ratio)
            if a.number != j:
                d["number"] = a.number
            axles.append(d)
        out["axle"] = axles
        added = []
        for am in self.added_masses:
            d = {"name": am.name, "kind": am.kind, "mass": am.mass}
            if am.on is not None:
                d["on"] = am.on
            if am.kind == "multi_point":
                if am.roll_inertia is not None:
                    d["roll_inertia"] = am.roll_inertia
                d["pitch_inertia"] = am.pitch_inertia
            d["x"] = am.x
            if am.y is not None:
                d["y"] = am.y
            if am.kind == "one_point":
                d["spring"] = am.spring
                d["damper"] = am.damper
            else:
                mounts = []
                for mt in am.mounts:
                    md: dict[str, Any] = {"dx": mt.dx}
                    if mt.dy is not None:
                        md["dy"] = mt.dy
                    md.update(spring=mt.spring, damper=mt.damper)
                    mounts.append(md)
                d["mount"] = mounts
            added.append(d)
        if added:
            out["added_mass"] = added
        return out

    def to_toml(self) -> str:
        """The description as TOML text that :func:`loads` reads back."""
        from .writer import dump_toml

        return dump_toml(self.to_dict())

    # -- layout (CONTRACT.md section 4) ---------------------------------------
    @property
    def spatial(self) -> bool:
        return self.model == "spatial"

    @property
    def p(self) -> int:
        """Body DOF: 3 (z, roll, pitch) spatial, 2 (z, pitch) plane."""
        return 3 if self.spatial else 2

    @property
    def n(self) -> int:
        """Added-mass DOF."""
        return sum(1 if a.kind == "one_point" else self.p for a in self.added_masses)

    @property
    def m(self) -> int:
        """Wheel-block DOF: one per wheel of an independent axle, two (bounce, roll) per solid
        axle, with unsprung masses; 0 in the reduced model."""
        if not self.unsprung:
            return 0
        per = 2 if self.spatial else 1
        return sum(2 if a.solid else per for a in self.axles)

    @cached_property
    def wheels(self) -> tuple[Wheel, ...]:
        """Every wheel, axle by axle in listed order, left then right."""
        out = []
        for j, a in enumerate(self.axles):
            if self.spatial:
                out.append(Wheel(j, "L", a.x, a.half_track))
                out.append(Wheel(j, "R", a.x, -a.half_track))
            else:
                out.append(Wheel(j, "", a.x, 0.0))
        return tuple(out)

    @cached_property
    def carriers(self) -> tuple[int | None, ...]:
        """For each added mass, the index of the added mass that carries it (None: the body)."""
        index = {am.name: i for i, am in enumerate(self.added_masses)}
        return tuple(None if am.on is None else index[am.on] for am in self.added_masses)

    @cached_property
    def dof(self) -> tuple[str, ...]:
        """Names of the generalized coordinates in the paper's block order (CONTRACT.md §4)."""
        body = ("z", "roll", "pitch") if self.spatial else ("z", "pitch")
        names = []
        for i, am in enumerate(self.added_masses, start=1):
            for d in ("z",) if am.kind == "one_point" else body:
                names.append(f"a{i}.{d}")
        names += [f"body.{d}" for d in body]
        if self.unsprung:
            for j, a in enumerate(self.axles, start=1):
                if a.solid:
                    names += [f"axle{j}.z", f"axle{j}.roll"]
                else:
                    names += [f"{w.label}.z" for w in self.wheels if w.axle == j - 1]
        return tuple(names)

    @cached_property
    def inputs(self) -> tuple[str, ...]:
        """Names of the road inputs, one per wheel: ``h1L``, ``h1R``, ... (plane ``h1``)."""
        return tuple(f"h{w.axle + 1}{w.side}" for w in self.wheels)


def loads(text: str, *, source: str = "<string>") -> Vehicle:
    """Read a vehicle description from TOML text.

    Raises
    ------
    VehicleSpecError
        Not valid TOML (also: nested too deeply, an integer too long), or a
        rule of the description broken.
    """
    if len(text) > MAX_FILE_BYTES:
        raise VehicleSpecError(f"{source}: a vehicle description is at most "
                               f"{MAX_FILE_BYTES:,} characters, got {len(text):,}")
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise VehicleSpecError(f"{source}: not valid TOML: {exc}") from None
    except RecursionError:
        raise VehicleSpecError(f"{source}: not valid TOML here: arrays or tables nested too "
                               f"deeply") from None
    except ValueError as exc:  # e.g. an integer beyond Python's digit limit
        raise VehicleSpecError(f"{source}: not valid TOML here: {exc}") from None
    return Vehicle.from_dict(data)


def read_text_capped(path: str | Path, limit: int, what: str) -> str:
    """A text file's contents, refusing more than `limit` bytes whatever the file is.

    Reads at most ``limit + 1`` bytes, so a device (``/dev/zero``) or a pipe
    that reports no size is refused as quickly as a large file.

    Raises
    ------
    InputError
        Unreadable, a directory, not UTF-8, or larger than `limit`.
    """
    p = Path(path)
    if str(path) == "":
        raise InputError(f"{what}: the path is empty")
    try:
        with open(p, "rb") as f:
            data = f.read(limit + 1)
    except OSError as exc:
        raise InputError(f"{path}: cannot read the {what} ({exc.__class__.__name__}: "
                         f"{exc.strerror or exc})") from None
    if len(data) > limit:
        raise InputError(f"{path}: the {what} is larger than {limit:,} bytes; refused")
    try:
        return data.decode("utf-8")
    except UnicodeDecodeError as exc:
        raise InputError(f"{path}: cannot read the {what} (not UTF-8 text: {exc.reason} at "
                         f"byte {exc.start})") from None


def load(path: str | Path) -> Vehicle:
    """Read a vehicle description from a TOML file (at most :data:`MAX_FILE_BYTES`).

    Raises
    ------
    InputError
        The file cannot be read, or is too large.
    VehicleSpecError
        It is not valid TOML or breaks a rule of the description.
    """
    return loads(read_text_capped(path, MAX_FILE_BYTES, "vehicle file"), source=str(path))
