//! CRB motion trajectory tracking (section 5.8.7, (5.103)-(5.108)): the
//! reference rate of change of the spatial momentum and the reference body
//! wrench `F_C^ref = Ldot_C^ref + G_C` (5.108) that a task-space controller
//! (5.9, Fig. 5.21) or a body-wrench distribution (5.10) takes as input.
//!
//! - Linear part: the DCM law (5.107),
//!   `vdot_C^ref = omega_X (rdot_X^des + k_X (r_X^des - r_X) - rdot_C)`,
//!   with `r_X = r_C + rdot_C/omega_X` (5.63), so that `pdot^ref = M vdot_C^ref`.
//!   It is the same law as (5.76)/(5.79) of [`super::Dcm`]: the DCM error
//!   then obeys `edot_X = -k_X e_X` and the CoM follows the DCM with `omega_X`.
//! - Angular part, one of [`AngularLaw`]:
//!   the virtual viscous damper of the example of 5.10.4,
//!   `ldot^ref = -D_omega omega_B`, or the PD law (5.106) on the base
//!   orientation, `omegadot_B^ref = omegadot_B^des + K_omega e_omega + K_o e_o`,
//!   `ldot^ref = I_C omegadot_B^ref + b` (the angular row of (5.104), `b` the
//!   caller's `Mdot_C V_M` bias, often taken zero).
//! - `G_C = [M g e_z; 0]` (5.103): the force that balances gravity, about
//!   the CoM. A robot at rest therefore needs `F_C^ref = [M g e_z; 0]`.
//!
//! Frames and units: world axes, `z` up; wrenches `[force (N); moment about
//! the CoM (N m)]` acting on the robot (the sum of the contact wrenches
//! moved to the CoM, (5.117)); `omega_B` is the base angular velocity in
//! world axes (rad/s). `omega_X = sqrt(g/z_vrp)` is fixed at construction.
//!
//! Defaults: `k_X = 300 1/s` and `D_omega = 50 N m s` of the example of
//! section 5.10.4 (text: "k_X = 300 and D_omega = 50"; the chapter gives no
//! units, we read `D_omega` as N m s since `ldot` is a moment), `z_vrp =
//! 0.279 m` and `M = 7 kg` of the HOAP-2-like robot (data set (5.17)).

use crate::Wrench;
use crate::error::{check_finite, finite, finite_vec, positive};
use crate::{Error, GRAVITY, Result, Vec3};
use nalgebra::Matrix3;

use super::LipConstants;

/// The angular momentum rate law of the CRB tracking controller.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum AngularLaw {
    /// Virtual viscous damper of the example of 5.10.4,
    /// `ldot^ref = -D_omega omega_B` (`d_omega` in N m s, >= 0).
    Damping {
        /// Damping gain `D_omega` (N m s).
        d_omega: f64,
    },
    /// PD base-orientation law (5.106) with `ldot^ref = I_C omegadot_B^ref + b`.
    Pd {
        /// Angular velocity gain `K_omega` (1/s, >= 0).
        k_omega: f64,
        /// Orientation gain `K_o` (1/s^2, >= 0).
        k_o: f64,
    },
}

/// Settings of [`CrbTracking`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CrbSettings {
    /// DCM feedback gain `k_X` of (5.107), 1/s (> 0).
    pub k_x: f64,
    /// CoM (VRP) height `z_vrp` defining `omega_X = sqrt(g/z_vrp)`, m (> 0).
    pub z_vrp: f64,
    /// Total mass `M`, kg (> 0).
    pub mass: f64,
    /// Gravity `g`, m/s^2 (> 0).
    pub g: f64,
    /// Angular momentum rate law.
    pub angular: AngularLaw,
}

impl Default for CrbSettings {
    /// `k_X = 300`, `D_omega = 50` (example of 5.10.4), `z_vrp = 0.279 m`,
    /// `M = 7 kg` (HOAP-2-like, data set (5.17)), `g = 9.81`.
    fn default() -> Self {
        Self {
            k_x: 300.0,
            z_vrp: 0.279,
            mass: 7.0,
            g: GRAVITY,
            angular: AngularLaw::Damping { d_omega: 50.0 },
        }
    }
}

