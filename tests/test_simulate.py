"""Time response (ridecomfort.dynamics.simulate) against analytic references and between methods."""

import math
from dataclasses import replace

import numpy as np
import pytest
from numpy.testing import assert_allclose
from test_channels import half_car_system, reduced_car_system

from ridecomfort.cli.roadspec import parse_road
from ridecomfort.derive.assembly import assemble
from ridecomfort.dynamics.channels import derived_channels
from ridecomfort.dynamics.simulate import simulate, time_grid
from ridecomfort.dynamics.statespace import state_form
from ridecomfort.examples import example_names, load_example
from ridecomfort.exceptions import InputError
from ridecomfort.road import Bump, Flat, Ramp, Road, Sine, wheel_offsets

BUMP_LEFT = parse_road("bump:height=0.05,length=0.5,start=0.5,track=left")

#: The numerics are tested on bumps that throw wheels off the road on purpose; the lift-off
#: tests below catch their LiftOffWarning with pytest.warns, the others need not see it.
pytestmark = pytest.mark.filterwarnings("ignore::ridecomfort.exceptions.LiftOffWarning")


def test_time_grid():
    assert_allclose(time_grid(0.3, 0.1), [0, 0.1, 0.2, 0.3], rtol=1e-15)
    assert time_grid(0.0105, 0.001).size == 11
    assert time_grid(1.0, 1.0).tolist() == [0.0, 1.0]


def test_static_response_to_a_constant_road_height():
    """After a ramp to h0 has settled, q = C^-1 Kh h0: for h0 on every wheel a rigid lift."""
    sys_, v = half_car_system()
    h0 = 0.03
    road = Road.on(Ramp(h0, 0.5, 0.0))
    r = simulate(sys_, road, vehicle=v, speed=10.0, duration=20.0, dt=0.005)
    static = np.linalg.solve(sys_.C, sys_.Kh @ np.full(2, h0))
    assert_allclose(static, [h0, h0, 0.0, h0, h0], rtol=1e-12, atol=1e-15)
    # slowest decay: damping ratio x natural frequency of the least damped pole
    lam = np.linalg.eigvals(np.block([[np.zeros((5, 5)), np.eye(5)],
                                      [-np.linalg.solve(sys_.M, sys_.C),
                                       -np.linalg.solve(sys_.M, sys_.B)]]))
    decay = math.exp(np.max(lam.real) * 15.0)  # left of the ramp for 15 s at least
    assert_allclose(r.q[:, -1], static, rtol=0, atol=100 * decay * h0 + 1e-14)
    assert_allclose(r.qd[:, -1], 0.0, atol=1e-9)


def test_a_road_lifted_from_the_start_keeps_the_vehicle_at_its_static_equilibrium():
    """h = h0 under every wheel from t = 0: q stays C^-1 Kh h0 exactly, q' and q'' stay ~0."""
    v = load_example("truck-8-wheel")
    s = assemble(v)
    r = simulate(s, Road.on(Ramp(0.04, 1.0, -100.0)), vehicle=v, speed=10.0, duration=3.0)
    static = np.linalg.solve(s.C, s.Kh @ np.full(len(s.inputs), 0.04))
    assert np.array_equal(r.q, np.repeat(static[:, None], r.t.size, axis=1))
    assert np.abs(r.qd).max() < 1e-15 and np.abs(r.qdd).max() < 1e-11   # seen 0, 1e-13


