//! # balance-core
//!
//! The numeric core of humanoid balance control, following the chapter
//! "Balance Control" (sections 5.1-5.14). Every public item cites the
//! chapter's equation numbers so the code can be held against the book;
//! where the text is inconsistent the code implements the consistent
//! reading and says so (the list is `docs/errata.md` in the repository).
//!
//! ## Conventions
//!
//! - SI units, angles in radians, right-handed frames, `z` up, gravity
//!   [`GRAVITY`] = 9.81 m/s^2 along `-z` unless a function takes `g`.
//! - A [`Wrench`] is `[force; moment]`; contact wrenches are the reactions
//!   acting on the robot, in world-aligned axes with the moment about the
//!   contact origin `r_k` (see [`contact`]).
//! - Configurations and velocities follow Pinocchio (see [`model`]).
//! - Per-tick functions (`step`, `solve`, `distribute`, margins, the
//!   dynamics algorithms) never allocate and never panic on caller data:
//!   bad input is an [`Error`] (model construction: [`model::ModelError`]),
//!   and settings are validated once at construction. Capacities are const
//!   generics (`NC` contacts) with an active mask; a full capacity is an
//!   error value.
//!
//! ## Modules
//!
//! | module | contents | chapter |
//! |---|---|---|
//! | [`math`] | convex polygons `B r <= c` (4.32), spatial algebra, pole placement, discretization, a small LP | ch. 2-4 notation, 5.7 |
//! | [`stability`] | xCoM/ICP/DCM, margins, critical time, states A-D, stability regions, MOA sets | 5.3, 5.5-5.7 |
//! | [`stabilizer`] | reduced-model stabilizers: ankle PD, ZMP manipulation, best CoM-ZMP, GRF lag, TPCC, ICP, DCM, CMP, CRB tracking, MOA regulator | 5.4-5.8 |
//! | [`model`] | rigid-body model and algorithms (FK, Jacobians, CoM, CRBA, RNEA, centroidal map, mixed quasivelocity), URDF loading (feature `alloc`, `urdf`) | ch. 2-4, used by 5.8-5.14 |
//! | [`robots`] | the bundled HOAP-2-like robot: its numbers and the chapter's data set of the reduced models; its model (feature `urdf`) | data set (5.17), 5.10.4 |
//! | [`contact`] | point/plane contacts, friction cone (3.9), torsion (3.11), CoP-in-BoS (4.32), contact map (5.117), net wrench (5.118), contact consistency; contact Jacobians (feature `alloc`) | 5.9, 5.10 |
//! | [`distribution`] | noniterative body-wrench distribution: weighted GI (5.114), multi-point, ZMP distributor (5.115), proportional (5.116), DCM-GI (5.119-5.127), VRP-GI, the 5.10.4 replay; joint-torque based (5.129-5.134, feature `alloc`) | 5.10 |
//! | [`wholebody`] | JSID (5.110), (5.111), null-space damping and the Fig. 5.25 controller (5.128), constrained forward dynamics; pseudoinverses, projectors and task priorities, resolved momentum (5.85)-(5.87), RAM/V (5.92)-(5.100) (feature `alloc`) | 5.8, 5.9, 5.10.4 |
//! | [`optimize`] | the contact-wrench QP/SOCP (5.177)-(5.181): dense active-set backend (`no_std`), clarabel backend (feature `conic`) | 5.14 |
//!
//! ## Layers
//!
//! Modules import only from modules below them:
//! `math` <- `model` <- `contact` <- `distribution` <- `wholebody` <-
//! `optimize`, and `math` <- `stability` <- `stabilizer` (used by
//! `wholebody`); [`robots`] sits on `model` and `stability`. The crate's [`Error`] is shared
//! by all of them.
//!
//! ## Features
//!
//! - `std` (default): float functions from the standard library; implies
//!   `alloc`.
//! - `alloc`: [`model`], [`wholebody`], [`contact::ContactJacobians`] and
//!   [`distribution::joint_torque`], whose buffers are allocated once at
//!   construction (never per tick).
//! - `urdf` (implies `std`): `Model::from_urdf_str` / `from_urdf_file` and
//!   the bundled robot's model (`robots::hoap2`).
//! - `conic` (implies `std`): the clarabel backend of [`optimize`] (exact
//!   second-order friction cones).
//!
//! Without default features the crate is `no_std` and needs no allocator
//! for [`math`], [`stability`], [`stabilizer`], [`contact`],
//! [`distribution`] (its fixed-size methods), [`optimize`] (dense
//! backend) and [`robots`] (its numbers and data set).
//!
//! ## Example
//!
//! ```
//! use balance_core::{Contact, ContactSet, ConvexPolygon, Vec3, Wrench};
//! use balance_core::distribution::{DcmGi, DcmGiSettings};
//! use nalgebra::Matrix3;
//!
//! // Two HOAP-2 feet (BoS (58, -40, 31.5, -31.5) mm about the ankle, 5.10.4).
//! let bos = ConvexPolygon::rectangle(-0.040, 0.058, -0.0315, 0.0315).unwrap();
//! let mut feet = ContactSet::<2>::new();
//! for y in [0.044, -0.044] {
//!     let c = Contact::plane(Vec3::new(0.0, y, 0.0), Matrix3::identity(), bos, 0.7, 0.02);
//!     feet.insert(c.unwrap()).unwrap();
//! }
//! // Gravity's reaction through a CoM over the left ankle, the DCM there too
//! // (at rest): DCM-GI (5.127) puts all the load on the left foot.
//! let body = Wrench::new(0.0, 0.0, 7.0 * balance_core::GRAVITY, 0.0, 0.0, 0.0);
//! let r_c = Vec3::new(0.0, 0.044, 0.279);
//! let out = DcmGi::new(DcmGiSettings::default())
//!     .unwrap()
//!     .distribute(&feet, &body, &r_c, &r_c)
//!     .unwrap();
//! assert!((out.shares[0] - 1.0).abs() < 1e-12);
//! assert!((feet.body_wrench(&out.wrenches, &r_c).unwrap() - body).norm() < 1e-9);
//! ```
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
pub mod optimize;
pub mod robots;
pub mod stability;
pub mod stabilizer;
#[cfg(test)]
mod test_support;
#[cfg(feature = "alloc")]
pub mod wholebody;

pub use contact::{Contact, ContactSet, ContactShape};
pub use error::{Error, PolygonError, Result};
pub use math::ConvexPolygon;
#[cfg(feature = "alloc")]
pub use model::{Data, Model, ModelError};

/// Standard gravity used throughout, in m/s^2 (`g` of the chapter).
///
/// The chapter's data set (5.17) prints `omega = 5.94 1/s` for
/// `z_g = 0.279 m`; with this `g` one gets `sqrt(9.81/0.279) = 5.9297 1/s`
/// (`docs/errata.md`): omega is always computed, never hard-coded.
pub const GRAVITY: f64 = 9.81;

/// Two-dimensional vector (ground-plane points: gCoM, CoP, xCoM), in meters.
pub type Vec2 = nalgebra::Vector2<f64>;
/// Three-dimensional vector (CoM, DCM, VRP, forces), SI units.
pub type Vec3 = nalgebra::Vector3<f64>;
/// A wrench `[force; moment]` (N, N m); contact wrenches act on the robot,
/// in world-aligned axes with the moment about the contact origin (the
/// conventions of [`contact`]).
pub type Wrench = nalgebra::Vector6<f64>;
