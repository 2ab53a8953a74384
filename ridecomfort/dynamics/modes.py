"""Natural frequencies, mode shapes and damping (CONTRACT.md section 7).

Undamped modes solve the symmetric generalized eigenproblem

    C v = w^2 M v

(:func:`scipy.linalg.eigh`).  Damped modes are the eigenvalues ``lambda`` of
``-L`` of the paper's eq. (3) (the poles): damped frequency ``Im lambda / 2 pi``,
natural frequency ``|lambda| / 2 pi``, damping ratio ``-Re lambda / |lambda|``,
one entry per complex-conjugate pair.  An overdamped mode has two real poles
``l1, l2``; it is listed once with damped frequency 0, natural frequency
``sqrt(l1 l2) / 2 pi`` and damping ratio ``-(l1 + l2) / (2 sqrt(l1 l2))`` (> 1),
the values the same formulas give for a single-DOF oscillator
``l = -zeta wn +- wn sqrt(zeta^2 - 1)``.

Each mode is named by its dominant coordinate: the one with the largest
kinetic-energy share ``M_ii |v_i|^2 / sum_k M_kk |v_k|^2``.  The vehicle's M
is diagonal (CONTRACT.md section 5: T has no cross terms), so these are exactly
the shares of the mode's kinetic energy; for a general M only its diagonal is
used, which keeps every share in [0, 1] with sum 1.

Shapes are normalised so that the component of largest magnitude is ``+1``
(the first such one on ties), which also fixes the sign.

Each mode also gets a name for people (:func:`mode_name`), read from the DOF
names alone, so it works for any vehicle the description allows: the
coordinates are grouped into parts (``body``; an added mass ``a3``; an axle
``j`` made of its wheels ``w{j}L.z``, ``w{j}R.z``, ``w{j}.z`` or of a solid
axle's ``axle{j}.z``, ``axle{j}.roll``), the part with the largest
kinetic-energy share names the mode, and its motion inside the part the
kind: body ``bounce`` (z), ``pitch``, ``roll``; an axle ``hop`` when its two
wheels move in phase (or its ``axle{j}.z`` dominates) and ``tramp`` when they
move against each other (or ``axle{j}.roll`` dominates); a single wheel's
``hop`` when the other wheel of its axle hardly moves.  A second motion with
at least a quarter of the part's energy is added (``body pitch with
bounce``).
"""

from __future__ import annotations

import html
import math
import re
from dataclasses import dataclass
from typing import Any

import numpy as np

from ..exceptions import InputError
from ..model.system import LinearSystem
from .statespace import state_form

__all__ = ["ModalResult", "modes", "energy_shares", "mode_name", "shape_text"]

#: Relative size below which a pole's imaginary part counts as zero (real pole).
_REAL_TOL = 1e-9


