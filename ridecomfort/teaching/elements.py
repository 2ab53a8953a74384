"""A vehicle's elements as the teaching layer shows them: their symbols and their coordinates.

The paper's symbols are defined once, by the formal side's parameter table
(:func:`ridecomfort.derive.parameters.parameters`, symbolic: each symbol's
value, its definition in the description's symbols, its source).  This
module reads that table by its *structure* and never by the symbols' names:
the table is a body record, one record per axle, one per added mass and one
per mount, and a symbol's element and quantity are the record and the field
it stands in.  What the teaching output says about each quantity (its role,
whether it is a rate that names an element, which damper acts beside a
spring, where it acts) is data, :data:`QUANTITIES`, by kind of record.  The
elements beyond the paper (issue 14) are rows there too: an axle record is
read as an ``"axle"`` (independent wheels) or a ``"solid"`` axle (its springs
body to beam at ±s, its tires beam to road at ±b, its beam's mass and
inertia), and an axle with an anti-roll bar yields a ``"bar"`` record, an
element of its own (owner ``("bar", j)``); a carried mass is named with its
carrier.  How the paper writes each symbol is the one table of names of the
lowest layer, :data:`ridecomfort.io.formats.NOTATION` (:meth:`SymbolName.of`).
An element's own symbols (:func:`own_symbols`) are its records' and the
geometry it attaches to where it has none of its own (:data:`ATTACHED`).

Provenance.  Each energy term of CONTRACT.md section 5 belongs to one element
(a suspension spring, a tire, a seat spring, a mount, a mass), so every term
of an expanded matrix entry holds exactly one *rate* symbol (a stiffness, a
damping or an inertia) and any number of *geometry* symbols (positions, half
tracks, offsets).  The rate names the element: ``cc2*eY2`` comes from the
spring ``cc2`` of added mass 2, at the lever ``eY2`` (:func:`attribute`).

Coordinates.  :func:`coordinates` walks the vehicle's elements in the
paper's block order (CONTRACT.md section 4: added masses, body, wheels) and
gives each DOF its element key (``("a", i, "z")``, ``("body", "roll")``,
``("w", number, side)``), so steps of the induction match rows by element,
not by position or by parsing DOF names.
"""

from __future__ import annotations

from collections.abc import Iterator, Mapping
from dataclasses import dataclass
from typing import Any

from ..io.formats import latex_parts
from ..model.vehicle import Vehicle

__all__ = [
    "STIFFNESS", "DAMPING", "INERTIA", "GEOMETRY", "RATE_KINDS",
    "Quantity", "QUANTITIES", "SymbolName", "SymbolRole", "Term", "Coordinate",
    "symbol_table", "attribute", "terms", "coordinates", "input_keys", "owner_label", "OWNER_WORDS",
    "damper_for_spring", "symbol_names", "own_symbols", "ATTACHED",
]

STIFFNESS, DAMPING, INERTIA, GEOMETRY = "stiffness", "damping", "inertia", "geometry"
#: Kinds of symbol: a rate names the element a term comes from.
RATE_KINDS = (STIFFNESS, DAMPING, INERTIA)


@dataclass(frozen=True)
class Quantity:
    """One field of a record of the parameter table, as the teaching output describes it.

    Attributes
    ----------
    field : str
        The record's attribute (:class:`~ridecomfort.derive.parameters.AxleParameters`
        ``.cg``, ...).  A field the record does not have is skipped, so rows can
        precede the formal side's fields.
    role : str
        ``"tire"``; ``{value}`` is replaced by the record's value (``"position x = -a2"``).
    kind : {"stiffness", "damping", "inertia", "geometry"}
    damper : str or None
        For a stiffness: the field of the damper acting beside it, so that B is C
        with the dampers in place of the springs (the paper, end of section 2);
        None when nothing damps it (its place in B is 0).
    note, reduced_note : str
        A remark in the symbol list, with unsprung masses and in the reduced model.
    where : str
        Where the element acts, added to its source (``"body to beam at y = ±s{index}"``).

    How the paper writes the symbol is not here: :func:`ridecomfort.io.formats.latex_parts`
    writes every symbol by the one table of names (:data:`ridecomfort.io.formats.NOTATION`).
    """

    field: str
    role: str
    kind: str
    damper: str | None = None
    note: str = ""
    reduced_note: str | None = None
    where: str = ""


