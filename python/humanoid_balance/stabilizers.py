"""Reduced-model stabilizers (sections 5.4-5.8).

Every stabilizer class takes its settings as keyword-only constructor
arguments; omitted ones take the Rust core's defaults (the chapter's values
where it gives them, e.g. data set (5.17)). ``s.settings`` is a dict that
rebuilds it (``type(s)(**s.settings)``). ``s.step(...)`` returns a frozen
result object (attributes, ``_asdict()``); ``s.reset()`` exists where the
stabilizer has internal state. Invalid settings (violated gain conditions)
and non-finite inputs raise ``ValueError`` naming the parameter.

Broadcasting: the per-sample laws of the stateless stabilizers (every
``step`` except those of :class:`Tpcc`, :class:`ZmpPlannerManipulator` and
:class:`GrfLagFilter`, which integrate over samples; also
``ZmpManipulation.vertical/regulate/track``, ``VerticalForceLaw.force``,
``MoaRegulator.is_admissible/margin``) and the closed forms take numpy
arrays and broadcast them like a numpy ufunc, in one call into Rust
(vector arguments have their components on the last axis, ``(2,)`` or
``(..., 2)``). With arrays the result object's attributes are arrays over
the broadcast shape; with scalars they are scalars, as from one call.

Bound so far:

- ankle-torque PD (5.14): :class:`AnklePd` (the chapter's negative example);
- ZMP manipulation (5.18)-(5.23): :class:`ZmpManipulation`;
- velocity-based ZMP (5.24)-(5.26): :class:`ZmpPlannerManipulator`,
  :class:`LipVelocityZmp`;
- best CoM-ZMP regulator (5.27)-(5.31): :class:`BestComZmp`,
  :func:`poles_overlap`;
- GRF-lag tracking (5.32)-(5.34): :class:`GrfLagStabilizer`,
  :class:`GrfLagFilter`, :func:`grf_lag_model`;
- TPCC (5.35)-(5.44): :class:`Tpcc` (``form="full"`` or ``"simplified"``);
- ICP stabilizer (5.49)-(5.57): :class:`Icp1d`, :class:`Icp2d`, the
  closed-loop analysis (5.53) and the CoP-lag analysis (5.54) with the
  critical step time ``dT_cr``;
- DCM/VRP/eCMP stabilizer (5.63)-(5.79): :class:`Dcm`,
  :func:`dcm_closed_loop_matrices` (5.78);
- LRWP/CMP (5.58)-(5.62): :class:`Lrwp1d`, :class:`Lrwp2d`; the CMP
  momentum-rate stabilizer (5.101)-(5.102): :class:`CmpMomentum`.
- MOA-constrained regulator (5.81) and vertical force law (5.80):
  :class:`MoaRegulator`, :class:`VerticalForceLaw` (gains from poles:
  :func:`humanoid_balance.linear.lip_regulator_gains`,
  :func:`humanoid_balance.linear.lip_discrete_gains`).
- CRB motion trajectory tracking (5.103)-(5.108): :class:`CrbTracking`
  (DCM law (5.107), reference body wrench (5.108)) with an
  :class:`AngularLaw` (the damper of 5.10.4 or the PD law (5.106)), and
  :func:`orientation_error` (``e_o`` of (5.106)).

Example::

    >>> from humanoid_balance.stabilizers import Icp1d
    >>> s = Icp1d(dt=0.1)
    >>> out = s.step(0.01, 0.0)
    >>> out.saturated
    False
"""

from ._native import (
    AngularLaw as AngularLaw,
    AnklePd as AnklePd,
    AnklePdOutput as AnklePdOutput,
    BestComZmp as BestComZmp,
    BestComZmpOutput as BestComZmpOutput,
    CmpMomentum as CmpMomentum,
    CmpMomentumOutput as CmpMomentumOutput,
    CrbOutput as CrbOutput,
    CrbTracking as CrbTracking,
    Dcm as Dcm,
    DcmOutput as DcmOutput,
    GrfLagFilter as GrfLagFilter,
    GrfLagOutput as GrfLagOutput,
    GrfLagStabilizer as GrfLagStabilizer,
    Icp1d as Icp1d,
    Icp1dOutput as Icp1dOutput,
    Icp2d as Icp2d,
    Icp2dOutput as Icp2dOutput,
    LagEigenvalues as LagEigenvalues,
    LipVelocityZmp as LipVelocityZmp,
    LipVelocityZmpOutput as LipVelocityZmpOutput,
    Lrwp1d as Lrwp1d,
    Lrwp1dOutput as Lrwp1dOutput,
    Lrwp2d as Lrwp2d,
    Lrwp2dOutput as Lrwp2dOutput,
    MoaRegulator as MoaRegulator,
    MoaRegulatorOutput as MoaRegulatorOutput,
    Tpcc as Tpcc,
    TpccOutput as TpccOutput,
    VerticalForceLaw as VerticalForceLaw,
    VerticalForceOutput as VerticalForceOutput,
    VerticalOutput as VerticalOutput,
    ZmpManipulation as ZmpManipulation,
    ZmpOutput as ZmpOutput,
    ZmpPlannerManipulator as ZmpPlannerManipulator,
    ZmpPlannerManipulatorOutput as ZmpPlannerManipulatorOutput,
    centroidal_moment_2d as centroidal_moment_2d,
    cmp_1d as cmp_1d,
    dcm_closed_loop_matrices as dcm_closed_loop_matrices,
    grf_lag_model as grf_lag_model,
    icp_closed_loop_eigenvalues as icp_closed_loop_eigenvalues,
    icp_closed_loop_input as icp_closed_loop_input,
    icp_closed_loop_matrix as icp_closed_loop_matrix,
    icp_critical_step_time as icp_critical_step_time,
    icp_lag_closed_loop_matrix as icp_lag_closed_loop_matrix,
    icp_lag_discriminant as icp_lag_discriminant,
    icp_lag_eigenvalues as icp_lag_eigenvalues,
    lrwp_gcom_acceleration as lrwp_gcom_acceleration,
    lrwp_xcom_rate as lrwp_xcom_rate,
    orientation_error as orientation_error,
    poles_overlap as poles_overlap,
)
from ._native import stabilizer_cmp_2d as _cmp_2d

#: The ground-plane CMP (5.59) of the stabilizers (the compiled module's
#: ``stabilizer_cmp_2d``; ``stability.cmp_2d`` takes the centroidal moment).
cmp_2d = _cmp_2d