@dataclass(frozen=True, eq=False)
class ModalResult:
    """Undamped and damped modes of a linear system, each sorted by frequency.

    Attributes
    ----------
    dof : tuple of str
        Coordinate names, the rows of the shapes.
    undamped_hz : ndarray, shape (n_dof,), Hz
        Undamped natural frequencies ``w / 2 pi`` from ``C v = w^2 M v``, ascending.
    shapes : ndarray, shape (n_dof, n_dof)
        Undamped mode shapes as columns, largest-magnitude component ``+1``.
    undamped_dominant : tuple of str
        Dominant DOF of each undamped mode by kinetic-energy share.
    undamped_share : ndarray, shape (n_dof,)
        That DOF's share, in (0, 1].
    damped_hz : ndarray, shape (n_modes,), Hz
        Damped frequency ``Im lambda / 2 pi``; 0 for an overdamped mode.  Ascending
        (ties by natural frequency).
    natural_hz : ndarray, shape (n_modes,), Hz
        ``|lambda| / 2 pi`` (overdamped: ``sqrt(l1 l2) / 2 pi``).
    damping_ratio : ndarray, shape (n_modes,)
        ``-Re lambda / |lambda|`` (overdamped: ``-(l1 + l2) / (2 sqrt(l1 l2))``).
    poles : ndarray, shape (n_modes, 2), complex, 1/s
        The two eigenvalues of ``-L`` of each mode: ``(lambda, conj lambda)``
        with ``Im lambda > 0``, or the two real poles of an overdamped mode.
    damped_shapes : ndarray, shape (n_dof, n_modes), complex
        The displacement part of the eigenvector of ``-L`` for ``poles[:, 0]``,
        largest-magnitude component ``1``.
    damped_dominant : tuple of str
    damped_share : ndarray, shape (n_modes,)
    undamped_names, damped_names : tuple of str
        The modes' names for people (:func:`mode_name`): ``"body bounce"``,
        ``"axle 1 hop"``, ``"axle 1 tramp"``, ...
    undamped_energy : ndarray, shape (n_dof, n_dof)
        Kinetic-energy share of every coordinate in every undamped mode
        (:func:`energy_shares` of :attr:`shapes`; columns sum to 1).
    """

    dof: tuple[str, ...]
    undamped_hz: np.ndarray
    shapes: np.ndarray
    undamped_dominant: tuple[str, ...]
    undamped_share: np.ndarray
    damped_hz: np.ndarray
    natural_hz: np.ndarray
    damping_ratio: np.ndarray
    poles: np.ndarray
    damped_shapes: np.ndarray
    damped_dominant: tuple[str, ...]
    damped_share: np.ndarray
    undamped_names: tuple[str, ...] = ()
    damped_names: tuple[str, ...] = ()
    undamped_energy: np.ndarray | None = None

    def to_dict(self) -> dict[str, Any]:
        """The JSON form: ``{"undamped": [...], "damped": [...]}``, each sorted by frequency.

        ``undamped`` entries: ``frequency_hz``, ``name``, ``dominant``,
        ``share``, ``shape`` (``{dof: value}``); ``damped`` entries:
        ``frequency_hz`` (damped), ``natural_hz``, ``damping_ratio``,
        ``name``, ``dominant``, ``share``.  A damping ratio that is not finite
        (a pole at 0) is ``None``.
        """
        undamped = [
            {"frequency_hz": float(f), "name": n, "dominant": d, "share": float(s),
             "shape": {name: float(v) for name, v in zip(self.dof, self.shapes[:, k],
                                                         strict=True)}}
            for k, (f, n, d, s) in enumerate(zip(self.undamped_hz, self.undamped_names,
                                                 self.undamped_dominant, self.undamped_share,
                                                 strict=True))
        ]
        damped = [
            {"frequency_hz": float(f), "natural_hz": float(fn),
             "damping_ratio": float(z) if math.isfinite(z) else None,
             "name": n, "dominant": d, "share": float(s)}
            for f, fn, z, n, d, s in zip(self.damped_hz, self.natural_hz, self.damping_ratio,
                                         self.damped_names, self.damped_dominant,
                                         self.damped_share, strict=True)
        ]
        return {"undamped": undamped, "damped": damped}

    def shape_text(self, k: int, *, count: int = 3) -> str:
        """The undamped mode `k`'s shape, compactly: :func:`shape_text`."""
        return shape_text(self.dof, self.shapes[:, k], self._shares[:, k], count=count)

    @property
    def _shares(self) -> np.ndarray:
        if self.undamped_energy is not None:
            return self.undamped_energy
        part = np.abs(self.shapes) ** 2
        return part / part.sum(axis=0)

    def __repr__(self) -> str:
        return (f"<ModalResult: {len(self.dof)} DOF, undamped "
                + ", ".join(f"{f:.3g} Hz {n}" for f, n in zip(self.undamped_hz,
                                                               self.undamped_names,
                                                               strict=True)) + ">")

    def _repr_html_(self) -> str:
        """The undamped and damped modes as HTML tables (Jupyter)."""
        def row(cells) -> str:
            return "<tr>" + "".join(f"<td>{html.escape(str(c))}</td>" for c in cells) + "</tr>"

        und = "".join(row((k + 1, f"{f:.3f}", n, self.shape_text(k)))
                      for k, (f, n) in enumerate(zip(self.undamped_hz, self.undamped_names,
                                                     strict=True)))
        dam = "".join(row((k + 1, f"{fd:.3f}" if fd > 0 else "overdamped", f"{fn:.3f}",
                           f"{z:.3f}", n))
                      for k, (fd, fn, z, n) in enumerate(zip(
                          self.damped_hz, self.natural_hz, self.damping_ratio,
                          self.damped_names, strict=True)))
        return ("<p>undamped modes (C v = w² M v)</p><table><thead><tr><th>#</th>"
                "<th>f [Hz]</th><th>mode</th><th>shape</th></tr></thead><tbody>" + und +
                "</tbody></table><p>damped modes (eigenvalues of -L, paper eq. 3)</p><table>"
                "<thead><tr><th>#</th><th>fd [Hz]</th><th>fn [Hz]</th><th>zeta</th>"
                "<th>mode</th></tr></thead><tbody>" + dam + "</tbody></table>")


