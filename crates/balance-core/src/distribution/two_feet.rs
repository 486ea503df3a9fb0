//! Two-foot distributions: the proportional distribution (5.116) with its
//! bounds on `eta`, and the ZMP distributor (5.10.2) with (5.115).

use crate::contact::{Contact, ContactShape, Wrench, cop_of_wrench, force, moment, wrench};
use crate::{Error, Result, Vec2, Vec3};

/// Proportional distribution (5.116) over a right and a left contact:
/// `f_r = eta f_C`, `f_l = (1 - eta) f_C`, and the moments split by the
/// same ratio, `m_r = eta m_net`, `m_l = (1 - eta) m_net`.
///
/// About which point the total moment is split (the chapter leaves it
/// open, `docs/errata.md`): `m_net` is the net moment (5.118) of the
/// distributed forces, `m_net = m_C - sum_k (r_k - r_C) x f_k`, i.e. the
/// body moment transferred to the force-weighted point
/// `r_eta = eta r_r + (1 - eta) r_l` on the ankle segment; each foot's
/// share is its ankle moment (about its contact origin). With this choice
/// the result reproduces the body wrench exactly for every `eta`.
///
/// Returns `[right, left]`. Errors: non-finite input, `eta` outside `[0, 1]`.
pub fn proportional(
    right: &Contact,
    left: &Contact,
    body: &Wrench,
    r_c: &Vec3,
    eta: f64,
) -> Result<[Wrench; 2]> {
    crate::error::finite_vec("body wrench", body)?;
    crate::error::finite_vec("r_c", r_c)?;
    crate::error::finite("eta", eta)?;
    if !(0.0..=1.0).contains(&eta) {
        return Err(Error::InvalidSetting {
            name: "eta",
            reason: "must be in [0, 1]",
        });
    }
    let f = force(body);
    let m_net = moment(body)
        - (right.position - r_c).cross(&(eta * f))
        - (left.position - r_c).cross(&((1.0 - eta) * f));
    Ok([
        wrench(&(eta * f), &(eta * m_net)),
        wrench(&((1.0 - eta) * f), &((1.0 - eta) * m_net)),
    ])
}

/// The statics-consistent ratio for (5.116): the lever rule of the ground
/// projection of `point` (e.g. the CoM or the net CoP) on the segment from
/// the left to the right contact origin, clamped to `[0, 1]`:
/// `eta = 1` over the right ankle, `0` over the left.
/// Errors: non-finite input, coincident contact origins.
pub fn eta_lever(point: &Vec3, r_right: &Vec3, r_left: &Vec3) -> Result<f64> {
    crate::error::finite_vec("point", point)?;
    crate::error::finite_vec("r_right", r_right)?;
    crate::error::finite_vec("r_left", r_left)?;
    let d = Vec2::new(r_left.x - r_right.x, r_left.y - r_right.y);
    let n2 = d.norm_squared();
    if n2 < 1e-18 {
        return Err(Error::InvalidSetting {
            name: "r_right, r_left",
            reason: "contact origins must be apart",
        });
    }
    let t = d.dot(&Vec2::new(point.x - r_right.x, point.y - r_right.y)) / n2;
    Ok((1.0 - t).clamp(0.0, 1.0))
}

/// The interval `[eta_min, eta_max]` of ratios for which the proportional
/// distribution keeps both local CoPs in their BoS (4.32) and both
/// torsional-friction conditions (3.11) (the bounds of [89] the chapter
/// mentions, derived here from the moment split of [`proportional`]).
///
/// With that split, foot `k`'s local CoP is `(-m_y, m_x)/f_n` of the
/// (rotated) net moment and force, independent of its own share but affine
/// in `eta` through `m_net(eta) = m_C - (r_l - r_C) x f_C - eta (r_r - r_l) x f_C`;
/// every constraint row is affine in `eta`, so the admissible set is an
/// interval. The rows of a foot are imposed on the whole interval (closed,
/// conservative): the endpoint at which a foot is fully unloaded (`eta = 0`
/// or `1`) can be admissible by itself even when excluded here.
/// The friction cone needs no bound: (5.116) scales the net force, so each
/// foot sees the net force's direction.
///
/// Errors: non-finite input, a point contact, [`Error::Infeasible`] if no
/// `eta` in `[0, 1]` satisfies all rows or the net normal force is `<= 0`.
pub fn proportional_eta_bounds(
    right: &Contact,
    left: &Contact,
    body: &Wrench,
    r_c: &Vec3,
) -> Result<(f64, f64)> {
    crate::error::finite_vec("body wrench", body)?;
    crate::error::finite_vec("r_c", r_c)?;
    let f = force(body);
    let m0 = moment(body) - (left.position - r_c).cross(&f);
    let m1 = -(right.position - left.position).cross(&f);
    let (mut lo, mut hi) = (0.0_f64, 1.0_f64);
    for c in [right, left] {
        let ContactShape::Plane(bos) = &c.shape else {
            return Err(Error::InvalidSetting {
                name: "proportional",
                reason: "needs two plane contacts",
            });
        };
        let rt = c.rotation.transpose();
        let fl = rt * f;
        if fl.z.is_nan() || fl.z <= 1e-9 {
            return Err(Error::Infeasible {
                name: "proportional: normal force <= 0",
            });
        }
        let a0 = rt * m0;
        let a1 = rt * m1;
        // Row: a + b eta <= 0.
        let mut apply = |a: f64, b: f64| {
            if b.abs() < 1e-15 {
                if a > 1e-12 {
                    hi = f64::NEG_INFINITY;
                }
            } else if b > 0.0 {
                hi = hi.min(-a / b);
            } else {
                lo = lo.max(-a / b);
            }
        };
        for (n, cc) in bos.half_planes() {
            // n . (-m_y, m_x) - c f_n <= 0.
            apply(n.y * a0.x - n.x * a0.y - cc * fl.z, n.y * a1.x - n.x * a1.y);
        }
        apply(a0.z - c.gamma * fl.z, a1.z);
        apply(-a0.z - c.gamma * fl.z, -a1.z);
    }
    if lo <= hi && lo.is_finite() && hi.is_finite() {
        Ok((lo, hi))
    } else {
        Err(Error::Infeasible {
            name: "proportional eta bounds",
        })
    }
}

