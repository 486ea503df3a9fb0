//! Null-space machinery of velocity-level whole-body control: the
//! pseudoinverses, projectors `N(J) = E - J^+ J` and restricted Jacobians
//! `J N(J_c)` of resolved momentum control (5.86), RAM/V (5.92), (5.95) and
//! (5.97), and their task-priority composition (the recursive form of
//! (2.86) for any number of levels).
//!
//! Every matrix is run-time sized and allocated once at construction
//! ([`Pseudoinverse::new`], [`TaskPriority::new`]); the per-tick calls
//! ([`Pseudoinverse::compute`], [`TaskPriority::solve`]) allocate nothing
//! and return errors, never panic, on caller input.
//!
//! # The decomposition
//!
//! [`Pseudoinverse`] computes the singular value decomposition with the
//! one-sided (Hestenes) Jacobi method on `J^T` (a wide `J`, `m <= n`) or on
//! `J` (a tall one): column pairs of the working matrix are rotated until
//! they are orthogonal to rounding. It never forms `J J^T`, so it keeps the
//! condition number of `J` instead of squaring it, and a singular value of
//! `J` is as accurate as the entries of `J`. From `J = sum_i u_i s_i w_i^T`
//! (`w_i` in joint space):
//!
//! - exact (Moore-Penrose) `J^+ = sum_{s_i > tol} w_i u_i^T / s_i`, with the
//!   numerical rank decided by `s_i > rank_tolerance * s_max`
//!   ([`PinvSettings::rank_tolerance`]; in a hierarchy `s_max` is that of
//!   the unrestricted task Jacobian, so that the rounding noise of a task
//!   the higher ones already fix is not inverted);
//! - damped least squares `J^T (J J^T + lambda^2 E)^-1 = sum_i w_i u_i^T
//!   s_i / (s_i^2 + lambda^2)` for `damping = lambda > 0`: bounded joint
//!   velocities near singular configurations, at the price of a task error;
//! - the orthogonal projector onto the null space,
//!   `N(J) = E - sum_{s_i > tol} w_i w_i^T` (symmetric and idempotent to
//!   rounding, also when `J` is rank deficient; with damping it is still the
//!   projector of the numerical rank, not `E - J^+_lambda J`).
//!
//! # Priorities
//!
//! [`TaskPriority`] stacks tasks `J_k qdot = x_k`, `k = 1..K`, highest
//! first, as the RAM/V law (5.97) does with the constraint, the
//! unconstrained end links and the angular momentum:
//!
//! ```text
//! qdot_0 = 0,  N_0 = E
//! Jbar_k = J_k N_{k-1}                                (restricted Jacobian)
//! qdot_k = qdot_{k-1} + Jbar_k^+ (x_k - J_k qdot_{k-1})
//! N_k    = N_{k-1} - (E - N(Jbar_k))                  (= N([J_1; ...; J_k]))
//! qdot   = qdot_K + N_K qdot_u
//! ```
//!
//! `Jbar_k^+` maps into the range of `Jbar_k^T = N_{k-1} J_k^T`, inside the
//! null space of every higher task, so with exact pseudoinverses a lower
//! level never changes a higher level's task velocity: `J_i qdot = J_i
//! qdot_i` for `i < k`. Where the tasks conflict, a lower task is met in the
//! least-squares sense within the null space of the higher ones; where they
//! do not, every task is met exactly. With the two-level case and `J_1 =
//! J_cM` this is (5.92)/(5.95); the product `N(J_cM) N(Jbar_mM)` of (5.95)
//! is `N_2` here (the two projectors commute because `Jbar_mM` is restricted
//! to the null space of `J_cM`).

use crate::error::finite_slice;
use crate::{Error, Result};
use alloc::vec::Vec;
use nalgebra::{DMatrix, DVector};

/// Settings of a [`Pseudoinverse`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PinvSettings {
    /// Relative singular-value threshold of the numerical rank: `s_i` counts
    /// if `s_i > rank_tolerance * s_max` (and `s_max > 0`). Default `1e-10`:
    /// well above the `~1e-16` relative accuracy of the Jacobi SVD, well
    /// below the smallest singular value a usable Jacobian has.
    pub rank_tolerance: f64,
    /// Damping `lambda >= 0` of the damped least-squares inverse (units of
    /// the singular values); `0` (the default) gives the Moore-Penrose
    /// inverse.
    pub damping: f64,
    /// Bound on the Jacobi sweeps (each rotates every column pair once);
    /// `Error::NotConverged` beyond. Default 60: the method converges
    /// quadratically, in 5-10 sweeps for the Jacobians of a humanoid.
    pub max_sweeps: usize,
    /// Start each decomposition from the previous one's right rotations
    /// (re-orthonormalized): in a control loop the matrix changes little
    /// between ticks, and the sweeps drop from about six to one or two.
    /// Default true; the result is the same to rounding either way.
    pub warm_start: bool,
}