# -- names ---------------------------------------------------------------------------------

_DOF = re.compile(r"^(?:(?P<body>body)|a(?P<mass>\d+)|w(?P<wheel>\d+)(?P<side>[LR]?)|"
                  r"axle(?P<axle>\d+))\.(?P<axis>z|roll|pitch)$")
_BODY_MOTION = {"z": "bounce", "pitch": "pitch", "roll": "roll"}
#: Share of a part's energy a second motion needs to be named too.
_SECOND = 0.25
#: Share of its axle's energy below which a wheel counts as still (a single wheel's hop).
_STILL = 0.1


def _parts(dof: tuple[str, ...]) -> list[tuple[str, str, str, str]]:
    """Per DOF: (part, kind, axis, side); kind body, mass, wheel, axle or other."""
    out = []
    for name in dof:
        m = _DOF.match(name)
        if m is None:
            out.append((name, "other", "", ""))
        elif m["body"]:
            out.append(("body", "body", m["axis"], ""))
        elif m["mass"]:
            out.append((f"a{m['mass']}", "mass", m["axis"], ""))
        elif m["wheel"]:
            out.append((f"axle {m['wheel']}", "wheel", m["axis"], m["side"]))
        else:
            out.append((f"axle {m['axle']}", "axle", m["axis"], ""))
    return out


def mode_name(dof, shape, shares) -> str:
    """A mode's name for people, from the DOF names, its shape and energy shares (module docstring).

    Parameters
    ----------
    dof : sequence of str
    shape : array_like, shape (n_dof,), real or complex
        Normalised so the largest component is 1 (the signs of the real
        parts tell in phase from out of phase).
    shares : array_like, shape (n_dof,)
        Kinetic-energy shares (:func:`energy_shares`).

    Returns
    -------
    str
        ``"body bounce"``, ``"body pitch with bounce"``, ``"a1 bounce"``,
        ``"axle 1 hop"``, ``"axle 2 tramp"``, ``"w1L hop"``, ...
    """
    parts = _parts(tuple(dof))
    v = np.real(np.asarray(shape))
    e = np.asarray(shares, dtype=float)
    energy: dict[str, float] = {}
    for (part, *_), x in zip(parts, e, strict=True):
        energy[part] = energy.get(part, 0.0) + float(x)
    ranked = sorted(energy, key=lambda p: -energy[p])
    top = ranked[0]
    name = _part_motion(top, [(i, *rest) for i, (part, *rest) in enumerate(parts)
                              if part == top], dof, v, e, energy[top] or 1.0)
    if " with " not in name and len(ranked) > 1 and energy[ranked[1]] >= _SECOND * energy[top]:
        name += f" with {ranked[1]}"
    return name


