"""The vehicle description of CONTRACT.md section 3, validated where it enters.

A description is read from TOML (:func:`load`, :func:`loads`) or from a plain
mapping (:meth:`Vehicle.from_dict`) into frozen dataclasses.  Every rule of
the specification is checked there, once, and all problems of one
description are reported together in a single :class:`VehicleSpecError`
whose lines each start with the key's path (``axle[2].tire: must be > 0,
got -3.0``).  Indices in paths are 1-based, as in the DOF names.

Derived per-wheel rates (one place, used by both derivations)::

    c_w = spring * lever_ratio**2                 wheel-rate spring
    k_w = damper * damper_lever_ratio**2          wheel-rate damper
    c_S = c_w * c_g / (c_w + c_g)                 paper eq. (1), reduced model
"""

from __future__ import annotations

import math
import tomllib
from collections.abc import Mapping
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

MODELS = ("spatial", "plane")
KINDS = ("one_point", "multi_point")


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
        Per wheel; None in the reduced model.
    number : int
        The axle's number in symbol names (``a{number}``, ``c{number}``, ...);
        its position in the list unless the file says otherwise.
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

    @property
    def wheel_spring(self) -> float:
        """Wheel-rate spring c_w = spring·lever_ratio², N/m (paper Fig. 3b)."""
        return self.spring * self.lever_ratio**2

    @property
    def wheel_damper(self) -> float:
        """Wheel-rate damper k_w = damper·damper_lever_ratio², N s/m."""
        return self.damper * self.damper_lever_ratio**2

    @property
    def series_spring(self) -> float:
        """Spring in series with the tire, c_Σ = c_w c_g / (c_w + c_g), N/m.

        Paper eq. (1); the lever of Fig. 3b is already in c_w.  A rigid tire
        (``tire = inf``) gives c_Σ = c_w.
        """
        cw, cg = self.wheel_spring, self.tire
        if math.isinf(cg):
            return cw
        return cw * cg / (cw + cg)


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

    # -- construction -----------------------------------------------------
    @classmethod
    def from_dict(cls, data: Any) -> Vehicle:
        """Validate a mapping shaped like the TOML description.

        Raises
        ------
        VehicleSpecError
            Listing every problem found, each starting with the key's path.
        """
        return _Parser().vehicle(data)

    def to_dict(self) -> dict[str, Any]:
        """The description as a plain mapping that :meth:`from_dict` accepts."""
        out: dict[str, Any] = {"name": self.name, "model": self.model, "unsprung": self.unsprung}
        body = {"mass": self.body.mass}
        if self.body.roll_inertia is not None:
            body["roll_inertia"] = self.body.roll_inertia
        body["pitch_inertia"] = self.body.pitch_inertia
        out["body"] = body
        axles = []
        for j, a in enumerate(self.axles, start=1):
            d: dict[str, Any] = {"x": a.x}
            if a.half_track is not None:
                d["half_track"] = a.half_track
            d.update(spring=a.spring, damper=a.damper, lever_ratio=a.lever_ratio,
                     damper_lever_ratio=a.damper_lever_ratio, tire=a.tire)
            if self.unsprung:
                d["tire_damping"] = a.tire_damping
                d["unsprung_mass"] = a.unsprung_mass
            if a.number != j:
                d["number"] = a.number
            axles.append(d)
        out["axle"] = axles
        added = []
        for am in self.added_masses:
            d = {"name": am.name, "kind": am.kind, "mass": am.mass}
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
        return _dump_toml(self.to_dict())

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
        """Wheel DOF: one per wheel with unsprung masses, 0 in the reduced model."""
        return len(self.wheels) if self.unsprung else 0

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
    def dof(self) -> tuple[str, ...]:
        """Names of the generalized coordinates in the paper's block order."""
        body = ("z", "roll", "pitch") if self.spatial else ("z", "pitch")
        names = []
        for i, am in enumerate(self.added_masses, start=1):
            for d in ("z",) if am.kind == "one_point" else body:
                names.append(f"a{i}.{d}")
        names += [f"body.{d}" for d in body]
        if self.unsprung:
            names += [f"{w.label}.z" for w in self.wheels]
        return tuple(names)

    @cached_property
    def inputs(self) -> tuple[str, ...]:
        """Names of the road inputs, one per wheel: ``h1L``, ``h1R``, ... (plane ``h1``)."""
        return tuple(f"h{w.axle + 1}{w.side}" for w in self.wheels)


def loads(text: str, *, source: str = "<string>") -> Vehicle:
    """Read a vehicle description from TOML text."""
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise VehicleSpecError(f"{source}: not valid TOML: {exc}") from None
    return Vehicle.from_dict(data)


