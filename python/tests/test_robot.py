"""humanoid_balance.Robot: the rigid-body model, checked against identities."""

import math
import os
from pathlib import Path

import numpy as np
import pytest

from humanoid_balance import BalanceError, Robot

# A planar double pendulum hanging from a fixed base: link 1 (1 kg, 0.5 m,
# CoM at its middle), link 2 (2 kg, 0.4 m); joints about y.
URDF = """<?xml version="1.0"?>
<robot name="double_pendulum">
  <link name="base"/>
  <link name="link1">
    <inertial><origin xyz="0 0 -0.25"/><mass value="1.0"/>
      <inertia ixx="0.03" ixy="0" ixz="0" iyy="0.03" iyz="0" izz="0.001"/></inertial>
  </link>
  <link name="link2">
    <inertial><origin xyz="0 0 -0.2"/><mass value="2.0"/>
      <inertia ixx="0.04" ixy="0" ixz="0" iyy="0.04" iyz="0" izz="0.002"/></inertial>
  </link>
  <link name="tip"/>
  <joint name="joint1" type="revolute">
    <parent link="base"/><child link="link1"/><origin xyz="0 0 0"/><axis xyz="0 1 0"/>
    <limit lower="-3" upper="3" effort="10" velocity="5"/>
  </joint>
  <joint name="joint2" type="revolute">
    <parent link="link1"/><child link="link2"/><origin xyz="0 0 -0.5"/><axis xyz="0 1 0"/>
    <limit lower="-3" upper="3" effort="10" velocity="5"/>
  </joint>
  <joint name="tip_joint" type="fixed">
    <parent link="link2"/><child link="tip"/><origin xyz="0 0 -0.4"/>
  </joint>
</robot>
"""


@pytest.fixture
def pendulum() -> Robot:
    return Robot.from_urdf_string(URDF, floating_base=False)


@pytest.fixture
def floating() -> Robot:
    return Robot.from_urdf_string(URDF, floating_base=True)


def test_dimensions_names_and_limits(pendulum, floating):
    assert (pendulum.nq, pendulum.nv) == (2, 2)
    assert pendulum.joint_names == ["joint1", "joint2"]
    assert set(pendulum.frame_names) >= {"base", "link1", "link2", "tip"}
    assert pendulum.total_mass == pytest.approx(3.0)
    np.testing.assert_allclose(pendulum.gravity, [0.0, 0.0, -9.81])
    np.testing.assert_allclose(pendulum.upper_position_limit, [3.0, 3.0])
    np.testing.assert_allclose(pendulum.effort_limit, [10.0, 10.0])
    assert not pendulum.has_floating_base
    assert (floating.nq, floating.nv) == (9, 8) and floating.has_floating_base
    q = floating.neutral()
    np.testing.assert_allclose(q[3:7], [0, 0, 0, 1])  # quaternion (x, y, z, w)
    assert "nq=9" in repr(floating)


def test_com_and_frame_placement(pendulum):
    q = np.zeros(2)
    # CoM of (1 kg at z=-0.25) and (2 kg at z=-0.7): -1.65/3 = -0.55 m.
    np.testing.assert_allclose(pendulum.com(q), [0.0, 0.0, -0.55], atol=1e-12)
    T = pendulum.frame_placement(q, "tip")
    np.testing.assert_allclose(T[:3, 3], [0.0, 0.0, -0.9], atol=1e-12)
    np.testing.assert_allclose(T[3], [0, 0, 0, 1])
    # Rotating joint 1 by +90 deg about y swings the tip to x = -0.9.
    T = pendulum.frame_placement([math.pi / 2, 0.0], "tip")
    np.testing.assert_allclose(T[:3, 3], [-0.9, 0.0, 0.0], atol=1e-12)
    np.testing.assert_allclose(T[:3, :3] @ T[:3, :3].T, np.eye(3), atol=1e-12)
    idx = pendulum.frame_names.index("tip")
    np.testing.assert_allclose(pendulum.frame_placement(q, idx), pendulum.frame_placement(q, "tip"))


