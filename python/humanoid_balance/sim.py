"""Reduced-model simulation (``balance-sim``): the chapter's examples.

The demo's scenarios run every wired stabilizer of sections 5.4-5.7 on its
plant (LIP/IP-on-cart, 3D LIP, 3D point mass, LRWP) with the HOAP-2 data
set (5.17) after a push: :func:`scenario_names`, :func:`run_scenario`,
:func:`run_scenarios` (results in memory, logs as numpy arrays),
:func:`run_demo` (like ``balance-sim demo``: CSV/SVG files and the phase
portraits of Figs. 5.5, 5.9, 5.13), :func:`write_portraits`. Options are a
:class:`DemoOptions` (push size/direction/force, GRF lag (5.32), durations,
steps). Simulations release the GIL, so runs can go in parallel threads.

:func:`run_with_controller` runs a scenario's plant, push and timing with
a controller written in Python (a callable from an observation dict to the
desired CoP or a command dict).

:class:`MultibodySim` is the rapier3d-f64 multibody simulator of the bundled
HOAP-2-like robot (``Robot.hoap2()``), stepped from Python with joint
torques or a joint PD servo; its state is in Pinocchio's convention. A
:class:`Push` is a force over a duration or an impulse, at the CoM or at a
point of a link (:meth:`MultibodySim.schedule_push`).

:func:`run_multibody` runs a named multibody scenario
(:func:`multibody_scenarios`: ``stand``, ``push-x``, ``push-mx``, ``push-y``,
``push-my``, ``demo``) on the bundled robot under a controller (``"simple-balance"``: the simple
balance controller of Fig. 5.25, (5.128); ``"hold"``: joint position servo;
``"off"``: zero torque)
and returns a :class:`MultibodyResult` (summary, log as numpy arrays, SVG/CSV
output); :func:`push_map` finds the largest survived push per direction by
bisection beside the bounds (5.2) and (5.62) (:class:`PushMap`,
:func:`push_bound`), like ``balance-sim push-map``. Both release the GIL.
A custom controller written in Python is a callable ``obs -> tau`` (the
observation dict of :meth:`MultibodySim.observe`, joint torques as a numpy
array): pass it as ``run_multibody(..., controller=callable)`` or run it on
a simulation of your own with :meth:`MultibodySim.run`; the stepping
releases the GIL and reacquires it for each call.

:func:`lip_phase_trajectory` integrates the LIP (5.15) under a law
``u = law(x_g, xdot_g)`` (a Python callable on arrays, or a
:class:`~humanoid_balance.stabilizers.BestComZmp` evaluated in Rust) from
one or a whole grid of initial states in one call, as the sampled-data loop
(the law held over each step) or the continuous loop (the law at every RK4
stage, (5.28)/(5.29)), and returns a :class:`PhaseTrajectory` whose last
point is always the state at ``t_end`` (see also
:mod:`humanoid_balance.plot`).

Example::

    >>> from humanoid_balance import sim
    >>> r = sim.run_scenario("icp-lip1d", options=sim.DemoOptions(duration=2.0))
    >>> r.outcome
    'recovered'
"""

from ._native import (
    ACCEPTANCE_IMPULSES as ACCEPTANCE_IMPULSES,
    BEYOND_PUSH as BEYOND_PUSH,
    CONTROL_PERIOD as CONTROL_PERIOD,
    DEFAULT_LAG as DEFAULT_LAG,
    DEMO_IMPULSE as DEMO_IMPULSE,
    LAG_ICP_DT as LAG_ICP_DT,
    PUSH_DURATION as PUSH_DURATION,
    PUSH_LINK as PUSH_LINK,
    PUSH_TIME as PUSH_TIME,
    DemoOptions as DemoOptions,
    MultibodyResult as MultibodyResult,
    MultibodySim as MultibodySim,
    PhaseTrajectory as PhaseTrajectory,
    Push as Push,
    PushMap as PushMap,
    RunResult as RunResult,
    lip_phase_trajectory as lip_phase_trajectory,
    multibody_scenarios as multibody_scenarios,
    push_bound as push_bound,
    push_map as push_map,
    run_demo as run_demo,
    run_multibody as run_multibody,
    run_scenario as run_scenario,
    run_scenarios as run_scenarios,
    run_with_controller as run_with_controller,
    scenario_names as scenario_names,
    write_portraits as write_portraits,
)
