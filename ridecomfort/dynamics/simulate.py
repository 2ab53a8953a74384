"""Time response of ``M q'' + B q' + C q = Kh h + Bh h'`` to a road at constant speed.

The road heights under the wheels, h(t), come from :func:`ridecomfort.road.wheel_inputs`
(wheelbase delay of CONTRACT.md section 8).  The equations are the paper's
state form (eq. 3, :func:`ridecomfort.dynamics.statespace.state_form`) in
the shifted state ``x = [u; q]``, ``u = q' - M^-1 Bh h``
(:meth:`~ridecomfort.dynamics.statespace.StateForm.rate_free`), which removes
h' from the right-hand side (h need only be continuous):

    u' = -M^-1 B u - M^-1 C q + M^-1 (Kh - B M^-1 Bh) h
    q' = u + M^-1 Bh h

that is ``x' = A x + E h`` with ``A = -L``.  Methods:

``exact`` (default)
    Exact discretisation of this linear time-invariant system for the input
    interpolated between samples by the cubic Hermite polynomial that matches
    h and h' = v dh/ds at both ends (a third-order hold):
    ``x[k+1] = Phi x[k] + G0 c0 + G1 c1 + G2 c2 + G3 c3`` with
    ``h(t_k + s dt) = c0 + c1 s + c2 s²/2 + c3 s³/6`` on 0 <= s <= 1,
    ``Phi = e^(A dt)`` and the ``Gj`` from one matrix exponential of the
    augmented matrix ``[[A dt, E dt, 0, 0, 0], [0, 0, I, 0, 0], [0, 0, 0, I, 0],
    [0, 0, 0, 0, I], [0, 0, 0, 0, 0]]`` (the hold-equivalent construction of
    Franklin, Powell and Workman, Digital Control of Dynamic Systems, 3rd ed.,
    1998, sec. 6.3, one polynomial order further).  Exact for a piecewise-cubic
    road, such as the half-cosine transitions between samples to O(dt⁴); where
    the road's slope jumps (a linearly interpolated measured profile), O(dt²)
    near the kink.  Where the road under every wheel keeps one height (level
    road around a bump, the plateau after a ramp) the response relaxes freely
    to the equilibrium and is filled by powers of ``Phi`` (doubling) instead
    of sample by sample.
``rk45``, ``dop853``
    Runge-Kutta (the paper's method) through :func:`scipy.integrate.solve_ivp`
    on the exact continuous h(t), tight tolerances, steps no longer than dt,
    dense output at the sample times.

Sampling.  The exact method is exact for the held input, so what limits dt is
the road: a cubic through h and h' at both ends of an interval holds a sine
of k samples per period to ``(2 pi/k)^4/384`` of its amplitude, and a bump
shorter than one sample interval is missed altogether.
:func:`check_sampling` refuses a dt for which the road moves more than
1/:data:`~ridecomfort.road.limits.SAMPLES_PER_FEATURE` (6) of its shortest
feature (:attr:`ridecomfort.road.Road.feature`: a bump's length, the
shortest wavelength) per sample, naming the largest usable dt.

Lift-off.  The model is linear: it holds a wheel on the road whatever the
force.  The total tire force is the static wheel load (``N = -Kh^T q_s``,
``C q_s = F``, the loads of :func:`ridecomfort.dynamics.static.static_state`
computed from the simulated system itself) plus the dynamic tire force
channel; every wheel where it goes below zero is reported with the first
sample time it does (:attr:`Response.lift_off`, and a
:class:`~ridecomfort.exceptions.LiftOffWarning`).

At every sample the response gives q, q' = u + M^-1 Bh h and
q'' = M^-1 (Kh h + Bh h' - B q' - C q) = u' + M^-1 Bh h', with the exact
h' = v dh/ds, and the chosen output channels (:mod:`ridecomfort.dynamics.channels`).

The vehicle starts at rest in static equilibrium on the road under its
wheels at t = 0: ``q(0) = C^-1 Kh h(0)``, ``q'(0) = 0`` (q(0) = 0 for the
built-in shapes, which start at height 0).
"""

