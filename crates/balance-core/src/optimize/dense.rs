//! Dense, fixed-capacity, allocation-free convex QP: Goldfarb-Idnani's dual
//! active-set method in range-space form.
//!
//! Solves
//!
//! ```text
//! min_x  1/2 x^T H x + g^T x   s.t.  A_eq x = b_eq,   A_in x <= b_in
//! ```
//!
//! with `H` symmetric positive definite (the QP form (2.57) of the chapter,
//! as used for the contact-wrench problem (5.180) of 5.14.3), and its
//! soft-equality form
//!
//! ```text
//! min_x  1/2 x^T H x + g^T x + 1/2 (A_eq x - b_eq)^T P^-1 (A_eq x - b_eq)   s.t.  A_in x <= b_in
//! ```
//!
//! (`P` symmetric positive definite), which is the relaxed problem (5.181)
//! with `P^-1 = 2 W_SD` ([`DenseQp::solve_soft`]).
//!
//! The chapter's Table 5.3 was measured with QuadProg++, an implementation of
//! the same dual method. This one works in range space: it keeps `H^-1`
//! (computed once in [`DenseQp::set_hessian`], since the weights of a
//! control loop are constant) and a Cholesky factor `L L^T = N^T H^-1 N` of
//! the active constraint rows `N`, grown by one row per added constraint and
//! partially refactored when one is dropped (`docs/benchmarks.md`, the
//! contact-wrench QP).
//!
//! Everything that depends only on `H` and the constraint matrices is cached
//! by [`DenseQp::set_constraints`] (or by [`DenseQp::solve`] when the
//! matrices differ from the cached ones): `H^-1 a_i` for every row, the Gram
//! matrix `a_i^T H^-1 a_j` of all rows and the Cholesky factor of the
//! equality rows. A solve with new right sides ([`DenseQp::solve_rhs`]) then
//! starts from the factored equalities and only looks numbers up when it adds
//! an inequality. The soft form is the same dual method on the extended
//! variables `(x, e)`, `e = A_eq x - b_eq`, Hessian `blockdiag(H, P^-1)`:
//! its equality rows `[A_eq, -I]` have the Gram block `A_eq H^-1 A_eq^T + P`
//! and every other Gram entry is unchanged, so a relaxed solve reuses the
//! cache and costs one `ME x ME` factorization more.
//!
//! The iteration starts from a dual-feasible point (the minimizer subject to
//! the equalities and, when warm-started, the previously active inequalities
//! whose multipliers stay nonnegative) and adds the most violated inequality
//! at a time, with partial (dropping) steps, until every constraint holds.
//! The objective increases monotonically, so it terminates; the iteration
//! bound of [`DenseQpSettings::max_iterations`] is a guard, reported as a
//! status, never a silent answer.
//!
//! Capacities: `N` variables, `ME <= N` equality rows, `MI` inequality rows.
//! Rows can be disabled by the caller with a zero row and a positive right
//! side (`0 x <= 1`).
// Every index in this file is bounded by the const capacities N, ME, MI (or
// by `ne <= ME`, `ki <= N`, maintained here), never by caller data.
// Dense linear algebra on several arrays at once reads clearer with ranges.
#![allow(clippy::needless_range_loop)]

use nalgebra::{SMatrix, SVector};

use crate::math::float::sqrt;
use crate::{Error, Result};

/// Settings of [`DenseQp`], validated by [`DenseQp::new`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DenseQpSettings {
    /// Bound on add/drop steps per solve (a guard: the dual method
    /// terminates finitely); `Default`: 200.
    pub max_iterations: usize,
    /// A constraint counts as violated when `a^T x - b > tol (1 + |b|)`
    /// (same units as the rows); `Default`: 1e-9.
    pub feasibility_tolerance: f64,
    /// A constraint is linearly dependent on the active set when
    /// `a^T z <= tol a^T H^-1 a` (dimensionless); `Default`: 1e-12.
    pub dependency_tolerance: f64,
    /// Start from the previous solve's active inequalities (kept separately
    /// for the strict and the soft form); `Default`: true.
    pub warm_start: bool,
}

impl Default for DenseQpSettings {
    fn default() -> Self {
        Self {
            max_iterations: 200,
            feasibility_tolerance: 1e-9,
            dependency_tolerance: 1e-12,
            warm_start: true,
        }
    }
}

/// Outcome of one [`DenseQp::solve`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum QpStatus {
    /// Every constraint holds within tolerance and the KKT conditions hold.
    Solved,
    /// No point satisfies the constraints (a dual step was unbounded, or a
    /// linearly dependent equality is inconsistent).
    Infeasible,
    /// [`DenseQpSettings::max_iterations`] add/drop steps were not enough.
    IterationLimit,
    /// An entry of `g`, `A`, `b` (or `P`) was NaN or infinite.
    NonFiniteInput,
    /// A Cholesky pivot of `N^T H^-1 N` lost positivity (rounding), or the
    /// soft-equality matrix `P` is not positive definite; the solution is not
    /// trusted.
    NumericalFailure,
}

/// Diagnostics of one solve.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct QpInfo {
    /// What happened; the solution is only available when `Solved`.
    pub status: QpStatus,
    /// Add/drop steps taken (including the warm-start drops).
    pub iterations: usize,
    /// Number of active inequality rows at the end.
    pub active_inequalities: usize,
    /// The objective at the final iterate: `1/2 x^T H x + g^T x`, plus
    /// `1/2 e^T P^-1 e` (`e = A_eq x - b_eq`) for a soft solve.
    pub objective: f64,
    /// `max(max_i |A_eq x - b_eq|_i, max_i (A_in x - b_in)_i, 0)` at the final
    /// iterate, in row units (a soft solve: inequality rows only).
    pub max_violation: f64,
}

/// The data of one QP (everything except `H`, which is set once with
/// [`DenseQp::set_hessian`]). Row-major meaning: row `i` of `a_in` is the
/// normal of inequality `i`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct QpProblem<const N: usize, const ME: usize, const MI: usize> {
    /// Linear cost `g`.
    pub g: SVector<f64, N>,
    /// Equality rows `A_eq`.
    pub a_eq: SMatrix<f64, ME, N>,
    /// Equality right side `b_eq`.
    pub b_eq: SVector<f64, ME>,
    /// Inequality rows `A_in` (`A_in x <= b_in`).
    pub a_in: SMatrix<f64, MI, N>,
    /// Inequality right side `b_in`.
    pub b_in: SVector<f64, MI>,
}

impl<const N: usize, const ME: usize, const MI: usize> QpProblem<N, ME, MI> {
    /// All-zero data (every inequality `0 <= 0` holds).
    pub fn zeros() -> Self {
        Self {
            g: SVector::zeros(),
            a_eq: SMatrix::zeros(),
            b_eq: SVector::zeros(),
            a_in: SMatrix::zeros(),
            b_in: SVector::zeros(),
        }
    }
}

/// Every entry finite: `sum 0 v` is 0 for finite data and NaN as soon as one
/// entry is NaN or infinite (branch-free, four lanes).
fn all_finite(slices: &[&[f64]]) -> bool {
    let mut acc = [0.0f64; 4];
    for s in slices {
        let mut chunks = s.chunks_exact(4);
        for c in &mut chunks {
            for (a, v) in acc.iter_mut().zip(c) {
                *a += v * 0.0;
            }
        }
        for (a, v) in acc.iter_mut().zip(chunks.remainder()) {
            *a += v * 0.0;
        }
    }
    acc.iter().sum::<f64>() == 0.0
}

/// KKT residuals of a candidate primal-dual pair (for tests and monitoring).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct KktResidual {
    /// `max |H x + g + A_eq^T l_eq + A_in^T l_in|`.
    pub stationarity: f64,
    /// `max |A_eq x - b_eq|`.
    pub primal_equality: f64,
    /// `max(A_in x - b_in, 0)`.
    pub primal_inequality: f64,
    /// `max(-l_in, 0)`.
    pub dual: f64,
    /// `max |l_in,i (A_in x - b_in)_i|`.
    pub complementarity: f64,
}

