"""Measurement 2: numeric assembly per vehicle, and batch throughput.

Per vehicle (the 8-wheel truck example and the size sweep): the numeric
formal assembly :func:`ridecomfort.derive.assembly.assemble` against a ``lambdify``
of the symbolic matrices evaluated at the vehicle's numbers.  ``assemble``
lays out each element's members once per :class:`~ridecomfort.Vehicle`
object and keeps that layout, so it is timed twice: again for the same
vehicle (layout kept; the counterpart of calling a ``lambdify`` that was
built beforehand) and for a new vehicle object (layout built; what each
variant of a parameter study costs one by one).  The ``lambdify`` set-up
(symbolic assembly and code generation) is timed too.

Batch: M, C and the undamped natural frequencies of many parameter sets of
one topology (every parameter drawn within +-20 % of the truck's) with
:meth:`ridecomfort.derive.batch.Topology.frequencies` (vectorised block rules,
:func:`numpy.linalg.eigvalsh` over the batch, threads), against a Python loop
of the ``lambdify`` matrices and :func:`scipy.linalg.eigh`; frequencies
checked equal.
"""

from __future__ import annotations

import dataclasses
import time
from typing import Any

import numpy as np

from .common import (
    Section,
    Table,
    Target,
    fmt_ratio,
    fmt_time,
    interleaved,
    loglog_slope,
    median_time,
    per_call,
)
from .vehicles import NUMERIC_SIZES, vehicle

NAME = "assembly"
TITLE = "Numeric assembly per vehicle and batch natural frequencies"


def _lambdified(v) -> tuple[Any, list[float]]:
    """A lambdify of the symbolic M, B, C, Kh, Bh and the vehicle's numbers."""
    import sympy

    from ridecomfort.derive.assembly import assemble

    s = assemble(v, symbolic=True)
    syms = sorted(s.values, key=str)
    f = sympy.lambdify(syms, [s.M, s.B, s.C, s.Kh, s.Bh], modules="numpy")
    return f, [float(s.values[k]) for k in syms]


def _same_numeric(a, b) -> bool:
    for k in ("M", "B", "C", "Kh", "Bh"):
        x, y = np.asarray(a.matrix(k), dtype=float), np.asarray(b.matrix(k), dtype=float)
        if x.shape != y.shape or not np.allclose(x, y, rtol=1e-12,
                                                 atol=1e-12 * max(np.abs(x).max(), 1.0)):
            return False
    return True


