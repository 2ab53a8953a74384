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

The elements beyond the paper (issue 14) make three claims conditional, and
each COND is given only when every member that breaks the claim is traced
to the element that is the condition's exception (otherwise FAIL):

- ``c33_diagonal`` holds only without anti-roll bars on independent axles: a
  bar joins the left and right wheel of its axle (``-ks_j/(4 b_j²)``).  A solid
  axle keeps [c33] diagonal: its springs and tires sit at ±s_j and ±b_j, so the
  beam's bounce and roll are not coupled;
- ``c11_diagonal`` and ``c11_blocks`` hold only for masses on the body: a mass
  carried by an added mass is joined to its carrier in [c11];
- ``c12_rows`` (every added mass has its row of [c12]) likewise: a carried
  mass's rows of [c12] are 0.

:func:`check_vehicle` checks the claims that need no previous step on any
vehicle (the examples).
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property

from ..exceptions import InputError
from ..model.system import MATRIX_NAMES, LinearSystem
from ..model.vehicle import Vehicle
from .elements import attribute, coordinates, damper_for_spring, owner_label, symbol_table
from .increment import closed_form_increment, element_symbols, owners
from .sequence import SQUARE, Addition, coordinate_keys, embed_matrix, removed_keys

__all__ = ["CLAIMS", "STATUSES", "STATUS_LEGEND", "ClaimResult", "check_step", "check_vehicle"]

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
    "c11_blocks": ("[c11] is block-diagonal, one block per added mass: no member joins two "
                   "added masses", "eq. (6)"),
    "c12_rows": ("every added mass has non-zero members in its rows of [c12]: its springs join "
                 "it to the body", "eq. (6)"),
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
        v = self.v
        p = 3 if v.spatial else 2
        # the sizes the description's elements ask for (CONTRACT.md section 4)
        widths = [1 if am.kind == "one_point" else p for am in v.added_masses]
        n = sum(widths)
        per = 2 if v.spatial else 1
        solid = sum(1 for a in v.axles if a.solid)
        m = (per * (len(v.axles) - solid) + 2 * solid) if v.unsprung else 0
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
        kinds: dict[str, int] = {}
        for am in v.added_masses:
            key = am.kind.replace("_", "-")
            kinds[key] = kinds.get(key, 0) + 1
        what = ", ".join(f"{k} {key} mass" + ("es" if k > 1 else "") for key, k in
                         kinds.items()) or "no added masses"
        if not v.unsprung:
            m_from = "reduced"
        else:
            free = len(v.axles) - solid
            m_from = f"{free} axle{'s' * (free != 1)} x {per} wheels" if free else ""
            if solid:
                m_from += (", " if m_from else "") + \
                    f"{solid} solid axle{'s' * (solid != 1)} x 2 (beam bounce, roll)"
        ev = f"C is {total} x {total}: n = {n} ({what}), p = {p} ({v.model}), m = {m} ({m_from})"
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

    def _off_diagonal(self, name: str, k: int, *, across: bool = False) -> list[tuple]:
        """(row, col, value, owners of its terms) of the off-diagonal members of block
        [name] on and above the diagonal; with `across` only those that join two elements
        (two added masses), by the element keys of the coordinates."""
        import sympy

        keys = [c.key for c in coordinates(self.v) if c.block == k]
        rows = _names(self.d, k)
        a = _block(self.d, name)
        out = []
        for i in range(a.shape[0]):
            for j in range(i + 1, a.shape[1]):
                v = sympy.expand(a[i, j])
                if v == 0 or (across and keys[i][:2] == keys[j][:2]):
                    continue
                whose = {t.rate.owner if t.rate is not None else None
                         for t in (attribute(x, self.table) for x in sympy.Add.make_args(v))}
                out.append((rows[i], rows[j], v, keys[i][:2], keys[j][:2], whose))
        return out

    @cached_property
    def table(self) -> dict:
        return symbol_table(self.v)

    def _mass(self, i: int) -> str:
        """``"added mass 2 (driver seat)"``."""
        return f"added mass {i} ({self.v.added_masses[i - 1].name})"

    def _carried_joins(self, found: list[tuple]) -> tuple[bool, str]:
        """Whether each member of `found` joins a carried mass to its carrier and comes from
        the carried mass's own springs; the first such member in words."""
        carriers = self.v.carriers
        first = ""
        for row, col, v, ka, kb, whose in found:
            i, j = ka[1], kb[1]
            pair = {i, j}
            carried = next((x for x in pair if carriers[x - 1] is not None
                            and carriers[x - 1] + 1 in pair - {x}), None)
            if carried is None or whose != {("mass", carried)}:
                return False, ""
            if not first:
                first = (f"{self._mass(carried)} is carried by "
                         f"{self._mass(carriers[carried - 1] + 1)}: its spring joins them; "
                         f"counter-example [{row}, {col}] = {v}")
        return bool(first), first

    def claim_c33_diagonal(self) -> ClaimResult:
        cond = "without anti-roll bars on independent axles (a bar joins its axle's wheels)"
        res = self._diagonal("c33_diagonal", "c33", 3, cond)
        if res.status != "FAIL":
            return res
        found = self._off_diagonal("c33", 3)
        if found and all(w and all(o is not None and o[0] == "bar" for o in w)
                         for *_, w in found):
            row, col, v, _, _, whose = found[0]
            j = sorted(whose)[0][1]
            return ClaimResult("c33_diagonal", "COND", f"the anti-roll bar of axle {j} resists "
                               "the difference of its wheels' travels, so it couples them; "
                               f"counter-example [{row}, {col}] = {v}", cond)
        return res

    def claim_c11_diagonal(self) -> ClaimResult:
        cond = "for one-point added masses on the body, as in the paper's examples"
        res = self._diagonal("c11_diagonal", "c11", 1, cond)
        if res.status != "FAIL":
            return res
        found = self._off_diagonal("c11", 1)
        within = [f for f in found if f[3] == f[4]]
        across = [f for f in found if f[3] != f[4]]
        multi = {i for i, am in enumerate(self.v.added_masses, 1) if am.kind == "multi_point"}
        carriers = self.v.carriers

        def acting(k: int) -> set:
            """The elements that may couple mass k's own DOF: its mounts, what it carries."""
            return {("mass", k)} | {("mass", i) for i, c in enumerate(carriers, 1)
                                    if c is not None and c + 1 == k}

        own = all(f[3][1] in multi and f[5] <= acting(f[3][1]) for f in within)
        joins, carried = self._carried_joins(across) if across else (True, "")
        if not (own and joins):
            return res
        parts = []
        if within:
            row, col, v, key, _, _ = within[0]
            what = "bounce, roll and pitch" if self.v.spatial else "bounce and pitch"
            parts.append(f"added mass {key[1]} is multi-point: its mounts couple its own {what}; "
                         f"counter-example [{row}, {col}] = {v}")
        if carried:
            parts.append(carried)
        return ClaimResult("c11_diagonal", "COND", "; ".join(parts), cond)

    def claim_c11_blocks(self) -> ClaimResult:
        cond = "for added masses on the body (none carried by another)"
        a = _block(self.d, "c11")
        if self.v.n == 0:
            return ClaimResult("c11_blocks", "N/A", "no added masses: [c11] is empty")
        found = self._off_diagonal("c11", 1, across=True)
        count = len(self.v.added_masses)
        if not found:
            return ClaimResult("c11_blocks", "PASS", f"{a.shape[0]} x {a.shape[1]}: " + (
                f"the members joining two of the {count} added masses are 0" if count > 1 else
                "one added mass, one block"), cond)
        joins, carried = self._carried_joins(found)
        if joins:
            return ClaimResult("c11_blocks", "COND", carried, cond)
        row, col, v, *_ = found[0]
        return ClaimResult("c11_blocks", "FAIL", f"[{row}, {col}] = {v} joins two added "
                           "masses", cond)

    def claim_c12_rows(self) -> ClaimResult:
        cond = "for added masses on the body (a carried mass is joined to its carrier instead)"
        if self.v.n == 0:
            return ClaimResult("c12_rows", "N/A", "no added masses: [c12] is empty")
        c12 = _block(self.d, "c12")
        keys = [c.key for c in coordinates(self.v) if c.block == 1]
        empty = [i for i in range(1, len(self.v.added_masses) + 1)
                 if all(c12[r, c] == 0 for r, k in enumerate(keys) if k[1] == i
                        for c in range(c12.shape[1]))]
        carriers = self.v.carriers
        if not empty:
            return ClaimResult("c12_rows", "PASS", (f"each of the {len(carriers)} added masses has"
                               if len(carriers) > 1 else "the added mass has")
                               + " non-zero members in its rows of [c12]", cond)
        bad = [i for i in empty if carriers[i - 1] is None]
        if bad:
            return ClaimResult("c12_rows", "FAIL", f"added mass {bad[0]} is on the body, yet "
                               "its rows of [c12] are 0", cond)
        i = empty[0]
        rows = [n for n, k in zip(_names(self.d, 1), keys, strict=True) if k[1] == i]
        return ClaimResult("c12_rows", "COND", f"{self._mass(i)} is carried by "
                           f"{self._mass(carriers[i - 1] + 1)}: its row{'s' * (len(rows) > 1)} "
                           f"{', '.join(rows)} of [c12] {'are' if len(rows) > 1 else 'is'} 0",
                           cond)

    def claim_unchanged(self) -> ClaimResult:
        # axles, the unsprung masses and, beyond the paper, bars and solid axles: not a mass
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
        subs = {s: d for s, d in damper_for_spring(self.table).items() if s in used}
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
        """The step's increment is the new element's closed form (a solid axle's step: the
        beam's closed form minus that of the wheels it replaces), in its own symbols alone;
        the rest of the matrices is the previous step's, for the derived and the assembled."""
        import sympy

        if self.prev is None:
            return ClaimResult("increment", "N/A", "the base case")
        if not self.element.is_element:
            return ClaimResult("increment", "N/A", "this step changes the model (new wheel DOF "
                               "for every axle), it adds no single element")
        el = self.element
        kind, index = el.owner
        pv, pd, pf = self.prev
        # the block rules' members of the new element, and the symbols it has
        closed = closed_form_increment(self.v, kind, index)
        own = element_symbols(self.v, kind, index)
        replaced = el.owner in owners(pv)
        if replaced:             # the element it replaces, in the previous vehicle
            closed_old = closed_form_increment(pv, kind, index)
            own_old = element_symbols(pv, kind, index)
        keys_new, keys_old = coordinate_keys(self.v), coordinate_keys(pv)
        gone = removed_keys(keys_old, keys_new)
        bad, extra = [], set()
        for name in MATRIX_NAMES:
            cols = self.v.dof if name in SQUARE else self.v.inputs
            extra |= closed[name].free_symbols - own
            if replaced:
                extra |= closed_old[name].free_symbols - own_old
            for who, new, old in (("derived", self.d, pd), ("formal", self.f, pf)):
                rest = sympy.Matrix(old.matrix(name))
                if replaced:
                    rest -= closed_old[name]
                if gone:         # nothing but the replaced element may touch what leaves
                    at = [keys_old[0].index(k) for k in gone]
                    hit = _first_nonzero(rest.extract(at, list(range(rest.shape[1]))),
                                         [old.dof[i] for i in at],
                                         old.dof if name in SQUARE else old.inputs)
                    if hit:
                        bad.append(f"{who} {name} of a removed coordinate outside "
                                   f"{owner_label(el.owner)}: {hit}")
                placed = embed_matrix(rest, keys_old, keys_new, new.matrix(name).shape,
                                      square=name in SQUARE, removed=gone)
                hit = _first_nonzero(sympy.Matrix(new.matrix(name)) - placed - closed[name],
                                     self.v.dof, cols)
                if hit:
                    bad.append(f"{who} Δ{name} - closed form: {hit}")
        if extra:
            bad.insert(0, f"the closed form of {owner_label(el.owner)} uses "
                          f"{', '.join(sorted(map(str, extra)))}, not its own symbols")
        if bad:
            return ClaimResult("increment", "FAIL", "; ".join(bad))
        used = sorted({str(s) for name in MATRIX_NAMES for s in closed[name].free_symbols})
        what = f"closed form of {_element_words(el, self.v)}"
        if replaced:
            what += " minus that of the independent wheels it replaces"
        return ClaimResult("increment", "PASS", f"ΔM, ΔB, ΔC, ΔKh, ΔBh derived = assembled = "
                           f"{what}, in {', '.join(used)} only")


