"""humanoid_balance.optimize: the two-foot contact-wrench QP (5.177)-(5.181)."""

import numpy as np
import pytest

from humanoid_balance import contact as ct
from humanoid_balance import optimize as op

M, G = 7.0, 9.81


@pytest.fixture
def feet(flat_feet):
    return flat_feet(0.8)


def test_standing_weight_is_solved_exactly(feet):
    qp = op.TwoFootWrenchQp()
    body = np.array([0.0, 0.0, M * G, 0.0, 0.0, 0.0])
    s = qp.solve(feet, body, [0.0, -0.011, 0.279])
    assert s.status == "solved"
    np.testing.assert_allclose(s.body_wrench_error, 0.0, atol=1e-9)
    f = s.wrenches
    assert f[:, 2].sum() == pytest.approx(M * G)
    assert f[0, 2] > f[1, 2]  # the CoM is on the right side: more load right
    assert s.max_violation <= 1e-9


def test_infeasible_push_is_relaxed_or_reported(feet):
    body = np.array([50.0, 0.0, M * G, 0.0, 0.0, 0.0])  # beyond friction mu = 0.8
    relaxed = op.TwoFootWrenchQp().solve(feet, body, [0.0, 0.0, 0.279])
    assert relaxed.status == "relaxed"
    assert np.abs(relaxed.body_wrench_error).max() > 1.0
    strict = op.TwoFootWrenchQp(relaxation="never").solve(feet, body, [0.0, 0.0, 0.279])
    assert strict.status == "infeasible"
    np.testing.assert_array_equal(strict.wrenches, 0.0)


def test_single_support_and_errors(feet):
    feet.set_active(1, False)
    s = op.TwoFootWrenchQp().solve(feet, [0, 0, M * G, 0, 0, 0], [0.0, -0.044, 0.279])
    assert s.status == "solved"
    np.testing.assert_allclose(s.wrenches[1], 0.0)
    with pytest.raises(ValueError, match="relaxation"):
        op.TwoFootWrenchQp(relaxation="sometimes")
    with pytest.raises(ValueError, match="facets"):
        op.TwoFootWrenchQp(facets=2)
    with pytest.raises(ValueError, match="contacts: expected a ContactSet of 2 contacts"):
        op.TwoFootWrenchQp().solve(ct.ContactSet(feet.contacts[:1]), [0, 0, 1, 0, 0, 0], [0, 0, 0])
    with pytest.raises(ValueError, match=r"body_wrench: expected shape"):
        op.TwoFootWrenchQp().solve(feet, [0, 0, 1], [0, 0, 0])
