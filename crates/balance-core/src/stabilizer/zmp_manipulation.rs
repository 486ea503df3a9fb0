//! ZMP manipulation-type stabilizer, section 5.4.1, eqs. (5.18)-(5.23)
//! (Fig. 5.6), one horizontal axis (`x`, m) plus the vertical law.
//!
//! **Unit gains.** The printed laws have gains of 1 with mismatched units:
//! (5.18) `f_z = z^des - z - zdot + M g`, (5.22) `u = x_g + xdot_g - v^des`,
//! (5.23) `u = 2 x_g + xdot_g - x^des`. They are implemented as printed with
//! the unit gains made explicit settings (default 1, as printed):
//!
//! - (5.18): `f_z = k_z (z^des - z) - d_z zdot + M g` (`k_z` N/m, `d_z` N s/m);
//!   closed loop `M zddot + d_z zdot + k_z (z - z^des) = 0`: exponential
//!   convergence for `k_z, d_z > 0`.
//! - (5.21): `beta = M z / f_z` (s^2), so that (5.20) `beta xddot = x_g - x_p`.
//! - (5.23): `u = x_g + k_v xdot_g + k_x (x_g - x^des)` (`k_v` s, `k_x` 1);
//!   with (5.20) the closed loop is `beta xddot + k_v xdot + k_x (x - x^des) = 0`.
//! - (5.22): `u = x_g + k_v (xdot_g - v^des)`; closed loop
//!   `beta xddot = -k_v (xdot - v^des)`.
//!
//! The input `u = x_p` then passes the BoS limiter of Fig. 5.6 (saturation at
//! `[bos_min, bos_max]`).

use crate::error::check_finite;
use crate::{Error, GRAVITY, Result};

/// Settings of [`ZmpManipulation`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ZmpManipulationSettings {
    /// Total mass `M`, kg (the chapter gives none; default 7 kg, HOAP-2-like).
    pub mass: f64,
    /// Gravity `g`, m/s^2.
    pub g: f64,
    /// Vertical stiffness `k_z` of (5.18), N/m (printed: 1).
    pub k_z: f64,
    /// Vertical damping `d_z` of (5.18), N s/m (printed: 1).
    pub d_z: f64,
    /// Position gain `k_x` of (5.23), dimensionless (printed: 1).
    pub k_x: f64,
    /// Velocity gain `k_v` of (5.22)/(5.23), s (printed: 1).
    pub k_v: f64,
    /// Rear BoS boundary, m (default `-l_f = -0.096`, data set (5.17)).
    pub bos_min: f64,
    /// Front BoS boundary, m (default `l_f = 0.096`).
    pub bos_max: f64,
}

impl Default for ZmpManipulationSettings {
    fn default() -> Self {
        Self {
            mass: 7.0,
            g: GRAVITY,
            k_z: 1.0,
            d_z: 1.0,
            k_x: 1.0,
            k_v: 1.0,
            bos_min: -0.096,
            bos_max: 0.096,
        }
    }
}

/// Output of the vertical law (5.18) and (5.21).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct VerticalOutput {
    /// Vertical force `f_z`, N.
    pub f_z: f64,
    /// `beta = M z / f_z` of (5.21), s^2.
    pub beta: f64,
}

/// Output of the horizontal laws (5.22)/(5.23) after the BoS limiter.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ZmpOutput {
    /// ZMP input `u = x_p` after the limiter, m.
    pub zmp: f64,
    /// The law before the limiter, m.
    pub zmp_unsaturated: f64,
    /// Whether the limiter was active.
    pub saturated: bool,
}

/// ZMP manipulation regulator/tracker (5.18)-(5.23).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ZmpManipulation {
    s: ZmpManipulationSettings,
}

