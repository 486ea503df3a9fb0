"""Stability analysis of the reduced models (sections 5.3, 5.5, 5.6).

Characteristic points (xCoM/ICP (5.3), (5.12), (5.55), capture point
(5.48), DCM (5.63), VRP/eCMP (5.71), (5.72), CMP (5.59)), dynamic stability
margins (5.4, Fig. 5.4), critical times ((5.10) as printed, exact from
(5.50), first-order), the discrete states A-D of section 5.3.3, stability
regions (5.2), (5.13), (5.30) and their LRWP enlargement (5.62), capture
regions, and maximal output admissible sets (section 5.7):
:class:`MoaSet` of one axis (:func:`lip_moa`, state ``(x_g, xdot_g)``, half
the rows) or of the planar LIP (:func:`planar_lip_moa`), at most
``MAX_MOA_ROWS`` rows, stored with the capacity the set needs; the LIP state
spaces, the gain matrix and the discretized closed loops (5.81)
(:func:`lip_closed_loop`, :func:`planar_lip_closed_loop`). Gains from poles:
:func:`humanoid_balance.linear.lip_regulator_gains` (continuous, 5.4.3) and
:func:`humanoid_balance.linear.lip_discrete_gains` (for the sampled loop).

A 1D base of support is an :class:`Interval` (or a pair ``(min, max)``); a
2D one a :class:`~humanoid_balance.ConvexPolygon`. Units m, m/s, 1/s, kg,
N m; ``g`` defaults to ``GRAVITY`` = 9.81 m/s^2 and is keyword-only.

Example, data set (5.17)::

    >>> from humanoid_balance import stability as st
    >>> round(st.omega_lip(0.279), 4)
    5.9297
    >>> bos = st.Interval.symmetric(0.096)
    >>> round(st.margin(bos, 0.05), 6)
    0.046

Broadcasting: the closed forms take numpy arrays for their numeric
arguments and broadcast them like a numpy ufunc, computed in Rust in one
call (a vector argument such as ``r_g`` has its components on the last axis,
shape ``(2,)`` or ``(..., 2)``); scalars give scalars. The BoS (``bos``) and
``g`` are one value per call. With arrays a critical time is the array of
its ``time`` (``inf`` for ``"never"``, ``0`` for ``"already_outside"``) and a
classification the integer array of its :class:`DiscreteState` (after
mirroring to positive motion; compare with ``int(DiscreteState.C)``)::

    >>> import numpy as np
    >>> st.xcom(np.array([0.0, 0.01]), 0.1, 5.0)
    array([0.02, 0.03])
"""

from ._native import (
    Bound as Bound,
    Classification as Classification,
    CriticalTime as CriticalTime,
    DiscreteState as DiscreteState,
    MAX_MOA_ROWS as MAX_MOA_ROWS,
    Interval as Interval,
    MoaSet as MoaSet,
    MotionDirection as MotionDirection,
    boundary_velocity as boundary_velocity,
    capture_point as capture_point,
    capture_region as capture_region,
    capture_region_2d as capture_region_2d,
    classify as classify,
    classify_along as classify_along,
    cmp as cmp,
    cmp_2d as cmp_2d,
    critical_time_exact as critical_time_exact,
    critical_time_exact_lrwp as critical_time_exact_lrwp,
    critical_time_first_order as critical_time_first_order,
    critical_time_first_order_lrwp as critical_time_first_order_lrwp,
    critical_time_printed as critical_time_printed,
    critical_time_printed_lrwp as critical_time_printed_lrwp,
    dcm as dcm,
    ecmp_from_vrp as ecmp_from_vrp,
    in_stability_region as in_stability_region,
    in_stability_region_2d as in_stability_region_2d,
    in_stability_region_strict_shifted as in_stability_region_strict_shifted,
    is_schur_stable as is_schur_stable,
    lip_closed_form as lip_closed_form,
    lip_closed_loop as lip_closed_loop,
    lip_moa as lip_moa,
    lip_omega as lip_omega,
    lip_state_space as lip_state_space,
    lrwp_region as lrwp_region,
    lrwp_region_2d as lrwp_region_2d,
    margin as margin,
    margin_2d as margin_2d,
    margin_2d_along as margin_2d_along,
    margin_lrwp as margin_lrwp,
    margin_toward as margin_toward,
    min_destabilizing_impulse as min_destabilizing_impulse,
    omega_ip as omega_ip,
    omega_lip as omega_lip,
    omega_time_varying as omega_time_varying,
    planar_gain_matrix as planar_gain_matrix,
    planar_lip_closed_loop as planar_lip_closed_loop,
    planar_lip_moa as planar_lip_moa,
    planar_lip_state_space as planar_lip_state_space,
    region_boundary_velocities as region_boundary_velocities,
    vrp_from_dcm as vrp_from_dcm,
    x_rw_max as x_rw_max,
    xcom as xcom,
    xcom_2d as xcom_2d,
    xcom_closed_form as xcom_closed_form,
    xcom_rate as xcom_rate,
    z_vrp as z_vrp,
)
