"""Output channels: linear maps of the motion and the road inputs.

Every channel is ``y = Cq q + Cv q' + Ca q'' + Dh h + Dhd h'`` with constant
rows (:func:`channel_matrices`), so the same matrices serve the time
response (:mod:`ridecomfort.dynamics.simulate`) and the frequency response
(``y(w) = (Cq + i w Cv - w² Ca) q(w) + (Dh + i w Dhd) h(w)``).

Channels
--------
A channel is a :class:`Channel` value (kind, target, quantity); its text
form, ``str(channel)``, is its name in results and tables, and
:meth:`Channel.parse` reads it back (the one parser of channel names: the
functions that take channels take a :class:`Channel` or its name).

=================================  ===========================================  ========
name                               quantity                                     unit
=================================  ===========================================  ========
``body.z``, ``a2.roll``, ...       a generalized coordinate (also ``:disp``)    m, rad
``<dof>:vel``, ``<dof>:acc``       its velocity, acceleration                   m/s, m/s²
``body@x=1.2,y=0.4:acc``           vertical motion of a body point (C-2):    m/s²
                                   ``w = z - y roll + x pitch``; also ``:disp``,
                                   ``:vel``; plane model ``body@x=1.2:acc``
                                   (:class:`BodyPoint`)
``w1L:travel``                     suspension travel at a wheel, compression    m
                                   positive (below)
``w1L:tire_force``                 dynamic tire force, compression positive     N
=================================  ===========================================  ========

An added mass's CG moves with its ``z`` coordinate (one-point and
multi-point masses alike), so its vertical acceleration is ``a1.z:acc``.

Wheels (labels ``w1L``, ``w1R``, ...; plane ``w1``), at (x_j, y_j), road
input h:

- with unsprung masses (wheel coordinate z_w): travel ``z_w - w(x_j, y_j)``,
  tire force ``c_g (h - z_w) + k_g (h' - z_w')``;
- a solid axle j (beam bounce z_a, roll φ_a; a beam point at y rises by
  ``z_a - y φ_a``, CONTRACT.md section 5): travel at the spring of that
  side, ``(z_a ∓ s φ_a) - w(x_j, ±s)``, and tire force
  ``c_g (h - (z_a ∓ b φ_a)) + k_g (h' - (z_a' ∓ b φ_a'))``;
- reduced model (massless wheel, spring c_S of paper eq. 1 in series with
  the tire): travel ``h - w(x_j, y_j)``, the deflection of that series
  spring (suspension and tire together), and tire force
  ``c_S (h - w) + k_w (h' - w')``, the force the series element carries,
  plus, with an anti-roll bar on the axle, the bar's force at that wheel
  (the massless wheel passes all of it to the road).

Every tire force is the road's reaction at the wheel, ``S_k h + D_k h' -
Kh[:, k] q - Bh[:, k] q'``: its motion part is the wheel's column of Kh and
Bh (the energies are symmetric), and S, D, the road-to-road rates, are the
tire's rate alone (each tire acts on one wheel or beam) except in the reduced
model with a bar, where the bar couples the axle's two road inputs; S is read
from the same column (its body.z member is c_S, the rest is the bar's rate
times the difference of the two wheels' body rows).

The static load is not included: all channels are motions and forces about
static equilibrium.  The rates are read from the system itself, the wheel's
column of Kh and Bh, so the channels follow whatever matrices are simulated.
"""

from __future__ import annotations

import math
import re
from collections.abc import Iterable
from dataclasses import dataclass

import numpy as np

from ..exceptions import InputError
from .limits import BODY_COORDINATE

__all__ = [
    "BodyPoint",
    "Channel",
    "ChannelMatrices",
    "CHANNEL_KINDS",
    "QUANTITIES",
    "WHEEL_QUANTITIES",
    "channel_matrices",
    "dof_channels",
    "dof_unit",
    "derived_channels",
    "main_channels",
    "channel_help",
    "as_channel",
]

