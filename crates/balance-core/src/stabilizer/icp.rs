//! ICP (capture point) stabilizer, eqs. (5.49)-(5.57), with its analysis:
//! the closed loop (5.53) and the closed loop under a first-order GRF/CoP
//! lag (5.54).
//!
//! The law (5.51)/(5.52) places the CoP so that the xCoM/ICP, obeying
//! `xdot_ex = omega (x_ex - x_p)` (5.8)/(5.56), would reach the desired CP
//! `x_ex^des` after the time span `dT` if the CoP were held:
//!
//! `u = 1/(1-b) x_ex^des - b/(1-b) x_ex`, `b = exp(omega dT)` (5.52),
//!
//! equivalently `u = x_ex + (x_ex - x_ex^des)/(b - 1)`. For `dT > 0`,
//! `b > 1`, so the stabilizing feedback gain on `x_ex` is `b/(b-1) > 0`
//! (the text's "`b/(1-b) > 0`" has the sign wrong; see `docs/errata.md`).
//! `b` and both coefficients are computed once at construction, so a step is
//! a few multiply-adds plus the BoS limiter of Fig. 5.12.
//!
//! Units: positions in m (ground frame, the plane of the BoS), `omega` in
//! 1/s, times in s.

use crate::error::{check_finite, finite, finite_vec, ordered, positive};
use crate::math::ConvexPolygon;
use crate::math::float::{exp, ln, sqrt};
use crate::{Error, GRAVITY, Result, Vec2};
use nalgebra::{Matrix2, Matrix3};

/// The coefficients of (5.52) for a given `omega dT`, computed once.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Gains {
    /// `b = exp(omega dT)`.
    b: f64,
    /// `1/(1-b)`, the coefficient of `x_ex^des` (negative).
    k_des: f64,
    /// `b/(b-1) = -b/(1-b)`, the coefficient of `x_ex` (positive).
    k_fb: f64,
}

/// Validates `omega > 0`, `dT > 0` and returns `b = exp(omega dT)` with
/// `b - 1` bounded away from zero and `b` finite.
pub(crate) fn b_of(omega: f64, dt: f64) -> Result<f64> {
    positive("omega", omega)?;
    positive("dt", dt)?;
    let x = omega * dt;
    if !(x.is_finite() && x <= 700.0) {
        return Err(Error::InvalidSetting {
            name: "dt",
            reason: "omega * dt must be <= 700 (exp(omega dt) overflows)",
        });
    }
    let b = exp(x);
    if b - 1.0 <= 1e-12 {
        return Err(Error::InvalidSetting {
            name: "dt",
            reason: "omega * dt too small: exp(omega dt) - 1 must be > 1e-12",
        });
    }
    Ok(b)
}

impl Gains {
    fn new(omega: f64, dt: f64) -> Result<Self> {
        let b = b_of(omega, dt)?;
        Ok(Self {
            b,
            k_des: 1.0 / (1.0 - b),
            k_fb: b / (b - 1.0),
        })
    }
}

/// `omega = sqrt(g/z)` of the LIP, in 1/s (data set (5.17):
/// `z = 0.279 m`, `g = 9.81` give `5.9297 1/s`, not the printed 5.94).
fn default_omega() -> f64 {
    sqrt(GRAVITY / 0.279)
}

/// Settings of the 1D ICP stabilizer [`Icp1d`] (5.52).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Icp1dSettings {
    /// Natural angular frequency `omega = sqrt(g/z_g)` of the LIP, 1/s (> 0).
    pub omega: f64,
    /// Desired time span `dT` until the xCoM arrives at the desired CP, s
    /// (> 0; (5.51)).
    pub dt: f64,
    /// Rear BoS boundary (CoP lower limit), m.
    pub x_min: f64,
    /// Front BoS boundary (CoP upper limit), m (> `x_min`).
    pub x_max: f64,
}

impl Default for Icp1dSettings {
    /// Data set (5.17): `omega = sqrt(9.81/0.279)`, BoS `[-l_f, l_f]` with
    /// `l_f = 0.096 m` (5.2). `dT = 0.1 s` is not given by the chapter.
    fn default() -> Self {
        Self {
            omega: default_omega(),
            dt: 0.1,
            x_min: -0.096,
            x_max: 0.096,
        }
    }
}

