"""Iterative balance control (section 5.14): the contact-wrench QP of
5.14.3, (5.177)-(5.181), for two feet on the dense allocation-free
Goldfarb-Idnani backend (the QuadProg++ algorithm of Table 5.3, linearized
friction cones): :class:`TwoFootWrenchQp`; and on the clarabel backend with
exact second-order friction cones (5.14.2): :class:`TwoFootConicWrenchQp`.
Infeasibility of the strict problem (5.180) is a status (``"infeasible"``,
or ``"relaxed"`` when the relaxed form (5.181) is allowed), never an
exception.

:class:`DenseQp` is the generic solver underneath: ``min 1/2 x^T H x + g^T
x`` subject to ``A_eq x = b_eq`` and ``A_in x <= b_in``, numpy in and out,
with a status; ``DENSE_QP_CAPACITIES`` lists the sizes it is compiled for.
"""

from ._native import (
    DENSE_QP_CAPACITIES as DENSE_QP_CAPACITIES,
    DenseQp as DenseQp,
    QpInfo as QpInfo,
    TwoFootConicWrenchQp as TwoFootConicWrenchQp,
    TwoFootWrenchQp as TwoFootWrenchQp,
    WrenchSolution as WrenchSolution,
)
