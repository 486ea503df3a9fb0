//! Regulator-type ZMP stabilizer and the "best CoM-ZMP regulator",
//! section 5.4.3, eqs. (5.27)-(5.31).
//!
//! Coordinates are shifted by the desired gCoM position (sagittal `x`, m):
//! `x* = x_g - x_g^des`, `xdot* = xdot_g`, and the ZMP/CoP input `u = x_p^ref`
//! is computed in shifted coordinates and returned both shifted and absolute.
//!
//! **Gain convention (`docs/errata.md`).** (5.27) and (5.31) print
//! `u = -k1 xdot* - k2 x*`, but the closed loop (5.28) and the gain formulas
//! `k1 = -(q1 q2 + 1)` (dimensionless), `k2 = (q1 + q2)/omega` (s) only agree
//! with `u = -k1 x* - k2 xdot*`. This module implements the consistent form
//! `u = -k1 x* - k2 xdot*`, so that the closed loop is exactly (5.28) with
//! poles `omega q1`, `omega q2`.
//!
//! **BoS limits.** The chapter writes the limiter as `-l_f* <= u <= l_f*` with
//! `l_f* = l_f - x_g^des`; for `x_g^des != 0` the lower limit in shifted
//! coordinates is `-l_f - x_g^des`, not `-l_f*`. The settings take the BoS as
//! an interval `[bos_min, bos_max]` about the ankle (absolute coordinates);
//! the shifted limits are `[bos_min - x_g^des, bos_max - x_g^des]`, which is
//! `[-l_f, l_f]` for the chapter's case (symmetric BoS, `x_g^des = 0`).
//!
//! **Overlap.** With poles `(-1, q)`, `q < 0`, `k2 = k1/omega` and the
//! constrained-control lines (5.31) are parallel to, and nested inside, the
//! dynamic-stability strip (5.30): then every state with `|x_ex*| < l_f*`
//! converges under the saturated law. Other poles make the lines intersect
//! and some states of the strip are lost (Fig. 5.9 A). Note that the
//! stability region is an unbounded strip, so any "fraction of states" is
//! relative to a stated window.

use crate::error::check_finite;
use crate::math::float::sqrt;
use crate::math::linear::{Pole, lip_regulator_gains};
use crate::{Error, GRAVITY, Result};
use nalgebra::Matrix2;

/// Settings of [`BestComZmp`]. Defaults: data set (5.17) and the
/// overlapping pole pair `(-1, -0.2)` of Fig. 5.9 B.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BestComZmpSettings {
    /// Constant CoM height `z_g` of the LIP, m (5.17: 0.279).
    pub z_g: f64,
    /// Gravity `g`, m/s^2.
    pub g: f64,
    /// Desired closed-loop poles in units of `omega` (`q1`, `q2`,
    /// dimensionless, real or a conjugate pair, negative real parts); the
    /// poles of (5.28) are `omega q1`, `omega q2`.
    pub poles: [Pole; 2],
    /// Rear BoS boundary (absolute sagittal coordinate), m (5.17: `-l_f = -0.096`).
    pub bos_min: f64,
    /// Front BoS boundary (absolute sagittal coordinate), m (5.17: `l_f = 0.096`).
    pub bos_max: f64,
}

impl Default for BestComZmpSettings {
    fn default() -> Self {
        Self {
            z_g: 0.279,
            g: GRAVITY,
            poles: [Pole::new(-1.0, 0.0), Pole::new(-0.2, 0.0)],
            bos_min: -0.096,
            bos_max: 0.096,
        }
    }
}

/// A straight line `xdot* = slope x* + intercept` in the shifted gCoM phase
/// plane (`x*` in m, `xdot*` in m/s), for plotting the boundaries of
/// Fig. 5.9.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PhaseLine {
    /// Slope, 1/s.
    pub slope: f64,
    /// Intercept, m/s.
    pub intercept: f64,
}

