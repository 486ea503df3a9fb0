//! DCM / VRP / eCMP stabilizer in 3D, eqs. (5.63)-(5.79).
//!
//! With the DCM `r_X = r_C + rdot_C/omega_X` (5.63) and the VRP
//! `r_vrp = r_ecmp + z_vrp e_z` (5.71), the DCM obeys
//! `rdot_X = omega_X (r_X - r_vrp)` (5.72). The stabilizer prescribes the
//! DCM error dynamics
//!
//! `rdot_X^ref = rdot_X^des - k_x (r_X - r_X^des)` (5.76),
//!
//! realizes them with the reference VRP `r_vrp^ref = r_X - rdot_X^ref/omega_X`
//! (5.77) and outputs the reference (shifted) GRF at the CoM
//!
//! `f_C^ref = M omega_X^2 (r_C - r_vrp^ref) + M g e_z
//!          = M omega_X (rdot_X^ref - rdot_C) + M g e_z` (5.79).
//!
//! Frames and units: world frame, `z` up, positions in m, velocities in m/s,
//! forces in N (the reaction acting on the robot at the CoM, so a robot at
//! rest needs `f_C = M g e_z`); `omega_X = sqrt(g/z_vrp)` in 1/s is fixed
//! at construction. The time-varying `omega_X(t)` of section 5.6.4 (\[55\])
//! is not implemented.

use crate::error::{check_finite, finite, positive};
use crate::{GRAVITY, Result, Vec3};

use super::LipConstants;
use nalgebra::{Matrix3, SMatrix};

/// Settings of the [`Dcm`] stabilizer (5.76)-(5.79).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DcmSettings {
    /// DCM feedback gain `k_x` of (5.76), 1/s (> 0: the error dynamics are
    /// then asymptotically stable).
    pub k_x: f64,
    /// Average CoM height `z_vrp` that defines `omega_X = sqrt(g/z_vrp)`
    /// (5.70), m (> 0).
    pub z_vrp: f64,
    /// Total mass `M` of the robot, kg (> 0).
    pub mass: f64,
    /// Gravity acceleration `g`, m/s^2 (> 0).
    pub g: f64,
}

impl Default for DcmSettings {
    /// `z_vrp = 0.279 m` (data set (5.17)), `M = 7 kg` (HOAP-2-like),
    /// `g = 9.81`; `k_x = 5 1/s` is not given by the chapter.
    fn default() -> Self {
        Self {
            k_x: 5.0,
            z_vrp: 0.279,
            mass: 7.0,
            g: GRAVITY,
        }
    }
}

/// Output of one step of [`Dcm`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DcmOutput {
    /// The measured DCM `r_X` (5.63), m.
    pub r_x: Vec3,
    /// The reference DCM velocity `rdot_X^ref` (5.76), m/s.
    pub rdot_x_ref: Vec3,
    /// The reference VRP `r_vrp^ref` (5.77), m.
    pub r_vrp_ref: Vec3,
    /// The reference eCMP `r_ecmp^ref = r_vrp^ref - z_vrp e_z` (5.71), m.
    pub r_ecmp_ref: Vec3,
    /// The reference GRF shifted to the CoM, `f_C^ref` (5.79), N.
    pub f_c_ref: Vec3,
}

/// The DCM stabilizer of section 5.6.3 (Fig. 5.15).
///
/// ```
/// use balance_core::{stabilizer::dcm::{Dcm, DcmSettings}, Vec3};
/// let mut s = Dcm::new(DcmSettings::default()).unwrap();
/// let r = Vec3::new(0.0, 0.0, 0.279);
/// // At rest on the desired DCM: the VRP is the DCM and f_C = M g e_z.
/// let out = s.step(&r, &Vec3::zeros(), &r, &Vec3::zeros()).unwrap();
/// assert!((out.f_c_ref - Vec3::new(0.0, 0.0, 7.0 * 9.81)).norm() < 1e-12);
/// assert!((out.r_ecmp_ref - Vec3::zeros()).norm() < 1e-12);
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Dcm {
    settings: DcmSettings,
    lip: LipConstants,
}

