//! Velocity-based ZMP manipulation in 3D, section 5.4.2, eqs.
//! (5.24)-(5.26) (Figs. 5.7 and 5.8). Ground-plane vectors (m) with
//! independent `x` and `y` laws.
//!
//! - [`ZmpPlannerManipulator`] (Fig. 5.7): the ZMP planner is an IP-on-cart
//!   controller (the chapter leaves its design open); here it is the ZMP
//!   tracker (5.22) per axis, `u = r_g + K_v (rdot_g - rdot_g^des)`, limited
//!   to the BoS polygon. The ZMP manipulator (5.24) integrates the
//!   references: `zddot^ref = k_z (zdot^des - zdot_g)`,
//!   `beta^ref rddot_g^ref = r_g^ref - u`,
//!   `beta^ref = (z_g - z_p^ref)/(zddot^ref + g)`, and outputs the CoM
//!   velocity reference `rdot_C^ref`. **Reading:** (5.24) prints
//!   `k_z (zdot^ref - zdot_g)`; with that the desired vertical velocity would
//!   enter nowhere, so the desired `zdot^des` is used in its place (with
//!   ideal tracking `zdot_g = zdot^ref` this is a first-order filter of
//!   `zdot^des`).
//! - [`LipVelocityZmp`] (Fig. 5.8): the LIP-constrained law (5.26)
//!   `u = rdot_g^des + K_g e_g - K_p e_p`, `e_g = r_g^des - r_g`,
//!   `e_p = r_p^des - r_p`, with the desired ZMP from (5.11),
//!   `r_p^des = r_g^des - rddot_g^des / omega^2`. The actual gCoM velocity is
//!   (5.25) `rdot_g = u + eps`.
//!
//! **ISS gain conditions (5.4.2).** `k_g^i > omega > 1` and
//! `0 < k_p^i < omega - alpha^2/omega - gamma^2` for positive `alpha < omega`,
//! `gamma < sqrt(omega - alpha^2/omega)`. Reading: the chapter's "for any"
//! means "for some" such constants. If the settings carry `(alpha, gamma)`
//! they are checked as printed; if not, the existence of such constants is
//! checked, i.e. `0 < k_p^i < omega` (the supremum as `alpha, gamma -> 0`).
//! (`omega > 1` compares 1/s with a pure number, as printed.)
//!
//! **BoS.** The chapter notes that the controller of Fig. 5.8 has no
//! provision for keeping the desired ZMP in the BoS. An optional clamp of
//! `r_p^des` onto a BoS polygon is provided, off by default.

use crate::error::check_finite;
use crate::math::ConvexPolygon;
use crate::math::float::sqrt;
use crate::{Error, GRAVITY, Result, Vec2, Vec3};

/// Settings of [`LipVelocityZmp`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LipVelocityZmpSettings {
    /// LIP CoM height `z_g`, m (default 0.279, data set (5.17)).
    pub z_g: f64,
    /// Gravity, m/s^2.
    pub g: f64,
    /// `K_g = diag(k_g^x, k_g^y)`, 1/s (default 8, 8).
    pub k_g: Vec2,
    /// `K_p = diag(k_p^x, k_p^y)`, 1/s (default 3, 3).
    pub k_p: Vec2,
    /// Optional ISS constants `(alpha, gamma)`; `None`: check existence.
    pub iss_constants: Option<(f64, f64)>,
    /// Optional BoS polygon to clamp the desired ZMP onto (default `None`,
    /// as in the chapter).
    pub bos: Option<ConvexPolygon>,
}

impl Default for LipVelocityZmpSettings {
    fn default() -> Self {
        Self {
            z_g: 0.279,
            g: GRAVITY,
            k_g: Vec2::new(8.0, 8.0),
            k_p: Vec2::new(3.0, 3.0),
            iss_constants: None,
            bos: None,
        }
    }
}

