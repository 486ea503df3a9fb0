//! MOA-set constrained regulator (section 5.7, (5.80)-(5.81)).
//!
//! Gains from poles: [`crate::math::linear::lip_regulator_gains`] (the
//! continuous design of 5.4.3) or [`crate::math::linear::lip_discrete_gains`]
//! (the poles placed for the discretized loop (5.81)).
//!
//! Horizontally, the planar LIP of 5.7 with state
//! `x = (x_g, xdot_g, y_g, ydot_g)` (m, m/s), measured from the desired
//! gCoM (the regulator's equilibrium), is driven by the ZMP regulator
//! `u_k = -K x_k` with `K = [[k_px, k_dx, 0, 0], [0, 0, k_py, k_dy]]`
//! (the ERRATA reading of `diag(k_px, k_dx, k_py, k_dy)`); the closed loop
//! is (5.81). The maximal output admissible set `O_inf` of this loop under
//! the BoS constraint `B_s u <= c` is built once in [`MoaRegulator::new`]
//! ([`crate::stability::moa`]); every [`MoaRegulator::step`] then reports
//! whether the current state lies in `O_inf`, i.e. whether the regulator
//! is guaranteed to keep the ZMP in the BoS at all future steps, and by how
//! much.
//!
//! Vertically, (5.80) tracks the desired CoM height: [`VerticalForceLaw`].
//!
//! The regulator is built for a constant `omega = sqrt(g/z_g)`; for the
//! time-varying `omega(t)` data sets of 5.7 build the set with
//! [`crate::stability::moa::planar_lip_moa`] (it holds for the initial
//! time `t_0` only).

use crate::error::check_finite;
use crate::math::ConvexPolygon;
use crate::math::discrete::Discretization;
use crate::stability::moa::{
    MoaSet, MoaSettings, lip_omega, planar_gain_matrix, planar_lip_closed_loop,
};
use crate::{Error, GRAVITY, Result, Vec2};
use nalgebra::{Matrix4, SMatrix, Vector4};

/// The HOAP-2 foot rectangle about the ankle (section 5.10.4), m.
///
/// Built from constants that form a valid rectangle (checked by the test
/// `default_settings_are_hoap2`), so the `expect` cannot fire; it runs only
/// in `Default`, never per step.
#[allow(clippy::expect_used)]
fn hoap2_foot() -> ConvexPolygon {
    ConvexPolygon::rectangle(-0.040, 0.058, -0.0315, 0.0315).expect("constant rectangle is valid")
}

/// Settings of [`MoaRegulator`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MoaRegulatorSettings {
    /// Constant CoM height `z_g` (m); data set (5.17): 0.279 m.
    pub com_height: f64,
    /// Gravity `g` (m/s^2).
    pub gravity: f64,
    /// Sampling time `dt` of the discretization (s).
    pub dt: f64,
    /// `k_px` (dimensionless) of `u_x = -k_px x_g - k_dx xdot_g`.
    pub k_px: f64,
    /// `k_dx` (s).
    pub k_dx: f64,
    /// `k_py` (dimensionless) of `u_y = -k_py y_g - k_dy ydot_g`.
    pub k_py: f64,
    /// `k_dy` (s).
    pub k_dy: f64,
    /// The BoS about the equilibrium (the desired gCoM), which must contain
    /// it strictly inside (m).
    pub bos: ConvexPolygon,
    /// How `A_k`, `B_k` are obtained (5.7 prints forward Euler).
    pub discretization: Discretization,
    /// Settings of the MOA construction (`l_max`, tolerances).
    pub moa: MoaSettings,
}

impl Default for MoaRegulatorSettings {
    /// HOAP-2 data set (5.17), `dt = 5 ms`, the foot rectangle
    /// `x in [-40, 58] mm`, `y in [-31.5, 31.5] mm`, and gains placing the
    /// poles at `omega (-2, -3)` on both axes (the chapter gives no gains
    /// for 5.7; these move both LIP modes, so `O_inf` is bounded).
    fn default() -> Self {
        let z = 0.279;
        let w = crate::math::float::sqrt(GRAVITY / z);
        Self {
            com_height: z,
            gravity: GRAVITY,
            dt: 0.005,
            k_px: -7.0,
            k_dx: -5.0 / w,
            k_py: -7.0,
            k_dy: -5.0 / w,
            bos: hoap2_foot(),
            discretization: Discretization::Euler,
            moa: MoaSettings::default(),
        }
    }
}

