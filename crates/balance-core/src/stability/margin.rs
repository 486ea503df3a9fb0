//! Dynamic stability margins: 1D (5.4), 2D as the shortest distance from the
//! xCoM to the BoS polygon (Fig. 5.4), along a given disturbance direction
//! (section 5.3.4), their LRWP enlargement (5.62), and the minimum
//! destabilizing impulse.
//!
//! All margins are signed: positive when the xCoM is inside the BoS,
//! negative outside, zero on the boundary. No transcendental function is
//! evaluated (a 2D margin to an inside point costs one dot product per edge).
//!
//! # Margin as an impulse
//!
//! A horizontal impulse `J = M dv` changes the gCoM velocity by `dv` and,
//! by (5.3)/(5.12), the xCoM by `dv/omega` (the position does not jump). The
//! balance is compromised once the xCoM leaves the BoS, so the smallest
//! impulse that does so in a direction `d` has magnitude `M omega s_d`, with
//! `s_d` the margin along `d`; over all directions the minimum is `M omega
//! s` with the shortest margin `s` of Fig. 5.4 ([`min_destabilizing_impulse`]).

use crate::error::{check_finite, finite, finite_vec, nonnegative, positive};
use crate::math::ConvexPolygon;
use crate::stability::region::Interval;
use crate::{Error, Result, Vec2};

/// The 1D dynamic stability margin (5.4), `s = min(x_max - x_ex, x_ex -
/// x_min)` (m) for the BoS `[x_min, x_max]` (the chapter's `s = min(l_f -
/// x_ex, x_ex + l_f)` for `[-l_f, l_f]`). Signed: negative outside.
///
/// ```
/// use balance_core::stability::{margin::margin, region::Interval};
/// let bos = Interval::symmetric(0.096).unwrap();
/// assert!((margin(&bos, 0.05).unwrap() - 0.046).abs() < 1e-15);
/// assert!((margin(&bos, 0.1).unwrap() + 0.004).abs() < 1e-15);
/// ```
pub fn margin(bos: &Interval, x_ex: f64) -> Result<f64> {
    finite("x_ex", x_ex)?;
    Ok(bos.signed_distance(x_ex))
}

/// The 1D margin toward one side, for a disturbance of sign `direction`
/// (`> 0`: forward, toward `x_max`; `< 0`: backward): `x_max - x_ex` or
/// `x_ex - x_min` (m, signed). This is the `s` of (5.10) and Fig. 5.3 for
/// `xdot_g > 0`. Errors if `direction` is zero or not finite.
///
/// ```
/// use balance_core::stability::{margin::margin_toward, region::Interval};
/// let bos = Interval::new(-0.040, 0.058).unwrap();
/// assert!((margin_toward(&bos, 0.03, 1.0).unwrap() - 0.028).abs() < 1e-15);
/// assert!((margin_toward(&bos, 0.03, -1.0).unwrap() - 0.070).abs() < 1e-15);
/// ```
pub fn margin_toward(bos: &Interval, x_ex: f64, direction: f64) -> Result<f64> {
    check_finite!(x_ex, direction);
    if direction > 0.0 {
        Ok(bos.max() - x_ex)
    } else if direction < 0.0 {
        Ok(x_ex - bos.min())
    } else {
        Err(Error::InvalidSetting {
            name: "direction",
            reason: "must be nonzero",
        })
    }
}

/// The 1D margin with the LRWP enlargement (5.62): (5.4) with `l_f ->
/// l_f + x_RW^max` on both sides (m). `x_rw_max >= 0` from
/// [`crate::stability::region::x_rw_max`].
///
/// ```
/// use balance_core::stability::{margin::margin_lrwp, region::Interval};
/// let bos = Interval::symmetric(0.096).unwrap();
/// assert!((margin_lrwp(&bos, 0.1, 0.029).unwrap() - 0.025).abs() < 1e-12);
/// ```
pub fn margin_lrwp(bos: &Interval, x_ex: f64, x_rw_max: f64) -> Result<f64> {
    finite("x_ex", x_ex)?;
    nonnegative("x_rw_max", x_rw_max)?;
    Ok(bos.signed_distance(x_ex) + x_rw_max)
}

/// The 2D dynamic stability margin of Fig. 5.4: the signed shortest
/// (Euclidean) distance from the xCoM `r_ex` (m) to the boundary of the BoS
/// polygon, positive inside. Equals `min_i (c_i - B_i r_ex)` of (5.13) for
/// an inside xCoM.
///
/// ```
/// use balance_core::{math::ConvexPolygon, stability::margin::margin_2d, Vec2};
/// // HOAP-2 foot about the ankle: (58, -40, 31.5, -31.5) mm.
/// let foot = ConvexPolygon::rectangle(-0.040, 0.058, -0.0315, 0.0315).unwrap();
/// assert!((margin_2d(&foot, &Vec2::new(0.03, 0.01)).unwrap() - 0.0215).abs() < 1e-15);
/// // Beyond the front-left corner by (12, 8.5) mm.
/// let s = margin_2d(&foot, &Vec2::new(0.070, 0.040)).unwrap();
/// assert!((s + (0.012f64.powi(2) + 0.0085f64.powi(2)).sqrt()).abs() < 1e-12);
/// ```
pub fn margin_2d(bos: &ConvexPolygon, r_ex: &Vec2) -> Result<f64> {
    finite_vec("r_ex", r_ex)?;
    Ok(bos.signed_distance(r_ex))
}