/// Output of [`BestComZmp::step`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BestComZmpOutput {
    /// ZMP/CoP reference `x_p^ref` in absolute coordinates, m (after the limiter).
    pub zmp: f64,
    /// The same in shifted coordinates, `u = x_p^ref - x_g^des`, m.
    pub u_shifted: f64,
    /// The unsaturated law `-k1 x* - k2 xdot*` (shifted), m.
    pub u_unsaturated: f64,
    /// Whether the limiter (BoS bounds) was active.
    pub saturated: bool,
    /// Shifted xCoM `x_ex* = x* + xdot*/omega`, m.
    pub xcom_shifted: f64,
    /// Whether the state is strictly inside the dynamic stability strip (5.30).
    pub in_stability_region: bool,
}

/// Regulator-type ZMP stabilizer (5.27)-(5.31) with the BoS limiter.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BestComZmp {
    omega: f64,
    k1: f64,
    k2: f64,
    bos_min: f64,
    bos_max: f64,
}

/// Whether the (dimensionless) poles satisfy the overlap condition
/// `(q1 + 1)(q2 + 1) = 0` of section 5.4.3, within `tol`.
#[must_use]
pub fn poles_overlap(q: &[Pole; 2], tol: f64) -> bool {
    crate::math::linear::modulus((q[0] + 1.0) * (q[1] + 1.0)) <= tol
}

impl BestComZmp {
    /// Builds the regulator; gains from the poles by
    /// [`lip_regulator_gains`] (`k1 = -(q1 q2 + 1)`, `k2 = (q1 + q2)/omega`).
    ///
    /// # Errors
    /// `InvalidSetting` if `z_g`, `g` are not positive, `bos_min >= bos_max`,
    /// a pole has a non-negative real part, or the poles are not closed under
    /// conjugation; `NonFinite` for non-finite settings.
    pub fn new(s: BestComZmpSettings) -> Result<Self> {
        crate::error::positive("z_g", s.z_g)?;
        crate::error::positive("g", s.g)?;
        super::bos_interval(s.bos_min, s.bos_max)?;
        let omega = sqrt(s.g / s.z_g);
        let [k1, k2] = lip_regulator_gains(omega, &s.poles)?;
        if !(k1.is_finite() && k2.is_finite()) {
            return Err(Error::InvalidSetting {
                name: "poles",
                reason: "gains overflow",
            });
        }
        if s.poles.iter().any(|p| p.re >= 0.0) {
            return Err(Error::InvalidSetting {
                name: "poles",
                reason: "real parts must be < 0",
            });
        }
        Ok(Self {
            omega,
            k1,
            k2,
            bos_min: s.bos_min,
            bos_max: s.bos_max,
        })
    }

    /// `omega = sqrt(g/z_g)`, 1/s.
    #[must_use]
    pub fn omega(&self) -> f64 {
        self.omega
    }

    /// Gains `[k1, k2]` (dimensionless, s) of `u = -k1 x* - k2 xdot*`.
    #[must_use]
    pub fn gains(&self) -> [f64; 2] {
        [self.k1, self.k2]
    }

    /// Closed-loop matrix of (5.28), `[[0, 1], [omega^2 (k1 + 1), omega^2 k2]]`
    /// (valid while the limiter is inactive).
    #[must_use]
    pub fn closed_loop_matrix(&self) -> Matrix2<f64> {
        let w2 = self.omega * self.omega;
        Matrix2::new(0.0, 1.0, w2 * (self.k1 + 1.0), w2 * self.k2)
    }

    /// Whether `k2 = k1/omega` (relative tolerance 1e-9): the constrained-
    /// control and dynamic-stability regions overlap (section 5.4.3).
    #[must_use]
    pub fn is_overlapping(&self) -> bool {
        let d = self.k2 - self.k1 / self.omega;
        d.abs() <= 1e-9 * (self.k2.abs() + (self.k1 / self.omega).abs()).max(1e-300)
    }

    /// Shifted BoS limits `[bos_min - x_des, bos_max - x_des]`, m.
    #[must_use]
    pub fn shifted_limits(&self, x_des: f64) -> [f64; 2] {
        [self.bos_min - x_des, self.bos_max - x_des]
    }

