//! The DCM generalized inverse (5.117)-(5.127) and the VRP generalized
//! inverse (section 5.10.5).
//!
//! # Reading of the chapter implemented here (`docs/errata.md`)
//!
//! - Loads are proportional to the **inverse** weights, as (5.121) and the
//!   weighted generalized inverse say. For two contacts (5.123) gives
//!   `w_R = dr . (r_X - r_R^ds)`, `w_L = -dr . (r_X - r_L^ds)` with
//!   `dr = r_L^ds - r_R^ds` (horizontal); the load shares are
//!   `s_R = w_L / (w_R + w_L)`, `s_L = w_R / (w_R + w_L)`, i.e. the inverse
//!   weights `W^-1 ~ diag(w_L, w_R)` (finite where `W` is singular, at the
//!   DS-area boundary `r_X = r_k^ds`: no NaN), and `w_R + w_L = |dr|^2 > 0`.
//!   `s_k` is the lever rule of the DCM's projection on the segment: `s_R = 1`
//!   at `r_R^ds`, 0 at `r_L^ds`; outside the segment it is clamped to
//!   `[0, 1]` (full unloading beyond the boundary; `saturated` is set).
//! - Three or more contacts (the chapter gives (5.123) for two only): the
//!   shares are the Wachspress generalized barycentric coordinates of the
//!   DCM's ground projection in the convex polygon of the DS points
//!   `r_k^ds` (for a triangle: ordinary barycentric coordinates). They are
//!   nonnegative, sum to one, reproduce the point (`sum s_k r_k^ds = r_X`),
//!   and on each edge reduce to the two-contact lever rule (5.123) of that
//!   edge's contacts, with zero share for the others: removing a contact
//!   whose share has reached zero leaves the distribution unchanged, so
//!   contact transitions are continuous. A DCM outside the polygon is
//!   projected onto its boundary (`saturated`). Computed in product form
//!   (no division by the vanishing edge areas), so the boundary gives no NaN.
//! - Final form (5.126), `W_k = w_k E_6` (friction, torsional and CoP
//!   allocation policies): every component of the net wrench (5.118) is
//!   shared by the same `s_k`, (5.121). The forces are `f_k = s_k f_C`; the
//!   net wrench uses exactly these forces (the sign of `docs/errata.md`),
//!   `m_net = m_C - sum_k (r_k - r_C) x f_k`, and `m_k = s_k m_net`. Then
//!   `C_c F = F_C` exactly: the chapter's "small error in the force
//!   component" does not arise in this reading (it appears if (5.118) is
//!   evaluated with other forces, e.g. measured ones, or if the full
//!   contact map is inverted, see [`DcmGi::distribute_full_map`]).
//!   Point contacts (hands) carry no moment: the moment shares are
//!   renormalized over the plane contacts.
//!
//! Indices run over the fixed capacity `NC` only.

use super::weighted::weighted_gi;
use crate::contact::{ContactSet, ContactShape, Wrench, force, moment, wrench};
use crate::math::float::atan2;
use crate::{Error, Result, Vec2, Vec3};
use nalgebra::Vector6;

/// Settings of [`DcmGi`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DcmGiSettings<const NC: usize> {
    /// `Delta r_k` per contact slot: the DS-area vertex of contact `k` in
    /// its contact frame `(x, y)` (m), constrained to the BoS (5.124); zero
    /// (the default, Fig. 5.23B) puts the vertex at the ankle/wrist
    /// projection. Must be zero for point contacts.
    pub ds_offsets: [Vec2; NC],
}

impl<const NC: usize> Default for DcmGiSettings<NC> {
    fn default() -> Self {
        Self {
            ds_offsets: [Vec2::zeros(); NC],
        }
    }
}

/// Result of [`DcmGi::distribute`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DcmGiOutput<const NC: usize> {
    /// Contact wrenches per slot (world axes, moments about `r_k`; zero for
    /// inactive slots); `C_c F = F_C`.
    pub wrenches: [Wrench; NC],
    /// Load shares `s_k` (the normalized inverse weights), sum 1.
    pub shares: [f64; NC],
    /// The net wrench (5.118) that was distributed.
    pub net: Wrench,
    /// True if the DCM was outside the DS area and was projected onto it.
    pub saturated: bool,
}

/// DCM generalized inverse body-wrench distribution (5.119)-(5.127); see
/// the module docs for the reading of the chapter and the extension to
/// three or more contacts.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DcmGi<const NC: usize> {
    settings: DcmGiSettings<NC>,
}

