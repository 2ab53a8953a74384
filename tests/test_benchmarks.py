"""The benchmarks still run: ``python -m benchmarks --quick`` (no timing assertions)."""

import json
import subprocess
import sys

import pytest
from repository import ROOT

pytestmark = pytest.mark.slow


def test_quick_mode_runs_and_its_checks_pass(tmp_path):
    out = tmp_path / "bench.json"
    proc = subprocess.run([sys.executable, "-m", "benchmarks", "--quick", "--format", "json",
                           "--output", str(out)], cwd=ROOT, capture_output=True, text=True,
                          timeout=600)
    assert proc.returncode == 0, proc.stderr[-3000:]
    data = json.loads(out.read_text())
    assert data["mode"] == "quick" and data["checks_passed"] is True
    env = data["environment"]
    for key in ("python", "numpy", "scipy", "sympy", "cpu_count", "usable_cpus", "started"):
        assert env[key], key
    sections = {s["name"]: s for s in data["sections"]}
    assert set(sections) == {"symbolic", "assembly", "engine", "response", "expm", "road",
                             "comfort", "campaign"}
    for sec in sections.values():
        assert sec["tables"] and all(t["rows"] for t in sec["tables"]), sec["name"]
        assert sec["targets"], sec["name"]
        assert sec["checks"] and all(sec["checks"].values()), sec["checks"]
    # the identity checks that make the speed comparisons meaningful were made
    checks = sections["symbolic"]["checks"]
    assert checks["11 DOF: lagrange == formal"] and checks["11 DOF: kane == formal"]
    assert any("batch frequencies == loop" in k for k in sections["assembly"]["checks"])
    assert any("modal stepping == simulate" in k for k in sections["road"]["checks"])
    assert "batch damped modes == modes() one by one" in sections["campaign"]["checks"]
    assert any("on 2 worker(s) == serial" in k for k in sections["campaign"]["checks"])


def test_script_entry_point_and_only(tmp_path):
    proc = subprocess.run([sys.executable, str(ROOT / "benchmarks" / "run.py"), "--quick",
                           "--only", "comfort"], cwd=tmp_path, capture_output=True, text=True,
                          timeout=300)
    assert proc.returncode == 0, proc.stderr[-3000:]
    assert "### Comfort a_w" in proc.stdout and "### Targets" in proc.stdout
    assert "Symbolic derivation" not in proc.stdout
    bad = subprocess.run([sys.executable, "-m", "benchmarks", "--only", "nope"], cwd=ROOT,
                         capture_output=True, text=True, timeout=60)
    assert bad.returncode == 2 and "unknown benchmark 'nope'" in bad.stderr
