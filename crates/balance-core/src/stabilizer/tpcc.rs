//! Torso position compliance control (TPCC), section 5.4.5, eqs.
//! (5.35)-(5.44), as 2D vector laws (x and y independent).
//!
//! - 3D LIP angle (5.35): `theta = [theta_y, -theta_x] = (r_g - r_p)/z_g`
//!   (rad), `r_g` the gCoM and `r_p` the measured ZMP (m, ground plane).
//! - IP control: the PD (5.37) `Delta r_p'' = K (theta + T_D theta')`
//!   stabilizes the pendulum (5.36) iff `K > g`, `T_D > 0` (5.38). Its
//!   discrete form (5.39) (full) or (5.43) (simplified) gives the desired
//!   ZMP deviation `Delta r_p(t_{k+1})`.
//! - ZMP compensation: (5.42) (full) or (5.44) (simplified) gives the CoM
//!   deviation `Delta r_g(t_{k+1})` from the ZMP tracking error
//!   `r_p^des - r_p` (the chapter reuses the symbol `Delta r_p` for it).
//!
//! **Damping term of (5.39).** The chapter prints
//! `dt K T_D (theta'(t_k) - theta'(t_{k-1}))`; the centered difference of
//! (5.37) gives `dt^2 K T_D theta'(t_k) ~ dt K T_D (theta(t_k) - theta(t_{k-1}))`,
//! which is also the term of (5.43). The printed term is `dt^2 K T_D theta''`,
//! a damping on the angular acceleration that would leave (5.38) undamped.
//! This module uses the angle difference `theta(t_k) - theta(t_{k-1})`.
//!
//! Past samples are held internally; the first step uses
//! `theta(t_{k-1}) = theta(t_k)` and zero past deviations.

use crate::error::check_finite;
use crate::math::float::sqrt;
use crate::{Error, GRAVITY, Result, Vec2};

/// Which discrete laws are used.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum TpccForm {
    /// (5.39) and (5.42): second-order (double-integrating) differences.
    #[default]
    Full,
    /// (5.43) and (5.44): the simplified laws the chapter reports as
    /// experimentally effective on the real robot.
    Simplified,
}

/// Settings of [`Tpcc`]. The chapter gives no numbers; the defaults are
/// placeholders that satisfy (5.38).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TpccSettings {
    /// Sample time `Delta t`, s (default 1 ms).
    pub dt: f64,
    /// PD gain `K` of (5.37), m/s^2 (must exceed `g`; default `2 g`).
    pub k: f64,
    /// Derivative time `T_D` of (5.37), s (must be > 0; default 0.1 s).
    pub t_d: f64,
    /// CoM height `z_g` of the 3D LIP, m (default 0.279, data set (5.17));
    /// `omega = sqrt(g/z_g)`.
    pub z_g: f64,
    /// Gravity `g`, m/s^2.
    pub g: f64,
    /// Full or simplified laws.
    pub form: TpccForm,
}

impl Default for TpccSettings {
    fn default() -> Self {
        Self {
            dt: 1e-3,
            k: 2.0 * GRAVITY,
            t_d: 0.1,
            z_g: 0.279,
            g: GRAVITY,
            form: TpccForm::Full,
        }
    }
}

/// Input of one [`Tpcc::step`] (ground-plane 2-vectors, m).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TpccInput {
    /// gCoM `r_g`.
    pub r_g: Vec2,
    /// Measured ZMP `r_p`.
    pub r_p: Vec2,
    /// Planned (nominal) ZMP; the desired ZMP is this plus the current
    /// deviation `Delta r_p(t_k)`.
    pub r_p_ref: Vec2,
}

