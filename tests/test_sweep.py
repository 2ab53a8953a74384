"""Sweeps by key paths, batch damped modes, mode tracking, the sweep command (issue 15 item 3)."""

import csv
import io
import json
import tomllib

import numpy as np
import pytest

import ridecomfort as rc
from ridecomfort.cli import main
from ridecomfort.derive.batch import batch_modes, topology
from ridecomfort.derive.family import random_vehicles
from ridecomfort.design import (
    Damping,
    KeyPath,
    LogUniform,
    Modes,
    Normal,
    Peak,
    Static,
    Uniform,
    grid,
    random_design,
    sweep,
)
from ridecomfort.examples import example_text
from ridecomfort.exceptions import InputError, VehicleSpecError
from ridecomfort.road import Bump, Road


@pytest.fixture(scope="module")
def car():
    return tomllib.loads(example_text("car"))


def run(capsys, *argv):
    try:
        code = main([str(a) for a in argv])
    except SystemExit as exc:
        code = exc.code
    out, err = capsys.readouterr()
    return code, out, err


# -- batch modes -----------------------------------------------------------------------

def test_batch_modes_equal_modes_one_by_one():
    """Including vehicles with overdamped modes (real poles), paired as modes() pairs them."""
    over = 0
    for v in random_vehicles(40, seed=3):
        s = rc.assemble(v)
        want = rc.modes(s)
        got = batch_modes(s.M[None], s.B[None], s.C[None])
        top = want.natural_hz.max()
        np.testing.assert_allclose(got.undamped_hz[0], want.undamped_hz, rtol=1e-9,
                                   atol=1e-12 * top)
        np.testing.assert_allclose(got.damped_hz[0], want.damped_hz, rtol=1e-8, atol=1e-10 * top)
        np.testing.assert_allclose(got.natural_hz[0], want.natural_hz, rtol=1e-8)
        np.testing.assert_allclose(got.damping_ratio[0], want.damping_ratio, rtol=1e-7)
        shares = np.abs(got.damped_shapes[0]) ** 2
        np.testing.assert_allclose(shares.max(axis=0), want.damped_share, rtol=1e-6)
        over += int(np.sum(want.damped_hz == 0))
    assert over > 0                     # the overdamped path was exercised


def test_topology_modes_batch_equals_per_set():
    truck = rc.load_example("truck-8-wheel")
    topo = topology(truck)
    rng = np.random.default_rng(4)
    vals = {k: d * rng.uniform(0.8, 1.2, 5) for k, d in topo.defaults.items()}
    bm = topo.modes(vals)
    sysb = topo.assemble(vals)
    for i in range(5):
        one = batch_modes(sysb.M[i:i + 1], sysb.B[i:i + 1], sysb.C[i:i + 1])
        np.testing.assert_allclose(bm.damping_ratio[i], one.damping_ratio[0], rtol=1e-12)
    np.testing.assert_allclose(bm.undamped_hz, topo.frequencies(vals, workers=1), rtol=1e-10)


def test_batch_modes_refuses_a_full_mass_matrix():
    M = np.array([[[2.0, 0.1], [0.1, 1.0]]])
    with pytest.raises(InputError, match="diagonal"):
        batch_modes(M, M, M)


# -- key paths ---------------------------------------------------------------------------

@pytest.mark.parametrize("text, unit", [
    ("gravity", "m/s²"), ("body.mass", "kg"), ("axle[1].damper", "N s/m"),
    ("axle[2].lever_ratio", ""), ("added_mass[1].spring", "N/m"),
])
def test_key_paths_resolve_with_their_unit(car, text, unit):
    assert KeyPath.parse(text).resolve(car) == unit


@pytest.mark.parametrize("text, match", [
    ("axle[3].damper", "has 2 axle entries, got \\[3\\]"), ("axle[0].x", "start at 1"),
    ("axle[1].dampr", "not a key of axle"), ("model", "not a number"),
    ("body[1].mass", "not a list"), ("added_mass[1].mount[1].spring", "added_mass"),
    ("axle.x", "not a table"), ("ax le", "not a key path"),
])
def test_bad_key_paths(car, text, match):
    with pytest.raises(InputError, match=match):
        KeyPath.parse(text).resolve(car)


def test_a_default_left_to_the_file_keeps_following(car):
    """damper_lever_ratio follows lever_ratio where the file leaves it out."""
    assert "damper_lever_ratio" not in car["axle"][1]
    r = sweep(car, grid({"axle[2].lever_ratio": [0.8]}), Damping())
    changed = dict(car, axle=[car["axle"][0], dict(car["axle"][1], lever_ratio=0.8,
                                                     damper_lever_ratio=0.8)])
    want = rc.modes(rc.assemble(rc.Vehicle.from_dict(changed)))
    np.testing.assert_allclose(np.sort(r.values[0, 2:-1:3]), np.sort(want.damping_ratio),
                               rtol=1e-9)


def test_key_value_reads_defaults(car):
    assert KeyPath.parse("axle[2].damper_lever_ratio").value(car) == 1.0
    assert KeyPath.parse("gravity").value(car) == 9.80665
    assert KeyPath.parse("axle[1].spring").value(car) == 33000.0


