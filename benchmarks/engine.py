"""Measurement: the energy engine's own choices (issues 13 and 15).

``python -m benchmarks.engine [--quick]`` prints three tables, every figure
a median of repeated runs and every ratio between candidates timed side by
side (round-robin) in the same run:

1. **Private sympy constructors.**  :mod:`lagrange.polynomial` builds each
   matrix entry with ``Mul._from_args``/``Add._from_args`` and sort keys
   that reproduce ``Basic.compare`` (the "shortcut"); the alternative is the
   public ``sympy.Add(*[sympy.Mul(n, *factors) ...])``.  Both run
   :func:`lagrange.derive` on the symbolic energies of the same vehicles
   (5 to 35 DOF), sympy's cache cleared before every run, and must give
   identical entries (``srepr``).
2. **The numeric path.**  The energies written once by :func:`write` (a
   generic writer over :class:`lagrange.Algebra`) with the numeric algebra
   and derived by :func:`lagrange.derive` to float ndarrays, against the
   sympy path with float coefficients that the cross-check uses today
   (``ridecomfort.derive.energy.derive_system(vehicle)``) and against
   :func:`lagrange.derive` alone on the sympy energies; the matrices must be
   equal to round-off.
3. **Exact kinematics.**  :func:`lagrange.linearize` of the energies with
   every body point moved by true rotations (``sin``/``cos`` of roll and
   pitch in every spring and damper deflection), symbolic (all parameters
   symbols) and numeric, against the small-angle energies through
   :func:`lagrange.derive`; the results must be equal.
4. **Condensation.**  The reduced model written with a massless node per
   wheel (spring to the body, tire to the road) and condensed by
   ``derive(..., massless=)``, symbolic and numeric, must equal the reduced
   model that writes the series rate of eq. (1) in directly.

The writer here stands in for the energy side's own generic writer (the
vehicle physics of CONTRACT.md section 5, ``ridecomfort.derive.energy``), written for
this measurement only.
"""

from __future__ import annotations

import argparse
import sys
import time
from collections.abc import Callable
from typing import Any

if __package__ in (None, ""):                      # python benchmarks/engine.py
    from pathlib import Path

    sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

from benchmarks.common import Section, Table, Target, fmt_ratio, fmt_time, format_table
from benchmarks.vehicles import Size, vehicle

NAME = "engine"
TITLE = "Energy engine: private sympy constructors, the numeric path, exact kinematics"

SIZES = (Size(2, 2, unsprung=False), Size(3, 2), Size(4, 5), Size(4, 12), Size(4, 24))
QUICK_SIZES = (Size(2, 2, unsprung=False), Size(4, 5))
EXACT_SIZES = (Size(4, 5), Size(4, 12))


# -- a generic energy writer (CONTRACT.md section 5) ---------------------------------------

