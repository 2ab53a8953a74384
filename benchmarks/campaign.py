"""Measurement: verification campaigns and sweeps, in this process and on Dask (issue 15).

1. **Campaign throughput**: ``check_family(N, seed=1)`` (numeric cross-check
   of N random vehicles, drawn and validated one by one) in this process,
   and on a ``LocalCluster`` of 1 and of 2 worker processes (one thread
   each); vehicles per second.  The cluster is started and warmed up
   (workers import the package) before the clock starts; every run's outcome
   must equal the serial one.
2. **Sweep throughput**: :func:`ridecomfort.design.sweep` of the truck over a
   grid of ``axle[1].damper`` x ``body.mass`` (every point validated,
   assembled, its modes computed in batches), metrics ``modes`` and
   ``damping``, in this process and on 2 workers; points per second, results
   equal.
3. **Batch damped modes**: :meth:`ridecomfort.derive.batch.Topology.modes`
   (stacked ``numpy.linalg.eig``) against :func:`ridecomfort.modes` one
   parameter set at a time, the same sets; equal frequencies and ratios.

Every figure is the median of at least two runs, with its spread ((max -
min) / median).  The 2-worker figures depend on the number of cores (and
on what else runs on them): the table says how many were usable, and the
load average.
"""

from __future__ import annotations

import os
import time
from typing import Any

import numpy as np

from .common import Section, Table, Target, Timing, fmt_ratio, fmt_time

NAME = "campaign"
TITLE = "Campaigns and sweeps: vehicles and points per second, here and on Dask"


def _cores() -> int:
    return len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") \
        else (os.cpu_count() or 1)


def _load() -> str:
    return f"{os.getloadavg()[0]:.2f}" if hasattr(os, "getloadavg") else "?"


def _times(fn, repeats: int) -> tuple[Timing, Any]:
    out, last = [], None
    for _ in range(repeats):
        t0 = time.perf_counter()
        last = fn()
        out.append(time.perf_counter() - t0)
    return Timing(tuple(out)), last


def _rate(n: int, t: Timing) -> str:
    return f"{n / t.median:.4g}/s (spread {t.spread:.0%})"


