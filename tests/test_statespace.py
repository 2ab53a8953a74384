"""The paper's state form (eq. 3) and its scipy.signal.StateSpace form."""

from types import SimpleNamespace

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st
from numpy.testing import assert_allclose

from ridecomfort.dynamics.statespace import output_map, state_form, to_statespace
from ridecomfort.exceptions import InputError
from ridecomfort.model.system import LinearSystem


def quarter_car(ms=400.0, mu=40.0, cw=2.0e4, cg=2.0e5, kw=1.5e3, kg=50.0):
    """Quarter car, q = [body.z, w1.z], h = [h1]: hand-derived from CONTRACT.md section 5."""
    M = np.diag([ms, mu])
    C = np.array([[cw, -cw], [-cw, cw + cg]])
    B = np.array([[kw, -kw], [-kw, kw + kg]])
    return LinearSystem(M=M, B=B, C=C, Kh=np.array([[0.0], [cg]]), Bh=np.array([[0.0], [kg]]),
                        dof=("body.z", "w1.z"), inputs=("h1",), n=0, p=1, m=1)


@st.composite
def random_systems(draw):
    """A random system with SPD M and C, PSD B, n_dof 1-5 and 1-4 inputs."""
    n = draw(st.integers(1, 5))
    k = draw(st.integers(1, 4))
    seed = draw(st.integers(0, 2**32 - 1))
    rng = np.random.default_rng(seed)

    def spd(scale):
        a = rng.normal(size=(n, n))
        return scale * (a @ a.T + n * np.eye(n))

    bb = rng.normal(size=(n, n))
    return LinearSystem(M=spd(100.0), B=1e2 * bb @ bb.T, C=spd(1e4),
                        Kh=1e4 * rng.normal(size=(n, k)), Bh=1e2 * rng.normal(size=(n, k)),
                        dof=tuple(f"d{i}.z" for i in range(n)),
                        inputs=tuple(f"h{i}" for i in range(k)), n=0, p=n, m=0)


def test_L_blocks_quarter_car():
    s = quarter_car()
    sf = state_form(s)
    minv = np.linalg.inv(s.M)
    assert_allclose(sf.L[:2, :2], minv @ s.B, rtol=1e-14)
    assert_allclose(sf.L[:2, 2:], minv @ s.C, rtol=1e-14)
    assert_allclose(sf.L[2:, :2], -np.eye(2), rtol=0, atol=0)
    assert_allclose(sf.L[2:, 2:], 0.0, rtol=0, atol=0)
    assert_allclose(sf.Gh[:2], minv @ s.Kh, rtol=1e-14)
    assert_allclose(sf.Ghd[:2], minv @ s.Bh, rtol=1e-14)
    assert not sf.Gh[2:].any() and not sf.Ghd[2:].any()
    assert sf.states == ("body.z:vel", "w1.z:vel", "body.z", "w1.z")
    assert sf.input_names == ("h1", "h1:rate")


@given(random_systems(), st.integers(0, 2**32 - 1))
def test_state_form_reproduces_second_order_equations(s, seed):
    """y' = Y - L y gives q'' with M q'' + B q' + C q = Kh h + Bh h', and (q)' = q'."""
    rng = np.random.default_rng(seed)
    n, k = s.n_dof, len(s.inputs)
    q, qd = rng.normal(size=n), rng.normal(size=n)
    h, hd = rng.normal(size=k), rng.normal(size=k)
    sf = state_form(s)
    yd = sf.rhs(np.concatenate([qd, q]), h, hd)
    lhs = s.M @ yd[:n] + s.B @ qd + s.C @ q
    rhs = s.Kh @ h + s.Bh @ hd
    scale = np.abs(s.M).max() * np.abs(yd[:n]).max() + np.abs(s.C).max() * np.abs(q).max() \
        + np.abs(s.Kh).max() * np.abs(h).max() + np.abs(s.B).max() + np.abs(s.Bh).max()
    assert_allclose(lhs, rhs, rtol=0, atol=1e-12 * scale)
    assert_allclose(yd[n:], qd, rtol=0, atol=0)