/// The 2D margin along a disturbance direction `dir` (any nonzero length),
/// section 5.3.4: for an xCoM inside the BoS, the distance (m) from `r_ex`
/// along `dir` to the boundary, i.e. how far a push in that direction must
/// move the xCoM to compromise the balance. It is never smaller than
/// [`margin_2d`], with equality in the shortest direction (toward the
/// closest boundary point).
///
/// For an xCoM outside (or on) the boundary the balance is already
/// compromised whatever the direction; the result is then the (non-positive)
/// shortest signed margin [`margin_2d`], which keeps the function continuous
/// across the boundary and still `>= margin_2d`.
///
/// ```
/// use balance_core::{math::ConvexPolygon, stability::margin::margin_2d_along, Vec2};
/// let foot = ConvexPolygon::rectangle(-0.040, 0.058, -0.0315, 0.0315).unwrap();
/// let o = Vec2::zeros();
/// assert!((margin_2d_along(&foot, &o, &Vec2::x()).unwrap() - 0.058).abs() < 1e-15);
/// let diag = margin_2d_along(&foot, &o, &Vec2::new(1.0, 1.0)).unwrap();
/// assert!((diag - 0.0315 * 2f64.sqrt()).abs() < 1e-12);
/// ```
pub fn margin_2d_along(bos: &ConvexPolygon, r_ex: &Vec2, dir: &Vec2) -> Result<f64> {
    check_finite!(r_ex, dir);
    let s = bos.signed_distance(r_ex);
    if s <= 0.0 {
        return Ok(s);
    }
    bos.distance_along(r_ex, dir).ok_or(Error::InvalidSetting {
        name: "dir",
        reason: "must be nonzero and of finite length",
    })
}

