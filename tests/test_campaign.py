"""Verification campaigns: the seeding rule, chunking, Dask, the CLI (issue 15 item 2)."""

import json
import sys
from dataclasses import replace

import numpy as np
import pytest

import ridecomfort.derive.campaign as campaign
from ridecomfort.cli import main
from ridecomfort.derive.campaign import check_family
from ridecomfort.derive.crosscheck import Mismatch
from ridecomfort.derive.family import family_vehicle, random_vehicle_dict, random_vehicles
from ridecomfort.exceptions import InputError
from ridecomfort.parallel import cluster, run_chunks


def run(capsys, *argv):
    try:
        code = main([str(a) for a in argv])
    except SystemExit as exc:                       # argparse's usage errors
        code = exc.code
    out, err = capsys.readouterr()
    return code, out, err


@pytest.fixture(scope="module")
def client():
    """Two workers as threads of this process: starts in well under a second."""
    distributed = pytest.importorskip("distributed")
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=False,
                                  dashboard_address=None) as lc, distributed.Client(lc) as c:
        yield c


# -- the seeding rule -----------------------------------------------------------------

def test_vehicle_k_is_the_k_th_child_of_the_seed_sequence():
    child = np.random.SeedSequence(7).spawn(4)[3]
    d = random_vehicle_dict(np.random.default_rng(child))
    d["name"] = "random vehicle 4 (seed 7)"
    assert family_vehicle(3, seed=7).to_toml() == \
        type(family_vehicle(0)).from_dict(d).to_toml()


def test_a_family_drawn_in_chunks_is_the_family_drawn_at_once():
    whole = [v.to_toml() for v in random_vehicles(9, seed=4)]
    parts = [v.to_toml() for start in (0, 4, 8)
             for v in random_vehicles(min(4, 9 - start), seed=4, start=start)]
    assert parts == whole
    assert len(set(whole)) == 9                      # independent streams, not one repeated
    assert whole != [v.to_toml() for v in random_vehicles(9, seed=5)]


@pytest.mark.parametrize("seed", [-1, 2.5, "3", True])
def test_bad_seed_is_input_error(seed):
    with pytest.raises(InputError, match="seed"):
        list(random_vehicles(1, seed=seed))


# -- chunking and merging ---------------------------------------------------------------

def test_result_does_not_depend_on_the_chunking():
    ref = check_family(7, seed=3, chunk_size=7)
    for size in (1, 2, 5):
        assert check_family(7, seed=3, chunk_size=size).outcome() == ref.outcome()
    assert ref.agree and sum(c.count for c in ref.classes) == 7
    assert ref.failures == () and ref.smallest_failure is None


def _spoil(monkeypatch, bad):
    """The campaign's cross-check fails for the indices in `bad` and raises for index 5."""
    real = campaign.crosscheck

    def spoiled(vehicle, **kw):
        report = real(vehicle, **kw)
        k = int(vehicle.name.split()[2]) - 1            # "random vehicle {k + 1} (seed S)"
        if k == 5:
            raise ZeroDivisionError("planted")
        if k in bad:
            planted = Mismatch("C", "c22", "body.z", "body.z", 1.0, 2.0)
            return replace(report, agree=False, mismatches=report.mismatches + (planted,))
        return report

    monkeypatch.setattr(campaign, "crosscheck", spoiled)


def test_failures_smallest_first_and_a_crash_is_a_failure(monkeypatch):
    _spoil(monkeypatch, {1, 2, 4})
    result = check_family(8, seed=2, chunk_size=3)
    assert not result.agree and result.failed == 4
    assert result.failing_indices == (1, 2, 4, 5)
    vehicles = list(random_vehicles(8, seed=2))
    want = min((len(vehicles[k].dof), k) for k in (1, 2, 4, 5))
    assert (result.smallest_failure.n_dof, result.smallest_failure.index) == want
    assert [(f.n_dof, f.index) for f in result.failures] == \
        sorted((len(vehicles[k].dof), k) for k in (1, 2, 4, 5))
    crash = next(f for f in result.failures if f.index == 5)
    assert "ZeroDivisionError: planted" in crash.problems[0]
    assert result.smallest_failure.toml == vehicles[want[1]].to_toml()
    assert check_family(8, seed=2, chunk_size=8).outcome() == result.outcome()


@pytest.mark.parametrize("kw, match", [
    ({"count": 0}, "count"), ({"count": 3, "axles": (3, 2)}, "axles"),
    ({"count": 3, "chunk_size": 0}, "chunk_size"), ({"count": 3, "rtol": 0.5}, "rtol"),
])
def test_bad_arguments(kw, match):
    with pytest.raises(InputError, match=match):
        check_family(**kw)


# -- on Dask ------------------------------------------------------------------------------

