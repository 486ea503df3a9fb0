"""ZMP-family stabilizers of sections 5.4.1-5.4.5."""

import math

import numpy as np
import pytest

import humanoid_balance as hb
from humanoid_balance import BalanceError
from humanoid_balance import plot as hp
from humanoid_balance import stability as st
from humanoid_balance import stabilizers as sb

OMEGA = math.sqrt(hb.GRAVITY / 0.279)  # data set (5.17)
L_F = 0.096
M, G = 7.0, 9.81


# --- ankle PD (5.14) ------------------------------------------------------------


def test_ankle_pd_torque_and_implied_cop():
    s = sb.AnklePd(k_p=150.0, k_d=20.0)
    o = s.step(0.01, 0.05, M * G)
    assert o.torque == pytest.approx(-20.0 * 0.05 - 150.0 * 0.01)  # (5.14)
    assert o.cop == pytest.approx(-o.torque / (M * G))
    assert not o.cop_outside_bos
    far = s.step(0.05, 0.2, M * G)  # implied CoP beyond l_f: flagged, not saturated
    assert far.cop_outside_bos and far.cop > L_F


def _ankle_pd_final_x(k_p):
    s = sb.AnklePd(k_p=k_p, k_d=20.0, bos_min=-10.0, bos_max=10.0)
    x, v, h = 0.01, 0.0, 1e-3
    for _ in range(3000):
        x_p = s.step(x, v, M * G).cop
        a = OMEGA**2 * (x - x_p)  # LIP (5.5)
        v += h * a
        x += h * v
    return x


def test_ankle_pd_stabilizes_iff_kp_exceeds_weight():
    # With the LIP, (5.14) stabilizes iff k_p > f_z (= M g = 68.7 N m/m).
    assert abs(_ankle_pd_final_x(150.0)) < 1e-4
    # k_p = 50 < M g: the unstable root s = 0.85 1/s grows x_g tenfold in 3 s.
    assert abs(_ankle_pd_final_x(50.0)) > 10 * 0.01


def test_ankle_pd_no_contact_is_a_domain_error():
    with pytest.raises(BalanceError, match="f_z") as info:
        sb.AnklePd().step(0.0, 0.0, 0.0)
    assert info.value.kind == "infeasible"
    with pytest.raises(ValueError, match="k_p"):
        sb.AnklePd(k_p=-1.0)


# --- ZMP manipulation (5.18)-(5.23) -----------------------------------------------


def test_zmp_manipulation_printed_unit_gain_laws():
    s = sb.ZmpManipulation()
    # (5.23) with unit gains: u = 2 x_g + xdot_g - x^des.
    assert s.regulate(0.01, 0.02, 0.005).zmp == pytest.approx(2 * 0.01 + 0.02 - 0.005)
    # (5.22): u = x_g + xdot_g - v^des.
    assert s.track(0.01, 0.05, 0.02).zmp == pytest.approx(0.01 + 0.05 - 0.02)
    sat = s.regulate(0.1, 0.1, 0.0)
    assert sat.saturated and sat.zmp == L_F and sat.zmp_unsaturated > L_F


def test_zmp_manipulation_vertical_law_and_beta_5_21():
    s = sb.ZmpManipulation()
    v = s.vertical(0.279, 0.0, 0.279)
    assert v.f_z == pytest.approx(M * G)  # (5.18) at rest
    assert v.beta == pytest.approx(1.0 / OMEGA**2)  # beta -> beta^des = 1/omega^2
    vert, zmp = s.step(0.01, 0.0, 0.279, 0.0, 0.0, 0.279)
    assert vert.f_z == pytest.approx(M * G) and zmp.zmp == pytest.approx(0.02)
    with pytest.raises(BalanceError, match="f_z"):
        s.vertical(100.0, 0.0, 0.279)  # would need a pulling force


# --- velocity-based ZMP (5.24)-(5.26) ---------------------------------------------


def test_lip_velocity_zmp_law_5_26():
    s = sb.LipVelocityZmp()
    r_g_des, rdot_des, rdd_des = np.array([0.01, 0.0]), np.array([0.1, 0.0]), np.array([0.5, -0.2])
    r_g, r_p = np.array([0.0, 0.005]), np.array([0.002, 0.0])
    o = s.step(r_g_des, rdot_des, rdd_des, r_g, r_p)
    r_p_des = r_g_des - rdd_des / s.omega**2  # (5.11)
    np.testing.assert_allclose(o.r_p_des, r_p_des)
    np.testing.assert_allclose(o.u, rdot_des + 8.0 * (r_g_des - r_g) - 3.0 * (r_p_des - r_p))
    assert not o.saturated