/// Output of [`Tpcc::step`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TpccOutput {
    /// LIP angle (5.35) `[theta_y, -theta_x]`, rad.
    pub theta: Vec2,
    /// Desired ZMP deviation `Delta r_p(t_{k+1})` of (5.39)/(5.43), m.
    pub delta_zmp: Vec2,
    /// Desired ZMP for the next sample, `r_p_ref + Delta r_p(t_{k+1})`, m.
    pub zmp_des: Vec2,
    /// ZMP tracking error `r_p^des(t_k) - r_p(t_k)` used by (5.42)/(5.44), m.
    pub zmp_error: Vec2,
    /// CoM deviation `Delta r_g(t_{k+1})` of (5.42)/(5.44), m.
    pub delta_com: Vec2,
}

/// TPCC stabilizer (5.35)-(5.44) with its past samples.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Tpcc {
    s: TpccSettings,
    omega2: f64,
    theta_prev: Option<Vec2>,
    dzmp: [Vec2; 2],
    dcom: [Vec2; 2],
}

fn check_common(s: &TpccSettings) -> Result<()> {
    crate::error::positive("dt", s.dt)?;
    crate::error::positive("z_g", s.z_g)?;
    crate::error::positive("g", s.g)?;
    crate::error::finite("k", s.k)?;
    crate::error::finite("t_d", s.t_d)?;
    Ok(())
}

impl Tpcc {
    /// Builds the stabilizer, checking the stability conditions of (5.38):
    /// `K > g`, `T_D > 0`.
    ///
    /// # Errors
    /// `InvalidSetting` (`k`, `t_d`, `dt`, `z_g`, `g`) or `NonFinite`.
    pub fn new(s: TpccSettings) -> Result<Self> {
        check_common(&s)?;
        if s.k <= s.g {
            return Err(Error::InvalidSetting {
                name: "k",
                reason: "must be > g (5.38)",
            });
        }
        if s.t_d <= 0.0 {
            return Err(Error::InvalidSetting {
                name: "t_d",
                reason: "must be > 0 (5.38)",
            });
        }
        Self::unchecked(s)
    }

    /// Builds the stabilizer without the gain conditions of (5.38) (only
    /// finiteness and positive `dt`, `z_g`, `g`): for demonstrating
    /// instability with `K < g`.
    ///
    /// # Errors
    /// `InvalidSetting` or `NonFinite` for the remaining checks.
    pub fn unchecked(s: TpccSettings) -> Result<Self> {
        check_common(&s)?;
        let omega = sqrt(s.g / s.z_g);
        Ok(Self {
            s,
            omega2: omega * omega,
            theta_prev: None,
            dzmp: [Vec2::zeros(); 2],
            dcom: [Vec2::zeros(); 2],
        })
    }

    /// The settings.
    #[must_use]
    pub fn settings(&self) -> &TpccSettings {
        &self.s
    }

    /// Forgets the past samples (deviations back to zero).
    pub fn reset(&mut self) {
        self.theta_prev = None;
        self.dzmp = [Vec2::zeros(); 2];
        self.dcom = [Vec2::zeros(); 2];
    }

    /// LIP angle (5.35), rad.
    #[must_use]
    pub fn theta(&self, r_g: &Vec2, r_p: &Vec2) -> Vec2 {
        (r_g - r_p) / self.s.z_g
    }