impl ZmpManipulation {
    /// Validates the settings (all gains and `mass`, `g` > 0,
    /// `bos_min < bos_max`).
    ///
    /// # Errors
    /// `InvalidSetting` or `NonFinite`.
    pub fn new(s: ZmpManipulationSettings) -> Result<Self> {
        crate::error::positive("mass", s.mass)?;
        crate::error::positive("g", s.g)?;
        crate::error::positive("k_z", s.k_z)?;
        crate::error::positive("d_z", s.d_z)?;
        crate::error::positive("k_x", s.k_x)?;
        crate::error::positive("k_v", s.k_v)?;
        super::bos_interval(s.bos_min, s.bos_max)?;
        Ok(Self { s })
    }

    /// The settings.
    #[must_use]
    pub fn settings(&self) -> &ZmpManipulationSettings {
        &self.s
    }

    /// Vertical law (5.18) and `beta` (5.21) for CoM height `z` (m), vertical
    /// velocity `zdot` (m/s) and desired height `z_des` (m).
    ///
    /// # Errors
    /// `NonFinite` for non-finite input/output; `Infeasible` (`f_z`) when the
    /// law asks for `f_z <= 0` (the foot cannot pull on the ground, `beta`
    /// undefined).
    pub fn vertical(&self, z: f64, zdot: f64, z_des: f64) -> Result<VerticalOutput> {
        check_finite!(z, zdot, z_des);
        let s = &self.s;
        let f_z = crate::error::finite("f_z", s.k_z * (z_des - z) - s.d_z * zdot + s.mass * s.g)?;
        if f_z <= 0.0 {
            return Err(Error::Infeasible { name: "f_z" });
        }
        let beta = crate::error::finite("beta", s.mass * z / f_z)?;
        Ok(VerticalOutput { f_z, beta })
    }

    fn limit(&self, raw: f64) -> Result<ZmpOutput> {
        crate::error::finite("zmp", raw)?;
        let zmp = raw.clamp(self.s.bos_min, self.s.bos_max);
        Ok(ZmpOutput {
            zmp,
            zmp_unsaturated: raw,
            saturated: zmp != raw,
        })
    }

    /// Regulator (5.23): `u = x_g + k_v xdot_g + k_x (x_g - x_des)`, limited
    /// to the BoS. Inputs in m, m/s, m.
    ///
    /// # Errors
    /// `NonFinite` for non-finite input/output.
    pub fn regulate(&self, x_g: f64, xdot_g: f64, x_des: f64) -> Result<ZmpOutput> {
        check_finite!(x_g, xdot_g, x_des);
        self.limit(x_g + self.s.k_v * xdot_g + self.s.k_x * (x_g - x_des))
    }

    /// Tracker (5.22): `u = x_g + k_v (xdot_g - v_des)`, limited to the BoS.
    /// Inputs in m, m/s, m/s.
    ///
    /// # Errors
    /// `NonFinite` for non-finite input/output.
    pub fn track(&self, x_g: f64, xdot_g: f64, v_des: f64) -> Result<ZmpOutput> {
        check_finite!(x_g, xdot_g, v_des);
        self.limit(x_g + self.s.k_v * (xdot_g - v_des))
    }

