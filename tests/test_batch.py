"""The batch API against assemble + scipy.linalg.eigh, and against closed forms."""

import math

import numpy as np
import pytest
import scipy.linalg
from hypothesis import given, settings
from numpy.testing import assert_allclose
from strategies import vehicles

from ridecomfort import Vehicle
from ridecomfort.derive.assembly import assemble
from ridecomfort.derive.batch import batch_assemble, batch_frequencies, topology
from ridecomfort.derive.family import random_vehicle_dict
from ridecomfort.derive.parameters import parameters
from ridecomfort.examples import example_names, load_example
from ridecomfort.exceptions import InputError

MATRICES = ("M", "B", "C", "Kh", "Bh")


def assert_system_equal(batch, k, system):
    """Set k of a batch equals a LinearSystem, entry by entry on the scale of its matrix."""
    for name in MATRICES:
        want = np.asarray(system.matrix(name), dtype=float)
        got = getattr(batch, name)[k]
        scale = max(np.abs(want).max(), np.finfo(float).tiny)
        assert_allclose(got, want, rtol=1e-12, atol=1e-13 * scale, err_msg=name)


def reference_frequencies(system) -> np.ndarray:
    w2 = scipy.linalg.eigh(system.C, system.M, eigvals_only=True)
    return np.sqrt(np.clip(w2, 0.0, None)) / (2 * np.pi)


def variants(d: dict, count: int, seed: int) -> list[Vehicle]:
    """Vehicles of one topology: every number of `d` scaled by a factor in [0.8, 1.2]."""
    rng = np.random.default_rng(seed)

    def scale(x):
        if isinstance(x, dict):
            return {k: scale(v) if k not in ("kind", "model", "name", "number") else v
                    for k, v in x.items()}
        if isinstance(x, list):
            return [scale(v) for v in x]
        if isinstance(x, float) and math.isfinite(x) and x != 0.0:
            return x * float(rng.uniform(0.8, 1.2))
        return x

    return [Vehicle.from_dict(scale(d)) for _ in range(count)]


def stacked_values(vs: list[Vehicle]) -> dict[str, np.ndarray]:
    """The CONTRACT.md section 6 values of each vehicle, one array per symbol name."""
    rows = [{str(s): v for s, v in parameters(x, symbolic=True).values.items()} for x in vs]
    return {k: np.array([r[k] for r in rows]) for k in rows[0]}


@pytest.mark.parametrize("name", example_names())
def test_defaults_give_the_formal_assembly(name):
    v = load_example(name)
    b = batch_assemble(v)
    assert b.n_sets == 1 and b.dof == v.dof and b.inputs == v.inputs
    assert_system_equal(b, 0, assemble(v))


@given(vehicles(max_added=3))
@settings(max_examples=25)
def test_random_vehicles_defaults_equal_assemble(v):
    b = batch_assemble(v)
    assert_system_equal(b, 0, assemble(v))
    assert_allclose(batch_frequencies(v)[0], reference_frequencies(assemble(v)),
                    rtol=1e-9, atol=1e-10 * reference_frequencies(assemble(v)).max())


@pytest.mark.parametrize("seed", range(6))
def test_parameter_sets_equal_assemble_of_each_vehicle(seed):
    """Many sets of one topology (every number varied) equal assemble of each vehicle."""
    rng = np.random.default_rng(100 + seed)
    d = random_vehicle_dict(rng, axles=(2, 4), max_added=3)
    vs = variants(d, 7, seed)
    values = stacked_values(vs)
    topo = topology(vs[0])
    assert set(values) == set(topo.names)
    b = topo.assemble(values)
    assert b.n_sets == len(vs)
    f = topo.frequencies(values)
    for k, x in enumerate(vs):
        s = assemble(x)
        assert_system_equal(b, k, s)
        ref = reference_frequencies(s)
        assert_allclose(f[k], ref, rtol=1e-9, atol=1e-10 * ref.max())


def test_truck_variants_and_omitted_names_keep_the_vehicle_value():
    truck = load_example("truck-8-wheel")
    d = truck.to_dict()
    vs = variants(d, 5, 3)
    values = stacked_values(vs)
    values.pop("M")
    got = topology(truck).assemble(values)
    M0 = truck.body.mass
    for k, x in enumerate(vs):
        xd = x.to_dict()
        xd["body"]["mass"] = M0
        assert_system_equal(got, k, assemble(Vehicle.from_dict(xd)))