    /// One sample `t_k -> t_{k+1}`.
    ///
    /// # Errors
    /// `NonFinite` for a non-finite input or an overflowing result (the
    /// internal state is then left unchanged).
    pub fn step(&mut self, i: &TpccInput) -> Result<TpccOutput> {
        crate::error::finite_vec("r_g", &i.r_g)?;
        crate::error::finite_vec("r_p", &i.r_p)?;
        crate::error::finite_vec("r_p_ref", &i.r_p_ref)?;
        let s = &self.s;
        let theta = self.theta(&i.r_g, &i.r_p);
        let theta_prev = self.theta_prev.unwrap_or(theta);
        let [dp_k, dp_km1] = self.dzmp;
        let [dg_k, dg_km1] = self.dcom;
        let dt2 = s.dt * s.dt;
        let ip = theta * (dt2 * s.k) + (theta - theta_prev) * (s.dt * s.k * s.t_d);
        let zmp_error = i.r_p_ref + dp_k - i.r_p;
        let comp = zmp_error * (-dt2 * self.omega2);
        let (dp_next, dg_next) = match s.form {
            // (5.39), (5.42)
            TpccForm::Full => (ip + dp_k * 2.0 - dp_km1, comp + dg_k * 2.0 - dg_km1),
            // (5.43), (5.44)
            TpccForm::Simplified => (ip, comp + dg_k),
        };
        crate::error::finite_vec("delta_zmp", &dp_next)?;
        crate::error::finite_vec("delta_com", &dg_next)?;
        let zmp_des = i.r_p_ref + dp_next;
        check_finite!(zmp_des, zmp_error);
        self.theta_prev = Some(theta);
        self.dzmp = [dp_next, dp_k];
        self.dcom = [dg_next, dg_k];
        Ok(TpccOutput {
            theta,
            delta_zmp: dp_next,
            zmp_des,
            zmp_error,
            delta_com: dg_next,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math::float::{cosh, sinh};
    use crate::test_support::{invalid, non_finite};
    use proptest::prelude::*;

    /// The pendulum on a moving ZMP (5.36), simulated exactly: the ZMP
    /// (pivot) `p` moves linearly between samples from `p_k` to the
    /// commanded `p_{k+1}` (so its acceleration is the second difference of
    /// the samples), and `y = r_g - p(t)` obeys `y'' = omega^2 y`.
    /// Returns `|theta|` (x axis) at the end of `t_end` seconds, or infinity
    /// once it exceeds 1 rad.
    fn pendulum(s: TpccSettings, checked: bool, theta0: f64, t_end: f64) -> f64 {
        let mut c = if checked {
            Tpcc::new(s).unwrap()
        } else {
            Tpcc::unchecked(s).unwrap()
        };
        let w = sqrt(s.g / s.z_g);
        let (ch, sh) = (cosh(w * s.dt), sinh(w * s.dt));
        let (mut rg, mut vg, mut p) = (theta0 * s.z_g, 0.0, 0.0);
        let mut theta = theta0;
        for _ in 0..(t_end / s.dt) as usize {
            let out = c
                .step(&TpccInput {
                    r_g: Vec2::new(rg, 0.0),
                    r_p: Vec2::new(p, 0.0),
                    r_p_ref: Vec2::zeros(),
                })
                .unwrap();
            theta = out.theta.x;
            if theta.abs() > 1.0 {
                return f64::INFINITY;
            }
            let p_next = out.zmp_des.x;
            let slope = (p_next - p) / s.dt;
            let (y, yd) = (rg - p, vg - slope);
            let (y1, yd1) = (ch * y + sh / w * yd, w * sh * y + ch * yd);
            rg = p_next + y1;
            vg = slope + yd1;
            p = p_next;
        }
        theta.abs()
    }

    #[test]
    fn full_ip_control_stable_for_k_above_g() {
        for (k, t_d) in [
            (1.5 * GRAVITY, 0.1),
            (3.0 * GRAVITY, 0.05),
            (1.2 * GRAVITY, 0.3),
        ] {
            let s = TpccSettings {
                k,
                t_d,
                ..Default::default()
            };
            let th = pendulum(s, true, 0.01, 5.0);
            // Decay as predicted by the slowest root of (5.38).
            let [r1, r2] = crate::math::linear::quadratic_roots(k * t_d / s.z_g, (k - s.g) / s.z_g);
            let sigma = r1.re.max(r2.re);
            assert!(sigma < 0.0);
            let bound = 0.01 * 3.0 * crate::math::float::exp(sigma * 5.0);
            assert!(bound < 0.01);
            assert!(th < bound, "K = {k}, T_D = {t_d}: |theta| = {th} > {bound}");
        }
    }

    #[test]
    fn full_ip_control_unstable_for_k_below_g() {
        for k in [0.5 * GRAVITY, 0.9 * GRAVITY] {
            let s = TpccSettings {
                k,
                ..Default::default()
            };
            assert!(Tpcc::new(s).is_err());
            let th = pendulum(s, false, 0.01, 10.0);
            assert!(th.is_infinite(), "K = {k}: |theta| = {th}");
        }
    }

    #[test]
    fn simplified_ip_control_diverges_on_reduced_model() {
        // Observation, not a claim of the chapter: on the pendulum (5.36)
        // the simplified law (5.43) moves the ZMP by only
        // dt^2 K theta + dt K T_D dtheta ~ 1e-5 theta (no accumulation), so
        // the pivot stays practically fixed and the LIP falls at the rate
        // omega. The chapter reports (5.43)/(5.44) effective on the real
        // robot [106], which this reduced model does not reproduce.
        let s = TpccSettings {
            form: TpccForm::Simplified,
            ..Default::default()
        };
        let th = pendulum(s, true, 0.01, 2.0);
        assert!(th.is_infinite(), "|theta| = {th}");
        // The same gains with the full law are stable.
        let th = pendulum(TpccSettings::default(), true, 0.01, 10.0);
        assert!(th < 1e-6);
    }

    #[test]
    fn zmp_compensation_is_centered_difference_of_5_41() {
        // A constant ZMP error e: (5.42) gives second differences
        // -dt^2 omega^2 e (CoM acceleration -omega^2 e, (5.41)); (5.44)
        // gives first differences -dt^2 omega^2 e.
        let s = TpccSettings::default();
        let w2 = s.g / s.z_g;
        let e = Vec2::new(0.01, -0.02);
        for form in [TpccForm::Full, TpccForm::Simplified] {
            let mut c = Tpcc::new(TpccSettings { form, ..s }).unwrap();
            let mut hist = [Vec2::zeros(); 3];
            for h in hist.iter_mut() {
                // Keep theta = 0 so that Delta r_p stays 0 and r_p^des = r_p_ref.
                let out = c
                    .step(&TpccInput {
                        r_g: -e,
                        r_p: -e,
                        r_p_ref: Vec2::zeros(),
                    })
                    .unwrap();
                assert_eq!(out.zmp_error, e);
                *h = out.delta_com;
            }
            let d = match form {
                TpccForm::Full => hist[2] - hist[1] * 2.0 + hist[0],
                TpccForm::Simplified => hist[2] - hist[1],
            };
            let want = e * (-s.dt * s.dt * w2);
            assert!((d - want).norm() < 1e-15, "{form:?}: {d:?} vs {want:?}");
        }
    }

    #[test]
    fn invalid_settings_rejected() {
        let d = TpccSettings::default();
        assert_eq!(invalid(Tpcc::new(TpccSettings { k: GRAVITY, ..d })), "k");
        assert_eq!(invalid(Tpcc::new(TpccSettings { t_d: 0.0, ..d })), "t_d");
        assert_eq!(
            invalid(Tpcc::unchecked(TpccSettings { dt: 0.0, ..d })),
            "dt"
        );
        assert_eq!(
            non_finite(Tpcc::unchecked(TpccSettings { k: f64::NAN, ..d })),
            "k"
        );
    }

    proptest! {
        #[test]
        fn step_never_panics(v in proptest::array::uniform6(proptest::num::f64::ANY)) {
            let mut c = Tpcc::new(TpccSettings::default()).unwrap();
            for _ in 0..3 {
                let i = TpccInput { r_g: Vec2::new(v[0], v[1]), r_p: Vec2::new(v[2], v[3]), r_p_ref: Vec2::new(v[4], v[5]) };
                if let Ok(o) = c.step(&i) {
                    prop_assert!(o.zmp_des.iter().all(|x| x.is_finite()));
                }
            }
        }

        #[test]
        fn settings_never_panic(dt in proptest::num::f64::ANY, k in proptest::num::f64::ANY, t in proptest::num::f64::ANY, z in proptest::num::f64::ANY) {
            let _ = Tpcc::new(TpccSettings { dt, k, t_d: t, z_g: z, ..Default::default() });
        }
    }
}