def _new_vehicle_time(v, count: int, repeats: int) -> float:
    """Median time of assemble() on a new Vehicle object (its layout not yet built), s."""
    from ridecomfort.derive.assembly import assemble

    samples = []
    for _ in range(repeats):
        copies = [dataclasses.replace(v) for _ in range(count)]
        t0 = time.perf_counter()
        for c in copies:
            assemble(c)
        samples.append((time.perf_counter() - t0) / count)
    samples.sort()
    return samples[len(samples) // 2]


def _draw(topo, n_sets: int, seed: int = 11) -> dict[str, np.ndarray]:
    """Every parameter within +-20 % of the vehicle's value (signs kept)."""
    rng = np.random.default_rng(seed)
    return {k: d * rng.uniform(0.8, 1.2, n_sets) for k, d in topo.defaults.items()}


def _loop_frequencies(f, vals: dict[str, np.ndarray], count: int,
                      order: list[str]) -> np.ndarray:
    """The reference: per set, the lambdified matrices and scipy.linalg.eigh."""
    import scipy.linalg

    rows = []
    cols = [vals[k] for k in order]
    for i in range(count):
        M, _, C, _, _ = f(*[c[i] for c in cols])
        w2 = scipy.linalg.eigh(C, M, eigvals_only=True)
        rows.append(np.sqrt(np.clip(w2, 0.0, None)) / (2 * np.pi))
    return np.array(rows)


def run(*, quick: bool = False, progress=None) -> Section:
    from ridecomfort.derive.assembly import assemble
    from ridecomfort.derive.batch import topology
    from ridecomfort.examples import load_example

    say = progress or (lambda msg: None)
    sec = Section(NAME, TITLE)
    truck = load_example("truck-8-wheel")

    # -- per vehicle -----------------------------------------------------------------
    say("assembly: per vehicle")
    rows = []
    cases = [("truck-8-wheel", truck)] + [(f"{s.n_dof} DOF", vehicle(s)) for s in
                                          (NUMERIC_SIZES[::2] if quick else NUMERIC_SIZES)]
    copies_per_sample = 20 if quick else 50
    for label, v in cases:
        f, args = _lambdified(v)
        ref = assemble(dataclasses.replace(v))      # a new object: layout built
        first, again = assemble(v), assemble(v)     # the second keeps the first's layout
        sec.checks[f"{label}: assemble again (layout kept) == new vehicle"] = \
            _same_numeric(first, ref) and _same_numeric(again, ref)
        M, B, C, Kh, Bh = f(*args)
        sec.checks[f"{label}: lambdify == assemble"] = all(
            np.allclose(np.asarray(a, dtype=float), ref.matrix(k), rtol=1e-12,
                        atol=1e-9 * np.abs(ref.matrix(k)).max())
            for a, k in zip((M, B, C, Kh, Bh), ("M", "B", "C", "Kh", "Bh"), strict=True))
        reps = 5 if quick else 9
        t_again = per_call(lambda v=v: assemble(v), repeats=reps)
        t_lam = per_call(lambda f=f, a=args: f(*a), repeats=reps)
        t_new = _new_vehicle_time(v, copies_per_sample, reps)
        t_setup = median_time(lambda v=v: _lambdified(v), repeats=3)
        rows.append({"case": label, "n_dof": len(v.dof), "assemble_again": t_again.median,
                     "assemble_new": t_new, "lambdify": t_lam.median,
                     "lambdify_setup": t_setup.median})
    t1 = Table("Numeric assembly: median time per vehicle (M, B, C, Kh, Bh)",
               ["vehicle", "DOF", "assemble again", "assemble new vehicle", "lambdify call",
                "lambdify set-up", "lambdify / again", "lambdify / new"])
    for r in rows:
        t1.rows.append([r["case"], r["n_dof"], fmt_time(r["assemble_again"]),
                        fmt_time(r["assemble_new"]), fmt_time(r["lambdify"]),
                        fmt_time(r["lambdify_setup"]),
                        fmt_ratio(r["lambdify"] / r["assemble_again"]),
                        fmt_ratio(r["lambdify"] / r["assemble_new"])])
    sweep = [r for r in rows if r["case"] != "truck-8-wheel"]
    dofs = [r["n_dof"] for r in sweep]
    growth = ", ".join(f"{name} {loglog_slope(dofs, [r[key] for r in sweep]):.2f}"
                       for name, key in (("again", "assemble_again"), ("new", "assemble_new"),
                                         ("lambdify", "lambdify")))
    t1.notes.append(f"growth exponent over the sweep: {growth}")
    t1.notes.append("again = the same Vehicle object (its matrices kept, copied out); "
                    "new = a fresh Vehicle object each call (dataclasses.replace, made untimed).")
    sec.tables.append(t1)
    tr = rows[0]
    sec.targets.append(Target("numeric assembly, truck-8-wheel", "<= 20 us",
                              fmt_time(tr["assemble_again"]) + " again",
                              tr["assemble_again"] <= 20e-6,
                              f"new vehicle {fmt_time(tr['assemble_new'])}; lambdify call "
                              f"{fmt_time(tr['lambdify'])}"))

    # -- batch -----------------------------------------------------------------------
    say("assembly: batch")
    import os

    cores = len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") \
        else (os.cpu_count() or 1)
    n_loop = 200 if quick else 2000
    brows = []
    bcases = [("truck-8-wheel", truck)] + ([] if quick else
                                           [(f"{s.n_dof} DOF", vehicle(s)) for s in NUMERIC_SIZES])
    for label, v in bcases:
        topo_t = median_time(lambda v=v: topology(v), repeats=3)
        topo = topology(v)
        n_sets = (16384 if quick else 131072) if label == "truck-8-wheel" else 32768
        vals = _draw(topo, n_sets)
        f, _ = _lambdified(v)
        order = sorted(topo.defaults)
        got = topo.frequencies({k: a[:n_loop] for k, a in vals.items()})
        want = _loop_frequencies(f, vals, n_loop, order)
        sec.checks[f"{label}: batch frequencies == loop of scipy eigh"] = bool(
            np.allclose(got, want, rtol=1e-9, atol=1e-9 * want.max()))
        part = {k: a[:4096] for k, a in vals.items()}
        cands = {"assemble": lambda t=topo, x=part: t.assemble(x),
                 "batch_1": lambda t=topo, x=vals: t.frequencies(x, workers=1),
                 f"batch_{cores}": lambda t=topo, x=vals, c=cores: t.frequencies(x, workers=c)}
        times = interleaved(cands, repeats=3 if quick else 5)
        loop = median_time(lambda f=f, o=order, x=vals: _loop_frequencies(f, x, n_loop, o),
                           repeats=3)
        rate1 = n_sets / times["batch_1"].median
        rate_c = n_sets / times[f"batch_{cores}"].median
        rate_loop = n_loop / loop.median
        brows.append({"case": label, "n_dof": len(v.dof), "compile": topo_t.median,
                      "assemble_per_set": times["assemble"].median / 4096, "n_sets": n_sets,
                      "rate_1": rate1, "rate_cores": rate_c, "rate_loop": rate_loop})
    t2 = Table(f"Batch: assembly + undamped natural frequencies, parameter sets per second "
               f"({brows[0]['n_sets']} sets per batch for the truck, 32768 for the sweep; "
               f"loop over {n_loop})",
               ["vehicle", "DOF", "topology()", "batch assemble per set (4096)", "batch 1 thread",
                f"batch {cores} threads",
                "loop lambdify + eigh", f"batch {cores} / loop", "threads speed-up"])
    for r in brows:
        t2.rows.append([r["case"], r["n_dof"], fmt_time(r["compile"]),
                        fmt_time(r["assemble_per_set"]), f"{r['rate_1']:.3g}/s",
                        f"{r['rate_cores']:.3g}/s", f"{r['rate_loop']:.3g}/s",
                        fmt_ratio(r["rate_cores"] / r["rate_loop"]),
                        fmt_ratio(r["rate_cores"] / r["rate_1"])])
    sw = [r for r in brows if r["case"] != "truck-8-wheel"]
    if len(sw) >= 2:
        dofs = [r["n_dof"] for r in sw]
        k_b = loglog_slope(dofs, [1 / r["rate_cores"] for r in sw])
        k_l = loglog_slope(dofs, [1 / r["rate_loop"] for r in sw])
        t2.notes.append(f"growth exponent of time per set over the sweep: batch {k_b:.2f}, "
                        f"loop {k_l:.2f}")
    sec.tables.append(t2)
    b = brows[0]
    load = os.getloadavg()[0] if hasattr(os, "getloadavg") else float("nan")
    sec.targets.append(Target(f"batch throughput, truck-8-wheel, {cores} cores", ">= 1e5 /s",
                              f"{b['rate_cores']:.3g}/s", b["rate_cores"] >= 1e5,
                              f"{fmt_ratio(b['rate_cores'] / b['rate_loop'])} the loop; "
                              f"1 thread {b['rate_1']:.3g}/s; load average at the end "
                              f"{load:.2f}"))
    sec.data["per_vehicle"] = rows
    sec.data["batch"] = brows
    return sec