def write(ns: Any, v: Any, P: Any, q: tuple, qd: tuple, h: tuple, hd: tuple, *,
          exact: bool = False, massless_wheels: bool = False) -> tuple:
    """T, Pi, R of vehicle `v` in the algebra `ns`, parameters `P` (numbers or symbols).

    A point (x, y) of a rigid body moves by ``w = z - y roll + x pitch``, or
    with ``exact`` by the true rotations Ry(-pitch) Rx(-roll),
    ``w = z + x sin(pitch) - y sin(roll) cos(pitch)`` (and its exact rate).
    With ``massless_wheels`` (a vehicle with wheel DOF) the wheels are the
    paper's reduced model written with a node: no mass, the spring c from
    the body to the node, the tire cg from the node to the road, the damper
    k from the body to the road (no tire damping); the nodes are for
    ``derive(..., massless=)``.
    """
    pos = dict(zip(v.dof, q, strict=True))
    vel = dict(zip(v.dof, qd, strict=True))
    spatial = P.spatial
    half = ns.half
    T: list = []
    Pi: list = []
    R: list = []

    def motion(body: str) -> Any:
        """``point(x, y) -> (w, w')`` of the body called `body`."""
        z, zd = pos[f"{body}.z"], vel[f"{body}.z"]
        p, pd = pos[f"{body}.pitch"], vel[f"{body}.pitch"]
        r, rd = (pos[f"{body}.roll"], vel[f"{body}.roll"]) if spatial else (None, None)
        if exact:
            sp_, cp = ns.sin(p), ns.cos(p)
            sr, cr = (ns.sin(r), ns.cos(r)) if spatial else (None, None)

        def point(x: Any, y: Any) -> tuple:
            if not exact:
                if not spatial:
                    return z + x * p, zd + x * pd
                return ns.sum([z, x * p, -y * r]), ns.sum([zd, x * pd, -y * rd])
            if not spatial:
                return z + x * sp_, zd + x * cp * pd
            return (ns.sum([z, x * sp_, -y * sr * cp]),
                    ns.sum([zd, x * cp * pd, -y * (cr * cp * rd - sr * sp_ * pd)]))

        return point

    def element(c: Any, k: Any, a: tuple, b: tuple) -> None:
        """A spring c and damper k between motions a and b (each (w, w'))."""
        if c != 0:
            Pi.append(half * c * (a[0] - b[0]) ** 2)
        if k != 0:
            R.append(half * k * (a[1] - b[1]) ** 2)

    def rigid(name: str, m: Any, Ix: Any, Iy: Any) -> None:
        """The inertia of a rigid body (or a point mass: Ix = Iy = None)."""
        for inertia, dof in ((m, "z"), (Ix if spatial else None, "roll"), (Iy, "pitch")):
            if inertia is not None:
                T.append(half * inertia * vel[f"{name}.{dof}"] ** 2)

    body = motion("body")
    rigid("body", P.M, P.Ix, P.Iy)
    for i, a in enumerate(P.added, start=1):
        name = f"a{i}"
        if a.kind == "one_point":
            rigid(name, a.m, None, None)
            element(a.cc, a.bc, (pos[f"{name}.z"], vel[f"{name}.z"]), body(a.eX, a.eY))
            continue
        rigid(name, a.m, a.Ixa, a.Iya)
        own = motion(name)
        for mt in a.mounts:
            element(mt.cc, mt.bc, own(mt.dx, mt.dy),
                    body(a.eX + mt.dx, a.eY + mt.dy if spatial else None))
    for j, ax in enumerate(P.axles, start=1):
        for side, y in ((("L", ax.b), ("R", -ax.b)) if spatial else (("", None),)):
            k = v.inputs.index(f"h{j}{side}")
            road = (h[k], hd[k])
            at = body(ax.x, y)
            if not P.unsprung:
                element(ax.c, ax.k, at, road)
                continue
            wheel = f"w{j}{side}"
            node = (pos[f"{wheel}.z"], vel[f"{wheel}.z"])
            if massless_wheels:
                element(ax.c, 0, node, at)
                element(ax.cg, 0, node, road)
                element(0, ax.k, at, road)
                continue
            rigid(wheel, ax.mu, None, None)
            element(ax.c, ax.k, node, at)
            element(ax.cg, ax.kg, node, road)
    return ns.sum(T), ns.sum(Pi), ns.sum(R)


def _vars(ns: Any, v: Any) -> tuple:
    return (ns.variables(v.dof), ns.variables([f"{d}'" for d in v.dof]), ns.variables(v.inputs),
            ns.variables([f"{i}'" for i in v.inputs]))


def numeric_eom(v: Any, P: Any, *, exact: bool = False, linear: bool = False) -> Any:
    """Write with the numeric algebra and derive (or linearize): the whole numeric path."""
    from lagrange import NUMERIC, derive, linearize

    q, qd, h, hd = _vars(NUMERIC, v)
    fn = linearize if linear else derive
    return fn(*write(NUMERIC, v, P, q, qd, h, hd, exact=exact), q, qd, h=h, hdot=hd)


def symbolic_energies(v: Any, P: Any, *, exact: bool = False) -> tuple:
    from lagrange import SYMBOLIC

    q, qd, h, hd = _vars(SYMBOLIC, v)
    return write(SYMBOLIC, v, P, q, qd, h, hd, exact=exact), (q, qd, h, hd)


# -- timing ---------------------------------------------------------------------------

