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
//! as used for the contact-wrench problem (5.180)/(5.181) of 5.14.3). The
//! chapter's Table 5.3 was measured with QuadProg++, an implementation of the
//! same dual method; this one keeps `H^-1` (computed once in
//! [`DenseQp::set_hessian`], since the weights of a control loop are constant)
//! and a Cholesky factor `L L^T = N^T H^-1 N` of the active constraint rows
//! `N`, grown by one row per added constraint and partially refactored when
//! one is dropped (`shared/NOTES.md`: "How fast the two-foot wrench QP can
//! be").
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
// by `nact <= N`, maintained here), never by caller data.
#![allow(clippy::indexing_slicing)]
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
    /// Start from the previous solve's active inequalities; `Default`: true.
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
    /// An entry of `g`, `A` or `b` was NaN or infinite.
    NonFiniteInput,
    /// A Cholesky pivot of `N^T H^-1 N` lost positivity (rounding); the
    /// solution is not trusted.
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
    /// `1/2 x^T H x + g^T x` at the final iterate.
    pub objective: f64,
    /// `max(max_i |A_eq x - b_eq|_i, max_i (A_in x - b_in)_i, 0)` at the final
    /// iterate, in row units.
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

    fn is_finite(&self) -> bool {
        self.g.iter().all(|v| v.is_finite())
            && self.a_eq.iter().all(|v| v.is_finite())
            && self.b_eq.iter().all(|v| v.is_finite())
            && self.a_in.iter().all(|v| v.is_finite())
            && self.b_in.iter().all(|v| v.is_finite())
    }

    /// Row `id` (equalities first, then inequalities) and its right side.
    #[inline]
    fn row(&self, id: usize, a: &mut [f64; N]) -> f64 {
        if id < ME {
            for (j, aj) in a.iter_mut().enumerate() {
                *aj = self.a_eq[(id, j)];
            }
            self.b_eq[id]
        } else {
            let i = id - ME;
            for (j, aj) in a.iter_mut().enumerate() {
                *aj = self.a_in[(i, j)];
            }
            self.b_in[i]
        }
    }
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
    hessian_set: bool,
    /// Active constraint ids (equalities `< ME`, inequalities `ME + i`).
    act: [usize; N],
    nact: usize,
    /// Number of leading active entries that are equalities.
    neq: usize,
    lam: [f64; N],
    /// `hin[j] = H^-1 a_{act[j]}`.
    hin: [[f64; N]; N],
    /// `M = N^T H^-1 N` of the active rows.
    mm: [[f64; N]; N],
    /// Lower Cholesky factor of `M`.
    l: [[f64; N]; N],
    x: [f64; N],
    warm: [usize; N],
    nwarm: usize,
    lam_eq: [f64; ME],
    lam_in: [f64; MI],
    last: Option<QpInfo>,
}