/// KKT residuals of `(x, l_eq, l_in)` for the QP `(h, p)`.
pub fn kkt_residual<const N: usize, const ME: usize, const MI: usize>(
    h: &SMatrix<f64, N, N>,
    p: &QpProblem<N, ME, MI>,
    x: &SVector<f64, N>,
    l_eq: &SVector<f64, ME>,
    l_in: &SVector<f64, MI>,
) -> KktResidual {
    let grad = h * x + p.g + p.a_eq.transpose() * l_eq + p.a_in.transpose() * l_in;
    let r_eq = p.a_eq * x - p.b_eq;
    let r_in = p.a_in * x - p.b_in;
    KktResidual {
        stationarity: grad.amax(),
        primal_equality: r_eq.amax(),
        primal_inequality: r_in.iter().fold(0.0, |m, &v| f64::max(m, v)),
        dual: l_in.iter().fold(0.0, |m, &v| f64::max(m, -v)),
        complementarity: r_in
            .iter()
            .zip(l_in.iter())
            .fold(0.0, |m, (&r, &l)| f64::max(m, (r * l).abs())),
    }
}

/// Goldfarb-Idnani dual active-set QP solver with fixed capacities (`N`
/// variables, `ME` equalities, `MI` inequalities); every buffer lives inside
/// the struct, so neither construction nor [`solve`](Self::solve) allocates,
/// and it builds without `alloc`.
#[derive(Debug, Clone)]
pub struct DenseQp<const N: usize, const ME: usize, const MI: usize> {
    settings: DenseQpSettings,
    h: [[f64; N]; N],
    hinv: [[f64; N]; N],
    h_diagonal: bool,
    hessian_set: bool,
    // ---- Cache of the constraint matrices (valid when `rows_set`).
    rows_set: bool,
    a_eq: SMatrix<f64, ME, N>,
    a_in: SMatrix<f64, MI, N>,
    /// `|a_i|_1` of every row (acceptance test).
    n1_eq: [f64; ME],
    n1_in: [f64; MI],
    /// `H^-1 a_i` of every row.
    hi_eq: [[f64; N]; ME],
    hi_in: [[f64; N]; MI],
    /// Gram matrix `a_i^T H^-1 a_j`: equality-equality, equality-inequality
    /// (row: equality), inequality-inequality.
    g_ee: [[f64; ME]; ME],
    g_ei: [[f64; MI]; ME],
    g_ii: [[f64; MI]; MI],
    /// Per form (0 strict, 1 soft): the active equality rows (strict: the
    /// linearly independent ones, in order; soft: all), their Cholesky factor
    /// `L_ee` and its inverse diagonal. The strict entry is cached by
    /// `set_constraints`, the soft one made per soft solve.
    eqs: [[usize; ME]; 2],
    ne_form: [usize; 2],
    lee: [[[f64; ME]; ME]; 2],
    lee_inv: [[f64; ME]; 2],
    /// `(L_ee L_ee^T)^-1` of the strict form (multipliers of the equalities
    /// alone as one matrix-vector product).
    mee_inv: [[f64; ME]; ME],
    /// Strict form: which equality rows are dependent (checked at the end).
    dep_eq: [bool; ME],
    // ---- Working state of one solve.
    /// Number of active equality rows of the current form.
    ne: usize,
    /// Active inequality rows (`ki`), their rows of `L`: `lie[j]` against the
    /// equalities, `lii[j]` against the inequalities, inverse diagonal.
    ai: [usize; N],
    ki: usize,
    lie: [[f64; ME]; N],
    lii: [[f64; N]; N],
    lii_inv: [f64; N],
    lam_e: [f64; ME],
    lam_i: [f64; N],
    x: [f64; N],
    warm: [[usize; N]; 2],
    nwarm: [usize; 2],
    soft: bool,
    /// `P` of the current soft solve (symmetrized from its lower triangle).
    p_soft: [[f64; ME]; ME],
    /// Multipliers by row of the last solve.
    lam_eq: [f64; ME],
    lam_in: [f64; MI],
    last: Option<QpInfo>,
}

/// The soft-equality matrix `P` (`ME x ME`, lower triangle used).
type SoftP<const ME: usize> = SMatrix<f64, ME, ME>;

impl<const N: usize, const ME: usize, const MI: usize> DenseQp<N, ME, MI> {
    /// Creates the solver (no allocation). Errors when `ME > N`, `N == 0`, or
    /// a setting is not finite/positive.
    pub fn new(settings: DenseQpSettings) -> Result<Self> {
        if N == 0 {
            return Err(Error::InvalidSetting {
                name: "N",
                reason: "at least one variable",
            });
        }
        if ME > N {
            return Err(Error::CapacityExceeded {
                name: "equalities",
                capacity: N,
            });
        }
        crate::error::positive("feasibility_tolerance", settings.feasibility_tolerance)?;
        crate::error::positive("dependency_tolerance", settings.dependency_tolerance)?;
        if settings.max_iterations == 0 {
            return Err(Error::InvalidSetting {
                name: "max_iterations",
                reason: "must be positive",
            });
        }
        Ok(Self {
            settings,
            h: [[0.0; N]; N],
            hinv: [[0.0; N]; N],
            h_diagonal: false,
            hessian_set: false,
            rows_set: false,
            a_eq: SMatrix::zeros(),
            a_in: SMatrix::zeros(),
            n1_eq: [0.0; ME],
            n1_in: [0.0; MI],
            hi_eq: [[0.0; N]; ME],
            hi_in: [[0.0; N]; MI],
            g_ee: [[0.0; ME]; ME],
            g_ei: [[0.0; MI]; ME],
            g_ii: [[0.0; MI]; MI],
            eqs: [[0; ME], core::array::from_fn(|i| i)],
            ne_form: [0, ME],
            lee: [[[0.0; ME]; ME]; 2],
            lee_inv: [[0.0; ME]; 2],
            mee_inv: [[0.0; ME]; ME],
            dep_eq: [false; ME],
            ne: 0,
            ai: [0; N],
            ki: 0,
            lie: [[0.0; ME]; N],
            lii: [[0.0; N]; N],
            lii_inv: [0.0; N],
            lam_e: [0.0; ME],
            lam_i: [0.0; N],
            x: [0.0; N],
            warm: [[0; N]; 2],
            nwarm: [0; 2],
            soft: false,
            p_soft: [[0.0; ME]; ME],
            lam_eq: [0.0; ME],
            lam_in: [0.0; MI],
            last: None,
        })
    }

    /// The settings.
    pub fn settings(&self) -> &DenseQpSettings {
        &self.settings
    }

    /// Sets `H` (symmetric positive definite; the upper triangle is used),
    /// factors it and stores `H^-1`. Call again only when `H` changes (it
    /// recomputes the constraint cache of [`set_constraints`](Self::set_constraints)).
    #[allow(clippy::indexing_slicing)] // indices below the const-generic sizes `N`, `ME`, `MI` and the active-set count `<= N`
    pub fn set_hessian(&mut self, h: &SMatrix<f64, N, N>) -> Result<()> {
        if !h.iter().all(|v| v.is_finite()) {
            return Err(Error::NonFinite { name: "hessian" });
        }
        let mut hs = [[0.0; N]; N];
        for i in 0..N {
            for j in 0..N {
                hs[i][j] = if j >= i { h[(i, j)] } else { h[(j, i)] };
            }
        }
        let mut c = [[0.0; N]; N];
        if !cholesky(&hs, &mut c, N) {
            return Err(Error::Singular { name: "hessian" });
        }
        // H^-1 = C^-T C^-1, column by column.
        let mut hinv = [[0.0; N]; N];
        for k in 0..N {
            let mut e = [0.0; N];
            e[k] = 1.0;
            let mut y = [0.0; N];
            forward(&c, &e, &mut y, N);
            let mut col = [0.0; N];
            backward(&c, &y, &mut col, N);
            for i in 0..N {
                hinv[i][k] = col[i];
            }
        }
        for i in 0..N {
            for j in (i + 1)..N {
                let v = 0.5 * (hinv[i][j] + hinv[j][i]);
                hinv[i][j] = v;
                hinv[j][i] = v;
            }
        }
        let diagonal = (0..N).all(|i| (0..N).all(|j| i == j || hs[i][j] == 0.0));
        if diagonal {
            for i in 0..N {
                for j in 0..N {
                    hinv[i][j] = if i == j { 1.0 / hs[i][i] } else { 0.0 };
                }
            }
        }
        self.install_hessian(hs, hinv, diagonal)
    }

    /// Fast path for a diagonal `H = diag(d)`, `d > 0`.
    #[allow(clippy::indexing_slicing)] // indices below the const-generic sizes `N`, `ME`, `MI` and the active-set count `<= N`
    pub fn set_hessian_diagonal(&mut self, d: &SVector<f64, N>) -> Result<()> {
        let mut h = [[0.0; N]; N];
        let mut hinv = [[0.0; N]; N];
        for i in 0..N {
            crate::error::positive("hessian diagonal", d[i])?;
            h[i][i] = d[i];
            hinv[i][i] = 1.0 / d[i];
        }
        self.install_hessian(h, hinv, true)
    }

