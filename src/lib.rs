//! # humanoid-balance
//!
//! Facade over the workspace: [`core`] is `balance-core` (stability analysis,
//! stabilizers, rigid-body dynamics, contacts, wrench distribution,
//! whole-body control and QPs), [`sim`] is `balance-sim` (simulators). The root package also owns the cross-crate
//! integration tests in `tests/` and the criterion benches in `benches/`.
#![deny(missing_docs)]

pub use balance_core as core;
pub use balance_sim as sim;
