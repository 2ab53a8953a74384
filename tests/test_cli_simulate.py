"""``ridecomfort simulate``: summary, CSV layout and sampling, plot, exit-2 errors."""

import csv
import sys

import numpy as np
import pytest
from numpy.testing import assert_allclose

from ridecomfort.cli.roadspec import parse_road
from ridecomfort.derive.assembly import assemble
from ridecomfort.dynamics.simulate import simulate
from ridecomfort.examples import load_example

BUMP = "bump:height=0.05,length=0.5,start=1"


@pytest.fixture
def run(cli):
    """``ridecomfort simulate ARGS``: (status, stdout, stderr)."""
    return lambda *argv: cli("simulate", *argv)


def _read_csv(path):
    """Names (the header without its units) and the data of a CSV written by --output."""
    with open(path, newline="", encoding="utf-8") as fh:
        rows = list(csv.reader(fh))
    return [c.split(" [", 1)[0] for c in rows[0]], np.array(rows[1:], dtype=float)


def _units(path):
    with open(path, newline="", encoding="utf-8") as fh:
        header = next(csv.reader(fh))
    return {c.split(" [", 1)[0]: c.split(" [", 1)[1].rstrip("]") for c in header if " [" in c}


def test_summary_table(run):
    code, out, err = run("--example", "car", "--road", BUMP, "--speed", "10", "--duration", "2")
    assert code == 0
    # the README's example lifts every wheel off: one warning line, the first times named
    assert err.splitlines() == [err.rstrip("\n")]
    assert err.startswith("ridecomfort: warning: simulate: lift-off: the total tire force "
                          "(static load + dynamic) goes below zero at w1L at t = 0.139 s, ")
    lines = out.splitlines()
    assert lines[0] == f"two-axle car at 10 m/s on {BUMP}, exact"
    assert lines[1].startswith("t = 0 ... 2 s, 2001 samples every 0.001 s")
    v = load_example("car")
    ref = simulate(assemble(v), parse_road(BUMP, track_width=2 * v.axles[0].half_track),
                   vehicle=v, speed=10.0, duration=2.0)
    rows = {ln.split()[0]: ln.split() for ln in lines[4:]}
    assert list(rows) == ["a1.z:acc", "body.z:acc", "body.roll:acc", "body.pitch:acc",
                          "w1L:travel", "w1L:tire_force", "w1R:travel", "w1R:tire_force",
                          "w2L:travel", "w2L:tire_force", "w2R:travel", "w2R:tire_force"]
    for name, (_, _unit, peak, at, rms) in rows.items():
        y = ref.channel(name)
        k = int(np.argmax(np.abs(y)))
        assert float(peak) == pytest.approx(y[k], rel=1e-3)
        assert float(at) == pytest.approx(ref.t[k], abs=1e-3)
        assert float(rms) == pytest.approx(np.sqrt(np.mean(y**2)), rel=1e-3)
    assert rows["body.z:acc"][1] == "m/s²" and rows["body.roll:acc"][1] == "rad/s²"
    assert rows["w1L:tire_force"][1] == "N" and rows["w1L:travel"][1] == "m"


def test_chosen_channels_in_the_summary(run):
    code, out, _ = run("--example", "half-car", "--road", BUMP, "--speed", "12",
                       "--duration", "1", "--channel", "body@x=0.5:acc", "--channel",
                       "w2:travel", "--method", "dop853", "--dt", "0.002")
    assert code == 0
    names = [ln.split()[0] for ln in out.splitlines()[4:]]
    assert names == ["body@x=0.5:acc", "w2:travel"]
    assert out.splitlines()[0].endswith(", dop853")