    /// Sets `H` together with a precomputed `H^-1` (the caller vouches that
    /// they are inverse to each other; only finiteness is checked).
    #[allow(clippy::indexing_slicing)] // indices below the const-generic sizes `N`, `ME`, `MI` and the active-set count `<= N`
    pub fn set_hessian_and_inverse(
        &mut self,
        h: &SMatrix<f64, N, N>,
        h_inv: &SMatrix<f64, N, N>,
    ) -> Result<()> {
        if !h.iter().chain(h_inv.iter()).all(|v| v.is_finite()) {
            return Err(Error::NonFinite { name: "hessian" });
        }
        let mut hs = [[0.0; N]; N];
        let mut hi = [[0.0; N]; N];
        for i in 0..N {
            for j in 0..N {
                hs[i][j] = h[(i, j)];
                hi[i][j] = h_inv[(i, j)];
            }
        }
        let diagonal = (0..N).all(|i| (0..N).all(|j| i == j || hs[i][j] == 0.0));
        self.install_hessian(hs, hi, diagonal)
    }

    fn install_hessian(
        &mut self,
        h: [[f64; N]; N],
        hinv: [[f64; N]; N],
        diagonal: bool,
    ) -> Result<()> {
        self.h = h;
        self.hinv = hinv;
        self.h_diagonal = diagonal;
        self.hessian_set = true;
        self.nwarm = [0; 2];
        if self.rows_set {
            let (a_eq, a_in) = (self.a_eq, self.a_in);
            self.set_constraints(&a_eq, &a_in)?;
        }
        Ok(())
    }

    /// The Hessian `H` in use.
    #[allow(clippy::indexing_slicing)] // indices below the const-generic sizes `N`, `ME`, `MI` and the active-set count `<= N`
    pub fn hessian(&self) -> SMatrix<f64, N, N> {
        SMatrix::from_fn(|i, j| self.h[i][j])
    }

    /// Sets the constraint matrices and caches everything that depends only
    /// on them and `H` (`H^-1 a_i`, the Gram matrix of all rows, the
    /// factored equalities); [`solve_rhs`](Self::solve_rhs) and
    /// [`solve_soft`](Self::solve_soft) then take only the vectors. About
    /// `(ME + MI) N (N + ME + MI)` flops (fewer for a diagonal `H`): call it
    /// when the matrices change, not per tick. Errors: no Hessian set yet,
    /// non-finite entries (the cache is then cleared). Keeps the warm start
    /// (indices of rows; a stale set only costs drop steps).
    #[allow(clippy::indexing_slicing)] // indices below the const-generic sizes `N`, `ME`, `MI` and the active-set count `<= N`
    pub fn set_constraints(
        &mut self,
        a_eq: &SMatrix<f64, ME, N>,
        a_in: &SMatrix<f64, MI, N>,
    ) -> Result<()> {
        self.rows_set = false;
        if !self.hessian_set {
            return Err(Error::InvalidSetting {
                name: "hessian",
                reason: "call set_hessian before set_constraints",
            });
        }
        if !all_finite(&[a_eq.as_slice(), a_in.as_slice()]) {
            return Err(Error::NonFinite {
                name: "constraint matrix",
            });
        }
        self.a_eq = *a_eq;
        self.a_in = *a_in;
        for i in 0..ME {
            let a: [f64; N] = core::array::from_fn(|j| a_eq[(i, j)]);
            self.n1_eq[i] = a.iter().map(|v| v.abs()).sum();
            self.hi_eq[i] = self.apply_hinv(&a);
        }
        for i in 0..MI {
            let a: [f64; N] = core::array::from_fn(|j| a_in[(i, j)]);
            self.n1_in[i] = a.iter().map(|v| v.abs()).sum();
            self.hi_in[i] = self.apply_hinv(&a);
        }
        for i in 0..ME {
            let a: [f64; N] = core::array::from_fn(|j| a_eq[(i, j)]);
            for j in 0..ME {
                self.g_ee[i][j] = dot(&a, &self.hi_eq[j]);
            }
            for j in 0..MI {
                self.g_ei[i][j] = dot(&a, &self.hi_in[j]);
            }
        }
        for i in 0..MI {
            let a: [f64; N] = core::array::from_fn(|j| a_in[(i, j)]);
            for j in i..MI {
                let v = dot(&a, &self.hi_in[j]);
                self.g_ii[i][j] = v;
                self.g_ii[j][i] = v;
            }
        }
        // Symmetrize the equality block (round-off of the two products).
        for i in 0..ME {
            for j in (i + 1)..ME {
                let v = 0.5 * (self.g_ee[i][j] + self.g_ee[j][i]);
                self.g_ee[i][j] = v;
                self.g_ee[j][i] = v;
            }
        }
        // Factor the equalities one at a time, skipping dependent rows.
        let tol = self.settings.dependency_tolerance;
        let mut ne = 0usize;
        let mut l = [[0.0; ME]; ME];
        let mut linv = [0.0; ME];
        let mut ids = [0usize; ME];
        let mut dep = [false; ME];
        for e in 0..ME {
            let mut v = [0.0; ME];
            let mut ss = 0.0;
            for j in 0..ne {
                let mut s = self.g_ee[ids[j]][e];
                for q in 0..j {
                    s -= l[j][q] * v[q];
                }
                v[j] = s * linv[j];
                ss += v[j] * v[j];
            }
            let mu = self.g_ee[e][e];
            let d2 = mu - ss;
            if d2.is_nan() || d2 <= tol * mu || ne >= N {
                dep[e] = true;
                continue;
            }
            let d = sqrt(d2);
            l[ne][..ne].copy_from_slice(&v[..ne]);
            l[ne][ne] = d;
            linv[ne] = 1.0 / d;
            ids[ne] = e;
            ne += 1;
        }
        // (L L^T)^-1 column by column.
        let mut minv = [[0.0; ME]; ME];
        for c in 0..ne {
            let mut y = [0.0; ME];
            for i in 0..ne {
                let mut s = if i == c { 1.0 } else { 0.0 };
                for q in 0..i {
                    s -= l[i][q] * y[q];
                }
                y[i] = s * linv[i];
            }
            for i in (0..ne).rev() {
                let mut s = y[i];
                for q in (i + 1)..ne {
                    s -= l[q][i] * minv[q][c];
                }
                minv[i][c] = s * linv[i];
            }
        }
        self.mee_inv = minv;
        self.eqs[0] = ids;
        self.ne_form[0] = ne;
        self.lee[0] = l;
        self.lee_inv[0] = linv;
        self.dep_eq = dep;
        self.rows_set = true;
        Ok(())
    }

    #[allow(clippy::indexing_slicing)] // indices below the const-generic sizes `N`, `ME`, `MI` and the active-set count `<= N`
    fn apply_hinv(&self, a: &[f64; N]) -> [f64; N] {
        let mut out = [0.0; N];
        if self.h_diagonal {
            for i in 0..N {
                out[i] = self.hinv[i][i] * a[i];
            }
        } else {
            matvec(&self.hinv, a, &mut out);
        }
        out
    }

    /// Forgets the warm-start active sets.
    pub fn reset(&mut self) {
        self.nwarm = [0; 2];
        self.last = None;
    }

    /// The solution of the last solve, `Some` only if it was `Solved`.
    #[allow(clippy::indexing_slicing)] // indices below the const-generic sizes `N`, `ME`, `MI` and the active-set count `<= N`
    pub fn solution(&self) -> Option<SVector<f64, N>> {
        match self.last {
            Some(QpInfo {
                status: QpStatus::Solved,
                ..
            }) => Some(SVector::from_fn(|i, _| self.x[i])),
            _ => None,
        }
    }

    /// Multipliers `(l_eq, l_in)` of the last solve (`l_in >= 0`, zero for
    /// inactive rows), `Some` only if it was `Solved`; sign convention of
    /// [`kkt_residual`]. After a soft solve `l_eq = P^-1 (A_eq x - b_eq)`
    /// (the penalty's gradient).
    #[allow(clippy::indexing_slicing)] // indices below the const-generic sizes `N`, `ME`, `MI` and the active-set count `<= N`
    pub fn multipliers(&self) -> Option<(SVector<f64, ME>, SVector<f64, MI>)> {
        self.solution()?;
        Some((
            SVector::from_fn(|i, _| self.lam_eq[i]),
            SVector::from_fn(|i, _| self.lam_in[i]),
        ))
    }

