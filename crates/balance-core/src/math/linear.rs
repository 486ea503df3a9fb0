//! Small fixed-size linear-system helpers: pole placement for the 2- and
//! 3-state systems of (5.28) and (5.34), characteristic polynomials and
//! eigenvalues of 2x2 and 3x3 real matrices.
//!
//! Conventions:
//!
//! - A monic polynomial `s^n + c_{n-1} s^{n-1} + ... + c_0` is stored as
//!   `[c_{n-1}, ..., c_0]` (highest non-leading coefficient first).
//! - Poles are [`Pole`]s (`re + i im`); a set of poles must be closed under
//!   complex conjugation (real poles, or conjugate pairs), otherwise the
//!   gains would be complex and [`Error::InvalidSetting`] is returned.
//! - Gains are row vectors `K` for the law `u = -K x`, so that the closed
//!   loop is `A - B K`.
//!
//! Nothing here is meant for the per-tick path (the eigenvalue routines use
//! bisection), but everything is allocation-free and `no_std`.

use nalgebra::{Complex, Matrix2, Matrix3, RowVector2, RowVector3, Vector2, Vector3};

use crate::math::float::{abs, hypot, sqrt};
use crate::{Error, Result};

/// A (possibly complex) pole `re + i im`, in 1/s unless stated otherwise.
pub type Pole = Complex<f64>;

/// A real pole `p + 0 i`.
#[inline]
#[must_use]
pub fn real_pole(p: f64) -> Pole {
    Complex::new(p, 0.0)
}

/// The conjugate pair `re +- i im`.
#[inline]
#[must_use]
pub fn conjugate_pair(re: f64, im: f64) -> [Pole; 2] {
    [Complex::new(re, im), Complex::new(re, -im)]
}

/// Modulus `|c|` of a complex number (`no_std`-safe).
#[inline]
#[must_use]
pub fn modulus(c: Complex<f64>) -> f64 {
    hypot(c.re, c.im)
}

fn check_poles(poles: &[Pole]) -> Result<()> {
    if poles.iter().all(|p| p.re.is_finite() && p.im.is_finite()) {
        Ok(())
    } else {
        Err(Error::NonFinite { name: "poles" })
    }
}

/// Real part of a coefficient that must be real (poles closed under
/// conjugation); `Err(InvalidSetting)` otherwise.
fn real_coefficient(c: Complex<f64>, scale: f64) -> Result<f64> {
    if abs(c.im) <= 1e-9 * (1.0 + scale) {
        Ok(c.re)
    } else {
        Err(Error::InvalidSetting {
            name: "poles",
            reason: "must be real or come in complex-conjugate pairs",
        })
    }
}

/// Monic polynomial `(s - p1)(s - p2) = s^2 + c1 s + c0`, returned as
/// `[c1, c0]`.
///
/// # Errors
/// `NonFinite` for a non-finite pole; `InvalidSetting` if the poles are not
/// closed under conjugation.
pub fn monic_poly2(poles: &[Pole; 2]) -> Result<[f64; 2]> {
    check_poles(poles)?;
    let [p1, p2] = *poles;
    let scale = modulus(p1) + modulus(p2);
    let c1 = -(p1 + p2);
    let c0 = p1 * p2;
    Ok([
        real_coefficient(c1, scale)?,
        real_coefficient(c0, scale * scale)?,
    ])
}

/// Monic polynomial `(s - p1)(s - p2)(s - p3) = s^3 + c2 s^2 + c1 s + c0`,
/// returned as `[c2, c1, c0]`.
///
/// # Errors
/// `NonFinite` for a non-finite pole; `InvalidSetting` if the poles are not
/// closed under conjugation.
pub fn monic_poly3(poles: &[Pole; 3]) -> Result<[f64; 3]> {
    check_poles(poles)?;
    let [p1, p2, p3] = *poles;
    let scale = modulus(p1) + modulus(p2) + modulus(p3);
    let c2 = -(p1 + p2 + p3);
    let c1 = p1 * p2 + p1 * p3 + p2 * p3;
    let c0 = -(p1 * p2 * p3);
    Ok([
        real_coefficient(c2, scale)?,
        real_coefficient(c1, scale * scale)?,
        real_coefficient(c0, scale * scale * scale)?,
    ])
}

