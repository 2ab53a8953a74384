"""Frequency response, wheelbase filter, response PSD and r.m.s."""

import math

import numpy as np
import pytest
from numpy.testing import assert_allclose
from test_statespace import quarter_car

from ridecomfort.derive.assembly import assemble
from ridecomfort.dynamics.frequency import (
    frequency_grid,
    frequency_response,
    iso8608_response,
    response_psd,
    road_frequency_response,
    road_psd_response,
    wheelbase_filter,
)
from ridecomfort.dynamics.statespace import state_form, to_statespace
from ridecomfort.exceptions import InputError
from ridecomfort.model.vehicle import Vehicle

EXAMPLES = ("paper-4-wheel", "car", "bus", "truck-8-wheel", "half-car")


def plane_car(*, a1=1.3, a2=1.3, c=3.0e4, k=2.0e3, unsprung=False):
    """Plane two-axle vehicle; with a1 = a2 and equal axles bounce and pitch decouple."""
    axle = {"spring": c, "damper": k, "tire": 2.0e5}
    if unsprung:
        axle.update(unsprung_mass=40.0, tire_damping=0.0)
    return Vehicle.from_dict({
        "model": "plane", "unsprung": unsprung,
        "body": {"mass": 1000.0, "pitch_inertia": 1500.0},
        "axle": [dict(axle, x=a1), dict(axle, x=-a2)],
    })


def symmetric_spatial_car():
    """Spatial two-axle car, mirror-symmetric left/right, no added masses."""
    axle = {"half_track": 0.75, "spring": 3.0e4, "damper": 2.0e3, "tire": 2.0e5,
            "unsprung_mass": 40.0, "tire_damping": 50.0}
    return Vehicle.from_dict({
        "model": "spatial", "unsprung": True,
        "body": {"mass": 1200.0, "roll_inertia": 400.0, "pitch_inertia": 1800.0},
        "axle": [dict(axle, x=1.2), dict(axle, x=-1.5, spring=2.6e4)],
    })


def test_frf_equals_direct_solve_and_statespace():
    s = assemble(symmetric_spatial_car())
    f = np.array([0.0, 0.7, 1.3, 9.0, 30.0])
    fr = frequency_response(s, f, outputs=["displacement", "body.pitch:acc"])
    assert fr.H.shape == (5, s.n_dof + 1, len(s.inputs))
    ss = to_statespace(s, ["displacement", "body.pitch:acc"])
    nx = ss.A.shape[0]
    k = len(s.inputs)
    for i, fi in enumerate(f):
        w = 2 * math.pi * fi
        direct = np.linalg.solve(s.C - w**2 * s.M + 1j * w * s.B, s.Kh + 1j * w * s.Bh)
        assert_allclose(fr.H[i, :-1], direct, rtol=1e-12, atol=1e-12 * np.abs(direct).max())
        G = ss.C @ np.linalg.solve(1j * w * np.eye(nx) - ss.A, ss.B) + ss.D
        G = G[:, :k] + 1j * w * G[:, k:]
        assert_allclose(fr.H[i], G, rtol=1e-8, atol=1e-9 * np.abs(G).max())
    # acceleration = -w^2 x displacement, exactly
    w = 2 * math.pi * f
    pitch = fr.response("body.pitch")
    assert_allclose(fr.response("body.pitch:acc"), -(w**2)[:, None] * pitch, rtol=1e-12,
                    atol=1e-15)


def test_static_limit_lifts_everything_by_h0():
    """At f = 0 with every wheel on the same profile: z DOF move by h0, rotations by 0."""
    for name in EXAMPLES:
        from ridecomfort.examples import load_example

        v = load_example(name)
        s = assemble(v)
        fr = road_frequency_response(s, [0.0], vehicle=v, speed=10.0)
        H = fr.H[0, :, 0]
        expected = [1.0 if d.endswith(".z") else 0.0 for d in s.dof]
        assert_allclose(H, expected, rtol=0, atol=1e-12), name
        # and the per-input static response is C^-1 Kh
        fr0 = frequency_response(s, [0.0])
        assert_allclose(fr0.H[0], np.linalg.solve(s.C, s.Kh), rtol=1e-12, atol=1e-14)


