"""The paper's induction argument, step by step, with its claims checked.

The paper (section 2) solves the 4-wheel case, then 6 and 8 wheels, without
and then with one, two or more added masses, and observes that "inertia,
elastic and damping matrix form their members in a certain order and they
are subject to relatively symmetrical relations", so that M, B, C can be
filled without deriving the equations again.  :func:`walk` makes that
argument something one can watch and check:

- a sequence of generic vehicles (:mod:`ridecomfort.teaching.sequence`:
  every parameter a symbol of CONTRACT.md section 6), growing one element at
  a time, on the route of the paper's printed equations (eq. 5, then eq. 6,
  then eqs. 7-9);
- at each step the matrices from the energies (:mod:`ridecomfort.derive.energy`,
  Lagrange's equation) and from the block pattern
  (:func:`ridecomfort.derive.assembly.assemble`), and the increment from the
  previous step, block by block, matched by element: the new rows and
  columns and the old members that gain terms
  (:mod:`ridecomfort.teaching.increment`);
- the paper's structural claims (:data:`CLAIMS`, :mod:`ridecomfort.teaching.claims`),
  each PASS or FAIL with its evidence, checked on the derived matrices; a
  claim that holds only under a condition is COND with a counter-example;
- beyond the paper (issue 14), after its route, steps of their own that
  turn an axle solid, add an anti-roll bar, or put a seat on an added mass
  (a seat on a cab): each shows what the element adds to which block, and
  the claims it breaks become COND with the condition and the counter-example.

The induction step in general (claim ``increment``): the closed-form
increment of the new element is the formal side's own block rules applied to
that element (:func:`closed_form_increment`), it is in the element's symbols
alone, and the derived increment equals it exactly, for free symbols, so for
every vehicle the element can be added to.  With the base case (formal =
derived) that is the induction.

This module is the public face: the walk and its result types; the forms
(text, Markdown, LaTeX, JSON) are :mod:`ridecomfort.teaching.induction_render`,
the HTML page :func:`ridecomfort.teaching.html.induction_page`.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

from ..model.system import LinearSystem
from ..model.vehicle import Vehicle
from . import induction_render as _render
from .claims import CLAIMS, STATUSES, ClaimResult, check_step
from .elements import _ordinal
from .increment import Change, changes, closed_form_increment, element_symbols
from .sequence import (
    ADDED,
    AXLES,
    KINDS,
    MODELS,
    UNSPRUNG,
    Addition,
    axle_order,
    check_choice,
    check_range,
    coordinate_keys,
    extras_label,
    generic_vehicle,
    route,
)

__all__ = [
    "CLAIMS",
    "ClaimResult",
    "Change",
    "Step",
    "InductionReport",
    "Addition",
    "axle_order",
    "generic_vehicle",
    "closed_form_increment",
    "element_symbols",
    "coordinate_keys",
    "walk",
]


@dataclass(frozen=True, eq=False)
class Step:
    """One vehicle of the sequence, what it adds to the previous one, and the claims.

    Attributes
    ----------
    index : int
        1-based.
    label : str
        ``"8 wheels, 2 one-point added masses, unsprung masses"``.
    added : str
        What this step adds (``"axle 4"``, ``"added mass 2 (seat 2)"``, ``"the
        unsprung masses"``); ``""`` for the first step.
    vehicle : Vehicle
    derived, formal : LinearSystem
        Symbolic, from the energies and from the block pattern.
    changes : tuple of Change
        The increment over the previous step (empty for the first).
    new_dof, new_inputs : tuple of str
        Coordinates and road inputs this step adds.
    renamed : tuple of (str, str)
        Old DOF names that now belong to another position (``w2L.z -> w3L.z``).
    claims : tuple of ClaimResult
    paper : str
        The paper's equations for this step (``"eq. (5)"``; ``""`` for none).
    removed_dof : tuple of str
        Old coordinates this step removes (a solid axle's step: its wheels).
    """

    index: int
    label: str
    added: str
    vehicle: Vehicle
    derived: LinearSystem
    formal: LinearSystem
    changes: tuple[Change, ...]
    new_dof: tuple[str, ...]
    new_inputs: tuple[str, ...]
    renamed: tuple[tuple[str, str], ...]
    claims: tuple[ClaimResult, ...]
    paper: str = ""
    removed_dof: tuple[str, ...] = ()

    @property
    def ok(self) -> bool:
        return all(c.status != "FAIL" for c in self.claims)

    def changed_blocks(self) -> dict[str, list[str]]:
        """Per matrix, the blocks with a change, each with 'new' and/or 'gains'."""
        out: dict[str, dict[str, set]] = {}
        for ch in self.changes:
            out.setdefault(ch.matrix, {}).setdefault(ch.block, set()).add(ch.kind)
        return {m: [f"[{b}] {'/'.join(sorted(k))}" for b, k in blocks.items()]
                for m, blocks in out.items()}


@dataclass(frozen=True, eq=False)
class InductionReport:
    """The whole walk: its steps and whether every claim that should hold holds."""

    steps: tuple[Step, ...]
    settings: dict = field(default_factory=dict)

    @property
    def ok(self) -> bool:
        return all(s.ok for s in self.steps)

    def counts(self) -> dict[str, int]:
        out = dict.fromkeys(STATUSES, 0)
        for s in self.steps:
            for c in s.claims:
                out[c.status] += 1
        return out

    def summary(self) -> str:
        c = self.counts()
        verdict = "every claim that should hold holds" if self.ok else \
            f"{c['FAIL']} claim check(s) FAILED"
        return (f"{len(self.steps)} steps: {c['PASS']} PASS, {c['FAIL']} FAIL, {c['COND']} COND, "
                f"{c['N/A']} N/A; {verdict}")

    # -- the forms (induction_render) ---------------------------------------------------
    def to_dict(self) -> dict[str, Any]:
        """The JSON object of ``ridecomfort induction --format json``."""
        return _render.to_dict(self)

    def to_json(self) -> str:
        return _render.to_json(self)

    def to_text(self, *, brief: bool = False) -> str:
        """The walk as text; `brief`: per step only what changes and the claims not PASS."""
        return _render.text(self, brief=brief)

    def to_markdown(self) -> str:
        return _render.markdown(self)

    def to_latex(self) -> str:
        return _render.latex(self)


def walk(*, axles: tuple[int, int] = (2, 4), added: tuple[int, int] = (0, 2),
         kind: str = "one_point", unsprung: str = "both", model: str = "spatial",
         solid: tuple[int, ...] = (), bars: tuple[int, ...] = (),
         carried: tuple[int, ...] = ()) -> InductionReport:
    """Walk the paper's sequence of vehicles and check its claims at every step.

    Parameters
    ----------
    axles : (int, int), optional
        First and last axle count, 2 <= lo <= hi <= 6 (default 2 to 4: 4 to 8 wheels).
    added : (int, int), optional
        First and last number of added masses, 0 <= lo <= hi <= 4 (default 0 to 2).
    kind : {"one_point", "multi_point"}, optional
        The kind of every added mass.
    unsprung : {"both", "yes", "no"}, optional
        ``"both"`` (default): start in the reduced model and add the unsprung
        masses before the axles (the paper's route, eqs. 5 -> 6 -> 7-9);
        ``"yes"`` or ``"no"``: one model throughout.
    model : {"spatial", "plane"}, optional
    solid : tuple of int, optional
        Beyond the paper: the numbers of the axles to turn solid, one step each
        after the paper's route (spatial model with unsprung masses).
    bars : tuple of int, optional
        The numbers of the axles that get an anti-roll bar, one step each, after
        the solid axles (spatial model).
    carried : tuple of int, optional
        A one-point seat carried by the added mass of each index, one step each,
        last (``(1,)`` with ``kind="multi_point"``: a seat on a cab; an index may
        name an earlier carried seat).

    Returns
    -------
    InductionReport
        ``ok`` is False when a claim that should hold fails.

    Raises
    ------
    InputError
        A range or an option out of bounds (``axles: need 2 <= lo <= hi <= 6, got (1, 3)``).

    Examples
    --------
    >>> report = walk(axles=(2, 2), added=(0, 1), unsprung="no")
    >>> [s.added for s in report.steps], report.ok
    (['', 'added mass 1 (seat 1, one-point)'], True)
    >>> bar = walk(axles=(2, 2), added=(0, 0), unsprung="yes", bars=(1,))
    >>> bar.steps[1].added, bar.steps[1].changed_blocks()["C"]
    ('the anti-roll bar of axle 1', ['[c22] gains', '[c32] gains', '[c33] gains'])
    """
    from ..derive.assembly import assemble
    from ..derive.crosscheck import in_paper_symbols
    from ..derive.energy import derive_system
    from ..derive.parameters import parameters

    lo_a, hi_a = check_range(axles, "axles", AXLES)
    lo_m, hi_m = check_range(added, "added", ADDED)
    check_choice(unsprung, "unsprung", UNSPRUNG)
    check_choice(model, "model", MODELS)
    check_choice(kind, "kind", KINDS)
    per = 2 if model == "spatial" else 1
    # the last vehicle has every element: it says whether the model can have them
    generic_vehicle(hi_a, hi_m, kind=kind, unsprung=unsprung != "no", model=model, solid=solid,
                    bars=bars, carried=carried)
    settings = {"axles": [lo_a, hi_a], "added": [lo_m, hi_m], "kind": kind,
                "unsprung": unsprung, "model": model,
                "wheels": " -> ".join(str(per * k) for k in range(lo_a, hi_a + 1)),
                "added_range": " -> ".join(str(k) for k in range(lo_m, hi_m + 1)),
                "solid": list(solid), "bars": list(bars), "carried": list(carried)}
    steps: list[Step] = []
    previous = None
    for index, r in enumerate(route((lo_a, hi_a), (lo_m, hi_m), unsprung, solid=tuple(solid),
                                    bars=tuple(bars), carried=tuple(carried)), start=1):
        recipe = {**r, "kind": kind, "model": model, "index": index}
        v = generic_vehicle(r["axles"], r["added"], kind=kind, unsprung=r["unsprung"],
                            model=model, solid=r["solid"], bars=r["bars"], carried=r["carried"])
        formal = assemble(v, symbolic=True)
        # the energies' matrices, written in the paper's symbols (c_j = c_Sigma of eq. 1, ...)
        derived = in_paper_symbols(derive_system(v, symbolic=True),
                                   parameters(v, symbolic=True))
        el = r["element"]
        delta, new_dof, new_inputs, renamed, removed = (), (), (), (), ()
        if previous is not None:
            delta, new_dof, new_inputs, renamed, removed = changes(previous[0], previous[1], v,
                                                                   derived)
        wheels = per * r["axles"]
        label = (f"{wheels} wheels, {r['added']} {kind.replace('_', '-')} added mass"
                 f"{'es' if r['added'] != 1 else ''}, "
                 + ("unsprung masses" if r["unsprung"] else "reduced model")
                 + extras_label(r["solid"], r["bars"], r["carried"],
                                [{"name": am.name} for am in v.added_masses]))
        claims = check_step(v, derived, formal, recipe, previous, el)
        steps.append(Step(index, label, _describe(el, v), v, derived, formal, delta, new_dof,
                          new_inputs, renamed, claims, _paper_reference(recipe), removed))
        previous = (v, derived, formal)
    return InductionReport(tuple(steps), settings)

def _paper_reference(r: dict) -> str:
    if r["model"] != "spatial" or r["kind"] != "one_point" or r["solid"] or r["bars"] or \
            r["carried"]:
        return ""
    if r["axles"] == 2 and r["added"] == 0 and not r["unsprung"]:
        return "eq. (5)"
    if r["axles"] == 2 and r["added"] == 2 and not r["unsprung"]:
        return "eq. (6)"
    if r["axles"] == 4 and r["added"] == 2 and r["unsprung"]:
        return "eqs. (7)-(9)"
    return ""


def _describe_axle(el: Addition, v: Vehicle) -> str:
    ax = next(a for a in v.axles if a.number == el.index)
    where = "ahead of" if ax.x >= 0 else "behind"
    pos = [a.number for a in v.axles].index(el.index) + 1
    return f"axle {el.index} ({where} the CG, listed {_ordinal(pos)})"


def _describe_mass(el: Addition, v: Vehicle) -> str:
    am = v.added_masses[el.index - 1]
    carrier = v.carriers[el.index - 1]
    on = "" if carrier is None else \
        f", carried by added mass {carrier + 1} ({v.added_masses[carrier].name})"
    return f"added mass {el.index} ({am.name}, {am.kind.replace('_', '-')}{on})"


def _describe_solid(el: Addition, v: Vehicle) -> str:
    return (f"solid axle {el.index}: a beam with bounce and roll replaces its two wheels "
            "(springs at ±s, tires at ±b)")


#: What a step adds, in words, by the kind of its :class:`Addition`.
_DESCRIBE: dict[str, Callable[[Addition, Vehicle], str]] = {
    "unsprung": lambda el, v: "the unsprung masses (a wheel DOF under each spring; c_j is now "
                              "the wheel rate, no longer c_Σ of eq. 1)",
    "axle": _describe_axle,
    "mass": _describe_mass,
    "solid": _describe_solid,
    "bar": lambda el, v: f"the anti-roll bar of axle {el.index}",
}


def _describe(el: Addition | None, v: Vehicle) -> str:
    return "" if el is None else _DESCRIBE[el.kind](el, v)
