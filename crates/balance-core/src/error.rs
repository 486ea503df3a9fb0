//! The crate's single error type.

use core::fmt;

/// Everything a caller of `balance-core` can get wrong, as values to match on.
///
/// Non-convergence of an iterative method is reported as a variant too, so
/// that no call ever returns a silently wrong answer.
#[derive(Debug, Clone, Copy, PartialEq)]
#[non_exhaustive]
pub enum Error {
    /// An input or setting was NaN or infinite.
    NonFinite {
        /// Name of the offending argument or setting.
        name: &'static str,
    },
    /// A setting is outside its admissible range (e.g. a gain condition of
    /// the chapter is violated).
    InvalidSetting {
        /// Name of the offending setting.
        name: &'static str,
        /// What the admissible range is.
        reason: &'static str,
    },
    /// A polygon could not be built from the given vertices.
    Polygon(PolygonError),
    /// A fixed capacity would be exceeded.
    CapacityExceeded {
        /// What is full.
        name: &'static str,
        /// The capacity.
        capacity: usize,
    },
    /// Sizes of inputs do not match.
    DimensionMismatch {
        /// Name of the offending argument.
        name: &'static str,
        /// Expected length.
        expected: usize,
        /// Actual length.
        got: usize,
    },
    /// An iterative construction did not terminate within its bound.
    NotConverged {
        /// What did not converge.
        name: &'static str,
        /// Iterations performed.
        iterations: usize,
    },
    /// A problem (LP, QP, pole placement) has no solution.
    Infeasible {
        /// What was infeasible.
        name: &'static str,
    },
    /// A matrix that must be inverted is singular (or numerically so).
    Singular {
        /// Which matrix.
        name: &'static str,
    },
}

/// Why a set of vertices is not an admissible convex polygon.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[non_exhaustive]
pub enum PolygonError {
    /// Fewer than three distinct vertices.
    TooFewVertices,
    /// All vertices lie on one line (zero area).
    Collinear,
    /// The vertex sequence is not convex (or self-intersecting).
    NotConvex,
    /// A vertex coordinate is NaN or infinite.
    NonFinite,
    /// More vertices than [`crate::math::MAX_VERTICES`].
    TooManyVertices,
}

/// Result alias with the crate's [`Error`].
pub type Result<T> = core::result::Result<T, Error>;

impl From<PolygonError> for Error {
    fn from(e: PolygonError) -> Self {
        Error::Polygon(e)
    }
}

impl fmt::Display for PolygonError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let s = match self {
            PolygonError::TooFewVertices => "fewer than 3 distinct vertices",
            PolygonError::Collinear => "vertices are collinear",
            PolygonError::NotConvex => "vertices do not form a convex polygon",
            PolygonError::NonFinite => "vertex coordinate is not finite",
            PolygonError::TooManyVertices => "too many vertices",
        };
        f.write_str(s)
    }
}

impl fmt::Display for Error {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Error::NonFinite { name } => write!(f, "{name}: value is not finite"),
            Error::InvalidSetting { name, reason } => write!(f, "{name}: {reason}"),
            Error::Polygon(e) => write!(f, "polygon: {e}"),
            Error::CapacityExceeded { name, capacity } => {
                write!(f, "{name}: capacity {capacity} exceeded")
            }
            Error::DimensionMismatch {
                name,
                expected,
                got,
            } => write!(f, "{name}: expected length {expected}, got {got}"),
            Error::NotConverged { name, iterations } => {
                write!(f, "{name}: did not converge in {iterations} iterations")
            }
            Error::Infeasible { name } => write!(f, "{name}: problem is infeasible"),
            Error::Singular { name } => write!(f, "{name}: matrix is singular"),
        }
    }
}

impl core::error::Error for Error {}
impl core::error::Error for PolygonError {}

/// Returns `Err(NonFinite)` unless `x` is finite.
#[inline]
#[allow(dead_code)] // validation helpers shared by the stabilizers
pub(crate) fn finite(name: &'static str, x: f64) -> Result<f64> {
    if x.is_finite() {
        Ok(x)
    } else {
        Err(Error::NonFinite { name })
    }
}