    /// Active inequality rows of the last solve (the warm-start set of its
    /// form), as indices into `a_in`.
    #[allow(clippy::indexing_slicing)] // indices below the const-generic sizes `N`, `ME`, `MI` and the active-set count `<= N`
    pub fn active_inequalities(&self) -> impl Iterator<Item = usize> + '_ {
        let f = usize::from(self.soft);
        self.warm[f].iter().take(self.nwarm[f]).copied()
    }

    /// Diagnostics of the last solve.
    pub fn info(&self) -> Option<QpInfo> {
        self.last
    }

    /// Solves the QP `(H, p)`. Never allocates, never panics. Errors only if
    /// no Hessian was set; everything else is a [`QpStatus`]. The matrices of
    /// `p` are compared with the cached ones and cached anew when they differ
    /// ([`set_constraints`](Self::set_constraints)); a caller whose matrices
    /// stay constant saves that comparison with [`solve_rhs`](Self::solve_rhs).
    pub fn solve(&mut self, p: &QpProblem<N, ME, MI>) -> Result<QpInfo> {
        if !self.hessian_set {
            return Err(Error::InvalidSetting {
                name: "hessian",
                reason: "call set_hessian before solve",
            });
        }
        if !self.rows_set
            || !bits_equal(p.a_eq.as_slice(), self.a_eq.as_slice())
            || !bits_equal(p.a_in.as_slice(), self.a_in.as_slice())
        {
            // NaN never compares equal: non-finite matrices always land here.
            if self.set_constraints(&p.a_eq, &p.a_in).is_err() {
                return Ok(self.non_finite());
            }
        }
        self.solve_rhs(&p.g, &p.b_eq, &p.b_in)
    }

    /// Solves with the cached matrices of [`set_constraints`](Self::set_constraints)
    /// (or of the last [`solve`](Self::solve)) and new vectors `g`, `b_eq`,
    /// `b_in`. Errors: no Hessian or no constraint matrices set.
    pub fn solve_rhs(
        &mut self,
        g: &SVector<f64, N>,
        b_eq: &SVector<f64, ME>,
        b_in: &SVector<f64, MI>,
    ) -> Result<QpInfo> {
        self.check_ready()?;
        if !all_finite(&[g.as_slice(), b_eq.as_slice(), b_in.as_slice()]) {
            return Ok(self.non_finite());
        }
        let info = self.run(g, b_eq, b_in, None);
        self.last = Some(info);
        Ok(info)
    }

    /// Solves the soft-equality form: `min 1/2 x^T H x + g^T x + 1/2 e^T
    /// P^-1 e` with `e = A_eq x - b_eq`, subject to `A_in x <= b_in`, with the
    /// cached matrices. `p_eq` (`ME x ME`, symmetric positive definite, lower
    /// triangle used) is the inverse of the penalty's Hessian: the relaxed
    /// problem (5.181) with weight `W_SD` has `P = (2 W_SD)^-1`. A `P` that is
    /// not positive definite is [`QpStatus::NumericalFailure`]. Warm-started
    /// from the previous soft solve. Errors: no Hessian or no matrices set.
    pub fn solve_soft(
        &mut self,
        g: &SVector<f64, N>,
        b_eq: &SVector<f64, ME>,
        b_in: &SVector<f64, MI>,
        p_eq: &SoftP<ME>,
    ) -> Result<QpInfo> {
        self.check_ready()?;
        if !all_finite(&[
            g.as_slice(),
            b_eq.as_slice(),
            b_in.as_slice(),
            p_eq.as_slice(),
        ]) {
            return Ok(self.non_finite());
        }
        let info = self.run(g, b_eq, b_in, Some(p_eq));
        self.last = Some(info);
        Ok(info)
    }

    fn check_ready(&self) -> Result<()> {
        if !self.hessian_set {
            return Err(Error::InvalidSetting {
                name: "hessian",
                reason: "call set_hessian before solve",
            });
        }
        if !self.rows_set {
            return Err(Error::InvalidSetting {
                name: "constraints",
                reason: "call set_constraints (or solve) before solve_rhs",
            });
        }
        Ok(())
    }

    fn non_finite(&mut self) -> QpInfo {
        self.nwarm = [0; 2];
        let info = QpInfo {
            status: QpStatus::NonFiniteInput,
            iterations: 0,
            active_inequalities: 0,
            objective: f64::NAN,
            max_violation: f64::NAN,
        };
        self.last = Some(info);
        info
    }

    /// `L v = (m_e, m_i)` for the current factor; returns `|v|^2`.
    #[inline]
    #[allow(clippy::indexing_slicing)] // indices below the const-generic sizes `N`, `ME`, `MI` and the active-set count `<= N`
    fn forward_split(
        &self,
        m_e: &[f64; ME],
        m_i: &[f64; N],
        v_e: &mut [f64; ME],
        v_i: &mut [f64; N],
    ) -> f64 {
        let f = usize::from(self.soft);
        let (lee, lee_inv) = (&self.lee[f], &self.lee_inv[f]);
        let mut ss = 0.0;
        for j in 0..self.ne {
            let mut s = m_e[j];
            for q in 0..j {
                s -= lee[j][q] * v_e[q];
            }
            v_e[j] = s * lee_inv[j];
            ss += v_e[j] * v_e[j];
        }
        for j in 0..self.ki {
            let mut s = m_i[j];
            for q in 0..self.ne {
                s -= self.lie[j][q] * v_e[q];
            }
            for q in 0..j {
                s -= self.lii[j][q] * v_i[q];
            }
            v_i[j] = s * self.lii_inv[j];
            ss += v_i[j] * v_i[j];
        }
        ss
    }

    /// `L^T r = v` for the current factor.
    #[inline]
    #[allow(clippy::indexing_slicing)] // indices below the const-generic sizes `N`, `ME`, `MI` and the active-set count `<= N`
    fn backward_split(
        &self,
        v_e: &[f64; ME],
        v_i: &[f64; N],
        r_e: &mut [f64; ME],
        r_i: &mut [f64; N],
    ) {
        let k = self.ki;
        let f = usize::from(self.soft);
        let (lee, lee_inv) = (&self.lee[f], &self.lee_inv[f]);
        for j in (0..k).rev() {
            let mut s = v_i[j];
            for q in (j + 1)..k {
                s -= self.lii[q][j] * r_i[q];
            }
            r_i[j] = s * self.lii_inv[j];
        }
        for j in (0..self.ne).rev() {
            let mut s = v_e[j];
            for q in 0..k {
                s -= self.lie[q][j] * r_i[q];
            }
            for q in (j + 1)..self.ne {
                s -= lee[q][j] * r_e[q];
            }
            r_e[j] = s * lee_inv[j];
        }
    }

    /// The Gram column of inequality `p` against the active set.
    #[inline]
    #[allow(clippy::indexing_slicing)] // indices below the const-generic sizes `N`, `ME`, `MI` and the active-set count `<= N`
    fn gram_column(&self, p: usize, m_e: &mut [f64; ME], m_i: &mut [f64; N]) {
        let eqs = &self.eqs[usize::from(self.soft)];
        for j in 0..self.ne {
            m_e[j] = self.g_ei[eqs[j]][p];
        }
        for j in 0..self.ki {
            m_i[j] = self.g_ii[self.ai[j]][p];
        }
    }

    /// Appends inequality `p` with its factor row `(v_e, v_i, sqrt(d2))`.
    #[inline]
    #[allow(clippy::indexing_slicing)] // indices below the const-generic sizes `N`, `ME`, `MI` and the active-set count `<= N`
    fn append(&mut self, p: usize, v_e: &[f64; ME], v_i: &[f64; N], d2: f64) {
        let k = self.ki;
        let d = sqrt(d2);
        self.ai[k] = p;
        self.lie[k] = *v_e;
        self.lii[k][..k].copy_from_slice(&v_i[..k]);
        self.lii[k][k] = d;
        self.lii_inv[k] = 1.0 / d;
        self.ki = k + 1;
    }

    /// Whether the active set is full (no further independent row fits).
    #[inline]
    fn full(&self) -> bool {
        if self.soft {
            self.ki >= N
        } else {
            self.ne + self.ki >= N
        }
    }

    #[allow(clippy::indexing_slicing)] // indices below the const-generic sizes `N`, `ME`, `MI` and the active-set count `<= N`
    fn run(
        &mut self,
        g: &SVector<f64, N>,
        b_eq: &SVector<f64, ME>,
        b_in: &SVector<f64, MI>,
        p_eq: Option<&SoftP<ME>>,
    ) -> QpInfo {
        let tol = self.settings.feasibility_tolerance;
        let dep_tol = self.settings.dependency_tolerance;
        let mut iterations = 0usize;
        // Unconstrained minimizer x0 = -H^-1 g (zero for g = 0).
        let g_zero = g.iter().all(|&v| v == 0.0);
        let mut x0 = [0.0; N];
        if !g_zero {
            let ga: [f64; N] = core::array::from_fn(|i| g[i]);
            x0 = self.apply_hinv(&ga);
            for v in x0.iter_mut() {
                *v = -*v;
            }
        }
        // The equality block of the factor.
        self.soft = p_eq.is_some();
        self.ki = 0;
        if let Some(pm) = p_eq {
            let mut a = [[0.0; ME]; ME];
            for i in 0..ME {
                for j in 0..=i {
                    a[i][j] = self.g_ee[i][j] + pm[(i, j)];
                    a[j][i] = a[i][j];
                    self.p_soft[i][j] = pm[(i, j)];
                    self.p_soft[j][i] = pm[(i, j)];
                }
            }
            let mut l = [[0.0; ME]; ME];
            if !cholesky_small(&a, &mut l) {
                self.ne = 0;
                return self.failed(QpStatus::NumericalFailure, g, b_eq, b_in, iterations);
            }
            for i in 0..ME {
                self.lee_inv[1][i] = 1.0 / l[i][i];
            }
            self.lee[1] = l;
        }
        self.ne = self.ne_form[usize::from(self.soft)];
        let form = usize::from(self.soft);
        let mut m_e = [0.0; ME];
        let mut m_i = [0.0; N];
        let mut v_e = [0.0; ME];
        let mut v_i = [0.0; N];
        if self.settings.warm_start {
            for w in 0..self.nwarm[form] {
                let p = self.warm[form][w];
                if self.full() {
                    break;
                }
                self.gram_column(p, &mut m_e, &mut m_i);
                let ss = self.forward_split(&m_e, &m_i, &mut v_e, &mut v_i);
                let mu = self.g_ii[p][p];
                let d2 = mu - ss;
                if d2.is_nan() || d2 <= dep_tol * mu {
                    continue;
                }
                self.append(p, &v_e, &v_i, d2);
            }
        }
        self.nwarm[form] = 0;
        // Multipliers of the starting set; drop inequalities with negative
        // multipliers until the start is dual feasible.
        loop {
            self.solve_multipliers(&x0, g_zero, b_eq, b_in);
            let scale = self
                .lam_e
                .iter()
                .take(self.ne)
                .chain(self.lam_i.iter().take(self.ki))
                .fold(1.0, |s, v| fast_max(s, v.abs()));
            let mut worst = None;
            let mut wv: f64 = 0.0;
            for j in 0..self.ki {
                if self.lam_i[j] < wv.min(-1e-13 * scale) {
                    wv = self.lam_i[j];
                    worst = Some(j);
                }
            }
            match worst {
                Some(j) => {
                    iterations += 1;
                    if !self.drop(j) {
                        return self.failed(QpStatus::NumericalFailure, g, b_eq, b_in, iterations);
                    }
                }
                None => break,
            }
        }
        if !self.soft {
            for e in 0..ME {
                if self.dep_eq[e] {
                    let a: [f64; N] = core::array::from_fn(|j| self.a_eq[(e, j)]);
                    let b = b_eq[e];
                    if (dot(&a, &self.x) - b).abs() > tol * (1.0 + b.abs()) {
                        return self.failed(QpStatus::Infeasible, g, b_eq, b_in, iterations);
                    }
                }
            }
        }
        // Main dual loop: add the most violated inequality.
        let mut r_e = [0.0; ME];
        let mut r_i = [0.0; N];
        let mut bb = [0.0; MI];
        bb.copy_from_slice(b_in.as_slice());
        // Row i is violated when a_i^T x - b_i > tol (1 + |b_i|).
        let mut tl = [0.0; MI];
        for (t, b) in tl.iter_mut().zip(bb.iter()) {
            *t = tol * (1.0 + b.abs());
        }
        let mut stepped = false;
        loop {
            let res = residual(&self.a_in, &bb, &self.x);
            let mut pick = None;
            let mut best = 0.0;
            for i in 0..MI {
                let e = res[i] - tl[i];
                if e > best {
                    best = e;
                    pick = Some(i);
                }
            }
            let Some(p) = pick else {
                if stepped {
                    // Recompute x from the multipliers for accuracy.
                    self.x_from_multipliers(&x0);
                    let res = residual(&self.a_in, &bb, &self.x);
                    return self.finish(g, b_eq, b_in, &res, None, QpStatus::Solved, iterations);
                }
                let viol = res.iter().fold(0.0, |m, &v| fast_max(m, v));
                return self.finish(
                    g,
                    b_eq,
                    b_in,
                    &res,
                    Some(viol),
                    QpStatus::Solved,
                    iterations,
                );
            };
            stepped = true;
            let a: [f64; N] = core::array::from_fn(|j| self.a_in[(p, j)]);
            let b = bb[p];
            let mu = self.g_ii[p][p];
            let mut t_acc = 0.0;
            loop {
                if iterations >= self.settings.max_iterations {
                    return self.failed(QpStatus::IterationLimit, g, b_eq, b_in, iterations);
                }
                iterations += 1;
                self.gram_column(p, &mut m_e, &mut m_i);
                let ss = self.forward_split(&m_e, &m_i, &mut v_e, &mut v_i);
                self.backward_split(&v_e, &v_i, &mut r_e, &mut r_i);
                let delta2 = mu - ss;
                // NaN counts as dependent (no step along it).
                let dependent = self.full() || delta2.is_nan() || delta2 <= dep_tol * mu;
                let mut t2 = f64::INFINITY;
                let mut kdrop = None;
                for j in 0..self.ki {
                    if r_i[j] > 0.0 {
                        let t = self.lam_i[j] / r_i[j];
                        if t < t2 {
                            t2 = t;
                            kdrop = Some(j);
                        }
                    }
                }
                let s = dot(&a, &self.x) - b;
                let t1 = if dependent { f64::INFINITY } else { s / delta2 };
                if !t1.is_finite() && kdrop.is_none() {
                    return self.failed(QpStatus::Infeasible, g, b_eq, b_in, iterations);
                }
                let t = f64::min(t1, t2).max(0.0);
                if !dependent {
                    // z = H^-1 a - H^-1 N r.
                    let mut z = self.hi_in[p];
                    for j in 0..self.ne {
                        let rj = r_e[j];
                        let e = self.eqs[form][j];
                        for (zi, hj) in z.iter_mut().zip(self.hi_eq[e].iter()) {
                            *zi -= hj * rj;
                        }
                    }
                    for j in 0..self.ki {
                        let rj = r_i[j];
                        for (zi, hj) in z.iter_mut().zip(self.hi_in[self.ai[j]].iter()) {
                            *zi -= hj * rj;
                        }
                    }
                    for (xi, zi) in self.x.iter_mut().zip(z.iter()) {
                        *xi -= t * zi;
                    }
                }
                for j in 0..self.ne {
                    self.lam_e[j] -= t * r_e[j];
                }
                for j in 0..self.ki {
                    self.lam_i[j] -= t * r_i[j];
                }
                t_acc += t;
                match kdrop {
                    Some(j) if t2 < t1 => {
                        if !self.drop(j) {
                            return self.failed(
                                QpStatus::NumericalFailure,
                                g,
                                b_eq,
                                b_in,
                                iterations,
                            );
                        }
                    }
                    _ => {
                        // Full step: add the constraint (v is its factor row).
                        let k = self.ki;
                        self.append(p, &v_e, &v_i, delta2);
                        self.lam_i[k] = t_acc;
                        break;
                    }
                }
            }
        }
    }

    /// `lam = M^-1 (N^T x0 - b_W)`, `x = x0 - H^-1 N lam`.
    #[allow(clippy::indexing_slicing)] // indices below the const-generic sizes `N`, `ME`, `MI` and the active-set count `<= N`
    fn solve_multipliers(
        &mut self,
        x0: &[f64; N],
        x0_zero: bool,
        b_eq: &SVector<f64, ME>,
        b_in: &SVector<f64, MI>,
    ) {
        let mut rhs_e = [0.0; ME];
        let mut rhs_i = [0.0; N];
        let f = usize::from(self.soft);
        for j in 0..self.ne {
            let e = self.eqs[f][j];
            let ax = if x0_zero {
                0.0
            } else {
                (0..N).map(|c| self.a_eq[(e, c)] * x0[c]).sum()
            };
            rhs_e[j] = ax - b_eq[e];
        }
        for j in 0..self.ki {
            let i = self.ai[j];
            let ax = if x0_zero {
                0.0
            } else {
                (0..N).map(|c| self.a_in[(i, c)] * x0[c]).sum()
            };
            rhs_i[j] = ax - b_in[i];
        }
        let mut le = [0.0; ME];
        let mut li = [0.0; N];
        if f == 0 && self.ki == 0 {
            // Equalities alone: one product with the cached (L L^T)^-1
            // instead of two dependent triangular solves.
            for j in 0..self.ne {
                le[j] = (0..self.ne).map(|q| self.mee_inv[j][q] * rhs_e[q]).sum();
            }
        } else {
            let mut y_e = [0.0; ME];
            let mut y_i = [0.0; N];
            self.forward_split(&rhs_e, &rhs_i, &mut y_e, &mut y_i);
            self.backward_split(&y_e, &y_i, &mut le, &mut li);
        }
        self.lam_e = le;
        self.lam_i = li;
        self.x_from_multipliers(x0);
    }

    /// `x = x0 - H^-1 N lam`.
    #[allow(clippy::indexing_slicing)] // indices below the const-generic sizes `N`, `ME`, `MI` and the active-set count `<= N`
    fn x_from_multipliers(&mut self, x0: &[f64; N]) {
        let mut x = *x0;
        let f = usize::from(self.soft);
        for j in 0..self.ne {
            let lj = self.lam_e[j];
            for (xi, hj) in x.iter_mut().zip(self.hi_eq[self.eqs[f][j]].iter()) {
                *xi -= hj * lj;
            }
        }
        for j in 0..self.ki {
            let lj = self.lam_i[j];
            for (xi, hj) in x.iter_mut().zip(self.hi_in[self.ai[j]].iter()) {
                *xi -= hj * lj;
            }
        }
        self.x = x;
    }

    /// Removes active inequality `j` and refactors rows `j..` of `L_ii`
    /// (rows of `L_ie` do not depend on the other inequalities).
    #[allow(clippy::indexing_slicing)] // indices below the const-generic sizes `N`, `ME`, `MI` and the active-set count `<= N`
    fn drop(&mut self, j: usize) -> bool {
        let k = self.ki;
        for q in j..k - 1 {
            self.ai[q] = self.ai[q + 1];
            self.lam_i[q] = self.lam_i[q + 1];
            self.lie[q] = self.lie[q + 1];
            self.lii[q] = self.lii[q + 1];
        }
        self.ki = k - 1;
        for i in j..self.ki {
            for c in j..=i {
                let mut s = self.g_ii[self.ai[i]][self.ai[c]];
                for q in 0..self.ne {
                    s -= self.lie[i][q] * self.lie[c][q];
                }
                for q in 0..c {
                    s -= self.lii[i][q] * self.lii[c][q];
                }
                if c == i {
                    if s.is_nan() || s <= 0.0 {
                        return false;
                    }
                    let d = sqrt(s);
                    self.lii[i][i] = d;
                    self.lii_inv[i] = 1.0 / d;
                } else {
                    self.lii[i][c] = s * self.lii_inv[c];
                }
            }
        }
        true
    }

    /// A failed solve: the iterate is reported (objective, violation) but not
    /// offered as a solution; the warm start of this form is cleared.
    fn failed(
        &mut self,
        status: QpStatus,
        g: &SVector<f64, N>,
        b_eq: &SVector<f64, ME>,
        b_in: &SVector<f64, MI>,
        iterations: usize,
    ) -> QpInfo {
        let mut bb = [0.0; MI];
        bb.copy_from_slice(b_in.as_slice());
        let res = residual(&self.a_in, &bb, &self.x);
        self.finish(g, b_eq, b_in, &res, None, status, iterations)
    }

    /// Objective, violation, acceptance test, multipliers by row and the
    /// warm start of the next solve. `res = A_in x - b_in` at the final `x`.
    #[allow(clippy::too_many_arguments)]
    #[allow(clippy::indexing_slicing)] // indices below the const-generic sizes `N`, `ME`, `MI` and the active-set count `<= N`
    fn finish(
        &mut self,
        g: &SVector<f64, N>,
        b_eq: &SVector<f64, ME>,
        b_in: &SVector<f64, MI>,
        res: &[f64; MI],
        checked: Option<f64>,
        status: QpStatus,
        iterations: usize,
    ) -> QpInfo {
        let x = self.x;
        let mut objective = 0.0;
        if self.h_diagonal {
            for i in 0..N {
                objective += x[i] * (0.5 * self.h[i][i] * x[i] + g[i]);
            }
        } else {
            for i in 0..N {
                objective += x[i] * (0.5 * dot(&self.h[i], &x) + g[i]);
            }
        }
        let mut soft_ok = true;
        if self.soft {
            // 1/2 e^T P^-1 e, e = A_eq x - b_eq evaluated directly (not as
            // P lam_e, which holds only to the dual iteration's round-off).
            let mut bq = [0.0; ME];
            bq.copy_from_slice(b_eq.as_slice());
            let e = residual(&self.a_eq, &bq, &x);
            let mut l = [[0.0; ME]; ME];
            soft_ok = cholesky_small(&self.p_soft, &mut l);
            if soft_ok {
                let mut y = [0.0; ME];
                forward(&l, &e, &mut y, ME);
                objective += 0.5 * y.iter().map(|v| v * v).sum::<f64>();
            } else {
                objective = f64::NAN;
            }
        }
        // Relative acceptance test of the final x: a residual beyond
        // 100 tol (1 + |b_i| + |a_i|_1 |x|_inf) is not round-off.
        let xmax = x.iter().fold(0.0, |m, v| fast_max(m, v.abs()));
        let accept = 100.0 * self.settings.feasibility_tolerance;
        let mut viol: f64 = 0.0;
        let mut bad = false;
        if !self.soft {
            let mut bq = [0.0; ME];
            bq.copy_from_slice(b_eq.as_slice());
            let r_eq = residual(&self.a_eq, &bq, &x);
            for i in 0..ME {
                let s = r_eq[i].abs();
                viol = viol.max(s);
                bad |= s > accept * (1.0 + bq[i].abs() + self.n1_eq[i] * xmax);
            }
        }
        match checked {
            // The dual loop just verified res_i <= tol (1 + |b_i|) at this x,
            // well inside the acceptance bound.
            Some(v) => viol = viol.max(v),
            None => {
                for i in 0..MI {
                    let s = res[i];
                    viol = viol.max(s);
                    bad |= s > accept * (1.0 + b_in[i].abs() + self.n1_in[i] * xmax);
                }
            }
        }
        let status = if status == QpStatus::Solved && (bad || !soft_ok || !objective.is_finite()) {
            QpStatus::NumericalFailure
        } else {
            status
        };
        self.lam_eq = [0.0; ME];
        self.lam_in = [0.0; MI];
        let form = usize::from(self.soft);
        for j in 0..self.ne {
            self.lam_eq[self.eqs[form][j]] = self.lam_e[j];
        }
        for j in 0..self.ki {
            self.lam_in[self.ai[j]] = self.lam_i[j];
        }
        // Keep the active set of a solved problem, and of an infeasible one
        // (dual feasible by construction: the next solve of a drifting
        // sequence starts where infeasibility was found, in a few steps).
        if matches!(status, QpStatus::Solved | QpStatus::Infeasible) {
            self.warm[form][..self.ki].copy_from_slice(&self.ai[..self.ki]);
            self.nwarm[form] = self.ki;
        } else {
            self.nwarm[form] = 0;
        }
        QpInfo {
            status,
            iterations,
            active_inequalities: self.ki,
            objective,
            max_violation: viol,
        }
    }
}