from __future__ import annotations

import html
import math
import warnings
from collections.abc import Iterable
from dataclasses import dataclass, field

import numpy as np

from ..exceptions import ComputationError, InputError, LiftOffWarning
from ..model.validate import positive
from ..road import Road, wheel_inputs, wheel_offsets, wheel_tracks
from ..road.limits import SAMPLES_PER_FEATURE, SPEED, show
from .channels import Channel, channel_matrices, derived_channels, dof_channels, dof_unit
from .expm import expm as _expm
from .fit import vehicle_of
from .limits import DURATION, STEP
from .resources import progress, require, simulate_bytes
from .statespace import state_form

__all__ = ["Response", "simulate", "METHODS", "SAMPLE_INTERVAL", "time_grid", "check_sampling",
           "check_memory", "static_wheel_loads"]

#: Integration methods of :func:`simulate`.
METHODS = ("exact", "rk45", "dop853")
_IVP = {"rk45": "RK45", "dop853": "DOP853"}
#: Default sample interval of :func:`simulate`, s (1 kHz).
SAMPLE_INTERVAL = 0.001
#: Most samples one call may produce (memory guard).
MAX_SAMPLES = 20_000_000


@dataclass(frozen=True, eq=False)
class Response:
    """A time response: motions and derived channels at t = 0, dt, 2 dt, ... <= duration.

    Attributes
    ----------
    t : ndarray, shape (n_t,), s
    q, qd, qdd : ndarray, shape (n_dof, n_t)
        Displacements (m, rad), velocities, accelerations about static
        equilibrium, in the order of `dof`.
    dof : tuple of str
    h, hd : ndarray, shape (n_inputs, n_t), m and m/s
        Road height and its rate under each wheel.
    inputs : tuple of str
    channels : tuple of str
        Derived channel names (``w1L:travel``, ...).
    values : ndarray, shape (n_channels, n_t)
        The derived channels.
    units : tuple of str
        Unit of each derived channel.
    method : str
    speed : float, m/s
    static_loads : dict of str to float, N
        The static load of each wheel (``w1L``, ...; positive when the road
        pushes up): ``-Kh^T q_s`` with ``C q_s = F`` (module docstring).
    lift_off : dict of str to float, s
        Every wheel whose total tire force (static load plus the dynamic
        tire force) goes below zero, with the first sample time it does;
        empty when no wheel lifts off.
    """

    t: np.ndarray
    q: np.ndarray
    qd: np.ndarray
    qdd: np.ndarray
    dof: tuple[str, ...]
    h: np.ndarray
    hd: np.ndarray
    inputs: tuple[str, ...]
    channels: tuple[str, ...]
    values: np.ndarray
    units: tuple[str, ...]
    method: str
    speed: float
    static_loads: dict[str, float] = field(default_factory=dict)
    lift_off: dict[str, float] = field(default_factory=dict)

    def channel(self, name: str | Channel) -> np.ndarray:
        """One series by name: a derived channel, a coordinate, ``<dof>:vel``, ``<dof>:acc``.

        Parameters
        ----------
        name : str or Channel
            A :class:`~ridecomfort.dynamics.channels.Channel` is looked up by
            its name, ``str(channel)``.

        Returns
        -------
        ndarray, shape (n_t,)

        Raises
        ------
        InputError
            No such channel or coordinate.
        """
        name = str(name)
        if name in self.channels:
            return self.values[self.channels.index(name)]
        head, _, q = name.partition(":")
        if head in self.dof:
            i = self.dof.index(head)
            series = {"": self.q, "disp": self.q, "vel": self.qd, "acc": self.qdd}.get(q)
            if series is not None:
                return series[i]
        raise InputError(f"response: no channel {name!r}; it has {', '.join(self.channels)} and "
                         f"the coordinates {', '.join(self.dof)} with :vel and :acc")

    def columns(self) -> tuple[tuple[str, ...], np.ndarray]:
        """The CSV layout: names and data shaped (n_columns, n_t).

        ``t``, every displacement (named by its coordinate), ``<dof>:vel`` and
        ``<dof>:acc`` per coordinate, the derived channels, then the road
        height under each wheel (named by its input, ``h1L``, ...) and its
        rate (``h1L:rate``).  :meth:`column_units` gives their units.
        """
        names = ("t",) + dof_channels(self) + self.channels + tuple(self.inputs) \
            + tuple(f"{h}:rate" for h in self.inputs)
        rows = [self.t[None, :], self.q]
        pairs = np.empty((2 * len(self.dof), self.t.size))
        pairs[0::2] = self.qd
        pairs[1::2] = self.qdd
        rows += [pairs, self.values, self.h, self.hd]
        return names, np.vstack(rows)

    def column_units(self) -> tuple[str, ...]:
        """The unit of each column of :meth:`columns` (``s``, ``m``, ``rad/s²``, ``N``, ...)."""
        dofs = tuple(dof_unit(d) for d in self.dof) + tuple(
            dof_unit(d, q) for d in self.dof for q in ("vel", "acc"))
        return ("s",) + dofs + tuple(self.units) + ("m",) * len(self.inputs) \
            + ("m/s",) * len(self.inputs)

    def summary(self, names: Iterable[str | Channel] | None = None) -> list[dict]:
        """Peak (largest magnitude, with its time) and r.m.s. of channels over the run.

        Parameters
        ----------
        names : iterable of str or Channel, optional
            Derived channels or coordinates (``body.z:acc``); default the
            derived channels.

        Returns
        -------
        list of dict
            ``{"channel", "unit", "peak", "at_s", "rms"}`` per channel.
        """
        rows = []
        for name in (self.channels if names is None else names):
            name = str(name)
            if name in self.channels:
                y, unit = self.values[self.channels.index(name)], \
                    self.units[self.channels.index(name)]
            else:
                y = self.channel(name)      # a coordinate, or an error naming what there is
                ch = Channel.parse(name)
                unit = dof_unit(str(ch.target), ch.quantity)
            k = int(np.argmax(np.abs(y)))
            rows.append({"channel": name, "unit": unit, "peak": float(y[k]),
                         "at_s": float(self.t[k]), "rms": float(np.sqrt(np.mean(y * y)))})
        return rows

    def lift_off_text(self) -> str:
        """The lift-off as one line for people ('' when no wheel lifts off)."""
        if not self.lift_off:
            return ""
        first = ", ".join(f"{w} at t = {t:.4g} s" for w, t in self.lift_off.items())
        return (f"lift-off: the total tire force (static load + dynamic) goes below zero at "
                f"{first}; the linear model holds the wheel on the road, so the response "
                f"after that is not physical")

    def __repr__(self) -> str:
        return (f"<Response {self.method}: {len(self.dof)} DOF, {self.t.size} samples to "
                f"{self.t[-1]:g} s at {self.speed:g} m/s; channels {', '.join(self.channels)}"
                + (f"; lift-off at {', '.join(self.lift_off)}" if self.lift_off else "") + ">")

    def _repr_html_(self) -> str:
        """The summary of the derived channels as an HTML table (Jupyter)."""
        rows = "".join(
            f"<tr><td>{html.escape(r['channel'])}</td><td>{html.escape(r['unit'])}</td>"
            f"<td>{r['peak']:.4g}</td><td>{r['at_s']:.3f}</td><td>{r['rms']:.4g}</td></tr>"
            for r in self.summary())
        note = f"<p>{html.escape(self.lift_off_text())}</p>" if self.lift_off else ""
        return (f"<p>time response ({html.escape(self.method)}), {self.t.size} samples, t = 0 "
                f"... {self.t[-1]:g} s, {self.speed:g} m/s</p><table><thead><tr><th>channel"
                f"</th><th>unit</th><th>peak</th><th>at t [s]</th><th>r.m.s.</th></tr></thead>"
                f"<tbody>{rows}</tbody></table>{note}")


