"""The paper's structural claims about M, B, C, checked at one step of the induction.

:data:`CLAIMS` lists what the paper says of its matrices (section 2: the
sizes of the submatrices, which ones are transposes, zero, diagonal, which
ones keep their members as the vehicle grows, B in the manner of C) with
where it says it.  Each is checked on the matrices derived from the energies
(:mod:`ridecomfort.derive.energy`, in the paper's symbols), and two of them
compare the two derivations: ``formal_derived`` (the block pattern fills the
matrices as Lagrange's equation gives them) and ``increment`` (the induction
step: :mod:`ridecomfort.teaching.increment`).  A claim is PASS or FAIL with
its evidence; one that holds only under a condition (a one-point mass, the
spatial model) is COND with a counter-example where the condition is not
met, and N/A where there is nothing to check.
"""

from __future__ import annotations

from dataclasses import dataclass

from ..exceptions import InputError
from ..model.system import MATRIX_NAMES, LinearSystem
from ..model.vehicle import Vehicle
from .elements import damper_for_spring, owner_label, symbol_table
from .increment import closed_form_increment, element_symbols
from .sequence import SQUARE, Addition, coordinate_keys, embed

__all__ = ["CLAIMS", "STATUSES", "STATUS_LEGEND", "ClaimResult", "check_step"]

#: The verdicts of a claim, in the order counts are given.
STATUSES = ("PASS", "FAIL", "COND", "N/A")

#: The claims checked at every step: id -> (statement, where the paper makes it).
CLAIMS = {
    "sizes": ("[c11] = [n, n], [c12] = [n, p], [c21] = [p, n], [c22] = [p, p], [c13] = [n, m], "
              "[c23] = [p, m], [c31] = [m, n], [c32] = [m, p], [c33] = [m, m]; "
              "C [n+p+m, n+p+m]", "size table after eq. (9)"),
    "c22_3x3": ("[c22] has dimension 3 x 3 (3 DOF of the main body)", "text after eq. (9)"),
    "c21_c12T": ("[c21] = [c12]^T", "eq. (6)"),
    "c32_c23T": ("[c32] = [c23]^T", "eq. (9)"),
    "c13_c31_zero": ("[c31] and [c13] have only zero members", "text after eq. (7)"),
    "c33_diagonal": ("[c33] is square with members only on the main diagonal", "eq. (8)"),
    "c11_diagonal": ("[c11], like [c33], has members only on the main diagonal",
                     "eq. (6), text before eq. (8)"),
    "unchanged": ("[c11], [c12], [c21] retain their members when axles and unsprung masses "
                  "are added", "text before eq. (7)"),
    "absent_n0": ("[c11], [c12], [c21], [c31], [c13] are absent without added masses",
                  "text after eq. (9)"),
    "absent_m0": ("[c13], [c31], [c32], [c33] receive no members without unsprung masses",
                  "text after eq. (6)"),
    "m_block_diagonal": ("M is block-diagonal: [m11], [m22], [m33]; the other inertial "
                         "submatrices have only zero members", "text after eq. (10)"),
    "m_diagonal": ("M is diagonal (each coordinate at its body's centre of gravity)",
                   "not printed; CONTRACT.md section 5"),
    "m_like_c": ("M [n+p+m, n+p+m], formed in the manner of C: the same submatrix sizes",
                 "text after eq. (10)"),
    "b_like_c": ("B develops in the manner of C: B = C with dampers in place of springs "
                 "(c -> k, cg -> kg, cc -> bc); Bh = Kh likewise", "end of section 2"),
    "formal_derived": ("the block pattern fills M, B, C, Kh, Bh as Lagrange's equation "
                       "gives them", "aim of the paper, section 2"),
    "increment": ("the step adds a closed-form increment in the new element's symbols alone; "
                  "assembled and derived increments both equal it", "the induction step"),
}

STATUS_LEGEND = ("PASS holds; FAIL does not hold where it should (exit status 1); COND holds "
                  "only under a condition that is not met here (counter-example shown); N/A "
                  "nothing to check at this step")



