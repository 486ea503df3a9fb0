//! The one seeded random stream of the tests and benches: xoshiro256++
//! (`rand_xoshiro`) seeded by `seed_from_u64`, uniform numbers in `[-1, 1)`.
//! Reproducible from the seed (proptest prints the seeds it draws).
//!
//! Declared by the tests that draw random problems (`mod random;`), by
//! `tests/model_support` and by the benches.
#![allow(dead_code)]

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
    pub fn next(&mut self) -> f64 {
        self.0.random_range(-1.0..1.0)
    }

    /// `n` numbers, uniform in `[-scale, scale)`.
    pub fn values(&mut self, n: usize, scale: f64) -> Vec<f64> {
        (0..n).map(|_| scale * self.next()).collect()
    }
}