def test_steady_state_sine_equals_frf():
    """Integrate the state form (eq. 3) under h = sin(w t) until the transient has died out."""
    from scipy.integrate import solve_ivp

    s = quarter_car()
    sf = state_form(s)
    for f in (1.0, 4.0, 12.0):
        w = 2 * math.pi * f

        def rhs(t, y, w=w):
            return sf.rhs(y, np.array([math.sin(w * t)]), np.array([w * math.cos(w * t)]))

        # slowest decay: Re(lambda) = -1.58 1/s; 25 s leaves exp(-39) of the transient
        t_end = 25.0
        t = np.linspace(t_end - 2.0, t_end, 401)
        sol = solve_ivp(rhs, (0.0, t_end), np.zeros(4), method="DOP853", t_eval=t,
                        rtol=1e-11, atol=1e-13)
        H = frequency_response(s, [f]).H[0, :, 0]
        for i in range(2):
            # steady state q_i = |H| sin(w t + arg H) = Re H sin + Im H cos
            basis = np.column_stack([np.sin(w * t), np.cos(w * t)])
            coef, *_ = np.linalg.lstsq(basis, sol.y[2 + i], rcond=None)
            assert_allclose(coef, [H[i].real, H[i].imag], rtol=0, atol=1e-7 * abs(H[i]) + 1e-12)


def test_wheelbase_filter_is_a_delay():
    v = symmetric_spatial_car()
    speed = 15.0
    f = np.array([0.5, 2.0, 7.5])
    P, names = wheelbase_filter(v, f, speed=speed, tracks="separate")
    assert names == ("left", "right")
    tau = np.array([0.0, 0.0, 2.7, 2.7]) / speed  # front at x = 1.2, rear at -1.5
    expected = np.exp(-2j * math.pi * f[:, None] * tau[None, :])
    assert_allclose(P[:, :, 0], expected * [1, 0, 1, 0], rtol=1e-14, atol=1e-15)
    assert_allclose(P[:, :, 1], expected * [0, 1, 0, 1], rtol=1e-14, atol=1e-15)
    Pb, nb = wheelbase_filter(v, f, speed=speed, tracks="both")
    assert nb == ("road",)
    assert_allclose(Pb[:, :, 0], expected, rtol=1e-14)
    # the plane model's wheels see the mean of the two tracks
    Pp, _ = wheelbase_filter(plane_car(), f, speed=speed, tracks="separate")
    assert_allclose(Pp[:, :, 0], Pp[:, :, 1])
    assert_allclose(np.abs(Pp), 0.5)


def test_wheelbase_notches_of_a_symmetric_plane_car():
    """a1 = a2 = a, equal axles: bounce vanishes at f = (2k + 1) v / 2L, pitch at f = k v / L."""
    a, speed = 1.3, 20.0
    v = plane_car(a1=a, a2=a)
    s = assemble(v)
    wheelbase = 2 * a
    f_bounce = [(2 * k + 1) * speed / (2 * wheelbase) for k in range(3)]
    f_pitch = [k * speed / wheelbase for k in (1, 2, 3)]
    fr = road_frequency_response(s, f_bounce + f_pitch, vehicle=v, speed=speed)
    z, pitch = np.abs(fr.response("body.z", "road")), np.abs(fr.response("body.pitch", "road"))
    single = np.abs(frequency_response(s, f_bounce + f_pitch).H)  # per axle, no filter
    assert (z[:3] <= 1e-12 * single[:3, 0, :].max()).all()
    assert (pitch[3:] <= 1e-12 * single[3:, 1, :].max()).all()
    # between the notches the filter doubles the single-axle bounce: |1 + exp(-i w tau)| = 2
    assert_allclose(z[3:], 2 * single[3:, 0, 0], rtol=1e-10)
    assert_allclose(pitch[:3], 2 * single[:3, 1, 0], rtol=1e-10)


