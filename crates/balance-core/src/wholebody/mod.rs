//! Whole-body torque control (sections 5.9 and 5.10.4), behind `alloc`:
//! every buffer is allocated at construction from a [`crate::model::Model`],
//! nothing per tick.
//!
//! - [`Jsid`]: joint-space inverse dynamics (5.111) (`= (5.110)` in base
//!   coordinates).
//! - [`NullSpaceDamping`]: the null-space joint damping of (5.128), with the
//!   reading of `N*(J_cM)` and `M_thetaM` documented there.
//! - [`SimpleBalanceController`]: the controller of Fig. 5.25, (5.128).
//! - [`ConstrainedDynamics`]: contact-constrained forward dynamics
//!   (bilateral contacts) to check torque controllers without a simulator.
//! - [`Pseudoinverse`], [`TaskPriority`]: the null-space machinery of
//!   velocity-level control (exact and damped pseudoinverses, projectors
//!   `N(J)`, restricted Jacobians, task priorities: (5.86), (5.92), (5.95),
//!   (5.97)), see [`nullspace`].
//! - [`RamV`]: whole-body balance control with relative angular
//!   momentum/velocity (5.92)-(5.99) and the rolling-foot law (5.100),
//!   section 5.8.3-5.8.4, at the velocity level.
//! - [`ResolvedMomentum`]: resolved momentum control (5.85)-(5.87) with
//!   relaxed components, section 5.8.2.
//!
//! Conventions: Pinocchio's `q`, `v` ([`crate::model`]); joint torques are
//! `nv - 6` long in `v[6..]` order; contact wrenches act on the robot, world
//! axes, moments about each contact origin (slot pose of the
//! [`crate::contact::ContactSet`]); the contact Jacobians are
//! [`crate::contact::ContactJacobians`] in [`crate::contact::ContactAxes::World`].

mod constrained;
mod controller;
mod jsid;
pub mod nullspace;
mod ramv;
mod resolved_momentum;

pub use constrained::ConstrainedDynamics;
pub use controller::{
    BalanceTarget, SimpleBalanceController, SimpleBalanceOutput, SimpleBalanceSettings,
};
pub use jsid::{Jsid, JsidOutput, NullSpaceDamping};
pub use nullspace::{PinvSettings, Pseudoinverse, Task, TaskPriority};
pub use ramv::{AngularReference, LinkTarget, RamV, RamVOutput, RamVSettings, RamVTarget};
pub use resolved_momentum::{ResolvedMomentum, ResolvedMomentumSettings};
