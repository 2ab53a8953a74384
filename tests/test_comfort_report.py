"""The comfort report: frequency domain against time domain, closed forms, scaling, points.

References used below, independent of :mod:`ridecomfort.comfort.report`:

- the line sum: an ISO 8608 road of :func:`ridecomfort.road.iso8608` is a
  finite sum of harmonic lines ``A_k cos(2 pi n_k s + phi_k)`` per track, so
  the steady weighted response is a finite sum of lines with complex
  amplitudes ``Y_k = W(f_k) sum_t H_t(f_k) A_kt e^(i phi_k)``
  (``f_k = v n_k``, ``H_t`` the frequency response from track t with the
  wheelbase filter) and its mean square over whole road periods is exactly
  ``sum_k |Y_k|^2 / 2``.
- the exact statistical spread of a record of length T < the road period:
  with the phases independent and uniform, the mean square ``M`` of the record
  has ``E M = sum_k p_k``, ``p_k = |Y_k|^2 / 2``, and (the cross terms of
  ``y^2`` are uncorrelated, ``E[(1/T int cos(W t + theta) dt)^2] = sinc^2(W T/2)/2``)

      var M = sum_{k != l} p_k p_l sinc^2(pi (f_k - f_l) T)  (+ sum-frequency terms)

  The sum-frequency terms are below ``max p_k^2 / (2 pi f_min T)^2``, about
  1e-5 of the variance here, and are left out.  For a Gaussian process the
  same sum becomes ``int S^2 df / T``, i.e. the report's ``1/(B_e T)``.
"""

import dataclasses
import math

import numpy as np
import pytest
from numpy.testing import assert_allclose

from ridecomfort.cli.points import parse_point
from ridecomfort.cli.roadspec import parse_road
from ridecomfort.comfort import (
    COMFORT_BANDS,
    ComfortReport,
    MassPoint,
    comfort_point,
    comfort_points,
    comfort_report,
    effective_bandwidth,
    frequency_comfort,
    gaussian_vdv,
    settling_time,
    speed_sweep,
    time_comfort,
    weighting,
)
from ridecomfort.derive.assembly import assemble
from ridecomfort.dynamics.channels import BodyPoint, Channel
from ridecomfort.dynamics.frequency import road_frequency_response
from ridecomfort.examples import load_example
from ridecomfort.exceptions import InputError, RideComfortWarning
from ridecomfort.road import iso8608

SPEED = 20.0


@pytest.fixture(scope="module")
def car():
    vehicle = load_example("car")
    return vehicle, assemble(vehicle)


def _width(vehicle):
    return 2.0 * float(np.mean([a.half_track for a in vehicle.axles]))


def _lines(road, system, vehicle, speed, channels, weightings):
    """Frequencies (Hz) and ``p_k = |Y_k|^2/2`` of every random-phase line, per channel."""
    comp = {}
    for t, prof in enumerate((road.left, road.right)):
        for n, a, phi in zip(prof.frequencies, prof.amplitudes, prof.phases, strict=True):
            c = comp.setdefault((float(n), float(phi)), np.zeros(2, complex))
            c[t] += a * np.exp(1j * phi)
    keys = sorted(comp)
    f = np.array([k[0] for k in keys]) * speed
    coef = np.array([comp[k] for k in keys])
    tr = road_frequency_response(system, f, vehicle=vehicle, speed=speed, outputs=list(channels),
                                 tracks="separate")
    Y = np.einsum("fot,ft->fo", tr.H, coef)
    W = np.stack([weighting(w, f) for w in weightings], axis=1)
    return f, 0.5 * np.abs(W * Y) ** 2


