//! A small dense linear program (fixed capacity, allocation-free), used to
//! decide redundancy of rows in the MOA-set construction of section 5.7.
//!
//! Problem: `maximize c^T x subject to S x <= a`, `x in R^N` free, with at
//! most `R` rows (both const generics). [`DenseLp`] stores the rows
//! `(S_i, a_i)`; [`DenseLp::maximize`] solves by a two-phase primal simplex
//! on a compact (Tucker) dictionary of `R x (N + 2)` numbers kept on the
//! stack:
//!
//! - slacks `s_i = a_i - S_i x >= 0` start basic, the free `x_j` nonbasic;
//!   every row is scaled to unit norm `||S_i|| = 1` and `c` to `||c|| = 1`
//!   inside the solver (the outcome is reported in the caller's scaling);
//! - phase 1 (only if some `a_i < 0`) adds one artificial `t >= 0`
//!   (`S x - t 1 <= a`) and maximizes `-t`;
//! - free variables enter first (in either direction) and, once basic,
//!   never leave (at most `N` such pivots); all other choices follow
//!   Bland's smallest-index rule, which excludes cycling.
//!
//! Outcomes are distinct values of [`LpOutcome`], each with a certificate:
//! an optimum with its dual `y >= 0`, `S^T y = c`, `a^T y = c^T x`; an
//! improving ray `S d <= 0`, `c^T d > 0`; a Farkas vector `y >= 0`,
//! `S^T y = 0`, `a^T y < 0`; or the iteration limit.
//!
//! Indices in this file run over the fixed capacities `R` (rows, with the
//! length checked against `R` at every push) and `N + 1` (columns), never
//! over caller-chosen numbers (each function that indexes says so).

use crate::math::float::sqrt;
use crate::{Error, Result};
use nalgebra::SVector;

/// Tolerances and limits of [`DenseLp::maximize`] (all for the internally
/// unit-normalized rows and objective).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LpSettings {
    /// Maximal number of simplex pivots (both phases together).
    pub max_iterations: usize,
    /// Smallest magnitude of a pivot element.
    pub pivot_tol: f64,
    /// A reduced cost above this value is improving.
    pub optimality_tol: f64,
    /// Phase 1 declares infeasibility if the artificial variable cannot be
    /// driven below this value (in units of `a_i / ||S_i||`).
    pub feasibility_tol: f64,
}

impl Default for LpSettings {
    fn default() -> Self {
        Self {
            max_iterations: 10_000,
            pivot_tol: 1e-11,
            optimality_tol: 1e-11,
            feasibility_tol: 1e-9,
        }
    }
}

impl LpSettings {
    fn validate(&self) -> Result<()> {
        for (name, v) in [
            ("lp.pivot_tol", self.pivot_tol),
            ("lp.optimality_tol", self.optimality_tol),
            ("lp.feasibility_tol", self.feasibility_tol),
        ] {
            crate::error::positive(name, v)?;
        }
        Ok(())
    }
}

/// Result of [`DenseLp::maximize`]; each variant carries its certificate.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum LpOutcome<const N: usize, const R: usize> {
    /// An optimal vertex (or optimal point, if `S` has rank `< N`).
    Optimal {
        /// The maximizer, in the caller's units.
        x: SVector<f64, N>,
        /// `c^T x`.
        value: f64,
        /// Dual multipliers, one per row (entries past `len` are zero):
        /// `y >= 0`, `S^T y = c`, `a^T y = value` up to round-off.
        dual: [f64; R],
    },
    /// The objective is unbounded above on a nonempty feasible set.
    Unbounded {
        /// Unit improving ray: `S ray <= 0`, `c^T ray > 0`.
        ray: SVector<f64, N>,
    },
    /// The constraints `S x <= a` have no solution.
    Infeasible {
        /// Farkas certificate: `y >= 0`, `S^T y = 0`, `a^T y < 0`.
        farkas: [f64; R],
    },
    /// The pivot limit [`LpSettings::max_iterations`] was reached.
    IterationLimit {
        /// Pivots performed.
        iterations: usize,
    },
}

