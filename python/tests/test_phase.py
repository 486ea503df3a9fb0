"""LIP phase-plane trajectories (5.15) under a law, one or many initial
states per call: final state, batches, the sampled-data and the continuous
loop (5.28)/(5.29), the convergence test (Fig. 5.9)."""

import math

import numpy as np
import pytest

from humanoid_balance import GRAVITY, sim
from humanoid_balance import stabilizers as sb

W = math.sqrt(GRAVITY / 0.279)  # data set (5.17)
L_F = 0.096


def test_python_law_converges_and_open_loop_does_not():
    # The ICP-like law u = 1.5 x_ex converges from inside the strip (5.2).
    tr = sim.lip_phase_trajectory(lambda x, v: 1.5 * (x + v / W), 0.05, 0.0, t_end=5.0)
    assert tr.converged is True and tr.t_exit == math.inf
    assert tr.points.shape == (len(tr.t), 2) and np.allclose(tr.points[0], [0.05, 0.0])
    np.testing.assert_array_equal(tr.points[:, 0], tr.x)
    # The open loop (CoP at the ankle) diverges, x_g = 0.05 cosh(omega t)
    # (5.16), and leaves the 1 m window at acosh(20)/omega = 0.622 s.
    tr = sim.lip_phase_trajectory(lambda x, v: 0.0, 0.05, 0.0, t_end=5.0)
    assert tr.converged is False
    assert tr.t_exit == pytest.approx(math.acosh(20.0) / W, abs=1e-3)
    assert abs(tr.x[-1]) > 1.0  # the last point is where it left
    with pytest.raises(ZeroDivisionError):
        sim.lip_phase_trajectory(lambda x, v: 1 / 0, 0.05, 0.0)
    with pytest.raises(TypeError, match="law"):
        sim.lip_phase_trajectory(3.0, 0.05, 0.0)
    with pytest.raises(ValueError, match="sampling"):
        sim.lip_phase_trajectory(lambda x, v: 0.0, 0.05, 0.0, sampling="rk2")


@pytest.mark.parametrize("t_end", [0.0, 0.0005, 0.001, 0.0105, 0.01, 0.0999, 1.0, 2.3456])
@pytest.mark.parametrize("every", [1, 3, 10])
def test_final_state_is_always_recorded(t_end, every):
    # u = x_p constant: the closed form (5.16) at exactly t_end.
    x_p = 0.01
    tr = sim.lip_phase_trajectory(
        lambda x, v: x_p, 0.02, 0.05, t_end=t_end, dt=1e-3, every=every, x_limit=1e9
    )
    assert tr.t[0] == 0.0 and tr.t[-1] == t_end
    n = math.ceil(t_end / 1e-3 - 1e-9)
    assert len(tr.t) == 1 + n // every + (1 if n % every else 0)
    c, s = math.cosh(W * t_end), math.sinh(W * t_end)
    x = x_p + c * (0.02 - x_p) + s * 0.05 / W
    v = W * s * (0.02 - x_p) + c * 0.05
    assert tr.x[-1] == pytest.approx(x, rel=1e-9, abs=1e-12)
    assert tr.v[-1] == pytest.approx(v, rel=1e-9, abs=1e-12)


@pytest.mark.parametrize("sampling", ["held", "continuous"])
def test_batch_equals_per_state_runs(sampling):
    x0 = np.linspace(-0.12, 0.12, 4)[:, None]
    v0 = np.array([-0.4, 0.0, 0.3])
    reg = sb.BestComZmp(poles=[-0.2, -0.2])
    laws = [reg, lambda x, v: reg.step(x, v, 0.0).zmp]
    for law in laws:
        tr = sim.lip_phase_trajectory(law, x0, v0, t_end=2.0, sampling=sampling)
        assert tr.x.shape == (4, 3, len(tr.t)) and tr.points.shape == (4, 3, len(tr.t), 2)
        assert tr.converged.shape == (4, 3) and tr.t_exit.shape == (4, 3)
        for i in range(4):
            for j in range(3):
                one = sim.lip_phase_trajectory(law, x0[i, 0], v0[j], t_end=2.0, sampling=sampling)
                np.testing.assert_array_equal(tr.x[i, j], one.x)
                np.testing.assert_array_equal(tr.v[i, j], one.v)
                assert tr.converged[i, j] == one.converged and tr.t_exit[i, j] == one.t_exit
    # The built-in law (Rust, no callback) equals the same law in Python.
    a = sim.lip_phase_trajectory(laws[0], x0, v0, t_end=2.0, sampling=sampling)
    b = sim.lip_phase_trajectory(laws[1], x0, v0, t_end=2.0, sampling=sampling)
    np.testing.assert_array_equal(a.points, b.points)