def _mean_square_rel_std(f, p, T, spacing):
    """Exact relative std of the record's mean square (module docstring), per channel.

    The lines lie on a grid of `spacing` Hz, so the double sum is
    ``sum_{m != 0} sinc^2(pi m spacing T) c(m)`` with ``c`` the autocorrelation
    of ``p`` on that grid.
    """
    index = np.rint((f - f.min()) / spacing).astype(int)
    assert_allclose(f, f.min() + index * spacing, rtol=0, atol=1e-9 * f.max())
    assert np.unique(index).size == index.size
    lags = np.arange(-index.max(), index.max() + 1)
    kernel = np.sinc(lags * spacing * T) ** 2  # numpy's sinc(x) = sin(pi x)/(pi x)
    kernel[index.max()] = 0.0  # k = l
    out = []
    for k in range(p.shape[1]):
        grid = np.zeros(index.max() + 1)
        grid[index] = p[:, k]
        c = np.correlate(grid, grid, mode="full")
        out.append(math.sqrt(kernel @ c) / grid.sum())
    return np.array(out)


# --------------------------------------------------------------------------- time = line sum

def test_time_domain_over_one_road_period_equals_the_line_sum(car):
    """No statistics: a record of exactly one road period has the line sum as its mean square.

    Lines at odd multiples of 0.0025 cycles/m and the right track's own lines
    between them make the road periodic in 400 m = 20 s at 20 m/s = 8000
    samples at 400 Hz.  What is left is the start transient after the
    settling time (amplitude 1e-3 of its start, cross term in the mean
    square at most 2e-3/(r T) = 6e-5 with r = 1.78/s, T = 20 s, so 3e-5 in
    a_w) and the O(dt^4) hold of the simulation (below 1e-5 here).
    """
    vehicle, system = car
    road = iso8608("C", seed=3, track_width=_width(vehicle), n_min=0.01, n_max=2.01, lines=400)
    points = comfort_points(vehicle, [MassPoint(1), BodyPoint(1.2, 0.4)], rotational=True)
    rep = time_comfort(system, road, vehicle=vehicle, speed=SPEED, duration=20.0, points=points,
                       dt=0.0025)
    assert rep.record.samples == 8000
    axes = [a for p in rep.points for a in p.axes]
    channels = [a.channel for a in axes]
    assert channels == ["a1.z:acc", "body.roll:acc", "body.pitch:acc", "body@x=1.2,y=0.4:acc"]
    assert [a.weighting for a in axes] == ["Wk", "We", "We", "Wk"]
    f, p = _lines(road, system, vehicle, SPEED, channels, [a.weighting for a in axes])
    assert_allclose([a.a_w for a in axes], np.sqrt(p.sum(axis=0)), rtol=3e-5)


# --------------------------------------------------------------------------- frequency = time

@pytest.fixture(scope="module")
def random_pair(car):
    """The default ISO 8608 road (2000 lines), class C, 60 s at 20 m/s, both methods."""
    vehicle, system = car
    road = iso8608("C", seed=0, track_width=_width(vehicle))
    points = comfort_points(vehicle, [MassPoint(1), BodyPoint(1.2, 0.4)])
    freq = frequency_comfort(system, road, vehicle=vehicle, speed=SPEED, duration=60.0,
                             points=points)
    time = time_comfort(system, road, vehicle=vehicle, speed=SPEED, duration=60.0,
                        points=points, dt=0.0025)
    return road, freq, time


def test_frequency_grid_is_converged_and_the_band_is_the_road_band(random_pair):
    _, freq, _ = random_pair
    g = freq.grid
    assert g.band_hz == pytest.approx((0.5, 2.83 * SPEED))
    assert g.breakpoints_hz == pytest.approx((0.011 * SPEED, 0.5, 2.83 * SPEED))
    assert g.rel_change < 1e-6
    # an independent rule: Simpson on 40 001 linearly spaced points, h = 1.4e-3 Hz, far
    # below the 0.6 Hz width of the narrowest resonance (error ~(h/0.6)^4, 3e-11)
    from scipy.integrate import simpson

    from ridecomfort.dynamics.frequency import road_psd_response

    vehicle = load_example("car")
    f = np.linspace(*g.band_hz, 40_001)
    road = random_pair[0]
    r = road_psd_response(assemble(vehicle), f, speed=SPEED, spectrum=road.spectrum,
                          outputs=list(freq.channels))
    ref = np.sqrt(simpson(r.psd * np.abs(weighting("Wk", f))[:, None] ** 2, x=f, axis=0))
    assert_allclose([p.axis("z").a_w for p in freq.points], ref, rtol=1e-9)


