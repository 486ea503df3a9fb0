//! Replay of the multicontact example of section 5.10.4 (Fig. 5.26,
//! Fig. 5.27 B-D) without the simulator: the DCM moves along fifth-order
//! splines through the chapter's waypoints and the quasi-static body
//! wrench (gravity through the CoM above the DCM; optionally with the
//! CoM's acceleration, [`ReplayBodyWrench`]) is distributed by the DCM-GI
//! with `Delta r_k = 0` (or the VRP-GI, [`ReplayDistributor`]) over the
//! triple-support (TS: both feet plus the right hand), then double-support
//! (DS: right foot and hand), then single-support (SS: right foot) contact
//! sets. Contacts are in slot order `[left foot, right foot, hand]`
//! everywhere (wrenches, forces, moments, shares).
//!
//! # Geometry (the chapter does not give it; `docs/errata.md`)
//!
//! The waypoints force part of it: the hand can be fully unloaded at 9 s
//! only if `(25, -40)` mm is the right ankle, and the left foot at 7 s only
//! if `(30, -75)` mm lies on the segment from the right ankle to the hand.
//! We put the hand at `(50, -215)` mm (the segment's direction
//! `(5, -35)` from the right ankle, five times; the waypoint is then at
//! one fifth of the way, hand share 0.2 at 7 s). The left ankle is at
//! `(-15, 40)` mm: with the left foot at `y = +40` mm, the start
//! `(0, 0)` is inside the TS triangle (all three contacts loaded, as in a
//! TS posture) only for `-25 mm < x_L < 13.6 mm`. Feet: HOAP-2 BoS
//! `(58, -40, 31.5, -31.5)` mm about the ankle projections; hand: point
//! contact 0.3 m above the ground on a surface inclined by 20 degrees.
//! Robot mass 7 kg, CoM height 0.279 m (the chapter's data set (5.17)).
//!
//! Indices run over the fixed three contacts only.

use super::dcm_gi::{DcmGi, DcmGiSettings, vrp_gi};
use crate::contact::{Contact, ContactSet, Wrench, force, moment};
use crate::error::check_finite;
use crate::math::ConvexPolygon;
use crate::math::float::{cos, sin, sqrt};
use crate::{Error, GRAVITY, Result, Vec3};
use nalgebra::Matrix3;

/// Start of the first DCM spline (s).
pub const REPLAY_T0: f64 = 3.0;
/// Left-foot unloading time (s).
pub const REPLAY_T1: f64 = 7.0;
/// Hand unloading time (s).
pub const REPLAY_T2: f64 = 9.0;

/// The body wrench the replay distributes.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ReplayBodyWrench {
    /// Gravity's reaction through the CoM held above the DCM,
    /// `F_C = [0, 0, m g; 0]` (the example's quasi-static reading; default).
    QuasiStatic,
    /// The CoM follows the DCM spline at `com_height` and the body wrench
    /// carries its acceleration: `f_C = m (g e_z + rddot_X)`, no moment about
    /// the CoM (Newton's law in (5.103) with zero rate of angular momentum).
    Inertial,
}

/// The distributor of the replay.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ReplayDistributor {
    /// DCM-GI (5.119)-(5.127) with `Delta r_k = 0` at the DCM (default).
    DcmGi,
    /// VRP-GI (5.10.5) at the VRP `r_X - rdot_X / omega` of the DCM spline
    /// (`omega = sqrt(g / com_height)`).
    VrpGi,
}

/// The geometry, mass and models of the replay (defaults: see the module
/// docs).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ReplayGeometry {
    /// Left ankle projection (world, m).
    pub left_ankle: Vec3,
    /// Right ankle projection (world, m).
    pub right_ankle: Vec3,
    /// Hand contact point (world, m).
    pub hand: Vec3,
    /// Inclination of the hand's contact surface about the world `x` axis
    /// (rad; the normal leans toward `+y`).
    pub hand_tilt: f64,
    /// Foot BoS `(x_max, x_min, y_max, y_min)` about the ankle (m).
    pub foot_bos: [f64; 4],
    /// DCM waypoints at [`REPLAY_T0`], [`REPLAY_T1`], [`REPLAY_T2`] (m).
    pub waypoints: [Vec3; 3],
    /// Robot mass (kg).
    pub mass: f64,
    /// CoM height above the ground (m).
    pub com_height: f64,
    /// The body wrench model.
    pub body_wrench: ReplayBodyWrench,
    /// The distributor.
    pub distributor: ReplayDistributor,
}

impl Default for ReplayGeometry {
    fn default() -> Self {
        Self {
            left_ankle: Vec3::new(-0.015, 0.040, 0.0),
            right_ankle: Vec3::new(0.025, -0.040, 0.0),
            hand: Vec3::new(0.050, -0.215, 0.300),
            hand_tilt: 20f64.to_radians(),
            foot_bos: [0.058, -0.040, 0.0315, -0.0315],
            waypoints: [
                Vec3::zeros(),
                Vec3::new(0.030, -0.075, 0.0),
                Vec3::new(0.025, -0.040, 0.0),
            ],
            mass: 7.0,
            com_height: 0.279,
            body_wrench: ReplayBodyWrench::QuasiStatic,
            distributor: ReplayDistributor::DcmGi,
        }
    }
}

/// One sample of the replay.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ReplaySample {
    /// Time (s).
    pub t: f64,
    /// DCM (world, m).
    pub dcm: Vec3,
    /// Contact forces `[left foot, right foot, hand]` (world, N; zero when
    /// the contact is not in the set).
    pub forces: [Vec3; 3],
    /// Contact moments `[left foot, right foot, hand]` (world axes, N m,
    /// about each contact origin; the hand's is zero, a point contact).
    pub moments: [Vec3; 3],
    /// Load shares `[left, right, hand]`.
    pub shares: [f64; 3],
    /// Number of contacts in the set: 3 (TS), 2 (DS), 1 (SS).
    pub contacts: u8,
}

