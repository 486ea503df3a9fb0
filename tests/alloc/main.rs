//! Every per-tick entry point allocates nothing (construction may allocate,
//! a control tick may not), proven in one test binary with one counting
//! global allocator ([`balance_testkit::CountingAlloc`]).
//! Counting is per thread, so the tests stay independent when they run in
//! parallel. Each test builds its objects first (construction may
//! allocate), then counts the allocations of many ticks, error paths
//! included, and asserts zero.
//!
//! Covered, by module:
//!
//! - [`polygon`]: `ConvexPolygon::{signed_distance, project, distance_along,
//!   contains, enlarged}`;
//! - [`stability`]: `stability::points` (omega, xCoM, capture point, DCM,
//!   VRP, eCMP, CMP, closed forms), `margin` (1D, toward, LRWP, 2D, 2D
//!   along, minimum destabilizing impulse), `critical` (printed, exact,
//!   first-order, with and without LRWP), `states::{classify,
//!   classify_along}`, `region` (membership, boundary velocities, LRWP and
//!   capture regions, 1D and 2D);
//! - [`stabilizers`]: the `step`s of the ankle PD, ZMP manipulation
//!   (`step`, `track`), best CoM-ZMP regulator, GRF-lag stabilizer and
//!   filter, TPCC (full and simplified), LIP velocity-ZMP, ZMP planner
//!   manipulator; of the ICP (1D, 2D, from the CoM), LRWP (1D, 2D), CMP
//!   momentum and DCM stabilizers (`step`, `step_from_dcm`); the ICP lag
//!   analysis, critical step time, closed-loop eigenvalues and matrices,
//!   `cmp_1d`, `cmp_2d`;
//! - [`moa`]: the construction of MOA sets (section 5.7: state space,
//!   Euler and ZOH discretization, planar gain matrix and closed loop,
//!   `MoaSet::new`, time-varying `planar_lip_moa`, `MoaRegulator::new`),
//!   and per tick `MoaRegulator::{step, margin, is_admissible}`,
//!   `MoaSet::contains`, `VerticalForceLaw::force`, `DenseLp::maximize`;
//! - [`distribution`]: DCM-GI (`distribute`, `distribute_full_map`),
//!   VRP-GI, `weighted_gi`, `proportional`, `proportional_eta_bounds`,
//!   `zmp_distributor`, `eta_lever`, `multi_point_pseudoinverse`,
//!   `ContactSet::{body_wrench, net_cop, check_consistency}`,
//!   `Contact::linear_constraints`, `sample_replay` (DCM-GI and VRP-GI
//!   replays); `JointTorqueWd::{solve, set_joint_torque_weights, torque}`
//!   (5.129);
//! - [`qp`]: `DenseQp::solve` and `TwoFootDenseWrenchQp::solve` (cold, warm,
//!   relaxed fallback);
//! - [`model`]: forward kinematics, frame placement, Jacobians (local and
//!   world-aligned), velocity, `J_dot v`, CoM, its velocity and Jacobian,
//!   CRBA, RNEA, nonlinear effects, gravity, forward dynamics, kinetic
//!   energy, centroidal map and dynamics, coupling inertia, `integrate`,
//!   `difference`; `ContactJacobians::{update, update_with_bias,
//!   transpose_mul, constraint_rows, poses_from_kinematics}` (world and
//!   contact axes); `MixedDynamics::compute` and the `MixedTransform` maps;
//! - [`wholebody`]: `SimpleBalanceController::step` (Fig. 5.25),
//!   `ConstrainedDynamics::solve`, `Jsid::compute`, `CrbTracking::step`,
//!   `RamV::step` (every angular mode), `TaskPriority::solve`,
//!   `ResolvedMomentum::step`;
//! - [`multibody`]: the simulator's `MultibodySim::observe_into` and the
//!   simple balance controller's step in the closed loop (rapier's own
//!   physics step allocates and is only reported).

#[global_allocator]
static ALLOC: balance_testkit::CountingAlloc = balance_testkit::CountingAlloc;

mod distribution;
mod moa;
mod model;
mod multibody;
mod polygon;
mod qp;
mod stability;
mod stabilizers;
mod wholebody;

use balance_testkit::allocations_in;

/// Without the allocator installed every count would be zero and every test
/// here would pass vacuously.
#[test]
fn the_counting_allocator_counts() {
    let (n, v) = allocations_in(|| vec![1.0f64; 16]);
    assert_eq!(v.len(), 16);
    assert_eq!(n, 1);
}
