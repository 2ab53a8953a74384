"""Measurement: random roads by the inverse FFT, and ``simulate`` beside ``scipy.signal.lsim``.

1. **The road's share of simulate.**  A 10 s response at 1 kHz, 20 m/s, ISO
   8608 class C (isotropic tracks, 2000 lines), for the car (8 DOF) and the
   truck (16 DOF): :func:`ridecomfort.road.wheel_inputs` on the harmonic
   road (:func:`ridecomfort.road.iso8608`, lines summed exactly by the
   chirp z-transform) and on the FFT road of the same seed
   (:func:`ridecomfort.road.iso8608_fft`, grid generated once, then cubic
   Hermite per sample), and ``simulate`` as a whole on each; the FFT road's
   one-off generation is timed apart.  The responses on the two roads must
   agree to 1e-6 of the peak.
2. **simulate against lsim at equal accuracy.**  The same system (the rate-
   free state form simulate integrates, ``x' = A x + E h``) and road (the FFT
   road) through :func:`scipy.signal.lsim` (linear interpolation of h between
   samples), the road evaluated on lsim's own time grid and counted in its
   time, as simulate counts it.  Errors against simulate at dt/16
   (``max(max|dq|/max|q|, max|dq'|/max|q'|)``); lsim is run at dt, dt/2, ...
   down to dt/16 until its error is no larger than simulate's at dt.  Also
   timed: lsim alone on given samples, simulate without the road (the time
   stepping and the outputs), and a candidate stepping (the same
   discretisation ``x[k+1] = Phi x[k] + f[k]`` in modal coordinates, one
   :func:`scipy.signal.lfilter` per complex mode) to show what a faster
   stepping in ``simulate`` would give; the candidate must equal simulate.
3. **A long road.**  1, 2, 5, 10 km at 20 m/s sampled at 1 kHz under the
   truck's 8 wheels: the FFT road made for that length (lines so that it
   does not repeat: 28190 lines for 10 km) and ``wheel_inputs``; time,
   growth exponent against length, and the peak memory traced
   (:mod:`tracemalloc`), per km.

Each figure is the median of at least two interleaved runs, with its spread.
Nothing here depends on the number of cores beyond BLAS threads (one simulate
at a time).
"""

from __future__ import annotations

import time
import tracemalloc

import numpy as np

from .common import Section, Table, Target, fmt_ratio, fmt_time, interleaved, loglog_slope

NAME = "road"
TITLE = "Random roads by the inverse FFT; simulate beside scipy.signal.lsim"

SPEED = 20.0
DT = 1e-3


def _error(q, qd, ref_q, ref_qd) -> float:
    return max(float(np.abs(q - ref_q).max() / np.abs(ref_q).max()),
               float(np.abs(qd - ref_qd).max() / np.abs(ref_qd).max()))


class _Lsim:
    """lsim on simulate's state form, the road evaluated on lsim's grid (timed with it)."""

    def __init__(self, system, vehicle, road):
        from scipy.signal import StateSpace

        from ridecomfort.dynamics.statespace import state_form

        form = state_form(system).rate_free()
        ns, ni = form.E.shape
        self.nd = form.n_dof
        self.Mbh = form.shift[:self.nd]
        self.sys = StateSpace(form.A, form.E, np.eye(ns), np.zeros((ns, ni)))
        self.v, self.road, self.system = vehicle, road, system

    def run(self, duration: float, dt: float, h=None):
        from scipy.signal import lsim

        from ridecomfort.dynamics.simulate import time_grid
        from ridecomfort.road import wheel_inputs

        t = time_grid(duration, dt)
        if h is None:
            h, _ = wheel_inputs(self.road, self.v, SPEED, t)
        C = np.asarray(self.system.C)
        q0 = np.linalg.solve(C, np.asarray(self.system.Kh) @ h[:, 0])
        x0 = np.concatenate([-self.Mbh @ h[:, 0], q0])
        _, _, x = lsim(self.sys, h.T, t, X0=x0, interp=True)
        x = x.T
        return x[self.nd:], x[:self.nd] + self.Mbh @ h


