"""MOA sets and regulator (section 5.7), vertical force law (5.80), pole placement."""

import math

import numpy as np
import pytest

import humanoid_balance as hb
from humanoid_balance import BalanceError
from humanoid_balance import linear as ln
from humanoid_balance import stability as st
from humanoid_balance import stabilizers as sb

OMEGA = math.sqrt(hb.GRAVITY / 0.279)


# --- pole placement ---------------------------------------------------------------


def test_lip_regulator_gains_from_chapter_formula():
    k1, k2 = ln.lip_regulator_gains(OMEGA, [-1.0, -0.2])
    assert (k1, k2) == pytest.approx((-1.2, -1.2 / OMEGA))
    # One gain API: the best CoM-ZMP regulator reports the same gains.
    assert sb.BestComZmp(poles=[-1.0, -0.2]).gains == pytest.approx((k1, k2))
    # Conjugate pair q = -1 +- 0.5 i: q1 q2 = 1.25, q1 + q2 = -2.
    assert ln.lip_regulator_gains(OMEGA, [complex(-1, 0.5), complex(-1, -0.5)]) == pytest.approx((-2.25, -2 / OMEGA))
    with pytest.raises(ValueError):
        ln.lip_regulator_gains(OMEGA, [complex(-1, 0.5), complex(-1, 0.7)])  # not conjugate


def test_ackermann_places_the_poles():
    A, B = st.lip_state_space(OMEGA)
    K = ln.ackermann2(A, B, [-2.0, -3.0])
    assert K.shape == (2,)
    np.testing.assert_allclose(np.sort(np.linalg.eigvals(A - np.outer(B, K)).real), [-3.0, -2.0], atol=1e-9)
    A3, B3 = sb.grf_lag_model(OMEGA, 0.05)
    p = [complex(-4, 2), complex(-4, -2), -20.0]
    K3 = ln.ackermann3(A3, B3, p)
    ev = np.linalg.eigvals(A3 - np.outer(B3, K3))
    np.testing.assert_allclose(sorted(ev, key=lambda z: (z.real, z.imag)), sorted(p, key=lambda z: (complex(z).real, complex(z).imag)), atol=1e-8)
    with pytest.raises(BalanceError, match="singular") as info:
        ln.ackermann2(np.eye(2), [1.0, 1.0], [-1.0, -2.0])  # uncontrollable
    assert info.value.kind == "singular"


def test_polynomials_and_eigenvalues():
    assert ln.monic_poly2([-1.0, -2.0]) == pytest.approx((3.0, 2.0))
    assert ln.monic_poly3([-1.0, -2.0, -3.0]) == pytest.approx((6.0, 11.0, 6.0))
    a = np.array([[0.0, 1.0], [-2.0, -3.0]])
    assert ln.char_poly2(a) == pytest.approx((3.0, 2.0))
    assert sorted(z.real for z in ln.eigenvalues2(a)) == pytest.approx([-2.0, -1.0])
    a3 = np.diag([1.0, 2.0, 3.0])
    assert ln.char_poly3(a3) == pytest.approx((-6.0, 11.0, -6.0))
    assert sorted(z.real for z in ln.eigenvalues3(a3)) == pytest.approx([1.0, 2.0, 3.0])
    r = ln.quadratic_roots(0.0, 1.0)
    assert {complex(round(z.real, 12), round(z.imag, 12)) for z in r} == {1j, -1j}
    assert sorted(z.real for z in ln.cubic_roots(-6.0, 11.0, -6.0)) == pytest.approx([1.0, 2.0, 3.0])
    with pytest.raises(ValueError, match=r"a: expected shape \(2, 2\), got \(3, 3\)"):
        ln.char_poly2(np.eye(3))


