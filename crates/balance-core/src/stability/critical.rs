//! Critical time: how long until the xCoM reaches the BoS boundary
//! (section 5.3.3, State (C) of Fig. 5.3), in three forms.
//!
//! - [`critical_time_printed`]: (5.10) as printed, `t_cr ~ (l_f -
//!   x_ex)/xdot_g`, the margin divided by the *gCoM* velocity.
//! - [`critical_time_exact`]: the exact time under a constant CoP, from the
//!   closed-form xCoM (5.50) `x_ex(t) = (x_ex0 - x_p) e^{omega t} + x_p`:
//!   `t_cr = ln((l_f - x_p)/(x_ex - x_p)) / omega`.
//! - [`critical_time_first_order`]: the first-order form of the exact time,
//!   the margin divided by the *xCoM* velocity (5.8) `omega (x_ex - x_p)`
//!   (since `ln(1 + u) ~ u`). It never underestimates the exact time.
//!
//! (5.10) can be far from the exact time: by a factor of about 3.7 at the
//! ordinary state `x_g = 0.02 m`, `xdot_g = 0.1 m/s`, `x_p = 0` of data
//! set (5.17), and about 9 in State (C) at `x_g = 0.05 m`, `xdot_g =
//! 0.05 m/s` (see `docs/errata.md` and the tests). It coincides with the
//! first-order form only when the gCoM is over the CoP (`x_g = x_p`).
//!
//! The `_lrwp` variants apply (5.62): `l_f -> l_f + x_RW^max` (both ends of
//! the BoS move out by `x_RW^max`) and, for the exact and first-order forms,
//! the CoP is replaced by the CMP (5.61).
//!
//! The BoS is an [`Interval`]; the boundary reached is the front (`max`)
//! one when the xCoM moves forward and the rear (`min`) one otherwise.

use crate::Result;
use crate::error::{check_finite, positive};
use crate::math::float::ln;
use crate::stability::region::Interval;

/// Which end of the BoS interval is reached.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Bound {
    /// The rear end `min` (`-l_f`).
    Min,
    /// The front end `max` (`l_f`).
    Max,
}

/// Outcome of a critical-time computation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum CriticalTime {
    /// The xCoM reaches the boundary `bound` after `t > 0` seconds.
    Reaches {
        /// Critical time `t_cr`, s.
        t: f64,
        /// The end of the BoS that is reached.
        bound: Bound,
    },
    /// The xCoM never reaches the boundary: it is at rest (at the CoP, or
    /// with zero gCoM velocity for (5.10)), or the time overflows.
    Never,
    /// The xCoM is already on or outside the boundary (`t_cr = 0`): State
    /// (D) of Fig. 5.3 or the transition to it.
    AlreadyOutside,
}

impl CriticalTime {
    /// The time in seconds: `Some(t)` for [`CriticalTime::Reaches`],
    /// `Some(0.0)` for [`CriticalTime::AlreadyOutside`], `None` for
    /// [`CriticalTime::Never`].
    #[must_use]
    pub fn time(&self) -> Option<f64> {
        match *self {
            CriticalTime::Reaches { t, .. } => Some(t),
            CriticalTime::AlreadyOutside => Some(0.0),
            CriticalTime::Never => None,
        }
    }
}

fn outcome(t: f64, bound: Bound) -> CriticalTime {
    if t.is_finite() {
        CriticalTime::Reaches { t, bound }
    } else {
        CriticalTime::Never
    }
}

/// The part the three forms share: [`CriticalTime::AlreadyOutside`] unless
/// the xCoM is strictly inside, [`CriticalTime::Never`] for `rate = 0`,
/// else `time(edge)` (s) for the coordinate `edge` (m) of the end the xCoM
/// moves to (`rate > 0`: the front end `max`).
fn time_to_edge(
    bos: &Interval,
    x_ex: f64,
    rate: f64,
    time: impl FnOnce(f64) -> f64,
) -> CriticalTime {
    if !bos.contains_strict(x_ex) {
        return CriticalTime::AlreadyOutside;
    }
    let (edge, bound) = if rate > 0.0 {
        (bos.max(), Bound::Max)
    } else if rate < 0.0 {
        (bos.min(), Bound::Min)
    } else {
        return CriticalTime::Never;
    };
    outcome(time(edge), bound)
}

