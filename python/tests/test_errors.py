"""Domain errors: one subclass of BalanceError per kind of core error, each
raised by a real call that produces it; bad arguments stay ValueError."""

import math

import numpy as np
import pytest

import humanoid_balance as hb
from humanoid_balance import (
    BalanceError,
    CapacityError,
    InfeasibleError,
    NotConvergedError,
    SingularError,
)
from humanoid_balance import linear as ln
from humanoid_balance import stability as st
from humanoid_balance import stabilizers as sb

OMEGA = math.sqrt(hb.GRAVITY / 0.279)
KINDS = {
    InfeasibleError: "infeasible",
    NotConvergedError: "not_converged",
    SingularError: "singular",
    CapacityError: "capacity_exceeded",
}


def test_hierarchy_and_kinds():
    assert BalanceError.kind == "other"
    for cls, kind in KINDS.items():
        assert issubclass(cls, BalanceError) and not issubclass(cls, ValueError)
        assert cls.kind == kind
        assert cls.__module__ == "humanoid_balance"
    # The classes are distinct: catching one kind does not catch another.
    assert len({c for c in KINDS}) == 4
    assert not any(issubclass(a, b) for a in KINDS for b in KINDS if a is not b)


def _check(info: pytest.ExceptionInfo, cls: type) -> None:
    assert type(info.value) is cls
    assert isinstance(info.value, BalanceError)
    assert info.value.kind == KINDS[cls]


def test_infeasible_no_contact_force():
    # AnklePd (5.14) with f_z = 0: no contact, no CoP.
    with pytest.raises(InfeasibleError, match="f_z") as info:
        sb.AnklePd().step(0.0, 0.0, 0.0)
    _check(info, InfeasibleError)


def test_singular_uncontrollable_pole_placement():
    # (A, b) = (E, (1, 1)) is not controllable: the controllability matrix is singular.
    with pytest.raises(SingularError, match="singular") as info:
        ln.ackermann2(np.eye(2), [1.0, 1.0], [-1.0, -2.0])
    _check(info, SingularError)


def test_not_converged_moa_construction():
    # Poles omega (-2, -3) need 18 blocks (O_18 = O_19) at dt = 5 ms; one is too few.
    k = ln.lip_regulator_gains(OMEGA, [-2.0, -3.0])
    with pytest.raises(NotConvergedError, match="MOA") as info:
        st.lip_moa([], OMEGA, 0.005, k, (-0.040, 0.058), max_iterations=1)
    _check(info, NotConvergedError)


def test_capacity_derived_polygon():
    # The LRWP region (5.62) of a MAX_VERTICES-gon adds the square's corners.
    a = np.linspace(0, 2 * np.pi, hb.MAX_VERTICES, endpoint=False) + 0.1
    big = hb.ConvexPolygon(np.c_[np.cos(a), np.sin(a)])
    with pytest.raises(CapacityError) as info:
        st.lrwp_region_2d(big, 2.0, 7.0)
    _check(info, CapacityError)


def test_one_except_clause_catches_every_kind():
    calls = [
        lambda: sb.AnklePd().step(0.0, 0.0, 0.0),
        lambda: ln.ackermann2(np.eye(2), [1.0, 1.0], [-1.0, -2.0]),
    ]
    kinds = []
    for call in calls:
        try:
            call()
        except BalanceError as e:
            kinds.append(e.kind)
    assert kinds == ["infeasible", "singular"]


def test_bad_arguments_are_value_errors_not_balance_errors():
    with pytest.raises(ValueError, match="k_p") as info:
        sb.AnklePd(k_p=-1.0)
    assert not isinstance(info.value, BalanceError)