def test_discretization_euler_and_zoh_5_16():
    A, B = st.lip_state_space(OMEGA)
    dt = 0.005
    Ae, Be = ln.discretize(A, B, dt)
    np.testing.assert_allclose(Ae, np.eye(2) + dt * A)
    np.testing.assert_allclose(Be, dt * B.reshape(2, 1))
    Az, Bz = ln.discretize(A, B, dt, method="zoh")
    # ZOH equals the closed form (5.16).
    c, s = math.cosh(OMEGA * dt), math.sinh(OMEGA * dt)
    np.testing.assert_allclose(Az, [[c, s / OMEGA], [OMEGA * s, c]], rtol=1e-12)
    np.testing.assert_allclose(Bz[:, 0], [1 - c, -OMEGA * s], rtol=1e-10)
    np.testing.assert_allclose(ln.expm(A * dt), Az, rtol=1e-12)
    with pytest.raises(ValueError, match="method"):
        ln.discretize(A, B, dt, method="tustin")


# --- MOA (5.7, 5.81) ----------------------------------------------------------------


def test_moa_of_best_regulator_gains_is_the_xcom_strip(foot):
    # ERRATA: with the best-regulator gains (poles (-1, q)) as K, the output
    # sees only the xCoM mode: O_inf is an unbounded strip, two rows per axis,
    # each proportional to (1, 1/omega) on its axis.
    kp, kd = ln.lip_regulator_gains(OMEGA, [-1.0, -0.2])
    K = st.planar_gain_matrix(kp, kd, kp, kd)
    moa = st.planar_lip_moa([], OMEGA, 0.005, K, foot)
    assert len(moa) == 4
    for row in moa.S:
        axis = row[:2] if np.any(row[:2]) else row[2:]
        assert axis[1] / axis[0] == pytest.approx(1 / OMEGA, rel=1e-9)
    # Unbounded: a direction of the stable mode (x_ex = 0) stays inside forever.
    assert moa.ray_extent([1.0, -OMEGA, 0.0, 0.0]) == math.inf


def test_moa_regulator_default_set_is_bounded_and_invariant():
    reg = sb.MoaRegulator()
    assert reg.omega == pytest.approx(OMEGA)
    s = reg.set
    assert len(s) > 4 and s.S.shape == (len(s), 4) and s.a.shape == (len(s),)
    assert all(math.isfinite(s.ray_extent(d)) for d in np.eye(4))  # bounded
    # Positive invariance: admissible states stay admissible under dA, and
    # their ZMP stays in the BoS at every step.
    x = np.array([0.002, 0.0, -0.001, 0.01])
    assert reg.is_admissible(x)
    foot = reg.settings["bos"]
    for _ in range(300):
        out = reg.step(x)
        assert out.admissible and not out.saturated and foot.contains(out.zmp)
        x = reg.closed_loop @ x
    fast = reg.step([0.01, 0.3, 0.0, 0.0])
    assert not fast.admissible and fast.margin < 0.0 and fast.saturated
    np.testing.assert_allclose(reg.gain_matrix[0, 2:], 0.0)


def test_moa_set_from_closed_loop_matches_regulator():
    reg = sb.MoaRegulator()
    s = st.MoaSet.from_closed_loop(reg.closed_loop, reg.gain_matrix, reg.settings["bos"])
    assert len(s) == len(reg.set)
    x = np.array([0.003, -0.01, 0.002, 0.02])
    assert s.margin(x) == pytest.approx(reg.margin(x))
    assert s.contains(x) == reg.is_admissible(x)


def _worst_violation(prefix, tail, K, foot, x0, steps=2000):
    """Largest BoS violation (m) of the ZMP u_k = -K x_k along the closed
    loop (5.81) x_{k+1} = dA_k x_k from x0 (dA_k = prefix[k], then tail)."""
    x = np.asarray(x0, dtype=float)
    worst = -math.inf
    for k in range(steps):
        worst = max(worst, -foot.signed_distance(-K @ x))
        x = (prefix[k] if k < len(prefix) else tail) @ x
    return worst


