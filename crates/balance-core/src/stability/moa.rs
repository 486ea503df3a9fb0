//! Maximal output admissible (MOA) sets (section 5.7).
//!
//! For the discretized closed loop (5.81) `x_{k+1} = dA_k x_k`,
//! `dA_k = A_k - B_k K`, with the regulator `u_k = -K x_k` and the BoS
//! constraint `B_s u_k <= c` (5.13), the MOA set is
//! `O_inf = {x_0 : B_s (-K Phi_k) x_0 <= c for all k >= 0}` with the state
//! transition products `Phi_k = dA_{k-1} ... dA_0` (`Phi_0 = E`). It is
//! built iteratively as `O_l = {x : S_l x <= a}` of section 5.7: block `k`
//! of `S` is `B_s (-K Phi_k)` with right side `c`.
//!
//! ## Construction
//!
//! - Each new row is kept only if it is not redundant: a row `s^T x <= c_p`
//!   is redundant if `max {s^T x : x in O}` over the current rows is
//!   `<= c_p + tol` (decided exactly by the LP of [`crate::math::lp`]; an
//!   LP unbounded in the row's direction means "not redundant", which is
//!   how the first blocks of a set that is unbounded, e.g. a strip, are
//!   handled).
//! - Time-invariant closed loop: the construction stops at the first block
//!   `l + 1` all of whose rows are redundant (`O_l = O_{l+1}`); then
//!   `O_l = O_inf` (Gilbert and Tan). For an asymptotically stable `dA` and
//!   a bounded BoS containing the equilibrium `u = 0` in its interior this
//!   happens after finitely many blocks, also when `(K, dA)` is not
//!   observable (then `O_inf` is unbounded along the unobservable modes).
//!   The bound `l_max` ([`MoaSettings::max_iterations`]) gives
//!   [`Error::NotConverged`], a full row capacity [`Error::CapacityExceeded`],
//!   and a closed loop that is not asymptotically stable is rejected up
//!   front ([`Error::InvalidSetting`]) since `O_inf` is then in general not
//!   finitely determined.
//! - Time-varying prefix (the `omega(t)` data sets of 5.7): for a prefix
//!   `dA_0, ..., dA_{P-1}` followed by a constant tail `dA`, the condition
//!   `O_l = O_{l+1}` in `x_0` coordinates is not a valid stopping rule
//!   (the prefix rows break the shift invariance it rests on). Instead the
//!   tail set `G = {z : B_s(-K dA^j) z <= c, j >= 0}` is constructed first
//!   in the coordinates `z = x_P` of the time-invariant tail, with the rule
//!   above (so the tail must be asymptotically stable and converge), and
//!   then `O_inf = {x_0 : B_s(-K Phi_k) x_0 <= c, k < P} cap
//!   {x_0 : Phi_P x_0 in G}`, each row again kept only if not redundant.
//! - Finally (if [`MoaSettings::prune`]) every row is tested against all
//!   the others and dropped if redundant, so that the stored rows are the
//!   facets of `O_inf` (rows accepted early can become redundant later).
//!
//! Rows are stored unscaled: with unit BoS normals (as from
//! [`crate::math::ConvexPolygon::normals`]) `a_i - S_i x` is the distance
//! (in meters) of the predicted ZMP `u_k` at the row's step `k` from the
//! row's BoS edge, so [`MoaSet::margin`] is the smallest such distance.
//!
//! Nothing here allocates; the construction uses the stack only (a few
//! times `R (N + 2)` numbers).

use crate::math::ConvexPolygon;
use crate::math::discrete::{DiscretePair, Discretization, discretize};
use crate::math::float::sqrt;
use crate::math::lp::{DenseLp, LpOutcome, LpSettings};
use crate::{Error, Result};
use nalgebra::{Matrix2, Matrix4, SMatrix, SVector, Vector2};

/// `omega(t) = sqrt((zdd_g + g) / z_g)` of section 5.7 (cf. (4.14)), in 1/s,
/// from the CoM height `z` (m), vertical acceleration `zdd` (m/s^2) and
/// gravity `g` (m/s^2). For `zdd = 0` this is `omega = sqrt(g/z)` of (5.15).
///
/// Errors: non-finite input, `z <= 0`, or `zdd + g <= 0` (no contact force).
///
/// ```
/// use balance_core::stability::moa::lip_omega;
/// // Data set (5.17): sqrt(9.81/0.279) = 5.9297 1/s (the text prints 5.94).
/// assert!((lip_omega(0.279, 0.0, 9.81).unwrap() - 5.9297).abs() < 1e-4);
/// ```
pub fn lip_omega(z: f64, zdd: f64, g: f64) -> Result<f64> {
    crate::error::positive("z_g", z)?;
    crate::error::finite("zdd_g", zdd)?;
    crate::error::finite("g", g)?;
    let f = zdd + g;
    if f <= 0.0 {
        return Err(Error::InvalidSetting {
            name: "zdd_g + g",
            reason: "must be > 0 (the feet would leave the ground)",
        });
    }
    Ok(sqrt(f / z))
}

/// The LIP state space (5.15) for one horizontal axis: state
/// `(x_g, xdot_g)` (m, m/s), input the ZMP `x_p` (m):
/// `A = [[0, 1], [omega^2, 0]]`, `B = [0, -omega^2]^T`.
///
/// Errors: `omega` not finite and positive.
pub fn lip_state_space(omega: f64) -> Result<(Matrix2<f64>, Vector2<f64>)> {
    crate::error::positive("omega", omega)?;
    let w2 = omega * omega;
    Ok((Matrix2::new(0.0, 1.0, w2, 0.0), Vector2::new(0.0, -w2)))
}

