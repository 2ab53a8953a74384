"""lagrange: linear equations of motion from the energies, by Lagrange's equation.

A vehicle-agnostic engine: hand :func:`derive` the kinetic energy T, the
potential energy Pi and the Rayleigh function R of any linear
mass-spring-damper system with its coordinates, and it returns
``M q'' + B q' + C q = F + Kh h + Bh h'`` as a :class:`LinearEOM`;
:func:`linearize` does the same for smooth nonlinear energies (exact
kinematics) about a point.  Massless coordinates are eliminated by static
condensation (``massless=``, :class:`Recovery`).

The energies are sympy expressions (matrices in symbols or numbers) or
expressions of the numeric algebra :data:`NUMERIC` (float ndarrays, no
sympy, for speed); an energy writer can serve both through the
:class:`Algebra` namespace (:mod:`lagrange.algebra`).  ``import lagrange``
does not import sympy.
"""

from .algebra import NUMERIC, SYMBOLIC, Algebra, NumericAlgebra, SymbolicAlgebra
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
from .jet import Jet, Variable

__all__ = [
    "NUMERIC",
    "SYMBOLIC",
    "Algebra",
    "CoordinateError",
    "EnergyFormError",
    "InvalidNumberError",
    "Jet",
    "KineticEnergyError",
    "LagrangeError",
    "LinearEOM",
    "MassMatrixError",
    "MasslessError",
    "NotLinearError",
    "NotSmoothError",
    "NumericAlgebra",
    "Recovery",
    "SymbolicAlgebra",
    "Variable",
    "derive",
    "linearize",
]