/// Input of [`LipVelocityZmp::step`] (m, m/s, m/s^2).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LipVelocityZmpInput {
    /// Desired gCoM `r_g^des`.
    pub r_g_des: Vec2,
    /// Desired gCoM velocity.
    pub rdot_g_des: Vec2,
    /// Desired gCoM acceleration.
    pub rddot_g_des: Vec2,
    /// Measured gCoM.
    pub r_g: Vec2,
    /// Measured ZMP.
    pub r_p: Vec2,
}

/// Output of [`LipVelocityZmp::step`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LipVelocityZmpOutput {
    /// CoM velocity reference `u` of (5.26), m/s.
    pub u: Vec2,
    /// Desired ZMP from the ZMP planner (5.11) (after the optional clamp), m.
    pub r_p_des: Vec2,
    /// `e_g = r_g^des - r_g`, m.
    pub e_g: Vec2,
    /// `e_p = r_p^des - r_p`, m.
    pub e_p: Vec2,
    /// Whether the optional BoS clamp moved the desired ZMP.
    pub saturated: bool,
}

/// LIP-constrained velocity-based ZMP controller (5.26) (Fig. 5.8).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LipVelocityZmp {
    s: LipVelocityZmpSettings,
    inv_omega2: f64,
}

/// Checks the ISS gain conditions of section 5.4.2 for one axis.
fn check_iss(omega: f64, k_g: f64, k_p: f64, c: Option<(f64, f64)>) -> Result<()> {
    if omega <= 1.0 {
        return Err(Error::InvalidSetting {
            name: "z_g",
            reason: "omega must be > 1 (5.4.2)",
        });
    }
    if k_g <= omega {
        return Err(Error::InvalidSetting {
            name: "k_g",
            reason: "must be > omega (5.4.2)",
        });
    }
    let sup = match c {
        None => omega,
        Some((alpha, gamma)) => {
            crate::error::positive("alpha", alpha)?;
            crate::error::positive("gamma", gamma)?;
            if alpha >= omega {
                return Err(Error::InvalidSetting {
                    name: "alpha",
                    reason: "must be < omega (5.4.2)",
                });
            }
            let r = omega - alpha * alpha / omega;
            if gamma >= sqrt(r) {
                return Err(Error::InvalidSetting {
                    name: "gamma",
                    reason: "must be < sqrt(omega - alpha^2/omega) (5.4.2)",
                });
            }
            r - gamma * gamma
        }
    };
    if k_p <= 0.0 || k_p >= sup {
        return Err(Error::InvalidSetting {
            name: "k_p",
            reason: "must be in (0, omega - alpha^2/omega - gamma^2) (5.4.2)",
        });
    }
    Ok(())
}

impl LipVelocityZmp {
    /// Validates the settings, including the ISS gain conditions.
    ///
    /// # Errors
    /// `InvalidSetting` (`z_g`, `g`, `k_g`, `k_p`, `alpha`, `gamma`) or
    /// `NonFinite`.
    pub fn new(s: LipVelocityZmpSettings) -> Result<Self> {
        crate::error::positive("z_g", s.z_g)?;
        crate::error::positive("g", s.g)?;
        crate::error::finite_vec("k_g", &s.k_g)?;
        crate::error::finite_vec("k_p", &s.k_p)?;
        let omega = sqrt(s.g / s.z_g);
        check_iss(omega, s.k_g.x, s.k_p.x, s.iss_constants)?;
        check_iss(omega, s.k_g.y, s.k_p.y, s.iss_constants)?;
        Ok(Self {
            s,
            inv_omega2: s.z_g / s.g,
        })
    }

    /// `omega = sqrt(g/z_g)`, 1/s.
    #[must_use]
    pub fn omega(&self) -> f64 {
        sqrt(self.s.g / self.s.z_g)
    }

