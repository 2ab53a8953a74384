"""The errors ridecomfort raises.

Every error subclasses a built-in one, so callers can catch either.  A message
says where, what was expected and what arrived, e.g.
``axle[2].tire: must be > 0, got -3.0``.  The command line turns these into a
single line on stderr and exit status 2.
"""

from __future__ import annotations

__all__ = [
    "RideComfortError",
    "VehicleSpecError",
    "InputError",
    "FormulaError",
    "UnknownNameError",
    "ComputationError",
    "OutOfRangeError",
    "RideComfortWarning",
    "LiftOffWarning",
]


class RideComfortError(Exception):
    """Base class of the errors ridecomfort raises (bad input, or a computation that failed)."""


class VehicleSpecError(RideComfortError, ValueError):
    """A vehicle description breaks a rule of CONTRACT.md section 3.

    Parameters
    ----------
    problems : str or sequence of str
        One message per problem, each starting with the key's path
        (``axle[2].tire: must be > 0, got -3.0``).  All problems found in one
        description are reported together.
    """

    def __init__(self, problems):
        if isinstance(problems, str):
            problems = [problems]
        self.problems = tuple(problems)
        super().__init__("\n".join(self.problems))


class InputError(RideComfortError, ValueError):
    """A bad argument: a road, a speed, a file of matrices, an option value."""


class FormulaError(InputError):
    """A formula string that the restricted grammar does not accept."""


class OutOfRangeError(InputError, IndexError):
    """An index outside its range (a coordinate number of a system); also an IndexError."""


class UnknownNameError(InputError, KeyError):
    """A name that is not there: a submatrix that is zero for this vehicle, a matrix not given.

    Also a :class:`KeyError`, as a failed lookup by name is; its message is
    the package's ``where: rule, got value`` (not quoted, as a plain KeyError's is).
    """

    __str__ = Exception.__str__


class ComputationError(RideComfortError, RuntimeError):
    """A computation that failed on input that was valid: not the caller's mistake.

    A singular dynamic stiffness at a frequency of a frequency response, an
    ODE solver that stops, an integral that does not converge.  The message
    says where and what failed (``frequency response: C - w^2 M + i w B is
    singular at ...``).  The command line prints it on one line, asking for a
    report, and exits with status 1.
    """


class RideComfortWarning(UserWarning):
    """Base class of the warnings ridecomfort issues for recoverable conditions."""


class LiftOffWarning(RideComfortWarning):
    """A wheel's total tire force goes below zero: the linear model holds it on the road."""
