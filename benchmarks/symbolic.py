"""Measurement 1: the symbolic derivation against sympy.physics.mechanics.

On the same vehicles (5 to 35 DOF, every parameter a symbol of CONTRACT.md
section 6) and, for the engine, on the same energies T, Pi, R, with sympy's
cache cleared before every run:

- our energy engine, :func:`lagrange.derive` (the energies written
  beforehand, as for the references), and
  :func:`ridecomfort.derive.energy.derive_system` (writing the energies included);
- our symbolic formal block assembly, :func:`ridecomfort.derive.assembly.assemble`;
- the whole symbolic cross-check, :func:`ridecomfort.derive.crosscheck.crosscheck`;
- ``LagrangesMethod`` on ``L = T - Pi`` with the coordinates and road heights
  as dynamicsymbols; the dampers enter as ``dR/dq'``;
- ``KanesMethod`` on the same physics written as bodies, particles and point
  forces (CONTRACT.md section 5), rotations of the small-motion model as angular
  velocities ``roll' N.x + pitch' N.y``.

Each reference is timed at two points of one run: "form" (the equations
formed: ``form_lagranges_equations()`` / ``kanes_equations()``, which is
less than our engine delivers) and "matrices" (M, B, C, Kh, Bh read off,
expanded: plain symbols put in for the dynamicsymbols, then Jacobians, the
fastest route found).  Speed-ups are claimed against "form", the lower
bound.  Every result is checked entry by entry against the formal assembly.
"""

from __future__ import annotations

import math
import time
from typing import Any

from .common import (
    Section,
    Table,
    Target,
    fmt_ratio,
    fmt_time,
    interleaved,
    loglog_slope,
)
from .vehicles import SYMBOLIC_SIZES, Size, vehicle

NAME = "symbolic"
TITLE = "Symbolic derivation: energy engine, formal assembly, cross-check vs sympy mechanics"

#: A reference is skipped at a size where one run is predicted to take longer (s).
REFERENCE_LIMIT = 60.0


def _clear() -> None:
    from sympy.core.cache import clear_cache

    clear_cache()


# -- the references -----------------------------------------------------------------

class _Plain:
    """dynamicsymbols q(t), q', q'', h, h' and plain symbols standing for them."""

    def __init__(self, n: int, k: int):
        import sympy
        from sympy.physics.mechanics import dynamicsymbols

        t = dynamicsymbols._t
        self.q = [dynamicsymbols(f"q{i}") for i in range(n)]
        self.h = [dynamicsymbols(f"r{i}") for i in range(k)]
        self.qd = [x.diff(t) for x in self.q]
        self.qdd = [x.diff(t, 2) for x in self.q]
        self.hd = [x.diff(t) for x in self.h]
        self.Q = sympy.symbols(f"Q0:{n}")
        self.QD = sympy.symbols(f"QD0:{n}")
        self.QDD = sympy.symbols(f"QDD0:{n}")
        self.H = sympy.symbols(f"H0:{k}") if k else ()
        self.HD = sympy.symbols(f"HD0:{k}") if k else ()
        pairs = (list(zip(self.qdd, self.QDD, strict=True))
                 + list(zip(self.qd, self.QD, strict=True))
                 + list(zip(self.hd, self.HD, strict=True))
                 + list(zip(self.q, self.Q, strict=True))
                 + list(zip(self.h, self.H, strict=True)))
        self.plain = dict(pairs)


def _lagranges_prepare(v) -> dict:
    """L = T - Pi and R of our energies, in dynamicsymbols (untimed: writing the energies)."""
    from ridecomfort.derive.energy import energies

    E = energies(v, symbolic=True)
    d = _Plain(len(E.q), len(E.h))
    sub = {**dict(zip(E.q, d.q, strict=True)), **dict(zip(E.qdot, d.qd, strict=True)),
           **dict(zip(E.h, d.h, strict=True)), **dict(zip(E.hdot, d.hd, strict=True))}
    return {"L": (E.T - E.Pi).xreplace(sub), "R": E.R.xreplace(sub), "d": d}