/// The two-axis LIP of section 5.7: state `(x_g, xdot_g, y_g, ydot_g)`,
/// input the ZMP `(x_p, y_p)`; `A`, `B` are block diagonal with the blocks
/// of (5.15).
///
/// Errors: `omega` not finite and positive.
pub fn planar_lip_state_space(omega: f64) -> Result<(Matrix4<f64>, SMatrix<f64, 4, 2>)> {
    let (a1, b1) = lip_state_space(omega)?;
    let mut a = Matrix4::zeros();
    let mut b = SMatrix::<f64, 4, 2>::zeros();
    a.fixed_view_mut::<2, 2>(0, 0).copy_from(&a1);
    a.fixed_view_mut::<2, 2>(2, 2).copy_from(&a1);
    b.fixed_view_mut::<2, 1>(0, 0).copy_from(&b1);
    b.fixed_view_mut::<2, 1>(2, 1).copy_from(&b1);
    Ok((a, b))
}

/// The feedback matrix `K` of `u_k = -K x_k` in section 5.7. The text's
/// `K = diag(k_px, k_dx, k_py, k_dy)` cannot be a 4x4 diagonal for two
/// inputs (docs/errata.md); it is read as the 2x4 block
/// `[[k_px, k_dx, 0, 0], [0, 0, k_py, k_dy]]` (`k_p*` dimensionless,
/// `k_d*` in s).
#[must_use]
pub fn planar_gain_matrix(k_px: f64, k_dx: f64, k_py: f64, k_dy: f64) -> SMatrix<f64, 2, 4> {
    SMatrix::<f64, 2, 4>::new(k_px, k_dx, 0.0, 0.0, 0.0, 0.0, k_py, k_dy)
}

/// `dA = A_d - B_d K` of (5.81).
#[must_use]
pub fn closed_loop<const N: usize, const M: usize>(
    pair: &DiscretePair<N, M>,
    k: &SMatrix<f64, M, N>,
) -> SMatrix<f64, N, N> {
    pair.a - pair.b * k
}

/// `dA_k = A_k - B_k K` (5.81) of the two-axis LIP at `omega_k` (1/s),
/// discretized with step `dt` (s) by `method` (section 5.7 uses Euler).
///
/// Errors: `omega` or `dt` not finite and positive, non-finite `K`.
pub fn planar_lip_closed_loop(
    omega: f64,
    dt: f64,
    k: &SMatrix<f64, 2, 4>,
    method: Discretization,
) -> Result<Matrix4<f64>> {
    if !k.iter().all(|v| v.is_finite()) {
        return Err(Error::NonFinite { name: "K" });
    }
    let (a, b) = planar_lip_state_space(omega)?;
    Ok(closed_loop(&discretize(&a, &b, dt, method)?, k))
}

/// `dA_k = A_k - B_k K` (5.81) of the one-axis LIP (5.15) at `omega_k`
/// (1/s), state `(x_g, xdot_g)`, `K = [k_p, k_d]` of `u = -K x`,
/// discretized with step `dt` (s) by `method`: the form of 5.7 for one
/// horizontal axis (a rectangular BoS decouples the two axes of the planar
/// form, so each axis can be treated alone with half the rows).
///
/// Errors: `omega` or `dt` not finite and positive, non-finite `K`.
pub fn lip_closed_loop(
    omega: f64,
    dt: f64,
    k: &SMatrix<f64, 1, 2>,
    method: Discretization,
) -> Result<Matrix2<f64>> {
    if !k.iter().all(|v| v.is_finite()) {
        return Err(Error::NonFinite { name: "K" });
    }
    let (a, b) = lip_state_space(omega)?;
    Ok(closed_loop(&discretize(&a, &b, dt, method)?, k))
}

/// True if the spectral radius of `a` is below one (asymptotic stability
/// of `x_{k+1} = a x_k`), decided without eigenvalues: `rho(a) < 1` iff
/// `||a^(2^j)|| < 1` for some `j` (Gelfand), tried for `j <= 64`. Powers
/// that overflow, and a spectral radius so close to one that `2^64` steps
/// do not contract, count as not stable.
#[must_use]
pub fn is_schur_stable<const N: usize>(a: &SMatrix<f64, N, N>) -> bool {
    let mut p = *a;
    for _ in 0..=64 {
        let n = p.norm();
        if !n.is_finite() {
            return false;
        }
        if n < 1.0 {
            return true;
        }
        p = p * p;
    }
    false
}

/// Settings of the MOA construction (validated in [`MoaSet::new`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MoaSettings {
    /// `l_max`: the largest `l` tried for `O_l = O_{l+1}` (blocks of the
    /// time-invariant part).
    pub max_iterations: usize,
    /// Redundancy tolerance, in the units of the BoS offsets `c` (m): a row
    /// is dropped if its maximum over the other rows exceeds its right side
    /// by at most this much.
    pub redundancy_tol: f64,
    /// Drop rows made redundant by later ones (a minimal description).
    pub prune: bool,
    /// Settings of the redundancy LPs.
    pub lp: LpSettings,
}

impl Default for MoaSettings {
    fn default() -> Self {
        Self {
            max_iterations: 2000,
            redundancy_tol: 1e-10,
            prune: true,
            lp: LpSettings::default(),
        }
    }
}

