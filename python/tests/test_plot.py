"""humanoid_balance.plot: numeric phase-plane helpers and matplotlib drawing."""

import math

import numpy as np
import pytest

from humanoid_balance import GRAVITY, ConvexPolygon
from humanoid_balance import plot as hp

# Data set (5.17): z_g = 0.279 m, l_f = 0.096 m; omega = sqrt(g/z_g) = 5.9297 1/s
# (the text prints 5.94; see docs/errata.md).
Z_G, L_F = 0.279, 0.096
OMEGA = math.sqrt(GRAVITY / Z_G)


def gains(q1, q2, omega=OMEGA):
    # Best CoM-ZMP regulator gains from normalized poles, (5.28) with the
    # consistent reading u = -k1 x - k2 v (docs/errata.md).
    return -(q1 * q2 + 1.0), (q1 + q2) / omega


def test_omega_of_data_set_5_17():
    assert OMEGA == pytest.approx(5.9297, abs=1e-4)


def test_vector_field_is_lip_5_15():
    dx, dv = hp.lip_vector_field(OMEGA, [0.01, 0.02], [0.1, -0.1], x_p=0.005)
    np.testing.assert_allclose(dx, [0.1, -0.1])
    np.testing.assert_allclose(dv, OMEGA**2 * (np.array([0.01, 0.02]) - 0.005))


def test_flow_solves_the_vector_field_and_xcom_diverges_like_5_8():
    t = np.linspace(0.0, 0.5, 501)
    x, v = hp.lip_flow(OMEGA, 0.01, 0.02, t, x_p=0.003)
    assert x[0] == pytest.approx(0.01) and v[0] == pytest.approx(0.02)
    # Finite differences reproduce (5.15).
    dt = t[1] - t[0]
    np.testing.assert_allclose(np.gradient(x, dt)[1:-1], v[1:-1], rtol=1e-4)
    np.testing.assert_allclose(np.gradient(v, dt)[1:-1], OMEGA**2 * (x - 0.003)[1:-1], rtol=1e-4)
    # xCoM (5.3) obeys (5.8): x_ex - x_p grows as exp(omega t).
    xex = x + v / OMEGA
    np.testing.assert_allclose(xex - 0.003, (0.01 + 0.02 / OMEGA - 0.003) * np.exp(OMEGA * t), rtol=1e-12)


def test_state_on_the_strip_boundary_converges_to_the_boundary_cop():
    # (5.1)/(5.48): with x_ex = l_f and the CoP at l_f the gCoM comes to rest at l_f.
    lo, hi = hp.stability_strip_bounds(OMEGA, L_F, np.array([0.0]))
    t = np.array([0.5, 1.0, 2.0])
    x, v = hp.lip_flow(OMEGA, 0.0, float(hi[0]), t, x_p=L_F)
    # Only the stable mode (5.6) remains: x_g - l_f = -l_f exp(-omega t).
    # (5.16) gets it as the difference of two terms of size l_f cosh(omega
    # t) ~ 1e4 l_f at t = 2 s, so the rounding floor is ~10 eps l_f cosh.
    floor = 10 * np.finfo(float).eps * L_F * np.cosh(OMEGA * t)
    np.testing.assert_allclose(x - L_F, -L_F * np.exp(-OMEGA * t), rtol=1e-6, atol=floor.max())
    np.testing.assert_allclose(v, OMEGA * L_F * np.exp(-OMEGA * t), rtol=1e-6, atol=OMEGA * floor.max())
    assert lo[0] == pytest.approx(-OMEGA * L_F)


def test_poles_minus_one_q_give_overlapping_regions():
    # Section 5.4.2: poles (-1, q) <=> k2 = k1/omega: the constrained-control
    # lines (5.31) are parallel to the strip (5.30) and nested inside it.
    k1, k2 = gains(-1.0, -0.2)
    assert k2 == pytest.approx(k1 / OMEGA)
    xs = np.linspace(-0.2, 0.2, 9)
    lo, hi = hp.stability_strip_bounds(OMEGA, L_F, xs)
    a, b = hp.constrained_control_bounds(k1, k2, L_F, xs)
    inner_lo, inner_hi = np.minimum(a, b), np.maximum(a, b)
    width = inner_hi - inner_lo
    np.testing.assert_allclose(width, width[0])  # parallel
    assert np.all(inner_lo > lo) and np.all(inner_hi < hi)  # nested


