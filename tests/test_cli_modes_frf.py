"""The ``modes`` and ``frf`` subcommands: output schema, sorting, values, bad input."""

import json
import sys

import numpy as np
import pytest
from numpy.testing import assert_allclose

from ridecomfort.derive.assembly import assemble
from ridecomfort.dynamics.frequency import road_frequency_response
from ridecomfort.dynamics.modes import modes
from ridecomfort.examples import example_text, load_example

EXAMPLES = ("paper-4-wheel", "car", "bus", "truck-8-wheel", "half-car")


@pytest.mark.parametrize("name", EXAMPLES)
def test_modes_json_schema_sorted_and_equal_to_the_api(run, name):
    status, out, err = run("modes", "--example", name, "--format", "json")
    assert status == 0, err
    data = json.loads(out)
    assert set(data) == {"undamped", "damped"}
    vehicle = load_example(name)
    ref = modes(assemble(vehicle))
    assert len(data["undamped"]) == len(vehicle.dof)
    for e, f in zip(data["undamped"], ref.undamped_hz, strict=True):
        assert set(e) == {"frequency_hz", "name", "dominant", "share", "shape"}
        assert list(e["shape"]) == list(vehicle.dof)
        assert e["dominant"] in vehicle.dof and 0 < e["share"] <= 1
        assert e["shape"][e["dominant"]] != 0
        assert max(abs(v) for v in e["shape"].values()) == pytest.approx(1.0, rel=1e-14)
        assert e["frequency_hz"] == pytest.approx(f, rel=1e-14)
    for e in data["damped"]:
        assert set(e) == {"frequency_hz", "natural_hz", "damping_ratio", "name", "dominant",
                          "share"}
        assert e["natural_hz"] >= e["frequency_hz"] >= 0
        assert 0 <= e["damping_ratio"]
    for key in ("undamped", "damped"):
        freqs = [e["frequency_hz"] for e in data[key]]
        assert freqs == sorted(freqs)


def test_modes_text_table(run):
    status, out, err = run("modes", "--example", "car")
    assert status == 0 and err == ""
    assert "Undamped natural frequencies" in out and "Damped modes" in out
    ref = modes(assemble(load_example("car")))
    for k, (f, name) in enumerate(zip(ref.undamped_hz, ref.undamped_names, strict=True)):
        row = next(ln for ln in out.splitlines() if ln.startswith(f"  {k + 1:>3}  {f:>9.3f}  "))
        assert f" {name} " in row and row.endswith(ref.shape_text(k))
    # the front axle's wheels: in phase (hop) and against each other (tramp), told apart
    assert "axle 1 hop" in out and "axle 1 tramp" in out and "body bounce" in out


def test_modes_from_file(run, tmp_path):
    path = tmp_path / "car.toml"
    path.write_text(example_text("car"), encoding="utf-8")
    s1, out1, _ = run("modes", str(path), "--format", "json")
    s2, out2, _ = run("modes", "--example", "car", "--format", "json")
    assert s1 == s2 == 0 and out1 == out2


def test_help_has_examples(run):
    for cmd in ("modes", "frf"):
        status, out, _ = run(cmd, "--help")
        assert status == 0
        assert "examples:" in out and f"ridecomfort {cmd} " in out


def test_frf_json_equals_the_api(run):
    status, out, err = run("frf", "--example", "car", "--output-channel", "body.z",
                           "--output-channel", "a1.z:acc", "--speed", "20", "--fmin", "0.5",
                           "--fmax", "30", "--points", "40", "--format", "json")
    assert status == 0, err
    data = json.loads(out)
    assert set(data) == {"vehicle", "speed_m_s", "track", "frequency_hz", "channels"}
    f = np.array(data["frequency_hz"])
    assert_allclose(f, np.geomspace(0.5, 30, 40), rtol=1e-14)
    vehicle = load_example("car")
    fr = road_frequency_response(assemble(vehicle), f, vehicle=vehicle, speed=20.0,
                                 outputs=["body.z", "a1.z:acc"])
    names = [c["name"] for c in data["channels"]]
    assert names == ["body.z", "a1.z:acc"]
    assert [c["unit"] for c in data["channels"]] == ["m/m", "(m/s²)/m"]
    for k, c in enumerate(data["channels"]):
        assert set(c) == {"name", "unit", "magnitude", "phase_deg", "peak"}
        assert_allclose(c["magnitude"], np.abs(fr.H[:, k, 0]), rtol=1e-14)
        assert_allclose(c["phase_deg"], np.degrees(np.angle(fr.H[:, k, 0])), rtol=1e-12,
                        atol=1e-12)
        i = int(np.argmax(c["magnitude"]))
        peak = c["peak"]
        assert peak["largest_sample"] == {"frequency_hz": f[i], "magnitude": c["magnitude"][i]}
        assert not peak["at_edge"] and peak["magnitude"] >= c["magnitude"][i]
        # the refined peak is the true one: the largest |H| on a fine grid between the
        # neighbours of the largest sample
        fine = np.geomspace(f[i - 1], f[i + 1], 20001)
        mag = np.abs(road_frequency_response(assemble(vehicle), fine, vehicle=vehicle,
                                             speed=20.0, outputs=[names[k]]).H[:, 0, 0])
        assert peak["magnitude"] == pytest.approx(mag.max(), rel=1e-9)
        assert peak["frequency_hz"] == pytest.approx(fine[mag.argmax()], rel=1e-3)
    # the body bounce resonance is about 1.2 Hz for the car
    assert 1.0 < data["channels"][0]["peak"]["frequency_hz"] < 1.6