/// Output of one step of [`Icp1d`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Icp1dOutput {
    /// The CoP reference after the BoS limiter, `x_p^ref` in `[x_min, x_max]`, m.
    pub x_p_ref: f64,
    /// The CoP demanded by (5.52) before the limiter, m.
    pub x_p_unlimited: f64,
    /// Whether the limiter changed the demand.
    pub saturated: bool,
}

/// 1D ICP stabilizer (5.51)/(5.52) with the BoS limiter of Fig. 5.12.
///
/// ```
/// use balance_core::stabilizer::icp::{Icp1d, Icp1dSettings};
/// let mut s = Icp1d::new(Icp1dSettings::default()).unwrap();
/// let out = s.step(0.01, 0.0).unwrap();
/// // u = x_ex + (x_ex - x_des)/(b - 1): beyond the xCoM, pushing it back.
/// assert!(out.x_p_ref > 0.01 && !out.saturated);
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Icp1d {
    settings: Icp1dSettings,
    gains: Gains,
}

impl Icp1d {
    /// Validates the settings (`omega > 0`, `dt > 0`, finite BoS with
    /// `x_min < x_max`) and precomputes `b = exp(omega dT)`.
    pub fn new(settings: Icp1dSettings) -> Result<Self> {
        let gains = Gains::new(settings.omega, settings.dt)?;
        ordered(
            ("x_min", settings.x_min),
            ("x_max", settings.x_max),
            ("x_max", "BoS interval must satisfy x_min < x_max"),
        )?;
        Ok(Self { settings, gains })
    }

    /// The validated settings.
    #[must_use]
    pub fn settings(&self) -> &Icp1dSettings {
        &self.settings
    }

    /// `b = exp(omega dT)` of (5.52).
    #[must_use]
    pub fn b(&self) -> f64 {
        self.gains.b
    }

    /// The feedback gain on `x_ex`, `b/(b-1) > 0` (`docs/errata.md` on (5.52)).
    #[must_use]
    pub fn feedback_gain(&self) -> f64 {
        self.gains.k_fb
    }

    /// One step of (5.52): from the measured xCoM/ICP `x_ex` (5.3) and the
    /// desired CP `x_ex_des` (m) to the CoP reference, clamped to the BoS.
    /// Errors: non-finite input, or a demand that overflows.
    pub fn step(&mut self, x_ex: f64, x_ex_des: f64) -> Result<Icp1dOutput> {
        check_finite!(x_ex, x_ex_des);
        let u = finite(
            "x_p_ref",
            self.gains.k_des * x_ex_des + self.gains.k_fb * x_ex,
        )?;
        let x_p_ref = u.clamp(self.settings.x_min, self.settings.x_max);
        Ok(Icp1dOutput {
            x_p_ref,
            x_p_unlimited: u,
            saturated: x_p_ref != u,
        })
    }

    /// Like [`Icp1d::step`] from the gCoM state: `x_ex = x_g + xdot_g/omega` (5.3).
    pub fn step_from_com(&mut self, x_g: f64, xdot_g: f64, x_ex_des: f64) -> Result<Icp1dOutput> {
        check_finite!(x_g, xdot_g);
        let x_ex = finite("x_ex", x_g + xdot_g / self.settings.omega)?;
        self.step(x_ex, x_ex_des)
    }
}

/// Settings of the 2D ICP stabilizer [`Icp2d`] (5.57).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Icp2dSettings {
    /// Natural angular frequency `omega = sqrt(g/z_g)` of the 3D LIP, 1/s (> 0).
    pub omega: f64,
    /// Desired time span `dT` until the ICP arrives at the desired CP, s (> 0).
    pub dt: f64,
    /// The base of support in the ground plane (frame of the CoP), m.
    pub bos: ConvexPolygon,
}

impl Default for Icp2dSettings {
    /// `omega` of data set (5.17), `dT = 0.1 s` (not from the chapter), and
    /// the HOAP-2 foot about the ankle, `x in [-40, 58] mm`,
    /// `y in [-31.5, 31.5] mm` (section 5.10.4).
    fn default() -> Self {
        Self {
            omega: default_omega(),
            dt: 0.1,
            bos: hoap2_foot(),
        }
    }
}

