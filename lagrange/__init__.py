"""lagrange: linear equations of motion from the energies, by Lagrange's equation.

A vehicle-agnostic engine: hand :func:`derive` the kinetic energy T, the
potential energy Pi and the Rayleigh function R of any linear
mass-spring-damper system (sympy expressions) with its coordinates, and it
returns ``M q'' + B q' + C q = Kh h + Bh h'`` as a :class:`LinearEOM`.
"""

from .engine import LinearEOM, derive
from .exceptions import (
    CoordinateError,
    EnergyFormError,
    KineticEnergyError,
    LagrangeError,
    MassMatrixError,
    NotLinearError,
)

__all__ = [
    "CoordinateError",
    "EnergyFormError",
    "KineticEnergyError",
    "LagrangeError",
    "LinearEOM",
    "MassMatrixError",
    "NotLinearError",
    "derive",
]
