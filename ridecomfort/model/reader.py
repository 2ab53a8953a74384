"""The reader of a description: a :class:`Vehicle` from the mapping of a TOML file.

It applies the declarations of :mod:`ridecomfort.model.schema` (each key's
rule and plausible range) and the rules that join keys (mounts, carriers,
solid axles; CONTRACT.md sections 3-6).  Every problem of one description is
reported at once, each line starting with the key's path, 1-based like the
DOF names::

    axle[2].tire: must be > 0, got -3.0
    body.mass: must be at most 1e+06 kg (plausible range, CONTRACT.md section 3), got 5e+09
"""

from __future__ import annotations

import math
import numbers
from collections.abc import Mapping
from typing import Any

from ..exceptions import VehicleSpecError
from .schema import AXLE_KINDS, KINDS, LIMITS, MODELS, TABLES, Key
from .vehicle import AddedMass, Axle, Body, Mount, Vehicle

__all__ = ["parse", "MAX_PROBLEMS"]

try:                                   # numpy's bool is no number either (not a Real)
    from numpy import bool_ as np_bool
except ImportError:                    # pragma: no cover - numpy is a dependency
    np_bool = bool


def parse(data: Any) -> Vehicle:
    """A :class:`Vehicle` from a mapping shaped like the TOML description.

    Raises
    ------
    VehicleSpecError
        Every problem found, each starting with the key's path.
    """
    return _Parser().vehicle(data)


_MISSING = object()
#: At most this many problems are listed; the count of the rest is given.
MAX_PROBLEMS = 20


def _keys(table: str) -> dict[str, Key]:
    return {k.name: k for k in TABLES[table]}