def _q(*args: Any, **kw: Any) -> Quantity:
    return Quantity(*args, **kw)


_BEAM = "body to beam at y = ±s{index}"
_ROAD = "beam to road at y = ±b{index}"

#: The quantities of each kind of record of the parameter table, in the order shown.  An
#: axle is an ``"axle"`` (independent wheels) or a ``"solid"`` axle (a beam); its anti-roll
#: bar is an element of its own, ``"bar"`` (issue 14).
QUANTITIES: dict[str, tuple[Quantity, ...]] = {
    "body": (
        _q("M", "mass", INERTIA),
        _q("Ix", "roll inertia", INERTIA),
        _q("Iy", "pitch inertia", INERTIA),
    ),
    "axle": (
        _q("x", "position x = {value}", GEOMETRY),
        _q("b", "half track", GEOMETRY),
        _q("c", "suspension spring", STIFFNESS, damper="k", note="wheel rate",
           reduced_note="c_Σ of eq. (1): wheel rate in series with the tire"),
        _q("k", "damper", DAMPING),
        _q("cg", "tire", STIFFNESS, damper="kg"),
        _q("kg", "tire damping", DAMPING),
        _q("mu", "unsprung mass", INERTIA),
    ),
    "solid": (       # a beam axle (issue 14): bounce and roll of the beam, springs at ±s
        _q("x", "position x = {value}", GEOMETRY),
        _q("b", "half track of the tires", GEOMETRY),
        _q("s", "half track of the springs", GEOMETRY),
        _q("c", "suspension spring", STIFFNESS, damper="k", note="wheel rate", where=_BEAM),
        _q("k", "damper", DAMPING, where=_BEAM),
        _q("cg", "tire", STIFFNESS, damper="kg", where=_ROAD),
        _q("kg", "tire damping", DAMPING, where=_ROAD),
        _q("mb", "beam mass", INERTIA, note="the beam with its wheels"),
        _q("Ib", "beam roll inertia", INERTIA),
    ),
    "bar": (         # an anti-roll bar (issue 14): no coordinate, no damper
        _q("ks", "rate", STIFFNESS, note="at the wheels, N m/rad"),
    ),
    "mass": (
        _q("m", "mass", INERTIA),
        _q("Ixa", "roll inertia", INERTIA),
        _q("Iya", "pitch inertia", INERTIA),
        _q("eX", "position eX", GEOMETRY),
        _q("eY", "position eY", GEOMETRY),
        _q("cc", "spring", STIFFNESS, damper="bc"),
        _q("bc", "damper", DAMPING),
    ),
    "gravity": (
        _q("g", "gravity", GEOMETRY),            # in the load vector F only
    ),
    "mount": (
        _q("dx", "offset dx", GEOMETRY),
        _q("dy", "offset dy", GEOMETRY),
        _q("cc", "spring", STIFFNESS, damper="bc"),
        _q("bc", "damper", DAMPING),
    ),
}

#: Where a bar acts, by the kind of its axle: the twist it resists (CONTRACT.md section 5).
_BAR_WHERE = {"independent": "body roll against its wheels' travels over 2b{index}",
              "solid": "body roll against the beam's roll"}

#: The geometry an element attaches to, owned by another element: ``kind -> (owner kind,
#: fields)``.  A bar has no geometry of its own: its lever arm is its axle's track (the
#: travels' difference over 2 b_j), so b_j is one of the bar's own symbols.  A carried
#: mass needs nothing of its carrier: its position is measured from the carrier's CG, and
#: the carrier's coordinates are its CG's motion.
ATTACHED: dict[str, tuple[str, tuple[str, ...]]] = {"bar": ("axle", ("b",))}


