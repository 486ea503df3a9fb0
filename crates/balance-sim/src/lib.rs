//! # balance-sim
//!
//! Simulators that exercise `balance-core`, and the `balance-sim` command
//! line (`balance-sim demo`).
//!
//! Two simulators, each with its own controller interface, named so that
//! one cannot be taken for the other:
//!
//! - [`multibody`]: the whole robot on rapier3d-f64 (reduced coordinates),
//!   built from the same URDF as a `balance_core::model::Model`, for the
//!   whole-body controllers of sections 5.8-5.14. A [`multibody::Controller`]
//!   maps a [`multibody::Observation`] (joint state, contact wrenches) to a
//!   [`multibody::Command`] (joint torques or a joint servo).
//! - [`reduced`]: the reduced models (LIP/IP-on-cart, 3D LIP, 3D point mass,
//!   LRWP) of the stabilizers of sections 5.4-5.7. A
//!   [`reduced::ReducedController`] maps a [`reduced::ReducedObservation`]
//!   (CoM, CoP) to a [`reduced::ReducedCommand`] (desired CoP, centroidal
//!   moment, vertical force).
//!
//! Both are disturbed by the same [`Push`]: a force profile (a constant
//! force over a duration, or an impulse) from a start time, at the CoM or at
//! a point of a link.
//!
//! On top of them:
//!
//! - [`push_recovery`]: the bundled robot standing, pushed, under a chosen
//!   controller (the `balance-sim demo` / `run <scenario>` runs), recorded.
//! - [`push_map`]: the largest survived push per direction by bisection,
//!   beside the bounds of the stability regions (5.2) and (5.62).
//! - [`plot`]: SVG figures (plotters): the phase portraits of Figs. 5.5,
//!   5.9 and 5.13, the reduced runs, the multibody runs, the push map.
//! - [`table`]: CSV output with one exact float format.
//!
//! Conventions: SI units, z up, gravity `(0, 0, -9.81)`.
#![deny(missing_docs)]

mod error;
pub mod multibody;
pub mod plot;
mod progress;
mod push;
pub mod push_map;
pub mod push_recovery;
pub mod reduced;
pub mod table;

pub use error::SimError;
pub use push::{Push, PushPoint, PushProfile};