def test_frf_rms_to_an_iso_road(run):
    status, out, err = run("frf", "--example", "half-car", "--speed", "20", "--fmax", "30",
                           "--road-class", "c", "--format", "json", "--points", "5")
    assert status == 0, err
    data = json.loads(out)
    road = dict(data["road"])
    assert road.pop("rms_rel_change") < 1e-6
    assert road == {"iso8608_class": "C", "tracks": "isotropic", "rms_band_hz": [0.5, 30.0],
                    "rms_rule": "composite Simpson in ln f", "rms_points_per_decade": 200}
    from ridecomfort.dynamics.frequency import iso8608_response

    v = load_example("half-car")

    def reference(points):  # trapezoid on a geometric grid (independent of the CLI's rule)
        f = np.geomspace(0.5, 30.0, points)
        return iso8608_response(assemble(v), f, speed=20.0, road_class="C",
                                outputs=["body.z"]).rms[0]

    coarse, fine = reference(20001), reference(40001)
    assert fine == pytest.approx(coarse, rel=1e-7)
    c = data["channels"][0]
    assert c["rms"] == pytest.approx(fine, rel=1e-6) and c["rms_unit"] == "m"
    status, text, _ = run("frf", "--example", "half-car", "--speed", "20", "--fmax", "30",
                          "--road-class", "C", "--points", "5")
    assert status == 0 and "r.m.s." in text and "class C" in text


def test_frf_text(run):
    status, out, err = run("frf", "--example", "bus", "--output-channel", "body.roll",
                           "--speed", "15", "--track", "left", "--points", "7")
    assert status == 0, err
    lines = out.splitlines()
    assert "the left track" in lines[0] and "15 m/s" in lines[0]
    assert "|body.roll| [rad/m]" in lines[2]
    assert len([ln for ln in lines if ln.strip() and ln.strip()[0].isdigit()]) == 7
    assert "peak |H|" in lines[-1]


def test_frf_plot(run, tmp_path):
    pytest.importorskip("matplotlib")
    png = tmp_path / "frf.png"
    status, _, err = run("frf", "--example", "car", "--speed", "20", "--points", "20",
                         "--plot", str(png))
    assert status == 0, err
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_frf_plot_without_matplotlib(run, monkeypatch, tmp_path):
    monkeypatch.setitem(sys.modules, "matplotlib", None)  # import raises ImportError
    status, out, err = run("frf", "--example", "car", "--speed", "20",
                           "--plot", str(tmp_path / "x.png"))
    assert status == 2 and out == ""
    assert err.startswith("ridecomfort: error: --plot: needs matplotlib")
    assert len(err.splitlines()) == 1


@pytest.mark.parametrize(("args", "match"), [
    (["--speed", "0"], "--speed: must be a finite number from 0.1 to 150 m/s, got 0"),
    (["--speed", "-5"], "--speed: must be a finite number from 0.1 to 150 m/s, got -5"),
    (["--speed", "nan"], "--speed: must be a finite number from 0.1 to 150 m/s, got nan"),
    (["--speed", "10", "--fmin", "5", "--fmax", "5"], "--fmin: must be < --fmax"),
    (["--speed", "10", "--fmin", "20", "--fmax", "5"], "--fmin: must be < --fmax"),
    (["--speed", "10", "--fmin", "0"], "--fmin: must be a finite number from 0.001 to 10000 Hz"),
    (["--speed", "10", "--fmax", "1e300"], "--fmax: must be a finite number from 0.001 to 10000"),
    (["--speed", "10", "--points", "1"], "--points: must be a whole number from 2 to 1000000"),
    (["--speed", "10", "--points", "2.5"], "--points: must be a whole number from 2"),
    (["--speed", "10", "--output-channel", "body.x"], "channel 'body.x': unknown"),
    (["--speed", "10", "--road-class", "Z"], "--road-class: expected one of A, B"),
    (["--speed", "fast"], "--speed: must be a number from 0.1 to 150 m/s, got 'fast'"),
    ([], "the following arguments are required: --speed"),
])
def test_frf_bad_input_exit_2(run, args, match):
    status, out, err = run("frf", "--example", "car", *args)
    assert status == 2 and out == ""
    assert match in err and len(err.splitlines()) == 1