/// Quintic rest-to-rest blend `10 s^3 - 15 s^4 + 6 s^5` (zero velocity and
/// acceleration at both ends).
fn blend(s: f64) -> f64 {
    let s = s.clamp(0.0, 1.0);
    s * s * s * (10.0 + s * (-15.0 + 6.0 * s))
}

/// First and second derivatives of [`blend`] with respect to `s`.
fn blend_rates(s: f64) -> (f64, f64) {
    if !(0.0..=1.0).contains(&s) {
        return (0.0, 0.0);
    }
    let u = 1.0 - s;
    (30.0 * s * s * u * u, 60.0 * s * u * (1.0 - 2.0 * s))
}

/// The DCM spline at `t`: position, velocity, acceleration (world).
fn dcm_at(g: &ReplayGeometry, t: f64) -> (Vec3, Vec3, Vec3) {
    let [a, b, c] = g.waypoints;
    let (from, to, t0, t1) = if t <= REPLAY_T1 {
        (a, b, REPLAY_T0, REPLAY_T1)
    } else {
        (b, c, REPLAY_T1, REPLAY_T2)
    };
    let span = t1 - t0;
    let s = (t - t0) / span;
    let (ds, dds) = blend_rates(s);
    let d = to - from;
    (
        from + d * blend(s),
        d * (ds / span),
        d * (dds / (span * span)),
    )
}

/// The replay's state at time `t` (s): TS for `t < 7`, DS for
/// `7 <= t < 9`, SS afterwards (each contact is removed when its share
/// has reached zero).
pub fn replay_sample(g: &ReplayGeometry, t: f64) -> Result<ReplaySample> {
    crate::error::finite("t", t)?;
    crate::error::positive("mass", g.mass)?;
    crate::error::positive("com_height", g.com_height)?;
    crate::error::finite("hand_tilt", g.hand_tilt)?;
    let [x_max, x_min, y_max, y_min] = g.foot_bos;
    let bos = ConvexPolygon::rectangle(x_min, x_max, y_min, y_max)?;
    let (sn, cs) = (sin(g.hand_tilt), cos(g.hand_tilt));
    // Rotation about x by -tilt: the normal (column 2) is (0, sin, cos).
    let tilt = Matrix3::new(1.0, 0.0, 0.0, 0.0, cs, sn, 0.0, -sn, cs);
    let mut set = ContactSet::<3>::new();
    set.insert(Contact::plane(
        g.left_ankle,
        Matrix3::identity(),
        bos,
        0.7,
        0.02,
    )?)?;
    set.insert(Contact::plane(
        g.right_ankle,
        Matrix3::identity(),
        bos,
        0.7,
        0.02,
    )?)?;
    set.insert(Contact::point(g.hand, tilt, 0.5)?)?;
    let mut contacts = 3;
    if t >= REPLAY_T1 {
        set.set_active(0, false)?;
        contacts = 2;
    }
    if t >= REPLAY_T2 {
        set.set_active(2, false)?;
        contacts = 1;
    }
    let (dcm, dcm_rate, dcm_acc) = dcm_at(g, t);
    // The CoM above the DCM; the body wrench is gravity's reaction, plus the
    // CoM's acceleration in the inertial model.
    let r_c = Vec3::new(dcm.x, dcm.y, g.left_ankle.z + g.com_height);
    let acc = match g.body_wrench {
        ReplayBodyWrench::QuasiStatic => Vec3::zeros(),
        ReplayBodyWrench::Inertial => Vec3::new(dcm_acc.x, dcm_acc.y, 0.0),
    };
    let f = (acc + Vec3::new(0.0, 0.0, GRAVITY)) * g.mass;
    let body = Wrench::new(f.x, f.y, f.z, 0.0, 0.0, 0.0);
    let out = match g.distributor {
        ReplayDistributor::DcmGi => {
            DcmGi::new(DcmGiSettings::default())?.distribute(&set, &body, &r_c, &dcm)?
        }
        ReplayDistributor::VrpGi => {
            let omega = sqrt(GRAVITY / g.com_height);
            vrp_gi(&set, &body, &r_c, &(dcm - dcm_rate / omega))?
        }
    };
    Ok(ReplaySample {
        t,
        dcm,
        forces: [
            force(&out.wrenches[0]),
            force(&out.wrenches[1]),
            force(&out.wrenches[2]),
        ],
        moments: [
            moment(&out.wrenches[0]),
            moment(&out.wrenches[1]),
            moment(&out.wrenches[2]),
        ],
        shares: [out.shares[0], out.shares[1], out.shares[2]],
        contacts,
    })
}

/// Samples the replay uniformly on `[t_start, t_end]` into `out` (as many
/// samples as `out` holds, endpoints included) and returns their number.
/// Allocation-free (the caller owns the buffer). Errors: non-finite or
/// reversed times, fewer than two slots.
pub fn sample_replay(
    g: &ReplayGeometry,
    t_start: f64,
    t_end: f64,
    out: &mut [ReplaySample],
) -> Result<usize> {
    check_finite!(t_start, t_end);
    if t_end <= t_start || out.len() < 2 {
        return Err(Error::InvalidSetting {
            name: "sample_replay",
            reason: "needs t_end > t_start and at least two samples",
        });
    }
    let n = out.len();
    let dt = (t_end - t_start) / (n - 1) as f64;
    for (k, s) in out.iter_mut().enumerate() {
        *s = replay_sample(g, t_start + dt * k as f64)?;
    }
    Ok(n)
}
