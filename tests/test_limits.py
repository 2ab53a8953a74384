"""Plausible ranges, the memory budget, progress, and the integration and peak rules."""

from __future__ import annotations

import io
import math
import re
import time

import numpy as np
import pytest

from ridecomfort.dynamics import limits, resources
from ridecomfort.dynamics.figures import refine_peak
from ridecomfort.dynamics.quadrature import log_simpson
from ridecomfort.exceptions import InputError
from ridecomfort.road import limits as road_limits

# -- ranges ------------------------------------------------------------------------------


def test_limit_accepts_its_range_and_names_it_otherwise():
    speed = road_limits.SPEED
    assert speed.check("--speed", "1.75") == 1.75 and speed.check("v", 150) == 150.0
    for bad, shown in [(0.0, "got 0"), (1e300, "got 1e+300"), (math.nan, "got nan"),
                       ("inf", "got inf"), (-1.0, "got -1")]:
        with pytest.raises(InputError, match=r"^--speed: must be a finite number from 0\.1 to "
                                             r"150 m/s, " + re.escape(shown) + "$"):
            speed.check("--speed", bad)
    with pytest.raises(InputError, match=r"^v: must be a number from 0.1 to 150 m/s, got 'x'$"):
        speed.check("v", "x")
    with pytest.raises(InputError, match="got True"):
        speed.check("v", True)


def test_count_takes_whole_numbers_and_never_spells_out_a_huge_one():
    points = limits.POINTS
    assert points.check("--points", "200") == 200 and points.check("n", np.int64(3)) == 3
    assert points.check("n", 4.0) == 4
    for bad in (1, 2.5, "ten", 10**6 + 1, True, None):
        with pytest.raises(InputError, match=r"^n: must be a whole number from 2 to 1000000"):
            points.check("n", bad)
    with pytest.raises(InputError, match=r"got a 24-digit integer$"):
        points.check("n", 10**23)
    with pytest.raises(InputError) as err:
        points.check("n", "9" * 5000)
    assert len(str(err.value)) < 200


def test_every_range_is_stated_and_sane():
    """Each declared range has low < high and a text; derived quantities stay finite."""
    for lim in road_limits.ROAD_LIMITS + limits.OPTION_LIMITS:
        assert lim.low < lim.high and lim.text()
    # the largest temporal frequency of a road: v n_max stays far from overflow
    assert road_limits.SPEED.high * road_limits.SPATIAL_FREQUENCY.high < 1e6
    # a slope h/l of a measured profile is bounded
    assert road_limits.PROFILE_HEIGHT.high / road_limits.PROFILE_SPACING.low < 1e9
    # walking pace to 100 m/s is inside the speed range
    assert road_limits.SPEED.low <= 1.0 and road_limits.SPEED.high >= 100.0


# -- memory ------------------------------------------------------------------------------


@pytest.mark.parametrize(("text", "size"), [("800M", 800_000_000), ("2G", 2_000_000_000),
                                            ("1.5GiB", 3 << 29), ("4000000000", 4_000_000_000),
                                            (" 64 mb ", 64_000_000)])
def test_parse_size(text, size):
    assert resources.parse_size(text) == size


@pytest.mark.parametrize("text", ["", "lots", "-1G", "1e9", "10", "2P"])
def test_parse_size_refuses(text):
    with pytest.raises(InputError, match="^--max-memory: "):
        resources.parse_size(text)


def test_require_refuses_above_the_budget_with_the_estimate_and_the_option():
    with resources.memory_budget(100_000_000):
        assert resources.budget() == 100_000_000
        resources.require(99e6, what="x", option="--points", remedy="fewer --points")
        with pytest.raises(InputError, match=r"^--points: 2000000 frequencies need about 2\.5 "
                                             r"GB, more than the memory budget of 100 MB "
                                             r"\(--max-memory\); use fewer --points$"):
            resources.require(2.5e9, what="2000000 frequencies", option="--points",
                              remedy="fewer --points")
        with pytest.raises(InputError, match="more than any machine has"):
            resources.require(math.inf, what="x", option="--dt", remedy="y")
    assert resources.budget() == resources.default_budget()


