"""ICP (5.49)-(5.57), DCM (5.63)-(5.79), LRWP/CMP (5.58)-(5.62), (5.101)-(5.102)."""

import math

import numpy as np
import pytest

import humanoid_balance as hb
from humanoid_balance import ConvexPolygon
from humanoid_balance import stability as st
from humanoid_balance import stabilizers as sb

OMEGA = math.sqrt(hb.GRAVITY / 0.279)  # data set (5.17)


# --- ICP -------------------------------------------------------------------


def test_icp1d_defaults_are_data_set_5_17():
    s = sb.Icp1d()
    assert s.settings["omega"] == pytest.approx(5.9297, abs=1e-4)
    assert (s.settings["x_min"], s.settings["x_max"]) == (-0.096, 0.096)
    assert s.b == pytest.approx(math.exp(OMEGA * s.settings["dt"]))
    # ERRATA: the stabilizing gain on x_ex is b/(b-1) > 0 (not b/(1-b)).
    assert s.feedback_gain == pytest.approx(s.b / (s.b - 1.0)) and s.feedback_gain > 0


def test_icp1d_cop_brings_the_xcom_to_the_desired_cp_after_dt():
    # (5.51): holding u for dT moves the xCoM (5.50) exactly onto x_ex^des.
    dt = 0.15
    s = sb.Icp1d(dt=dt)
    for x_ex, des in [(0.01, 0.0), (-0.02, 0.005), (0.03, 0.03)]:
        out = s.step(x_ex, des)
        assert not out.saturated and out.x_p_ref == out.x_p_unlimited
        assert st.xcom_closed_form(x_ex, out.x_p_ref, OMEGA, dt) == pytest.approx(des, abs=1e-15)


def test_icp1d_limiter_and_step_from_com():
    s = sb.Icp1d()
    out = s.step(0.09, 0.0)
    assert out.saturated and out.x_p_ref == 0.096 and out.x_p_unlimited > 0.096
    a = s.step_from_com(0.01, 0.05, 0.0)
    b = s.step(st.xcom(0.01, 0.05, OMEGA), 0.0)
    assert a.x_p_ref == pytest.approx(b.x_p_ref, rel=1e-15)
    assert a._asdict() == pytest.approx(b._asdict())
    assert "Icp1dOutput(x_p_ref=" in repr(a)


def test_icp1d_closed_loop_converges_on_the_lip():
    # Sampled loop on the exact LIP solution (5.16): CoP held for 10 ms.
    s = sb.Icp1d(dt=0.1)
    x, v, h = 0.0, 0.3, 0.01
    for _ in range(300):
        u = s.step(st.xcom(x, v, OMEGA), 0.0).x_p_ref
        x, v = st.lip_closed_form(x, v, u, OMEGA, h)
    assert abs(x) < 1e-4 and abs(v) < 1e-3


def test_icp_closed_loop_eigenvalues_5_53():
    dt = 0.1
    lam = sb.icp_closed_loop_eigenvalues(OMEGA, dt)
    b = math.exp(OMEGA * dt)
    np.testing.assert_allclose(lam, [-OMEGA, OMEGA / (1 - b)])
    assert np.all(lam < 0)
    A = sb.icp_closed_loop_matrix(OMEGA, dt)
    assert A.shape == (2, 2)
    np.testing.assert_allclose(A, [[-OMEGA, OMEGA], [0.0, OMEGA / (1 - b)]])
    np.testing.assert_allclose(sorted(np.linalg.eigvals(A).real), sorted(lam))
    np.testing.assert_allclose(sb.icp_closed_loop_input(OMEGA, dt), [0.0, -OMEGA / (1 - b)])