def test_dynamics_identities(pendulum):
    rng = np.random.default_rng(1)
    q, v, a = rng.normal(size=2), rng.normal(size=2), rng.normal(size=2)
    M = pendulum.mass_matrix(q)
    np.testing.assert_allclose(M, M.T, atol=1e-12)
    assert np.all(np.linalg.eigvalsh(M) > 0)
    h = pendulum.nonlinear_effects(q, v)
    np.testing.assert_allclose(pendulum.rnea(q, v, a), M @ a + h, atol=1e-10)
    np.testing.assert_allclose(pendulum.rnea(q, np.zeros(2), np.zeros(2)), pendulum.gravity_torques(q), atol=1e-12)
    tau = pendulum.rnea(q, v, a)
    np.testing.assert_allclose(pendulum.forward_dynamics(q, v, tau), a, atol=1e-9)
    assert pendulum.kinetic_energy(q, v) == pytest.approx(0.5 * v @ M @ v, rel=1e-12)


def test_jacobians_match_finite_differences(pendulum):
    rng = np.random.default_rng(2)
    q, v = rng.normal(size=2), rng.normal(size=2)
    eps = 1e-6
    Jc = pendulum.com_jacobian(q)
    fd = (pendulum.com(q + eps * v) - pendulum.com(q - eps * v)) / (2 * eps)
    np.testing.assert_allclose(Jc @ v, fd, atol=1e-8)
    np.testing.assert_allclose(pendulum.com_velocity(q, v), Jc @ v, atol=1e-12)
    J = pendulum.frame_jacobian(q, "tip")
    assert J.shape == (6, 2)
    p = lambda qq: pendulum.frame_placement(qq, "tip")[:3, 3]  # noqa: E731
    np.testing.assert_allclose(J[:3] @ v, (p(q + eps * v) - p(q - eps * v)) / (2 * eps), atol=1e-8)
    np.testing.assert_allclose(J[3:] @ v, [0.0, v.sum(), 0.0], atol=1e-12)  # both axes are y
    np.testing.assert_allclose(pendulum.frame_velocity(q, v, "tip"), J @ v, atol=1e-12)
    Jl = pendulum.frame_jacobian(q, "tip", reference="local")
    R = pendulum.frame_placement(q, "tip")[:3, :3]
    np.testing.assert_allclose(Jl[:3], R.T @ J[:3], atol=1e-12)
    # J_dot v by finite differences of J along the motion.
    Jdot_v = (pendulum.frame_jacobian(q + eps * v, "tip") - pendulum.frame_jacobian(q - eps * v, "tip")) / (2 * eps) @ v
    np.testing.assert_allclose(pendulum.frame_jdot_v(q, v, "tip"), Jdot_v, atol=1e-6)


def test_centroidal_momentum(floating):
    rng = np.random.default_rng(3)
    q = floating.integrate(floating.neutral(), rng.normal(size=floating.nv), 0.3)
    v = rng.normal(size=floating.nv)
    A = floating.centroidal_momentum_matrix(q)
    assert A.shape == (6, floating.nv)
    c = floating.centroidal_dynamics(q, v)
    np.testing.assert_allclose(c["momentum"], A @ v, atol=1e-10)
    # Linear momentum = M * CoM velocity.
    np.testing.assert_allclose(c["momentum"][:3], 3.0 * floating.com_velocity(q, v), atol=1e-10)
    assert c["mass"] == pytest.approx(3.0)
    I_c, H_c, J_w = floating.coupling_inertia(q)
    assert H_c.shape == (3, 2) and J_w.shape == (3, 2)
    np.testing.assert_allclose(I_c @ J_w, H_c, atol=1e-10)
    # Gravity compensation of a floating base: the base wrench carries M g.
    # The base force is in the base frame: its norm is M g.
    g = floating.rnea(q, np.zeros(8), np.zeros(8))
    assert np.linalg.norm(g[:3]) == pytest.approx(3.0 * 9.81, rel=1e-12)


def test_integrate_and_difference_are_inverse(floating):
    rng = np.random.default_rng(4)
    q0 = floating.neutral()
    dv = rng.normal(size=floating.nv)
    q1 = floating.integrate(q0, dv, 0.5)
    assert np.linalg.norm(q1[3:7]) == pytest.approx(1.0)
    np.testing.assert_allclose(floating.difference(q0, q1), 0.5 * dv, atol=1e-10)