def _modal_stepping(system, vehicle, road, duration: float, dt: float):
    """The candidate: simulate's hold discretisation, stepped in modal coordinates by lfilter.

    ``x[k+1] = Phi x[k] + f[k]`` with ``Phi = V diag(mu) V^-1``: ``z = V^-1 x``
    obeys ``z[k+1] = mu z[k] + (V^-1 f)[k]``, one first-order recursion per
    mode (:func:`scipy.signal.lfilter`, in C).  Returns q and q'.
    """
    from scipy.signal import lfilter

    from ridecomfort.dynamics.simulate import _hermite, _hold, time_grid
    from ridecomfort.dynamics.statespace import state_form
    from ridecomfort.road import wheel_inputs

    form = state_form(system).rate_free()
    A, E = form.A, form.E
    nd = form.n_dof
    Mbh = form.shift[:nd]
    t = time_grid(duration, dt)
    h, hd = wheel_inputs(road, vehicle, SPEED, t)
    Phi, G = _hold(A, E, dt)
    mu, V = np.linalg.eig(Phi)
    Vi = np.linalg.inv(V)
    forcing = sum(g @ c for g, c in zip(G, _hermite(h, hd, dt), strict=True))
    C = np.asarray(system.C)
    x0 = np.concatenate([-Mbh @ h[:, 0], np.linalg.solve(C, np.asarray(system.Kh) @ h[:, 0])])
    F = Vi @ forcing
    z = np.empty((A.shape[0], t.size), dtype=complex)
    z[:, 0] = Vi @ x0
    for i in range(A.shape[0]):
        z[i, 1:], _ = lfilter([1.0], [1.0, -mu[i]], F[i], zi=[mu[i] * z[i, 0]])
    x = np.real(V @ z)
    return x[nd:], x[:nd] + Mbh @ h


def _share(sec: Section, repeats: int, duration: float, say) -> tuple[Table, list[dict]]:
    from ridecomfort.dynamics.simulate import time_grid

    rows = []
    t = time_grid(duration, DT)
    for name in ("car", "truck-8-wheel"):
        say(f"road: share of simulate, {name}")
        rows.append(_share_one(sec, name, t, repeats, duration))
    return _share_table(rows, repeats, duration), rows


def _share_one(sec: Section, name: str, t: np.ndarray, repeats: int, duration: float) -> dict:
    import ridecomfort as rc
    from ridecomfort.road import iso8608, iso8608_fft, wheel_inputs

    v = rc.load_example(name)
    s = rc.assemble(v)
    harm = iso8608("C", seed=1)
    t0 = time.perf_counter()
    fft = iso8608_fft("C", seed=1)
    wheel_inputs(fft, v, SPEED, t[:2])                       # the grid, made once
    gen = time.perf_counter() - t0
    kw = {"vehicle": v, "speed": SPEED, "duration": duration, "channels": ()}
    a = rc.simulate(s, harm, **kw)
    b = rc.simulate(s, fft, **kw)
    diff = _error(b.q, b.qd, a.q, a.qd)
    sec.checks[f"{name}: simulate on the FFT road == on the harmonic road (1e-6)"] = \
        diff < 1e-6
    times = interleaved({
        "road harmonic": lambda: wheel_inputs(harm, v, SPEED, t),
        "road fft": lambda: wheel_inputs(fft, v, SPEED, t),
        "simulate harmonic": lambda: rc.simulate(s, harm, **kw),
        "simulate fft": lambda: rc.simulate(s, fft, **kw)}, repeats=repeats)
    r = {k: times[k].median for k in times}
    r.update(name=name, n_dof=len(v.dof), generation=gen, diff=diff,
             spread=max(x.spread for x in times.values()))
    return r


def _share_table(rows: list[dict], repeats: int, duration: float) -> Table:
    tab = Table(f"The road in simulate: {duration:g} s at 1 kHz, {SPEED:g} m/s, ISO 8608 class "
                "C (isotropic, 2000 lines)",
                ["vehicle", "DOF", "road harmonic", "road FFT", "FFT grid (once)",
                 "simulate harmonic", "simulate FFT", "road share harmonic", "road share FFT",
                 "simulate speed-up", "response difference"])
    for r in rows:
        tab.rows.append([r["name"], r["n_dof"], fmt_time(r["road harmonic"]),
                         fmt_time(r["road fft"]), fmt_time(r["generation"]),
                         fmt_time(r["simulate harmonic"]), fmt_time(r["simulate fft"]),
                         f"{r['road harmonic'] / r['simulate harmonic']:.0%}",
                         f"{r['road fft'] / r['simulate fft']:.0%}",
                         fmt_ratio(r["simulate harmonic"] / r["simulate fft"]),
                         f"{r['diff']:.1e}"])
    tab.notes.append(f"median of {repeats} interleaved runs, largest spread "
                     f"{max(r['spread'] for r in rows):.0%}; response difference: of q and q' "
                     "relative to their peaks; the FFT grid is made on first use (the road's "
                     "one-off cost, not counted in 'road FFT').")
    return tab


