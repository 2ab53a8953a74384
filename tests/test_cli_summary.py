"""``ridecomfort summary``: the cross-check, the wheel loads and the modes of one vehicle."""

from __future__ import annotations

import json
import re
from dataclasses import replace

import numpy as np
import pytest

import ridecomfort.derive.assembly as assembly
from ridecomfort.derive.crosscheck import crosscheck
from ridecomfort.dynamics.modes import modes
from ridecomfort.dynamics.static import static_state
from ridecomfort.examples import load_example


def _table(out: str, head: str) -> list[list[str]]:
    """The rows (split on blanks) of the table under the line starting with `head`."""
    lines = out.splitlines()
    start = next(k for k, line in enumerate(lines) if line.startswith(head)) + 2
    rows = []
    for line in lines[start:]:
        if not line.startswith("  ") or not line.strip():
            break
        rows.append(line.split())
    return rows


@pytest.mark.parametrize("name", ["truck-8-wheel", "half-car", "paper-4-wheel", "truck-cab"])
def test_text_gives_the_three_results_of_the_library(cli, name):
    status, out, err = cli("summary", "--example", name)
    assert status == 0 and err == ""
    v = load_example(name)
    report = crosscheck(v)
    assert f"Lagrange's: AGREE\n  {report.total} entries of " in out
    # the wheel loads, axle by axle, as the static state gives them
    state = static_state(v)
    rows = _table(out, "at rest")
    assert len(rows) == len(v.axles)
    sides = ("L", "R") if v.spatial else ("",)
    for j, row in enumerate(rows, start=1):
        loads = [float(x) for x in row[2:2 + len(sides)]]
        want = [state.wheel_loads[f"w{j}{s}"] for s in sides]
        np.testing.assert_allclose(loads, want, rtol=0, atol=0.051)
    shares = sum(float(r[-1].rstrip("%")) for r in rows)
    assert shares == pytest.approx(100.0, abs=0.05 * len(rows))
    # the damped modes, in order, with the library's names
    result = modes(assembly.assemble(v))
    mode_rows = _table(out, "modes")
    assert len(mode_rows) == len(result.damped_hz)
    for row, fd, z, label in zip(mode_rows, result.damped_hz, result.damping_ratio,
                                 result.damped_names, strict=True):
        assert float(row[1]) == pytest.approx(fd, abs=5e-4)
        assert float(row[2]) == pytest.approx(z, abs=5e-4)
        assert " ".join(row[3:]) == label


def test_json_holds_each_result_whole(cli):
    status, out, _ = cli("summary", "--example", "car", "--format", "json")
    assert status == 0
    data = json.loads(out)
    v = load_example("car")
    assert data["sizes"] == {"n": v.n, "p": v.p, "m": v.m} and data["dof"] == list(v.dof)
    assert data["crosscheck"]["agree"] is True
    assert data["crosscheck"]["compared"] == dict(crosscheck(v).compared)
    assert data["static"] == json.loads(json.dumps(static_state(v).to_dict()))
    np.testing.assert_allclose([d["frequency_hz"] for d in data["modes"]["damped"]],
                               modes(assembly.assemble(v)).damped_hz, rtol=1e-12)


def test_a_planted_error_makes_it_differ_and_exit_1(cli, monkeypatch):
    """The rear axle's x with the wrong sign on the block side: DIFFER, status 1."""
    real = assembly.parameters

    def spoil(v, **kw):
        p = real(v, **kw)
        return replace(p, axles=(p.axles[0], replace(p.axles[1], x=-p.axles[1].x)))

    monkeypatch.setattr(assembly, "parameters", spoil)
    status, out, _ = cli("summary", "--example", "car")
    assert status == 1
    m = re.search(r"Lagrange's: DIFFER in (\d+) entries", out)
    assert m and int(m.group(1)) > 0
    assert "B[body.z, body.pitch] (b22): formal" in out
    assert "not confirmed" in out          # the loads and modes below are the block side's


def test_usage_errors_exit_2(cli, tmp_path):
    status, _, err = cli("summary", "--example", "no-such")
    assert status == 2 and "unknown example" in err and "Traceback" not in err
    bad = tmp_path / "bad.toml"
    bad.write_text('[body]\nmass = -1\n')
    status, _, err = cli("summary", str(bad))
    assert status == 2 and "body.mass" in err