def test_front_only_step_tilts_the_body_by_hand():
    """Reduced bounce-pitch: front wheels up h0, rear not: w(x_f) = h0, w(x_r) = 0."""
    sys_, v = reduced_car_system()
    # road heights differ by wheel only through the wheelbase: a step that the
    # front axle has passed at t = 0 but the rear has not reached by then.
    xf, xr = (a.x for a in v.axles)
    h0 = 0.02
    road = Road.on(Ramp(h0, 0.5, -(xf - xr) + 0.1))  # rear wheels start at s = -(xf - xr)
    static = np.linalg.solve(sys_.C, sys_.Kh @ np.array([h0, h0, 0.0, 0.0]))
    theta = h0 / (xf - xr)
    assert_allclose(static, [h0 - theta * xf, 0.0, theta], rtol=1e-12, atol=1e-16)
    # starts at rest in that static equilibrium: nothing moves until the rear reaches the ramp
    r = simulate(sys_, road, vehicle=v, speed=10.0, duration=0.009, dt=0.001)
    assert_allclose(r.q, np.repeat(static[:, None], r.t.size, axis=1), rtol=1e-12, atol=1e-16)
    assert_allclose(r.qd, 0.0, atol=1e-15)
    assert_allclose(r.qdd, 0.0, atol=1e-12)


def test_free_vibration_conserves_energy_in_the_exact_method():
    """B = 0, Bh = 0: after the bump has passed every wheel, T + Pi stays constant to round-off."""
    sys_, v = half_car_system()
    nd = len(sys_.dof)
    undamped = replace(sys_, B=np.zeros((nd, nd)), Bh=np.zeros_like(sys_.Bh))
    r = simulate(undamped, Road.on(Bump(0.05, 0.5, 0.5)), vehicle=v, speed=10.0, duration=5.0,
                 dt=0.002)
    passed = r.t > (0.5 + 0.5 + wheel_offsets(v).max()) / 10.0
    energy = 0.5 * np.einsum("it,ij,jt->t", r.qd, sys_.M, r.qd) \
        + 0.5 * np.einsum("it,ij,jt->t", r.q, sys_.C, r.q)
    e = energy[passed]
    assert e[0] > 1.0  # J: the bump put energy in
    # round-off: e^(A dt) has |eigenvalues| 1 to within a few eps, so the energy
    # may drift by about eps per step; allow 10 eps per step (seen: 0.1 eps)
    steps = passed.sum()
    assert np.max(np.abs(e - e[0])) < 10 * np.finfo(float).eps * steps * e[0]


@pytest.mark.parametrize("start", ["rest", "moving"])
@pytest.mark.parametrize("road", ["two bumps", "ramp, then a bump on the plateau"])
def test_constant_input_stretches_by_doubling_equal_the_sample_by_sample_recursion(road, start):
    """_exact_response skips the per-sample loop where the road keeps one height; same states.

    Level road before, between and after two bumps, or a ramp up to a
    plateau that carries a bump (the response relaxes to a lifted
    equilibrium there); runs of 1 to several thousand samples, so every
    doubling length is used; from rest and from a moving state.  The
    reference is x[k+1] = Phi x[k] + sum G_j c_j[k] at every sample.  Powers
    of Phi by squaring and the equilibrium solve differ from repeated
    products by round-off only (about 1e-13 of the peak seen).
    """
    from ridecomfort.dynamics.simulate import _exact_response, _hermite, _hold
    from ridecomfort.road import wheel_inputs

    v = load_example("truck-8-wheel")
    s = assemble(v)
    profile = (Bump(0.05, 0.5, 1.0) + Bump(0.03, 0.4, 41.3) if road == "two bumps"
               else Ramp(0.08, 2.0, 1.0) + Bump(0.03, 0.4, 41.3))
    dt = 0.002
    t = time_grid(6.0, dt)
    h, hd = wheel_inputs(Road.on(profile), v, 10.0, t)
    form = state_form(s).rate_free()
    A, E, nd = form.A, form.E, form.n_dof
    rng = np.random.default_rng(3)
    x0 = np.zeros(A.shape[0]) if start == "rest" else 0.01 * rng.standard_normal(A.shape[0])

    def equilibrium(hc):
        return np.concatenate([-form.shift[:nd] @ hc, np.linalg.solve(s.C, s.Kh @ hc)])

    x = _exact_response(A, E, h, hd, dt, x0, equilibrium)
    Phi, G = _hold(A, E, dt)
    coeffs = _hermite(h, hd, dt)
    forcing = sum(g @ c for g, c in zip(G, coeffs, strict=True))
    ref = np.empty_like(x)
    ref[:, 0] = x0
    for k in range(t.size - 1):
        ref[:, k + 1] = Phi @ ref[:, k] + forcing[:, k]
    constant = ~np.any(np.vstack(coeffs[1:]) != 0.0, axis=0)
    assert constant.sum() > 2000 and (~constant).sum() > 100     # both kinds of stretch
    if road != "two bumps":
        assert np.any(constant & np.any(coeffs[0] != 0.0, axis=0))  # a lifted plateau
    peak = np.abs(ref).max(axis=1, keepdims=True)
    assert np.max(np.abs(x - ref) / peak) < 1e-10


