//! The one seeded random stream of the tests and benches: xoshiro256++
//! (`rand_xoshiro`) seeded by `seed_from_u64`, uniform numbers in `[-1, 1)`.
//! Reproducible from the seed (proptest prints the seeds it draws).

use balance_core::model::{Model, integrate};
use nalgebra::DVector;
use rand::{RngExt, SeedableRng};
use rand_xoshiro::Xoshiro256PlusPlus;

/// A seeded uniform stream.
pub struct Rng(Xoshiro256PlusPlus);

impl Rng {
    /// The stream of `seed`.
    pub fn new(seed: u64) -> Self {
        Self(Xoshiro256PlusPlus::seed_from_u64(seed))
    }

    /// The next number, uniform in `[-1, 1)`.
    // An endless stream of numbers, not an `Iterator` (which would need
    // `Option`s at every draw).
    #[allow(clippy::should_implement_trait)]
    pub fn next(&mut self) -> f64 {
        self.0.random_range(-1.0..1.0)
    }

    /// `n` numbers, uniform in `[-scale, scale)`.
    pub fn values(&mut self, n: usize, scale: f64) -> Vec<f64> {
        (0..n).map(|_| scale * self.next()).collect()
    }

    /// `n` numbers uniform in `[-scale, scale)`, as a vector.
    pub fn vector(&mut self, n: usize, scale: f64) -> DVector<f64> {
        DVector::from_fn(n, |_, _| scale * self.next())
    }

    /// A random configuration of `model`: `neutral (+) v`, `v` uniform in
    /// `[-1, 1)^nv` (Pinocchio's convention, unit base quaternion).
    pub fn config(&mut self, model: &Model) -> DVector<f64> {
        let q0 = model.neutral();
        let dv = self.vector(model.nv, 1.0);
        let mut q = q0.clone();
        integrate(model, q0.as_slice(), dv.as_slice(), 1.0, q.as_mut_slice())
            .expect("a model's neutral configuration and a vector of nv");
        q
    }

    /// A random state of `model`: a configuration ([`Self::config`]), then
    /// a velocity uniform in `[-v_scale, v_scale)^nv`.
    pub fn state(&mut self, model: &Model, v_scale: f64) -> (DVector<f64>, DVector<f64>) {
        let q = self.config(model);
        let v = self.vector(model.nv, v_scale);
        (q, v)
    }
}
