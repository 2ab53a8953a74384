"""Measurement 4: a_w on an ISO 8608 road, frequency domain against time domain.

The ISO 2631-1 weighted r.m.s. acceleration (Wk, vertical) at a seat point
on the body (x = 2.0 m, y = 0.5 m from the CG) on a class C road, isotropic
tracks, at 20 m/s, over the road's band (0.011-2.83 cycles/m).

- Frequency domain: the response PSD from
  :func:`ridecomfort.dynamics.frequency.road_psd_response` (wheelbase filter, left/right
  coherence) on a log grid, ``a_w = sqrt(int |Wk(f)|^2 S(f) df)``
  (ISO 2631-1:1997, 6.4.2 with the weighting of Annex A).  The grid is the
  smallest of 50, 100, 200, ... points whose result is within a tenth of
  the target accuracy of a 100 000-point grid.
- Time domain: :func:`ridecomfort.dynamics.simulate.simulate` (exact method, 1 kHz)
  over a generated road (:func:`ridecomfort.road.iso8608`, seeded, enough
  lines that the road does not repeat within the record), the first 3 s
  dropped (start from rest), weighted by
  :func:`ridecomfort.comfort.apply_weighting` and
  :func:`ridecomfort.comfort.weighted_rms`.  Its relative standard deviation
  at record length T0 is measured over independent seeds; the length for
  the target accuracy is ``T0 (sigma / eps)^2``, and the time route is timed
  at that length.

"Equal statistical accuracy" is eps = 1 % (one standard deviation of the
time-domain a_w); the frequency-domain grid is held to eps / 10.
"""

from __future__ import annotations

import math
import time
from typing import Any

import numpy as np

from .common import Section, Table, Target, fmt_ratio, fmt_time, loglog_slope, median_time
from .vehicles import NUMERIC_SIZES, vehicle

NAME = "comfort"
TITLE = "Comfort a_w on an ISO 8608 road: frequency domain vs time domain"

SPEED = 20.0
CHANNEL = "body@x=2.0,y=0.5:acc"
SETTLE = 3.0
EPS = 0.01
N_MIN, N_MAX = 0.011, 2.83


def _spectrum():
    from ridecomfort.road import iso8608

    return iso8608("C", seed=0, n_min=N_MIN, n_max=N_MAX).spectrum


def _frequency_aw(s, v, points: int, spectrum) -> float:
    from scipy.integrate import trapezoid

    from ridecomfort.comfort import weighting
    from ridecomfort.dynamics.frequency import frequency_grid, road_psd_response

    f = frequency_grid(N_MIN * SPEED, N_MAX * SPEED, points)
    r = road_psd_response(s, f, speed=SPEED, spectrum=spectrum, vehicle=v, outputs=[CHANNEL])
    return math.sqrt(trapezoid(r.psd[:, 0] * np.abs(weighting("Wk", f)) ** 2, f))


def _lines(duration: float) -> int:
    """Harmonic lines for a road that does not repeat within the record (period N / band)."""
    return max(2000, math.ceil(1.2 * (duration + SETTLE) * SPEED * (N_MAX - N_MIN)))


def _time_aw2(s, v, duration: float, seed: int) -> float:
    """Mean square of the Wk-weighted acceleration over `duration` after the settling time."""
    from ridecomfort.comfort import apply_weighting
    from ridecomfort.dynamics.simulate import simulate
    from ridecomfort.road import iso8608

    road = iso8608("C", seed=seed, n_min=N_MIN, n_max=N_MAX, lines=_lines(duration))
    r = simulate(s, road, vehicle=v, speed=SPEED, duration=duration + SETTLE, dt=1e-3,
                 channels=[CHANNEL])
    a = apply_weighting("Wk", r.channel(CHANNEL), 1000.0, periodic=False)
    tail = a[int(round(SETTLE * 1000)):]
    return float(np.mean(tail * tail))