def test_frequency_and_time_a_w_agree_within_the_statistical_error(car, random_pair):
    """A 60 s record (1200 m) of a road whose period is 1419 m.

    The expected time-domain a_w^2 is the line sum, which is the frequency
    integral over the whole road band: in-band a_w^2 times (1 + out_of_band),
    to the midpoint error of the lines (asserted below 1e-6).  The tolerance
    is 3 exact standard deviations of the record's mean square (module
    docstring), halved for a_w; those are also below the report's Gaussian
    1/(2 sqrt(B_e T)), which is therefore a safe bound for this road.
    """
    vehicle, system = car
    road, freq, time = random_pair
    channels = list(freq.channels)
    f, p = _lines(road, system, vehicle, SPEED, channels, ["Wk"] * len(channels))
    line_sum = p.sum(axis=0)
    expected = np.array([q.axis("z").a_w for q in freq.points]) \
        * np.sqrt(1.0 + np.array(freq.grid.out_of_band))
    assert_allclose(np.sqrt(line_sum), expected, rtol=1e-6)
    spec = road.spectrum
    spacing = 0.5 * (spec.n_max - spec.n_min) / spec.lines * SPEED  # the right track's own lines
    rel_std = 0.5 * _mean_square_rel_std(f, p, time.duration, spacing)
    gaussian = np.array([q.axis("z").a_w_rel_std for q in freq.points])
    assert np.all(rel_std < gaussian)
    # the time report takes B_e over the whole road band (what the record holds), the
    # frequency report over 0.5-80 Hz: they differ by the out-of-band share (~1e-3)
    assert_allclose(gaussian, [q.axis("z").a_w_rel_std for q in time.points],
                    rtol=2 * max(freq.grid.out_of_band))
    measured = np.array([q.axis("z").a_w for q in time.points])
    assert np.all(np.abs(measured / expected - 1.0) <= 3.0 * rel_std), \
        (measured / expected - 1.0, rel_std)


def test_vdv_gaussian_estimate_against_the_time_domain(random_pair):
    """VDV = 3^(1/4) a_w T^(1/4) against the record's VDV, within 3 times the Gaussian bound."""
    _, freq, time = random_pair
    for pf, pt in zip(freq.points, time.points, strict=True):
        zf, zt = pf.axis("z"), pt.axis("z")
        assert zf.vdv == pytest.approx(3.0 ** 0.25 * zf.a_w * 60.0 ** 0.25, rel=1e-14)
        assert abs(zt.vdv / zf.vdv - 1.0) <= 3.0 * zf.vdv_rel_std
        assert zf.vdv_rel_std == pytest.approx(math.sqrt(48 / 9) / 4 / math.sqrt(
            zf.bandwidth_hz * 60.0), rel=1e-12)


def test_time_domain_only_figures(random_pair):
    _, freq, time = random_pair
    for p in freq.points:
        z = p.axis("z")
        assert math.isnan(z.crest_factor) and math.isnan(z.mtvv) and math.isnan(z.peak)
    for p in time.points:
        z = p.axis("z")
        # a Gaussian record of 24000 samples: peaks of 3-5 sigma
        assert 3.0 < z.crest_factor < 5.5
        assert z.mtvv > z.a_w and z.peak == pytest.approx(z.crest_factor * z.a_w, rel=1e-12)
        assert z.vdv == pytest.approx(
            (np.sum(time.weighted[time.channels.index(z.channel)] ** 4) * 0.0025) ** 0.25,
            rel=1e-12)


# --------------------------------------------------------------------------- scaling