/// Characteristic polynomial `det(s I - A) = s^2 + c1 s + c0` of a 2x2
/// matrix: `[c1, c0] = [-tr A, det A]`.
#[must_use]
pub fn char_poly2(a: &Matrix2<f64>) -> [f64; 2] {
    [-a.trace(), a.determinant()]
}

/// Characteristic polynomial `det(s I - A) = s^3 + c2 s^2 + c1 s + c0` of a
/// 3x3 matrix: `c2 = -tr A`, `c1` = sum of the principal 2x2 minors,
/// `c0 = -det A`.
#[must_use]
pub fn char_poly3(a: &Matrix3<f64>) -> [f64; 3] {
    let m = |i: usize, j: usize| a[(i, j)];
    let minors = m(0, 0) * m(1, 1) - m(0, 1) * m(1, 0) + m(0, 0) * m(2, 2) - m(0, 2) * m(2, 0)
        + m(1, 1) * m(2, 2)
        - m(1, 2) * m(2, 1);
    [-a.trace(), minors, -a.determinant()]
}

/// Roots of `s^2 + c1 s + c0` (numerically stable form for real roots; a
/// conjugate pair otherwise, positive imaginary part first).
#[must_use]
pub fn quadratic_roots(c1: f64, c0: f64) -> [Complex<f64>; 2] {
    let h = -0.5 * c1;
    let disc = h * h - c0;
    if disc >= 0.0 {
        let q = h + h.signum() * sqrt(disc);
        if q == 0.0 {
            [Complex::new(0.0, 0.0), Complex::new(0.0, 0.0)]
        } else {
            [Complex::new(q, 0.0), Complex::new(c0 / q, 0.0)]
        }
    } else {
        let im = sqrt(-disc);
        [Complex::new(h, im), Complex::new(h, -im)]
    }
}

/// Roots of the monic cubic `s^3 + c2 s^2 + c1 s + c0`.
///
/// One real root is found by bisection on the Cauchy bound
/// `[-R, R]`, `R = 1 + max |c_i|` (the cubic changes sign there), polished by
/// Newton steps, and the remaining quadratic is solved by
/// [`quadratic_roots`]. The real root comes first.
///
/// # Errors
/// `NonFinite` if a coefficient is not finite.
pub fn cubic_roots(c2: f64, c1: f64, c0: f64) -> Result<[Complex<f64>; 3]> {
    for (name, c) in [("c2", c2), ("c1", c1), ("c0", c0)] {
        crate::error::finite(name, c)?;
    }
    let f = |s: f64| ((s + c2) * s + c1) * s + c0;
    let r = 1.0 + abs(c2).max(abs(c1)).max(abs(c0));
    let (mut lo, mut hi) = (-r, r);
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if mid <= lo || mid >= hi {
            break;
        }
        if f(mid) > 0.0 {
            hi = mid;
        } else {
            lo = mid;
        }
    }
    let mut x = 0.5 * (lo + hi);
    for _ in 0..3 {
        let d = (3.0 * x + 2.0 * c2) * x + c1;
        if d == 0.0 {
            break;
        }
        let next = x - f(x) / d;
        if !next.is_finite() || abs(f(next)) >= abs(f(x)) {
            break;
        }
        x = next;
    }
    let b1 = c2 + x;
    let b0 = c1 + x * b1;
    let [q1, q2] = quadratic_roots(b1, b0);
    Ok([Complex::new(x, 0.0), q1, q2])
}

/// Eigenvalues of a 2x2 real matrix (roots of [`char_poly2`]).
#[must_use]
pub fn eigenvalues2(a: &Matrix2<f64>) -> [Complex<f64>; 2] {
    let [c1, c0] = char_poly2(a);
    quadratic_roots(c1, c0)
}

/// Eigenvalues of a 3x3 real matrix (roots of [`char_poly3`]).
///
/// # Errors
/// `NonFinite` if an entry is not finite.
pub fn eigenvalues3(a: &Matrix3<f64>) -> Result<[Complex<f64>; 3]> {
    let [c2, c1, c0] = char_poly3(a);
    cubic_roots(c2, c1, c0)
}

