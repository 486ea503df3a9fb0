//! Allocation-free dense Cholesky on the leading `n x n` block of a
//! preallocated matrix (the sizes vary with the number of active contacts,
//! the buffers are sized for the capacity).
//!
//! Indexing: every index is below `n`, and callers pass `n` no larger than
//! the buffers they allocated at construction (checked by `fits`).
#![allow(clippy::indexing_slicing)]

use crate::{Error, Result};
use nalgebra::DMatrix;

/// Whether the leading `n x n` block exists in `a`.
pub(crate) fn fits(a: &DMatrix<f64>, n: usize) -> bool {
    a.nrows() >= n && a.ncols() >= n
}

/// Factors the symmetric leading block of `a` in place: its lower triangle
/// becomes `L` with `L L^T = A` (the upper triangle is left untouched).
/// `Error::Singular { name }` if the block is not positive definite.
pub(crate) fn cholesky_in_place(a: &mut DMatrix<f64>, n: usize, name: &'static str) -> Result<()> {
    if !fits(a, n) {
        return Err(Error::CapacityExceeded {
            name,
            capacity: a.nrows().min(a.ncols()),
        });
    }
    for c in 0..n {
        let mut d = a[(c, c)];
        for k in 0..c {
            d -= a[(c, k)] * a[(c, k)];
        }
        if d.is_nan() || d <= 0.0 || !d.is_finite() {
            return Err(Error::Singular { name });
        }
        let d = crate::math::float::sqrt(d);
        a[(c, c)] = d;
        for r in c + 1..n {
            let mut s = a[(r, c)];
            for k in 0..c {
                s -= a[(r, k)] * a[(c, k)];
            }
            a[(r, c)] = s / d;
        }
    }
    Ok(())
}

/// Solves `L L^T x = b` in place (`b` holds at least `n` entries) with the
/// factor of [`cholesky_in_place`].
pub(crate) fn cholesky_solve(l: &DMatrix<f64>, n: usize, b: &mut [f64]) {
    for r in 0..n {
        let mut s = b[r];
        for k in 0..r {
            s -= l[(r, k)] * b[k];
        }
        b[r] = s / l[(r, r)];
    }
    for r in (0..n).rev() {
        let mut s = b[r];
        for k in r + 1..n {
            s -= l[(k, r)] * b[k];
        }
        b[r] = s / l[(r, r)];
    }
}

/// Solves `L L^T x = b` for the column `col` of `b` (rows `0..n`) in place.
pub(crate) fn cholesky_solve_column(l: &DMatrix<f64>, n: usize, b: &mut DMatrix<f64>, col: usize) {
    for r in 0..n {
        let mut s = b[(r, col)];
        for k in 0..r {
            s -= l[(r, k)] * b[(k, col)];
        }
        b[(r, col)] = s / l[(r, r)];
    }
    for r in (0..n).rev() {
        let mut s = b[(r, col)];
        for k in r + 1..n {
            s -= l[(k, r)] * b[(k, col)];
        }
        b[(r, col)] = s / l[(r, r)];
    }
}

/// Checks a slice length.
pub(crate) fn check_len(name: &'static str, x: &[f64], n: usize) -> Result<()> {
    if x.len() != n {
        return Err(Error::DimensionMismatch {
            name,
            expected: n,
            got: x.len(),
        });
    }
    if !x.iter().all(|v| v.is_finite()) {
        return Err(Error::NonFinite { name });
    }
    Ok(())
}