def test_csv_columns_and_sampling(run, tmp_path):
    path = tmp_path / "r.csv"
    code, out, err = run("--example", "half-car", "--road", BUMP, "--road",
                         "sine:amplitude=0.005,wavelength=3,track=left", "--speed", "10",
                         "--duration", "0.0255", "--dt", "0.001", "--output", str(path),
                         "--channel", "body@x=1.2,y=0:acc", "--channel", "w1:travel")
    assert code == 0 and out == ""
    assert "wrote 26 samples x" in err
    names, data = _read_csv(path)
    v = load_example("half-car")
    dof = list(v.dof)
    assert names == (["t"] + dof + [f"{d}:{q}" for d in dof for q in ("vel", "acc")]
                     + ["w1:travel", "w1:tire_force", "w2:travel", "w2:tire_force",
                        "body@x=1.2,y=0:acc", "h1", "h2", "h1:rate", "h2:rate"])
    units = _units(path)
    assert units["t"] == "s" and units["body.pitch"] == "rad" and units["a1.z:acc"] == "m/s²"
    assert units["w1:tire_force"] == "N" and units["h1"] == "m" and units["h2:rate"] == "m/s"
    assert data.shape == (26, len(names))  # t = 0, 0.001, ..., 0.025 <= 0.0255
    assert_allclose(data[:, 0], 0.001 * np.arange(26), rtol=0, atol=1e-15)
    road = parse_road(BUMP) + parse_road("sine:amplitude=0.005,wavelength=3,track=left")
    ref = simulate(assemble(v), road, vehicle=v, speed=10.0, duration=0.0255, dt=0.001)
    col = {n: data[:, i] for i, n in enumerate(names)}
    assert_allclose(col["body.pitch"], ref.q[2], rtol=1e-9, atol=1e-15)
    assert_allclose(col["w1.z:acc"], ref.qdd[3], rtol=1e-9, atol=1e-12)
    assert_allclose(col["w2:tire_force"], ref.channel("w2:tire_force"), rtol=1e-9, atol=1e-9)
    assert_allclose(col["body@x=1.2,y=0:acc"], ref.qdd[1] + 1.2 * ref.qdd[2], rtol=1e-9,
                    atol=1e-12)
    assert_allclose(col["h2"], ref.h[1], rtol=1e-9, atol=1e-15)   # the road under the wheels
    assert_allclose(col["h1:rate"], ref.hd[0], rtol=1e-9, atol=1e-12)


def test_plot_writes_a_png(run, tmp_path):
    pytest.importorskip("matplotlib")
    path = tmp_path / "r.png"
    code, out, _ = run("--example", "car", "--road", BUMP, "--speed", "10", "--duration", "1",
                       "--dt", "0.005", "--plot", str(path))
    assert code == 0 and "body.z:acc" in out
    assert path.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_plot_without_matplotlib(run, tmp_path, monkeypatch):
    monkeypatch.setitem(sys.modules, "matplotlib", None)
    code, out, err = run("--example", "car", "--road", BUMP, "--speed", "10", "--duration", "1",
                         "--plot", str(tmp_path / "r.png"))
    assert code == 2 and out == ""
    assert err.strip() == ("ridecomfort: error: --plot: needs matplotlib, which is not "
                           "installed (pip install 'ridecomfort[plot]')")


@pytest.mark.parametrize("args, message", [
    (["--speed", "0"], "--speed: must be a finite number from 0.1 to 150 m/s, got 0"),
    (["--speed", "nan"], "--speed: must be a finite number from 0.1 to 150 m/s, got nan"),
    (["--duration", "-1"], "--duration: must be a finite number from 0.001 to 1e+06 s, got -1"),
    (["--dt", "0"], "--dt: must be a finite number from 1e-06 to 1 s, got 0"),
    (["--dt", "0.5", "--duration", "0.2"], "--dt: must be <= --duration = 0.2 s, got 0.5"),
    (["--dt", "0.05"], "--dt: 0.05 s samples the road every 0.5 m, its shortest feature (a "
     "bump's length, the shortest wavelength) is 0.5 m: use --dt <= 0.00833 s"),
    (["--road", "hump:height=1"], "--road: unknown shape 'hump'; expected one of bump, "
     "pothole, sine, ramp, iso8608, csv, flat"),
    (["--road", "bump:height=0.05,length=0.5,width=1"], "unknown parameter 'width'; "
     "expected height, length, start, track"),
    (["--road", "iso8608:class=Z"], "expected one of A, B, C, D, E, F, G, H"),
    (["--channel", "w9L:travel"], "unknown wheel 'w9L'"),
])
def test_bad_input_exits_2_with_one_line(run, args, message):
    base = {"--road": BUMP, "--speed": "10", "--duration": "1", "--dt": "0.001"}
    for k in range(0, len(args), 2):
        base[args[k]] = args[k + 1]
    argv = ["--example", "car"] + [x for kv in base.items() for x in kv]
    code, out, err = run(*argv)
    assert code == 2 and out == ""
    assert len(err.strip().splitlines()) == 1
    assert message in err