def test_lip_velocity_zmp_iss_conditions():
    with pytest.raises(ValueError, match="k_g"):
        sb.LipVelocityZmp(k_g=(5.0, 8.0))  # k_g must exceed omega = 5.93
    with pytest.raises(ValueError, match="k_p"):
        sb.LipVelocityZmp(k_p=(6.0, 3.0))  # k_p must be below omega
    with pytest.raises(ValueError, match="gamma"):
        sb.LipVelocityZmp(iss_constants=(1.0, 3.0))


def test_lip_velocity_zmp_optional_bos_clamp(foot):
    s = sb.LipVelocityZmp(bos=foot)
    o = s.step([0.0, 0.0], [0.0, 0.0], [-5.0, 0.0], [0.0, 0.0], [0.0, 0.0])
    assert o.saturated and foot.contains(o.r_p_des)


def test_zmp_planner_manipulator_5_22_5_24(foot):
    s = sb.ZmpPlannerManipulator([0.0, 0.0, 0.279], bos=foot, dt=1e-3)
    o = s.step([0.0, 0.0, 0.0], [0.01, 0.0, 0.279], [0.02, 0.0, 0.0])
    np.testing.assert_allclose(o.zmp, [0.01 + 1.0 * 0.02, 0.0])  # tracker (5.22), K_v = 1
    assert not o.saturated
    o = s.step([0.0, 0.0, 0.0], [0.01, 0.0, 0.279], [0.5, 0.0, 0.0])
    assert o.saturated and foot.contains(o.zmp)
    s.reset([0.0, 0.0, 0.279])
    with pytest.raises(BalanceError, match="beta_ref"):
        s.step([0.0, 0.0, 0.0], [0.0, 0.0, -0.1], [0.0, 0.0, 0.0])
    assert s.settings["bos"] == foot


# --- best CoM-ZMP regulator (5.27)-(5.31) -----------------------------------------


def test_best_regulator_gains_and_poles_5_28():
    for q in [(-1.0, -0.2), (-0.2, -0.2), (-2.0, -3.0)]:
        s = sb.BestComZmp(poles=q)
        k1, k2 = s.gains
        assert k1 == pytest.approx(-(q[0] * q[1] + 1.0))
        assert k2 == pytest.approx((q[0] + q[1]) / OMEGA)
        ev = np.sort(np.linalg.eigvals(s.closed_loop_matrix()).real)
        np.testing.assert_allclose(ev, np.sort(np.array(q) * OMEGA), rtol=1e-9)


def test_best_regulator_overlap_condition_fig_5_9():
    # Poles (-1, q): k2 = k1/omega, regions overlap; (-0.2, -0.2): intersect.
    assert sb.BestComZmp(poles=(-1.0, -0.2)).is_overlapping()
    assert not sb.BestComZmp(poles=(-0.2, -0.2)).is_overlapping()
    assert sb.poles_overlap([-1.0, -0.2]) and not sb.poles_overlap([-0.2, -0.2])
    s = sb.BestComZmp(poles=(-1.0, -0.2))
    k1, k2 = s.gains
    assert k2 == pytest.approx(k1 / OMEGA)


def test_best_regulator_lines_match_pure_python_plot_helpers():
    s = sb.BestComZmp(poles=(-0.2, -0.2))
    (s_lo, i_lo), (s_hi, i_hi) = s.stability_boundaries(0.0)
    xs = np.array([-0.05, 0.0, 0.05])
    lo, hi = hp.stability_strip_bounds(OMEGA, L_F, xs)
    np.testing.assert_allclose(s_lo * xs + i_lo, lo)
    np.testing.assert_allclose(s_hi * xs + i_hi, hi)
    k1, k2 = s.gains
    (c_lo, d_lo), (c_hi, d_hi) = s.constrained_control_boundaries(0.0)
    a, b = hp.constrained_control_bounds(k1, k2, L_F, xs)
    np.testing.assert_allclose(c_lo * xs + d_lo, a)  # u = -l_f
    np.testing.assert_allclose(c_hi * xs + d_hi, b)  # u = +l_f