@given(random_systems(), st.integers(0, 2**32 - 1))
def test_statespace_outputs_are_q_qdot_qddot(s, seed):
    """Cz x + Dz u gives the displacement, velocity and the acceleration of C-1."""
    rng = np.random.default_rng(seed)
    n, k = s.n_dof, len(s.inputs)
    q, qd = rng.normal(size=n), rng.normal(size=n)
    h, hd = rng.normal(size=k), rng.normal(size=k)
    ss = to_statespace(s, ["displacement", "velocity", "acceleration"])
    z = ss.C @ np.concatenate([qd, q]) + ss.D @ np.concatenate([h, hd])
    qdd = np.linalg.solve(s.M, s.Kh @ h + s.Bh @ hd - s.B @ qd - s.C @ q)
    assert_allclose(z[:n], q, rtol=1e-14)
    assert_allclose(z[n:2 * n], qd, rtol=1e-14)
    assert_allclose(z[2 * n:], qdd, rtol=1e-9, atol=1e-12 * np.abs(qdd).max())


def test_statespace_transfer_equals_direct_complex_solve():
    """Cz (i w - A)^-1 Bu + Dz with h' = i w h equals (C - w^2 M + i w B)^-1 (Kh + i w Bh)."""
    s = quarter_car()
    ss = to_statespace(s, ["body.z", "w1.z:acc"])
    for f in (0.3, 1.1, 5.0, 11.9, 40.0):
        w = 2 * np.pi * f
        G = ss.C @ np.linalg.solve(1j * w * np.eye(4) - ss.A, ss.B) + ss.D
        Gh = G[:, :1] + 1j * w * G[:, 1:]
        Hq = np.linalg.solve(s.C - w**2 * s.M + 1j * w * s.B, s.Kh + 1j * w * s.Bh)
        assert_allclose(Gh[0], Hq[0], rtol=1e-10)
        assert_allclose(Gh[1], -(w**2) * Hq[1], rtol=1e-10)


def test_statespace_poles_match_the_paper_L():
    s = quarter_car()
    ss = to_statespace(s)
    sf = state_form(s)
    assert_allclose(np.sort_complex(np.linalg.eigvals(ss.A)),
                    np.sort_complex(np.linalg.eigvals(-sf.L)), rtol=1e-12)


def test_channel_objects_as_outputs():
    """A duck-typed channel: suspension travel z_body - z_wheel and tire force cg (h - z_w)."""
    s = quarter_car()
    travel = SimpleNamespace(name="w1:travel", Cq=np.array([1.0, -1.0]), Cv=np.zeros(2),
                             Ca=np.zeros(2), Dh=np.zeros(1), Dhd=np.zeros(1))
    tire = SimpleNamespace(name="w1:tire_force", Cq=np.array([0.0, -2.0e5]), Cv=np.zeros(2),
                           Ca=np.zeros(2), Dh=np.array([2.0e5]), Dhd=np.zeros(1))
    out = output_map(s, [travel, "body.z", tire])
    assert out.names == ("w1:travel", "body.z", "w1:tire_force")
    assert out.units == ("", "m", "")
    assert_allclose(out.Cq, [[1, -1], [1, 0], [0, -2e5]])
    ss = to_statespace(s, [travel, tire])
    x = np.array([0.1, 0.2, 0.03, -0.01])  # [q'; q]
    u = np.array([0.02, 0.5])
    assert_allclose(ss.C @ x + ss.D @ u, [0.04, 2e5 * (0.02 + 0.01)], rtol=1e-14)


@pytest.mark.parametrize(("bad", "match"), [
    ("body.x", "channel 'body.x': unknown"),
    ("body.z:jerk", "quantity of a coordinate must be one of disp, vel, acc"),
    ([], "outputs: must name at least one output"),
    ([3.0], "outputs: expected a channel name or a channel"),
])
def test_bad_output_names(bad, match):
    with pytest.raises(InputError, match=match):
        to_statespace(quarter_car(), bad)


def test_named_channels_from_channels_module():
    """Wheel travel and tire force by name agree with the hand-written maps above."""
    s = quarter_car()
    out = output_map(s, ["w1:travel", "w1:tire_force", "body.z:disp"])
    assert out.units == ("m", "N", "m")
    # travel z_w - z_body (compression positive), tire force c_g (h - z_w) + k_g (h' - z_w')
    assert_allclose(out.Cq, [[-1, 1], [0, -2e5], [1, 0]])
    assert_allclose(out.Cv, [[0, 0], [0, -50.0], [0, 0]])
    assert_allclose(out.Dh, [[0], [2e5], [0]])
    assert_allclose(out.Dhd, [[0], [50.0], [0]])


def test_channel_with_wrong_shape():
    ch = SimpleNamespace(name="x", Cq=np.ones(3), Cv=np.zeros(2), Ca=np.zeros(2),
                         Dh=np.zeros(1), Dhd=np.zeros(1))
    with pytest.raises(InputError, match=r"channel Cq must have shape \(1, 2\), got \(1, 3\)"):
        output_map(quarter_car(), ch)


