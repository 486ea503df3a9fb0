//! Discretization of continuous LTI pairs `(A, B)`: forward Euler as in
//! section 5.7 (`A_k = dt A(t_k) + E`, `B_k = dt B(t_k)`) and exact
//! zero-order hold (ZOH).
//!
//! The ZOH pair is the matrix exponential of the augmented matrix
//! `dt [[A, B], [0, 0]]`, whose blocks are `A_d = exp(dt A)` and
//! `B_d = dt phi_1(dt A) B` with `phi_1(X) = sum_k X^k / (k+1)!`. Both are
//! computed here directly (same numbers, no `(N+M)`-sized matrix, which
//! stable const generics cannot name) by scaling and squaring: the scaled
//! `X = dt A / 2^s` (with `||X||_1 <= 1/2`) is expanded in a degree-18
//! Taylor series, then squared back with `exp(2X) = exp(X)^2` and
//! `phi_1(2X) = phi_1(X) (exp(X) + E) / 2`.
//!
//! For the LIP (5.15) the ZOH pair is the closed form (5.16) evaluated at
//! `t = dt`; see the tests.

use crate::{Error, Result};
use nalgebra::SMatrix;

/// A discrete LTI pair `x_{k+1} = A_d x_k + B_d u_k` (section 5.7).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DiscretePair<const N: usize, const M: usize> {
    /// State transition matrix `A_k` (dimensionless map of the state).
    pub a: SMatrix<f64, N, N>,
    /// Input matrix `B_k` (state units per input unit).
    pub b: SMatrix<f64, N, M>,
}

/// How a continuous pair is discretized.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Discretization {
    /// Forward Euler, exactly as printed in section 5.7:
    /// `A_k = dt A(t_k) + E`, `B_k = dt B(t_k)` (first order in `dt`).
    #[default]
    Euler,
    /// Exact zero-order hold: `A_d = exp(dt A)`, `B_d = int_0^dt exp(A s) ds B`
    /// (for the LIP, the closed form (5.16)).
    ZeroOrderHold,
}

fn check_inputs<const N: usize, const M: usize>(
    a: &SMatrix<f64, N, N>,
    b: &SMatrix<f64, N, M>,
    dt: f64,
) -> Result<()> {
    crate::error::positive("dt", dt)?;
    if !a.iter().all(|v| v.is_finite()) {
        return Err(Error::NonFinite { name: "A" });
    }
    if !b.iter().all(|v| v.is_finite()) {
        return Err(Error::NonFinite { name: "B" });
    }
    Ok(())
}

/// Forward-Euler discretization of section 5.7: `A_k = dt A + E`,
/// `B_k = dt B`, with `dt` in seconds.
///
/// Errors: `dt` not finite and positive, non-finite entries.
///
/// ```
/// use balance_core::math::discrete::euler;
/// use nalgebra::{Matrix2, Vector2};
/// let w2 = 9.81 / 0.279; // omega^2 of data set (5.17)
/// let p = euler(&Matrix2::new(0.0, 1.0, w2, 0.0), &Vector2::new(0.0, -w2), 0.005).unwrap();
/// assert_eq!(p.a, Matrix2::new(1.0, 0.005, 0.005 * w2, 1.0));
/// ```
pub fn euler<const N: usize, const M: usize>(
    a: &SMatrix<f64, N, N>,
    b: &SMatrix<f64, N, M>,
    dt: f64,
) -> Result<DiscretePair<N, M>> {
    check_inputs(a, b, dt)?;
    Ok(DiscretePair {
        a: a * dt + SMatrix::<f64, N, N>::identity(),
        b: b * dt,
    })
}

/// Maximum column-sum norm `||X||_1`.
fn norm1<const N: usize>(x: &SMatrix<f64, N, N>) -> f64 {
    x.column_iter()
        .map(|c| c.iter().map(|v| v.abs()).sum::<f64>())
        .fold(0.0, f64::max)
}

