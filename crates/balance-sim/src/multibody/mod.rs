//! Multibody simulator on rapier3d-f64 (reduced coordinates), built from the
//! same URDF as a `balance_core::model::Model`, for the whole-body balance
//! controllers of sections 5.8-5.14.
//!
//! - [`MultibodySim`]: the world (robot multibody, ground plane, contacts),
//!   state setting in Pinocchio's convention, torque / position actuation,
//!   sensing ([`Observation`]) and disturbances ([`crate::Push`],
//!   [`MomentImpulse`]); built from [`MultibodySettings`].
//! - [`Controller`], [`Command`], [`run`]: a controller stepped at a fixed
//!   control period independent of the physics step, and a CSV log.
//! - [`JointHold`], [`ZeroTorque`], [`DoubleSupportBalance`] (the simple
//!   balance controller of Fig. 5.25, (5.128), in double support).
//!
//! Conventions: SI units, z up, gravity `(0, 0, -9.81)`;
//! `q = [base position (world), base quaternion (x, y, z, w), joints]`,
//! `v = [base linear velocity (base frame), base angular velocity (base
//! frame), joint rates]`, joints in [`balance_core::model::Model::joint_names`]
//! order, so that an [`Observation`] feeds `balance_core::model` directly.
//!
//! How the rapier model is built (see `docs/benchmarks.md` for what the
//! settings cost): each moving body of the `Model` (fixed URDF joints
//! merged) is one rapier link with exactly its mass, CoM and rotational
//! inertia; every revolute/continuous/prismatic joint is a multibody joint
//! whose local frames reproduce the model's joint placement and axis.
//! Colliders come from the URDF's `<collision>` boxes and spheres (other
//! shapes are ignored) and carry no mass. Rapier has no generalized-force
//! input: a joint torque is applied as `+tau * axis` on the child body and
//! `-tau * axis` on the parent. Rapier's default multibody damping is
//! zeroed; armature and viscous damping are per joint. Contact wrenches are
//! summed from the solver's impulses (its `solver_manifolds`, in its own
//! tangent basis) divided by the step.

mod actuation;
mod balance;
mod build;
mod controller;
mod convert;
mod disturbance;
mod runner;
mod sensing;
mod settings;
mod sim;

pub use balance::DoubleSupportBalance;
pub use controller::{Command, CommandMode, Controller, JointHold, ZeroTorque};
pub use disturbance::MomentImpulse;
pub use runner::{RunLog, RunSummary, run, thread_cpu_time};
pub use sensing::{ContactMeasurement, Observation};
pub use settings::{ContactBody, MultibodySettings, NoiseSettings};
pub use sim::MultibodySim;

/// An [`crate::SimError::Setting`].
fn setting(s: impl Into<String>) -> crate::SimError {
    crate::SimError::Setting(s.into())
}