impl Default for PinvSettings {
    fn default() -> Self {
        Self {
            rank_tolerance: 1e-10,
            damping: 0.0,
            max_sweeps: 60,
            warm_start: true,
        }
    }
}

impl PinvSettings {
    fn check(&self) -> Result<()> {
        let bad = |name, reason| Err(Error::InvalidSetting { name, reason });
        if !(self.rank_tolerance.is_finite()
            && self.rank_tolerance >= 0.0
            && self.rank_tolerance < 1.0)
        {
            return bad("rank_tolerance", "in [0, 1)");
        }
        if !(self.damping.is_finite() && self.damping >= 0.0) {
            return bad("damping", ">= 0 and finite");
        }
        if self.max_sweeps == 0 {
            return bad("max_sweeps", ">= 1");
        }
        Ok(())
    }
}

/// Pseudoinverse and null-space projector of an `m x n` matrix, with every
/// buffer allocated at construction (see the module docs for the method).
#[derive(Clone, Debug)]
pub struct Pseudoinverse {
    rows: usize,
    cols: usize,
    settings: PinvSettings,
    /// `J^T` (wide) or `J` (tall), rotated in place: `max(m, n) x min(m, n)`.
    work: DMatrix<f64>,
    /// Accumulated rotations, `min(m, n)` square.
    rot: DMatrix<f64>,
    sigma: DVector<f64>,
    pinv: DMatrix<f64>,
    null: DMatrix<f64>,
    rank: usize,
    sweeps: usize,
    /// `J^T` (wide) or `J` (tall) before the warm start's rotation.
    scratch: DMatrix<f64>,
    /// Whether `rot` holds a previous decomposition's rotations.
    warm: bool,
}

impl Pseudoinverse {
    /// Buffers for `rows x cols` matrices. `Error::InvalidSetting` for a
    /// zero size or settings out of range.
    pub fn new(rows: usize, cols: usize, settings: PinvSettings) -> Result<Self> {
        if rows == 0 || cols == 0 {
            return Err(Error::InvalidSetting {
                name: "rows, cols",
                reason: ">= 1",
            });
        }
        settings.check()?;
        let (p, k) = (rows.max(cols), rows.min(cols));
        Ok(Self {
            rows,
            cols,
            settings,
            work: DMatrix::zeros(p, k),
            rot: DMatrix::zeros(k, k),
            sigma: DVector::zeros(k),
            pinv: DMatrix::zeros(cols, rows),
            null: DMatrix::identity(cols, cols),
            rank: 0,
            sweeps: 0,
            scratch: DMatrix::zeros(p, k),
            warm: false,
        })
    }

    /// The settings.
    #[must_use]
    pub fn settings(&self) -> &PinvSettings {
        &self.settings
    }

    /// Replaces the settings (e.g. switches damping on near a singularity).
    pub fn set_settings(&mut self, settings: PinvSettings) -> Result<()> {
        settings.check()?;
        self.settings = settings;
        Ok(())
    }

    /// `(rows, cols)` of the matrices this inverts.
    #[must_use]
    pub fn shape(&self) -> (usize, usize) {
        (self.rows, self.cols)
    }

    /// Decomposes `j` and forms [`Self::pinv`] and [`Self::null_projector`].
    /// Allocation-free. Errors: `DimensionMismatch` for another shape,
    /// `NonFinite`, `NotConverged` (after `max_sweeps` sweeps).
    pub fn compute(&mut self, j: &DMatrix<f64>) -> Result<()> {
        self.compute_with_scale(j, 0.0)
    }

