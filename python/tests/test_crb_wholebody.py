"""CRB tracking (5.103)-(5.108) and the controller of Fig. 5.25 (5.128)."""

import math

import numpy as np
import pytest

import humanoid_balance as hb
from humanoid_balance import stabilizers as sb
from humanoid_balance import wholebody as wb


@pytest.fixture(scope="module")
def robot() -> hb.Robot:
    return hb.Robot.hoap2()


# --- CrbTracking ------------------------------------------------------------------


def test_crb_defaults_are_the_examples_of_5_10_4():
    c = sb.CrbTracking()
    s = c.settings
    assert s["k_x"] == 300.0 and s["z_vrp"] == 0.279 and s["mass"] == 7.0 and s["g"] == 9.81
    assert s["angular"] == sb.AngularLaw.damping(50.0)
    assert c.omega == pytest.approx(math.sqrt(9.81 / 0.279))
    np.testing.assert_allclose(c.gravity_wrench, [0, 0, 7.0 * 9.81, 0, 0, 0])
    assert type(c)(**s).settings == s


def test_crb_at_rest_needs_exactly_the_gravity_wrench_5_108():
    c = sb.CrbTracking()
    r = np.array([0.01, -0.02, 0.279])
    out = c.step(r, np.zeros(3), r, np.zeros(3), np.zeros(3))
    np.testing.assert_allclose(out.r_x, r)
    np.testing.assert_allclose(out.body_wrench_ref, [0, 0, 7.0 * 9.81, 0, 0, 0], atol=1e-12)


def test_crb_dcm_law_5_107_and_damping():
    c = sb.CrbTracking(k_x=300.0, angular=sb.AngularLaw.damping(2.0))
    w = c.omega
    r_c, rd_c = np.array([0.0, 0.0, 0.279]), np.array([0.05, 0.0, 0.0])
    r_des, rd_des = np.array([0.001, 0.0, 0.279]), np.array([0.002, 0.0, 0.0])
    om = np.array([0.1, -0.2, 0.3])
    out = c.step(r_c, rd_c, r_des, rd_des, om)
    r_x = r_c + rd_c / w  # (5.63)
    np.testing.assert_allclose(out.r_x, r_x)
    vd = w * (rd_des + 300.0 * (r_des - r_x) - rd_c)  # (5.107)
    np.testing.assert_allclose(out.vdot_c_ref, vd)
    np.testing.assert_allclose(out.momentum_rate_ref, np.r_[7.0 * vd, -2.0 * om])
    np.testing.assert_allclose(out.body_wrench_ref, out.momentum_rate_ref + c.gravity_wrench)
    np.testing.assert_array_equal(out.omegadot_b_ref, 0.0)


def test_crb_pd_law_5_106_uses_orientation_error_and_inertia():
    c = sb.CrbTracking(angular=sb.AngularLaw.pd(10.0, 25.0))
    # A small rotation about z: e_o is the rotation vector.
    a = 0.01
    rz = np.array([[math.cos(a), -math.sin(a), 0], [math.sin(a), math.cos(a), 0], [0, 0, 1]])
    e_o = sb.orientation_error(rz, np.eye(3))
    np.testing.assert_allclose(e_o, [0, 0, a], rtol=1e-4)
    inertia = np.diag([0.1, 0.2, 0.3])
    om = np.array([0.0, 0.0, 0.5])
    z = np.zeros(3)
    out = c.step(z, z, z, z, om, e_o=e_o, locked_inertia=inertia)
    wd = 10.0 * (z - om) + 25.0 * e_o
    np.testing.assert_allclose(out.omegadot_b_ref, wd)
    np.testing.assert_allclose(out.momentum_rate_ref[3:], inertia @ wd)


def test_crb_rejects_bad_settings_and_inputs():
    with pytest.raises(ValueError, match="d_omega"):
        sb.CrbTracking(angular=sb.AngularLaw.damping(-1.0))
    with pytest.raises(ValueError, match="k_x"):
        sb.CrbTracking(k_x=0.0)
    z = np.zeros(3)
    with pytest.raises(ValueError, match="r_c: value is not finite"):
        sb.CrbTracking().step([math.nan, 0, 0], z, z, z, z)
    with pytest.raises(ValueError, match="r_des"):
        sb.orientation_error(np.eye(2), np.eye(3))
    law = sb.AngularLaw.pd(1.0, 2.0)
    assert law.kind == "pd" and law.gains == {"k_omega": 1.0, "k_o": 2.0}
    assert repr(law) == "AngularLaw.pd(1.0, 2.0)" and law != sb.AngularLaw.damping(1.0)


# --- SimpleBalanceController and ConstrainedDynamics -------------------------------