def test_a_campaign_on_a_local_cluster_equals_the_serial_run(client):
    serial = check_family(10, seed=9)
    seen = []
    dist = check_family(10, seed=9, client=client, chunk_size=3,
                        progress=lambda d, t: seen.append((d, t)))
    assert dist.outcome() == serial.outcome()
    assert dist.workers == 2
    assert seen[-1] == (10, 10) and len(seen) == 4 and sorted(seen) == seen


def test_the_smallest_failure_on_a_cluster_is_the_serial_one(client, monkeypatch):
    _spoil(monkeypatch, {0, 3, 6})          # threads of this process see the patch
    serial = check_family(9, seed=1)
    dist = check_family(9, seed=1, client=client, chunk_size=2)
    assert not dist.agree and dist.outcome() == serial.outcome()


def _boom(x):
    if x == 2:
        raise InputError("chunk 2: planted")
    return x * 10


def test_run_chunks_keeps_chunk_order_and_raises_a_chunks_error(client):
    assert run_chunks(_boom, [(k,) for k in (5, 1, 3)], client=client) == [50, 10, 30]
    with pytest.raises(InputError, match="planted"):
        run_chunks(_boom, [(k,) for k in range(4)], client=client)


# -- the command line ---------------------------------------------------------------------

def test_cli_family_json_on_workers_equals_serial(capsys, monkeypatch, client):
    code, out, _ = run(capsys, "check", "--family", 6, "--seed", 4, "--format", "json")
    assert code == 0
    serial = json.loads(out)

    class Started:                          # --workers 2, as threads of this process
        def __init__(self, **kw):
            assert kw == {"workers": 2, "scheduler": None}

        def __enter__(self):
            return client

        def __exit__(self, *exc):
            return False

    monkeypatch.setattr("ridecomfort.parallel.cluster", Started)
    code, out, _ = run(capsys, "check", "--family", 6, "--seed", 4, "--format", "json",
                       "--workers", 2)
    assert code == 0
    dist = json.loads(out)
    assert dist["workers"] == 2
    for d in (serial, dist):
        del d["seconds"], d["workers"]
    assert dist == serial


def test_cli_workers_without_dask_exit_2_with_the_hint(capsys, monkeypatch):
    monkeypatch.setitem(sys.modules, "distributed", None)     # import distributed fails
    code, _, err = run(capsys, "check", "--family", 3, "--workers", 2)
    assert code == 2
    assert "pip install 'ridecomfort[distributed]'" in err and "Traceback" not in err


@pytest.mark.parametrize("argv, mentions", [
    (("check", "--workers", 2), "only with --family"),
    (("check", "--family", 2, "--workers", 2, "--scheduler", "tcp://x:1"), "not both"),
    (("check", "--family", 2, "--workers", 0), "--workers"),
    (("check", "--family", 2, "--seed", -3), "--seed"),
])
def test_cli_bad_cluster_arguments(capsys, argv, mentions):
    code, _, err = run(capsys, *argv)
    assert code == 2 and mentions in err


def test_cluster_none_and_bad_scheduler():
    with cluster() as c:
        assert c is None
    pytest.importorskip("distributed")
    with pytest.raises(InputError, match="empty"), cluster(scheduler=" "):
        pass


def test_cli_json_with_a_crashed_vehicle(capsys, monkeypatch):
    _spoil(monkeypatch, set())                      # vehicle 6 (index 5) raises
    code, out, err = run(capsys, "check", "--family", 7, "--seed", 2, "--format", "json")
    assert code == 1, err
    data = json.loads(out)
    assert data["failing_vehicles"] == [6] and "ZeroDivisionError" in \
        data["failures"][0]["problems"][0]
    assert None in [c["max_deviation"] for c in data["classes"]]


def test_cli_text_report_lists_failing_vehicles(capsys, monkeypatch):
    _spoil(monkeypatch, {1, 2})
    code, out, _ = run(capsys, "check", "--family", 4, "--seed", 2)
    assert code == 1
    assert "DISAGREE: 2 of 4 vehicles" in out and "# failing vehicles: 2, 3" in out
    assert "C[body.z, body.z] (c22): formal 1, derived 2" in out


@pytest.mark.slow
def test_cli_workers_starts_a_real_local_cluster(tmp_path):
    """Two worker processes, started and closed by the command (a few seconds)."""
    import subprocess

    pytest.importorskip("distributed")
    proc = subprocess.run([sys.executable, "-m", "ridecomfort", "check", "--family", "8",
                           "--seed", "3", "--workers", "2", "--format", "json"],
                          capture_output=True, text=True, timeout=300)
    assert proc.returncode == 0, proc.stderr[-2000:]
    data = json.loads(proc.stdout)
    assert data["workers"] == 2 and data["agree"]
    assert data["classes"] == check_family(8, seed=3).to_dict()["classes"]