/// Output of [`zmp_distributor`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ZmpDistribution {
    /// `[right, left]` contact wrenches (world axes, moments about the
    /// contact origins).
    pub wrenches: [Wrench; 2],
    /// Force ratio `alpha` of the right foot (`f_r = alpha f_C`).
    pub alpha: f64,
    /// Desired net CoP (world, on the ground plane of the right contact).
    pub cop: Vec3,
    /// Desired local CoPs `[right, left]` (world): the points of each BoS
    /// closest to the net CoP.
    pub local_cops: [Vec3; 2],
    /// True if the net CoP is inside one foot's BoS (discrete loading).
    pub single_support: bool,
}

/// ZMP distributor (5.10.2) over a right and a left plane contact.
///
/// The desired net CoP `p` is that of the body wrench (on the ground plane
/// at the right contact's height). Its closest points `q_r`, `q_l` in the
/// two BoS are the desired local CoPs. The force-ratio heuristic is
/// `alpha = d_l / (d_r + d_l)` with `d_k = |p - q_k|`: inside foot `k`'s
/// BoS that foot is fully loaded (`alpha` is 1 or 0, the discrete
/// distribution the chapter describes); between the feet the ratio is the
/// relative distance. Forces `f_r = alpha f_C`, `f_l = (1 - alpha) f_C`;
/// ankle moments (5.115) from the local CoPs, `m_k = (q_k - r_k) x f_k`
/// (this is the reaction moment on the robot; the chapter's
/// `(r_A - r_P) x f` is its negative, the ankle torque), plus the residual
/// `m_net - sum_k m_k` split by the same ratio (the heuristic torque split),
/// so that the body wrench is reproduced exactly.
///
/// Errors: non-finite input, point contacts, a net vertical force `<= 0`.
pub fn zmp_distributor(
    right: &Contact,
    left: &Contact,
    body: &Wrench,
    r_c: &Vec3,
) -> Result<ZmpDistribution> {
    let p = cop_of_wrench(body, r_c, right.position.z)?;
    let mut d = [0.0; 2];
    let mut q = [Vec3::zeros(); 2];
    for ((c, dk), qk) in [right, left]
        .into_iter()
        .zip(d.iter_mut())
        .zip(q.iter_mut())
    {
        let ContactShape::Plane(bos) = &c.shape else {
            return Err(Error::InvalidSetting {
                name: "zmp_distributor",
                reason: "needs two plane contacts",
            });
        };
        let local = c.rotation.transpose() * (p - c.position);
        let l2 = Vec2::new(local.x, local.y);
        let pr = bos.project(&l2);
        *qk = c.position + c.rotation * Vec3::new(pr.x, pr.y, 0.0);
        *dk = (*qk - p).norm();
    }
    let [d_r, d_l] = d;
    let alpha = if d_r + d_l > 0.0 {
        d_l / (d_r + d_l)
    } else {
        0.5
    };
    let single_support = d_r == 0.0 || d_l == 0.0;
    let f = force(body);
    let f_r = alpha * f;
    let f_l = (1.0 - alpha) * f;
    let [q_r, q_l] = q;
    let m_r = (q_r - right.position).cross(&f_r);
    let m_l = (q_l - left.position).cross(&f_l);
    let m_net =
        moment(body) - (right.position - r_c).cross(&f_r) - (left.position - r_c).cross(&f_l);
    let res = m_net - m_r - m_l;
    let wrenches = [
        wrench(&f_r, &(m_r + alpha * res)),
        wrench(&f_l, &(m_l + (1.0 - alpha) * res)),
    ];
    if wrenches.iter().any(|w| !w.iter().all(|x| x.is_finite())) {
        return Err(Error::NonFinite {
            name: "zmp distributor result",
        });
    }
    Ok(ZmpDistribution {
        wrenches,
        alpha,
        cop: p,
        local_cops: q,
        single_support,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::contact::ContactSet;
    use crate::math::ConvexPolygon;
    use nalgebra::Matrix3;

    fn foot(x: f64, y: f64) -> Contact {
        let bos = ConvexPolygon::rectangle(-0.04, 0.058, -0.0315, 0.0315).unwrap();
        Contact::plane(Vec3::new(x, y, 0.0), Matrix3::identity(), bos, 0.7, 0.02).unwrap()
    }

    fn body_at(r_c: &Vec3, cop: &Vec3, fz: f64) -> Wrench {
        // Force along (r_c - cop) through the CoM (no moment about the CoM).
        let d = r_c - cop;
        let f = d * (fz / d.z);
        wrench(&f, &Vec3::zeros())
    }

    #[test]
    fn proportional_reproduces_the_body_wrench_for_every_eta() {
        let (r, l) = (foot(0.0, -0.04), foot(0.0, 0.04));
        let mut s = ContactSet::<2>::new();
        s.insert(r).unwrap();
        s.insert(l).unwrap();
        let r_c = Vec3::new(0.01, 0.0, 0.28);
        let body = Wrench::new(2.0, 1.0, 68.0, 0.3, -0.4, 0.1);
        for k in 0..=10 {
            let eta = f64::from(k) / 10.0;
            let w = proportional(&r, &l, &body, &r_c, eta).unwrap();
            assert!((s.body_wrench(&w, &r_c).unwrap() - body).norm() < 1e-12);
            assert!((w[0][2] - eta * 68.0).abs() < 1e-12);
        }
        assert!(proportional(&r, &l, &body, &r_c, 1.1).is_err());
    }

    #[test]
    fn eta_bounds_keep_the_cops_in_the_bos_and_are_tight() {
        let (r, l) = (foot(0.0, -0.04), foot(0.0, 0.04));
        // Static CoM 5 mm right of center: m_net vanishes at the lever ratio
        // eta = 0.5625; the CoP moves by 80 mm per unit eta, so the BoS half-width
        // 31.5 mm allows eta in 0.5625 -+ 0.39375.
        let mg = 7.0 * crate::GRAVITY;
        let r_c = Vec3::new(0.0, -0.005, 0.28);
        let body = Wrench::new(0.0, 0.0, mg, 0.0, 0.0, 0.0);
        let (lo, hi) = proportional_eta_bounds(&r, &l, &body, &r_c).unwrap();
        assert!((lo - (0.5625 - 0.39375)).abs() < 1e-12, "{lo}");
        assert!((hi - (0.5625 + 0.39375)).abs() < 1e-12, "{hi}");
        for (eta, ok) in [
            (lo, true),
            (hi, true),
            (0.5 * (lo + hi), true),
            (lo - 0.01, false),
            (hi + 0.01, false),
        ] {
            let w = proportional(&r, &l, &body, &r_c, eta).unwrap();
            assert_eq!(
                r.is_admissible(&w[0], 1e-9) && l.is_admissible(&w[1], 1e-9),
                ok,
                "eta {eta}"
            );
        }
        assert!((eta_lever(&r_c, &r.position, &l.position).unwrap() - 0.5625).abs() < 1e-12);
    }

    #[test]
    fn zmp_distributor_is_discrete_inside_a_foot_and_reproduces_the_wrench() {
        let (r, l) = (foot(0.0, -0.05), foot(0.0, 0.05));
        let mut s = ContactSet::<2>::new();
        s.insert(r).unwrap();
        s.insert(l).unwrap();
        let r_c = Vec3::new(0.02, -0.01, 0.28);
        // CoP inside the right BoS (y = -0.03 > -0.05 - 0.0315 and < -0.05 + 0.0315).
        let body = body_at(&r_c, &Vec3::new(0.01, -0.03, 0.0), 68.0);
        let z = zmp_distributor(&r, &l, &body, &r_c).unwrap();
        assert!(z.single_support);
        assert_eq!(z.alpha, 1.0);
        assert_eq!(z.wrenches[1], Wrench::zeros());
        assert!((z.local_cops[0] - Vec3::new(0.01, -0.03, 0.0)).norm() < 1e-12);
        assert!((r.cop_world(&z.wrenches[0]).unwrap() - z.cop).norm() < 1e-12);
        assert!((s.body_wrench(&z.wrenches, &r_c).unwrap() - body).norm() < 1e-10);
        // CoP between the feet: ratio by distance to each BoS (1.5 mm from the
        // right inner edge at y = -18.5 mm, 35.5 mm from the left one at 18.5 mm).
        let body2 = body_at(&r_c, &Vec3::new(0.01, -0.017, 0.0), 68.0);
        let z2 = zmp_distributor(&r, &l, &body2, &r_c).unwrap();
        assert!(!z2.single_support);
        assert!((z2.alpha - 0.0355 / 0.0370).abs() < 1e-9, "{}", z2.alpha);
        assert!((s.body_wrench(&z2.wrenches, &r_c).unwrap() - body2).norm() < 1e-10);
    }
}
