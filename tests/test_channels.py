"""Output channels as linear maps of q, q', q'', h, h' (ridecomfort.dynamics.channels).

The reference systems are written out by hand from the energies of CONTRACT.md
section 5, independently of the assembly: the plane half car of the
``half-car`` example (seat, body bounce and pitch, two wheels) and a reduced
spatial two-axle car.
"""

import math

import numpy as np
import pytest
from numpy.testing import assert_allclose

from ridecomfort.derive.assembly import assemble
from ridecomfort.dynamics.channels import (
    BodyPoint,
    Channel,
    channel_matrices,
    derived_channels,
    dof_channels,
    main_channels,
)
from ridecomfort.examples import load_example
from ridecomfort.exceptions import InputError
from ridecomfort.model.system import LinearSystem
from ridecomfort.model.vehicle import Vehicle


def half_car_system(vehicle=None):
    """M, B, C, Kh, Bh of the ``half-car`` example written out by hand.

    q = (a1.z, body.z, body.pitch, w1.z, w2.z); seat at eX on spring cc,
    damper bc; wheel j at x_j on c_j = spring lever², k_j, tire cg_j, kg_j:
    Pi = 1/2 cc (z1 - z - eX th)² + sum 1/2 c_j (zw_j - z - x_j th)²
    + 1/2 cg_j (zw_j - h_j)².
    """
    v = vehicle or load_example("half-car")
    seat = v.added_masses[0]
    a1, a2 = v.axles
    x1, x2 = a1.x, a2.x
    c1, c2 = a1.spring * a1.lever_ratio**2, a2.spring * a2.lever_ratio**2
    k1, k2 = a1.damper * a1.damper_lever_ratio**2, a2.damper * a2.damper_lever_ratio**2
    g1, g2 = a1.tire, a2.tire
    d1, d2 = a1.tire_damping, a2.tire_damping
    e = seat.x

    def mat(s, s1, s2, t1, t2):
        return np.array([
            [s, -s, -s * e, 0, 0],
            [-s, s + s1 + s2, s * e + s1 * x1 + s2 * x2, -s1, -s2],
            [-s * e, s * e + s1 * x1 + s2 * x2, s * e**2 + s1 * x1**2 + s2 * x2**2,
             -s1 * x1, -s2 * x2],
            [0, -s1, -s1 * x1, s1 + t1, 0],
            [0, -s2, -s2 * x2, 0, s2 + t2],
        ], dtype=float)

    M = np.diag([seat.mass, v.body.mass, v.body.pitch_inertia, a1.unsprung_mass,
                 a2.unsprung_mass])
    C = mat(seat.spring, c1, c2, g1, g2)
    B = mat(seat.damper, k1, k2, d1, d2)
    Kh = np.zeros((5, 2))
    Kh[3, 0], Kh[4, 1] = g1, g2
    Bh = np.zeros((5, 2))
    Bh[3, 0], Bh[4, 1] = d1, d2
    return LinearSystem(M, B, C, Kh, Bh, v.dof, v.inputs, n=1, p=2, m=2), v


REDUCED_CAR = {
    "name": "reduced car", "model": "spatial", "unsprung": False,
    "body": {"mass": 1200.0, "roll_inertia": 450.0, "pitch_inertia": 1900.0},
    "axle": [
        {"x": 1.1, "half_track": 0.78, "spring": 30000.0, "damper": 2500.0,
         "lever_ratio": 0.9, "tire": 200000.0},
        {"x": -1.5, "half_track": 0.74, "spring": 26000.0, "damper": 2200.0,
         "tire": 200000.0},
    ],
}


def reduced_car_system():
    """Reduced spatial car, q = (z, roll, pitch), by hand from Pi = sum 1/2 c_S (w - h)².

    w at wheel (x, y) is g . q with g = (1, -y, x) (C-2), so
    C = sum c_S g g^T, Kh[:, k] = c_S g, and B, Bh likewise with k_w.
    """
    v = Vehicle.from_dict(REDUCED_CAR)
    C = np.zeros((3, 3))
    B = np.zeros((3, 3))
    Kh = np.zeros((3, 4))
    Bh = np.zeros((3, 4))
    for k, w in enumerate(v.wheels):
        a = v.axles[w.axle]
        g = np.array([1.0, -w.y, w.x])
        C += _series(a) * np.outer(g, g)
        B += a.damper * a.damper_lever_ratio**2 * np.outer(g, g)
        Kh[:, k] = _series(a) * g
        Bh[:, k] = a.damper * a.damper_lever_ratio**2 * g
    M = np.diag([v.body.mass, v.body.roll_inertia, v.body.pitch_inertia])
    return LinearSystem(M, B, C, Kh, Bh, v.dof, v.inputs, n=0, p=3, m=0), v


