//! Reduced-model simulation: the stabilizers of sections 5.4-5.7 on their
//! plants, with the HOAP-2 data set (5.17) ([`balance_core::robots::DataSet`]).
//!
//! - [`plant`]: the plants (RK4): LIP/IP-on-cart, the nonlinear IP, the 3D
//!   LIP, the 3D point mass, each with the CoP limited to the BoS, the GRF
//!   lag (5.32) and a reaction-wheel moment (5.60).
//! - [`controller`]: the [`ReducedController`] interface
//!   ([`ReducedObservation`] in, [`ReducedCommand`] out).
//! - [`adapters`]: a [`ReducedController`] for every stabilizer of
//!   `balance_core::stabilizer`.
//! - [`scenario`]: a [`ReducedScenario`] (plant, initial state, [`crate::Push`],
//!   fall criterion), the closed-loop runner and its log.
//! - [`phase`]: LIP phase-plane trajectories for the phase portraits.
//! - [`demo`]: the demo's runs (`balance-sim demo --reduced`) and outputs.
//!
//! The names carry `Reduced` where the multibody simulator
//! ([`crate::multibody`]) has its own concept of the same role
//! ([`crate::multibody::Controller`], [`crate::multibody::Observation`],
//! [`crate::multibody::Command`]).

pub mod adapters;
pub mod controller;
pub mod demo;
pub mod phase;
pub mod plant;
pub mod scenario;

pub use controller::{ConstantCop, ReducedController, ReducedObservation};
pub use plant::{Plant, PlantModel, PlantSettings, PlantState, ReducedCommand};
pub use scenario::{FallCriterion, LogRow, Outcome, ReducedScenario, RunResult};