def test_default_budget_follows_the_address_space_limit():
    """Under RLIMIT_AS the budget is a fraction of what is left to map, not of the RAM."""
    import resource

    soft, hard = resource.getrlimit(resource.RLIMIT_AS)
    mapped = resources._mapped()
    limit = mapped + (200 << 20)
    if hard != resource.RLIM_INFINITY and limit > hard:
        pytest.skip("the hard address-space limit is too low to test")
    resource.setrlimit(resource.RLIMIT_AS, (limit, hard))
    try:
        budget = resources.default_budget()
    finally:
        resource.setrlimit(resource.RLIMIT_AS, (soft, hard))
    assert budget <= resources.BUDGET_FRACTION * (200 << 20) + (1 << 20)


def test_estimates_grow_with_the_sizes():
    small = resources.simulate_bytes(1e3, n_dof=8, n_inputs=4, n_channels=8)
    large = resources.simulate_bytes(1e6, n_dof=8, n_inputs=4, n_channels=8)
    assert 900 < large / small < 1100
    rk = resources.simulate_bytes(1e6, n_dof=8, n_inputs=4, n_channels=8, method="rk45")
    assert rk > large
    # the arrays a response really holds fit in the estimate: q, q', q'', the state, h, h'
    assert large > 8 * 1e6 * (3 * 8 + 16 + 2 * 4 + 8)
    assert resources.frequency_bytes(2e7, n_dof=8, n_inputs=4, n_outputs=1) > 4e9


def test_terminal_progress_shows_and_clears():
    out = io.StringIO()
    shown = resources.TerminalProgress(out, delay=0.0, interval=0.02)
    with resources.reporting(shown):
        resources.progress("simulating", 0.5)
        time.sleep(0.15)
    shown.close()
    text = out.getvalue()
    assert "ridecomfort: simulating 50 %" in text and text.endswith("\r\x1b[K")
    resources.progress("nobody listens", 1.0)        # no reporter: nothing happens


# -- integration and peaks ----------------------------------------------------------------


def test_log_simpson_converges_on_a_power_law_and_reports_its_change():
    """int_a^b f^-2 df = 1/a - 1/b, over five decades, with a jump at a segment end."""
    res = log_simpson(lambda f: f**-2.0, [(1e-3, 1.0), (1.0, 100.0)], rtol=1e-10)
    assert res.converged and res.rel_change < 1e-10
    exact = 1e3 - 1e-2
    # the last change bounds the error (Simpson's falls 16-fold per doubling)
    assert abs(res.values[0] - exact) <= res.rel_change * exact / 10
    assert res.weights @ res.integrand[:, 0] == pytest.approx(res.values[0], rel=1e-14)


def test_log_simpson_that_cannot_converge_says_so():
    """A jump inside a segment makes Simpson first order: the limit is reached, flagged."""
    res = log_simpson(lambda f: np.where(f < 2.0 ** 0.5, 1.0, 0.0), [(1.0, 2.0)], rtol=1e-12,
                      start=50, max_per_decade=800)
    assert not res.converged and res.points_per_decade == 800
    assert res.values[0] == pytest.approx(2.0 ** 0.5 - 1.0, rel=1e-2)


def test_refine_peak_finds_the_true_peak_between_the_points():
    """A resonance |H| = 1/|1 - r^2 + 2 i zeta r| on a coarse grid: the peak between samples."""
    fn, zeta = 1.3, 0.05

    def mag(f):
        r = np.asarray(f) / fn
        return 1.0 / np.abs(1 - r**2 + 2j * zeta * r)

    f = np.geomspace(0.5, 5.0, 12)
    peak = refine_peak(mag, f, mag(f))
    f_true = fn * math.sqrt(1 - 2 * zeta**2)
    assert peak.frequency_hz == pytest.approx(f_true, rel=1e-6)
    assert peak.magnitude == pytest.approx(1 / (2 * zeta * math.sqrt(1 - zeta**2)), rel=1e-9)
    assert peak.magnitude > 1.5 * peak.sample_magnitude and not peak.at_edge
    edge = refine_peak(mag, f[:3], mag(f[:3]))
    assert edge.at_edge and edge.frequency_hz == f[2]


def test_the_readme_states_every_range_as_declared():
    from pathlib import Path

    text = (Path(__file__).resolve().parents[1] / "README.md").read_text(encoding="utf-8")
    table = text.split("#### Plausible ranges of the options", 1)[1].split("\n\n", 3)[2]
    rows = {line.split("|")[1].strip(): line.split("|")[2].strip()
            for line in table.splitlines()[2:]}
    declared = {lim.name: lim.text()
                for lim in dict.fromkeys(limits.OPTION_LIMITS + road_limits.ROAD_LIMITS)}
    assert rows == declared
