"""humanoid_balance.optimize.TwoFootConicWrenchQp (clarabel, exact cones,
5.14.2/5.14.3) and humanoid_balance.distribution.JointTorqueWd (5.10.6,
(5.129)-(5.134))."""

import numpy as np
import pytest

from humanoid_balance import contact as ct
from humanoid_balance import distribution as ds
from humanoid_balance import optimize as op
from humanoid_balance import wholebody as wb

M, G = 7.0, 9.81


@pytest.fixture
def feet(flat_feet):
    return flat_feet(0.5)


def test_conic_agrees_with_dense_on_the_pyramid_and_is_never_worse_with_the_cone(feet):
    rng = np.random.default_rng(5)
    dense = op.TwoFootWrenchQp()
    pyramid = op.TwoFootConicWrenchQp(exact_cone=False, tolerance=1e-9)
    cone = op.TwoFootConicWrenchQp(tolerance=1e-9)
    for _ in range(20):
        body = np.array([*(3.0 * rng.standard_normal(2)), M * G, *(0.2 * rng.standard_normal(3))])
        r = [0.0, 0.01 * rng.standard_normal(), 0.279]
        d = dense.solve(feet, body, r)
        p = pyramid.solve(feet, body, r)
        c = cone.solve(feet, body, r)
        assert d.status == p.status == c.status == "solved"
        assert p.objective == pytest.approx(d.objective, rel=1e-5, abs=1e-9)
        np.testing.assert_allclose(p.wrenches, d.wrenches, atol=1e-3)
        assert c.objective <= d.objective * (1 + 1e-6) + 1e-9
        np.testing.assert_allclose(c.body_wrench_error, 0.0, atol=1e-5)
        assert c.active_inequalities == 0


def test_exact_cone_admits_a_diagonal_push_the_pyramid_relaxes(feet):
    # mu = 0.5: 0.45 M g along the diagonal fits the cone, not the inscribed
    # 4-facet pyramid (|f_x|, |f_y| <= mu f_n / sqrt(2) ~ 0.354 f_n each).
    push = 0.45 * M * G / np.sqrt(2.0)
    body = np.array([push, push, M * G, 0.0, 0.0, 0.0])
    r = [0.0, 0.0, 0.0]  # about the ground: no moment from the push
    assert op.TwoFootConicWrenchQp().solve(feet, body, r).status == "solved"
    d = op.TwoFootWrenchQp().solve(feet, body, r)
    assert d.status == "relaxed"
    # The relaxed objective is the true value of (5.181): positive.
    assert d.objective > 0.0


def test_relaxed_objectives_include_the_constant_of_5_181(feet):
    body = np.array([2.0 * M * G, 0.0, M * G, 0.0, 0.0, 0.0])  # 4 x beyond friction
    r = [0.0, 0.0, 0.279]
    sd = np.full(6, 1e3)
    for solver in (op.TwoFootWrenchQp(), op.TwoFootConicWrenchQp(exact_cone=False, tolerance=1e-9)):
        s = solver.solve(feet, body, r)
        assert s.status == "relaxed"
        w = s.wrenches
        c_cw = 1e-3 * (w[:, :3] ** 2).sum() + 11.0 * (w[:, 3:5] ** 2).sum() + (w[:, 5] ** 2).sum()
        c_sd = (sd * s.body_wrench_error**2).sum()
        assert s.objective == pytest.approx(c_cw + c_sd, rel=1e-6)


def test_conic_argument_errors(feet):
    with pytest.raises(ValueError, match="relaxation"):
        op.TwoFootConicWrenchQp(relaxation="sometimes")
    with pytest.raises(ValueError, match="conic"):
        op.TwoFootConicWrenchQp(tolerance=-1.0)
    with pytest.raises(ValueError, match="body_wrench: expected shape"):
        op.TwoFootConicWrenchQp().solve(feet, [0, 0, 1], [0, 0, 0])


@pytest.fixture(scope="module")
def robot():
    import humanoid_balance as hb

    return hb.Robot.hoap2()


@pytest.mark.parametrize("weight", ["diagonal", "gauss"])
def test_joint_torque_wd_satisfies_the_dynamics_at_rest(robot, weight):
    q = robot.hoap2_nominal_q()
    v = np.zeros(robot.nv)
    _, feet = wb.hoap2_feet(robot, q)
    jt = ds.JointTorqueWd(robot, list(wb.HOAP2_SOLE_FRAMES))
    out = jt.solve(q, v, v, feet, weight=weight)
    assert out.tau.shape == (robot.nv - 6,)
    assert out.wrenches.shape == (2, 6)
    # M qdd + h = S^T tau + J_c^T F with qdd = 0: rnea(q, 0, 0).
    rnea = robot.rnea(q, v, v)
    jac = np.vstack([robot.frame_jacobian(q, f) for f in wb.HOAP2_SOLE_FRAMES])
    jtf = jac.T @ out.wrenches.ravel()
    np.testing.assert_allclose(jtf[:6], rnea[:6], atol=1e-6)
    np.testing.assert_allclose(out.tau + jtf[6:], rnea[6:], atol=1e-6)
    # The wrenches carry the weight and are recovered from the torque.
    assert out.wrenches[:, 2].sum() == pytest.approx(robot.total_mass * G, rel=1e-9)
    np.testing.assert_allclose(out.recovered, out.wrenches, atol=1e-6)
    assert out.dynamics_residual < 1e-8


def test_joint_torque_wd_errors(robot):
    q = robot.hoap2_nominal_q()
    v = np.zeros(robot.nv)
    _, feet = wb.hoap2_feet(robot, q)
    jt = ds.JointTorqueWd(robot, list(wb.HOAP2_SOLE_FRAMES))
    with pytest.raises(ValueError, match="weight"):
        jt.solve(q, v, v, feet, weight="uniform")
    with pytest.raises(ValueError, match="contacts: expected 2"):
        jt.solve(q, v, v, ct.ContactSet(feet.contacts[:1]))
    with pytest.raises(ValueError, match="contact_frames"):
        ds.JointTorqueWd(robot, [])
    with pytest.raises(ValueError, match="frame"):
        ds.JointTorqueWd(robot, ["no_such_frame"])