def test_own_matrix_exponential_against_exact_values_and_scipy():
    """simulate's numpy-only expm (Higham 2005, Padé 13) is as accurate as scipy's."""
    from scipy.linalg import expm

    from ridecomfort.dynamics.expm import expm as _expm

    # exact values: a rotation (skew matrix), a diagonal, a nilpotent Jordan block, zero
    for angle in (1e-3, 0.7, 3.0, 50.0):
        R = _expm(np.array([[0.0, -angle], [angle, 0.0]]))
        ref = np.array([[math.cos(angle), -math.sin(angle)], [math.sin(angle), math.cos(angle)]])
        assert_allclose(R, ref, rtol=0, atol=1e-13 * max(1.0, angle))
    d = np.array([-30.0, -1.0, 0.0, 0.5, 4.0])
    assert_allclose(_expm(np.diag(d)), np.diag(np.exp(d)), rtol=1e-13, atol=0)
    J = np.diag(np.ones(3), 1)                          # exp = I + J + J²/2 + J³/6
    assert_allclose(_expm(2.0 * J), np.eye(4) + 2 * J + 2 * J @ J + (4 / 3) * J @ J @ J,
                    rtol=1e-15, atol=1e-15)
    assert_allclose(_expm(np.zeros((3, 3))), np.eye(3), rtol=0, atol=2.3e-16)   # 1 ulp
    for b in (1e2, 1e6, 1e10):          # far from normal: ||X|| >> spectral radius
        ref = np.array([[math.e, b * math.sinh(1.0)], [0.0, 1 / math.e]])
        F = _expm(np.array([[1.0, b], [0.0, -1.0]]))
        assert np.abs(F - ref).max() <= 10 * np.finfo(float).eps * np.abs(ref).max()
    # scipy's on random matrices of 1-norm 1e-4 ... 1e3 and on the vehicles' own hold matrices
    rng = np.random.default_rng(7)
    cases = [scale * rng.standard_normal((n, n)) / n for n in (3, 12, 40)
             for scale in (1e-4, 0.3, 5.0, 80.0, 1e3)]
    for name in example_names():
        form = state_form(assemble(load_example(name))).rate_free()
        A, E = form.A, form.E
        for dt in (1e-3, 0.05):
            zero = np.zeros((E.shape[1], A.shape[0] + E.shape[1]))
            cases.append(np.block([[A * dt, E * dt], [zero]]))
    # a stiff hold matrix (wheel masses / 1e4, dt = 10 ms; 1-norm 1e8) against 40 digits:
    # balanced first, the error follows the balanced norm (seen 1.1e-13, scipy's 1.1e-12)
    import mpmath

    half = assemble(load_example("half-car"))
    Ms = np.asarray(half.M, dtype=float).copy()
    Ms[3, 3] *= 1e-4
    Ms[4, 4] *= 1e-4
    form = state_form(replace(half, M=Ms)).rate_free()
    A, E = form.A, form.E
    X = np.block([[A * 0.01, E * 0.01], [np.zeros((E.shape[1], A.shape[0] + E.shape[1]))]])
    mpmath.mp.dps = 40
    ref = np.array(mpmath.expm(mpmath.matrix(X.tolist())).tolist(), dtype=float)
    assert np.linalg.norm(X, 1) > 1e7
    assert np.abs(_expm(X) - ref).max() <= 1e-12 * np.abs(ref).max()
    # the exponential's relative condition number is at least ||X||, so two good
    # implementations differ by some eps ||X|| (seen: up to 11 eps max(1, ||X||_1))
    eps = np.finfo(float).eps
    for X in cases:
        ref = expm(X)
        norm = np.linalg.norm(X, 1)
        assert np.abs(_expm(X) - ref).max() <= 50 * eps * max(1.0, norm) * np.abs(ref).max(), norm