def test_notch_moves_with_speed_on_the_car_example():
    """For any two-axle car the body bounce filter is 1 + exp(-i w L / v) per axle."""
    from ridecomfort.examples import load_example

    v = load_example("half-car")
    s = assemble(v)
    for speed in (5.0, 25.0):
        f = np.linspace(0.5, 20.0, 50)
        fr = road_frequency_response(s, f, vehicle=v, speed=speed)
        per = frequency_response(s, f).H
        L = 1.20 + 1.55
        expected = per[:, :, 0] + per[:, :, 1] * np.exp(-2j * math.pi * f * L / speed)[:, None]
        assert_allclose(fr.H[:, :, 0], expected, rtol=1e-12, atol=1e-14)


def _quad_rms(s, v, speed, gd, fmin, fmax, output):
    """Independent reference: adaptive quadrature of |sum_k H_k e^(-i w tau_k)|^2 Gd(f/v)/v."""
    from scipy.integrate import quad

    i = s.dof.index(output)
    xs = np.array([w.x for w in v.wheels])
    tau = (xs.max() - xs) / speed

    def integrand(f):
        w = 2 * math.pi * f
        H = np.linalg.solve(s.C - w**2 * s.M + 1j * w * s.B, s.Kh + 1j * w * s.Bh)[i]
        g = np.sum(H * np.exp(-1j * w * tau))
        return abs(g) ** 2 * gd(f / speed) / speed

    val, err = quad(integrand, fmin, fmax, points=[1.0, 1.5, 4.0, 10.0, 12.0], limit=500,
                    epsabs=0, epsrel=1e-10)
    return math.sqrt(val)


def test_iso8608_rms_against_quadrature():
    from ridecomfort.examples import load_example
    from ridecomfort.road import iso8608_psd

    v = load_example("half-car")
    s = assemble(v)
    speed, fmin, fmax = 20.0, 0.5, 30.0
    f = np.linspace(fmin, fmax, 20001)
    res = iso8608_response(s, f, vehicle=v, speed=speed, road_class="C", tracks="identical")
    assert res.psd.shape == (f.size, s.n_dof)
    for dof in ("body.z", "body.pitch", "w1.z"):
        ref = _quad_rms(s, v, speed, lambda n: iso8608_psd(n, "C"), fmin, fmax, dof)
        # trapezoidal rule, df = 1.5e-3 Hz: error ~ df^2 max|S''| / 12 relative to the
        # integral, below 1e-6 here (resonance widths >= 0.3 Hz, G ~ 1/f^2 from 0.5 Hz)
        assert_allclose(res.rms[s.dof.index(dof)], ref, rtol=1e-5)


def test_coherence_scales_bounce_of_a_symmetric_car():
    """Mirror-symmetric car: bounce PSD scales by (1 + rho) / 2, roll vanishes for rho = 1."""
    v = symmetric_spatial_car()
    s = assemble(v)
    f = np.linspace(0.5, 20.0, 400)
    speed = 15.0
    same = iso8608_response(s, f, vehicle=v, speed=speed, road_class="B", tracks="identical")
    indep = iso8608_response(s, f, vehicle=v, speed=speed, road_class="B", tracks="independent")
    iso = iso8608_response(s, f, vehicle=v, speed=speed, road_class="B", tracks="isotropic",
                           track_width=1.5)
    from ridecomfort.road import isotropic_coherence

    rho = isotropic_coherence(f / speed, 1.5)
    iz, ir = s.dof.index("body.z"), s.dof.index("body.roll")
    scale = same.psd[:, iz].max()
    assert_allclose(indep.psd[:, iz], same.psd[:, iz] / 2, rtol=1e-10, atol=1e-14 * scale)
    assert_allclose(iso.psd[:, iz], same.psd[:, iz] * (1 + rho) / 2, rtol=1e-10,
                    atol=1e-14 * scale)
    # roll cancels between the left and right inputs: round-off of size cond(D) eps remains
    w = 2 * math.pi * f
    cond = max(np.linalg.cond(s.C - wi**2 * s.M + 1j * wi * s.B) for wi in w)
    bound = (10 * cond * np.finfo(float).eps) ** 2
    assert (same.psd[:, ir] <= bound * indep.psd[:, ir]).all()
    assert indep.psd[:, ir].max() > 0
    # antisymmetric part: roll PSD scales by (1 - rho) / 2 relative to independent's 1/2
    assert_allclose(iso.psd[:, ir], indep.psd[:, ir] * (1 - rho), rtol=1e-8,
                    atol=1e-12 * indep.psd[:, ir].max())


