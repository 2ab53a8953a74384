"""Road profiles, the ISO 8608 generator, the command-line form, wheel inputs."""

import math

import numpy as np
import pytest
from numpy.testing import assert_allclose
from scipy.integrate import quad
from scipy.signal import csd, welch

from ridecomfort.cli.roadspec import parse_road, road_help
from ridecomfort.exceptions import InputError
from ridecomfort.model.vehicle import Vehicle
from ridecomfort.road import (
    ISO8608_CLASSES,
    ISO8608_N0,
    Bump,
    Flat,
    Harmonic,
    Pothole,
    Ramp,
    Road,
    Sine,
    iso8608,
    iso8608_psd,
    isotropic_coherence,
    read_profile_csv,
    wheel_inputs,
    wheel_offsets,
)

SHAPES = [
    Bump(0.05, 0.5, 1.0),
    Pothole(0.03, 0.8, 2.0),
    Sine(0.01, 2.0, 0.5),
    Ramp(0.04, 0.6, 1.5),
    Ramp(-0.02, 0.3, 0.0),
    Harmonic(np.array([0.1, 0.7, 1.3]), np.array([0.01, 0.002, 0.001]),
             np.array([0.3, -1.0, 2.0])),
]


def test_bump_values_by_hand():
    b = Bump(0.05, 0.5, 1.0)
    s = np.array([0.0, 1.0, 1.125, 1.25, 1.375, 1.5, 2.0])
    assert_allclose(b.height(s), [0, 0, 0.025, 0.05, 0.025, 0, 0], atol=1e-17)
    # dh/ds = pi H / l sin(2 pi u): maximum pi*0.05/0.5 at u = 1/4
    assert_allclose(b.slope(np.array([1.125, 1.375])), [math.pi * 0.1, -math.pi * 0.1])
    assert_allclose(Pothole(0.05, 0.5, 1.0).height(s), -b.height(s))


def test_ramp_and_sine_by_hand():
    r = Ramp(0.04, 0.6, 1.5)
    assert_allclose(r.height(np.array([0.0, 1.5, 1.8, 2.1, 10.0])), [0, 0, 0.02, 0.04, 0.04],
                    atol=1e-17)
    assert_allclose(r.slope(np.array([1.8])), [0.5 * math.pi * 0.04 / 0.6])
    s = Sine(0.01, 2.0, 0.5)
    assert_allclose(s.height(np.array([0.0, 0.5, 1.0, 2.0])), [0, 0, 0.01, -0.01], atol=1e-17)
    assert_allclose(s.slope(np.array([0.5])), [0.01 * math.pi])


@pytest.mark.parametrize("prof", SHAPES, ids=lambda p: type(p).__name__)
def test_slope_is_the_derivative_and_profiles_are_continuous(prof):
    s = np.linspace(-1.0, 6.0, 7001)
    kinks = np.array([0.0, 0.3, 0.5, 1.0, 1.5, 2.0, 2.1, 2.8])
    s = s[np.abs(s[:, None] - kinks).min(axis=1) > 1e-3]
    eps = 1e-6
    fd = (prof.height(s + eps) - prof.height(s - eps)) / (2 * eps)
    scale = np.abs(prof.slope(s)).max()
    assert_allclose(prof.slope(s), fd, atol=1e-7 * scale)
    fine = np.linspace(-1.0, 6.0, 200_001)
    jump = np.abs(np.diff(prof.height(fine))).max()
    assert jump <= scale * (fine[1] - fine[0]) * 1.0001
    assert prof.height(np.array(0.3)).shape == ()


def test_iso_class_table_invariants():
    """ISO 8608:2016: Gd(n0) of class A 16e-6 m³, each class 4 times the previous."""
    values = list(ISO8608_CLASSES.values())
    assert list(ISO8608_CLASSES) == list("ABCDEFGH")
    assert values[0] == pytest.approx(16e-6, rel=1e-15)
    assert_allclose(np.array(values[1:]) / np.array(values[:-1]), 4.0, rtol=1e-15)
    assert ISO8608_CLASSES["H"] == pytest.approx(262144e-6, rel=1e-15)
    assert iso8608_psd(ISO8608_N0, "c") == pytest.approx(256e-6, rel=1e-15)
    assert_allclose(iso8608_psd([0.05, 0.2], "A"), [64e-6, 4e-6], rtol=1e-14)


