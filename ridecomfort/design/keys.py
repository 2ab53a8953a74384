"""Key paths into a vehicle description: ``axle[1].damper``, ``added_mass[2].mount[3].spring``.

A design study names what it varies by the file's own keys, 1-based like the
error messages and the DOF names (CONTRACT.md section 3):

=====================================  ============================================
``gravity``                            a key of the top level
``body.mass``                          a key of ``[body]``
``axle[1].damper``                     a key of the first ``[[axle]]``
``added_mass[2].x``                    a key of the second ``[[added_mass]]``
``added_mass[2].mount[3].spring``      a key of its third ``[[added_mass.mount]]``
=====================================  ============================================

Only number keys can be varied (not ``model``, ``name``, ``kind``, ...).  A
path is set on a copy of the description as the file gives it (a raw
mapping, not :meth:`Vehicle.to_dict`, so a key the file leaves to its
default, such as ``damper_lever_ratio`` following ``lever_ratio``, keeps
following it); the result is validated by :meth:`Vehicle.from_dict`, whose
messages start with the same path.
"""

from __future__ import annotations

import copy
import re
import tomllib
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from ..exceptions import InputError
from ..model.schema import TABLES
from ..model.vehicle import MAX_FILE_BYTES, Vehicle, read_text_capped

__all__ = ["KeyPath", "description", "with_values"]

_PART = re.compile(r"([a-z_]+)(?:\[(\d+)\])?$")
#: The keys with an index, and the tables their elements are.
_LISTS = {"axle": "axle", "added_mass": "added_mass", "mount": "mount"}


@dataclass(frozen=True)
class KeyPath:
    """A path to one number of a description.

    Attributes
    ----------
    text : str
        As written, 1-based: ``"axle[1].damper"``.
    parts : tuple of (str, int or None)
        ``(("axle", 0), ("damper", None))``: each key and its 0-based index.
    """

    text: str
    parts: tuple[tuple[str, int | None], ...]

    @classmethod
    def parse(cls, text: str) -> KeyPath:
        """Read ``body.mass``, ``axle[2].spring``, ... (syntax only; see :meth:`resolve`).

        Raises
        ------
        InputError
            Not of the form ``key``, ``table.key`` or ``list[i].key`` with i >= 1.
        """
        raw = str(text).strip()
        if not raw:
            raise InputError("key path: empty (e.g. axle[1].damper, body.mass)")
        parts = []
        for piece in raw.split("."):
            m = _PART.match(piece.strip())
            if not m:
                raise InputError(f"{raw}: not a key path (e.g. axle[1].damper, "
                                 f"added_mass[2].mount[3].spring, body.mass, gravity)")
            name, index = m.group(1), m.group(2)
            if index is not None and int(index) < 1:
                raise InputError(f"{raw}: indices start at 1, got [{index}]")
            parts.append((name, None if index is None else int(index) - 1))
        return cls(raw, tuple(parts))

    def __str__(self) -> str:
        return self.text

    def resolve(self, data: Mapping[str, Any]) -> str:
        """Check the path against a description; returns the number's unit.

        Raises
        ------
        InputError
            A table or list the description does not have, an index past its
            end, a key that is not a number key of that table.
        """
        table = ""
        node: Any = data
        where = ""
        for depth, (name, index) in enumerate(self.parts):
            last = depth == len(self.parts) - 1
            where = f"{where}.{name}" if where else name
            if last:
                if index is not None:
                    raise InputError(f"{self.text}: {name} is a number key, not a list")
                return self._unit(table, name, node)
            if index is None:
                if name != "body" or table:
                    raise InputError(f"{self.text}: {where} is not a table of the description "
                                     f"(body, axle[i], added_mass[i], added_mass[i].mount[k])")
                table, node = "body", node.get("body", {})
                continue
            if name not in _LISTS or (name == "mount") != (table == "added_mass"):
                raise InputError(f"{self.text}: {where} is not a list of the description "
                                 f"(axle[i], added_mass[i], added_mass[i].mount[k])")
            items = node.get(name, []) if isinstance(node, Mapping) else []
            if not isinstance(items, list) or index >= len(items):
                count = len(items) if isinstance(items, list) else 0
                raise InputError(f"{self.text}: the description has {count} {name} "
                                 f"entr{'y' if count == 1 else 'ies'}, got [{index + 1}]")
            table, node = name, items[index]
            where = f"{where}[{index + 1}]"
        raise AssertionError("unreachable")  # pragma: no cover

    def _unit(self, table: str, name: str, node: Any) -> str:
        if table == "added_mass":
            kind = node.get("kind") if isinstance(node, Mapping) else None
            keys = TABLES.get(f"added_mass {kind}", TABLES["added_mass one_point"])
        else:
            keys = TABLES[table]
        for key in keys:
            if key.name == name:
                if key.quantity is None:
                    raise InputError(f"{self.text}: {name!r} is not a number; a sweep varies "
                                     f"number keys only")
                return key.quantity.unit
        numbers = ", ".join(k.name for k in keys if k.quantity is not None)
        raise InputError(f"{self.text}: {name!r} is not a key of "
                         f"{'the top level' if not table else table}; its number keys are "
                         f"{numbers}")

    def value(self, data: Mapping[str, Any]) -> float:
        """The number at this path: the file's, or the default it leaves to (as validated)."""
        self.resolve(data)
        for source in (data, Vehicle.from_dict(data).to_dict()):
            node: Any = source
            for name, index in self.parts:
                node = node.get(name) if isinstance(node, Mapping) else None
                if index is not None:
                    node = node[index] if isinstance(node, list) and index < len(node) else None
            if isinstance(node, int | float) and not isinstance(node, bool):
                return float(node)
        raise InputError(f"{self.text}: no value in the description")

    def set(self, data: Mapping[str, Any], value: float) -> dict[str, Any]:
        """A copy of `data` with the number set; only the tables on the path are copied."""
        return _assign(data, self.parts, value)