#: Quantities a coordinate or body point can be asked for.
QUANTITIES = ("disp", "vel", "acc")
#: Quantities of a wheel: suspension travel, dynamic tire force.
WHEEL_QUANTITIES = ("travel", "tire_force")
#: What a channel measures: a coordinate, a body point, a wheel.
CHANNEL_KINDS = ("dof", "body", "wheel")
_KIND_QUANTITIES = {"dof": QUANTITIES, "body": QUANTITIES, "wheel": WHEEL_QUANTITIES}


def _number(value: float) -> str:
    """The shortest text that reads back as `value`: ``1.2``, ``-1``, ``2.5e-05``."""
    text = repr(float(value))
    return text[:-2] if text.endswith(".0") else text


@dataclass(frozen=True)
class BodyPoint:
    """A point of the main body, (x, y) m from its CG (x forward, y left; CONTRACT.md section 2).

    It moves vertically by ``w = z - y roll + x pitch`` (paper C-2).  Its
    text form is ``body@x=1.2,y=0.4`` (``y`` left out when 0: ``body@x=1.2``,
    the form of the plane model), read by :meth:`parse`.

    Attributes
    ----------
    x, y : float, m
        Within :data:`~ridecomfort.dynamics.limits.BODY_COORDINATE` (``|x|``,
        ``|y|`` <= 100 m, the vehicle file's range of positions).
    """

    x: float
    y: float = 0.0

    def __post_init__(self):
        for key in ("x", "y"):
            object.__setattr__(self, key, BODY_COORDINATE.check(f"point: {key}",
                                                                getattr(self, key)))

    def __str__(self) -> str:
        y = f",y={_number(self.y)}" if self.y != 0.0 else ""
        return f"body@x={_number(self.x)}{y}"

    @classmethod
    def parse(cls, text: str, *, where: str = "point") -> BodyPoint:
        """A body point from its text form ``body@x=X[,y=Y]`` (keys in any order).

        Parameters
        ----------
        text : str
        where : str
            The head of the error messages (the parameter or option the text
            came from).

        Raises
        ------
        InputError
            Not of that form, x missing, a key given twice, a value that is
            not a finite number.
        """
        raw = str(text).strip()
        head, at, args = raw.partition("@")
        if head.strip().lower() != "body" or not at:
            raise InputError(f"{where}: expected body@x=X[,y=Y] (m from the body CG), got "
                             f"{raw!r}")
        vals: dict[str, float] = {}
        for item in args.split(","):
            key, eq, val = item.partition("=")
            key = key.strip().lower()
            if not eq or key not in ("x", "y") or key in vals:
                raise InputError(f"{where}: expected body@x=X[,y=Y] (m from the body CG), got "
                                 f"{item.strip()!r} in {raw!r}")
            vals[key] = BODY_COORDINATE.check(f"{where}: {key}", val.strip())
        if "x" not in vals:
            raise InputError(f"{where}: x is required in {raw!r}, e.g. body@x=1.2,y=0.4")
        return cls(vals["x"], vals.get("y", 0.0))