/// `max(a, b)` as one `maxsd` (`f64::max` adds NaN handling; here the
/// operands are finite, and a NaN `b` is caught by the acceptance test).
#[inline]
fn fast_max(a: f64, b: f64) -> f64 {
    if b > a { b } else { a }
}

/// Bitwise equality of two slices, branch-free (nalgebra's `==` on a
/// 22x12 matrix costs 0.8 us; this about 30 ns). `-0.0` and `0.0` differ
/// (a harmless recache); the cache never holds a NaN.
#[inline]
fn bits_equal(a: &[f64], b: &[f64]) -> bool {
    a.len() == b.len()
        && a.iter()
            .zip(b)
            .fold(0u64, |acc, (x, y)| acc | (x.to_bits() ^ y.to_bits()))
            == 0
}

/// `A x - b` for a column-major `A` (contiguous columns).
#[inline]
fn residual<const M: usize, const N: usize>(
    a: &SMatrix<f64, M, N>,
    b: &[f64; M],
    x: &[f64; N],
) -> [f64; M] {
    let mut r = [0.0; M];
    for (ri, bi) in r.iter_mut().zip(b) {
        *ri = -bi;
    }
    if M > 0 {
        for (col, &xj) in a.as_slice().chunks_exact(M).zip(x) {
            for (ri, aij) in r.iter_mut().zip(col) {
                *ri += aij * xj;
            }
        }
    }
    r
}