def _close(a: Any, b: Any, keys: tuple = ("M", "B", "C", "Kh", "Bh")) -> bool:
    """Float matrices of two systems equal to round-off (relative to each matrix's scale)."""
    import numpy as np

    return all(np.allclose(getattr(a, k), getattr(b, k), rtol=1e-12,
                           atol=1e-12 * np.abs(getattr(b, k)).max(initial=1.0)) for k in keys)


def _clear() -> None:
    from sympy.core.cache import clear_cache

    clear_cache()


def side_by_side(candidates: dict[str, Callable[[], Any]], *, rounds: int,
                 min_time: float = 0.02, setup: Callable[[], Any] | None = None) -> dict:
    """Per-call medians of candidates run round-robin: each round, each candidate is
    called in a loop for at least `min_time` (at least once; `setup` untimed before
    each call when given, then one call per round)."""
    import statistics

    samples: dict[str, list[float]] = {k: [] for k in candidates}
    for fn in candidates.values():      # warm up (imports, caches of the code, not of sympy)
        if setup:
            setup()
        fn()
    for _ in range(rounds):
        for name, fn in candidates.items():
            if setup:
                setup()
                t0 = time.perf_counter()
                fn()
                samples[name].append(time.perf_counter() - t0)
                continue
            count, t0 = 0, time.perf_counter()
            while True:
                fn()
                count += 1
                elapsed = time.perf_counter() - t0
                if elapsed >= min_time:
                    break
            samples[name].append(elapsed / count)
    return {k: (statistics.median(s), (max(s) - min(s)) / statistics.median(s))
            for k, s in samples.items()}


# -- the measurements -----------------------------------------------------------------------

def _builders(sec: Section, sizes: tuple, rounds: int, say: Callable) -> Table:
    import sympy

    import lagrange.polynomial as poly
    from lagrange import derive
    from ridecomfort.derive.energy import energies

    table = Table("Private sympy constructors against the public ones: lagrange.derive, "
                  "symbolic, cache cleared", ["DOF", "private (shortcut)", "public Add/Mul",
                                              "public / private", "spread"])

    def public(run: Callable) -> Callable:
        def go() -> Any:
            saved = list(poly._SHORTCUT)
            poly._SHORTCUT[:] = [False]
            try:
                return run()
            finally:
                poly._SHORTCUT[:] = saved
        return go

    assert poly._shortcut_ok()
    for size in sizes:
        say(f"engine: builders at {size.n_dof} DOF")
        E = energies(vehicle(size), symbolic=True)

        def run(E=E):
            return derive(E.T, E.Pi, E.R, E.q, E.qdot, h=E.h, hdot=E.hdot,
                          massless=E.massless or None)

        times = side_by_side({"private": run, "public": public(run)}, rounds=rounds,
                             setup=_clear)
        a, b = run(), public(run)()
        sec.checks[f"{size.n_dof} DOF: private == public (srepr)"] = all(
            sympy.srepr(getattr(a, k)) == sympy.srepr(getattr(b, k))
            for k in ("M", "B", "C", "Kh", "Bh", "F"))
        ratio = times["public"][0] / times["private"][0]
        table.rows.append([size.n_dof, fmt_time(times["private"][0]),
                           fmt_time(times["public"][0]), fmt_ratio(ratio),
                           f"{max(times['private'][1], times['public'][1]):.0%}"])
        sec.data.setdefault("builders", []).append(
            {"n_dof": size.n_dof, "private_s": times["private"][0],
             "public_s": times["public"][0], "ratio": ratio})
    table.notes.append("private: lagrange.polynomial._build_fast (Mul._from_args, "
                       "Add._from_args, sort keys of Basic.compare); public: "
                       "sympy.Add(*[sympy.Mul(number, *factors)]). Spread: (max - min) / "
                       "median of the rounds, the larger of the two.")
    return table


