//! Characteristic points of the reduced models: the natural frequency
//! `omega`, the xCoM/ICP/CP (5.3), (5.12), (5.48), (5.55), the DCM (5.63),
//! the VRP and eCMP (5.71), (5.72), the CMP (5.59), (5.60), and the closed-form
//! solutions (5.16), (5.50) of the LIP under a constant CoP.
//!
//! # Frames and signs
//!
//! Right-handed, `x` forward, `y` left, `z` up, gravity `-g e_z`. In the
//! sagittal plane (1D) positions are along `x`. The centroidal moment `m_c`
//! is the moment about the CoM that the ground reaction exerts on the robot,
//! i.e. the rate of change of the centroidal angular momentum; in 1D it is
//! its `y` component.
//!
//! # omega: IP vs LIP
//!
//! The xCoM (5.3) and the capture point (5.48) are the same expression
//! `x_g + xdot_g/omega`; they differ only in omega: `omega_IP = sqrt(g/l)`
//! with the pendulum length `l` for the linearized IP-on-foot model
//! (section 5.3, [`omega_ip`]), and `omega = sqrt(g/z_g)` with the constant
//! CoM height for the LIP-on-cart model (5.15) ([`omega_lip`]). Data set
//! (5.17) prints `omega = 5.94 1/s` for `z_g = 0.279 m`; with `g = 9.81`
//! one gets 5.9297 1/s (see `docs/errata.md`), so omega is always computed.

use crate::error::{check_finite, finite, finite_vec, positive};
use crate::math::float::{cosh, exp, sinh, sqrt};
use crate::{Error, Result, Vec2, Vec3};

/// Natural angular frequency `omega_IP = sqrt(g/l)` (1/s) of the linearized
/// IP-on-foot model of length `l > 0` (m), used in (5.1)-(5.10).
///
/// ```
/// use balance_core::stability::points::omega_ip;
/// assert!((omega_ip(1.0, 9.81).unwrap() - 3.1321).abs() < 1e-4);
/// assert!(omega_ip(0.0, 9.81).is_err());
/// ```
pub fn omega_ip(l: f64, g: f64) -> Result<f64> {
    positive("l", l)?;
    positive("g", g)?;
    finite("omega", sqrt(g / l))
}

/// Natural angular frequency `omega = sqrt(g/z_g)` (1/s) of the LIP-on-cart
/// model (5.15) with constant CoM height `z_g > 0` (m).
///
/// Data set (5.17): `z_g = 0.279 m`, `g = 9.81` gives 5.9297 1/s (the chapter
/// prints 5.94).
///
/// ```
/// use balance_core::stability::points::omega_lip;
/// let w = omega_lip(0.279, 9.81).unwrap();
/// assert!((w - 5.9297).abs() < 1e-4); // rounds to 5.93; the chapter prints 5.94
/// ```
pub fn omega_lip(z_g: f64, g: f64) -> Result<f64> {
    positive("z_g", z_g)?;
    positive("g", g)?;
    finite("omega", sqrt(g / z_g))
}

/// The time-varying frequency of section 5.7 (cf. (4.14)), `omega(t) =
/// sqrt((zdd_g + g)/z_g)` (1/s), for a CoM at height `z_g > 0` (m) with
/// vertical acceleration `zdd_g` (m/s^2). Errors unless `zdd_g + g > 0`
/// (the vertical reaction must push; otherwise the feet leave the ground).
///
/// ```
/// use balance_core::stability::points::omega_time_varying;
/// let w = omega_time_varying(0.279, 0.0, 9.81).unwrap();
/// assert!((w - (9.81_f64 / 0.279).sqrt()).abs() < 1e-15);
/// assert!(omega_time_varying(0.279, -9.81, 9.81).is_err());
/// ```
pub fn omega_time_varying(z_g: f64, zdd_g: f64, g: f64) -> Result<f64> {
    positive("z_g", z_g)?;
    finite("zdd_g", zdd_g)?;
    positive("g", g)?;
    let num = zdd_g + g;
    if num <= 0.0 {
        return Err(Error::InvalidSetting {
            name: "zdd_g",
            reason: "zdd_g + g must be > 0",
        });
    }
    finite("omega", sqrt(num / z_g))
}