impl Dcm {
    /// Validates the settings (`k_x > 0`, `z_vrp > 0`, `M > 0`, `g > 0`, all
    /// finite) and precomputes `omega_X = sqrt(g/z_vrp)`.
    pub fn new(settings: DcmSettings) -> Result<Self> {
        positive("k_x", settings.k_x)?;
        let lip = LipConstants::new("z_vrp", settings.z_vrp, settings.mass, settings.g)?;
        Ok(Self { settings, lip })
    }

    /// The validated settings.
    #[must_use]
    pub fn settings(&self) -> &DcmSettings {
        &self.settings
    }

    /// `omega_X = sqrt(g/z_vrp)`, 1/s.
    #[must_use]
    pub fn omega(&self) -> f64 {
        self.lip.omega
    }

    /// One step from the CoM state `(r_C, rdot_C)` and the desired DCM
    /// `(r_X^des, rdot_X^des)`: (5.63), (5.76), (5.77), (5.71), (5.79).
    /// Errors: non-finite input, or an output that overflows.
    pub fn step(
        &mut self,
        r_c: &Vec3,
        rdot_c: &Vec3,
        r_x_des: &Vec3,
        rdot_x_des: &Vec3,
    ) -> Result<DcmOutput> {
        check_finite!(r_c, rdot_c);
        let r_x = r_c + rdot_c * self.lip.inv_omega;
        self.finish(r_c, r_x, r_x_des, rdot_x_des)
    }

    /// One step from the CoM position and the measured DCM `r_X` (the CoM
    /// velocity is then `rdot_C = -omega_X (r_C - r_X)`, (5.64)).
    pub fn step_from_dcm(
        &mut self,
        r_c: &Vec3,
        r_x: &Vec3,
        r_x_des: &Vec3,
        rdot_x_des: &Vec3,
    ) -> Result<DcmOutput> {
        check_finite!(r_c, r_x);
        self.finish(r_c, *r_x, r_x_des, rdot_x_des)
    }

    fn finish(
        &self,
        r_c: &Vec3,
        r_x: Vec3,
        r_x_des: &Vec3,
        rdot_x_des: &Vec3,
    ) -> Result<DcmOutput> {
        check_finite!(r_x_des, rdot_x_des, r_x);
        let rdot_x_ref = rdot_x_des - (r_x - r_x_des) * self.settings.k_x; // (5.76)
        let r_vrp_ref = r_x - rdot_x_ref * self.lip.inv_omega; // (5.77)
        let mut r_ecmp_ref = r_vrp_ref; // (5.71)
        r_ecmp_ref.z -= self.settings.z_vrp;
        let mut f_c_ref = (r_c - r_vrp_ref) * self.lip.m_w2; // (5.79), first form
        f_c_ref.z += self.lip.m_g;
        check_finite!(rdot_x_ref, r_vrp_ref, f_c_ref);
        Ok(DcmOutput {
            r_x,
            rdot_x_ref,
            r_vrp_ref,
            r_ecmp_ref,
            f_c_ref,
        })
    }
}