def test_icp_lag_eigenvalues_match_matrix_and_dt_cr_5_54():
    t_p = 0.05  # omega T_p = 0.296 < 1
    dt_cr = sb.icp_critical_step_time(OMEGA, t_p)
    w = OMEGA * t_p
    assert dt_cr == pytest.approx(2 / OMEGA * math.log((1 + w) / (1 - w)))
    # r = 0 at dT_cr; oscillatory below, real above.
    assert sb.icp_lag_discriminant(OMEGA, dt_cr, t_p) == pytest.approx(0.0, abs=1e-9)
    assert sb.icp_lag_discriminant(OMEGA, 0.5 * dt_cr, t_p) < 0
    assert sb.icp_lag_discriminant(OMEGA, 2.0 * dt_cr, t_p) > 0
    for dt in (0.5 * dt_cr, 2.0 * dt_cr):
        ev = sb.icp_lag_eigenvalues(OMEGA, dt, t_p)
        mine = sorted([ev.lambda1, ev.lambda2, ev.lambda3], key=lambda z: (z.real, z.imag))
        ref = sorted(np.linalg.eigvals(sb.icp_lag_closed_loop_matrix(OMEGA, dt, t_p)), key=lambda z: (z.real, z.imag))
        np.testing.assert_allclose(mine, ref, atol=1e-9)
        assert ev.is_stable()
        assert ev.lambda3 == complex(-OMEGA, 0.0)
    assert sb.icp_lag_eigenvalues(OMEGA, 0.5 * dt_cr, t_p).lambda1.imag > 0


def test_icp_lag_eigenvalue_limits_follow_errata():
    # ERRATA: as dT grows, lambda_1 -> 0 and lambda_2 -> omega - 1/T_p.
    t_p = 0.05
    ev = sb.icp_lag_eigenvalues(OMEGA, 5.0, t_p)
    assert ev.lambda1 == pytest.approx(0.0, abs=1e-9)
    assert ev.lambda2.real == pytest.approx(OMEGA - 1 / t_p, rel=1e-9)


def test_dt_cr_exists_only_for_omega_tp_below_one():
    with pytest.raises(ValueError, match="t_p"):
        sb.icp_critical_step_time(OMEGA, 1.5 / OMEGA)
    assert not sb.icp_lag_eigenvalues(OMEGA, 0.1, 2.0 / OMEGA).is_stable()


def test_icp2d_rectangle_decouples_into_two_icp1d(foot):
    s2 = sb.Icp2d(dt=0.1, bos=foot)
    sx = sb.Icp1d(dt=0.1, x_min=-0.040, x_max=0.058)
    sy = sb.Icp1d(dt=0.1, x_min=-0.0315, x_max=0.0315)
    for r in ([0.01, -0.005], [0.05, 0.02], [-0.05, 0.0]):
        o = s2.step(r, [0.0, 0.0])
        np.testing.assert_allclose(o.r_p_ref, [sx.step(r[0], 0.0).x_p_ref, sy.step(r[1], 0.0).x_p_ref], atol=1e-15)
        assert o.saturated == (sx.step(r[0], 0.0).saturated or sy.step(r[1], 0.0).saturated)
        assert foot.contains(o.r_p_ref)
    o = s2.step_from_com([0.0, 0.0], [0.1, 0.0], [0.0, 0.0])
    assert o.r_p_ref.shape == (2,)


def test_icp2d_default_bos_is_hoap2_foot(foot):
    assert sb.Icp2d().settings["bos"] == foot


def test_stabilizer_settings_round_trip_and_validation():
    for cls in (sb.Icp1d, sb.Icp2d, sb.Dcm, sb.Lrwp1d, sb.Lrwp2d, sb.CmpMomentum):
        s = cls()
        again = cls(**s.settings)
        assert repr(again) == repr(s)
        assert repr(s).startswith(cls.__name__ + "(")
    with pytest.raises(ValueError, match="dt: must be > 0"):
        sb.Icp1d(dt=0.0)
    with pytest.raises(ValueError, match="omega"):
        sb.Icp1d(omega=math.nan)
    with pytest.raises(ValueError, match="k_x"):
        sb.Dcm(k_x=-1.0)
    with pytest.raises(ValueError, match="m_c_max"):
        sb.Lrwp1d(m_c_max=-1.0)
    with pytest.raises(TypeError):
        sb.Icp1d(0.1)  # keyword-only
    with pytest.raises(TypeError):
        sb.Icp1d(bogus=1.0)


