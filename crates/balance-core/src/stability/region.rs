//! Dynamic stability regions: (5.2) in 1D, its strict form (5.30) in the
//! regulator's shifted coordinates, (5.13) in 2D, their boundary lines in the
//! `(x_g, xdot_g)` phase plane (Fig. 5.5), the LRWP enlargement (5.62) and
//! the capture region of section 5.6.1 (Fig. 5.13).
//!
//! In 1D the BoS is an [`Interval`] `[x_min, x_max]` (the chapter's
//! `[-l_f, l_f]` is [`Interval::symmetric`]); in 2D a
//! [`ConvexPolygon`] in the form `B r <= c` of (4.32).
//!
//! # Data set (5.17) and `l_f`
//!
//! The chapter writes the BoS as `-l_f <= x_p <= l_f` with `l_f` "the half
//! foot length" and gives `l_f = 0.096 m` in (5.17) for the HOAP-2. The
//! HOAP-2 foot is `(58, -40) mm` about the ankle, i.e. 98 mm long, so
//! 0.096 m is close to the *whole* foot length, not half of it. The tests
//! here use (5.17) as printed, `[-0.096, 0.096]` (the strip of Fig. 5.5);
//! nothing in this module depends on that choice, since every function takes
//! an arbitrary interval.

use crate::error::{finite, positive};
use crate::math::ConvexPolygon;
use crate::stability::points::xcom;
use crate::{Error, Result, Vec2};

/// A closed interval `[min, max]` of the ground line, in meters: the 1D base
/// of support `-l_f <= x_p <= l_f` of section 5.3.1, or a region derived from
/// it (the dynamic stability region (5.2) is the same interval for the xCoM).
///
/// Invariant (checked at construction): both ends finite, `min < max`.
///
/// ```
/// use balance_core::stability::region::Interval;
/// let bos = Interval::symmetric(0.096).unwrap(); // (5.17)
/// assert!(bos.contains(0.096) && !bos.contains_strict(0.096));
/// assert!((bos.signed_distance(0.05) - 0.046).abs() < 1e-15);
/// assert!(Interval::new(0.1, 0.0).is_err());
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Interval {
    min: f64,
    max: f64,
}

impl Interval {
    /// The interval `[min, max]` (m). Errors: a non-finite end, `min >= max`.
    pub fn new(min: f64, max: f64) -> Result<Self> {
        finite("interval min", min)?;
        finite("interval max", max)?;
        if min < max {
            Ok(Self { min, max })
        } else {
            Err(Error::InvalidSetting {
                name: "interval",
                reason: "min must be < max",
            })
        }
    }

    /// The symmetric BoS `[-l_f, l_f]` of (5.2), `l_f > 0` in meters.
    pub fn symmetric(l_f: f64) -> Result<Self> {
        positive("l_f", l_f)?;
        Self::new(-l_f, l_f)
    }

    /// Rear (lower) end, m.
    #[inline]
    #[must_use]
    pub fn min(&self) -> f64 {
        self.min
    }

    /// Front (upper) end, m.
    #[inline]
    #[must_use]
    pub fn max(&self) -> f64 {
        self.max
    }

    /// `max - min`, m.
    #[inline]
    #[must_use]
    pub fn length(&self) -> f64 {
        self.max - self.min
    }

    /// Midpoint, m.
    #[inline]
    #[must_use]
    pub fn center(&self) -> f64 {
        0.5 * (self.min + self.max)
    }

    /// `min <= x <= max` (the closed form of (5.2)). NaN is outside.
    #[inline]
    #[must_use]
    pub fn contains(&self, x: f64) -> bool {
        self.min <= x && x <= self.max
    }

    /// `min < x < max` (the strict form of (5.30)). NaN is outside.
    #[inline]
    #[must_use]
    pub fn contains_strict(&self, x: f64) -> bool {
        self.min < x && x < self.max
    }

    /// Signed distance to the nearer end, `min(max - x, x - min)`: positive
    /// inside, negative outside (the 1D margin (5.4)). NaN in, NaN out.
    #[inline]
    #[must_use]
    pub fn signed_distance(&self, x: f64) -> f64 {
        let front = self.max - x;
        let rear = x - self.min;
        if front.is_nan() {
            f64::NAN
        } else {
            front.min(rear)
        }
    }

