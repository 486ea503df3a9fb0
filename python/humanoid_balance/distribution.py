"""Noniterative body-wrench distribution (section 5.10).

- :func:`weighted_gi`: the weighted generalized inverse (5.114) with the
  internal-wrench null-space term (inverse weights, docs/errata.md);
  :func:`pseudoinverse` (``W = E``; inconsistent with statics);
- :func:`multi_point_pseudoinverse`: point contacts with a net CoP (5.10.1);
- :func:`zmp_distributor`: the ZMP distributor (5.10.2), (5.115);
- :func:`proportional`, :func:`eta_lever`, :func:`proportional_eta_bounds`:
  the proportional distribution (5.116) and its admissible ratios;
- :class:`DcmGi`: the DCM generalized inverse (5.117)-(5.127);
  :func:`vrp_gi` (5.10.5); :func:`raw_weights_two` (5.123);
- :class:`JointTorqueWd`: the joint-torque-based contact wrench
  optimization (5.10.6, (5.129)-(5.134)) on a floating-base ``Robot``;
- :func:`replay_sample`, :func:`sample_replay`, :class:`ReplayGeometry`:
  the multicontact example of section 5.10.4 (left foot unloaded at
  ``REPLAY_T1`` = 7 s, hand at ``REPLAY_T2`` = 9 s).

Every distributor takes a :class:`~humanoid_balance.ContactSet` and returns
one row per contact of the set, in the set's order (zero rows for inactive
contacts); every distribution reproduces the body wrench:
``set.body_wrench(F, r_c) == body``.
"""

from ._native import (
    REPLAY_T0 as REPLAY_T0,
    REPLAY_T1 as REPLAY_T1,
    REPLAY_T2 as REPLAY_T2,
    DcmGi as DcmGi,
    DcmGiOutput as DcmGiOutput,
    JointTorqueOutput as JointTorqueOutput,
    JointTorqueWd as JointTorqueWd,
    ReplayGeometry as ReplayGeometry,
    ZmpDistribution as ZmpDistribution,
    eta_lever as eta_lever,
    multi_point_pseudoinverse as multi_point_pseudoinverse,
    proportional as proportional,
    proportional_eta_bounds as proportional_eta_bounds,
    pseudoinverse as pseudoinverse,
    raw_weights_two as raw_weights_two,
    replay_sample as replay_sample,
    sample_replay as sample_replay,
    vrp_gi as vrp_gi,
    weighted_gi as weighted_gi,
    zmp_distributor as zmp_distributor,
)
