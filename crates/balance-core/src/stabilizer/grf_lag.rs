//! ZMP tracking stabilizer in the presence of a GRF estimation lag,
//! section 5.4.4, eqs. (5.32)-(5.34).
//!
//! Model (5.34): state `x = [x_g, xdot_g, x_p]` (m, m/s, m; sagittal or
//! lateral, one axis), input `u = x_p^des` commanded to the lagged ZMP
//! (5.33) `xdot_p = -F_p (x_p - u)`, `F_p = 1/T_p`:
//!
//! ```text
//! A = [[0, 1, 0], [omega^2, 0, -omega^2], [0, 0, -F_p]],  B = [0, 0, F_p]^T.
//! ```
//!
//! **Sign of the feedback.** The chapter prints `u = x_p^des - K e_x` with
//! `e_x = x^des - x` and closed loop `de_x/dt = (A - B K) e_x`. Since
//! `de_x/dt = A e_x + B (u^des - u)`, the printed law gives `A + B K`; the
//! law consistent with `A - B K` (and with pole placement) is
//! `u = u^des + K e_x = u^des - K (x - x^des)`, which is what
//! [`GrfLagStabilizer::step`] computes. The feedforward `u^des` is
//! `x_p^des + T_p xdot_p^des` (exact for the lag (5.33); equal to the
//! chapter's `x_p^des` for a constant desired ZMP).

use crate::math::float::{exp, sqrt};
use crate::math::linear::{Pole, ackermann3, real_pole};
use crate::{Error, GRAVITY, Result};
use nalgebra::{Matrix3, RowVector3, Vector3};

/// Settings of [`GrfLagStabilizer`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GrfLagSettings {
    /// LIP `omega = sqrt(g/z_g)`, 1/s (default: data set (5.17), 5.9297).
    pub omega: f64,
    /// GRF/ZMP estimation time constant `T_p` of (5.32), s. The chapter
    /// determines it experimentally and gives no value; the default 0.05 s
    /// is a placeholder.
    pub t_p: f64,
    /// Desired closed-loop poles of `A - B K`, 1/s (real or a conjugate
    /// pair, negative real parts). Default `(-omega, -0.2 omega, -1/T_p)`:
    /// the LIP stable pole (as in the chapter, giving the "best CoM-ZMP
    /// regulator" behaviour), a slower pole, and the lag pole left in place.
    pub poles: [Pole; 3],
}

impl Default for GrfLagSettings {
    fn default() -> Self {
        let omega = sqrt(GRAVITY / 0.279);
        let t_p = 0.05;
        Self {
            omega,
            t_p,
            poles: [
                real_pole(-omega),
                real_pole(-0.2 * omega),
                real_pole(-1.0 / t_p),
            ],
        }
    }
}

/// Input of one [`GrfLagStabilizer::step`] (one axis, SI units).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct GrfLagInput {
    /// Measured gCoM position, m.
    pub x_g: f64,
    /// Measured gCoM velocity, m/s.
    pub xdot_g: f64,
    /// Measured (lagged) ZMP, m.
    pub x_p: f64,
    /// Desired gCoM position, m.
    pub x_g_des: f64,
    /// Desired gCoM velocity, m/s.
    pub xdot_g_des: f64,
    /// Desired ZMP, m.
    pub x_p_des: f64,
    /// Rate of the desired ZMP, m/s (0 for a constant reference).
    pub xdot_p_des: f64,
}

/// Output of [`GrfLagStabilizer::step`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GrfLagOutput {
    /// Commanded ZMP `u`, m.
    pub u: f64,
    /// Tracking error `e_x = x^des - x` (m, m/s, m).
    pub error: Vector3<f64>,
}

/// ZMP tracking stabilizer with GRF lag (5.34), gains by pole placement.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GrfLagStabilizer {
    t_p: f64,
    a: Matrix3<f64>,
    b: Vector3<f64>,
    k: RowVector3<f64>,
}