/// Critical time as printed in (5.10): `t_cr ~ (l_f - x_ex)/xdot_g` (s),
/// the margin (5.4) toward the direction of the gCoM velocity `xdot_g`
/// (m/s) divided by `|xdot_g|`. An approximation that divides by the wrong
/// velocity (see the module docs); prefer [`critical_time_exact`].
///
/// ```
/// use balance_core::stability::{critical::critical_time_printed, region::Interval};
/// let bos = Interval::symmetric(0.096).unwrap();
/// let t = critical_time_printed(&bos, 0.046, 0.1).unwrap().time().unwrap();
/// assert!((t - 0.5).abs() < 1e-12);
/// ```
pub fn critical_time_printed(bos: &Interval, x_ex: f64, xdot_g: f64) -> Result<CriticalTime> {
    check_finite!(x_ex, xdot_g);
    Ok(time_to_edge(bos, x_ex, xdot_g, |edge| {
        (edge - x_ex).abs() / xdot_g.abs()
    }))
}

/// Exact critical time under a constant CoP `x_p` (m), from (5.50): the
/// xCoM moves away from the CoP, and reaches the front end at `t =
/// ln((x_max - x_p)/(x_ex - x_p))/omega` if `x_ex > x_p`, the rear end at
/// `t = ln((x_p - x_min)/(x_p - x_ex))/omega` if `x_ex < x_p`; never if
/// `x_ex = x_p` (the CP, (5.48)). `omega > 0` (1/s).
///
/// The CoP is normally inside the BoS; any finite `x_p` is accepted.
///
/// ```
/// use balance_core::stability::{critical::critical_time_exact, region::Interval};
/// let bos = Interval::symmetric(0.096).unwrap();
/// let t = critical_time_exact(&bos, 0.048, 0.0, 5.0).unwrap().time().unwrap();
/// assert!((t - 2f64.ln() / 5.0).abs() < 1e-15);
/// ```
pub fn critical_time_exact(
    bos: &Interval,
    x_ex: f64,
    x_p: f64,
    omega: f64,
) -> Result<CriticalTime> {
    cop_driven(bos, x_ex, x_p, omega, Form::Exact)
}

/// The two forms of the time under a constant CoP.
#[derive(Clone, Copy)]
enum Form {
    /// (5.50): `|edge - x_p| = |x_ex - x_p| e^{omega t}`.
    Exact,
    /// The margin over the xCoM speed (5.8), the first order of `Exact`.
    FirstOrder,
}

fn cop_driven(bos: &Interval, x_ex: f64, x_p: f64, omega: f64, form: Form) -> Result<CriticalTime> {
    check_finite!(x_ex, x_p);
    positive("omega", omega)?;
    let d = x_ex - x_p;
    Ok(time_to_edge(bos, x_ex, d, |edge| match form {
        Form::Exact => ln((edge - x_p).abs() / d.abs()) / omega,
        Form::FirstOrder => (edge - x_ex).abs() / (omega * d).abs(),
    }))
}

/// First-order form of [`critical_time_exact`]: the margin toward the side
/// the xCoM moves to, divided by the xCoM speed `|omega (x_ex - x_p)|` of
/// (5.8) (s). Always `>=` the exact time (`ln(1 + u) <= u`), and close to it
/// when the margin is small compared with `|x_ex - x_p|`.
///
/// ```
/// use balance_core::stability::{critical::critical_time_first_order, region::Interval};
/// let bos = Interval::symmetric(0.096).unwrap();
/// let t = critical_time_first_order(&bos, 0.048, 0.0, 5.0).unwrap().time().unwrap();
/// assert!((t - 0.2).abs() < 1e-15);
/// ```
pub fn critical_time_first_order(
    bos: &Interval,
    x_ex: f64,
    x_p: f64,
    omega: f64,
) -> Result<CriticalTime> {
    cop_driven(bos, x_ex, x_p, omega, Form::FirstOrder)
}

