"""The mini-languages of ``ridecomfort sweep``: ``--set KEY=VALUES`` into a design, ``--metric``.

==============================  ===================================================
``axle[1].damper=2600``         one value (the key held there)
``axle[1].damper=1000:4000:7``  7 values from 1000 to 4000, evenly spaced (grid)
``axle[1].spring=1e4:1e5:5:log`` 5 values evenly spaced in log (grid)
``body.mass=1100,1250,1400``    these values (grid)
``axle[1].damper=1000:4000``    uniform on [1000, 4000) (random: ``--samples``)
``uniform(A,B)``                the same
``loguniform(A,B)``             uniform in log, 0 < A < B (random)
``normal(MU,SIGMA)``            normal (random); a draw that breaks a rule is an error
==============================  ===================================================

Numbers are read by :func:`float` and must be finite; nothing is evaluated.
``--metric`` names a metric of :mod:`ridecomfort.design.metrics`
(:func:`parse_metric`).
"""

from __future__ import annotations

import re
from typing import Any

import numpy as np

from ..design.keys import KeyPath
from ..design.metrics import Comfort, Damping, Metric, Modes, Peak, Static
from ..design.space import Distribution, LogUniform, Normal, Uniform, grid, random_design
from ..exceptions import InputError
from ..model.validate import finite

__all__ = ["SET_HELP", "parse_set", "parse_design", "parse_metric", "METRICS", "MAX_VALUES"]

#: Most values of one grid axis.
MAX_VALUES = 100_000

SET_HELP = """\
  KEY=V                      hold KEY at V
  KEY=LO:HI:N                N values from LO to HI (grid); LO:HI:N:log evenly in log
  KEY=V1,V2,...              these values (grid)
  KEY=LO:HI                  uniform on [LO, HI) (with --samples)
  KEY=uniform(A,B)           the same;  KEY=loguniform(A,B): uniform in log (0 < A < B)
  KEY=normal(MU,SIGMA)       normal (with --samples)
  KEY is a key path of the vehicle file, 1-based: gravity, body.mass, axle[1].damper,
  added_mass[2].x, added_mass[2].mount[3].spring"""

_DIST = re.compile(r"^(uniform|loguniform|normal)\(\s*([^,()]*)\s*,\s*([^,()]*)\s*\)$", re.I)
_KINDS = {"uniform": Uniform, "loguniform": LogUniform, "normal": Normal}


def _number(where: str, text: str) -> float:
    return finite(f"{where}:", text.strip())


def parse_set(text: str, *, random: bool) -> tuple[str, object]:
    """One ``--set KEY=VALUES``: the key path's text and its values or distribution.

    Returns
    -------
    (str, object)
        A float (held), a 1-D ndarray (grid values) or a
        :class:`~ridecomfort.design.space.Distribution` (random).

    Raises
    ------
    InputError
        No ``=``; a value that is not a finite number; a range or a
        distribution of the wrong kind for the mode (grid, or random with
        ``--samples``).
    """
    key, eq, spec = str(text).partition("=")
    key, spec = key.strip(), spec.strip()
    if not eq or not key or not spec:
        raise InputError(f"--set: expected KEY=VALUES, e.g. axle[1].damper=1000:4000:7, "
                         f"got {text!r}")
    where = f"--set {key}"
    m = _DIST.match(spec)
    if m:
        if not random:
            raise InputError(f"{where}: {m.group(1)}(...) is a distribution: give --samples N "
                             f"for a random design, or LO:HI:N for a grid")
        a, b = (_number(where, x) for x in m.group(2, 3))
        return key, _KINDS[m.group(1).lower()](a, b)
    if ":" in spec:
        parts = spec.split(":")
        if random:
            if len(parts) != 2:
                raise InputError(f"{where}: with --samples a range is LO:HI (uniform), got "
                                 f"{spec!r}")
            return key, Uniform(*(_number(where, p) for p in parts))
        if len(parts) not in (3, 4) or (len(parts) == 4 and parts[3].strip().lower() != "log"):
            raise InputError(f"{where}: a grid range is LO:HI:N or LO:HI:N:log, got {spec!r}")
        lo, hi = _number(where, parts[0]), _number(where, parts[1])
        try:
            count = int(parts[2])
        except ValueError:
            raise InputError(f"{where}: N must be a whole number, got {parts[2]!r}") from None
        if not 1 <= count <= MAX_VALUES:
            raise InputError(f"{where}: N must be from 1 to {MAX_VALUES}, got {count}")
        if len(parts) == 4:
            if not (lo > 0 and hi > 0):
                raise InputError(f"{where}: a log range needs LO, HI > 0, got {spec!r}")
            return key, np.geomspace(lo, hi, count)
        return key, np.linspace(lo, hi, count)
    if "," in spec:
        if random:
            raise InputError(f"{where}: a list of values is for a grid (without --samples)")
        values = np.array([_number(where, p) for p in spec.split(",")])
        if values.size > MAX_VALUES:
            raise InputError(f"{where}: at most {MAX_VALUES} values, got {values.size}")
        return key, values
    return key, _number(where, spec)


