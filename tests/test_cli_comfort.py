"""The ``comfort`` subcommand: JSON schema and values, sweeps, plots, exit codes."""

import argparse
import json
import math
import sys

import numpy as np
import pytest

from ridecomfort.cli import comfort as comfort_cli
from ridecomfort.cli.points import parse_point, parse_points
from ridecomfort.cli.roadspec import parse_road
from ridecomfort.comfort import frequency_comfort
from ridecomfort.derive.assembly import assemble
from ridecomfort.examples import load_example

AXIS_KEYS = {"axis", "channel", "unit", "weighting", "factor", "a_w", "vdv", "mtvv", "peak",
             "crest_factor", "bandwidth_hz", "a_w_rel_std", "vdv_rel_std", "additional_methods"}


def _strict(text):
    """JSON without NaN or Infinity (the standard's grammar)."""
    def bad(name):
        raise AssertionError(f"non-standard JSON constant {name}")

    return json.loads(text, parse_constant=bad)


def test_register_on_its_own_parser():
    parser = argparse.ArgumentParser()
    comfort_cli.register(parser.add_subparsers(dest="command"))
    args = parser.parse_args(["comfort", "--example", "car", "--road", "iso8608:class=C",
                              "--speed", "10:30:5", "--at", "a1", "--at", "body"])
    assert args.run is comfort_cli.run and args.at == ["a1", "body"]
    assert args.duration == 60.0 and args.method is None and args.format == "text"


def test_json_report_schema_and_values_equal_the_api(run):
    status, out, err = run("comfort", "--example", "car", "--road", "iso8608:class=C,seed=2",
                           "--speed", "20", "--at", "a1", "--at", "body:x=1.2,y=0.4",
                           "--rotational", "--duration", "120", "--format", "json")
    assert status == 0, err
    data = _strict(out)
    assert set(data) == {"kind", "vehicle", "road", "method", "speed_m_s", "duration_s", "grid",
                         "record", "points", "lift_off"}
    assert data["lift_off"] is None     # no time history in the frequency domain
    assert (data["kind"], data["method"], data["speed_m_s"], data["duration_s"]) == \
        ("report", "frequency", 20.0, 120.0)
    assert data["record"] is None
    assert set(data["grid"]) == {"band_hz", "breakpoints_hz", "rule", "points_per_decade",
                                 "points", "rel_change", "out_of_band"}
    assert data["grid"]["rel_change"] < 1e-6
    assert [p["name"] for p in data["points"]] == ["a1", "body@x=1.2,y=0.4"]  # canonical form
    vehicle = load_example("car")
    road = parse_road("iso8608:class=C,seed=2", track_width=1.51)
    ref = frequency_comfort(assemble(vehicle), road, vehicle=vehicle, speed=20.0,
                            duration=120.0, points=parse_points(
                                ["a1", "body:x=1.2,y=0.4"], vehicle, rotational=True))
    for p, q in zip(data["points"], ref.points, strict=True):
        assert set(p) == {"name", "description", "position", "a_v", "reactions", "axes"}
        assert p["a_v"] == pytest.approx(q.a_v, rel=1e-14)
        assert p["reactions"] == list(q.reactions) and p["reactions"]
        for a, b in zip(p["axes"], q.axes, strict=True):
            assert set(a) == AXIS_KEYS
            assert a["a_w"] == pytest.approx(b.a_w, rel=1e-14)
            assert a["vdv"] == pytest.approx(3 ** 0.25 * b.a_w * 120 ** 0.25, rel=1e-12)
            # time-domain only figures are null, not NaN
            assert a["crest_factor"] is None and a["mtvv"] is None and a["peak"] is None
    assert [a["weighting"] for a in data["points"][0]["axes"]] == ["Wk", "We", "We"]
    assert [a["factor"] for a in data["points"][0]["axes"]] == [1.0, 0.63, 0.4]


def test_text_report_table(run):
    status, out, err = run("comfort", "--example", "car", "--road", "iso8608:class=C",
                           "--speed", "20")
    assert status == 0, err
    assert "a1 driver seat" in out and "Wk" in out and "m/s²" in out
    assert "fairly uncomfortable" in out
    assert "points per decade" in out and "Gaussian estimate 3^(1/4) a_w T^(1/4)" in out


def test_time_method_on_the_random_road(run):
    status, out, err = run("comfort", "--example", "car", "--road", "iso8608:class=C",
                           "--speed", "20", "--method", "time", "--duration", "20",
                           "--format", "json")
    assert status == 0, err
    data = _strict(out)
    assert data["method"] == "time" and data["grid"] is None
    r = data["record"]
    assert r["fs_hz"] == 400.0 and r["samples"] == 8000 and r["settle_s"] > 3
    z = data["points"][0]["axes"][0]
    assert 3 < z["crest_factor"] < 6 and z["mtvv"] > z["a_w"] > 0
    assert z["a_w_rel_std"] == pytest.approx(0.5 / math.sqrt(z["bandwidth_hz"] * 20), rel=1e-12)