def _lagranges_run(prep: dict) -> tuple[float, float, list]:
    """(time to form, time to matrices, [M, B, C, Kh, Bh]) with LagrangesMethod."""
    from sympy import ImmutableMatrix, Matrix
    from sympy.physics.mechanics import LagrangesMethod

    d = prep["d"]
    t0 = time.perf_counter()
    lm = LagrangesMethod(prep["L"], d.q)
    lm.form_lagranges_equations()
    t1 = time.perf_counter()
    R = prep["R"].xreplace(d.plain)
    eom = lm.eom.xreplace(d.plain) + Matrix([R.diff(x) for x in d.QD])
    mats = [eom.jacobian(d.QDD), eom.jacobian(d.QD), eom.jacobian(d.Q),
            -eom.jacobian(d.H), -eom.jacobian(d.HD)]
    mats = [ImmutableMatrix(m.expand()) for m in mats]
    t2 = time.perf_counter()
    return t1 - t0, t2 - t0, mats


def _kane_prepare(v) -> dict:
    """Bodies, particles and point forces of CONTRACT.md section 5 (untimed: the model)."""
    from sympy.physics.mechanics import (
        Particle,
        Point,
        ReferenceFrame,
        RigidBody,
        dynamicsymbols,
        inertia,
    )

    from ridecomfort.derive.parameters import parameters

    par = parameters(v, symbolic=True)
    d = _Plain(len(v.dof), len(v.inputs))
    u = [dynamicsymbols(f"u{i}") for i in range(len(v.dof))]   # generalized speeds u = q'
    N = ReferenceFrame("N")
    ix = {name: k for k, name in enumerate(v.dof)}
    q = d.q
    bodies: list = []
    loads: list = []

    def motion(prefix: str, x: Any, y: Any) -> tuple[Any, Any]:
        zq = q[ix[f"{prefix}.z"]] + x * q[ix[f"{prefix}.pitch"]]
        zu = u[ix[f"{prefix}.z"]] + x * u[ix[f"{prefix}.pitch"]]
        if par.spatial:
            zq -= y * q[ix[f"{prefix}.roll"]]
            zu -= y * u[ix[f"{prefix}.roll"]]
        return zq, zu

    def point(name: str, zq: Any, zu: Any) -> tuple:
        P = Point(name)
        P.set_vel(N, zu * N.z)
        return P, zq, zu

    def rigid(prefix: str, mass: Any, Ix: Any, Iy: Any) -> None:
        F = ReferenceFrame(f"F_{prefix}")
        w = u[ix[f"{prefix}.pitch"]] * N.y
        if par.spatial:
            w += u[ix[f"{prefix}.roll"]] * N.x
        F.set_ang_vel(N, w)
        G = point(f"G_{prefix}", q[ix[f"{prefix}.z"]], u[ix[f"{prefix}.z"]])[0]
        dyadic = inertia(N, Ix if par.spatial else 0, Iy, 0)
        bodies.append(RigidBody(prefix, G, F, mass, (dyadic, G)))

    def particle(name: str, mass: Any) -> tuple:
        k = ix[f"{name}.z"]
        P = point(f"P_{name}", q[k], u[k])
        bodies.append(Particle(name, P[0], mass))
        return P

    def spring(a: tuple, b: tuple, c: Any, k: Any) -> None:
        force = -(c * (a[1] - b[1]) + k * (a[2] - b[2]))
        loads.append((a[0], force * N.z))
        loads.append((b[0], -force * N.z))

    rigid("body", par.M, par.Ix, par.Iy)
    for i, a in enumerate(par.added, start=1):
        name = f"a{i}"
        if a.kind == "one_point":
            spring(particle(name, a.m), point(f"B_{name}", *motion("body", a.eX, a.eY)),
                   a.cc, a.bc)
            continue
        rigid(name, a.m, a.Ixa, a.Iya)
        for k, mt in enumerate(a.mounts, start=1):
            by = a.eY + mt.dy if par.spatial else None
            spring(point(f"M_{name}_{k}", *motion(name, mt.dx, mt.dy)),
                   point(f"B_{name}_{k}", *motion("body", a.eX + mt.dx, by)), mt.cc, mt.bc)
    w = 0
    for j, ax in enumerate(par.axles, start=1):
        for side, y in (("L", ax.b), ("R", -ax.b)) if par.spatial else (("", None),):
            body_pt = point(f"W_{j}{side}", *motion("body", ax.x, y))
            h, hd = d.h[w], d.hd[w]
            if par.unsprung:
                wheel = particle(f"w{j}{side}", ax.mu)
                spring(wheel, body_pt, ax.c, ax.k)
                tire = -(ax.cg * (wheel[1] - h) + ax.kg * (wheel[2] - hd))
                loads.append((wheel[0], tire * N.z))
            else:
                force = -(ax.c * (body_pt[1] - h) + ax.k * (body_pt[2] - hd))
                loads.append((body_pt[0], force * N.z))
            w += 1
    return {"N": N, "q": q, "u": u, "bodies": bodies, "loads": loads, "d": d}


