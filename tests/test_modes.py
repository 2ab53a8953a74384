"""Natural frequencies, damping ratios and mode shapes against analytic references."""

import math

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st
from numpy.testing import assert_allclose

from ridecomfort.dynamics.modes import energy_shares, modes
from ridecomfort.exceptions import InputError
from ridecomfort.model.system import LinearSystem

EXAMPLES = ("paper-4-wheel", "car", "bus", "truck-8-wheel", "half-car")


def system(M, B, C, dof, inputs=("h1",), Kh=None):
    M, B, C = (np.atleast_2d(np.asarray(a, dtype=float)) for a in (M, B, C))
    n = M.shape[0]
    Kh = np.zeros((n, len(inputs))) if Kh is None else np.asarray(Kh, dtype=float)
    return LinearSystem(M=M, B=B, C=C, Kh=Kh, Bh=np.zeros_like(Kh), dof=tuple(dof),
                        inputs=tuple(inputs), n=0, p=n, m=0)


def bounce_pitch(m=1200.0, iy=1800.0, c1=3.2e4, c2=3.8e4, a1=1.2, a2=1.5, b=0.0):
    """Plane reduced 2-DOF model, q = [body.z, body.pitch], w(x) = z + x theta (C-2)."""
    C = np.array([[c1 + c2, c1 * a1 - c2 * a2], [c1 * a1 - c2 * a2, c1 * a1**2 + c2 * a2**2]])
    return system(np.diag([m, iy]), b * C, C, ("body.z", "body.pitch"), ("h1", "h2"),
                  Kh=np.array([[c1, c2], [c1 * a1, -c2 * a2]]))


def test_bounce_pitch_closed_form():
    """m I w^4 - (k11 I + k22 m) w^2 + (k11 k22 - k12^2) = 0."""
    m, iy, c1, c2, a1, a2 = 1200.0, 1800.0, 3.2e4, 3.8e4, 1.2, 1.5
    k11, k12, k22 = c1 + c2, c1 * a1 - c2 * a2, c1 * a1**2 + c2 * a2**2
    bq, cq = -(k11 * iy + k22 * m) / (m * iy), (k11 * k22 - k12**2) / (m * iy)
    disc = math.sqrt(bq**2 - 4 * cq)
    w2 = sorted(((-bq - disc) / 2, (-bq + disc) / 2))
    expected = [math.sqrt(x) / (2 * math.pi) for x in w2]
    r = modes(bounce_pitch())
    assert_allclose(r.undamped_hz, expected, rtol=1e-12)
    # undamped shapes: (k11 - w^2 m) v_z + k12 v_theta = 0
    for k, x in enumerate(w2):
        vz, vt = r.shapes[:, k]
        assert abs((k11 - x * m) * vz + k12 * vt) <= 1e-9 * (k11 + abs(k12))
    # B = 0: the poles of -L are +- i w, zeta 0, damped = undamped
    assert_allclose(r.damped_hz, expected, rtol=1e-10)
    assert_allclose(r.natural_hz, expected, rtol=1e-10)
    assert_allclose(r.damping_ratio, 0.0, atol=1e-10)


def test_wheel_hop_with_very_heavy_body():
    """Body mass 1e9 kg: the wheel hops on c_w + c_g against a fixed body."""
    ms, mu, cw, cg = 1.0e9, 40.0, 2.0e4, 2.0e5
    C = [[cw, -cw], [-cw, cw + cg]]
    r = modes(system(np.diag([ms, mu]), np.zeros((2, 2)), C, ("body.z", "w1.z")))
    hop = math.sqrt((cw + cg) / mu) / (2 * math.pi)
    # error of the approximation is O(cw^2 mu / (ms (cw + cg)^2)) ~ 1e-12
    assert_allclose(r.undamped_hz[1], hop, rtol=1e-9)
    assert r.undamped_dominant == ("body.z", "w1.z")
    assert r.undamped_share[1] > 1 - 1e-9
    assert_allclose(r.undamped_hz[0], math.sqrt(cw * cg / (cw + cg) / ms) / (2 * math.pi),
                    rtol=1e-9)