def test_a_w_doubles_from_one_road_class_to_the_next(car):
    """Gd(n0) grows 4-fold per class, so a_w (linear in the road) exactly 2-fold."""
    vehicle, system = car
    points = comfort_points(vehicle, [MassPoint(1), BodyPoint(1.2, 0.4)], rotational=True)
    values = []
    for c in "ABCDE":
        road = iso8608(c, seed=1, track_width=_width(vehicle))
        rep = frequency_comfort(system, road, vehicle=vehicle, speed=SPEED, points=points)
        values.append([a.a_w for p in rep.points for a in p.axes])
    values = np.array(values)
    assert_allclose(values[1:] / values[:-1], 2.0, rtol=1e-12)
    # the time domain too: same seed, same phases, amplitudes sqrt(2 Gd dn)
    t = [[a.a_w for p in time_comfort(system, iso8608(c, seed=1, track_width=_width(vehicle)),
                                      vehicle=vehicle, speed=SPEED, duration=5.0,
                                      points=points).points for a in p.axes] for c in "CD"]
    assert_allclose(np.array(t[1]) / np.array(t[0]), 2.0, rtol=1e-10)


# --------------------------------------------------------------------------- sine road

@pytest.mark.parametrize("track", ["both", "left"])
def test_sine_road_a_w_is_w_times_h_times_amplitude_over_root_two(car, track):
    """A sine of wavelength 4 m at 16 m/s: 4 Hz, 40 whole periods in 10 s at 400 Hz.

    Steady state a_w = |W(f)| |H(f)| A / sqrt(2) with H from the track(s) to
    the channel, wheelbase filter included.  The default settling drops the
    rear axle's arrival and the start transient, leaving it at 1e-3 of its
    size: a cross term in the mean square below 2e-3/(r T) = 1.1e-4
    (r = 1.78/s, T = 10 s), so 6e-5 in a_w.  The sampled peak misses the
    crest by at most half a sample, 1 - cos(pi/100) = 4.9e-4, and may carry
    the transient's 1e-3 at the start of the record.
    """
    vehicle, system = car
    A, lam, v = 0.01, 4.0, 16.0
    road = parse_road(f"sine:amplitude={A},wavelength={lam},track={track}")
    points = comfort_points(vehicle, [MassPoint(1), BodyPoint(-1, -0.5), BodyPoint(0, 0)],
                            rotational=True)
    rep = time_comfort(system, road, vehicle=vehicle, speed=v, duration=10.0, points=points)
    assert rep.record.settle > 2.75 / v + settling_time(system, weightings=("Wk", "We"))
    f0 = v / lam
    axes = [a for p in rep.points for a in p.axes]
    tr = road_frequency_response(system, [f0], vehicle=vehicle, speed=v,
                                 outputs=[a.channel for a in axes], tracks=track)
    ref = [abs(weighting(a.weighting, f0)) * abs(tr.H[0, k, 0]) * A / math.sqrt(2)
           for k, a in enumerate(axes)]
    assert_allclose([a.a_w for a in axes], ref, rtol=6e-5)
    for a in axes:
        # a sinusoid: crest factor sqrt(2), VDV (3/8)^(1/4) amplitude T^(1/4), MTVV = a_w
        assert a.crest_factor == pytest.approx(math.sqrt(2), rel=1.5e-3)
        assert a.vdv == pytest.approx((3 / 8) ** 0.25 * math.sqrt(2) * a.a_w * 10 ** 0.25,
                                      rel=1e-4)
        assert a.mtvv == pytest.approx(a.a_w, rel=1e-4)


# --------------------------------------------------------------------------- transient roads