def _kane_run(prep: dict) -> tuple[float, float, list]:
    """(time to form, time to matrices, [M, B, C, Kh, Bh]) with KanesMethod."""
    from sympy import ImmutableMatrix
    from sympy.physics.mechanics import KanesMethod

    q, u, d = prep["q"], prep["u"], prep["d"]
    t0 = time.perf_counter()
    km = KanesMethod(prep["N"], q_ind=q, u_ind=u,
                     kd_eqs=[qi.diff() - ui for qi, ui in zip(q, u, strict=True)])
    km.kanes_equations(prep["bodies"], prep["loads"])
    M, F = km.mass_matrix, km.forcing
    t1 = time.perf_counter()
    plain = {**d.plain, **dict(zip(u, d.QD, strict=True))}
    F = F.xreplace(plain)
    mats = [M.xreplace(plain), -F.jacobian(d.QD), -F.jacobian(d.Q), F.jacobian(d.H),
            F.jacobian(d.HD)]
    mats = [ImmutableMatrix(m.expand()) for m in mats]
    t2 = time.perf_counter()
    return t1 - t0, t2 - t0, mats


# -- checks ------------------------------------------------------------------------

def _same(ours, theirs) -> bool:
    """Every entry equal: structurally, else the difference expands to 0."""
    import sympy

    if tuple(ours.shape) != tuple(theirs.shape):
        return False
    return all(a == b or sympy.expand(a - b) == 0 or sympy.cancel(sympy.expand(a - b)) == 0
               for a, b in zip(ours, theirs, strict=True))


def _system_mats(s) -> list:
    return [s.M, s.B, s.C, s.Kh, s.Bh]


# -- the benchmark ----------------------------------------------------------------------

def _predict(history: list[tuple[int, float]], n: int) -> float:
    """Time at size n extrapolated log-log from the last two sizes measured."""
    if len(history) < 2:
        return 0.0
    (n1, t1), (n2, t2) = history[-2], history[-1]
    k = math.log(t2 / t1) / math.log(n2 / n1) if t1 > 0 and t2 > 0 and n2 > n1 else 3.0
    return t2 * (n / n2) ** max(k, 1.0)


def _fresh_process_crosscheck(size: Size) -> float | None:
    """The cross-check as the first call in a new interpreter (imports not counted), s."""
    import os
    import subprocess
    import sys
    from pathlib import Path

    root = Path(__file__).resolve().parent.parent
    code = ("import time\n"
            "import sympy\n"
            "import lagrange, ridecomfort.derive.assembly, ridecomfort.derive.energy\n"
            "import ridecomfort.derive.parameters\n"
            "from benchmarks.vehicles import Size, vehicle\n"
            "from ridecomfort.derive.crosscheck import crosscheck\n"
            f"v = vehicle(Size({size.axles}, {size.added_dof}, unsprung={size.unsprung}))\n"
            "t0 = time.perf_counter()\n"
            "r = crosscheck(v, symbolic=True)\n"
            "print(time.perf_counter() - t0, r.agree)\n")
    env = dict(os.environ)
    env["PYTHONPATH"] = os.pathsep.join([str(root), env.get("PYTHONPATH", "")]).rstrip(os.pathsep)
    try:
        out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                             timeout=120, cwd=root, env=env, check=True).stdout.split()
    except (subprocess.SubprocessError, OSError):
        return None
    return float(out[0]) if out and out[1] == "True" else None