def test_bump_is_a_time_domain_evaluation(run):
    status, out, err = run("comfort", "--example", "car", "--road",
                           "bump:height=0.08,length=0.6,start=2", "--speed", "8",
                           "--duration", "5", "--format", "json")
    assert status == 0, err
    data = _strict(out)
    assert data["method"] == "time" and data["record"]["settle_s"] == 0.0
    z = data["points"][0]["axes"][0]
    assert z["crest_factor"] > 5 and z["mtvv"] > z["a_w"]
    assert z["a_w_rel_std"] is None and z["bandwidth_hz"] is None
    assert any(m.startswith("MTVV/a_w") for m in z["additional_methods"])
    status, out, err = run("comfort", "--example", "car", "--road",
                           "bump:height=0.08,length=0.6,start=2", "--speed", "8",
                           "--duration", "5")
    assert status == 0 and "additional methods advised" in out


def test_default_points_and_body_cg(run, tmp_path):
    status, out, err = run("comfort", "--example", "truck-8-wheel", "--road", "iso8608:class=B",
                           "--speed", "15", "--format", "json")
    assert status == 0, err
    assert [p["name"] for p in _strict(out)["points"]] == ["a1"]  # the seat, not the cargo
    text = load_example("car").to_toml()
    bare = text[:text.index("[[added_mass]]")]
    path = tmp_path / "bare.toml"
    path.write_text(bare, encoding="utf-8")
    status, out, err = run("comfort", str(path), "--road", "iso8608:class=B", "--speed", "15",
                           "--format", "json")
    assert status == 0, err
    points = _strict(out)["points"]
    assert [(p["name"], p["axes"][0]["channel"]) for p in points] == [("body", "body.z:acc")]


def test_speed_sweep_table_json_and_plot(run, tmp_path):
    png = tmp_path / "sweep.png"
    status, out, err = run("comfort", "--example", "bus", "--road", "iso8608:class=B",
                           "--speed", "10:30:5", "--format", "json", "--plot", str(png))
    assert status == 0, err
    data = _strict(out)
    assert data["kind"] == "sweep" and data["speeds_m_s"] == [10.0, 15.0, 20.0, 25.0, 30.0]
    assert png.stat().st_size > 1000
    vehicle = load_example("bus")
    system = assemble(vehicle)
    width = 2 * float(np.mean([a.half_track for a in vehicle.axles]))
    road = parse_road("iso8608:class=B", track_width=width)
    for p in data["points"]:
        assert set(p) == {"name", "description", "position", "a_v", "reactions", "axes"}
        z = p["axes"][0]
        assert len(z["a_w"]) == 5 and len(p["reactions"]) == 5
        for v, a_w in zip(data["speeds_m_s"], z["a_w"], strict=True):
            ref = frequency_comfort(system, road, vehicle=vehicle, speed=v,
                                    points=[parse_point(p["name"], vehicle)])
            assert a_w == pytest.approx(ref.points[0].axes[0].a_w, rel=1e-14)
    status, out, err = run("comfort", "--example", "bus", "--road", "iso8608:class=B",
                           "--speed", "10,20")
    assert status == 0, err
    assert "speed [m/s]" in out and "a2 rear passenger seat" in out
    assert len([ln for ln in out.splitlines() if ln.strip().startswith(("10 ", "20 "))]) == 2


def test_report_plots(run, tmp_path):
    for method in ("frequency", "time"):
        png = tmp_path / f"{method}.png"
        status, _, err = run("comfort", "--example", "half-car", "--road", "iso8608:class=C",
                             "--speed", "15", "--method", method, "--duration", "5",
                             "--plot", str(png))
        assert status == 0, err
        assert png.stat().st_size > 1000


def test_missing_matplotlib_is_a_clear_exit_2(run, monkeypatch):
    monkeypatch.setitem(sys.modules, "matplotlib", None)
    status, out, err = run("comfort", "--example", "car", "--road", "iso8608:class=C",
                           "--speed", "20", "--plot", "x.png")
    assert status == 2 and out == ""
    assert err.strip() == ("ridecomfort: error: --plot: needs matplotlib, which is not "
                           "installed (pip install 'ridecomfort[plot]')")