def test_bad_input(pendulum, tmp_path):
    with pytest.raises(ValueError, match=r"q: expected shape \(2,\), got \(3,\)"):
        pendulum.com([0.0, 0.0, 0.0])
    with pytest.raises(ValueError, match="q: value is not finite"):
        pendulum.mass_matrix([math.nan, 0.0])
    with pytest.raises(ValueError, match=r"a: expected shape \(2,\)"):
        pendulum.rnea([0, 0], [0, 0], [0])
    with pytest.raises(ValueError, match='frame: unknown frame "hand"'):
        pendulum.frame_placement([0, 0], "hand")
    with pytest.raises(ValueError, match="frame: index 99 out of range"):
        pendulum.frame_jacobian([0, 0], 99)
    with pytest.raises(ValueError, match="reference"):
        pendulum.frame_jacobian([0, 0], "tip", reference="global")
    with pytest.raises(ValueError, match="malformed URDF"):
        Robot.from_urdf_string("<robot", floating_base=False)
    with pytest.raises(OSError):
        Robot.from_urdf(tmp_path / "missing.urdf")
    p = tmp_path / "p.urdf"
    p.write_text(URDF)
    assert Robot.from_urdf(p, False).nv == 2


def test_massless_chain_forward_dynamics_is_singular():
    urdf = URDF.replace('<mass value="2.0"/>', '<mass value="0.0"/>').replace(
        'ixx="0.04" ixy="0" ixz="0" iyy="0.04" iyz="0" izz="0.002"', 'ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"'
    )
    r = Robot.from_urdf_string(urdf, floating_base=False)
    with pytest.raises(BalanceError) as info:
        r.forward_dynamics([0.0, 0.0], [0.0, 0.0], [0.0, 0.0])
    assert info.value.kind == "singular"


def _robots_dir():
    env = os.environ.get("BALANCE_TEST_ROBOTS")
    if env:
        return Path(env)
    default = Path.home() / ".cache/humanoid-balance/example-robot-data/cmeel.prefix/share/example-robot-data/robots"
    return default if default.is_dir() else None


def test_unitree_g1_from_example_robot_data():
    d = _robots_dir()
    path = d / "g1_description/urdf/g1_29dof_rev_1_0.urdf" if d else None
    if path is None or not path.exists():
        pytest.skip("example-robot-data not available (scripts/fetch-test-robots)")
    r = Robot.from_urdf(path)
    assert (r.nq, r.nv) == (36, 35) and len(r.joint_names) == 29
    q = r.neutral()
    v = np.zeros(r.nv)
    g = r.rnea(q, v, v)
    assert g[2] == pytest.approx(r.total_mass * 9.81, rel=1e-12)
    M = r.mass_matrix(q)
    assert M.shape == (35, 35) and np.all(np.linalg.eigvalsh(M) > 0)
    assert M[0, 0] == pytest.approx(r.total_mass)


def test_matches_pinocchio_on_the_unitree_g1():
    # Cross-check against an independent implementation (scripts/test
    # installs PyPI `pin`); skipped when it or the URDF is unavailable.
    pin = pytest.importorskip("pinocchio")
    d = _robots_dir()
    path = d / "g1_description/urdf/g1_29dof_rev_1_0.urdf" if d else None
    if path is None or not path.exists():
        pytest.skip("example-robot-data not available (scripts/fetch-test-robots)")
    m = pin.buildModelFromUrdf(str(path), pin.JointModelFreeFlyer())
    data = m.createData()
    r = Robot.from_urdf(path)
    assert list(m.names)[2:] == r.joint_names
    rng = np.random.default_rng(5)
    for _ in range(3):
        q = pin.randomConfiguration(m, -np.ones(m.nq), np.ones(m.nq))
        v, a = rng.normal(size=m.nv), rng.normal(size=m.nv)
        np.testing.assert_allclose(r.rnea(q, v, a), pin.rnea(m, data, q, v, a), atol=1e-9)
        M = pin.crba(m, data, q)
        M = np.triu(M) + np.triu(M, 1).T
        np.testing.assert_allclose(r.mass_matrix(q), M, atol=1e-10)
        np.testing.assert_allclose(r.com(q), pin.centerOfMass(m, data, q), atol=1e-12)
        np.testing.assert_allclose(r.centroidal_momentum_matrix(q), pin.computeCentroidalMap(m, data, q), atol=1e-10)
        fid = m.getFrameId("left_ankle_roll_link")
        pin.framesForwardKinematics(m, data, q)
        J = pin.computeFrameJacobian(m, data, q, fid, pin.LOCAL_WORLD_ALIGNED)
        np.testing.assert_allclose(r.frame_jacobian(q, "left_ankle_roll_link"), J, atol=1e-12)
        np.testing.assert_allclose(r.frame_placement(q, "left_ankle_roll_link"), data.oMf[fid].homogeneous, atol=1e-12)