/// A maximal output admissible set `O_inf = {x : S x <= a}` (section 5.7)
/// in `R^N`, with at most `R` rows.
///
/// ```
/// use balance_core::math::{ConvexPolygon, discrete::Discretization};
/// use balance_core::stability::moa::*;
/// // HOAP-2 (5.17), dt = 5 ms, gains placing the LIP poles at omega (-2, -3)
/// // with the formulas of 5.4.3: k1 = -(q1 q2 + 1), k2 = (q1 + q2)/omega.
/// let w = lip_omega(0.279, 0.0, 9.81).unwrap();
/// let (k1, k2) = (-7.0, -5.0 / w);
/// let k = planar_gain_matrix(k1, k2, k1, k2);
/// let da = planar_lip_closed_loop(w, 0.005, &k, Discretization::Euler).unwrap();
/// let bos = ConvexPolygon::rectangle(-0.040, 0.058, -0.0315, 0.0315).unwrap();
/// let set = MoaSet::<4, 256>::new(&da, &k, bos.normals(), bos.offsets(), &MoaSettings::default()).unwrap();
/// assert!(set.contains(&nalgebra::Vector4::zeros()).unwrap());
/// assert!(!set.contains(&nalgebra::Vector4::new(0.0, 0.1, 0.0, 0.0)).unwrap());
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MoaSet<const N: usize, const R: usize> {
    set: DenseLp<N, R>,
    steps: [usize; R],
    iterations: usize,
}

struct Output<'a, const N: usize, const M: usize> {
    k: &'a SMatrix<f64, M, N>,
    normals: &'a [SVector<f64, M>],
    offsets: &'a [f64],
}

impl<const N: usize, const M: usize> Output<'_, N, M> {
    /// Rows `g_p = -K^T b_p` so that `b_p^T u = g_p^T x` for `u = -K x`,
    /// paired with `c_p`.
    fn rows(&self) -> impl Iterator<Item = (SVector<f64, N>, f64)> + '_ {
        self.normals
            .iter()
            .zip(self.offsets)
            .map(|(b, &c)| (-(self.k.transpose() * b), c))
    }
}

fn validate<const N: usize, const M: usize>(
    tail: &SMatrix<f64, N, N>,
    k: &SMatrix<f64, M, N>,
    normals: &[SVector<f64, M>],
    offsets: &[f64],
    settings: &MoaSettings,
) -> Result<()> {
    if !tail.iter().all(|v| v.is_finite()) {
        return Err(Error::NonFinite {
            name: "closed loop dA",
        });
    }
    if !k.iter().all(|v| v.is_finite()) {
        return Err(Error::NonFinite { name: "K" });
    }
    crate::error::length("BoS offsets", offsets.len(), normals.len())?;
    if normals.is_empty() {
        return Err(Error::InvalidSetting {
            name: "BoS",
            reason: "needs at least one constraint row",
        });
    }
    if !normals.iter().all(|b| b.iter().all(|v| v.is_finite())) {
        return Err(Error::NonFinite {
            name: "BoS normals",
        });
    }
    for &c in offsets {
        crate::error::finite("BoS offsets", c)?;
        if c <= 0.0 {
            return Err(Error::InvalidSetting {
                name: "BoS offsets",
                reason: "the equilibrium u = 0 must lie strictly inside the BoS (all c_i > 0)",
            });
        }
    }
    if settings.max_iterations == 0 {
        return Err(Error::InvalidSetting {
            name: "max_iterations",
            reason: "must be >= 1",
        });
    }
    crate::error::nonnegative("redundancy_tol", settings.redundancy_tol)?;
    if !is_schur_stable(tail) {
        return Err(Error::InvalidSetting {
            name: "closed loop dA",
            reason: "not asymptotically stable (spectral radius >= 1): O_inf is not finitely determined",
        });
    }
    Ok(())
}

impl<const N: usize, const R: usize> MoaSet<N, R> {
    fn empty() -> Self {
        Self {
            set: DenseLp::new(),
            steps: [0; R],
            iterations: 0,
        }
    }

    /// Builds `O_inf` for the time-invariant closed loop (5.81)
    /// `x_{k+1} = dA x_k` with output constraint `B_s (-K x_k) <= c`, where
    /// row `p` of `B_s` is `bos_normals[p]` and `c_p = bos_offsets[p]`
    /// (for a [`ConvexPolygon`] BoS pass its `normals()` and `offsets()`).
    /// The state and input dimensions `N`, `M` are free (e.g. the 1D LIP:
    /// `N = 2`, `M = 1`; the planar LIP of 5.7: `N = 4`, `M = 2`).
    ///
    /// Errors: non-finite data; mismatched BoS lengths; some `c_p <= 0`
    /// (the equilibrium must be strictly admissible); `dA` not
    /// asymptotically stable ([`Error::InvalidSetting`]); no convergence
    /// within `l_max` blocks ([`Error::NotConverged`]); more than `R`
    /// non-redundant rows ([`Error::CapacityExceeded`]).
    pub fn new<const M: usize>(
        closed_loop: &SMatrix<f64, N, N>,
        k: &SMatrix<f64, M, N>,
        bos_normals: &[SVector<f64, M>],
        bos_offsets: &[f64],
        settings: &MoaSettings,
    ) -> Result<Self> {
        Self::with_prefix(&[], closed_loop, k, bos_normals, bos_offsets, settings)
    }