impl<const NC: usize> DcmGi<NC> {
    /// Validates the settings (finite offsets; the BoS condition (5.124)
    /// is checked per call against the contacts in use).
    pub fn new(settings: DcmGiSettings<NC>) -> Result<Self> {
        for d in &settings.ds_offsets {
            crate::error::finite_vec("ds_offsets", d)?;
        }
        Ok(Self { settings })
    }

    /// The settings.
    #[must_use]
    pub fn settings(&self) -> &DcmGiSettings<NC> {
        &self.settings
    }

    /// Ground projections of the DS points `r_k^ds = r_k + Delta r_k`
    /// (5.123) of the active contacts (world, m; zero for inactive slots).
    /// Errors: an offset outside its BoS (5.124), a nonzero offset of a
    /// point contact.
    #[allow(clippy::indexing_slicing)] // indices below the fixed capacity `NC` (`n <= NC` active contacts)
    pub fn ds_points(&self, set: &ContactSet<NC>) -> Result<[Vec2; NC]> {
        let mut out = [Vec2::zeros(); NC];
        for (i, c) in set.iter_active() {
            let d = self.settings.ds_offsets[i];
            match &c.shape {
                ContactShape::Plane(bos) => {
                    if bos.signed_distance(&d) < -1e-12 {
                        return Err(Error::InvalidSetting {
                            name: "ds_offsets",
                            reason: "Delta r_k must lie in the BoS (5.124)",
                        });
                    }
                }
                ContactShape::Point => {
                    if d != Vec2::zeros() {
                        return Err(Error::InvalidSetting {
                            name: "ds_offsets",
                            reason: "must be zero for a point contact",
                        });
                    }
                }
            }
            let p = c.position + c.rotation * Vec3::new(d.x, d.y, 0.0);
            out[i] = Vec2::new(p.x, p.y);
        }
        Ok(out)
    }

    /// Load shares `s_k` of the active contacts for the DCM `r_x` (world;
    /// only its ground projection enters) and whether it was outside the
    /// DS area. Errors: see [`Self::ds_points`]; no active contact; DS
    /// points that coincide (two contacts) or are not in strictly convex
    /// position (three or more).
    #[allow(clippy::indexing_slicing)] // indices below the fixed capacity `NC` (`n <= NC` active contacts)
    pub fn shares(&self, set: &ContactSet<NC>, r_x: &Vec3) -> Result<([f64; NC], bool)> {
        crate::error::finite_vec("r_x", r_x)?;
        let pts = self.ds_points(set)?;
        let x = Vec2::new(r_x.x, r_x.y);
        let mut idx = [0usize; NC];
        let mut n = 0;
        for (i, _) in set.iter_active() {
            idx[n] = i;
            n += 1;
        }
        let mut s = [0.0; NC];
        match n {
            0 => Err(Error::Infeasible {
                name: "dcm_gi: no active contact",
            }),
            1 => {
                s[idx[0]] = 1.0;
                Ok((s, false))
            }
            2 => {
                let (sr, sl, sat) = two_contact_shares(&x, &pts[idx[0]], &pts[idx[1]])?;
                s[idx[0]] = sr;
                s[idx[1]] = sl;
                Ok((s, sat))
            }
            _ => polygon_shares(&x, &pts, &mut idx, n, &mut s).map(|sat| (s, sat)),
        }
    }

    /// Inverse weights of the final form (5.126), normalized:
    /// `W_k^-1 = s_k E_6` (moment entries zero for point contacts), for use
    /// with [`super::weighted_gi`].
    #[allow(clippy::indexing_slicing)] // indices below the fixed capacity `NC` (`n <= NC` active contacts)
    pub fn inverse_weights(&self, set: &ContactSet<NC>, r_x: &Vec3) -> Result<[Vector6<f64>; NC]> {
        let (s, _) = self.shares(set, r_x)?;
        let mut w = [Vector6::zeros(); NC];
        for (i, c) in set.iter_active() {
            w[i] = Vector6::repeat(s[i]);
            if c.is_point() {
                w[i].fixed_rows_mut::<3>(3).fill(0.0);
            }
        }
        Ok(w)
    }