def _best_regulator_closed_form(x0, q, t):
    """The continuous loop of the best CoM-ZMP regulator (poles (-1, q),
    u = sat((1 - q) x_ex) on [-l_f, l_f]) from rest at x0 with (1 - q) x0 >
    l_f: first the saturated LIP (5.29) with u = l_f (x_ex = l_f + (x0 -
    l_f) e^{omega t}) until (1 - q) x_ex = l_f at t1, then (5.28), where
    x_ex = x_ex1 e^{q omega (t - t1)} and x_g' = omega (x_ex - x_g)."""
    x_ex1 = L_F / (1 - q)
    t1 = math.log((L_F - x_ex1) / (L_F - x0)) / W
    if t <= t1:
        c, s = math.cosh(W * t), math.sinh(W * t)
        return L_F + (x0 - L_F) * c, W * (x0 - L_F) * s
    c1, s1 = math.cosh(W * t1), math.sinh(W * t1)
    x1 = L_F + (x0 - L_F) * c1
    tau = t - t1
    x_ex = x_ex1 * math.exp(q * W * tau)
    x = x1 * math.exp(-W * tau) + x_ex1 * (math.exp(q * W * tau) - math.exp(-W * tau)) / (1 + q)
    assert s1 > 0
    return x, W * (x_ex - x)


def test_continuous_loop_matches_the_closed_form_of_5_28_5_29():
    q, x0 = -0.2, 0.09  # (1 - q) x0 = 0.108 > l_f: saturated at the start
    reg = sb.BestComZmp(poles=[-1.0, q])
    for t_end in (0.05, 0.3, 2.0):  # before and after the limiter releases
        x, v = _best_regulator_closed_form(x0, q, t_end)
        errs = []
        for dt in (2e-3, 1e-3):
            tr = sim.lip_phase_trajectory(reg, x0, 0.0, t_end=t_end, dt=dt, sampling="continuous")
            errs.append(max(abs(tr.x[-1] - x), abs(tr.v[-1] - v) / W))
        # RK4 accuracy.
        assert errs[1] < 1e-8, (t_end, errs)
        # The sampled-data loop holds u over each step: identical while the
        # limiter holds u = l_f (t < t1 = 0.165 s), first-order off after.
        held = sim.lip_phase_trajectory(reg, x0, 0.0, t_end=t_end, dt=1e-3, sampling="held")
        held_err = max(abs(held.x[-1] - x), abs(held.v[-1] - v) / W)
        if t_end < 0.165:
            assert held_err < 1e-8
        else:
            assert held_err > 100 * errs[1]
    # The continuous loop converges to the desired state (5.28).
    assert sim.lip_phase_trajectory(reg, x0, 0.0, t_end=10.0, sampling="continuous").converged


def test_convergence_test_is_a_parameter():
    law = lambda x, v: 1.5 * (x + v / W)  # noqa: E731
    tr = sim.lip_phase_trajectory(law, 0.05, 0.0, t_end=1.0)
    # After 1 s the xCoM has decayed by e^{-0.5 omega} ~ 0.05: about 2.6 mm.
    assert tr.converged is True
    assert sim.lip_phase_trajectory(law, 0.05, 0.0, t_end=1.0, converged=1e-4).converged is False
    calls = []

    def near(x, v):
        calls.append((x.shape, v.shape))
        return np.abs(x) < 0.01

    tr = sim.lip_phase_trajectory(law, np.array([0.05, 0.5]), 0.0, t_end=1.0, converged=near)
    assert calls == [((2,), (2,))]
    np.testing.assert_array_equal(tr.converged, [True, False])


def test_fig_5_9_overlap_converges_everywhere_in_the_strip_intersect_does_not():
    # Section 5.4.3 / Fig. 5.9: with poles (-1, q) the constrained-control
    # lines are parallel to the stability strip and inside it ("overlap"), and
    # every state strictly inside the strip (5.30) converges (saturated or
    # not); with (-0.2, -0.2) the lines cross the strip ("intersect") and part
    # of it is lost. One call per regulator for the whole grid (|x_ex| <=
    # 0.95 l_f, x_g in [-0.15, 0.15] m, a stated window).
    x_ex = np.linspace(-0.95 * L_F, 0.95 * L_F, 9)[:, None]
    x = np.linspace(-0.15, 0.15, 9)
    for poles, all_converge in (((-1.0, -0.2), True), ((-0.2, -0.2), False)):
        tr = sim.lip_phase_trajectory(sb.BestComZmp(poles=poles), x, W * (x_ex - x), t_end=10.0)
        assert tr.converged.shape == (9, 9)
        if all_converge:
            assert tr.converged.all()
        else:
            assert tr.converged.any() and not tr.converged.all()