/// Gains `[k1, k2]` of the regulator of (5.28) for desired poles
/// `omega q1`, `omega q2` (the chapter's parametrization, `q` dimensionless):
/// `k1 = -(q1 q2 + 1)` (dimensionless), `k2 = (q1 + q2)/omega` (s).
///
/// The gains belong to the law `u = -k1 x* - k2 xdot*` (see
/// `docs/errata.md`: (5.27) prints the gains swapped), whose closed loop
/// is (5.28): `xddot* = omega^2 (k1 + 1) x* + omega^2 k2 xdot*`. A conjugate
/// pair `q = a +- i b` is allowed (`q1 q2 = a^2 + b^2`, `q1 + q2 = 2a`).
///
/// # Errors
/// `InvalidSetting` if `omega <= 0` or the `q` are not closed under
/// conjugation; `NonFinite` for non-finite input.
pub fn lip_regulator_gains(omega: f64, q: &[Pole; 2]) -> Result<[f64; 2]> {
    crate::error::positive("omega", omega)?;
    // (s - q1)(s - q2) = s^2 - (q1 + q2) s + q1 q2.
    let [c1, c0] = monic_poly2(q)?;
    let k1 = -(c0 + 1.0);
    let k2 = -c1 / omega;
    Ok([k1, k2])
}

fn controllability_check(det: f64, col_norms: f64) -> Result<()> {
    if det.is_finite() && col_norms.is_finite() && abs(det) > 1e-12 * col_norms {
        Ok(())
    } else {
        Err(Error::Singular {
            name: "controllability matrix",
        })
    }
}

/// Gains `[k_p, k_d]` of the sampled-data LIP regulator
/// `u_k = -k_p x_k - k_d xdot_k` (section 5.7, one axis of (5.81)) for the
/// same dimensionless poles `q` as [`lip_regulator_gains`]: the LIP (5.15)
/// is discretized with step `dt` (s) by `method` and the poles of the
/// discrete closed loop `A_d - B_d K` are placed at `z_i = exp(omega q_i dt)`,
/// the samples of the continuous poles `omega q_i` (Ackermann's formula,
/// [`ackermann2`]). With [`Discretization::ZeroOrderHold`](super::discrete::Discretization::ZeroOrderHold) the sampled-data
/// loop then has exactly the modes of the continuous design at the sampling
/// instants; as `dt -> 0` the gains tend to [`lip_regulator_gains`].
///
/// # Errors
/// `InvalidSetting` if `omega` or `dt` is not positive or the `q` are not
/// closed under conjugation; `NonFinite` for non-finite input.
///
/// ```
/// use balance_core::math::discrete::Discretization;
/// use balance_core::math::linear::{lip_discrete_gains, lip_regulator_gains, real_pole};
/// let q = [real_pole(-2.0), real_pole(-3.0)];
/// let w = (9.81f64 / 0.279).sqrt();
/// let [kp, kd] = lip_discrete_gains(w, 1e-5, &q, Discretization::ZeroOrderHold).unwrap();
/// let [k1, k2] = lip_regulator_gains(w, &q).unwrap();
/// assert!((kp - k1).abs() < 1e-3 && (kd - k2).abs() < 1e-3);
/// ```
pub fn lip_discrete_gains(
    omega: f64,
    dt: f64,
    q: &[Pole; 2],
    method: crate::math::discrete::Discretization,
) -> Result<[f64; 2]> {
    crate::error::positive("omega", omega)?;
    crate::error::positive("dt", dt)?;
    check_poles(q)?;
    let w2 = omega * omega;
    let pair = crate::math::discrete::discretize(
        &Matrix2::new(0.0, 1.0, w2, 0.0),
        &Vector2::new(0.0, -w2),
        dt,
        method,
    )?;
    let z = q.map(|p| {
        let (re, im) = (p.re * omega * dt, p.im * omega * dt);
        let r = crate::math::float::exp(re);
        Complex::new(
            r * crate::math::float::cos(im),
            r * crate::math::float::sin(im),
        )
    });
    let k = ackermann2(&pair.a, &pair.b, &z)?;
    Ok([k.x, k.y])
}