/// Measured and desired state for one step of [`CrbTracking`] (world axes).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CrbInput {
    /// CoM position `r_C` (m).
    pub r_c: Vec3,
    /// CoM velocity `rdot_C` (m/s).
    pub rdot_c: Vec3,
    /// Desired DCM `r_X^des` (m).
    pub r_x_des: Vec3,
    /// Desired DCM velocity `rdot_X^des` (m/s).
    pub rdot_x_des: Vec3,
    /// Base angular velocity `omega_B` (rad/s).
    pub omega_b: Vec3,
    /// Desired base angular velocity `omega_B^des` (rad/s; PD law only).
    pub omega_b_des: Vec3,
    /// Desired base angular acceleration `omegadot_B^des` (rad/s^2; PD only).
    pub omegadot_b_des: Vec3,
    /// Base orientation error `e_o` (rad-like, e.g. [`orientation_error`];
    /// PD only).
    pub e_o: Vec3,
    /// CRB rotational inertia `I_C` about the CoM (kg m^2; PD only).
    pub locked_inertia: Matrix3<f64>,
    /// Angular part of `Mdot_C V_M` in (5.104) (N m; PD only, often zero).
    pub angular_bias: Vec3,
}

impl CrbInput {
    /// Input for the damping law: CoM state, desired DCM, base angular
    /// velocity; the PD-only fields are zero (identity inertia).
    #[must_use]
    pub fn new(r_c: Vec3, rdot_c: Vec3, r_x_des: Vec3, rdot_x_des: Vec3, omega_b: Vec3) -> Self {
        Self {
            r_c,
            rdot_c,
            r_x_des,
            rdot_x_des,
            omega_b,
            omega_b_des: Vec3::zeros(),
            omegadot_b_des: Vec3::zeros(),
            e_o: Vec3::zeros(),
            locked_inertia: Matrix3::identity(),
            angular_bias: Vec3::zeros(),
        }
    }
}

/// Output of [`CrbTracking::step`] (world axes).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CrbOutput {
    /// Measured DCM `r_X = r_C + rdot_C/omega_X` (5.63), m.
    pub r_x: Vec3,
    /// Reference CoM acceleration `vdot_C^ref` (5.107), m/s^2.
    pub vdot_c_ref: Vec3,
    /// Reference base angular acceleration (5.106), rad/s^2 (zero for the
    /// damping law).
    pub omegadot_b_ref: Vec3,
    /// Reference momentum rate `Ldot_C^ref = [M vdot_C^ref; ldot^ref]`
    /// (5.104), `[N; N m]`.
    pub momentum_rate_ref: Wrench,
    /// Reference body wrench `F_C^ref = Ldot_C^ref + G_C` (5.108) about the
    /// CoM, `[N; N m]`.
    pub body_wrench_ref: Wrench,
}

/// CRB trajectory tracking with the DCM law (5.103)-(5.108); see the module
/// docs. Stateless: `step` is a pure function of its input.
///
/// ```
/// use balance_core::stabilizer::crb::{CrbInput, CrbSettings, CrbTracking};
/// use balance_core::Vec3;
/// let crb = CrbTracking::new(CrbSettings::default()).unwrap();
/// let r = Vec3::new(0.0, 0.0, 0.279);
/// let out = crb
///     .step(&CrbInput::new(r, Vec3::zeros(), r, Vec3::zeros(), Vec3::zeros()))
///     .unwrap();
/// // At rest on the desired DCM the body wrench only balances gravity (5.108).
/// assert!((out.body_wrench_ref[2] - 7.0 * 9.81).abs() < 1e-12);
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CrbTracking {
    settings: CrbSettings,
    lip: LipConstants,
}