    /// One regulator step: vertical law plus (5.23); returns both.
    ///
    /// # Errors
    /// As [`Self::vertical`] and [`Self::regulate`].
    pub fn step(
        &self,
        x_g: f64,
        xdot_g: f64,
        z: f64,
        zdot: f64,
        x_des: f64,
        z_des: f64,
    ) -> Result<(VerticalOutput, ZmpOutput)> {
        Ok((
            self.vertical(z, zdot, z_des)?,
            self.regulate(x_g, xdot_g, x_des)?,
        ))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math::float::exp;
    use crate::test_support::{invalid, non_finite};
    use proptest::prelude::*;

    fn ctl() -> ZmpManipulation {
        ZmpManipulation::new(ZmpManipulationSettings::default()).unwrap()
    }

    /// IP in Cartesian coordinates (4.4) under the laws: the body is a
    /// point mass M with vertical force f_z and horizontal force
    /// f_z (x - x_p)/z (5.19); semi-implicit Euler, dt = 0.1 ms.
    #[test]
    fn vertical_law_converges_exponentially() {
        let c = ctl();
        let m = c.settings().mass;
        let (mut z, mut zd, zdes) = (0.25_f64, 0.0_f64, 0.279);
        let dt = 1e-4;
        for _ in 0..300_000 {
            let v = c.vertical(z, zd, zdes).unwrap();
            zd += dt * (v.f_z - m * GRAVITY) / m;
            z += dt * zd;
        }
        // M zddot + zdot + (z - z_des) = 0 with M = 7 kg: complex poles with
        // decay rate 1/(2M) = 0.0714 1/s, so after 30 s the error envelope
        // is 0.029 m * exp(-30/14) = 3.4 mm (x1.2 for the cos/sin phase mix).
        // Exponential but slow: the unit gains of (5.18) are weak for M = 7.
        let envelope = 0.029 * exp(-30.0 / 14.0) * 1.2;
        let err = (z - zdes).abs();
        assert!(err < envelope, "{err} vs {envelope}");
        assert!(err > 0.0);
        // beta converges to beta_des = z_des/g = 1/omega^2.
        let v = c.vertical(z, zd, zdes).unwrap();
        assert!((v.beta - zdes / GRAVITY).abs() < 0.2 * zdes / GRAVITY);
    }

    fn regulate_sim(x0: f64, x_des: f64) -> (f64, f64, bool) {
        let c = ctl();
        let w2 = GRAVITY / 0.279;
        let (mut x, mut v) = (x0, 0.0);
        let dt = 1e-4;
        let mut sat = false;
        for _ in 0..(10.0 / dt) as usize {
            let u = c.regulate(x, v, x_des).unwrap();
            sat |= u.saturated;
            // LIP (5.20) with beta = 1/omega^2 (vertical law converged).
            v += dt * w2 * (x - u.zmp);
            x += dt * v;
        }
        (x, v, sat)
    }

    #[test]
    fn regulator_converges_with_limiter_active() {
        // x0 = 0.06 m: u0 = 2 x0 = 0.12 m > l_f, the limiter saturates.
        let (x, v, sat) = regulate_sim(0.06, 0.0);
        assert!(sat);
        assert!(x.abs() < 1e-4 && v.abs() < 1e-3, "x = {x}, v = {v}");
        let (x, _, _) = regulate_sim(-0.02, 0.01);
        assert!((x - 0.01).abs() < 1e-4);
    }

    #[test]
    fn tracker_reaches_reference_speed() {
        let c = ctl();
        let w2 = GRAVITY / 0.279;
        let (mut x, mut v) = (-0.05, 0.0);
        let dt = 1e-4;
        for _ in 0..5_000 {
            let u = c.track(x, v, 0.05).unwrap();
            v += dt * w2 * (x - u.zmp);
            x += dt * v;
        }
        // Closed loop beta vdot = -k_v (v - v_des): time constant 0.028 s.
        assert!((v - 0.05).abs() < 1e-3, "v = {v}");
    }

    #[test]
    fn invalid_settings_rejected() {
        let d = ZmpManipulationSettings::default();
        assert_eq!(
            invalid(ZmpManipulation::new(ZmpManipulationSettings {
                k_v: 0.0,
                ..d
            })),
            "k_v"
        );
        assert_eq!(
            invalid(ZmpManipulation::new(ZmpManipulationSettings {
                bos_max: -0.1,
                ..d
            })),
            "bos_min"
        );
        assert_eq!(
            non_finite(ZmpManipulation::new(ZmpManipulationSettings {
                mass: f64::INFINITY,
                ..d
            })),
            "mass"
        );
        assert_eq!(
            ctl().vertical(100.0, 0.0, 0.0),
            Err(Error::Infeasible { name: "f_z" })
        );
    }

    proptest! {
        #[test]
        fn steps_never_panic(a in proptest::num::f64::ANY, b in proptest::num::f64::ANY, c in proptest::num::f64::ANY, d in proptest::num::f64::ANY) {
            let z = ctl();
            if let Ok((v, u)) = z.step(a, b, c, d, a, b) {
                prop_assert!(v.beta.is_finite() && u.zmp.abs() <= 0.096);
            }
            let _ = z.track(a, b, c);
        }
    }
}