/// The pair `(A, B)` of (5.34) for given `omega` (1/s) and `T_p` (s).
#[must_use]
pub fn grf_lag_model(omega: f64, t_p: f64) -> (Matrix3<f64>, Vector3<f64>) {
    let w2 = omega * omega;
    let f = 1.0 / t_p;
    (
        Matrix3::new(0.0, 1.0, 0.0, w2, 0.0, -w2, 0.0, 0.0, -f),
        Vector3::new(0.0, 0.0, f),
    )
}

impl GrfLagStabilizer {
    /// Builds the stabilizer: `K` by Ackermann's formula
    /// ([`ackermann3`]) on `(A, B)` of (5.34).
    ///
    /// # Errors
    /// `InvalidSetting` for non-positive `omega`/`t_p`, poles with
    /// non-negative real part or not closed under conjugation; `Singular` if
    /// the pair is numerically uncontrollable; `NonFinite` for non-finite
    /// settings.
    pub fn new(s: GrfLagSettings) -> Result<Self> {
        crate::error::positive("omega", s.omega)?;
        crate::error::positive("t_p", s.t_p)?;
        if s.poles.iter().any(|p| p.re >= 0.0) {
            return Err(Error::InvalidSetting {
                name: "poles",
                reason: "real parts must be < 0",
            });
        }
        let (a, b) = grf_lag_model(s.omega, s.t_p);
        if !(a.iter().all(|x| x.is_finite()) && b.iter().all(|x| x.is_finite())) {
            return Err(Error::InvalidSetting {
                name: "t_p",
                reason: "model overflows",
            });
        }
        let k = ackermann3(&a, &b, &s.poles)?;
        Ok(Self {
            t_p: s.t_p,
            a,
            b,
            k,
        })
    }

    /// Gains `K = [k1, k2, k3]` (1, s, 1).
    #[must_use]
    pub fn gains(&self) -> RowVector3<f64> {
        self.k
    }

    /// Closed-loop error matrix `A - B K`.
    #[must_use]
    pub fn closed_loop_matrix(&self) -> Matrix3<f64> {
        self.a - self.b * self.k
    }

    /// The model `(A, B)` of (5.34).
    #[must_use]
    pub fn model(&self) -> (Matrix3<f64>, Vector3<f64>) {
        (self.a, self.b)
    }

    /// One control step: `u = x_p^des + T_p xdot_p^des + K e_x`,
    /// `e_x = x^des - x` (see the module doc for the sign).
    ///
    /// # Errors
    /// `NonFinite` for a non-finite input (or an overflowing result).
    pub fn step(&self, i: &GrfLagInput) -> Result<GrfLagOutput> {
        let e = Vector3::new(
            i.x_g_des - i.x_g,
            i.xdot_g_des - i.xdot_g,
            i.x_p_des - i.x_p,
        );
        crate::error::finite_vec("input", &e)?;
        crate::error::finite("xdot_p_des", i.xdot_p_des)?;
        let u = i.x_p_des + self.t_p * i.xdot_p_des + self.k.dot(&e.transpose());
        Ok(GrfLagOutput {
            u: crate::error::finite("u", u)?,
            error: e,
        })
    }
}

/// The first-order GRF/ZMP lag (5.32)/(5.33), `xdot_p = -(x_p - x_p^des)/T_p`,
/// discretized exactly for a command held over `dt` (zero-order hold):
/// `x_p <- x_p + (1 - exp(-dt/T_p)) (x_p^des - x_p)`. For simulation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GrfLagFilter {
    alpha: f64,
    x_p: f64,
}

impl GrfLagFilter {
    /// Filter with time constant `t_p` (s), sample time `dt` (s), initial
    /// output `x0` (m).
    ///
    /// # Errors
    /// `InvalidSetting`/`NonFinite` for non-positive or non-finite values.
    pub fn new(t_p: f64, dt: f64, x0: f64) -> Result<Self> {
        crate::error::positive("t_p", t_p)?;
        crate::error::positive("dt", dt)?;
        crate::error::finite("x0", x0)?;
        Ok(Self {
            alpha: 1.0 - exp(-dt / t_p),
            x_p: x0,
        })
    }