@pytest.mark.parametrize("extra, message", [
    (["--speed", "20", "--at", "a5"], "--at: unknown added mass 'a5'"),
    (["--speed", "20", "--at", "roof"], "--at: unknown point 'roof'"),
    (["--speed", "20", "--at", "body:y=0.4"], "x is required"),
    (["--speed", "30:10:5"], "--speed: STOP must be >= START = 30, got 10"),
    (["--speed", "10:30:0"], "--speed: STEP must be > 0 (m/s), got 0"),
    (["--speed", "0:30:5"], "--speed: START must be > 0 (m/s), got 0"),
    (["--speed", "10:30"], "--speed: a sweep is START:STOP:STEP"),
    (["--speed", "fast"], "--speed: a speed must be a number (m/s), got 'fast'"),
    (["--speed", "-5"], "--speed: must be > 0 (m/s), got -5"),
    (["--speed", "1:100:0.1"], "the sweep has 991 speeds, more than 200"),
    (["--speed", "1:1000:1"], "--speed: must be a finite number from 0.1 to 150 m/s, got 1000"),
    (["--speed", "1e300"], "--speed: must be a finite number from 0.1 to 150 m/s, got 1e+300"),
    (["--speed", "20", "--duration", "0"],
     "--duration: must be a finite number from 0.001 to 1e+06 s, got 0"),
    (["--speed", "20", "--duration", "-3"], "--duration: must be a finite number from 0.001"),
    (["--speed", "20", "--duration", "1e300"], "--duration: must be a finite number from 0.001"),
    (["--speed", "20", "--method", "time", "--dt", "0"],
     "--dt: must be a finite number from 1e-06 to 1 s, got 0"),
    (["--speed", "20", "--method", "time", "--dt", "0.02"],
     "--dt: must be <= 0.005 s to resolve ISO 2631-1's band up to 80 Hz (at least 2.5 samples "
     "per period), got 0.02"),
    (["--speed", "20", "--method", "time", "--settle", "-1"], "--settle: must be a finite"),
    (["--speed", "20", "--method", "time", "--duration", "0.001"], "--dt: must be <= --duration"),
])
def test_bad_input_is_one_line_exit_2(run, extra, message):
    status, out, err = run("comfort", "--example", "car", "--road", "iso8608:class=C", *extra)
    assert status == 2 and out == ""
    lines = err.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("ridecomfort: error: ")
    assert message in lines[0]


@pytest.mark.parametrize("road, message", [
    ("bump:height=0.05,length=0.5", "--method frequency: needs one random road"),
    ("iso8608:class=Z", "expected one of A, B, C, D, E, F, G, H"),
    ("wave:height=1", "--road: unknown shape 'wave'"),
])
def test_bad_road_is_one_line_exit_2(run, road, message):
    status, out, err = run("comfort", "--example", "car", "--road", road, "--speed", "20",
                           "--method", "frequency")
    assert status == 2 and out == ""
    assert message in err and len(err.strip().splitlines()) == 1


def test_help_lists_points_speeds_roads_and_examples(run):
    status, out, _ = run("comfort", "--help")
    assert status == 0
    for text in ("examples:", "ridecomfort comfort --example car --road iso8608:class=C",
                 "--speed 10:30:5", "body:x=X,y=Y", "START:STOP:STEP", "bump:", "iso8608:"):
        assert text in out


def test_comfort_csv_and_a_sweep(tmp_path, run):
    import csv

    path = tmp_path / "c.csv"
    status, out, err = run("comfort", "--example", "car", "--road", "iso8608:class=C",
                           "--speed", "10,20", "--output", str(path), "--format", "json")
    assert status == 0 and err == f"ridecomfort: wrote 2 rows to {path}\n"
    data = _strict(out)
    with open(path, newline="", encoding="utf-8") as fh:
        rows = list(csv.reader(fh))
    assert rows[0] == ["speed [m/s]", "point", "axis", "weighting", "unit", "a_w [unit]",
                       "vdv [unit s^0.25]", "mtvv [unit]", "crest_factor",
                       "factor [1 or m/rad]", "a_v [m/s²]", "comfort"]
    a_w = data["points"][0]["axes"][0]["a_w"]
    assert [float(r[5]) for r in rows[1:]] == pytest.approx(a_w, rel=1e-9)
    assert [r[:5] for r in rows[1:]] == [["10.0", "a1", "z", "Wk", "m/s²"],
                                         ["20.0", "a1", "z", "Wk", "m/s²"]]
    assert rows[1][7] == ""          # no MTVV in the frequency domain: an empty cell


def test_time_method_default_dt_follows_the_road(run):
    """At 100 m/s the default ISO 8608 band needs 5.8e-4 s (6 samples per 0.353 m)."""
    status, out, err = run("comfort", "--example", "half-car", "--road", "iso8608:class=A",
                           "--speed", "100", "--method", "time", "--duration", "2",
                           "--format", "json")
    assert status == 0, err
    assert _strict(out)["record"]["dt_s"] == pytest.approx(0.00058, rel=1e-12)
    status, _, err = run("comfort", "--example", "half-car", "--road", "iso8608:class=A",
                         "--speed", "100", "--method", "time", "--duration", "2", "--dt",
                         "0.0025")
    assert status == 2 and "--dt: 0.0025 s samples the road every 0.25 m" in err