def _random_motion(system, rng, n_t=5):
    nd, ni = len(system.dof), len(system.inputs)
    return (rng.normal(size=(nd, n_t)), rng.normal(size=(nd, n_t)), rng.normal(size=(nd, n_t)),
            rng.normal(size=(ni, n_t)), rng.normal(size=(ni, n_t)))


def test_names_and_order():
    sys_, v = half_car_system()
    assert dof_channels(sys_)[:5] == v.dof
    assert dof_channels(sys_)[5:9] == ("a1.z:vel", "a1.z:acc", "body.z:vel", "body.z:acc")
    assert derived_channels(sys_, v) == ("w1:travel", "w1:tire_force", "w2:travel",
                                         "w2:tire_force")
    assert main_channels(sys_, v)[:3] == ("a1.z:acc", "body.z:acc", "body.pitch:acc")
    rs, rv = reduced_car_system()
    assert derived_channels(rs, rv)[:4] == ("w1L:travel", "w1L:tire_force", "w1R:travel",
                                            "w1R:tire_force")


def test_unsprung_wheel_channels_by_hand():
    sys_, v = half_car_system()
    rng = np.random.default_rng(1)
    q, qd, qdd, h, hd = _random_motion(sys_, rng)
    ch = channel_matrices(sys_, v, ["w2:travel", "w2:tire_force", "w1:tire_force"])
    y = ch.evaluate(q, qd, qdd, h, hd)
    a1, a2 = v.axles
    z, th, zw1, zw2 = q[1], q[2], q[3], q[4]
    assert_allclose(y[0], zw2 - (z + a2.x * th), rtol=1e-14, atol=1e-14)
    assert_allclose(y[1], a2.tire * (h[1] - zw2) + a2.tire_damping * (hd[1] - qd[4]),
                    rtol=1e-13)
    assert_allclose(y[2], a1.tire * (h[0] - zw1) + a1.tire_damping * (hd[0] - qd[3]),
                    rtol=1e-13)
    assert ch.units == ("m", "N", "N")


def test_reduced_wheel_channels_by_hand():
    sys_, v = reduced_car_system()
    rng = np.random.default_rng(2)
    q, qd, qdd, h, hd = _random_motion(sys_, rng)
    ch = channel_matrices(sys_, v, ["w2R:travel", "w2R:tire_force"])
    y = ch.evaluate(q, qd, qdd, h, hd)
    a = v.axles[1]
    x, yy = a.x, -a.half_track
    w = q[0] - yy * q[1] + x * q[2]
    wd = qd[0] - yy * qd[1] + x * qd[2]
    assert_allclose(y[0], h[3] - w, rtol=1e-14)
    kw = a.damper * a.damper_lever_ratio**2
    assert_allclose(y[1], _series(a) * (h[3] - w) + kw * (hd[3] - wd), rtol=1e-13)


def test_body_point_and_dof_channels():
    sys_, v = reduced_car_system()
    rng = np.random.default_rng(3)
    q, qd, qdd, h, hd = _random_motion(sys_, rng)
    ch = channel_matrices(sys_, v, ["body@x=1.2,y=0.4:acc", "body@x=-0.5:vel", "body@y=1,x=0",
                                    "body.roll:acc", "body.pitch", "body.z:vel"])
    y = ch.evaluate(q, qd, qdd, h, hd)
    assert_allclose(y[0], qdd[0] - 0.4 * qdd[1] + 1.2 * qdd[2], rtol=1e-14)
    assert_allclose(y[1], qd[0] - 0.5 * qd[2], rtol=1e-14)
    assert_allclose(y[2], q[0] - q[1], rtol=1e-14)
    assert_allclose(y[3:], [qdd[1], q[2], qd[0]], rtol=0, atol=0)
    assert ch.units == ("m/s²", "m/s", "m", "rad/s²", "rad", "m/s")


def test_wheel_geometry_read_from_the_matrices():
    """Without the vehicle, positions come from the wheel-body coupling: same rows."""
    for sys_, v in (half_car_system(), reduced_car_system()):
        names = derived_channels(sys_, v)
        assert derived_channels(sys_) == names
        a = channel_matrices(sys_, v, names)
        b = channel_matrices(sys_, None, names)
        for field in ("Cq", "Cv", "Ca", "Dh", "Dhd"):
            assert_allclose(getattr(b, field), getattr(a, field), rtol=1e-12, atol=1e-9)


