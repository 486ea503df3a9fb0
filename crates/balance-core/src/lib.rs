//! # balance-core
//!
//! The numeric core of humanoid balance control, following the chapter
//! "Balance Control" (sections 5.1-5.14). Every public item cites the
//! chapter's equation numbers so the code can be held against the book.
//!
//! ## Conventions
//!
//! - SI units, angles in radians, right-handed frames, `z` up, gravity
//!   [`GRAVITY`] = 9.81 m/s^2 along `-z` unless a function takes `g`.
//! - Per-tick functions (`step`, margins, classifiers) never allocate and
//!   never panic on caller data: bad input is an [`Error`], and settings are
//!   validated once at construction.
//! - Without default features the crate is `#![no_std]` and needs no
//!   allocator for [`math`], [`stability`] and [`stabilizer`].
//!
//! ## Modules
//!
//! | module | chapter |
//! |---|---|
//! | [`math`] | convex polygons `B r <= c` (4.32), pole placement, discretization, a small LP |
//! | [`stability`] | xCoM/ICP/DCM, margins, critical time, states A-D, stability regions, MOA sets (5.3, 5.5-5.7) |
//! | [`stabilizer`] | reduced-model stabilizers (5.4-5.8) |
#![no_std]
#![cfg_attr(
    not(test),
    deny(
        clippy::unwrap_used,
        clippy::expect_used,
        clippy::panic,
        clippy::indexing_slicing
    )
)]
#![deny(missing_docs)]

#[cfg(feature = "alloc")]
extern crate alloc;
#[cfg(feature = "std")]
extern crate std;

pub mod contact;
pub mod distribution;
mod error;
pub mod math;
#[cfg(feature = "alloc")]
pub mod model;
#[cfg(feature = "urdf")]
pub mod robots;
pub mod optimize;
pub mod stability;
pub mod stabilizer;
#[cfg(feature = "alloc")]
pub mod wholebody;

pub use error::{Error, Result};

/// Standard gravity used throughout, in m/s^2 (`g` of the chapter).
///
/// The chapter's data set (5.17) prints `omega = 5.94 1/s` for
/// `z_g = 0.279 m`; with this `g` one gets `sqrt(9.81/0.279) = 5.9297 1/s`
/// (see `shared/ERRATA.md`): omega is always computed, never hard-coded.
pub const GRAVITY: f64 = 9.81;

/// Two-dimensional vector (ground-plane points: gCoM, CoP, xCoM), in meters.
pub type Vec2 = nalgebra::Vector2<f64>;
/// Three-dimensional vector (CoM, DCM, VRP, forces), SI units.
pub type Vec3 = nalgebra::Vector3<f64>;
