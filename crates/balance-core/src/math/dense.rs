//! Allocation-free dense Cholesky factorization and solves on the leading
//! `n x n` block of a preallocated column-major matrix: the one
//! implementation behind the mass-matrix solves of forward dynamics, JSID's
//! null-space damping (5.128), the constrained dynamics and the
//! joint-torque-based distribution (5.129). The sizes vary with the number
//! of active contacts; the buffers are sized once for the capacity.
//!
//! The factorization is left-looking and column-oriented: every inner loop
//! runs down a column of the storage. It reads only the lower triangle of
//! the block and writes `L` (with `L L^T = A`) there; the strict upper
//! triangle is left as it was.

use crate::{Error, Result};
use nalgebra::DMatrix;

/// `Err(DimensionMismatch)` unless `a` holds an `n x n` leading block.
fn check_block(a: &DMatrix<f64>, n: usize, name: &'static str) -> Result<()> {
    if a.nrows() < n || a.ncols() < n {
        return Err(Error::DimensionMismatch {
            name,
            expected: n,
            got: a.nrows().min(a.ncols()),
        });
    }
    Ok(())
}

/// Factors the symmetric leading `n x n` block of `a` in place (see the
/// module docs). `Error::Singular { name }` if the block is not positive
/// definite (a pivot `<= 0` or not finite); `Error::DimensionMismatch` if
/// `a` is smaller than `n x n`.
pub(crate) fn cholesky_in_place(a: &mut DMatrix<f64>, n: usize, name: &'static str) -> Result<()> {
    check_block(a, n, name)?;
    let stride = a.nrows();
    let l = a.as_mut_slice();
    for c in 0..n {
        let (left, right) = l.split_at_mut(c * stride);
        let col_c = right.get_mut(c..n).ok_or(Error::Singular { name })?;
        for k in 0..c {
            let col_k = left
                .get(k * stride + c..k * stride + n)
                .ok_or(Error::Singular { name })?;
            let lck = col_k.first().copied().unwrap_or(0.0);
            if lck != 0.0 {
                for (x, y) in col_c.iter_mut().zip(col_k) {
                    *x -= y * lck;
                }
            }
        }
        let (pivot, below) = col_c.split_first_mut().ok_or(Error::Singular { name })?;
        let d = *pivot;
        if d.is_nan() || d <= 0.0 || !d.is_finite() {
            return Err(Error::Singular { name });
        }
        let d = crate::math::float::sqrt(d);
        *pivot = d;
        for x in below {
            *x /= d;
        }
    }
    Ok(())
}

/// Solves `L L^T x = b` in place on the first `n` entries of `b`, with the
/// factor of [`cholesky_in_place`] in the leading block of `l`.
/// `Error::DimensionMismatch` if `l` or `b` is too small.
pub(crate) fn cholesky_solve(l: &DMatrix<f64>, n: usize, b: &mut [f64]) -> Result<()> {
    check_block(l, n, "cholesky factor")?;
    let stride = l.nrows();
    let got = b.len();
    let x = b.get_mut(..n).ok_or(Error::DimensionMismatch {
        name: "cholesky right-hand side",
        expected: n,
        got,
    })?;
    let data = l.as_slice();
    let column = |k: usize| data.get(k * stride + k..k * stride + n).unwrap_or(&[]);
    // L y = b, column by column.
    for k in 0..n {
        let col = column(k);
        let (xk, rest) = x.split_at_mut(k + 1);
        if let (Some(xk), Some((d, below))) = (xk.last_mut(), col.split_first()) {
            *xk /= d;
            for (a, l_rk) in rest.iter_mut().zip(below) {
                *a -= l_rk * *xk;
            }
        }
    }
    // L^T x = y, dot products down the columns.
    for r in (0..n).rev() {
        let col = column(r);
        let (head, tail) = x.split_at_mut(r + 1);
        if let (Some(xr), Some((d, below))) = (head.last_mut(), col.split_first()) {
            let s: f64 = tail.iter().zip(below).map(|(a, b)| a * b).sum();
            *xr = (*xr - s) / d;
        }
    }
    Ok(())
}

/// [`cholesky_solve`] on rows `0..n` of column `col` of `b`.
pub(crate) fn cholesky_solve_column(
    l: &DMatrix<f64>,
    n: usize,
    b: &mut DMatrix<f64>,
    col: usize,
) -> Result<()> {
    let rows = b.nrows();
    let column = b
        .as_mut_slice()
        .get_mut(col * rows..(col + 1) * rows)
        .ok_or(Error::DimensionMismatch {
            name: "cholesky right-hand side column",
            expected: col + 1,
            got: 0,
        })?;
    cholesky_solve(l, n, column)
}