    /// Both ends moved outward by `margin` (inward if negative), e.g. the
    /// LRWP enlargement (5.62) by `x_RW^max`. Errors if `margin` is not
    /// finite or the result is empty.
    pub fn enlarged(&self, margin: f64) -> Result<Self> {
        finite("margin", margin)?;
        Self::new(self.min - margin, self.max + margin)
    }

    /// The interval moved by `d` (m), e.g. `-x_g^des` for the shifted
    /// coordinates `x* = x - x_g^des` of (5.27)-(5.30).
    pub fn shifted(&self, d: f64) -> Result<Self> {
        finite("shift", d)?;
        Self::new(self.min + d, self.max + d)
    }
}

/// Whether the gCoM state `(x_g, xdot_g)` lies in the dynamic stability
/// region (5.2), `x_min <= x_ex <= x_max` with the xCoM (5.3)
/// `x_ex = x_g + xdot_g/omega`. Units m, m/s, 1/s.
///
/// ```
/// use balance_core::stability::region::{in_stability_region, Interval};
/// let bos = Interval::symmetric(0.096).unwrap();
/// let omega = (9.81_f64 / 0.279).sqrt();
/// assert!(in_stability_region(&bos, 0.0, 0.5, omega).unwrap()); // x_ex = 0.084 m
/// assert!(!in_stability_region(&bos, 0.0, 0.6, omega).unwrap()); // x_ex = 0.101 m
/// ```
pub fn in_stability_region(bos: &Interval, x_g: f64, xdot_g: f64, omega: f64) -> Result<bool> {
    Ok(bos.contains(xcom(x_g, xdot_g, omega)?))
}

/// Membership in the strict region (5.30) of the regulator-type stabilizer,
/// `-l_f* < x_ex* < l_f*`, in the shifted coordinates `x* = x - x_g^des`
/// (section 5.4.3). The boundary is excluded because it is a set of
/// equilibria under a saturated CoP (5.29).
///
/// Consistent reading: the chapter shifts both bounds as `l_f* = l_f -
/// x_g^des` and writes `-l_f* < x_ex*`; a shift by `-x_g^des` moves the rear
/// bound to `-l_f - x_g^des`, not to `-(l_f - x_g^des)`. Here the BoS
/// interval itself is shifted, so (5.30) equals the strict form of (5.2) in
/// the original coordinates for any `x_g^des` (the two readings agree only
/// for `x_g^des = 0`).
///
/// ```
/// use balance_core::stability::region::{in_stability_region_strict_shifted, Interval};
/// let bos = Interval::symmetric(0.096).unwrap();
/// let omega = 5.93;
/// // At rest on the front edge: an equilibrium of (5.29), excluded by (5.30).
/// assert!(!in_stability_region_strict_shifted(&bos, 0.02, 0.096, 0.0, omega).unwrap());
/// assert!(in_stability_region_strict_shifted(&bos, 0.02, 0.095, 0.0, omega).unwrap());
/// ```
pub fn in_stability_region_strict_shifted(
    bos: &Interval,
    x_g_des: f64,
    x_g: f64,
    xdot_g: f64,
    omega: f64,
) -> Result<bool> {
    let shifted = bos.shifted(-x_g_des)?;
    let x_star = finite("x_g", x_g)? - finite("x_g_des", x_g_des)?;
    Ok(shifted.contains_strict(xcom(x_star, xdot_g, omega)?))
}

/// Membership of the xCoM `r_ex` (m, ground plane) in the 2D dynamic
/// stability region (5.13), `B r_ex <= c` with the BoS polygon's `(B, c)`.
///
/// ```
/// use balance_core::{math::ConvexPolygon, stability::region::in_stability_region_2d, Vec2};
/// let foot = ConvexPolygon::rectangle(-0.040, 0.058, -0.0315, 0.0315).unwrap();
/// assert!(in_stability_region_2d(&foot, &Vec2::new(0.05, 0.03)).unwrap());
/// assert!(!in_stability_region_2d(&foot, &Vec2::new(0.06, 0.0)).unwrap());
/// ```
pub fn in_stability_region_2d(bos: &ConvexPolygon, r_ex: &Vec2) -> Result<bool> {
    crate::error::finite_vec("r_ex", r_ex)?;
    Ok(bos.contains(r_ex))
}