def _lsim(sec: Section, repeats: int, duration: float, say) -> tuple[Table, list[dict]]:

    rows = []
    for name in ("car", "truck-8-wheel"):
        say(f"road: simulate vs lsim, {name}")
        rows.append(_lsim_one(sec, name, repeats, duration))
    return _lsim_table(rows, repeats, duration), rows


def _lsim_one(sec: Section, name: str, repeats: int, duration: float) -> dict:
    import ridecomfort as rc
    from ridecomfort.dynamics.simulate import time_grid
    from ridecomfort.road import iso8608_fft, wheel_inputs

    v = rc.load_example(name)
    s = rc.assemble(v)
    road = iso8608_fft("C", seed=1)
    kw = {"vehicle": v, "speed": SPEED, "duration": duration, "channels": ()}
    ex = rc.simulate(s, road, dt=DT, **kw)
    fine = rc.simulate(s, road, dt=DT / 16, **kw)
    ref_q, ref_qd = fine.q[:, ::16], fine.qd[:, ::16]
    err_sim = _error(ex.q, ex.qd, ref_q, ref_qd)
    ls = _Lsim(s, v, road)
    q, qd = ls.run(duration, DT)
    err_l1 = _error(q, qd, ref_q, ref_qd)
    k, err_lk = 1, err_l1
    while err_lk > err_sim and k < 16:
        k *= 2
        q, qd = ls.run(duration, DT / k)
        err_lk = _error(q[:, ::k], qd[:, ::k], ref_q, ref_qd)
    mq, mqd = _modal_stepping(s, v, road, duration, DT)
    sec.checks[f"{name}: modal stepping == simulate (1e-9)"] = \
        _error(mq, mqd, ex.q, ex.qd) < 1e-9
    t = time_grid(duration, DT)
    h, _ = wheel_inputs(road, v, SPEED, t)
    cands = {"simulate": lambda: rc.simulate(s, road, dt=DT, **kw),
             "road": lambda: wheel_inputs(road, v, SPEED, t),
             "lsim dt": lambda: ls.run(duration, DT),
             "lsim alone": lambda: ls.run(duration, DT, h=h),
             "modal": lambda: _modal_stepping(s, v, road, duration, DT)}
    if k > 1:
        cands["lsim matched"] = lambda: ls.run(duration, DT / k)
    times = interleaved(cands, repeats=repeats)
    r = {key: tm.median for key, tm in times.items()}
    r.update(name=name, n_dof=len(v.dof), err_sim=err_sim, err_l1=err_l1, k=k,
             err_lk=err_lk, matched=err_lk <= err_sim,
             spread=max(x.spread for x in times.values()))
    r.setdefault("lsim matched", r["lsim dt"])
    return r


def _lsim_table(rows: list[dict], repeats: int, duration: float) -> Table:
    tab = Table(f"simulate (exact, cubic hold) against scipy.signal.lsim (linear hold), "
                f"{duration:g} s at 1 kHz on the FFT road, the road counted in both",
                ["vehicle", "DOF", "simulate", "error", "lsim at dt", "error",
                 "lsim at equal accuracy", "dt", "error", "lsim / simulate (same dt)",
                 "lsim / simulate (equal accuracy)", "lsim alone", "simulate w/o road",
                 "modal stepping"])
    for r in rows:
        flag = "" if r["matched"] else " (not reached)"
        tab.rows.append([r["name"], r["n_dof"], fmt_time(r["simulate"]), f"{r['err_sim']:.1e}",
                         fmt_time(r["lsim dt"]), f"{r['err_l1']:.1e}",
                         fmt_time(r["lsim matched"]) + flag, f"dt/{r['k']}",
                         f"{r['err_lk']:.1e}", fmt_ratio(r["lsim dt"] / r["simulate"]),
                         fmt_ratio(r["lsim matched"] / r["simulate"]),
                         fmt_time(r["lsim alone"]), fmt_time(r["simulate"] - r["road"]),
                         fmt_time(r["modal"])])
    tab.notes.append("errors of q and q' against simulate at dt/16 (relative to the peaks); "
                     "'lsim alone': on samples given; 'simulate w/o road': simulate minus "
                     "wheel_inputs (stepping, outputs); 'modal stepping': a candidate for "
                     "simulate's loop (this module's docstring), road included. "
                     f"Median of {repeats} interleaved runs, largest spread "
                     f"{max(r['spread'] for r in rows):.0%}.")
    return tab