def _samples(duration: float, dt: float, *, names: tuple[str, str] = ("duration", "dt")) -> int:
    """The sample count of :func:`time_grid`, with its checks (`names`: how to call the two)."""
    duration = DURATION.check(names[0], duration)
    dt = STEP.check(names[1], dt)
    if dt > duration:
        raise InputError(f"{names[1]}: must be <= {names[0]} = {duration:g} s, got {dt:g}")
    n = math.floor(duration / dt + 1e-9) + 1
    if n > MAX_SAMPLES:
        raise InputError(f"{names[1]}: {names[0]}/{names[1]} gives {show(n)} samples, more than "
                         f"{MAX_SAMPLES}; use a larger {names[1]} or a shorter {names[0]}")
    return n


def time_grid(duration: float, dt: float) -> np.ndarray:
    """Sample times 0, dt, 2 dt, ... <= duration (within 1e-9 dt of it), s.

    Raises
    ------
    InputError
        A duration or dt outside :data:`~ridecomfort.dynamics.limits.DURATION`,
        :data:`~ridecomfort.dynamics.limits.STEP`, dt > duration, more
        than :data:`MAX_SAMPLES` samples.
    """
    n = _samples(duration, dt)
    return float(dt) * np.arange(n)


def check_sampling(road: Road, speed: float, dt: float, *, where: str = "dt") -> None:
    """Refuse a dt too coarse for the road at `speed` (module docstring, Sampling).

    Raises
    ------
    InputError
        ``"dt: 0.5 s samples the road every 5 m, its shortest feature is 0.5 m: use dt
        <= 0.00833 s (6 samples per feature)"``.
    """
    feature = road.feature
    if not feature < math.inf:
        return
    step = float(speed) * float(dt)
    largest = feature / (SAMPLES_PER_FEATURE * float(speed))
    if step * SAMPLES_PER_FEATURE > feature * (1 + 1e-9):
        raise InputError(f"{where}: {float(dt):g} s samples the road every {step:.3g} m, its "
                         f"shortest feature (a bump's length, the shortest wavelength) is "
                         f"{feature:.3g} m: use {where} <= {largest:.3g} s "
                         f"({SAMPLES_PER_FEATURE} samples per feature)")