    /// DCM-GI distribution of the body wrench `body` about `r_c` for the
    /// DCM `r_x` (module docs): `f_k = s_k f_C`, `m_k = s_k m_net` with
    /// (5.118). Reproduces `body` exactly. Errors: as [`Self::shares`];
    /// [`Error::Infeasible`] if only point contacts carry load but the net
    /// moment is not zero.
    pub fn distribute(
        &self,
        set: &ContactSet<NC>,
        body: &Wrench,
        r_c: &Vec3,
        r_x: &Vec3,
    ) -> Result<DcmGiOutput<NC>> {
        crate::error::finite_vec("body wrench", body)?;
        crate::error::finite_vec("r_c", r_c)?;
        let (shares, saturated) = self.shares(set, r_x)?;
        distribute_with_shares(set, body, r_c, shares, saturated)
    }

    /// The literal (5.127) with the null-space term: the weighted
    /// generalized inverse of the full contact map (5.114) with the DCM-GI
    /// weights `W_k^-1 = s_k E_6`. It reproduces the body wrench exactly and
    /// shares the moments by `s_k`, but the forces deviate from `s_k f_C`
    /// (by `s_k (r_k - r_C) x y_m`, `y_m` the moment part of the 6x6 solve):
    /// this is the chapter's "error in the force component" relative to the
    /// distribution policy. Errors: as [`super::weighted_gi`].
    pub fn distribute_full_map(
        &self,
        set: &ContactSet<NC>,
        body: &Wrench,
        r_c: &Vec3,
        r_x: &Vec3,
        internal: Option<&[Wrench; NC]>,
    ) -> Result<[Wrench; NC]> {
        let w = self.inverse_weights(set, r_x)?;
        weighted_gi(set, body, r_c, &w, internal)
    }
}

/// VRP generalized inverse (section 5.10.5): the DCM-GI with the VRP
/// `r_vrp` in place of the DCM in (5.123) and the minimal DS area
/// (`Delta r_k = 0`). In the chapter's special state (double stance, zero
/// rate of angular momentum, net CoP = ground projection of the VRP on the
/// ankle line) it produces no ground-reaction moments.
pub fn vrp_gi<const NC: usize>(
    set: &ContactSet<NC>,
    body: &Wrench,
    r_c: &Vec3,
    r_vrp: &Vec3,
) -> Result<DcmGiOutput<NC>> {
    DcmGi::new(DcmGiSettings::default())?.distribute(set, body, r_c, r_vrp)
}

#[allow(clippy::indexing_slicing)] // indices below the fixed capacity `NC` (`n <= NC` active contacts)
fn distribute_with_shares<const NC: usize>(
    set: &ContactSet<NC>,
    body: &Wrench,
    r_c: &Vec3,
    shares: [f64; NC],
    saturated: bool,
) -> Result<DcmGiOutput<NC>> {
    let f_c = force(body);
    let mut forces = [Vec3::zeros(); NC];
    let mut plane_share = 0.0;
    for (i, c) in set.iter_active() {
        forces[i] = shares[i] * f_c;
        if !c.is_point() {
            plane_share += shares[i];
        }
    }
    let net = set.net_wrench(body, r_c, &forces)?;
    let m_net = moment(&net);
    let mut wrenches = [Wrench::zeros(); NC];
    let scale = 1e-9 * (1.0 + moment(body).norm() + f_c.norm() * (1.0 + r_c.norm()));
    if plane_share <= 1e-12 && m_net.norm() > scale {
        return Err(Error::Infeasible {
            name: "dcm_gi: net moment on point contacts only",
        });
    }
    for (i, c) in set.iter_active() {
        let m = if c.is_point() || plane_share <= 1e-12 {
            Vec3::zeros()
        } else {
            m_net * (shares[i] / plane_share)
        };
        wrenches[i] = wrench(&forces[i], &m);
    }
    Ok(DcmGiOutput {
        wrenches,
        shares,
        net,
        saturated,
    })
}

/// Two-contact shares from the raw weights (5.123) (inverse-weight
/// reading): returns `(s_R, s_L, saturated)`.
fn two_contact_shares(x: &Vec2, p_r: &Vec2, p_l: &Vec2) -> Result<(f64, f64, bool)> {
    let [w_r, w_l] = raw_weights_two(x, p_r, p_l);
    let sum = w_r + w_l; // = |dr|^2
    if sum.is_nan() || sum <= 1e-18 {
        return Err(Error::InvalidSetting {
            name: "dcm_gi: DS points",
            reason: "the DS points of two contacts must be apart",
        });
    }
    let s_r = w_l / sum;
    let sat = !(0.0..=1.0).contains(&s_r);
    let s_r = s_r.clamp(0.0, 1.0);
    Ok((s_r, 1.0 - s_r, sat))
}