def test_singular_mass_matrix():
    s = quarter_car()
    bad = LinearSystem(M=np.zeros((2, 2)), B=s.B, C=s.C, Kh=s.Kh, Bh=s.Bh, dof=s.dof,
                       inputs=s.inputs, n=0, p=1, m=1)
    with pytest.raises(InputError, match="invertible"):
        state_form(bad)


@given(random_systems(), st.integers(0, 2**32 - 1))
def test_rate_free_form_is_eq3_shifted_by_Ghd_h(s, seed):
    """x = y - Ghd h: the same motion with h' gone from the input, A = -L itself.

    For any state y and any h, h': y' of eq. (3) equals x' + Ghd h' with
    x' = A x + E h; the poles are those of eq. (3).
    """
    rng = np.random.default_rng(seed)
    sf = state_form(s)
    form = sf.rate_free()
    assert np.array_equal(form.A, sf.A) and np.array_equal(form.shift, sf.Ghd)
    y = rng.normal(size=2 * s.n_dof)
    h, hd = rng.normal(size=len(s.inputs)), rng.normal(size=len(s.inputs))
    x = y - form.shift @ h
    ydot = sf.rhs(y, h, hd)
    assert_allclose(form.A @ x + form.E @ h + form.shift @ hd, ydot, rtol=1e-9,
                    atol=1e-9 * np.abs(ydot).max())
    # E by hand: [M^-1 (Kh - B M^-1 Bh); M^-1 Bh]
    mbh = np.linalg.solve(s.M, s.Bh)
    E = np.vstack([np.linalg.solve(s.M, s.Kh - s.B @ mbh), mbh])
    assert_allclose(form.E, E, rtol=1e-9, atol=1e-12 * np.abs(E).max())
    assert form.n_dof == s.n_dof


def test_poles_are_the_eigenvalues_of_minus_L():
    """Quarter car: the characteristic polynomial det(M s² + B s + C) has the poles as roots."""
    s = quarter_car()
    poles = state_form(s).poles
    assert poles.shape == (4,)
    for lam in poles:
        d = np.linalg.det(s.M * lam**2 + s.B * lam + s.C)
        scale = np.linalg.det(s.M) * abs(lam) ** 4
        assert abs(d) < 1e-9 * scale
    assert np.all(poles.real < 0)


def test_statespace_carries_the_names_and_python_control_gets_the_same_system():
    """scipy's StateSpace gets the names as attributes; python-control keeps them itself."""
    from ridecomfort.derive.assembly import assemble
    from ridecomfort.dynamics.statespace import to_control
    from ridecomfort.examples import load_example

    car = load_example("car")
    s = assemble(car)
    outputs = ["body.z:acc", "w1L:tire_force", "body@x=1.2,y=0.4:acc"]
    ss = to_statespace(s, outputs)
    sf = state_form(s)
    assert ss.state_names == sf.states and ss.input_names == sf.input_names
    assert ss.output_names == tuple(outputs)
    control = pytest.importorskip("control")
    cs = to_control(s, outputs)
    assert isinstance(cs, control.StateSpace) and cs.name == "two-axle car"
    for a, b in ((cs.A, ss.A), (cs.B, ss.B), (cs.C, ss.C), (cs.D, ss.D)):
        assert_allclose(np.asarray(a), b, rtol=0, atol=0)
    # python-control reserves "." for subsystems: written "_" there, nothing else changes
    assert cs.state_labels == [n.replace(".", "_") for n in sf.states]
    assert cs.input_labels[:5] == ["h1L", "h1R", "h2L", "h2R", "h1L:rate"]
    assert cs.output_labels == ["body_z:acc", "w1L:tire_force", "body@x=1_2,y=0_4:acc"]
    # the same frequency response as the direct solve, through python-control's own evaluation
    w = 2 * np.pi * 3.0
    G = np.asarray(cs(1j * w))
    Hq = np.linalg.solve(s.C - w**2 * s.M + 1j * w * s.B, s.Kh + 1j * w * s.Bh)
    k = list(s.dof).index("body.z")
    assert_allclose(G[0, :4] + 1j * w * G[0, 4:], -(w**2) * Hq[k], rtol=1e-9)


def test_to_control_without_python_control(monkeypatch):
    import sys

    from ridecomfort.dynamics.statespace import to_control

    monkeypatch.setitem(sys.modules, "control", None)
    with pytest.raises(InputError, match="needs python-control"):
        to_control(quarter_car())