def _entries(sec: Section, size: Size, rounds: int, say: Callable) -> Table:
    """The builders alone, per matrix entry, by the number of terms in the entry."""
    import statistics

    import lagrange.polynomial as poly
    from lagrange import derive
    from ridecomfort.derive.energy import energies

    say(f"engine: builders per entry at {size.n_dof} DOF")
    E = energies(vehicle(size), symbolic=True)
    captured: list = []
    build = poly.build

    def spy(terms: dict, params: list, cache: Any = None) -> Any:
        captured.append((dict(terms), params))
        return build(terms, params, cache)

    poly.build = spy
    try:
        derive(E.T, E.Pi, E.R, E.q, E.qdot, h=E.h, hdot=E.hdot,
                          massless=E.massless or None)
    finally:
        poly.build = build
    groups: dict = {}
    for terms, params in captured:
        k = sum(1 for n in terms.values() if n != 0)
        label = str(k) if k <= 2 else "3-8" if k <= 8 else "9+"
        groups.setdefault(label, []).append((terms, params))
    table = Table(f"The builders alone, per matrix entry ({size.n_dof} DOF, cache cleared)",
                  ["terms in the entry", "entries", "private", "public", "public / private"])
    saved = list(poly._SHORTCUT)
    try:
        for label in sorted(groups, key=lambda g: int(g.split("-")[0].rstrip("+"))):
            items = groups[label]
            samples: dict = {"private": [], "public": []}
            for _ in range(rounds):
                for mode in samples:
                    poly._SHORTCUT[:] = [mode == "private"]
                    _clear()
                    cache = poly.BuildCache()
                    t0 = time.perf_counter()
                    for terms, params in items:
                        build(terms, params, cache)
                    samples[mode].append((time.perf_counter() - t0) / len(items))
            a, b = (statistics.median(samples[m]) for m in ("private", "public"))
            table.rows.append([label, len(items), fmt_time(a), fmt_time(b), fmt_ratio(b / a)])
            sec.data.setdefault("entries", []).append(
                {"terms": label, "entries": len(items), "private_s": a, "public_s": b})
    finally:
        poly._SHORTCUT[:] = saved
    return table


def _numeric(sec: Section, sizes: tuple, rounds: int, say: Callable) -> Table:
    from lagrange import NUMERIC, derive
    from ridecomfort.derive.energy import derive_system, energies
    from ridecomfort.derive.parameters import parameters
    from ridecomfort.examples import load_example

    table = Table("The numeric path against the sympy path with float coefficients",
                  ["vehicle", "DOF", "sympy path (derive_system)", "lagrange.derive on sympy",
                   "numeric: write", "numeric: derive", "numeric total", "speed-up",
                   "vehicles/s (1 core)"])
    cases = [("truck example", load_example("truck-8-wheel"))]
    cases += [(f"benchmark {s.label}", vehicle(s)) for s in sizes]
    for label, v in cases:
        n = len(v.dof)
        say(f"engine: numeric path, {label} ({n} DOF)")
        P = parameters(v)
        E = energies(v)
        q, qd, h, hd = _vars(NUMERIC, v)
        jets = write(NUMERIC, v, P, q, qd, h, hd)

        times = side_by_side({
            "sympy path": lambda v=v: derive_system(v),
            "sympy engine": lambda E=E: derive(E.T, E.Pi, E.R, E.q, E.qdot, h=E.h, hdot=E.hdot,
                          massless=E.massless or None),
            "write": lambda v=v, P=P, q=q, qd=qd, h=h, hd=hd: write(NUMERIC, v, P, q, qd, h, hd),
            "derive": lambda jets=jets, q=q, qd=qd, h=h, hd=hd: derive(*jets, q, qd, h=h,
                                                                       hdot=hd),
            "total": lambda v=v, P=P: numeric_eom(v, P),
        }, rounds=rounds)
        ref = derive_system(v)
        got = numeric_eom(v, P)
        sec.checks[f"{label}: numeric == sympy path"] = _close(got, ref)
        total = times["total"][0]
        table.rows.append([label, n, fmt_time(times["sympy path"][0]),
                           fmt_time(times["sympy engine"][0]), fmt_time(times["write"][0]),
                           fmt_time(times["derive"][0]), fmt_time(total),
                           fmt_ratio(times["sympy path"][0] / total), f"{1 / total:.0f}"])
        sec.data.setdefault("numeric", []).append(
            {"vehicle": label, "n_dof": n, **{k: t[0] for k, t in times.items()}})
        if label == "truck example":
            sec.targets.append(Target("truck energies derived, numeric", "well under 1 ms "
                                      "(aim 0.3 ms for the engine)", fmt_time(total),
                                      total < 1e-3, "writing the energies included"))
    table.notes.append("numeric total = write (the energies with lagrange.NUMERIC, variables "
                       "made) + derive (to float ndarrays); vehicles/s on one core from the "
                       "total; sympy path = ridecomfort.derive.energy.derive_system(vehicle), "
                       "floats, what the numeric cross-check uses today.")
    return table