def test_poles_minus_02_minus_02_give_intersecting_regions():
    # Fig. 5.9, left: (q1, q2) = (-0.2, -0.2): the lines cross the strip.
    # The u = -l_f line has slope -k1/k2 = -2.6 omega, not -omega, and meets
    # the front boundary x_ex = l_f at x_g = -1.4 l_f / 0.64 = -2.1875 l_f.
    k1, k2 = gains(-0.2, -0.2)
    xs = np.linspace(-3 * L_F, 3 * L_F, 601)
    lo, hi = hp.stability_strip_bounds(OMEGA, L_F, xs)
    a, _ = hp.constrained_control_bounds(k1, k2, L_F, xs)
    assert -k1 / k2 == pytest.approx(-2.6 * OMEGA)
    crossing = xs[np.argmin(np.abs(a - hi))]
    assert crossing == pytest.approx(-2.1875 * L_F, abs=xs[1] - xs[0])
    assert np.any(a > hi) and np.any(a < hi)


def test_constrained_control_lines_are_u_equal_to_bounds():
    k1, k2 = gains(-1.0, -0.5)
    xs = np.array([-0.05, 0.0, 0.05])
    a, b = hp.constrained_control_bounds(k1, k2, L_F, xs)
    np.testing.assert_allclose(-k1 * xs - k2 * a, -L_F)
    np.testing.assert_allclose(-k1 * xs - k2 * b, L_F)


def test_numeric_helpers_reject_bad_input():
    with pytest.raises(ValueError, match="omega: must be finite and > 0"):
        hp.lip_vector_field(0.0, 0.0, 0.0)
    with pytest.raises(ValueError, match="x: value is not finite"):
        hp.stability_strip_bounds(OMEGA, L_F, [np.nan])
    with pytest.raises(ValueError, match="l_f: must be finite and > 0"):
        hp.stability_strip_bounds(OMEGA, -1.0, [0.0])
    with pytest.raises(ValueError, match="k2: must be nonzero"):
        hp.constrained_control_bounds(1.0, 0.0, L_F, [0.0])


@pytest.fixture
def ax():
    mpl = pytest.importorskip("matplotlib")
    mpl.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots()
    yield ax
    plt.close(fig)


def test_phase_portrait_draws_all_layers(ax):
    t = np.linspace(0, 0.3, 50)
    traj = np.stack(hp.lip_flow(OMEGA, 0.02, 0.0, t), axis=1)
    out = hp.phase_portrait(OMEGA, L_F, gains=gains(-1.0, -0.2), trajectories=[traj, (traj[:, 0], -traj[:, 1])], ax=ax)
    assert out is ax
    labels = [h.get_label() for h in ax.get_legend_handles_labels()[0]]
    assert "dynamic stability region (5.2)" in labels
    assert "constrained control (5.31)" in labels
    assert ax.get_xlim() == pytest.approx((-2 * L_F, 2 * L_F))
    # 2 strip edges + 2 control lines + 2 trajectories + 2 start markers.
    assert len(ax.lines) == 8


def test_quiver_flow_field_and_polygon(ax):
    hp.plot_flow_field(ax, omega=OMEGA, x_lim=(-0.1, 0.1), v_lim=(-1, 1), kind="quiver", n=5)
    foot = ConvexPolygon.rectangle(-0.040, 0.058, -0.0315, 0.0315)
    hp.plot_polygon(ax, foot)
    line = ax.lines[-1]
    assert len(line.get_xdata()) == 5  # closed outline
    hp.plot_polygon(ax, foot.vertices, fill=True)
    with pytest.raises(ValueError, match="kind:"):
        hp.plot_flow_field(ax, omega=OMEGA, x_lim=(-1, 1), v_lim=(-1, 1), kind="bad")
    with pytest.raises(ValueError, match=r"trajectories\[0\]: expected shape"):
        hp.plot_trajectories(ax, [np.zeros((3, 3))])


def test_plot_run_draws_a_simulator_log(ax):
    from humanoid_balance import sim

    r = sim.run_scenario("icp-lip1d", options=sim.DemoOptions(duration=1.0))
    hp.plot_run(r, bos=(-L_F, L_F), ax=ax)
    assert len(ax.lines) == 6
    with pytest.raises(ValueError, match="axis"):
        hp.plot_run(r.log, axis=2, ax=ax)
