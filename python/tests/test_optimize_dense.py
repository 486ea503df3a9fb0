"""humanoid_balance.optimize.DenseQp: the generic Goldfarb-Idnani dual
active-set QP (min 1/2 x'Hx + g'x s.t. A_eq x = b_eq, A_in x <= b_in)."""

import numpy as np
import pytest

import humanoid_balance as hb
from humanoid_balance import optimize as op


def random_qp(rng, n, me, mi):
    """A random strictly convex QP feasible at a random point, with some rows
    violated by the unconstrained minimizer."""
    m = rng.standard_normal((n, n))
    h = m @ m.T + 0.1 * np.eye(n)
    xf = rng.standard_normal(n)
    g = 5.0 * rng.standard_normal(n)
    a_eq = rng.standard_normal((me, n))
    b_eq = a_eq @ xf
    a_in = rng.standard_normal((mi, n))
    b_in = a_in @ xf + np.maximum(rng.uniform(-1.0, 1.5, mi), 0.0)
    return h, g, a_eq, b_eq, a_in, b_in


def assert_kkt(qp, h, g, a_eq, b_eq, a_in, b_in, x, tol=1e-8):
    le, li = qp.multipliers()
    scale = 1.0 + np.abs(g).max() + np.abs(le).max(initial=0) + np.abs(li).max(initial=0)
    np.testing.assert_allclose(h @ x + g + a_eq.T @ le + a_in.T @ li, 0.0, atol=tol * scale)
    np.testing.assert_allclose(a_eq @ x, b_eq, atol=tol)
    assert (a_in @ x - b_in).max(initial=0) <= tol
    assert li.min(initial=0) >= 0.0
    np.testing.assert_allclose(li * (a_in @ x - b_in), 0.0, atol=tol * scale)


def test_box_constrained_known_solution_and_multipliers():
    qp = op.DenseQp(2, 0, 2)
    qp.set_hessian(2.0 * np.eye(2))
    x, status = qp.solve(np.array([-4.0, -4.0]), np.zeros((0, 2)), np.zeros(0), np.eye(2), np.array([1.0, 0.5]))
    assert status == "solved"
    np.testing.assert_allclose(x, [1.0, 0.5], atol=1e-12)
    _, li = qp.multipliers()
    # Stationarity 2 (x - 2) + l = 0: l = (2, 3).
    np.testing.assert_allclose(li, [2.0, 3.0], atol=1e-12)
    assert qp.info.active_inequalities == 2
    assert qp.info.objective == pytest.approx(1.0 + 0.25 - 4.0 - 2.0)


@pytest.mark.parametrize(
    "n,me,mi,cap",
    [(5, 2, 7, (6, 6, 12)), (12, 6, 22, (12, 6, 22)), (10, 8, 40, (12, 12, 48)), (20, 5, 30, (32, 32, 96))],
)
def test_random_feasible_problems_satisfy_kkt_on_every_capacity(n, me, mi, cap):
    rng = np.random.default_rng(n * 100 + mi)
    qp = op.DenseQp(n, me, mi)
    assert qp.capacity == cap and cap in op.DENSE_QP_CAPACITIES
    active = 0
    for _ in range(40):
        h, g, a_eq, b_eq, a_in, b_in = random_qp(rng, n, me, mi)
        qp.set_hessian(h)
        x, status = qp.solve(g, a_eq, b_eq, a_in, b_in)
        assert status == "solved", qp.info
        assert x.shape == (n,)
        assert_kkt(qp, h, g, a_eq, b_eq, a_in, b_in, x)
        active += qp.info.active_inequalities > 0
    assert active > 10  # the property is not vacuous


def test_warm_started_rhs_solves_equal_cold_full_solves():
    rng = np.random.default_rng(3)
    h, g, a_eq, b_eq, a_in, b_in = random_qp(rng, 12, 6, 22)
    warm = op.DenseQp(12, 6, 22)
    cold = op.DenseQp(12, 6, 22, warm_start=False)
    warm.set_hessian(h)
    cold.set_hessian(h)
    warm.set_constraints(a_eq, a_in)
    dg = 0.05 * rng.standard_normal(12)
    for _ in range(20):
        g = g + dg
        xw, sw = warm.solve_rhs(g, b_eq, b_in)
        xc, sc = cold.solve(g, a_eq, b_eq, a_in, b_in)
        assert sw == sc == "solved"
        np.testing.assert_allclose(xw, xc, atol=1e-9)


def test_soft_equalities_match_the_explicit_penalty():
    # min 1/2 x'Hx + g'x + 1/2 (Ax - b)' P^-1 (Ax - b) s.t. A_in x <= b_in.
    rng = np.random.default_rng(11)
    h, g, a_eq, b_eq, a_in, b_in = random_qp(rng, 6, 3, 8)
    m = rng.standard_normal((3, 3))
    p = m @ m.T + 0.05 * np.eye(3)
    pinv = np.linalg.inv(p)
    soft = op.DenseQp(6, 3, 8)
    soft.set_hessian(h)
    soft.set_constraints(a_eq, a_in)
    x, status = soft.solve_soft(g, b_eq, b_in, p)
    assert status == "solved"
    explicit = op.DenseQp(6, 0, 8)
    explicit.set_hessian(h + a_eq.T @ pinv @ a_eq)
    xe, se = explicit.solve(g - a_eq.T @ pinv @ b_eq, np.zeros((0, 6)), np.zeros(0), a_in, b_in)
    assert se == "solved"
    np.testing.assert_allclose(x, xe, atol=1e-9)
    d = a_eq @ x - b_eq
    direct = 0.5 * x @ h @ x + g @ x + 0.5 * d @ pinv @ d
    assert soft.info.objective == pytest.approx(direct, rel=1e-10)


def test_infeasible_and_bad_input_are_statuses_or_errors():
    qp = op.DenseQp(1, 0, 2)
    with pytest.raises(ValueError, match="set_hessian"):
        qp.solve_rhs([0.0], np.zeros(0), [1.0, 1.0])
    qp.set_hessian([[1.0]])
    x, status = qp.solve([0.0], np.zeros((0, 1)), np.zeros(0), [[1.0], [-1.0]], [-1.0, -1.0])
    assert (x, status) == (None, "infeasible")  # x <= -1 and x >= 1
    assert qp.multipliers() is None
    x, status = qp.solve([np.nan], np.zeros((0, 1)), np.zeros(0), [[1.0], [-1.0]], [1.0, 1.0])
    assert (x, status) == (None, "non_finite_input")
    with pytest.raises(ValueError, match=r"g: expected shape"):
        qp.solve([0.0, 1.0], np.zeros((0, 1)), np.zeros(0), [[1.0], [-1.0]], [1.0, 1.0])
    with pytest.raises(hb.BalanceError):
        op.DenseQp(2, 0, 0).set_hessian([[1.0, 2.0], [2.0, 1.0]])  # indefinite
    with pytest.raises(ValueError, match="exceeds every capacity"):
        op.DenseQp(40, 0, 0)
    with pytest.raises(ValueError, match="n_eq <= n"):
        op.DenseQp(2, 3, 0)