    /// [`Self::compute`] with the rank decided against `max(s_max, scale)`
    /// instead of `s_max`: for a matrix that is a projection of a larger one
    /// (a restricted Jacobian `J N`), whose singular values are all rounding
    /// noise when the projection removed everything; `scale` is then the
    /// size of the unprojected `J` (e.g. its Frobenius norm).
    pub fn compute_with_scale(&mut self, j: &DMatrix<f64>, scale: f64) -> Result<()> {
        if j.nrows() != self.rows {
            return Err(dim("j rows", self.rows, j.nrows()));
        }
        if j.ncols() != self.cols {
            return Err(dim("j cols", self.cols, j.ncols()));
        }
        finite_slice("j", j.as_slice(), self.rows * self.cols)?;
        let target = if self.settings.warm_start && self.warm {
            &mut self.scratch
        } else {
            self.rot.fill_with_identity();
            &mut self.work
        };
        if self.rows <= self.cols {
            target.tr_copy_from(j);
        } else {
            target.copy_from(j);
        }
        if self.settings.warm_start && self.warm {
            // work = scratch V_prev, with V_prev made orthonormal again.
            orthonormalize(&mut self.rot);
            self.work.fill(0.0);
            for c in 0..self.rot.ncols() {
                let out = col_mut(&mut self.work, c);
                for (k, &f) in col(&self.rot, c).iter().enumerate() {
                    axpy(out, f, col(&self.scratch, k));
                }
            }
        }
        self.warm = false;
        self.decompose()?;
        self.warm = true;
        self.assemble(if scale.is_finite() { scale } else { 0.0 });
        Ok(())
    }

    /// `J^+` (`n x m`) of the last [`Self::compute`]: Moore-Penrose, or
    /// damped least squares for `damping > 0`.
    #[must_use]
    pub fn pinv(&self) -> &DMatrix<f64> {
        &self.pinv
    }

    /// The orthogonal projector `N(J)` (`n x n`) onto the null space of the
    /// last [`Self::compute`]'s matrix, at its numerical rank.
    #[must_use]
    pub fn null_projector(&self) -> &DMatrix<f64> {
        &self.null
    }

    /// The numerical rank of the last [`Self::compute`]'s matrix.
    #[must_use]
    pub fn rank(&self) -> usize {
        self.rank
    }

    /// The Jacobi sweeps of the last [`Self::compute`] (the last one rotates
    /// nothing).
    #[must_use]
    pub fn sweeps(&self) -> usize {
        self.sweeps
    }

    /// The singular values of the last [`Self::compute`]'s matrix (`min(m,
    /// n)`, unordered).
    #[must_use]
    pub fn singular_values(&self) -> &[f64] {
        self.sigma.as_slice()
    }

    /// One-sided Jacobi: rotates column pairs of `work` until orthogonal,
    /// accumulating the rotations in `rot`; then `sigma` = column norms.
    /// The squared column norms are carried through the rotations
    /// (`alpha' = alpha - t gamma`, `beta' = beta + t gamma`), so a pair
    /// costs one dot product; they are recomputed from the columns at the
    /// end.
    fn decompose(&mut self) -> Result<()> {
        let p = self.work.nrows();
        let k = self.work.ncols();
        // Columns below rounding of the whole matrix count as zero (rotating
        // noise against noise need not converge).
        let tiny = {
            let e = f64::EPSILON * self.work.norm();
            e * e
        };
        let mut converged = false;
        for sweep in 0..self.settings.max_sweeps {
            self.sweeps = sweep + 1;
            // Exact squared norms at the start of every sweep: the updates
            // below lose accuracy where they cancel.
            for (i, n2) in self.sigma.iter_mut().enumerate() {
                *n2 = self.work.column(i).norm_squared();
            }
            let mut rotated = false;
            for a in 0..k {
                for b in a + 1..k {
                    let (alpha, beta) = match (self.sigma.get(a), self.sigma.get(b)) {
                        (Some(&x), Some(&y)) => (x, y),
                        _ => continue,
                    };
                    if alpha <= tiny || beta <= tiny {
                        continue;
                    }
                    let (x, y) = column_pair(&mut self.work, a, b, p);
                    let gamma = dot(x, y);
                    // Orthogonal to rounding: no rotation.
                    if gamma.abs() <= 4.0 * f64::EPSILON * libm::sqrt(alpha * beta) {
                        continue;
                    }
                    rotated = true;
                    let zeta = (beta - alpha) / (2.0 * gamma);
                    let t = zeta.signum() / (zeta.abs() + libm::sqrt(1.0 + zeta * zeta));
                    let c = 1.0 / libm::sqrt(1.0 + t * t);
                    let s = c * t;
                    rotate(x, y, c, s);
                    // alpha' = alpha - t gamma cancels when column a was all
                    // but parallel to b: then from the column itself.
                    let shrunk = alpha - t * gamma;
                    let alpha_new = if shrunk < 0.25 * alpha {
                        dot(x, x)
                    } else {
                        shrunk
                    };
                    let (x, y) = column_pair(&mut self.rot, a, b, k);
                    rotate(x, y, c, s);
                    if let Some(n) = self.sigma.get_mut(a) {
                        *n = alpha_new;
                    }
                    if let Some(n) = self.sigma.get_mut(b) {
                        *n = beta + t * gamma;
                    }
                }
            }
            if !rotated {
                converged = true;
                break;
            }
        }
        if !converged {
            return Err(Error::NotConverged {
                name: "pseudoinverse (Jacobi SVD)",
                iterations: self.settings.max_sweeps,
            });
        }
        for (i, s) in self.sigma.iter_mut().enumerate() {
            *s = self.work.column(i).norm();
        }
        Ok(())
    }