def run(*, quick: bool = False, progress=None) -> Section:
    from ridecomfort.derive.assembly import assemble

    say = progress or (lambda msg: None)
    sec = Section(NAME, TITLE)
    sizes = [NUMERIC_SIZES[0]] if quick else [NUMERIC_SIZES[0], NUMERIC_SIZES[2],
                                              NUMERIC_SIZES[4]]
    seeds = 4 if quick else 12
    T0 = 10.0 if quick else 30.0
    spectrum = _spectrum()
    rows: list[dict[str, Any]] = []
    for size in sizes:
        v = vehicle(size)
        s = assemble(v)
        n = size.n_dof
        say(f"comfort: {n} DOF")
        ref = _frequency_aw(s, v, 100_000, spectrum)
        points = 50
        while abs(_frequency_aw(s, v, points, spectrum) - ref) > EPS / 10 * ref and \
                points < 100_000:
            points *= 2
        aw_fd = _frequency_aw(s, v, points, spectrum)
        t_fd = median_time(lambda s=s, v=v, p=points: _frequency_aw(s, v, p, spectrum),
                           repeats=7, warmup=True)
        # time domain: spread over seeds at T0
        est, times = [], []
        for k in range(seeds):
            t0 = time.perf_counter()
            est.append(_time_aw2(s, v, T0, 1000 * n + k))   # own seeds per size
            times.append(time.perf_counter() - t0)
        est = np.array(est)
        sigma_aw = 0.5 * est.std(ddof=1) / est.mean()   # relative std of a_w = sqrt(a_w^2)
        T_need = T0 * (sigma_aw / EPS) ** 2
        z = (est.mean() - aw_fd**2) / (est.std(ddof=1) / math.sqrt(seeds))
        # the two routes agree: Student t of the seed mean, two-sided p = 0.001
        from scipy.stats import t as student

        limit = float(student.ppf(0.9995, seeds - 1))
        sec.checks[f"{n} DOF: time-domain mean agrees with the frequency domain "
                   f"(|t| < {limit:.3g})"] = bool(abs(z) < limit)
        if quick:
            t_td = float(np.median(times)) * (T_need + SETTLE) / (T0 + SETTLE)
            measured = False
        else:
            t_td = median_time(lambda s=s, v=v, T=T_need: _time_aw2(s, v, T, 7), repeats=3).median
            measured = True
        rows.append({"n_dof": n, "aw_fd": aw_fd, "points": points, "t_fd": t_fd.median,
                     "aw_td_mean": math.sqrt(est.mean()), "sigma_T0": sigma_aw, "T0": T0,
                     "seeds": seeds, "T_need": T_need, "t_td": t_td, "td_measured": measured,
                     "z": float(z)})
    t1 = Table(f"Comfort a_w (Wk, seat point on the body), ISO 8608 class C, {SPEED:g} m/s: "
               f"equal accuracy {EPS:.0%}",
               ["DOF", "a_w freq. (m/s2)", "grid points", "freq. time", "a_w time mean",
                f"sigma at {T0:g} s", "record needed", "time-domain time", "time / freq."])
    for r in rows:
        t1.rows.append([r["n_dof"], f"{r['aw_fd']:.4g}", r["points"], fmt_time(r["t_fd"]),
                        f"{r['aw_td_mean']:.4g}", f"{r['sigma_T0']:.2%}", f"{r['T_need']:.0f} s",
                        fmt_time(r["t_td"]) + ("" if r["td_measured"] else " (extrap.)"),
                        fmt_ratio(r["t_td"] / r["t_fd"])])
    t1.notes.append(f"time-domain spread from {seeds} seeds of {T0:g} s each (+{SETTLE:g} s "
                    "dropped); t statistic of the time-domain mean against the frequency domain: "
                    + ", ".join(f"{r['z']:+.1f}" for r in rows) + ".")
    if len(rows) >= 2:
        dofs = [r["n_dof"] for r in rows]
        t1.notes.append("growth exponent (time against DOF): frequency "
                        f"{loglog_slope(dofs, [r['t_fd'] for r in rows]):.2f}, time "
                        f"{loglog_slope(dofs, [r['t_td'] for r in rows]):.2f}.")
    sec.tables.append(t1)
    worst = min(rows, key=lambda r: r["t_td"] / r["t_fd"])
    sec.targets.append(Target("a_w: frequency domain vs time domain at equal accuracy",
                              "faster (no number set)",
                              f"min {fmt_ratio(worst['t_td'] / worst['t_fd'])}",
                              bool(worst["t_td"] > worst["t_fd"])))
    sec.data["rows"] = rows
    return sec