/// (5.10) with the LRWP enlargement (5.62): [`critical_time_printed`] on the
/// BoS enlarged by `x_rw_max >= 0` (m) on each side.
///
/// ```
/// use balance_core::stability::{critical::critical_time_printed_lrwp, region::Interval};
/// let bos = Interval::symmetric(0.096).unwrap();
/// let t = critical_time_printed_lrwp(&bos, 0.004, 0.05, 0.1).unwrap().time().unwrap();
/// assert!((t - 0.5).abs() < 1e-12);
/// ```
pub fn critical_time_printed_lrwp(
    bos: &Interval,
    x_rw_max: f64,
    x_ex: f64,
    xdot_g: f64,
) -> Result<CriticalTime> {
    critical_time_printed(&enlarge(bos, x_rw_max)?, x_ex, xdot_g)
}

/// The exact critical time with the LRWP enlargement (5.62): the BoS
/// enlarged by `x_rw_max >= 0` (m) and the constant CMP `x_cmp` (5.59) in
/// place of the CoP, from (5.61) and (5.50).
///
/// ```
/// use balance_core::stability::{critical::critical_time_exact_lrwp, region::Interval};
/// let bos = Interval::symmetric(0.096).unwrap();
/// let t = critical_time_exact_lrwp(&bos, 0.004, 0.05, 0.0, 5.0).unwrap().time().unwrap();
/// assert!((t - 2f64.ln() / 5.0).abs() < 1e-15);
/// ```
pub fn critical_time_exact_lrwp(
    bos: &Interval,
    x_rw_max: f64,
    x_ex: f64,
    x_cmp: f64,
    omega: f64,
) -> Result<CriticalTime> {
    cop_driven(&enlarge(bos, x_rw_max)?, x_ex, x_cmp, omega, Form::Exact)
}

/// The first-order critical time with the LRWP enlargement (5.62) and the
/// CMP `x_cmp` in place of the CoP (5.61).
///
/// ```
/// use balance_core::stability::{critical::critical_time_first_order_lrwp, region::Interval};
/// let bos = Interval::symmetric(0.096).unwrap();
/// let t = critical_time_first_order_lrwp(&bos, 0.004, 0.05, 0.0, 5.0).unwrap().time().unwrap();
/// assert!((t - 0.2).abs() < 1e-15);
/// ```
pub fn critical_time_first_order_lrwp(
    bos: &Interval,
    x_rw_max: f64,
    x_ex: f64,
    x_cmp: f64,
    omega: f64,
) -> Result<CriticalTime> {
    cop_driven(
        &enlarge(bos, x_rw_max)?,
        x_ex,
        x_cmp,
        omega,
        Form::FirstOrder,
    )
}