@dataclass(frozen=True)
class Channel:
    """What an output measures: ``y = Cq q + Cv q' + Ca q'' + Dh h + Dhd h'`` (module docstring).

    Make one with :meth:`dof`, :meth:`body` or :meth:`wheel`; ``str()`` is
    its name (``body.z:acc``, ``body@x=1.2,y=0.4:acc``, ``w1L:travel``),
    :meth:`parse` reads a name.  Whether the coordinate or wheel exists is
    checked against a system by :func:`channel_matrices`.

    Attributes
    ----------
    kind : {"dof", "body", "wheel"}
        :data:`CHANNEL_KINDS`.
    target : str or BodyPoint
        A coordinate name (``"body.z"``), a :class:`BodyPoint`, or a wheel
        label (``"w1L"``).
    quantity : str
        ``"disp"``, ``"vel"``, ``"acc"`` (:data:`QUANTITIES`) of a coordinate
        or body point; ``"travel"``, ``"tire_force"`` (:data:`WHEEL_QUANTITIES`)
        of a wheel.
    """

    kind: str
    target: str | BodyPoint
    quantity: str = "disp"

    def __post_init__(self):
        if self.kind not in CHANNEL_KINDS:
            raise InputError(f"channel: kind must be one of {', '.join(CHANNEL_KINDS)}, got "
                             f"{self.kind!r}")
        allowed = _KIND_QUANTITIES[self.kind]
        if self.quantity not in allowed:
            what = {"dof": "of a coordinate", "body": "of a body point",
                    "wheel": "of a wheel"}[self.kind]
            raise InputError(f"channel: quantity {what} must be one of {', '.join(allowed)}, "
                             f"got {self.quantity!r}")
        if (self.kind == "body") != isinstance(self.target, BodyPoint) or (
                self.kind != "body" and not (isinstance(self.target, str) and self.target)):
            need = "a BodyPoint" if self.kind == "body" else "a non-empty name"
            raise InputError(f"channel: the target of a {self.kind} channel must be {need}, "
                             f"got {self.target!r}")

    @classmethod
    def dof(cls, name: str, quantity: str = "disp") -> Channel:
        """A generalized coordinate's displacement, velocity or acceleration."""
        return cls("dof", name, quantity)

    @classmethod
    def body(cls, point: BodyPoint, quantity: str = "disp") -> Channel:
        """The vertical motion of a body point."""
        return cls("body", point, quantity)

    @classmethod
    def wheel(cls, label: str, quantity: str) -> Channel:
        """A wheel's suspension travel or dynamic tire force."""
        return cls("wheel", label, quantity)

    def __str__(self) -> str:
        if self.kind == "wheel":
            return f"{self.target}:{self.quantity}"
        return str(self.target) + ("" if self.quantity == "disp" else f":{self.quantity}")

    @classmethod
    def parse(cls, text: str) -> Channel:
        """A channel from its name (module docstring); the inverse of ``str()``.

        ``<dof>[:disp|:vel|:acc]``, ``body@x=X[,y=Y][:disp|:vel|:acc]``,
        ``<wheel>:travel``, ``<wheel>:tire_force``.

        Raises
        ------
        InputError
            A name of none of these forms, naming the accepted ones.
        """
        raw = str(text).strip()
        if raw.startswith("body@"):
            point, _, q = raw.partition(":")
            q = q or "disp"
            if q not in QUANTITIES:
                raise InputError(f"channel {raw!r}: quantity must be one of "
                                 f"{', '.join(QUANTITIES)}, got {q!r}")
            return cls.body(BodyPoint.parse(point, where=f"channel {raw!r}"), q)
        head, _, q = raw.partition(":")
        if not head:
            raise InputError(f"channel {raw!r}: expected a coordinate with :disp, :vel or "
                             f":acc, body@x=X[,y=Y]:acc, or a wheel with :travel or :tire_force")
        if q in WHEEL_QUANTITIES:
            return cls.wheel(head, q)
        q = q or "disp"
        if q not in QUANTITIES:
            raise InputError(f"channel {raw!r}: quantity of a coordinate must be one of "
                             f"{', '.join(QUANTITIES)} (of a wheel: "
                             f"{', '.join(WHEEL_QUANTITIES)}), got {q!r}")
        return cls.dof(head, q)


def as_channel(item: Channel | str) -> Channel:
    """A :class:`Channel`, or a channel name read by :meth:`Channel.parse`."""
    return item if isinstance(item, Channel) else Channel.parse(item)


@dataclass(frozen=True, eq=False)
class ChannelMatrices:
    """Rows of ``y = Cq q + Cv q' + Ca q'' + Dh h + Dhd h'``, one per channel.

    Attributes
    ----------
    names : tuple of str
    units : tuple of str
    Cq, Cv, Ca : ndarray, shape (n_ch, n_dof)
    Dh, Dhd : ndarray, shape (n_ch, n_inputs)
    """

    names: tuple[str, ...]
    units: tuple[str, ...]
    Cq: np.ndarray
    Cv: np.ndarray
    Ca: np.ndarray
    Dh: np.ndarray
    Dhd: np.ndarray

    def evaluate(self, q: np.ndarray, qd: np.ndarray, qdd: np.ndarray, h: np.ndarray,
                 hd: np.ndarray) -> np.ndarray:
        """The channels for motions and inputs shaped (n_dof, n_t) and (n_inputs, n_t).

        Returns
        -------
        ndarray, shape (n_ch, n_t)
        """
        return (self.Cq @ q + self.Cv @ qd + self.Ca @ qdd + self.Dh @ h + self.Dhd @ hd)