def load(path: str | Path) -> Vehicle:
    """Read a vehicle description from a TOML file.

    Raises
    ------
    InputError
        The file cannot be read.
    VehicleSpecError
        It is not valid TOML or breaks a rule of the description.
    """
    p = Path(path)
    try:
        text = p.read_text(encoding="utf-8")
    except (OSError, UnicodeDecodeError) as exc:
        raise InputError(f"{path}: cannot read the vehicle file ({exc.__class__.__name__}: "
                         f"{getattr(exc, 'strerror', None) or exc})") from None
    return loads(text, source=str(path))


# -- validation -----------------------------------------------------------

_MISSING = object()


class _Parser:
    """Collects every problem of one description, each with its key path."""

    def __init__(self):
        self.problems: list[str] = []

    def fail(self, path: str, rule: str, value: Any = _MISSING) -> None:
        if value is _MISSING:
            self.problems.append(f"{path}: {rule}")
        else:
            self.problems.append(f"{path}: {rule}, got {_show(value)}")

    def table(self, data: Any, path: str) -> dict | None:
        if not isinstance(data, Mapping):
            self.fail(path, "must be a table", data)
            return None
        bad = [k for k in data if not isinstance(k, str)]
        if bad:
            self.fail(path, "keys must be strings", bad[0])
            return None
        return dict(data)

    def keys(self, data: dict, path: str, allowed: tuple[str, ...], ignored: tuple[str, ...] = (),
             note: str = "") -> None:
        for k in data:
            if k not in allowed and k not in ignored:
                where = f"{path}.{k}" if path else k
                self.fail(where, f"unknown key{note}; expected one of {', '.join(allowed)}")

    def number(self, data: dict, key: str, path: str, *, required: bool = True,
               default: float | None = None, rule: str = "any", allow_inf: bool = False,
               why: str = "") -> float | None:
        where = f"{path}.{key}" if path else key
        if key not in data:
            if required:
                self.fail(where, "required" + (f" {why}" if why else ""))
            return default
        v = data[key]
        if isinstance(v, bool) or not isinstance(v, int | float):
            self.fail(where, "must be a number", v)
            return default
        try:
            v = float(v)
        except OverflowError:
            self.fail(where, "must be a finite number", data[key])
            return default
        if math.isnan(v) or (math.isinf(v) and not (allow_inf and v > 0)):
            self.fail(where, "must be a finite number" if not allow_inf else
                      "must be a finite number or inf", v)
            return default
        if rule == ">0" and not v > 0:
            self.fail(where, "must be > 0", data[key])
            return default
        if rule == ">=0" and not v >= 0:
            self.fail(where, "must be >= 0", data[key])
            return default
        return v

    def text(self, data: dict, key: str, path: str, default: str) -> str:
        where = f"{path}.{key}" if path else key
        if key not in data:
            return default
        v = data[key]
        if not isinstance(v, str):
            self.fail(where, "must be a string", v)
            return default
        return v

    def choice(self, data: dict, key: str, path: str, options: tuple[str, ...],
               default: str | None) -> str | None:
        where = f"{path}.{key}" if path else key
        if key not in data:
            if default is None:
                self.fail(where, f"required; one of {', '.join(map(repr, options))}")
            return default
        v = data[key]
        if v not in options or not isinstance(v, str):
            self.fail(where, f"must be one of {', '.join(map(repr, options))}", v)
            return default
        return v

    def array(self, data: dict, key: str, path: str) -> list | None:
        where = f"{path}.{key}" if path else key
        v = data.get(key, [])
        if not isinstance(v, list | tuple):
            self.fail(where, "must be an array of tables ([[" + where + "]])", v)
            return None
        return list(v)

    # -- the description ----------------------------------------------------
    def vehicle(self, data: Any) -> Vehicle:
        top = self.table(data, "<vehicle>")
        if top is None:
            raise VehicleSpecError(self.problems)
        self.keys(top, "", ("name", "model", "unsprung", "body", "axle", "added_mass"))
        name = self.text(top, "name", "", "vehicle")
        model = self.choice(top, "model", "", MODELS, "spatial")
        spatial = model == "spatial"
        unsprung = top.get("unsprung", True)
        if not isinstance(unsprung, bool):
            self.fail("unsprung", "must be true or false", unsprung)
            unsprung = True

        body = self.body(top.get("body", _MISSING), spatial)
        axles_raw = self.array(top, "axle", "")
        axles: list[Axle] = []
        if axles_raw is not None:
            if len(axles_raw) < 2:
                self.fail("axle", f"at least 2 axles needed, got {len(axles_raw)}")
            for j, raw in enumerate(axles_raw, start=1):
                a = self.axle(raw, f"axle[{j}]", j, spatial, unsprung)
                if a is not None:
                    axles.append(a)
            self.axle_set(axles, len(axles_raw))
        added_raw = self.array(top, "added_mass", "")
        added: list[AddedMass] = []
        for i, raw in enumerate(added_raw or [], start=1):
            am = self.added_mass(raw, f"added_mass[{i}]", i, spatial)
            if am is not None:
                added.append(am)
        if self.problems:
            raise VehicleSpecError(self.problems)
        return Vehicle(name=name, model=model, unsprung=unsprung, body=body,
                       axles=tuple(axles), added_masses=tuple(added))

    def body(self, raw: Any, spatial: bool) -> Body | None:
        if raw is _MISSING:
            self.fail("body", "required ([body] with mass, roll_inertia, pitch_inertia)")
            return None
        d = self.table(raw, "body")
        if d is None:
            return None
        if spatial:
            self.keys(d, "body", ("mass", "roll_inertia", "pitch_inertia"))
        else:
            self.keys(d, "body", ("mass", "pitch_inertia"), ignored=("roll_inertia",))
        mass = self.number(d, "mass", "body", rule=">0")
        roll = self.number(d, "roll_inertia", "body", rule=">0",
                           why="in the spatial model") if spatial else None
        pitch = self.number(d, "pitch_inertia", "body", rule=">0")
        return Body(mass, roll, pitch)

    def axle(self, raw: Any, path: str, j: int, spatial: bool, unsprung: bool) -> Axle | None:
        d = self.table(raw, path)
        if d is None:
            return None
        used = ["x", "half_track", "spring", "damper", "lever_ratio", "damper_lever_ratio", "tire",
                "tire_damping", "unsprung_mass", "number"]
        ignored: tuple[str, ...] = ()
        if not spatial:
            used.remove("half_track")
            ignored += ("half_track",)
        if not unsprung:
            used.remove("tire_damping")
            used.remove("unsprung_mass")
            ignored += ("tire_damping", "unsprung_mass")
        self.keys(d, path, tuple(used), ignored)
        x = self.number(d, "x", path)
        b = self.number(d, "half_track", path, rule=">0",
                        why="in the spatial model") if spatial else None
        spring = self.number(d, "spring", path, rule=">0")
        damper = self.number(d, "damper", path, required=False, default=0.0, rule=">=0")
        lever = self.number(d, "lever_ratio", path, required=False, default=1.0, rule=">0")
        dlever = self.number(d, "damper_lever_ratio", path, required=False, default=lever,
                             rule=">0")
        if unsprung:
            tire = self.number(d, "tire", path, rule=">0", why="when unsprung = true")
            tdamp = self.number(d, "tire_damping", path, required=False, default=0.0, rule=">=0")
            mu = self.number(d, "unsprung_mass", path, rule=">0", why="when unsprung = true")
        else:
            tire = self.number(d, "tire", path, required=False, default=math.inf, rule=">0",
                               allow_inf=True)
            tdamp, mu = 0.0, None
        number = j
        if "number" in d:
            v = d["number"]
            if isinstance(v, bool) or not isinstance(v, int) or v < 1:
                self.fail(f"{path}.number", "must be a whole number >= 1", v)
            else:
                number = v
        values = (x, b if spatial else 0.0, spring, damper, lever, dlever, tire, tdamp,
                  mu if unsprung else 0.0)
        if any(v is None for v in values):
            return None
        return Axle(x, b, spring, damper, lever, dlever, tire, tdamp, mu, number)

    def axle_set(self, axles: list[Axle], count: int) -> None:
        if len(axles) != count or count < 2:
            return
        if len({a.x for a in axles}) < 2:
            self.fail("axle", "the axles need at least 2 different x, or body pitch has no "
                      f"stiffness; got x = {axles[0].x} for all")
        seen: dict[int, int] = {}
        for j, a in enumerate(axles, start=1):
            if a.number in seen:
                self.fail(f"axle[{j}].number", f"must be unique; axle[{seen[a.number]}] "
                          "has it too", a.number)
            seen.setdefault(a.number, j)

    def added_mass(self, raw: Any, path: str, i: int, spatial: bool) -> AddedMass | None:
        d = self.table(raw, path)
        if d is None:
            return None
        kind = self.choice(d, "kind", path, KINDS, None)
        name = self.text(d, "name", path, f"added mass {i}")
        if kind is None:
            return None
        ign_xy = () if spatial else ("y",)
        if kind == "one_point":
            used = ["name", "kind", "mass", "x", "y", "spring", "damper"]
            if not spatial:
                used.remove("y")
            self.keys(d, path, tuple(used), ign_xy, note=" for kind 'one_point'")
        else:
            used = ["name", "kind", "mass", "roll_inertia", "pitch_inertia", "x", "y", "mount"]
            ign = ign_xy
            if not spatial:
                used.remove("y")
                used.remove("roll_inertia")
                ign = ign + ("roll_inertia",)
            self.keys(d, path, tuple(used), ign, note=" for kind 'multi_point'")
        mass = self.number(d, "mass", path, rule=">0")
        x = self.number(d, "x", path)
        y = self.number(d, "y", path, why="in the spatial model") if spatial else None
        if kind == "one_point":
            spring = self.number(d, "spring", path, rule=">0")
            damper = self.number(d, "damper", path, required=False, default=0.0, rule=">=0")
            if None in (mass, x, spring, damper) or (spatial and y is None):
                return None
            return AddedMass(name, kind, mass, x, y, spring=spring, damper=damper)
        roll = self.number(d, "roll_inertia", path, rule=">0",
                           why="in the spatial model") if spatial else None
        pitch = self.number(d, "pitch_inertia", path, rule=">0")
        mounts_raw = self.array(d, "mount", path)
        mounts: list[Mount] = []
        ok = mounts_raw is not None
        for k, mraw in enumerate(mounts_raw or [], start=1):
            mpath = f"{path}.mount[{k}]"
            md = self.table(mraw, mpath)
            if md is None:
                ok = False
                continue
            if spatial:
                self.keys(md, mpath, ("dx", "dy", "spring", "damper"))
            else:
                self.keys(md, mpath, ("dx", "spring", "damper"), ignored=("dy",))
            dx = self.number(md, "dx", mpath)
            dy = self.number(md, "dy", mpath, why="in the spatial model") if spatial else None
            sp = self.number(md, "spring", mpath, rule=">0")
            dm = self.number(md, "damper", mpath, required=False, default=0.0, rule=">=0")
            if None in (dx, sp, dm) or (spatial and dy is None):
                ok = False
                continue
            mounts.append(Mount(dx, dy, sp, dm))
        if ok:
            self.mount_layout(mounts, f"{path}.mount", spatial)
        if None in (mass, x, pitch) or (spatial and (y is None or roll is None)) or not ok:
            return None
        return AddedMass(name, kind, mass, x, y, roll_inertia=roll, pitch_inertia=pitch,
                         mounts=tuple(mounts))

    def mount_layout(self, mounts: list[Mount], path: str, spatial: bool) -> None:
        if spatial:
            if len(mounts) < 3:
                self.fail(path, "a multi-point mass needs at least 3 mounts, not all on one "
                          f"line, or its roll or pitch has no stiffness; got {len(mounts)}")
                return
            x0, y0 = mounts[0].dx, mounts[0].dy
            scale = max(max(abs(m.dx - x0), abs(m.dy - y0)) for m in mounts)
            area = max(abs((a.dx - x0) * (b.dy - y0) - (b.dx - x0) * (a.dy - y0))
                       for a in mounts for b in mounts)
            if scale == 0 or area <= 1e-12 * scale**2:
                self.fail(path, "the mounts (dx, dy) must not all lie on one line, or a DOF "
                          "of the mass has no stiffness")
        else:
            if len({m.dx for m in mounts}) < 2:
                self.fail(path, "a multi-point mass in the plane model needs mounts at 2 or "
                          f"more distinct dx, or its pitch has no stiffness; got "
                          f"{len(mounts)} mount(s) at {len({m.dx for m in mounts})} dx")


