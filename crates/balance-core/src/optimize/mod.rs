//! Iterative optimization in balance control (5.14): the contact-wrench
//! QP/SOCP of 5.14.3, (5.177)-(5.181).
//!
//! - [`dense`]: a fixed-capacity, allocation-free Goldfarb-Idnani dual
//!   active-set QP (the algorithm of QuadProg++, which the chapter used for
//!   Table 5.3), warm-started from the previous active set; friction cones
//!   are linearized (inscribed pyramids).
//! - `conic` (feature `conic`, needs `std`): clarabel with exact
//!   second-order friction cones (5.14.2), set up once and re-solved with
//!   `update_*`.
//! - [`wrench`]: the contact-wrench problem (5.180) with the constraints
//!   F_SD, F_FC, F_FT, F_BoS and a minimum normal force, its relaxed form
//!   (5.181) as an option and as the automatic fallback, on either backend.
//!
//! ## Features
//!
//! The dense backend and the wrench problem are fixed-capacity (const
//! generics for variables, equalities and inequalities) and
//! allocation-free, so this module builds without `alloc` and without
//! `std`, like [`crate::math`]: a real-time loop on a `no_std` target gets
//! the QP too. Only the clarabel backend needs the `conic` feature (which
//! implies `std`); it allocates once, at setup.
//!
//! ## Conventions
//!
//! Wrenches are `[f; m]` (N, N m), those of [`crate::contact`]: every
//! contact wrench a solver returns ([`WrenchSolution::wrenches`]) acts on the
//! robot, in **world-aligned axes with the moment about the contact origin
//! `r_k`**, on both backends (the conic backend's variables are the local
//! wrenches `[R_k^T f; R_k^T m]`, converted back with
//! [`crate::contact::Contact::to_world`]; the local wrench of a solution is
//! [`crate::contact::Contact::to_local`]). The body wrench and
//! [`WrenchSolution::body_wrench_error`] are in world-aligned axes about the
//! reference point `r_C` (usually the CoM). Body wrench (5.117) with the net
//! moment sign of `docs/errata.md`: `m_C = sum_k m_k + (r_k - r_C) x f_k`.

#[cfg(feature = "conic")]
pub mod conic;
pub mod dense;
pub mod wrench;

#[cfg(feature = "conic")]
pub use conic::{ConicSettings, ConicWrenchQp};
pub use dense::{DenseQp, DenseQpSettings, KktResidual, QpInfo, QpProblem, QpStatus, kkt_residual};
pub use wrench::{
    DenseWrenchQp, Relaxation, TwoFootDenseWrenchQp, WrenchBackend, WrenchProblem, WrenchSettings,
    WrenchSolution, WrenchStatus,
};