def test_frf_plane_model_has_one_track(run):
    status, _, err = run("frf", "--example", "half-car", "--speed", "10", "--track", "left")
    assert status == 2 and "--track: the plane model has one track" in err


def test_file_and_example_together(run, tmp_path):
    path = tmp_path / "car.toml"
    path.write_text(example_text("car"), encoding="utf-8")
    for cmd in (["modes"], ["frf", "--speed", "10"]):
        status, _, err = run(*cmd, str(path), "--example", "car")
        assert status == 2 and "either FILE or --example" in err


def test_bad_vehicle_file_exit_2(run, tmp_path):
    path = tmp_path / "bad.toml"
    path.write_text(example_text("car").replace("tire = 200000.0", "tire = -3.0", 1),
                    encoding="utf-8")
    status, out, err = run("modes", str(path))
    assert status == 2 and out == ""
    assert "axle[1].tire: must be > 0, got -3.0" in err


def _csv(path):
    import csv

    with open(path, newline="", encoding="utf-8") as fh:
        rows = list(csv.reader(fh))
    return rows[0], rows[1:]


def test_modes_csv_has_units_and_every_mode(run, tmp_path):
    path = tmp_path / "modes.csv"
    status, out, err = run("modes", "--example", "car", "--output", str(path))
    assert status == 0 and err == f"ridecomfort: wrote 16 modes to {path}\n"
    header, rows = _csv(path)
    ref = modes(assemble(load_example("car")))
    assert header[:6] == ["kind", "number", "frequency [Hz]", "natural [Hz]", "damping_ratio",
                          "name"]
    assert "body.pitch [rad]" in header and "w1L.z [m]" in header
    undamped = [r for r in rows if r[0] == "undamped"]
    assert [float(r[2]) for r in undamped] == pytest.approx(list(ref.undamped_hz), rel=1e-9)
    assert [r[5] for r in undamped] == list(ref.undamped_names)
    col = header.index("w1L.z [m]")
    assert [float(r[col]) for r in undamped] == pytest.approx(list(ref.shapes[4]), abs=1e-6)
    assert len(rows) == len(ref.undamped_hz) + len(ref.damped_hz)


def test_frf_csv_plot_and_the_edge_peak(run, tmp_path):
    pytest.importorskip("matplotlib")
    path, png = tmp_path / "frf.csv", tmp_path / "frf.svg"
    status, out, err = run("frf", "--example", "car", "--speed", "20", "--fmin", "2",
                           "--fmax", "8", "--points", "7", "--output-channel", "body.z",
                           "--output", str(path), "--plot", str(png))
    assert status == 0
    assert err.splitlines() == [f"ridecomfort: wrote the figure to {png}",
                                f"ridecomfort: wrote 7 frequencies to {path}"]
    assert png.read_text(encoding="utf-8").lstrip().startswith("<?xml")
    header, rows = _csv(path)
    assert header == ["f [Hz]", "|body.z| [m/m]", "body.z:phase [deg]"]
    assert [float(r[0]) for r in rows] == pytest.approx(list(np.geomspace(2, 8, 7)), rel=1e-9)
    # above the body's resonance |H| falls: the largest sample is the band's first point
    assert "(at the band's end: the peak may lie outside it)" in out


@pytest.mark.parametrize(("target", "message"), [
    ("noext", "--plot: '{p}' has no ending to tell the format (.png, .pdf, .svg, ...)"),
    ("p.xyz", "--plot: unknown format 'xyz' of '{p}' (use .png, .pdf, .svg, ...;"),
    (".", "--plot: '{p}' is a directory"),
])
def test_plot_names_are_checked_before_the_computation(run, tmp_path, target, message):
    pytest.importorskip("matplotlib")
    p = tmp_path if target == "." else tmp_path / target
    status, out, err = run("frf", "--example", "car", "--speed", "20", "--plot", str(p))
    assert status == 2 and out == "" and len(err.splitlines()) == 1
    assert message.format(p=p) in err


def test_frf_points_are_held_to_the_memory_budget(run):
    status, _, err = run("frf", "--example", "car", "--speed", "20", "--points", "1000000",
                         "--max-memory", "50M")
    assert status == 2
    assert err.startswith("ridecomfort: error: --points: 1000000 frequencies of 1 channel(s) "
                          "need about ") and err.rstrip().endswith(
        "more than the memory budget of 50 MB (--max-memory); use fewer --points or "
        "--output-channel")
    status, _, err = run("frf", "--example", "car", "--speed", "20", "--max-memory", "lots")
    assert status == 2 and "--max-memory: expected a size such as 800M" in err