@dataclass(frozen=True)
class SymbolName:
    """How the paper writes a symbol: a base and a subscript (``c``, ``g2`` for c_g2)."""

    base: str
    sub: str = ""

    @property
    def latex(self) -> str:
        """``c_{g2}``; ``M`` without a subscript."""
        return f"{self.base}_{{{self.sub}}}" if self.sub else self.base

    def __str__(self) -> str:
        return self.latex

    @classmethod
    def of(cls, symbol: Any) -> SymbolName | None:
        """The name of `symbol` by :func:`ridecomfort.io.formats.latex_parts` (None: unknown).

        >>> SymbolName.of("ks2").latex, SymbolName.of("mb1").latex
        ('k_{s2}', 'm_{b1}')
        """
        parts = latex_parts(symbol)
        return None if parts is None else cls(*parts)


@dataclass(frozen=True)
class SymbolRole:
    """What one symbol of CONTRACT.md section 6 stands for in a vehicle.

    Attributes
    ----------
    symbol : sympy.Symbol
    element : str
        ``"body"``, ``"axle 3"``, ``"solid axle 2"``, ``"the anti-roll bar of axle 1"``,
        ``"added mass 1 (driver seat)"``, ``"mount 2 of added mass 2 (power unit)"``,
        ``"added mass 2 (driver seat) on added mass 1 (cab)"``.
    role : str
        ``"suspension spring"``, ``"tire"``, ``"spring"``, ``"position eY"``, ...
    kind : {"stiffness", "damping", "inertia", "geometry"}
    note : str
        A remark shown in the symbol list (the reduced model's c_Σ).
    quantity : str
        The field of the parameter table it stands in (``"cg"``).
    owner : tuple
        The element it belongs to, as a step of the induction adds it:
        ``("body", 0)``, ``("axle", number)``, ``("bar", number)`` (the bar of that
        axle), ``("mass", i)`` (a mount's symbols belong to its mass).
    name : SymbolName or None
        How the paper writes it.
    damper : sympy expression or None
        For a stiffness, the damper acting beside it (0 when there is none).
    where : str
        Where the element acts, when its kind does not say it (a solid axle's spring:
        ``"body to beam at y = ±s2"``).
    """

    symbol: Any
    element: str
    role: str
    kind: str
    note: str = ""
    quantity: str = ""
    owner: tuple = ()
    name: SymbolName | None = None
    damper: Any = None
    where: str = ""

    @property
    def source(self) -> str:
        """``"spring cc1 of added mass 1 (driver seat)"``; with `where` in parentheses."""
        return f"{self.role} {self.symbol} of {self.element}" + (
            f" ({self.where})" if self.where else "")


def _records(P: Any, vehicle: Vehicle) -> Iterator[tuple[str, Any, str, tuple, str, str]]:
    """(kind, record, element, owner, index, where) of each record of the parameter table."""
    yield "body", P, "body", ("body", 0), "", ""
    for a, ax in zip(P.axles, vehicle.axles, strict=True):
        j = str(ax.number)
        solid = a.kind == "solid"
        yield ("solid" if solid else "axle"), a, f"{'solid ' * solid}axle {j}", \
            ("axle", ax.number), j, ""
        if a.bar:
            yield "bar", a, f"the anti-roll bar of axle {j}", ("bar", ax.number), j, \
                _BAR_WHERE[a.kind]
    labels = [f"added mass {i} ({am.name})" for i, am in
              enumerate(vehicle.added_masses, start=1)]
    for i, (a, c) in enumerate(zip(P.added, vehicle.carriers, strict=True), start=1):
        element = labels[i - 1] + ("" if c is None else f" on {labels[c]}")
        yield "mass", a, element, ("mass", i), str(i), ""
        for k, mt in enumerate(a.mounts, start=1):
            yield "mount", mt, f"mount {k} of {element}", ("mass", i), f"{i},{k}", ""
    yield "gravity", P, "gravity", ("body", 0), "", ""