def _one_period(road, ds=0.05):
    """Both tracks over one period: 2/dn (the right track's lines are offset by dn/2)."""
    sp = road.spectrum
    length = 2 * sp.lines / (sp.n_max - sp.n_min)
    count = int(length / ds)
    s = ds * np.arange(count)
    return s, road.left.height_grid(0.0, ds, count), road.right.height_grid(0.0, ds, count)


def test_iso_class_rms():
    """The r.m.s. of a track: sum of Gd(n_i) dn over the lines, -> the class's band integral.

    The band integral is sqrt(Gd(n0) n0² (1/n_min - 1/n_max)); the midpoint sum
    of the convex Gd undershoots it in variance by at most dn²/(12 n_min²)
    relative (the midpoint-rule error of the first bins).  Amplitudes scale
    with sqrt(Gd(n0)): a factor 2 from class to class.
    """
    lines = 600
    dn = (2.83 - 0.011) / lines
    n = 0.011 + (np.arange(lines) + 0.5) * dn
    ref = iso8608("A", seed=3, lines=lines)
    for k, cls in enumerate("ABCDEFGH"):
        road = iso8608(cls, seed=3, lines=lines)
        band = math.sqrt(ISO8608_CLASSES[cls] * 0.01 * (1 / 0.011 - 1 / 2.83))
        assert road.spectrum.rms() == pytest.approx(band, rel=1e-14)
        line_var = np.sum(iso8608_psd(n, cls) * dn)
        assert_allclose(np.sum(road.left.amplitudes**2) / 2, line_var, rtol=1e-13)
        assert 0 < 1 - line_var / band**2 <= dn**2 / (12 * 0.011**2)
        assert_allclose(road.left.amplitudes, 2.0**k * ref.left.amplitudes, rtol=1e-14)
        assert_allclose(road.left.phases, ref.left.phases, rtol=0, atol=0)


def test_iso_sample_mean_square():
    """Over seeds, the mean square of one period of profile averages to sum a_i²/2.

    One record's mean square scatters by about 1.5 % (the longest waves carry
    a third of the variance); the test allows 3 standard errors of the mean
    of 16 records, for both tracks (isotropic: the right track has its own
    deterministic amplitudes, Deodatis 1996).
    """
    ms = []
    for seed in range(16):
        road = iso8608("C", seed=seed, lines=600)
        _, hl, hr = _one_period(road, ds=0.1)
        ms.append((np.mean(hl**2), np.mean(hr**2)))
    for k, prof in enumerate((road.left, road.right)):
        var = np.sum(prof.amplitudes**2) / 2
        m = [x[k] for x in ms]
        se = np.std(m, ddof=1) / math.sqrt(len(m))
        assert abs(np.mean(m) - var) < 3 * se, k
        assert se < 0.01 * var, k


def test_iso_default_lines_give_the_class_rms():
    """With the default 2000 lines the track's r.m.s. is within 0.1 % of the band integral."""
    road = iso8608("C")
    line_rms = math.sqrt(np.sum(road.left.amplitudes**2) / 2)
    assert line_rms == pytest.approx(road.spectrum.rms(), rel=1e-3)
    assert road.spectrum.rms() == pytest.approx(0.015226, rel=1e-4)  # m, class C


