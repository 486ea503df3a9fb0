//! # balance-sim
//!
//! Simulators that exercise `balance-core`: reduced models (LIP/IP-on-cart,
//! 3D LIP, LRWP) for the stabilizers of sections 5.4-5.7, scenarios and
//! plotting. The `balance-sim` binary is the command-line front.
#![deny(missing_docs)]