def symbol_table(vehicle: Vehicle) -> dict:
    """Every symbol of the vehicle (CONTRACT.md section 6) with its element and role.

    Read from :func:`ridecomfort.derive.parameters.parameters` (symbolic), record
    by record, with :data:`QUANTITIES` saying what each field is.

    Parameters
    ----------
    vehicle : Vehicle

    Returns
    -------
    dict of sympy.Symbol to SymbolRole
        In the order body, axles as listed (each followed by its anti-roll bar), added
        masses (each followed by its mounts).

    Examples
    --------
    >>> from ridecomfort.examples import load_example
    >>> table = symbol_table(load_example("paper-4-wheel"))
    >>> [(str(s), r.element, r.role) for s, r in table.items()][3:5]
    [('a1', 'axle 1', 'position x = a1'), ('b1', 'axle 1', 'half track')]
    """
    from ..derive.parameters import parameters

    P = parameters(vehicle, symbolic=True)
    out: dict = {}
    for kind, record, element, owner, index, where in _records(P, vehicle):
        for q in QUANTITIES[kind]:
            value = getattr(record, q.field, None)
            if value is None or value == 0:
                continue
            note = q.reduced_note if (q.reduced_note is not None and not P.unsprung) else q.note
            damper = None
            if q.kind == STIFFNESS:
                damper = getattr(record, q.damper, 0) if q.damper else 0
                damper = 0 if damper is None else damper
            place = (where or q.where).format(index=index)
            for s in value.free_symbols:
                out[s] = SymbolRole(s, element, q.role.format(value=value), q.kind, note,
                                    q.field, owner, SymbolName.of(s), damper, place)
    return out


def own_symbols(table: Mapping, owner: tuple) -> frozenset:
    """An element's own symbols: those the table gives its owner, and what it attaches to.

    The attached geometry is :data:`ATTACHED` (a bar's: its axle's half track).

    Parameters
    ----------
    table : dict
        From :func:`symbol_table`.
    owner : tuple
        ``("axle", 3)``, ``("bar", 1)``, ``("mass", 2)``.
    """
    own = {s for s, r in table.items() if r.owner == owner}
    attached = ATTACHED.get(owner[0])
    if attached is not None:
        kind, fields = attached
        own |= {s for s, r in table.items()
                if r.owner == (kind, owner[1]) and r.quantity in fields}
    return frozenset(own)


def symbol_names(table: Mapping) -> dict:
    """Symbol -> LaTeX as the paper writes it, from a :func:`symbol_table`."""
    return {s: r.name.latex for s, r in table.items() if r.name is not None}


def damper_for_spring(table: Mapping) -> dict:
    """Each stiffness symbol -> the damper beside it (0 where none): C -> B, Kh -> Bh."""
    return {s: r.damper for s, r in table.items() if r.kind == STIFFNESS}


#: An owner key in words (the element, without its name).
OWNER_WORDS = {"body": "the body", "axle": "axle {index}", "bar": "the anti-roll bar of axle "
               "{index}", "mass": "added mass {index}"}


def owner_label(owner: tuple) -> str:
    """``"axle 3"``, ``"added mass 2"``: an owner key of :class:`SymbolRole` in words."""
    kind, index = owner
    return OWNER_WORDS.get(kind, kind + " {index}").format(index=index)


# -- tracing a term to its element ----------------------------------------------------------


@dataclass(frozen=True)
class Term:
    """One term of an expanded matrix entry and the element it comes from.

    ``rate`` is None when the term holds no rate symbol or more than one (it
    cannot be traced to a single element; never the case for a valid model).
    """

    value: Any
    rate: SymbolRole | None
    geometry: tuple[SymbolRole, ...]

    @property
    def source(self) -> str:
        return self.rate.source if self.rate is not None else "no single element"