class _Parser:
    """Collects every problem of one description, each with its key path."""

    def __init__(self):
        self.problems: list[str] = []

    def fail(self, path: str, rule: str, value: Any = _MISSING) -> None:
        if value is _MISSING:
            self.problems.append(f"{path}: {rule}")
        else:
            self.problems.append(f"{path}: {rule}, got {_show(value)}")

    def error(self) -> VehicleSpecError:
        shown = self.problems[:MAX_PROBLEMS]
        rest = len(self.problems) - len(shown)
        if rest:
            shown.append(f"... and {rest} more problem{'s' if rest > 1 else ''}")
        return VehicleSpecError(shown)

    def table(self, data: Any, path: str) -> dict | None:
        if not isinstance(data, Mapping):
            self.fail(path, "must be a table", data)
            return None
        bad = [k for k in data if not isinstance(k, str)]
        if bad:
            self.fail(path, "keys must be strings", bad[0])
            return None
        return dict(data)

    def keys(self, data: dict, path: str, table: str, spatial: bool, unsprung: bool,
             note: str = "", extra: tuple[str, ...] = ()) -> None:
        """Unknown keys are errors; keys of the other model are accepted and ignored."""
        known = _keys(table)
        used = [k.name for k in known.values() if self._used(k, spatial, unsprung)] + list(extra)
        for k in data:
            if k not in known and k not in extra:
                where = f"{path}.{k}" if path else k
                self.fail(where, f"unknown key{note}; expected one of {', '.join(used)}")

    @staticmethod
    def _used(key: Key, spatial: bool, unsprung: bool) -> bool:
        if key.needed.startswith("spatial"):
            return spatial
        if key.needed.startswith("unsprung"):
            return unsprung
        return True

    def number(self, data: dict, path: str, table: str, key: str, *, spatial: bool = True,
               unsprung: bool = True, required: bool | None = None, default: Any = _MISSING,
               allow_inf: bool = False, why: str = "") -> float | None:
        """The value of a numeric key, checked against its quantity (None if bad or unused).

        `required` overrides the key's own rule; `default` its default.
        """
        spec = _keys(table)[key]
        q = spec.quantity
        where = f"{path}.{key}" if path else key
        if not self._used(spec, spatial, unsprung):
            return None
        if key not in data:
            needed = spec.needed in ("required", "spatial", "unsprung", "solid") \
                if required is None else required
            if needed:
                reason = why or {"spatial": "in the spatial model",
                                 "unsprung": "when unsprung = true"}.get(spec.needed, "")
                self.fail(where, "required" + (f" {reason}" if reason else ""))
                return None
            return spec.default if default is _MISSING else default
        raw = data[key]
        if isinstance(raw, bool | np_bool) or not isinstance(raw, numbers.Real):
            self.fail(where, "must be a number", raw)
            return None
        try:
            v = float(raw)
        except OverflowError:
            self.fail(where, "must be a finite number", raw)
            return None
        if math.isnan(v) or (math.isinf(v) and not (allow_inf and v > 0)):
            self.fail(where, "must be a finite number or inf" if allow_inf else
                      "must be a finite number", raw)
            return None
        if math.isinf(v):
            return v
        if q.sign == "positive" and not v > 0:
            self.fail(where, "must be > 0", raw)
            return None
        if q.sign == "nonneg" and not v >= 0:
            self.fail(where, "must be >= 0", raw)
            return None
        unit = f" {q.unit}" if q.unit else ""
        plausible = f"(plausible range {q.range_text()}, CONTRACT.md section 3)"
        if abs(v) > q.high:
            self.fail(where, f"must be at most {q.high:g}{unit} in magnitude {plausible}", raw)
            return None
        if q.sign != "signed" and v != 0 and v < q.low:
            self.fail(where, f"must be at least {q.low:g}{unit} {plausible}", raw)
            return None
        return v

    def text(self, data: dict, key: str, path: str, default: str) -> str:
        where = f"{path}.{key}" if path else key
        if key not in data:
            return default
        v = data[key]
        if not isinstance(v, str):
            self.fail(where, "must be a string", v)
            return default
        if len(v) > LIMITS["name"][1]:
            self.fail(where, f"must be at most {LIMITS['name'][1]} characters, got "
                      f"{len(v)} characters")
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
        if not isinstance(v, str) or v not in options:
            self.fail(where, f"must be one of {', '.join(map(repr, options))}", v)
            return default
        return v

    def array(self, data: dict, key: str, path: str) -> list | None:
        where = f"{path}.{key}" if path else key
        v = data.get(key, [])
        if not isinstance(v, list | tuple):
            self.fail(where, "must be an array of tables ([[" + where + "]])", v)
            return None
        lo, hi = LIMITS[key]
        if len(v) > hi:
            self.fail(where, f"at most {hi} allowed (CONTRACT.md section 3), got {len(v)}")
            return None
        return list(v)

    # -- the description --------------------------------------------------------------
    def vehicle(self, data: Any) -> Vehicle:
        top = self.table(data, "<vehicle>")
        if top is None:
            raise self.error()
        self.keys(top, "", "", True, True, extra=("body", "axle", "added_mass"))
        name = self.text(top, "name", "", "vehicle")
        model = self.choice(top, "model", "", MODELS, "spatial")
        spatial = model == "spatial"
        unsprung = top.get("unsprung", True)
        if not isinstance(unsprung, bool):
            self.fail("unsprung", "must be true or false", unsprung)
            unsprung = True
        gravity = self.number(top, "", "", "gravity")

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
        self.carriers(added, len(added_raw or []))
        if self.problems:
            raise self.error()
        return Vehicle(name=name, model=model, unsprung=unsprung, body=body,
                       axles=tuple(axles), added_masses=tuple(added), gravity=gravity)

    def body(self, raw: Any, spatial: bool) -> Body | None:
        if raw is _MISSING:
            self.fail("body", "required ([body] with mass, roll_inertia, pitch_inertia)")
            return None
        d = self.table(raw, "body")
        if d is None:
            return None
        self.keys(d, "body", "body", spatial, True)
        mass = self.number(d, "body", "body", "mass")
        roll = self.number(d, "body", "body", "roll_inertia", spatial=spatial)
        pitch = self.number(d, "body", "body", "pitch_inertia")
        if mass is None or pitch is None or (spatial and roll is None):
            return None
        return Body(mass, roll, pitch)

    def axle(self, raw: Any, path: str, j: int, spatial: bool, unsprung: bool) -> Axle | None:
        d = self.table(raw, path)
        if d is None:
            return None
        self.keys(d, path, "axle", spatial, unsprung)
        ok = True

        def num(key: str, **kw):
            nonlocal ok
            before = len(self.problems)
            v = self.number(d, path, "axle", key, spatial=spatial, unsprung=unsprung, **kw)
            ok = ok and len(self.problems) == before
            return v

        kind = self.choice(d, "kind", path, AXLE_KINDS, "independent")
        solid = kind == "solid"
        if solid and not (spatial and unsprung):
            self.fail(f"{path}.kind", "'solid' needs model = 'spatial' and unsprung = true "
                      "(its beam rolls, on its tires)")
            ok = False
        wrong = ("unsprung_mass",) if solid else ("axle_mass", "axle_roll_inertia",
                                                  "spring_half_track")
        for key in wrong:
            if key in d:
                self.fail(f"{path}.{key}", "only for a solid axle (kind = 'solid')" if not solid
                          else "not used by a solid axle: give axle_mass, the whole beam's")
                ok = False
        x = num("x")
        b = num("half_track")
        spring = num("spring")
        damper = num("damper")
        lever = num("lever_ratio")
        dlever = num("damper_lever_ratio", default=lever)
        bar = num("anti_roll")
        bar_lever = num("anti_roll_lever_ratio")
        beam = roll = s = None
        if unsprung:
            tire = num("tire", required=True, why="when unsprung = true")
            tdamp = num("tire_damping")
            mu = None if solid else num("unsprung_mass")
            if solid:
                beam, roll, s = (num(k, required=True, why="for a solid axle")
                                 for k in ("axle_mass", "axle_roll_inertia", "spring_half_track"))
        else:
            tire = num("tire", allow_inf=True)
            tdamp, mu = 0.0, None
        number = j
        if "number" in d:
            v = d["number"]
            if isinstance(v, bool | np_bool) or not isinstance(v, numbers.Integral) \
                    or not 1 <= v <= 10_000:
                self.fail(f"{path}.number", "must be a whole number from 1 to 10000", v)
                ok = False
            else:
                number = int(v)
        if not ok:
            return None
        if not spatial:
            bar, bar_lever = 0.0, 1.0           # accepted and ignored: no roll in the plane
        return Axle(x, b, spring, damper, lever, dlever, tire, tdamp, mu, number, kind,
                    bar or 0.0, bar_lever if bar_lever is not None else 1.0, beam, roll, s)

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
        table = f"added_mass {kind}"
        self.keys(d, path, table, spatial, True, note=f" for kind '{kind}'")
        ok = True

        def num(key: str, src: dict = d, where: str = path, tab: str = table):
            nonlocal ok
            before = len(self.problems)
            v = self.number(src, where, tab, key, spatial=spatial)
            ok = ok and len(self.problems) == before
            return v

        mass, x, y = num("mass"), num("x"), num("y")
        on = None
        if "on" in d:
            on = d["on"]
            if not isinstance(on, str) or not on.strip():
                self.fail(f"{path}.on", "must be the name of another added mass", on)
                ok, on = False, None
        if kind == "one_point":
            spring, damper = num("spring"), num("damper")
            if not ok:
                return None
            return AddedMass(name, kind, mass, x, y, spring=spring, damper=damper, on=on)
        roll, pitch = num("roll_inertia"), num("pitch_inertia")
        mounts_raw = self.array(d, "mount", path)
        mounts: list[Mount] = []
        ok = ok and mounts_raw is not None
        for k, mraw in enumerate(mounts_raw or [], start=1):
            mpath = f"{path}.mount[{k}]"
            md = self.table(mraw, mpath)
            if md is None:
                ok = False
                continue
            self.keys(md, mpath, "mount", spatial, True)
            vals = [num(key, md, mpath, "mount") for key in ("dx", "dy", "spring", "damper")]
            if ok:
                mounts.append(Mount(*vals))
        if ok:
            self.mount_layout(mounts, f"{path}.mount", spatial)
        if not ok:
            return None
        return AddedMass(name, kind, mass, x, y, roll_inertia=roll, pitch_inertia=pitch,
                         mounts=tuple(mounts), on=on)

    def carriers(self, added: list[AddedMass], count: int) -> None:
        """Every ``on`` names one other added mass, and nothing carries itself (no cycles)."""
        if len(added) != count:
            return
        names: dict[str, list[int]] = {}
        for i, am in enumerate(added, start=1):
            names.setdefault(am.name, []).append(i)
        for i, am in enumerate(added, start=1):
            if am.on is None:
                continue
            where = f"added_mass[{i}].on"
            found = names.get(am.on, [])
            if not found:
                known = ", ".join(repr(n) for n in names) or "none"
                self.fail(where, f"must name another added mass (names: {known})", am.on)
            elif len(found) > 1:
                self.fail(where, f"the name is not unique: added_mass"
                          f"{[k for k in found]} are all called {am.on!r}")
            elif found[0] == i:
                self.fail(where, "an added mass cannot carry itself", am.on)
        if self.problems:
            return
        carrier = {i: names[am.on][0] for i, am in enumerate(added, start=1) if am.on}
        for i, c in carrier.items():
            am, by = added[i - 1], added[c - 1]
            if by.kind != "one_point":
                continue
            if am.kind == "multi_point":
                self.fail(f"added_mass[{i}].on", f"a multi-point mass needs a carrier that "
                          f"turns with it (the body or a multi-point mass); {by.name!r} is a "
                          "one-point mass", am.on)
                continue
            for key, value in (("x", am.x), ("y", am.y)):
                if value not in (None, 0.0):
                    self.fail(f"added_mass[{i}].{key}", f"must be 0 on the one-point mass "
                              f"{by.name!r}: it moves as a point, so what it carries hangs at "
                              "its CG", value)
        for start in carrier:
            seen, k = [start], carrier[start]
            while k in carrier and k not in seen:
                seen.append(k)
                k = carrier[k]
            if k in seen:
                loop = seen[seen.index(k):] + [k]
                self.fail(f"added_mass[{start}].on", "the carriers form a cycle: " + " -> ".join(
                    f"added_mass[{j}] ({added[j - 1].name!r})" for j in loop))
                return

    def mount_layout(self, mounts: list[Mount], path: str, spatial: bool) -> None:
        """Enough mounts, not on one line: every DOF of the mass has stiffness.  O(k)."""
        if spatial:
            if len(mounts) < 3:
                self.fail(path, "a multi-point mass needs at least 3 mounts, not all on one "
                          f"line, or its roll or pitch has no stiffness; got {len(mounts)}")
                return
            # the points span a plane iff the 2 x 2 scatter matrix about their mean is regular
            n = len(mounts)
            mx = sum(m.dx for m in mounts) / n
            my = sum(m.dy for m in mounts) / n
            sxx = sum((m.dx - mx) ** 2 for m in mounts)
            syy = sum((m.dy - my) ** 2 for m in mounts)
            sxy = sum((m.dx - mx) * (m.dy - my) for m in mounts)
            if sxx * syy - sxy * sxy <= 1e-12 * (sxx + syy) ** 2:
                self.fail(path, "the mounts (dx, dy) must not all lie on one line, or a DOF "
                          "of the mass has no stiffness")
        else:
            if len({m.dx for m in mounts}) < 2:
                self.fail(path, "a multi-point mass in the plane model needs mounts at 2 or "
                          f"more distinct dx, or its pitch has no stiffness; got "
                          f"{len(mounts)} mount(s) at {len({m.dx for m in mounts})} dx")


def _show(value: Any) -> str:
    if isinstance(value, int) and not isinstance(value, bool) and abs(value) > 10**30:
        bits = abs(value).bit_length()
        if bits < 14000:                            # str() is exact below its 4300-digit cap
            return f"an integer of {len(str(abs(value)))} digits"
        return f"an integer of about {int(bits * math.log10(2)) + 1} digits"
    text = repr(value)
    return text if len(text) <= 60 else text[:57] + "..."