    /// `pinv`, `null` and `rank` from the rotated `work = U S` and `rot = V`
    /// (wide: `J^T V = U S`, so `J = V S U^T` with joint-space vectors
    /// `u_i = work_i / s_i`; tall: `J V = U S`, joint-space vectors `v_i`).
    #[allow(clippy::indexing_slicing)] // indices below the buffers' fixed sizes
    fn assemble(&mut self, scale: f64) {
        let wide = self.rows <= self.cols;
        let s_max = self.sigma.iter().copied().fold(0.0, f64::max);
        let threshold = self.settings.rank_tolerance * s_max.max(scale);
        let lambda2 = self.settings.damping * self.settings.damping;
        self.pinv.fill(0.0);
        self.null.fill_with_identity();
        self.rank = 0;
        for i in 0..self.sigma.len() {
            let s = self.sigma[i];
            let in_rank = s_max > 0.0 && s > threshold;
            if in_rank {
                self.rank += 1;
            }
            // Weight of work_i in J^+: 1/s^2 (exact, in rank) or
            // 1/(s^2 + lambda^2) (damped); the column work_i = s u_i.
            let w = if lambda2 > 0.0 {
                1.0 / (s * s + lambda2)
            } else if in_rank {
                1.0 / (s * s)
            } else {
                0.0
            };
            // Wide: J = V S U^T, joint-space work_i = s u_i, task-space rot_i;
            // tall: J = U S V^T, joint-space rot_i (unit), task-space
            // work_i = s u_i. Either way J^+ += w joint_i task_i^T and
            // N -= joint_i joint_i^T / |joint_i|^2.
            let (joint, task, unit) = if wide {
                (col(&self.work, i), col(&self.rot, i), 1.0 / (s * s))
            } else {
                (col(&self.rot, i), col(&self.work, i), 1.0)
            };
            for (c, &t) in task.iter().enumerate() {
                axpy(col_mut(&mut self.pinv, c), w * t, joint);
            }
            if in_rank {
                for (c, &u) in joint.iter().enumerate() {
                    axpy(col_mut(&mut self.null, c), -unit * u, joint);
                }
            }
        }
    }
}

/// Column `c` of the column-major `m` as a slice.
fn col(m: &DMatrix<f64>, c: usize) -> &[f64] {
    let r = m.nrows();
    m.as_slice().get(c * r..(c + 1) * r).unwrap_or(&[])
}

/// Column `c` of the column-major `m` as a mutable slice.
fn col_mut(m: &mut DMatrix<f64>, c: usize) -> &mut [f64] {
    let r = m.nrows();
    m.as_mut_slice()
        .get_mut(c * r..(c + 1) * r)
        .unwrap_or(&mut [])
}

/// Modified Gram-Schmidt on the columns of `m` (a rotation that rounding
/// has moved off orthogonality); a column that vanishes is left as it is.
fn orthonormalize(m: &mut DMatrix<f64>) {
    let r = m.nrows();
    for c in 0..m.ncols() {
        let (done, rest) = m.as_mut_slice().split_at_mut(c * r);
        let Some(v) = rest.get_mut(..r) else { return };
        for prev in done.chunks_exact(r) {
            let d = dot(prev, v);
            axpy(v, -d, prev);
        }
        let n = libm::sqrt(dot(v, v));
        if n > 0.0 {
            for x in v.iter_mut() {
                *x /= n;
            }
        }
    }
}

