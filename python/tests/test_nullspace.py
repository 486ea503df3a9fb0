"""humanoid_balance.wholebody.Pseudoinverse and TaskPriority: the null-space
machinery of (5.86), (5.92), (5.95), (5.97)."""

import numpy as np
import pytest

from humanoid_balance import NotConvergedError, Robot
from humanoid_balance import wholebody as wb


@pytest.mark.parametrize("shape", [(6, 31), (31, 6), (5, 5)])
def test_pseudoinverse_is_numpys_and_the_projector_annihilates(shape):
    rng = np.random.default_rng(3)
    j = rng.uniform(-1.0, 1.0, shape)
    p = wb.Pseudoinverse(*shape)
    p.compute(j)
    assert p.rank == min(shape)
    np.testing.assert_allclose(p.pinv, np.linalg.pinv(j), atol=1e-10)
    np.testing.assert_allclose(np.sort(p.singular_values), np.sort(np.linalg.svd(j, compute_uv=False)), atol=1e-12)
    n = p.null_projector
    np.testing.assert_allclose(j @ n, 0.0, atol=1e-12)
    np.testing.assert_allclose(n @ n, n, atol=1e-12)


def test_damped_inverse_and_rank_deficiency():
    rng = np.random.default_rng(4)
    a = rng.uniform(-1.0, 1.0, (3, 12))
    j = np.vstack([a, rng.uniform(-1.0, 1.0, (2, 3)) @ a])  # rank 3
    p = wb.Pseudoinverse(5, 12)
    p.compute(j)
    assert p.rank == 3
    assert np.trace(p.null_projector) == pytest.approx(9.0, abs=1e-10)
    lam = 0.2
    d = wb.Pseudoinverse(5, 12, damping=lam)
    d.compute(j)
    np.testing.assert_allclose(d.pinv, j.T @ np.linalg.inv(j @ j.T + lam**2 * np.eye(5)), atol=1e-10)
    with pytest.raises(NotConvergedError):
        slow = wb.Pseudoinverse(5, 12, max_sweeps=1)
        slow.compute(rng.uniform(-1.0, 1.0, (5, 12)))
    with pytest.raises(ValueError, match="j"):
        p.compute(np.zeros((4, 12)))
    with pytest.raises(ValueError, match="damping"):
        wb.Pseudoinverse(5, 12, damping=-1.0)


def test_feet_com_and_torso_hierarchy_on_the_bundled_robot():
    """Double stance (both soles held, (5.92)), the CoM (5.93) and the
    orientation of the torso (5.94) on the bundled robot: the soles do not
    move whatever the lower levels ask, and the CoM velocity is the one the
    second level set alone."""
    robot = Robot.hoap2()
    rng = np.random.default_rng(5)
    q = robot.hoap2_nominal_q()
    q[7:] += rng.uniform(-0.2, 0.2, robot.nv - 6)
    feet = np.vstack([robot.frame_jacobian(q, f) for f in ("l_sole", "r_sole")])
    com = robot.com_jacobian(q)
    torso = robot.frame_jacobian(q, robot.frame_names[1])[3:]
    x_com = np.array([0.02, -0.01, 0.0])
    x_torso = np.array([0.0, 0.0, 0.5])
    two = wb.TaskPriority(robot.nv, [12, 3])
    three = wb.TaskPriority(robot.nv, [12, 3, 3])
    q2 = two.solve([(feet, np.zeros(12)), (com, x_com)])
    q3 = three.solve([(feet, np.zeros(12)), (com, x_com), (torso, x_torso)], qdot_u=rng.normal(size=robot.nv))
    np.testing.assert_allclose(feet @ q3, 0.0, atol=1e-10)
    np.testing.assert_allclose(com @ q2, x_com, atol=1e-10)
    np.testing.assert_allclose(com @ q3, x_com, atol=1e-10)
    assert three.rank(0) == 12
    np.testing.assert_allclose(feet @ three.null_projector, 0.0, atol=1e-10)
    with pytest.raises(ValueError, match="one per level"):
        three.solve([(feet, np.zeros(12))])
    with pytest.raises(IndexError):
        three.rank(3)