/// Output of [`MoaRegulator::step`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MoaRegulatorOutput {
    /// The ZMP reference `u_k = -K x_k` (m, about the desired gCoM).
    pub zmp: Vec2,
    /// `zmp` projected onto the BoS (equal to `zmp` when inside).
    pub zmp_limited: Vec2,
    /// True if `zmp` lay outside the BoS and was projected.
    pub saturated: bool,
    /// True if the state lies in `O_inf`: the regulator keeps the ZMP in
    /// the BoS at this and every future step.
    pub admissible: bool,
    /// `min_i (a_i - S_i x_k)` over the rows of `O_inf` (m: the smallest
    /// distance of a predicted ZMP from its BoS edge); negative outside.
    pub margin: f64,
}

/// The MOA-constrained regulator of section 5.7 with at most `R` rows in
/// its `O_inf`.
///
/// ```
/// use balance_core::stabilizer::moa_regulator::{MoaRegulator, MoaRegulatorSettings};
/// use nalgebra::Vector4;
/// let mut reg = MoaRegulator::<128>::new(&MoaRegulatorSettings::default()).unwrap();
/// let out = reg.step(&Vector4::new(0.002, 0.0, -0.001, 0.01)).unwrap();
/// assert!(out.admissible && !out.saturated);
/// let out = reg.step(&Vector4::new(0.01, 0.3, 0.0, 0.0)).unwrap(); // too fast
/// assert!(!out.admissible && out.margin < 0.0);
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MoaRegulator<const R: usize> {
    k: SMatrix<f64, 2, 4>,
    closed_loop: Matrix4<f64>,
    omega: f64,
    bos: ConvexPolygon,
    set: MoaSet<4, R>,
}

impl<const R: usize> MoaRegulator<R> {
    /// Validates the settings, discretizes the closed loop (5.81) and
    /// builds `O_inf` (allocation-free, possibly slow: one LP per candidate
    /// row).
    ///
    /// Errors: non-finite or non-positive `com_height`, `gravity`, `dt`;
    /// non-finite gains; a closed loop that is not asymptotically stable,
    /// a BoS not containing the equilibrium strictly inside
    /// ([`Error::InvalidSetting`]); the construction's
    /// [`Error::NotConverged`] / [`Error::CapacityExceeded`].
    pub fn new(settings: &MoaRegulatorSettings) -> Result<Self> {
        crate::error::positive("com_height", settings.com_height)?;
        crate::error::positive("gravity", settings.gravity)?;
        crate::error::positive("dt", settings.dt)?;
        for (name, v) in [
            ("k_px", settings.k_px),
            ("k_dx", settings.k_dx),
            ("k_py", settings.k_py),
            ("k_dy", settings.k_dy),
        ] {
            crate::error::finite(name, v)?;
        }
        let omega = lip_omega(settings.com_height, 0.0, settings.gravity)?;
        let k = planar_gain_matrix(settings.k_px, settings.k_dx, settings.k_py, settings.k_dy);
        let closed_loop = planar_lip_closed_loop(omega, settings.dt, &k, settings.discretization)?;
        let bos = settings.bos;
        let set = MoaSet::new(
            &closed_loop,
            &k,
            bos.normals(),
            bos.offsets(),
            &settings.moa,
        )?;
        Ok(Self {
            k,
            closed_loop,
            omega,
            bos,
            set,
        })
    }

    /// The same regulator with row capacity `R2` for its `O_inf` (see
    /// [`MoaSet::with_capacity`]).
    ///
    /// Errors: [`Error::CapacityExceeded`] if the set has more than `R2`
    /// rows.
    pub fn with_capacity<const R2: usize>(&self) -> Result<MoaRegulator<R2>> {
        Ok(MoaRegulator {
            k: self.k,
            closed_loop: self.closed_loop,
            omega: self.omega,
            bos: self.bos,
            set: self.set.with_capacity()?,
        })
    }