def _show(value: Any) -> str:
    text = repr(value)
    return text if len(text) <= 60 else text[:57] + "..."


# -- TOML output ------------------------------------------------------------

def _toml_value(v: Any) -> str:
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, int):
        return str(v)
    if isinstance(v, float):
        if math.isinf(v):
            return "inf" if v > 0 else "-inf"
        return repr(v)
    if isinstance(v, str):
        import json

        return json.dumps(v, ensure_ascii=False)
    raise TypeError(f"cannot write {v!r} as TOML")


def _dump_toml(data: dict[str, Any]) -> str:
    lines: list[str] = []
    scalars = {k: v for k, v in data.items() if not isinstance(v, dict | list)}
    for k, v in scalars.items():
        lines.append(f"{k} = {_toml_value(v)}")

    def table(prefix: str, d: dict[str, Any], header: str) -> None:
        lines.append("")
        lines.append(header)
        for k, v in d.items():
            if not isinstance(v, dict | list):
                lines.append(f"{k} = {_toml_value(v)}")
        for k, v in d.items():
            if isinstance(v, list):
                for item in v:
                    table(f"{prefix}.{k}", item, f"[[{prefix}.{k}]]")

    for k, v in data.items():
        if isinstance(v, dict):
            table(k, v, f"[{k}]")
        elif isinstance(v, list):
            for item in v:
                table(k, item, f"[[{k}]]")
    return "\n".join(lines) + "\n"
