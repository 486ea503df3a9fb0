"""Iterative balance control (section 5.14): the contact-wrench QP of
5.14.3, (5.177)-(5.181), on the dense allocation-free Goldfarb-Idnani
backend (the QuadProg++ algorithm of Table 5.3) for two feet:
:class:`TwoFootWrenchQp`. Infeasibility of the strict problem (5.180) is a
status (``"infeasible"``, or ``"relaxed"`` when the relaxed form (5.181) is
allowed), never an exception.
"""

from ._native import TwoFootWrenchQp, WrenchSolution

__all__ = ["TwoFootWrenchQp", "WrenchSolution"]