    /// One control tick: `u_k = -K x_k` for the state
    /// `x_k = (x_g, xdot_g, y_g, ydot_g)` about the desired gCoM, the
    /// admissibility of `x_k` (membership in `O_inf`) and its margin.
    /// No internal state is kept; allocation-free, `O(R)`.
    ///
    /// Errors: non-finite state (or an overflowing product).
    pub fn step(&mut self, state: &Vector4<f64>) -> Result<MoaRegulatorOutput> {
        crate::error::finite_vec("state", state)?;
        let zmp: Vec2 = -(self.k * state);
        crate::error::finite_vec("zmp (overflow)", &zmp)?;
        let margin = self.set.margin(state)?;
        let saturated = !self.bos.contains(&zmp);
        let zmp_limited = if saturated {
            self.bos.project(&zmp)
        } else {
            zmp
        };
        Ok(MoaRegulatorOutput {
            zmp,
            zmp_limited,
            saturated,
            admissible: margin >= 0.0,
            margin,
        })
    }

    /// Whether `state` lies in `O_inf`. Errors: non-finite state.
    pub fn is_admissible(&self, state: &Vector4<f64>) -> Result<bool> {
        self.set.contains(state)
    }

    /// The margin `min_i (a_i - S_i x)` of `state` (m). Errors: non-finite state.
    pub fn margin(&self, state: &Vector4<f64>) -> Result<f64> {
        self.set.margin(state)
    }

    /// The precomputed set `O_inf = {x : S x <= a}`.
    #[must_use]
    pub fn set(&self) -> &MoaSet<4, R> {
        &self.set
    }

    /// The 2x4 feedback matrix `K`.
    #[must_use]
    pub fn gain_matrix(&self) -> &SMatrix<f64, 2, 4> {
        &self.k
    }

    /// The discrete closed-loop matrix `dA = A_k - B_k K` of (5.81).
    #[must_use]
    pub fn closed_loop(&self) -> &Matrix4<f64> {
        &self.closed_loop
    }

    /// `omega = sqrt(g / z_g)` (1/s).
    #[must_use]
    pub fn omega(&self) -> f64 {
        self.omega
    }
}

/// Settings of [`VerticalForceLaw`] (5.80).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct VerticalForceSettings {
    /// Total mass `m` (kg). Default 7 kg, about the HOAP-2 (its data in
    /// section A.1 are not part of this chapter).
    pub mass: f64,
    /// Position gain `k_pv` (N/m), `> 0`.
    pub k_pv: f64,
    /// Velocity gain `k_dv` (N s/m), `> 0`.
    pub k_dv: f64,
    /// Gravity `g` (m/s^2).
    pub gravity: f64,
}

impl Default for VerticalForceSettings {
    /// `m = 7 kg` and gains for a critically damped height error with
    /// natural frequency 10 rad/s (`k_pv = 100 m`, `k_dv = 20 m`); the
    /// chapter gives no values.
    fn default() -> Self {
        Self {
            mass: 7.0,
            k_pv: 700.0,
            k_dv: 140.0,
            gravity: GRAVITY,
        }
    }
}

/// Output of [`VerticalForceLaw::force`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct VerticalForceOutput {
    /// The vertical reaction-force reference `f_rz^ref` (N), `>= 0`.
    pub force: f64,
    /// The value of (5.80) before clamping to `>= 0` (N).
    pub force_unlimited: f64,
    /// True if (5.80) asked for a pulling force and was clamped to 0 (the
    /// ground can only push).
    pub saturated: bool,
}

/// The vertical CoM tracking law (5.80):
/// `f_rz^ref = m (zdd_g + g) + k_pv (z_g^des - z_g) + k_dv (zdot_g^des - zdot_g)`,
/// with `zdd_g` the planned (desired) vertical acceleration as feedforward.
/// With `m zdd = f - m g` the height error `e = z - z^des` obeys
/// `m e'' + k_dv e' + k_pv e = 0`, stable for `k_pv, k_dv > 0`.
///
/// ```
/// use balance_core::stabilizer::moa_regulator::{VerticalForceLaw, VerticalForceSettings};
/// let law = VerticalForceLaw::new(&VerticalForceSettings::default()).unwrap();
/// let f = law.force(0.279, 0.0, 0.279, 0.0, 0.0).unwrap();
/// assert!((f.force - 7.0 * 9.81).abs() < 1e-12);
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct VerticalForceLaw {
    s: VerticalForceSettings,
}

impl VerticalForceLaw {
    /// Validates the settings. Errors: `mass`, `k_pv`, `k_dv`, `gravity`
    /// not finite and positive.
    pub fn new(settings: &VerticalForceSettings) -> Result<Self> {
        crate::error::positive("mass", settings.mass)?;
        crate::error::positive("k_pv", settings.k_pv)?;
        crate::error::positive("k_dv", settings.k_dv)?;
        crate::error::positive("gravity", settings.gravity)?;
        Ok(Self { s: *settings })
    }