def test_response_psd_single_track_and_shape_check():
    v = plane_car()
    s = assemble(v)
    f = np.linspace(0.5, 5.0, 11)
    tr = road_frequency_response(s, f, vehicle=v, speed=10.0)
    G = np.full(f.size, 1e-4)
    res = response_psd(tr, G)
    assert_allclose(res.psd, np.abs(tr.H[:, :, 0]) ** 2 * 1e-4, rtol=1e-13)
    with pytest.raises(InputError, match="road_psd: expected shape"):
        response_psd(tr, np.ones((f.size, 2, 2)))


def test_road_psd_response_accepts_the_road_spectrum():
    """The spectrum of a generated iso8608 road plugs in; zero outside its band."""
    from ridecomfort.road import iso8608

    v = symmetric_spatial_car()
    s = assemble(v)
    road = iso8608("C", seed=1, tracks="isotropic", track_width=1.5)
    speed = 20.0
    f = np.linspace(0.1, 80.0, 800)  # n up to 4 cycles/m, beyond the band's 2.83
    res = road_psd_response(s, f, vehicle=v, speed=speed, spectrum=road.spectrum)
    ref = iso8608_response(s, f, vehicle=v, speed=speed, road_class="C", track_width=1.5)
    inside = (f / speed >= road.spectrum.n_min) & (f / speed <= road.spectrum.n_max)
    assert_allclose(res.psd[inside], ref.psd[inside], rtol=1e-12)
    assert not res.psd[~inside].any()


@pytest.mark.parametrize("speed", [0.0, -3.0, float("nan"), float("inf"), "fast"])
def test_bad_speed(speed):
    v = plane_car()
    with pytest.raises(InputError, match="speed"):
        road_frequency_response(assemble(v), [1.0], vehicle=v, speed=speed)


@pytest.mark.parametrize(("fmin", "fmax", "points", "match"), [
    (5.0, 5.0, 10, "fmin: must be < fmax"),
    (6.0, 5.0, 10, "fmin: must be < fmax"),
    (0.0, 5.0, 10, "fmin: must be > 0"),
    (1.0, 5.0, 1, "points"),
    (1.0, float("inf"), 10, "finite"),
])
def test_bad_grid(fmin, fmax, points, match):
    with pytest.raises(InputError, match=match):
        frequency_grid(fmin, fmax, points)


def test_bad_frequencies_and_tracks():
    v = plane_car()
    s = assemble(v)
    with pytest.raises(InputError, match="frequencies"):
        frequency_response(s, [-1.0])
    with pytest.raises(InputError, match="tracks"):
        road_frequency_response(s, [1.0], vehicle=v, speed=3.0, tracks="middle")
    other = symmetric_spatial_car()
    with pytest.raises(InputError, match="does not fit the vehicle"):
        road_frequency_response(s, [1.0], vehicle=other, speed=3.0)
    with pytest.raises(InputError, match="class"):
        iso8608_response(s, [1.0], vehicle=v, speed=3.0, road_class="Z")
    with pytest.raises(InputError, match="> 0 Hz"):
        iso8608_response(s, [0.0, 1.0], vehicle=v, speed=3.0, road_class="A")


def test_grid_endpoints():
    g = frequency_grid(0.5, 50.0, 5)
    assert_allclose(g, [0.5, 0.5 * 10**0.5, 5.0, 5.0 * 10**0.5, 50.0], rtol=1e-14)
    assert_allclose(frequency_grid(0.0, 4.0, 5, spacing="linear"), [0, 1, 2, 3, 4])