@dataclass(frozen=True)
class _Wheel:
    label: str  # w1L
    input: int  # column of Kh, Bh
    x: float
    y: float
    dof: int | None  # its z coordinate, or its solid axle's beam z (None in the reduced model)
    roll: int | None = None  # its solid axle's beam roll
    spring_y: float | None = None  # a solid axle: the lateral position of its side's spring
    partner: int | None = None  # the input of the other wheel of its axle


def _index(system) -> dict[str, int]:
    return {name: i for i, name in enumerate(system.dof)}


def _body_gradient(system, x: float, y: float) -> np.ndarray:
    """Row g with g @ q = w(x, y) = z - y roll + x pitch (C-2)."""
    idx = _index(system)
    g = np.zeros(len(system.dof))
    if "body.z" not in idx:
        raise InputError("channels: the system has no body.z coordinate")
    g[idx["body.z"]] = 1.0
    if "body.roll" in idx:
        g[idx["body.roll"]] = -y
    elif y != 0.0:
        raise InputError(f"channels: the plane model has no roll, so a body point needs y = 0, "
                         f"got y={y!r}")
    if "body.pitch" in idx:
        g[idx["body.pitch"]] = x
    return g


_INPUT = re.compile(r"^h(\d+)([LR]?)$")


def _wheels(system, vehicle) -> list[_Wheel]:
    """The wheels in input order, with positions from the vehicle or from the matrices."""
    idx = _index(system)
    out = []
    if vehicle is not None:
        if len(vehicle.wheels) != len(system.inputs):
            raise InputError(f"channels: the vehicle has {len(vehicle.wheels)} wheels but the "
                             f"system {len(system.inputs)} road inputs")
        for k, w in enumerate(vehicle.wheels):
            axle = vehicle.axles[w.axle]
            partner = next((j for j, o in enumerate(vehicle.wheels)
                            if o.axle == w.axle and j != k), None)
            if axle.kind == "solid":
                beam = f"axle{w.axle + 1}"
                out.append(_Wheel(w.label, k, float(w.x), float(w.y), idx[f"{beam}.z"],
                                  idx[f"{beam}.roll"],
                                  math.copysign(float(axle.spring_half_track), w.y), partner))
            else:
                out.append(_Wheel(w.label, k, float(w.x), float(w.y),
                                  idx.get(f"{w.label}.z"), partner=partner))
        return out
    # Without the vehicle: labels from the input names, positions from the
    # coupling of each wheel to the body (C row of the wheel, or the Kh column
    # of the reduced model), which is c (1, -y, x) on (z, roll, pitch); a solid
    # axle's wheel from its beam's column of Kh, c (1, -y) on (z_a, roll_a).
    Kh = np.asarray(system.Kh, dtype=float)
    C = np.asarray(system.C, dtype=float)
    labels = []
    for name in system.inputs:
        m = _INPUT.match(name)
        if m is None:
            raise InputError(f"channels: cannot tell the wheel of road input {name!r}")
        labels.append((m.group(1), m.group(2)))
    for k, (number, side) in enumerate(labels):
        label = f"w{number}{side}"
        partner = next((j for j, o in enumerate(labels) if o[0] == number and j != k), None)
        beam = f"axle{number}"
        if f"{beam}.z" in idx:
            za, ra = idx[f"{beam}.z"], idx[f"{beam}.roll"]
            c = Kh[za, k]
            x = C[za, idx["body.pitch"]] / C[za, idx["body.z"]]
            out.append(_Wheel(label, k, float(x), float(-Kh[ra, k] / c), za, ra, None, partner))
            continue
        dof = idx.get(f"{label}.z")
        coupling = -C[dof] if dof is not None else Kh[:, k]
        c = coupling[idx["body.z"]]
        x = coupling[idx["body.pitch"]] / c if "body.pitch" in idx else 0.0
        y = -coupling[idx["body.roll"]] / c if "body.roll" in idx else 0.0
        out.append(_Wheel(label, k, float(x), float(y), dof, partner=partner))
    return out


