"""The results: :class:`LinearEOM` (the equations) and :class:`Recovery` (eliminated coordinates).

Both come out of :func:`lagrange.derive` and :func:`lagrange.linearize`,
with sympy ``ImmutableMatrix`` entries from sympy energies and float
``numpy.ndarray`` entries from the numeric algebra (:mod:`lagrange.algebra`);
the shapes are the same either way.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

__all__ = ["LinearEOM", "Recovery"]


@dataclass(frozen=True)
class Recovery:
    """The coordinates eliminated by static condensation, from the kept ones.

    ``y = Gq q + Gh h + g0``: the massless coordinates y are in static
    equilibrium at every instant, ``C_yq q + C_yy y = F_y + Kh_y h``, so

        Gq = -C_yy^-1 C_yq,    Gh = C_yy^-1 Kh_y,    g0 = C_yy^-1 F_y

    (C, Kh, F of the full system before condensation; in the deviations from
    the expansion point when the equations come from :func:`lagrange.linearize`).
    With y known, the force in an eliminated element follows from its
    deflection: a tire c_g between a massless wheel node y and the road h
    carries ``c_g (y - h)`` (N, positive in compression for an upward y).

    Attributes
    ----------
    y : tuple
        The eliminated coordinates, in the order of ``massless``.
    q, h : tuple
        The kept coordinates and the inputs (as on the :class:`LinearEOM`).
    Gq : ImmutableMatrix or ndarray, shape (len(y), len(q))
    Gh : ImmutableMatrix or ndarray, shape (len(y), len(h))
    g0 : ImmutableMatrix or ndarray, shape (len(y), 1)
        Units of y per unit of q, of h, and units of y.  Symbolic entries in
        the canonical form of :func:`lagrange.condense.canonical`.
    """

    y: tuple
    q: tuple
    h: tuple
    Gq: Any
    Gh: Any
    g0: Any

    def __call__(self, q: Any, h: Any = ()) -> Any:
        """``Gq q + Gh h + g0`` for values (numbers or expressions) of q and h.

        Parameters
        ----------
        q : sequence, length len(self.q)
        h : sequence, length len(self.h), optional (default: all inputs 0)

        Returns
        -------
        ndarray, shape (len(y),), for numeric matrices; ImmutableMatrix, shape
        (len(y), 1), for symbolic ones.
        """
        import numpy as np

        q = list(q)
        h = list(h) if len(h) else [0] * len(self.h)
        if len(q) != len(self.q) or len(h) != len(self.h):
            from .exceptions import CoordinateError

            raise CoordinateError(f"Recovery: {len(self.q)} coordinates and {len(self.h)} "
                                  f"inputs needed, got {len(q)} and {len(h)}")
        if isinstance(self.Gq, np.ndarray):
            return self.Gq @ np.asarray(q, float) + self.Gh @ np.asarray(h, float) + self.g0[:, 0]
        import sympy

        col_q = sympy.Matrix(len(q), 1, q)
        col_h = sympy.Matrix(len(h), 1, h)
        return sympy.ImmutableMatrix(self.Gq * col_q + self.Gh * col_h + self.g0)


@dataclass(frozen=True)
class LinearEOM:
    """Linear equations of motion ``M q'' + B q' + C q = F + Kh h + Bh h'``.

    Attributes
    ----------
    M : ImmutableMatrix or ndarray, shape (n, n)
        Inertia matrix, symmetric positive definite (kg, kg m² in SI).
    B : ImmutableMatrix or ndarray, shape (n, n)
        Damping matrix, symmetric.
    C : ImmutableMatrix or ndarray, shape (n, n)
        Stiffness matrix, symmetric.
    Kh : ImmutableMatrix or ndarray, shape (n, len(h))
        Coefficients of the inputs h on the right-hand side.
    Bh : ImmutableMatrix or ndarray, shape (n, len(h))
        Coefficients of the input rates h' on the right-hand side.
    F : ImmutableMatrix or ndarray, shape (n, 1)
        Constant generalized forces, ``F = -dPi/dq`` at q = 0, h = 0 (the
        expansion point for :func:`lagrange.linearize`); e.g. gravity
        ``Pi = m g z`` gives ``F_z = -m g``.  Zeros when Pi has no linear term.
        The static equilibrium under it is ``q_s = C^-1 F``.
    q, qdot, h, hdot : tuple
        The kept coordinates, inputs and their rates, as given (plain symbols,
        dynamicsymbols and their time derivatives, or numeric variables).
    t : sympy.Symbol or None
        The time variable when dynamicsymbols were given, else None.
    recovery : Recovery or None
        The eliminated massless coordinates as functions of q and h, when
        ``massless`` was given, else None.
    """

    M: Any
    B: Any
    C: Any
    Kh: Any
    Bh: Any
    F: Any
    q: tuple
    qdot: tuple
    h: tuple
    hdot: tuple
    t: Any = None
    recovery: Recovery | None = None

    @property
    def n_dof(self) -> int:
        """Number of (kept) coordinates."""
        return len(self.q)

    def equations(self, *, t: Any = None) -> tuple:
        """The equations of motion, one ``sympy.Eq`` per coordinate, in q's order.

        Row i reads ``sum_j (M_ij q_j'' + B_ij q_j' + C_ij q_j) =
        F_i + sum_k (Kh_ik h_k + Bh_ik h_k')``, written with functions of time.

        Parameters
        ----------
        t : sympy.Symbol, optional
            Time variable for coordinates given as plain symbols (or numeric
            variables): coordinate ``x`` becomes ``Function("x")(t)``.  Default
            ``Symbol("t")``.  Ignored when dynamicsymbols were given.

        Returns
        -------
        tuple of sympy.Eq, length n_dof
        """
        import sympy

        M, B, C, Kh, Bh, F = (sympy.ImmutableMatrix(sympy.Matrix(getattr(self, k)))
                              if not isinstance(getattr(self, k), sympy.MatrixBase)
                              else getattr(self, k) for k in ("M", "B", "C", "Kh", "Bh", "F"))
        if self.t is not None:
            tt = self.t
            qf, hf = list(self.q), list(self.h)
        else:
            tt = sympy.Symbol("t") if t is None else t
            qf = [sympy.Function(str(s))(tt) for s in self.q]
            hf = [sympy.Function(str(s))(tt) for s in self.h]
        qd = [f.diff(tt) for f in qf]
        qdd = [f.diff(tt, 2) for f in qf]
        hd = [f.diff(tt) for f in hf]
        n, nh = self.n_dof, len(hf)
        out = []
        for i in range(n):
            lhs = sympy.Add(*(
                [M[i, j] * qdd[j] for j in range(n) if M[i, j] != 0]
                + [B[i, j] * qd[j] for j in range(n) if B[i, j] != 0]
                + [C[i, j] * qf[j] for j in range(n) if C[i, j] != 0]))
            rhs = sympy.Add(*(
                [F[i, 0]]
                + [Kh[i, k] * hf[k] for k in range(nh) if Kh[i, k] != 0]
                + [Bh[i, k] * hd[k] for k in range(nh) if Bh[i, k] != 0]))
            out.append(sympy.Eq(lhs, rhs, evaluate=False))
        return tuple(out)
