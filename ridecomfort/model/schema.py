"""The vehicle file's schema: every key, its unit, rule and plausible range, declared once.

The keys of each table (``[body]``, ``[[axle]]``, ``[[added_mass]]``,
``[[added_mass.mount]]`` and the top level) are listed in :data:`TABLES`
with the kind of quantity they hold.  A :class:`Quantity` gives the unit
and the plausible range: wide enough for any road vehicle or test rig,
narrow enough that no derived quantity (a wheel rate, a stiffness times a
squared lever, an eigenvalue) overflows or loses every digit.  The reader
(:mod:`ridecomfort.model.reader`) applies them, and the README's and
CONTRACT.md's tables of ranges are written from them (a test compares).
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

__all__ = ["Quantity", "Key", "TABLES", "QUANTITIES", "LIMITS", "GRAVITY"]

MODELS = ("spatial", "plane")
KINDS = ("one_point", "multi_point")
#: Standard gravity, m/s² (ISO 80000-3), the default of the ``gravity`` key.
GRAVITY = 9.80665


@dataclass(frozen=True)
class Quantity:
    """A kind of number in the file: its unit and plausible range.

    Attributes
    ----------
    name : str
        What it is, for the tables of ranges.
    unit : str
    low, high : float
        ``sign == "positive"``: low <= v <= high.  ``"nonneg"``: v == 0 or
        low <= v <= high.  ``"signed"``: |v| <= high (low unused).
    sign : {"positive", "nonneg", "signed"}
    """

    name: str
    unit: str
    low: float
    high: float
    sign: str

    def range_text(self) -> str:
        """The range for people: ``1e-03 to 1e+06 kg``, ``0 or 1e-06 to 1e+08 N s/m``."""
        u = f" {self.unit}" if self.unit else ""
        if self.sign == "signed":
            return f"-{self.high:g} to {self.high:g}{u}"
        if self.sign == "nonneg" and self.low > 0:
            return f"0 or {self.low:g} to {self.high:g}{u}"
        return f"{self.low:g} to {self.high:g}{u}"


MASS = Quantity("mass", "kg", 1e-3, 1e6, "positive")
INERTIA = Quantity("moment of inertia", "kg m²", 1e-6, 1e8, "positive")
POSITION = Quantity("position, offset", "m", 0.0, 100.0, "signed")
HALF_TRACK = Quantity("half track", "m", 1e-3, 10.0, "positive")
STIFFNESS = Quantity("spring, tire stiffness", "N/m", 1e-3, 1e10, "positive")
DAMPING = Quantity("damping", "N s/m", 1e-6, 1e8, "nonneg")
RATIO = Quantity("lever ratio", "", 1e-3, 1e3, "positive")
ACCELERATION = Quantity("gravity", "m/s²", 0.0, 100.0, "nonneg")
ROLL_STIFFNESS = Quantity("anti-roll stiffness", "N m/rad", 1e-3, 1e9, "nonneg")
#: Every kind of number, in the order of the tables of ranges.
QUANTITIES = (MASS, INERTIA, POSITION, HALF_TRACK, STIFFNESS, DAMPING, RATIO, ACCELERATION,
              ROLL_STIFFNESS)
#: The kinds of axle.
AXLE_KINDS = ("independent", "solid")

#: Counts, with their limits: large enough for a road train or a rig, small
#: enough that a typo cannot ask for gigabytes.
LIMITS = {"axle": (2, 100), "added_mass": (0, 100), "mount": (3, 100), "name": (0, 200)}


@dataclass(frozen=True)
class Key:
    """One key of a table: its quantity (None: not a number) and when it is needed.

    Attributes
    ----------
    name : str
    quantity : Quantity or None
    needed : str
        ``"required"``, ``"optional"``, ``"spatial"`` (required in the
        spatial model, ignored in the plane model), ``"spatial optional"``,
        ``"unsprung"`` (required with unsprung masses, ignored without),
        ``"unsprung optional"``, ``"solid"`` (required for a solid axle, an
        error on an independent one).
    default : Any
        The value of an optional key left out (None: see its description).
    doc : str
    """

    name: str
    quantity: Quantity | None
    needed: str
    default: Any = None
    doc: str = ""


#: The keys of every table of the file, with their meaning (CONTRACT.md section 3).
TABLES: Mapping[str, tuple[Key, ...]] = {
    "": (
        Key("name", None, "optional", "vehicle", "free text"),
        Key("model", None, "optional", "spatial",
            "'spatial' (z, roll, pitch) or 'plane' (z, pitch)"),
        Key("unsprung", None, "optional", True, "true: a DOF per wheel; false: the reduced model"),
        Key("gravity", ACCELERATION, "optional", GRAVITY, "g, m/s² (0: no weight)"),
    ),
    "body": (
        Key("mass", MASS, "required", doc="main sprung mass, without the added masses"),
        Key("roll_inertia", INERTIA, "spatial", doc="about x through the CG"),
        Key("pitch_inertia", INERTIA, "required", doc="about y through the CG"),
    ),
    "axle": (
        Key("x", POSITION, "required", doc="ahead of the body CG (negative: behind)"),
        Key("half_track", HALF_TRACK, "spatial", doc="centre plane to each wheel"),
        Key("spring", STIFFNESS, "required", doc="suspension spring c_r per wheel, at its axis"),
        Key("damper", DAMPING, "optional", 0.0, "per wheel, at its axis"),
        Key("lever_ratio", RATIO, "optional", 1.0, "l/L of the paper's Fig. 3b, spring"),
        Key("damper_lever_ratio", RATIO, "optional", None, "l/L for the damper (default: "
            "lever_ratio)"),
        Key("tire", STIFFNESS, "optional", math.inf, "c_g per wheel (required with unsprung "
            "masses; default inf = rigid in the reduced model)"),
        Key("tire_damping", DAMPING, "unsprung optional", 0.0, "per wheel"),
        Key("unsprung_mass", MASS, "unsprung", doc="per wheel (independent axle)"),
        Key("number", None, "optional", None, "the axle's number in symbols (default: its "
            "position in the list)"),
        Key("kind", None, "optional", "independent", "'independent' (a DOF per wheel) or "
            "'solid' (a beam: bounce and roll)"),
        Key("anti_roll", ROLL_STIFFNESS, "spatial optional", 0.0, "anti-roll bar: torsional "
            "rate as seen at the wheels (0: none)"),
        Key("anti_roll_lever_ratio", RATIO, "spatial optional", 1.0, "the bar's lever ratio"),
        Key("axle_mass", MASS, "solid", doc="the whole beam of a solid axle, with its wheels"),
        Key("axle_roll_inertia", INERTIA, "solid", doc="the beam's, about its centre"),
        Key("spring_half_track", HALF_TRACK, "solid", doc="the springs and dampers of a solid "
            "axle at y = ±spring_half_track (its tires at ±half_track)"),
    ),
    "added_mass one_point": (
        Key("name", None, "optional", None, "free text (default 'added mass i')"),
        Key("kind", None, "required", doc="'one_point' or 'multi_point'"),
        Key("mass", MASS, "required"),
        Key("x", POSITION, "required", doc="e_X of its CG from the body CG"),
        Key("y", POSITION, "spatial", doc="e_Y of its CG from the body CG"),
        Key("spring", STIFFNESS, "required", doc="cc_i"),
        Key("damper", DAMPING, "optional", 0.0, "bc_i"),
        Key("on", None, "optional", None, "the name of the added mass that carries it "
            "(default: the body); x, y then from that mass's CG"),
    ),
    "added_mass multi_point": (
        Key("name", None, "optional", None, "free text (default 'added mass i')"),
        Key("kind", None, "required", doc="'one_point' or 'multi_point'"),
        Key("mass", MASS, "required"),
        Key("roll_inertia", INERTIA, "spatial"),
        Key("pitch_inertia", INERTIA, "required"),
        Key("x", POSITION, "required", doc="e_X of its CG from the body CG"),
        Key("y", POSITION, "spatial", doc="e_Y of its CG from the body CG"),
        Key("mount", None, "required",
            doc="[[added_mass.mount]], 3 or more (plane: 2 distinct dx)"),
        Key("on", None, "optional", None, "the name of the added mass that carries it "
            "(default: the body); x, y then from that mass's CG"),
    ),
    "mount": (
        Key("dx", POSITION, "required", doc="from the mass's own CG"),
        Key("dy", POSITION, "spatial", doc="from the mass's own CG"),
        Key("spring", STIFFNESS, "required"),
        Key("damper", DAMPING, "optional", 0.0),
    ),
}