impl CrbTracking {
    /// Validates the settings (`k_X, z_vrp, M, g > 0`, angular gains `>= 0`,
    /// all finite) and precomputes `omega_X`.
    pub fn new(settings: CrbSettings) -> Result<Self> {
        positive("k_x", settings.k_x)?;
        let lip = LipConstants::new("z_vrp", settings.z_vrp, settings.mass, settings.g)?;
        let gains: [(&'static str, f64); 2] = match settings.angular {
            AngularLaw::Damping { d_omega } => [("d_omega", d_omega), ("d_omega", d_omega)],
            AngularLaw::Pd { k_omega, k_o } => [("k_omega", k_omega), ("k_o", k_o)],
        };
        for (name, k) in gains {
            finite(name, k)?;
            if k < 0.0 {
                return Err(Error::InvalidSetting {
                    name,
                    reason: "angular gain must be >= 0",
                });
            }
        }
        Ok(Self { settings, lip })
    }

    /// The validated settings.
    #[must_use]
    pub fn settings(&self) -> &CrbSettings {
        &self.settings
    }

    /// `omega_X = sqrt(g/z_vrp)` (1/s).
    #[must_use]
    pub fn omega(&self) -> f64 {
        self.lip.omega
    }

    /// The gravity-compensation wrench `G_C = [M g e_z; 0]` of (5.103).
    #[must_use]
    pub fn gravity_wrench(&self) -> Wrench {
        Wrench::new(0.0, 0.0, self.lip.m_g, 0.0, 0.0, 0.0)
    }

    /// One step: (5.63), (5.107), (5.106) or the damper, (5.104), (5.108).
    /// Errors: non-finite input or output.
    pub fn step(&self, input: &CrbInput) -> Result<CrbOutput> {
        finite_vec("r_c", &input.r_c)?;
        finite_vec("rdot_c", &input.rdot_c)?;
        finite_vec("r_x_des", &input.r_x_des)?;
        finite_vec("rdot_x_des", &input.rdot_x_des)?;
        finite_vec("omega_b", &input.omega_b)?;
        let r_x = input.r_c + input.rdot_c * self.lip.inv_omega; // (5.63)
        let vdot_c_ref = (input.rdot_x_des + (input.r_x_des - r_x) * self.settings.k_x
            - input.rdot_c)
            * self.lip.omega; // (5.107)
        let (omegadot_b_ref, ldot) = match self.settings.angular {
            AngularLaw::Damping { d_omega } => (Vec3::zeros(), -input.omega_b * d_omega),
            AngularLaw::Pd { k_omega, k_o } => {
                finite_vec("omega_b_des", &input.omega_b_des)?;
                finite_vec("omegadot_b_des", &input.omegadot_b_des)?;
                finite_vec("e_o", &input.e_o)?;
                finite_vec("angular_bias", &input.angular_bias)?;
                if !input.locked_inertia.iter().all(|x| x.is_finite()) {
                    return Err(Error::NonFinite {
                        name: "locked_inertia",
                    });
                }
                let wd = input.omegadot_b_des
                    + (input.omega_b_des - input.omega_b) * k_omega
                    + input.e_o * k_o; // (5.106)
                (wd, input.locked_inertia * wd + input.angular_bias)
            }
        };
        let p = vdot_c_ref * self.settings.mass;
        let momentum_rate_ref = Wrench::new(p.x, p.y, p.z, ldot.x, ldot.y, ldot.z); // (5.104)
        let body_wrench_ref = momentum_rate_ref + self.gravity_wrench(); // (5.108)
        check_finite!(body_wrench_ref, r_x);
        Ok(CrbOutput {
            r_x,
            vdot_c_ref,
            omegadot_b_ref,
            momentum_rate_ref,
            body_wrench_ref,
        })
    }
}

/// Orientation error `e_o` of the rotation `r` w.r.t. the desired `r_des`
/// (both world-from-body), world axes, in the axis-angle form of the
/// chapter's reference (\[140\] p. 139, "Euler's axis/angle"):
/// `e_o = (1/2) sum_i r_i x r_des,i = sin(theta) k`, where `r_des r^T` is a
/// rotation by `theta` about `k`. Zero iff the rotations agree (for
/// `|theta| < pi`); to first order it is the rotation vector.
#[must_use]
pub fn orientation_error(r_des: &Matrix3<f64>, r: &Matrix3<f64>) -> Vec3 {
    let mut e = Vec3::zeros();
    for i in 0..3 {
        e += r.column(i).cross(&r_des.column(i));
    }
    e * 0.5
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math::float::{cos, sin};

    fn at_rest(r: Vec3) -> CrbInput {
        CrbInput::new(r, Vec3::zeros(), r, Vec3::zeros(), Vec3::zeros())
    }

    #[test]
    fn rest_wrench_is_gravity_only() {
        let crb = CrbTracking::new(CrbSettings::default()).unwrap();
        let out = crb.step(&at_rest(Vec3::new(0.01, -0.02, 0.279))).unwrap();
        assert!((out.body_wrench_ref - crb.gravity_wrench()).norm() < 1e-12);
        assert!((out.body_wrench_ref[2] - 7.0 * 9.81).abs() < 1e-12);
    }

    #[test]
    fn dcm_offset_gives_5_107_acceleration() {
        let crb = CrbTracking::new(CrbSettings::default()).unwrap();
        let w = crb.omega();
        let r_c = Vec3::new(0.0, 0.0, 0.279);
        let rdot = Vec3::new(0.05, -0.02, 0.0);
        let des = Vec3::new(0.01, 0.0, 0.279);
        let out = crb
            .step(&CrbInput::new(r_c, rdot, des, Vec3::zeros(), Vec3::zeros()))
            .unwrap();
        let r_x = r_c + rdot / w;
        let expect = w * (300.0 * (des - r_x) - rdot);
        assert!((out.vdot_c_ref - expect).norm() < 1e-9);
        let f = out.body_wrench_ref.fixed_rows::<3>(0).into_owned();
        assert!((f - 7.0 * expect - Vec3::new(0.0, 0.0, 7.0 * 9.81)).norm() < 1e-9);
    }

    #[test]
    fn dcm_error_decays_at_k_x_under_the_law() {
        // rdot_X = rdot_C + vdot_C/omega = rdot_X^des + k_X (r_X^des - r_X).
        let crb = CrbTracking::new(CrbSettings::default()).unwrap();
        let w = crb.omega();
        let r_c = Vec3::new(0.0, 0.0, 0.279);
        let rdot = Vec3::new(0.1, 0.0, 0.0);
        let out = crb
            .step(&CrbInput::new(r_c, rdot, r_c, Vec3::zeros(), Vec3::zeros()))
            .unwrap();
        let rdot_x = rdot + out.vdot_c_ref / w;
        let e = out.r_x - r_c;
        assert!((rdot_x + 300.0 * e).norm() < 1e-9);
    }

    #[test]
    fn damping_opposes_base_rotation() {
        let crb = CrbTracking::new(CrbSettings::default()).unwrap();
        let r = Vec3::new(0.0, 0.0, 0.279);
        let mut i = at_rest(r);
        i.omega_b = Vec3::new(0.2, -0.1, 0.0);
        let out = crb.step(&i).unwrap();
        let m = out.body_wrench_ref.fixed_rows::<3>(3).into_owned();
        assert!((m + 50.0 * i.omega_b).norm() < 1e-12);
    }

    #[test]
    fn pd_law_5_106() {
        let s = CrbSettings {
            angular: AngularLaw::Pd {
                k_omega: 20.0,
                k_o: 100.0,
            },
            ..CrbSettings::default()
        };
        let crb = CrbTracking::new(s).unwrap();
        let mut i = at_rest(Vec3::new(0.0, 0.0, 0.279));
        i.omega_b = Vec3::new(0.1, 0.0, 0.0);
        i.e_o = Vec3::new(0.0, 0.02, 0.0);
        i.locked_inertia = Matrix3::from_diagonal(&Vec3::new(0.1, 0.2, 0.05));
        let out = crb.step(&i).unwrap();
        let wd = Vec3::new(-2.0, 2.0, 0.0);
        assert!((out.omegadot_b_ref - wd).norm() < 1e-12);
        let m = out.body_wrench_ref.fixed_rows::<3>(3).into_owned();
        assert!((m - Vec3::new(-0.2, 0.4, 0.0)).norm() < 1e-12);
    }

    #[test]
    fn orientation_error_is_sin_theta_axis() {
        let t = 0.3;
        let rz = Matrix3::new(cos(t), -sin(t), 0.0, sin(t), cos(t), 0.0, 0.0, 0.0, 1.0);
        let e = orientation_error(&rz, &Matrix3::identity());
        assert!((e - Vec3::new(0.0, 0.0, sin(t))).norm() < 1e-12);
        assert!(orientation_error(&rz, &rz).norm() < 1e-12);
    }

    #[test]
    fn rejects_bad_settings_and_input() {
        let bad = CrbSettings {
            k_x: 0.0,
            ..CrbSettings::default()
        };
        assert!(CrbTracking::new(bad).is_err());
        let bad = CrbSettings {
            angular: AngularLaw::Damping { d_omega: -1.0 },
            ..CrbSettings::default()
        };
        assert!(CrbTracking::new(bad).is_err());
        let crb = CrbTracking::new(CrbSettings::default()).unwrap();
        let mut i = at_rest(Vec3::zeros());
        i.rdot_c.x = f64::NAN;
        assert!(matches!(crb.step(&i), Err(Error::NonFinite { .. })));
    }

    proptest::proptest! {
        #[test]
        fn never_panics(a in proptest::num::f64::ANY, b in proptest::num::f64::ANY, c in proptest::num::f64::ANY) {
            let crb = CrbTracking::new(CrbSettings::default()).unwrap();
            let i = CrbInput::new(Vec3::new(a, b, c), Vec3::new(c, a, b), Vec3::new(b, c, a), Vec3::zeros(), Vec3::new(a, a, b));
            if let Ok(o) = crb.step(&i) {
                proptest::prop_assert!(o.body_wrench_ref.iter().all(|x| x.is_finite()));
            }
        }
    }
}
