"""The errors :func:`lagrange.derive` raises.

Every error subclasses :class:`ValueError` (through :class:`LagrangeError`),
so callers can catch either.  A message says where, what was expected and
what arrived, e.g. ``Pi: must be quadratic in the coordinates, got term k*x**4``.
"""

from __future__ import annotations

__all__ = [
    "LagrangeError",
    "CoordinateError",
    "NotLinearError",
    "KineticEnergyError",
    "EnergyFormError",
    "MassMatrixError",
]


class LagrangeError(ValueError):
    """Base class: the system cannot be written as ``M q'' + B q' + C q = Kh h + Bh h'``."""


class CoordinateError(LagrangeError):
    """Bad coordinates: wrong type, repeated, lengths of q and q' (or h and h') differ."""


class NotLinearError(LagrangeError):
    """An energy term gives an equation that is not linear in q'', q', q, h, h'.

    Raised for terms of degree 3 or more (a cubic spring), for non-polynomial
    terms (``cos(q)``: linearise first) and for terms of degree 1 (a constant
    generalized force: write the energies about the static equilibrium).
    """


class KineticEnergyError(LagrangeError):
    """T depends on a coordinate, or couples q' with h' (which would need h'')."""


class EnergyFormError(LagrangeError):
    """Pi has a velocity, or R a coordinate, in a term that enters the equations."""


class MassMatrixError(LagrangeError):
    """M is not symmetric positive definite (for positive parameter values)."""