    /// Builds `O_inf` for a time-varying closed loop: `dA_k = prefix[k]`
    /// for `k < P = prefix.len()`, then the constant `tail` (see the module
    /// docs for how termination is decided). Row `i` then constrains the
    /// ZMP at step [`Self::row_steps`]`[i]` counted from `t_0`.
    ///
    /// Errors: as [`Self::new`], plus non-finite prefix matrices; only the
    /// tail needs to be asymptotically stable.
    pub fn with_prefix<const M: usize>(
        prefix: &[SMatrix<f64, N, N>],
        tail: &SMatrix<f64, N, N>,
        k: &SMatrix<f64, M, N>,
        bos_normals: &[SVector<f64, M>],
        bos_offsets: &[f64],
        settings: &MoaSettings,
    ) -> Result<Self> {
        validate(tail, k, bos_normals, bos_offsets, settings)?;
        if !prefix.iter().all(|m| m.iter().all(|v| v.is_finite())) {
            return Err(Error::NonFinite {
                name: "prefix dA_k",
            });
        }
        let out = Output {
            k,
            normals: bos_normals,
            offsets: bos_offsets,
        };
        let tail_set = Self::time_invariant(tail, &out, settings)?;
        if prefix.is_empty() {
            return Ok(tail_set);
        }
        let mut set = Self::empty();
        let mut phi = SMatrix::<f64, N, N>::identity();
        for (step, da) in prefix.iter().enumerate() {
            for (g, c) in out.rows() {
                set.add_if_needed(&(phi.transpose() * g), c, step, settings)?;
            }
            phi = da * phi;
        }
        let p = prefix.len();
        for ((s, &a), &j) in tail_set
            .rows()
            .iter()
            .zip(tail_set.offsets())
            .zip(tail_set.row_steps())
        {
            set.add_if_needed(&(phi.transpose() * s), a, p + j, settings)?;
        }
        if settings.prune {
            set.prune(settings)?;
        }
        set.iterations = p + tail_set.iterations;
        Ok(set)
    }

    fn time_invariant<const M: usize>(
        da: &SMatrix<f64, N, N>,
        out: &Output<'_, N, M>,
        settings: &MoaSettings,
    ) -> Result<Self> {
        let mut set = Self::empty();
        let mut phi = SMatrix::<f64, N, N>::identity();
        for step in 0..=settings.max_iterations.saturating_add(1) {
            let mut added = false;
            for (g, c) in out.rows() {
                added |= set.add_if_needed(&(phi.transpose() * g), c, step, settings)?;
            }
            if step >= 1 && !added {
                // O_{step-1} = O_step.
                set.iterations = step - 1;
                if settings.prune {
                    set.prune(settings)?;
                }
                return Ok(set);
            }
            phi = da * phi;
        }
        Err(Error::NotConverged {
            name: "MOA set (O_l = O_{l+1})",
            iterations: settings.max_iterations,
        })
    }

    /// Whether `max {s^T x : x in O} <= c + tol` over the current rows,
    /// skipping row `skip`.
    fn is_redundant(
        &self,
        s: &SVector<f64, N>,
        c: f64,
        skip: Option<usize>,
        settings: &MoaSettings,
    ) -> Result<bool> {
        if !s.iter().all(|v| v.is_finite()) {
            return Err(Error::NonFinite {
                name: "MOA row (overflow)",
            });
        }
        if s.iter().all(|&v| v == 0.0) {
            return Ok(c >= -settings.redundancy_tol);
        }
        match self.set.maximize_skipping(s, skip, &settings.lp)? {
            LpOutcome::Optimal { value, .. } => Ok(value <= c + settings.redundancy_tol),
            LpOutcome::Unbounded { .. } => Ok(false),
            LpOutcome::Infeasible { .. } => Err(Error::Infeasible { name: "MOA set" }),
            LpOutcome::IterationLimit { iterations } => Err(Error::NotConverged {
                name: "MOA redundancy LP",
                iterations,
            }),
        }
    }

    fn add_if_needed(
        &mut self,
        s: &SVector<f64, N>,
        c: f64,
        step: usize,
        settings: &MoaSettings,
    ) -> Result<bool> {
        if self.is_redundant(s, c, None, settings)? {
            return Ok(false);
        }
        let i = self.set.len();
        self.set.push(s, c).map_err(|e| match e {
            Error::CapacityExceeded { capacity, .. } => Error::CapacityExceeded {
                name: "MOA set rows",
                capacity,
            },
            other => other,
        })?;
        if let Some(slot) = self.steps.get_mut(i) {
            *slot = step;
        }
        Ok(true)
    }

    fn prune(&mut self, settings: &MoaSettings) -> Result<()> {
        let mut i = self.set.len();
        while i > 0 {
            i -= 1;
            let (Some(s), Some(&c)) = (self.set.rows().get(i).copied(), self.set.offsets().get(i))
            else {
                continue;
            };
            if self.is_redundant(&s, c, Some(i), settings)? {
                self.set.remove(i);
                let len = self.set.len();
                if let Some(tail) = self.steps.get_mut(i..=len) {
                    tail.rotate_left(1);
                }
            }
        }
        Ok(())
    }

    /// The same set with row capacity `R2` (e.g. the smallest capacity
    /// that holds a set built with a generous one).
    ///
    /// Errors: [`Error::CapacityExceeded`] if `R2 < self.len()`.
    pub fn with_capacity<const R2: usize>(&self) -> Result<MoaSet<N, R2>> {
        let mut out = MoaSet::<N, R2>::empty();
        for ((s, &a), (slot, &step)) in self
            .rows()
            .iter()
            .zip(self.offsets())
            .zip(out.steps.iter_mut().zip(self.row_steps()))
        {
            *slot = step;
            out.set.push(s, a)?;
        }
        if out.set.len() != self.len() {
            return Err(Error::CapacityExceeded {
                name: "MOA set rows",
                capacity: R2,
            });
        }
        out.iterations = self.iterations;
        Ok(out)
    }

    /// Number of rows of `S` (facets of `O_inf` when pruned).
    #[inline]
    #[must_use]
    pub fn len(&self) -> usize {
        self.set.len()
    }