def _relative_errors(a, b):
    out = []
    for name in ("q", "qd", "qdd", "values"):
        x, y = getattr(a, name), getattr(b, name)
        peak = np.maximum(np.abs(y).max(axis=1), 1e-300)
        out.append(np.abs(x - y).max(axis=1) / peak)
    return np.concatenate(out)


@pytest.mark.parametrize("name", example_names())
def test_runge_kutta_agrees_with_exact_on_every_example(name):
    """rk45 and dop853 (rtol 1e-9) match exact within 1e-5 of each series' peak, dt = 2 ms.

    The exact method's only error is the cubic Hermite interpolation of the
    road between samples, O(dt⁴): about 3e-6 of the peak for a 0.5 m bump at
    10 m/s sampled every 2 ms (0.05 s long, 25 samples), 2e-7 at 1 ms.
    """
    v = load_example(name)
    s = assemble(v)
    ex = simulate(s, BUMP_LEFT, vehicle=v, speed=10.0, duration=1.2, dt=0.002)
    for method in ("rk45", "dop853"):
        rk = simulate(s, BUMP_LEFT, vehicle=v, speed=10.0, duration=1.2, dt=0.002,
                      method=method)
        assert rk.method == method
        assert np.max(_relative_errors(rk, ex)) < 1e-5, method


def test_exact_method_converges_at_fourth_order():
    """Halving dt divides the exact method's error by 2^4 (cubic Hermite hold of the road)."""
    sys_, v = half_car_system()
    ref = simulate(sys_, BUMP_LEFT, vehicle=v, speed=10.0, duration=0.8, dt=0.002,
                   method="dop853", rtol=1e-12, atol=1e-16)
    errs = []
    for dt in (0.002, 0.001, 0.0005):
        ex = simulate(sys_, BUMP_LEFT, vehicle=v, speed=10.0, duration=0.8, dt=dt)
        k = round(0.002 / dt)
        errs.append(np.abs(ex.q[:, ::k] - ref.q).max() / np.abs(ref.q).max())
    assert errs[0] < 3e-6
    assert 13 < errs[0] / errs[1] < 19
    assert 13 < errs[1] / errs[2] < 19


def test_wheelbase_delay_in_the_response():
    """The rear wheel sees the bump (x_f - x_r)/v after the front one; its tire force too."""
    v = load_example("car")
    s = assemble(v)
    speed, dt = 11.0, 0.001  # wheelbase 2.75 m: 0.25 s
    road = Road.on(Bump(0.03, 0.4, 1.0), "left")
    r = simulate(s, road, vehicle=v, speed=speed, duration=1.5, dt=dt)
    lag = (v.axles[0].x - v.axles[1].x) / speed
    k = round(lag / dt)
    assert abs(k * dt - lag) < 1e-12  # the wheelbase is a whole number of samples here
    front, rear = r.inputs.index("h1L"), r.inputs.index("h2L")
    assert_allclose(r.h[rear, k:], r.h[front, :-k], atol=1e-15)
    assert_allclose(r.hd[rear, k:], r.hd[front, :-k], atol=1e-13)
    assert np.all(r.h[r.inputs.index("h1R")] == 0)
    # the rear tire force peaks once the rear wheel is on the bump
    f_front = r.channel("w1L:tire_force")
    f_rear = r.channel("w2L:tire_force")
    t_front, t_rear = r.t[np.argmax(np.abs(f_front))], r.t[np.argmax(np.abs(f_rear))]
    assert 1.0 / speed < t_front < 1.4 / speed
    assert 1.0 / speed + lag < t_rear < 1.4 / speed + lag


