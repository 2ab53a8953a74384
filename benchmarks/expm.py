"""simulate's own matrix exponential against scipy.linalg.expm, with and without thread limits.

``python -m benchmarks.expm [--quick]`` (not part of ``python -m benchmarks``).

:func:`ridecomfort.dynamics.simulate._expm` (balanced, Higham's Padé 13 with
numpy's products) exists because numpy and scipy link separate OpenBLAS
builds with separate thread pools: a simulation alternates between the
exponential of the hold matrix and numpy's products, and with scipy's
exponential the two pools were seen to compete.  Measured here, side by side
in one run, round-robin:

- the repeated-simulation case: ``simulate`` called back to back on the same
  vehicle (a 50 mm bump at 20 m/s, 2 s at 1 kHz, exact method), once with
  the own exponential and once with ``scipy.linalg.expm`` patched in, for
  11, 23 and 35 DOF; each with the default thread pools and with
  ``threadpoolctl.threadpool_limits(1)`` around the loop of calls (both
  pools at one thread); and, with the default pools, scipy's exponential
  held at one thread for its own call only ("scipy held");
- the exponential alone, of the same hold matrices (54, 78 and 102 square),
  own and scipy's, default threads and limited;
- the two responses agree (relative difference of q, q' and the channels).

A figure is the median time per ``simulate`` call (or per exponential) over
repeated samples; the spread is (max - min) / median of the samples.  The
ratios depend on the number of cores (this issue's claim is about 2) and on
what else runs on the machine.
"""

from __future__ import annotations

import argparse
import contextlib
import sys
import time
from typing import Any

import numpy as np

from .common import (
    Section,
    Table,
    Target,
    Timing,
    environment,
    fmt_ratio,
    fmt_time,
    format_table,
)
from .vehicles import NUMERIC_SIZES, vehicle

NAME = "expm"
TITLE = "Matrix exponential in simulate: own Padé 13 vs scipy.linalg.expm, thread limits"

SPEED = 20.0
DT = 1e-3
SIZES = (NUMERIC_SIZES[0], NUMERIC_SIZES[2], NUMERIC_SIZES[4])  # 11, 23, 35 DOF


def _scipy_one_thread():
    """scipy's exponential with the BLAS pools held at one thread for that call only."""
    import scipy.linalg
    from threadpoolctl import ThreadpoolController

    controller = ThreadpoolController()

    def expm(X):
        with controller.limit(limits=1, user_api="blas"):
            return scipy.linalg.expm(X)

    return expm


@contextlib.contextmanager
def _exponential(which: str):
    """simulate with its own exponential, or with scipy's patched in (alone or held)."""
    import scipy.linalg

    import ridecomfort.dynamics.simulate as sim

    own = sim._expm
    if which == "scipy":
        sim._expm = scipy.linalg.expm
    elif which == "scipy held":
        sim._expm = _scipy_one_thread()
    try:
        yield
    finally:
        sim._expm = own


def _limits(threads: str):
    from threadpoolctl import threadpool_limits

    return threadpool_limits(1) if threads == "1 thread" else contextlib.nullcontext()


def _interleaved(candidates: dict[str, Any], repeats: int) -> dict[str, Timing]:
    out: dict[str, list[float]] = {k: [] for k in candidates}
    for _ in range(repeats):
        for key, fn in candidates.items():
            out[key].append(fn())
    return {k: Timing(tuple(v)) for k, v in out.items()}