def test_best_regulator_converges_from_inside_the_strip():
    s = sb.BestComZmp()
    x, v, h = 0.03, 0.1, 0.005
    assert s.step(x, v, 0.0).in_stability_region
    for _ in range(2000):
        u = s.step(x, v, 0.0).zmp
        x, v = st.lip_closed_form(x, v, u, OMEGA, h)
    assert abs(x) < 1e-6 and abs(v) < 1e-6
    out = s.step(0.0, 0.7, 0.0)  # xCoM beyond l_f: outside (5.30), saturated
    assert not out.in_stability_region and out.saturated


def test_best_regulator_complex_poles_and_errors():
    s = sb.BestComZmp(poles=[complex(-1, 0.5), complex(-1, -0.5)])
    assert s.gains[0] == pytest.approx(-(1.0 + 0.25 + 1.0))
    with pytest.raises(ValueError, match="poles"):
        sb.BestComZmp(poles=[0.5, -1.0])
    with pytest.raises(ValueError, match="poles: expected 2 poles, got 3"):
        sb.BestComZmp(poles=[-1.0, -2.0, -3.0])


# --- GRF lag (5.32)-(5.34) ----------------------------------------------------------


def test_grf_lag_model_5_34_and_pole_placement():
    t_p = 0.05
    A, B = sb.grf_lag_model(OMEGA, t_p)
    np.testing.assert_allclose(A, [[0, 1, 0], [OMEGA**2, 0, -OMEGA**2], [0, 0, -1 / t_p]])
    np.testing.assert_allclose(B, [0, 0, 1 / t_p])
    poles = [-OMEGA, -0.5 * OMEGA, -1 / t_p]
    s = sb.GrfLagStabilizer(omega=OMEGA, t_p=t_p, poles=poles)
    K = s.gains
    assert K.shape == (3,)
    np.testing.assert_allclose(s.closed_loop_matrix(), A - np.outer(B, K))
    np.testing.assert_allclose(np.sort(np.linalg.eigvals(s.closed_loop_matrix()).real), np.sort(poles), rtol=1e-8)
    o = s.step(0.01, 0.0, 0.0, 0.0, 0.0, 0.0)
    np.testing.assert_allclose(o.error, [-0.01, 0.0, 0.0])
    assert o.u == pytest.approx(K @ o.error)


def test_grf_lag_filter_is_exact_first_order_lag():
    f = sb.GrfLagFilter(0.05, 1e-3)
    assert f.step(1.0) == pytest.approx(1.0 - math.exp(-1e-3 / 0.05))
    for _ in range(49):
        f.step(1.0)
    assert f.output == pytest.approx(1.0 - math.exp(-1.0), rel=1e-12)  # one time constant
    f.reset()
    assert f.output == 0.0
    with pytest.raises(ValueError):
        sb.GrfLagFilter(-1.0, 1e-3)


# --- TPCC (5.35)-(5.44) -------------------------------------------------------------


def test_tpcc_gain_conditions_5_38():
    with pytest.raises(ValueError, match="k"):
        sb.Tpcc(k=5.0)  # K must exceed g
    with pytest.raises(ValueError, match="t_d"):
        sb.Tpcc(t_d=0.0)
    unstable = sb.Tpcc.unchecked(k=5.0)
    assert unstable.settings["k"] == 5.0
    with pytest.raises(ValueError, match="form"):
        sb.Tpcc(form="fancy")


def test_tpcc_first_step_and_reset():
    s = sb.Tpcc(form="simplified", dt=1e-3, k=2 * G, t_d=0.1)
    r_g, r_p = np.array([0.01, -0.005]), np.zeros(2)
    theta = s.theta(r_g, r_p)
    np.testing.assert_allclose(theta, (r_g - r_p) / 0.279)  # (5.35)
    o = s.step(r_g, r_p, [0.0, 0.0])
    # (5.43) at the first sample (theta(t_{k-1}) = theta(t_k)): dt^2 K theta.
    np.testing.assert_allclose(o.delta_zmp, 1e-6 * 2 * G * theta)
    np.testing.assert_allclose(o.zmp_des, o.delta_zmp)
    o2 = s.step(r_g, r_p, [0.0, 0.0])
    assert not np.allclose(o2.delta_com, 0.0) or not np.allclose(o2.zmp_error, 0.0)
    s.reset()
    o3 = s.step(r_g, r_p, [0.0, 0.0])
    np.testing.assert_allclose(o3.delta_zmp, o.delta_zmp)
    assert s.settings["form"] == "simplified"