@pytest.mark.parametrize("zeta", [0.05, 0.3, 0.9])
def test_single_dof_damped(zeta):
    m, k = 3.0, 1200.0
    wn = math.sqrt(k / m)
    r = modes(system([[m]], [[2 * zeta * wn * m]], [[k]], ("a1.z",)))
    assert_allclose(r.undamped_hz, [wn / (2 * math.pi)], rtol=1e-14)
    assert_allclose(r.natural_hz, [wn / (2 * math.pi)], rtol=1e-12)
    assert_allclose(r.damping_ratio, [zeta], rtol=1e-12)
    assert_allclose(r.damped_hz, [wn * math.sqrt(1 - zeta**2) / (2 * math.pi)], rtol=1e-12)
    lam = complex(-zeta * wn, wn * math.sqrt(1 - zeta**2))
    assert_allclose(r.poles, [[lam, lam.conjugate()]], rtol=1e-12)
    assert r.damped_dominant == ("a1.z",) and r.damped_share[0] == pytest.approx(1.0)


def test_single_dof_overdamped():
    m, k, zeta = 3.0, 1200.0, 2.0
    wn = math.sqrt(k / m)
    r = modes(system([[m]], [[2 * zeta * wn * m]], [[k]], ("a1.z",)))
    assert r.damped_hz.tolist() == [0.0]
    assert_allclose(r.natural_hz, [wn / (2 * math.pi)], rtol=1e-12)
    assert_allclose(r.damping_ratio, [zeta], rtol=1e-12)
    root = wn * math.sqrt(zeta**2 - 1)
    assert_allclose(r.poles.real, [[-zeta * wn + root, -zeta * wn - root]], rtol=1e-12)
    assert not r.poles.imag.any()
    assert r.to_dict()["damped"] == [{"frequency_hz": 0.0, "natural_hz": pytest.approx(
        wn / (2 * math.pi), rel=1e-12), "damping_ratio": pytest.approx(zeta, rel=1e-12),
        "name": "a1 bounce", "dominant": "a1.z", "share": pytest.approx(1.0)}]


def test_uncoupled_overdamped_and_underdamped_modes_are_paired_by_shape():
    """Two overdamped DOF with crossing real poles and one underdamped: pairing by shape."""
    ms = [1.0, 2.0, 5.0]
    ks = [100.0, 800.0, 500.0]
    zetas = [3.0, 1.5, 0.2]
    bs = [2 * z * math.sqrt(k * m) for z, k, m in zip(zetas, ks, ms, strict=True)]
    r = modes(system(np.diag(ms), np.diag(bs), np.diag(ks), ("a.z", "b.z", "c.z")))
    wn = [math.sqrt(k / m) / (2 * math.pi) for k, m in zip(ks, ms, strict=True)]
    # sorted by damped frequency: the two overdamped (0 Hz) first, by natural frequency
    assert r.damped_dominant == ("a.z", "b.z", "c.z")
    assert_allclose(r.damped_hz[:2], 0.0, atol=0)
    assert_allclose(r.natural_hz, wn, rtol=1e-10)
    assert_allclose(r.damping_ratio, zetas, rtol=1e-10)
    assert_allclose(r.damped_hz[2], wn[2] * math.sqrt(1 - 0.2**2), rtol=1e-10)
    assert_allclose(r.damped_share, 1.0, rtol=1e-12)


@pytest.mark.parametrize("seed", range(6))
def test_overdamped_pairing_in_coupled_coordinates(seed):
    """q = T p with p uncoupled (two overdamped, two underdamped): M, B, C all coupled,
    the poles come in no particular order, and only the right pairing of the real poles
    gives back each mode's natural frequency and damping ratio."""
    rng = np.random.default_rng(seed)
    ms = np.array([1.0, 2.0, 5.0, 1.5])
    wn = np.array([10.0, 20.0, 10.0, 30.0])
    zetas = np.array([3.0, 1.5, 0.2, 0.05])
    T = rng.normal(size=(4, 4)) + 3 * np.eye(4)
    Ti = np.linalg.inv(T)
    M0, B0, C0 = np.diag(ms), np.diag(2 * zetas * wn * ms), np.diag(wn**2 * ms)
    M, B, C = (Ti.T @ a @ Ti for a in (M0, B0, C0))
    r = modes(system(M, B, C, ("a.z", "b.z", "c.z", "d.z")))
    order = np.lexsort((wn, np.where(zetas >= 1, 0.0, wn * np.sqrt(np.abs(1 - zetas**2)))))
    assert_allclose(r.natural_hz, wn[order] / (2 * math.pi), rtol=1e-8)
    assert_allclose(r.damping_ratio, zetas[order], rtol=1e-8)
    assert_allclose(r.damped_hz[:2], 0.0, atol=0)
    # each mode's shape is a column of T (up to scale)
    for k, i in enumerate(order):
        col = T[:, i] / T[np.argmax(np.abs(T[:, i])), i]
        assert_allclose(r.damped_shapes[:, k], col, rtol=1e-7, atol=1e-7)