@dataclass(frozen=True)
class ClaimResult:
    """One claim at one step.

    Attributes
    ----------
    id : str
        A key of :data:`CLAIMS`.
    status : {"PASS", "FAIL", "COND", "N/A"}
    evidence : str
        What was compared and found; for FAIL and COND the counter-example.
    condition : str
        For a conditional claim, when it holds ("" otherwise).
    """

    id: str
    status: str
    evidence: str
    condition: str = ""

    def __post_init__(self) -> None:
        if self.id not in CLAIMS:
            raise InputError(f"id: expected one of {', '.join(CLAIMS)}, got {self.id!r}")
        if self.status not in STATUSES:
            raise InputError(f"status: expected one of {', '.join(STATUSES)}, got "
                             f"{self.status!r}")

    @property
    def statement(self) -> str:
        return CLAIMS[self.id][0]

    @property
    def source(self) -> str:
        return CLAIMS[self.id][1]

    def to_dict(self) -> dict[str, str]:
        return {"id": self.id, "status": self.status, "statement": self.statement,
                "paper": self.source, "evidence": self.evidence, "condition": self.condition}


# -- the checks ----------------------------------------------------------------------------


def _first_nonzero(mat, rows, cols, *, skip_diagonal: bool = False) -> str | None:
    import sympy

    for i in range(mat.shape[0]):
        for j in range(mat.shape[1]):
            if skip_diagonal and i == j:
                continue
            v = sympy.expand(mat[i, j])
            if v != 0:
                return f"[{rows[i]}, {cols[j]}] = {v}"
    return None


def _block(system: LinearSystem, name: str):
    import sympy

    return sympy.Matrix(system.block(name))


def _names(system: LinearSystem, k: int) -> tuple[str, ...]:
    return system.dof[system.block_slice(k)]


