//! Helpers of the model tests' finite differences and comparisons.

use balance_core::model::{Model, integrate};
use nalgebra::DVector;

/// `q (+) v dt`: the configuration reached from `q` along the velocity `v`
/// (Pinocchio's `integrate`).
pub fn step(model: &Model, q: &DVector<f64>, v: &DVector<f64>, dt: f64) -> DVector<f64> {
    let mut out = q.clone();
    integrate(model, q.as_slice(), v.as_slice(), dt, out.as_mut_slice())
        .expect("q of nq and v of nv");
    out
}

/// Largest absolute entry of the difference of two sequences.
pub fn max_abs<'a>(
    a: impl IntoIterator<Item = &'a f64>,
    b: impl IntoIterator<Item = &'a f64>,
) -> f64 {
    a.into_iter()
        .zip(b)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max)
}