def test_derived_channels_in_the_frequency_domain():
    """Body-point acceleration, travel and tire force from the DOF responses by hand."""
    v = symmetric_spatial_car()
    s = assemble(v)
    f = np.array([0.0, 1.1, 8.0])
    w = 2 * math.pi * f
    names = ["body@x=0.5,y=0.3:acc", "w2R:travel", "w1L:tire_force"]
    fr = road_frequency_response(s, f, vehicle=v, speed=12.0, outputs=names + ["displacement"],
                                 tracks="separate")
    assert fr.units[:3] == ("m/s²", "m", "N")
    q = {d: fr.response(d) for d in s.dof}
    point = q["body.z"] - 0.3 * q["body.roll"] + 0.5 * q["body.pitch"]
    assert_allclose(fr.response(names[0]), -(w**2)[:, None] * point, rtol=1e-12, atol=1e-15)
    # w2R: x = -1.5, y = -0.75; travel z_w - w(x, y)
    body_at_w2r = q["body.z"] + 0.75 * q["body.roll"] - 1.5 * q["body.pitch"]
    assert_allclose(fr.response(names[1]), q["w2R.z"] - body_at_w2r, rtol=1e-12, atol=1e-15)
    # tire force c_g (h - z_w) + k_g (h' - z_w'); the left front input is the left track
    h = np.column_stack([np.ones(3), np.zeros(3)])
    force = (2.0e5 + 1j * w[:, None] * 50.0) * (h - q["w1L.z"])
    assert_allclose(fr.response(names[2]), force, rtol=1e-12, atol=1e-9)
    # static: on one profile under both tracks nothing deflects
    both = road_frequency_response(s, [0.0], vehicle=v, speed=12.0, outputs=names[1:])
    assert_allclose(both.H, 0.0, atol=1e-9)


# --------------------------------------------------------------------------- which vehicle

_ROAD_CALLS = {
    "road_frequency_response": lambda s, f, **kw: road_frequency_response(
        s, f, speed=15.0, outputs=["body.z:acc", "w1L:travel", "w2R:tire_force"],
        tracks="separate", **kw),
    "road_psd_response": lambda s, f, **kw: road_psd_response(
        s, f, speed=15.0, spectrum=_spectrum(), outputs=["body.z:acc", "w1L:travel"], **kw),
    "iso8608_response": lambda s, f, **kw: iso8608_response(
        s, f, speed=15.0, road_class="C", outputs=["body.z:acc", "w1L:travel"], **kw),
}


def _spectrum():
    from ridecomfort.road import iso8608

    return iso8608("C", seed=0, track_width=1.5).spectrum


@pytest.mark.parametrize("name", list(_ROAD_CALLS))
def test_vehicle_defaults_to_the_one_the_system_was_built_from(name):
    """No vehicle= reads system.vehicle: the very same arrays as passing it."""
    from ridecomfort.examples import load_example

    v = load_example("car")
    s = assemble(v)
    assert s.vehicle is v
    f = np.geomspace(0.5, 30.0, 57)
    call = _ROAD_CALLS[name]
    a, b = call(s, f), call(s, f, vehicle=v)
    if name == "road_frequency_response":
        assert a.inputs == b.inputs == ("left", "right")
        np.testing.assert_array_equal(a.H, b.H)
        assert np.abs(a.H).min() > 0
    else:
        np.testing.assert_array_equal(a.psd, b.psd)
        np.testing.assert_array_equal(a.rms, b.rms)
        assert (a.rms > 0).all()
    assert a.outputs == b.outputs and a.units == b.units