def test_bump_record_starts_at_rest_and_keeps_every_sample(car):
    vehicle, system = car
    road = parse_road("bump:height=0.05,length=0.5,start=1")
    rep = comfort_report(system, road, vehicle=vehicle, speed=10.0, duration=3.0)
    assert rep.method == "time" and rep.record.settle == 0.0 and rep.record.samples == 1200
    z = rep.point("a1").axis("z")
    # the seat is at rest until the front wheel reaches the bump at 0.1 s (up to the
    # ripple of the FFT weighting, whose discrete response is not exactly causal: the
    # weighting above the Nyquist frequency aliases; ~2e-9 of the peak here)
    k = rep.channels.index("a1.z:acc")
    assert np.all(np.abs(rep.weighted[k, :30]) < 1e-7 * z.peak)
    assert np.max(np.abs(rep.weighted[k, 60:])) > 0.1 * z.peak
    assert z.crest_factor > 3 and z.mtvv > z.a_w
    assert "MTVV" in " ".join(z.additional_methods)
    assert math.isnan(z.a_w_rel_std)


def test_frequency_method_needs_a_random_road(car):
    vehicle, system = car
    with pytest.raises(InputError, match="frequency method: needs a random road"):
        frequency_comfort(system, parse_road("bump:height=0.05,length=0.5"), vehicle=vehicle,
                          speed=10.0)


# --------------------------------------------------------------------------- points and bands

def test_default_points_are_the_seats_or_the_body_cg():
    truck = load_example("truck-8-wheel")
    assert [p.name for p in comfort_points(truck)] == ["a1"]  # the seat; a3 is the cargo
    assert [p.position for p in comfort_points(truck)] == ["seat_surface"]
    unnamed = dataclasses.replace(truck, added_masses=tuple(
        dataclasses.replace(am, name=f"mass {i}") for i, am in enumerate(truck.added_masses)))
    assert [p.name for p in comfort_points(unnamed)] == ["a1", "a3"]  # every one-point mass
    assert [p.name for p in comfort_points(truck, (t for t in [MassPoint(2), BodyPoint(0, 0),
                                                                MassPoint(2)]))] == \
        ["a2", "body"]  # any iterable; repeats listed once
    assert comfort_points(truck, [MassPoint(2)])[0].position == "floor"  # the 4-mount power unit
    car = load_example("car")
    bare = dataclasses.replace(car, added_masses=())
    assert [(p.name, p.channels) for p in comfort_points(bare)] == \
        [("body", (Channel.dof("body.z", "acc"),))]


def test_parse_point_forms_and_errors():
    """The command line's --at forms (ridecomfort.cli.points), into the library's points."""
    car = load_example("car")
    assert tuple(map(str, parse_point("a1", car).channels)) == ("a1.z:acc",)
    assert parse_point("Driver Seat", car).name == "a1"
    # one syntax with --channel (body@...), the older --at form body:... read the same
    for text in ("body@x=1.2,y=0.4", "body:x=1.2,y=0.4", "body@y=0.4,x=1.2"):
        p = parse_point(text, car)
        assert (p.name, tuple(map(str, p.channels)), p.position) == \
            ("body@x=1.2,y=0.4", ("body@x=1.2,y=0.4:acc",), "floor")
        assert p == comfort_point(car, BodyPoint(1.2, 0.4)) and p.place == BodyPoint(1.2, 0.4)
    assert parse_point("a1", car, rotational=True).axes == ("z", "rx", "ry")
    assert parse_point("body:x=1", car, rotational=True).axes == ("z",)
    half = load_example("half-car")
    assert parse_point("a1", half, rotational=True).channels == (
        Channel.dof("a1.z", "acc"), Channel.dof("body.pitch", "acc"))
    for bad, msg in [("a2", "unknown added mass 'a2'"), ("seat", "unknown point 'seat'"),
                     ("body:y=1", "x is required"),
                     ("body:x=one", "x: must be a number from -100 to 100"),
                     ("body:z=1", "expected body@x=X")]:
        with pytest.raises(InputError, match=msg):
            parse_point(bad, car)
    with pytest.raises(InputError, match="plane model has no roll"):
        parse_point("body:x=1,y=0.5", half)