def test_stabilizer_step_input_errors(foot):
    with pytest.raises(ValueError, match="x_ex: value is not finite"):
        sb.Icp1d().step(math.nan, 0.0)
    with pytest.raises(ValueError, match=r"r_ex: expected shape \(2,\) or \(\.\.\., 2\), got \(3,\)"):
        sb.Icp2d().step([0.0, 0.0, 0.0], [0.0, 0.0])
    with pytest.raises(ValueError, match="r_ex_des: value is not finite"):
        sb.Icp2d().step([0.0, 0.0], [0.0, math.inf])
    with pytest.raises(ValueError, match=r"rdot_c: expected shape \(3,\)"):
        sb.Dcm().step([0, 0, 0.279], [0, 0], [0, 0, 0.279], [0, 0, 0])


# --- DCM -------------------------------------------------------------------


def test_dcm_at_rest_needs_weight_only():
    s = sb.Dcm()
    r = [0.0, 0.0, 0.279]
    out = s.step(r, [0.0, 0.0, 0.0], r, [0.0, 0.0, 0.0])
    np.testing.assert_allclose(out.f_c_ref, [0.0, 0.0, 7.0 * 9.81], atol=1e-12)
    np.testing.assert_allclose(out.r_ecmp_ref, [0.0, 0.0, 0.0], atol=1e-12)
    assert s.omega == pytest.approx(OMEGA)


def test_dcm_error_dynamics_and_vrp_relation():
    k_x = 4.0
    s = sb.Dcm(k_x=k_x)
    r_c, rdot_c = np.array([0.02, -0.01, 0.28]), np.array([0.1, 0.05, 0.0])
    r_des, rdot_des = np.array([0.0, 0.0, 0.279]), np.array([0.05, 0.0, 0.0])
    o = s.step(r_c, rdot_c, r_des, rdot_des)
    np.testing.assert_allclose(o.r_x, st.dcm(r_c, rdot_c, s.omega))
    np.testing.assert_allclose(o.rdot_x_ref - rdot_des, -k_x * (o.r_x - r_des))  # (5.76)
    np.testing.assert_allclose(s.omega * (o.r_x - o.r_vrp_ref), o.rdot_x_ref)  # (5.72)
    # (5.79) both forms.
    M = 7.0
    np.testing.assert_allclose(o.f_c_ref, M * s.omega * (o.rdot_x_ref - rdot_c) + [0, 0, M * 9.81], atol=1e-10)
    o2 = s.step_from_dcm(r_c, o.r_x, r_des, rdot_des)
    np.testing.assert_allclose(o2.f_c_ref, o.f_c_ref, atol=1e-10)


def test_dcm_closed_loop_matrices_5_78():
    A, B = sb.dcm_closed_loop_matrices(OMEGA, 5.0)
    assert A.shape == (6, 6) and B.shape == (6, 6)
    np.testing.assert_allclose(sorted(np.linalg.eigvals(A).real), [-OMEGA] * 3 + [-5.0] * 3)
    # +k_x E in the lower-left block of B (the text prints -k_x E).
    np.testing.assert_allclose(B[3:, :3], 5.0 * np.eye(3))
    # Equilibrium r_X = r_C = r_X^des: A x + B u = 0.
    x = np.r_[0.1, 0.2, 0.3, 0.1, 0.2, 0.3]
    u = np.r_[0.1, 0.2, 0.3, 0.0, 0.0, 0.0]
    np.testing.assert_allclose(A @ x + B @ u, 0.0, atol=1e-12)


# --- LRWP / CMP --------------------------------------------------------------