@pytest.mark.parametrize("name, match", [
    ("body.q", "unknown"),
    ("body.z:jerk", "quantity of a coordinate"),
    ("w9L:travel", "unknown wheel"),
    ("w1:travel", "unknown wheel"),
    ("body@y=0.3:acc", "x is required"),
    ("body@x=abc:acc", "must be a number"),
    ("body@x=1,z=2:acc", "expected body@"),
    ("body@x=1:jerk", "quantity must be one of"),
    ("body@x=nan", "finite"),
])
def test_bad_channel_names(name, match):
    sys_, v = reduced_car_system()
    with pytest.raises(InputError, match=match):
        channel_matrices(sys_, v, [name])


def test_plane_body_point_needs_y_zero():
    sys_, v = half_car_system()
    with pytest.raises(InputError, match="plane model has no roll"):
        channel_matrices(sys_, v, ["body@x=1,y=0.5:acc"])
    ch = channel_matrices(sys_, v, ["body@x=1:acc"])
    assert_allclose(ch.Ca[0], [0, 1, 1, 0, 0])


@pytest.mark.parametrize("channel, text", [
    (Channel.dof("body.z"), "body.z"),
    (Channel.dof("a1.z", "acc"), "a1.z:acc"),
    (Channel.body(BodyPoint(1.2, 0.4), "acc"), "body@x=1.2,y=0.4:acc"),
    (Channel.body(BodyPoint(-0.5), "vel"), "body@x=-0.5:vel"),
    (Channel.body(BodyPoint(2.0, 1e-5)), "body@x=2,y=1e-05"),
    (Channel.wheel("w1L", "travel"), "w1L:travel"),
    (Channel.wheel("w2", "tire_force"), "w2:tire_force"),
])
def test_a_channel_is_a_value_whose_text_reads_back(channel, text):
    assert str(channel) == text
    assert Channel.parse(text) == channel
    assert Channel.parse(f"  {text} ") == channel
    assert hash(Channel.parse(text)) == hash(channel)


def test_body_point_text_and_checks():
    assert BodyPoint.parse("body@y=0.3,x=1") == BodyPoint(1.0, 0.3)
    assert str(BodyPoint(0.1 + 0.2, -1.0)) == "body@x=0.30000000000000004,y=-1"  # exact
    assert BodyPoint.parse(str(BodyPoint(0.1 + 0.2))) == BodyPoint(0.1 + 0.2)
    for bad, match in [(("x", 0.0), "point: x: must be a number from -100 to 100 m"),
                       ((float("inf"), 0.0), "point: x: must be a finite number from -100 to "
                        "100 m"),
                       ((1e308, 0.0), "point: x: must be a finite number from -100 to 100 m, "
                        "got 1e[+]308")]:
        with pytest.raises(InputError, match=match):
            BodyPoint(*bad)
    with pytest.raises(InputError, match=r"^where: expected body@x=X\[,y=Y\]"):
        BodyPoint.parse("body:x=1", where="where")
    for kind, target, q, match in [("dof", "body.z", "travel", "quantity of a coordinate"),
                                   ("wheel", "w1L", "acc", "quantity of a wheel"),
                                   ("body", "body.z", "acc", "must be a BodyPoint"),
                                   ("dof", BodyPoint(1.0), "acc", "non-empty name"),
                                   ("force", "w1L", "acc", "kind must be one of")]:
        with pytest.raises(InputError, match=match):
            Channel(kind, target, q)


def test_channel_objects_and_names_give_the_same_rows():
    """A Channel is named str(channel); a name keeps its own spelling; the rows are equal."""
    sys_, v = reduced_car_system()
    names = ["body@x=1.2,y=0:acc", "body.z:disp", "w1L:tire_force"]
    by_name = channel_matrices(sys_, v, names)
    objects = [Channel.parse(n) for n in names]
    by_object = channel_matrices(sys_, v, objects)
    assert by_name.names == tuple(names)
    assert by_object.names == ("body@x=1.2:acc", "body.z", "w1L:tire_force")
    for field in ("Cq", "Cv", "Ca", "Dh", "Dhd"):
        assert np.array_equal(getattr(by_name, field), getattr(by_object, field))
    with pytest.raises(InputError, match="quantity of a coordinate"):
        channel_matrices(sys_, v, ["body.z:travel"])


def _series(a) -> float:
    """Paper eq. (1) by hand: the wheel rate in series with the tire (rigid: the wheel rate)."""
    cw = a.spring * a.lever_ratio**2
    return cw if math.isinf(a.tire) else cw * a.tire / (cw + a.tire)