def test_rotational_total_value_uses_the_comfort_factors(car):
    vehicle, system = car
    road = iso8608("D", seed=2, track_width=_width(vehicle))
    rep = frequency_comfort(system, road, vehicle=vehicle, speed=15.0,
                            points=comfort_points(vehicle, [MassPoint(1)], rotational=True))
    p = rep.point("a1")
    z, rx, ry = (p.axis(a) for a in ("z", "rx", "ry"))
    assert (rx.factor, ry.factor, rx.unit) == (0.63, 0.40, "rad/s²")
    assert p.a_v == pytest.approx(math.sqrt(z.a_w**2 + (0.63 * rx.a_w) ** 2
                                            + (0.40 * ry.a_w) ** 2), rel=1e-14)
    assert p.reactions == tuple(b.label for b in COMFORT_BANDS if b.contains(p.a_v))


# --------------------------------------------------------------------------- helpers

def test_gaussian_vdv_and_effective_bandwidth():
    assert gaussian_vdv(1.0, 1.0) == pytest.approx(3 ** 0.25, rel=1e-15)
    assert gaussian_vdv(0.5, 16.0) == pytest.approx(0.5 * 2 * 3 ** 0.25, rel=1e-15)
    # S = exp(-f/f0): (int S)^2 / int S^2 = f0^2 / (f0/2) = 2 f0; trapezoid error ~(h/f0)^2/12
    f = np.linspace(0.0, 100.0, 100_001)
    S = np.stack([np.exp(-f / 2.0), 7.0 * np.exp(-f / 0.5)], axis=1)
    assert_allclose(effective_bandwidth(f, S), [4.0, 1.0], rtol=1e-6)
    assert np.isnan(effective_bandwidth(f, np.zeros_like(f)))


def test_settling_time_is_set_by_the_slowest_pole(car):
    _, system = car
    # the car's slowest pole decays at 2.06/s, faster than Wk's 0.4 Hz high-pass
    assert settling_time(system) == pytest.approx(math.log(1e3) / (2 * math.pi * 0.4 / 2**0.5),
                                                  rel=1e-12)


def test_speed_sweep_equals_single_reports(car):
    vehicle, system = car
    road = iso8608("B", seed=0, track_width=_width(vehicle))
    sweep = speed_sweep(system, road, vehicle=vehicle, speeds=[10, 20, 30])
    for v, rep in zip((10, 20, 30), sweep.reports, strict=True):
        one = frequency_comfort(system, road, vehicle=vehicle, speed=v)
        assert isinstance(rep, ComfortReport) and rep.speed == v
        assert rep.point("a1").axis("z").a_w == pytest.approx(one.point("a1").axis("z").a_w,
                                                               rel=1e-14)
    assert_allclose(sweep.values("a1"), [r.point("a1").axis("z").a_w for r in sweep.reports])


@pytest.mark.parametrize("kwargs, msg", [
    ({"speed": 0.0}, "speed: must be a finite number from 0.1 to 150 m/s, got 0"),
    ({"speed": 10.0, "duration": -1.0}, "duration: must be a finite number from 0.001 to 1e"),
    ({"speed": 10.0, "band": (80.0, 0.5)}, "band: must satisfy"),
    ({"speed": 10.0, "method": "fft"}, "method: expected one of frequency, time"),
    ({"speed": 10.0, "dt": 0.01}, "unknown option 'dt' for the frequency method"),
])
def test_bad_arguments(car, kwargs, msg):
    vehicle, system = car
    road = iso8608("C", seed=0, track_width=_width(vehicle))
    with pytest.raises(InputError, match=msg):
        comfort_report(system, road, vehicle=vehicle, **kwargs)


def test_vehicle_defaults_to_the_one_the_system_was_built_from():
    car = load_example("car")
    system = assemble(car)
    road = iso8608("C", seed=0)
    a = comfort_report(system, road, speed=20.0)
    b = comfort_report(system, road, vehicle=car, speed=20.0)
    assert a.points[0].axes[0].a_w == b.points[0].axes[0].a_w > 0
    with pytest.raises(InputError, match="give vehicle="):
        comfort_report(dataclasses.replace(system, vehicle=None), road, speed=20.0)
    with pytest.raises(InputError, match="give vehicle="):
        comfort_report(None, road, speed=20.0)