/// The raw weights (5.123) of two contacts `[w_R, w_L]`, `s_R = 1`,
/// `s_L = -1`, `dr = r_L^ds - r_R^ds` (horizontal). They are singular
/// (zero) on the DS boundary; loads are proportional to the other
/// contact's weight (see the module docs).
#[must_use]
pub fn raw_weights_two(x: &Vec2, ds_r: &Vec2, ds_l: &Vec2) -> [f64; 2] {
    let dr = ds_l - ds_r;
    [dr.dot(&(x - ds_r)), -dr.dot(&(x - ds_l))]
}

#[inline]
fn cross2(a: &Vec2, b: &Vec2) -> f64 {
    a.x * b.y - a.y * b.x
}

/// Wachspress shares of `x` in the convex polygon of `pts[idx[..n]]`
/// (reordered counter-clockwise in place); returns `saturated`.
#[allow(clippy::indexing_slicing)] // indices below the fixed capacity `NC` (`n <= NC` active contacts)
fn polygon_shares<const NC: usize>(
    x: &Vec2,
    pts: &[Vec2; NC],
    idx: &mut [usize; NC],
    n: usize,
    s: &mut [f64; NC],
) -> Result<bool> {
    let order = &mut idx[..n];
    let centroid = order.iter().map(|&i| pts[i]).sum::<Vec2>() / n as f64;
    // Insertion sort by angle about the centroid (n <= NC is small).
    let ang = |i: usize| atan2(pts[i].y - centroid.y, pts[i].x - centroid.x);
    for a in 1..n {
        let mut b = a;
        while b > 0 && ang(order[b - 1]) > ang(order[b]) {
            order.swap(b - 1, b);
            b -= 1;
        }
    }
    let scale = order
        .iter()
        .map(|&i| (pts[i] - centroid).norm_squared())
        .fold(0.0, f64::max);
    let v = |k: usize| pts[order[k % n]];
    for k in 0..n {
        let c = cross2(&(v(k + 1) - v(k)), &(v(k + 2) - v(k + 1)));
        if c.is_nan() || c <= 1e-9 * scale {
            return Err(Error::InvalidSetting {
                name: "dcm_gi: DS points",
                reason: "DS points of 3+ contacts must be in strictly convex position",
            });
        }
    }
    // Edge areas A_j(x) = cross(v_j - x, v_{j+1} - x), positive inside.
    let mut a = [0.0; NC];
    let mut outside = false;
    for (j, aj) in a.iter_mut().enumerate().take(n) {
        *aj = cross2(&(v(j) - x), &(v(j + 1) - x));
        outside |= *aj < 0.0;
    }
    if outside {
        // Closest boundary point: edge j with parameter t.
        let mut best = (f64::INFINITY, 0usize, 0.0);
        for j in 0..n {
            let (p, q) = (v(j), v(j + 1));
            let d = q - p;
            let t = (d.dot(&(x - p)) / d.norm_squared()).clamp(0.0, 1.0);
            let dist = (p + d * t - x).norm_squared();
            if dist < best.0 {
                best = (dist, j, t);
            }
        }
        let (_, j, t) = best;
        s[order[j]] = 1.0 - t;
        s[order[(j + 1) % n]] = t;
        return Ok(true);
    }
    let mut total = 0.0;
    for i in 0..n {
        let prev = (i + n - 1) % n;
        let c_i = cross2(&(v(i) - v(prev)), &(v(i + 1) - v(i)));
        let mut l = c_i;
        for (j, aj) in a.iter().enumerate().take(n) {
            if j != prev && j != i {
                l *= aj;
            }
        }
        s[order[i]] = l;
        total += l;
    }
    if total.is_nan() || total <= 0.0 {
        return Err(Error::Singular {
            name: "dcm_gi: barycentric coordinates",
        });
    }
    for &i in order.iter() {
        s[i] /= total;
    }
    Ok(false)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::contact::Contact;
    use crate::test_support::flat_foot;
    use nalgebra::Matrix3;

    fn triple() -> ContactSet<4> {
        let mut s = ContactSet::<4>::new();
        s.insert(flat_foot(Vec3::new(-0.015, 0.04, 0.0))).unwrap();
        s.insert(flat_foot(Vec3::new(0.025, -0.04, 0.0))).unwrap();
        s.insert(Contact::point(Vec3::new(0.05, -0.215, 0.3), Matrix3::identity(), 0.5).unwrap())
            .unwrap();
        s
    }

    #[test]
    fn two_contact_shares_are_the_inverse_raw_weights() {
        let (r, l) = (Vec2::new(0.0, -0.04), Vec2::new(0.0, 0.04));
        let x = Vec2::new(0.01, -0.02);
        let [w_r, w_l] = raw_weights_two(&x, &r, &l);
        // w_R = dr . (x - r) = 0.08 * 0.02, w_L = 0.08 * 0.06.
        assert!((w_r - 0.0016).abs() < 1e-15 && (w_l - 0.0048).abs() < 1e-15);
        let (s_r, s_l, sat) = two_contact_shares(&x, &r, &l).unwrap();
        assert!((s_r - 0.75).abs() < 1e-12 && (s_l - 0.25).abs() < 1e-12 && !sat);
        // At the boundary r_X = r_R^ds: W singular (w_R = 0), shares finite: full load right.
        let (s_r, s_l, _) = two_contact_shares(&r, &r, &l).unwrap();
        assert_eq!((s_r, s_l), (1.0, 0.0));
        // Beyond it: clamped, saturated.
        let (s_r, _, sat) = two_contact_shares(&Vec2::new(0.0, -0.06), &r, &l).unwrap();
        assert_eq!(s_r, 1.0);
        assert!(sat);
    }

    #[test]
    fn triangle_shares_reproduce_the_point_and_reduce_to_edges() {
        let s = triple();
        let gi = DcmGi::new(DcmGiSettings::default()).unwrap();
        let pts = gi.ds_points(&s).unwrap();
        let x = Vec3::new(0.01, -0.03, 0.0);
        let (sh, sat) = gi.shares(&s, &x).unwrap();
        assert!(!sat);
        let back: Vec2 = (0..3).map(|k| pts[k] * sh[k]).sum();
        assert!((back - Vec2::new(x.x, x.y)).norm() < 1e-12);
        assert!((sh.iter().sum::<f64>() - 1.0).abs() < 1e-12);
        // On the right-ankle--hand edge (the 5.10.4 waypoint (30, -75) mm): left share 0,
        // the others the lever rule of that edge.
        let w = Vec3::new(0.030, -0.075, 0.0);
        let (sh, _) = gi.shares(&s, &w).unwrap();
        assert!(sh[0].abs() < 1e-12, "{sh:?}");
        let (s_r, s_h, _) = two_contact_shares(&Vec2::new(w.x, w.y), &pts[1], &pts[2]).unwrap();
        assert!((sh[1] - s_r).abs() < 1e-12 && (sh[2] - s_h).abs() < 1e-12);
        assert!((s_h - 0.2).abs() < 1e-12);
    }

    #[test]
    fn distribution_reproduces_the_body_wrench() {
        let s = triple();
        let gi = DcmGi::new(DcmGiSettings::default()).unwrap();
        let r_c = Vec3::new(0.012, -0.03, 0.27);
        let body = Wrench::new(1.5, -2.0, 70.0, 0.4, 0.3, -0.1);
        let out = gi
            .distribute(&s, &body, &r_c, &Vec3::new(0.015, -0.04, 0.0))
            .unwrap();
        assert!((s.body_wrench(&out.wrenches, &r_c).unwrap() - body).norm() < 1e-12);
        assert_eq!(moment(&out.wrenches[2]), Vec3::zeros());
    }

    #[test]
    fn non_convex_ds_points_are_rejected() {
        let mut s = ContactSet::<4>::new();
        for p in [
            Vec3::new(0.0, 0.0, 0.0),
            Vec3::new(0.1, 0.0, 0.0),
            Vec3::new(0.2, 0.0, 0.0),
        ] {
            s.insert(Contact::point(p, Matrix3::identity(), 0.5).unwrap())
                .unwrap();
        }
        let gi = DcmGi::new(DcmGiSettings::default()).unwrap();
        assert!(gi.shares(&s, &Vec3::zeros()).is_err());
    }

    #[test]
    fn offsets_outside_the_bos_are_rejected() {
        let s = triple();
        let mut st = DcmGiSettings::<4>::default();
        st.ds_offsets[0] = Vec2::new(0.1, 0.0);
        let gi = DcmGi::new(st).unwrap();
        assert!(gi.shares(&s, &Vec3::zeros()).is_err());
    }
}