def _soles_and_momentum(robot, q, v):
    feet = np.vstack([robot.frame_jacobian(q, f) for f in ("l_sole", "r_sole")])
    return feet @ v, (robot.centroidal_momentum_matrix(q) @ v)[3:]


def test_ramv_twist_conserves_or_couples_the_angular_momentum():
    """The torso twist of 5.8.3 in double stance: with (5.98) the centroidal
    angular momentum stays zero, with (5.99) the system turns with the base
    (``omega_C = omega_B``); the soles never move, the CoM follows (5.93)."""
    robot = Robot.hoap2()
    q = robot.hoap2_nominal_q()
    com = robot.com(q)
    w = np.array([0.0, 0.0, 0.5])
    for mode in ("conserve", "rns"):
        ramv = wb.RamV(robot, ["l_sole", "r_sole"], k_base=0.0)
        out = ramv.step(q, com + [0.01, 0.0, 0.0], base_angular_velocity=w, angular=mode)
        soles, l_c = _soles_and_momentum(robot, q, ramv.base_velocity)
        np.testing.assert_allclose(soles, 0.0, atol=1e-10)
        np.testing.assert_allclose(robot.com_jacobian(q) @ ramv.base_velocity, out.com_velocity, atol=1e-10)
        np.testing.assert_allclose(out.com_velocity, [0.1, 0.0, 0.0], atol=1e-9)  # K_pC = 10 1/s
        if mode == "conserve":
            np.testing.assert_allclose(l_c, 0.0, atol=1e-10)
            np.testing.assert_allclose(out.system_angular_velocity, 0.0, atol=1e-10)
        else:
            np.testing.assert_allclose(out.system_angular_velocity, w, atol=1e-10)
            assert np.abs(l_c).max() > 1e-3  # the whole body turns
        assert ramv.joint_velocity.shape == (robot.nv - 6,)


def test_ramv_rolling_foot_and_errors():
    robot = Robot.hoap2()
    q = robot.hoap2_nominal_q()
    ramv = wb.RamV(robot, ["l_sole"], ["r_sole"])
    x = robot.frame_placement(q, "r_sole")
    link = (x[:3, 3], x[:3, :3], np.zeros(6))
    e = np.array([0.0, 0.03, 0.0])
    out = ramv.step(q, robot.com(q), links=[link], angular="rolling_foot", foot_gain=15.0, foot_error=e)
    np.testing.assert_allclose(out.delta_omega, -15.0 * e)
    np.testing.assert_allclose(out.system_angular_velocity - out.base_angular_velocity, -15.0 * e, atol=1e-10)
    with pytest.raises(ValueError, match="one per moving frame"):
        ramv.step(q, robot.com(q))
    with pytest.raises(ValueError, match="angular"):
        ramv.step(q, robot.com(q), links=[link], angular="spin")
    with pytest.raises(ValueError, match="foot_error"):
        ramv.step(q, robot.com(q), links=[link], angular="rolling_foot")


def test_resolved_momentum_meets_the_controlled_components_and_loses_the_twist():
    robot = Robot.hoap2()
    q = robot.hoap2_nominal_q()
    feet = ["l_sole", "r_sole"]
    rm = wb.ResolvedMomentum(robot, feet)
    assert len(rm.legs) == 2 and len(rm.free_joints) == robot.nv - 18
    reference = np.zeros(6 + len(rm.free_joints))
    reference[5] = 0.5  # a base twist about the vertical
    l_ref = np.array([0.02 * robot.total_mass, 0.0, 0.0, 0.0, 0.0, 0.0])
    v = rm.step(q, l_ref, np.zeros((2, 6)), reference)
    soles, _ = _soles_and_momentum(robot, q, v)
    np.testing.assert_allclose(soles, 0.0, atol=1e-10)
    np.testing.assert_allclose(robot.centroidal_momentum_matrix(q) @ v, l_ref, atol=1e-10)
    assert abs(v[5] - 0.5) > 0.1  # the twist is lost (5.8.2)
    relaxed = wb.ResolvedMomentum(robot, feet, controlled=(True, True, True, True, True, False))
    v = relaxed.step(q, l_ref, np.zeros((2, 6)), reference)
    assert abs(v[5] - 0.5) < 1e-3
    with pytest.raises(ValueError, match="foot_twists"):
        rm.step(q, l_ref, np.zeros((1, 6)), reference)