/// `x <- L^-1 x` on rows `0..n` of column `col` of `b` (the forward half of
/// [`cholesky_solve`]).
pub(crate) fn lower_solve_column(
    l: &DMatrix<f64>,
    n: usize,
    b: &mut DMatrix<f64>,
    col: usize,
) -> Result<()> {
    check_block(l, n, "cholesky factor")?;
    let stride = l.nrows();
    let rows = b.nrows();
    let x = b
        .as_mut_slice()
        .get_mut(col * rows..col * rows + n.min(rows))
        .filter(|x| x.len() == n)
        .ok_or(Error::DimensionMismatch {
            name: "cholesky right-hand side column",
            expected: n,
            got: rows,
        })?;
    let data = l.as_slice();
    for k in 0..n {
        let col = data.get(k * stride + k..k * stride + n).unwrap_or(&[]);
        let (xk, rest) = x.split_at_mut(k + 1);
        if let (Some(xk), Some((d, below))) = (xk.last_mut(), col.split_first()) {
            *xk /= d;
            for (a, l_rk) in rest.iter_mut().zip(below) {
                *a -= l_rk * *xk;
            }
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use alloc::vec::Vec;

    /// A symmetric positive definite `n x n` matrix inside a larger buffer.
    fn spd(n: usize, pad: usize) -> (DMatrix<f64>, DMatrix<f64>) {
        let b = DMatrix::from_fn(n, n, |i, j| ((3 * i + 5 * j) % 7) as f64 - 3.0);
        let a = &b * b.transpose() + DMatrix::identity(n, n) * 0.5;
        let mut buf = DMatrix::from_element(n + pad, n + pad, 99.0);
        buf.view_mut((0, 0), (n, n)).copy_from(&a);
        (a, buf)
    }

    #[test]
    fn factor_and_solve_on_a_leading_block() {
        let n = 6;
        let (a, mut buf) = spd(n, 3);
        cholesky_in_place(&mut buf, n, "A").unwrap();
        let l = buf.view((0, 0), (n, n)).lower_triangle();
        assert!((&l * l.transpose() - &a).amax() < 1e-12);
        // The strict upper triangle and the padding are untouched.
        assert_eq!(buf[(0, n - 1)], a[(0, n - 1)]);
        assert_eq!(buf[(n, n)], 99.0);
        let x_true: Vec<f64> = (0..n).map(|i| i as f64 - 2.5).collect();
        let mut b: Vec<f64> = (&a * DMatrix::from_column_slice(n, 1, &x_true))
            .iter()
            .copied()
            .collect();
        b.push(7.0);
        cholesky_solve(&buf, n, &mut b).unwrap();
        for (x, t) in b.iter().zip(&x_true) {
            assert!((x - t).abs() < 1e-10, "{x} vs {t}");
        }
        assert_eq!(b[n], 7.0);
        // Column solves agree with the vector solve.
        let mut m = DMatrix::zeros(n + 1, 2);
        m.view_mut((0, 1), (n, 1))
            .copy_from(&(&a * DMatrix::from_column_slice(n, 1, &x_true)));
        cholesky_solve_column(&buf, n, &mut m, 1).unwrap();
        for (i, t) in x_true.iter().enumerate() {
            assert!((m[(i, 1)] - t).abs() < 1e-10);
        }
        // The forward half alone: L y = b.
        let mut y = DMatrix::from_column_slice(n, 1, &x_true);
        let rhs = &l * &y;
        y.copy_from(&rhs);
        lower_solve_column(&buf, n, &mut y, 0).unwrap();
        for (i, t) in x_true.iter().enumerate() {
            assert!((y[(i, 0)] - t).abs() < 1e-10);
        }
    }

    #[test]
    fn indefinite_and_undersized_inputs_are_errors() {
        let mut a = DMatrix::from_row_slice(2, 2, &[1.0, 2.0, 2.0, 1.0]);
        assert_eq!(
            cholesky_in_place(&mut a, 2, "A"),
            Err(Error::Singular { name: "A" })
        );
        let mut nan = DMatrix::from_element(2, 2, f64::NAN);
        assert!(cholesky_in_place(&mut nan, 2, "A").is_err());
        let mut small = DMatrix::identity(2, 2);
        assert!(matches!(
            cholesky_in_place(&mut small, 3, "A"),
            Err(Error::DimensionMismatch { .. })
        ));
        let l = DMatrix::identity(3, 3);
        assert!(cholesky_solve(&l, 3, &mut [1.0, 2.0]).is_err());
        let mut b = DMatrix::zeros(3, 1);
        assert!(cholesky_solve_column(&l, 3, &mut b, 1).is_err());
        assert!(lower_solve_column(&l, 3, &mut DMatrix::zeros(2, 1), 0).is_err());
    }
}