def test_iso_psd_reproduced_by_welch():
    """Welch estimate averaged over 4 seeds, within 15 % of Gd in each octave band.

    51 averages of 102 m segments (0.01 cycles/m bins); the scatter seen over
    other seeds is under 10 %.
    """
    bands = 0.04 * 2.0 ** np.arange(6)  # 0.04 ... 1.28 cycles/m
    est = []
    for seed in range(4):
        road = iso8608("D", seed=seed, lines=800, tracks="independent")
        s, hl, hr = _one_period(road)
        f, pl = welch(hl, fs=20.0, nperseg=2048)
        _, pr = welch(hr, fs=20.0, nperseg=2048)
        est.append(0.5 * (pl + pr))
    p = np.mean(est, axis=0)
    target = road.spectrum.psd(f)
    for lo, hi in zip(bands[:-1], bands[1:], strict=True):
        m = (f >= lo) & (f < hi)
        assert np.mean(p[m]) / np.mean(target[m]) == pytest.approx(1.0, abs=0.15), (lo, hi)
    # nothing outside the band
    assert np.mean(p[f > 4.0]) < 1e-4 * np.mean(target[(f > 2.0) & (f < 2.8)])


def test_isotropic_coherence_matches_the_isotropic_integrals():
    """rho(n) = int S cos(2 pi m B) dm / int S dm with the 2-D spectrum S ~ (n² + m²)^-3/2."""
    B = 1.6
    for n in (0.01, 0.05, 0.1, 0.3, 1.0):
        auto = quad(lambda m, n=n: (n * n + m * m) ** -1.5, 0, np.inf)[0]
        cross = quad(lambda m, n=n: (n * n + m * m) ** -1.5, 0, np.inf, weight="cos",
                     wvar=2 * math.pi * B)[0]
        assert auto == pytest.approx(1 / n**2, rel=1e-8)
        assert isotropic_coherence(n, B) == pytest.approx(cross / auto, rel=1e-7, abs=1e-12)
    assert isotropic_coherence(0.0, B) == 1.0
    assert 0 < isotropic_coherence(2.0, B) < 1e-7


def test_generated_tracks_have_the_model_coherence():
    """Re G_LR / G and |G_LR|² / (G_L G_R) per octave against rho and rho².

    Welch estimates over 8 seeds (104 segments of 51 m); the lowest band holds
    two bins and Hann leakage from the steep n^-2 spectrum, hence 0.06 and
    0.08 (deviations seen over other seeds: up to 0.035 and 0.05).
    """
    B = 1.5
    gl, gr, glr = [], [], []
    for seed in range(8):
        road = iso8608("C", seed=seed, lines=500, tracks="isotropic", track_width=B)
        s, hl, hr = _one_period(road)
        f, pl = welch(hl, fs=20.0, nperseg=1024)
        _, pr = welch(hr, fs=20.0, nperseg=1024)
        _, x = csd(hl, hr, fs=20.0, nperseg=1024)
        gl.append(pl)
        gr.append(pr)
        glr.append(x)
    gl, gr, glr = (np.mean(a, axis=0) for a in (gl, gr, glr))
    rho = isotropic_coherence(f, B)
    for lo in (0.04, 0.08, 0.16, 0.32, 0.64):
        m = (f >= lo) & (f < 2 * lo)
        g = road.spectrum.psd(f[m])
        want = np.sum(rho[m] * g) / np.sum(g)
        got = np.sum(glr[m].real) / np.sum(np.sqrt(gl[m] * gr[m]))
        assert got == pytest.approx(want, abs=0.06), lo
        coh = np.mean(np.abs(glr[m]) ** 2 / (gl[m] * gr[m]))
        assert coh == pytest.approx(np.mean(rho[m] ** 2), abs=0.08), lo
    spec = road.spectrum
    assert_allclose(spec.cross_psd(f[1:]), rho[1:] * spec.psd(f[1:]))


def test_track_modes():
    s = np.linspace(0, 50, 501)
    same = iso8608("B", seed=1, tracks="identical")
    assert_allclose(same.right.height(s), same.left.height(s))
    ind = iso8608("B", seed=1, tracks="independent")
    assert_allclose(ind.left.height(s), same.left.height(s))
    assert not np.allclose(ind.right.height(s), ind.left.height(s))
    assert iso8608("B", seed=1).spectrum.tracks == "isotropic"
    one = iso8608("B", seed=1, track="right")
    assert_allclose(one.right.height(s), same.left.height(s))
    assert_allclose(one.left.height(s), 0.0)
    assert not np.allclose(iso8608("B", seed=2).left.height(s), same.left.height(s))