/// The constraint set `{x in R^N : S x <= a}` with at most `R` rows, and
/// the LP `maximize c^T x` over it. Rows are stored as given (no scaling).
///
/// ```
/// use balance_core::math::lp::{DenseLp, LpOutcome, LpSettings};
/// use nalgebra::Vector2;
/// // max x + y s.t. x <= 1, y <= 2, x + y <= 2.5  -> value 2.5
/// let mut lp = DenseLp::<2, 8>::new();
/// lp.push(&Vector2::new(1.0, 0.0), 1.0).unwrap();
/// lp.push(&Vector2::new(0.0, 1.0), 2.0).unwrap();
/// lp.push(&Vector2::new(1.0, 1.0), 2.5).unwrap();
/// match lp.maximize(&Vector2::new(1.0, 1.0), &LpSettings::default()).unwrap() {
///     LpOutcome::Optimal { value, .. } => assert!((value - 2.5).abs() < 1e-12),
///     other => panic!("{other:?}"),
/// }
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DenseLp<const N: usize, const R: usize> {
    rows: [SVector<f64, N>; R],
    rhs: [f64; R],
    len: usize,
}

impl<const N: usize, const R: usize> Default for DenseLp<N, R> {
    fn default() -> Self {
        Self::new()
    }
}

impl<const N: usize, const R: usize> DenseLp<N, R> {
    /// An empty constraint set (all of `R^N`).
    #[must_use]
    pub fn new() -> Self {
        Self {
            rows: [SVector::zeros(); R],
            rhs: [0.0; R],
            len: 0,
        }
    }

    /// Number of rows.
    #[inline]
    #[must_use]
    pub fn len(&self) -> usize {
        self.len
    }

    /// True if there are no rows.
    #[inline]
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.len == 0
    }

    /// The row capacity `R`.
    #[inline]
    #[must_use]
    pub const fn capacity(&self) -> usize {
        R
    }

    /// The rows `S_i` of `S x <= a`.
    #[inline]
    #[must_use]
    pub fn rows(&self) -> &[SVector<f64, N>] {
        self.rows.get(..self.len).unwrap_or(&[])
    }

    /// The right-hand sides `a_i`.
    #[inline]
    #[must_use]
    pub fn offsets(&self) -> &[f64] {
        self.rhs.get(..self.len).unwrap_or(&[])
    }

    /// Appends the row `s^T x <= a`.
    ///
    /// Errors: non-finite entries; [`Error::CapacityExceeded`] if `R` rows
    /// are already stored.
    #[allow(clippy::indexing_slicing)] // indices below the fixed sizes `N`, `R` and the row count `<= R`
    pub fn push(&mut self, s: &SVector<f64, N>, a: f64) -> Result<()> {
        crate::error::finite_vec("constraint row", s)?;
        crate::error::finite("constraint rhs", a)?;
        if self.len >= R {
            return Err(Error::CapacityExceeded {
                name: "constraint rows",
                capacity: R,
            });
        }
        self.rows[self.len] = *s;
        self.rhs[self.len] = a;
        self.len += 1;
        Ok(())
    }

    /// Removes row `i` (later rows move up by one); `None` if out of range.
    #[allow(clippy::indexing_slicing)] // indices below the fixed sizes `N`, `R` and the row count `<= R`
    pub fn remove(&mut self, i: usize) -> Option<(SVector<f64, N>, f64)> {
        if i >= self.len {
            return None;
        }
        let out = (self.rows[i], self.rhs[i]);
        for k in i..self.len - 1 {
            self.rows[k] = self.rows[k + 1];
            self.rhs[k] = self.rhs[k + 1];
        }
        self.len -= 1;
        Some(out)
    }

    /// Removes all rows.
    pub fn clear(&mut self) {
        self.len = 0;
    }

    /// `min_i (a_i - S_i x)`: nonnegative iff `x` satisfies every row;
    /// `+inf` without rows. Errors: non-finite `x`, or a product `S_i x`
    /// that overflows to an undefined value (`inf - inf`).
    pub fn min_slack(&self, x: &SVector<f64, N>) -> Result<f64> {
        crate::error::finite_vec("x", x)?;
        let mut m = f64::INFINITY;
        for (s, a) in self.rows().iter().zip(self.offsets()) {
            let v = a - s.dot(x);
            if v.is_nan() {
                return Err(Error::NonFinite {
                    name: "S x (overflow)",
                });
            }
            m = m.min(v);
        }
        Ok(m)
    }

    /// `max_i (S_i x - a_i)`: `<= 0` iff `x` satisfies every row (`-inf`
    /// without rows; a NaN row value is passed over).
    #[must_use]
    pub fn max_violation(&self, x: &SVector<f64, N>) -> f64 {
        self.rows()
            .iter()
            .zip(self.offsets())
            .fold(f64::NEG_INFINITY, |m, (s, a)| m.max(s.dot(x) - a))
    }

    /// Solves `maximize c^T x subject to S x <= a` (see the module docs).
    ///
    /// Errors: non-finite `c`, invalid settings, or a numerical breakdown
    /// of the tableau ([`Error::Singular`]); the LP's own outcomes
    /// (optimal, unbounded, infeasible, iteration limit) are `Ok`.
    pub fn maximize(&self, c: &SVector<f64, N>, settings: &LpSettings) -> Result<LpOutcome<N, R>> {
        self.maximize_skipping(c, None, settings)
    }

    /// As [`Self::maximize`], ignoring row `skip` (used to test whether a
    /// stored row is redundant with respect to the others).
    pub(crate) fn maximize_skipping(
        &self,
        c: &SVector<f64, N>,
        skip: Option<usize>,
        settings: &LpSettings,
    ) -> Result<LpOutcome<N, R>> {
        crate::error::finite_vec("lp objective", c)?;
        settings.validate()?;
        let mut tab = Tableau::<N, R>::build(self, c, skip);
        tab.solve(c, settings)
    }
}

