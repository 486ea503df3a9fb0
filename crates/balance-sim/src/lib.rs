//! # balance-sim
//!
//! Simulators that exercise `balance-core`: reduced models (LIP/IP-on-cart,
//! 3D LIP, 3D point mass, LRWP) for the stabilizers of sections 5.4-5.7,
//! scenarios, CSV logs and SVG plots. The `balance-sim` binary is the
//! command-line front (`balance-sim demo`).
//!
//! - [`plant`]: the reduced-model plants (RK4), the HOAP-2 data set (5.17),
//!   CoP limited to the BoS, GRF lag (5.32), reaction-wheel moment (5.60).
//! - [`controller`]: the [`controller::Controller`] trait.
//! - [`adapters`]: a `Controller` for every stabilizer of
//!   `balance_core::stabilizer`.
//! - [`scenario`]: pushes, fall criterion, the closed-loop runner and logs.
//! - [`svg`]: a small dependency-free SVG writer.
//! - [`plots`]: phase portraits (Figs. 5.5, 5.9, 5.13) and run plots.
//! - [`demo`]: the demo's runs and outputs.
//! - [`multibody`]: the rapier3d-f64 multibody simulator of the whole robot.
#![deny(missing_docs)]

pub mod adapters;
pub mod controller;
pub mod demo;
pub mod mbdemo;
pub mod multibody;
pub mod plant;
pub mod plots;
pub mod scenario;
pub mod svg;
pub mod wholebody;

use std::fmt;

/// Errors of the simulator.
#[derive(Debug)]
#[non_exhaustive]
pub enum SimError {
    /// An error of `balance-core` (stabilizer settings, polygons).
    Core(balance_core::Error),
    /// An invalid simulator setting.
    Setting(String),
    /// An I/O error with the path involved.
    Io(String, std::io::Error),
}

impl fmt::Display for SimError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::Core(e) => write!(f, "balance-core: {e}"),
            Self::Setting(s) => write!(f, "invalid setting: {s}"),
            Self::Io(p, e) => write!(f, "{p}: {e}"),
        }
    }
}

impl std::error::Error for SimError {}

impl From<balance_core::Error> for SimError {
    fn from(e: balance_core::Error) -> Self {
        Self::Core(e)
    }
}