@pytest.mark.parametrize("kwargs, match", [
    ({"road_class": "I"}, "expected one of A, B"),
    ({"road_class": "A", "tracks": "same"}, "tracks: expected one of"),
    ({"road_class": "A", "n_min": 0.0}, "n_min: must be a finite number from 0.0001 to 1000 "
                                         "cycles/m, got 0"),
    ({"road_class": "A", "n_max": 1e300}, "n_max: must be a finite number from 0.0001 to"),
    ({"road_class": "A", "lines": 10**12}, "lines: must be a whole number from 1 to 1000000"),
    ({"road_class": "A", "n_max": 0.005}, "n_max: must be > n_min"),
    ({"road_class": "A", "lines": 0}, "lines"),
    ({"road_class": "A", "track_width": -1.0}, "track_width"),
    ({"road_class": "A", "track": "middle"}, "track: expected"),
])
def test_iso_bad_arguments(kwargs, match):
    with pytest.raises(InputError, match=match):
        iso8608(**kwargs)


# -- measured profiles -----------------------------------------------------------

def _write(tmp_path, text, name="road.csv"):
    p = tmp_path / name
    p.write_text(text, encoding="utf-8")
    return p


def test_csv_linear_and_cubic(tmp_path):
    p = _write(tmp_path, "distance,left,right\n0,0,0\n1,0.01,0.02\n2,0.0,0.01\n3,0.02,0\n")
    r = read_profile_csv(p)
    assert_allclose(r.left.height(np.array([-1.0, 0.5, 1.5, 2.5, 9.0])),
                    [0, 0.005, 0.005, 0.01, 0.02])
    assert_allclose(r.right.slope(np.array([-1.0, 0.5, 1.5, 2.5, 9.0])),
                    [0, 0.02, -0.01, -0.01, 0])
    c = read_profile_csv(p, interp="cubic")
    d = np.array([0.0, 1.0, 2.0, 3.0])
    assert_allclose(c.left.height(d), [0, 0.01, 0, 0.02], atol=1e-15)
    eps = 1e-6
    x = np.array([0.3, 1.7, 2.9])
    assert_allclose(c.left.slope(x), (c.left.height(x + eps) - c.left.height(x - eps)) / 2e-6,
                    rtol=1e-6)
    two = read_profile_csv(_write(tmp_path, "0,0\n5,0.1\n", "two.csv"))
    assert two.right is two.left


@pytest.mark.parametrize("text, interp, match", [
    ("0,0,0\n1,0.1,0\n1,0.2,0\n", "linear", "line 3: distance must increase"),
    ("0,0,0\n2,0.1,0\n1,0.2,0\n", "linear", "line 3: distance must increase"),
    ("0,0,0\n1,nan,0\n", "linear", "line 2: must be a finite number"),
    ("0,0,0\n1,x,0\n", "linear", "line 2: not a number"),
    ("0,0,0\n", "linear", "at least 2 points, got 1"),
    ("0,0\n1,0\n2,0\n", "cubic", "at least 4 points, got 3"),
    ("0,0,0,0\n1,0,0,0\n", "linear", "2 or 3 columns"),
    ("0,0,0\n1,0\n", "linear", "line 2: expected 3 columns"),
    ("d,l,r\n", "linear", "got 0"),
])
def test_csv_errors(tmp_path, text, interp, match):
    with pytest.raises(InputError, match=match):
        read_profile_csv(_write(tmp_path, text), interp=interp)


def test_csv_missing_file(tmp_path):
    with pytest.raises(InputError, match="cannot read the road file"):
        read_profile_csv(tmp_path / "nope.csv")
    with pytest.raises(InputError, match="interp"):
        read_profile_csv(tmp_path / "nope.csv", interp="spline")


# -- the command-line form ---------------------------------------------------------