def _exact(sec: Section, sizes: tuple, rounds: int, say: Callable) -> Table:
    import sympy

    from lagrange import derive, linearize
    from ridecomfort.derive.parameters import parameters

    table = Table("Exact kinematics (sin/cos of roll and pitch in every deflection): "
                  "linearize", ["DOF", "symbolic linearize (exact)",
                                "symbolic derive (small angle)", "numeric linearize (exact)",
                                "numeric derive (small angle)"])
    for size in sizes:
        say(f"engine: exact kinematics at {size.n_dof} DOF")
        v = vehicle(size)
        Ps, Pn = parameters(v, symbolic=True), parameters(v)
        exact, (q, qd, h, hd) = symbolic_energies(v, Ps, exact=True)
        small, _ = symbolic_energies(v, Ps)
        times = side_by_side({      # symbolic: one call per round, cache cleared before it
            "sym lin": lambda exact=exact, q=q, qd=qd, h=h, hd=hd: linearize(
                *exact, q, qd, h=h, hdot=hd),
            "sym derive": lambda small=small, q=q, qd=qd, h=h, hd=hd: derive(
                *small, q, qd, h=h, hdot=hd),
        }, rounds=rounds, setup=_clear)
        times.update(side_by_side({     # numeric: calls looped per round
            "num lin": lambda v=v, Pn=Pn: numeric_eom(v, Pn, exact=True, linear=True),
            "num derive": lambda v=v, Pn=Pn: numeric_eom(v, Pn),
        }, rounds=rounds))
        a = linearize(*exact, q, qd, h=h, hdot=hd)
        b = derive(*small, q, qd, h=h, hdot=hd)
        keys = ("M", "B", "C", "Kh", "Bh", "F")
        sec.checks[f"{size.n_dof} DOF: symbolic linearize(exact) == derive(small angle)"] = all(
            x == y or sympy.expand(x - y) == 0
            for k in keys for x, y in zip(getattr(a, k), getattr(b, k), strict=True))
        na = numeric_eom(v, Pn, exact=True, linear=True)
        nb = numeric_eom(v, Pn)
        sec.checks[f"{size.n_dof} DOF: numeric linearize(exact) == derive(small angle)"] = \
            _close(na, nb, keys)
        table.rows.append([size.n_dof, fmt_time(times["sym lin"][0]),
                           fmt_time(times["sym derive"][0]), fmt_time(times["num lin"][0]),
                           fmt_time(times["num derive"][0])])
        sec.data.setdefault("exact", []).append(
            {"n_dof": size.n_dof, **{k: t[0] for k, t in times.items()}})
        worst = times["sym lin"][0]
        sec.targets.append(Target(f"linearize {size.n_dof} DOF, exact kinematics",
                                  "well under 1 s", fmt_time(worst), worst < 0.5))
    table.notes.append("symbolic: every parameter a symbol, sympy cache cleared before each "
                       "run; numeric: writing the energies included.")
    return table