/// `y += a x`.
fn axpy(y: &mut [f64], a: f64, x: &[f64]) {
    for (u, v) in y.iter_mut().zip(x) {
        *u += a * v;
    }
}

/// Columns `a < b` of the column-major `m` (`p` rows) as two slices.
fn column_pair(m: &mut DMatrix<f64>, a: usize, b: usize, p: usize) -> (&mut [f64], &mut [f64]) {
    let (lo, hi) = m.as_mut_slice().split_at_mut(b * p);
    (
        lo.get_mut(a * p..(a + 1) * p).unwrap_or(&mut []),
        hi.get_mut(..p).unwrap_or(&mut []),
    )
}

/// `x . y` with four partial sums (the sums are independent, so the loop
/// vectorizes; a single running sum serializes on the additions).
fn dot(x: &[f64], y: &[f64]) -> f64 {
    let mut acc = [0.0; 4];
    let (xc, yc) = (x.chunks_exact(4), y.chunks_exact(4));
    let tail: f64 = xc
        .remainder()
        .iter()
        .zip(yc.remainder())
        .map(|(u, v)| u * v)
        .sum();
    for (a, b) in xc.zip(yc) {
        for ((s, u), v) in acc.iter_mut().zip(a).zip(b) {
            *s += u * v;
        }
    }
    (acc[0] + acc[1]) + (acc[2] + acc[3]) + tail
}

/// Rotates the column pair `(x, y)` by `(c, s)`: `(c x - s y, s x + c y)`.
fn rotate(x: &mut [f64], y: &mut [f64], c: f64, s: f64) {
    for (u, v) in x.iter_mut().zip(y.iter_mut()) {
        let (a, b) = (*u, *v);
        *u = c * a - s * b;
        *v = s * a + c * b;
    }
}

fn dim(name: &'static str, expected: usize, got: usize) -> Error {
    Error::DimensionMismatch {
        name,
        expected,
        got,
    }
}

/// One task of a [`TaskPriority`] stack: `jacobian qdot = velocity`.
#[derive(Clone, Copy, Debug)]
pub struct Task<'a> {
    /// The task Jacobian, `m_k x n`.
    pub jacobian: &'a DMatrix<f64>,
    /// The reference task velocity, `m_k`.
    pub velocity: &'a [f64],
}

#[derive(Clone, Debug)]
struct Level {
    bar: DMatrix<f64>,
    pinv: Pseudoinverse,
    residual: DVector<f64>,
}

/// Task-priority composition of velocity-level tasks (see the module docs):
/// the recursive form of (2.86), of which (5.92), (5.95) and (5.97) are the
/// two-, three- and four-level cases.
#[derive(Clone, Debug)]
pub struct TaskPriority {
    n: usize,
    levels: Vec<Level>,
    null: DMatrix<f64>,
    qdot: DVector<f64>,
    scratch: DVector<f64>,
}

impl TaskPriority {
    /// A stack of `task_rows.len()` levels of `task_rows[k]` rows each
    /// (highest priority first) over `n` joint velocities. Every level uses
    /// `settings` (with `damping > 0` the hierarchy is no longer strict:
    /// a damped level lets its error leak into the levels below).
    pub fn new(n: usize, task_rows: &[usize], settings: PinvSettings) -> Result<Self> {
        if n == 0 {
            return Err(Error::InvalidSetting {
                name: "n",
                reason: ">= 1",
            });
        }
        let levels = task_rows
            .iter()
            .map(|&m| {
                Ok(Level {
                    bar: DMatrix::zeros(m, n),
                    pinv: Pseudoinverse::new(m, n, settings)?,
                    residual: DVector::zeros(m),
                })
            })
            .collect::<Result<Vec<_>>>()?;
        Ok(Self {
            n,
            levels,
            null: DMatrix::identity(n, n),
            qdot: DVector::zeros(n),
            scratch: DVector::zeros(n),
        })
    }

    /// Number of joint velocities `n`.
    #[must_use]
    pub fn dof(&self) -> usize {
        self.n
    }

    /// Number of levels.
    #[must_use]
    pub fn levels(&self) -> usize {
        self.levels.len()
    }