    /// Current (lagged) ZMP, m.
    #[must_use]
    pub fn output(&self) -> f64 {
        self.x_p
    }

    /// Resets the output to `x0` (m); a non-finite `x0` is ignored and
    /// reported.
    ///
    /// # Errors
    /// `NonFinite` if `x0` is not finite.
    pub fn reset(&mut self, x0: f64) -> Result<()> {
        self.x_p = crate::error::finite("x0", x0)?;
        Ok(())
    }

    /// Advances one sample with command `x_p_des` (m) held; returns the new
    /// output.
    ///
    /// # Errors
    /// `NonFinite` for a non-finite command (the state is left unchanged).
    pub fn step(&mut self, x_p_des: f64) -> Result<f64> {
        crate::error::finite("x_p_des", x_p_des)?;
        let next = self.x_p + self.alpha * (x_p_des - self.x_p);
        self.x_p = crate::error::finite("x_p", next)?;
        Ok(self.x_p)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math::float::{cos, cosh, sin, sinh};
    use crate::math::linear::{conjugate_pair, eigenvalues3, same_poles};
    use crate::test_support::{invalid, non_finite};
    use proptest::prelude::*;

    #[test]
    fn closed_loop_eigenvalues_are_requested_poles() {
        let s = GrfLagSettings::default();
        let st = GrfLagStabilizer::new(s).unwrap();
        let ev = eigenvalues3(&st.closed_loop_matrix()).unwrap();
        assert!(same_poles(&ev, &s.poles, 1e-7), "{ev:?}");
        let [c1, c2] = conjugate_pair(-8.0, 3.0);
        let s = GrfLagSettings {
            t_p: 0.02,
            poles: [real_pole(-5.93), c1, c2],
            ..Default::default()
        };
        let st = GrfLagStabilizer::new(s).unwrap();
        let ev = eigenvalues3(&st.closed_loop_matrix()).unwrap();
        assert!(same_poles(&ev, &s.poles, 1e-7), "{ev:?}");
    }

    /// Lagged plant: LIP (exact ZOH with the current ZMP held over dt) and
    /// the lag filter (5.33) driven by the command.
    fn track(st: &GrfLagStabilizer, t_p: f64, printed_sign: bool, dt: f64) -> (f64, f64) {
        let w = sqrt(GRAVITY / 0.279);
        let (c, s) = (cosh(w * dt), sinh(w * dt));
        let (amp, nu) = (0.02, 2.0);
        let (mut x, mut v) = (0.02, 0.0);
        let mut lag = GrfLagFilter::new(t_p, dt, 0.01).unwrap();
        let mut max_late = 0.0_f64;
        let mut first = 0.0_f64;
        for k in 0..(10.0 / dt) as usize {
            let t = k as f64 * dt;
            // Consistent reference: x_g^des = a sin(nu t), x_p^des from (5.5).
            let xd = amp * sin(nu * t);
            let vd = amp * nu * cos(nu * t);
            let g = 1.0 + nu * nu / (w * w);
            let i = GrfLagInput {
                x_g: x,
                xdot_g: v,
                x_p: lag.output(),
                x_g_des: xd,
                xdot_g_des: vd,
                x_p_des: g * xd,
                xdot_p_des: g * vd,
            };
            let out = st.step(&i).unwrap();
            let u_ff = i.x_p_des + t_p * i.xdot_p_des;
            let u = if printed_sign {
                2.0 * u_ff - out.u
            } else {
                out.u
            };
            let err = out.error.abs().max();
            if k == 0 {
                first = err;
            }
            if t > 8.0 {
                max_late = max_late.max(err);
            }
            if !err.is_finite() || err > 10.0 {
                return (first, f64::INFINITY);
            }
            let p = lag.output();
            let y = x - p;
            (x, v) = (p + c * y + s / w * v, w * s * y + c * v);
            lag.step(u).unwrap();
        }
        (first, max_late)
    }

    #[test]
    fn tracking_error_converges_for_lagged_plant() {
        let s = GrfLagSettings::default();
        let st = GrfLagStabilizer::new(s).unwrap();
        let (first, late) = track(&st, s.t_p, false, 1e-3);
        // From an initial error of 2 cm (4 cm/s) the error decays with the
        // slowest pole -0.2 omega = -1.19 1/s. After 8 s what is left is the
        // residual of sampling the control (ZOH) on a moving reference,
        // O(dt): measured 2.5e-4 (m/s) at dt = 1 ms, 2.5e-5 at dt = 0.1 ms.
        let (_, late_fine) = track(&st, s.t_p, false, 1e-4);
        assert!(first >= 0.02);
        assert!(late < 5e-4, "late error {late}");
        assert!(late_fine < 5e-5, "late error {late_fine}");
        assert!(late_fine < 0.2 * late);
    }

    #[test]
    fn printed_feedback_sign_diverges() {
        // u = x_p^des - K e_x as printed gives A + B K: unstable.
        let s = GrfLagSettings::default();
        let st = GrfLagStabilizer::new(s).unwrap();
        let (_, late) = track(&st, s.t_p, true, 1e-3);
        assert!(late.is_infinite() || late > 1.0);
    }

    #[test]
    fn lag_filter_matches_exponential() {
        let mut f = GrfLagFilter::new(0.05, 1e-3, 0.0).unwrap();
        for _ in 0..50 {
            f.step(1.0).unwrap();
        }
        // After one time constant: 1 - e^-1.
        assert!((f.output() - (1.0 - exp(-1.0))).abs() < 1e-12);
    }

    #[test]
    fn invalid_settings_rejected() {
        let s = GrfLagSettings {
            t_p: 0.0,
            ..Default::default()
        };
        assert_eq!(invalid(GrfLagStabilizer::new(s)), "t_p");
        let s = GrfLagSettings {
            poles: [real_pole(1.0), real_pole(-1.0), real_pole(-2.0)],
            ..Default::default()
        };
        assert_eq!(invalid(GrfLagStabilizer::new(s)), "poles");
        let s = GrfLagSettings {
            omega: f64::NAN,
            ..Default::default()
        };
        assert_eq!(non_finite(GrfLagStabilizer::new(s)), "omega");
        assert!(GrfLagFilter::new(0.05, -1.0, 0.0).is_err());
    }

    proptest! {
        #[test]
        fn step_never_panics(a in proptest::num::f64::ANY, b in proptest::num::f64::ANY, c in proptest::num::f64::ANY, d in proptest::num::f64::ANY) {
            let st = GrfLagStabilizer::new(GrfLagSettings::default()).unwrap();
            let i = GrfLagInput { x_g: a, xdot_g: b, x_p: c, x_g_des: d, xdot_g_des: a, x_p_des: b, xdot_p_des: c };
            if let Ok(o) = st.step(&i) {
                prop_assert!(o.u.is_finite());
            }
            let mut f = GrfLagFilter::new(0.05, 1e-3, 0.0).unwrap();
            let _ = f.step(a);
            prop_assert!(f.output().is_finite());
        }

        #[test]
        fn settings_never_panic(w in proptest::num::f64::ANY, t in proptest::num::f64::ANY, p in proptest::num::f64::ANY) {
            let s = GrfLagSettings { omega: w, t_p: t, poles: [real_pole(p), real_pole(-1.0), real_pole(-2.0)] };
            if let Ok(st) = GrfLagStabilizer::new(s) {
                prop_assert!(st.gains().iter().all(|k| k.is_finite()));
            }
        }
    }
}
