"""The paper's state form ``y' + L y = Y`` (paper eq. 3, CONTRACT.md section 7).

With the state ``y = [q'; q]`` the second-order equations

    M q'' + B q' + C q = F(t),    F = Kh h + Bh h'                 (C-1)

become the first-order system

    y' + L y = Y,    L = [[M^-1 B, M^-1 C], [-E, 0]],    Y = [M^-1 F; 0]

(``E`` the identity).  The road heights ``h`` and their rates ``h'`` enter
as two separate inputs, ``Y = Gh h + Ghd h'`` with ``Gh = [M^-1 Kh; 0]`` and
``Ghd = [M^-1 Bh; 0]``: a profile fixes both, but a state-space user must
supply both (``h' = v dh/ds``, CONTRACT.md section 8).

This is the one state form of the package: the poles (:attr:`StateForm.poles`)
serve the modes and the comfort report's settling time, and the time
response uses the same equations in a shifted state without h' in the input
(:meth:`StateForm.rate_free`, :class:`RateFreeForm`, which says why).

:func:`to_statespace` gives the same system as :class:`scipy.signal.StateSpace`
(and :func:`to_control` as python-control's ``control.StateSpace``, with the
names of the states, inputs and outputs)
``x' = A x + B u``, ``z = C x + D u`` with ``A = -L``, ``u = [h; h']`` and the
outputs the caller chooses: DOF displacements (``"body.z"``), velocities
(``"body.z:vel"``), accelerations (``"body.z:acc"``), any channel name of
:mod:`ridecomfort.dynamics.channels` (``"w1L:travel"``, ``"body@x=1.2,y=0.4:acc"``), or
any object with its linear-map attributes ``Cq, Cv, Ca, Dh, Dhd``.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from functools import cached_property
from typing import Any

import numpy as np

from ..exceptions import InputError
from ..model.system import LinearSystem

__all__ = ["StateForm", "RateFreeForm", "state_form", "to_statespace", "to_control",
           "output_map"]

#: Output groups: every DOF's displacement, velocity or acceleration.
_GROUPS = {"displacement": "", "velocity": "vel", "acceleration": "acc"}


@dataclass(frozen=True, eq=False)
class StateForm:
    """The paper's eq. (3): ``y' + L y = Gh h + Ghd h'`` with ``y = [q'; q]``.

    Attributes
    ----------
    L : ndarray, shape (2 n_dof, 2 n_dof), 1/s and 1/s²
        ``[[M^-1 B, M^-1 C], [-E, 0]]``.
    Gh : ndarray, shape (2 n_dof, n_inputs), 1/s² (per m of road height)
        ``[M^-1 Kh; 0]``, the coefficient of the road heights h in Y.
    Ghd : ndarray, shape (2 n_dof, n_inputs), 1/s (per m/s of road rate)
        ``[M^-1 Bh; 0]``, the coefficient of the road rates h' in Y.
    dof : tuple of str
        Coordinate names; the state is ``[q'; q]`` in this order.
    inputs : tuple of str
        Road input names (``h1L``, ...).
    """

    L: np.ndarray
    Gh: np.ndarray
    Ghd: np.ndarray
    dof: tuple[str, ...]
    inputs: tuple[str, ...]

    @property
    def n_dof(self) -> int:
        return len(self.dof)

    @property
    def states(self) -> tuple[str, ...]:
        """State names: ``<dof>:vel`` for the first half, then ``<dof>``."""
        return tuple(f"{d}:vel" for d in self.dof) + tuple(self.dof)

    @property
    def input_names(self) -> tuple[str, ...]:
        """Names of the state-space input ``u = [h; h']``: ``h1L`` ..., ``h1L:rate`` ..."""
        return tuple(self.inputs) + tuple(f"{h}:rate" for h in self.inputs)

    @property
    def A(self) -> np.ndarray:
        """``-L``: the system matrix of ``y' = A y + Gh h + Ghd h'``."""
        return -self.L

    def rhs(self, y: np.ndarray, h: np.ndarray, hdot: np.ndarray) -> np.ndarray:
        """``y' = Y - L y`` for one state (or states as columns).

        Parameters
        ----------
        y : ndarray, shape (2 n_dof,) or (2 n_dof, k)
        h, hdot : ndarray, shape (n_inputs,) or (n_inputs, k), m and m/s
        """
        return self.Gh @ h + self.Ghd @ hdot - self.L @ y

    @cached_property
    def poles(self) -> np.ndarray:
        """The eigenvalues of ``-L`` (paper eq. 3, CONTRACT.md section 7), 1/s, complex.

        The poles of the system: :func:`ridecomfort.dynamics.modes.modes`
        takes its damped modes from them (with the eigenvectors), the
        comfort report its settling time (the slowest ``-Re``).  Shape
        (2 n_dof,), in LAPACK's order.
        """
        return np.linalg.eigvals(self.A)

    def rate_free(self) -> RateFreeForm:
        """The same equations with the road rate h' moved out of the input (for simulation).

        Returns
        -------
        RateFreeForm
            ``x' = A x + E h`` in ``x = y - Ghd h``.
        """
        return RateFreeForm(A=self.A, E=self.Gh - self.L @ self.Ghd, shift=self.Ghd)


@dataclass(frozen=True, eq=False)
class RateFreeForm:
    """Eq. (3) in a shifted state without h' in the input: ``x' = A x + E h``.

    With ``x = y - Ghd h`` (``y = [q'; q]`` of :class:`StateForm`), the
    input rate cancels: ``x' = y' - Ghd h' = -L y + Gh h = -L x + (Gh - L Ghd) h``,
    so

        A = -L,    E = Gh - L Ghd = [M^-1 (Kh - B M^-1 Bh); M^-1 Bh],
        x = [q' - M^-1 Bh h; q].

    The matrix is the paper's own (same poles); only the state is shifted.
    Why a time response wants this form: the road enters through its
    height alone, so h(t) need only be continuous (a measured profile
    interpolated linearly has a slope that jumps, which in eq. (3) is a
    jump of the forcing ``Ghd h'``), the exact discretisation of
    :mod:`ridecomfort.dynamics.simulate` holds one polynomial of h between
    samples instead of h and a separate h', and a Runge-Kutta solver sees a
    continuous right-hand side.  Back: ``y = x + Ghd h``, and
    ``q'' = A[:n] x + E[:n] h + M^-1 Bh h'`` (the upper half of ``x'`` plus
    the shift's rate).

    Attributes
    ----------
    A : ndarray, shape (2 n_dof, 2 n_dof), 1/s and 1/s²
        ``-L``.
    E : ndarray, shape (2 n_dof, n_inputs)
        ``Gh - L Ghd``.
    shift : ndarray, shape (2 n_dof, n_inputs), 1/s
        ``Ghd = [M^-1 Bh; 0]``: ``x = y - shift h``.
    """

    A: np.ndarray
    E: np.ndarray
    shift: np.ndarray

    @property
    def n_dof(self) -> int:
        return self.A.shape[0] // 2


def _numeric(system: LinearSystem) -> LinearSystem:
    if system.symbolic:
        system = system.numeric()
    return system


def state_form(system: LinearSystem) -> StateForm:
    """The paper's eq. (3) for a linear system.

    Parameters
    ----------
    system : LinearSystem
        Numeric, or symbolic with recorded values (made numeric first).

    Returns
    -------
    StateForm
        ``L = [[M^-1 B, M^-1 C], [-E, 0]]``, ``Gh = [M^-1 Kh; 0]``,
        ``Ghd = [M^-1 Bh; 0]``.
    """
    system = _numeric(system)
    M = np.asarray(system.M, dtype=float)
    n_dof = M.shape[0]
    n_in = np.asarray(system.Kh).shape[1]
    try:
        minv = np.linalg.solve(M, np.hstack([system.B, system.C, system.Kh, system.Bh]))
    except np.linalg.LinAlgError:
        raise InputError("state form: the inertia matrix M must be invertible, got a "
                         "singular M") from None
    mib, mic = minv[:, :n_dof], minv[:, n_dof:2 * n_dof]
    mik, mibh = minv[:, 2 * n_dof:2 * n_dof + n_in], minv[:, 2 * n_dof + n_in:]
    eye, zero = np.eye(n_dof), np.zeros((n_dof, n_dof))
    L = np.block([[mib, mic], [-eye, zero]])
    zin = np.zeros((n_dof, n_in))
    return StateForm(L=L, Gh=np.vstack([mik, zin]), Ghd=np.vstack([mibh, zin]),
                     dof=tuple(system.dof), inputs=tuple(system.inputs))


def _is_channel(obj: Any) -> bool:
    return all(hasattr(obj, a) for a in ("Cq", "Cv", "Ca", "Dh", "Dhd"))


def _expand_outputs(dof: Sequence[str], outputs: Any) -> list[Any]:
    from .channels import Channel

    if isinstance(outputs, str | Channel) or _is_channel(outputs):
        outputs = [outputs]
    out: list[Any] = []
    for item in outputs:
        if isinstance(item, str) and item in _GROUPS:
            suffix = _GROUPS[item]
            out += [f"{d}:{suffix}" if suffix else d for d in dof]
        else:
            out.append(item)
    if not out:
        raise InputError("outputs: must name at least one output, got none")
    return out


def output_map(system: LinearSystem, outputs: Any = "displacement", *, vehicle=None):
    """The outputs as linear maps ``z = Cq q + Cv q' + Ca q'' + Dh h + Dhd h'``.

    Parameters
    ----------
    system : LinearSystem
        Numeric.
    outputs : str, Channel, channel matrices, or a sequence of them
        :class:`~ridecomfort.dynamics.channels.Channel` values or their
        names (:mod:`ridecomfort.dynamics.channels`): ``"body.z"``
        (displacement, m or rad), ``"body.z:vel"``, ``"body.z:acc"``,
        ``"body@x=1.2,y=0.4:acc"``, ``"w1L:travel"``, ``"w1L:tire_force"``;
        the groups ``"displacement"``, ``"velocity"``, ``"acceleration"`` for
        every DOF; or a channel object with arrays ``Cq, Cv, Ca`` (shape
        (n_dof,) or (k, n_dof)) and ``Dh, Dhd`` (shape (n_inputs,) or
        (k, n_inputs)), optionally ``names`` (or ``name``) and ``units``, such
        as a :class:`ridecomfort.dynamics.channels.ChannelMatrices`.
    vehicle : Vehicle, optional
        Wheel positions for the wheel channels (else read from the matrices).

    Returns
    -------
    ridecomfort.dynamics.channels.ChannelMatrices
        All outputs stacked, in the order given.
    """
    from .channels import Channel, ChannelMatrices, channel_matrices

    dof = tuple(system.dof)
    n_dof, n_in = len(dof), len(system.inputs)
    names: list[str] = []
    units: list[str] = []
    rows: list[tuple[np.ndarray, ...]] = []
    items = _expand_outputs(dof, outputs)
    k = 0
    while k < len(items):
        item = items[k]
        if isinstance(item, str | Channel):  # a run of channels, resolved together
            run = []
            while k < len(items) and isinstance(items[k], str | Channel):
                run.append(items[k])
                k += 1
            item = channel_matrices(system, vehicle, run)
        elif _is_channel(item):
            k += 1
        else:
            raise InputError(f"outputs: expected a channel name or a channel (a Channel, or "
                             f"channel matrices), got {item!r}")
        mats = [np.atleast_2d(np.asarray(getattr(item, a), dtype=float))
                for a in ("Cq", "Cv", "Ca", "Dh", "Dhd")]
        count = mats[0].shape[0]
        shapes = [(count, n_dof)] * 3 + [(count, n_in)] * 2
        for a, mat, shape in zip(("Cq", "Cv", "Ca", "Dh", "Dhd"), mats, shapes, strict=True):
            if mat.shape != shape:
                raise InputError(f"outputs: channel {a} must have shape {shape}, "
                                 f"got {mat.shape}")
        rows.append(tuple(mats))
        label = getattr(item, "names", None) or getattr(item, "name", None)
        if isinstance(label, str):
            label = [label] if count == 1 else [f"{label}[{i}]" for i in range(count)]
        names += list(label) if label else [f"channel{len(names) + i}" for i in range(count)]
        unit = getattr(item, "units", None)
        units += list(unit) if unit is not None and len(unit) == count else [""] * count
    Cq, Cv, Ca, Dh, Dhd = (np.vstack([r[i] for r in rows]) for i in range(5))
    return ChannelMatrices(tuple(names), tuple(units), Cq, Cv, Ca, Dh, Dhd)


def _statespace_matrices(system: LinearSystem, outputs: Any, vehicle) -> tuple:
    """A, Bu, Cz, Dz of :func:`to_statespace`, and the state, input and output names."""
    system = _numeric(system)
    sf = state_form(system)
    n_dof = sf.n_dof
    out = output_map(system, outputs, vehicle=vehicle)
    Cq, Cv, Ca, Dh, Dhd = out.Cq, out.Cv, out.Ca, out.Dh, out.Dhd
    A = sf.A
    Bu = np.hstack([sf.Gh, sf.Ghd])
    # q'' = A[:n] y + Gh[:n] h + Ghd[:n] h'
    Cz = np.hstack([Cv, Cq]) + Ca @ A[:n_dof]
    Dz = np.hstack([Dh, Dhd]) + Ca @ Bu[:n_dof]
    return A, Bu, Cz, Dz, sf.states, sf.input_names, tuple(out.names)


def to_statespace(system: LinearSystem, outputs: Any = "displacement", *, vehicle=None):
    """The system as :class:`scipy.signal.StateSpace` with chosen outputs.

    ``x' = A x + Bu u``, ``z = Cz x + Dz u`` with the state ``x = y = [q'; q]``,
    ``A = -L`` (paper eq. 3) and the input ``u = [h; h']`` (``2 n_inputs``
    entries: the road heights, then their rates).  Accelerations use
    ``q'' = M^-1 (Kh h + Bh h' - B q' - C q)``, so they have a direct
    feed-through ``Dz``.

    Parameters
    ----------
    system : LinearSystem
    outputs : str, channel or sequence, optional
        As :func:`output_map`; default every DOF displacement.
    vehicle : Vehicle, optional
        For wheel channels, as :func:`output_map`.

    Returns
    -------
    scipy.signal.StateSpace
        Continuous-time.  scipy's class has no names; they are attached as
        the attributes ``state_names`` (:attr:`StateForm.states`:
        ``body.z:vel``, ..., ``body.z``, ...), ``input_names``
        (:attr:`StateForm.input_names`: ``h1L``, ..., ``h1L:rate``, ...) and
        ``output_names`` (``output_map(system, outputs).names``).

    See Also
    --------
    to_control : the same system as a python-control ``StateSpace``, names included.
    """
    from scipy.signal import StateSpace

    A, Bu, Cz, Dz, states, inputs, names = _statespace_matrices(system, outputs, vehicle)
    ss = StateSpace(A, Bu, Cz, Dz)
    ss.state_names, ss.input_names, ss.output_names = states, inputs, names
    return ss


def to_control(system: LinearSystem, outputs: Any = "displacement", *, vehicle=None,
               name: str | None = None):
    """The system as a python-control ``StateSpace``, with state, input and output names.

    The matrices of :func:`to_statespace`; python-control (``pip install
    control``, an optional dependency) keeps the names: states ``body_z:vel``,
    ..., ``body_z``, ...; inputs ``h1L``, ..., ``h1L:rate``, ...; outputs the
    channel names.  python-control reserves ``.`` for the signals of
    subsystems, so every ``.`` of a name is written ``_`` there
    (``body.z:acc`` is ``body_z:acc``, ``body@x=1.2:acc`` is
    ``body@x=1_2:acc``).

    Parameters
    ----------
    system, outputs, vehicle
        As :func:`to_statespace`.
    name : str, optional
        The system's name in python-control (default the vehicle's name, if
        the system has one).

    Returns
    -------
    control.StateSpace

    Raises
    ------
    InputError
        python-control is not installed.
    """
    try:
        import control
    except ImportError:
        raise InputError("to_control: needs python-control, which is not installed "
                         "(pip install control)") from None
    A, Bu, Cz, Dz, states, inputs, names = _statespace_matrices(system, outputs, vehicle)
    if name is None:
        name = getattr(getattr(system, "vehicle", None), "name", None) or None
    options = {"name": name} if name else {}
    def label(names):
        return [n.replace(".", "_") for n in names]

    return control.ss(A, Bu, Cz, Dz, states=label(states), inputs=label(inputs),
                      outputs=label(names), **options)