    /// The joint velocity meeting `tasks` (one per level, highest first)
    /// and, in what they leave free, the preferred velocity `qdot_u`
    /// (`None`: zero; e.g. a gradient-projection term for joint limits).
    /// Allocation-free. Errors: `DimensionMismatch` for a wrong number of
    /// tasks or a wrong size, `NonFinite`, `NotConverged`.
    #[allow(clippy::indexing_slicing)] // indices below the buffers' fixed sizes
    pub fn solve(&mut self, tasks: &[Task<'_>], qdot_u: Option<&[f64]>) -> Result<&[f64]> {
        if tasks.len() != self.levels.len() {
            return Err(dim("tasks", self.levels.len(), tasks.len()));
        }
        let n = self.n;
        for (task, level) in tasks.iter().zip(&self.levels) {
            let m = level.bar.nrows();
            if task.jacobian.nrows() != m {
                return Err(dim("task jacobian rows", m, task.jacobian.nrows()));
            }
            if task.jacobian.ncols() != n {
                return Err(dim("task jacobian cols", n, task.jacobian.ncols()));
            }
            finite_slice("task velocity", task.velocity, m)?;
        }
        if let Some(u) = qdot_u {
            finite_slice("qdot_u", u, n)?;
        }
        self.null.fill_with_identity();
        self.qdot.fill(0.0);
        for (task, level) in tasks.iter().zip(self.levels.iter_mut()) {
            let j = task.jacobian;
            // Jbar = J N_{k-1}; residual = x - J qdot_{k-1}.
            // (nalgebra's gemm packs through matrixmultiply, which allocates.)
            level.bar.fill(0.0);
            for c in 0..n {
                let bar = col_mut(&mut level.bar, c);
                for (k, &f) in col(&self.null, c).iter().enumerate() {
                    if f != 0.0 {
                        axpy(bar, f, col(j, k));
                    }
                }
            }
            level.residual.copy_from_slice(task.velocity);
            level.residual.gemv(-1.0, j, &self.qdot, 1.0);
            // The rank against the size of J_k itself: where N_{k-1} removed
            // all of J_k, what is left of Jbar_k is rounding noise.
            level.pinv.compute_with_scale(&level.bar, j.norm())?;
            self.qdot.gemv(1.0, level.pinv.pinv(), &level.residual, 1.0);
            // N_k = N_{k-1} + N(Jbar) - E.
            self.null += level.pinv.null_projector();
            for i in 0..n {
                self.null[(i, i)] -= 1.0;
            }
        }
        if let Some(u) = qdot_u {
            self.scratch.copy_from_slice(u);
            self.qdot.gemv(1.0, &self.null, &self.scratch, 1.0);
        }
        Ok(self.qdot.as_slice())
    }

    /// The projector `N_K` onto the joint velocities that change no task
    /// (the null space of all tasks stacked) of the last [`Self::solve`].
    #[must_use]
    pub fn null_projector(&self) -> &DMatrix<f64> {
        &self.null
    }

    /// The restricted Jacobian `Jbar_k = J_k N_{k-1}` of level `k` in the
    /// last [`Self::solve`] (`None` beyond the last level).
    #[must_use]
    pub fn restricted_jacobian(&self, k: usize) -> Option<&DMatrix<f64>> {
        self.levels.get(k).map(|l| &l.bar)
    }

    /// The Jacobi sweeps of level `k`'s pseudoinverse in the last
    /// [`Self::solve`].
    #[must_use]
    pub fn sweeps(&self, k: usize) -> Option<usize> {
        self.levels.get(k).map(|l| l.pinv.sweeps())
    }

    /// The rank of level `k`'s restricted Jacobian in the last
    /// [`Self::solve`] (the task directions it could still meet).
    #[must_use]
    pub fn rank(&self, k: usize) -> Option<usize> {
        self.levels.get(k).map(|l| l.pinv.rank())
    }
}

#[cfg(test)]
#[allow(clippy::indexing_slicing, clippy::unwrap_used)]
mod tests {
    use super::*;

    /// A deterministic dense matrix with entries in (-1, 1).
    fn matrix(m: usize, n: usize, seed: u64) -> DMatrix<f64> {
        let mut s = seed
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        DMatrix::from_fn(m, n, |_, _| {
            s = s
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            ((s >> 11) as f64 / (1u64 << 53) as f64) * 2.0 - 1.0
        })
    }

    fn vector(n: usize, seed: u64) -> DVector<f64> {
        DVector::from_column_slice(matrix(n, 1, seed).as_slice())
    }

