"""Shared test settings: hypothesis profiles, the package under test.

``ci`` (the default) keeps the suite within a few minutes on 2 cores; set
``HYPOTHESIS_PROFILE=dev`` for a longer local run.

With ``RIDECOMFORT_REPO`` set (CI's run against the installed wheel, see
``tests/repository.py``) the session refuses to start unless ridecomfort and
lagrange are imported from site-packages, not from a source tree.
"""

import os
from pathlib import Path

import pytest
from hypothesis import HealthCheck, settings

settings.register_profile(
    "ci", max_examples=40, deadline=None, suppress_health_check=[HealthCheck.too_slow],
    derandomize=True, print_blob=True,
)
settings.register_profile(
    "dev", max_examples=400, deadline=None, suppress_health_check=[HealthCheck.too_slow],
    print_blob=True,
)
settings.load_profile(os.environ.get("HYPOTHESIS_PROFILE", "ci"))


def _packages() -> dict[str, Path]:
    import lagrange
    import ridecomfort

    return {m.__name__: Path(m.__file__).resolve().parent for m in (ridecomfort, lagrange)}


def pytest_report_header(config):
    return [f"{name} from {where}" for name, where in _packages().items()]


def pytest_sessionstart(session):
    if not os.environ.get("RIDECOMFORT_REPO"):
        return
    for name, where in _packages().items():
        if "site-packages" not in where.parts:
            raise pytest.UsageError(f"RIDECOMFORT_REPO is set, so {name} must be the installed "
                                    f"one (site-packages), but it is imported from {where}")


@pytest.fixture
def cli(capsys):
    """``ridecomfort ARGS`` through the real ``main()``: returns (status, stdout, stderr)."""
    from ridecomfort.cli import main

    def run(*argv):
        try:
            status = main(list(argv))
        except SystemExit as exc:  # argparse's usage errors and --help
            status = exc.code
        out, err = capsys.readouterr()
        return status, out, err

    return run


@pytest.fixture
def run(cli):
    """The same as :func:`cli`, under the name the dynamics and comfort tests use."""
    return cli