/// The extrapolated CoM (xCoM) / instantaneous capture point (ICP) in 1D,
/// (5.3): `x_ex = x_g + xdot_g/omega` (m), with the gCoM position `x_g` (m),
/// velocity `xdot_g` (m/s) and `omega > 0` (1/s).
///
/// ```
/// use balance_core::stability::points::xcom;
/// assert!((xcom(0.01, 0.5, 5.0).unwrap() - 0.11).abs() < 1e-15);
/// ```
pub fn xcom(x_g: f64, xdot_g: f64, omega: f64) -> Result<f64> {
    check_finite!(x_g, xdot_g);
    positive("omega", omega)?;
    finite("x_ex", x_g + xdot_g / omega)
}

/// The xCoM / ICP in 2D, (5.12) and (5.55): `r_ex = r_g + rdot_g/omega` (m,
/// ground plane).
///
/// ```
/// use balance_core::{stability::points::xcom_2d, Vec2};
/// let r = xcom_2d(&Vec2::new(0.0, 0.01), &Vec2::new(0.5, -0.1), 5.0).unwrap();
/// assert!((r - Vec2::new(0.1, -0.01)).norm() < 1e-15);
/// ```
pub fn xcom_2d(r_g: &Vec2, rdot_g: &Vec2, omega: f64) -> Result<Vec2> {
    check_finite!(r_g, rdot_g);
    positive("omega", omega)?;
    let r = r_g + rdot_g / omega;
    finite_vec("r_ex", &r)?;
    Ok(r)
}

/// The capture point (5.48): the constant CoP `x_p = x_g0 + v_g0/omega` (m)
/// at which the LIP-on-cart model comes to rest, (5.45), (5.46). The same
/// expression as the xCoM (5.3) ([`xcom`]); use [`omega_lip`] for the LIP
/// (the CP of \[122\]) and [`omega_ip`] for the linearized IP (the xCoM of
/// \[52\]).
///
/// ```
/// use balance_core::stability::points::{capture_point, lip_closed_form};
/// let w = 5.93;
/// let cp = capture_point(0.0, 0.3, w).unwrap();
/// let (x, v) = lip_closed_form(0.0, 0.3, cp, w, 4.0).unwrap();
/// assert!((x - cp).abs() < 1e-6 && v.abs() < 1e-6);
/// ```
pub fn capture_point(x_g0: f64, v_g0: f64, omega: f64) -> Result<f64> {
    xcom(x_g0, v_g0, omega)
}

/// The xCoM rate (5.8) (with a CMP in place of the CoP: (5.61)),
/// `xdot_ex = omega (x_ex - x_p)` (m/s).
///
/// ```
/// use balance_core::stability::points::xcom_rate;
/// assert!((xcom_rate(0.05, 0.03, 5.0).unwrap() - 0.1).abs() < 1e-15);
/// ```
pub fn xcom_rate(x_ex: f64, x_p: f64, omega: f64) -> Result<f64> {
    check_finite!(x_ex, x_p);
    positive("omega", omega)?;
    finite("xdot_ex", omega * (x_ex - x_p))
}

/// The divergent component of motion (DCM) in 3D, (5.63): `r_X = r_C +
/// rdot_C/omega_X` (m, world frame), with the CoM position `r_C` (m),
/// velocity `rdot_C` (m/s) and the constant DCM frequency `omega_X > 0`
/// (1/s, `omega_X = sqrt(g/z_vrp)` by (5.70)).
///
/// ```
/// use balance_core::{stability::points::dcm, Vec3};
/// let x = dcm(&Vec3::new(0.0, 0.0, 0.3), &Vec3::new(0.5, 0.0, 0.1), 5.0).unwrap();
/// assert!((x - Vec3::new(0.1, 0.0, 0.32)).norm() < 1e-15);
/// ```
pub fn dcm(r_c: &Vec3, rdot_c: &Vec3, omega_x: f64) -> Result<Vec3> {
    check_finite!(r_c, rdot_c);
    positive("omega_x", omega_x)?;
    let r = r_c + rdot_c / omega_x;
    finite_vec("r_x", &r)?;
    Ok(r)
}

