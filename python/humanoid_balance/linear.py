"""Small linear-system helpers: pole placement and discretization.

- Pole placement, one vocabulary for every LIP regulator (the best CoM-ZMP
  regulator, the MOA regulator, ...): :func:`lip_regulator_gains` (the
  regulator (5.28) from dimensionless poles ``q``: ``k1 = -(q1 q2 + 1)``,
  ``k2 = (q1 + q2)/omega``, for ``u = -k1 x - k2 xdot``),
  :func:`lip_discrete_gains` (the same poles placed for the discretized
  loop (5.81): discrete poles ``exp(omega q dt)``),
  :func:`ackermann2`, :func:`ackermann3` (Ackermann's formula, used for the
  GRF-lag model (5.34)), characteristic/monic polynomials and eigenvalues of
  2x2 and 3x3 matrices.
- Discretization (section 5.7): :func:`discretize` (forward Euler as
  printed, or exact zero-order hold), :func:`expm`.
- The small dense LP used by the MOA construction: :func:`lp_maximize`.

Poles are Python complex numbers (or floats); conjugate pairs must appear
together.

Example::

    >>> from humanoid_balance.linear import lip_regulator_gains
    >>> k1, k2 = lip_regulator_gains(5.0, [-1.0, -0.2])
    >>> round(k1, 6), round(k2, 6)
    (-1.2, -0.24)
"""

from ._native import (
    ackermann2 as ackermann2,
    ackermann3 as ackermann3,
    char_poly2 as char_poly2,
    char_poly3 as char_poly3,
    cubic_roots as cubic_roots,
    discretize as discretize,
    eigenvalues2 as eigenvalues2,
    eigenvalues3 as eigenvalues3,
    expm as expm,
    lip_discrete_gains as lip_discrete_gains,
    lip_regulator_gains as lip_regulator_gains,
    lp_maximize as lp_maximize,
    monic_poly2 as monic_poly2,
    monic_poly3 as monic_poly3,
    quadratic_roots as quadratic_roots,
)