/// Degree of the Taylor series after scaling to `||X||_1 <= 1/2`: the
/// remainder is below `0.5^19 / 19! < 2e-23`, far under `f64` epsilon.
const TAYLOR_DEGREE: usize = 18;

/// `exp(X)` and `phi_1(X) = sum_k X^k/(k+1)!` by scaling and squaring.
fn exp_phi1<const N: usize>(
    x: &SMatrix<f64, N, N>,
) -> Result<(SMatrix<f64, N, N>, SMatrix<f64, N, N>)> {
    if !x.iter().all(|v| v.is_finite()) {
        return Err(Error::NonFinite {
            name: "matrix exponential argument",
        });
    }
    let mut norm = norm1(x);
    let mut s = 0i32;
    while norm > 0.5 {
        norm *= 0.5;
        s += 1;
        if s > 1100 {
            return Err(Error::NonFinite {
                name: "matrix exponential argument",
            });
        }
    }
    let scaled = x * libm_ldexp(1.0, -s);
    let id = SMatrix::<f64, N, N>::identity();
    // Horner: exp = I + X(I + X/2(I + X/3(...))), phi1 = I + X/2(I + X/3(...)).
    let mut e = id;
    let mut p = id;
    for k in (1..=TAYLOR_DEGREE).rev() {
        e = id + scaled * e / (k as f64);
        p = id + scaled * p / ((k + 1) as f64);
    }
    for _ in 0..s {
        p = p * (e + id) * 0.5;
        e = e * e;
    }
    if e.iter().chain(p.iter()).all(|v| v.is_finite()) {
        Ok((e, p))
    } else {
        Err(Error::NonFinite {
            name: "matrix exponential (overflow)",
        })
    }
}

/// `m 2^e` for small integer `e` (no `ldexp` needed).
fn libm_ldexp(m: f64, e: i32) -> f64 {
    let mut r = m;
    if e >= 0 {
        for _ in 0..e {
            r *= 2.0;
        }
    } else {
        for _ in 0..(-e) {
            r *= 0.5;
        }
    }
    r
}

/// Matrix exponential `exp(X)` by scaling and squaring with a Taylor series
/// (relative accuracy near `f64` epsilon for moderate `||X||`).
///
/// Errors: non-finite entries, or overflow of the result.
pub fn expm<const N: usize>(x: &SMatrix<f64, N, N>) -> Result<SMatrix<f64, N, N>> {
    exp_phi1(x).map(|(e, _)| e)
}

/// Exact zero-order-hold discretization: `A_d = exp(dt A)`,
/// `B_d = int_0^dt exp(A s) ds B` (the blocks of the exponential of the
/// augmented matrix `dt [[A, B], [0, 0]]`), with `dt` in seconds. For the
/// LIP (5.15) this is the closed form (5.16) at `t = dt`.
///
/// Errors: `dt` not finite and positive, non-finite entries, overflow.
///
/// ```
/// use balance_core::math::discrete::zoh;
/// use nalgebra::{Matrix2, Vector2};
/// let w = (9.81_f64 / 0.279).sqrt();
/// let p = zoh(&Matrix2::new(0.0, 1.0, w * w, 0.0), &Vector2::new(0.0, -w * w), 0.1).unwrap();
/// assert!((p.a[(0, 0)] - (w * 0.1).cosh()).abs() < 1e-14);
/// assert!((p.b[(0, 0)] - (1.0 - (w * 0.1).cosh())).abs() < 1e-14);
/// ```
pub fn zoh<const N: usize, const M: usize>(
    a: &SMatrix<f64, N, N>,
    b: &SMatrix<f64, N, M>,
    dt: f64,
) -> Result<DiscretePair<N, M>> {
    check_inputs(a, b, dt)?;
    let (e, p) = exp_phi1(&(a * dt))?;
    let bd = p * b * dt;
    if !bd.iter().all(|v| v.is_finite()) {
        return Err(Error::NonFinite {
            name: "B_d (overflow)",
        });
    }
    Ok(DiscretePair { a: e, b: bd })
}