def _part_motion(top: str, members: list, dof, v: np.ndarray, e: np.ndarray,
                 total: float) -> str:
    """How the part `top` moves: members are (index, kind, axis, side) of its coordinates."""
    kind = members[0][1]
    if kind == "other":
        return top
    if kind in ("body", "mass"):
        motions = sorted(((e[i], axis) for i, _, axis, _ in members), reverse=True)
        name = f"{top} {_BODY_MOTION[motions[0][1]]}"
        if len(motions) > 1 and motions[1][0] >= _SECOND * total:
            name += f" with {_BODY_MOTION[motions[1][1]]}"
        return name
    if kind == "axle":
        by_axis = {axis: e[i] for i, _, axis, _ in members}
        return f"{top} {'tramp' if by_axis.get('roll', 0) > by_axis.get('z', 0) else 'hop'}"
    sides = {side: i for i, _, _, side in members}
    if "L" in sides and "R" in sides:
        left, right = sides["L"], sides["R"]
        if min(e[left], e[right]) < _STILL * total:
            moving = left if e[left] >= e[right] else right
            return f"{dof[moving].split('.')[0]} hop"
        return f"{top} {'hop' if v[left] * v[right] > 0 else 'tramp'}"
    return f"{top} hop"


def shape_text(dof, shape, shares, *, count: int = 3, floor: float = 0.02) -> str:
    """A shape compactly: its largest components by energy share, with signs.

    ``"body.pitch +1.00, body.z -0.41, a1.z +0.35"``: at most `count`
    components, each with at least `floor` of the mode's kinetic energy (the
    largest always), in the order of their share, scaled so that the one
    with the largest share is +1 (m and rad alike, as the shapes are).
    """
    v = np.real(np.asarray(shape))
    e = np.asarray(shares, dtype=float)
    order = [int(i) for i in np.argsort(-e, kind="stable")]
    chosen = [i for i in order[:count] if e[i] >= floor] or order[:1]
    pivot = v[chosen[0]] if v[chosen[0]] != 0 else 1.0
    return ", ".join(f"{dof[i]} {v[i] / pivot:+.2f}" for i in chosen)


def energy_shares(M: np.ndarray, v: np.ndarray) -> np.ndarray:
    """Kinetic-energy share of each coordinate in mode shape(s) `v`.

    Parameters
    ----------
    M : ndarray, shape (n_dof, n_dof), kg and kg m²
    v : ndarray, shape (n_dof,) or (n_dof, k), real or complex

    Returns
    -------
    ndarray, shape like `v`, real, in [0, 1]
        ``M_ii |v_i|^2 / sum_k M_kk |v_k|^2`` per column; sums to 1.  Exact
        kinetic-energy shares for a diagonal M (the vehicle's); the diagonal
        of a general M.
    """
    v = np.asarray(v)
    d = np.real(np.diag(M))
    part = d.reshape((-1,) + (1,) * (v.ndim - 1)) * np.abs(v) ** 2
    return part / part.sum(axis=0)


def _normalise(v: np.ndarray) -> np.ndarray:
    """Columns scaled so that the largest-magnitude entry is +1 (first on ties)."""
    mag = np.abs(v)
    # a tolerance on ties so round-off does not flip which entry is chosen
    top = mag.max(axis=0)
    idx = np.argmax(mag >= top * (1 - 1e-9), axis=0)
    pivot = v[idx, np.arange(v.shape[1])]
    return v / pivot


def _dominant(shares: np.ndarray) -> np.ndarray:
    """Row of the largest share per column; the first one on (round-off) ties."""
    if shares.shape[1] == 0:
        return np.zeros(0, dtype=int)
    top = shares.max(axis=0)
    return np.argmax(shares >= top - 1e-9 * np.abs(top), axis=0)


def _mac(a: np.ndarray, b: np.ndarray) -> float:
    return float(abs(np.vdot(a, b)) ** 2 / (np.vdot(a, a).real * np.vdot(b, b).real))


def _pair_real(poles: np.ndarray, vecs: np.ndarray) -> list[tuple[int, int]]:
    """Pair real poles into overdamped modes, most similar shapes first (greedy MAC)."""
    left = list(range(len(poles)))
    pairs = []
    while left:
        best = None
        for a_i, a in enumerate(left):
            for b in left[a_i + 1:]:
                score = _mac(vecs[:, a], vecs[:, b])
                if best is None or score > best[0] + 1e-12:
                    best = (score, a, b)
        _, a, b = best
        pairs.append((a, b))
        left.remove(a)
        left.remove(b)
    return pairs