def test_parse_each_shape(tmp_path):
    r = parse_road("bump:height=0.05,length=0.5,start=1.0,track=left")
    assert r.left == Bump(0.05, 0.5, 1.0) and r.right == Flat()
    assert parse_road("pothole:depth=0.02,length=0.4").right == Pothole(0.02, 0.4, 0.0)
    assert parse_road("sine:amplitude=0.01,wavelength=3,track=right").left == Flat()
    assert parse_road("ramp:height=-0.03,length=1").left == Ramp(-0.03, 1.0, 0.0)
    assert parse_road("flat").left == Flat()
    iso = parse_road("iso8608:class=c,seed=4,tracks=independent,lines=50")
    assert iso.spectrum.road_class == "C" and iso.spectrum.lines == 50
    assert parse_road("iso8608:class=B", track_width=1.62).spectrum.track_width == 1.62
    assert parse_road("iso8608:class=B,track_width=1.2", track_width=1.62
                      ).spectrum.track_width == 1.2
    assert parse_road("iso8608:class=B").spectrum.track_width == 1.5
    p = _write(tmp_path, "0,0,0\n1,0.01,0.02\n")
    csv_road = parse_road(f"csv:file={p},track=right")
    assert csv_road.left == Flat()
    assert_allclose(csv_road.right.height(np.array([0.5])), [0.005])


@pytest.mark.parametrize("spec, match", [
    ("hump:height=1", "unknown shape 'hump'; expected one of bump, pothole, sine, ramp"),
    ("bump:height=0.05,length=0.5,width=2", "unknown parameter 'width'; expected height, "
     "length, start, track"),
    ("bump:height=0.05", "missing length"),
    ("bump:height=-0.05,length=0.5", "height: must be a finite number from 1e-06 to 1 m, got "
                                     "-0.05"),
    ("bump:height=1e300,length=0.5", "height: must be a finite number from 1e-06 to 1 m, got "
                                     "1e[+]300"),
    ("bump:height=0.05,length=0.5,start=1e308", "start: must be a finite number from -1e[+]06"),
    ("sine:amplitude=0.01,wavelength=1e-300", "wavelength: must be a finite number from 0.001"),
    ("bump:height=abc,length=0.5", "height: must be a number"),
    ("bump:height=inf,length=0.5", "finite"),
    ("bump:height=0.05,length=0.5,track=middle", "expected one of both, left, right"),
    ("bump:height=0.05,height=0.1,length=1", "given twice"),
    ("bump:height", "expected name=value"),
    ("iso8608:class=J", "expected one of A, B, C, D, E, F, G, H"),
    ("iso8608:class=A,seed=1.5", "whole number"),
    ("iso8608:class=A,tracks=same", "identical, independent, isotropic"),
    ("iso8608:class=A,n_min=1,n_max=0.5", "n_max must be > n_min"),
    ("csv:interp=cubic", "missing file"),
    ("flat:height=1", "expected no parameters"),
])
def test_parse_errors(spec, match):
    with pytest.raises(InputError, match=match):
        parse_road(spec)


def test_road_help_lists_every_shape():
    text = road_help()
    for shape in ("bump", "pothole", "sine", "ramp", "iso8608", "csv", "flat"):
        assert f"  {shape}" in text


def test_roads_add():
    r = parse_road("bump:height=0.05,length=0.5,track=left") + parse_road("sine:amplitude=0.01,"
                                                                         "wavelength=2")
    s = np.array([0.25, 1.0])
    sine = 0.01 * math.sin(math.pi / 4)
    assert_allclose(r.left.height(s), [0.05 + sine, 0.0], atol=1e-16)
    assert_allclose(r.right.height(s), [sine, 0.0], atol=1e-16)


# -- wheels ----------------------------------------------------------------------

CAR = {
    "model": "spatial", "unsprung": True,
    "body": {"mass": 1200.0, "roll_inertia": 400.0, "pitch_inertia": 1800.0},
    "axle": [
        {"x": -1.6, "half_track": 0.75, "spring": 3e4, "tire": 2e5, "unsprung_mass": 40.0},
        {"x": 1.2, "half_track": 0.75, "spring": 3e4, "tire": 2e5, "unsprung_mass": 40.0},
        {"x": -0.4, "half_track": 0.75, "spring": 3e4, "tire": 2e5, "unsprung_mass": 40.0},
    ],
}


