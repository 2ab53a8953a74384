"""Vehicles of a chosen size for the benchmarks.

A size is set by the axle count (2-4: 4 to 8 wheels), whether the wheels
carry unsprung masses, and the number of added-mass DOF (0-24).  The added
DOF are made of multi-point masses on four mounts (3 DOF each, the paper's
Fig. 2 right) and one-point masses (1 DOF each, Fig. 2 left), about half of
the DOF of each kind.  Values are drawn from a fixed seed within the ranges
of :mod:`ridecomfort.derive.family`, so every run measures the same vehicles.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

__all__ = ["Size", "SYMBOLIC_SIZES", "NUMERIC_SIZES", "vehicle_dict", "vehicle"]


@dataclass(frozen=True)
class Size:
    """Topology of a benchmark vehicle.

    Attributes
    ----------
    axles : int
        2 to 4.
    added_dof : int
        Added-mass DOF, 0 to 24.
    unsprung : bool
        Wheels with unsprung masses (one DOF each) or the reduced model.
    """

    axles: int
    added_dof: int
    unsprung: bool = True

    @property
    def n_dof(self) -> int:
        """Total DOF of the spatial model: added + 3 body + wheels."""
        return self.added_dof + 3 + (2 * self.axles if self.unsprung else 0)

    @property
    def label(self) -> str:
        kind = "" if self.unsprung else ", reduced"
        return f"{2 * self.axles} wheels, {self.added_dof} added{kind}"


#: The symbolic sweep: 5 to 35 DOF (2-4 axles, 0-24 added-mass DOF); the
#: 23-DOF vehicle is the one of issue 3 (8 wheels, 12 added-mass DOF).
SYMBOLIC_SIZES = (
    Size(2, 2, unsprung=False),   # 5
    Size(2, 0),                   # 7
    Size(3, 2),                   # 11
    Size(4, 6),                   # 17
    Size(4, 12),                  # 23
    Size(4, 18),                  # 29
    Size(4, 24),                  # 35
)

#: The numeric sweep (time response, frequency response): 11 to 35 DOF.
NUMERIC_SIZES = (
    Size(4, 0),                   # 11
    Size(4, 6),                   # 17
    Size(4, 12),                  # 23
    Size(4, 18),                  # 29
    Size(4, 24),                  # 35
)


def _log(rng: np.random.Generator, lo: float, hi: float) -> float:
    return float(np.exp(rng.uniform(np.log(lo), np.log(hi))))


def vehicle_dict(size: Size, *, seed: int = 7) -> dict[str, Any]:
    """A valid spatial description (CONTRACT.md section 3) of the given size.

    Parameters
    ----------
    size : Size
    seed : int, optional
        Seed of the drawn values (the topology does not depend on it).
    """
    if not 2 <= size.axles <= 6 or size.added_dof < 0:
        raise ValueError(f"size: 2-6 axles and >= 0 added DOF, got {size}")
    rng = np.random.default_rng(seed)
    multi = size.added_dof // 4
    one = size.added_dof - 3 * multi
    xs = np.linspace(3.2, -3.6, size.axles)
    axles = []
    for j, x in enumerate(xs):
        a: dict[str, Any] = {
            "x": float(round(x, 3)),
            "half_track": float(rng.uniform(0.8, 1.05)),
            "spring": _log(rng, 1e5, 7e5),
            "damper": _log(rng, 5e3, 2.5e4),
            "tire": _log(rng, 8e5, 2e6),
        }
        if not size.unsprung:
            # rigid tires: the reduced model then has no massless wheel nodes to condense,
            # so the symbolic engine and LagrangesMethod work on the same coordinates
            a["tire"] = float("inf")
        if size.unsprung:
            a["tire_damping"] = float(rng.uniform(300.0, 1200.0))
            a["unsprung_mass"] = _log(rng, 300.0, 700.0)
        if j % 2:
            a["lever_ratio"] = float(rng.uniform(0.7, 1.0))
        axles.append(a)
    added: list[dict[str, Any]] = []
    for _ in range(multi):
        mounts = []
        for sx, sy in ((1, 1), (1, -1), (-1, 1), (-1, -1)):
            mounts.append({"dx": sx * float(rng.uniform(0.3, 0.7)),
                           "dy": sy * float(rng.uniform(0.25, 0.5)),
                           "spring": _log(rng, 2e5, 1e6), "damper": _log(rng, 500.0, 2e3)})
        added.append({"kind": "multi_point", "mass": _log(rng, 200.0, 2000.0),
                      "roll_inertia": _log(rng, 30.0, 300.0),
                      "pitch_inertia": _log(rng, 50.0, 600.0),
                      "x": float(rng.uniform(-3.0, 3.0)), "y": float(rng.uniform(-0.5, 0.5)),
                      "mount": mounts})
    for _ in range(one):
        added.append({"kind": "one_point", "mass": _log(rng, 50.0, 3000.0),
                      "x": float(rng.uniform(-3.0, 3.5)), "y": float(rng.uniform(-0.7, 0.7)),
                      "spring": _log(rng, 1e4, 5e6), "damper": _log(rng, 300.0, 3e4)})
    d: dict[str, Any] = {
        "name": f"benchmark vehicle, {size.n_dof} DOF ({size.label})",
        "model": "spatial",
        "unsprung": size.unsprung,
        "body": {"mass": _log(rng, 8e3, 2e4), "roll_inertia": _log(rng, 1e4, 3e4),
                 "pitch_inertia": _log(rng, 8e4, 2e5)},
        "axle": axles,
    }
    if added:
        d["added_mass"] = added
    return d


def vehicle(size: Size, *, seed: int = 7):
    """The :class:`ridecomfort.Vehicle` of :func:`vehicle_dict`."""
    from ridecomfort import Vehicle

    v = Vehicle.from_dict(vehicle_dict(size, seed=seed))
    if len(v.dof) != size.n_dof:
        raise AssertionError(f"vehicle: expected {size.n_dof} DOF, got {len(v.dof)}")
    return v
