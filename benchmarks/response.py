"""Measurement 3: the time response, exact method against Runge-Kutta at matched accuracy.

A 10 s response sampled at 1 kHz, 11 to 35 DOF, from rest in static
equilibrium, on two roads at 20 m/s: an ISO 8608 class C road (isotropic
tracks, 2000 harmonic lines per track: a broadband input that is costly to
evaluate) and one cosine bump (50 mm, 0.5 m: an input that costs nothing to
evaluate, on a flat road that an adaptive step can pass over, so step limits
of 1, 5 and 25 ms are tried there, ``simulate`` itself uses dt).

- ``exact``: :func:`ridecomfort.dynamics.simulate.simulate` with ``method="exact"``
  (matrix exponential with a cubic Hermite hold of the road), dt = 1 ms.
- RK45 and DOP853: :func:`scipy.integrate.solve_ivp` on the same state
  equations ``x' = A x + E h(t)`` (``x = [q' - M^-1 Bh h; q]``, as
  ``simulate`` writes them) with the road evaluated exactly where the solver
  asks, output at the 1 kHz samples (``t_eval``), ``atol = 1e-3 rtol max|h|``
  (at least 1 mm).  The tolerance runs over half decades from 1e-4 to 1e-11
  and the loosest ``rtol`` whose error is no larger than the exact method's
  is timed: that is "matched accuracy".
- The error of a response is ``max(max|dq| / max|q_ref|, max|dq'| / max|q'_ref|)``
  over all DOF and samples, against a fine reference: the exact method at
  dt/16, sampled at the same instants (its own error estimated from dt/8,
  and independently bounded by the tightest Runge-Kutta run).
"""

from __future__ import annotations

import math
import time
from typing import Any

import numpy as np

from ridecomfort.dynamics.simulate import _height_function  # the road as simulate's RK sees it

from .common import Section, Table, Target, fmt_ratio, fmt_time, loglog_slope, median_time
from .vehicles import NUMERIC_SIZES, vehicle

NAME = "response"
TITLE = "Time response: exact method vs solve_ivp RK45 and DOP853 at matched accuracy"

SPEED = 20.0
DT = 1e-3
#: The tolerance sweep: rtol = 10^(-k/2) for k from _LOOSE (1e-4) to _TIGHT (1e-11).
_LOOSE, _TIGHT = 8, 22


def _state_form(s) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """A, E of ``x' = A x + E h`` with ``x = [u; q]``, ``u = q' - M^-1 Bh h``; M^-1 Bh.

    The paper's eq. (3) with h' moved out of the input, as ``simulate`` uses it
    (:meth:`ridecomfort.dynamics.statespace.StateForm.rate_free`).
    """
    from ridecomfort.dynamics.statespace import state_form

    form = state_form(s).rate_free()
    return form.A, form.E, form.shift[:form.n_dof]


def _error(q, qd, ref_q, ref_qd) -> float:
    return max(float(np.abs(q - ref_q).max() / np.abs(ref_q).max()),
               float(np.abs(qd - ref_qd).max() / np.abs(ref_qd).max()))


class _RK:
    """solve_ivp on the vehicle's state equations, its error against the reference."""

    def __init__(self, s, v, road, t: np.ndarray, q0: np.ndarray, h: np.ndarray):
        self.A, self.E, self.Mbh = _state_form(s)
        self.heights = _height_function(road, v, SPEED)
        self.t = t
        nd = q0.size
        self.x0 = np.concatenate([-self.Mbh @ h[:, 0], q0])
        self.hscale = max(float(np.abs(h).max()), 1e-3)
        self.h = h
        self.nd = nd

    def solve(self, method: str, rtol: float, max_step: float = math.inf):
        from scipy.integrate import solve_ivp

        A, E, heights = self.A, self.E, self.heights

        def rhs(time_, x):
            return A @ x + E @ heights(time_)

        sol = solve_ivp(rhs, (0.0, float(self.t[-1])), self.x0, method=method,
                        t_eval=self.t, rtol=rtol, atol=1e-3 * rtol * self.hscale,
                        max_step=max_step)
        if not sol.success:
            raise RuntimeError(f"{method} rtol={rtol}: {sol.message}")
        q = sol.y[self.nd:]
        qd = sol.y[:self.nd] + self.Mbh @ self.h
        return q, qd, sol.nfev


def _roads(quick: bool) -> list[tuple[str, str, Any, tuple]]:
    """(key, description, road, RK step limits tried) of the measured cases."""
    from ridecomfort.road import Bump, Road, iso8608

    return [
        ("iso8608", f"ISO 8608 class C at {SPEED:g} m/s", iso8608("C", seed=1), (math.inf,)),
        ("bump", f"one cosine bump 50 mm x 0.5 m at {SPEED:g} m/s",
         Road.on(Bump(0.05, 0.5, 1.0)), (DT, 5 * DT, 25 * DT)),
    ]


