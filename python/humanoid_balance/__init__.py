"""humanoid_balance: balance control for humanoid robots.

A Python front for the Rust crates ``balance-core`` (stability analysis,
stabilizers) and ``balance-sim`` (simulators), following the chapter
"Balance Control" (sections 5.1-5.14). Equations are cited by their number
in the chapter, e.g. (5.52).

Conventions: arrays are numpy float64 (anything ``numpy.asarray`` accepts is
taken as input), units SI, z up, gravity ``GRAVITY`` = 9.81 m/s^2 along -z.
Bad arguments (wrong shape, NaN/inf, invalid settings) raise ``ValueError``
naming the parameter. Domain failures raise a subclass of
:class:`BalanceError`, one per kind of failure of the core:
:class:`InfeasibleError` (no solution), :class:`NotConvergedError` (an
iteration hit its bound), :class:`SingularError` (a matrix to invert is
singular), :class:`CapacityError` (a fixed capacity would be exceeded). Catch
one kind (``except InfeasibleError``) or all (``except BalanceError``); the
attribute ``kind`` names it (``"infeasible"``, ``"not_converged"``,
``"singular"``, ``"capacity_exceeded"``).

The rigid-body model (sections 5.8-5.14) is :class:`Robot`
(``Robot.from_urdf(path, floating_base=True)``, or the bundled HOAP-2-like
``Robot.hoap2()``; Pinocchio's conventions for ``q`` and ``v``).

Submodules: :mod:`humanoid_balance.stability`,
:mod:`humanoid_balance.stabilizers`, :mod:`humanoid_balance.linear`,
:mod:`humanoid_balance.contact`, :mod:`humanoid_balance.distribution`,
:mod:`humanoid_balance.optimize`,
:mod:`humanoid_balance.wholebody`,
:mod:`humanoid_balance.sim`,
:mod:`humanoid_balance.plot` (needs the ``plot`` extra, matplotlib).
"""

from . import _native, contact, distribution, linear, optimize, sim, stability, stabilizers, wholebody
from ._native import (
    GRAVITY,
    MAX_VERTICES,
    BalanceError,
    CapacityError,
    ConvexPolygon,
    InfeasibleError,
    Interval,
    NotConvergedError,
    Robot,
    SingularError,
    __version__,
)

__all__ = [
    "GRAVITY",
    "MAX_VERTICES",
    "BalanceError",
    "CapacityError",
    "ConvexPolygon",
    "InfeasibleError",
    "Interval",
    "NotConvergedError",
    "Robot",
    "SingularError",
    "contact",
    "distribution",
    "linear",
    "optimize",
    "sim",
    "stability",
    "stabilizers",
    "wholebody",
    "__version__",
]