def _road_rates(column: np.ndarray, w: _Wheel, g: np.ndarray, partner: _Wheel | None,
                system, what: str) -> tuple[float, float]:
    """(own, partner's) road-to-road rate of wheel `w` from its column of Kh (or Bh).

    With a wheel or beam coordinate the tire's rate, its member there.  In
    the reduced model ``column = (c + beta) g_w - beta g_partner`` (series
    spring c, bar rate beta per wheel): c is the body.z member, beta the
    rest's projection on ``g_w - g_partner``, which must account for all of
    it (module docstring).
    """
    if w.dof is not None:
        return float(column[w.dof]), 0.0
    c = float(column[_index(system)["body.z"]])
    rest = column - c * g
    scale = float(np.abs(column).max()) or 1.0
    if partner is None or not np.any(np.abs(rest) > 1e-12 * scale):
        beta = 0.0
    else:
        d = g - _body_gradient(system, partner.x, partner.y)
        beta = float(rest @ d / (d @ d))
        rest = rest - beta * d
    if np.any(np.abs(rest) > 1e-9 * scale):
        raise InputError(f"channels: the column {system.inputs[w.input]} of {what} is not "
                         f"that of a wheel at x={w.x:g}, y={w.y:g} (a series spring, with "
                         "or without a bar), so its tire force is not defined")
    return c + beta, -beta


def dof_unit(dof: str, quantity: str = "disp") -> str:
    """The unit of a coordinate's displacement, velocity or acceleration: m or rad, /s, /s²."""
    if quantity not in QUANTITIES:
        raise InputError(f"quantity: expected one of {', '.join(QUANTITIES)}, got {quantity!r}")
    base = "rad" if dof.endswith((".roll", ".pitch")) else "m"
    return {"disp": base, "vel": f"{base}/s", "acc": f"{base}/s²"}[quantity]


def dof_channels(system) -> tuple[str, ...]:
    """Displacement, velocity and acceleration of every coordinate, in the CSV order.

    ``body.z, ..., body.z:vel, body.z:acc, ...``: first every displacement
    (named by the coordinate), then ``<dof>:vel``, ``<dof>:acc`` per coordinate.
    """
    return tuple(system.dof) + tuple(str(Channel.dof(d, q)) for d in system.dof
                                     for q in ("vel", "acc"))


def derived_channels(system, vehicle=None) -> tuple[str, ...]:
    """Suspension travel and dynamic tire force per wheel: ``w1L:travel``, ``w1L:tire_force``."""
    labels = ([w.label for w in vehicle.wheels] if vehicle is not None
              else [w.label for w in _wheels(system, None)])
    return tuple(str(Channel.wheel(lab, q)) for lab in labels for q in WHEEL_QUANTITIES)


def main_channels(system, vehicle=None) -> tuple[str, ...]:
    """The channels of a summary: body and added-mass accelerations, travels, tire forces."""
    accs = [str(Channel.dof(d, "acc")) for d in system.dof
            if d.startswith("body.") or (d.startswith("a") and d.endswith(".z"))]
    return tuple(accs) + derived_channels(system, vehicle)


def channel_help() -> str:
    """The channel names accepted, for ``--help``."""
    return ("  <dof>[:disp|:vel|:acc]           a coordinate: body.z, body.pitch:acc, a1.z:acc\n"
            "  body@x=X[,y=Y][:disp|:vel|:acc]  vertical motion of a body point, m from the CG\n"
            "  <wheel>:travel                   suspension travel (compression > 0): w1L:travel\n"
            "  <wheel>:tire_force               dynamic tire force (compression > 0)")