/// The minimum destabilizing impulse (N s) for a margin `s` (m): `M omega
/// max(s, 0)` (see the module docs: an impulse `M dv` moves the xCoM by
/// `dv/omega`). With the shortest margin [`margin_2d`] this is the minimum
/// over all directions (Fig. 5.4: "the minimum force impulse `M dv` that,
/// when acting along the line determined by the shortest distance, would
/// deteriorate the balance"); with [`margin_2d_along`] it is the minimum in
/// that direction. Zero when the xCoM is already on or outside the boundary.
///
/// ```
/// use balance_core::stability::margin::min_destabilizing_impulse;
/// let j = min_destabilizing_impulse(7.0, 5.93, 0.0215).unwrap();
/// assert!((j - 7.0 * 5.93 * 0.0215).abs() < 1e-12);
/// assert_eq!(min_destabilizing_impulse(7.0, 5.93, -0.01).unwrap(), 0.0);
/// ```
pub fn min_destabilizing_impulse(mass: f64, omega: f64, s: f64) -> Result<f64> {
    positive("mass", mass)?;
    positive("omega", omega)?;
    finite("s", s)?;
    finite("impulse", mass * omega * s.max(0.0))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::stability::points::{lip_closed_form, xcom, xcom_2d};
    use proptest::prelude::*;

    fn foot() -> ConvexPolygon {
        ConvexPolygon::rectangle(-0.040, 0.058, -0.0315, 0.0315).unwrap()
    }

    fn octagon() -> ConvexPolygon {
        let v: [Vec2; 8] = core::array::from_fn(|k| {
            let a = core::f64::consts::TAU * (k as f64 + 0.3) / 8.0;
            Vec2::new(0.05 * a.cos() + 0.01, 0.04 * a.sin())
        });
        ConvexPolygon::from_vertices(&v).unwrap()
    }

    #[test]
    fn margin_1d_hand_values_and_sign() {
        let bos = Interval::symmetric(0.096).unwrap();
        assert!((margin(&bos, 0.0).unwrap() - 0.096).abs() < 1e-15);
        assert!((margin(&bos, -0.08).unwrap() - 0.016).abs() < 1e-15);
        assert!((margin(&bos, -0.1).unwrap() + 0.004).abs() < 1e-15);
        assert!(margin(&bos, f64::NAN).is_err());
        assert!(margin_toward(&bos, 0.0, 0.0).is_err());
        assert!(margin_lrwp(&bos, 0.0, -0.01).is_err());
    }

    #[test]
    fn margin_2d_to_hoap2_foot_hand_values() {
        let f = foot();
        // Inside: distances to front 28, rear 70, left 21.5, right 41.5 mm.
        assert!((margin_2d(&f, &Vec2::new(0.03, 0.01)).unwrap() - 0.0215).abs() < 1e-15);
        // Near the rear edge: 5 mm.
        assert!((margin_2d(&f, &Vec2::new(-0.035, 0.0)).unwrap() - 0.005).abs() < 1e-15);
        // In front of the toe: -12 mm.
        assert!((margin_2d(&f, &Vec2::new(0.07, 0.0)).unwrap() + 0.012).abs() < 1e-15);
        // Outside the front-left corner by (12, 8.5) mm: -14.705 mm.
        let s = margin_2d(&f, &Vec2::new(0.07, 0.04)).unwrap();
        assert!((s + 0.014_705_441).abs() < 1e-9, "{s}");
        // From a gCoM state: r_g = (0.01, 0), v = (0.1, 0.05), omega = 5.93.
        let r = xcom_2d(&Vec2::new(0.01, 0.0), &Vec2::new(0.1, 0.05), 5.93).unwrap();
        let expect = (0.0315_f64 - 0.05 / 5.93).min(0.058 - 0.01 - 0.1 / 5.93);
        assert!((margin_2d(&f, &r).unwrap() - expect).abs() < 1e-15);
    }

    #[test]
    fn along_margin_equals_shortest_in_the_shortest_direction() {
        for poly in [foot(), octagon()] {
            for k in 0..50 {
                let r = Vec2::new(-0.03 + 0.0012 * k as f64, 0.02 - 0.0007 * k as f64);
                let s = margin_2d(&poly, &r).unwrap();
                if s <= 1e-9 {
                    continue;
                }
                let d = poly.closest_boundary_point(&r) - r;
                let a = margin_2d_along(&poly, &r, &d).unwrap();
                assert!((a - s).abs() < 1e-12, "{a} vs {s}");
            }
        }
    }

    #[test]
    fn impulse_of_the_margin_just_reaches_the_boundary() {
        // Apply dv = omega * s along the shortest direction: the new xCoM is
        // on the boundary; a little more and it is outside.
        let (m, w) = (7.0, 5.93);
        let f = foot();
        let r_g = Vec2::new(0.01, 0.005);
        let v = Vec2::new(0.05, -0.02);
        let r_ex = xcom_2d(&r_g, &v, w).unwrap();
        let s = margin_2d(&f, &r_ex).unwrap();
        let dir = (f.closest_boundary_point(&r_ex) - r_ex).normalize();
        let j = min_destabilizing_impulse(m, w, s).unwrap();
        let v_new = v + dir * (j / m);
        let s_new = margin_2d(&f, &xcom_2d(&r_g, &v_new, w).unwrap()).unwrap();
        assert!(s_new.abs() < 1e-12);
        let v_more = v + dir * (1.01 * j / m);
        assert!(margin_2d(&f, &xcom_2d(&r_g, &v_more, w).unwrap()).unwrap() < 0.0);
    }

    #[test]
    fn one_d_margin_matches_the_time_to_capture_failure() {
        // A state with positive 1D margin and the CoP at the front edge stays
        // in the BoS (the xCoM converges back); with negative margin it leaves.
        let bos = Interval::symmetric(0.096).unwrap();
        let w = 5.93;
        for (x0, v0) in [(0.0, 0.5), (0.0, 0.6)] {
            let s = margin(&bos, xcom(x0, v0, w).unwrap()).unwrap();
            let (x, _) = lip_closed_form(x0, v0, 0.096, w, 3.0).unwrap();
            assert_eq!(s > 0.0, x < 0.096);
        }
    }

    proptest! {
        #[test]
        fn along_margin_is_never_below_shortest(
            x in -0.1..0.1f64, y in -0.08..0.08f64, a in 0.0..core::f64::consts::TAU,
        ) {
            for poly in [foot(), octagon()] {
                let r = Vec2::new(x, y);
                let d = Vec2::new(a.cos(), a.sin());
                let s = margin_2d(&poly, &r).unwrap();
                let along = margin_2d_along(&poly, &r, &d).unwrap();
                prop_assert!(along >= s - 1e-15, "{} < {}", along, s);
            }
        }

        #[test]
        fn no_panic_on_any_input(
            a in prop::num::f64::ANY, b in prop::num::f64::ANY,
            c in prop::num::f64::ANY, d in prop::num::f64::ANY,
        ) {
            let bos = Interval::symmetric(0.096).unwrap();
            let _ = margin(&bos, a);
            let _ = margin_toward(&bos, a, b);
            let _ = margin_lrwp(&bos, a, b);
            let _ = margin_2d(&foot(), &Vec2::new(a, b));
            let _ = margin_2d_along(&foot(), &Vec2::new(a, b), &Vec2::new(c, d));
            let _ = min_destabilizing_impulse(a, b, c);
        }
    }
}