class _Checker:
    """The claims for one step."""

    def __init__(self, step_vehicle: Vehicle, derived: LinearSystem, formal: LinearSystem,
                 recipe: dict, previous: tuple | None, element: Addition | None):
        self.v = step_vehicle
        self.d = derived
        self.f = formal
        self.recipe = recipe
        self.prev = previous  # (vehicle, derived, formal) of the previous step
        self.element = element

    def all(self) -> tuple[ClaimResult, ...]:
        return tuple(getattr(self, f"claim_{cid}")() for cid in CLAIMS)

    # each returns a ClaimResult -------------------------------------------------
    def claim_sizes(self) -> ClaimResult:
        r = self.recipe
        p = 3 if r["model"] == "spatial" else 2
        n = r["added"] * (1 if r["kind"] == "one_point" else p)
        m = (2 if r["model"] == "spatial" else 1) * r["axles"] if r["unsprung"] else 0
        sizes = {1: n, 2: p, 3: m}
        bad = []
        for i in (1, 2, 3):
            for j in (1, 2, 3):
                shape = self.d.block(f"c{i}{j}").shape
                if shape != (sizes[i], sizes[j]):
                    bad.append(f"[c{i}{j}] is {shape[0]} x {shape[1]}, expected "
                               f"{sizes[i]} x {sizes[j]}")
        total = n + p + m
        if self.d.C.shape != (total, total):
            bad.append(f"C is {self.d.C.shape[0]} x {self.d.C.shape[1]}, expected {total} x "
                       f"{total}")
        what = f"{r['added']} {r['kind'].replace('_', '-')} mass" + \
            ("es" if r["added"] > 1 else "") if r["added"] else "no added masses"
        m_from = f"{r['axles']} axles x {2 if p == 3 else 1} wheels" if r["unsprung"] else \
            "reduced"
        ev = f"C is {total} x {total}: n = {n} ({what}), p = {p} ({r['model']}), m = {m} ({m_from})"
        return ClaimResult("sizes", "FAIL" if bad else "PASS", "; ".join(bad) or ev)

    def claim_c22_3x3(self) -> ClaimResult:
        shape = self.d.block("c22").shape
        cond = "in the spatial model (body bounce, roll, pitch)"
        if shape == (3, 3):
            return ClaimResult("c22_3x3", "PASS", "[c22] is 3 x 3", cond)
        if self.v.spatial:
            return ClaimResult("c22_3x3", "FAIL", f"[c22] is {shape[0]} x {shape[1]}", cond)
        return ClaimResult("c22_3x3", "COND", f"plane model: p = {self.v.p} (bounce, pitch; no "
                           f"roll), [c22] is {shape[0]} x {shape[1]}", cond)

    def _transpose(self, cid: str, upper: str, lower: str) -> ClaimResult:
        a, b = _block(self.d, upper), _block(self.d, lower)
        if a.shape[0] == 0 or a.shape[1] == 0:
            return ClaimResult(cid, "N/A", f"[{upper}] is empty ({a.shape[0]} x {a.shape[1]})")
        diff = (b - a.T)
        bad = _first_nonzero(diff, _names(self.d, int(lower[1])), _names(self.d, int(lower[2])))
        if bad:
            return ClaimResult(cid, "FAIL", f"[{lower}] - [{upper}]^T has {bad}")
        return ClaimResult(cid, "PASS", f"{a.shape[0] * a.shape[1]} members of [{upper}] equal "
                           f"those of [{lower}] transposed")

    def claim_c21_c12T(self) -> ClaimResult:
        return self._transpose("c21_c12T", "c12", "c21")

    def claim_c32_c23T(self) -> ClaimResult:
        return self._transpose("c32_c23T", "c23", "c32")

    def claim_c13_c31_zero(self) -> ClaimResult:
        a, b = _block(self.d, "c13"), _block(self.d, "c31")
        if 0 in a.shape:
            return ClaimResult("c13_c31_zero", "N/A", f"[c13] is empty ({a.shape[0]} x "
                               f"{a.shape[1]})")
        bad = _first_nonzero(a, _names(self.d, 1), _names(self.d, 3)) or \
            _first_nonzero(b, _names(self.d, 3), _names(self.d, 1))
        if bad:
            return ClaimResult("c13_c31_zero", "FAIL", f"non-zero member {bad}")
        return ClaimResult("c13_c31_zero", "PASS", f"all {2 * a.shape[0] * a.shape[1]} members "
                           "are 0: no spring joins an added mass to a wheel")

    def _diagonal(self, cid: str, name: str, k: int, cond: str = "") -> ClaimResult:
        a = _block(self.d, name)
        if 0 in a.shape:
            return ClaimResult(cid, "N/A", f"[{name}] is empty", cond)
        bad = _first_nonzero(a, _names(self.d, k), _names(self.d, k), skip_diagonal=True)
        if not bad:
            diag = ", ".join(str(a[i, i]) for i in range(min(a.shape[0], 4)))
            more = ", ..." if a.shape[0] > 4 else ""
            return ClaimResult(cid, "PASS", f"{a.shape[0]} x {a.shape[1]}, off-diagonal "
                               f"members 0; diagonal {diag}{more}", cond)
        return ClaimResult(cid, "FAIL", f"off-diagonal member {bad}", cond)

    def claim_c33_diagonal(self) -> ClaimResult:
        return self._diagonal("c33_diagonal", "c33", 3)

    def claim_c11_diagonal(self) -> ClaimResult:
        cond = "for one-point added masses, as in the paper's examples"
        res = self._diagonal("c11_diagonal", "c11", 1, cond)
        multi = [i for i, am in enumerate(self.v.added_masses, 1) if am.kind == "multi_point"]
        if res.status == "FAIL" and multi:
            own = "bounce, roll and pitch" if self.v.spatial else "bounce and pitch"
            return ClaimResult("c11_diagonal", "COND", f"added mass {multi[0]} is multi-point: "
                               f"its mounts couple its own {own}; counter-example "
                               + res.evidence.replace("off-diagonal member ", ""), cond)
        return res

    def claim_unchanged(self) -> ClaimResult:
        if self.prev is None or self.element is None or self.element.kind == "mass":
            why = "the base case" if self.prev is None else "this step adds an added mass"
            return ClaimResult("unchanged", "N/A", why)
        old = self.prev[1]
        if old.n == 0:
            return ClaimResult("unchanged", "N/A", "no added masses: [c11], [c12], [c21] empty")
        bad = []
        for name in ("c11", "c12", "c21"):
            a, b = _block(old, name), _block(self.d, name)
            if a.shape != b.shape:
                bad.append(f"[{name}] was {a.shape}, is {b.shape}")
                continue
            hit = _first_nonzero(b - a, _names(self.d, int(name[1])), _names(self.d, int(name[2])))
            if hit:
                bad.append(f"[{name}] changed by {hit}")
        if bad:
            return ClaimResult("unchanged", "FAIL", "; ".join(bad))
        size = sum(_block(old, k).shape[0] * _block(old, k).shape[1] for k in ("c11", "c12",
                                                                               "c21"))
        return ClaimResult("unchanged", "PASS", f"all {size} members equal those of step "
                           f"{self.recipe['index'] - 1}")

    def claim_absent_n0(self) -> ClaimResult:
        if self.v.n:
            return ClaimResult("absent_n0", "N/A", f"n = {self.v.n}")
        shapes = [self.d.block(k).shape for k in ("c11", "c12", "c21", "c31", "c13")]
        if any(s[0] * s[1] for s in shapes):
            return ClaimResult("absent_n0", "FAIL", f"shapes {shapes}")
        return ClaimResult("absent_n0", "PASS", "n = 0: each has no rows or no columns")

    def claim_absent_m0(self) -> ClaimResult:
        if self.v.m:
            return ClaimResult("absent_m0", "N/A", f"m = {self.v.m}")
        shapes = [self.d.block(k).shape for k in ("c13", "c31", "c32", "c33")]
        if any(s[0] * s[1] for s in shapes):
            return ClaimResult("absent_m0", "FAIL", f"shapes {shapes}")
        return ClaimResult("absent_m0", "PASS", "reduced model: m = 0, each has no rows or no "
                           "columns")

    def claim_m_block_diagonal(self) -> ClaimResult:
        bad = []
        for name in ("m12", "m13", "m21", "m23", "m31", "m32"):
            hit = _first_nonzero(_block(self.d, name), _names(self.d, int(name[1])),
                                 _names(self.d, int(name[2])))
            if hit:
                bad.append(f"[{name}] {hit}")
        if bad:
            return ClaimResult("m_block_diagonal", "FAIL", "; ".join(bad))
        return ClaimResult("m_block_diagonal", "PASS", "[m12], [m13], [m21], [m23], [m31], [m32] "
                           "are zero")

    def claim_m_diagonal(self) -> ClaimResult:
        hit = _first_nonzero(self.d.M, self.d.dof, self.d.dof, skip_diagonal=True)
        if hit:
            return ClaimResult("m_diagonal", "FAIL", f"off-diagonal {hit}")
        return ClaimResult("m_diagonal", "PASS", "diagonal " + ", ".join(
            str(self.d.M[i, i]) for i in range(self.d.M.shape[0])))

    def claim_m_like_c(self) -> ClaimResult:
        bad = [f"[m{i}{j}] {self.d.block(f'm{i}{j}').shape} vs [c{i}{j}] "
               f"{self.d.block(f'c{i}{j}').shape}" for i in (1, 2, 3) for j in (1, 2, 3)
               if self.d.block(f"m{i}{j}").shape != self.d.block(f"c{i}{j}").shape]
        if bad or self.d.M.shape != self.d.C.shape:
            return ClaimResult("m_like_c", "FAIL", "; ".join(bad) or "M and C differ in size")
        return ClaimResult("m_like_c", "PASS", f"M {self.d.M.shape[0]} x {self.d.M.shape[1]}, "
                           "every [m_ij] the size of [c_ij]")

    def claim_b_like_c(self) -> ClaimResult:
        import sympy

        C, Kh = sympy.Matrix(self.d.C), sympy.Matrix(self.d.Kh)
        used = C.free_symbols | Kh.free_symbols
        subs = {s: d for s, d in damper_for_spring(symbol_table(self.v)).items() if s in used}
        bad = _first_nonzero(C.xreplace(subs) - sympy.Matrix(self.d.B), self.d.dof, self.d.dof)
        bad_h = _first_nonzero(Kh.xreplace(subs) - sympy.Matrix(self.d.Bh), self.d.dof,
                               self.d.inputs)
        if bad or bad_h:
            return ClaimResult("b_like_c", "FAIL", f"B - C(dampers) has {bad or bad_h}")
        pairs = ", ".join(f"{a}->{b}" for a, b in sorted(subs.items(), key=lambda t: str(t[0]))[:6])
        return ClaimResult("b_like_c", "PASS", f"C with {pairs}{', ...' if len(subs) > 6 else ''}"
                           f" ({len(subs)} symbols) equals B entry by entry; Kh likewise Bh")

    def claim_formal_derived(self) -> ClaimResult:
        from ..derive.crosscheck import compare

        report = compare(self.f, self.d)
        if report.agree:
            return ClaimResult("formal_derived", "PASS", f"{sum(report.compared.values())} "
                               "entries of M, B, C, Kh, Bh, F agree exactly")
        m = report.mismatches[0]
        return ClaimResult("formal_derived", "FAIL", f"{len(report.mismatches)} differ, e.g. "
                           f"{m.matrix}[{m.row}, {m.col}] formal {m.formal}, derived {m.derived}")

    def claim_increment(self) -> ClaimResult:
        import sympy

        if self.prev is None:
            return ClaimResult("increment", "N/A", "the base case")
        if not self.element.is_element:
            return ClaimResult("increment", "N/A", "this step changes the model (new wheel DOF "
                               "for every axle), it adds no single element")
        el = self.element
        # the block rules' members of the new element, and the symbols it has
        closed = closed_form_increment(self.v, el.kind, el.index)
        own = element_symbols(self.v, el.kind, el.index)
        pv, pd, pf = self.prev
        keys_new, keys_old = coordinate_keys(self.v), coordinate_keys(pv)
        old_d, old_f = embed(pd, keys_old, self.d, keys_new), embed(pf, keys_old, self.f,
                                                                    keys_new)
        bad, extra = [], set()
        for name in MATRIX_NAMES:
            cols = self.v.dof if name in SQUARE else self.v.inputs
            extra |= closed[name].free_symbols - own
            for who, new, old in (("derived", self.d, old_d), ("formal", self.f, old_f)):
                delta = sympy.Matrix(new.matrix(name)) - old[name]
                hit = _first_nonzero(delta - closed[name], self.v.dof, cols)
                if hit:
                    bad.append(f"{who} Δ{name} - closed form: {hit}")
        if extra:
            bad.insert(0, f"the closed form of {owner_label(el.owner)} uses "
                          f"{', '.join(sorted(map(str, extra)))}, not its own symbols")
        if bad:
            return ClaimResult("increment", "FAIL", "; ".join(bad))
        used = sorted({str(s) for name in MATRIX_NAMES for s in closed[name].free_symbols})
        return ClaimResult("increment", "PASS", f"ΔM, ΔB, ΔC, ΔKh, ΔBh derived = assembled = "
                           f"closed form of {owner_label(el.owner)}, in {', '.join(used)} only")




def check_step(vehicle: Vehicle, derived: LinearSystem, formal: LinearSystem, recipe: dict,
               previous: tuple | None, element: Addition | None) -> tuple[ClaimResult, ...]:
    """Every claim of :data:`CLAIMS` at one step, in that order.

    Parameters
    ----------
    vehicle : Vehicle
        The step's vehicle.
    derived, formal : LinearSystem
        Its symbolic matrices from the energies (in the paper's symbols) and by the block pattern.
    recipe : dict
        What the step is: ``axles``, ``added``, ``unsprung``, ``kind``, ``model``, ``index``.
    previous : (Vehicle, LinearSystem, LinearSystem) or None
        The previous step's vehicle, derived and formal systems (None: the base case).
    element : Addition or None
        What this step adds.
    """
    return _Checker(vehicle, derived, formal, recipe, previous, element).all()
