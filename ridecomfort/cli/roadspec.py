"""The ``--road`` mini-language: ``shape:name=value,...`` into a :class:`~ridecomfort.road.Road`."""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

from ..exceptions import InputError
from ..road import (
    DEFAULT_TRACK_WIDTH,
    ISO8608_BAND,
    ISO8608_CLASSES,
    ISO8608_LINES,
    TRACK_MODES,
    TRACKS,
    Bump,
    Pothole,
    Profile,
    Ramp,
    Road,
    Sine,
    iso8608,
    read_profile_csv,
    track_width,
)
from ..road.limits import (
    HEIGHT,
    LENGTH,
    LINES,
    SEED,
    SIGNED_HEIGHT,
    SPATIAL_FREQUENCY,
    START,
    TRACK_WIDTH,
    Count,
    Limit,
)

__all__ = ["ROAD_SHAPES", "parse_road", "parse_roads", "road_help"]

# a parameter's kind: a Limit or Count of ridecomfort.road.limits (a number in its
# plausible range), or "class", "track", "tracks", "interp", "path"
_P = tuple[Any, Any]  # (kind, default); default _REQUIRED for required
_REQUIRED = object()

#: Shape -> {parameter: (kind, default)} for :func:`parse_road`.
ROAD_SHAPES: Mapping[str, Mapping[str, _P]] = {
    "bump": {"height": (HEIGHT, _REQUIRED), "length": (LENGTH, _REQUIRED),
             "start": (START, 0.0), "track": ("track", "both")},
    "pothole": {"depth": (HEIGHT, _REQUIRED), "length": (LENGTH, _REQUIRED),
                "start": (START, 0.0), "track": ("track", "both")},
    "sine": {"amplitude": (HEIGHT, _REQUIRED), "wavelength": (LENGTH, _REQUIRED),
             "start": (START, 0.0), "track": ("track", "both")},
    "ramp": {"height": (SIGNED_HEIGHT, _REQUIRED), "length": (LENGTH, _REQUIRED),
             "start": (START, 0.0), "track": ("track", "both")},
    "iso8608": {"class": ("class", _REQUIRED), "seed": (SEED, 0),
                "tracks": ("tracks", "isotropic"), "track_width": (TRACK_WIDTH, None),
                "n_min": (SPATIAL_FREQUENCY, ISO8608_BAND[0]),
                "n_max": (SPATIAL_FREQUENCY, ISO8608_BAND[1]),
                "lines": (LINES, ISO8608_LINES), "track": ("track", "both")},
    "csv": {"file": ("path", _REQUIRED), "interp": ("interp", "linear"),
            "track": ("track", "both")},
    "flat": {},
}


def road_help() -> str:
    """The accepted shapes and parameters, for ``--help``; then the plausible ranges."""
    lines = []
    ranges: dict[str, Any] = {}
    for shape, params in ROAD_SHAPES.items():
        parts = []
        for name, (kind, default) in params.items():
            unit = f" {kind.unit}" if isinstance(kind, Limit) and kind.unit else ""
            if not isinstance(kind, str):
                ranges.setdefault(kind, None)
            if default is _REQUIRED:
                parts.append(f"{name}{unit}")
            elif default is None:
                parts.append(f"[{name}{unit}]")
            else:
                parts.append(f"[{name}={default}]")
        lines.append(f"  {shape}:{','.join(parts)}" if parts else f"  {shape}")
    width = max(len(k.name) for k in ranges)
    lines.append("  plausible ranges:")
    lines += [f"    {k.name:<{width}}  {k.text()}" for k in ranges]
    return "\n".join(lines)


def _value(shape: str, name: str, kind: Any, text: str) -> Any:
    where = f"--road {shape}: {name}"
    if isinstance(kind, Limit | Count):
        return kind.check(where, text)
    choices = {"class": tuple(ISO8608_CLASSES), "track": TRACKS, "tracks": TRACK_MODES,
               "interp": ("linear", "cubic")}.get(kind)
    if choices is not None:
        v = text.upper() if kind == "class" else text.lower()
        if v not in choices:
            raise InputError(f"{where}: expected one of {', '.join(choices)}, got {text!r}")
        return v
    if not text:
        raise InputError(f"{where}: must not be empty")
    return text  # path