    /// (5.80) for the measured height `z` (m) and rate `zdot` (m/s), and
    /// the desired `z_des`, `zdot_des`, `zdd_des` (m, m/s, m/s^2).
    ///
    /// Errors: any non-finite input.
    pub fn force(
        &self,
        z: f64,
        zdot: f64,
        z_des: f64,
        zdot_des: f64,
        zdd_des: f64,
    ) -> Result<VerticalForceOutput> {
        check_finite!(z, zdot, z_des, zdot_des, zdd_des);
        let f = self.s.mass * (zdd_des + self.s.gravity)
            + self.s.k_pv * (z_des - z)
            + self.s.k_dv * (zdot_des - zdot);
        if !f.is_finite() {
            return Err(Error::NonFinite {
                name: "f_rz (overflow)",
            });
        }
        Ok(VerticalForceOutput {
            force: f.max(0.0),
            force_unlimited: f,
            saturated: f < 0.0,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math::linear::{lip_regulator_gains, real_pole};
    use crate::test_support::{invalid, non_finite};

    /// `[k_p, k_d]` of 5.4.3 for the poles `omega (q1, q2)`.
    fn lip_gains(omega: f64, q1: f64, q2: f64) -> [f64; 2] {
        lip_regulator_gains(omega, &[real_pole(q1), real_pole(q2)]).unwrap()
    }
    use proptest::prelude::*;

    fn reg() -> MoaRegulator<128> {
        MoaRegulator::new(&MoaRegulatorSettings::default()).unwrap()
    }

    #[test]
    fn default_settings_are_hoap2() {
        let s = MoaRegulatorSettings::default();
        assert_eq!(
            s.bos,
            ConvexPolygon::rectangle(-0.040, 0.058, -0.0315, 0.0315).unwrap()
        );
        let r = reg();
        assert!((r.omega() - 5.9297).abs() < 1e-4);
        // ERRATA: K is the 2x4 block, not diag(k_px, k_dx, k_py, k_dy).
        let k = r.gain_matrix();
        assert_eq!(
            (k[(0, 0)], k[(0, 2)], k[(1, 1)], k[(1, 2)]),
            (-7.0, 0.0, 0.0, -7.0)
        );
        let [kp, kd] = lip_gains(r.omega(), -2.0, -3.0);
        assert_eq!((k[(0, 0)], k[(0, 1)]), (kp, kd));
        assert_eq!(r.set().len(), 72);
    }

    #[test]
    fn equilibrium_is_admissible_with_the_narrowest_bos_margin() {
        let mut r = reg();
        let out = r.step(&Vector4::zeros()).unwrap();
        assert_eq!(out.zmp, Vec2::zeros());
        assert!(out.admissible && !out.saturated);
        assert!((out.margin - 0.0315).abs() < 1e-15);
    }

    #[test]
    fn admissible_states_stay_admissible_and_unsaturated() {
        // O_inf is positively invariant: along the closed loop every state
        // stays inside and the ZMP never needs the limiter.
        let mut r = reg();
        let d = Vector4::new(0.3, 1.0, -0.2, -0.7);
        let x0 = d * r.set().ray_extent(&d).unwrap() * 0.999;
        let da = *r.closed_loop();
        let mut x = x0;
        for _ in 0..2000 {
            let out = r.step(&x).unwrap();
            assert!(out.admissible && !out.saturated, "{out:?}");
            x = da * x;
        }
        assert!(x.amax() < 1e-9);
    }

    #[test]
    fn inadmissible_state_is_flagged_and_later_saturates() {
        let mut r = reg();
        let d = Vector4::new(0.3, 1.0, -0.2, -0.7);
        let x0 = d * r.set().ray_extent(&d).unwrap() * 1.02;
        let first = r.step(&x0).unwrap();
        assert!(!first.admissible && first.margin < 0.0);
        let da = *r.closed_loop();
        let mut x = x0;
        let mut saturated = false;
        for _ in 0..2000 {
            saturated |= r.step(&x).unwrap().saturated;
            x = da * x;
        }
        assert!(
            saturated,
            "a state outside O_inf must leave the BoS at some step"
        );
    }

    #[test]
    fn invalid_settings_are_errors() {
        let s = MoaRegulatorSettings::default();
        let bad_dt = MoaRegulatorSettings { dt: 0.0, ..s };
        assert_eq!(invalid(MoaRegulator::<128>::new(&bad_dt)), "dt");
        let nan = MoaRegulatorSettings {
            k_dx: f64::NAN,
            ..s
        };
        assert_eq!(non_finite(MoaRegulator::<128>::new(&nan)), "k_dx");
        // Poles omega (0.5, -2): unstable closed loop.
        let [kp, kd] = lip_gains(5.9297, 0.5, -2.0);
        let unstable = MoaRegulatorSettings {
            k_px: kp,
            k_dx: kd,
            ..s
        };
        assert_eq!(
            invalid(MoaRegulator::<128>::new(&unstable)),
            "closed loop dA"
        );
        assert!(matches!(
            MoaRegulator::<16>::new(&s),
            Err(Error::CapacityExceeded { capacity: 16, .. })
        ));
    }

    #[test]
    fn best_regulator_gains_give_a_strip() {
        let w = crate::math::float::sqrt(GRAVITY / 0.279);
        let [kp, kd] = lip_gains(w, -1.0, -2.0);
        let s = MoaRegulatorSettings {
            k_px: kp,
            k_dx: kd,
            k_py: kp,
            k_dy: kd,
            ..MoaRegulatorSettings::default()
        };
        let mut r = MoaRegulator::<16>::new(&s).unwrap();
        assert_eq!(r.set().len(), 4);
        // Far away but with x_ex = y_ex = 0: admissible (u = 0).
        let out = r.step(&Vector4::new(1.0, -w, -2.0, 2.0 * w)).unwrap();
        assert!(out.admissible && out.zmp.amax() < 1e-12);
    }

    #[test]
    fn vertical_law_5_80_tracks_height() {
        let s = VerticalForceSettings::default();
        let law = VerticalForceLaw::new(&s).unwrap();
        // Below the target: more than weight; above and falling fast: clamped.
        assert!(law.force(0.27, 0.0, 0.279, 0.0, 0.0).unwrap().force > s.mass * s.gravity);
        let pull = law.force(0.5, 1.0, 0.279, 0.0, 0.0).unwrap();
        assert!(pull.saturated && pull.force == 0.0 && pull.force_unlimited < 0.0);
        // Closed loop m zdd = f - m g converges to z_des.
        let (mut z, mut zd) = (0.25, 0.0);
        let dt = 1e-4;
        for _ in 0..20_000 {
            let f = law.force(z, zd, 0.279, 0.0, 0.0).unwrap().force;
            zd += dt * (f / s.mass - s.gravity);
            z += dt * zd;
        }
        assert!((z - 0.279).abs() < 1e-6 && zd.abs() < 1e-5);
        assert!(VerticalForceLaw::new(&VerticalForceSettings { k_dv: 0.0, ..s }).is_err());
        assert!(law.force(f64::NAN, 0.0, 0.279, 0.0, 0.0).is_err());
    }

    proptest! {
        #[test]
        fn step_never_panics(x in prop::array::uniform4(prop::num::f64::ANY)) {
            // Best-regulator gains (poles omega (-1, -2)): a 4-row strip,
            // cheap to build for every case.
            let w = crate::math::float::sqrt(GRAVITY / 0.279);
            let [kp, kd] = lip_gains(w, -1.0, -2.0);
            let mut r = MoaRegulator::<16>::new(&MoaRegulatorSettings {
                k_px: kp, k_dx: kd, k_py: kp, k_dy: kd,
                ..MoaRegulatorSettings::default()
            }).unwrap();
            let x = Vector4::from(x);
            match r.step(&x) {
                Ok(out) => {
                    prop_assert!(x.iter().all(|v| v.is_finite()));
                    prop_assert!(!out.margin.is_nan());
                    prop_assert_eq!(out.admissible, out.margin >= 0.0);
                }
                Err(e) => {
                    let non_finite = matches!(e, Error::NonFinite { .. });
                    prop_assert!(non_finite, "unexpected error {:?}", e);
                }
            }
            let _ = r.is_admissible(&x);
        }

        #[test]
        fn vertical_force_never_panics(v in prop::array::uniform5(prop::num::f64::ANY)) {
            let law = VerticalForceLaw::new(&VerticalForceSettings::default()).unwrap();
            if let Ok(out) = law.force(v[0], v[1], v[2], v[3], v[4]) {
                prop_assert!(out.force >= 0.0 && out.force.is_finite());
            }
        }
    }
}
