"""Whole-body torque control (sections 5.9, 5.10.4).

:class:`SimpleBalanceController` is the simple balance controller for
torque-controlled robots of Fig. 5.25: CRB trajectory tracking (5.107)/(5.108)
with an :class:`~humanoid_balance.stabilizers.AngularLaw`, DCM-GI
distribution (5.127) of the reference body wrench onto the contacts of a
:class:`~humanoid_balance.contact.ContactSet`, and the joint torque (5.128)
``tau = g_theta - J_cB^T (F^c)^ref - N*(J_cM) M_thetaM K_thetaD theta_dot``.
``step(q, v, contacts, r_x_des)`` returns a :class:`SimpleBalanceOutput`
(``tau`` and its terms, the CRB output, the distribution).

:class:`ConstrainedDynamics` is the contact-constrained forward dynamics
(bilateral contacts, ``M a + h = S^T tau + J_c^T F``) to check a torque
controller without a simulator.

:class:`Pseudoinverse` and :class:`TaskPriority` are the null-space
machinery of velocity-level whole-body control: exact and damped
pseudoinverses, projectors ``N(J)`` and restricted Jacobians ``J N`` of
(5.86), (5.92), (5.95), (5.97), and their composition into a task
hierarchy in which a lower level never changes a higher level's task
velocity. :class:`RamV` is the RAM/V balance controller of Fig. 5.16
(5.92)-(5.97) built on them: stance links held, CoM and base references
(5.93), (5.94), swing-link tasks (5.96) and the relative angular velocity
``"conserve"`` (5.98), ``"rns"`` (the reaction null space, (5.99)) or
``"rolling_foot"`` (5.100). :class:`ResolvedMomentum` is resolved momentum
control (5.85)-(5.87) with relaxed components, for comparison.

The controllers take a :class:`~humanoid_balance.Robot` (floating base) and one model
frame per contact slot. :func:`hoap2_feet` builds the double-support contact
set of the bundled robot (both soles, poses from the kinematics at ``q``).

Example::

    >>> import numpy as np
    >>> from humanoid_balance import Robot, wholebody
    >>> robot = Robot.hoap2()
    >>> q = robot.hoap2_nominal_q()
    >>> ctrl, feet = wholebody.hoap2_feet(robot, q)
    >>> out = ctrl.step(q, np.zeros(robot.nv), feet, robot.com(q))
    >>> out.tau.shape
    (25,)
"""

from __future__ import annotations

from typing import Any

from numpy.typing import ArrayLike

from ._native import (
    MAX_CONTACTS,
    AngularLaw,
    Contact,
    ConstrainedDynamics,
    ContactSet,
    ConvexPolygon,
    Pseudoinverse,
    RamV,
    RamVOutput,
    ResolvedMomentum,
    Robot,
    SimpleBalanceController,
    SimpleBalanceOutput,
    TaskPriority,
)

#: The soles of the bundled robot (model frames, left then right).
HOAP2_SOLE_FRAMES = ("l_sole", "r_sole")
#: The foot BoS of the bundled robot about the ankle projection,
#: ``(x_min, x_max, y_min, y_max)`` in m (5.10.4).
HOAP2_FOOT_BOS = (-0.040, 0.058, -0.0315, 0.0315)


def hoap2_feet(
    robot: Robot,
    q: ArrayLike,
    *,
    mu: float = 1.0,
    gamma: float = 0.02,
    angular: AngularLaw | None = None,
    **settings: Any,
) -> tuple[SimpleBalanceController, ContactSet]:
    """The controller of Fig. 5.25 on both soles of the bundled robot and
    its double-support contact set, the sole poses taken from the kinematics
    at ``q`` (feet flat on the ground), friction ``mu`` and torsional
    coefficient ``gamma`` (m), like ``balance_sim``'s ``DoubleSupportBalance``. Extra
    keyword arguments go to :class:`SimpleBalanceController` (``k_x``,
    ``z_vrp``, ``joint_damping``); ``angular`` defaults to the chapter's
    ``AngularLaw.damping(50.0)``."""
    bos = ConvexPolygon.rectangle(*HOAP2_FOOT_BOS)
    eye = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]]
    feet = ContactSet([Contact.plane([0.0, 0.0, 0.0], eye, bos, mu, gamma) for _ in HOAP2_SOLE_FRAMES])
    ctrl = SimpleBalanceController(robot, list(HOAP2_SOLE_FRAMES), angular=angular, **settings)
    ctrl.poses_from_kinematics(q, feet)
    return ctrl, feet


__all__ = [
    "HOAP2_FOOT_BOS",
    "HOAP2_SOLE_FRAMES",
    "MAX_CONTACTS",
    "AngularLaw",
    "ConstrainedDynamics",
    "Pseudoinverse",
    "RamV",
    "RamVOutput",
    "ResolvedMomentum",
    "SimpleBalanceController",
    "SimpleBalanceOutput",
    "TaskPriority",
    "hoap2_feet",
]