def _element_words(el: Addition, v: Vehicle) -> str:
    """``"solid axle 2"``, ``"the anti-roll bar of axle 1"``, ``"added mass 3 (on added mass
    1)"``: the element of a step in words."""
    if el.kind == "solid":
        return f"solid axle {el.index}"
    words = owner_label(el.owner)
    if el.kind == "mass" and v.carriers[el.index - 1] is not None:
        words += f" (on added mass {v.carriers[el.index - 1] + 1})"
    return words


def check_vehicle(vehicle: Vehicle) -> tuple[ClaimResult, ...]:
    """The claims of :data:`CLAIMS` on one vehicle, without a previous step.

    The walk checks them at every step of its generic vehicles; this checks
    them on any vehicle (an example with the elements beyond the paper), so
    the claims that need a previous step (``unchanged``, ``increment``) are N/A.

    Examples
    --------
    >>> from ridecomfort.examples import load_example
    >>> [(c.id, c.status) for c in check_vehicle(load_example("car-anti-roll"))
    ...  if c.status == "COND"]
    [('c33_diagonal', 'COND')]
    """
    from ..derive.assembly import assemble
    from ..derive.crosscheck import in_paper_symbols
    from ..derive.energy import derive_system
    from ..derive.parameters import parameters

    formal = assemble(vehicle, symbolic=True)
    derived = in_paper_symbols(derive_system(vehicle, symbolic=True),
                               parameters(vehicle, symbolic=True))
    return check_step(vehicle, derived, formal, {"index": 1}, None, None)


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