def test_solid_axle_wheel_channels_by_hand():
    """A beam axle: travel at the spring (y = ±s), tire force at the tire (y = ±b).

    From CONTRACT.md section 5: a beam point at y rises by z_a - y phi_a; the
    springs sit at ±s, the tires at ±b; Pi = 1/2 c_g (h - (z_a ∓ b phi_a))².
    """
    v = load_example("bus-solid-axle")
    s = assemble(v)
    j = next(k for k, a in enumerate(v.axles) if a.kind == "solid")
    a = v.axles[j]
    idx = {d: i for i, d in enumerate(s.dof)}
    za, ra = idx[f"axle{j + 1}.z"], idx[f"axle{j + 1}.roll"]
    rng = np.random.default_rng(4)
    q, qd, qdd, h, hd = _random_motion(s, rng)
    names = [f"w{j + 1}{side}:{what}" for side in "LR" for what in ("travel", "tire_force")]
    y = channel_matrices(s, v, names).evaluate(q, qd, qdd, h, hd)
    for n, (side, sign) in enumerate((("L", 1.0), ("R", -1.0))):
        k = s.inputs.index(f"h{j + 1}{side}")
        ys, yb = sign * a.spring_half_track, sign * a.half_track
        body = q[idx["body.z"]] - ys * q[idx["body.roll"]] + a.x * q[idx["body.pitch"]]
        assert_allclose(y[2 * n], (q[za] - ys * q[ra]) - body, rtol=1e-13)
        force = a.tire * (h[k] - (q[za] - yb * q[ra])) \
            + a.tire_damping * (hd[k] - (qd[za] - yb * qd[ra]))
        assert_allclose(y[2 * n + 1], force, rtol=1e-12)
    # the same tire forces from the matrices alone (positions read from Kh and C)
    bare = channel_matrices(s, None, [names[1], names[3]]).evaluate(q, qd, qdd, h, hd)
    assert_allclose(bare, y[[1, 3]], rtol=1e-12)
    with pytest.raises(InputError, match="spring_half_track"):
        channel_matrices(s, None, [names[0]])


def test_reduced_model_tire_force_carries_the_bar():
    """Massless wheels pass the bar's force to the road: Pi_bar = 1/2 k_a (r_a (u_L - u_R)/(2b))²
    with u = h - w (CONTRACT.md section 5), so the reaction at the left wheel gains
    k_a r_a² (u_L - u_R) / (4 b²)."""
    d = {**REDUCED_CAR, "axle": [{**REDUCED_CAR["axle"][0], "anti_roll": 9000.0,
                                  "anti_roll_lever_ratio": 0.8}, REDUCED_CAR["axle"][1]]}
    v = Vehicle.from_dict(d)
    s = assemble(v)
    rng = np.random.default_rng(5)
    q, qd, qdd, h, hd = _random_motion(s, rng)
    y = channel_matrices(s, v, ["w1L:tire_force", "w1R:tire_force", "w2L:tire_force"]
                         ).evaluate(q, qd, qdd, h, hd)
    u, ud = [], []
    for k, w in enumerate(v.wheels):
        g = np.array([1.0, -w.y, w.x])
        u.append(h[k] - g @ q)
        ud.append(hd[k] - g @ qd)
    a1, a2 = v.axles
    kw1 = a1.damper * a1.damper_lever_ratio**2
    bar = a1.anti_roll * a1.anti_roll_lever_ratio**2 / (4 * a1.half_track**2)
    assert_allclose(y[0], _series(a1) * u[0] + kw1 * ud[0] + bar * (u[0] - u[1]), rtol=1e-12)
    assert_allclose(y[1], _series(a1) * u[1] + kw1 * ud[1] + bar * (u[1] - u[0]), rtol=1e-12)
    kw2 = a2.damper * a2.damper_lever_ratio**2
    assert_allclose(y[2], _series(a2) * u[2] + kw2 * ud[2], rtol=1e-12)


def test_a_column_no_wheel_gives_is_refused():
    sys_, v = reduced_car_system()
    Kh = np.array(sys_.Kh, dtype=float)
    Kh[2, 0] *= 1.5                         # the pitch member of a different lever arm
    bad = LinearSystem(sys_.M, sys_.B, sys_.C, Kh, sys_.Bh, sys_.dof, sys_.inputs, n=0, p=3,
                       m=0)
    with pytest.raises(InputError, match="not that of a wheel"):
        channel_matrices(bad, v, ["w1L:tire_force"])
