"""Random vehicle families for ``ridecomfort check --family``.

Draws valid descriptions (CONTRACT.md section 3) over the whole class the
description allows: 2-4 axles (or any range), both models, with and without
unsprung masses, one-point and multi-point added masses with 2-5 mounts,
lever ratios, zero and non-zero dampers, rigid and elastic tires in the
reduced model, gravity (standard, other planets', none), and the elements
beyond the paper: anti-roll bars, solid axles, masses carried by masses.

Seeding.  Vehicle k of the family with seed S (0-based here; ``check
--family`` prints it 1-based) is drawn from its own generator,
``numpy.random.default_rng(SeedSequence(S, spawn_key=(k,)))``, which is
``SeedSequence(S).spawn(k + 1)[k]``: numpy's rule for independent child
streams.  So vehicle k is the same whether the family is drawn in one loop,
in chunks, or on the workers of a cluster in any order
(:mod:`ridecomfort.derive.campaign`), and any one vehicle can be drawn alone
(:func:`family_vehicle`).
"""

from __future__ import annotations

from collections.abc import Iterator
from typing import Any

import numpy as np

from ..exceptions import InputError
from ..model.vehicle import Vehicle

__all__ = ["random_vehicle_dict", "random_vehicles", "family_vehicle", "vehicle_rng",
           "check_seed"]


def _u(rng: np.random.Generator, lo: float, hi: float) -> float:
    return float(rng.uniform(lo, hi))


def _log(rng: np.random.Generator, lo: float, hi: float) -> float:
    return float(np.exp(rng.uniform(np.log(lo), np.log(hi))))


def _axle(rng: np.random.Generator, x: float, spatial: bool, unsprung: bool) -> dict[str, Any]:
    d: dict[str, Any] = {"x": round(x, 4)}
    if spatial:
        d["half_track"] = _u(rng, 0.4, 1.2)
    d["spring"] = _log(rng, 1e4, 1e6)
    d["damper"] = 0.0 if rng.random() < 0.2 else _log(rng, 500.0, 3e4)
    if rng.random() < 0.5:
        d["lever_ratio"] = _u(rng, 0.5, 1.2)
        if rng.random() < 0.5:
            d["damper_lever_ratio"] = _u(rng, 0.5, 1.2)
    if unsprung:
        d["tire"] = _log(rng, 1e5, 2e6)
        d["tire_damping"] = 0.0 if rng.random() < 0.5 else _u(rng, 10.0, 1500.0)
        d["unsprung_mass"] = _log(rng, 20.0, 700.0)
    elif rng.random() < 0.7:
        d["tire"] = float("inf") if rng.random() < 0.2 else _log(rng, 1e5, 2e6)
    return d


def _added(rng: np.random.Generator, spatial: bool) -> dict[str, Any]:
    kind = "one_point" if rng.random() < 0.5 else "multi_point"
    d: dict[str, Any] = {"kind": kind, "mass": _log(rng, 20.0, 3000.0), "x": _u(rng, -3.0, 3.0)}
    if spatial:
        d["y"] = _u(rng, -0.8, 0.8)
    if kind == "one_point":
        d["spring"] = _log(rng, 5e3, 5e6)
        d["damper"] = 0.0 if rng.random() < 0.2 else _log(rng, 50.0, 5e3)
        return d
    d["pitch_inertia"] = _log(rng, 5.0, 800.0)
    if spatial:
        d["roll_inertia"] = _log(rng, 5.0, 500.0)
    count = int(rng.integers(3 if spatial else 2, 6))
    corners = [(1, 1), (-1, -1), (1, -1), (-1, 1), (0.3, 0.0)]
    mounts = []
    for k in range(count):
        sx, sy = corners[k]
        m: dict[str, Any] = {"dx": sx * _u(rng, 0.15, 0.7)}
        if spatial:
            m["dy"] = sy * _u(rng, 0.15, 0.5)
        m["spring"] = _log(rng, 5e4, 2e6)
        m["damper"] = 0.0 if rng.random() < 0.3 else _log(rng, 100.0, 3e3)
        mounts.append(m)
    d["mount"] = mounts
    return d


def random_vehicle_dict(rng: np.random.Generator, *, axles: tuple[int, int] = (2, 4),
                        max_added: int = 3) -> dict[str, Any]:
    """One random valid description as a mapping.

    Parameters
    ----------
    rng : numpy.random.Generator
    axles : (int, int), optional
        Smallest and largest axle count (default 2 to 4: 4 to 8 wheels).
    max_added : int, optional
        Largest number of added masses.
    """
    spatial = bool(rng.random() < 0.7)
    unsprung = bool(rng.random() < 0.6)
    n_axles = int(rng.integers(axles[0], axles[1] + 1))
    # axle positions from front to rear, at least 0.5 m apart overall
    front = _u(rng, 0.8, 3.5)
    rear = -_u(rng, 0.8, 4.0)
    xs = [front, rear] + [_u(rng, rear, front) for _ in range(n_axles - 2)]
    order = rng.permutation(n_axles)
    d: dict[str, Any] = {
        "name": "random vehicle",
        "model": "spatial" if spatial else "plane",
        "unsprung": unsprung,
        "body": {"mass": _log(rng, 500.0, 30000.0), "pitch_inertia": _log(rng, 500.0, 3e5)},
        "axle": [_axle(rng, xs[k], spatial, unsprung) for k in order],
    }
    if spatial:
        d["body"]["roll_inertia"] = _log(rng, 200.0, 4e4)
    added = [_added(rng, spatial) for _ in range(int(rng.integers(0, max_added + 1)))]
    if added:
        d["added_mass"] = added
    if rng.random() < 0.3:                  # else the default, standard gravity
        d["gravity"] = float(rng.choice([0.0, 1.62, 3.71, 9.81]))
    _beyond_the_paper(rng, d, spatial, unsprung)
    return d