    /// True if there are no rows (`O_inf = R^N`, e.g. for `K = 0`).
    #[inline]
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.set.is_empty()
    }

    /// The rows of `S` in `O_inf = {x : S x <= a}`.
    #[inline]
    #[must_use]
    pub fn rows(&self) -> &[SVector<f64, N>] {
        self.set.rows()
    }

    /// The right sides `a` (the BoS offsets `c_p` of each row, m).
    #[inline]
    #[must_use]
    pub fn offsets(&self) -> &[f64] {
        self.set.offsets()
    }

    /// For each row, the step `k` whose ZMP `u_k` it constrains.
    #[inline]
    #[must_use]
    pub fn row_steps(&self) -> &[usize] {
        self.steps.get(..self.set.len()).unwrap_or(&[])
    }

    /// The `l` with `O_l = O_{l+1}` (plus the prefix length `P` for a
    /// time-varying prefix).
    #[inline]
    #[must_use]
    pub fn iterations(&self) -> usize {
        self.iterations
    }

    /// The rows as an LP constraint set (e.g. to maximize over `O_inf`).
    #[inline]
    #[must_use]
    pub fn as_lp(&self) -> &DenseLp<N, R> {
        &self.set
    }

    /// `min_i (a_i - S_i x)` (m for unit BoS normals: the smallest distance
    /// of a predicted ZMP from its BoS edge); `>= 0` iff `x in O_inf`,
    /// `+inf` without rows. Allocation-free, `O(len N)`.
    ///
    /// Errors: non-finite `x`.
    pub fn margin(&self, x: &SVector<f64, N>) -> Result<f64> {
        self.set.min_slack(x)
    }

    /// Whether `x in O_inf` (`margin(x) >= 0`). Errors: non-finite `x`.
    pub fn contains(&self, x: &SVector<f64, N>) -> Result<bool> {
        self.margin(x).map(|m| m >= 0.0)
    }

    /// The largest `t >= 0` with `t d in O_inf` (`+inf` if the ray stays
    /// inside), e.g. to find boundary states. Errors: non-finite `d`.
    pub fn ray_extent(&self, d: &SVector<f64, N>) -> Result<f64> {
        crate::error::finite_vec("d", d)?;
        Ok(self
            .rows()
            .iter()
            .zip(self.offsets())
            .filter_map(|(s, &a)| {
                let sd = s.dot(d);
                (sd > 0.0).then(|| a / sd)
            })
            .fold(f64::INFINITY, f64::min))
    }
}

/// `O_inf` of the planar LIP with per-step `omega_k` (1/s) for the first
/// `omegas.len()` steps (precomputed from `z_g(t)` with [`lip_omega`]) and
/// then the constant `omega_tail`; `dA_k` by `method` with step `dt` (s),
/// `K` from [`planar_gain_matrix`], BoS `bos` about the equilibrium. At
/// most `P_MAX` prefix steps (stack buffer of the matrices).
///
/// Errors: as [`MoaSet::with_prefix`]; [`Error::CapacityExceeded`] if
/// `omegas.len() > P_MAX`.
pub fn planar_lip_moa<const R: usize, const P_MAX: usize>(
    omegas: &[f64],
    omega_tail: f64,
    dt: f64,
    k: &SMatrix<f64, 2, 4>,
    bos: &ConvexPolygon,
    method: Discretization,
    settings: &MoaSettings,
) -> Result<MoaSet<4, R>> {
    let (prefix, tail) = closed_loops::<4, P_MAX>(omegas, omega_tail, |w| {
        planar_lip_closed_loop(w, dt, k, method)
    })?;
    MoaSet::with_prefix(
        prefix.get(..omegas.len()).unwrap_or(&[]),
        &tail,
        k,
        bos.normals(),
        bos.offsets(),
        settings,
    )
}

/// `O_inf` of the one-axis LIP (state `(x_g, xdot_g)`, [`lip_closed_loop`])
/// with per-step `omega_k` (1/s) for the first `omegas.len()` steps and
/// then `omega_tail`, `K = [k_p, k_d]`, and the 1D BoS `bos` (m, about the
/// equilibrium: `bos.min() < 0 < bos.max()`) as the two output rows
/// `u <= max`, `-u <= -min`. At most `P_MAX` prefix steps.
///
/// Errors: as [`planar_lip_moa`].
///
/// ```
/// use balance_core::math::discrete::Discretization;
/// use balance_core::stability::{Interval, moa::*};
/// // Poles omega (-2, -3) (5.4.3), dt = 5 ms, the HOAP-2 foot along x.
/// let w = lip_omega(0.279, 0.0, 9.81).unwrap();
/// let k = nalgebra::RowVector2::new(-7.0, -5.0 / w);
/// let bos = Interval::new(-0.040, 0.058).unwrap();
/// let set = lip_moa::<64, 0>(&[], w, 0.005, &k, &bos, Discretization::Euler,
///                            &MoaSettings::default()).unwrap();
/// assert!(set.contains(&nalgebra::Vector2::zeros()).unwrap());
/// assert!(!set.contains(&nalgebra::Vector2::new(0.0, 0.1)).unwrap());
/// ```
pub fn lip_moa<const R: usize, const P_MAX: usize>(
    omegas: &[f64],
    omega_tail: f64,
    dt: f64,
    k: &SMatrix<f64, 1, 2>,
    bos: &crate::stability::Interval,
    method: Discretization,
    settings: &MoaSettings,
) -> Result<MoaSet<2, R>> {
    let (prefix, tail) =
        closed_loops::<2, P_MAX>(omegas, omega_tail, |w| lip_closed_loop(w, dt, k, method))?;
    let normals = [SVector::<f64, 1>::new(1.0), SVector::<f64, 1>::new(-1.0)];
    MoaSet::with_prefix(
        prefix.get(..omegas.len()).unwrap_or(&[]),
        &tail,
        k,
        &normals,
        &[bos.max(), -bos.min()],
        settings,
    )
}