enum Added {
    Yes,
    Dependent,
}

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
            hessian_set: false,
            act: [0; N],
            nact: 0,
            neq: 0,
            lam: [0.0; N],
            hin: [[0.0; N]; N],
            mm: [[0.0; N]; N],
            l: [[0.0; N]; N],
            x: [0.0; N],
            warm: [0; N],
            nwarm: 0,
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
    /// factors it and stores `H^-1`. Call again only when `H` changes.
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
        self.h = hs;
        self.hinv = hinv;
        self.hessian_set = true;
        self.nwarm = 0;
        Ok(())
    }

    /// Fast path for a diagonal `H = diag(d)`, `d > 0`.
    pub fn set_hessian_diagonal(&mut self, d: &SVector<f64, N>) -> Result<()> {
        let mut h = [[0.0; N]; N];
        let mut hinv = [[0.0; N]; N];
        for i in 0..N {
            crate::error::positive("hessian diagonal", d[i])?;
            h[i][i] = d[i];
            hinv[i][i] = 1.0 / d[i];
        }
        self.h = h;
        self.hinv = hinv;
        self.hessian_set = true;
        self.nwarm = 0;
        Ok(())
    }

    /// Sets `H` together with a precomputed `H^-1` (the caller vouches that
    /// they are inverse to each other; only finiteness is checked).
    pub fn set_hessian_and_inverse(
        &mut self,
        h: &SMatrix<f64, N, N>,
        h_inv: &SMatrix<f64, N, N>,
    ) -> Result<()> {
        if !h.iter().chain(h_inv.iter()).all(|v| v.is_finite()) {
            return Err(Error::NonFinite { name: "hessian" });
        }
        for i in 0..N {
            for j in 0..N {
                self.h[i][j] = h[(i, j)];
                self.hinv[i][j] = h_inv[(i, j)];
            }
        }
        self.hessian_set = true;
        self.nwarm = 0;
        Ok(())
    }

    /// The Hessian `H` in use.
    pub fn hessian(&self) -> SMatrix<f64, N, N> {
        SMatrix::from_fn(|i, j| self.h[i][j])
    }

    /// Forgets the warm-start active set.
    pub fn reset(&mut self) {
        self.nwarm = 0;
        self.last = None;
    }

    /// The solution of the last solve, `Some` only if it was `Solved`.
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
    /// [`kkt_residual`].
    pub fn multipliers(&self) -> Option<(SVector<f64, ME>, SVector<f64, MI>)> {
        self.solution()?;
        Some((
            SVector::from_fn(|i, _| self.lam_eq[i]),
            SVector::from_fn(|i, _| self.lam_in[i]),
        ))
    }

    /// Active inequality rows of the last solve (the warm-start set), as
    /// indices into `a_in`.
    pub fn active_inequalities(&self) -> impl Iterator<Item = usize> + '_ {
        self.warm
            .iter()
            .take(self.nwarm)
            .map(|&id| id.saturating_sub(ME))
    }

    /// Diagnostics of the last solve.
    pub fn info(&self) -> Option<QpInfo> {
        self.last
    }

    /// Solves the QP `(H, p)`. Never allocates, never panics. Errors only if
    /// no Hessian was set; everything else is a [`QpStatus`].
    pub fn solve(&mut self, p: &QpProblem<N, ME, MI>) -> Result<QpInfo> {
        if !self.hessian_set {
            return Err(Error::InvalidSetting {
                name: "hessian",
                reason: "call set_hessian before solve",
            });
        }
        let info = if p.is_finite() {
            self.run(p)
        } else {
            self.nwarm = 0;
            QpInfo {
                status: QpStatus::NonFiniteInput,
                iterations: 0,
                active_inequalities: 0,
                objective: f64::NAN,
                max_violation: f64::NAN,
            }
        };
        self.last = Some(info);
        Ok(info)
    }

    fn run(&mut self, p: &QpProblem<N, ME, MI>) -> QpInfo {
        let tol = self.settings.feasibility_tolerance;
        let mut iterations = 0usize;
        // Unconstrained minimizer x0 = -H^-1 g.
        let mut x0 = [0.0; N];
        for (i, xi) in x0.iter_mut().enumerate() {
            let mut s = 0.0;
            for j in 0..N {
                s -= self.hinv[i][j] * p.g[j];
            }
            *xi = s;
        }
        self.nact = 0;
        let mut a = [0.0; N];
        let mut hia = [0.0; N];
        let mut m = [0.0; N];
        let mut dep_eq = [false; ME];
        for (e, dep) in dep_eq.iter_mut().enumerate() {
            p.row(e, &mut a);
            if let Added::Dependent = self.try_add(e, &a, &mut hia, &mut m) {
                *dep = true;
            }
        }
        self.neq = self.nact;
        if self.settings.warm_start {
            let warm = self.warm;
            for &id in warm.iter().take(self.nwarm) {
                p.row(id, &mut a);
                let _ = self.try_add(id, &a, &mut hia, &mut m);
            }
        }
        // Multipliers of the starting set; drop inequalities with negative
        // multipliers until the start is dual feasible.
        loop {
            self.solve_multipliers(p, &x0);
            let mut worst = None;
            let mut wv: f64 = 0.0;
            let scale = self
                .lam
                .iter()
                .take(self.nact)
                .fold(1.0, |s, v| f64::max(s, v.abs()));
            for j in self.neq..self.nact {
                if self.lam[j] < wv.min(-1e-13 * scale) {
                    wv = self.lam[j];
                    worst = Some(j);
                }
            }
            match worst {
                Some(j) => {
                    iterations += 1;
                    if !self.drop(j, None) {
                        return self.finish(p, &x0, QpStatus::NumericalFailure, iterations);
                    }
                }
                None => break,
            }
        }
        for (e, &dep) in dep_eq.iter().enumerate() {
            if dep {
                let b = p.row(e, &mut a);
                if (dot(&a, &self.x) - b).abs() > tol * (1.0 + b.abs()) {
                    return self.finish(p, &x0, QpStatus::Infeasible, iterations);
                }
            }
        }
        // Main dual loop: add the most violated inequality.
        let mut lv = [0.0; N];
        let mut r = [0.0; N];
        loop {
            let mut pick = None;
            let mut best = 0.0;
            for i in 0..MI {
                let mut s = -p.b_in[i];
                for j in 0..N {
                    s += p.a_in[(i, j)] * self.x[j];
                }
                let excess = s - tol * (1.0 + p.b_in[i].abs());
                if excess > best {
                    best = excess;
                    pick = Some(i);
                }
            }
            let Some(ip) = pick else {
                return self.finish(p, &x0, QpStatus::Solved, iterations);
            };
            let id = ME + ip;
            let b = p.row(id, &mut a);
            matvec(&self.hinv, &a, &mut hia);
            let mu = dot(&a, &hia);
            for j in 0..self.nact {
                m[j] = dot(&self.hin[j], &a);
            }
            let mut t_acc = 0.0;
            loop {
                if iterations >= self.settings.max_iterations {
                    return self.finish(p, &x0, QpStatus::IterationLimit, iterations);
                }
                iterations += 1;
                let k = self.nact;
                forward(&self.l, &m, &mut lv, k);
                backward(&self.l, &lv, &mut r, k);
                let mut z = hia;
                for j in 0..k {
                    let rj = r[j];
                    for (zi, hj) in z.iter_mut().zip(self.hin[j].iter()) {
                        *zi -= hj * rj;
                    }
                }
                let ll: f64 = lv.iter().take(k).map(|v| v * v).sum();
                let delta2 = mu - ll;
                let dependent = k == N || delta2 <= self.settings.dependency_tolerance * mu;
                let s = dot(&a, &self.x) - b;
                let t1 = if dependent { f64::INFINITY } else { s / delta2 };
                let mut t2 = f64::INFINITY;
                let mut kdrop = None;
                for j in self.neq..k {
                    if r[j] > 0.0 {
                        let t = self.lam[j] / r[j];
                        if t < t2 {
                            t2 = t;
                            kdrop = Some(j);
                        }
                    }
                }
                if !t1.is_finite() && kdrop.is_none() {
                    return self.finish(p, &x0, QpStatus::Infeasible, iterations);
                }
                let t = f64::min(t1, t2).max(0.0);
                if !dependent {
                    for (xi, zi) in self.x.iter_mut().zip(z.iter()) {
                        *xi -= t * zi;
                    }
                }
                for j in 0..k {
                    self.lam[j] -= t * r[j];
                }
                t_acc += t;
                match kdrop {
                    Some(j) if t2 < t1 => {
                        if !self.drop(j, Some(&mut m)) {
                            return self.finish(p, &x0, QpStatus::NumericalFailure, iterations);
                        }
                    }
                    _ => {
                        // Full step: add the constraint.
                        let d = sqrt(delta2);
                        self.act[k] = id;
                        self.lam[k] = t_acc;
                        self.hin[k] = hia;
                        for j in 0..k {
                            self.mm[k][j] = m[j];
                            self.mm[j][k] = m[j];
                            self.l[k][j] = lv[j];
                        }
                        self.mm[k][k] = mu;
                        self.l[k][k] = d;
                        self.nact = k + 1;
                        break;
                    }
                }
            }
        }
    }

    /// Tries to append constraint `id` (row `a`) to the factorization
    /// without a step (used for the starting set).
    fn try_add(&mut self, id: usize, a: &[f64; N], hia: &mut [f64; N], m: &mut [f64; N]) -> Added {
        let k = self.nact;
        if k >= N {
            return Added::Dependent;
        }
        matvec(&self.hinv, a, hia);
        let mu = dot(a, hia);
        for j in 0..k {
            m[j] = dot(&self.hin[j], a);
        }
        let mut lv = [0.0; N];
        forward(&self.l, m, &mut lv, k);
        let ll: f64 = lv.iter().take(k).map(|v| v * v).sum();
        let delta2 = mu - ll;
        if delta2.is_nan() || delta2 <= self.settings.dependency_tolerance * mu {
            return Added::Dependent;
        }
        self.act[k] = id;
        self.hin[k] = *hia;
        for j in 0..k {
            self.mm[k][j] = m[j];
            self.mm[j][k] = m[j];
            self.l[k][j] = lv[j];
        }
        self.mm[k][k] = mu;
        self.l[k][k] = sqrt(delta2);
        self.nact = k + 1;
        Added::Yes
    }

    /// `lam = M^-1 (N^T x0 - b_W)`, `x = x0 - H^-1 N lam`.
    fn solve_multipliers(&mut self, p: &QpProblem<N, ME, MI>, x0: &[f64; N]) {
        let k = self.nact;
        let mut rhs = [0.0; N];
        let mut a = [0.0; N];
        for j in 0..k {
            let b = p.row(self.act[j], &mut a);
            rhs[j] = dot(&a, x0) - b;
        }
        let mut y = [0.0; N];
        forward(&self.l, &rhs, &mut y, k);
        let mut lam = [0.0; N];
        backward(&self.l, &y, &mut lam, k);
        self.lam = lam;
        self.x = *x0;
        for j in 0..k {
            let lj = lam[j];
            for (xi, hj) in self.x.iter_mut().zip(self.hin[j].iter()) {
                *xi -= hj * lj;
            }
        }
    }

    /// Removes active entry `j` and refactors rows `j..` of `L`.
    fn drop(&mut self, j: usize, m: Option<&mut [f64; N]>) -> bool {
        let k = self.nact;
        for q in j..k - 1 {
            self.act[q] = self.act[q + 1];
            self.lam[q] = self.lam[q + 1];
            self.hin[q] = self.hin[q + 1];
            self.mm[q] = self.mm[q + 1];
            self.l[q] = self.l[q + 1];
        }
        for row in self.mm.iter_mut().take(k - 1) {
            for q in j..k - 1 {
                row[q] = row[q + 1];
            }
        }
        if let Some(m) = m {
            for q in j..k - 1 {
                m[q] = m[q + 1];
            }
        }
        self.nact = k - 1;
        // Rows < j of L are unchanged; recompute rows j.. (row-wise Cholesky).
        for i in j..self.nact {
            for c in 0..=i {
                let mut s = self.mm[i][c];
                for q in 0..c {
                    s -= self.l[i][q] * self.l[c][q];
                }
                if c == i {
                    if s.is_nan() || s <= 0.0 {
                        return false;
                    }
                    self.l[i][i] = sqrt(s);
                } else {
                    self.l[i][c] = s / self.l[c][c];
                }
            }
        }
        true
    }

    fn finish(
        &mut self,
        p: &QpProblem<N, ME, MI>,
        x0: &[f64; N],
        status: QpStatus,
        iterations: usize,
    ) -> QpInfo {
        // Recompute x from the multipliers (x = x0 - H^-1 N lam) for accuracy.
        if status == QpStatus::Solved {
            self.x = *x0;
            for j in 0..self.nact {
                let lj = self.lam[j];
                for (xi, hj) in self.x.iter_mut().zip(self.hin[j].iter()) {
                    *xi -= hj * lj;
                }
            }
        }
        let mut objective = 0.0;
        for i in 0..N {
            let mut hx = 0.0;
            for j in 0..N {
                hx += self.h[i][j] * self.x[j];
            }
            objective += self.x[i] * (0.5 * hx + p.g[i]);
        }
        let mut viol: f64 = 0.0;
        // Relative acceptance test of the recomputed x: a residual beyond
        // 100 tol (1 + |b_i| + |a_i|_1 |x|_inf) is not round-off.
        let xmax = self.x.iter().fold(0.0, |m: f64, v| m.max(v.abs()));
        let mut bad = false;
        let accept = 100.0 * self.settings.feasibility_tolerance;
        for i in 0..ME {
            let mut s = -p.b_eq[i];
            let mut an = 0.0;
            for j in 0..N {
                s += p.a_eq[(i, j)] * self.x[j];
                an += p.a_eq[(i, j)].abs();
            }
            viol = viol.max(s.abs());
            bad |= s.abs() > accept * (1.0 + p.b_eq[i].abs() + an * xmax);
        }
        for i in 0..MI {
            let mut s = -p.b_in[i];
            let mut an = 0.0;
            for j in 0..N {
                s += p.a_in[(i, j)] * self.x[j];
                an += p.a_in[(i, j)].abs();
            }
            viol = viol.max(s);
            bad |= s > accept * (1.0 + p.b_in[i].abs() + an * xmax);
        }
        let status = if status == QpStatus::Solved && (bad || !objective.is_finite()) {
            QpStatus::NumericalFailure
        } else {
            status
        };
        self.lam_eq = [0.0; ME];
        self.lam_in = [0.0; MI];
        self.nwarm = 0;
        let mut n_in = 0;
        for j in 0..self.nact {
            let id = self.act[j];
            if id < ME {
                self.lam_eq[id] = self.lam[j];
            } else {
                self.lam_in[id - ME] = self.lam[j];
                n_in += 1;
                if status == QpStatus::Solved {
                    self.warm[self.nwarm] = id;
                    self.nwarm += 1;
                }
            }
        }
        QpInfo {
            status,
            iterations,
            active_inequalities: n_in,
            objective,
            max_violation: viol,
        }
    }
}

#[inline]
fn dot<const N: usize>(a: &[f64; N], b: &[f64; N]) -> f64 {
    a.iter().zip(b.iter()).map(|(x, y)| x * y).sum()
}

#[inline]
fn matvec<const N: usize>(m: &[[f64; N]; N], v: &[f64; N], out: &mut [f64; N]) {
    for (o, row) in out.iter_mut().zip(m.iter()) {
        *o = dot(row, v);
    }
}

/// Solves `L y = b` for the leading `k x k` block.
#[inline]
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

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    /// Small deterministic generator for random problems from a proptest seed.
    struct Lcg(u64);
    impl Lcg {
        fn next(&mut self) -> f64 {
            self.0 = self
                .0
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            ((self.0 >> 11) as f64 / (1u64 << 53) as f64) * 2.0 - 1.0
        }
    }

    const N: usize = 6;
    const ME: usize = 2;
    const MI: usize = 10;

    /// A random PD `H` and a problem feasible at a random point (some
    /// inequalities tight, some slack, some violated by the unconstrained
    /// minimizer).
    fn random(seed: u64) -> (SMatrix<f64, N, N>, QpProblem<N, ME, MI>) {
        let mut r = Lcg(seed);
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