/// Discretizes with the chosen method ([`euler`] or [`zoh`]).
pub fn discretize<const N: usize, const M: usize>(
    a: &SMatrix<f64, N, N>,
    b: &SMatrix<f64, N, M>,
    dt: f64,
    method: Discretization,
) -> Result<DiscretePair<N, M>> {
    match method {
        Discretization::Euler => euler(a, b, dt),
        Discretization::ZeroOrderHold => zoh(a, b, dt),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math::float::{cosh, sinh, sqrt};
    use nalgebra::{Matrix2, Matrix4, Vector2};

    fn lip(w: f64) -> (Matrix2<f64>, Vector2<f64>) {
        (
            Matrix2::new(0.0, 1.0, w * w, 0.0),
            Vector2::new(0.0, -w * w),
        )
    }

    #[test]
    fn zoh_of_lip_matches_closed_form_5_16() {
        let w = sqrt(9.81 / 0.279);
        let (a, b) = lip(w);
        for &t in &[0.001, 0.005, 0.1, 0.5, 2.0] {
            let p = zoh(&a, &b, t).unwrap();
            let (c, s) = (cosh(w * t), sinh(w * t));
            let ad = Matrix2::new(c, s / w, w * s, c);
            let bd = Vector2::new(1.0 - c, -w * s);
            let scale = c.max(1.0);
            assert!(
                (p.a - ad).amax() <= 1e-13 * scale * w,
                "t={t}: {}",
                (p.a - ad).amax()
            );
            assert!(
                (p.b - bd).amax() <= 1e-13 * scale * w,
                "t={t}: {}",
                (p.b - bd).amax()
            );
        }
    }

    #[test]
    fn euler_converges_to_zoh_at_first_order() {
        let w = sqrt(9.81 / 0.279);
        let (a, b) = lip(w);
        let err = |dt: f64| {
            let e = euler(&a, &b, dt).unwrap();
            let z = zoh(&a, &b, dt).unwrap();
            (e.a - z.a).amax().max((e.b - z.b).amax())
        };
        let (e1, e2) = (err(0.01), err(0.005));
        // Local error O(dt^2): halving dt divides it by about 4.
        assert!(e2 < e1 && (e1 / e2 - 4.0).abs() < 0.1, "{e1} {e2}");
        assert!(err(1e-5) < 1e-7);
    }

    #[test]
    fn expm_of_rotation_generator_is_rotation() {
        let th = 2.5;
        let x = Matrix2::new(0.0, -th, th, 0.0);
        let e = expm(&x).unwrap();
        let r = Matrix2::new(th.cos(), -th.sin(), th.sin(), th.cos());
        assert!((e - r).amax() < 1e-14);
        // exp(X) exp(-X) = E for a non-normal 4x4.
        let m = Matrix4::new(
            0.1, 2.0, -1.0, 0.3, 0.0, -0.5, 1.5, 0.2, 1.0, 0.0, 0.2, -3.0, 0.4, 0.1, 0.0, 0.7,
        );
        let p = expm(&m).unwrap() * expm(&(-m)).unwrap();
        assert!((p - Matrix4::identity()).amax() < 1e-12);
    }

    #[test]
    fn bad_inputs_are_errors() {
        let (a, b) = lip(5.0);
        assert!(matches!(
            euler(&a, &b, 0.0),
            Err(Error::InvalidSetting { .. })
        ));
        assert!(matches!(
            zoh(&a, &b, f64::NAN),
            Err(Error::NonFinite { .. })
        ));
        let mut an = a;
        an[(1, 0)] = f64::INFINITY;
        assert!(matches!(zoh(&an, &b, 0.01), Err(Error::NonFinite { .. })));
        assert!(zoh(&(a * 1e300), &b, 1e10).is_err());
    }
}