    fn max_abs<'a>(m: impl IntoIterator<Item = &'a f64>) -> f64 {
        m.into_iter().fold(0.0, |a, x| a.max(x.abs()))
    }

    /// The four Penrose conditions, to `tol`.
    fn penrose(j: &DMatrix<f64>, p: &DMatrix<f64>, tol: f64) {
        assert!(max_abs(&(j * p * j - j)) < tol, "J J+ J = J");
        assert!(max_abs(&(p * j * p - p)) < tol, "J+ J J+ = J+");
        let jp = j * p;
        assert!(max_abs(&(&jp - jp.transpose())) < tol, "J J+ symmetric");
        let pj = p * j;
        assert!(max_abs(&(&pj - pj.transpose())) < tol, "J+ J symmetric");
    }

    #[test]
    fn moore_penrose_of_wide_tall_and_rank_deficient_matrices() {
        for (m, n, seed) in [(6, 31, 1), (12, 35, 2), (31, 6, 3), (5, 5, 4)] {
            let j = matrix(m, n, seed);
            let mut p = Pseudoinverse::new(m, n, PinvSettings::default()).unwrap();
            p.compute(&j).unwrap();
            assert_eq!(p.rank(), m.min(n));
            penrose(&j, p.pinv(), 1e-12);
            // Against nalgebra's SVD-based pseudoinverse.
            let reference = j.clone().pseudo_inverse(1e-12).unwrap();
            assert!(max_abs(&(p.pinv() - reference)) < 1e-10);
        }
        // Rank 3 in (3 + extra) x n matrices: the extra rows combine the
        // first three (the case a cached-norm Jacobi once got wrong).
        for (extra, n, seed) in [(3, 20, 7), (2, 12, 9), (2, 12, 10), (5, 8, 11), (9, 6, 12)] {
            let a = matrix(3, n, seed);
            let mix = matrix(extra, 3, seed + 50);
            let mut j = DMatrix::zeros(3 + extra, n);
            j.rows_mut(0, 3).copy_from(&a);
            j.rows_mut(3, extra).copy_from(&(&mix * &a));
            let mut p = Pseudoinverse::new(3 + extra, n, PinvSettings::default()).unwrap();
            p.compute(&j).unwrap();
            assert_eq!(p.rank(), 3, "{extra} + 3 rows, {n} cols");
            penrose(&j, p.pinv(), 1e-10);
            let nj = p.null_projector();
            assert!(max_abs(&(nj * nj - nj)) < 1e-12, "idempotent");
            assert!(max_abs(&(nj - nj.transpose())) < 1e-14, "symmetric");
            assert!(max_abs(&(&j * nj)) < 1e-12, "J N(J) = 0");
            assert!(
                (nj.trace() - (n - 3) as f64).abs() < 1e-12,
                "dimension of the null space"
            );
        }
    }

    #[test]
    fn warm_start_gives_the_cold_result_in_fewer_sweeps() {
        let (m, n) = (12, 25);
        let base = matrix(m, n, 31);
        let mut warm = Pseudoinverse::new(m, n, PinvSettings::default()).unwrap();
        let cold_settings = PinvSettings {
            warm_start: false,
            ..PinvSettings::default()
        };
        let mut cold = Pseudoinverse::new(m, n, cold_settings).unwrap();
        warm.compute(&base).unwrap();
        let (mut warm_sweeps, mut cold_sweeps) = (0, 0);
        for k in 1..=20 {
            // A slowly changing matrix, as a Jacobian along a motion.
            let j = &base + matrix(m, n, 100 + k) * 0.005;
            warm.compute(&j).unwrap();
            cold.compute(&j).unwrap();
            assert!(max_abs(&(warm.pinv() - cold.pinv())) < 1e-11);
            assert!(max_abs(&(warm.null_projector() - cold.null_projector())) < 1e-12);
            penrose(&j, warm.pinv(), 1e-12);
            warm_sweeps += warm.sweeps();
            cold_sweeps += cold.sweeps();
        }
        assert!(warm_sweeps < cold_sweeps, "{warm_sweeps} vs {cold_sweeps}");
    }