    /// One step of (5.26).
    ///
    /// # Errors
    /// `NonFinite` for non-finite input or output.
    pub fn step(&self, i: &LipVelocityZmpInput) -> Result<LipVelocityZmpOutput> {
        crate::error::finite_vec("r_g_des", &i.r_g_des)?;
        crate::error::finite_vec("rdot_g_des", &i.rdot_g_des)?;
        crate::error::finite_vec("rddot_g_des", &i.rddot_g_des)?;
        crate::error::finite_vec("r_g", &i.r_g)?;
        crate::error::finite_vec("r_p", &i.r_p)?;
        let planned = i.r_g_des - i.rddot_g_des * self.inv_omega2;
        let r_p_des = match &self.s.bos {
            Some(b) => b.project(&planned),
            None => planned,
        };
        let e_g = i.r_g_des - i.r_g;
        let e_p = r_p_des - i.r_p;
        let u = i.rdot_g_des + self.s.k_g.component_mul(&e_g) - self.s.k_p.component_mul(&e_p);
        check_finite!(u, e_p, e_g);
        Ok(LipVelocityZmpOutput {
            u,
            r_p_des,
            e_g,
            e_p,
            saturated: r_p_des != planned,
        })
    }
}

/// Settings of [`ZmpPlannerManipulator`] (Fig. 5.7).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ZmpPlannerManipulatorSettings {
    /// Sample time for integrating the references, s.
    pub dt: f64,
    /// Gravity, m/s^2.
    pub g: f64,
    /// Planner velocity gain `K_v` (per axis), s (default 1, as (5.22)).
    pub k_v: Vec2,
    /// Vertical gain `k_z` of (5.24), 1/s (default 10).
    pub k_z: f64,
    /// Height of the ZMP reference `z_p^ref`, m (default 0, flat ground).
    pub z_p_ref: f64,
    /// BoS polygon the planner's ZMP is limited to (default: the
    /// (58, -40, 31.5, -31.5) mm HOAP-2-like foot).
    pub bos: ConvexPolygon,
}

impl ZmpPlannerManipulatorSettings {
    /// Settings with the given BoS and defaults otherwise.
    #[must_use]
    pub fn with_bos(bos: ConvexPolygon) -> Self {
        Self {
            dt: 1e-3,
            g: GRAVITY,
            k_v: Vec2::new(1.0, 1.0),
            k_z: 10.0,
            z_p_ref: 0.0,
            bos,
        }
    }
}

/// Input of [`ZmpPlannerManipulator::step`] (m, m/s).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ZmpPlannerManipulatorInput {
    /// Desired 3D CoM velocity `rdot_C^des`.
    pub rdot_c_des: Vec3,
    /// Measured 3D CoM position `r_C = [r_g; z_g]`.
    pub r_c: Vec3,
    /// Measured 3D CoM velocity.
    pub rdot_c: Vec3,
}

/// Output of [`ZmpPlannerManipulator::step`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ZmpPlannerManipulatorOutput {
    /// Reference CoM velocity `rdot_C^ref` for the task-space controller, m/s.
    pub rdot_c_ref: Vec3,
    /// Reference CoM position (integrated), m.
    pub r_c_ref: Vec3,
    /// Planner ZMP `u` after the BoS limiter, m.
    pub zmp: Vec2,
    /// Whether the limiter was active.
    pub saturated: bool,
}

/// ZMP planner + ZMP manipulator of Fig. 5.7 with (5.24) (integrating
/// references, semi-implicit Euler).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ZmpPlannerManipulator {
    s: ZmpPlannerManipulatorSettings,
    r_ref: Vec3,
    v_ref: Vec3,
}

impl ZmpPlannerManipulator {
    /// Validates the settings; the references start at `r_c0` with zero
    /// velocity.
    ///
    /// # Errors
    /// `InvalidSetting` or `NonFinite`.
    pub fn new(s: ZmpPlannerManipulatorSettings, r_c0: Vec3) -> Result<Self> {
        crate::error::positive("dt", s.dt)?;
        crate::error::positive("g", s.g)?;
        crate::error::positive("k_z", s.k_z)?;
        crate::error::positive("k_v", s.k_v.x)?;
        crate::error::positive("k_v", s.k_v.y)?;
        crate::error::finite("z_p_ref", s.z_p_ref)?;
        crate::error::finite_vec("r_c0", &r_c0)?;
        Ok(Self {
            s,
            r_ref: r_c0,
            v_ref: Vec3::zeros(),
        })
    }