def test_wheelbase_delay_and_tracks():
    v = Vehicle.from_dict(CAR)
    assert_allclose(wheel_offsets(v), [2.8, 2.8, 0.0, 0.0, 1.6, 1.6])
    road = Road(Bump(0.05, 0.5, 1.0), Bump(0.02, 0.5, 3.0))
    speed = 12.5
    t = np.linspace(0, 1, 1001)
    h, hd = wheel_inputs(road, v, speed, t)
    assert h.shape == hd.shape == (6, 1001)
    for k, d in enumerate(wheel_offsets(v)):
        prof = road.left if k % 2 == 0 else road.right
        # equally spaced t: evaluated at s0 + k ds, the same distances up to rounding
        assert_allclose(h[k], prof.height(speed * t - d), rtol=0, atol=1e-15)
        assert_allclose(hd[k], speed * prof.slope(speed * t - d), rtol=0, atol=1e-13)
    # the rear axle's left wheel is the front one delayed by 2.8 m / v
    lag = round(2.8 / speed / 1e-3)
    assert_allclose(h[0, lag:], h[2, :-lag], atol=1e-12)


def test_plane_wheels_see_the_mean_of_the_tracks():
    v = Vehicle.from_dict({**CAR, "model": "plane"})
    road = Road(Bump(0.05, 0.5, 0.0), Flat())
    h, _ = wheel_inputs(road, v, 10.0, np.array([0.025]))
    assert_allclose(h[1], [0.025], rtol=1e-14)  # front axle, x = 1.2: mean of 0.05 and 0


@pytest.mark.parametrize("tracks", ["isotropic", "independent", "identical"])
def test_equally_spaced_times_take_the_chirp_z_path(tracks):
    """wheel_inputs on a uniform time grid (chirp z-transform) = the direct line sums."""
    v = Vehicle.from_dict(CAR)
    road = iso8608("D", seed=2, tracks=tracks, lines=400) + Road.on(Bump(0.02, 0.5, 3.0)) \
        + iso8608("A", seed=5, lines=10, n_min=0.5, n_max=1.0)
    t = 0.002 * np.arange(2500)
    h, hd = wheel_inputs(road, v, 17.0, t)
    h2, hd2 = wheel_inputs(road, v, 17.0, np.append(t, 20.0))  # not uniform: direct sums
    assert_allclose(h, h2[:, :-1], rtol=0, atol=1e-10 * np.abs(h2).max())
    assert_allclose(hd, hd2[:, :-1], rtol=0, atol=1e-9 * np.abs(hd2).max())
    plane = Vehicle.from_dict({**CAR, "model": "plane"})
    hp, _ = wheel_inputs(road, plane, 17.0, t[:1000])
    hp2, _ = wheel_inputs(road, plane, 17.0, np.append(t[:1000], 20.0))
    assert_allclose(hp, hp2[:, :-1], rtol=0, atol=1e-10 * np.abs(hp2).max())


@pytest.mark.parametrize("speed", [0.0, -3.0, math.nan, math.inf, "fast"])
def test_wheel_inputs_bad_speed(speed):
    with pytest.raises(InputError, match="speed"):
        wheel_inputs(Road.flat(), Vehicle.from_dict(CAR), speed, np.array([0.0]))


