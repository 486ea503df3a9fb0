//! Helpers shared by the stabilizers' unit tests.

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