@pytest.mark.parametrize("name", list(_ROAD_CALLS))
def test_a_system_without_vehicle_needs_vehicle(name):
    """A system built from matrices (or with its vehicle dropped) and no vehicle=."""
    import dataclasses

    call = _ROAD_CALLS[name]
    bare = dataclasses.replace(assemble(symmetric_spatial_car()), vehicle=None)
    for s in (quarter_car(), bare):
        assert s.vehicle is None
        with pytest.raises(InputError, match=rf"^{name}: give vehicle=\.\.\., the description "
                           r"the system was built from \(axle positions for the wheelbase "
                           r"delay\)$"):
            call(s, [1.0, 2.0])
    # with the vehicle given it works again, and equals the assembled system's own
    v = symmetric_spatial_car()
    np.testing.assert_array_equal(
        _values(call(bare, [1.0, 2.0], vehicle=v)), _values(call(assemble(v), [1.0, 2.0])))


def _values(result):
    return result.H if hasattr(result, "H") else result.psd


@pytest.mark.parametrize("name", list(_ROAD_CALLS))
def test_a_vehicle_that_does_not_fit_the_system(name):
    call = _ROAD_CALLS[name]
    plane = assemble(plane_car(unsprung=True))          # inputs h1, h2; 4 DOF
    spatial = assemble(symmetric_spatial_car())         # inputs h1L, h1R, h2L, h2R; 7 DOF
    # other road inputs
    with pytest.raises(InputError, match=rf"^{name}: the system \(inputs h1L, h1R, h2L, h2R; "
                       r"7 DOF\) does not fit the vehicle \(inputs h1, h2; 4 DOF\)$"):
        call(spatial, [1.0], vehicle=plane_car(unsprung=True))
    # the same road inputs, other coordinates (no wheel masses)
    with pytest.raises(InputError, match=rf"^{name}: the system \(inputs h1, h2; 4 DOF\) does "
                       r"not fit the vehicle \(inputs h1, h2; 2 DOF\)$"):
        call(plane, [1.0], vehicle=plane_car())


def test_vehicle_of():
    from ridecomfort.dynamics.fit import vehicle_of

    v = plane_car()
    s = assemble(v)
    other = plane_car(a1=1.0)                           # same inputs and DOF: it fits
    assert vehicle_of(s) is v
    assert vehicle_of(s, other) is other
    with pytest.raises(InputError, match="^simulate: give vehicle="):
        vehicle_of(quarter_car(), where="simulate")
    with pytest.raises(InputError, match="^vehicle: the system .* does not fit"):
        vehicle_of(s, symmetric_spatial_car())
    # equal inputs and DOF count, other coordinates: a car and a reduced car with 5 seats
    from ridecomfort.examples import load_example

    car = load_example("car")
    data = dict(
        name="reduced", model="spatial", unsprung=False,
        body={"mass": 1200.0, "roll_inertia": 450.0, "pitch_inertia": 1900.0},
        axle=[dict(x=1.2, half_track=0.76, spring=3e4, damper=2e3, tire=2e5),
              dict(x=-1.5, half_track=0.75, spring=2.4e4, damper=1.9e3, tire=2e5)],
        added_mass=[dict(name=f"s{i}", kind="one_point", mass=80.0, x=0.2, y=0.3, spring=5e4)
                    for i in range(5)])
    reduced = Vehicle.from_dict(data)
    assert reduced.inputs == car.inputs and len(reduced.dof) == len(car.dof) == 8
    with pytest.raises(InputError, match=r"8 DOF\): coordinate 2 is body.z in the system, "
                                         r"a2.z in the vehicle$"):
        vehicle_of(assemble(car), reduced)


@pytest.mark.parametrize("name", list(_ROAD_CALLS))
def test_the_former_positional_vehicle_is_refused(name):
    """``f(system, vehicle, freqs, ...)`` no longer exists: loud errors, never a result."""
    v = symmetric_spatial_car()
    s = assemble(v)
    fn = {"road_frequency_response": road_frequency_response,
          "road_psd_response": road_psd_response, "iso8608_response": iso8608_response}[name]
    kw = {"road_frequency_response": {},
          "road_psd_response": {"spectrum": _spectrum()},
          "iso8608_response": {"road_class": "C"}}[name]
    # the vehicle where the frequencies go
    with pytest.raises(InputError, match=r"^freqs_hz: expected frequencies in Hz, got a "
                       r"Vehicle; the vehicle is the keyword vehicle= \(default: "
                       r"system\.vehicle\)$"):
        fn(s, v, speed=10.0, **kw)
    # the whole former call: one positional argument too many
    with pytest.raises(TypeError, match=rf"{name}\(\) takes 2 positional arguments but 3"):
        fn(s, v, [1.0, 2.0], speed=10.0, **kw)