def modes(system: LinearSystem) -> ModalResult:
    """Undamped and damped modes of ``M q'' + B q' + C q = F``.

    Parameters
    ----------
    system : LinearSystem
        Numeric (symbolic systems are made numeric with their recorded values).
        M must be symmetric positive definite and C symmetric.

    Returns
    -------
    ModalResult

    Raises
    ------
    InputError
        If M is not positive definite.
    """
    import scipy.linalg

    if system.symbolic:
        system = system.numeric()
    M = np.asarray(system.M, dtype=float)
    C = np.asarray(system.C, dtype=float)
    dof = tuple(system.dof)
    n_dof = len(dof)

    # -- undamped: C v = w^2 M v ------------------------------------------------
    try:
        w2, vec = scipy.linalg.eigh(0.5 * (C + C.T), 0.5 * (M + M.T))
    except np.linalg.LinAlgError:
        raise InputError("modes: the inertia matrix M must be symmetric positive definite")\
            from None
    w2 = np.clip(w2, 0.0, None)  # round-off on a zero-stiffness mode
    order = np.argsort(w2, kind="stable")
    w2, vec = w2[order], vec[:, order]
    shapes = _normalise(vec)
    shares = energy_shares(M, shapes)
    dom = _dominant(shares)
    undamped_hz = np.sqrt(w2) / (2 * np.pi)

    # -- damped: eigenvalues of -L (paper eq. 3) ---------------------------------
    sf = state_form(system)
    lam, evec = scipy.linalg.eig(sf.A)
    disp = evec[n_dof:, :]  # the q part of y = [q'; q]
    scale = np.maximum(np.abs(lam), np.finfo(float).tiny)
    is_real = np.abs(lam.imag) <= _REAL_TOL * scale
    upper = np.flatnonzero(~is_real & (lam.imag > 0))
    real_idx = np.flatnonzero(is_real)

    entries = []  # (damped_hz, natural_hz, zeta, pole_a, pole_b, shape)
    for k in upper:
        lk = lam[k]
        mag = abs(lk)
        entries.append((lk.imag / (2 * np.pi), mag / (2 * np.pi), -lk.real / mag,
                        lk, np.conj(lk), disp[:, k]))
    real_poles = lam[real_idx].real
    for a, b in _pair_real(real_poles, disp[:, real_idx]):
        la, lb = sorted((real_poles[a], real_poles[b]), reverse=True)
        prod = la * lb
        wn = math.sqrt(prod) if prod > 0 else 0.0
        zeta = -(la + lb) / (2 * wn) if wn > 0 else math.nan
        # shape of the slower pole (the one that dominates the decay)
        va = disp[:, real_idx[a] if real_poles[a] == la else real_idx[b]]
        entries.append((0.0, wn / (2 * np.pi), zeta, complex(la), complex(lb), va))
    entries.sort(key=lambda e: (e[0], e[1]))

    if entries:
        dshapes = _normalise(np.column_stack([e[5] for e in entries]))
    else:
        dshapes = np.zeros((n_dof, 0), dtype=complex)
    dshares = energy_shares(M, dshapes) if entries else np.zeros((n_dof, 0))
    ddom = _dominant(dshares)
    k_idx = np.arange(len(entries))
    return ModalResult(
        dof=dof,
        undamped_hz=undamped_hz,
        shapes=shapes,
        undamped_dominant=tuple(dof[i] for i in dom),
        undamped_share=shares[dom, np.arange(n_dof)],
        damped_hz=np.array([e[0] for e in entries], dtype=float),
        natural_hz=np.array([e[1] for e in entries], dtype=float),
        damping_ratio=np.array([e[2] for e in entries], dtype=float),
        poles=np.array([[e[3], e[4]] for e in entries], dtype=complex).reshape(-1, 2),
        damped_shapes=dshapes,
        damped_dominant=tuple(dof[i] for i in ddom),
        damped_share=dshares[ddom, k_idx],
        undamped_names=tuple(mode_name(dof, shapes[:, k], shares[:, k]) for k in range(n_dof)),
        damped_names=tuple(mode_name(dof, dshapes[:, k], dshares[:, k])
                           for k in range(len(entries))),
        undamped_energy=shares,
    )