def test_proportional_damping():
    """B = alpha M + beta C: same natural frequencies and shapes, zeta = alpha/2w + beta w/2."""
    base = bounce_pitch()
    alpha, beta = 0.8, 4e-3
    s = system(base.M, alpha * base.M + beta * base.C, base.C, base.dof, base.inputs, base.Kh)
    r = modes(s)
    w = 2 * math.pi * r.undamped_hz
    assert_allclose(r.natural_hz, r.undamped_hz, rtol=1e-11)
    assert_allclose(r.damping_ratio, alpha / (2 * w) + beta * w / 2, rtol=1e-11)
    assert_allclose(r.damped_shapes.real, r.shapes, rtol=0, atol=1e-10)
    assert_allclose(r.damped_shapes.imag, 0.0, atol=1e-10)
    assert r.damped_dominant == r.undamped_dominant


def test_energy_shares_formula():
    M = np.diag([2.0, 8.0])
    v = np.array([1.0, -0.5])
    assert_allclose(energy_shares(M, v), [2 / 4, 2 / 4])
    assert_allclose(energy_shares(M, np.array([1j, 1.0])), [0.2, 0.8])


@st.composite
def spd_systems(draw):
    n = draw(st.integers(1, 6))
    rng = np.random.default_rng(draw(st.integers(0, 2**32 - 1)))
    a, c, b = (rng.normal(size=(n, n)) for _ in range(3))
    damping = draw(st.sampled_from([0.0, 0.1, 3.0]))
    return system(a @ a.T + n * np.eye(n), damping * b @ b.T, c @ c.T + 0.5 * np.eye(n),
                  tuple(f"d{i}.z" for i in range(n)))


@given(spd_systems())
def test_modal_invariants(s):
    r = modes(s)
    n = s.n_dof
    lam = (2 * math.pi * r.undamped_hz) ** 2
    scale = np.abs(s.C).max() + lam.max() * np.abs(s.M).max()
    assert_allclose(s.C @ r.shapes - s.M @ r.shapes * lam, 0.0, atol=1e-9 * scale)
    # normalised: the largest-magnitude component is +1, and it is the largest
    assert_allclose(np.abs(r.shapes).max(axis=0), 1.0, rtol=1e-14)
    assert (r.shapes.max(axis=0) == 1.0).all()
    assert_allclose(np.abs(r.damped_shapes).max(axis=0), 1.0, rtol=1e-12)
    # M-orthogonal shapes
    g = r.shapes.T @ s.M @ r.shapes
    off = g - np.diag(np.diag(g))
    assert np.abs(off).max() <= 1e-9 * np.abs(g).max()
    # sorted, shares in (0, 1], and a share of the dominant DOF is the largest one
    assert (np.diff(r.undamped_hz) >= 0).all()
    assert (np.diff(r.damped_hz) >= 0).all()
    assert ((r.undamped_share > 0) & (r.undamped_share <= 1 + 1e-12)).all()
    assert ((r.damped_share > 0) & (r.damped_share <= 1 + 1e-9)).all()
    assert (r.undamped_share >= 1 / n - 1e-12).all()
    # the poles: one entry per mode, together all 2n eigenvalues of -L
    assert len(r.damped_hz) == n
    from ridecomfort.dynamics.statespace import state_form

    eig = np.linalg.eigvals(state_form(s).A)
    ours = np.concatenate([r.poles[:, 0], r.poles[:, 1]])
    assert_allclose(np.sort_complex(ours), np.sort_complex(eig), rtol=1e-7,
                    atol=1e-9 * np.abs(eig).max())
    assert_allclose(r.natural_hz, np.sqrt(np.abs(r.poles[:, 0] * r.poles[:, 1])) / (2 * math.pi),
                    rtol=1e-9)
    # each damped shape is the eigenvector of its first pole: (l^2 M + l B + C) v = 0
    for k in range(n):
        lk, v = r.poles[k, 0], r.damped_shapes[:, k]
        res = (lk**2 * s.M + lk * s.B + s.C) @ v
        size = abs(lk) ** 2 * np.abs(s.M).max() + abs(lk) * np.abs(s.B).max() + np.abs(s.C).max()
        assert np.abs(res).max() <= 1e-8 * size
    # an overdamped mode lists its slower (less negative) real pole first
    over = r.damped_hz == 0
    assert (r.poles[over, 0].real >= r.poles[over, 1].real).all()