def test_bounce_pitch_closed_form():
    """Plane reduced 2-axle model: m Iy w^4 - (k11 Iy + k22 m) w^2 + (k11 k22 - k12^2) = 0."""
    v = Vehicle.from_dict({
        "model": "plane", "unsprung": False,
        "body": {"mass": 1200.0, "pitch_inertia": 1800.0},
        "axle": [{"x": 1.2, "spring": 3.2e4}, {"x": -1.5, "spring": 3.8e4}],
    })
    c1 = np.array([2e4, 3.2e4, 5e4, 8e4])
    a2 = np.array([1.1, 1.5, 1.7, 2.0])
    f = batch_frequencies(v, {"c1": c1, "a2": a2})
    m, iy, c2, a1 = 1200.0, 1800.0, 3.8e4, 1.2
    k11, k12, k22 = c1 + c2, c1 * a1 - c2 * a2, c1 * a1**2 + c2 * a2**2
    bq, cq = -(k11 * iy + k22 * m) / (m * iy), (k11 * k22 - k12**2) / (m * iy)
    disc = np.sqrt(bq**2 - 4 * cq)
    want = np.sqrt(np.stack([(-bq - disc) / 2, (-bq + disc) / 2], axis=1)) / (2 * np.pi)
    assert_allclose(f, want, rtol=1e-12)


def test_wheel_hop_of_a_heavy_body():
    """Body 1e4 times heavier: the wheel hop tends to sqrt((c_w + c_g) / m_u) / 2 pi."""
    v = load_example("car")
    topo = topology(v)
    heavy = {k: topo.defaults[k] * 1e6 for k in ("M", "Ix", "Iy")}
    f = topo.frequencies(heavy)[0]
    a = v.axles[0]
    hop = math.sqrt((a.spring * a.lever_ratio**2 + a.tire) / a.unsprung_mass) / (2 * math.pi)
    assert np.min(np.abs(f - hop)) / hop < 1e-3


def test_threads_give_the_same_result():
    truck = load_example("truck-8-wheel")
    topo = topology(truck)
    rng = np.random.default_rng(0)
    n = 3000
    values = {k: d * rng.uniform(0.9, 1.1, n) for k, d in topo.defaults.items()}
    one = topo.frequencies(values, workers=1)
    two = topo.frequencies(values, workers=2)
    assert one.shape == (n, len(truck.dof))
    assert np.array_equal(one, two)
    assert np.all(np.diff(one, axis=1) >= 0)


def test_scalars_broadcast_and_signs_follow_the_topology():
    v = load_example("paper-4-wheel")
    topo = topology(v)
    x_rear = [a.x for a in v.axles if a.x < 0][0]
    name = next(n for n in topo.names if n.startswith("a") and
                topo.defaults[n] == pytest.approx(abs(x_rear)))
    b = topo.assemble({name: [abs(x_rear), 2 * abs(x_rear)], "M": 900.0})
    assert b.n_sets == 2
    assert np.all(b.M[:, v.dof.index("body.z"), v.dof.index("body.z")] == 900.0)
    zt = b.C[:, v.dof.index("body.z"), v.dof.index("body.pitch")]
    assert zt[1] < zt[0]          # the rear axle moved further back: z-pitch coupling falls


@pytest.mark.parametrize("values, match", [
    ({"c99": 1.0}, r"values\['c99'\]: not a parameter of this vehicle; expected one of"),
    ({"M": -1.0}, r"values\['M'\]: must be > 0, got -1.0"),
    ({"M": [1.0, np.nan]}, r"values\['M'\]: must be > 0, got nan"),
    ({"c1": 0.0}, r"values\['c1'\]: must be > 0, got 0.0"),
    ({"k1": [-5.0]}, r"values\['k1'\]: must be >= 0, got -5.0"),
    ({"M": [1.0, 2.0], "Iy": [1.0, 2.0, 3.0]}, r"every array must have the same length"),
    ({"M": [[1.0]]}, r"values\['M'\]: must be a number or a 1-D array, got shape"),
    ({"M": "heavy"}, r"values\['M'\]: must be a number or a 1-D array of numbers"),
    ({"M": []}, r"the arrays are empty"),
])
def test_bad_values(values, match):
    with pytest.raises(InputError, match=match):
        batch_frequencies(load_example("paper-4-wheel"), values)


def test_bad_workers_and_mapping():
    v = load_example("car")
    with pytest.raises(InputError, match=r"workers: must be an integer >= 1, got 0"):
        batch_frequencies(v, workers=0)
    with pytest.raises(InputError, match=r"values: must be a mapping"):
        batch_frequencies(v, [1.0])
