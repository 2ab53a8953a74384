"""A reference model built straight from a vehicle file, bypassing ridecomfort's reader.

The two derivations share the vehicle description as ridecomfort reads it
(:mod:`ridecomfort.model`): the parser, its defaults, the DOF names.  An error
there reaches both sides alike and the cross-check cannot see it.  This
module reads the TOML (or the mapping) with nothing but the standard library
and numpy, applies CONTRACT.md's defaults and coordinate order by itself,
and builds M, B, C, Kh, Bh and F numerically, each element as a weighted
square of a row vector over (q, h): its compression (anti-roll bars, solid
axles and masses carried by masses included).  The tests compare it
with the formal assembly, so a slip in the shared reader is caught here.
"""

from __future__ import annotations

import math
import tomllib

import numpy as np

G0 = 9.80665


def reference(data: dict | str) -> dict:
    """``{"dof", "inputs", "M", "B", "C", "Kh", "Bh", "F"}`` of a description (TOML or dict)."""
    d = tomllib.loads(data) if isinstance(data, str) else data
    spatial = d.get("model", "spatial") == "spatial"
    unsprung = d.get("unsprung", True)
    g = d.get("gravity", G0)
    body_dof = ["z", "roll", "pitch"] if spatial else ["z", "pitch"]
    names: list[str] = []
    masses: list[float] = []
    for i, am in enumerate(d.get("added_mass", []), start=1):
        own = ["z"] if am["kind"] == "one_point" else body_dof
        names += [f"a{i}.{k}" for k in own]
        if am["kind"] == "one_point":
            masses.append(am["mass"])
        else:
            masses += [am["mass"]] + ([am["roll_inertia"]] if spatial else []) + \
                [am["pitch_inertia"]]
    names += [f"body.{k}" for k in body_dof]
    b = d["body"]
    masses += [b["mass"]] + ([b["roll_inertia"]] if spatial else []) + [b["pitch_inertia"]]
    wheels = []
    for j, a in enumerate(d["axle"], start=1):
        for side, y in ((("L", a["half_track"]), ("R", -a["half_track"])) if spatial
                        else (("", 0.0),)):
            wheels.append((f"w{j}{side}", f"h{j}{side}", a, y))
    if unsprung:
        for j, a in enumerate(d["axle"], start=1):
            if a.get("kind") == "solid":
                names += [f"axle{j}.z", f"axle{j}.roll"]
                masses += [a["axle_mass"], a["axle_roll_inertia"]]
            else:
                names += [f"{w}.z" for w, _, b, _ in wheels if b is a]
                masses += [a["unsprung_mass"] for _, _, b, _ in wheels if b is a]
    n = len(names)
    nodes = [w for w, _, a, _ in wheels if not unsprung and
             math.isfinite(a.get("tire", math.inf))]
    by_name = {am.get("name", f"added mass {i}"): i
               for i, am in enumerate(d.get("added_mass", []), start=1)}
    allq = names + [f"{w}.node" for w in nodes]
    inputs = [h for _, h, _, _ in wheels]
    N, H = len(allq), len(inputs)
    at = {name: k for k, name in enumerate(allq)}
    springs: list[tuple[float, np.ndarray]] = []
    dampers: list[tuple[float, np.ndarray]] = []

    def row() -> np.ndarray:
        return np.zeros(N + H)

    def point(owner: str, x: float, y: float) -> np.ndarray:
        r = row()
        r[at[f"{owner}.z"]] = 1.0
        if f"{owner}.pitch" not in at:          # a one-point mass: no rotation
            return r
        r[at[f"{owner}.pitch"]] = x
        if spatial:
            r[at[f"{owner}.roll"]] = -y
        return r

    def own(name: str) -> np.ndarray:
        r = row()
        r[at[name]] = 1.0
        return r

    def road(h: str) -> np.ndarray:
        r = row()
        r[N + inputs.index(h)] = 1.0
        return r

    for i, am in enumerate(d.get("added_mass", []), start=1):
        ex, ey = am["x"], am.get("y", 0.0)
        carrier = "body" if "on" not in am else f"a{by_name[am['on']]}"
        if am["kind"] == "one_point":
            u = point(carrier, ex, ey) - own(f"a{i}.z")
            springs.append((am["spring"], u))
            dampers.append((am.get("damper", 0.0), u))
            continue
        for mt in am["mount"]:
            dx, dy = mt["dx"], mt.get("dy", 0.0)
            u = point(carrier, ex + dx, ey + dy) - point(f"a{i}", dx, dy)
            springs.append((mt["spring"], u))
            dampers.append((mt.get("damper", 0.0), u))
    travel: dict[int, dict[str, np.ndarray]] = {}
    for w, h, a, y in wheels:
        r = a.get("lever_ratio", 1.0)
        rd = a.get("damper_lever_ratio", r)
        j = int(w[1:-1] if spatial else w[1:])
        if a.get("kind") == "solid":
            s = a["spring_half_track"] * (1 if y > 0 else -1)
            beam = own(f"axle{j}.z") - s * own(f"axle{j}.roll")
            tire_at = own(f"axle{j}.z") - y * own(f"axle{j}.roll")
            body = point("body", a["x"], s)
            springs.append((a["spring"] * r * r, beam - body))
            dampers.append((a.get("damper", 0.0) * rd * rd, beam - body))
            springs.append((a["tire"], road(h) - tire_at))
            dampers.append((a.get("tire_damping", 0.0), road(h) - tire_at))
            continue
        body = point("body", a["x"], y)
        if unsprung:
            travel.setdefault(j, {})[w[-1]] = own(f"{w}.z") - body
            zw = own(f"{w}.z")
            springs.append((a["spring"] * r * r, zw - body))
            dampers.append((a.get("damper", 0.0) * rd * rd, zw - body))
            springs.append((a["tire"], road(h) - zw))
            dampers.append((a.get("tire_damping", 0.0), road(h) - zw))
            continue
        wheel = own(f"{w}.node") if w in nodes else road(h)
        travel.setdefault(j, {})[w[-1]] = road(h) - body
        springs.append((a["spring"] * r * r, wheel - body))
        if w in nodes:
            springs.append((a["tire"], road(h) - wheel))
        dampers.append((a.get("damper", 0.0) * rd * rd, road(h) - body))

    for j, a in enumerate(d["axle"], start=1):
        k = a.get("anti_roll", 0.0) * a.get("anti_roll_lever_ratio", 1.0) ** 2
        if not (spatial and k):
            continue
        if a.get("kind") == "solid":           # body roll against the beam's roll
            springs.append((k, own("body.roll") - own(f"axle{j}.roll")))
        else:                                  # the travels' difference over the track
            springs.append((k, (travel[j]["L"] - travel[j]["R"]) / (2 * a["half_track"])))

    def form(elements) -> np.ndarray:
        K = np.zeros((N + H, N + H))
        for k, u in elements:
            K += k * np.outer(u, u)
        return K

    K, D = form(springs), form(dampers)
    C, Kh = K[:N, :N], -K[:N, N:]
    F = np.zeros(N)
    for k, name in enumerate(names):
        if name.endswith(".z"):
            F[k] = -g * masses[k]
    if nodes:                         # the massless nodes: static condensation
        kk, yy = slice(0, n), slice(n, N)
        S = np.linalg.solve(C[yy, yy], np.hstack([C[yy, kk], Kh[yy], F[yy, None]]))
        C, Kh, F = (C[kk, kk] - C[kk, yy] @ S[:, :n], Kh[kk] - C[kk, yy] @ S[:, n:n + H],
                    F[kk] - C[kk, yy] @ S[:, -1])
    return {"dof": tuple(names), "inputs": tuple(inputs), "M": np.diag(masses),
            "B": D[:n, :n], "C": C, "Kh": Kh, "Bh": -D[:n, N:], "F": F}