def test_moa_time_varying_prefix_guarantees_the_bos_5_7(foot):
    # 5.7: with omega(t) known in advance (here the CoM accelerating upward
    # for 10 steps, zdd = 2 m/s^2), an initial state in O_inf keeps the ZMP
    # u_k = -K x_k in the BoS at every future step t_1, t_2, ...; a state
    # outside violates it at some step.
    reg = sb.MoaRegulator()
    K = reg.gain_matrix
    w_up = st.lip_omega(0.279, 2.0)
    omegas = [w_up] * 10
    s = st.planar_lip_moa(omegas, OMEGA, 0.005, K, foot)
    prefix = [st.planar_lip_closed_loop(w_up, 0.005, K)] * 10
    tail = st.planar_lip_closed_loop(OMEGA, 0.005, K)
    rng = np.random.default_rng(7)
    for d in rng.uniform(-1, 1, size=(20, 4)) * [1, 5, 1, 5]:
        t = s.ray_extent(d)
        assert math.isfinite(t)
        assert _worst_violation(prefix, tail, K, foot, t * d) <= 1e-12
        assert _worst_violation(prefix, tail, K, foot, 0.5 * t * d) <= 1e-12
        assert _worst_violation(prefix, tail, K, foot, 1.01 * t * d) > 0.0
    # The prefix rows constrain the ZMP during the acceleration (steps < 10),
    # and the set differs from the time-invariant one.
    assert min(s.row_steps) == 0
    assert len(s) != len(reg.set) or not np.allclose(s.S, reg.set.S)


def test_moa_errors(foot):
    reg = sb.MoaRegulator()
    K = reg.gain_matrix
    unstable = np.eye(4) * 1.01
    with pytest.raises(ValueError):
        st.MoaSet.from_closed_loop(unstable, K, foot)
    with pytest.raises(BalanceError) as info:
        st.planar_lip_moa([], OMEGA, 0.005, K, foot, max_iterations=1)
    assert info.value.kind == "not_converged"
    with pytest.raises(ValueError, match=r"k: expected shape \(2, 4\)"):
        st.planar_lip_moa([], OMEGA, 0.005, np.zeros((4, 2)), foot)


def test_one_axis_moa_has_half_the_rows_and_the_same_guarantee(foot):
    # A rectangular BoS decouples the axes (5.7): the planar O_inf is the
    # product of the per-axis sets, so the x-axis set has the x rows only.
    k = ln.lip_regulator_gains(OMEGA, [-2.0, -3.0])
    planar = st.planar_lip_moa([], OMEGA, 0.005, st.planar_gain_matrix(*k, *k), foot)
    x_axis = st.lip_moa([], OMEGA, 0.005, k, (-0.040, 0.058))
    y_axis = st.lip_moa([], OMEGA, 0.005, k, (-0.0315, 0.0315))
    assert x_axis.n_states == 2 and planar.n_states == 4
    assert len(x_axis) + len(y_axis) == len(planar)
    states = np.random.default_rng(3).uniform(-1, 1, size=(500, 4)) * [0.05, 0.3, 0.05, 0.3]
    both = x_axis.contains(states[:, :2]) & y_axis.contains(states[:, 2:])
    np.testing.assert_array_equal(both, planar.contains(states))
    assert both.any() and not both.all()
    np.testing.assert_allclose(
        st.lip_closed_loop(OMEGA, 0.005, k), st.planar_lip_closed_loop(OMEGA, 0.005, st.planar_gain_matrix(*k, *k))[:2, :2]
    )


def test_moa_capacity_is_sized_to_the_set(foot):
    # Poles (-0.2, -0.2) (Fig. 5.9 A's intersecting regulator) at the default
    # dt = 5 ms need more rows than the former fixed 256: 867 in the planar
    # form, about half of it per axis.
    k = ln.lip_regulator_gains(OMEGA, [-0.2, -0.2])
    x_axis = st.lip_moa([], OMEGA, 0.005, k, (-0.040, 0.058))
    assert 256 < len(x_axis) <= x_axis.capacity == 512
    small = st.lip_moa([], OMEGA, 0.005, ln.lip_regulator_gains(OMEGA, [-1.0, -0.2]), (-0.040, 0.058))
    assert len(small) == 2 and small.capacity == 64
    assert st.MAX_MOA_ROWS == 4096