def test_json_form_is_sorted_and_complete():
    r = modes(bounce_pitch(b=0.01))
    d = r.to_dict()
    assert set(d) == {"undamped", "damped"}
    for e in d["undamped"]:
        assert set(e) == {"frequency_hz", "name", "dominant", "share", "shape"}
        assert list(e["shape"]) == ["body.z", "body.pitch"]
    for e in d["damped"]:
        assert set(e) == {"frequency_hz", "natural_hz", "damping_ratio", "name", "dominant",
                          "share"}
    for key in d:
        freqs = [e["frequency_hz"] for e in d[key]]
        assert freqs == sorted(freqs)


def test_not_positive_definite_mass():
    s = system(np.diag([1.0, -1.0]), np.zeros((2, 2)), np.eye(2), ("a.z", "b.z"))
    with pytest.raises(InputError, match="positive definite"):
        modes(s)


@pytest.mark.parametrize("name", EXAMPLES)
def test_examples(name):
    assembly = pytest.importorskip("ridecomfort.derive.assembly")
    from ridecomfort.examples import load_example

    vehicle = load_example(name)
    s = assembly.assemble(vehicle)
    r = modes(s)
    n = s.n_dof
    assert len(r.undamped_hz) == n == len(r.damped_hz)
    # M is diagonal (no cross terms in T), so the shares are the exact kinetic-energy shares
    assert not (s.M - np.diag(np.diag(s.M))).any()
    exact = r.shapes * (s.M @ r.shapes)
    dom = [s.dof.index(d) for d in r.undamped_dominant]
    assert_allclose(r.undamped_share, exact[dom, range(n)] / exact.sum(axis=0), rtol=1e-12)
    # the dominant DOF has the largest share (the first of round-off ties, 1e-9)
    assert (exact[dom, range(n)] >= exact.max(axis=0) * (1 - 1e-9)).all()
    # ride frequencies of road vehicles: body modes about 0.5-3 Hz, all below 30 Hz
    assert 0.3 < r.undamped_hz[0] < 3.0 and r.undamped_hz[-1] < 30.0
    body = [d for d in r.undamped_dominant if d.startswith("body.")]
    assert body, "a body mode must dominate at least one mode"
    if vehicle.unsprung:
        for j in range(len(vehicle.axles)):
            a = vehicle.axles[j]
            # wheel hop about sqrt((c_w + c_g) / m_u): the highest wheel mode is near it
            cw = a.spring * a.lever_ratio**2
            hop = math.sqrt((cw + a.tire) / a.unsprung_mass) / (2 * math.pi)
            assert np.min(np.abs(r.undamped_hz - hop) / hop) < 0.1
    # undamped problem with B removed equals the damped one with zero damping
    s0 = system(s.M, np.zeros_like(s.B), s.C, s.dof)
    r0 = modes(s0)
    assert_allclose(r0.damped_hz, r.undamped_hz, rtol=1e-8)
    assert_allclose(r0.damping_ratio, 0.0, atol=1e-8)