# -- sweeps -----------------------------------------------------------------------------

def test_grid_sweep_equals_modes_point_by_point(car):
    springs = np.linspace(2e4, 5e4, 4)
    masses = [1100.0, 1400.0]
    r = sweep(car, grid({"axle[1].spring": springs, "body.mass": masses}), Modes())
    assert r.n_points == 8 and r.keys == ("axle[1].spring", "body.mass")
    assert r.header()[:2] == ["axle[1].spring [N/m]", "body.mass [kg]"]
    for p, row, ranks in zip(r.points, r.values, r.ranks, strict=True):
        d = dict(car, body=dict(car["body"], mass=p[1]),
                 axle=[dict(car["axle"][0], spring=p[0]), car["axle"][1]])
        want = rc.modes(rc.assemble(rc.Vehicle.from_dict(d))).undamped_hz
        np.testing.assert_allclose(row[:-1], want[ranks], rtol=1e-9)
    np.testing.assert_array_equal(np.sort(r.ranks, axis=1), np.tile(np.arange(8), (8, 1)))


def test_a_mode_keeps_its_name_where_frequencies_cross():
    """A seat on the centre line of a symmetric car does not couple with roll: its frequency
    sweeps through the roll frequency, the two modes keep their names, their ranks swap."""
    d = tomllib.loads(example_text("car"))
    d["added_mass"] = [{"kind": "one_point", "mass": 80.0, "x": 0.0, "y": 0.0,
                        "spring": 1e4, "damper": 0.0}]
    d["body"]["roll_inertia"] = 200.0
    springs = 80.0 * (2 * np.pi * np.linspace(2.0, 3.2, 13)) ** 2
    r = sweep(d, grid({"added_mass[1].spring": springs}), Modes())
    seat, roll = r.column("f:a1.z"), r.column("f:body.roll")
    assert np.all(np.diff(seat) > 0) and seat[0] < roll[0] and seat[-1] > roll[-1]
    np.testing.assert_allclose(roll, roll[0], rtol=1e-9)    # roll does not see the seat
    i, j = r.labels.index("a1.z"), r.labels.index("body.roll")
    assert r.ranks[0, i] < r.ranks[0, j] and r.ranks[-1, i] > r.ranks[-1, j]
    assert r.column("mac_min").min() > 0.9


def test_random_design_is_reproducible_and_chunking_free(car):
    spec = {"axle[2].spring": LogUniform(1e4, 1e5), "axle[1].damper": Normal(2600, 200),
            "body.mass": Uniform(1100, 1400)}
    d1 = random_design(spec, samples=30, seed=5)
    d2 = random_design(spec, samples=30, seed=5)
    np.testing.assert_array_equal(d1.points, d2.points)
    assert sorted(d1.order) == list(range(30)) and (d1.parents == -1).sum() >= 1
    seen = {-1}
    for p in d1.order:                      # parents always come first
        assert d1.parents[p] in seen
        seen.add(int(p))
    a = sweep(car, d1, Damping(), chunk_size=4)
    b = sweep(car, d1, Damping(), chunk_size=30)
    np.testing.assert_array_equal(a.values, b.values)
    assert not np.array_equal(random_design(spec, samples=30, seed=6).points, d1.points)


def test_a_bad_point_names_its_key_and_the_point(car):
    with pytest.raises(VehicleSpecError, match=r"axle\[1\].damper=-5.*must be >= 0"):
        sweep(car, grid({"axle[1].damper": [100.0, -5.0]}), Modes())
    d = random_design({"body.mass": Normal(10.0, 100.0)}, samples=40, seed=0)
    with pytest.raises(VehicleSpecError, match=r"design point \d+ \(body.mass=-.*body.mass"):
        sweep(car, d, Modes())


def test_static_and_peak_metrics(car):
    r = sweep(car, grid({"body.mass": [1200.0, 1300.0]}), Static())
    loads = [c for c in r.columns if c.startswith("load:")]
    assert loads == ["load:w1L", "load:w1R", "load:w2L", "load:w2R"]
    total = r.values[:, :4].sum(axis=1)
    np.testing.assert_allclose(np.diff(total), 100.0 * 9.80665, rtol=1e-9)
    road = Road.on(Bump(0.05, 0.5, 1.0))
    pk = sweep(car, grid({"axle[1].damper": [1500.0, 4000.0]}),
               Peak("w1L:travel", road, 10.0, 1.5))
    v = rc.Vehicle.from_dict(dict(car, axle=[dict(car["axle"][0], damper=4000.0),
                                             car["axle"][1]]))
    with pytest.warns(rc.exceptions.LiftOffWarning):
        y = rc.simulate(rc.assemble(v), road, vehicle=v, speed=10.0, duration=1.5,
                        channels=["w1L:travel"]).values[0]
    assert pk.column("peak:w1L:travel")[1] == pytest.approx(np.abs(y).max(), rel=1e-12)
    assert pk.units == ("m", "m", "")
    low = sweep(car, grid({"axle[1].damper": [2600.0]}), Peak("w1L:travel", Road.on(
        Bump(0.005, 0.5, 1.0)), 10.0, 1.5))
    assert list(pk.column("lift_off")) == [1.0, 1.0] and low.column("lift_off")[0] == 0.0