def largest_step(road: Road, speed: float) -> float:
    """The largest dt :func:`check_sampling` accepts for `road` at `speed`, s (inf: any)."""
    return road.feature / (SAMPLES_PER_FEATURE * float(speed))


def check_memory(samples: float, *, system, n_channels: int, method: str = "exact",
                 names: tuple[str, str] = ("duration", "dt"), extra: float = 0.0) -> None:
    """Refuse a time response whose memory estimate exceeds the budget (before it starts).

    :func:`ridecomfort.dynamics.resources.simulate_bytes` (+ `extra` bytes)
    against :func:`ridecomfort.dynamics.resources.budget`.
    """
    need = simulate_bytes(samples, n_dof=len(system.dof), n_inputs=len(system.inputs),
                          n_channels=n_channels, method=method) + extra
    option = names[1] if method != "exact" else names[0]
    require(need, what=f"{show(int(samples))} samples", option=option,
            remedy=f"a shorter {names[0]} or a larger {names[1]}")


def static_wheel_loads(system) -> np.ndarray:
    """The static load under each road input, ``N = -Kh^T q_s`` with ``C q_s = F``, N.

    The loads of :func:`ridecomfort.dynamics.static.static_state` (module
    docstring of :mod:`ridecomfort.dynamics.static`), from the system's own
    C, F and Kh; shape (n_inputs,).
    """
    C = np.asarray(system.C, dtype=float)
    F = np.asarray(system.F, dtype=float).reshape(-1)
    Kh = np.asarray(system.Kh, dtype=float)
    if not F.any():
        return np.zeros(Kh.shape[1])
    try:
        qs = np.linalg.solve(C, F)
    except np.linalg.LinAlgError:
        raise InputError("simulate: the stiffness matrix C is singular, no static "
                         "equilibrium") from None
    return -Kh.T @ qs