def test_bundled_hoap2_matches_data_set_5_17():
    r = Robot.hoap2()
    assert (r.nq, r.nv) == (32, 31) and r.total_mass == pytest.approx(7.0)
    q = r.hoap2_nominal_q()
    com = r.com(q)
    sole = r.frame_placement(q, "r_sole")[:3, 3]
    assert com[2] - sole[2] == pytest.approx(0.279, abs=1e-6)  # (5.17)
    ankle = r.frame_placement(q, "r_ankle")[:3, 3]
    assert ankle[2] - sole[2] == pytest.approx(0.040, abs=1e-9)
    with pytest.raises(ValueError):
        Robot.from_urdf_string(URDF, floating_base=False).hoap2_nominal_q()


def test_hoap2_data_set_is_the_chapters_5_17():
    d = Robot.hoap2_data_set()
    # (5.17): z_g = 0.279 m, l_f = 0.096 m; 5.10.4: the foot about the ankle
    # (x_max, x_min, y_max, y_min) and M = 7 kg; Fig. 5.13: m_c^max = 2 N m.
    assert (d["z_g"], d["l_f"], d["mass"], d["g"], d["moment_max"]) == (0.279, 0.096, 7.0, 9.81, 2.0)
    assert d["foot"] == (0.058, -0.040, 0.0315, -0.0315)
    # omega = sqrt(g / z_g) = 5.9297 1/s, computed (the printed 5.94 is a
    # rounding slip, docs/errata.md); x_RW^max = m_c^max / (M g) (5.62).
    assert d["omega"] == pytest.approx(math.sqrt(9.81 / 0.279), rel=1e-15)
    assert d["omega"] == pytest.approx(5.9297, abs=1e-4)
    assert d["x_rw_max"] == pytest.approx(2.0 / (7.0 * 9.81), rel=1e-15)
    # The same robot as Robot.hoap2(): its mass and nominal CoM height.
    r = Robot.hoap2()
    assert r.total_mass == pytest.approx(d["mass"], abs=1e-12)
    assert r.com(r.hoap2_nominal_q())[2] == pytest.approx(d["z_g"], abs=1e-6)


def test_triangle_inequality_error_names_the_remedy(tmp_path):
    # Principal moments (0.01, 0.01, 0.05): I1 + I2 < I3, as Romeo's
    # RShoulderYawLink (romeo_small.urdf of example-robot-data) has.
    bad = URDF.replace('iyy="0.03" iyz="0" izz="0.001"', 'iyy="0.01" iyz="0" izz="0.05"').replace(
        'ixx="0.03"', 'ixx="0.01"', 1
    )
    with pytest.raises(ValueError, match=r"link1.*triangle inequality.*check_triangle_inequality=False"):
        Robot.from_urdf_string(bad, floating_base=False)
    assert Robot.from_urdf_string(bad, floating_base=False, check_triangle_inequality=False).nv == 2
    d = _robots_dir()
    romeo = d / "romeo_description/urdf/romeo_small.urdf" if d else None
    if romeo is not None and romeo.exists():
        with pytest.raises(ValueError, match="check_triangle_inequality=False"):
            Robot.from_urdf(romeo)
        assert Robot.from_urdf(romeo, check_triangle_inequality=False).nv > 30