/// The phase-plane velocity of a boundary line of (5.2) at gCoM position
/// `x_g`: the line `x_g + xdot_g/omega = bound` is `xdot_g = omega (bound -
/// x_g)` (the inclined lines of Figs. 5.2A, 5.5, 5.13). Units m, 1/s -> m/s.
///
/// ```
/// use balance_core::stability::region::boundary_velocity;
/// assert!((boundary_velocity(0.096, 5.0, 0.0).unwrap() - 0.48).abs() < 1e-15);
/// ```
pub fn boundary_velocity(bound: f64, omega: f64, x_g: f64) -> Result<f64> {
    finite("bound", bound)?;
    positive("omega", omega)?;
    finite("x_g", x_g)?;
    Ok(omega * (bound - x_g))
}

/// Both boundary lines of (5.2) at `x_g`: `(omega (x_min - x_g), omega
/// (x_max - x_g))` in m/s. A state `(x_g, xdot_g)` is in the region iff
/// `lower <= xdot_g <= upper`. For plotting Fig. 5.5 sample `x_g` and draw
/// both; for (5.30) pass the shifted interval and `x_g* = x_g - x_g^des`.
///
/// ```
/// use balance_core::stability::region::{region_boundary_velocities, Interval};
/// let bos = Interval::symmetric(0.096).unwrap();
/// let (lo, hi) = region_boundary_velocities(&bos, 5.0, 0.01).unwrap();
/// assert!((lo + 0.53).abs() < 1e-12 && (hi - 0.43).abs() < 1e-12);
/// ```
pub fn region_boundary_velocities(bos: &Interval, omega: f64, x_g: f64) -> Result<(f64, f64)> {
    Ok((
        boundary_velocity(bos.min, omega, x_g)?,
        boundary_velocity(bos.max, omega, x_g)?,
    ))
}

/// The largest CMP offset of the LRWP model, `x_RW^max = m_c^max / (M g)`
/// of (5.60), (5.62), in meters. `m_c_max >= 0` (N m), `mass > 0` (kg),
/// `g > 0` (m/s^2).
///
/// ```
/// use balance_core::stability::region::x_rw_max;
/// // Fig. 5.13: m_c^max = 2 N m on a 7 kg HOAP-2-like robot.
/// assert!((x_rw_max(2.0, 7.0, 9.81).unwrap() - 0.029125).abs() < 1e-6);
/// ```
pub fn x_rw_max(m_c_max: f64, mass: f64, g: f64) -> Result<f64> {
    crate::error::nonnegative("m_c_max", m_c_max)?;
    positive("mass", mass)?;
    positive("g", g)?;
    let x = m_c_max / (mass * g);
    finite("x_rw_max", x)
}

/// The LRWP-enlarged dynamic stability region (5.62) in 1D,
/// `[x_min - x_RW^max, x_max + x_RW^max]`, for centroidal moments
/// `|m_c| <= m_c_max`.
///
/// ```
/// use balance_core::stability::region::{lrwp_region, Interval};
/// let r = lrwp_region(&Interval::symmetric(0.096).unwrap(), 2.0, 7.0, 9.81).unwrap();
/// assert!((r.max() - (0.096 + 2.0 / (7.0 * 9.81))).abs() < 1e-15);
/// ```
pub fn lrwp_region(bos: &Interval, m_c_max: f64, mass: f64, g: f64) -> Result<Interval> {
    bos.enlarged(x_rw_max(m_c_max, mass, g)?)
}