/// Returns `Err(NonFinite)` unless every entry of `v` (a vector, a matrix or
/// a scalar) is finite.
#[inline]
#[allow(dead_code)] // validation helpers shared by the stabilizers
pub(crate) fn finite_vec<T: Finite + ?Sized>(name: &'static str, v: &T) -> Result<()> {
    if v.all_finite() {
        Ok(())
    } else {
        Err(Error::NonFinite { name })
    }
}

/// Values whose entries can be checked for finiteness: scalars and
/// fixed-size vectors and matrices (the per-tick inputs).
pub(crate) trait Finite {
    /// Whether every entry is finite.
    fn all_finite(&self) -> bool;
}

impl Finite for f64 {
    #[inline]
    fn all_finite(&self) -> bool {
        self.is_finite()
    }
}

impl<const R: usize, const C: usize> Finite for nalgebra::SMatrix<f64, R, C> {
    #[inline]
    fn all_finite(&self) -> bool {
        self.iter().all(|x| x.is_finite())
    }
}

impl<T: Finite + ?Sized> Finite for &T {
    #[inline]
    fn all_finite(&self) -> bool {
        (**self).all_finite()
    }
}

/// Returns early with `Err(NonFinite)` naming the first argument (by its
/// identifier) that has a non-finite entry: `check_finite!(r_g, rdot_g)`
/// checks `r_g`, then `rdot_g`.
macro_rules! check_finite {
    ($($x:ident),+ $(,)?) => {
        $($crate::error::finite_vec(stringify!($x), &$x)?;)+
    };
}
pub(crate) use check_finite;

/// Returns `Err(DimensionMismatch)` unless the length `got` is `expected`.
#[inline]
#[allow(dead_code)] // used by the `alloc` modules and the LIP batch
pub(crate) fn length(name: &'static str, got: usize, expected: usize) -> Result<()> {
    if got == expected {
        Ok(())
    } else {
        Err(Error::DimensionMismatch {
            name,
            expected,
            got,
        })
    }
}

/// Returns `Err(DimensionMismatch)` unless `x` has length `n`, and
/// `Err(NonFinite)` unless every entry is finite (the input check of the
/// run-time-sized algorithms: `q`, `v`, torques, gains).
#[inline]
#[allow(dead_code)] // used by the `alloc` modules only
pub(crate) fn finite_slice(name: &'static str, x: &[f64], n: usize) -> Result<()> {
    length(name, x.len(), n)?;
    if x.iter().all(|v| v.is_finite()) {
        Ok(())
    } else {
        Err(Error::NonFinite { name })
    }
}

/// Returns `Err(InvalidSetting)` unless `x` is finite and strictly positive.
#[inline]
#[allow(dead_code)] // validation helpers shared by the stabilizers
pub(crate) fn positive(name: &'static str, x: f64) -> Result<f64> {
    finite(name, x)?;
    if x > 0.0 {
        Ok(x)
    } else {
        Err(Error::InvalidSetting {
            name,
            reason: "must be > 0",
        })
    }
}

/// Returns `Err(InvalidSetting)` unless `x` is finite and `>= 0`.
#[inline]
#[allow(dead_code)] // validation helpers shared by the stabilizers
pub(crate) fn nonnegative(name: &'static str, x: f64) -> Result<f64> {
    finite(name, x)?;
    if x >= 0.0 {
        Ok(x)
    } else {
        Err(Error::InvalidSetting {
            name,
            reason: "must be >= 0",
        })
    }
}

/// Checks a 1D BoS `[lo, hi]` given as `(name, value)` pairs (m):
/// `Err(NonFinite)` for a non-finite end, `Err(InvalidSetting)` with the
/// `(name, reason)` of `invalid` unless `lo < hi`.
#[inline]
#[allow(dead_code)] // validation helpers shared by the stabilizers
pub(crate) fn ordered(
    lo: (&'static str, f64),
    hi: (&'static str, f64),
    invalid: (&'static str, &'static str),
) -> Result<()> {
    finite(lo.0, lo.1)?;
    finite(hi.0, hi.1)?;
    if lo.1 < hi.1 {
        Ok(())
    } else {
        let (name, reason) = invalid;
        Err(Error::InvalidSetting { name, reason })
    }
}