def test_steady_state_sine_matches_the_frequency_response():
    """Sine road, after the transients: q = Im(H(w) A e^{-i w d/v} e^{i w t}).

    H(w) = (C - w² M + i w B)^-1 (Kh + i w Bh), d the wheel's offset behind
    the front axle.
    """
    sys_, v = half_car_system()
    amp, wavelength, speed = 0.01, 7.0, 15.0
    w = 2 * math.pi * speed / wavelength
    r = simulate(sys_, Road.on(Sine(amp, wavelength)), vehicle=v, speed=speed, duration=14.0,
                 dt=0.002)
    H = np.linalg.solve(sys_.C - w**2 * sys_.M + 1j * w * sys_.B, sys_.Kh + 1j * w * sys_.Bh)
    hc = amp * np.exp(-1j * w * wheel_offsets(v) / speed)
    late = r.t > 12.0
    expected = np.imag(np.outer(H @ hc, np.exp(1j * w * r.t[late])))
    assert_allclose(r.q[:, late], expected, rtol=0, atol=1e-7 * np.abs(expected).max())


def test_response_layout_and_channels():
    sys_, v = half_car_system()
    r = simulate(sys_, BUMP_LEFT, vehicle=v, speed=5.0, duration=0.1, dt=0.01)
    assert r.t.shape == (11,)
    assert r.q.shape == r.qd.shape == r.qdd.shape == (5, 11)
    assert r.h.shape == (2, 11)
    assert r.channels == derived_channels(sys_, v)
    assert r.values.shape == (4, 11)
    assert r.units == ("m", "N", "m", "N")
    names, data = r.columns()
    assert names[:7] == ("t", "a1.z", "body.z", "body.pitch", "w1.z", "w2.z", "a1.z:vel")
    assert names[7:9] == ("a1.z:acc", "body.z:vel")
    assert names[-8:] == ("w1:travel", "w1:tire_force", "w2:travel", "w2:tire_force",
                          "h1", "h2", "h1:rate", "h2:rate")
    assert r.column_units()[-8:] == ("m", "N", "m", "N", "m", "m", "m/s", "m/s")
    assert len(r.column_units()) == len(names)
    assert data.shape == (len(names), 11)
    assert_allclose(data[names.index("body.pitch:acc")], r.qdd[2])
    assert_allclose(data[names.index("w2:tire_force")], r.channel("w2:tire_force"))
    assert_allclose(r.channel("body.z:vel"), r.qd[1])
    with pytest.raises(InputError, match="^response: no channel"):  # not a bare KeyError
        r.channel("w3:travel")
    extra = simulate(sys_, BUMP_LEFT, vehicle=v, speed=5.0, duration=0.1, dt=0.01,
                     channels=["body@x=0.5:acc", "a1.z:acc"])
    assert_allclose(extra.values[0], extra.qdd[1] + 0.5 * extra.qdd[2], rtol=1e-14)
    assert_allclose(extra.values[1], extra.qdd[0], rtol=0)


def test_tire_force_balances_the_inertia_in_statics_and_dynamics():
    """Sum of dynamic tire forces = total momentum rate (no other external force)."""
    v = load_example("truck-8-wheel")
    s = assemble(v)
    r = simulate(s, Road.on(Bump(0.04, 0.6, 0.3), "right"), vehicle=v, speed=12.0,
                 duration=1.0, dt=0.001)
    forces = sum(r.channel(f"{w.label}:tire_force") for w in v.wheels)
    z_rows = [i for i, d in enumerate(r.dof) if d.endswith(".z")]
    momentum_rate = np.diag(s.M)[z_rows] @ r.qdd[z_rows]
    assert_allclose(forces, momentum_rate, rtol=0, atol=1e-9 * np.abs(forces).max())