def channel_matrices(system, vehicle=None, channels: Iterable[str] | None = None
                     ) -> ChannelMatrices:
    """The rows of ``y = Cq q + Cv q' + Ca q'' + Dh h + Dhd h'`` for named channels.

    Parameters
    ----------
    system : LinearSystem
        Numeric; its ``dof`` and ``inputs`` name the coordinates and road
        inputs (CONTRACT.md section 4).
    vehicle : Vehicle, optional
        Gives the wheel positions and labels; without it they are read from
        the matrices (each wheel's coupling to the body is ``c (1, -y, x)``).
    channels : iterable of Channel or str, optional
        :class:`Channel` values or their names (module docstring, read by
        :meth:`Channel.parse`); default :func:`derived_channels`.

    Returns
    -------
    ChannelMatrices
        Each row named as given: a name keeps its own spelling
        (``body@x=1.2,y=0:acc``), a :class:`Channel` is named ``str(channel)``.

    Raises
    ------
    InputError
        An unknown channel name, listing the accepted forms.
    """
    if system.symbolic:
        raise InputError("channels: need a numeric system (call system.numeric())")
    items = tuple(derived_channels(system, vehicle) if channels is None else channels)
    nd, ni = len(system.dof), len(system.inputs)
    rows = {k: np.zeros((len(items), nd)) for k in ("q", "v", "a")}
    drows = {k: np.zeros((len(items), ni)) for k in ("h", "hd")}
    names: list[str] = []
    units: list[str] = []
    idx = _index(system)
    wheels = None
    Kh = np.asarray(system.Kh, dtype=float)
    Bh = np.asarray(system.Bh, dtype=float)
    slot = {"disp": "q", "vel": "v", "acc": "a"}
    for r, item in enumerate(items):
        ch = as_channel(item)
        name = str(item).strip()        # a name keeps its own spelling; a Channel its str()
        names.append(name)
        q = ch.quantity
        if ch.kind == "body":
            rows[slot[q]][r] = _body_gradient(system, ch.target.x, ch.target.y)
            units.append(dof_unit("body.z", q))
            continue
        head = ch.target
        if ch.kind == "dof" and head in idx:
            rows[slot[q]][r, idx[head]] = 1.0
            units.append(dof_unit(head, q))
            continue
        if ch.kind == "wheel" and head in idx:
            raise InputError(f"channel {name!r}: quantity of a coordinate must be one of "
                             f"{', '.join(QUANTITIES)}, got {q!r}")
        if ch.kind == "wheel":
            if wheels is None:
                listed = _wheels(system, vehicle)
                wheels = {w.label: w for w in listed}
                by_input = {w.input: w for w in listed}
            if head not in wheels:
                raise InputError(f"channel {name!r}: unknown wheel {head!r}; expected one of "
                                 f"{', '.join(wheels)}")
            w = wheels[head]
            k = w.input
            if q == "tire_force":         # S h + D h' - Kh[:, k] q - Bh[:, k] q'
                g = _body_gradient(system, w.x, w.y)
                partner = None if w.partner is None else by_input[w.partner]
                rows["q"][r] = -Kh[:, k]
                rows["v"][r] = -Bh[:, k]
                for col, slot_h, what in ((Kh[:, k], "h", "Kh"), (Bh[:, k], "hd", "Bh")):
                    own, other = _road_rates(col, w, g, partner, system, what)
                    drows[slot_h][r, k] = own
                    if other:
                        drows[slot_h][r, w.partner] = other
                units.append("N")
            elif w.roll is not None:      # solid axle: (z_a ∓ s φ_a) - w(x, ±s)
                if w.spring_y is None:
                    raise InputError(f"channel {name!r}: the travel of a solid axle's wheel "
                                     "is taken at its spring, whose position needs the "
                                     "vehicle (spring_half_track)")
                rows["q"][r] = -_body_gradient(system, w.x, w.spring_y)
                rows["q"][r, w.dof] += 1.0
                rows["q"][r, w.roll] -= w.spring_y
                units.append("m")
            elif w.dof is not None:       # unsprung: z_w - w
                rows["q"][r] = -_body_gradient(system, w.x, w.y)
                rows["q"][r, w.dof] += 1.0
                units.append("m")
            else:                         # reduced: h - w
                rows["q"][r] = -_body_gradient(system, w.x, w.y)
                drows["h"][r, k] = 1.0
                units.append("m")
            continue
        raise InputError(f"channel {name!r}: unknown; expected a coordinate "
                         f"({', '.join(system.dof[:3])}, ...) with :disp, :vel or :acc, "
                         f"body@x=X[,y=Y]:acc, or a wheel with :travel or :tire_force")
    return ChannelMatrices(tuple(names), tuple(units), rows["q"], rows["v"], rows["a"],
                           drows["h"], drows["hd"])