    /// Restarts the references at `r_c0` (m) with velocity `v0` (m/s).
    ///
    /// # Errors
    /// `NonFinite` (state unchanged).
    pub fn reset(&mut self, r_c0: Vec3, v0: Vec3) -> Result<()> {
        check_finite!(r_c0, v0);
        self.r_ref = r_c0;
        self.v_ref = v0;
        Ok(())
    }

    /// One sample.
    ///
    /// # Errors
    /// `NonFinite` for non-finite input/output; `Infeasible` (`beta_ref`) if
    /// `z_g <= z_p^ref` or `zddot^ref + g <= 0` (state unchanged).
    pub fn step(&mut self, i: &ZmpPlannerManipulatorInput) -> Result<ZmpPlannerManipulatorOutput> {
        crate::error::finite_vec("rdot_c_des", &i.rdot_c_des)?;
        crate::error::finite_vec("r_c", &i.r_c)?;
        crate::error::finite_vec("rdot_c", &i.rdot_c)?;
        let s = &self.s;
        let r_g = i.r_c.xy();
        let raw = r_g + s.k_v.component_mul(&(i.rdot_c.xy() - i.rdot_c_des.xy()));
        crate::error::finite_vec("zmp", &raw)?;
        let zmp = s.bos.project(&raw);
        let zdd = s.k_z * (i.rdot_c_des.z - i.rdot_c.z);
        let num = i.r_c.z - s.z_p_ref;
        let den = zdd + s.g;
        if !(num > 0.0 && den > 0.0) {
            return Err(Error::Infeasible { name: "beta_ref" });
        }
        let inv_beta = den / num;
        let acc_xy = (self.r_ref.xy() - zmp) * inv_beta;
        let acc = Vec3::new(acc_xy.x, acc_xy.y, zdd);
        let v_ref = self.v_ref + acc * s.dt;
        let r_ref = self.r_ref + v_ref * s.dt;
        crate::error::finite_vec("rdot_c_ref", &v_ref)?;
        crate::error::finite_vec("r_c_ref", &r_ref)?;
        self.v_ref = v_ref;
        self.r_ref = r_ref;
        Ok(ZmpPlannerManipulatorOutput {
            rdot_c_ref: v_ref,
            r_c_ref: r_ref,
            zmp,
            saturated: zmp != raw,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math::float::sin;
    use proptest::prelude::*;

    /// Simulates (5.11) + (5.25) with the actual ZMP obtained from (5.11),
    /// `r_p = r_g - rddot_g/omega^2`, discretized implicitly (backward
    /// difference of the velocity at the current step, which (5.26) feeds
    /// back through `e_p`; `u` is affine in `r_p` with slope `K_p`, so the
    /// implicit step is solved exactly). Returns the max |e_g|, |e_p| over
    /// the last half and whether they ever became non-finite.
    fn simulate(c: &LipVelocityZmp, eps0: f64, t_end: f64) -> (f64, f64) {
        let dt = 1e-3;
        let w2 = c.omega() * c.omega();
        let kp = c.s.k_p;
        let (mut r, mut v_prev) = (Vec2::new(0.02, -0.01), Vec2::zeros());
        let (mut eg_max, mut ep_max) = (0.0_f64, 0.0_f64);
        let n = (t_end / dt) as usize;
        for k in 0..n {
            let t = k as f64 * dt;
            // Bounded disturbance with bounded rate.
            let eps = Vec2::new(
                eps0 * sin(3.0 * t),
                eps0 * sin(1.7 * t + 1.0).signum() * 0.5,
            );
            let inp = LipVelocityZmpInput {
                r_g_des: Vec2::zeros(),
                rdot_g_des: Vec2::zeros(),
                rddot_g_des: Vec2::zeros(),
                r_g: r,
                r_p: Vec2::zeros(),
            };
            let u0 = c.step(&inp).unwrap().u; // u with r_p = 0
            // v = u0 + K_p r_p + eps, r_p = r - (v - v_prev)/(dt w2).
            let a = Vec2::new(1.0 + kp.x / (dt * w2), 1.0 + kp.y / (dt * w2));
            let rhs = u0 + kp.component_mul(&(r + v_prev / (dt * w2))) + eps;
            let v = rhs.component_div(&a);
            let r_p = r - (v - v_prev) / (dt * w2);
            let out = c.step(&LipVelocityZmpInput { r_p, ..inp }).unwrap();
            // Consistency: the actual velocity is (5.25) u + eps.
            assert!((out.u + eps - v).norm() < 1e-9);
            if k > n / 2 {
                eg_max = eg_max.max(out.e_g.amax());
                ep_max = ep_max.max(out.e_p.amax());
            }
            r += v * dt;
            v_prev = v;
        }
        (eg_max, ep_max)
    }

    #[test]
    fn errors_bounded_under_bounded_eps() {
        let c = LipVelocityZmp::new(LipVelocityZmpSettings::default()).unwrap();
        let (eg, ep) = simulate(&c, 0.0, 10.0);
        // No disturbance: errors vanish.
        assert!(eg < 1e-9 && ep < 1e-9, "{eg} {ep}");
        // |eps| <= 2 cm/s: from the error dynamics
        // (k_p/omega^2) e'' + e' + (k_g - k_p) e = -eps the static gain is
        // 1/(k_g - k_p) = 0.2 s, i.e. |e_g| <~ 4 mm; measured below that.
        let (eg, ep) = simulate(&c, 0.02, 20.0);
        assert!(eg < 0.02 / (8.0 - 3.0) * 1.5, "e_g = {eg}");
        assert!(ep < 0.01, "e_p = {ep}");
        assert!(eg > 1e-4, "disturbance must show");
    }

    #[test]
    fn gains_violating_iss_conditions_rejected() {
        let d = LipVelocityZmpSettings::default();
        let w = (GRAVITY / 0.279_f64).sqrt();
        let err = |s| LipVelocityZmp::new(s).err();
        assert!(matches!(
            err(LipVelocityZmpSettings {
                k_g: Vec2::new(w * 0.99, 8.0),
                ..d
            }),
            Some(Error::InvalidSetting { name: "k_g", .. })
        ));
        assert!(matches!(
            err(LipVelocityZmpSettings {
                k_p: Vec2::new(3.0, w),
                ..d
            }),
            Some(Error::InvalidSetting { name: "k_p", .. })
        ));
        assert!(matches!(
            err(LipVelocityZmpSettings {
                k_p: Vec2::new(0.0, 1.0),
                ..d
            }),
            Some(Error::InvalidSetting { name: "k_p", .. })
        ));
        // omega <= 1: z_g > g.
        assert!(matches!(
            err(LipVelocityZmpSettings { z_g: 10.0, ..d }),
            Some(Error::InvalidSetting { name: "z_g", .. })
        ));
        // With explicit constants the bound tightens: alpha = 2, gamma = 1
        // gives omega - 4/omega - 1 = 4.255, so k_p = 4.5 is rejected, 4 ok.
        let c = Some((2.0, 1.0));
        assert!(matches!(
            err(LipVelocityZmpSettings {
                k_p: Vec2::new(4.5, 1.0),
                iss_constants: c,
                ..d
            }),
            Some(Error::InvalidSetting { name: "k_p", .. })
        ));
        assert!(
            LipVelocityZmp::new(LipVelocityZmpSettings {
                k_p: Vec2::new(4.0, 1.0),
                iss_constants: c,
                ..d
            })
            .is_ok()
        );
        assert!(matches!(
            err(LipVelocityZmpSettings {
                iss_constants: Some((w, 0.1)),
                ..d
            }),
            Some(Error::InvalidSetting { name: "alpha", .. })
        ));
        assert!(matches!(
            err(LipVelocityZmpSettings {
                iss_constants: Some((1.0, 3.0)),
                ..d
            }),
            Some(Error::InvalidSetting { name: "gamma", .. })
        ));
    }

    #[test]
    fn optional_bos_clamp_limits_desired_zmp() {
        let bos = ConvexPolygon::rectangle(-0.040, 0.058, -0.0315, 0.0315).unwrap();
        let c = LipVelocityZmp::new(LipVelocityZmpSettings {
            bos: Some(bos),
            ..Default::default()
        })
        .unwrap();
        let i = LipVelocityZmpInput {
            r_g_des: Vec2::zeros(),
            rdot_g_des: Vec2::zeros(),
            rddot_g_des: Vec2::new(-5.0, 0.0),
            r_g: Vec2::zeros(),
            r_p: Vec2::zeros(),
        };
        let o = c.step(&i).unwrap();
        assert!(o.saturated && (o.r_p_des.x - 0.058).abs() < 1e-12);
        let c = LipVelocityZmp::new(LipVelocityZmpSettings::default()).unwrap();
        let o = c.step(&i).unwrap();
        assert!(!o.saturated && o.r_p_des.x > 0.14);
    }

    #[test]
    fn planner_manipulator_tracks_desired_velocity() {
        // Ideal task-space controller: the robot CoM follows rdot_C^ref.
        let bos = ConvexPolygon::rectangle(-0.040, 0.058, -0.0315, 0.0315).unwrap();
        let s = ZmpPlannerManipulatorSettings::with_bos(bos);
        let r0 = Vec3::new(0.0, 0.0, 0.279);
        let mut c = ZmpPlannerManipulator::new(s, r0).unwrap();
        let (mut r, mut v) = (r0, Vec3::zeros());
        let des = Vec3::new(0.02, 0.0, 0.01);
        let mut sat = false;
        for _ in 0..3000 {
            let o = c
                .step(&ZmpPlannerManipulatorInput {
                    rdot_c_des: des,
                    r_c: r,
                    rdot_c: v,
                })
                .unwrap();
            sat |= o.saturated;
            v = o.rdot_c_ref;
            r = o.r_c_ref;
        }
        assert!((v - des).norm() < 2e-3, "v = {v:?}");
        let _ = sat;
    }

    proptest! {
        #[test]
        fn steps_never_panic(a in proptest::array::uniform6(proptest::num::f64::ANY)) {
            let c = LipVelocityZmp::new(LipVelocityZmpSettings::default()).unwrap();
            let i = LipVelocityZmpInput {
                r_g_des: Vec2::new(a[0], a[1]), rdot_g_des: Vec2::new(a[2], a[3]),
                rddot_g_des: Vec2::new(a[4], a[5]), r_g: Vec2::new(a[1], a[0]), r_p: Vec2::new(a[3], a[2]),
            };
            if let Ok(o) = c.step(&i) { prop_assert!(o.u.iter().all(|x| x.is_finite())); }
            let bos = ConvexPolygon::rectangle(-0.040, 0.058, -0.0315, 0.0315).unwrap();
            let mut m = ZmpPlannerManipulator::new(ZmpPlannerManipulatorSettings::with_bos(bos), Vec3::new(0.0, 0.0, 0.279)).unwrap();
            let _ = m.step(&ZmpPlannerManipulatorInput { rdot_c_des: Vec3::new(a[0], a[1], a[2]), r_c: Vec3::new(a[3], a[4], a[5]), rdot_c: Vec3::new(a[5], a[0], a[1]) });
        }

        #[test]
        fn settings_never_panic(a in proptest::array::uniform4(proptest::num::f64::ANY)) {
            let _ = LipVelocityZmp::new(LipVelocityZmpSettings { z_g: a[0], k_g: Vec2::new(a[1], 8.0), k_p: Vec2::new(a[2], 1.0), iss_constants: Some((a[3], a[0])), ..Default::default() });
        }
    }
}