@pytest.mark.parametrize("kwargs, match", [
    ({"speed": 0.0}, "speed: must be a finite number from 0.1 to 150 m/s, got 0"),
    ({"speed": 1e300}, "speed: must be a finite number from 0.1 to 150 m/s, got 1e"),
    ({"speed": -5.0}, "speed"),
    ({"speed": math.nan}, "speed"),
    ({"duration": 0.0}, "duration: must be a finite number from 0.001 to 1e"),
    ({"duration": -1.0}, "duration"),
    ({"duration": math.inf}, "duration"),
    ({"dt": 0.0}, "dt: must be a finite number from 1e-06 to 1 s, got 0"),
    ({"dt": -0.001}, "dt"),
    ({"dt": 0.5, "duration": 0.2}, "dt: must be <= duration"),
    ({"dt": 0.02, "road": BUMP_LEFT},
     r"dt: 0.02 s samples the road every 0.2 m, its shortest feature .* is 0.5 m: use dt "
     r"<= 0.00833 s"),
    ({"dt": "x"}, "dt: must be a number"),
    ({"method": "euler"}, "method: expected one of exact, rk45, dop853"),
    ({"channels": ["body.spin"]}, "unknown"),
])
def test_bad_input(kwargs, match):
    sys_, v = half_car_system()
    args = {"vehicle": v, "speed": 10.0, "duration": 1.0, "dt": 0.01, **kwargs}
    road = args.pop("road", Road.flat())
    with pytest.raises(InputError, match=match):
        simulate(sys_, road, **args)


def test_system_must_fit_the_vehicle():
    sys_, _ = half_car_system()
    _, other = reduced_car_system()
    with pytest.raises(InputError, match="does not fit the vehicle"):
        simulate(sys_, Road.flat(), vehicle=other, speed=10.0, duration=1.0)


def test_flat_road_keeps_the_vehicle_at_rest():
    sys_, v = half_car_system()
    r = simulate(sys_, Road(Flat(), Flat()), vehicle=v, speed=10.0, duration=0.5)
    assert not np.any(r.q) and not np.any(r.values)


def test_vehicle_defaults_to_the_one_the_system_was_built_from():
    v = load_example("car")
    road = parse_road("bump:height=0.05,length=0.5,start=1.0")
    system = assemble(v)
    a = simulate(system, road, speed=10.0, duration=0.5)
    b = simulate(system, road, vehicle=v, speed=10.0, duration=0.5)
    np.testing.assert_array_equal(a.q, b.q)
    bare = replace(system, vehicle=None)
    with pytest.raises(InputError, match="give vehicle="):
        simulate(bare, road, speed=10.0, duration=0.5)


def test_typed_channels_are_named_by_their_text_and_found_by_value():
    from ridecomfort.dynamics.channels import BodyPoint, Channel

    sys_, v = half_car_system()
    point = Channel.body(BodyPoint(0.5), "acc")
    typed = simulate(sys_, BUMP_LEFT, vehicle=v, speed=5.0, duration=0.1, dt=0.01,
                     channels=[point, Channel.dof("a1.z", "acc")])
    named = simulate(sys_, BUMP_LEFT, vehicle=v, speed=5.0, duration=0.1, dt=0.01,
                     channels=["body@x=0.5:acc", "a1.z:acc"])
    assert typed.channels == named.channels == ("body@x=0.5:acc", "a1.z:acc")
    assert np.array_equal(typed.channel(point), named.channel("body@x=0.5:acc"))
    assert np.array_equal(typed.values, named.values)