/// The constant VRP height `z_vrp = g/omega_X^2` (m) of (5.70).
///
/// ```
/// use balance_core::stability::points::z_vrp;
/// assert!((z_vrp((9.81_f64 / 0.279).sqrt(), 9.81).unwrap() - 0.279).abs() < 1e-12);
/// ```
pub fn z_vrp(omega_x: f64, g: f64) -> Result<f64> {
    positive("omega_x", omega_x)?;
    positive("g", g)?;
    finite("z_vrp", g / (omega_x * omega_x))
}

/// The virtual repellent point from the DCM and its rate, by solving (5.72)
/// `rdot_X = omega_X (r_X - r_vrp)`: `r_vrp = r_X - rdot_X/omega_X` (m).
///
/// ```
/// use balance_core::{stability::points::vrp_from_dcm, Vec3};
/// let v = vrp_from_dcm(&Vec3::new(0.1, 0.0, 0.3), &Vec3::new(0.5, 0.0, 0.0), 5.0).unwrap();
/// assert!((v - Vec3::new(0.0, 0.0, 0.3)).norm() < 1e-15);
/// ```
pub fn vrp_from_dcm(r_x: &Vec3, rdot_x: &Vec3, omega_x: f64) -> Result<Vec3> {
    check_finite!(r_x, rdot_x);
    positive("omega_x", omega_x)?;
    let r = r_x - rdot_x / omega_x;
    finite_vec("r_vrp", &r)?;
    Ok(r)
}

/// The enhanced CMP from the VRP, (5.71): `r_ecmp = r_vrp - z_vrp e_z` with
/// `z_vrp = g/omega_X^2` (m).
///
/// ```
/// use balance_core::{stability::points::ecmp_from_vrp, Vec3};
/// let w = (9.81_f64 / 0.279).sqrt();
/// let e = ecmp_from_vrp(&Vec3::new(0.02, 0.01, 0.279), w, 9.81).unwrap();
/// assert!((e - Vec3::new(0.02, 0.01, 0.0)).norm() < 1e-12);
/// ```
pub fn ecmp_from_vrp(r_vrp: &Vec3, omega_x: f64, g: f64) -> Result<Vec3> {
    finite_vec("r_vrp", r_vrp)?;
    let z = z_vrp(omega_x, g)?;
    Ok(Vec3::new(r_vrp.x, r_vrp.y, r_vrp.z - z))
}

/// The centroidal moment pivot in 1D (sagittal plane), (5.59), (5.60):
/// `x_cmp = x_p + m_c/(M g)` (m), with the CoP `x_p` (m), the centroidal
/// moment `m_c` (N m) about `+y`, the total mass `M > 0` (kg) and `g > 0`.
///
/// Sign, from the moment balance about the CoM (flat ground, `zdd_g << g`
/// so `f_z = M g`): the GRF `f` acts at `(x_p, 0)`, the CoM is at
/// `(x_g, z_g)`, so `m_y = [(r_p - r_C) x f]_y = -z_g f_x - (x_p - x_g) f_z`.
/// The CMP is where the line through the CoM parallel to `f` meets the
/// ground, `x_cmp = x_g - z_g f_x/f_z`; eliminating `f_x` gives `m_y = f_z
/// (x_cmp - x_p)`. A positive (forward-pitching) moment moves the CMP ahead
/// of the CoP and so decelerates a forward-moving CoM, by (5.58).
///
/// ```
/// use balance_core::stability::points::cmp;
/// let x = cmp(0.01, 2.0, 7.0, 9.81).unwrap();
/// assert!((x - (0.01 + 2.0 / 68.67)).abs() < 1e-12);
/// ```
pub fn cmp(x_p: f64, m_c: f64, mass: f64, g: f64) -> Result<f64> {
    check_finite!(x_p, m_c);
    positive("mass", mass)?;
    positive("g", g)?;
    finite("x_cmp", x_p + m_c / (mass * g))
}

