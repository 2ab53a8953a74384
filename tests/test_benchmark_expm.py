"""``python -m benchmarks.expm --quick`` runs and its correctness check passes (no timing asserted).

Needs threadpoolctl (in the test extra), which the benchmark uses to limit the BLAS pools.
"""

import subprocess
import sys

import pytest
from repository import ROOT

pytestmark = pytest.mark.slow


def test_expm_benchmark_quick_mode():
    pytest.importorskip("threadpoolctl")
    proc = subprocess.run([sys.executable, "-m", "benchmarks.expm", "--quick"], cwd=ROOT,
                          capture_output=True, text=True, timeout=300)
    assert proc.returncode == 0, proc.stderr[-3000:]
    out = proc.stdout
    assert "### simulate called 3 times back to back" in out
    assert "| 11  |  default |" in out and "| 11  | 1 thread |" in out
    assert "### The exponential of the hold matrix alone" in out and "54x54" in out
    assert "checks: all passed" in out and "target: own expm kept" in out
