"""Hypothesis strategies that draw whole vehicle descriptions.

Related values are drawn together (an axle's data in one go, a mass with its
mounts), so failures shrink to small vehicles: 2 axles, no added mass.
"""

from __future__ import annotations

from hypothesis import assume
from hypothesis import strategies as st

from ridecomfort import Vehicle

positive = st.floats(min_value=0.05, max_value=20.0, allow_nan=False)


def _scaled(lo: float, hi: float):
    return st.floats(min_value=lo, max_value=hi, allow_nan=False, allow_infinity=False)


@st.composite
def axle_dicts(draw, *, spatial: bool, unsprung: bool, lever: bool = True) -> dict:
    d = {
        "x": draw(_scaled(-5.0, 5.0)),
        "spring": draw(_scaled(1e3, 1e6)),
        "damper": draw(st.one_of(st.just(0.0), _scaled(10.0, 5e4))),
    }
    if spatial:
        d["half_track"] = draw(_scaled(0.3, 1.3))
    if lever and draw(st.booleans()):
        d["lever_ratio"] = draw(_scaled(0.4, 1.5))
        if draw(st.booleans()):
            d["damper_lever_ratio"] = draw(_scaled(0.4, 1.5))
    if unsprung:
        d["tire"] = draw(_scaled(5e4, 3e6))
        d["unsprung_mass"] = draw(_scaled(10.0, 800.0))
        if draw(st.booleans()):
            d["tire_damping"] = draw(st.one_of(st.just(0.0), _scaled(1e-3, 2e3)))
    elif draw(st.booleans()):
        d["tire"] = draw(st.one_of(st.just(float("inf")), _scaled(5e4, 3e6)))
    return d


@st.composite
def added_mass_dicts(draw, *, spatial: bool, kind: str | None = None) -> dict:
    kind = kind or draw(st.sampled_from(["one_point", "multi_point"]))
    d: dict = {"kind": kind, "mass": draw(_scaled(5.0, 3000.0)), "x": draw(_scaled(-4.0, 4.0))}
    if spatial:
        d["y"] = draw(_scaled(-1.0, 1.0))
    if kind == "one_point":
        d["spring"] = draw(_scaled(1e3, 1e7))
        d["damper"] = draw(st.one_of(st.just(0.0), _scaled(10.0, 1e4)))
        return d
    d["pitch_inertia"] = draw(_scaled(1.0, 1000.0))
    if spatial:
        d["roll_inertia"] = draw(_scaled(1.0, 1000.0))
    count = draw(st.integers(min_value=3 if spatial else 2, max_value=5))
    # corners first: front-left, rear-right, front-right, rear-left ...; then free points
    signs = [(1, 1), (-1, -1), (1, -1), (-1, 1), (1, 1)]
    mounts = []
    for k in range(count):
        sx, sy = signs[k]
        m = {"dx": sx * draw(_scaled(0.1, 0.8)), "spring": draw(_scaled(1e4, 2e6))}
        if spatial:
            m["dy"] = sy * draw(_scaled(0.1, 0.6))
        if draw(st.booleans()):
            m["damper"] = draw(st.one_of(st.just(0.0), _scaled(1e-3, 5e3)))
        mounts.append(m)
    if spatial:
        (x0, y0), (x1, y1), (x2, y2) = ((m["dx"], m["dy"]) for m in mounts[:3])
        assume(abs((x1 - x0) * (y2 - y0) - (x2 - x0) * (y1 - y0)) > 0.01)
    d["mount"] = mounts
    return d


@st.composite
def vehicle_dicts(draw, *, min_axles: int = 2, max_axles: int = 4, model: str | None = None,
                  unsprung: bool | None = None, max_added: int = 2,
                  kind: str | None = None, elements: bool = True) -> dict:
    """A valid description as a plain mapping (CONTRACT.md section 3).

    With `elements`, also the elements beyond the paper (anti-roll bars, solid
    axles, masses carried by masses), drawn in every combination.
    """
    model = model or draw(st.sampled_from(["spatial", "plane"]))
    spatial = model == "spatial"
    unsprung = draw(st.booleans()) if unsprung is None else unsprung
    n_axles = draw(st.integers(min_value=min_axles, max_value=max_axles))
    axles = [draw(axle_dicts(spatial=spatial, unsprung=unsprung)) for _ in range(n_axles)]
    xs = [a["x"] for a in axles]
    assume(max(xs) - min(xs) > 0.5)
    body = {"mass": draw(_scaled(200.0, 30000.0)), "pitch_inertia": draw(_scaled(100.0, 3e5))}
    if spatial:
        body["roll_inertia"] = draw(_scaled(50.0, 5e4))
    n_added = draw(st.integers(min_value=0, max_value=max_added))
    added = [draw(added_mass_dicts(spatial=spatial, kind=kind)) for _ in range(n_added)]
    d = {"model": model, "unsprung": unsprung, "body": body, "axle": axles}
    if draw(st.booleans()):
        d["gravity"] = draw(st.sampled_from([0.0, 1.62, 9.80665, 9.81]))
    if spatial and elements:
        for a in axles:
            if draw(st.booleans()):
                a["anti_roll"] = draw(_scaled(1e3, 3e5))
        if unsprung and draw(st.booleans()):
            a = axles[draw(st.integers(0, len(axles) - 1))]
            a["kind"] = "solid"
            mu = a.pop("unsprung_mass")
            a.update(axle_mass=2 * mu, axle_roll_inertia=draw(_scaled(5.0, 500.0)),
                     spring_half_track=a["half_track"] * draw(_scaled(0.4, 0.9)))
    for i, am in enumerate(added):
        am["name"] = f"mass {i + 1}"
        if elements and i and draw(st.booleans()):
            c = draw(st.integers(0, i - 1))                    # an earlier mass: no cycles
            if added[c]["kind"] == "one_point" and am["kind"] == "multi_point":
                continue                                       # a point carries no rigid body
            am["on"] = added[c]["name"]
            if added[c]["kind"] == "one_point":
                am["x"] = 0.0
                if spatial:
                    am["y"] = 0.0
    if added:
        d["added_mass"] = added
    return d


@st.composite
def vehicles(draw, **kwargs) -> Vehicle:
    """A valid :class:`Vehicle` (see :func:`vehicle_dicts` for the options)."""
    return Vehicle.from_dict(draw(vehicle_dicts(**kwargs)))