/// Entry `j` of the `N + 1` nonbasic slots stored as `N` slots `x` and the
/// artificial variable's slot `t`: `x[j]` for `j < N`, `t` otherwise.
#[inline]
fn slot<'a, T, const N: usize>(x: &'a [T; N], t: &'a T, j: usize) -> &'a T {
    x.get(j).unwrap_or(t)
}

/// The mutable [`slot`].
#[inline]
fn slot_mut<'a, T, const N: usize>(x: &'a mut [T; N], t: &'a mut T, j: usize) -> &'a mut T {
    match x.get_mut(j) {
        Some(v) => v,
        None => t,
    }
}

/// One dictionary row `basic = b + sum_j T_j n_j` over the `N + 1`
/// nonbasic columns (`N` slots plus the slot of the artificial variable).
#[derive(Debug, Clone, Copy)]
struct TRow<const N: usize> {
    x: [f64; N],
    t: f64,
    b: f64,
}

impl<const N: usize> TRow<N> {
    const ZERO: Self = Self {
        x: [0.0; N],
        t: 0.0,
        b: 0.0,
    };

    #[inline]
    fn get(&self, j: usize) -> f64 {
        *slot(&self.x, &self.t, j)
    }

    #[inline]
    fn set(&mut self, j: usize, v: f64) {
        *slot_mut(&mut self.x, &mut self.t, j) = v;
    }

    /// Substitutes the pivot row `nr` (which expresses the entering
    /// variable, column `e`) into this row.
    #[inline]
    fn eliminate(&mut self, nr: &Self, e: usize) {
        let f = self.get(e);
        if f == 0.0 {
            return;
        }
        for j in 0..=N {
            if j != e {
                self.set(j, self.get(j) + f * nr.get(j));
            }
        }
        self.b += f * nr.b;
        self.set(e, f * nr.get(e));
    }
}

/// Variable labels: `0..N` the free `x_j`, `N` the artificial `t`,
/// `N + 1 + i` the slack of tableau row `i`.
struct Tableau<const N: usize, const R: usize> {
    rows: [TRow<N>; R],
    m: usize,
    basic: [usize; R],
    /// Labels of the nonbasic variables per column (`N` slots)...
    nb_x: [usize; N],
    /// ...and of column `N`.
    nb_t: usize,
    obj1: TRow<N>,
    obj2: TRow<N>,
    /// `||S_i||` (1 for a zero row) of tableau row `i`.
    scale: [f64; R],
    /// Index in the [`DenseLp`] of tableau row `i`.
    src: [usize; R],
    /// `||c||` (1 for `c = 0`).
    c_scale: f64,
    iterations: usize,
}

enum Run {
    Optimal,
    Unbounded { e: usize, sigma: f64 },
    Limit,
}

fn norm<const N: usize>(v: &SVector<f64, N>) -> f64 {
    let n = sqrt(v.norm_squared());
    if n > 1e-300 && n.is_finite() { n } else { 1.0 }
}

