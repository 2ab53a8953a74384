"""Where a term of an energy goes: the one statement of the reading rules.

Lagrange's equation ``d/dt(dT/dq') - dT/dq + dPi/dq + dR/dq' = 0`` applied
to the quadratic (and linear) terms of the energies

    T  = 1/2 q'^T M q'
    Pi = 1/2 q^T C q  - q^T Kh h  - q^T F  + (terms in h only)
    R  = 1/2 q'^T B q' - q'^T Bh h' + (terms in h' only)

gives ``M q'' + B q' + C q = F + Kh h + Bh h'``.  A term is classified by
the kinds of its state variables alone (q, q', h, h'), so both algebras (the
sympy path of :mod:`lagrange.engine`, the numeric path of
:mod:`lagrange.numeric`) ask :func:`rule` and act on the answer; the first
per term, the second per block of the Hessian.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cache

from .exceptions import EnergyFormError, KineticEnergyError, NotLinearError

__all__ = ["Q", "QD", "H", "HD", "KIND_NAMES", "Rule", "rule"]

# Kinds of state variable.
Q, QD, H, HD = range(4)
KIND_NAMES = {Q: "q", QD: "q'", H: "h", HD: "h'"}


@dataclass(frozen=True)
class Rule:
    """What to do with a term whose variables are of the given kinds.

    Attributes
    ----------
    action : str
        ``"ignore"`` (does not enter the equations), ``"square"`` (a quadratic
        form 1/2 x^T A x: the coefficient of x_i**2 is A_ii/2, that of x_i x_j
        (i != j) is A_ij), ``"rhs"`` (a coefficient ``-A_ij`` of x_i u_j: x a
        coordinate or rate, u an input or its rate), ``"force"`` (``-F_i`` of
        a term linear in q_i) or ``"error"``.
    target : str
        ``"M"``, ``"C"``, ``"B"``, ``"Kh"``, ``"Bh"`` or ``"F"`` (or "").
    error : type or None
        The exception to raise, with ``message + term``.
    message : str
    """

    action: str
    target: str = ""
    error: type | None = None
    message: str = ""


_IGNORE = Rule("ignore")


@cache
def rule(name: str, kinds: tuple[int, ...]) -> Rule:
    """The rule for a term of energy `name` ("T", "Pi" or "R") in variables of `kinds`.

    `kinds` lists the kind of each state variable of the monomial, sorted,
    repeated for powers (``x1**2*h1`` is ``(Q, Q, H)``); at least one.
    """
    if name == "T":
        if Q in kinds:
            return Rule("error", error=KineticEnergyError,
                        message="T: must not depend on the coordinates q, got term ")
        if QD not in kinds:
            return _IGNORE              # terms in h, h' alone do not enter the equations
        if H in kinds:
            return Rule("error", error=KineticEnergyError,
                        message="T: must not depend on the inputs h, got term ")
        if len(kinds) == 1:
            return Rule("error", error=KineticEnergyError,
                        message="T: must be a quadratic form in the rates q' (a term linear "
                                "in q' is a constant momentum, a slip), got term ")
        if len(kinds) > 2:
            return Rule("error", error=NotLinearError,
                        message="T: must be quadratic in the rates q', got term ")
        if kinds[1] == HD:
            return Rule("error", error=KineticEnergyError,
                        message="T: must not couple q' with h' (the equations would need "
                                "h''), got term ")
        return Rule("square", "M")
    own, inp = (Q, H) if name == "Pi" else (QD, HD)
    other = (QD, HD) if name == "Pi" else (Q, H)
    if own not in kinds:
        return _IGNORE                  # terms in inputs alone do not enter the equations
    if other[0] in kinds or other[1] in kinds:
        what = "velocities q', h'" if name == "Pi" else "coordinates q, h"
        return Rule("error", error=EnergyFormError,
                    message=f"{name}: must not depend on the {what} in a term with "
                            f"{KIND_NAMES[own]}, got term ")
    if len(kinds) == 1:
        if name == "Pi":
            return Rule("force", "F")
        return Rule("error", error=NotLinearError,
                    message="R: a term linear in q' would be a constant force on the "
                            "velocities, which a dissipation function cannot give, got term ")
    if len(kinds) > 2:
        return Rule("error", error=NotLinearError,
                    message=f"{name}: must be quadratic in {KIND_NAMES[own]}, "
                            f"{KIND_NAMES[inp]}, got term ")
    if kinds[1] == own:
        return Rule("square", "C" if name == "Pi" else "B")
    return Rule("rhs", "Kh" if name == "Pi" else "Bh")