def test_lift_off_is_reported_at_the_first_sample_below_zero_total_force():
    """The README's bump lifts the front-left wheel off: -8.4 kN dynamic on 4.3 kN static.

    The time reported is the first sample at which the static load of
    :func:`static_state` plus the dynamic tire-force channel is below zero.
    """
    from ridecomfort.dynamics.static import static_state
    from ridecomfort.exceptions import LiftOffWarning

    v = load_example("car")
    road = parse_road("bump:height=0.05,length=0.5,start=1")
    with pytest.warns(LiftOffWarning, match=r"w1L at t = 0\.139 s"):
        r = simulate(assemble(v), road, vehicle=v, speed=10.0, duration=2.0)
    loads = static_state(v, warn=False).wheel_loads
    assert r.static_loads == pytest.approx(loads, rel=1e-9)
    assert loads["w1L"] == pytest.approx(4275.3, rel=1e-4)
    assert r.channel("w1L:tire_force").min() == pytest.approx(-8392, rel=1e-3)
    assert list(r.lift_off) == ["w1L", "w1R", "w2L", "w2R"]
    for wheel, t in r.lift_off.items():
        total = loads[wheel] + r.channel(f"{wheel}:tire_force")
        k = int(np.flatnonzero(total < 0)[0])
        assert t == r.t[k] and total[k - 1] >= 0
    assert "lift-off at w1L, w1R, w2L, w2R" in repr(r)


def test_a_solid_axle_lifts_off_too():
    """The beam's wheels: their tire forces come from the beam's motion (not 0), so a bump
    that throws the beam up is reported at its wheels, from the tire's own law."""
    from ridecomfort.exceptions import LiftOffWarning

    v = load_example("bus-solid-axle")
    j = next(k for k, a in enumerate(v.axles) if a.kind == "solid") + 1
    with pytest.warns(LiftOffWarning):
        r = simulate(assemble(v), parse_road("bump:height=0.15,length=0.3,start=1"), vehicle=v,
                     speed=15.0, duration=1.6)
    assert {f"w{j}L", f"w{j}R"} <= set(r.lift_off)
    a = v.axles[j - 1]
    za, ra = r.dof.index(f"axle{j}.z"), r.dof.index(f"axle{j}.roll")
    force = a.tire * (r.h[2 * (j - 1)] - (r.q[za] - a.half_track * r.q[ra]))
    force = force + a.tire_damping * (r.hd[2 * (j - 1)] - (r.qd[za] - a.half_track * r.qd[ra]))
    assert r.channel(f"w{j}L:tire_force") == pytest.approx(force, rel=1e-9, abs=1e-6)


def test_no_lift_off_on_a_small_bump():
    import warnings

    from ridecomfort.exceptions import LiftOffWarning

    v = load_example("car")
    with warnings.catch_warnings():
        warnings.simplefilter("error", LiftOffWarning)
        r = simulate(assemble(v), parse_road("bump:height=0.01,length=0.5,start=1"), vehicle=v,
                     speed=5.0, duration=1.5, dt=0.002)
    assert r.lift_off == {} and r.lift_off_text() == ""
    totals = [r.static_loads[w] + r.channel(f"{w}:tire_force") for w in r.static_loads]
    assert min(float(x.min()) for x in totals) > 0


def test_response_summary_and_html():
    v = load_example("half-car")
    r = simulate(assemble(v), parse_road("bump:height=0.01,length=0.5,start=1"), vehicle=v,
                 speed=5.0, duration=1.0, dt=0.002)
    rows = r.summary(["body.z:acc", "w1:travel"])
    y = r.channel("body.z:acc")
    k = int(np.argmax(np.abs(y)))
    assert rows[0] == {"channel": "body.z:acc", "unit": "m/s²", "peak": y[k], "at_s": r.t[k],
                       "rms": pytest.approx(float(np.sqrt(np.mean(y**2))), rel=1e-12)}
    page = r._repr_html_()
    assert page.count("<tr>") == 1 + len(r.channels) and "w2:tire_force" in page