impl<const N: usize, const R: usize> Tableau<N, R> {
    #[allow(clippy::indexing_slicing)] // indices below the fixed sizes `N`, `R` and the row count `<= R`
    fn build(lp: &DenseLp<N, R>, c: &SVector<f64, N>, skip: Option<usize>) -> Self {
        let mut nb_x = [0usize; N];
        for (j, l) in nb_x.iter_mut().enumerate() {
            *l = j;
        }
        let mut tab = Self {
            rows: [TRow::ZERO; R],
            m: 0,
            basic: [0; R],
            nb_x,
            nb_t: N,
            obj1: TRow::ZERO,
            obj2: TRow::ZERO,
            scale: [1.0; R],
            src: [0; R],
            c_scale: norm(c),
            iterations: 0,
        };
        for (k, (s, &a)) in lp.rows().iter().zip(lp.offsets()).enumerate() {
            if Some(k) == skip {
                continue;
            }
            let i = tab.m;
            let sc = norm(s);
            let row = &mut tab.rows[i];
            for j in 0..N {
                row.x[j] = -s[j] / sc;
            }
            row.t = 1.0;
            row.b = a / sc;
            tab.scale[i] = sc;
            tab.src[i] = k;
            tab.basic[i] = N + 1 + i;
            tab.m += 1;
        }
        for j in 0..N {
            tab.obj2.x[j] = c[j] / tab.c_scale;
        }
        tab.obj1.t = -1.0;
        tab
    }

    #[inline]
    fn nb(&self, j: usize) -> usize {
        *slot(&self.nb_x, &self.nb_t, j)
    }

    fn set_nb(&mut self, j: usize, l: usize) {
        *slot_mut(&mut self.nb_x, &mut self.nb_t, j) = l;
    }

    #[allow(clippy::indexing_slicing)] // indices below the fixed sizes `N`, `R` and the row count `<= R`
    fn pivot(&mut self, r: usize, e: usize) {
        let pr = self.rows[r];
        let p = pr.get(e);
        let mut nr = TRow::<N>::ZERO;
        for j in 0..=N {
            nr.set(j, -pr.get(j) / p);
        }
        nr.b = -pr.b / p;
        nr.set(e, 1.0 / p);
        for i in 0..self.m {
            if i != r {
                self.rows[i].eliminate(&nr, e);
            }
        }
        self.obj1.eliminate(&nr, e);
        self.obj2.eliminate(&nr, e);
        self.rows[r] = nr;
        let entering = self.nb(e);
        self.set_nb(e, self.basic[r]);
        self.basic[r] = entering;
    }

    #[allow(clippy::indexing_slicing)] // indices below the fixed sizes `N`, `R` and the row count `<= R`
    fn run(&mut self, phase1: bool, s: &LpSettings) -> Run {
        loop {
            let obj = if phase1 { self.obj1 } else { self.obj2 };
            // Entering: a free variable first (either direction), then
            // Bland's smallest label with a positive reduced cost.
            let mut enter: Option<(usize, f64, usize)> = None;
            for j in 0..=N {
                let l = self.nb(j);
                let d = obj.get(j);
                if l < N && d.abs() > s.optimality_tol && enter.is_none_or(|(_, _, bl)| l < bl) {
                    enter = Some((j, if d > 0.0 { 1.0 } else { -1.0 }, l));
                }
            }
            if enter.is_none() {
                for j in 0..=N {
                    let l = self.nb(j);
                    let allowed = l > N || (l == N && phase1);
                    if allowed
                        && obj.get(j) > s.optimality_tol
                        && enter.is_none_or(|(_, _, bl)| l < bl)
                    {
                        enter = Some((j, 1.0, l));
                    }
                }
            }
            let Some((e, sigma, _)) = enter else {
                return Run::Optimal;
            };
            if self.iterations >= s.max_iterations {
                return Run::Limit;
            }
            self.iterations += 1;
            // Ratio test over the sign-constrained basic variables; near
            // ties go to the smallest label (Bland).
            let mut leave: Option<(usize, f64, usize)> = None;
            for i in 0..self.m {
                let l = self.basic[i];
                if l < N {
                    continue;
                }
                let a = sigma * self.rows[i].get(e);
                if a < -s.pivot_tol {
                    let ratio = self.rows[i].b.max(0.0) / -a;
                    let tie = 1e-12 * (1.0 + ratio);
                    leave = match leave {
                        None => Some((i, ratio, l)),
                        Some((bi, br, bl)) => {
                            if ratio < br - tie || (ratio <= br + tie && l < bl) {
                                Some((i, ratio.min(br), l))
                            } else {
                                Some((bi, br, bl))
                            }
                        }
                    };
                }
            }
            let Some((r, _, _)) = leave else {
                return Run::Unbounded { e, sigma };
            };
            self.pivot(r, e);
        }
    }