fn enlarge(bos: &Interval, x_rw_max: f64) -> Result<Interval> {
    crate::error::nonnegative("x_rw_max", x_rw_max)?;
    bos.enlarged(x_rw_max)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::GRAVITY;
    use crate::stability::points::{cmp, lip_closed_form, omega_lip, xcom};
    use crate::stability::region::x_rw_max;
    use proptest::prelude::*;

    fn bos() -> Interval {
        Interval::symmetric(0.096).unwrap()
    }
    fn w() -> f64 {
        omega_lip(0.279, GRAVITY).unwrap()
    }
    /// The xCoM (5.3) of the gCoM state `(x_g, xdot_g)` for data set (5.17).
    fn xcom_of(x_g: f64, xdot_g: f64) -> f64 {
        xcom(x_g, xdot_g, w()).unwrap()
    }
    /// The time of a form's result that reaches the boundary, s.
    fn time(ct: Result<CriticalTime>) -> f64 {
        ct.unwrap().time().unwrap()
    }

    /// Time for the simulated xCoM (closed form (5.16) of the gCoM state,
    /// then (5.3)) to reach `bound`, by bracketing and bisection.
    fn simulated_time(x0: f64, v0: f64, x_p: f64, bound: f64) -> f64 {
        let w = w();
        let gap = |t: f64| {
            let (x, v) = lip_closed_form(x0, v0, x_p, w, t).unwrap();
            (xcom(x, v, w).unwrap() - bound) * (bound - x_p).signum()
        };
        let (mut lo, mut hi) = (0.0, 1e-3);
        while gap(hi) < 0.0 {
            lo = hi;
            hi *= 2.0;
            assert!(hi < 100.0);
        }
        for _ in 0..100 {
            let mid = 0.5 * (lo + hi);
            if gap(mid) < 0.0 {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        0.5 * (lo + hi)
    }

    /// `(x_g, xdot_g)` of data set (5.17): gCoM over the CoP, an ordinary
    /// state, State (C).
    const STATES: [(f64, f64); 3] = [(0.0, 0.3), (0.02, 0.1), (0.05, 0.05)];

    #[test]
    fn exact_time_matches_simulation() {
        let w = w();
        let others = [(0.03, 0.2, 0.01), (-0.02, -0.2, 0.0), (0.0, -0.1, 0.03)];
        let states = STATES.iter().map(|&(x, v)| (x, v, 0.0)).chain(others);
        for (x0, v0, x_p) in states {
            let x_ex = xcom_of(x0, v0);
            let CriticalTime::Reaches { t, bound } =
                critical_time_exact(&bos(), x_ex, x_p, w).unwrap()
            else {
                panic!("expected a critical time for {x0}, {v0}");
            };
            let b = match bound {
                Bound::Max => bos().max(),
                Bound::Min => bos().min(),
            };
            let sim = simulated_time(x0, v0, x_p, b);
            // The closed form and the integration agree to rounding.
            assert!(((t - sim) / sim).abs() < 1e-8, "{t} vs {sim}");
        }
    }

    #[test]
    fn printed_5_10_is_off_by_the_measured_factors() {
        // Ratios (5.10)/exact measured at three states of data set (5.17),
        // CoP at the ankle.
        // The measured ratios: more than a factor 2 off at the ordinary state
        // (`docs/errata.md`: ~4x).
        let w = w();
        for ((x0, v0), ratio) in STATES.into_iter().zip([1.401, 3.664, 8.974]) {
            let x_ex = xcom_of(x0, v0);
            let p = time(critical_time_printed(&bos(), x_ex, v0));
            let e = time(critical_time_exact(&bos(), x_ex, 0.0, w));
            let f = time(critical_time_first_order(&bos(), x_ex, 0.0, w));
            assert!((p / e - ratio).abs() < 1e-3, "ratio {}", p / e);
            assert!(f >= e);
        }
        // (5.10) equals the first-order form when x_g = x_p.
        let x_ex = xcom_of(0.0, 0.3);
        let p = time(critical_time_printed(&bos(), x_ex, 0.3));
        let f = time(critical_time_first_order(&bos(), x_ex, 0.0, w));
        assert!((p - f).abs() < 1e-15);
    }

    #[test]
    fn never_and_already_outside() {
        let w = w();
        // At the CP: never.
        assert_eq!(
            critical_time_exact(&bos(), 0.03, 0.03, w).unwrap(),
            CriticalTime::Never
        );
        assert_eq!(
            critical_time_first_order(&bos(), 0.03, 0.03, w).unwrap(),
            CriticalTime::Never
        );
        assert_eq!(
            critical_time_printed(&bos(), 0.03, 0.0).unwrap(),
            CriticalTime::Never
        );
        for x_ex in [0.096, 0.1, -0.2] {
            for ct in [
                critical_time_exact(&bos(), x_ex, 0.0, w).unwrap(),
                critical_time_first_order(&bos(), x_ex, 0.0, w).unwrap(),
                critical_time_printed(&bos(), x_ex, 0.1).unwrap(),
            ] {
                assert_eq!(ct, CriticalTime::AlreadyOutside);
                assert_eq!(ct.time(), Some(0.0));
            }
        }
        // xCoM behind the CoP moves backward: the rear boundary is reached.
        let ct = critical_time_exact(&bos(), 0.01, 0.02, w).unwrap();
        assert!(matches!(
            ct,
            CriticalTime::Reaches {
                bound: Bound::Min,
                ..
            }
        ));
        assert_eq!(CriticalTime::Never.time(), None);
    }

    #[test]
    fn lrwp_enlargement_lengthens_the_critical_time() {
        let w = w();
        let x_rw = x_rw_max(2.0, 7.0, GRAVITY).unwrap();
        let x_ex = xcom_of(0.05, 0.2);
        let t0 = time(critical_time_exact(&bos(), x_ex, 0.0, w));
        let t1 = time(critical_time_exact_lrwp(&bos(), x_rw, x_ex, 0.0, w));
        assert!(t1 > t0);
        // Beyond l_f but within l_f + x_RW^max: outside for the LIP only.
        let x_ex = 0.11;
        assert_eq!(
            critical_time_exact(&bos(), x_ex, 0.096, w).unwrap(),
            CriticalTime::AlreadyOutside
        );
        // Full RW torque with the CoP at the edge: the CMP is ahead of the
        // xCoM, which now moves backward (toward the rear bound).
        let x_cmp = cmp(0.096, 2.0, 7.0, GRAVITY).unwrap();
        let ct = critical_time_exact_lrwp(&bos(), x_rw, x_ex, x_cmp, w).unwrap();
        assert!(matches!(
            ct,
            CriticalTime::Reaches {
                bound: Bound::Min,
                ..
            }
        ));
        let p = critical_time_printed_lrwp(&bos(), x_rw, x_ex, 0.1).unwrap();
        assert!(matches!(
            p,
            CriticalTime::Reaches {
                bound: Bound::Max,
                ..
            }
        ));
        let f = critical_time_first_order_lrwp(&bos(), x_rw, x_ex, 0.0, w).unwrap();
        assert!(f.time().unwrap() > 0.0);
        assert!(critical_time_exact_lrwp(&bos(), -1.0, x_ex, 0.0, w).is_err());
    }

    proptest! {
        #[test]
        fn first_order_never_underestimates_exact(
            x_ex in -0.095..0.095f64, x_p in -0.096..0.096f64,
        ) {
            let w = w();
            let e = critical_time_exact(&bos(), x_ex, x_p, w).unwrap();
            let f = critical_time_first_order(&bos(), x_ex, x_p, w).unwrap();
            match (e, f) {
                (CriticalTime::Reaches { t: te, bound: be }, CriticalTime::Reaches { t: tf, bound: bf }) => {
                    prop_assert_eq!(be, bf);
                    prop_assert!(tf >= te * (1.0 - 1e-12));
                }
                (a, b) => prop_assert_eq!(a, b),
            }
        }

        #[test]
        fn no_panic_on_any_input(
            a in prop::num::f64::ANY, b in prop::num::f64::ANY,
            c in prop::num::f64::ANY, d in prop::num::f64::ANY,
        ) {
            let _ = critical_time_printed(&bos(), a, b);
            let _ = critical_time_exact(&bos(), a, b, c);
            let _ = critical_time_first_order(&bos(), a, b, c);
            let _ = critical_time_printed_lrwp(&bos(), a, b, c);
            let _ = critical_time_exact_lrwp(&bos(), a, b, c, d);
            let _ = critical_time_first_order_lrwp(&bos(), a, b, c, d);
        }
    }
}