/// The HOAP-2 foot rectangle about the ankle (section 5.10.4), m.
///
/// Built from constants that form a valid rectangle (checked by the test
/// `default_bos_is_hoap2_foot`), so the `expect` cannot fire; it runs only
/// in `Default`, never per step.
#[allow(clippy::expect_used)]
pub(crate) fn hoap2_foot() -> ConvexPolygon {
    ConvexPolygon::rectangle(-0.040, 0.058, -0.0315, 0.0315).expect("constant rectangle is valid")
}

/// Output of one step of [`Icp2d`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Icp2dOutput {
    /// The CoP reference `r_p^ref` after projection onto the BoS, m.
    pub r_p_ref: Vec2,
    /// The CoP demanded by (5.57) before the projection, m.
    pub r_p_unlimited: Vec2,
    /// Whether the projection changed the demand (demand outside the BoS).
    pub saturated: bool,
}

/// 2D ICP stabilizer (5.57),
/// `r_p^ref = 1/(1-b) r_ex^des - b/(1-b) r_ex`, followed by the Euclidean
/// projection of `r_p^ref` onto the BoS polygon (the limiter of Fig. 5.12).
///
/// For a rectangular BoS the projection is a per-axis clamp, so the two
/// axes decouple into two [`Icp1d`] loops: every xCoM strictly inside the
/// BoS then converges to a desired CP inside it. For other polygons the
/// projection couples the axes and no such guarantee is claimed.
///
/// ```
/// use balance_core::{stabilizer::icp::{Icp2d, Icp2dSettings}, Vec2};
/// let mut s = Icp2d::new(Icp2dSettings::default()).unwrap();
/// let out = s.step(&Vec2::new(0.5, 0.0), &Vec2::zeros()).unwrap();
/// assert!(out.saturated && (out.r_p_ref.x - 0.058).abs() < 1e-12);
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Icp2d {
    settings: Icp2dSettings,
    gains: Gains,
}

impl Icp2d {
    /// Validates the settings (`omega > 0`, `dt > 0`; the polygon is valid
    /// by construction) and precomputes `b = exp(omega dT)`.
    pub fn new(settings: Icp2dSettings) -> Result<Self> {
        let gains = Gains::new(settings.omega, settings.dt)?;
        Ok(Self { settings, gains })
    }

    /// The validated settings.
    #[must_use]
    pub fn settings(&self) -> &Icp2dSettings {
        &self.settings
    }

    /// `b = exp(omega dT)` of (5.57).
    #[must_use]
    pub fn b(&self) -> f64 {
        self.gains.b
    }

    /// One step of (5.57) from the measured ICP `r_ex` (5.55) and the desired
    /// CP `r_ex_des` (m, ground frame). Errors: non-finite input or overflow.
    pub fn step(&mut self, r_ex: &Vec2, r_ex_des: &Vec2) -> Result<Icp2dOutput> {
        check_finite!(r_ex, r_ex_des);
        let u = r_ex_des * self.gains.k_des + r_ex * self.gains.k_fb;
        finite_vec("r_p_ref", &u)?;
        let p = self.settings.bos.project(&u);
        Ok(Icp2dOutput {
            r_p_ref: p,
            r_p_unlimited: u,
            saturated: p != u,
        })
    }

    /// Like [`Icp2d::step`] from the gCoM state: `r_ex = r_g + rdot_g/omega` (5.55).
    pub fn step_from_com(
        &mut self,
        r_g: &Vec2,
        rdot_g: &Vec2,
        r_ex_des: &Vec2,
    ) -> Result<Icp2dOutput> {
        check_finite!(r_g, rdot_g);
        let r_ex = r_g + rdot_g / self.settings.omega;
        finite_vec("r_ex", &r_ex)?;
        self.step(&r_ex, r_ex_des)
    }
}

/// The closed-loop system matrix of (5.53) for the state `[x_g, x_ex]`:
/// `[[-omega, omega], [0, omega/(1-b)]]`, `b = exp(omega dT)`.
/// Errors: `omega <= 0`, `dt <= 0` (or not finite).
pub fn closed_loop_matrix(omega: f64, dt: f64) -> Result<Matrix2<f64>> {
    let b = b_of(omega, dt)?;
    Ok(Matrix2::new(-omega, omega, 0.0, omega / (1.0 - b)))
}

/// The input matrix of (5.53) (for `x_ex^des`): `[0, -omega/(1-b)]^T`.
pub fn closed_loop_input(omega: f64, dt: f64) -> Result<nalgebra::Vector2<f64>> {
    let b = b_of(omega, dt)?;
    Ok(nalgebra::Vector2::new(0.0, -omega / (1.0 - b)))
}