def parse_road(spec: str, *, track_width: float | None = None) -> Road:
    """A road from its command-line form, ``shape:name=value,name=value``.

    ``bump:height=0.05,length=0.5,start=1.0,track=left``; ``track`` is
    ``left``, ``right`` or ``both`` (default).  Shapes and their parameters:
    :data:`ROAD_SHAPES` (also :func:`road_help`).  Values are numbers or
    words, never evaluated.

    Parameters
    ----------
    spec : str
    track_width : float, m, optional
        Default B of an ``iso8608`` road with isotropic tracks when the spec
        does not give ``track_width`` (the caller's vehicle track; else
        :data:`ridecomfort.road.DEFAULT_TRACK_WIDTH`, 1.5 m).

    Raises
    ------
    InputError
        An unknown shape or parameter, a missing or bad value, listing what
        is accepted.
    """
    text = str(spec).strip()
    shape, _, rest = text.partition(":")
    shape = shape.strip().lower()
    if shape not in ROAD_SHAPES:
        raise InputError(f"--road: unknown shape {shape!r}; expected one of "
                         f"{', '.join(ROAD_SHAPES)}")
    params = ROAD_SHAPES[shape]
    given: dict[str, str] = {}
    for item in (p for p in rest.split(",") if p.strip()) if rest.strip() else ():
        name, eq, val = item.partition("=")
        name = name.strip().lower()
        if not eq:
            raise InputError(f"--road {shape}: expected name=value, got {item.strip()!r}")
        if name not in params:
            accepted = ", ".join(params) or "no parameters"
            raise InputError(f"--road {shape}: unknown parameter {name!r}; expected {accepted}")
        if name in given:
            raise InputError(f"--road {shape}: parameter {name!r} given twice")
        given[name] = val.strip()
    values: dict[str, Any] = {}
    for name, (kind, default) in params.items():
        if name in given:
            values[name] = _value(shape, name, kind, given[name])
        elif default is _REQUIRED:
            raise InputError(f"--road {shape}: missing {name}; {shape} takes "
                             f"{', '.join(params)}")
        else:
            values[name] = default
    desc = text
    tr = values.get("track", "both")
    if shape == "flat":
        return Road.flat()
    if shape == "bump":
        prof: Profile = Bump(values["height"], values["length"], values["start"])
    elif shape == "pothole":
        prof = Pothole(values["depth"], values["length"], values["start"])
    elif shape == "sine":
        prof = Sine(values["amplitude"], values["wavelength"], values["start"])
    elif shape == "ramp":
        prof = Ramp(values["height"], values["length"], values["start"])
    elif shape == "iso8608":
        if values["n_max"] <= values["n_min"]:
            raise InputError(f"--road iso8608: n_max must be > n_min = {values['n_min']}, "
                             f"got {values['n_max']}")
        from ..dynamics.resources import require, road_bytes

        require(road_bytes(values["lines"]), what=f"{values['lines']} harmonic lines",
                option="--road iso8608: lines", remedy="fewer lines")
        tw = values["track_width"] or track_width or DEFAULT_TRACK_WIDTH
        return iso8608(values["class"], seed=values["seed"], tracks=values["tracks"],
                       track_width=tw, n_min=values["n_min"], n_max=values["n_max"],
                       lines=values["lines"], track=tr)
    else:  # csv
        road = read_profile_csv(values["file"], interp=values["interp"])
        if tr == "both":
            return road
        return Road.on(road.left, tr, desc)
    return Road.on(prof, tr, desc)


def parse_roads(specs, vehicle) -> Road:
    """The sum of the roads of several ``--road`` options, for `vehicle`.

    An ``iso8608`` road without ``track_width`` gets the vehicle's own,
    :func:`ridecomfort.road.track_width` (twice the mean half track), as
    :func:`ridecomfort.dynamics.frequency.iso8608_response` does.
    """
    width = track_width(vehicle)
    road = None
    for spec in specs:
        r = parse_road(spec, track_width=width)
        road = r if road is None else road + r
    return road