    #[test]
    fn damped_inverse_is_the_regularized_least_squares_solution() {
        let (m, n, lambda) = (6, 15, 0.3);
        let j = matrix(m, n, 11);
        let settings = PinvSettings {
            damping: lambda,
            ..PinvSettings::default()
        };
        let mut p = Pseudoinverse::new(m, n, settings).unwrap();
        p.compute(&j).unwrap();
        let gram = &j * j.transpose() + DMatrix::identity(m, m) * (lambda * lambda);
        let reference = j.transpose() * gram.try_inverse().unwrap();
        assert!(max_abs(&(p.pinv() - reference)) < 1e-12);
    }

    #[test]
    fn a_lower_level_never_changes_a_higher_levels_task_velocity() {
        let n = 31;
        let rows = [6, 6, 3, 12];
        let mut tp = TaskPriority::new(n, &rows, PinvSettings::default()).unwrap();
        let js: Vec<_> = rows
            .iter()
            .enumerate()
            .map(|(k, &m)| matrix(m, n, 20 + k as u64))
            .collect();
        let xs: Vec<_> = rows
            .iter()
            .enumerate()
            .map(|(k, &m)| vector(m, 40 + k as u64))
            .collect();
        let u = vector(n, 60);
        // The first `levels` tasks alone, then with every lower level added:
        // the higher tasks' velocities do not move.
        for levels in 1..=rows.len() {
            let mut tp_k = TaskPriority::new(n, &rows[..levels], PinvSettings::default()).unwrap();
            let tasks: Vec<_> = (0..levels)
                .map(|k| Task {
                    jacobian: &js[k],
                    velocity: xs[k].as_slice(),
                })
                .collect();
            let q = DVector::from_column_slice(tp_k.solve(&tasks, Some(u.as_slice())).unwrap());
            for (k, (j, x)) in js.iter().zip(&xs).enumerate().take(levels) {
                let err = max_abs(&(j * &q - x));
                // 6 + 6 + 3 rows fit in 31 DoF: met exactly; the fourth
                // (12 rows, 16 left) only in the least-squares sense.
                if k < 3 {
                    assert!(err < 1e-10, "level {k} of {levels}: {err}");
                }
            }
        }
        let tasks: Vec<_> = (0..rows.len())
            .map(|k| Task {
                jacobian: &js[k],
                velocity: xs[k].as_slice(),
            })
            .collect();
        let full = DVector::from_column_slice(tp.solve(&tasks, None).unwrap());
        // The null space of all 27 rows stacked (rank 27, 4 left).
        let nk = tp.null_projector();
        assert!((nk.trace() - 4.0).abs() < 1e-10);
        for j in &js {
            assert!(max_abs(&(j * nk)) < 1e-10);
        }
        // The fourth level's least-squares optimum in what is left: its
        // residual is orthogonal to the directions it could use.
        let r = &xs[3] - &js[3] * &full;
        let bar = tp.restricted_jacobian(3).unwrap();
        assert!(max_abs(&(bar.transpose() * r)) < 1e-10);
        assert_eq!(tp.rank(3), Some(12));
    }

    #[test]
    fn bad_input_is_an_error() {
        let mut p = Pseudoinverse::new(3, 5, PinvSettings::default()).unwrap();
        assert!(matches!(
            p.compute(&DMatrix::zeros(4, 5)),
            Err(Error::DimensionMismatch { .. })
        ));
        let mut j = matrix(3, 5, 1);
        j[(1, 2)] = f64::NAN;
        assert!(matches!(p.compute(&j), Err(Error::NonFinite { .. })));
        // The zero matrix: rank 0, pinv 0, N = E.
        p.compute(&DMatrix::zeros(3, 5)).unwrap();
        assert_eq!(p.rank(), 0);
        assert_eq!(max_abs(p.pinv()), 0.0);
        assert_eq!(p.null_projector(), &DMatrix::identity(5, 5));
        for bad in [
            PinvSettings {
                damping: -1.0,
                ..PinvSettings::default()
            },
            PinvSettings {
                rank_tolerance: f64::NAN,
                ..PinvSettings::default()
            },
            PinvSettings {
                max_sweeps: 0,
                ..PinvSettings::default()
            },
        ] {
            assert!(Pseudoinverse::new(3, 5, bad).is_err());
        }
        let mut tp = TaskPriority::new(5, &[3], PinvSettings::default()).unwrap();
        let j = matrix(3, 5, 2);
        assert!(tp.solve(&[], None).is_err());
        assert!(
            tp.solve(
                &[Task {
                    jacobian: &j,
                    velocity: &[0.0; 2],
                }],
                None
            )
            .is_err()
        );
    }
}
