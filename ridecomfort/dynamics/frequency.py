"""Frequency response, wheelbase filter and response PSD to a random road.

For a harmonic road input ``h = h0 exp(i w t)`` the steady state of
``M q'' + B q' + C q = Kh h + Bh h'`` (C-1) is ``q = H(w) h0 exp(i w t)``
with

    H(w) = (C - w^2 M + i w B)^-1 (Kh + i w Bh)           (per road input)

and an output ``y = Cq q + Cv q' + Ca q'' + Dh h + Dhd h'`` (a DOF
displacement, velocity, acceleration or a derived channel) has

    H_y(w) = (Cq + i w Cv - w^2 Ca) H(w) + Dh + i w Dhd.

A vehicle at speed v on one road profile per track: the wheel on axle j
sees the profile delayed by ``tau_j = (x_front - x_j) / v`` (CONTRACT.md section 8),
so the input vector is ``h(w) = P(w) r(w)`` with ``P[k, t] = exp(-i w tau_k)``
when wheel k runs on track t (the wheelbase filter), and the response to the
tracks is ``H_y P``.

A random road with a one-sided temporal cross-spectral matrix ``S_r(f)``
(tracks x tracks, m²/Hz) gives the one-sided response PSD

    S_y(f) = diag( (H_y P) S_r (H_y P)^H )

and the band r.m.s. ``sqrt(integral S_y df)``.  From an ISO 8608 spatial
displacement PSD ``Gd(n)`` (m³, n in cycles/m) the temporal PSD at speed v is
``G(f) = Gd(f / v) / v`` (ISO 8608:2016, Annex C: n = f / v); the left/right
coherence function ``rho(n) = G_LR / Gd`` of :mod:`ridecomfort.road` gives
the cross-spectrum ``rho(n) G(f)`` (real, zero phase).  As in
:mod:`ridecomfort.road`, a wheel of the plane model sees the mean of the two
tracks.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from ..exceptions import ComputationError, InputError
from ..model.system import LinearSystem
from ..model.validate import positive
from ..model.vehicle import Vehicle
from .fit import vehicle_of
from .limits import FREQUENCY, POINTS
from .resources import frequency_block
from .statespace import output_map

__all__ = [
    "FrequencyResponse",
    "ResponsePSD",
    "frequency_response",
    "road_frequency_response",
    "wheelbase_filter",
    "response_psd",
    "road_psd_response",
    "iso8608_response",
    "frequency_grid",
    "spectral_factor",
    "TRACK_MODES",
]

#: Frequencies solved at once by :func:`frequency_response`.
CHUNK = 256

#: How the road profile(s) reach the wheels: one profile under both tracks,
#: one track only, or the two tracks as separate inputs.
TRACK_MODES = ("both", "left", "right", "separate")


@dataclass(frozen=True, eq=False)
class FrequencyResponse:
    """Complex frequency response from inputs to outputs.

    Attributes
    ----------
    freqs_hz : ndarray, shape (n_freq,), Hz
    H : ndarray, shape (n_freq, n_outputs, n_inputs), complex
        Output amplitude per unit input amplitude (m/m for displacements,
        rad/m for rotations, (m/s²)/m for accelerations, N/m for forces).
    outputs : tuple of str
    inputs : tuple of str
        Road inputs (``h1L``, ...) or tracks (``road``; ``left``, ``right``).
    units : tuple of str
        Unit of each output (``m``, ``rad``, ``m/s²``, ``N``); ``H`` is that
        unit per metre of road height.
    """

    freqs_hz: np.ndarray
    H: np.ndarray
    outputs: tuple[str, ...]
    inputs: tuple[str, ...]
    units: tuple[str, ...] = ()

    def response(self, output: Any, input: str | None = None) -> np.ndarray:
        """``H`` of one output (and one input), shape (n_freq,) or (n_freq, n_inputs).

        `output` is a name of :attr:`outputs` or a
        :class:`~ridecomfort.dynamics.channels.Channel` (looked up by ``str()``).
        """
        output = str(output)
        if output not in self.outputs:
            raise InputError(f"output: expected one of {', '.join(self.outputs)}, got {output!r}")
        col = self.H[:, self.outputs.index(output), :]
        if input is None:
            return col
        if input not in self.inputs:
            raise InputError(f"input: expected one of {', '.join(self.inputs)}, got {input!r}")
        return col[:, self.inputs.index(input)]

    @property
    def magnitude(self) -> np.ndarray:
        """``|H|``, shape (n_freq, n_outputs, n_inputs)."""
        return np.abs(self.H)

    @property
    def phase_deg(self) -> np.ndarray:
        """Phase of ``H`` in degrees, in (-180, 180], shape like :attr:`H`."""
        return np.degrees(np.angle(self.H))


@dataclass(frozen=True, eq=False)
class ResponsePSD:
    """One-sided response PSD to a random road and its band r.m.s.

    Attributes
    ----------
    freqs_hz : ndarray, shape (n_freq,), Hz
    psd : ndarray, shape (n_freq, n_outputs)
        Output unit squared per Hz (m²/Hz, (m/s²)²/Hz, ...).
    rms : ndarray, shape (n_outputs,)
        ``sqrt(integral psd df)`` over ``freqs_hz`` (trapezoidal rule).
    outputs : tuple of str
    road_psd : ndarray, shape (n_freq, n_tracks, n_tracks)
        The temporal road cross-spectral matrix used, m²/Hz.
    units : tuple of str
        Unit of each output (and of its r.m.s.).
    """

    freqs_hz: np.ndarray
    psd: np.ndarray
    rms: np.ndarray
    outputs: tuple[str, ...]
    road_psd: np.ndarray
    units: tuple[str, ...] = ()


def _frequencies(freqs_hz: Any) -> np.ndarray:
    try:
        f = np.atleast_1d(np.asarray(freqs_hz, dtype=float))
    except (TypeError, ValueError):
        raise InputError(f"frequencies: expected a 1-D array of frequencies in Hz, got "
                         f"{type(freqs_hz).__name__} {freqs_hz!r:.60}") from None
    if f.ndim != 1 or f.size == 0:
        raise InputError(f"frequencies: expected a 1-D array of frequencies in Hz, got shape "
                         f"{f.shape}")
    bad = ~(np.isfinite(f) & (f >= 0) & (f <= FREQUENCY.high))
    if bad.any():
        raise InputError(f"frequencies: must be finite, >= 0 and <= {FREQUENCY.high:g} Hz, got "
                         f"{f[bad][0]:g}")
    return f


def frequency_grid(fmin: float, fmax: float, points: int, *, spacing: str = "log") -> np.ndarray:
    """Frequencies from `fmin` to `fmax` (Hz), both included.

    Parameters
    ----------
    fmin, fmax : float, Hz
        ``0 < fmin < fmax`` (``fmin = 0`` is allowed with linear spacing).
    points : int
        At least 2.
    spacing : {"log", "linear"}
    """
    try:
        fmin, fmax = float(fmin), float(fmax)
    except (TypeError, ValueError):
        raise InputError(f"frequency grid: fmin and fmax must be numbers (Hz), got {fmin!r}, "
                         f"{fmax!r}") from None
    if not (np.isfinite(fmin) and np.isfinite(fmax)):
        raise InputError(f"frequency grid: fmin and fmax must be finite, got {fmin}, {fmax}")
    if fmin < 0 or (spacing == "log" and fmin <= 0):
        rule = ">= 0" if spacing == "linear" else "> 0 with log spacing"
        raise InputError(f"fmin: must be {rule}, got {fmin}")
    if fmin >= fmax:
        raise InputError(f"fmin: must be < fmax, got fmin={fmin}, fmax={fmax}")
    points = POINTS.check("points", points)
    if spacing == "log":
        return np.geomspace(fmin, fmax, int(points))
    if spacing == "linear":
        return np.linspace(fmin, fmax, int(points))
    raise InputError(f"spacing: expected 'log' or 'linear', got {spacing!r}")


def frequency_response(system: LinearSystem, freqs_hz: Any, *,
                       outputs: Any = "displacement", vehicle=None) -> FrequencyResponse:
    """``H_y(f)`` from each road input to each chosen output.

    Parameters
    ----------
    system : LinearSystem
    freqs_hz : array_like, shape (n_freq,), Hz
    outputs : str, channel or sequence
        As :func:`ridecomfort.dynamics.statespace.output_map`: channel names of
        :mod:`ridecomfort.dynamics.channels` (``"body.z"``, ``"body.z:acc"``,
        ``"w1L:travel"``, ``"body@x=1.2,y=0.4:acc"``, ...), the groups
        ``"displacement"`` (every DOF, the default), ``"velocity"``,
        ``"acceleration"``, or channel objects with ``Cq, Cv, Ca, Dh, Dhd``.
    vehicle : Vehicle, optional
        Wheel positions for wheel channels (else read from the matrices).

    Returns
    -------
    FrequencyResponse
        ``H`` shape (n_freq, n_outputs, n_inputs), inputs the road inputs.

    Raises
    ------
    InputError
        Frequencies that are not finite and >= 0 Hz; an unknown output.
    ComputationError
        ``C - w^2 M + i w B`` singular at one of the frequencies (an
        undamped natural frequency hit exactly, a free rigid-body mode at
        0 Hz): the message names the first such frequency.

    Notes
    -----
    ``H(w) = (C - w^2 M + i w B)^-1 (Kh + i w Bh)``, a batched
    :func:`numpy.linalg.solve` over blocks of frequencies
    (:func:`~ridecomfort.dynamics.resources.frequency_block`: at most 256, and
    at most 64 MB of work), so the work arrays stay bounded for any number of
    points and any vehicle.
    """
    if system.symbolic:
        system = system.numeric()
    f = _frequencies(freqs_hz)
    M, B, C, Kh, Bh = (np.asarray(a, dtype=float) for a in
                       (system.M, system.B, system.C, system.Kh, system.Bh))
    out = output_map(system, outputs, vehicle=vehicle)
    H = np.empty((f.size, len(out.names), Kh.shape[1]), dtype=complex)
    block = frequency_block(len(system.dof), len(system.inputs), len(out.names))
    for lo in range(0, f.size, block):
        fk = f[lo:lo + block]
        iw = (2j * np.pi * fk)[:, None, None]
        dyn = C[None] + iw * B[None] + (iw**2) * M[None]
        rhs = Kh[None] + iw * Bh[None]
        try:
            Hq = np.linalg.solve(dyn, rhs)
        except np.linalg.LinAlgError:
            bad = next((float(x) for x, d in zip(fk, dyn, strict=True)
                        if np.linalg.matrix_rank(d) < d.shape[0]), math.nan)
            raise ComputationError(f"frequency response: C - w^2 M + i w B is singular at "
                                   f"f = {bad:g} Hz (an undamped natural frequency, or a free "
                                   f"rigid-body mode at 0 Hz)") from None
        Cy = out.Cq[None] + iw * out.Cv[None] + (iw**2) * out.Ca[None]
        H[lo:lo + block] = Cy @ Hq + out.Dh[None] + iw * out.Dhd[None]
    if not np.isfinite(H).all():
        raise ComputationError("frequency response: a result is not finite (on valid input; "
                               "please report this with the vehicle)")
    return FrequencyResponse(freqs_hz=f, H=H, outputs=out.names, inputs=tuple(system.inputs),
                             units=out.units)


def wheelbase_filter(vehicle, freqs_hz: Any, *, speed: float, tracks: str = "both",
                     inputs: tuple[str, ...] | None = None):
    """The matrix ``P(f)`` that maps track profiles to the road inputs.

    Parameters
    ----------
    vehicle : Vehicle
    freqs_hz : array_like, shape (n_freq,), Hz
    speed : float, m/s
    tracks : {"both", "left", "right", "separate"}
        ``"both"``: one profile under both tracks (identical tracks);
        ``"left"``/``"right"``: the profile under that track only, the other
        track flat; ``"separate"``: the left and the right profile as two
        inputs.  As in :mod:`ridecomfort.road`, a wheel of the plane model
        sees the mean of the two tracks (weight 1/2 on each).
    inputs : tuple of str, optional
        The system's input names, checked against the vehicle's.

    Returns
    -------
    P : ndarray, shape (n_freq, n_inputs, n_tracks), complex
        ``P[f, k, t] = g_kt exp(-i w tau_k)``, ``tau_k = (x_f - x_k) / v`` s
        (CONTRACT.md section 8, :func:`ridecomfort.road.wheel_offsets`), ``g_kt``
        1 when input k is on track t, 1/2 for a plane-model wheel, else 0.
    track_names : tuple of str
        ``("road",)``, ``("left",)``, ``("right",)`` or ``("left", "right")``.
    """
    from ..road import wheel_offsets, wheel_tracks

    v = positive("speed", speed, unit="m/s")
    f = _frequencies(freqs_hz)
    if tracks not in TRACK_MODES:
        raise InputError(f"tracks: expected one of {', '.join(TRACK_MODES)}, got {tracks!r}")
    if inputs is not None and tuple(inputs) != tuple(vehicle.inputs):
        raise InputError(f"vehicle: its road inputs {', '.join(vehicle.inputs)} do not match "
                         f"the system's {', '.join(inputs)}")
    tau = wheel_offsets(vehicle) / v
    sides = np.array(wheel_tracks(vehicle))
    delay = np.exp(-1j * 2 * np.pi * f[:, None] * tau[None, :])  # (F, K)
    on_left = np.where(sides == "L", 1.0, np.where(sides == "", 0.5, 0.0))
    on_right = np.where(sides == "R", 1.0, np.where(sides == "", 0.5, 0.0))
    gains = {"both": ([np.ones(len(sides))], ("road",)),
             "left": ([on_left], ("left",)),
             "right": ([on_right], ("right",)),
             "separate": ([on_left, on_right], ("left", "right"))}
    sel, names = gains[tracks]
    P = np.stack([delay * g[None, :] for g in sel], axis=-1)
    return P, names


def _road_frequencies(freqs_hz: Any) -> None:
    """Refuse a Vehicle where the frequencies go (the former positional vehicle argument)."""
    if isinstance(freqs_hz, Vehicle):
        raise InputError("freqs_hz: expected frequencies in Hz, got a Vehicle; the vehicle is "
                         "the keyword vehicle= (default: system.vehicle)")


def road_frequency_response(system: LinearSystem, freqs_hz: Any, *, speed: float,
                            vehicle: Vehicle | None = None, outputs: Any = "displacement",
                            tracks: str = "both") -> FrequencyResponse:
    """Frequency response from the track profile(s) to the outputs at speed v.

    ``H_y(f) P(f)``: :func:`frequency_response` combined with the wheelbase
    filter :func:`wheelbase_filter` (every axle sees the same profile later).

    Parameters
    ----------
    system : LinearSystem
        The vehicle's system (its inputs in the vehicle's wheel order).
    freqs_hz : array_like, shape (n_freq,), Hz
        All >= 0.
    speed : float, m/s
        v > 0.
    vehicle : Vehicle, optional
        The vehicle the system describes: axle positions (wheelbase delay
        ``tau_j = (x_front - x_j) / v``, CONTRACT.md section 8), wheel sides
        (tracks) and wheel positions for the channels.  Default:
        ``system.vehicle``, the description the system was built from.
    outputs : as :func:`frequency_response`
    tracks : {"both", "left", "right", "separate"}
        As :func:`wheelbase_filter`.

    Returns
    -------
    FrequencyResponse
        Inputs ``("road",)`` (or the tracks): output per metre of profile height.

    Raises
    ------
    InputError
        No `vehicle` and no ``system.vehicle``; a vehicle the system does not
        fit (road inputs, number of coordinates: :func:`ridecomfort.dynamics.fit.vehicle_of`);
        a Vehicle given as `freqs_hz` (the vehicle is the keyword ``vehicle=``);
        a speed that is not a finite number > 0; bad frequencies or tracks.
    """
    _road_frequencies(freqs_hz)
    vehicle = vehicle_of(system, vehicle, where="road_frequency_response")
    P, names = wheelbase_filter(vehicle, freqs_hz, speed=speed, tracks=tracks,
                                inputs=tuple(system.inputs))
    fr = frequency_response(system, freqs_hz, outputs=outputs, vehicle=vehicle)
    return FrequencyResponse(freqs_hz=fr.freqs_hz, H=fr.H @ P, outputs=fr.outputs,
                             inputs=names, units=fr.units)


def response_psd(track_response: FrequencyResponse, road_psd: Any) -> ResponsePSD:
    """One-sided response PSD ``S_y = diag(H S_r H^H)`` and the band r.m.s.

    Parameters
    ----------
    track_response : FrequencyResponse
        From the tracks to the outputs (:func:`road_frequency_response`),
        ``n_tracks`` inputs.
    road_psd : array_like, shape (n_freq,) or (n_freq, n_tracks, n_tracks), m²/Hz
        One-sided temporal (cross-)spectral density of the track profiles at
        ``track_response.freqs_hz``; a 1-D array is the PSD of a single track.

    Returns
    -------
    ResponsePSD
    """
    f = track_response.freqs_hz
    Hy = track_response.H
    n_tracks = Hy.shape[2]
    S = np.asarray(road_psd)
    if S.ndim == 1:
        S = S[:, None, None]
    if S.shape != (len(f), n_tracks, n_tracks):
        raise InputError(f"road_psd: expected shape {(len(f), n_tracks, n_tracks)} (or "
                         f"({len(f)},) for one track), got {S.shape}")
    psd = np.einsum("foa,fab,fob->fo", Hy, S, np.conj(Hy)).real
    psd = np.clip(psd, 0.0, None)  # round-off below zero where the response vanishes
    return _psd_result(track_response, psd, S)


def _psd_result(track_response: FrequencyResponse, psd: np.ndarray,
                S: np.ndarray) -> ResponsePSD:
    from scipy.integrate import trapezoid

    f = track_response.freqs_hz
    rms = np.sqrt(trapezoid(psd, f, axis=0)) if len(f) > 1 else np.zeros(psd.shape[1])
    return ResponsePSD(freqs_hz=f, psd=psd, rms=rms, outputs=track_response.outputs,
                       road_psd=S, units=track_response.units)


def spectral_factor(psd: Any, coherence: Any, *, track: str = "both") -> np.ndarray:
    """The square root F of the temporal spectral matrix of the two tracks: ``F F^T = S_r``.

    ``S_r(f) = G(f) [[1, rho], [rho, 1]]`` (G the PSD of each track, rho the
    real left/right coherence) has the Cholesky factor

        F = sqrt(G) [[1, 0], [rho, sqrt(1 - rho^2)]],

    so a response PSD ``diag(H S_r H^H)`` is the sum of squares
    ``sum_j |(H F)_j|^2``: a response that cancels between the tracks (roll
    on identical tracks) then cancels in amplitude, not in a difference of
    squares.  With the road on one track only (the other flat) F has the one
    entry ``sqrt(G)`` on that track.

    Parameters
    ----------
    psd : array_like, shape (n_freq,), m²/Hz
        G >= 0 (negative round-off is clipped).
    coherence : array_like, shape (n_freq,)
        rho in [-1, 1]; not used for one track.
    track : {"both", "left", "right"}
        Which tracks carry the road (:data:`ridecomfort.road.TRACKS`).

    Returns
    -------
    ndarray, shape (n_freq, 2, 2), m/Hz^(1/2)
        Rows: left, right track; columns: independent unit processes.
    """
    from ..road import TRACKS

    if track not in TRACKS:
        raise InputError(f"track: expected one of {', '.join(TRACKS)}, got {track!r}")
    root = np.sqrt(np.clip(np.asarray(psd, dtype=float), 0.0, None))
    F = np.zeros(root.shape + (2, 2))
    if track == "both":
        rho = np.asarray(coherence, dtype=float)
        F[..., 0, 0] = root
        F[..., 1, 0] = rho * root
        F[..., 1, 1] = np.sqrt(np.clip(1.0 - rho**2, 0.0, None)) * root
    else:
        k = 0 if track == "left" else 1
        F[..., k, k] = root
    return F


def road_psd_response(system: LinearSystem, freqs_hz: Any, *, speed: float, spectrum: Any,
                      vehicle: Vehicle | None = None, outputs: Any = "displacement",
                      track: str = "both") -> ResponsePSD:
    """Response PSD and r.m.s. to a random road given by its spatial spectrum.

    Parameters
    ----------
    system : LinearSystem
    freqs_hz : array_like, shape (n_freq,), Hz, all > 0
        The band; the r.m.s. integrates over it (use a fine grid).
    speed : float, m/s
        v > 0.
    spectrum : object with ``psd(n)`` and ``coherence(n)``
        ``psd(n)``: one-sided displacement PSD ``Gd(n)`` of each track, m³,
        n in cycles/m; ``coherence(n)``: ``rho(n) = G_LR(n) / Gd(n)`` in
        [-1, 1], the real cross-spectral density of the two tracks over
        their PSD (e.g. :class:`ridecomfort.road.Iso8608Spectrum`, which is
        band-limited to its lines).
    vehicle : Vehicle, optional
        Default: ``system.vehicle``, the description the system was built
        from (as :func:`road_frequency_response`).
    outputs : as :func:`frequency_response`
    track : {"both", "left", "right"}, optional
        Which tracks carry the random profile: both (default, related by
        the coherence) or one, the other flat (as ``iso8608(track=...)``).

    Returns
    -------
    ResponsePSD
        With the temporal spectral matrix ``[[G, rho G], [rho G, G]]``,
        ``G(f) = Gd(f / v) / v`` (ISO 8608:2016, Annex C: n = f / v), or
        ``G`` on the one track; the PSD is ``sum_j |(H P F)_j|^2`` with F
        of :func:`spectral_factor`.

    Raises
    ------
    InputError
        As :func:`road_frequency_response`; also a frequency <= 0 Hz, a
        spectrum whose PSD or coherence is out of range in the band.
    """
    _road_frequencies(freqs_hz)
    vehicle = vehicle_of(system, vehicle, where="road_psd_response")
    v = positive("speed", speed, unit="m/s")
    f = _frequencies(freqs_hz)
    if (f <= 0).any():
        raise InputError("frequencies: must be > 0 Hz for a road PSD (Gd(n) is infinite at "
                         "n = 0)")
    n = f / v
    G = np.asarray(spectrum.psd(n), dtype=float).reshape(f.shape) / v
    rho = np.asarray(spectrum.coherence(n), dtype=float).reshape(f.shape)
    if not np.isfinite(G).all() or (G < 0).any():
        raise InputError("spectrum: psd(n) must be finite and >= 0 in the band")
    if not np.isfinite(rho).all() or (np.abs(rho) > 1 + 1e-12).any():
        raise InputError("spectrum: coherence(n) must lie in [-1, 1] in the band")
    F = spectral_factor(G, rho, track=track)
    S = np.zeros((len(f), 2, 2))
    if track == "both":
        S[:, 0, 0] = S[:, 1, 1] = G
        S[:, 0, 1] = S[:, 1, 0] = rho * G
    else:
        k = 0 if track == "left" else 1
        S[:, k, k] = G
    tr = road_frequency_response(system, f, speed=v, vehicle=vehicle, outputs=outputs,
                                 tracks="separate")
    return _psd_result(tr, np.abs(tr.H @ F) ** 2 @ np.ones(2), S)


def iso8608_response(system: LinearSystem, freqs_hz: Any, *, speed: float, road_class: str,
                     vehicle: Vehicle | None = None, tracks: str = "isotropic",
                     track_width: float | None = None,
                     outputs: Any = "displacement") -> ResponsePSD:
    """Response PSD and r.m.s. to an ISO 8608 road of class A-H.

    Parameters
    ----------
    system : LinearSystem
    freqs_hz : array_like, shape (n_freq,), Hz, all > 0
        The band of the r.m.s.
    speed : float, m/s
        v > 0.
    road_class : str
        ``"A"`` ... ``"H"``: ``Gd(n) = Gd(n0) (n / n0)^-2``, n0 = 0.1 cycles/m
        (:func:`ridecomfort.road.iso8608_psd`).
    vehicle : Vehicle, optional
        Default: ``system.vehicle``, the description the system was built
        from (as :func:`road_frequency_response`).
    tracks : {"isotropic", "identical", "independent"}
        The left/right relation of :mod:`ridecomfort.road`: coherence
        ``rho(n) = 2 pi n B K1(2 pi n B)`` (isotropic surface), 1, or 0.
    track_width : float, m, optional
        B for ``"isotropic"``; default :func:`ridecomfort.road.track_width`
        of the vehicle, twice the mean half track of the axles (1.5 m for
        the plane model, where it only scales the mean of the two tracks).
    outputs : as :func:`frequency_response`

    Returns
    -------
    ResponsePSD

    Raises
    ------
    InputError
        As :func:`road_psd_response`; also an unknown class or tracks, a
        track width that is not a finite number > 0 m.
    """
    from ..road import Iso8608Spectrum
    from ..road import track_width as vehicle_track_width

    _road_frequencies(freqs_hz)
    vehicle = vehicle_of(system, vehicle, where="iso8608_response")
    if track_width is None:
        track_width = vehicle_track_width(vehicle)
    spectrum = Iso8608Spectrum.unbounded(road_class, tracks=tracks, track_width=track_width)
    return road_psd_response(system, freqs_hz, speed=speed, spectrum=spectrum, vehicle=vehicle,
                             outputs=outputs)