/// Single-input pole placement by Ackermann's formula for a 2-state system:
/// `K = [0 1] C^-1 phi(A)`, `C = [b, A b]`, `phi` the desired characteristic
/// polynomial. The closed loop `A - b K` has the requested `poles`.
///
/// # Errors
/// `Singular` if `(A, b)` is not controllable (numerically:
/// `|det C| <= 1e-12 |c_1| |c_2|`); `InvalidSetting`/`NonFinite` for bad poles.
pub fn ackermann2(
    a: &Matrix2<f64>,
    b: &Vector2<f64>,
    poles: &[Pole; 2],
) -> Result<RowVector2<f64>> {
    let [c1, c0] = monic_poly2(poles)?;
    let ab = a * b;
    let c = Matrix2::from_columns(&[*b, ab]);
    controllability_check(c.determinant(), b.norm() * ab.norm())?;
    let c_inv = c.try_inverse().ok_or(Error::Singular {
        name: "controllability matrix",
    })?;
    let phi = a * a + a * c1 + Matrix2::identity() * c0;
    let k = RowVector2::new(0.0, 1.0) * c_inv * phi;
    if k.iter().all(|x| x.is_finite()) {
        Ok(k)
    } else {
        Err(Error::Singular {
            name: "controllability matrix",
        })
    }
}

/// Single-input pole placement by Ackermann's formula for a 3-state system
/// (used for (5.34)): `K = [0 0 1] C^-1 phi(A)`, `C = [b, A b, A^2 b]`.
///
/// # Errors
/// `Singular` if `(A, b)` is not controllable (numerically:
/// `|det C| <= 1e-12 |c_1| |c_2| |c_3|`); `InvalidSetting`/`NonFinite` for
/// bad poles.
pub fn ackermann3(
    a: &Matrix3<f64>,
    b: &Vector3<f64>,
    poles: &[Pole; 3],
) -> Result<RowVector3<f64>> {
    let [c2, c1, c0] = monic_poly3(poles)?;
    let ab = a * b;
    let aab = a * ab;
    let c = Matrix3::from_columns(&[*b, ab, aab]);
    controllability_check(c.determinant(), b.norm() * ab.norm() * aab.norm())?;
    let c_inv = c.try_inverse().ok_or(Error::Singular {
        name: "controllability matrix",
    })?;
    let a2 = a * a;
    let phi = a2 * a + a2 * c2 + a * c1 + Matrix3::identity() * c0;
    let k = RowVector3::new(0.0, 0.0, 1.0) * c_inv * phi;
    if k.iter().all(|x| x.is_finite()) {
        Ok(k)
    } else {
        Err(Error::Singular {
            name: "controllability matrix",
        })
    }
}