    /// Dual multipliers of the slacks from an objective row, in the
    /// caller's row scaling, times `factor`.
    #[allow(clippy::indexing_slicing)] // indices below the fixed sizes `N`, `R` and the row count `<= R`
    fn duals(&self, obj: &TRow<N>, factor: f64) -> [f64; R] {
        let mut y = [0.0; R];
        for j in 0..=N {
            let l = self.nb(j);
            if l > N {
                let i = l - N - 1;
                if i < self.m {
                    y[self.src[i]] = -obj.get(j) * factor / self.scale[i];
                }
            }
        }
        y
    }

    #[allow(clippy::indexing_slicing)] // indices below the fixed sizes `N`, `R` and the row count `<= R`
    fn solve(&mut self, c: &SVector<f64, N>, s: &LpSettings) -> Result<LpOutcome<N, R>> {
        // Phase 1, only if the origin is infeasible.
        let mut worst: Option<(usize, f64)> = None;
        for i in 0..self.m {
            let b = self.rows[i].b;
            if b < 0.0 && worst.is_none_or(|(_, wb)| b < wb) {
                worst = Some((i, b));
            }
        }
        if let Some((r, _)) = worst {
            self.pivot(r, N);
            match self.run(true, s) {
                Run::Limit => {
                    return Ok(LpOutcome::IterationLimit {
                        iterations: self.iterations,
                    });
                }
                Run::Unbounded { .. } => {
                    // max -t <= 0 cannot be unbounded: round-off broke the tableau.
                    return Err(Error::Singular {
                        name: "lp phase-1 tableau (numerical breakdown)",
                    });
                }
                Run::Optimal => {}
            }
            if -self.obj1.b > s.feasibility_tol {
                let obj1 = self.obj1;
                return Ok(LpOutcome::Infeasible {
                    farkas: self.duals(&obj1, 1.0),
                });
            }
            // Drive t out of the basis if it stayed there (at level ~0).
            if let Some(r) = (0..self.m).find(|&i| self.basic[i] == N) {
                let mut best: Option<(usize, f64)> = None;
                for j in 0..=N {
                    let v = self.rows[r].get(j).abs();
                    if v > s.pivot_tol && best.is_none_or(|(_, bv)| v > bv) {
                        best = Some((j, v));
                    }
                }
                if let Some((j, _)) = best {
                    self.rows[r].b = 0.0;
                    self.pivot(r, j);
                }
            }
        }
        match self.run(false, s) {
            Run::Limit => Ok(LpOutcome::IterationLimit {
                iterations: self.iterations,
            }),
            Run::Unbounded { e, sigma } => {
                let mut ray = SVector::<f64, N>::zeros();
                for (i, &l) in self.basic.iter().take(self.m).enumerate() {
                    if l < N {
                        ray[l] = sigma * self.rows[i].get(e);
                    }
                }
                let l = self.nb(e);
                if l < N {
                    ray[l] = sigma;
                }
                let n = sqrt(ray.norm_squared());
                if n > 0.0 && n.is_finite() {
                    ray /= n;
                }
                Ok(LpOutcome::Unbounded { ray })
            }
            Run::Optimal => {
                let mut x = SVector::<f64, N>::zeros();
                for (i, &l) in self.basic.iter().take(self.m).enumerate() {
                    if l < N {
                        x[l] = self.rows[i].b;
                    }
                }
                let obj2 = self.obj2;
                Ok(LpOutcome::Optimal {
                    x,
                    value: c.dot(&x),
                    dual: self.duals(&obj2, self.c_scale),
                })
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{Matrix4, Vector2, Vector4};
    use proptest::prelude::*;

    type Lp4 = DenseLp<4, 32>;

    fn opt<const N: usize, const R: usize>(o: LpOutcome<N, R>) -> (SVector<f64, N>, f64, [f64; R]) {
        match o {
            LpOutcome::Optimal { x, value, dual } => (x, value, dual),
            other => panic!("expected optimum, got {other:?}"),
        }
    }

    fn check_dual<const N: usize, const R: usize>(
        lp: &DenseLp<N, R>,
        c: &SVector<f64, N>,
        value: f64,
        y: &[f64; R],
        tol: f64,
    ) {
        let mut sty = SVector::<f64, N>::zeros();
        let mut aty = 0.0;
        for ((s, a), &yi) in lp.rows().iter().zip(lp.offsets()).zip(y.iter()) {
            assert!(yi >= -tol, "negative dual {yi}");
            sty += s * yi;
            aty += a * yi;
        }
        assert!(
            (sty - c).amax() <= tol * (1.0 + c.amax()),
            "S^T y - c = {}",
            (sty - c).amax()
        );
        assert!(
            (aty - value).abs() <= tol * (1.0 + value.abs()),
            "a^T y {aty} vs {value}"
        );
    }

    /// What certifies infeasibility (Farkas): `y >= 0`, `S^T y = 0`,
    /// `a^T y < 0`; returns `(min_i y_i, max |S^T y|, a^T y)`.
    fn farkas_residuals<const N: usize, const R: usize>(
        lp: &DenseLp<N, R>,
        y: &[f64; R],
    ) -> (f64, f64, f64) {
        let mut sty = SVector::<f64, N>::zeros();
        let mut aty = 0.0;
        let mut y_min = f64::INFINITY;
        for ((s, a), &yi) in lp.rows().iter().zip(lp.offsets()).zip(y.iter()) {
            y_min = y_min.min(yi);
            sty += s * yi;
            aty += a * yi;
        }
        (y_min, sty.amax(), aty)
    }

    /// The optimum `(x, value)` of `max c^T x` with the default settings,
    /// its dual checked to `tol` ([`check_dual`]).
    fn optimum<const N: usize, const R: usize>(
        lp: &DenseLp<N, R>,
        c: &SVector<f64, N>,
        tol: f64,
    ) -> (SVector<f64, N>, f64) {
        let (x, v, y) = opt(lp.maximize(c, &LpSettings::default()).unwrap());
        check_dual(lp, c, v, &y, tol);
        (x, v)
    }

    #[test]
    fn hand_solved_2d() {
        // max 3x + 2y s.t. x + y <= 4, x + 3y <= 6, x <= 3, -x <= 0, -y <= 0:
        // optimum at (3, 1), value 11.
        let mut lp = DenseLp::<2, 8>::new();
        for (s, a) in [
            (Vector2::new(1.0, 1.0), 4.0),
            (Vector2::new(1.0, 3.0), 6.0),
            (Vector2::new(1.0, 0.0), 3.0),
            (Vector2::new(-1.0, 0.0), 0.0),
            (Vector2::new(0.0, -1.0), 0.0),
        ] {
            lp.push(&s, a).unwrap();
        }
        let c = Vector2::new(3.0, 2.0);
        let (x, v) = optimum(&lp, &c, 1e-10);
        assert!((x - Vector2::new(3.0, 1.0)).amax() < 1e-12);
        assert!((v - 11.0).abs() < 1e-12);
    }

    #[test]
    fn phase_one_when_origin_infeasible() {
        // 1 <= x <= 2, 3 <= y <= 5; max -x - y -> (1, 3), value -4.
        let mut lp = DenseLp::<2, 8>::new();
        lp.push(&Vector2::new(-1.0, 0.0), -1.0).unwrap();
        lp.push(&Vector2::new(1.0, 0.0), 2.0).unwrap();
        lp.push(&Vector2::new(0.0, -1.0), -3.0).unwrap();
        lp.push(&Vector2::new(0.0, 1.0), 5.0).unwrap();
        let c = Vector2::new(-1.0, -1.0);
        let (x, v) = optimum(&lp, &c, 1e-10);
        assert!((x - Vector2::new(1.0, 3.0)).amax() < 1e-12, "{x}");
        assert!((v + 4.0).abs() < 1e-12);
    }

    #[test]
    fn infeasible_has_farkas_certificate() {
        // x <= 1 and x >= 2.
        let mut lp = DenseLp::<2, 8>::new();
        lp.push(&Vector2::new(1.0, 0.0), 1.0).unwrap();
        lp.push(&Vector2::new(0.0, 1.0), 7.0).unwrap();
        lp.push(&Vector2::new(-2.0, 0.0), -4.0).unwrap();
        match lp
            .maximize(&Vector2::new(0.0, 1.0), &LpSettings::default())
            .unwrap()
        {
            LpOutcome::Infeasible { farkas } => {
                let (y_min, sty, aty) = farkas_residuals(&lp, &farkas);
                assert!(y_min >= -1e-12);
                assert!(sty < 1e-12);
                assert!(aty < -1e-6, "{aty}");
            }
            other => panic!("{other:?}"),
        }
    }

    #[test]
    fn unbounded_has_improving_ray() {
        // A strip |x1 + x2| <= 1 in R^4; maximize x3: unbounded.
        let mut lp = Lp4::new();
        lp.push(&Vector4::new(1.0, 1.0, 0.0, 0.0), 1.0).unwrap();
        lp.push(&Vector4::new(-1.0, -1.0, 0.0, 0.0), 1.0).unwrap();
        let c = Vector4::new(0.0, 0.0, 1.0, 0.0);
        match lp.maximize(&c, &LpSettings::default()).unwrap() {
            LpOutcome::Unbounded { ray } => {
                assert!(c.dot(&ray) > 0.5);
                for s in lp.rows() {
                    assert!(s.dot(&ray) <= 1e-12);
                }
            }
            other => panic!("{other:?}"),
        }
        // ...but the row's own direction is bounded (rank-deficient S).
        let (_, v) = optimum(&lp, &Vector4::new(2.0, 2.0, 0.0, 0.0), 1e-10);
        assert!((v - 2.0).abs() < 1e-12);
        // Without rows everything nonzero is unbounded, zero is optimal at 0.
        let empty = Lp4::new();
        assert!(matches!(
            empty.maximize(&c, &LpSettings::default()).unwrap(),
            LpOutcome::Unbounded { .. }
        ));
        let (x, v, _) = opt(empty
            .maximize(&Vector4::zeros(), &LpSettings::default())
            .unwrap());
        assert_eq!((x, v), (Vector4::zeros(), 0.0));
    }

    #[test]
    fn iteration_limit_is_reported() {
        let mut lp = Lp4::new();
        for j in 0..4 {
            let mut e = Vector4::zeros();
            e[j] = 1.0;
            lp.push(&e, 1.0).unwrap();
            lp.push(&-e, 1.0).unwrap();
        }
        let s = LpSettings {
            max_iterations: 2,
            ..LpSettings::default()
        };
        assert_eq!(
            lp.maximize(&Vector4::repeat(1.0), &s).unwrap(),
            LpOutcome::IterationLimit { iterations: 2 }
        );
        let (x, v, _) = opt(lp
            .maximize(&Vector4::repeat(1.0), &LpSettings::default())
            .unwrap());
        assert!((v - 4.0).abs() < 1e-12 && (x - Vector4::repeat(1.0)).amax() < 1e-12);
    }

    #[test]
    fn degenerate_vertex_does_not_cycle() {
        // Many constraints through the optimum (1, 1, 1, 1) of a box: heavy degeneracy.
        let mut lp = DenseLp::<4, 64>::new();
        let opt_pt = Vector4::repeat(1.0);
        for i in 0..30 {
            let v = Vector4::new(
                1.0 + (i % 3) as f64,
                1.0 + (i % 5) as f64 * 0.5,
                1.0 + (i % 7) as f64 * 0.25,
                1.0,
            );
            lp.push(&v, v.dot(&opt_pt)).unwrap();
        }
        for j in 0..4 {
            let mut e = Vector4::zeros();
            e[j] = -1.0;
            lp.push(&e, 10.0).unwrap();
        }
        let c = Vector4::new(1.0, 1.0, 1.0, 1.0);
        let (x, _) = optimum(&lp, &c, 1e-9);
        assert!(lp.min_slack(&x).unwrap() > -1e-9);
    }

    #[test]
    fn capacity_and_bad_input_are_errors() {
        let mut lp = DenseLp::<2, 2>::new();
        lp.push(&Vector2::new(1.0, 0.0), 1.0).unwrap();
        lp.push(&Vector2::new(0.0, 1.0), 1.0).unwrap();
        assert_eq!(
            lp.push(&Vector2::new(1.0, 1.0), 1.0),
            Err(Error::CapacityExceeded {
                name: "constraint rows",
                capacity: 2
            })
        );
        assert!(matches!(
            lp.push(&Vector2::new(f64::NAN, 1.0), 1.0),
            Err(Error::NonFinite { .. })
        ));
        assert!(matches!(
            lp.maximize(&Vector2::new(f64::INFINITY, 0.0), &LpSettings::default()),
            Err(Error::NonFinite { .. })
        ));
        assert_eq!(lp.remove(0).map(|r| r.1), Some(1.0));
        assert_eq!(lp.len(), 1);
        assert_eq!(lp.rows()[0], Vector2::new(0.0, 1.0));
        assert!(lp.remove(5).is_none());
    }

    /// Brute force: the best feasible vertex among all 4-row subsets.
    fn brute_force(lp: &DenseLp<4, 32>, c: &Vector4<f64>) -> Option<f64> {
        let m = lp.len();
        let mut best: Option<f64> = None;
        for a in 0..m {
            for b in a + 1..m {
                for cc in b + 1..m {
                    for d in cc + 1..m {
                        let idx = [a, b, cc, d];
                        let mut mat = Matrix4::zeros();
                        let mut rhs = Vector4::zeros();
                        for (k, &i) in idx.iter().enumerate() {
                            mat.set_row(k, &lp.rows()[i].transpose());
                            rhs[k] = lp.offsets()[i];
                        }
                        if mat.determinant().abs() < 1e-9 {
                            continue;
                        }
                        let Some(inv) = mat.try_inverse() else {
                            continue;
                        };
                        let x = inv * rhs;
                        if lp.min_slack(&x).unwrap() >= -1e-9 {
                            let v = c.dot(&x);
                            best = Some(best.map_or(v, |bv: f64| bv.max(v)));
                        }
                    }
                }
            }
        }
        best
    }

    fn vec4() -> impl Strategy<Value = Vector4<f64>> {
        prop::array::uniform4(-1.0..1.0f64).prop_map(Vector4::from)
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(200))]

        /// Random bounded LPs (a box |x_j| <= 3 plus random rows through a
        /// feasible interior point): the optimum is feasible, matches the
        /// brute-force vertex enumeration, beats random feasible points,
        /// and carries a valid dual certificate.
        #[test]
        fn random_bounded_lps(
            rows in prop::collection::vec((vec4(), 0.0..1.0f64), 1..8),
            x0 in vec4(),
            c in vec4(),
            samples in prop::collection::vec(prop::array::uniform4(-3.0..3.0f64), 50),
        ) {
            let mut lp = DenseLp::<4, 32>::new();
            for (s, slack) in &rows {
                lp.push(s, s.dot(&x0) + slack).unwrap();
            }
            for j in 0..4 {
                let mut e = Vector4::zeros();
                e[j] = 1.0;
                lp.push(&e, 3.0).unwrap();
                lp.push(&-e, 3.0).unwrap();
            }
            let (x, v) = optimum(&lp, &c, 1e-8);
            prop_assert!(lp.min_slack(&x).unwrap() >= -1e-9);
            let bf = brute_force(&lp, &c).unwrap();
            prop_assert!((bf - v).abs() <= 1e-8 * (1.0 + v.abs()), "bf {} lp {}", bf, v);
            for p in &samples {
                let p = Vector4::from(*p);
                if lp.min_slack(&p).unwrap() >= 0.0 {
                    prop_assert!(c.dot(&p) <= v + 1e-9);
                }
            }
        }

        /// Random possibly-unbounded or infeasible LPs: every outcome's
        /// certificate holds.
        #[test]
        fn random_lps_certificates(
            rows in prop::collection::vec((vec4(), -1.0..1.0f64), 0..12),
            c in vec4(),
        ) {
            let mut lp = DenseLp::<4, 32>::new();
            for (s, a) in &rows {
                lp.push(s, *a).unwrap();
            }
            match lp.maximize(&c, &LpSettings::default()).unwrap() {
                LpOutcome::Optimal { x, value, dual } => {
                    prop_assert!(lp.min_slack(&x).unwrap() >= -1e-8);
                    check_dual(&lp, &c, value, &dual, 1e-7);
                }
                LpOutcome::Unbounded { ray } => {
                    prop_assert!(c.dot(&ray) > 1e-9);
                    for s in lp.rows() {
                        prop_assert!(s.dot(&ray) <= 1e-8);
                    }
                }
                LpOutcome::Infeasible { farkas } => {
                    let (y_min, sty, aty) = farkas_residuals(&lp, &farkas);
                    prop_assert!(y_min >= -1e-10);
                    prop_assert!(sty < 1e-8);
                    prop_assert!(aty < 0.0);
                }
                LpOutcome::IterationLimit { .. } => prop_assert!(false, "iteration limit"),
            }
        }
    }
}