def test_discrete_pole_placement_places_the_sampled_poles():
    dt = 0.005
    for method in ("euler", "zoh"):
        kp, kd = ln.lip_discrete_gains(OMEGA, dt, [-2.0, -3.0], method=method)
        A, B = st.lip_state_space(OMEGA)
        Ad, Bd = ln.discretize(A, B, dt, method=method)
        z = np.linalg.eigvals(Ad - Bd @ np.array([[kp, kd]]))
        np.testing.assert_allclose(np.sort(z.real), np.sort(np.exp(OMEGA * dt * np.array([-3.0, -2.0]))), rtol=1e-10)
        np.testing.assert_allclose(st.lip_closed_loop(OMEGA, dt, (kp, kd), method=method), Ad - Bd @ np.array([[kp, kd]]))
    # As dt -> 0 the discrete design tends to the continuous one (5.4.3).
    fine = ln.lip_discrete_gains(OMEGA, 1e-6, [-2.0, -3.0], method="zoh")
    assert fine == pytest.approx(ln.lip_regulator_gains(OMEGA, [-2.0, -3.0]), rel=1e-4)


def test_moa_helpers():
    assert st.lip_omega(0.279, 0.0) == pytest.approx(5.9297, abs=1e-4)
    A, B = st.planar_lip_state_space(OMEGA)
    assert A.shape == (4, 4) and B.shape == (4, 2)
    K = st.planar_gain_matrix(1.0, 2.0, 3.0, 4.0)
    np.testing.assert_array_equal(K, [[1, 2, 0, 0], [0, 0, 3, 4]])
    dA = st.planar_lip_closed_loop(OMEGA, 0.005, K)
    Ad, Bd = ln.discretize(A, B, 0.005)
    np.testing.assert_allclose(dA, Ad - Bd @ K)
    assert st.is_schur_stable(0.5 * np.eye(3)) and not st.is_schur_stable(np.eye(2))
    assert sb.MoaRegulator(discretization="zoh").settings["discretization"] == "zoh"
    with pytest.raises(ValueError, match="discretization"):
        sb.MoaRegulator(discretization="rk4")


def test_vertical_force_law_5_80():
    law = sb.VerticalForceLaw()
    f = law.force(0.279, 0.0, 0.279, 0.0, 0.0)
    assert f.force == pytest.approx(7.0 * 9.81) and not f.saturated
    f = law.force(0.28, 0.01, 0.279, 0.0, 0.5)
    assert f.force == pytest.approx(7.0 * (0.5 + 9.81) + 700.0 * (-0.001) + 140.0 * (-0.01))
    pull = law.force(0.279, 0.0, 0.279, 0.0, -20.0)
    assert pull.saturated and pull.force == 0.0 and pull.force_unlimited < 0
    with pytest.raises(ValueError, match="k_pv"):
        sb.VerticalForceLaw(k_pv=0.0)


def test_lp_maximize_outcomes_and_certificates():
    S = np.array([[1.0, 0.0], [0.0, 1.0], [1.0, 1.0]])
    a = np.array([1.0, 2.0, 2.5])
    r = ln.lp_maximize(S, a, [1.0, 1.0])
    assert r["status"] == "optimal" and r["value"] == pytest.approx(2.5)
    y = r["dual"]
    assert np.all(y >= -1e-12)
    np.testing.assert_allclose(S.T @ y, [1.0, 1.0], atol=1e-10)  # S^T y = c
    assert a @ y == pytest.approx(2.5)  # strong duality
    r = ln.lp_maximize(S[:2], a[:2], [-1.0, 0.0])
    assert r["status"] == "unbounded" and r["ray"] @ [-1.0, 0.0] > 0
    r = ln.lp_maximize(np.array([[1.0], [-1.0]]), np.array([-1.0, -1.0]), [1.0])  # x <= -1, x >= 1
    assert r["status"] == "infeasible"
    f = r["farkas"]
    assert np.all(f >= -1e-12) and np.array([-1.0, -1.0]) @ f < 0
    with pytest.raises(ValueError, match=r"a: expected shape \(3,\)"):
        ln.lp_maximize(S, a[:2], [1.0, 1.0])
    with pytest.raises(ValueError, match="S: value is not finite"):
        ln.lp_maximize(np.full((3, 2), np.nan), a, [1.0, 1.0])