def _case(sec: Section, key: str, road, max_steps: tuple, *, quick: bool,
          say) -> list[dict]:
    from ridecomfort.derive.assembly import assemble
    from ridecomfort.dynamics.simulate import simulate

    duration = 1.0 if quick else 10.0
    sizes = [NUMERIC_SIZES[0]] if quick else list(NUMERIC_SIZES)
    rk_dofs = {11} if quick else {11, 23, 35}
    repeats = 3 if quick else 5
    rk_repeats = 1 if quick else 3
    rows: list[dict[str, Any]] = []
    for size in sizes:
        v = vehicle(size)
        s = assemble(v)
        n = size.n_dof
        say(f"response: {key}, {n} DOF")
        kw = {"vehicle": v, "speed": SPEED, "duration": duration, "channels": ()}
        ex = simulate(s, road, dt=DT, **kw)
        t_exact = median_time(lambda s=s, kw=kw: simulate(s, road, dt=DT, **kw),
                              repeats=repeats)
        fine16 = simulate(s, road, dt=DT / 16, **kw)
        fine8 = simulate(s, road, dt=DT / 8, **kw)
        ref_q, ref_qd = fine16.q[:, ::16], fine16.qd[:, ::16]
        err_exact = _error(ex.q, ex.qd, ref_q, ref_qd)
        err_ref = _error(fine8.q[:, ::8], fine8.qd[:, ::8], ref_q, ref_qd) / 15.0
        row: dict[str, Any] = {"n_dof": n, "exact": t_exact.median, "err_exact": err_exact,
                               "err_reference": err_ref, "samples": ex.t.size}
        if n == min(rk_dofs) and key == "iso8608":
            # independent check of the reference: DOP853 at rtol 1e-11 over the first second
            k1 = min(ex.t.size, int(round(1.0 / DT)) + 1)
            tight = _RK(s, v, road, ex.t[:k1], ex.q[:, 0], ex.h[:, :k1])
            q, qd, _ = tight.solve("DOP853", 1e-11)
            row["err_reference_vs_dop853"] = _error(q, qd, ref_q[:, :k1], ref_qd[:, :k1])
            sec.checks[f"{n} DOF: reference agrees with DOP853 at rtol 1e-11 (first 1 s) "
                       f"within the exact method's error / 10"] = \
                bool(row["err_reference_vs_dop853"] < err_exact / 10)
        if n in rk_dofs:
            rk = _RK(s, v, road, ex.t, ex.q[:, 0], ex.h)
            h_time = median_time(lambda rk=rk: rk.heights(0.123), repeats=200).median
            for method in ("RK45", "DOP853"):
                rtol, step, err, elapsed, nfev, tried = _match(rk, method, max_steps, err_exact,
                                                               ref_q, ref_qd)
                matched = err <= err_exact
                samples = [elapsed] + [median_time(
                    lambda m=method, r=rtol, rk=rk, st=step: rk.solve(m, r, st),
                    repeats=1).median
                    for _ in range(rk_repeats - 1)]
                samples.sort()
                row[method] = samples[len(samples) // 2]
                row[f"{method}_rtol"] = rtol
                row[f"{method}_err"] = err
                row[f"{method}_matched"] = matched
                row[f"{method}_nfev"] = nfev
                row[f"{method}_road_share"] = min(1.0, nfev * h_time / row[method])
                row[f"{method}_max_step"] = step
                row[f"{method}_sweep"] = tried
            if math.isfinite(row["RK45_max_step"]):
                # the same RK45 tolerance without the step limit (steps may pass the event)
                q, qd, _ = rk.solve("RK45", row["RK45_rtol"])
                row["RK45_free_err"] = _error(q, qd, ref_q, ref_qd)
        sec.checks[f"{key}, {n} DOF: reference error below the exact method's / 10"] = \
            bool(err_ref < err_exact / 10)
        rows.append(row)
    return rows


def _match(rk: _RK, method: str, max_steps: tuple, err_exact: float, ref_q, ref_qd):
    """The fastest (rtol, max_step) whose error is <= err_exact: per step limit, the loosest
    rtol on the half-decade grid (predicted from the loosest, then walked).

    Returns (rtol, max_step, error, seconds, evaluations, every trial as a dict).
    """
    trials: list[dict] = []
    best = None
    for step in max_steps:
        tried: dict[int, tuple[float, float, int]] = {}

        def trial(k: int, step=step, tried=tried) -> float:
            if k not in tried:
                t0 = time.perf_counter()
                q, qd, nfev = rk.solve(method, 10.0 ** (-k / 2), step)
                tried[k] = (_error(q, qd, ref_q, ref_qd), time.perf_counter() - t0, nfev)
                trials.append({"rtol": 10.0 ** (-k / 2), "max_step": step,
                               "error": tried[k][0], "seconds": tried[k][1], "nfev": nfev})
            return tried[k][0]

        k = _LOOSE
        if trial(k) > err_exact:
            # the error falls about in proportion to rtol: predict, then walk
            k = min(_TIGHT, max(k + 1, math.ceil(k + 2 * math.log10(tried[k][0] / err_exact))))
            if trial(k) <= err_exact:
                while k - 1 > _LOOSE and trial(k - 1) <= err_exact:
                    k -= 1
            else:
                while trial(k) > err_exact and k < _TIGHT:
                    k += 1
        err, seconds, nfev = tried[k]
        cand = (err > err_exact, seconds, 10.0 ** (-k / 2), step, err, nfev)
        if best is None or cand[:2] < best[:2]:
            best = cand
    _, seconds, rtol, step, err, nfev = best
    return rtol, step, err, seconds, nfev, trials


def _table(key: str, label: str, rows: list[dict], duration: float) -> Table:
    t1 = Table(f"Time response, {duration:g} s at 1 kHz, {label}: median wall time and "
               "state error (relative to the peak)",
               ["DOF", "exact", "error exact", "RK45", "rtol", "error", "DOP853", "rtol",
                "error", "RK45 / exact", "DOP853 / exact"])
    for r in rows:
        cells = [r["n_dof"], fmt_time(r["exact"]), f"{r['err_exact']:.2g}"]
        for m in ("RK45", "DOP853"):
            if m in r:
                flag = "" if r[f"{m}_matched"] else " (not matched)"
                step = r[f"{m}_max_step"]
                lim = "" if not math.isfinite(step) else f", max_step {step * 1e3:g} ms"
                cells += [fmt_time(r[m]) + flag, f"{r[f'{m}_rtol']:.2g}{lim}",
                          f"{r[f'{m}_err']:.2g}"]
            else:
                cells += ["-", "-", "-"]
        cells += [fmt_ratio(r["RK45"] / r["exact"]) if "RK45" in r else "-",
                  fmt_ratio(r["DOP853"] / r["exact"]) if "DOP853" in r else "-"]
        t1.rows.append(cells)
    t1.notes.append("RK rows: the fastest setting found whose error is <= the exact method's "
                    "(loosest rtol on a half-decade grid, for each step limit tried); error "
                    "of the reference (exact at dt/16) estimated "
                    + ", ".join(f"{r['err_reference']:.1g}" for r in rows) + ".")
    with_rk = [r for r in rows if "RK45" in r]
    if with_rk:
        t1.notes.append("share of the RK45 time spent evaluating the road: " + ", ".join(
            f"{r['n_dof']} DOF {r['RK45_road_share']:.0%} ({r['RK45_nfev']} evaluations)"
            for r in with_rk) + ".")
    free = [r for r in with_rk if "RK45_free_err" in r]
    if free:
        t1.notes.append("RK45 at the same rtol without the step limit: error "
                        + ", ".join(f"{r['RK45_free_err']:.2g} ({r['n_dof']} DOF)"
                                    for r in free)
                        + " (the steps pass over the bump).")
    cert = [r for r in rows if "err_reference_vs_dop853" in r]
    if cert:
        t1.notes.append("independent check of the reference: DOP853 at rtol 1e-11 over the "
                        "first second differs from it by "
                        + ", ".join(f"{r['err_reference_vs_dop853']:.1g} ({r['n_dof']} DOF)"
                                    for r in cert) + ".")
    dofs = [r["n_dof"] for r in rows]
    growth = [f"exact {loglog_slope(dofs, [r['exact'] for r in rows]):.2f}"]
    for m in ("RK45", "DOP853"):
        if len(with_rk) >= 2:
            k_m = loglog_slope([r["n_dof"] for r in with_rk], [r[m] for r in with_rk])
            growth.append(f"{m} {k_m:.2f}")
    t1.notes.append("growth exponent (time against DOF): " + ", ".join(growth) + ".")
    return t1


def run(*, quick: bool = False, progress=None) -> Section:
    say = progress or (lambda msg: None)
    sec = Section(NAME, TITLE)
    duration = 1.0 if quick else 10.0
    for key, label, road, max_steps in _roads(quick):
        rows = _case(sec, key, road, max_steps, quick=quick, say=say)
        sec.tables.append(_table(key, label, rows, duration))
        sec.data[key] = rows
        with_rk = [r for r in rows if "RK45" in r]
        worst = min(with_rk, key=lambda r: r["RK45"] / r["exact"])
        k = worst["RK45"] / worst["exact"]
        all_matched = all(r["RK45_matched"] for r in with_rk)
        sec.targets.append(Target(
            f"exact vs RK45 at matched accuracy, {key}", ">= 50x",
            f"min {fmt_ratio(k)} (at {worst['n_dof']} DOF); "
            + ", ".join(f"{r['n_dof']}: {fmt_ratio(r['RK45'] / r['exact'])}" for r in with_rk),
            k >= 50 and all_matched,
            "" if all_matched else "RK45 did not reach the exact method's accuracy"))
    sec.data["duration_s"] = duration
    return sec