def attribute(term: Any, table: Mapping) -> Term:
    """The element a single term (a product) comes from.

    Parameters
    ----------
    term : sympy expression
        One term of an expanded entry, e.g. ``cc2*eY2``.
    table : dict
        From :func:`symbol_table`.
    """
    roles = [table[s] for s in sorted(term.free_symbols, key=str) if s in table]
    rates = [r for r in roles if r.kind in RATE_KINDS]
    geometry = tuple(r for r in roles if r.kind == GEOMETRY)
    return Term(term, rates[0] if len(rates) == 1 else None, geometry)


def terms(value: Any, table: Mapping) -> tuple[Term, ...]:
    """The terms of an entry, expanded, each traced to its element (none for 0)."""
    import sympy

    expanded = sympy.expand(value)
    if expanded == 0:
        return ()
    return tuple(attribute(t, table) for t in sympy.Add.make_args(expanded))


# -- the coordinates, element by element --------------------------------------------------


def _ordinal(k: int) -> str:
    suffix = "th" if 10 <= k % 100 <= 20 else {1: "st", 2: "nd", 3: "rd"}.get(k % 10, "th")
    return f"{k}{suffix}"


@dataclass(frozen=True)
class Coordinate:
    """One generalized coordinate: 0-based index, DOF name, paper block, what it is.

    ``key`` names it by element: ``("a", i, "z")`` for added mass i,
    ``("body", "roll")``, ``("w", number, side)`` for the wheel of the axle
    with that ``number``, ``("x", number, "z" or "roll")`` for a solid axle's beam.
    """

    index: int
    name: str
    block: int
    source: str
    key: tuple = ()


_MOTION = {"z": "bounce", "roll": "roll", "pitch": "pitch"}


def coordinates(vehicle: Vehicle) -> tuple[Coordinate, ...]:
    """The vehicle's DOF in the paper's block order, each with its element (CONTRACT.md §4).

    Examples
    --------
    >>> from ridecomfort.examples import load_example
    >>> [c.key for c in coordinates(load_example("half-car"))][:3]
    [('a', 1, 'z'), ('body', 'z'), ('body', 'pitch')]
    """
    body = ("z", "roll", "pitch") if vehicle.spatial else ("z", "pitch")
    places: list[tuple[int, str, tuple]] = []
    for i, am in enumerate(vehicle.added_masses, start=1):
        kind = "one-point" if am.kind == "one_point" else \
            f"multi-point on {len(am.mounts)} mounts"
        for d in ("z",) if am.kind == "one_point" else body:
            places.append((1, f"added mass {i} ({am.name}), {kind}: {_MOTION[d]}", ("a", i, d)))
    places += [(2, f"main body: {_MOTION[d]}", ("body", d)) for d in body]
    if vehicle.unsprung:
        for j, ax in enumerate(vehicle.axles):
            listed = f"axle {ax.number} (listed {_ordinal(j + 1)})"
            if ax.solid:    # a beam: its bounce and roll (issue 14)
                places += [(3, f"solid {listed}, the beam: {_MOTION[d]}", ("x", ax.number, d))
                           for d in ("z", "roll")]
                continue
            for w in (w for w in vehicle.wheels if w.axle == j):
                side = {"L": "left", "R": "right", "": "the"}[w.side]
                places.append((3, f"{listed}, {side} wheel: bounce", ("w", ax.number, w.side)))
    return tuple(Coordinate(k, name, block, source, key) for k, (name, (block, source, key))
                 in enumerate(zip(vehicle.dof, places, strict=True)))


def input_keys(vehicle: Vehicle) -> tuple[tuple, ...]:
    """The road inputs by element: ``("h", number, side)``, one per wheel, in order."""
    return tuple(("h", vehicle.axles[w.axle].number, w.side) for w in vehicle.wheels)