/// The LRWP-enlarged dynamic stability region (5.62) in 2D: the Minkowski
/// sum of the BoS polygon and the square `[-x_RW^max, x_RW^max]^2` of CMP
/// offsets.
///
/// Which moments: the square is exactly the set of offsets `r_cmp - r_p =
/// (m_y, -m_x)/(M g)` (see [`crate::stability::points::cmp_2d`]) for
/// centroidal moments bounded *per axis*, `|m_x| <= m_c_max` and `|m_y| <=
/// m_c_max` (two planar LRWPs, sagittal and frontal, as in section 5.6.1).
/// A Euclidean bound `|m| <= m_c_max` gives a disc of offsets, whose sum
/// with the BoS lies inside this polygon. For a rectangle the result equals
/// `bos.enlarged(x_RW^max)`. `m_c_max = 0` returns the BoS itself. Errors
/// if the sum exceeds the polygon capacity.
///
/// ```
/// use balance_core::{math::ConvexPolygon, stability::region::lrwp_region_2d, Vec2};
/// let foot = ConvexPolygon::rectangle(-0.040, 0.058, -0.0315, 0.0315).unwrap();
/// let r = lrwp_region_2d(&foot, 2.0, 7.0, 9.81).unwrap();
/// let x_rw = 2.0 / (7.0 * 9.81);
/// assert!((r.support(&Vec2::x()) - (0.058 + x_rw)).abs() < 1e-12);
/// assert!((r.support(&-Vec2::y()) - (0.0315 + x_rw)).abs() < 1e-12);
/// ```
pub fn lrwp_region_2d(
    bos: &ConvexPolygon,
    m_c_max: f64,
    mass: f64,
    g: f64,
) -> Result<ConvexPolygon> {
    let x_rw = x_rw_max(m_c_max, mass, g)?;
    if x_rw == 0.0 {
        return Ok(*bos);
    }
    let square = ConvexPolygon::rectangle(-x_rw, x_rw, -x_rw, x_rw)?;
    Ok(bos.minkowski_sum(&square)?)
}

/// The 1D capture region of section 5.6.1 for a CoP held at `x_p`: the set
/// of capture points `x_cmp = x_p + m_c/(M g)` (5.59), (5.60) reachable with
/// `|m_c| <= m_c_max`, i.e. `[x_p - x_RW^max, x_p + x_RW^max]` (m). An xCoM
/// in this interval can be brought to rest by a constant RW torque (by
/// (5.61) with `x_cmp = x_ex`). Its union over all CoPs of the BoS is the
/// enlarged region (5.62) ([`lrwp_region`]). Errors if `m_c_max = 0` (the
/// capture region degenerates to the CP itself).
///
/// ```
/// use balance_core::stability::region::capture_region;
/// let c = capture_region(0.01, 2.0, 7.0, 9.81).unwrap();
/// assert!(c.contains(0.035) && !c.contains(0.045));
/// ```
pub fn capture_region(x_p: f64, m_c_max: f64, mass: f64, g: f64) -> Result<Interval> {
    finite("x_p", x_p)?;
    let x_rw = x_rw_max(m_c_max, mass, g)?;
    Interval::new(x_p - x_rw, x_p + x_rw)
}