/// Dot product with four partial sums (independent dependency chains).
#[inline]
#[allow(clippy::indexing_slicing)] // indices below the const-generic sizes `N`, `ME`, `MI` and the active-set count `<= N`
fn dot<const N: usize>(a: &[f64; N], b: &[f64; N]) -> f64 {
    let mut s = [0.0; 4];
    let mut ca = a.chunks_exact(4);
    let mut cb = b.chunks_exact(4);
    for (x, y) in (&mut ca).zip(&mut cb) {
        for q in 0..4 {
            s[q] += x[q] * y[q];
        }
    }
    let mut t = (s[0] + s[1]) + (s[2] + s[3]);
    for (x, y) in ca.remainder().iter().zip(cb.remainder()) {
        t += x * y;
    }
    t
}

#[inline]
fn matvec<const N: usize>(m: &[[f64; N]; N], v: &[f64; N], out: &mut [f64; N]) {
    for (o, row) in out.iter_mut().zip(m.iter()) {
        *o = dot(row, v);
    }
}

/// Solves `L y = b` for the leading `k x k` block.
#[inline]
#[allow(clippy::indexing_slicing)] // indices below the const-generic sizes `N`, `ME`, `MI` and the active-set count `<= N`
fn forward<const N: usize>(l: &[[f64; N]; N], b: &[f64; N], y: &mut [f64; N], k: usize) {
    for i in 0..k {
        let mut s = b[i];
        for q in 0..i {
            s -= l[i][q] * y[q];
        }
        y[i] = s / l[i][i];
    }
}