def _lift_off(t: np.ndarray, loads: np.ndarray, forces: np.ndarray,
              labels: tuple[str, ...]) -> dict[str, float]:
    """First sample time at which ``loads + forces`` < 0, per wheel that has one."""
    out = {}
    for k, label in enumerate(labels):
        below = np.flatnonzero(loads[k] + forces[k] < 0.0)
        if below.size:
            out[label] = float(t[below[0]])
    return out


def _hold(A: np.ndarray, E: np.ndarray, dt: float):
    """Phi and G0..G3 of the cubic (third-order) hold discretisation (module docstring)."""
    ns, ni = E.shape
    big = np.zeros((ns + 4 * ni, ns + 4 * ni))
    big[:ns, :ns] = A * dt
    big[:ns, ns:ns + ni] = E * dt
    for j in range(3):
        lo = ns + j * ni
        big[lo:lo + ni, lo + ni:lo + 2 * ni] = np.eye(ni)
    F = _expm(big)
    return F[:ns, :ns], [F[:ns, ns + j * ni:ns + (j + 1) * ni] for j in range(4)]


def _hermite(h: np.ndarray, hd: np.ndarray, dt: float) -> list[np.ndarray]:
    """Coefficients c0..c3 per interval, ``h(s) = c0 + c1 s + c2 s²/2 + c3 s³/6``."""
    h0, h1 = h[:, :-1], h[:, 1:]
    d0, d1 = dt * hd[:, :-1], dt * hd[:, 1:]
    return [h0, d0, 2.0 * (3.0 * (h1 - h0) - 2.0 * d0 - d1), 6.0 * (2.0 * (h0 - h1) + d0 + d1)]


def _exact_response(A: np.ndarray, E: np.ndarray, h: np.ndarray, hd: np.ndarray,
                    dt: float, x0: np.ndarray, equilibrium) -> np.ndarray:
    """The state at every sample by the cubic-hold discretisation (module docstring).

    Where the road under every wheel stays at one height h_c over a stretch
    of samples (level road before and after a bump, the plateau after a
    ramp), the input is constant, ``x[k+1] = Phi x[k] + G0 h_c``, and the
    response relaxes freely towards its fixed point ``x* = (I - Phi)^-1 G0
    h_c``, which is the static equilibrium ``-A^-1 E h_c`` (as ``G0 = A^-1
    (Phi - I) E``): ``x[a + j] - x* = Phi^j (x[a] - x*)``.  That is filled by
    doubling, ``y[a + m : a + 2m] = Phi^m y[a : a + m]`` with ``Phi^m`` from
    repeated squaring, a few matrix products instead of one per sample (and
    none at the equilibrium).  Elsewhere ``x[k+1] = Phi x[k] + sum_j G_j
    c_j[k]`` sample by sample.

    Parameters
    ----------
    A, E : ndarray
        ``x' = A x + E h`` (module docstring).
    h, hd : ndarray, shape (n_inputs, n_t)
        Road heights (m) and rates (m/s) at the samples.
    dt : float, s
    x0 : ndarray, shape (n_states,)
    equilibrium : callable
        ``equilibrium(h_c)``: the state at rest on a road held at h_c, the
        same function that gives `x0` (so a vehicle that starts at rest on a
        lifted road stays exactly there).

    Returns
    -------
    ndarray, shape (n_states, n_t)
    """
    Phi, G = _hold(A, E, dt)
    n_t = h.shape[1]
    x = np.zeros((A.shape[0], n_t))
    x[:, 0] = x0
    if n_t == 1:
        return x
    # an interval's Hermite input is constant iff h is equal and h' zero at both ends
    still = ~np.any(hd != 0.0, axis=0)
    active = ~(still[:-1] & still[1:] & np.all(h[:, 1:] == h[:, :-1], axis=0))
    bounds = np.concatenate([[0], np.flatnonzero(np.diff(active)) + 1, [n_t - 1]])
    powers = [Phi]                      # Phi^(2^i)
    block = 4096                        # samples per block of forcing (and per progress call)
    for a, b in zip(bounds[:-1].tolist(), bounds[1:].tolist(), strict=True):
        # intervals a ... b-1, which give the samples a+1 ... b
        if active[a]:
            xk = x[:, a]
            for lo in range(a, b, block):
                hi = min(lo + block, b)
                coeffs = _hermite(h[:, lo:hi + 1], hd[:, lo:hi + 1], dt)
                forcing = sum(g @ c for g, c in zip(G, coeffs, strict=True))
                for k in range(hi - lo):
                    xk = Phi @ xk + forcing[:, k]
                    x[:, lo + k + 1] = xk
                progress("simulating", hi / (n_t - 1))
            continue
        eq = equilibrium(h[:, a]) if h[:, a].any() else None
        if eq is not None:
            x[:, a] -= eq
        if x[:, a].any():               # else: at the equilibrium, stays there
            m, i = 1, 0                 # x[:, a : a + m] is known
            while m <= b - a:
                if i == len(powers):
                    powers.append(powers[-1] @ powers[-1])
                k = min(m, b - a + 1 - m)
                np.matmul(powers[i], x[:, a:a + k], out=x[:, a + m:a + m + k])  # no temporary
                m, i = m + k, i + 1
        if eq is not None:
            x[:, a:b + 1] += eq[:, None]
    return x


