"""The errors :func:`lagrange.derive` and :func:`lagrange.linearize` raise.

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
    "MasslessError",
    "NotSmoothError",
    "InvalidNumberError",
]


class LagrangeError(ValueError):
    """Base class: the system cannot be written as ``M q'' + B q' + C q = F + Kh h + Bh h'``."""


class CoordinateError(LagrangeError):
    """Bad coordinates: wrong type, repeated, lengths of q and q' (or h and h') differ."""


class NotLinearError(LagrangeError):
    """An energy term gives an equation that is not linear in q'', q', q, h, h'.

    Raised by :func:`lagrange.derive` for terms of degree 3 or more (a cubic
    spring) and for non-polynomial terms (``cos(q)``: use
    :func:`lagrange.linearize`), and by both for a term of R linear in the
    rates (a constant velocity force, which a dissipation function cannot give).
    """


class KineticEnergyError(LagrangeError):
    """T depends on a coordinate, couples q' with h' (which would need h''), or is linear in q'."""


class EnergyFormError(LagrangeError):
    """Pi has a velocity, or R a coordinate, in a term that enters the equations."""


class MassMatrixError(LagrangeError):
    """M is not symmetric positive definite (for positive parameter values)."""


class MasslessError(LagrangeError):
    """A coordinate declared massless has inertia, damping, or a singular stiffness block."""


class NotSmoothError(LagrangeError):
    """linearize: an energy is not twice differentiable, or not real, at the point."""


class InvalidNumberError(LagrangeError):
    """An energy holds nan, an infinity, a complex number, or a float that overflows."""
