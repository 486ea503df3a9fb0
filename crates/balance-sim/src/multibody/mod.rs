//! Multibody simulator on rapier3d-f64 (reduced coordinates), built from the
//! same URDF as a `balance_core::model::Model`, for the whole-body balance
//! controllers of sections 5.8-5.14.
//!
//! - [`MultibodySim`]: the world (robot multibody, ground plane, contacts),
//!   state setting in Pinocchio's convention, torque / position actuation,
//!   sensing ([`Observation`]) and disturbances ([`Push`], [`MomentImpulse`]).
//! - [`Controller`], [`Command`], [`run`]: a controller stepped at a fixed
//!   control period independent of the physics step, and a CSV log.
//!
//! Conventions: SI units, z up, gravity `(0, 0, -9.81)`;
//! `q = [base position (world), base quaternion (x, y, z, w), joints]`,
//! `v = [base linear velocity (base frame), base angular velocity (base
//! frame), joint rates]`, joints in [`balance_core::model::Model::joint_names`]
//! order, so that an [`Observation`] feeds `balance_core::model` directly.
//!
//! How the rapier model is built (see `shared/NOTES.md` for the measured
//! facts): each moving body of the `Model` (fixed URDF joints merged) is one
//! rapier link with exactly its mass, CoM and rotational inertia; every
//! revolute/continuous/prismatic joint is a multibody joint whose local
//! frames reproduce the model's joint placement and axis. Colliders come from
//! the URDF's `<collision>` boxes and spheres (other shapes are ignored) and
//! carry no mass. Rapier's default multibody damping is zeroed; armature and
//! viscous damping are per joint.

mod run;
mod world;

pub use run::{
    Command, CommandMode, Controller, JointHold, RunLog, RunSummary, run, thread_cpu_time,
};
pub use world::{
    ContactBody, ContactMeasurement, MomentImpulse, MultibodySettings, MultibodySim, NoiseSettings,
    Observation, Push, SplitMix64,
};
