"""lagrange: linear equations of motion from the energies, by Lagrange's equation.

A vehicle-agnostic engine: hand :func:`derive` the kinetic energy T, the
potential energy Pi and the Rayleigh function R of any linear
mass-spring-damper system with its coordinates, and it returns
``M q'' + B q' + C q = F + Kh h + Bh h'`` as a :class:`LinearEOM`;
:func:`linearize` does the same for smooth nonlinear energies (exact
kinematics) about a point.  Massless coordinates are eliminated by static
condensation (``massless=``, :class:`Recovery`).

The energies are sympy expressions (matrices in symbols or numbers).
``import lagrange`` does not import sympy.
"""

from .engine import derive, linearize
from .eom import LinearEOM, Recovery
from .exceptions import (
    CoordinateError,
    EnergyFormError,
    InvalidNumberError,
    KineticEnergyError,
    LagrangeError,
    MasslessError,
    MassMatrixError,
    NotLinearError,
    NotSmoothError,
)

__all__ = [
    "CoordinateError",
    "EnergyFormError",
    "InvalidNumberError",
    "KineticEnergyError",
    "LagrangeError",
    "LinearEOM",
    "MassMatrixError",
    "MasslessError",
    "NotLinearError",
    "NotSmoothError",
    "Recovery",
    "derive",
    "linearize",
]