def test_frequencies_that_are_not_numbers():
    with pytest.raises(InputError, match="frequencies: expected a 1-D array of frequencies "
                       "in Hz, got str 'fast'"):
        frequency_response(quarter_car(), "fast")


@pytest.mark.parametrize("track", ["both", "left", "right"])
def test_spectral_factor_squares_to_the_track_spectral_matrix(track):
    from ridecomfort.dynamics.frequency import spectral_factor

    G = np.array([0.0, 1e-6, 3.0, 2.5e-3])
    rho = np.array([1.0, -0.3, 0.0, 0.999])
    F = spectral_factor(G, rho, track=track)
    S = np.einsum("fij,fkj->fik", F, F)
    ref = np.zeros((4, 2, 2))
    if track == "both":
        ref[:, 0, 0] = ref[:, 1, 1] = G
        ref[:, 0, 1] = ref[:, 1, 0] = rho * G
    else:
        k = 0 if track == "left" else 1
        ref[:, k, k] = G
    assert_allclose(S, ref, rtol=1e-14, atol=1e-16 * G.max())
    assert not np.triu(F, 1).any()  # lower triangular (Cholesky)
    with pytest.raises(InputError, match="track: expected one of both, left, right"):
        spectral_factor(G, rho, track="middle")


def test_road_psd_response_on_one_track_is_the_single_track_psd():
    """A profile on the left track only: S_y = |H_left|^2 G, as response_psd of one track."""
    from ridecomfort.road import iso8608

    v = symmetric_spatial_car()
    s = assemble(v)
    spec = iso8608("C", seed=0, track="left").spectrum
    f = np.linspace(0.5, 30.0, 50)
    one = road_psd_response(s, f, vehicle=v, speed=15.0, spectrum=spec, track="left")
    tr = road_frequency_response(s, f, vehicle=v, speed=15.0, tracks="left")
    ref = response_psd(tr, spec.psd(f / 15.0) / 15.0)
    assert_allclose(one.psd, ref.psd, rtol=1e-12, atol=1e-14 * ref.psd.max())
    assert not one.road_psd[:, 1].any() and one.road_psd[:, 0, 0].all()


def test_a_singular_frequency_response_is_a_computation_error_not_bad_input():
    """A free mass (no spring) at 0 Hz: the solver fails, which the caller did not cause."""
    from ridecomfort.exceptions import ComputationError
    from ridecomfort.model.system import LinearSystem

    free = LinearSystem(M=np.eye(1), B=np.zeros((1, 1)), C=np.zeros((1, 1)),
                        Kh=np.zeros((1, 1)), Bh=np.ones((1, 1)), dof=("body.z",),
                        inputs=("h1",), n=0, p=1, m=0)
    with pytest.raises(ComputationError, match=r"^frequency response: C - w\^2 M \+ i w B is "
                       r"singular at f = 0 Hz"):
        frequency_response(free, [0.0, 1.0])
    assert not isinstance(ComputationError("x"), InputError)
    assert frequency_response(free, [1.0]).H.shape == (1, 1, 1)


@pytest.mark.parametrize("args, match", [
    (("low", 5.0, 10), "fmin and fmax must be numbers"),
    ((1.0, 5.0, "ten"), "points: must be a whole number from 2 to 1000000, got 'ten'"),
    ((1.0, 5.0, 10**23), "points: must be a whole number from 2 to 1000000, got a 24-digit"),
    ((1.0, 5.0, 2.5), "points"),
    ((1.0, 5.0, True), "points"),
])
def test_bad_grid_arguments_are_input_errors(args, match):
    with pytest.raises(InputError, match=match):
        frequency_grid(*args)
    assert frequency_grid(1.0, 5.0, 3.0).size == 3  # a whole float is a count