/// The eigenvalues of (5.53), `[-omega, omega/(1-b)]` in 1/s: both negative
/// for every `dT > 0` (global stability).
pub fn closed_loop_eigenvalues(omega: f64, dt: f64) -> Result<[f64; 2]> {
    let b = b_of(omega, dt)?;
    Ok([-omega, omega / (1.0 - b)])
}

/// Validates the lag time constant `T_p > 0` (s); `f_p = 1/T_p` of (5.33).
fn lag_fp(t_p: f64) -> Result<f64> {
    positive("t_p", t_p)?;
    let f_p = 1.0 / t_p;
    finite("t_p", f_p)
}

/// The closed-loop system matrix of (5.54) for the state
/// `[x_g, x_ex, x_p]` with the first-order CoP lag `xdot_p = -f_p (x_p - u)`
/// (5.33), `f_p = 1/T_p`, and `u` from (5.52):
/// `[[-omega, omega, 0], [0, omega, -omega], [0, -b/(1-b) f_p, -f_p]]`.
pub fn lag_closed_loop_matrix(omega: f64, dt: f64, t_p: f64) -> Result<Matrix3<f64>> {
    let b = b_of(omega, dt)?;
    let f_p = lag_fp(t_p)?;
    #[rustfmt::skip]
    let a = Matrix3::new(
        -omega, omega, 0.0,
        0.0, omega, -omega,
        0.0, -b / (1.0 - b) * f_p, -f_p,
    );
    Ok(a)
}

/// The discriminant `r = (1 + omega T_p)^2 + 4 omega T_p b/(1-b)` of the
/// eigenvalues of (5.54) (dimensionless; `r < 0`: oscillatory, `r = 0`:
/// critically damped).
pub fn lag_discriminant(omega: f64, dt: f64, t_p: f64) -> Result<f64> {
    let b = b_of(omega, dt)?;
    lag_fp(t_p)?;
    let w = omega * t_p;
    Ok((1.0 + w) * (1.0 + w) + 4.0 * w * b / (1.0 - b))
}

/// The eigenvalues of (5.54), each as `(re, im)` in 1/s.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LagEigenvalues {
    /// `lambda_1 = (omega T_p - 1 + sqrt(r))/(2 T_p)` (for `r < 0`, the root
    /// with positive imaginary part).
    pub lambda1: (f64, f64),
    /// `lambda_2 = (omega T_p - 1 - sqrt(r))/(2 T_p)` (conjugate of
    /// `lambda_1` for `r < 0`).
    pub lambda2: (f64, f64),
    /// `lambda_3 = -omega` (always stable).
    pub lambda3: (f64, f64),
    /// The discriminant `r` (see [`lag_discriminant`]).
    pub r: f64,
}

impl LagEigenvalues {
    /// Whether all three eigenvalues have negative real parts.
    #[must_use]
    pub fn is_stable(&self) -> bool {
        self.lambda1.0 < 0.0 && self.lambda2.0 < 0.0 && self.lambda3.0 < 0.0
    }
}

/// The eigenvalues of (5.54) in closed form:
/// `lambda_{1,2} = (omega T_p - 1 +- sqrt(r))/(2 T_p)`, `lambda_3 = -omega`.
///
/// As `dT -> inf`, `lambda_1 -> 0` and `lambda_2 -> omega - 1/T_p` for
/// `omega T_p < 1` (the text swaps the two labels; `docs/errata.md`). Since
/// `lambda_1 lambda_2 = -omega f_p/(1-b) > 0` and
/// `lambda_1 + lambda_2 = omega - 1/T_p`, the loop is stable for every
/// `dT > 0` iff `T_p < 1/omega`.
pub fn lag_eigenvalues(omega: f64, dt: f64, t_p: f64) -> Result<LagEigenvalues> {
    let r = lag_discriminant(omega, dt, t_p)?;
    let re = (omega * t_p - 1.0) / (2.0 * t_p);
    let half = 1.0 / (2.0 * t_p);
    let (l1, l2) = if r >= 0.0 {
        let s = sqrt(r) * half;
        ((re + s, 0.0), (re - s, 0.0))
    } else {
        let s = sqrt(-r) * half;
        ((re, s), (re, -s))
    };
    Ok(LagEigenvalues {
        lambda1: l1,
        lambda2: l2,
        lambda3: (-omega, 0.0),
        r,
    })
}