def _assign(node: Mapping[str, Any], parts: tuple, value: float) -> dict[str, Any]:
    (name, index), rest = parts[0], parts[1:]
    out = dict(node)
    if not rest:
        out[name] = value
    elif index is None:
        out[name] = _assign(out.get(name, {}), rest, value)
    else:
        items = list(out[name])
        items[index] = _assign(items[index], rest, value)
        out[name] = items
    return out


def description(source: Any) -> dict[str, Any]:
    """A description as the file gives it: from a mapping, a TOML path, or a Vehicle.

    Parameters
    ----------
    source : mapping, str, pathlib.Path or Vehicle
        A mapping is copied; a path is read as TOML (at most 1 MB); a
        :class:`~ridecomfort.model.vehicle.Vehicle` gives its
        :meth:`~ridecomfort.model.vehicle.Vehicle.to_dict` (every default
        written out: then ``damper_lever_ratio`` no longer follows
        ``lever_ratio``).

    Raises
    ------
    InputError, VehicleSpecError
        An unreadable file, TOML that is not valid, a description that breaks
        a rule.
    """
    if isinstance(source, Vehicle):
        return source.to_dict()
    if isinstance(source, Mapping):
        data = copy.deepcopy(dict(source))
    elif isinstance(source, str | Path):
        text = read_text_capped(source, MAX_FILE_BYTES, "vehicle file")
        try:
            data = tomllib.loads(text)
        except (tomllib.TOMLDecodeError, RecursionError, ValueError):
            from ..model.vehicle import loads

            loads(text, source=str(source))        # raises, with the reader's own message
            raise                                  # pragma: no cover - loads raised
    else:
        raise InputError(f"vehicle: expected a Vehicle, a mapping or a TOML path, got "
                         f"{type(source).__name__}")
    Vehicle.from_dict(data)
    return data


def with_values(data: Mapping[str, Any], keys: tuple[KeyPath, ...], values) -> Vehicle:
    """The vehicle of `data` with ``keys[i]`` set to ``values[i]``, validated.

    Raises
    ------
    VehicleSpecError
        The point breaks a rule; the message starts with the key's path.
    """
    d: Mapping[str, Any] = data
    for key, v in zip(keys, values, strict=True):
        d = key.set(d, float(v))
    return Vehicle.from_dict(d)