/// The 2D capture region for a CoP held at `r_p`: the square `r_p +
/// [-x_RW^max, x_RW^max]^2` of CMPs reachable with per-axis bounded
/// centroidal moments `|m_x|, |m_y| <= m_c_max` (see [`lrwp_region_2d`]).
/// Errors if `m_c_max = 0` or the square is numerically degenerate.
///
/// ```
/// use balance_core::{stability::region::capture_region_2d, Vec2};
/// let c = capture_region_2d(&Vec2::new(0.01, 0.0), 2.0, 7.0, 9.81).unwrap();
/// assert!(c.contains(&Vec2::new(0.035, -0.02)));
/// ```
pub fn capture_region_2d(r_p: &Vec2, m_c_max: f64, mass: f64, g: f64) -> Result<ConvexPolygon> {
    crate::error::finite_vec("r_p", r_p)?;
    let x_rw = x_rw_max(m_c_max, mass, g)?;
    if x_rw == 0.0 {
        return Err(Error::InvalidSetting {
            name: "m_c_max",
            reason: "must be > 0 for a 2D capture region",
        });
    }
    Ok(ConvexPolygon::rectangle(
        r_p.x - x_rw,
        r_p.x + x_rw,
        r_p.y - x_rw,
        r_p.y + x_rw,
    )?)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::GRAVITY;
    use crate::math::float::sqrt;
    use crate::stability::points::{cmp, lip_closed_form, xcom_closed_form};
    use crate::stability::states::{DiscreteState, classify};

    const Z: f64 = 0.279;
    const L_F: f64 = 0.096;
    const M: f64 = 7.0;
    const MC_MAX: f64 = 2.0;

    fn omega() -> f64 {
        sqrt(GRAVITY / Z)
    }
    fn bos() -> Interval {
        Interval::symmetric(L_F).unwrap()
    }

    #[test]
    fn interval_rejects_bad_ends() {
        assert!(Interval::new(f64::NAN, 1.0).is_err());
        assert!(Interval::new(0.0, f64::INFINITY).is_err());
        assert!(Interval::new(1.0, 1.0).is_err());
        assert!(Interval::symmetric(0.0).is_err());
        assert!(bos().enlarged(-0.2).is_err());
    }

    #[test]
    fn inside_states_come_to_rest_with_cop_at_capture_point() {
        // Every xCoM strictly inside (-l_f, l_f): put the CoP at the CP
        // (5.48), which is in the BoS; (5.16) converges to (x_p, 0).
        let w = omega();
        for i in 0..21 {
            for j in 0..21 {
                let x0 = -0.09 + 0.009 * f64::from(i);
                let v0 = -1.0 + 0.1 * f64::from(j);
                let x_ex = x0 + v0 / w;
                if !bos().contains_strict(x_ex) {
                    continue;
                }
                let x_p = x_ex;
                assert!(bos().contains(x_p));
                let (x, v) = lip_closed_form(x0, v0, x_p, w, 3.0).unwrap();
                assert!((x - x_p).abs() < 1e-6, "x {x} vs {x_p}");
                assert!(v.abs() < 1e-5, "v {v}");
            }
        }
    }

    #[test]
    fn outside_states_cannot_be_brought_to_rest() {
        let w = omega();
        // x_ex = 0.101 m > l_f.
        let (x0, v0) = (0.0, 0.6);
        let x_ex = x0 + v0 / w;
        assert!(!in_stability_region(&bos(), x0, v0, w).unwrap());
        // Most favourable constant CoP: the nearest (front) boundary.
        let (x, v) = lip_closed_form(x0, v0, L_F, w, 2.0).unwrap();
        assert!(x > 1.0 && v > 1.0, "diverges: x = {x}, v = {v}");
        // (5.8): for any CoP in the BoS, xdot_ex = omega (x_ex - x_p) >=
        // omega (x_ex - l_f) > 0, so the xCoM only moves away.
        for k in 0..=100 {
            let x_p = -L_F + 2.0 * L_F * f64::from(k) / 100.0;
            let rate = w * (x_ex - x_p);
            assert!(rate >= w * (x_ex - L_F) - 1e-15 && rate > 0.0);
            assert!(xcom_closed_form(x_ex, x_p, w, 1.0).unwrap() > x_ex);
        }
    }

    #[test]
    fn lrwp_region_enlarges_by_m_over_mg_on_each_side() {
        let r = lrwp_region(&bos(), MC_MAX, M, GRAVITY).unwrap();
        let d = MC_MAX / (M * GRAVITY);
        assert!((d - 0.029_125).abs() < 1e-6);
        assert!((r.max() - L_F - d).abs() < 1e-15);
        assert!((-r.min() - L_F - d).abs() < 1e-15);
        assert_eq!(lrwp_region(&bos(), 0.0, M, GRAVITY).unwrap(), bos());
        assert!(lrwp_region(&bos(), -1.0, M, GRAVITY).is_err());
    }

    #[test]
    fn fig_5_13_states_a_b_c_classify_as_caption() {
        let w = omega();
        let lip = bos();
        let lrwp = lrwp_region(&lip, MC_MAX, M, GRAVITY).unwrap();
        // A: x_ex = 0.051 m; B: x_ex = 0.117 m; C: x_ex = 0.151 m.
        let a = (0.0, 0.3);
        let b = (0.05, 0.4);
        let c = (0.05, 0.6);
        assert!(in_stability_region(&lip, a.0, a.1, w).unwrap());
        assert!(!in_stability_region(&lip, b.0, b.1, w).unwrap());
        assert!(in_stability_region(&lrwp, b.0, b.1, w).unwrap());
        assert!(!in_stability_region(&lrwp, c.0, c.1, w).unwrap());
        // State B is recoverable: CoP at the front edge plus the full RW
        // torque puts the CMP (5.59) at l_f + x_RW^max > x_ex, so (5.61)
        // drives the xCoM back; with zero torque it diverges.
        let x_ex_b = b.0 + b.1 / w;
        let x_cmp = cmp(L_F, MC_MAX, M, GRAVITY).unwrap();
        assert!(w * (x_ex_b - x_cmp) < 0.0);
        assert!(w * (x_ex_b - L_F) > 0.0);
        // State C: even the full RW torque cannot reverse the xCoM.
        let x_ex_c = c.0 + c.1 / w;
        assert!(w * (x_ex_c - x_cmp) > 0.0);
        // In the discrete states of 5.3.3 with the CoP at the front edge,
        // B and C of Fig. 5.13 are state (D) w.r.t. the foot alone.
        let cl = classify(&lip, b.0, x_ex_b, L_F).unwrap();
        assert_eq!(cl.state, DiscreteState::D);
    }

    #[test]
    fn strict_shifted_region_equals_strict_region_in_original_coordinates() {
        let w = omega();
        for k in 0..50 {
            let x_des = -0.05 + 0.002 * f64::from(k);
            for j in 0..40 {
                let x = -0.1 + 0.005 * f64::from(j);
                let v = 0.3 - 0.01 * f64::from(j);
                let a = in_stability_region_strict_shifted(&bos(), x_des, x, v, w).unwrap();
                let b = bos().contains_strict(x + v / w);
                assert_eq!(a, b);
            }
        }
    }

    #[test]
    fn boundary_lines_bound_the_region() {
        let w = omega();
        for k in 0..=20 {
            let x = -0.2 + 0.02 * f64::from(k);
            let (lo, hi) = region_boundary_velocities(&bos(), w, x).unwrap();
            assert!(in_stability_region(&bos(), x, lo + 1e-9, w).unwrap());
            assert!(in_stability_region(&bos(), x, hi - 1e-9, w).unwrap());
            assert!(!in_stability_region(&bos(), x, hi + 1e-9, w).unwrap());
            assert!(!in_stability_region(&bos(), x, lo - 1e-9, w).unwrap());
        }
    }

    #[test]
    fn lrwp_region_2d_is_foot_enlarged_by_x_rw_and_capture_region_is_square() {
        let foot = ConvexPolygon::rectangle(-0.040, 0.058, -0.0315, 0.0315).unwrap();
        let d = MC_MAX / (M * GRAVITY);
        let r = lrwp_region_2d(&foot, MC_MAX, M, GRAVITY).unwrap();
        let e = foot.enlarged(d).unwrap();
        for (a, b) in r.vertices().iter().zip(e.vertices()) {
            assert!((a - b).norm() < 1e-12);
        }
        assert!((r.area() - (0.098 + 2.0 * d) * (0.063 + 2.0 * d)).abs() < 1e-12);
        assert_eq!(lrwp_region_2d(&foot, 0.0, M, GRAVITY).unwrap(), foot);
        let c = capture_region_2d(&Vec2::new(0.01, 0.02), MC_MAX, M, GRAVITY).unwrap();
        assert!((c.area() - 4.0 * d * d).abs() < 1e-15);
        assert!(capture_region_2d(&Vec2::zeros(), 0.0, M, GRAVITY).is_err());
        let c1 = capture_region(0.01, MC_MAX, M, GRAVITY).unwrap();
        assert!((c1.length() - 2.0 * d).abs() < 1e-15);
        assert!((c1.center() - 0.01).abs() < 1e-15);
    }

    #[test]
    fn region_functions_reject_non_finite_input() {
        let w = omega();
        assert!(in_stability_region(&bos(), f64::NAN, 0.0, w).is_err());
        assert!(in_stability_region(&bos(), 0.0, 0.0, 0.0).is_err());
        assert!(
            in_stability_region_2d(
                &ConvexPolygon::rectangle(0.0, 1.0, 0.0, 1.0).unwrap(),
                &Vec2::new(f64::INFINITY, 0.0)
            )
            .is_err()
        );
        assert!(boundary_velocity(f64::NAN, w, 0.0).is_err());
        assert!(x_rw_max(1e300, 1e-300, 1.0).is_err());
    }
}
