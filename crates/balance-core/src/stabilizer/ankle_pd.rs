//! Ankle-torque PD controller (5.14), the chapter's negative example
//! (section 5.4): `u = m_y = -k_d xdot_g - k_p x_g`.
//!
//! The law commands an ankle torque without regard to the BoS; the CoP it
//! implies can leave the foot, which the chapter gives as the reason to use
//! the CoP/ZMP as the control input instead (sections 5.4.1-5.4.3). This
//! module returns the torque, the implied CoP and a flag when that CoP is
//! outside the BoS; it does not saturate (that is the point of the example).
//!
//! **Sign convention.** `x` forward, `z` up, `y = z x x` (to the left); `m_y`
//! is the ankle torque about `+y` acting on the body, equal to the moment of
//! the ground reaction about the ankle (foot in static equilibrium, ankle at
//! the sole height): a GRF `f_z > 0` at the CoP `x_p` (relative to the ankle)
//! has moment `m_y = -x_p f_z`, so the implied CoP is `x_p = -m_y / f_z`.
//! With the LIP (5.5), `xddot_g = omega^2 (x_g - x_p)`, the law stabilizes
//! the upright posture iff `k_p > f_z` (N m/m) and `k_d > 0`.

use crate::error::check_finite;
use crate::{Error, Result};

/// Settings of [`AnklePd`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AnklePdSettings {
    /// Proportional gain `k_p`, N m/m (>= 0; the chapter gives none; default
    /// 150 N m/m, about 2.2 M g for M = 7 kg).
    pub k_p: f64,
    /// Derivative gain `k_d`, N m s/m (>= 0; default 20).
    pub k_d: f64,
    /// Rear BoS boundary relative to the ankle, m (default `-l_f = -0.096`).
    pub bos_min: f64,
    /// Front BoS boundary relative to the ankle, m (default `l_f = 0.096`).
    pub bos_max: f64,
}

impl Default for AnklePdSettings {
    fn default() -> Self {
        Self {
            k_p: 150.0,
            k_d: 20.0,
            bos_min: -0.096,
            bos_max: 0.096,
        }
    }
}

/// Output of [`AnklePd::step`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AnklePdOutput {
    /// Ankle torque `m_y` of (5.14), N m.
    pub torque: f64,
    /// CoP implied by the torque, `x_p = -m_y / f_z`, m (relative to the ankle).
    pub cop: f64,
    /// Whether that CoP lies outside `[bos_min, bos_max]`: the torque cannot
    /// be realized without the foot rotating (State D of section 5.3.3).
    pub cop_outside_bos: bool,
}

/// Ankle-torque PD (5.14).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AnklePd {
    s: AnklePdSettings,
}

impl AnklePd {
    /// Validates the settings (gains finite and >= 0, `bos_min < bos_max`).
    ///
    /// # Errors
    /// `InvalidSetting` or `NonFinite`.
    pub fn new(s: AnklePdSettings) -> Result<Self> {
        crate::error::nonnegative("k_p", s.k_p)?;
        crate::error::nonnegative("k_d", s.k_d)?;
        super::bos_interval(s.bos_min, s.bos_max)?;
        Ok(Self { s })
    }

    /// One step: gCoM `x_g` (m, relative to the ankle), `xdot_g` (m/s), and
    /// the vertical GRF `f_z` (N).
    ///
    /// # Errors
    /// `NonFinite` for non-finite input/output; `Infeasible` (`f_z`) if
    /// `f_z <= 0` (no contact: no CoP exists).
    pub fn step(&self, x_g: f64, xdot_g: f64, f_z: f64) -> Result<AnklePdOutput> {
        check_finite!(x_g, xdot_g, f_z);
        if f_z <= 0.0 {
            return Err(Error::Infeasible { name: "f_z" });
        }
        let torque = crate::error::finite("torque", -self.s.k_d * xdot_g - self.s.k_p * x_g)?;
        let cop = crate::error::finite("cop", -torque / f_z)?;
        Ok(AnklePdOutput {
            torque,
            cop,
            cop_outside_bos: cop < self.s.bos_min || cop > self.s.bos_max,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::GRAVITY;
    use crate::test_support::{invalid, non_finite};
    use proptest::prelude::*;

    #[test]
    fn torque_control_ignores_the_bos() {
        // A state well inside the dynamic stability strip (5.2):
        // x_g = 5 cm, xdot_g = 0.1 m/s, x_ex = 6.7 cm < l_f = 9.6 cm.
        let c = AnklePd::new(AnklePdSettings::default()).unwrap();
        let f_z = 7.0 * GRAVITY;
        let w = (GRAVITY / 0.279_f64).sqrt();
        let (x, v) = (0.05, 0.1);
        assert!(x + v / w < 0.096);
        let out = c.step(x, v, f_z).unwrap();
        // m_y = -20*0.1 - 150*0.05 = -9.5 N m; x_p = 9.5/68.67 = 0.138 m.
        assert!((out.torque + 9.5).abs() < 1e-12);
        assert!((out.cop - 9.5 / f_z).abs() < 1e-12);
        assert!(out.cop_outside_bos);
        // Small states stay inside.
        assert!(!c.step(0.01, 0.0, f_z).unwrap().cop_outside_bos);
    }

    #[test]
    fn unsaturated_loop_is_stable_but_needs_cop_outside_foot() {
        // The linear loop converges (k_p > f_z) from x_g = 5 cm, but only by
        // demanding CoPs beyond the foot on the way.
        let c = AnklePd::new(AnklePdSettings::default()).unwrap();
        let f_z = 7.0 * GRAVITY;
        let w2 = GRAVITY / 0.279;
        let (mut x, mut v) = (0.05, 0.0);
        let mut outside = 0;
        let dt = 1e-4;
        for _ in 0..50_000 {
            let o = c.step(x, v, f_z).unwrap();
            outside += usize::from(o.cop_outside_bos);
            v += dt * w2 * (x - o.cop);
            x += dt * v;
        }
        assert!(x.abs() < 1e-4, "x = {x}");
        assert!(outside > 0);
    }

    #[test]
    fn invalid_settings_and_inputs_rejected() {
        let d = AnklePdSettings::default();
        assert_eq!(
            invalid(AnklePd::new(AnklePdSettings { k_p: -1.0, ..d })),
            "k_p"
        );
        assert_eq!(
            non_finite(AnklePd::new(AnklePdSettings { k_d: f64::NAN, ..d })),
            "k_d"
        );
        let c = AnklePd::new(d).unwrap();
        assert_eq!(
            c.step(0.0, 0.0, 0.0),
            Err(Error::Infeasible { name: "f_z" })
        );
    }

    proptest! {
        #[test]
        fn step_never_panics(a in proptest::num::f64::ANY, b in proptest::num::f64::ANY, f in proptest::num::f64::ANY) {
            let c = AnklePd::new(AnklePdSettings::default()).unwrap();
            if let Ok(o) = c.step(a, b, f) {
                prop_assert!(o.cop.is_finite());
            }
        }
    }
}