def run(*, quick: bool = False, progress=None) -> Section:
    from ridecomfort.derive.campaign import check_family
    from ridecomfort.parallel import cluster, require_dask

    say = progress or (lambda msg: None)
    sec = Section(NAME, TITLE)
    repeats = 2 if quick else 3
    n_vehicles = 60 if quick else 2000
    cores = _cores()
    try:
        require_dask()
        have_dask = True
    except Exception:  # noqa: BLE001 - the section still measures the serial path
        have_dask = False

    # -- 1. campaign ----------------------------------------------------------------
    say(f"campaign: {n_vehicles} vehicles in this process")
    check_family(5, seed=2)                                     # imports, caches
    t_serial, ref = _times(lambda: check_family(n_vehicles, seed=1), repeats)
    rows = [["this process", 1, _rate(n_vehicles, t_serial), fmt_time(t_serial.median),
             "1x"]]
    sec.data["campaign"] = {"vehicles": n_vehicles, "serial_s": list(t_serial.samples)}
    rate2 = None
    if have_dask:
        for workers in (1, 2):
            say(f"campaign: {n_vehicles} vehicles on {workers} worker(s)")
            with cluster(workers=workers) as client:
                check_family(4 * workers, seed=3, client=client)          # warm the workers
                t, out = _times(lambda c=client: check_family(n_vehicles, seed=1, client=c),
                                repeats)
            sec.checks[f"campaign on {workers} worker(s) == serial"] = \
                out.outcome() == ref.outcome()
            rows.append([f"LocalCluster, {workers} process(es)", workers, _rate(n_vehicles, t),
                         fmt_time(t.median), fmt_ratio(t_serial.median / t.median)])
            sec.data["campaign"][f"workers_{workers}_s"] = list(t.samples)
            if workers == 2:
                rate2 = n_vehicles / t.median
    tab = Table(f"Campaign: check --family {n_vehicles} (numeric cross-check, seed 1), "
                f"vehicles per second",
                ["where", "workers", "vehicles/s", "wall time", "speed-up"], rows)
    tab.notes.append(f"{cores} usable CPUs, load average {_load()} at the end: the worker "
                     f"figures depend on both. Each figure: median of {repeats} runs.")
    if not have_dask:
        tab.notes.append("Dask not installed (pip install 'ridecomfort[distributed]'): "
                         "only the serial path measured.")
    sec.tables.append(tab)
    sec.checks["campaign agrees"] = ref.agree
    if rate2 is not None:
        sec.targets.append(Target("random family on 2 cores (issue 15 item 1)", ">= 1000 /s",
                                  f"{rate2:.4g}/s", rate2 >= 1000,
                                  f"{cores} usable CPUs, load {_load()}; serial "
                                  f"{n_vehicles / t_serial.median:.4g}/s"))

    # -- 2. sweep ---------------------------------------------------------------------
    import tomllib

    from ridecomfort.design import Damping, Modes, grid, sweep
    from ridecomfort.examples import example_text

    truck = tomllib.loads(example_text("truck-8-wheel"))
    side = 6 if quick else 30
    design = grid({"axle[1].damper": np.linspace(5e3, 3e4, side),
                   "body.mass": np.linspace(8e3, 1.4e4, side)})
    n_points = design.n_points
    srows = []
    for metric in (Modes(), Damping()):
        say(f"sweep: {n_points} points, {metric}")
        t_s, ref_s = _times(lambda m=metric: sweep(truck, design, m), repeats)
        srows.append([str(metric), "this process", _rate(n_points, t_s), "1x"])
        if have_dask:
            with cluster(workers=2) as client:
                sweep(truck, grid({"body.mass": [9e3, 1e4]}), metric, client=client)
                t_d, out = _times(lambda m=metric, c=client: sweep(truck, design, m, client=c),
                                  repeats)
            sec.checks[f"sweep {metric} on 2 workers == serial"] = bool(
                np.array_equal(out.values, ref_s.values))
            srows.append([str(metric), "LocalCluster, 2 processes", _rate(n_points, t_d),
                          fmt_ratio(t_s.median / t_d.median)])
        sec.data[f"sweep_{metric}"] = {"points": n_points, "serial_s": list(t_s.samples)}
    stab = Table(f"Sweep of the truck over a {side} x {side} grid (axle[1].damper x "
                 f"body.mass): points per second",
                 ["metric", "where", "points/s", "speed-up"], srows)
    stab.notes.append("Per point: the description with the keys set, Vehicle.from_dict, the "
                      "formal assembly, then the modes of the chunk in one batch and the MAC "
                      f"tracking. {cores} usable CPUs, load {_load()}.")
    sec.tables.append(stab)

    # -- 3. batch damped modes -----------------------------------------------------------
    import ridecomfort as rc
    from ridecomfort.derive.batch import topology

    say("batch damped modes")
    v = rc.load_example("truck-8-wheel")
    topo = topology(v)
    n_sets = 256 if quick else 4096
    n_loop = 30 if quick else 300
    rng = np.random.default_rng(11)
    vals = {k: d * rng.uniform(0.8, 1.2, n_sets) for k, d in topo.defaults.items()}
    t_b, bm = _times(lambda: topo.modes(vals), repeats)
    t_u, _ = _times(lambda: topo.modes(vals, damped=False), repeats)
    mats = topo.assemble({k: a[:n_loop] for k, a in vals.items()})
    systems = [rc.LinearSystem(M=mats.M[i], B=mats.B[i], C=mats.C[i], Kh=mats.Kh[i],
                               Bh=mats.Bh[i], dof=mats.dof, inputs=mats.inputs, n=topo.n,
                               p=topo.p, m=topo.m) for i in range(n_loop)]
    t_l, loop = _times(lambda: [rc.modes(s) for s in systems], repeats)
    ok = all(np.allclose(bm.damping_ratio[i], r.damping_ratio, rtol=1e-7) and
             np.allclose(bm.natural_hz[i], r.natural_hz, rtol=1e-8) for i, r in enumerate(loop))
    sec.checks["batch damped modes == modes() one by one"] = bool(ok and loop)
    per_b, per_u, per_l = t_b.median / n_sets, t_u.median / n_sets, t_l.median / n_loop
    sec.tables.append(Table(
        "Modes of the truck (16 DOF) for many parameter sets (+-20 %): time per set",
        ["method", "per set", "spread", "sets/s", "vs modes() loop"],
        [["Topology.modes, undamped (eigh over the batch)", fmt_time(per_u),
          f"{t_u.spread:.0%}", f"{1 / per_u:.3g}", fmt_ratio(per_l / per_u)],
         ["Topology.modes, damped (eig of -L over the batch)", fmt_time(per_b),
          f"{t_b.spread:.0%}", f"{1 / per_b:.3g}", fmt_ratio(per_l / per_b)],
         ["ridecomfort.modes one by one (scipy eigh + eig)", fmt_time(per_l),
          f"{t_l.spread:.0%}", f"{1 / per_l:.3g}", "1x"]],
        [f"{n_sets} sets per batch, {n_loop} in the loop; one thread per call (numpy's "
         "LAPACK may use more: a figure of this machine's BLAS)."]))
    sec.data["modes"] = {"batch_damped_s": per_b, "batch_undamped_s": per_u,
                         "loop_s": per_l}
    return sec