/// Whether two sets of complex numbers agree up to ordering, within `tol`
/// (absolute, plus `tol` relative to the magnitude). Used to compare
/// closed-loop eigenvalues with requested poles.
#[must_use]
pub fn same_poles<const N: usize>(a: &[Complex<f64>; N], b: &[Complex<f64>; N], tol: f64) -> bool {
    let mut used = [false; N];
    a.iter().all(|x| {
        let hit = b
            .iter()
            .zip(used.iter_mut())
            .find(|(y, u)| !**u && modulus(*x - **y) <= tol * (1.0 + modulus(*x)));
        match hit {
            Some((_, u)) => {
                *u = true;
                true
            }
            None => false,
        }
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::test_support::invalid;

    #[test]
    fn char_poly3_matches_roots_of_triangular() {
        let a = Matrix3::new(1.0, 2.0, 3.0, 0.0, -2.0, 5.0, 0.0, 0.0, 4.0);
        let ev = eigenvalues3(&a).unwrap();
        assert!(same_poles(
            &ev,
            &[real_pole(1.0), real_pole(-2.0), real_pole(4.0)],
            1e-9
        ));
    }

    #[test]
    fn cubic_with_complex_pair() {
        // (s + 1)(s^2 + 2 s + 5): roots -1, -1 +- 2i.
        let [c2, c1, c0] = monic_poly3(&[
            real_pole(-1.0),
            Complex::new(-1.0, 2.0),
            Complex::new(-1.0, -2.0),
        ])
        .unwrap();
        assert_eq!([c2, c1, c0], [3.0, 7.0, 5.0]);
        let r = cubic_roots(c2, c1, c0).unwrap();
        assert!(same_poles(
            &r,
            &[
                real_pole(-1.0),
                Complex::new(-1.0, 2.0),
                Complex::new(-1.0, -2.0)
            ],
            1e-9
        ));
    }

    #[test]
    fn non_conjugate_poles_rejected() {
        let r = monic_poly2(&[Complex::new(-1.0, 1.0), real_pole(-1.0)]);
        assert_eq!(invalid(r), "poles");
    }

    #[test]
    fn ackermann2_places_complex_pair() {
        let w = 5.9;
        let a = Matrix2::new(0.0, 1.0, w * w, 0.0);
        let b = Vector2::new(0.0, -w * w);
        let poles = conjugate_pair(-3.0, 2.0);
        let k = ackermann2(&a, &b, &poles).unwrap();
        let ev = eigenvalues2(&(a - b * k));
        assert!(same_poles(&ev, &poles, 1e-9));
    }

    #[test]
    fn ackermann3_places_real_poles() {
        let a = Matrix3::new(0.0, 1.0, 0.0, 35.0, 0.0, -35.0, 0.0, 0.0, -20.0);
        let b = Vector3::new(0.0, 0.0, 20.0);
        let poles = [real_pole(-5.9), real_pole(-1.2), real_pole(-20.0)];
        let k = ackermann3(&a, &b, &poles).unwrap();
        let ev = eigenvalues3(&(a - b * k)).unwrap();
        assert!(same_poles(&ev, &poles, 1e-8));
    }

    #[test]
    fn uncontrollable_is_singular() {
        // b excites only the stable first state; second state decoupled.
        let a = Matrix2::new(-1.0, 0.0, 0.0, 2.0);
        let b = Vector2::new(1.0, 0.0);
        let r = ackermann2(&a, &b, &[real_pole(-1.0), real_pole(-2.0)]);
        assert_eq!(
            r,
            Err(Error::Singular {
                name: "controllability matrix"
            })
        );
    }

    #[test]
    fn discrete_gains_place_the_sampled_poles() {
        use crate::math::discrete::{Discretization, discretize};
        let w = crate::math::float::sqrt(9.81 / 0.279);
        let dt = 0.005;
        for q in [
            [real_pole(-1.0), real_pole(-0.2)],
            [real_pole(-2.0), real_pole(-3.0)],
            conjugate_pair(-1.0, 0.5),
        ] {
            for m in [Discretization::Euler, Discretization::ZeroOrderHold] {
                let [kp, kd] = lip_discrete_gains(w, dt, &q, m).unwrap();
                let p = discretize(
                    &Matrix2::new(0.0, 1.0, w * w, 0.0),
                    &Vector2::new(0.0, -w * w),
                    dt,
                    m,
                )
                .unwrap();
                let cl = p.a - p.b * RowVector2::new(kp, kd);
                // The characteristic polynomial of the closed loop is that of
                // z_i = exp(omega q_i dt).
                let z = q.map(|p| (p * w * dt).exp());
                let want = monic_poly2(&z).unwrap();
                let got = char_poly2(&cl);
                assert!((want[0] - got[0]).abs() < 1e-12, "{q:?} {m:?}");
                assert!((want[1] - got[1]).abs() < 1e-12, "{q:?} {m:?}");
            }
        }
        assert!(lip_discrete_gains(w, 0.0, &[real_pole(-1.0); 2], Discretization::Euler).is_err());
    }

    #[test]
    fn lip_gains_match_ackermann() {
        // (5.28) is A = [[0,1],[w^2,0]], b = [0,-w^2] with u = -k1 x - k2 xdot.
        let w = crate::math::float::sqrt(9.81 / 0.279);
        let q = [real_pole(-1.0), real_pole(-0.2)];
        let [k1, k2] = lip_regulator_gains(w, &q).unwrap();
        let a = Matrix2::new(0.0, 1.0, w * w, 0.0);
        let b = Vector2::new(0.0, -w * w);
        let k = ackermann2(&a, &b, &[q[0] * w, q[1] * w]).unwrap();
        assert!((k[0] - k1).abs() < 1e-12 && (k[1] - k2).abs() < 1e-12);
        assert!((k1 - (-1.2)).abs() < 1e-15);
    }
}