def _beyond_the_paper(rng: np.random.Generator, d: dict[str, Any], spatial: bool,
                      unsprung: bool) -> None:
    """Anti-roll bars, solid axles and masses carried by masses, drawn into `d`."""
    if spatial:
        for a in d["axle"]:
            if rng.random() < 0.35:
                a["anti_roll"] = _log(rng, 1e3, 3e5)
                if rng.random() < 0.4:
                    a["anti_roll_lever_ratio"] = _u(rng, 0.5, 1.2)
        if unsprung and rng.random() < 0.35:
            a = d["axle"][int(rng.integers(len(d["axle"])))]
            a["kind"] = "solid"
            mu = a.pop("unsprung_mass")
            a["axle_mass"] = 2.0 * mu * _u(rng, 1.0, 1.6)
            a["axle_roll_inertia"] = a["axle_mass"] * a["half_track"] ** 2 * _u(rng, 0.3, 0.7)
            a["spring_half_track"] = a["half_track"] * _u(rng, 0.45, 0.9)
    added = d.get("added_mass", [])
    for i, am in enumerate(added):
        am["name"] = f"mass {i + 1}"
    for i in range(1, len(added)):
        if rng.random() < 0.4:
            c = int(rng.integers(i))                 # an earlier mass: no cycles
            if added[c]["kind"] == "one_point" and added[i]["kind"] == "multi_point":
                continue                             # a point cannot carry a rigid body
            added[i]["on"] = added[c]["name"]
            if added[c]["kind"] == "one_point":      # a point carries at its CG
                added[i]["x"] = 0.0
                if spatial:
                    added[i]["y"] = 0.0
            else:
                added[i]["x"] = _u(rng, -0.5, 0.5)
                if spatial:
                    added[i]["y"] = _u(rng, -0.4, 0.4)


def check_seed(seed: object, where: str = "seed") -> int:
    """A family seed: a whole number >= 0 (numpy's SeedSequence entropy).

    Raises
    ------
    InputError
        Not a whole number, or negative.
    """
    if isinstance(seed, bool) or not isinstance(seed, int | np.integer) or seed < 0:
        raise InputError(f"{where}: must be a whole number >= 0, got {seed!r}")
    return int(seed)


def vehicle_rng(seed: int, index: int) -> np.random.Generator:
    """The generator of vehicle `index` (0-based) of the family `seed` (module docstring).

    ``numpy.random.default_rng(SeedSequence(seed, spawn_key=(index,)))``, the
    same stream as ``SeedSequence(seed).spawn(index + 1)[index]``.
    """
    return np.random.default_rng(np.random.SeedSequence(check_seed(seed),
                                                        spawn_key=(int(index),)))


def family_vehicle(index: int, *, seed: int = 0, axles: tuple[int, int] = (2, 4),
                   max_added: int = 3) -> Vehicle:
    """Vehicle `index` (0-based) of the random family `seed`, drawn alone.

    Parameters
    ----------
    index : int
        Its place in the family, >= 0 (``check --family`` prints ``index + 1``).
    seed : int, optional
        The family's seed, >= 0.
    axles, max_added
        As :func:`random_vehicle_dict`; part of what defines the family.

    Returns
    -------
    Vehicle
        Named ``"random vehicle {index + 1} (seed {seed})"``.

    Examples
    --------
    >>> from ridecomfort.derive.family import family_vehicle, random_vehicles
    >>> family_vehicle(3, seed=7) == list(random_vehicles(5, seed=7))[3]
    True
    """
    if isinstance(index, bool) or not isinstance(index, int | np.integer) or index < 0:
        raise InputError(f"index: must be a whole number >= 0, got {index!r}")
    d = random_vehicle_dict(vehicle_rng(seed, index), axles=axles, max_added=max_added)
    d["name"] = f"random vehicle {index + 1} (seed {seed})"
    return Vehicle.from_dict(d)


def random_vehicles(count: int, *, seed: int = 0, axles: tuple[int, int] = (2, 4),
                    max_added: int = 3, start: int = 0) -> Iterator[Vehicle]:
    """Vehicles ``start ... start + count - 1`` of the random family `seed`.

    Each is :func:`family_vehicle` of its index, so a family drawn in chunks
    (``start`` = 0, 100, 200, ...) is the family drawn at once.
    """
    seed = check_seed(seed)
    for k in range(start, start + count):
        yield family_vehicle(k, seed=seed, axles=axles, max_added=max_added)
