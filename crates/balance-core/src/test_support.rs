//! Fixtures and helpers shared by the unit tests.

use crate::contact::Contact;
use crate::math::ConvexPolygon;
use crate::{Error, Result, Vec3};
use nalgebra::Matrix3;

/// The HOAP-2 foot BoS `(58, -40, 31.5, -31.5)` mm about the ankle (5.10.4).
pub(crate) fn foot_bos() -> ConvexPolygon {
    ConvexPolygon::rectangle(-0.040, 0.058, -0.0315, 0.0315).unwrap()
}

/// A flat HOAP-2 sole ([`foot_bos`]) at `origin`, world-aligned axes,
/// friction `mu = 0.7`, torsional coefficient `0.02`.
pub(crate) fn flat_foot(origin: Vec3) -> Contact {
    Contact::plane(origin, Matrix3::identity(), foot_bos(), 0.7, 0.02).unwrap()
}

/// `omega = sqrt(g/z_g)` of data set (5.17) (`z_g = 0.279 m`), 1/s.
pub(crate) fn omega() -> f64 {
    (9.81_f64 / 0.279).sqrt()
}

/// One classical Runge-Kutta step of `xdot = f(x)` with step `h`, for the
/// closed-loop simulations in the tests.
pub(crate) fn rk4<const N: usize>(
    x: [f64; N],
    h: f64,
    f: &mut impl FnMut(&[f64; N]) -> [f64; N],
) -> [f64; N] {
    let add = |a: &[f64; N], b: &[f64; N], s: f64| {
        let mut o = *a;
        for (oi, bi) in o.iter_mut().zip(b) {
            *oi += s * bi;
        }
        o
    };
    let k1 = f(&x);
    let k2 = f(&add(&x, &k1, h / 2.0));
    let k3 = f(&add(&x, &k2, h / 2.0));
    let k4 = f(&add(&x, &k3, h));
    let mut o = x;
    for i in 0..N {
        o[i] += h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
    }
    o
}

/// The name an [`Error::InvalidSetting`] carries; panics on any other
/// result (the settings tests: `assert_eq!(invalid(new(s)), "k_x")`).
pub(crate) fn invalid<T: core::fmt::Debug>(r: Result<T>) -> &'static str {
    match r {
        Err(Error::InvalidSetting { name, .. }) => name,
        other => panic!("expected an invalid setting, got {other:?}"),
    }
}

/// The name an [`Error::NonFinite`] carries; panics on any other result.
pub(crate) fn non_finite<T: core::fmt::Debug>(r: Result<T>) -> &'static str {
    match r {
        Err(Error::NonFinite { name }) => name,
        other => panic!("expected a non-finite input, got {other:?}"),
    }
}