def test_lrwp_enlargement_is_moment_over_weight():
    s = sb.Lrwp1d(m_c_max=2.0, mass=7.0)
    x_rw = 2.0 / (7.0 * 9.81)  # m_c^max/(M g), (5.62)
    assert s.x_rw_max == pytest.approx(x_rw)
    assert s.stability_region == pytest.approx((-0.096 - x_rw, 0.096 + x_rw))
    assert s.x_rw_max == pytest.approx(st.x_rw_max(2.0, 7.0))


def test_lrwp1d_uses_the_wheel_beyond_the_bos():
    s = sb.Lrwp1d()
    # Find an xCoM whose CMP demand exceeds the BoS by less than x_RW^max.
    icp = sb.Icp1d(omega=s.settings["omega"], dt=s.settings["dt"])
    x_ex = (0.096 + 0.5 * s.x_rw_max) / icp.feedback_gain
    o = s.step(x_ex, 0.0)
    assert o.cop_saturated and not o.saturated
    assert o.x_p_ref == 0.096
    assert o.x_cmp_ref == pytest.approx(o.x_cmp_des)
    assert o.m_c_ref == pytest.approx((o.x_cmp_des - 0.096) * 7.0 * 9.81)
    assert st.cmp(o.x_p_ref, o.m_c_ref, 7.0) == pytest.approx(o.x_cmp_ref)
    far = s.step(0.2, 0.0)
    assert far.saturated and far.m_c_ref == pytest.approx(2.0)


def test_lrwp2d_and_cmp_helpers(foot):
    s = sb.Lrwp2d(bos=foot)
    o = s.step([0.04, 0.0], [0.0, 0.0])
    assert foot.contains(o.r_p_ref)
    np.testing.assert_allclose(sb.cmp_2d(o.r_p_ref, o.m_t_ref, 7.0), o.r_cmp_ref, atol=1e-15)
    np.testing.assert_allclose(sb.cmp_2d([0, 0], [1.0, 2.0], 1.0, g=10.0), st.cmp_2d([0, 0], [1.0, 2.0], 1.0, g=10.0))
    m = sb.centroidal_moment_2d([0.01, -0.02], 7.0)
    np.testing.assert_allclose(sb.cmp_2d([0.0, 0.0], m, 7.0), [0.01, -0.02], atol=1e-15)
    assert sb.cmp_1d(0.01, 2.0, 7.0) == pytest.approx(st.cmp(0.01, 2.0, 7.0))
    assert sb.lrwp_gcom_acceleration(0.02, 0.01, 5.0) == pytest.approx(0.25)  # (5.58)
    assert sb.lrwp_xcom_rate(0.02, 0.01, 5.0) == pytest.approx(0.05)  # (5.61)


def test_cmp_momentum_reference_5_101_5_102():
    s = sb.CmpMomentum(k_x=2.0)
    z = [0.0, 0.0]
    o = s.step(z, z, z, z, z)
    np.testing.assert_array_equal(o.pdot_t_ref, [0.0, 0.0])
    r_g, rdot_g = np.array([0.01, 0.0]), np.array([0.05, -0.02])
    o = s.step(r_g, rdot_g, z, z, z)
    r_ex = r_g + rdot_g / s.omega
    np.testing.assert_allclose(o.r_ex, r_ex)
    np.testing.assert_allclose(o.r_cmp_ref, r_ex + 2.0 * r_ex)  # (5.102)
    np.testing.assert_allclose(o.pdot_t_ref, 7.0 * s.omega**2 * (r_g - o.r_cmp_ref))  # (5.101)
    np.testing.assert_allclose(o.r_vrp_ref, [*o.r_cmp_ref, 0.279])
    # (5.61) with the CMP at the reference: xCoM error decays at omega k_x.
    assert np.allclose(s.omega * (o.r_ex - o.r_cmp_ref), -s.omega * 2.0 * r_ex)