def _height_function(road: Road, vehicle, speed: float):
    """h(t) under every wheel for one time, grouped by track (fast path of wheel_inputs)."""
    offsets = wheel_offsets(vehicle)
    sides = np.array(wheel_tracks(vehicle))
    groups = []
    for side in ("L", "R", ""):
        idx = np.nonzero(sides == side)[0]
        if idx.size:
            groups.append((idx, road.track(side), offsets[idx]))

    def heights(time: float) -> np.ndarray:
        out = np.empty(offsets.size)
        for idx, prof, d in groups:
            out[idx] = prof.height(speed * time - d)
        return out

    return heights


def simulate(system, road: Road, *, speed: float, duration: float, vehicle=None,
             dt: float = SAMPLE_INTERVAL, method: str = "exact",
             channels: Iterable[Channel | str] | None = None,
             rtol: float = 1e-9, atol: float | None = None) -> Response:
    """Response of a vehicle driving over `road` at constant `speed`, from rest.

    Parameters
    ----------
    system : LinearSystem
        ``M q'' + B q' + C q = Kh h + Bh h'`` (symbolic systems are made
        numeric with their own values).
    road : Road
    speed : float, m/s
        v > 0.
    duration : float, s
        T > 0; samples at t = 0, dt, ... <= T.
    vehicle : Vehicle, optional
        The vehicle the system describes: axle positions (wheelbase delay)
        and wheel sides (tracks), wheel positions for the channels.  Default:
        ``system.vehicle``, the description the system was built from.
    dt : float, s, optional
        Sample interval (default :data:`SAMPLE_INTERVAL`, 0.001 s).
    method : {"exact", "rk45", "dop853"}, optional
        Module docstring.  Default ``"exact"``.
    channels : iterable of Channel or str, optional
        Derived channels: :class:`~ridecomfort.dynamics.channels.Channel`
        values or their names (:mod:`ridecomfort.dynamics.channels`); default
        the travel and tire force of every wheel.
    rtol, atol : float, optional
        Tolerances of the Runge-Kutta methods; `atol` defaults to
        ``1e-3 * rtol`` times the largest road height (at least 1 mm).

    Returns
    -------
    Response

    Raises
    ------
    InputError
        A speed, duration or dt outside its plausible range
        (:mod:`ridecomfort.road.limits`, :mod:`ridecomfort.dynamics.limits`),
        dt > duration, a dt too coarse for the road (:func:`check_sampling`),
        more samples than the memory budget allows (:func:`check_memory`),
        an unknown method or channel, a road that is not a
        :class:`~ridecomfort.road.Road`, a system that does not fit the
        vehicle.
    ComputationError
        The solver failed, or a result is not finite (on valid input: a
        report is welcome).

    Warns
    -----
    LiftOffWarning
        A wheel's total tire force goes below zero (module docstring).
    """
    if method not in METHODS:
        raise InputError(f"method: expected one of {', '.join(METHODS)}, got {method!r}")
    if not isinstance(road, Road):
        raise InputError(f"road: expected a ridecomfort.road.Road (e.g. Road.on(Bump(0.05, "
                         f"0.5)) or iso8608('C')), got {type(road).__name__}")
    speed = SPEED.check("speed", speed)
    rtol = positive("rtol", rtol)
    atol = None if atol is None else positive("atol", atol)
    n_t = _samples(duration, dt)
    dt = float(dt)
    check_sampling(road, speed, dt)
    if getattr(system, "symbolic", False):
        system = system.numeric()
    vehicle = vehicle_of(system, vehicle, where="simulate")
    names = tuple(derived_channels(system, vehicle) if channels is None else channels)
    check_memory(n_t, system=system, n_channels=len(names) + len(system.inputs), method=method)
    t = dt * np.arange(n_t)
    cm = channel_matrices(system, vehicle, names)
    wheels = tuple(w.label for w in vehicle.wheels)
    tire = channel_matrices(system, vehicle, [f"{w}:tire_force" for w in wheels])
    form = state_form(system).rate_free()
    A, E = form.A, form.E
    nd = form.n_dof
    Mbh = form.shift[:nd]               # M^-1 Bh
    C = np.asarray(system.C, dtype=float)
    Kh = np.asarray(system.Kh, dtype=float)
    h, hd = wheel_inputs(road, vehicle, speed, t)

    def equilibrium(hc: np.ndarray) -> np.ndarray:
        """The state at rest on a road held at heights hc: u = -M^-1 Bh hc, q = C^-1 Kh hc."""
        return np.concatenate([-Mbh @ hc, np.linalg.solve(C, Kh @ hc)])

    try:
        x0 = equilibrium(h[:, 0])
    except np.linalg.LinAlgError:
        raise InputError("simulate: the stiffness matrix C is singular, no static "
                         "equilibrium") from None

    if method == "exact":
        x = _exact_response(A, E, h, hd, dt, x0, equilibrium)
    else:
        from scipy.integrate import solve_ivp

        scale = max(float(np.max(np.abs(h))) if h.size else 0.0, 1e-3)
        tol = 1e-3 * rtol * scale if atol is None else atol

        heights = _height_function(road, vehicle, speed)

        def rhs(time, state):
            return A @ state + E @ heights(time)

        end = float(t[-1])

        def rhs_shown(time, state):
            progress("simulating", time / end if end > 0 else 1.0)
            return rhs(time, state)

        sol = solve_ivp(rhs_shown, (0.0, end), x0, method=_IVP[method], t_eval=t,
                        rtol=rtol, atol=tol, max_step=dt)
        if not sol.success:
            raise ComputationError(f"simulate: the {method} solver failed at t = "
                                   f"{float(sol.t[-1]):.6g} s: {sol.message}")
        x = sol.y
    q = x[nd:]
    qd = x[:nd] + Mbh @ h
    qdd = A[:nd] @ x + E[:nd] @ h + Mbh @ hd    # = u' + M^-1 Bh h'
    values = cm.evaluate(q, qd, qdd, h, hd)
    for what, arr in (("motion", x), ("acceleration", qdd), ("channels", values)):
        if not np.isfinite(arr).all():
            raise ComputationError(f"simulate: a {what} result is not finite (on valid input; "
                                   f"please report this with the vehicle and the road)")
    loads = static_wheel_loads(system)
    lift = _lift_off(t, loads, tire.evaluate(q, qd, qdd, h, hd), wheels)
    resp = Response(t=t, q=q, qd=qd, qdd=qdd, dof=tuple(system.dof), h=h, hd=hd,
                    inputs=tuple(system.inputs), channels=cm.names, values=values,
                    units=cm.units, method=method, speed=speed,
                    static_loads=dict(zip(wheels, loads.tolist(), strict=True)), lift_off=lift)
    if lift:
        warnings.warn(LiftOffWarning(f"simulate: {resp.lift_off_text()}"), stacklevel=2)
    return resp
