"""The linear system M q'' + B q' + C q = F + Kh h + Bh h' (C-1)."""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field, replace
from typing import Any

import numpy as np

from ..io.names import MATRIX_NAMES

__all__ = ["LinearSystem", "BLOCK_INDEX_NAMES"]

#: The paper's submatrix indices: 1 added masses, 2 main body, 3 wheels.
BLOCK_INDEX_NAMES = {1: "added masses", 2: "body", 3: "wheels"}

_MATRICES = MATRIX_NAMES


@dataclass(frozen=True, eq=False)
class LinearSystem:
    """Coefficient matrices of ``M q'' + B q' + C q = F + Kh h + Bh h'``.

    Parameters
    ----------
    M : ndarray or sympy.ImmutableMatrix, shape (n_dof, n_dof), kg and kg m²
        Inertia matrix.
    B : ndarray or sympy.ImmutableMatrix, shape (n_dof, n_dof), N s/m, N m s/rad
        Damping matrix.
    C : ndarray or sympy.ImmutableMatrix, shape (n_dof, n_dof), N/m, N m/rad
        Stiffness matrix.
    Kh : ndarray or sympy.ImmutableMatrix, shape (n_dof, n_inputs), N/m
        Coefficients of the road heights h.
    Bh : ndarray or sympy.ImmutableMatrix, shape (n_dof, n_inputs), N s/m
        Coefficients of the road height rates h'.
    dof : tuple of str
        Names of the generalized coordinates, CONTRACT.md section 4 order.
    inputs : tuple of str
        Names of the road inputs (``h1L``, ``h1R``, ...).
    n, p, m : int
        Block sizes: added-mass DOF, body DOF, wheel DOF (paper, eq. 4).
    method : str
        ``"formal"`` (block assembly) or ``"lagrange"`` (energy derivation).
    values : dict of sympy.Symbol to float
        The vehicle's number for each symbol (symbolic systems).
    vehicle : Vehicle or None
        The description the system was built from: the axle positions and
        wheel sides that road inputs need (wheelbase delay, tracks).
    F : ndarray, shape (n_dof,), or sympy.ImmutableMatrix, shape (n_dof, 1); N, N m
        The constant load: the weights (gravity).  Zeros when not given.
        The responses are motions about the static equilibrium ``C q_s = F``
        (:mod:`ridecomfort.dynamics.static`), so only the static state uses it.
    definitions : dict of sympy.Symbol to sympy expression
        A formal system's symbols in the description's symbols (the paper's
        formulas: ``c1 = cr1*i1**2``), :mod:`ridecomfort.derive.parameters`.
    """

    M: Any
    B: Any
    C: Any
    Kh: Any
    Bh: Any
    dof: tuple[str, ...]
    inputs: tuple[str, ...]
    n: int
    p: int
    m: int
    method: str = "formal"
    values: Mapping[Any, float] = field(default_factory=dict, repr=False)
    vehicle: Any = field(default=None, repr=False)
    F: Any = None
    definitions: Mapping[Any, Any] = field(default_factory=dict, repr=False)

    def __post_init__(self):
        if self.F is None:
            n = len(self.dof)
            if isinstance(self.M, np.ndarray):
                zero = np.zeros(n)
            else:
                import sympy

                zero = sympy.zeros(n, 1).as_immutable()
            object.__setattr__(self, "F", zero)

    @property
    def n_dof(self) -> int:
        """Number of generalized coordinates, n + p + m."""
        return self.n + self.p + self.m

    @property
    def symbolic(self) -> bool:
        """True when the entries are sympy expressions."""
        return not isinstance(self.M, np.ndarray)

    def matrix(self, name: str):
        """The matrix called `name` (``"M"``, ``"B"``, ``"C"``, ``"Kh"``, ``"Bh"``, ``"F"``).

        ``"F"`` gives the load vector as a one-column matrix, shape (n_dof, 1).
        """
        if name == "F":
            return self.F.reshape(-1, 1) if isinstance(self.F, np.ndarray) else self.F
        if name not in _MATRICES:
            from ..exceptions import InputError

            raise InputError(f"matrix: expected one of {', '.join(_MATRICES)} or F, got "
                             f"{name!r}")
        return getattr(self, name)

    def block_index(self, i: int) -> int:
        """Paper block index (1, 2 or 3) of coordinate `i` (0-based)."""
        if not 0 <= i < self.n_dof:
            from ..exceptions import OutOfRangeError

            raise OutOfRangeError(f"block_index: coordinate index must be 0..{self.n_dof - 1}, "
                                  f"got {i}")
        if i < self.n:
            return 1
        return 2 if i < self.n + self.p else 3

    def block_slice(self, k: int) -> slice:
        """Rows (or columns) of paper block `k` (1, 2 or 3)."""
        bounds = {1: (0, self.n), 2: (self.n, self.n + self.p), 3: (self.n + self.p, self.n_dof)}
        lo, hi = bounds[k]
        return slice(lo, hi)

    def block_name(self, matrix: str, row: int, col: int) -> str:
        """The paper's name of the submatrix holding an entry.

        ``C`` entries lie in ``c11`` ... ``c33`` (paper eq. 4), ``M`` in
        ``m11`` ... (eq. 10), ``B`` in ``b11`` ...; the road matrices and the
        load vector are split by row block only: ``kh2``, ``kh3``, ``bh2``,
        ``bh3``, ``f1``, ``f2``, ``f3``.
        """
        i = self.block_index(row)
        if matrix in ("Kh", "Bh", "F"):
            return f"{matrix.lower()}{i}"
        return f"{matrix.lower()}{i}{self.block_index(col)}"

    def block(self, name: str):
        """A submatrix by the paper's name, e.g. ``system.block("c22")``, ``"kh3"``, ``"f2"``."""
        key = name.lower()
        if len(key) == 2 and key[0] == "f" and key[1] in "123":
            return self.matrix("F")[self.block_slice(int(key[1])), :]
        if key[:2] in ("kh", "bh") and len(key) == 3:
            return getattr(self, key[:2].capitalize())[self.block_slice(int(key[2])), :]
        if len(key) == 3 and key[0] in "mbc" and key[1] in "123" and key[2] in "123":
            mat = self.matrix(key[0].upper())
            return mat[self.block_slice(int(key[1])), self.block_slice(int(key[2]))]
        from ..exceptions import UnknownNameError

        raise UnknownNameError(f"block: expected a name like 'c22', 'm11', 'kh3' or 'f2', got "
                               f"{name!r}")

    def numeric(self, values: Mapping[Any, float] | None = None) -> LinearSystem:
        """This system with numbers in place of symbols.

        Parameters
        ----------
        values : mapping of sympy.Symbol (or its name) to float, optional
            Defaults to the vehicle's own values recorded at assembly.
        """
        if not self.symbolic:
            return self
        import sympy

        vals = dict(self.values if values is None else values)
        subs = {(sympy.Symbol(k) if isinstance(k, str) else k): float(v) for k, v in vals.items()}
        out = {}
        for name in (*_MATRICES, "F"):
            mat = getattr(self, name)
            f = sympy.lambdify(list(subs), mat, modules="numpy")
            arr = np.asarray(f(*subs.values()), dtype=float).reshape(mat.shape)
            out[name] = arr.reshape(-1) if name == "F" else arr
        return replace(self, **out, values={}, definitions={})

    def _repr_latex_(self) -> str:
        """M, B, C, Kh, Bh as one ``$$ ... $$`` display (Jupyter, nbconvert)."""
        from ..io.formats import system_latex_display

        return system_latex_display(self)

    def _repr_html_(self) -> str:
        """HTML tables with DOF names and the block rules n | p | m (Jupyter)."""
        from ..io.formats import system_html

        return system_html(self)