/// The critical step time of (5.54),
/// `dT_cr = (2/omega) ln((1 + omega T_p)/(1 - omega T_p))` in s, at which
/// `r = 0` (critical damping); `dT > dT_cr` avoids oscillation.
///
/// Defined here only for `omega T_p < 1` (`docs/errata.md`): otherwise the loop is
/// unstable for every `dT` and `Err(InvalidSetting)` is returned. (For
/// `omega T_p > 1` the same formula with `|1 - omega T_p|` would still give
/// `r = 0`, but of an unstable double root.)
pub fn critical_step_time(omega: f64, t_p: f64) -> Result<f64> {
    positive("omega", omega)?;
    lag_fp(t_p)?;
    let w = omega * t_p;
    if w >= 1.0 {
        return Err(Error::InvalidSetting {
            name: "t_p",
            reason: "dT_cr exists only for omega * T_p < 1",
        });
    }
    finite("dt_cr", 2.0 / omega * ln((1.0 + w) / (1.0 - w)))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::test_support::invalid;
    use crate::test_support::{omega, rk4};
    use proptest::prelude::*;
    use std::vec::Vec;

    #[test]
    fn default_bos_is_hoap2_foot() {
        let b = hoap2_foot();
        assert_eq!(b.len(), 4);
        assert!((b.area() - 0.098 * 0.063).abs() < 1e-12);
    }

    #[test]
    fn data_set_omega() {
        assert!((omega() - 5.9297).abs() < 1e-4);
        assert_eq!(Icp1dSettings::default().omega, omega());
    }

    #[test]
    fn feedback_gain_is_positive_b_over_b_minus_one() {
        let s = Icp1d::new(Icp1dSettings::default()).unwrap();
        let b = (omega() * 0.1).exp();
        assert!((s.b() - b).abs() < 1e-12);
        assert!(s.feedback_gain() > 1.0);
        assert!((s.feedback_gain() - b / (b - 1.0)).abs() < 1e-12);
        // The text's b/(1-b) is negative for dT > 0.
        assert!(b / (1.0 - b) < 0.0);
    }

    #[test]
    fn closed_loop_eigenvalues_match_matrix() {
        let w = omega();
        for dt in [0.01, 0.05, 0.1, 0.3, 1.0] {
            let a = closed_loop_matrix(w, dt).unwrap();
            // Numerical eigenvalues of the 2x2 via trace/determinant.
            let tr = a.trace();
            let det = a.determinant();
            let disc = (tr * tr / 4.0 - det).sqrt();
            let mut num = [tr / 2.0 - disc, tr / 2.0 + disc];
            let mut cf = closed_loop_eigenvalues(w, dt).unwrap();
            num.sort_by(f64::total_cmp);
            cf.sort_by(f64::total_cmp);
            for (n, c) in num.iter().zip(cf.iter()) {
                assert!(
                    (n - c).abs() < 1e-9 * (1.0 + c.abs()),
                    "dt={dt}: {n} vs {c}"
                );
            }
            let b = (w * dt).exp();
            assert!(cf.contains(&-w) && cf.contains(&(w / (1.0 - b))));
            assert!(cf.iter().all(|l| *l < 0.0));
        }
    }

    #[test]
    fn simulated_xcom_error_decays_at_omega_over_one_minus_b() {
        let w = omega();
        for dt in [0.05, 0.1, 0.3] {
            let mut st = Icp1d::new(Icp1dSettings {
                x_min: -10.0,
                x_max: 10.0,
                dt,
                ..Default::default()
            })
            .unwrap();
            let des = 0.02;
            // Continuous feedback: the control is evaluated at every RK4 stage.
            let mut f = |s: &[f64; 2]| {
                let u = st.step_from_com(s[0], s[1], des).unwrap().x_p_ref;
                [s[1], w * w * (s[0] - u)]
            };
            let mut x = [0.0, 0.1];
            let e0 = x[0] + x[1] / w - des;
            let (h, n) = (1e-4, 5000);
            for _ in 0..n {
                x = rk4(x, h, &mut f);
            }
            let e = x[0] + x[1] / w - des;
            let rate = (e / e0).ln() / (h * n as f64);
            for _ in 0..3 * n {
                x = rk4(x, h, &mut f);
            }
            let b = (w * dt).exp();
            let expected = w / (1.0 - b);
            assert!(
                (rate - expected).abs() < 1e-6 * expected.abs(),
                "dt={dt}: measured {rate}, expected {expected}"
            );
            // And the gCoM converges to the desired CP.
            assert!((x[0] - des).abs() < 1e-3);
        }
    }

    #[test]
    fn lag_eigenvalues_match_numerical_ones() {
        let w = omega();
        for t_p in [0.01, 0.05, 0.1, 0.16, 0.2, 0.5] {
            for dt in [0.005, 0.02, 0.1, 0.5, 2.0] {
                let a = lag_closed_loop_matrix(w, dt, t_p).unwrap();
                let mut num: Vec<(f64, f64)> = a
                    .complex_eigenvalues()
                    .iter()
                    .map(|c| (c.re, c.im))
                    .collect();
                let cf = lag_eigenvalues(w, dt, t_p).unwrap();
                let mut cfv = [cf.lambda1, cf.lambda2, cf.lambda3];
                let key =
                    |p: &(f64, f64), q: &(f64, f64)| p.0.total_cmp(&q.0).then(p.1.total_cmp(&q.1));
                num.sort_by(key);
                cfv.sort_by(key);
                let scale = 1.0 + 1.0 / t_p + w;
                for (n, c) in num.iter().zip(cfv.iter()) {
                    assert!(
                        (n.0 - c.0).abs() < 1e-8 * scale && (n.1 - c.1).abs() < 1e-6 * scale,
                        "t_p={t_p} dt={dt}: {n:?} vs {c:?}"
                    );
                }
                // Each closed-form root annihilates det(A - lambda I).
                for l in [cf.lambda1, cf.lambda2, cf.lambda3] {
                    let lam = nalgebra::Complex::new(l.0, l.1);
                    let ac = a.map(|x| nalgebra::Complex::new(x, 0.0));
                    let det = (ac - nalgebra::Matrix3::identity() * lam).determinant();
                    assert!(
                        det.norm() < 1e-8 * scale.powi(3),
                        "t_p={t_p} dt={dt}: {det}"
                    );
                }
                // Complex pair exactly when r < 0.
                assert_eq!(cf.r < 0.0, cf.lambda1.1 != 0.0);
            }
        }
    }

    #[test]
    fn critical_step_time_gives_critical_damping() {
        let w = omega();
        for t_p in [0.01, 0.05, 0.1, 0.15] {
            let dt_cr = critical_step_time(w, t_p).unwrap();
            let expected = 2.0 / w * ((1.0 + w * t_p) / (1.0 - w * t_p)).ln();
            assert!((dt_cr - expected).abs() < 1e-12);
            let r = lag_discriminant(w, dt_cr, t_p).unwrap();
            assert!(r.abs() < 1e-9, "t_p={t_p}: r={r}");
            // Oscillatory below, overdamped above.
            assert!(lag_discriminant(w, 0.9 * dt_cr, t_p).unwrap() < 0.0);
            assert!(lag_discriminant(w, 1.1 * dt_cr, t_p).unwrap() > 0.0);
            let e = lag_eigenvalues(w, 0.9 * dt_cr, t_p).unwrap();
            assert!(e.lambda1.1 > 0.0 && e.lambda2.1 < 0.0);
        }
        // omega T_p >= 1: no dT_cr.
        assert_eq!(invalid(critical_step_time(2.0, 0.5)), "t_p");
        assert!(critical_step_time(w, 0.3).is_err());
    }

    #[test]
    fn lag_loop_stable_iff_t_p_below_one_over_omega() {
        let w = omega();
        let t_crit = 1.0 / w; // 0.1686 s
        for t_p in [0.02, 0.1, 0.9 * t_crit, 1.1 * t_crit, 0.3, 1.0] {
            for dt in [0.01, 0.1, 1.0, 5.0] {
                let e = lag_eigenvalues(w, dt, t_p).unwrap();
                // Cross-check with the numerical spectrum.
                let a = lag_closed_loop_matrix(w, dt, t_p).unwrap();
                let num_stable = a.complex_eigenvalues().iter().all(|c| c.re < 0.0);
                assert_eq!(e.is_stable(), num_stable);
                assert_eq!(e.is_stable(), t_p < t_crit, "t_p={t_p} dt={dt}");
            }
        }
    }

    #[test]
    fn lag_limits_as_dt_grows_follow_errata_labels() {
        let w = omega();
        let t_p = 0.05;
        let e = lag_eigenvalues(w, 100.0 / w, t_p).unwrap();
        assert!(e.lambda1.0.abs() < 1e-9, "lambda1 -> 0: {:?}", e.lambda1);
        assert!((e.lambda2.0 - (w - 1.0 / t_p)).abs() < 1e-9);
    }

    #[test]
    fn lag_simulation_matches_eigenvalue_stability() {
        // x = [x_g, x_ex, x_p] under (5.54); the slowest mode decides.
        let w = omega();
        for (t_p, stable) in [(0.1, true), (0.25, false)] {
            let a = lag_closed_loop_matrix(w, 0.2, t_p).unwrap();
            let mut f = |s: &[f64; 3]| {
                let v = a * nalgebra::Vector3::new(s[0], s[1], s[2]);
                [v.x, v.y, v.z]
            };
            let mut x = [0.0, 0.01, 0.0];
            for _ in 0..20000 {
                x = rk4(x, 5e-4, &mut f);
            }
            let n = x.iter().map(|v| v.abs()).fold(0.0, f64::max);
            if stable {
                assert!(n < 1e-6, "t_p={t_p}: {n}");
            } else {
                assert!(n > 1.0, "t_p={t_p}: {n}");
            }
        }
    }

    #[test]
    fn icp1d_clamps_to_bos() {
        let mut s = Icp1d::new(Icp1dSettings::default()).unwrap();
        let o = s.step(0.09, 0.0).unwrap();
        assert!(o.saturated);
        assert_eq!(o.x_p_ref, 0.096);
        assert!(o.x_p_unlimited > 0.096);
        let o = s.step(-0.09, 0.0).unwrap();
        assert_eq!(o.x_p_ref, -0.096);
    }

    #[test]
    fn settings_are_validated() {
        let bad = |s: Icp1dSettings| Icp1d::new(s).unwrap_err();
        let d = Icp1dSettings::default();
        assert!(matches!(
            bad(Icp1dSettings { dt: 0.0, ..d }),
            Error::InvalidSetting { name: "dt", .. }
        ));
        assert!(matches!(
            bad(Icp1dSettings { dt: -1.0, ..d }),
            Error::InvalidSetting { name: "dt", .. }
        ));
        assert!(matches!(
            bad(Icp1dSettings {
                omega: f64::NAN,
                ..d
            }),
            Error::NonFinite { name: "omega" }
        ));
        assert!(matches!(
            bad(Icp1dSettings { omega: 0.0, ..d }),
            Error::InvalidSetting { name: "omega", .. }
        ));
        assert!(matches!(
            bad(Icp1dSettings { x_min: 0.1, ..d }),
            Error::InvalidSetting { name: "x_max", .. }
        ));
        assert!(matches!(
            bad(Icp1dSettings { dt: 1e3, ..d }),
            Error::InvalidSetting { name: "dt", .. }
        ));
        assert_eq!(
            invalid(Icp2d::new(Icp2dSettings {
                dt: 0.0,
                ..Default::default()
            })),
            "dt"
        );
        assert_eq!(invalid(lag_eigenvalues(omega(), 0.1, 0.0)), "t_p");
    }

    #[test]
    fn icp2d_rectangle_converges_from_inside() {
        let w = omega();
        let mut st = Icp2d::new(Icp2dSettings::default()).unwrap();
        let des = Vec2::new(0.005, -0.003);
        // xCoM samples strictly inside the HOAP-2 foot (grid incl. near the edges).
        for ix in 0..7 {
            for iy in 0..5 {
                let ex = Vec2::new(-0.039 + 0.0161 * ix as f64, -0.031 + 0.0155 * iy as f64);
                // gCoM offset from the xCoM, velocity from (5.55).
                let g0 = ex - Vec2::new(0.03, -0.02);
                let v0 = (ex - g0) * w;
                let mut x = [g0.x, g0.y, v0.x, v0.y];
                let mut max_out = f64::NEG_INFINITY;
                let mut f = |s: &[f64; 4]| {
                    let o = st
                        .step_from_com(&Vec2::new(s[0], s[1]), &Vec2::new(s[2], s[3]), &des)
                        .unwrap();
                    let p = o.r_p_ref;
                    [s[2], s[3], w * w * (s[0] - p.x), w * w * (s[1] - p.y)]
                };
                for _ in 0..3000 {
                    x = rk4(x, 1e-3, &mut f);
                    let ex = Vec2::new(x[0] + x[2] / w, x[1] + x[3] / w);
                    max_out = max_out.max(-Icp2dSettings::default().bos.signed_distance(&ex));
                }
                let ex = Vec2::new(x[0] + x[2] / w, x[1] + x[3] / w);
                assert!((ex - des).norm() < 1e-6, "start {ex:?}");
                assert!((Vec2::new(x[0], x[1]) - des).norm() < 1e-3);
                assert!(max_out <= 0.0, "xCoM left the BoS by {max_out}");
            }
        }
    }

    #[test]
    fn icp2d_xcom_outside_diverges_despite_saturation() {
        // Outside the BoS the limited CoP cannot bring the xCoM back (5.2).
        let w = omega();
        let mut st = Icp2d::new(Icp2dSettings::default()).unwrap();
        let mut x = [0.0, 0.0, 0.065 * w, 0.0]; // xCoM at x = 0.065 > 0.058
        let mut f = |s: &[f64; 4]| {
            let p = st
                .step_from_com(
                    &Vec2::new(s[0], s[1]),
                    &Vec2::new(s[2], s[3]),
                    &Vec2::zeros(),
                )
                .unwrap()
                .r_p_ref;
            [s[2], s[3], w * w * (s[0] - p.x), w * w * (s[1] - p.y)]
        };
        for _ in 0..1000 {
            x = rk4(x, 1e-3, &mut f);
        }
        assert!(x[0] + x[2] / w > 0.1);
    }

    proptest! {
        #[test]
        fn icp2d_cop_reference_in_bos(
            ex in -1.0e3f64..1.0e3, ey in -1.0e3f64..1.0e3,
            dx in -1.0f64..1.0, dy in -1.0f64..1.0, dt in 1e-3f64..2.0,
        ) {
            let bos = Icp2dSettings::default().bos;
            let mut s = Icp2d::new(Icp2dSettings { dt, ..Default::default() }).unwrap();
            let o = s.step(&Vec2::new(ex, ey), &Vec2::new(dx, dy)).unwrap();
            prop_assert!(bos.signed_distance(&o.r_p_ref) >= -1e-12);
            prop_assert_eq!(o.saturated, !bos.contains(&o.r_p_unlimited));
        }

        #[test]
        fn steps_never_panic(a in proptest::num::f64::ANY, b in proptest::num::f64::ANY,
                             c in proptest::num::f64::ANY, d in proptest::num::f64::ANY) {
            let mut s1 = Icp1d::new(Icp1dSettings::default()).unwrap();
            let mut s2 = Icp2d::new(Icp2dSettings::default()).unwrap();
            let r1 = s1.step(a, b);
            let r2 = s1.step_from_com(a, b, c);
            let r3 = s2.step(&Vec2::new(a, b), &Vec2::new(c, d));
            let r4 = s2.step_from_com(&Vec2::new(a, b), &Vec2::new(c, d), &Vec2::new(d, a));
            if let Ok(o) = r1 { prop_assert!((-0.096..=0.096).contains(&o.x_p_ref)); }
            if let Ok(o) = r2 { prop_assert!(o.x_p_ref.is_finite()); }
            if let Ok(o) = r3 { prop_assert!(o.r_p_ref.iter().all(|v| v.is_finite())); }
            if let Ok(o) = r4 { prop_assert!(o.r_p_ref.iter().all(|v| v.is_finite())); }
            if !(a.is_finite() && b.is_finite()) { prop_assert!(r1.is_err()); }
        }

        #[test]
        fn analysis_never_panics(w in proptest::num::f64::ANY, dt in proptest::num::f64::ANY,
                                 tp in proptest::num::f64::ANY) {
            let _ = closed_loop_matrix(w, dt);
            let _ = closed_loop_eigenvalues(w, dt);
            let _ = lag_closed_loop_matrix(w, dt, tp);
            let _ = lag_eigenvalues(w, dt, tp);
            let _ = critical_step_time(w, tp);
        }
    }
}