def parse_design(sets: list[str], *, samples: int | None = None, seed: int = 0,
                 nominal: dict | None = None):
    """The design of a list of ``--set`` options: a grid, or random with `samples`.

    Parameters
    ----------
    nominal : mapping of key text to float, optional
        The vehicle's own values (the root of the mode tracking).
    """
    if not sets:
        raise InputError("--set: give at least one, e.g. --set axle[1].damper=1000:4000:7")
    random = samples is not None
    spec: dict[str | KeyPath, Any] = {}
    for text in sets:
        key, value = parse_set(text, random=random)
        if key in spec:
            raise InputError(f"--set {key}: given twice")
        spec[key] = value
    nom = None if nominal is None else [nominal[k] for k in spec]
    if samples is not None:
        if not any(isinstance(v, Distribution) for v in spec.values()):
            raise InputError("--samples: no --set draws anything (give LO:HI or a "
                             "distribution such as normal(MU,SIGMA))")
        return random_design(spec, samples=samples, seed=seed, nominal=nom)
    return grid(spec, nominal=nom)


#: ``--metric`` names.
METRICS = {"modes": Modes, "damping": Damping, "a_w": Comfort, "static": Static,
           "peak": Peak}


def parse_metric(text: str, *, road=None, speed: float | None = None,
                     duration: float | None = None, dt: float = 1e-3,
                     points: tuple | None = None) -> Metric:
    """The metric of ``--metric``: ``modes``, ``damping``, ``a_w``, ``static``, ``peak:CHANNEL``.

    `road`, `speed` (m/s), `duration` (s), `dt` (s) and `points` come from the
    other options (``--road``, ``--speed``, ``--duration``, ``--dt``, ``--at``).

    Raises
    ------
    InputError
        An unknown metric; a road or speed missing for ``a_w`` and ``peak``, a
        duration missing for ``peak``.
    """
    head, _, rest = str(text).strip().partition(":")
    if head not in METRICS:
        raise InputError(f"--metric: expected one of modes, damping, a_w, static, "
                         f"peak:CHANNEL, got {text!r}")
    if head in ("modes", "damping", "static"):
        if rest:
            raise InputError(f"--metric {head}: takes no ':...', got {text!r}")
        return METRICS[head]()
    if road is None or speed is None:
        raise InputError(f"--metric {head}: needs --road and --speed")
    if head == "a_w":
        if rest:
            raise InputError(f"--metric a_w: takes no ':...' (points: --at), got {text!r}")
        return Comfort(road, float(speed), points)
    if not rest:
        raise InputError("--metric peak: name the channel, e.g. peak:body.z:acc or "
                         "peak:w1L:travel")
    if duration is None:
        raise InputError("--metric peak: needs --duration")
    return Peak(rest, road, float(speed), float(duration), float(dt))