/// The CMP in 2D, (5.59), (5.60) with the moment balance of [`cmp`] applied
/// in both vertical planes: `r_cmp = r_p + (m_y, -m_x)/(M g)` (m), where
/// `m_c = (m_x, m_y)` (N m) are the horizontal components of the centroidal
/// moment. The `x` shift has the sign of `m_y` (as in 1D); the `y` shift has
/// the sign of `-m_x` (a positive roll moment about `+x` moves the CMP to
/// the right). In vector form `r_cmp - r_p = (m_c x e_z)/(M g)`.
///
/// ```
/// use balance_core::{stability::points::cmp_2d, Vec2};
/// let r = cmp_2d(&Vec2::zeros(), &Vec2::new(1.0, 2.0), 1.0, 10.0).unwrap();
/// assert!((r - Vec2::new(0.2, -0.1)).norm() < 1e-15);
/// ```
pub fn cmp_2d(r_p: &Vec2, m_c: &Vec2, mass: f64, g: f64) -> Result<Vec2> {
    check_finite!(r_p, m_c);
    positive("mass", mass)?;
    positive("g", g)?;
    let f_z = mass * g;
    let r = r_p + Vec2::new(m_c.y, -m_c.x) / f_z;
    finite_vec("r_cmp", &r)?;
    Ok(r)
}

/// The closed-form solution (5.16) of the LIP (5.15) under a constant CoP
/// `x_p`: returns `(x_g(t), xdot_g(t))` (m, m/s) from `(x_g0, v_g0)` after
/// time `t` (s, any sign), with `omega > 0`. Errors if the solution
/// overflows (`|omega t|` beyond about 700).
///
/// ```
/// use balance_core::stability::points::lip_closed_form;
/// // At rest over the CoP: an equilibrium.
/// let (x, v) = lip_closed_form(0.02, 0.0, 0.02, 5.93, 1.0).unwrap();
/// assert!((x - 0.02).abs() < 1e-12 && v.abs() < 1e-12);
/// ```
pub fn lip_closed_form(x_g0: f64, v_g0: f64, x_p: f64, omega: f64, t: f64) -> Result<(f64, f64)> {
    check_finite!(x_g0, v_g0, x_p);
    positive("omega", omega)?;
    finite("t", t)?;
    let wt = omega * t;
    let (c, s) = (cosh(wt), sinh(wt));
    // (5.16), written relative to the CoP: (1 - cosh) x_p + cosh x_g0 = x_p + cosh (x_g0 - x_p).
    let d = x_g0 - x_p;
    let x = x_p + c * d + s * v_g0 / omega;
    let v = omega * s * d + c * v_g0;
    if x.is_finite() && v.is_finite() {
        Ok((x, v))
    } else {
        Err(Error::InvalidSetting {
            name: "t",
            reason: "omega * t too large: the solution overflows",
        })
    }
}