def test_sweep_on_a_local_cluster_equals_serial(car):
    distributed = pytest.importorskip("distributed")
    d = grid({"axle[1].spring": np.linspace(2e4, 6e4, 6)})
    serial = sweep(car, d, Damping())
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=False,
                                  dashboard_address=None) as lc, distributed.Client(lc) as c:
        dist = sweep(car, d, Damping(), client=c, chunk_size=2)
    np.testing.assert_array_equal(dist.values, serial.values)
    assert dist.labels == serial.labels


# -- the command ---------------------------------------------------------------------------

def test_cli_grid_csv_rows_and_units(capsys):
    code, out, _ = run(capsys, "sweep", "--example", "car", "--set",
                       "axle[1].damper=1000:4000:4", "--metric", "damping")
    assert code == 0
    rows = list(csv.reader(io.StringIO(out)))
    assert rows[0][0] == "axle[1].damper [N s/m]" and "fd:body.z [Hz]" in rows[0]
    assert "zeta:body.z" in rows[0] and rows[0][-1] == "mac_min"
    assert [float(r[0]) for r in rows[1:]] == [1000.0, 2000.0, 3000.0, 4000.0]


def test_cli_random_json_and_plot(capsys, tmp_path):
    out = tmp_path / "s.json"
    png = tmp_path / "s.png"
    code, _, err = run(capsys, "sweep", "--example", "half-car", "--set",
                       "axle[1].spring=loguniform(2e4,8e4)", "--set", "body.mass=900",
                       "--samples", 12, "--seed", 3, "-o", out, "--plot", png)
    assert code == 0, err
    data = json.loads(out.read_text())
    assert data["design"] == {"kind": "random", "shape": [12], "seed": 3, "points": 12}
    assert len(data["rows"]) == 12 and all(r["body.mass"] == 900 for r in data["rows"])
    assert png.stat().st_size > 1000


def test_cli_heat_map(capsys, tmp_path):
    png = tmp_path / "h.png"
    code, _, err = run(capsys, "sweep", "--example", "car", "--set", "axle[1].spring=2e4:6e4:3",
                       "--set", "axle[2].spring=3e4,2e4", "--plot", png, "--plot-column",
                       "f:body.pitch", "-o", tmp_path / "h.csv")
    assert code == 0, err
    assert png.stat().st_size > 1000


@pytest.mark.parametrize("argv, mentions", [
    (("--set", "axle[1].damper=normal(1,2)"), "--samples"),
    (("--set", "axle[1].damper=1:2", ), "LO:HI:N"),
    (("--set", "axle[1].damper=1,x"), "must be a number"),
    (("--set", "axle[9].damper=1:2:3"), "axle[9].damper"),
    (("--set", "axle[1].damper=-1:2:3"), "axle[1].damper"),
    (("--set", "body.mass=1e3:2e3:3", "--metric", "a_w"), "--road and --speed"),
    (("--set", "body.mass=1e3:2e3:3", "--metric", "peaky"), "--metric"),
    (("--set", "body.mass=1e3:2e3:3", "--metric", "peak:body.z:acc", "--road", "flat",
      "--speed", "10"), "--duration"),
    (("--set", "body.mass=eval(1)"), "must be a number"),
    (("--set", "body.mass=1:2:3", "--format", "json", "-o", "x.csv"), "--format"),
    (("--set", "body.mass=nan"), "finite"),
    (("--set", "body.mass=1e3:2e3:100000", "--set", "axle[1].x=1:2:100000"), "more than"),
    (("--set", "body.mass=uniform(1,2)", "--samples", 10**12), "samples"),
    (("--set", "axle[99999999999999999999].x=1:2:3"), "axle entries"),
    (("--set", "body.mass=1e3:2e3:3", "--seed", -1), "--seed"),
    (("--set", "body.mass=1e3:2e3:3", "--set", "axle[1].x=1:2:2", "--set",
      "axle[2].x=-2:-1:2", "--plot", "p.png"), "one or two varied keys"),
    (("--set", "body.mass"), "KEY=VALUES"),
    (("--set", "body.mass=1e3:2e3:3", "--set", "body.mass=5"), "given twice"),
])
def test_cli_bad_input_exit_2(capsys, argv, mentions):
    code, _, err = run(capsys, "sweep", "--example", "car", *argv)
    assert code == 2 and mentions in err and "Traceback" not in err


@pytest.mark.parametrize("name", ["ridecomfort.derive.family", "ridecomfort.derive.campaign",
                                  "ridecomfort.design.sweep", "ridecomfort.road.iso8608"])
def test_docstring_examples(name):
    import doctest
    import importlib

    result = doctest.testmod(importlib.import_module(name),
                             optionflags=doctest.NORMALIZE_WHITESPACE)
    assert result.attempted > 0 and result.failed == 0