def test_controller_torque_balances_gravity_at_the_nominal_stance(robot):
    q = robot.hoap2_nominal_q()
    v = np.zeros(robot.nv)
    ctrl, feet = wb.hoap2_feet(robot, q)
    out = ctrl.step(q, v, feet, robot.com(q))
    assert out.tau.shape == (robot.nv - 6,)
    # At rest the body wrench is the gravity wrench with the model's mass (5.108).
    np.testing.assert_allclose(out.crb.body_wrench_ref, [0, 0, robot.total_mass * 9.81, 0, 0, 0], atol=1e-9)
    np.testing.assert_allclose(ctrl.gravity_wrench, out.crb.body_wrench_ref, atol=1e-9)
    # Symmetric stance: each sole carries half the weight.
    np.testing.assert_allclose(out.distribution.shares, [0.5, 0.5], atol=1e-9)
    np.testing.assert_allclose(out.wrenches[:, 2], 0.5 * robot.total_mass * 9.81, rtol=1e-9)
    # rnea(q, 0, 0) = S^T tau + J_c^T F: the base rows are carried by the
    # distributed contact wrenches, the joint rows by tau + J_cB^T F.
    g = robot.rnea(q, v, v)
    jtf = ctrl.jacobians().T @ out.wrenches.ravel()
    np.testing.assert_allclose(jtf[:6], g[:6], atol=1e-6)
    np.testing.assert_allclose(out.tau + jtf[6:], g[6:], atol=1e-9)
    # The terms of (5.128): no damping at rest.
    np.testing.assert_allclose(out.gravity_torque, g[6:], atol=1e-12)
    np.testing.assert_allclose(out.tau, out.gravity_torque + out.contact_torque + out.damping_torque)
    np.testing.assert_array_equal(out.damping_torque, 0.0)


def test_controller_output_builds_its_arrays_once(robot):
    # The output object holds its distribution and arrays: every access
    # returns the same (read-only) objects instead of building new ones.
    q = robot.hoap2_nominal_q()
    ctrl, feet = wb.hoap2_feet(robot, q)
    out = ctrl.step(q, np.zeros(robot.nv), feet, robot.com(q))
    assert out.distribution is out.distribution
    assert out.wrenches is out.wrenches
    assert out.wrenches is out.distribution.wrenches
    for name in ("tau", "gravity_torque", "contact_torque", "damping_torque"):
        a = getattr(out, name)
        assert a is getattr(out, name), name
        assert not a.flags.writeable, name
    with pytest.raises(ValueError):
        out.wrenches[0, 0] = 1.0


def test_constrained_dynamics_holds_the_robot_still_under_the_controller(robot):
    # With the controller's torque the constrained dynamics has the static
    # solution a = 0 and its contact wrenches are the distributed ones.
    q = robot.hoap2_nominal_q()
    v = np.zeros(robot.nv)
    ctrl, feet = wb.hoap2_feet(robot, q)
    out = ctrl.step(q, v, feet, robot.com(q))
    cd = wb.ConstrainedDynamics(robot, wb.HOAP2_SOLE_FRAMES)
    a, w = cd.solve(q, v, out.tau, feet)
    np.testing.assert_allclose(a, 0.0, atol=1e-8)
    np.testing.assert_allclose(w, out.wrenches, atol=1e-8)
    # Zero torque: the robot accelerates (it would collapse).
    a0, _ = cd.solve(q, v, np.zeros(robot.nv - 6), feet)
    assert np.abs(a0).max() > 1.0
    np.testing.assert_allclose(cd.jacobians(), ctrl.jacobians())


def test_controller_pushes_the_dcm_back_and_damps_joints(robot):
    q = robot.hoap2_nominal_q()
    ctrl, feet = wb.hoap2_feet(robot, q, angular=sb.AngularLaw.damping(1.0))
    v = np.zeros(robot.nv)
    v[0] = 0.05  # base moving forward: the DCM is ahead of the desired one
    v[6:] = 0.1
    com = robot.com(q)
    out = ctrl.step(q, v, feet, com)
    assert out.crb.r_x[0] > com[0]
    # (5.107): the reference CoM acceleration points back, the net force too.
    assert out.crb.vdot_c_ref[0] < 0 and out.crb.body_wrench_ref[0] < 0
    assert np.abs(out.damping_torque).max() > 0
    np.testing.assert_allclose(out.tau, out.gravity_torque + out.contact_torque + out.damping_torque)


def test_controller_argument_errors(robot):
    q = robot.hoap2_nominal_q()
    ctrl, feet = wb.hoap2_feet(robot, q)
    with pytest.raises(ValueError, match="unknown frame"):
        wb.SimpleBalanceController(robot, ["no_such_frame"])
    with pytest.raises(ValueError, match="1 to 4 frames"):
        wb.SimpleBalanceController(robot, [])
    with pytest.raises(ValueError, match="joint_damping"):
        wb.SimpleBalanceController(robot, ["l_sole"], joint_damping=-1.0)
    with pytest.raises(ValueError, match=r"q: expected shape \(32,\)"):
        ctrl.step(q[:-1], np.zeros(robot.nv), feet, robot.com(q))
    one = hb.contact.ContactSet(feet.contacts[:1])
    with pytest.raises(ValueError, match="expected 2 contacts"):
        ctrl.step(q, np.zeros(robot.nv), one, robot.com(q))
    feet.set_active(0, False)
    feet.set_active(1, False)
    with pytest.raises((ValueError, hb.BalanceError)):
        ctrl.step(q, np.zeros(robot.nv), feet, robot.com(q))
    assert ctrl.crb_settings["angular"] == sb.AngularLaw.pd(50.0, 0.0)
    assert ctrl.contact_frames == [robot.frame_names.index("l_sole"), robot.frame_names.index("r_sole")]