def _condensed(sec: Section, sizes: tuple, rounds: int, say: Callable) -> Table:
    """The reduced model with explicit massless wheel nodes, condensed by the engine."""
    import numpy as np

    from lagrange import NUMERIC, SYMBOLIC, derive
    from ridecomfort import Vehicle
    from ridecomfort.derive.energy import derive_system
    from ridecomfort.derive.parameters import parameters

    from .vehicles import vehicle_dict

    table = Table("The reduced model by condensation (a massless node per wheel) against the "
                  "reduced model of eq. (1)", ["DOF kept", "massless nodes",
                                               "symbolic derive(massless=)",
                                               "numeric write + derive(massless=)"])
    for size in sizes:
        v = vehicle(size)
        say(f"engine: condensation at {size.n_dof} DOF")
        d = vehicle_dict(size)
        d["unsprung"] = False
        for a in d["axle"]:
            del a["unsprung_mass"], a["tire_damping"]
        reduced = derive_system(Vehicle.from_dict(d))   # c_Sigma of eq. (1) written in
        nodes = [i for i, name in enumerate(v.dof) if name.startswith("w")]

        def run(ns: Any, P: Any, v: Any = v, nodes: list = nodes) -> Any:
            q, qd, h, hd = _vars(ns, v)
            E = write(ns, v, P, q, qd, h, hd, massless_wheels=True)
            return derive(*E, q, qd, h=h, hdot=hd, massless=[q[i] for i in nodes])

        Ps, Pn = parameters(v, symbolic=True), parameters(v)
        times = side_by_side({"symbolic": lambda Ps=Ps: run(SYMBOLIC, Ps)}, rounds=rounds,
                             setup=_clear)
        times.update(side_by_side({"numeric": lambda Pn=Pn: run(NUMERIC, Pn)}, rounds=rounds))
        num, sym = run(NUMERIC, Pn), run(SYMBOLIC, Ps)
        at = {k: float(x) for k, x in Ps.values.items()}
        sym_at = {k: np.array(getattr(sym, k).xreplace(at).tolist(), float).reshape(
            getattr(sym, k).shape) for k in ("M", "B", "C", "Kh", "Bh")}
        sec.checks[f"{size.n_dof} DOF: condensed == eq. (1) reduced model (numeric)"] = \
            _close(num, reduced)
        sec.checks[f"{size.n_dof} DOF: condensed == eq. (1) reduced model (symbolic)"] = all(
            np.allclose(sym_at[k], getattr(reduced, k), rtol=1e-12,
                        atol=1e-12 * np.abs(getattr(reduced, k)).max(initial=1.0))
            for k in sym_at)
        table.rows.append([num.n_dof, len(nodes), fmt_time(times["symbolic"][0]),
                           fmt_time(times["numeric"][0])])
        sec.data.setdefault("condensed", []).append(
            {"n_dof": num.n_dof, "nodes": len(nodes), **{k: t[0] for k, t in times.items()}})
    table.notes.append("the wheels of the vehicle written as nodes without mass: spring c "
                       "body-node, tire cg node-road, damper k body-road; eliminated by "
                       "lagrange.derive(..., massless=); compared entry by entry with "
                       "ridecomfort's reduced model (c_Sigma of eq. (1)). Symbolic: sympy "
                       "cache cleared before each run.")
    return table


def run(*, quick: bool = False, progress: Callable | None = None) -> Section:
    """Measure (`quick`: two sizes, three rounds)."""
    say = progress or (lambda msg: None)
    sec = Section(NAME, TITLE)
    rounds = 3 if quick else 7
    sizes = QUICK_SIZES if quick else SIZES
    sec.tables.append(_builders(sec, sizes, rounds, say))
    sec.tables.append(_entries(sec, sizes[-1] if quick else Size(4, 12), rounds, say))
    sec.tables.append(_numeric(sec, sizes[-2:] if quick else sizes[2:], rounds, say))
    sec.tables.append(_exact(sec, EXACT_SIZES[:1] if quick else EXACT_SIZES, rounds, say))
    sec.tables.append(_condensed(sec, EXACT_SIZES[:1] if quick else EXACT_SIZES, rounds, say))
    return sec


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(prog="python -m benchmarks.engine", description=TITLE)
    p.add_argument("--quick", action="store_true", help="two sizes, three rounds")
    args = p.parse_args(argv)

    def progress(msg: str) -> None:
        print(f"[{time.strftime('%H:%M:%S')}] {msg}", file=sys.stderr, flush=True)

    t0 = time.perf_counter()
    sec = run(quick=args.quick, progress=progress)
    print(f"## {sec.title} ({time.perf_counter() - t0:.0f} s)\n")
    for table in sec.tables:
        print(format_table(table))
    for t in sec.targets:
        print(f"target {t.name}: {t.target}, measured {t.measured}: "
              f"{'met' if t.met else 'NOT MET'}")
    bad = [k for k, ok in sec.checks.items() if not ok]
    print(f"checks: {len(sec.checks)}, failed: {', '.join(bad) if bad else 'none'}")
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