def run(*, quick: bool = False, progress=None) -> Section:
    """The measurements of the module docstring, as a benchmark section."""
    import scipy.linalg

    from ridecomfort.derive.assembly import assemble
    from ridecomfort.dynamics.simulate import _expm
    from ridecomfort.dynamics.statespace import state_form
    from ridecomfort.road import Bump, Road

    say = progress or (lambda msg: None)
    sec = Section(NAME, TITLE)
    duration = 0.5 if quick else 2.0
    calls = 3 if quick else 10
    repeats = 3 if quick else 9
    sizes = SIZES[:1] if quick else SIZES
    road = Road.on(Bump(0.05, 0.5, 1.0))
    threads = ("default", "1 thread")
    t_sim = Table(f"simulate called {calls} times back to back (bump, {duration:g} s at "
                  f"1 kHz): median per call",
                  ["DOF", "threads", "own expm", "scipy expm", "scipy / own",
                   "scipy held at 1 thread", "held / own", "spread own", "spread scipy"])
    t_exp = Table("The exponential of the hold matrix alone: median per call",
                  ["DOF", "matrix", "threads", "own", "scipy", "scipy / own"])
    rows: list[dict[str, Any]] = []
    for size in sizes:
        v = vehicle(size)
        s = assemble(v)
        n = size.n_dof
        say(f"expm: {n} DOF")
        kw = {"vehicle": v, "speed": SPEED, "duration": duration, "dt": DT}
        from ridecomfort.dynamics.simulate import simulate

        ref = simulate(s, road, **kw)
        with _exponential("scipy"):
            other = simulate(s, road, **kw)
        dev = max(float(np.abs(getattr(ref, a) - getattr(other, a)).max()
                        / max(np.abs(getattr(ref, a)).max(), 1e-300))
                  for a in ("q", "qd", "values"))
        sec.checks[f"{n} DOF: the response with scipy's expm equals the own one (rel. dev "
                   f"{dev:.1e} < 1e-9)"] = bool(dev < 1e-9)

        def loop(which: str, limit: str, s=s, kw=kw):
            def sample() -> float:
                with _exponential(which), _limits(limit):
                    t0 = time.perf_counter()
                    for _ in range(calls):
                        simulate(s, road, **kw)
                    return (time.perf_counter() - t0) / calls
            return sample

        cands = {(w, lim): loop(w, lim) for lim in threads for w in ("own", "scipy")}
        cands[("scipy held", "default")] = loop("scipy held", "default")
        for fn in cands.values():
            fn()                                    # warm-up
        res = _interleaved(cands, repeats)
        for lim in threads:
            a, b = res[("own", lim)], res[("scipy", lim)]
            c = res.get(("scipy held", lim))
            rows.append({"n_dof": n, "threads": lim, "own_s": a.median, "scipy_s": b.median,
                         "ratio": b.median / a.median, "spread_own": a.spread,
                         "spread_scipy": b.spread,
                         "scipy_held_s": c.median if c else None})
            t_sim.rows.append([n, lim, fmt_time(a.median), fmt_time(b.median),
                               fmt_ratio(b.median / a.median),
                               fmt_time(c.median) if c else "-",
                               fmt_ratio(c.median / a.median) if c else "-",
                               f"{a.spread:.0%}", f"{b.spread:.0%}"])
        # the exponential alone, of the hold matrix simulate builds (A dt, E dt, 3 blocks of I)
        form = state_form(s).rate_free()
        ns, ni = form.E.shape
        X = np.zeros((ns + 4 * ni, ns + 4 * ni))
        X[:ns, :ns] = form.A * DT
        X[:ns, ns:ns + ni] = form.E * DT
        for j in range(3):
            lo = ns + j * ni
            X[lo:lo + ni, lo + ni:lo + 2 * ni] = np.eye(ni)
        number = 20 if quick else 200

        def bare(fn, limit: str, X=X, number=number):
            def sample() -> float:
                with _limits(limit):
                    t0 = time.perf_counter()
                    for _ in range(number):
                        fn(X)
                    return (time.perf_counter() - t0) / number
            return sample

        cands = {(w, lim): bare(fn, lim) for lim in threads
                 for w, fn in (("own", _expm), ("scipy", scipy.linalg.expm))}
        for fn in cands.values():
            fn()
        res = _interleaved(cands, repeats)
        for lim in threads:
            a, b = res[("own", lim)], res[("scipy", lim)]
            t_exp.rows.append([n, f"{X.shape[0]}x{X.shape[0]}", lim, fmt_time(a.median),
                               fmt_time(b.median), fmt_ratio(b.median / a.median)])
            rows[-2 if lim == "default" else -1]["expm_own_s"] = a.median
            rows[-2 if lim == "default" else -1]["expm_scipy_s"] = b.median
    t_sim.notes.append("scipy / own > 1: the own exponential is faster. 'scipy held': "
                       "scipy's expm inside threadpoolctl's limit(1) for that call only, the "
                       "products of simulate on the default pools. Interleaved round-robin; "
                       "spread = (max - min) / median of the samples.")
    sec.tables += [t_sim, t_exp]
    sec.data["rows"] = rows
    default = [r for r in rows if r["threads"] == "default"]
    worst = min(r["ratio"] for r in default)
    sec.targets.append(Target(
        "own expm kept: simulate with scipy's (default threads) is slower", "scipy / own > 1",
        f"{worst:.3g}x (smallest over {', '.join(str(r['n_dof']) for r in default)} DOF)",
        worst > 1.0, "with threadpool_limits(1) scipy's is faster: see the table"))
    return sec


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(prog="python -m benchmarks.expm", description=__doc__.split(
        "\n\n")[0])
    p.add_argument("--quick", action="store_true", help="one size, few repeats")
    args = p.parse_args(argv)

    def progress(msg: str) -> None:
        print(f"[{time.strftime('%H:%M:%S')}] {msg}", file=sys.stderr, flush=True)

    env = environment()
    t0 = time.perf_counter()
    sec = run(quick=args.quick, progress=progress)
    print(f"# {sec.title}\n\npython {env['python']}, numpy {env['numpy']}, scipy "
          f"{env['scipy']}; {env['cpu']}, {env['usable_cpus']} usable CPUs; load average "
          f"{env['load_average']}; {time.perf_counter() - t0:.0f} s\n")
    for t in sec.tables:
        print(format_table(t))
    for t in sec.targets:
        print(f"target: {t.name}: wanted {t.target}, measured {t.measured} "
              f"({'met' if t.met else 'NOT met'}; {t.note})")
    failed = [k for k, ok in sec.checks.items() if not ok]
    print("checks: " + ("all passed" if not failed else "FAILED: " + "; ".join(failed)))
    return 0 if not failed else 1


if __name__ == "__main__":
    sys.exit(main())