@pytest.mark.parametrize("name", ["car", "half-car"])
def test_symbolic_and_energy_systems_give_the_same_modes(name):
    """modes() works on any LinearSystem: symbolic (made numeric) or from Lagrange's equation."""
    assembly = pytest.importorskip("ridecomfort.derive.assembly")
    energy = pytest.importorskip("ridecomfort.derive.energy")
    from ridecomfort.examples import load_example

    v = load_example(name)
    ref = modes(assembly.assemble(v))
    for s in (assembly.assemble(v, symbolic=True), energy.derive_system(v)):
        r = modes(s)
        assert_allclose(r.undamped_hz, ref.undamped_hz, rtol=1e-10)
        assert_allclose(r.natural_hz, ref.natural_hz, rtol=1e-10)
        assert_allclose(r.damping_ratio, ref.damping_ratio, rtol=1e-9)
        assert r.undamped_dominant == ref.undamped_dominant


# -- names ------------------------------------------------------------------------------

_DOF = ("a1.z", "body.z", "body.roll", "body.pitch", "w1L.z", "w1R.z", "axle2.z", "axle2.roll")


def _named(**parts):
    """mode_name for a shape given as {dof: (value, energy share)} (the rest 0)."""
    from ridecomfort.dynamics.modes import mode_name

    shape = np.zeros(len(_DOF))
    shares = np.zeros(len(_DOF))
    for key, (value, share) in parts.items():
        i = _DOF.index(key.replace("__", "."))
        shape[i], shares[i] = value, share
    return mode_name(_DOF, shape, shares)


@pytest.mark.parametrize(("parts", "name"), [
    ({"w1L__z": (1.0, 0.5), "w1R__z": (0.95, 0.48)}, "axle 1 hop"),
    ({"w1L__z": (1.0, 0.5), "w1R__z": (-0.95, 0.48)}, "axle 1 tramp"),
    ({"w1L__z": (1.0, 0.97), "w1R__z": (0.05, 0.02)}, "w1L hop"),
    ({"axle2__z": (1.0, 0.9), "axle2__roll": (0.1, 0.1)}, "axle 2 hop"),       # a solid axle
    ({"axle2__z": (0.1, 0.1), "axle2__roll": (1.0, 0.9)}, "axle 2 tramp"),
    ({"body__z": (1.0, 0.95), "body__pitch": (0.1, 0.05)}, "body bounce"),
    ({"body__z": (0.6, 0.35), "body__pitch": (1.0, 0.6)}, "body pitch with bounce"),
    ({"body__roll": (1.0, 0.99)}, "body roll"),
    ({"a1__z": (1.0, 0.9), "body__z": (-0.1, 0.1)}, "a1 bounce"),
    ({"body__z": (1.0, 0.6), "a1__z": (1.3, 0.4)}, "body bounce with a1"),
    ({"w1L__z": (1.0, 0.45), "w1R__z": (1.0, 0.45), "body__z": (0.1, 0.1)}, "axle 1 hop"),
    ({"w1L__z": (1.0, 0.35), "w1R__z": (1.0, 0.35), "body__z": (0.1, 0.3)},
     "axle 1 hop with body"),
])
def test_mode_names_are_read_from_the_dof_names(parts, name):
    assert _named(**parts) == name


def test_a_solid_axle_system_has_hop_and_tramp():
    """DOF axle1.z and axle1.roll (a colleague's solid axle) name their modes too."""
    s = system(np.diag([1200.0, 500.0, 80.0, 60.0]), np.zeros((4, 4)),
               np.diag([6e4, 4e4, 4e5, 2.5e5]), ("body.z", "body.roll", "axle1.z", "axle1.roll"))
    r = modes(s)
    assert r.undamped_names == ("body bounce", "body roll", "axle 1 tramp", "axle 1 hop")
    assert r.shape_text(2) == "axle1.roll +1.00"
    assert r.to_dict()["undamped"][3]["name"] == "axle 1 hop"


def test_shape_text_lists_the_largest_components_with_signs():
    from ridecomfort.dynamics.modes import shape_text

    text = shape_text(("body.z", "body.pitch", "a1.z"), np.array([-0.5, 1.0, 0.2]),
                      np.array([0.3, 0.69, 0.01]))
    assert text == "body.pitch +1.00, body.z -0.50"   # a1.z below 2 % of the energy


def test_modal_result_displays_as_a_table():
    r = modes(bounce_pitch(b=0.01))
    page = r._repr_html_()
    assert page.count("<tr>") == 2 + 2 + 2 and "body bounce" in page
    assert repr(r).startswith("<ModalResult: 2 DOF, undamped ")