@pytest.mark.parametrize("text, message", [
    ("0,0,0\n1,0.01,0\n0.5,0,0\n", "line 3: distance must increase, got 0.5 after 1"),
    ("0,0\n1e-300,1\n2e-300,0\n", "line 2: distance must increase by at least 0.0001 m"),
    ("0,0\n1,1e300\n", "line 2: height must be a finite number from -10000 to 10000 m"),
    ("0,0,0\n1,nan,0\n", "line 2: must be a finite number"),
    ("0,0,0\n", "linear interpolation needs at least 2 points, got 1"),
])
def test_bad_road_file_exits_2(run, tmp_path, text, message):
    p = tmp_path / "road.csv"
    p.write_text(text, encoding="utf-8")
    code, _, err = run("--example", "car", "--road", f"csv:file={p}", "--speed", "10",
                       "--duration", "1")
    assert code == 2 and message in err


def test_unwritable_output_exits_2(run, tmp_path):
    code, _, err = run("--example", "car", "--road", BUMP, "--speed", "10", "--duration",
                       "0.1", "--output", str(tmp_path / "no" / "such" / "dir.csv"))
    assert code == 2 and "--output: cannot write" in err


def test_help_lists_roads_channels_and_examples(run):
    code, text, _ = run("--help")
    assert code == 0
    for piece in ("iso8608:class", "csv:file", "body@x=X[,y=Y]", "<wheel>:tire_force",
                  "ridecomfort simulate --example car --road bump:"):
        assert piece in text


def test_iso8608_road_gets_the_vehicles_track_width_as_in_the_api(run, tmp_path):
    """Without track_width= the road's isotropic tracks are the vehicle's mean track apart,
    as for ``comfort`` and ``frf`` (:func:`ridecomfort.road.track_width`)."""
    from ridecomfort.road import iso8608, track_width

    path = tmp_path / "iso.csv"
    code, _, err = run("--example", "car", "--road", "iso8608:class=C,seed=4", "--speed", "20",
                       "--duration", "0.5", "--output", str(path))
    assert code == 0, err
    names, data = _read_csv(path)
    v = load_example("car")
    roll = data[:, names.index("body.roll")]
    for width, same in ((track_width(v), True), (2 * v.axles[0].half_track, False)):
        ref = simulate(assemble(v), iso8608("C", seed=4, track_width=width), vehicle=v,
                       speed=20.0, duration=0.5)
        close = np.allclose(roll, ref.q[2], rtol=1e-8, atol=1e-9 * np.abs(ref.q[2]).max())
        assert close == same, width


def test_road_lines_and_samples_are_held_to_the_memory_budget(run):
    code, _, err = run("--example", "car", "--road", "iso8608:class=C,lines=1000000", "--speed",
                       "10", "--duration", "1", "--max-memory", "100M")
    assert code == 2 and err == (
        "ridecomfort: error: --road iso8608: lines: 1000000 harmonic lines need about 257 MB, "
        "more than the memory budget of 100 MB (--max-memory); use fewer lines\n")
    code, _, err = run("--example", "car", "--road", BUMP, "--speed", "10", "--duration",
                       "100", "--max-memory", "20M")
    assert code == 2 and err.startswith("ridecomfort: error: --duration: 100001 samples need "
                                        "about ") and "use a shorter --duration or a larger " \
        "--dt" in err
    code, _, err = run("--example", "car", "--road", BUMP, "--speed", "10", "--duration", "1",
                       "--method", "rk45", "--dt", "1e-5", "--max-memory", "20M")
    assert code == 2 and err.startswith("ridecomfort: error: --dt: 100001 samples need about")


def test_plot_shows_the_road_and_says_where_it_wrote(run, tmp_path):
    pytest.importorskip("matplotlib")
    path = tmp_path / "r.pdf"
    code, out, err = run("--example", "half-car", "--road", BUMP, "--speed", "10",
                         "--duration", "0.5", "--plot", str(path))
    assert code == 0 and err.splitlines()[0] == f"ridecomfort: wrote the figure to {path}"
    assert path.read_bytes()[:5] == b"%PDF-"
