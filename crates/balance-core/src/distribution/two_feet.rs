//! Two-contact distributions over a [`ContactSet`] with two active plane
//! contacts (slot order, like every distributor): the proportional
//! distribution (5.116) with its bounds on `eta`, and the ZMP distributor
//! (5.10.2) with (5.115).

use crate::contact::{
    Contact, ContactSet, ContactShape, Wrench, cop_of_wrench, force, moment, wrench,
};
use crate::error::check_finite;
use crate::{Error, Result, Vec2, Vec3};

/// The two active contacts of `set` in slot order, `(slot, contact)`, both
/// plane contacts. Errors: not exactly two active contacts, a point contact
/// (`name` says which function).
fn two_planes<'a, const NC: usize>(
    set: &'a ContactSet<NC>,
    name: &'static str,
) -> Result<[(usize, &'a Contact); 2]> {
    let mut it = set.iter_active();
    let (Some(a), Some(b), None) = (it.next(), it.next(), it.next()) else {
        return Err(Error::InvalidSetting {
            name,
            reason: "needs exactly two active contacts",
        });
    };
    if a.1.is_point() || b.1.is_point() {
        return Err(Error::InvalidSetting {
            name,
            reason: "needs two plane contacts (a point contact transmits no moment)",
        });
    }
    Ok([a, b])
}

/// Proportional distribution (5.116) over the two active plane contacts of
/// `set` (slot order: `eta` is the share of the first one):
/// `f_1 = eta f_C`, `f_2 = (1 - eta) f_C`, and the moments split by the
/// same ratio, `m_1 = eta m_net`, `m_2 = (1 - eta) m_net`.
///
/// About which point the total moment is split (the chapter leaves it
/// open, `docs/errata.md`): `m_net` is the net moment (5.118) of the
/// distributed forces, `m_net = m_C - sum_k (r_k - r_C) x f_k`, i.e. the
/// body moment transferred to the force-weighted point
/// `r_eta = eta r_1 + (1 - eta) r_2` on the segment of the contact origins;
/// each contact's share is its moment about its contact origin. With this
/// choice the result reproduces the body wrench exactly for every `eta`.
///
/// Returns one wrench per slot (world axes, moment about the contact
/// origin; zero for inactive slots). Errors: non-finite input, `eta`
/// outside `[0, 1]`, not exactly two active contacts, a point contact.
pub fn proportional<const NC: usize>(
    set: &ContactSet<NC>,
    body: &Wrench,
    r_c: &Vec3,
    eta: f64,
) -> Result<[Wrench; NC]> {
    crate::error::finite_vec("body wrench", body)?;
    check_finite!(r_c, eta);
    if !(0.0..=1.0).contains(&eta) {
        return Err(Error::InvalidSetting {
            name: "eta",
            reason: "must be in [0, 1]",
        });
    }
    let [(i1, c1), (i2, c2)] = two_planes(set, "proportional")?;
    let f = force(body);
    let m_net = moment(body)
        - (c1.position - r_c).cross(&(eta * f))
        - (c2.position - r_c).cross(&((1.0 - eta) * f));
    let mut out = [Wrench::zeros(); NC];
    for (i, s) in [(i1, eta), (i2, 1.0 - eta)] {
        if let Some(w) = out.get_mut(i) {
            *w = wrench(&(s * f), &(s * m_net));
        }
    }
    Ok(out)
}

/// The statics-consistent ratio for (5.116): the lever rule of the ground
/// projection of `point` (e.g. the CoM or the net CoP) on the segment of the
/// origins of the two active contacts of `set`: `eta = 1` over the first
/// one (slot order), `0` over the second. Returns `(eta, saturated)`: a
/// projection beyond the segment is clamped to `[0, 1]` and reported by
/// `saturated` (as [`super::DcmGi::shares`] does). Errors: non-finite
/// input, not exactly two active contacts, coincident contact origins.
pub fn eta_lever<const NC: usize>(set: &ContactSet<NC>, point: &Vec3) -> Result<(f64, bool)> {
    crate::error::finite_vec("point", point)?;
    let mut it = set.iter_active();
    let (Some((_, c1)), Some((_, c2)), None) = (it.next(), it.next(), it.next()) else {
        return Err(Error::InvalidSetting {
            name: "eta_lever",
            reason: "needs exactly two active contacts",
        });
    };
    let (r1, r2) = (c1.position, c2.position);
    let d = Vec2::new(r2.x - r1.x, r2.y - r1.y);
    let n2 = d.norm_squared();
    if n2 < 1e-18 {
        return Err(Error::InvalidSetting {
            name: "eta_lever",
            reason: "contact origins must be apart",
        });
    }
    let eta = 1.0 - d.dot(&Vec2::new(point.x - r1.x, point.y - r1.y)) / n2;
    Ok((eta.clamp(0.0, 1.0), !(0.0..=1.0).contains(&eta)))
}

/// The interval `[eta_min, eta_max]` of ratios for which the proportional
/// distribution keeps both local CoPs in their BoS (4.32) and both
/// torsional-friction conditions (3.11) (the bounds of \[89\] the chapter
/// mentions, derived here from the moment split of [`proportional`]).
///
/// With that split, contact `k`'s local CoP is `(-m_y, m_x)/f_n` of the
/// (rotated) net moment and force, independent of its own share but affine
/// in `eta` through `m_net(eta) = m_C - (r_2 - r_C) x f_C - eta (r_1 - r_2) x f_C`;
/// every constraint row is affine in `eta`, so the admissible set is an
/// interval. The rows of a contact are imposed on the whole interval
/// (closed, conservative): the endpoint at which a contact is fully
/// unloaded (`eta = 0` or `1`) can be admissible by itself even when
/// excluded here. The friction cone needs no bound: (5.116) scales the net
/// force, so each contact sees the net force's direction.
///
/// Errors: non-finite input, not exactly two active plane contacts,
/// [`Error::Infeasible`] if no `eta` in `[0, 1]` satisfies all rows or the
/// net normal force is `<= 0`.
pub fn proportional_eta_bounds<const NC: usize>(
    set: &ContactSet<NC>,
    body: &Wrench,
    r_c: &Vec3,
) -> Result<(f64, f64)> {
    crate::error::finite_vec("body wrench", body)?;
    crate::error::finite_vec("r_c", r_c)?;
    let [(_, first), (_, second)] = two_planes(set, "proportional_eta_bounds")?;
    let f = force(body);
    let m0 = moment(body) - (second.position - r_c).cross(&f);
    let m1 = -(first.position - second.position).cross(&f);
    let (mut lo, mut hi) = (0.0_f64, 1.0_f64);
    for c in [first, second] {
        let ContactShape::Plane(bos) = &c.shape else {
            continue;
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
pub struct ZmpDistribution<const NC: usize> {
    /// Contact wrenches per slot (world axes, moments about the contact
    /// origins; zero for inactive slots).
    pub wrenches: [Wrench; NC],
    /// Force ratio `alpha` of the first active contact (slot order;
    /// `f_1 = alpha f_C`).
    pub alpha: f64,
    /// Desired net CoP (world, on the ground plane of the first contact).
    pub cop: Vec3,
    /// Desired local CoPs per slot (world): the points of each BoS closest
    /// to the net CoP (zero for inactive slots).
    pub local_cops: [Vec3; NC],
    /// True if the net CoP is inside one contact's BoS (discrete loading).
    pub single_support: bool,
}

/// ZMP distributor (5.10.2) over the two active plane contacts of `set`
/// (slot order).
///
/// The desired net CoP `p` is that of the body wrench (on the ground plane
/// at the first contact's height). Its closest points `q_1`, `q_2` in the
/// two BoS are the desired local CoPs. The force-ratio heuristic is
/// `alpha = d_2 / (d_1 + d_2)` with `d_k = |p - q_k|`: inside contact `k`'s
/// BoS that contact is fully loaded (`alpha` is 1 or 0, the discrete
/// distribution the chapter describes); between the feet the ratio is the
/// relative distance. Forces `f_1 = alpha f_C`, `f_2 = (1 - alpha) f_C`;
/// ankle moments (5.115) from the local CoPs, `m_k = (q_k - r_k) x f_k`
/// (this is the reaction moment on the robot; the chapter's
/// `(r_A - r_P) x f` is its negative, the ankle torque), plus the residual
/// `m_net - sum_k m_k` split by the same ratio (the heuristic torque split),
/// so that the body wrench is reproduced exactly.
///
/// Errors: non-finite input, not exactly two active plane contacts, a net
/// vertical force `<= 0`.
pub fn zmp_distributor<const NC: usize>(
    set: &ContactSet<NC>,
    body: &Wrench,
    r_c: &Vec3,
) -> Result<ZmpDistribution<NC>> {
    let pair = two_planes(set, "zmp_distributor")?;
    let p = cop_of_wrench(body, r_c, pair[0].1.position.z)?;
    let mut d = [0.0; 2];
    let mut q = [Vec3::zeros(); 2];
    for (((_, c), dk), qk) in pair.iter().zip(d.iter_mut()).zip(q.iter_mut()) {
        let ContactShape::Plane(bos) = &c.shape else {
            continue;
        };
        let local = c.rotation.transpose() * (p - c.position);
        let pr = bos.project(&Vec2::new(local.x, local.y));
        *qk = c.position + c.rotation * Vec3::new(pr.x, pr.y, 0.0);
        *dk = (*qk - p).norm();
    }
    let [d_1, d_2] = d;
    let alpha = if d_1 + d_2 > 0.0 {
        d_2 / (d_1 + d_2)
    } else {
        0.5
    };
    let single_support = d_1 == 0.0 || d_2 == 0.0;
    let f = force(body);
    let [(i1, c1), (i2, c2)] = pair;
    let (f_1, f_2) = (alpha * f, (1.0 - alpha) * f);
    let [q_1, q_2] = q;
    let m_1 = (q_1 - c1.position).cross(&f_1);
    let m_2 = (q_2 - c2.position).cross(&f_2);
    let m_net = moment(body) - (c1.position - r_c).cross(&f_1) - (c2.position - r_c).cross(&f_2);
    let res = m_net - m_1 - m_2;
    let mut out = ZmpDistribution {
        wrenches: [Wrench::zeros(); NC],
        alpha,
        cop: p,
        local_cops: [Vec3::zeros(); NC],
        single_support,
    };
    for (i, w, qk) in [
        (i1, wrench(&f_1, &(m_1 + alpha * res)), q_1),
        (i2, wrench(&f_2, &(m_2 + (1.0 - alpha) * res)), q_2),
    ] {
        if !w.iter().all(|x| x.is_finite()) {
            return Err(Error::NonFinite {
                name: "zmp distributor result",
            });
        }
        if let (Some(o), Some(l)) = (out.wrenches.get_mut(i), out.local_cops.get_mut(i)) {
            *o = w;
            *l = qk;
        }
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::test_support::flat_foot;
    use nalgebra::Matrix3;

    fn foot(x: f64, y: f64) -> Contact {
        flat_foot(Vec3::new(x, y, 0.0))
    }

    fn pair(a: Contact, b: Contact) -> ContactSet<2> {
        let mut s = ContactSet::<2>::new();
        s.insert(a).unwrap();
        s.insert(b).unwrap();
        s
    }

    fn body_at(r_c: &Vec3, cop: &Vec3, fz: f64) -> Wrench {
        // Force along (r_c - cop) through the CoM (no moment about the CoM).
        let d = r_c - cop;
        let f = d * (fz / d.z);
        wrench(&f, &Vec3::zeros())
    }

    #[test]
    fn proportional_reproduces_the_body_wrench_for_every_eta() {
        let s = pair(foot(0.0, -0.04), foot(0.0, 0.04));
        let r_c = Vec3::new(0.01, 0.0, 0.28);
        let body = Wrench::new(2.0, 1.0, 68.0, 0.3, -0.4, 0.1);
        for k in 0..=10 {
            let eta = f64::from(k) / 10.0;
            let w = proportional(&s, &body, &r_c, eta).unwrap();
            assert!((s.body_wrench(&w, &r_c).unwrap() - body).norm() < 1e-12);
            assert!((w[0][2] - eta * 68.0).abs() < 1e-12);
        }
        assert!(proportional(&s, &body, &r_c, 1.1).is_err());
    }

    #[test]
    fn two_contact_distributors_reject_point_contacts_and_other_counts() {
        let hand = Contact::point(Vec3::new(0.1, 0.0, 0.3), Matrix3::identity(), 0.5).unwrap();
        let s = pair(foot(0.0, -0.04), hand);
        let body = Wrench::new(0.0, 0.0, 68.0, 0.0, 0.0, 0.0);
        let r_c = Vec3::new(0.0, 0.0, 0.28);
        let point_error = Err(Error::InvalidSetting {
            name: "proportional",
            reason: "needs two plane contacts (a point contact transmits no moment)",
        });
        assert_eq!(proportional(&s, &body, &r_c, 0.5), point_error);
        assert!(zmp_distributor(&s, &body, &r_c).is_err());
        assert!(proportional_eta_bounds(&s, &body, &r_c).is_err());
        let mut one = pair(foot(0.0, -0.04), foot(0.0, 0.04));
        one.set_active(1, false).unwrap();
        assert!(proportional(&one, &body, &r_c, 0.5).is_err());
        assert!(eta_lever(&one, &r_c).is_err());
    }

    #[test]
    fn eta_bounds_keep_the_cops_in_the_bos_and_are_tight() {
        let (r, l) = (foot(0.0, -0.04), foot(0.0, 0.04));
        let s = pair(r, l);
        // Static CoM 5 mm right of center: m_net vanishes at the lever ratio
        // eta = 0.5625; the CoP moves by 80 mm per unit eta, so the BoS half-width
        // 31.5 mm allows eta in 0.5625 -+ 0.39375.
        let mg = 7.0 * crate::GRAVITY;
        let r_c = Vec3::new(0.0, -0.005, 0.28);
        let body = Wrench::new(0.0, 0.0, mg, 0.0, 0.0, 0.0);
        let (lo, hi) = proportional_eta_bounds(&s, &body, &r_c).unwrap();
        assert!((lo - (0.5625 - 0.39375)).abs() < 1e-12, "{lo}");
        assert!((hi - (0.5625 + 0.39375)).abs() < 1e-12, "{hi}");
        for (eta, ok) in [
            (lo, true),
            (hi, true),
            (0.5 * (lo + hi), true),
            (lo - 0.01, false),
            (hi + 0.01, false),
        ] {
            let w = proportional(&s, &body, &r_c, eta).unwrap();
            assert_eq!(
                r.is_admissible(&w[0], 1e-9) && l.is_admissible(&w[1], 1e-9),
                ok,
                "eta {eta}"
            );
        }
        let (eta, saturated) = eta_lever(&s, &r_c).unwrap();
        assert!((eta - 0.5625).abs() < 1e-12 && !saturated);
    }

    #[test]
    fn eta_lever_reports_a_point_beyond_the_segment() {
        let s = pair(foot(0.0, -0.04), foot(0.0, 0.04));
        assert_eq!(eta_lever(&s, &Vec3::new(0.0, -0.06, 0.3)), Ok((1.0, true)));
        assert_eq!(eta_lever(&s, &Vec3::new(0.0, 0.05, 0.3)), Ok((0.0, true)));
        assert_eq!(eta_lever(&s, &Vec3::new(0.0, -0.04, 0.3)), Ok((1.0, false)));
    }

    #[test]
    fn zmp_distributor_is_discrete_inside_a_foot_and_reproduces_the_wrench() {
        let r = foot(0.0, -0.05);
        let s = pair(r, foot(0.0, 0.05));
        let r_c = Vec3::new(0.02, -0.01, 0.28);
        // CoP inside the right BoS (y = -0.03 > -0.05 - 0.0315 and < -0.05 + 0.0315).
        let body = body_at(&r_c, &Vec3::new(0.01, -0.03, 0.0), 68.0);
        let z = zmp_distributor(&s, &body, &r_c).unwrap();
        assert!(z.single_support);
        assert_eq!(z.alpha, 1.0);
        assert_eq!(z.wrenches[1], Wrench::zeros());
        assert!((z.local_cops[0] - Vec3::new(0.01, -0.03, 0.0)).norm() < 1e-12);
        assert!((r.cop_world(&z.wrenches[0]).unwrap() - z.cop).norm() < 1e-12);
        assert!((s.body_wrench(&z.wrenches, &r_c).unwrap() - body).norm() < 1e-10);
        // CoP between the feet: ratio by distance to each BoS (1.5 mm from the
        // right inner edge at y = -18.5 mm, 35.5 mm from the left one at 18.5 mm).
        let body2 = body_at(&r_c, &Vec3::new(0.01, -0.017, 0.0), 68.0);
        let z2 = zmp_distributor(&s, &body2, &r_c).unwrap();
        assert!(!z2.single_support);
        assert!((z2.alpha - 0.0355 / 0.0370).abs() < 1e-9, "{}", z2.alpha);
        assert!((s.body_wrench(&z2.wrenches, &r_c).unwrap() - body2).norm() < 1e-10);
    }
}
