"""ISO 8608 roads by the inverse FFT on a grid, sampled by cubic Hermite (issue 15 item 4)."""

import numpy as np
import pytest

import ridecomfort as rc
from ridecomfort.exceptions import InputError
from ridecomfort.road import GriddedHarmonic, gridded, iso8608, iso8608_fft
from ridecomfort.road.tracks import hermite_sample

S = np.random.default_rng(0).uniform(-40.0, 1600.0, 1500)    # beyond one period too


@pytest.mark.parametrize("tracks", ["isotropic", "independent", "identical"])
def test_at_the_grid_points_it_is_the_harmonic_road(tracks):
    exact = iso8608("C", seed=3, tracks=tracks)
    fast = iso8608_fft("C", seed=3, tracks=tracks)
    rms = exact.spectrum.rms()
    for side in ("left", "right"):
        prof = getattr(fast, side)
        assert isinstance(prof, GriddedHarmonic)
        assert prof.harmonic is getattr(exact, side) or np.array_equal(
            prof.harmonic.phases, getattr(exact, side).phases)
        runs = prof._parts[0][0]
        ds = runs[0][1]
        j = np.concatenate([np.arange(-50, 1000), np.arange(129000, 131000)])   # 2 periods on
        start, H, D = prof._window(runs, int(j[0]), int(j[-1]))
        s = ds * j
        ref = getattr(exact, side)
        # round-off of a sum of lines: each cos(k s + phi) is off by eps (|k s| + 2 pi)
        k = 2 * np.pi * ref.frequencies
        arg = np.abs(k) * np.abs(s).max() + 2 * np.pi
        eps = np.finfo(float).eps
        np.testing.assert_allclose(H[j - start], ref.height(s), rtol=0,
                                   atol=4 * eps * (ref.amplitudes * arg).sum())
        np.testing.assert_allclose(D[j - start], ref.slope(s), rtol=0,
                                   atol=4 * eps * (ref.amplitudes * k * arg).sum())
        assert rms > 0


def test_between_grid_points_the_error_falls_as_step_to_the_fourth():
    exact = iso8608("D", seed=1)
    rms = exact.spectrum.rms()
    errs = []
    for k in (8, 16, 32):
        fast = iso8608_fft("D", seed=1, step=1.0 / (k * exact.spectrum.n_max))
        errs.append(max(np.abs(getattr(fast, t).height(S) - getattr(exact, t).height(S)).max()
                        for t in ("left", "right")) / rms)
    assert errs[-1] < 1e-6
    for a, b in zip(errs, errs[1:], strict=False):
        assert 10 < a / b < 25                                  # 2^4 = 16


def test_default_step_accuracy_height_and_slope():
    exact, fast = iso8608("C", seed=7), iso8608_fft("C", seed=7)
    rms = exact.spectrum.rms()
    assert np.abs(fast.left.height(S) - exact.left.height(S)).max() < 1e-6 * rms
    slope = exact.right.slope(S)
    assert np.abs(fast.right.slope(S) - slope).max() < 2e-4 * slope.std()


def test_the_slope_is_the_derivative_of_the_interpolated_height():
    fast = iso8608_fft("E", seed=2)
    s = np.linspace(3.0, 9.0, 2001)
    eps = 1e-5
    num = (fast.left.height(s + eps) - fast.left.height(s - eps)) / (2 * eps)
    np.testing.assert_allclose(fast.left.slope(s), num, rtol=0,
                               atol=1e-6 * np.abs(num).max())


def test_hermite_sample_is_exact_for_a_cubic():
    def values(j):
        x = 0.25 * j
        return 2 - x + 0.5 * x**2 - 0.1 * x**3, -1 + x - 0.3 * x**2

    s = np.linspace(-3.0, 7.0, 777)
    h, d = hermite_sample(values, s, 0.25)
    np.testing.assert_allclose(h, 2 - s + 0.5 * s**2 - 0.1 * s**3, rtol=1e-13, atol=1e-13)
    np.testing.assert_allclose(d, -1 + s - 0.3 * s**2, rtol=1e-12, atol=1e-12)


def test_reproducible_and_seeded():
    a, b, c = iso8608_fft("B", seed=4), iso8608_fft("B", seed=4), iso8608_fft("B", seed=5)
    np.testing.assert_array_equal(a.left.height(S), b.left.height(S))
    assert not np.allclose(a.left.height(S), c.left.height(S))
    assert a.spectrum == iso8608("B", seed=4).spectrum
    assert "inverse FFT" in a.description


def test_length_sets_the_lines_so_the_road_does_not_repeat():
    road = iso8608_fft("C", seed=0, length=3000.0)
    band = road.spectrum.n_max - road.spectrum.n_min
    assert road.spectrum.lines == int(np.ceil(3000.0 * band))
    assert road.spectrum.lines / band >= 3000.0
    assert road.left.grid_points() >= 3000.0 / road.left.step
    with pytest.raises(InputError, match="length"):
        iso8608_fft("C", length=-1.0)


def test_a_time_response_on_the_fft_road_equals_the_harmonic_one():
    v = rc.load_example("truck-8-wheel")
    s = rc.assemble(v)
    kw = {"vehicle": v, "speed": 20.0, "duration": 1.0, "channels": ()}
    exact = rc.simulate(s, iso8608("C", seed=1), **kw)
    fast = rc.simulate(s, iso8608_fft("C", seed=1), **kw)
    assert np.abs(fast.q - exact.q).max() < 1e-6 * np.abs(exact.q).max()
    assert np.abs(fast.qdd - exact.qdd).max() < 1e-4 * np.abs(exact.qdd).max()


def test_gridded_keeps_other_tracks_and_bad_steps_are_refused():
    road = rc.Road.on(rc.road.Bump(0.05, 0.5), "left") + iso8608("C", track="right")
    g = gridded(road, step=0.01)
    assert not isinstance(g.left, GriddedHarmonic)
    with pytest.raises(InputError, match="step"):
        GriddedHarmonic(iso8608("C").left, 0.0)


def test_road_spec_method_fft_gives_the_same_road(capsys):
    from ridecomfort.cli import main
    from ridecomfort.cli.roadspec import parse_road

    fast = parse_road("iso8608:class=C,seed=2,method=fft")
    assert isinstance(fast.left, GriddedHarmonic) and "inverse FFT" in fast.description
    exact = parse_road("iso8608:class=C,seed=2")
    assert np.array_equal(fast.left.harmonic.phases, exact.left.phases)
    assert main(["simulate", "--example", "car", "--road", "iso8608:class=C,method=slow",
                 "--speed", "20", "--duration", "1"]) == 2
    assert "expected one of harmonic, fft" in capsys.readouterr().err


def test_pickled_as_lines_not_as_grid():
    import pickle

    road = iso8608_fft("C", seed=1)
    s = np.linspace(0.0, 50.0, 101)
    want = road.left.height(s)                       # grid and window made
    blob = pickle.dumps(road)
    assert len(blob) < 200_000                       # 2 x 2000 lines, not 2 x 2^17 grid points
    np.testing.assert_array_equal(pickle.loads(blob).left.height(s), want)
