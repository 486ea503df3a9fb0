//! Noniterative body-wrench distribution (section 5.10): the weighted
//! generalized inverse of the contact map with the internal-wrench
//! null-space term (5.114), the multi-point pseudoinverse distribution with
//! a net CoP (5.10.1), the ZMP distributor (5.10.2, (5.115)), the
//! proportional distribution (5.116), the DCM generalized inverse
//! (5.117)-(5.127) and the VRP generalized inverse (5.10.5), plus a
//! replay of the multicontact example of section 5.10.4; with `alloc`, the
//! joint-torque-based contact wrench optimization (5.129)-(5.134) on the
//! dynamics model ([`joint_torque`]).
//!
//! Conventions are those of [`crate::contact`]: wrenches `[force; moment]`,
//! reactions on the robot, contact wrenches in world axes with the moment
//! about the contact frame origin `r_k`, the body wrench `F_C` about the
//! point `r_C` (the CoM), `F_C = C_c F` with (5.117). Every distributor
//! takes a [`crate::contact::ContactSet`] and returns one wrench per slot,
//! in slot order (zero for inactive slots); the two-contact ones
//! ([`proportional`], [`zmp_distributor`], [`eta_lever`]) use its two
//! active contacts, the first in slot order getting the ratio `eta` /
//! `alpha`. Point contacts never receive a moment: a request that would give
//! one is an error.
//!
//! Every function outside [`joint_torque`] is fixed-size, allocation-free
//! and `no_std`; the only matrix solves are 6x6 (Cholesky), 3x3 and 2x2,
//! each with a singularity test that returns [`crate::Error::Singular`]
//! instead of a NaN. [`joint_torque`] allocates its workspace once at
//! construction and nothing per call.

mod dcm_gi;
#[cfg(feature = "alloc")]
pub mod joint_torque;
mod multipoint;
mod replay;
mod two_feet;
mod weighted;

pub use dcm_gi::{DcmGi, DcmGiOutput, DcmGiSettings, raw_weights_two, vrp_gi};
pub use multipoint::multi_point_pseudoinverse;
pub use replay::{
    REPLAY_T0, REPLAY_T1, REPLAY_T2, ReplayBodyWrench, ReplayDistributor, ReplayGeometry,
    ReplaySample, replay_sample, sample_replay,
};
pub use two_feet::{
    ZmpDistribution, eta_lever, proportional, proportional_eta_bounds, zmp_distributor,
};
pub use weighted::{pseudoinverse, weighted_gi};