def run(*, quick: bool = False, progress=None) -> Section:
    """Measure; `quick` uses three small sizes, fewer repeats and no Kane/Lagrange past 11 DOF."""
    from lagrange import derive
    from ridecomfort.derive.assembly import assemble
    from ridecomfort.derive.crosscheck import crosscheck, substitute_definitions
    from ridecomfort.derive.energy import derive_system, energies

    say = progress or (lambda msg: None)
    sizes = [SYMBOLIC_SIZES[0], SYMBOLIC_SIZES[2], SYMBOLIC_SIZES[4]] if quick \
        else list(SYMBOLIC_SIZES)
    ref_max_dof = 11 if quick else 10**9
    repeats = 3 if quick else 5
    ref_repeats = 3
    sec = Section(NAME, TITLE)
    results: list[dict[str, Any]] = []
    history: dict[str, list[tuple[int, float]]] = {"lagrange": [], "kane": []}
    skipped: list[str] = []

    for size in sizes:
        v = vehicle(size)
        n = size.n_dof
        say(f"symbolic: {n} DOF ({size.label})")
        E = energies(v, symbolic=True)

        def engine(E=E):
            return derive(E.T, E.Pi, E.R, E.q, E.qdot, h=E.h, hdot=E.hdot,
                          massless=E.massless or None)

        cands = {
            "engine": engine,
            "derive_system": lambda v=v: derive_system(v, symbolic=True),
            "formal": lambda v=v: assemble(v, symbolic=True),
            "crosscheck": lambda v=v: crosscheck(v, symbolic=True),
        }
        times = interleaved(cands, repeats=repeats, setup=_clear)
        row: dict[str, Any] = {"n_dof": n, "label": size.label,
                               **{k: t.median for k, t in times.items()}}

        # identical matrices: engine, formal, cross-check verdict
        _clear()
        # the energies (engine, LagrangesMethod) are in the description's symbols: the
        # formal side's definitions substituted; the Kane model is in the paper's own
        paper = assemble(v, symbolic=True)
        formal = _system_mats(substitute_definitions(paper))
        in_paper = {"lagrange": formal, "kane": _system_mats(paper)}
        eom = engine()
        sec.checks[f"{n} DOF: engine == formal"] = all(
            _same(a, b) for a, b in zip(formal, [eom.M, eom.B, eom.C, eom.Kh, eom.Bh],
                                        strict=True))
        sec.checks[f"{n} DOF: crosscheck agrees"] = crosscheck(v, symbolic=True).agree

        # the references, interleaved with nothing (they dominate), cold cache each run
        for ref, prepare, runner in (("lagrange", _lagranges_prepare, _lagranges_run),
                                     ("kane", _kane_prepare, _kane_run)):
            predicted = _predict(history[ref], n)
            if n > ref_max_dof or predicted > REFERENCE_LIMIT:
                why = "quick mode" if n > ref_max_dof else \
                    f"predicted {predicted:.0f} s per run > {REFERENCE_LIMIT:.0f} s"
                skipped.append(f"{ref} at {n} DOF ({why})")
                continue
            prep = prepare(v)
            forms, totals, mats = [], [], None
            for _ in range(ref_repeats):
                _clear()
                t_form, t_total, mats = runner(prep)
                forms.append(t_form)
                totals.append(t_total)
                if t_total > REFERENCE_LIMIT:
                    break
            forms.sort()
            totals.sort()
            row[f"{ref}_form"] = forms[len(forms) // 2]
            row[f"{ref}_total"] = totals[len(totals) // 2]
            row[f"{ref}_runs"] = len(forms)
            history[ref].append((n, row[f"{ref}_total"]))
            sec.checks[f"{n} DOF: {ref} == formal"] = all(
                _same(a, b) for a, b in zip(in_paper[ref], mats, strict=True))
        results.append(row)

    # -- tables ---------------------------------------------------------------------
    cols = ["DOF", "engine", "derive_system", "formal (symbolic)", "crosscheck",
            "Lagrange form", "Lagrange matrices", "Kane form", "Kane matrices"]
    keys = ["engine", "derive_system", "formal", "crosscheck",
            "lagrange_form", "lagrange_total", "kane_form", "kane_total"]
    t1 = Table("Symbolic derivation: median wall time per vehicle (cold sympy cache)", cols)
    for r in results:
        t1.rows.append([r["n_dof"]] + [fmt_time(r.get(k)) for k in keys])
    t1.notes.append("engine = lagrange.derive on prepared energies; derive_system includes "
                    "writing the energies; crosscheck = formal + derive_system + entrywise "
                    "comparison.")
    if skipped:
        t1.notes.append("skipped: " + "; ".join(skipped))
    t2 = Table("Symbolic derivation: speed-up of the energy engine (ratios of medians)",
               ["DOF", "Lagrange form / engine", "Lagrange matrices / engine",
                "Kane form / engine", "Kane matrices / engine", "formal / engine"])

    def ratio(r, a, b):
        return r[a] / r[b] if r.get(a) and r.get(b) else None

    for r in results:
        t2.rows.append([r["n_dof"]] + [fmt_ratio(ratio(r, a, b)) for a, b in (
            ("lagrange_form", "engine"), ("lagrange_total", "engine"),
            ("kane_form", "engine"), ("kane_total", "engine"), ("formal", "engine"))])
    t3 = Table("Symbolic derivation: growth exponent (log-log slope of time against DOF)",
               ["candidate", "exponent", "sizes"])
    for k, label in zip(keys, cols[1:], strict=True):
        pts = [(r["n_dof"], r[k]) for r in results if r.get(k)]
        if len(pts) >= 2:
            t3.rows.append([label, f"{loglog_slope(*zip(*pts, strict=True)):.2f}",
                            f"{pts[0][0]}-{pts[-1][0]}"])
    sec.tables += [t1, t2, t3]

    # -- targets ---------------------------------------------------------------------
    with_ref = [r for r in results if r.get("lagrange_form")]
    if with_ref:
        worst = min(with_ref, key=lambda r: r["lagrange_form"] / r["engine"])
        at23 = next((r for r in with_ref if r["n_dof"] == 23), None)
        k = worst["lagrange_form"] / worst["engine"]
        txt = f"min {fmt_ratio(k)} (at {worst['n_dof']} DOF)"
        if at23:
            txt += f"; {fmt_ratio(at23['lagrange_form'] / at23['engine'])} at 23 DOF"
        sec.targets.append(Target("engine vs LagrangesMethod", ">= 20x", txt, k >= 20))
        # the issue sets its reference point at 23 DOF; without that size (--quick), the min
        k100 = at23["lagrange_form"] / at23["engine"] if at23 else k
        note = ("the issue's target for an optional faster backend, judged at its reference "
                "point (23 DOF)" if at23 else "the issue's target for an optional faster "
                "backend; no 23-DOF run, judged on the min")
        sec.targets.append(Target("engine vs LagrangesMethod", ">= 100x", txt, k100 >= 100,
                                  note + (", met without one" if k100 >= 100 else "")))
    at23 = next((r for r in results if r["n_dof"] == 23), None)
    if at23:
        cc = at23["crosscheck"]
        fresh = None if quick else _fresh_process_crosscheck(SYMBOLIC_SIZES[4])
        note = f"first call in a fresh process: {fmt_time(fresh)}" if fresh else ""
        sec.targets.append(Target("symbolic cross-check, 23 DOF", "<= 0.5 s", fmt_time(cc),
                                  cc <= 0.5, note))
        sec.data["crosscheck_23_fresh_process_s"] = fresh
    sec.data["results"] = results
    sec.data["skipped"] = skipped
    return sec