/// The closed-loop matrices `A`, `B` of (5.78) for the state
/// `x = [r_C; r_X]` and input `u = [r_X^des; rdot_X^des]` (6x6 each):
///
/// `A = [[-omega_X E, omega_X E], [0, -k_x E]]`,
/// `B = [[0, 0], [k_x E, E]]`.
///
/// The chapter prints the lower-left block of `B` as `-k_x E`; inserting
/// (5.76)/(5.77) into (5.75) gives `rdot_X = rdot_X^des - k_x r_X + k_x
/// r_X^des`, i.e. `+k_x E`, the only sign for which the equilibrium is
/// `r_X = r_C = r_X^des`. Any finite `k_x` is accepted here (for analysis);
/// `A` is Hurwitz iff `k_x > 0`. Errors: `omega_x <= 0` or non-finite input.
pub fn closed_loop_matrices(
    omega_x: f64,
    k_x: f64,
) -> Result<(SMatrix<f64, 6, 6>, SMatrix<f64, 6, 6>)> {
    positive("omega_x", omega_x)?;
    finite("k_x", k_x)?;
    let e = Matrix3::<f64>::identity();
    let mut a = SMatrix::<f64, 6, 6>::zeros();
    let mut b = SMatrix::<f64, 6, 6>::zeros();
    a.fixed_view_mut::<3, 3>(0, 0).copy_from(&(e * -omega_x));
    a.fixed_view_mut::<3, 3>(0, 3).copy_from(&(e * omega_x));
    a.fixed_view_mut::<3, 3>(3, 3).copy_from(&(e * -k_x));
    b.fixed_view_mut::<3, 3>(3, 0).copy_from(&(e * k_x));
    b.fixed_view_mut::<3, 3>(3, 3).copy_from(&e);
    Ok((a, b))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Error;
    use crate::test_support::invalid;
    use crate::test_support::rk4;
    use proptest::prelude::*;
    use std::vec::Vec;

    const M: f64 = 7.0;

    fn v3(s: &[f64], i: usize) -> Vec3 {
        Vec3::new(s[i], s[i + 1], s[i + 2])
    }

    /// Point mass `M rdd_C = f + f_ext(t) - M g e_z`, state `[r_C, rdot_C]`,
    /// the applied force `f = f_C^ref + disturbance(t)` from a controller with
    /// the given settings. Returns the DCM error `r_X - r_X^des` (true DCM,
    /// true omega) over time, sampled every `h`.
    fn simulate(
        settings: DcmSettings,
        mass: f64,
        disturbance: impl Fn(f64) -> Vec3,
        t_end: f64,
        h: f64,
    ) -> Vec<(f64, Vec3)> {
        let mut dcm = Dcm::new(settings).unwrap();
        let w = dcm.omega();
        let des = Vec3::new(0.01, -0.005, 0.279);
        let mut x = [0.03, 0.02, 0.26, 0.05, -0.04, 0.02];
        let mut t = 0.0;
        let mut out = Vec::new();
        let n = (t_end / h).round() as usize;
        for _ in 0..n {
            let t0 = t;
            let mut f = |s: &[f64; 6]| {
                // Time of the stage is not needed for a constant disturbance;
                // time-varying ones use the step's start time (ZOH).
                let o = dcm
                    .step(&v3(s, 0), &v3(s, 3), &des, &Vec3::zeros())
                    .unwrap();
                let a = (o.f_c_ref + disturbance(t0)) / mass - Vec3::new(0.0, 0.0, 9.81);
                [s[3], s[4], s[5], a.x, a.y, a.z]
            };
            x = rk4(x, h, &mut f);
            t += h;
            out.push((t, v3(&x, 0) + v3(&x, 3) / w - des));
        }
        out
    }

    #[test]
    fn a_is_hurwitz_iff_k_x_positive() {
        let w = (9.81_f64 / 0.279).sqrt();
        for k in [0.1, 1.0, 5.0, 50.0] {
            let (a, _) = closed_loop_matrices(w, k).unwrap();
            let ev = a.complex_eigenvalues();
            assert!(ev.iter().all(|c| c.re < 0.0 && c.im.abs() < 1e-9));
            let n_w = ev.iter().filter(|c| (c.re + w).abs() < 1e-6).count();
            let n_k = ev.iter().filter(|c| (c.re + k).abs() < 1e-6).count();
            assert_eq!((n_w, n_k), (3, 3), "k={k}: {ev:?}");
        }
        for k in [0.0, -1.0] {
            let (a, _) = closed_loop_matrices(w, k).unwrap();
            let max_re = a
                .complex_eigenvalues()
                .iter()
                .map(|c| c.re)
                .fold(f64::MIN, f64::max);
            assert!(max_re >= -1e-12, "k={k}: {max_re}");
            assert_eq!(
                invalid(Dcm::new(DcmSettings {
                    k_x: k,
                    ..Default::default()
                })),
                "k_x"
            );
        }
    }

    #[test]
    fn b_sign_gives_equilibrium_at_desired_dcm() {
        let (a, b) = closed_loop_matrices(5.93, 4.0).unwrap();
        let mut u = nalgebra::SVector::<f64, 6>::zeros();
        u[0] = 0.1;
        u[1] = -0.2;
        u[2] = 0.3;
        let x = -(a.try_inverse().unwrap() * b * u);
        for i in 0..3 {
            assert!((x[i] - u[i]).abs() < 1e-12 && (x[i + 3] - u[i]).abs() < 1e-12);
        }
        // The printed -k_x E would give the mirror image -r_X^des.
        let mut b_text = b;
        b_text.fixed_view_mut::<3, 3>(3, 0).scale_mut(-1.0);
        let x_text = -(a.try_inverse().unwrap() * b_text * u);
        assert!((x_text[3] + u[0]).abs() < 1e-12);
    }

    #[test]
    fn closed_loop_matrices_match_step() {
        // d/dt [r_C; r_X] under (5.75) with u = r_vrp^ref from step equals A x + B u.
        let mut s = Dcm::new(DcmSettings::default()).unwrap();
        let w = s.omega();
        let (a, b) = closed_loop_matrices(w, 5.0).unwrap();
        let rc = Vec3::new(0.01, 0.02, 0.27);
        let rx = Vec3::new(0.03, -0.01, 0.29);
        let (xd, xdd) = (Vec3::new(0.0, 0.01, 0.28), Vec3::new(0.1, 0.0, -0.05));
        let o = s.step_from_dcm(&rc, &rx, &xd, &xdd).unwrap();
        let rc_dot = (rx - rc) * w;
        let rx_dot = (rx - o.r_vrp_ref) * w;
        let x = nalgebra::SVector::<f64, 6>::from_iterator(rc.iter().chain(rx.iter()).copied());
        let u = nalgebra::SVector::<f64, 6>::from_iterator(xd.iter().chain(xdd.iter()).copied());
        let xdot = a * x + b * u;
        for i in 0..3 {
            assert!((xdot[i] - rc_dot[i]).abs() < 1e-12);
            assert!((xdot[i + 3] - rx_dot[i]).abs() < 1e-12);
        }
    }

    proptest! {
        #[test]
        fn both_forms_of_5_79_agree(
            c in proptest::array::uniform3(-1.0f64..1.0),
            v in proptest::array::uniform3(-2.0f64..2.0),
            d in proptest::array::uniform3(-1.0f64..1.0),
            dd in proptest::array::uniform3(-2.0f64..2.0),
            k in 0.1f64..50.0,
        ) {
            let mut s = Dcm::new(DcmSettings { k_x: k, ..Default::default() }).unwrap();
            let (c, v, d, dd) = (Vec3::from(c), Vec3::from(v), Vec3::from(d), Vec3::from(dd));
            let o = s.step(&c, &v, &d, &dd).unwrap();
            let w = s.omega();
            let second = (o.rdot_x_ref - v) * (M * w) + Vec3::new(0.0, 0.0, M * 9.81);
            prop_assert!((o.f_c_ref - second).norm() < 1e-9 * (1.0 + second.norm()));
            // eCMP and VRP differ by z_vrp e_z (5.71); DCM is (5.63).
            prop_assert!((o.r_vrp_ref - o.r_ecmp_ref - Vec3::new(0.0, 0.0, 0.279)).norm() < 1e-12);
            prop_assert!((o.r_x - (c + v / w)).norm() < 1e-12);
        }

        #[test]
        fn steps_never_panic(a in proptest::array::uniform3(proptest::num::f64::ANY),
                             b in proptest::array::uniform3(proptest::num::f64::ANY),
                             c in proptest::array::uniform3(proptest::num::f64::ANY)) {
            let mut s = Dcm::new(DcmSettings::default()).unwrap();
            let (a, b, c) = (Vec3::from(a), Vec3::from(b), Vec3::from(c));
            for o in [s.step(&a, &b, &c, &a), s.step_from_dcm(&a, &b, &c, &b)].into_iter().flatten() {
                prop_assert!(o.f_c_ref.iter().all(|x| x.is_finite()));
            }
        }

        #[test]
        fn invalid_settings_rejected(k in proptest::num::f64::ANY, z in proptest::num::f64::ANY,
                                     m in proptest::num::f64::ANY) {
            let r = Dcm::new(DcmSettings { k_x: k, z_vrp: z, mass: m, g: 9.81 });
            let ok = k.is_finite() && k > 0.0 && z.is_finite() && z > 0.0
                && m.is_finite() && m > 0.0;
            if !ok {
                let typed = matches!(r, Err(Error::InvalidSetting { .. } | Error::NonFinite { .. }));
                prop_assert!(typed);
            }
        }
    }

    #[test]
    fn nominal_dcm_error_decays_at_k_x() {
        let k = 5.0;
        let log = simulate(DcmSettings::default(), M, |_| Vec3::zeros(), 1.0, 1e-3);
        let e0 = log[0].1;
        let (t, e) = log[499];
        for i in 0..3 {
            let rate = (e[i] / e0[i]).ln() / (t - log[0].0);
            assert!((rate + k).abs() < 1e-6, "axis {i}: rate {rate}");
        }
        assert!(log.last().unwrap().1.norm() < 0.01 * e0.norm());
    }

    #[test]
    fn constant_external_force_gives_predicted_offset() {
        let f_ext = Vec3::new(5.0, -3.0, 2.0);
        let s = DcmSettings::default();
        let w = (9.81_f64 / 0.279).sqrt();
        let log = simulate(s, M, |_| f_ext, 4.0, 1e-3);
        // edot = -k_x e + f_ext/(M omega)  =>  e_inf = f_ext/(M omega k_x).
        let predicted = f_ext / (M * w * s.k_x);
        let e_end = log.last().unwrap().1;
        assert!(
            (e_end - predicted).norm() < 1e-6,
            "{e_end:?} vs {predicted:?}"
        );
        let sup = log.iter().map(|(_, e)| e.norm()).fold(0.0, f64::max);
        assert!(sup < 0.1, "bounded: {sup}");
    }

    #[test]
    fn bounded_time_varying_force_error_gives_bounded_dcm_error() {
        // Applied force = reference + bounded error (a CoM tracking error
        // of the task-space controller), |d_i| <= d_max, frequency nu.
        let (d_max, nu) = (4.0, 3.0);
        let s = DcmSettings::default();
        let w = (9.81_f64 / 0.279).sqrt();
        let dist = |t: f64| Vec3::new((nu * t).sin(), (nu * t).cos(), -(nu * t).sin()) * d_max;
        let log = simulate(s, M, dist, 6.0, 1e-3);
        let e0 = log[0].1;
        let bound_ss = d_max / (M * w * s.k_x);
        for (t, e) in &log {
            for i in 0..3 {
                let bound = e0[i].abs() * (-s.k_x * (t - 1e-3)).exp() + bound_ss + 1e-6;
                assert!(e[i].abs() <= bound, "t={t} axis {i}: {} > {bound}", e[i]);
            }
        }
        // The steady amplitude is the first-order filter's d_max/(M omega sqrt(k^2+nu^2)).
        let amp = log
            .iter()
            .filter(|(t, _)| *t > 3.0)
            .map(|(_, e)| e.x.abs())
            .fold(0.0, f64::max);
        let expected = d_max / (M * w * (s.k_x * s.k_x + nu * nu).sqrt());
        assert!(
            (amp - expected).abs() < 0.02 * expected,
            "{amp} vs {expected}"
        );
    }

    #[test]
    fn mass_error_twenty_percent_gives_predicted_vertical_offset() {
        let w = (9.81_f64 / 0.279).sqrt();
        for rho in [0.8, 1.2] {
            let s = DcmSettings {
                mass: rho * M,
                ..Default::default()
            };
            let log = simulate(s, M, |_| Vec3::zeros(), 5.0, 1e-3);
            let e = log.last().unwrap().1;
            // Horizontal: converges to zero; vertical: gravity mismatch
            // (rho - 1) M g acts as a constant force, e_z = (rho-1) g/(rho omega k_x).
            assert!(e.x.abs() < 1e-6 && e.y.abs() < 1e-6, "rho={rho}: {e:?}");
            let ez = (rho - 1.0) * 9.81 / (rho * w * s.k_x);
            assert!((e.z - ez).abs() < 1e-6, "rho={rho}: {} vs {ez}", e.z);
            let sup = log.iter().map(|(_, e)| e.norm()).fold(0.0, f64::max);
            assert!(sup < 0.1);
        }
    }

    /// Per axis with a first-order lag `T_p fdot = f^ref - f` on the applied
    /// force: `T_p s^3 + s^2 + (k_x + omega) s + omega k_x = 0`, which by
    /// Routh-Hurwitz is stable iff `T_p < 1/k_x + 1/omega`.
    fn simulate_lag(t_p: f64, t_end: f64) -> f64 {
        let s = DcmSettings::default();
        let mut dcm = Dcm::new(s).unwrap();
        let w = dcm.omega();
        let des = Vec3::new(0.0, 0.0, 0.279);
        // state: r_C (3), rdot_C (3), applied force (3)
        let mut x = [0.02, -0.01, 0.27, 0.0, 0.0, 0.0, 0.0, 0.0, M * 9.81];
        let mut f = |st: &[f64; 9]| {
            let o = dcm
                .step(&v3(st, 0), &v3(st, 3), &des, &Vec3::zeros())
                .unwrap();
            let fa = v3(st, 6);
            let a = fa / M - Vec3::new(0.0, 0.0, 9.81);
            let fd = (o.f_c_ref - fa) / t_p;
            [st[3], st[4], st[5], a.x, a.y, a.z, fd.x, fd.y, fd.z]
        };
        let h = 2e-4;
        let mut sup: f64 = 0.0;
        for _ in 0..(t_end / h) as usize {
            x = rk4(x, h, &mut f);
            let e = v3(&x, 0) + v3(&x, 3) / w - des;
            sup = sup.max(e.norm());
            if !sup.is_finite() || sup > 10.0 {
                return f64::INFINITY;
            }
        }
        (v3(&x, 0) + v3(&x, 3) / w - des).norm()
    }

    #[test]
    fn grf_lag_tolerated_below_routh_bound() {
        let w = (9.81_f64 / 0.279).sqrt();
        let k = DcmSettings::default().k_x;
        let t_max = 1.0 / k + 1.0 / w; // 0.369 s
        // The numerical spectrum agrees with the Routh bound.
        for (t_p, stable) in [
            (0.02, true),
            (0.5 * t_max, true),
            (0.9 * t_max, true),
            (1.1 * t_max, false),
        ] {
            #[rustfmt::skip]
            let a = nalgebra::Matrix3::new(
                0.0, 1.0, 0.0,
                0.0, 0.0, 1.0,
                -w * k / t_p, -(k + w) / t_p, -1.0 / t_p,
            );
            let st = a.complex_eigenvalues().iter().all(|c| c.re < 0.0);
            assert_eq!(st, stable, "t_p={t_p}");
        }
        // Initial DCM error is about 0.02 m.
        assert!(simulate_lag(0.02, 5.0) < 1e-6);
        assert!(simulate_lag(0.5 * t_max, 20.0) < 1e-4);
        assert!(simulate_lag(1.1 * t_max, 60.0) > 1.0);
    }
}