/// The closed-loop matrices `closed_loop(omega_k)` of the prefix steps (in
/// the first `omegas.len()` slots of `P_MAX`) and of the tail; an error if
/// the prefix exceeds `P_MAX`.
fn closed_loops<const N: usize, const P_MAX: usize>(
    omegas: &[f64],
    omega_tail: f64,
    closed_loop: impl Fn(f64) -> Result<SMatrix<f64, N, N>>,
) -> Result<([SMatrix<f64, N, N>; P_MAX], SMatrix<f64, N, N>)> {
    if omegas.len() > P_MAX {
        return Err(Error::CapacityExceeded {
            name: "MOA omega prefix",
            capacity: P_MAX,
        });
    }
    let mut prefix = [SMatrix::zeros(); P_MAX];
    for (m, &w) in prefix.iter_mut().zip(omegas) {
        *m = closed_loop(w)?;
    }
    Ok((prefix, closed_loop(omega_tail)?))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::stability::Interval;
    use nalgebra::{RowVector2, SMatrix, Vector4};
    use proptest::prelude::*;
    use rand_xoshiro::Xoshiro256PlusPlus;
    use rand_xoshiro::rand_core::{Rng, SeedableRng};

    const DT: f64 = 0.005;

    /// Uniform in `[-1, 1)` from the 53 high bits of one draw.
    fn uniform(rng: &mut Xoshiro256PlusPlus) -> f64 {
        ((rng.next_u64() >> 11) as f64 / (1u64 << 53) as f64) * 2.0 - 1.0
    }

    fn omega() -> f64 {
        lip_omega(0.279, 0.0, 9.81).unwrap()
    }

    fn bos() -> ConvexPolygon {
        ConvexPolygon::rectangle(-0.040, 0.058, -0.0315, 0.0315).unwrap()
    }

    /// Gains of 5.4.3 placing the continuous poles at `omega (q1, q2)`, as
    /// the `K` of `u = -K x` (ERRATA: `u = -k1 x - k2 xdot`).
    fn gains(q1: f64, q2: f64) -> SMatrix<f64, 2, 4> {
        let w = omega();
        let (k1, k2) = (-(q1 * q2 + 1.0), (q1 + q2) / w);
        planar_gain_matrix(k1, k2, k1, k2)
    }

    fn build(q1: f64, q2: f64) -> Result<(MoaSet<4, 512>, Matrix4<f64>, SMatrix<f64, 2, 4>)> {
        let k = gains(q1, q2);
        let da = planar_lip_closed_loop(omega(), DT, &k, Discretization::Euler)?;
        let b = bos();
        let set =
            MoaSet::<4, 512>::new(&da, &k, b.normals(), b.offsets(), &MoaSettings::default())?;
        Ok((set, da, k))
    }

    /// Largest BoS violation (m) along `steps` closed-loop steps from `x0`.
    fn worst_violation(
        da: &Matrix4<f64>,
        k: &SMatrix<f64, 2, 4>,
        x0: Vector4<f64>,
        steps: usize,
    ) -> f64 {
        let b = bos();
        let mut x = x0;
        let mut worst = f64::NEG_INFINITY;
        for _ in 0..steps {
            let u = -(k * x);
            worst = worst.max(-b.signed_distance(&Vector2::new(u[0], u[1])));
            x = da * x;
        }
        worst
    }

    #[test]
    fn euler_pair_is_as_printed_in_5_7() {
        let w = omega();
        let (a, b) = planar_lip_state_space(w).unwrap();
        let p = crate::math::discrete::euler(&a, &b, DT).unwrap();
        assert_eq!(p.a[(0, 1)], DT);
        assert_eq!(p.a[(3, 2)], DT * w * w);
        assert_eq!(p.b[(3, 1)], -DT * w * w);
        assert_eq!(p.a[(0, 2)], 0.0);
    }

    #[test]
    fn bounded_polytope_for_poles_moving_the_stable_mode() {
        // Poles omega (-2, -3): u sees both modes, O_inf is a bounded polytope.
        let (set, _, _) = build(-2.0, -3.0).unwrap();
        // Measured (regression values, not from the chapter): 72 facets,
        // O_18 = O_19. Both axes are decoupled, so O_inf is the product of
        // two polygons in (x, xdot) and (y, ydot): every facet involves one
        // axis only.
        assert_eq!((set.len(), set.iterations()), (72, 18));
        for r in set.rows() {
            let x_part = r[0].abs() + r[1].abs();
            let y_part = r[2].abs() + r[3].abs();
            assert!(x_part == 0.0 || y_part == 0.0, "{r}");
        }
        for j in 0..4 {
            for sign in [1.0, -1.0] {
                let mut c = Vector4::zeros();
                c[j] = sign;
                let o = set.as_lp().maximize(&c, &LpSettings::default()).unwrap();
                assert!(
                    matches!(o, LpOutcome::Optimal { .. }),
                    "direction {j}: {o:?}"
                );
            }
        }
        assert!(set.contains(&Vector4::zeros()).unwrap());
        // The first block (u_0 in the BoS) is never implied by later ones.
        assert!(set.row_steps().contains(&0));
    }

    #[test]
    fn best_regulator_gains_give_a_strip_with_four_rows() {
        // Poles (-1, q): u = (1 - q) x_ex sees only the xCoM mode (ERRATA),
        // so O_inf = {x_ex, y_ex within the scaled BoS}: 2 rows per axis.
        let (set, _, _) = build(-1.0, -2.0).unwrap();
        assert_eq!(set.len(), 4);
        assert_eq!(set.iterations(), 0);
        assert!(set.row_steps().iter().all(|&s| s == 0));
        // Unbounded along the stable mode x_ex = 0: (1, -omega).
        let w = omega();
        let o = set
            .as_lp()
            .maximize(&Vector4::new(1.0, 0.0, 0.0, 0.0), &LpSettings::default())
            .unwrap();
        assert!(matches!(o, LpOutcome::Unbounded { .. }), "{o:?}");
        assert!(
            set.contains(&Vector4::new(100.0, -100.0 * w, 0.0, 0.0))
                .unwrap()
        );
    }

    #[test]
    fn one_dimensional_strip_has_two_rows() {
        let w = omega();
        let q = -2.0;
        let k = SMatrix::<f64, 1, 2>::new(q - 1.0, (q - 1.0) / w);
        let (a, b) = lip_state_space(w).unwrap();
        let da = closed_loop(
            &discretize(&a, &b, DT, Discretization::ZeroOrderHold).unwrap(),
            &k,
        );
        let normals = [SVector::<f64, 1>::new(1.0), SVector::<f64, 1>::new(-1.0)];
        let set = MoaSet::<2, 16>::new(&da, &k, &normals, &[0.058, 0.040], &MoaSettings::default())
            .unwrap();
        assert_eq!(set.len(), 2);
        // x_ex at the front limit: u = (1 - q) x_ex = 0.058.
        let x_ex = 0.058 / (1.0 - q);
        assert!(set.margin(&Vector2::new(x_ex, 0.0)).unwrap().abs() < 1e-15);
    }

    #[test]
    fn sampled_states_inside_keep_the_zmp_in_the_bos_and_outside_violate() {
        let (set, da, k) = build(-2.0, -3.0).unwrap();
        let mut rng = Xoshiro256PlusPlus::seed_from_u64(12345);
        let mut next = || uniform(&mut rng);
        for _ in 0..200 {
            let d = Vector4::new(next(), 5.0 * next(), next(), 5.0 * next());
            let t = set.ray_extent(&d).unwrap();
            assert!(t.is_finite());
            let boundary = d * t;
            // Inside (on the boundary and at random interior points): the
            // ZMP stays in the BoS at every step of a long trajectory.
            assert!(worst_violation(&da, &k, boundary, 3000) <= 1e-12);
            let inner = boundary * (0.5 + 0.5 * next().abs());
            assert!(worst_violation(&da, &k, inner, 3000) <= 1e-12);
            // 1 % outside: some step leaves the BoS.
            assert!(!set.contains(&(boundary * 1.01)).unwrap());
            assert!(worst_violation(&da, &k, boundary * 1.01, 3000) > 0.0);
        }
    }

    #[test]
    fn zoh_and_euler_sets_are_close() {
        let k = gains(-2.0, -3.0);
        let b = bos();
        let s = MoaSettings::default();
        let e = planar_lip_closed_loop(omega(), DT, &k, Discretization::Euler).unwrap();
        let z = planar_lip_closed_loop(omega(), DT, &k, Discretization::ZeroOrderHold).unwrap();
        let se = MoaSet::<4, 512>::new(&e, &k, b.normals(), b.offsets(), &s).unwrap();
        let sz = MoaSet::<4, 512>::new(&z, &k, b.normals(), b.offsets(), &s).unwrap();
        for d in [
            Vector4::new(1.0, 0.0, 0.0, 0.0),
            Vector4::new(0.0, 1.0, 0.0, -1.0),
        ] {
            let (te, tz) = (se.ray_extent(&d).unwrap(), sz.ray_extent(&d).unwrap());
            assert!((te - tz).abs() < 0.05 * te, "{te} {tz}");
        }
    }

    #[test]
    fn unstable_closed_loop_is_a_typed_error() {
        // Poles omega (0.5, -2): unstable.
        let err = build(0.5, -2.0).unwrap_err();
        assert!(
            matches!(
                err,
                Error::InvalidSetting {
                    name: "closed loop dA",
                    ..
                }
            ),
            "{err:?}"
        );
        // Open loop (K = 0) is unstable as well.
        let k = SMatrix::<f64, 2, 4>::zeros();
        let da = planar_lip_closed_loop(omega(), DT, &k, Discretization::Euler).unwrap();
        assert!(!is_schur_stable(&da));
    }

    #[test]
    fn l_max_and_capacity_are_typed_errors() {
        let k = gains(-2.0, -3.0);
        let da = planar_lip_closed_loop(omega(), DT, &k, Discretization::Euler).unwrap();
        let b = bos();
        let s = MoaSettings {
            max_iterations: 3,
            ..MoaSettings::default()
        };
        assert_eq!(
            MoaSet::<4, 512>::new(&da, &k, b.normals(), b.offsets(), &s).unwrap_err(),
            Error::NotConverged {
                name: "MOA set (O_l = O_{l+1})",
                iterations: 3
            }
        );
        assert_eq!(
            MoaSet::<4, 6>::new(&da, &k, b.normals(), b.offsets(), &MoaSettings::default())
                .unwrap_err(),
            Error::CapacityExceeded {
                name: "MOA set rows",
                capacity: 6
            }
        );
    }

    #[test]
    fn bad_settings_are_errors() {
        let k = gains(-2.0, -3.0);
        let da = planar_lip_closed_loop(omega(), DT, &k, Discretization::Euler).unwrap();
        let b = bos();
        let s = MoaSettings::default();
        let shifted = ConvexPolygon::rectangle(0.01, 0.05, -0.03, 0.03).unwrap();
        assert!(matches!(
            MoaSet::<4, 64>::new(&da, &k, shifted.normals(), shifted.offsets(), &s),
            Err(Error::InvalidSetting {
                name: "BoS offsets",
                ..
            })
        ));
        assert!(matches!(
            MoaSet::<4, 64>::new(&da, &k, b.normals(), &b.offsets()[..3], &s),
            Err(Error::DimensionMismatch { .. })
        ));
        let mut kn = k;
        kn[(0, 0)] = f64::NAN;
        assert!(matches!(
            MoaSet::<4, 64>::new(&da, &kn, b.normals(), b.offsets(), &s),
            Err(Error::NonFinite { name: "K" })
        ));
        assert!(lip_omega(0.3, -10.0, 9.81).is_err());
        assert!(lip_omega(0.0, 0.0, 9.81).is_err());
    }

    #[test]
    fn time_varying_prefix_keeps_the_zmp_in_the_bos() {
        // A vertical bounce z_g(t) = 0.279 + 0.02 sin(2 pi t / 0.4) over the
        // first 80 steps, then constant height.
        let w_tail = omega();
        let mut omegas = [0.0; 80];
        let mut z_hist = [0.0; 80];
        for (i, (w, zh)) in omegas.iter_mut().zip(z_hist.iter_mut()).enumerate() {
            let t = i as f64 * DT;
            let f = 2.0 * core::f64::consts::PI / 0.4;
            let z = 0.279 + 0.02 * (f * t).sin();
            let zdd = -0.02 * f * f * (f * t).sin();
            *w = lip_omega(z, zdd, 9.81).unwrap();
            *zh = z;
        }
        let k = gains(-2.0, -3.0);
        let b = bos();
        let s = MoaSettings::default();
        let set =
            planar_lip_moa::<512, 128>(&omegas, w_tail, DT, &k, &b, Discretization::Euler, &s)
                .unwrap();
        let invariant =
            planar_lip_moa::<512, 128>(&[], w_tail, DT, &k, &b, Discretization::Euler, &s).unwrap();
        assert!(set.iterations() >= 80);
        assert_ne!(set.rows(), invariant.rows());
        let sim = |x0: Vector4<f64>| {
            let mut x = x0;
            let mut worst = f64::NEG_INFINITY;
            for step in 0..3000 {
                let u = -(k * x);
                worst = worst.max(-b.signed_distance(&Vector2::new(u[0], u[1])));
                let w = omegas.get(step).copied().unwrap_or(w_tail);
                x = planar_lip_closed_loop(w, DT, &k, Discretization::Euler).unwrap() * x;
            }
            worst
        };
        let mut rng = Xoshiro256PlusPlus::seed_from_u64(99);
        let mut next = || uniform(&mut rng);
        for _ in 0..50 {
            let d = Vector4::new(next(), 5.0 * next(), next(), 5.0 * next());
            let t = set.ray_extent(&d).unwrap();
            assert!(sim(d * t) <= 1e-12);
            assert!(sim(d * t * 1.01) > 0.0);
        }
    }

    #[test]
    fn one_axis_set_is_the_x_factor_of_the_planar_set() {
        // A rectangular BoS decouples the axes: the planar O_inf is the
        // product of the per-axis sets, so the rows of the planar set that
        // involve x only are the rows of the one-axis set.
        let (planar, _, k) = build(-2.0, -3.0).unwrap();
        let kx = RowVector2::new(k[(0, 0)], k[(0, 1)]);
        let x = Interval::new(-0.040, 0.058).unwrap();
        let one = lip_moa::<512, 0>(
            &[],
            omega(),
            DT,
            &kx,
            &x,
            Discretization::Euler,
            &MoaSettings::default(),
        )
        .unwrap();
        let mut planar_x: std::vec::Vec<(f64, f64, f64)> = planar
            .rows()
            .iter()
            .zip(planar.offsets())
            .filter(|(r, _)| r[2] == 0.0 && r[3] == 0.0)
            .map(|(r, &a)| (r[0], r[1], a))
            .collect();
        let mut one_rows: std::vec::Vec<(f64, f64, f64)> = one
            .rows()
            .iter()
            .zip(one.offsets())
            .map(|(r, &a)| (r[0], r[1], a))
            .collect();
        let key = |a: &(f64, f64, f64), b: &(f64, f64, f64)| a.partial_cmp(b).unwrap();
        planar_x.sort_by(key);
        one_rows.sort_by(key);
        assert_eq!(one_rows.len(), planar_x.len());
        assert!(one.len() < planar.len());
        for (a, b) in one_rows.iter().zip(&planar_x) {
            assert!((a.0 - b.0).abs() < 1e-12 && (a.1 - b.1).abs() < 1e-12 && a.2 == b.2);
        }
    }

    #[test]
    fn with_capacity_keeps_the_set_and_reports_too_small() {
        let (set, _, _) = build(-2.0, -3.0).unwrap();
        let small = set.with_capacity::<72>().unwrap();
        assert_eq!(small.rows(), set.rows());
        assert_eq!(small.offsets(), set.offsets());
        assert_eq!(small.row_steps(), set.row_steps());
        assert_eq!(small.iterations(), set.iterations());
        assert_eq!(
            set.with_capacity::<71>().unwrap_err(),
            Error::CapacityExceeded {
                name: "MOA set rows",
                capacity: 71
            }
        );
    }

    proptest! {
        #[test]
        fn membership_never_panics(x in prop::array::uniform4(prop::num::f64::ANY)) {
            let (set, _, _) = build(-1.0, -2.0).unwrap();
            let x = Vector4::from(x);
            let m = set.margin(&x);
            if x.iter().all(|v| v.is_finite()) {
                match m {
                    Ok(m) => {
                        prop_assert!(!m.is_nan());
                        prop_assert_eq!(set.contains(&x).unwrap(), m >= 0.0);
                    }
                    // Only an overflowing product may fail.
                    Err(e) => prop_assert_eq!(e, Error::NonFinite { name: "S x (overflow)" }),
                }
            } else {
                prop_assert!(m.is_err());
                prop_assert!(set.contains(&x).is_err());
            }
            let _ = set.ray_extent(&x);
        }
    }
}