/// Solves `L^T x = y` for the leading `k x k` block.
#[inline]
#[allow(clippy::indexing_slicing)] // indices below the const-generic sizes `N`, `ME`, `MI` and the active-set count `<= N`
fn backward<const N: usize>(l: &[[f64; N]; N], y: &[f64; N], x: &mut [f64; N], k: usize) {
    for i in (0..k).rev() {
        let mut s = y[i];
        for q in (i + 1)..k {
            s -= l[q][i] * x[q];
        }
        x[i] = s / l[i][i];
    }
}

/// Lower Cholesky factor of the leading `k x k` block; false if not PD.
#[allow(clippy::indexing_slicing)] // indices below the const-generic sizes `N`, `ME`, `MI` and the active-set count `<= N`
fn cholesky<const N: usize>(a: &[[f64; N]; N], l: &mut [[f64; N]; N], k: usize) -> bool {
    for i in 0..k {
        for c in 0..=i {
            let mut s = a[i][c];
            for q in 0..c {
                s -= l[i][q] * l[c][q];
            }
            if c == i {
                if !s.is_finite() || s <= 0.0 {
                    return false;
                }
                l[i][i] = sqrt(s);
            } else {
                l[i][c] = s / l[c][c];
            }
        }
    }
    true
}

/// Lower Cholesky factor of a full `M x M` matrix; false if not PD.
fn cholesky_small<const M: usize>(a: &[[f64; M]; M], l: &mut [[f64; M]; M]) -> bool {
    cholesky(a, l, M)
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    use rand::{RngExt, SeedableRng};
    use rand_xoshiro::Xoshiro256PlusPlus;

    /// The seeded stream of the tests (xoshiro256++), uniform in `[-1, 1)`,
    /// for random problems from a proptest seed.
    struct Rng(Xoshiro256PlusPlus);
    impl Rng {
        fn new(seed: u64) -> Self {
            Self(Xoshiro256PlusPlus::seed_from_u64(seed))
        }
        fn next(&mut self) -> f64 {
            self.0.random_range(-1.0..1.0)
        }
    }

    const N: usize = 6;
    const ME: usize = 2;
    const MI: usize = 10;

    /// A random PD `H` and a problem feasible at a random point (some
    /// inequalities tight, some slack, some violated by the unconstrained
    /// minimizer).
    fn random(seed: u64) -> (SMatrix<f64, N, N>, QpProblem<N, ME, MI>) {
        let mut r = Rng::new(seed);
        let m = SMatrix::<f64, N, N>::from_fn(|_, _| r.next());
        let h = m * m.transpose() + SMatrix::identity() * 0.1;
        let mut p = QpProblem::<N, ME, MI>::zeros();
        let xf = SVector::<f64, N>::from_fn(|_, _| r.next());
        p.g = SVector::from_fn(|_, _| 5.0 * r.next());
        p.a_eq = SMatrix::from_fn(|_, _| r.next());
        p.b_eq = p.a_eq * xf;
        p.a_in = SMatrix::from_fn(|_, _| r.next());
        let slack = SVector::<f64, MI>::from_fn(|_, _| (r.next() + 0.5).max(0.0));
        p.b_in = p.a_in * xf + slack;
        (h, p)
    }

    fn assert_kkt(qp: &DenseQp<N, ME, MI>, h: &SMatrix<f64, N, N>, p: &QpProblem<N, ME, MI>) {
        let x = qp.solution().expect("solved");
        let (le, li) = qp.multipliers().expect("solved");
        let k = kkt_residual(h, p, &x, &le, &li);
        let scale = 1.0 + p.g.amax() + le.amax() + li.amax();
        assert!(k.stationarity < 1e-8 * scale, "{k:?}");
        assert!(k.primal_equality < 1e-8, "{k:?}");
        assert!(k.primal_inequality < 1e-8, "{k:?}");
        assert!(k.dual <= 0.0, "{k:?}");
        assert!(k.complementarity < 1e-8 * scale, "{k:?}");
    }

    #[test]
    fn box_constrained_known_solution() {
        // min (x-2)^2 + (y-2)^2 s.t. x + y = 1... no: x <= 1, y <= 0.5.
        let mut qp = DenseQp::<2, 0, 2>::new(DenseQpSettings::default()).unwrap();
        qp.set_hessian_diagonal(&SVector::from([2.0, 2.0])).unwrap();
        let mut p = QpProblem::<2, 0, 2>::zeros();
        p.g = SVector::from([-4.0, -4.0]);
        p.a_in = SMatrix::from_row_slice(&[1.0, 0.0, 0.0, 1.0]);
        p.b_in = SVector::from([1.0, 0.5]);
        let info = qp.solve(&p).unwrap();
        assert_eq!(info.status, QpStatus::Solved);
        let x = qp.solution().unwrap();
        assert!((x[0] - 1.0).abs() < 1e-12 && (x[1] - 0.5).abs() < 1e-12);
        let (_, l) = qp.multipliers().unwrap();
        // Stationarity: 2 (x - 2) + l = 0 -> l = (2, 3).
        assert!((l[0] - 2.0).abs() < 1e-12 && (l[1] - 3.0).abs() < 1e-12);
        assert_eq!(info.active_inequalities, 2);
    }

    #[test]
    fn contradicting_bounds_are_infeasible() {
        let mut qp = DenseQp::<1, 0, 2>::new(DenseQpSettings::default()).unwrap();
        qp.set_hessian_diagonal(&SVector::from([1.0])).unwrap();
        let mut p = QpProblem::<1, 0, 2>::zeros();
        p.a_in = SMatrix::from_row_slice(&[1.0, -1.0]);
        p.b_in = SVector::from([-1.0, -1.0]); // x <= -1 and x >= 1
        assert_eq!(qp.solve(&p).unwrap().status, QpStatus::Infeasible);
        assert!(qp.solution().is_none());
    }

    #[test]
    fn dependent_equalities_consistent_and_inconsistent() {
        let mut qp = DenseQp::<2, 2, 0>::new(DenseQpSettings::default()).unwrap();
        qp.set_hessian_diagonal(&SVector::from([1.0, 1.0])).unwrap();
        let mut p = QpProblem::<2, 2, 0>::zeros();
        p.a_eq = SMatrix::from_row_slice(&[1.0, 1.0, 2.0, 2.0]);
        p.b_eq = SVector::from([1.0, 2.0]);
        assert_eq!(qp.solve(&p).unwrap().status, QpStatus::Solved);
        let x = qp.solution().unwrap();
        assert!((x[0] - 0.5).abs() < 1e-12 && (x[1] - 0.5).abs() < 1e-12);
        p.b_eq = SVector::from([1.0, 3.0]);
        assert_eq!(qp.solve(&p).unwrap().status, QpStatus::Infeasible);
    }

    #[test]
    fn non_finite_input_is_a_status() {
        let (h, mut p) = random(1);
        let mut qp = DenseQp::<N, ME, MI>::new(DenseQpSettings::default()).unwrap();
        qp.set_hessian(&h).unwrap();
        p.b_in[3] = f64::NAN;
        assert_eq!(qp.solve(&p).unwrap().status, QpStatus::NonFiniteInput);
        assert!(qp.solution().is_none());
    }

    #[test]
    fn solve_without_hessian_is_an_error() {
        let mut qp = DenseQp::<N, ME, MI>::new(DenseQpSettings::default()).unwrap();
        assert!(qp.solve(&QpProblem::zeros()).is_err());
    }

    #[test]
    fn indefinite_hessian_is_rejected() {
        let mut qp = DenseQp::<2, 0, 0>::new(DenseQpSettings::default()).unwrap();
        let h = SMatrix::<f64, 2, 2>::from_row_slice(&[1.0, 2.0, 2.0, 1.0]);
        assert!(matches!(qp.set_hessian(&h), Err(Error::Singular { .. })));
    }

    #[test]
    fn soft_solve_needs_a_positive_definite_p() {
        let (h, p) = random(5);
        let mut qp = DenseQp::<N, ME, MI>::new(DenseQpSettings::default()).unwrap();
        qp.set_hessian(&h).unwrap();
        assert!(
            qp.solve_rhs(&p.g, &p.b_eq, &p.b_in).is_err(),
            "no matrices yet"
        );
        qp.set_constraints(&p.a_eq, &p.a_in).unwrap();
        let bad = -SMatrix::<f64, ME, ME>::identity() * 1e3;
        let info = qp.solve_soft(&p.g, &p.b_eq, &p.b_in, &bad).unwrap();
        assert_eq!(info.status, QpStatus::NumericalFailure);
        assert!(qp.solution().is_none());
        let nan = SMatrix::<f64, ME, ME>::identity() * f64::NAN;
        let info = qp.solve_soft(&p.g, &p.b_eq, &p.b_in, &nan).unwrap();
        assert_eq!(info.status, QpStatus::NonFiniteInput);
    }

    proptest! {
        // 256 cases per property in debug (proptest's default); each case is a
        // new random problem.
        #[test]
        fn random_feasible_problems_satisfy_kkt(seed in any::<u64>()) {
            let (h, p) = random(seed);
            let mut qp = DenseQp::<N, ME, MI>::new(DenseQpSettings::default()).unwrap();
            qp.set_hessian(&h).unwrap();
            let info = qp.solve(&p).unwrap();
            prop_assert_eq!(info.status, QpStatus::Solved);
            prop_assert!(info.max_violation < 1e-8);
            assert_kkt(&qp, &h, &p);
        }

        #[test]
        fn warm_and_cold_agree_along_a_drift(seed in any::<u64>()) {
            let (h, mut p) = random(seed);
            let mut warm = DenseQp::<N, ME, MI>::new(DenseQpSettings::default()).unwrap();
            let mut cold = DenseQp::<N, ME, MI>::new(DenseQpSettings {
                warm_start: false,
                ..DenseQpSettings::default()
            }).unwrap();
            warm.set_hessian(&h).unwrap();
            cold.set_hessian(&h).unwrap();
            let dg = random(seed ^ 0x5555).1.g * 0.05;
            for _ in 0..10 {
                p.g += dg;
                let iw = warm.solve(&p).unwrap();
                let ic = cold.solve(&p).unwrap();
                prop_assert_eq!(iw.status, QpStatus::Solved);
                prop_assert_eq!(ic.status, QpStatus::Solved);
                let d = (warm.solution().unwrap() - cold.solution().unwrap()).amax();
                prop_assert!(d < 1e-8, "warm/cold differ by {}", d);
                assert_kkt(&warm, &h, &p);
            }
        }

        #[test]
        fn soft_equalities_match_the_explicit_penalty(seed in any::<u64>()) {
            // min 1/2 x'Hx + g'x + 1/2 (Ax-b)' P^-1 (Ax-b) s.t. A_in x <= b_in,
            // assembled explicitly (H + A' P^-1 A, g - A' P^-1 b) for a
            // solver without equalities: same x, same objective (the
            // explicit one plus its constant 1/2 b' P^-1 b).
            let (h, p) = random(seed);
            let mut r = Rng::new(seed ^ 0xabc);
            let m = SMatrix::<f64, ME, ME>::from_fn(|_, _| r.next());
            let pm = m * m.transpose() + SMatrix::identity() * 0.05;
            let pinv = pm.try_inverse().unwrap();
            let mut qp = DenseQp::<N, ME, MI>::new(DenseQpSettings::default()).unwrap();
            qp.set_hessian(&h).unwrap();
            qp.set_constraints(&p.a_eq, &p.a_in).unwrap();
            let info = qp.solve_soft(&p.g, &p.b_eq, &p.b_in, &pm).unwrap();
            prop_assert_eq!(info.status, QpStatus::Solved);
            let x = qp.solution().unwrap();
            let mut e = DenseQp::<N, 0, MI>::new(DenseQpSettings::default()).unwrap();
            e.set_hessian(&(h + p.a_eq.transpose() * pinv * p.a_eq)).unwrap();
            let mut pe = QpProblem::<N, 0, MI>::zeros();
            pe.g = p.g - p.a_eq.transpose() * pinv * p.b_eq;
            pe.a_in = p.a_in;
            pe.b_in = p.b_in;
            let ie = e.solve(&pe).unwrap();
            prop_assert_eq!(ie.status, QpStatus::Solved);
            let xe = e.solution().unwrap();
            prop_assert!((x - xe).amax() < 1e-8 * (1.0 + xe.amax()), "{} vs {}", x, xe);
            let c = 0.5 * (p.b_eq.transpose() * pinv * p.b_eq)[0];
            prop_assert!((info.objective - (ie.objective + c)).abs() < 1e-8 * (1.0 + c.abs()));
            // The direct evaluation of the soft objective at x.
            let d = p.a_eq * x - p.b_eq;
            let direct = 0.5 * (x.transpose() * h * x)[0] + p.g.dot(&x) + 0.5 * (d.transpose() * pinv * d)[0];
            prop_assert!((info.objective - direct).abs() < 1e-8 * (1.0 + direct.abs()));
            // The strict solve on the same cache is unaffected.
            let strict = qp.solve_rhs(&p.g, &p.b_eq, &p.b_in).unwrap();
            prop_assert_eq!(strict.status, QpStatus::Solved);
            assert_kkt(&qp, &h, &p);
        }

        #[test]
        fn cached_rhs_solve_equals_full_solve(seed in any::<u64>()) {
            let (h, mut p) = random(seed);
            let mut a = DenseQp::<N, ME, MI>::new(DenseQpSettings::default()).unwrap();
            let mut b = a.clone();
            a.set_hessian(&h).unwrap();
            b.set_hessian(&h).unwrap();
            a.set_constraints(&p.a_eq, &p.a_in).unwrap();
            let dg = random(seed ^ 0x77).1.g * 0.05;
            for _ in 0..5 {
                p.g += dg;
                let ia = a.solve_rhs(&p.g, &p.b_eq, &p.b_in).unwrap();
                let ib = b.solve(&p).unwrap();
                prop_assert_eq!(ia, ib);
                prop_assert_eq!(a.solution(), b.solution());
            }
        }

        #[test]
        fn never_panics_on_any_input(v in proptest::collection::vec(any::<f64>(), 8)) {
            let (h, mut p) = random(7);
            p.g[0] = v[0];
            p.b_in[0] = v[1];
            p.a_in[(1, 2)] = v[2];
            p.b_eq[1] = v[3];
            let mut qp = DenseQp::<N, ME, MI>::new(DenseQpSettings::default()).unwrap();
            qp.set_hessian(&h).unwrap();
            let info = qp.solve(&p).unwrap();
            if info.status == QpStatus::Solved {
                // Relative accuracy: residuals are round-off of the data's scale.
                let x = qp.solution().unwrap();
                let scale = 1.0 + v[1].abs() + v[3].abs() + (1.0 + v[2].abs()) * x.amax();
                prop_assert!(info.max_violation < 1e-6 * scale);
            }
        }
    }
}