/// The closed-form xCoM (5.50) under a constant CoP (or CP/CMP) `x_p`:
/// `x_ex(t) = (x_ex0 - x_p) e^{omega t} + x_p` (m). Errors on overflow.
///
/// ```
/// use balance_core::stability::points::xcom_closed_form;
/// let x = xcom_closed_form(0.06, 0.01, 5.0, 0.2).unwrap();
/// assert!((x - (0.05 * 1f64.exp() + 0.01)).abs() < 1e-15);
/// ```
pub fn xcom_closed_form(x_ex0: f64, x_p: f64, omega: f64, t: f64) -> Result<f64> {
    check_finite!(x_ex0, x_p);
    positive("omega", omega)?;
    finite("t", t)?;
    let x = (x_ex0 - x_p) * exp(omega * t) + x_p;
    if x.is_finite() {
        Ok(x)
    } else {
        Err(Error::InvalidSetting {
            name: "t",
            reason: "omega * t too large: the solution overflows",
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::GRAVITY;
    use proptest::prelude::*;

    /// One RK4 step of (5.15) with a CoP given as a function of time.
    fn rk4(x: f64, v: f64, t: f64, h: f64, w: f64, x_p: &dyn Fn(f64) -> f64) -> (f64, f64) {
        let f = |t: f64, x: f64, v: f64| (v, w * w * (x - x_p(t)));
        let (k1x, k1v) = f(t, x, v);
        let (k2x, k2v) = f(t + h / 2.0, x + h / 2.0 * k1x, v + h / 2.0 * k1v);
        let (k3x, k3v) = f(t + h / 2.0, x + h / 2.0 * k2x, v + h / 2.0 * k2v);
        let (k4x, k4v) = f(t + h, x + h * k3x, v + h * k3v);
        (
            x + h / 6.0 * (k1x + 2.0 * k2x + 2.0 * k3x + k4x),
            v + h / 6.0 * (k1v + 2.0 * k2v + 2.0 * k3v + k4v),
        )
    }

    #[test]
    fn omega_of_data_set_5_17() {
        // The chapter prints 5.94 1/s; sqrt(9.81/0.279) = 5.9297 1/s.
        let w = omega_lip(0.279, GRAVITY).unwrap();
        // Rounded to two decimals it is 5.93, just below the brief's
        // nominal [5.93, 5.94] band and not the printed 5.94.
        assert!(w > 5.929 && w < 5.94, "{w}");
        assert_eq!((w * 100.0).round(), 593.0);
        assert!((w - 5.9297).abs() < 5e-5);
        assert_eq!(omega_ip(0.279, GRAVITY).unwrap(), w);
    }

    #[test]
    fn time_varying_omega_grows_with_upward_acceleration() {
        let w0 = omega_time_varying(0.279, 0.0, GRAVITY).unwrap();
        let w1 = omega_time_varying(0.279, 2.0, GRAVITY).unwrap();
        assert!(w1 > w0);
        assert!((w1 - sqrt(11.81 / 0.279)).abs() < 1e-12);
        assert!(omega_time_varying(0.279, -20.0, GRAVITY).is_err());
        assert!(omega_time_varying(-0.279, 0.0, GRAVITY).is_err());
    }

    #[test]
    fn xcom_obeys_5_8_under_constant_and_time_varying_cop() {
        let w = omega_lip(0.279, GRAVITY).unwrap();
        let constant = |_t: f64| 0.02;
        let varying = |t: f64| 0.03 * (4.0 * t).sin() - 0.01 * t;
        for x_p in [&constant as &dyn Fn(f64) -> f64, &varying] {
            let h = 1e-4;
            let (mut x, mut v, mut t) = (0.01, 0.15, 0.0);
            let mut hist = [(0.0, 0.0, 0.0); 3];
            let mut checked = 0;
            for k in 0..6000 {
                hist = [hist[1], hist[2], (t, x, v)];
                if k >= 2 {
                    // Central difference of x_ex at hist[1].
                    let xe = |(_, x, v): (f64, f64, f64)| xcom(x, v, w).unwrap();
                    let d = (xe(hist[2]) - xe(hist[0])) / (2.0 * h);
                    let (t1, x1, v1) = hist[1];
                    let rhs = xcom_rate(xcom(x1, v1, w).unwrap(), x_p(t1), w).unwrap();
                    assert!((d - rhs).abs() < 1e-6 * (1.0 + rhs.abs()), "{d} vs {rhs}");
                    checked += 1;
                }
                (x, v) = rk4(x, v, t, h, w, x_p);
                t += h;
            }
            assert!(checked > 5000);
        }
    }

    #[test]
    fn closed_form_matches_rk4_and_xcom_closed_form() {
        let w = omega_lip(0.279, GRAVITY).unwrap();
        let (x0, v0, x_p) = (0.01, 0.2, -0.03);
        let h = 1e-4;
        let (mut x, mut v) = (x0, v0);
        for _ in 0..5000 {
            (x, v) = rk4(x, v, 0.0, h, w, &|_| x_p);
        }
        let (xc, vc) = lip_closed_form(x0, v0, x_p, w, 0.5).unwrap();
        assert!((x - xc).abs() < 1e-9 && (v - vc).abs() < 1e-8);
        let xe = xcom_closed_form(xcom(x0, v0, w).unwrap(), x_p, w, 0.5).unwrap();
        assert!((xe - xcom(xc, vc, w).unwrap()).abs() < 1e-12);
        assert!(lip_closed_form(x0, v0, x_p, w, 1e4).is_err());
        assert!(xcom_closed_form(0.1, 0.0, w, 1e4).is_err());
    }

    #[test]
    fn dcm_vrp_ecmp_are_consistent_with_5_72_and_5_73() {
        // A CoM on the LIP: constant height, DCM rate from (5.72) with the
        // VRP at the CMP lifted by z_vrp.
        let w = omega_lip(0.279, GRAVITY).unwrap();
        let r_c = Vec3::new(0.01, -0.02, 0.279);
        let v_c = Vec3::new(0.2, 0.1, 0.0);
        let x = dcm(&r_c, &v_c, w).unwrap();
        // LIP: a_C = w^2 (r_g - r_p) horizontally, zero vertically.
        let r_p = Vec3::new(0.03, 0.0, 0.0);
        let a_c = Vec3::new(w * w * (r_c.x - r_p.x), w * w * (r_c.y - r_p.y), 0.0);
        let xdot = v_c + a_c / w; // (5.65)
        let vrp = vrp_from_dcm(&x, &xdot, w).unwrap();
        let ecmp = ecmp_from_vrp(&vrp, w, GRAVITY).unwrap();
        assert!((ecmp - r_p).norm() < 1e-12, "{ecmp}");
        // (5.73): f_C = M w^2 (r_C - r_vrp) + M g e_z equals M (a_C + g e_z).
        let f = (r_c - vrp) * (w * w) + Vec3::new(0.0, 0.0, GRAVITY);
        assert!((f - (a_c + Vec3::new(0.0, 0.0, GRAVITY))).norm() < 1e-10);
    }

    #[test]
    fn cmp_sign_from_moment_balance() {
        // Build a GRF at the CoP whose line misses the CoM, compute m_y and
        // the CMP geometrically, and compare with (5.59).
        let (mass, g) = (7.0, GRAVITY);
        let (x_g, z_g, x_p) = (0.01, 0.279, 0.03);
        let (f_x, f_z) = (-1.5, mass * g);
        let m_y = -z_g * f_x - (x_p - x_g) * f_z;
        let x_cmp_geo = x_g - z_g * f_x / f_z;
        assert!((cmp(x_p, m_y, mass, g).unwrap() - x_cmp_geo).abs() < 1e-15);
        // 2D: roll moment m_x = [(r_p - r_C) x f]_x = r_y f_z - r_z f_y.
        let (y_g, y_p, f_y) = (0.0, -0.01, 0.7);
        let m_x = (y_p - y_g) * f_z - (-z_g) * f_y;
        let y_cmp_geo = y_g - z_g * f_y / f_z;
        let r = cmp_2d(&Vec2::new(x_p, y_p), &Vec2::new(m_x, m_y), mass, g).unwrap();
        assert!((r - Vec2::new(x_cmp_geo, y_cmp_geo)).norm() < 1e-15);
    }

    proptest! {
        #[test]
        fn no_panic_on_any_input(
            a in prop::num::f64::ANY, b in prop::num::f64::ANY,
            c in prop::num::f64::ANY, d in prop::num::f64::ANY,
            e in prop::num::f64::ANY,
        ) {
            let _ = omega_ip(a, b);
            let _ = omega_lip(a, b);
            let _ = omega_time_varying(a, b, c);
            let _ = xcom(a, b, c);
            let _ = xcom_2d(&Vec2::new(a, b), &Vec2::new(c, d), e);
            let _ = capture_point(a, b, c);
            let _ = xcom_rate(a, b, c);
            let _ = dcm(&Vec3::new(a, b, c), &Vec3::new(d, e, a), b);
            let _ = z_vrp(a, b);
            let _ = vrp_from_dcm(&Vec3::new(a, b, c), &Vec3::new(d, e, a), b);
            let _ = ecmp_from_vrp(&Vec3::new(a, b, c), d, e);
            let _ = cmp(a, b, c, d);
            let _ = cmp_2d(&Vec2::new(a, b), &Vec2::new(c, d), e, a);
            let _ = lip_closed_form(a, b, c, d, e);
            let _ = xcom_closed_form(a, b, c, d);
        }

        #[test]
        fn ok_results_are_finite(
            a in -1e3..1e3f64, b in -1e3..1e3f64, c in -1e3..1e3f64, w in 1e-3..1e3f64, t in -1.0..1.0f64,
        ) {
            if let Ok((x, v)) = lip_closed_form(a, b, c, w, t) {
                prop_assert!(x.is_finite() && v.is_finite());
            }
            prop_assert!(xcom(a, b, w).unwrap().is_finite());
        }
    }
}