def test_grid_is_height_and_slope_at_the_grid_points_bit_for_bit():
    """Profile.grid (one pass, a bump only near its support) equals height() and slope()."""
    from ridecomfort.road import Bump, Pothole, Ramp

    rng = np.random.default_rng(4)
    cases = [(Bump(0.05, 0.5, 0.5), 0.0, 0.01, 200),          # ends exactly on samples
             (Pothole(0.03, 0.3, 1.0), 0.7, 0.1, 20),
             (Bump(0.05, 0.5, 100.0), 0.0, 0.01, 50),         # support beyond the grid
             (Bump(0.05, 0.5, -3.0), 0.0, 0.01, 50),          # support before it
             (Bump(0.05, 0.5, 1.0) + Ramp(0.1, 2.0, 0.5), -1.0, 0.02, 300)]
    for _ in range(300):
        kind = Bump if rng.random() < 0.5 else Pothole
        cases.append((kind(rng.uniform(0.01, 0.1), rng.uniform(0.05, 2.0), rng.uniform(-5, 50)),
                      rng.uniform(-10, 10), rng.choice([1e-3, 0.02, 0.37, 3.0]),
                      int(rng.integers(1, 3000))))
    for prof, start, step, count in cases:
        s = start + step * np.arange(count)
        h, dh = prof.grid(start, step, count)
        assert np.array_equal(h, prof.height(s)) and np.array_equal(dh, prof.slope(s))


def test_unbounded_iso8608_spectrum_is_the_class_psd_everywhere():
    from ridecomfort.road import Iso8608Spectrum, iso8608_psd, isotropic_coherence

    spec = Iso8608Spectrum.unbounded("c", tracks="isotropic", track_width=1.2)
    n = np.array([1e-4, 0.011, 0.1, 2.83, 50.0])
    assert_allclose(spec.psd(n), iso8608_psd(n, "C"), rtol=1e-15)
    assert_allclose(spec.coherence(n), isotropic_coherence(n, 1.2), rtol=1e-15)
    assert (spec.road_class, spec.n_min, spec.n_max, spec.lines) == ("C", 0.0, math.inf, 0)
    assert spec.rms() == math.inf
    # a generated road's spectrum is the same inside its band
    road = iso8608("C", track_width=1.2).spectrum
    inside = n[(n >= road.n_min) & (n <= road.n_max)]
    assert_allclose(road.psd(inside), spec.psd(inside), rtol=1e-15)
    for kwargs, match in [({"road_class": "Z"}, "iso8608 class"),
                          ({"road_class": "A", "tracks": "same"}, "iso8608 tracks"),
                          ({"road_class": "A", "track_width": 0.0}, "iso8608 track_width"),
                          ({"road_class": "A", "track_width": "wide"}, "must be a number")]:
        with pytest.raises(InputError, match=match):
            Iso8608Spectrum.unbounded(**kwargs)


def test_track_width_of_a_vehicle():
    from ridecomfort.examples import load_example
    from ridecomfort.road import DEFAULT_TRACK_WIDTH, track_width

    car = load_example("car")
    assert track_width(car) == pytest.approx(car.axles[0].half_track + car.axles[1].half_track,
                                             rel=1e-15)
    assert track_width(load_example("half-car")) == DEFAULT_TRACK_WIDTH == 1.5


def test_iso8608_numbers_are_checked_as_numbers():
    with pytest.raises(InputError, match="iso8608 n_min: must be a number"):
        iso8608("A", n_min="low")


@pytest.mark.parametrize("make, match", [
    (lambda: Bump(0.05, 0.0), r"^Bump.length: must be a finite number from 0.001 to 10000 m, "
                              r"got 0$"),
    (lambda: Bump(-0.05, 0.5), r"^Bump.peak: must be a finite number from 1e-06 to 1 m"),
    (lambda: Pothole(0.04, float("nan")), r"^Pothole.length"),
    (lambda: Sine(0.01, -4.0), r"^Sine.wavelength"),
    (lambda: Ramp(float("inf"), 1.0), r"^Ramp.step: must be a finite number"),
    (lambda: Bump(0.05, 0.5, start="here"), r"^Bump.start: must be a number"),
    (lambda: iso8608("A", seed=-1), "iso8608 seed: must be a whole number from 0 to 4294967295"),
    (lambda: isotropic_coherence([0.1], 0.0), r"^track_width: must be > 0"),
])
def test_shapes_check_their_parameters_where_they_are_made(make, match):
    """A shape made in Python gets the same rules as --road: an error, not a nan road."""
    with pytest.raises(InputError, match=match):
        make()