    /// The two boundary lines of the dynamic stability strip (5.30),
    /// `x* + xdot*/omega = limit`, i.e. `xdot* = -omega x* + omega limit`,
    /// for the lower and upper shifted limit (shifted coordinates).
    #[must_use]
    pub fn stability_boundaries(&self, x_des: f64) -> [PhaseLine; 2] {
        self.shifted_limits(x_des).map(|l| PhaseLine {
            slope: -self.omega,
            intercept: self.omega * l,
        })
    }

    /// The two constrained-control boundary lines (5.31),
    /// `-k1 x* - k2 xdot* = limit`, i.e. `xdot* = -(k1/k2) x* - limit/k2`,
    /// for the lower and upper shifted limit; `None` when `k2 = 0` (the lines
    /// are vertical, `x* = -limit/k1`).
    #[must_use]
    pub fn constrained_control_boundaries(&self, x_des: f64) -> Option<[PhaseLine; 2]> {
        if self.k2 == 0.0 {
            return None;
        }
        Some(self.shifted_limits(x_des).map(|l| PhaseLine {
            slope: -self.k1 / self.k2,
            intercept: -l / self.k2,
        }))
    }

    /// One control step: `u = sat(-k1 x* - k2 xdot*)` on the shifted BoS
    /// limits, returned as the absolute ZMP reference `x_g^des + u`.
    ///
    /// `x_g` (m), `xdot_g` (m/s): measured gCoM state; `x_des` (m): desired
    /// gCoM position.
    ///
    /// # Errors
    /// `NonFinite` for non-finite input (or an overflowing result).
    pub fn step(&self, x_g: f64, xdot_g: f64, x_des: f64) -> Result<BestComZmpOutput> {
        check_finite!(x_g, xdot_g, x_des);
        let xs = x_g - x_des;
        let [lo, hi] = self.shifted_limits(x_des);
        let raw = -self.k1 * xs - self.k2 * xdot_g;
        crate::error::finite("u", raw)?;
        let u = raw.clamp(lo, hi);
        let xcom = xs + xdot_g / self.omega;
        let zmp = crate::error::finite("zmp", x_des + u)?;
        Ok(BestComZmpOutput {
            zmp,
            u_shifted: u,
            u_unsaturated: raw,
            saturated: u != raw,
            xcom_shifted: xcom,
            in_stability_region: lo < xcom && xcom < hi,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math::float::{cosh, sinh};
    use crate::math::linear::{eigenvalues2, real_pole, same_poles};
    use crate::test_support::{invalid, non_finite};
    use proptest::prelude::*;

    const L_F: f64 = 0.096;

    fn reg(q1: f64, q2: f64) -> BestComZmp {
        BestComZmp::new(BestComZmpSettings {
            poles: [real_pole(q1), real_pole(q2)],
            ..Default::default()
        })
        .unwrap()
    }

    /// Exact zero-order-hold step of the LIP (5.15) with constant ZMP `p`
    /// over `dt` (from the explicit solution (5.16)).
    struct Lip {
        c: f64,
        s: f64,
        w: f64,
    }
    impl Lip {
        fn new(w: f64, dt: f64) -> Self {
            Self {
                c: cosh(w * dt),
                s: sinh(w * dt),
                w,
            }
        }
        fn step(&self, x: f64, v: f64, p: f64) -> (f64, f64) {
            let y = x - p;
            (
                p + self.c * y + self.s / self.w * v,
                self.w * self.s * y + self.c * v,
            )
        }
    }

    #[derive(Debug, PartialEq)]
    enum Fate {
        Converged,
        Diverged,
        Undecided,
    }

    /// Simulates the sampled saturated loop (dt = 1 ms, x_des = 0) for `t` s.
    fn simulate(r: &BestComZmp, x0: f64, v0: f64, t: f64) -> (Fate, bool) {
        let dt = 1e-3;
        let lip = Lip::new(r.omega(), dt);
        let (mut x, mut v) = (x0, v0);
        let mut any_sat = false;
        for _ in 0..(t / dt) as usize {
            let out = r.step(x, v, 0.0).unwrap();
            any_sat |= out.saturated;
            if out.xcom_shifted.abs() > L_F + 1e-9 {
                // Outside the strip the saturated input cannot bring the
                // xCoM back: xdot_ex = omega (x_ex - u) pushes it away.
                return (Fate::Diverged, any_sat);
            }
            (x, v) = lip.step(x, v, out.zmp);
        }
        let fate = if x.abs() + v.abs() / r.omega() < 1e-6 {
            Fate::Converged
        } else {
            Fate::Undecided
        };
        (fate, any_sat)
    }

    /// Grid over the strip: x* in [-3 l_f, 3 l_f], x_ex* in [-0.98, 0.98] l_f.
    fn strip_grid() -> impl Iterator<Item = (f64, f64)> {
        let n = 25;
        (0..n).flat_map(move |i| {
            (0..n).map(move |j| {
                let x = -3.0 * L_F + 6.0 * L_F * f64::from(i) / f64::from(n - 1);
                let xex = -0.98 * L_F + 1.96 * L_F * f64::from(j) / f64::from(n - 1);
                (x, xex)
            })
        })
    }

    #[test]
    fn omega_from_data_set_5_17() {
        let r = reg(-1.0, -0.2);
        assert!((r.omega() - 5.9297).abs() < 1e-4, "omega = {}", r.omega());
    }

    #[test]
    fn closed_loop_poles_are_omega_q() {
        for (q1, q2) in [(-1.0, -0.2), (-0.2, -0.2), (-1.0, -3.0), (-0.5, -2.0)] {
            let r = reg(q1, q2);
            let ev = eigenvalues2(&r.closed_loop_matrix());
            let want = [real_pole(q1 * r.omega()), real_pole(q2 * r.omega())];
            assert!(same_poles(&ev, &want, 1e-6), "{ev:?} vs {want:?}");
        }
        // A conjugate pair is placed too.
        let r = BestComZmp::new(BestComZmpSettings {
            poles: crate::math::linear::conjugate_pair(-0.7, 0.4),
            ..Default::default()
        })
        .unwrap();
        let ev = eigenvalues2(&r.closed_loop_matrix());
        let w = r.omega();
        assert!(same_poles(
            &ev,
            &crate::math::linear::conjugate_pair(-0.7 * w, 0.4 * w),
            1e-9
        ));
    }

    #[test]
    fn overlap_iff_pole_at_minus_one() {
        for q in [-0.2, -0.5, -2.0] {
            let r = reg(-1.0, q);
            assert!(r.is_overlapping());
            assert!(poles_overlap(&[real_pole(-1.0), real_pole(q)], 1e-12));
            let [k1, k2] = r.gains();
            assert!((k2 - k1 / r.omega()).abs() < 1e-12);
            // Parallel and nested: same slope -omega, smaller intercepts.
            let st = r.stability_boundaries(0.0);
            let cc = r.constrained_control_boundaries(0.0).unwrap();
            for (s, c) in st.iter().zip(cc.iter()) {
                assert!((s.slope - c.slope).abs() < 1e-9);
                assert!(c.intercept.abs() < s.intercept.abs());
            }
        }
        let r = reg(-0.2, -0.2);
        assert!(!r.is_overlapping());
        assert!(!poles_overlap(&[real_pole(-0.2), real_pole(-0.2)], 1e-6));
        let st = r.stability_boundaries(0.0);
        let cc = r.constrained_control_boundaries(0.0).unwrap();
        // Slopes differ: the lines intersect (Fig. 5.9 A).
        assert!((st[0].slope - cc[0].slope).abs() > 1.0);
    }

    #[test]
    fn best_regulator_recovers_every_state_of_the_strip() {
        for q in [-0.2, -0.5, -2.0] {
            let r = reg(-1.0, q);
            let mut saturated_runs = 0;
            for (x, xex) in strip_grid() {
                let v = r.omega() * (xex - x);
                let (fate, sat) = simulate(&r, x, v, 15.0);
                assert_eq!(fate, Fate::Converged, "q = {q}, x0 = {x}, x_ex0 = {xex}");
                saturated_runs += usize::from(sat);
            }
            // The limiter did act: the grid reaches the saturated zone.
            assert!(saturated_runs > 0, "q = {q}: limiter never active");
        }
    }

    #[test]
    fn intersecting_poles_lose_states_of_the_strip() {
        let r = reg(-0.2, -0.2);
        let mut lost = 0;
        let mut total = 0;
        for (x, xex) in strip_grid() {
            let v = r.omega() * (xex - x);
            let (fate, _) = simulate(&r, x, v, 15.0);
            assert_ne!(fate, Fate::Undecided);
            total += 1;
            lost += usize::from(fate == Fate::Diverged);
        }
        // Measured: 434 of the 625 grid states (69 %) of this window diverge;
        // the others converge (all are decided, none undecided).
        assert!(lost > 0 && lost < total, "lost {lost} of {total}");
        // A concrete state of Fig. 5.9 A: upright (x* = 0) moving forward
        // with x_ex* = 0.06 m < l_f. The law starts unsaturated
        // (u = 0.024 m) and stays unsaturated, yet the slow double pole
        // carries the xCoM over l_f; from there no admissible CoP (u <= l_f)
        // can bring it back, since xdot_ex = omega (x_ex - u) > 0.
        let (x0, xex0) = (0.0, 0.06);
        let v0 = r.omega() * (xex0 - x0);
        assert!(!r.step(x0, v0, 0.0).unwrap().saturated);
        let (fate, _) = simulate(&r, x0, v0, 15.0);
        assert_eq!(fate, Fate::Diverged);
        // The best regulator recovers the same state.
        let b = reg(-1.0, -0.2);
        assert_eq!(
            simulate(&b, x0, b.omega() * (xex0 - x0), 15.0).0,
            Fate::Converged
        );
    }

    #[test]
    fn states_outside_strip_are_lost_even_for_best_regulator() {
        let r = reg(-1.0, -0.2);
        let (fate, _) = simulate(&r, 0.0, r.omega() * 1.02 * L_F, 15.0);
        assert_eq!(fate, Fate::Diverged);
    }

    #[test]
    fn limiter_uses_shifted_asymmetric_limits() {
        let r = reg(-1.0, -0.2);
        let out = r.step(0.5, 0.0, 0.05).unwrap();
        assert!(out.saturated);
        assert!((out.zmp - 0.096).abs() < 1e-15);
        assert!((out.u_shifted - (0.096 - 0.05)).abs() < 1e-15);
        let out = r.step(-0.5, 0.0, 0.05).unwrap();
        assert!((out.zmp + 0.096).abs() < 1e-15);
    }

    #[test]
    fn invalid_settings_rejected() {
        let bad = |f: fn(&mut BestComZmpSettings)| {
            let mut s = BestComZmpSettings::default();
            f(&mut s);
            BestComZmp::new(s)
        };
        assert_eq!(invalid(bad(|s| s.z_g = 0.0)), "z_g");
        assert_eq!(non_finite(bad(|s| s.g = f64::NAN)), "g");
        assert_eq!(invalid(bad(|s| s.bos_min = 0.2)), "bos_min");
        assert_eq!(
            invalid(bad(|s| s.poles = [real_pole(0.1), real_pole(-1.0)])),
            "poles"
        );
        assert_eq!(
            invalid(bad(|s| s.poles = [Pole::new(-1.0, 1.0), real_pole(-1.0)])),
            "poles"
        );
    }

    proptest! {
        #[test]
        fn step_never_panics(x in proptest::num::f64::ANY, v in proptest::num::f64::ANY, d in proptest::num::f64::ANY) {
            let r = reg(-1.0, -0.2);
            if let Ok(o) = r.step(x, v, d) {
                prop_assert!(o.zmp.is_finite());
                let tol = 1e-12 * (1.0 + d.abs());
                prop_assert!(o.zmp >= -0.096 - tol && o.zmp <= 0.096 + tol);
            }
        }

        #[test]
        fn settings_never_panic(z in proptest::num::f64::ANY, q1 in proptest::num::f64::ANY, lo in proptest::num::f64::ANY) {
            let s = BestComZmpSettings { z_g: z, poles: [real_pole(q1), real_pole(-1.0)], bos_min: lo, ..Default::default() };
            if let Ok(r) = BestComZmp::new(s) {
                prop_assert!(r.gains().iter().all(|k| k.is_finite()));
            }
        }
    }
}