def _long(sec: Section, lengths: tuple[float, ...], say) -> tuple[Table, list[dict]]:
    import ridecomfort as rc
    from ridecomfort.dynamics.simulate import time_grid
    from ridecomfort.road import iso8608_fft, wheel_inputs

    v = rc.load_example("truck-8-wheel")
    rows = []
    for km in lengths:
        say(f"road: {km:g} km")
        samples = []
        for _ in range(2):
            tracemalloc.start()
            t0 = time.perf_counter()
            road = iso8608_fft("C", seed=2, length=km * 1e3)
            t = time_grid(km * 1e3 / SPEED, DT)
            h, hd = wheel_inputs(road, v, SPEED, t)
            samples.append(time.perf_counter() - t0)
            _, peak = tracemalloc.get_traced_memory()
            tracemalloc.stop()
            out = h.nbytes + hd.nbytes
            lines = road.spectrum.lines
            del road, h, hd
        samples.sort()
        rows.append({"km": km, "seconds": samples[0], "spread": (samples[-1] - samples[0])
                     / samples[0], "peak_MB": peak / 1e6, "output_MB": out / 1e6,
                     "samples": t.size, "lines": lines})
    slope = loglog_slope([r["km"] for r in rows], [r["seconds"] for r in rows])
    mslope = loglog_slope([r["km"] for r in rows], [r["peak_MB"] for r in rows])
    tab = Table(f"A long road under the truck's 8 wheels at {SPEED:g} m/s, 1 kHz: the FFT "
                "road made for its length, then wheel_inputs",
                ["length", "samples", "lines", "time", "spread", "per km",
                 "peak memory traced", "of which the output h, h'", "per km"])
    for r in rows:
        tab.rows.append([f"{r['km']:g} km", r["samples"], r["lines"],
                         fmt_time(r["seconds"]), f"{r['spread']:.0%}",
                         fmt_time(r["seconds"] / r["km"]), f"{r['peak_MB']:.0f} MB",
                         f"{r['output_MB']:.0f} MB", f"{r['peak_MB'] / r['km']:.1f} MB"])
    tab.notes.append(f"growth exponent against length: time {slope:.2f}, memory {mslope:.2f} "
                     "(1: linear). Memory: the grid of the lines (32 bytes per point and run, "
                     "about 2 length/step points per track), a window of heights under the "
                     "wheels, the output; the samples are interpolated in blocks of 65536. "
                     "Harmonic lines summed directly would cost samples x lines x wheels "
                     "(5e5 x 28190 x 8 at 10 km).")
    sec.data["long_road_exponents"] = {"time": slope, "memory": mslope}
    return tab, rows


def run(*, quick: bool = False, progress=None) -> Section:
    say = progress or (lambda msg: None)
    sec = Section(NAME, TITLE)
    repeats = 2 if quick else 5
    duration = 1.0 if quick else 10.0
    t1, share = _share(sec, repeats, duration, say)
    t2, vs = _lsim(sec, repeats, duration, say)
    t3, long = _long(sec, (0.2, 0.5) if quick else (1.0, 2.0, 5.0, 10.0), say)
    sec.tables += [t1, t2, t3]
    sec.data.update(share=share, lsim=vs, long=long)
    worst = max(r["road fft"] / r["simulate fft"] for r in share)
    sec.targets.append(Target(f"the road's share of simulate, {duration:g} s ISO run",
                              "<= 10 %", ", ".join(f"{r['name']} "
                                                   f"{r['road fft'] / r['simulate fft']:.0%}"
                                                   for r in share), worst <= 0.10,
                              "FFT road (harmonic: " + ", ".join(
                                  f"{r['road harmonic'] / r['simulate harmonic']:.0%}"
                                  for r in share) + ")"))
    least = min(r["lsim matched"] / r["simulate"] for r in vs)
    sec.targets.append(Target("simulate vs lsim at equal accuracy, car and truck", ">= 3x",
                              ", ".join(f"{r['name']} "
                                        f"{fmt_ratio(r['lsim matched'] / r['simulate'])}"
                                        + ("" if r["matched"] else " (lsim did not reach it)")
                                        for r in vs), least >= 3,
                              "same dt: " + ", ".join(fmt_ratio(r["lsim dt"] / r["simulate"])
                                                      for r in vs)))
    ex = sec.data["long_road_exponents"]["time"]
    sec.targets.append(Target("a long road in linear time", "exponent ~1",
                              f"{ex:.2f}", ex < 1.3, "bounded work per sample (blocks)"))
    return sec