def test_a_vehicle_that_does_not_fit_the_system_is_refused():
    """The comfort report checks the vehicle against the system as simulate does."""
    car = load_example("car")
    system = assemble(car)
    road = iso8608("C", seed=0)
    half = load_example("half-car")
    for method in ("frequency", "time"):
        with pytest.raises(InputError, match=r"^comfort: the system \(inputs h1L, h1R, h2L, "
                           r"h2R; 8 DOF\) does not fit the vehicle \(inputs h1, h2; "):
            comfort_report(system, road, vehicle=half, speed=20.0, method=method,
                           duration=1.0)


def test_a_statistical_error_that_cannot_be_estimated_is_a_warning(car):
    """The time method still reports a_w; the Gaussian error it could not get is nan, warned."""
    vehicle, system = car

    class NotAPsd:
        n_min, n_max = 0.01, 2.0

        def psd(self, n):
            return -np.ones_like(n)

        def coherence(self, n):
            return np.zeros_like(n)

    road = dataclasses.replace(parse_road("sine:amplitude=0.01,wavelength=4"), spectrum=NotAPsd())
    with pytest.warns(RideComfortWarning, match="statistical error of a_w and VDV could not be "
                      "estimated .*spectrum: psd"):
        rep = time_comfort(system, road, vehicle=vehicle, speed=16.0, duration=2.0)
    z = rep.points[0].axis("z")
    assert math.isnan(z.a_w_rel_std) and z.a_w > 0


@pytest.mark.parametrize("call, match", [
    (lambda s: settling_time(s, decay=1.5), "decay: must be < 1"),
    (lambda s: settling_time(s, decay=0.0), "decay: must be a finite number > 0"),
    (lambda s: settling_time(s, weightings=("Wz",)), "weightings: expected names of"),
    (lambda s: gaussian_vdv(1.0, -1.0), "duration: must be a finite number >= 0"),
    (lambda s: speed_sweep(s, iso8608("C"), speeds=20.0), "speeds: expected an iterable"),
    (lambda s: comfort_points(s.vehicle, ["a1"]), r"got 'a1' \(text such as"),
    (lambda s: comfort_point(s.vehicle, MassPoint(3)), r"^point: unknown added mass 'a3'"),
    (lambda s: MassPoint(0), "point: an added mass number must be a whole number >= 1"),
])
def test_helpers_refuse_bad_arguments_with_input_errors(car, call, match):
    with pytest.raises(InputError, match=match):
        call(car[1])


def test_a_report_prints_as_a_summary_and_displays_as_a_table(car):
    """print(report) is a table of the figures, not the weighted arrays; HTML for Jupyter."""
    vehicle, system = car
    road = iso8608("C", track_width=_width(vehicle))
    report = comfort_report(system, road, vehicle=vehicle, speed=SPEED,
                            points=[MassPoint(1), BodyPoint(1.2, 0.4)])
    text = str(report)
    lines = text.splitlines()
    assert len(lines) == 2 + 2 and lines[0].startswith("ride comfort (ISO 2631-1) of two-axle")
    seat = report.point("a1").axis("z")
    assert f"{seat.a_w:.4g} m/s²" in lines[2] and "array" not in text
    assert repr(report) == (f"<ComfortReport frequency at 20 m/s: a1 a_v {report.points[0].a_v:.4g}"
                            f", body@x=1.2,y=0.4 a_v {report.points[1].a_v:.4g}>")
    rows = report.table()
    assert [r["point"] for r in rows] == ["a1", "body@x=1.2,y=0.4"]
    assert report._repr_html_().count("<tr>") == 1 + len(rows)
    assert report.lift_off is None       # no time history in the frequency domain
