//! Conic backend of the contact-wrench problem (feature `conic`): clarabel
//! 0.11 with exact second-order friction cones (3.9), as advocated in 5.14.2
//! (SOCP).
//!
//! The variables are the contact wrenches in their contact frames, `x_k =
//! T_k^T F_k` (`T_k = diag(R_k, R_k)`; the solution is rotated back): the
//! cost block, the cone and the torsion, BoS and minimum-force rows are then
//! sparse whatever the rotations, and the rotations only enter the 6 F_SD
//! rows (`C_k T_k`). Each contact's cone `mu f_n >= ||f_t||` is one
//! `SecondOrderConeT(3)` on `s = (mu f_n, f_x, f_y)`; torsion, BoS and the
//! minimum normal force are nonnegative-cone rows (an inactive slot: `f_n <=
//! 0` with a unit cone and `+-m_j <= 0`); F_SD is a zero cone of 6 rows
//! (strict form only). The sparsity pattern is structural (explicit zeros
//! where data may become nonzero), except that the strict form keeps only
//! the structural entries that have been nonzero so far (exact zeros of
//! flat feet stay out; the pattern grows, with one rebuild, when an entry
//! is first nonzero: a foot first tilting, a slot first activated), so
//! every other problem -- new poses, weights, BoS, contact switches -- is an
//! `update_P/q/A/b` (of what changed) on the existing solver (presolve off,
//! zeros kept). Setup allocates;
//! re-solves reuse clarabel's buffers.
//!
//! Settings (measured on the two-foot problem: 39 us with clarabel's
//! defaults, 22 us so): `verbose = false`, tolerances `1e-6`,
//! equilibration and iterative refinement off. The objective is scaled
//! for clarabel's initial point (see `objective_scale`): 6.7 -> 4.1
//! interior-point iterations on the two-foot sequence. [`ConicSettings`]
//! exposes the settings.
//!
//! With `exact_cone = false` the same backend solves the linearized problem
//! of the dense backend (inscribed pyramid): the two must agree.

// Indexing below runs over the 6 wrench components and 3x3 rotations
// (nalgebra fixed-size `[(i, j)]` with i, j < 6), never over caller data;
// the dense scratch vectors are accessed with `get`.

use std::vec;
use std::vec::Vec;

use clarabel::algebra::CscMatrix;
use clarabel::solver::{
    DefaultSettings, DefaultSettingsBuilder, DefaultSolver, IPSolver, SolverStatus, SupportedConeT,
};
use nalgebra::Matrix6;

use super::wrench::{
    Relaxation, WrenchBackend, WrenchProblem, WrenchSettings, WrenchSolution, WrenchStatus,
    body_error, contact_cost_block, map_blocks,
};
use crate::contact::Wrench;
use crate::{Error, Result};

/// Settings of the clarabel backend.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ConicSettings {
    /// Exact second-order friction cones (true) or the inscribed pyramid of
    /// [`WrenchSettings::facets`] (false, for comparison with the dense
    /// backend); `Default`: true.
    pub exact_cone: bool,
    /// clarabel's `tol_gap_abs`, `tol_gap_rel`, `tol_feas`; `Default`: 1e-6.
    pub tolerance: f64,
    /// clarabel's `max_iter`; `Default`: 200 (clarabel's own default; 50 hit the limit on about one random two-foot problem in a few hundred).
    pub max_iterations: u32,
    /// Ruiz equilibration (computed at the first solve and reused by every
    /// update, a clarabel property); `Default`: false.
    pub equilibrate: bool,
    /// Iterative refinement of the KKT solves; `Default`: false.
    pub iterative_refinement: bool,
    /// Nonnegative rows reserved per contact slot (torsion, BoS edges,
    /// minimum force; plus the pyramid when `exact_cone` is false; an
    /// inactive slot needs 7); `Default`: 7 (4-vertex BoS).
    pub rows_per_contact: usize,
}

impl Default for ConicSettings {
    fn default() -> Self {
        Self {
            exact_cone: true,
            tolerance: 1e-6,
            max_iterations: 200,
            equilibrate: false,
            iterative_refinement: false,
            rows_per_contact: 7,
        }
    }
}

/// Column-major dense pattern with explicit zeros, mapped to CSC.
struct Pattern {
    m: usize,
    n: usize,
    mask: Vec<bool>,
}

impl Pattern {
    fn csc(&self, dense: &[f64]) -> CscMatrix<f64> {
        let mut colptr = Vec::with_capacity(self.n + 1);
        let mut rowval = Vec::new();
        let mut nzval = Vec::new();
        colptr.push(0);
        for j in 0..self.n {
            for i in 0..self.m {
                if self.mask.get(j * self.m + i).copied().unwrap_or(false) {
                    rowval.push(i);
                    nzval.push(dense.get(j * self.m + i).copied().unwrap_or(0.0));
                }
            }
            colptr.push(rowval.len());
        }
        CscMatrix::new(self.m, self.n, colptr, rowval, nzval)
    }

    fn values_into(&self, dense: &[f64], out: &mut Vec<f64>) {
        out.clear();
        for (idx, (&on, &v)) in self.mask.iter().zip(dense.iter()).enumerate() {
            let _ = idx;
            if on {
                out.push(v);
            }
        }
    }
}

struct Instance {
    solver: DefaultSolver<f64>,
    /// The patterns the solver was built with (structural entries that have
    /// been nonzero; all structural entries for the relaxed form).
    p_pat: Pattern,
    a_pat: Pattern,
    /// The structural patterns (every entry the data can make nonzero).
    p_struct: Vec<bool>,
    a_struct: Vec<bool>,
    /// Whether the patterns follow the data (strict form).
    adaptive: bool,
    /// The values of `P`, `A` (pattern order) and `q` the solver holds.
    sent_p: Vec<f64>,
    sent_a: Vec<f64>,
    sent_q: Vec<f64>,
}

/// Whether `dense` (or `forced`) needs an entry of the structural pattern
/// `full` that `cur` lacks.
fn grows(cur: &[bool], full: &[bool], dense: &[f64], forced: impl Fn(usize) -> bool) -> bool {
    cur.iter()
        .zip(full)
        .zip(dense)
        .enumerate()
        .any(|(idx, ((&c, &f), &v))| f && !c && (v != 0.0 || forced(idx)))
}

/// The clarabel backend for `NC` contact slots (`6 NC` variables).
pub struct ConicWrenchQp<const NC: usize> {
    settings: WrenchSettings,
    conic: ConicSettings,
    strict: Option<Instance>,
    relaxed: Option<Instance>,
    // Dense scratch (column-major), allocated once.
    p_dense: Vec<f64>,
    a_dense: Vec<f64>,
    b: Vec<f64>,
    q: Vec<f64>,
    vals: Vec<f64>,
    /// The last solution and `b - A x` (reused: no allocation per solve).
    xs: Vec<f64>,
    slack: Vec<f64>,
}

impl<const NC: usize> core::fmt::Debug for ConicWrenchQp<NC> {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.debug_struct("ConicWrenchQp")
            .field("settings", &self.settings)
            .field("conic", &self.conic)
            .finish_non_exhaustive()
    }
}

impl<const NC: usize> ConicWrenchQp<NC> {
    /// Creates the backend (the clarabel solvers are built by the first
    /// solve of each form and updated afterwards). Errors: invalid settings.
    pub fn new(settings: WrenchSettings, conic: ConicSettings) -> Result<Self> {
        settings.validate()?;
        crate::error::positive("conic.tolerance", conic.tolerance)?;
        if conic.max_iterations == 0 || conic.rows_per_contact < 7 || NC == 0 {
            return Err(Error::InvalidSetting {
                name: "conic settings",
                reason: "max_iterations > 0, rows_per_contact >= 7, NC > 0",
            });
        }
        Ok(Self {
            settings,
            conic,
            strict: None,
            relaxed: None,
            p_dense: Vec::new(),
            a_dense: Vec::new(),
            b: Vec::new(),
            q: Vec::new(),
            vals: Vec::new(),
            xs: Vec::new(),
            slack: Vec::new(),
        })
    }

    fn n(&self) -> usize {
        6 * NC
    }

    fn n_soc(&self) -> usize {
        if self.conic.exact_cone { 3 * NC } else { 0 }
    }

    fn n_rows(&self, strict: bool) -> usize {
        (if strict { 6 } else { 0 }) + NC * self.conic.rows_per_contact + self.n_soc()
    }

    fn clarabel_settings(conic: &ConicSettings) -> DefaultSettings<f64> {
        let t = conic.tolerance;
        let mut s = DefaultSettingsBuilder::default()
            .verbose(false)
            .presolve_enable(false)
            .input_sparse_dropzeros(false)
            .max_iter(conic.max_iterations)
            .tol_gap_abs(t)
            .tol_gap_rel(t)
            .tol_feas(t)
            .equilibrate_enable(conic.equilibrate)
            .iterative_refinement_enable(conic.iterative_refinement)
            // Step to 99.9% of the distance to the cone boundary (clarabel:
            // 99%): with the scaled objective 4.07 -> 3.48 iterations on the
            // realistic sequence (stress 7.94 -> 6.86), the solutions closer
            // to a 1e-10 reference (3.2e-4 -> 1.4e-4 N), the same statuses;
            // 0.9999 changed a few statuses of the stress sequence.
            .max_step_fraction(0.999)
            .build()
            .unwrap_or_default();
        s.verbose = false;
        s
    }

    /// The factor clarabel's objective is multiplied by (its solution is
    /// unchanged; the objective value is divided back). clarabel's initial
    /// point solves `[P A^T; A -I] [x; z] = [-q; b]`, i.e. it weighs the
    /// objective against the unit-weighted constraint residuals: with the
    /// default force weight 1e-3/N^2 the forces' curvature is negligible
    /// there and the start is poorly centred. Measured on the two-foot
    /// sequences: the strict form needs 4.1 instead of 6.7 iterations at
    /// the same tolerance with `0.1 / min(force_weight)` (100 by default;
    /// 30-100 were best, 1000 hit the iteration limit near active BoS
    /// rows), the relaxed form (dominated by `W_SD`) 12.6 instead of 14.5
    /// with `100 / max(sd_weight)` (0.1 by default).
    fn objective_scale(&self, strict: bool) -> f64 {
        if strict {
            let w = self.settings.force_weight.min();
            if w > 0.0 { 0.1 / w } else { 1.0 }
        } else {
            let w = self.settings.sd_weight.max();
            if w > 0.0 { 100.0 / w } else { 1.0 }
        }
    }

    /// Fills the dense `P` (upper triangle), `q`, `A`, `b` of one form,
    /// column-major, on the local variables `x_k = T_k^T F_k`, and returns
    /// the contact-map blocks.
    #[allow(clippy::indexing_slicing)] // indices bounded by `NC`, the 6 components and the row counts fixed at setup
    fn assemble(&mut self, p: &WrenchProblem<NC>, strict: bool) -> Result<[Matrix6<f64>; NC]> {
        let n = self.n();
        let m = self.n_rows(strict);
        let maps = map_blocks(p);
        // The contact-map blocks on the local variables, `C_k T_k`.
        let mut local_maps = maps;
        for (k, lm) in local_maps.iter_mut().enumerate() {
            if let (true, Some(c)) = (p.contacts.is_active(k), p.contacts.get(k)) {
                let mut t = Matrix6::zeros();
                t.fixed_view_mut::<3, 3>(0, 0).copy_from(&c.rotation);
                t.fixed_view_mut::<3, 3>(3, 3).copy_from(&c.rotation);
                *lm *= t;
            }
        }
        self.p_dense.clear();
        self.p_dense.resize(n * n, 0.0);
        self.q.clear();
        self.q.resize(n, 0.0);
        self.a_dense.clear();
        self.a_dense.resize(m * n, 0.0);
        self.b.clear();
        self.b.resize(m, 0.0);
        // P = 2 blockdiag(Q_k) (+ 2 C^T W C relaxed), q = -2 C^T W F_ref;
        // `Q_k` in the contact frame does not depend on the rotation.
        let eye = nalgebra::Matrix3::identity();
        for k in 0..NC {
            let cop = p.cop_reference.get(k).copied().unwrap_or_default();
            let qk = contact_cost_block(&self.settings, &eye, &cop) * 2.0;
            for i in 0..6 {
                for j in 0..6 {
                    add(&mut self.p_dense, n, 6 * k + i, 6 * k + j, qk[(i, j)]);
                }
            }
        }
        if !strict {
            let w = Matrix6::from_diagonal(&self.settings.sd_weight) * 2.0;
            for (a, ma) in local_maps.iter().enumerate() {
                let cw = ma.transpose() * w;
                let ga = -(cw * p.body_wrench);
                for i in 0..6 {
                    if let Some(v) = self.q.get_mut(6 * a + i) {
                        *v = ga[i];
                    }
                }
                for (b, mb) in local_maps.iter().enumerate() {
                    let blk = cw * mb;
                    for i in 0..6 {
                        for j in 0..6 {
                            add(&mut self.p_dense, n, 6 * a + i, 6 * b + j, blk[(i, j)]);
                        }
                    }
                }
            }
        }
        let scale = self.objective_scale(strict);
        self.p_dense.iter_mut().for_each(|v| *v *= scale);
        self.q.iter_mut().for_each(|v| *v *= scale);
        // Keep the upper triangle only.
        for j in 0..n {
            for i in (j + 1)..n {
                if let Some(v) = self.p_dense.get_mut(j * n + i) {
                    *v = 0.0;
                }
            }
        }
        let mut row0 = 0;
        if strict {
            for (k, x) in local_maps.iter().enumerate() {
                for i in 0..6 {
                    for j in 0..6 {
                        // A x + s = b with s in the zero cone: A = C T, b = F_ref.
                        add(&mut self.a_dense, m, i, 6 * k + j, x[(i, j)]);
                    }
                }
            }
            for i in 0..6 {
                if let Some(v) = self.b.get_mut(i) {
                    *v = p.body_wrench[i];
                }
            }
            row0 = 6;
        }
        let rpc = self.conic.rows_per_contact;
        let pyramid = if self.conic.exact_cone {
            0
        } else {
            self.settings.facets
        };
        for k in 0..NC {
            let contact = match (p.contacts.is_active(k), p.contacts.get(k)) {
                (true, Some(c)) => Some(c),
                _ => None,
            };
            let a_dense = &mut self.a_dense;
            let bvec = &mut self.b;
            slot_rows(contact, pyramid, rpc, |r, a, b| {
                let row = row0 + k * rpc + r;
                for j in 0..6 {
                    set(a_dense, m, row, 6 * k + j, a[j]);
                }
                if let Some(v) = bvec.get_mut(row) {
                    *v = b;
                }
            })?;
        }
        if self.conic.exact_cone {
            let base = row0 + NC * rpc;
            for k in 0..NC {
                let r = base + 3 * k;
                // s = b - A x = (mu f_n, f_x, f_y) (local); an inactive slot
                // uses mu = 1 with its row `f_n <= 0`: the wrench is zero.
                let mu = match (p.contacts.is_active(k), p.contacts.get(k)) {
                    (true, Some(c)) => c.mu,
                    _ => 1.0,
                };
                set(&mut self.a_dense, m, r, 6 * k + 2, -mu);
                set(&mut self.a_dense, m, r + 1, 6 * k, -1.0);
                set(&mut self.a_dense, m, r + 2, 6 * k + 1, -1.0);
            }
        }
        Ok(maps)
    }

    fn patterns(&self, strict: bool) -> (Pattern, Pattern) {
        let n = self.n();
        let m = self.n_rows(strict);
        let mut pm = vec![false; n * n];
        for j in 0..n {
            for i in 0..=j {
                if let Some(v) = pm.get_mut(j * n + i) {
                    // Relaxed P is dense; strict P is block diagonal with the
                    // structure of the local `Q_k`: diagonal plus the CoP
                    // coupling of `f_n` with `m_x`, `m_y`.
                    *v = !strict
                        || (i / 6 == j / 6
                            && (i == j || (i % 6 == 2 && (j % 6 == 3 || j % 6 == 4))));
                }
            }
        }
        let mut am = vec![false; m * n];
        let row0 = if strict { 6 } else { 0 };
        let rpc = self.conic.rows_per_contact;
        let pyramid = if self.conic.exact_cone {
            0
        } else {
            self.settings.facets
        };
        for j in 0..n {
            let k = j / 6;
            let c = j % 6;
            for i in 0..m {
                let on = if i < row0 {
                    // F_SD rows on the local variables: `[R 0; [r]x R R]`
                    // (dense 3x3 blocks for arbitrary rotations).
                    i >= 3 || c < 3
                } else if i < row0 + NC * rpc {
                    (i - row0) / rpc == k && slot_pattern((i - row0) % rpc, pyramid, c)
                } else {
                    // Cone rows (mu f_n, f_x, f_y).
                    let s = i - row0 - NC * rpc;
                    s / 3 == k && [2, 0, 1].get(s % 3) == Some(&c)
                };
                if let Some(v) = am.get_mut(j * m + i) {
                    *v = on;
                }
            }
        }
        (Pattern { m: n, n, mask: pm }, Pattern { m, n, mask: am })
    }

    fn cones(&self, strict: bool) -> Vec<SupportedConeT<f64>> {
        let mut c = Vec::new();
        if strict {
            c.push(SupportedConeT::ZeroConeT(6));
        }
        c.push(SupportedConeT::NonnegativeConeT(
            NC * self.conic.rows_per_contact,
        ));
        if self.conic.exact_cone {
            for _ in 0..NC {
                c.push(SupportedConeT::SecondOrderConeT(3));
            }
        }
        c
    }

    /// Builds (first call, or when the strict data needs an entry outside
    /// the pattern the solver was built with) or updates the clarabel
    /// instance of one form and solves it. The solution is left in
    /// `self.xs`; the objective value is unscaled.
    ///
    /// The strict form's patterns follow the data: an entry of the
    /// structural pattern is kept only once it has been nonzero (for flat
    /// feet, `R_k = I`, two thirds of the F_SD entries and the BoS rows'
    /// zero normal components are exact zeros that would otherwise cost
    /// factorization work in every iteration: 23.0 -> 20.4 us in a probe).
    /// The entries of `[d]x R_k` (F_SD moment rows, force columns) are kept
    /// whenever the rotation makes them structurally nonzero, so a moving
    /// reference point never changes the pattern. A pattern grows
    /// monotonically, so a rebuild (setup, allocating) happens at most once
    /// per new entry, e.g. when a foot first tilts.
    fn run(&mut self, strict: bool) -> Result<(SolverStatus, f64, usize)> {
        let m = self.n_rows(strict);
        let a_dense = &self.a_dense;
        // F_SD moment rows i in 3..6, force column c of slot k: `([d]x
        // R)_{i-3, c}` is structurally nonzero iff some `R_{l c}`, l != i-3,
        // is (rows 0..3 of the F_SD block hold `R`).
        let forced = |idx: usize| {
            let (j, i) = (idx / m, idx % m);
            strict
                && (3..6).contains(&i)
                && j % 6 < 3
                && (0..3).any(|l| l + 3 != i && a_dense.get(j * m + l).is_some_and(|v| *v != 0.0))
        };
        let slot = if strict { &self.strict } else { &self.relaxed };
        let build = match slot {
            None => true,
            Some(inst) => {
                inst.adaptive
                    && (grows(&inst.p_pat.mask, &inst.p_struct, &self.p_dense, |_| false)
                        || grows(&inst.a_pat.mask, &inst.a_struct, &self.a_dense, forced))
            }
        };
        if build {
            let (mut pp, mut ap) = self.patterns(strict);
            let (p_struct, a_struct) = (pp.mask.clone(), ap.mask.clone());
            if strict {
                // Structural entries already in the pattern or needed now.
                let old = self.strict.as_ref();
                let had = |mask: Option<&Vec<bool>>, idx: usize| {
                    mask.and_then(|c| c.get(idx)).copied().unwrap_or(false)
                };
                for (idx, on) in pp.mask.iter_mut().enumerate() {
                    *on = *on
                        && (had(old.map(|i| &i.p_pat.mask), idx)
                            || self.p_dense.get(idx).is_some_and(|v| *v != 0.0));
                }
                for (idx, on) in ap.mask.iter_mut().enumerate() {
                    *on = *on
                        && (had(old.map(|i| &i.a_pat.mask), idx)
                            || self.a_dense.get(idx).is_some_and(|v| *v != 0.0)
                            || forced(idx));
                }
            }
            let pm = pp.csc(&self.p_dense);
            let am = ap.csc(&self.a_dense);
            let (sent_p, sent_a) = (pm.nzval.clone(), am.nzval.clone());
            let solver = DefaultSolver::new(
                &pm,
                &self.q,
                &am,
                &self.b,
                &self.cones(strict),
                Self::clarabel_settings(&self.conic),
            )
            .map_err(|_| Error::InvalidSetting {
                name: "clarabel setup",
                reason: "solver rejected the problem data",
            })?;
            let inst = Instance {
                solver,
                p_pat: pp,
                a_pat: ap,
                p_struct,
                a_struct,
                adaptive: strict,
                sent_p,
                sent_a,
                sent_q: self.q.clone(),
            };
            if strict {
                self.strict = Some(inst);
            } else {
                self.relaxed = Some(inst);
            }
        } else {
            let inst = if strict {
                self.strict.as_mut()
            } else {
                self.relaxed.as_mut()
            };
            if let Some(inst) = inst {
                let upd = |_| Error::InvalidSetting {
                    name: "clarabel update",
                    reason: "sparsity pattern changed",
                };
                // Only what changed (in the strict form `P` and `q` stay
                // while the weights and CoP references do).
                inst.p_pat.values_into(&self.p_dense, &mut self.vals);
                if self.vals != inst.sent_p {
                    inst.solver.update_P(&self.vals).map_err(upd)?;
                    inst.sent_p.clone_from(&self.vals);
                }
                inst.a_pat.values_into(&self.a_dense, &mut self.vals);
                if self.vals != inst.sent_a {
                    inst.solver.update_A(&self.vals).map_err(upd)?;
                    inst.sent_a.clone_from(&self.vals);
                }
                if self.q != inst.sent_q {
                    inst.solver.update_q(&self.q).map_err(upd)?;
                    inst.sent_q.clone_from(&self.q);
                }
                inst.solver.update_b(&self.b).map_err(upd)?;
            }
        }
        let scale = self.objective_scale(strict);
        let inst = if strict {
            self.strict.as_mut()
        } else {
            self.relaxed.as_mut()
        };
        let Some(inst) = inst else {
            return Err(Error::InvalidSetting {
                name: "clarabel",
                reason: "no solver instance",
            });
        };
        inst.solver.solve();
        let first = inst.solver.solution.iterations as usize;
        // AlmostSolved is clarabel's name for a run that stopped (iteration
        // limit, insufficient progress) within its reduced tolerances (5e-5):
        // a stall too.
        let stalled = matches!(
            inst.solver.solution.status,
            SolverStatus::MaxIterations
                | SolverStatus::InsufficientProgress
                | SolverStatus::NumericalError
                | SolverStatus::AlmostSolved
        );
        if stalled {
            // Rarely (about 1 random two-foot problem in 7000) the
            // homogeneous embedding stalls with the gap stuck near 1e-3
            // (tau/kappa not converging) at the 0.999 step fraction; the same
            // data with clarabel's default 0.99 converges. Retry once so, and
            // report the iterations of both attempts.
            let normal = Self::clarabel_settings(&self.conic);
            let mut cautious = normal.clone();
            cautious.max_step_fraction = 0.99;
            let bad = |_| Error::InvalidSetting {
                name: "clarabel settings",
                reason: "rejected the retry settings",
            };
            inst.solver.update_settings(cautious).map_err(bad)?;
            inst.solver.solve();
            inst.solver.update_settings(normal).map_err(bad)?;
        }
        let sol = &inst.solver.solution;
        self.xs.clear();
        self.xs.extend_from_slice(&sol.x);
        let iterations = sol.iterations as usize + if stalled { first } else { 0 };
        Ok((sol.status, sol.obj_val / scale, iterations))
    }

    /// Largest violation of the assembled rows at `x` (zero cone: `|.|`,
    /// nonnegative: `max(A x - b, 0)`, SOC: `max(||s_t|| - s_0, 0)`).
    fn violation(&mut self, strict: bool) -> f64 {
        let n = self.n();
        let m = self.n_rows(strict);
        // s = b - A x
        self.slack.clear();
        self.slack.extend_from_slice(&self.b);
        self.slack.resize(m, 0.0);
        for (j, xj) in self.xs.iter().enumerate().take(n) {
            for (i, si) in self.slack.iter_mut().enumerate() {
                *si -= self.a_dense.get(j * m + i).copied().unwrap_or(0.0) * xj;
            }
        }
        let s = &self.slack;
        let row0 = if strict { 6 } else { 0 };
        let nn = NC * self.conic.rows_per_contact;
        let mut v: f64 = 0.0;
        for (i, si) in s.iter().enumerate() {
            if i < row0 {
                v = v.max(si.abs());
            } else if i < row0 + nn {
                v = v.max(-si);
            }
        }
        for c in s.get(row0 + nn..).unwrap_or(&[]).chunks(3) {
            if let [s0, s1, s2] = c {
                v = v.max(crate::math::float::hypot(*s1, *s2) - s0);
            }
        }
        v
    }
}

fn add(d: &mut [f64], m: usize, i: usize, j: usize, v: f64) {
    if let Some(x) = d.get_mut(j * m + i) {
        *x += v;
    }
}

fn set(d: &mut [f64], m: usize, i: usize, j: usize, v: f64) {
    if let Some(x) = d.get_mut(j * m + i) {
        *x = v;
    }
}

/// Structural pattern of row `r` of a slot (local wrench component `c`):
/// pyramid rows `(f_x, f_y, f_n)`, then the minimum-force row `(f_n)`, two
/// torsion rows `(f_n, m_z)` and the BoS rows `(f_n, m_x, m_y)`.
fn slot_pattern(r: usize, pyramid: usize, c: usize) -> bool {
    if r < pyramid {
        c < 3
    } else if r == pyramid {
        c == 2
    } else if r <= pyramid + 2 {
        c == 2 || c == 5
    } else {
        (2..5).contains(&c)
    }
}

/// The `rpc` nonnegative rows `a^T x <= b` of one slot on its local wrench
/// `x` (contact frame, moment about the contact origin), at the positions of
/// [`slot_pattern`]: the inscribed pyramid (`pyramid` facets, 0 with exact
/// cones), `-f_n <= -f_min`, the torsion rows (3.11) and the BoS rows (4.32)
/// of [`crate::contact::Contact::linear_constraints`] (a point contact:
/// `+-m_z <= 0` and `+-m_x, +-m_y <= 0` there); padded with `0 <= 1`. An
/// inactive slot (`None`): `f_n <= 0` with a unit pyramid or cone, and
/// `+-m_j <= 0`, so its wrench is zero.
#[allow(clippy::indexing_slicing)] // indices bounded by `NC`, the 6 components and the row counts fixed at setup
fn slot_rows(
    contact: Option<&crate::contact::Contact>,
    pyramid: usize,
    rpc: usize,
    mut put: impl FnMut(usize, &Wrench, f64),
) -> Result<()> {
    use crate::contact::ContactShape;
    let mu = contact.map_or(1.0, |c| c.mu);
    if pyramid > 0 {
        let half = core::f64::consts::PI / pyramid as f64;
        let mu_in = mu * crate::math::float::cos(half);
        for i in 0..pyramid {
            let a = (2.0 * i as f64 + 1.0) * half;
            put(
                i,
                &Wrench::new(
                    crate::math::float::cos(a),
                    crate::math::float::sin(a),
                    -mu_in,
                    0.0,
                    0.0,
                    0.0,
                ),
                0.0,
            );
        }
    }
    let unit = |j: usize, sign: f64| {
        let mut e = Wrench::zeros();
        e[j] = sign;
        e
    };
    let mut used = pyramid + 3;
    match contact {
        Some(c) => {
            put(pyramid, &unit(2, -1.0), -c.min_normal_force);
            match &c.shape {
                ContactShape::Plane(bos) => {
                    let g = c.gamma;
                    put(pyramid + 1, &Wrench::new(0.0, 0.0, -g, 0.0, 0.0, 1.0), 0.0);
                    put(pyramid + 2, &Wrench::new(0.0, 0.0, -g, 0.0, 0.0, -1.0), 0.0);
                    for (nrm, off) in bos.half_planes() {
                        if used >= rpc {
                            return Err(Error::CapacityExceeded {
                                name: "wrench QP rows per contact",
                                capacity: rpc,
                            });
                        }
                        // B (px, py) <= c f_n with px = -m_y/f_n, py = m_x/f_n.
                        put(used, &Wrench::new(0.0, 0.0, -off, nrm.y, -nrm.x, 0.0), 0.0);
                        used += 1;
                    }
                }
                ContactShape::Point => {
                    put(pyramid + 1, &unit(5, 1.0), 0.0);
                    put(pyramid + 2, &unit(5, -1.0), 0.0);
                    used = zero_moment_rows(&mut put, used, rpc)?;
                }
            }
        }
        None => {
            put(pyramid, &unit(2, 1.0), 0.0);
            put(pyramid + 1, &unit(5, 1.0), 0.0);
            put(pyramid + 2, &unit(5, -1.0), 0.0);
            used = zero_moment_rows(&mut put, used, rpc)?;
        }
    }
    for r in used..rpc {
        put(r, &Wrench::zeros(), 1.0);
    }
    Ok(())
}

/// Rows `+-m_x <= 0`, `+-m_y <= 0` from slot row `used`; returns the next.
#[allow(clippy::indexing_slicing)] // indices bounded by `NC`, the 6 components and the row counts fixed at setup
fn zero_moment_rows(
    put: &mut impl FnMut(usize, &Wrench, f64),
    used: usize,
    rpc: usize,
) -> Result<usize> {
    if used + 4 > rpc {
        return Err(Error::CapacityExceeded {
            name: "wrench QP rows per contact",
            capacity: rpc,
        });
    }
    for (i, (j, sign)) in [(3, 1.0), (3, -1.0), (4, 1.0), (4, -1.0)]
        .iter()
        .enumerate()
    {
        let mut e = Wrench::zeros();
        e[*j] = *sign;
        put(used + i, &e, 0.0);
    }
    Ok(used + 4)
}

fn map_status(s: SolverStatus) -> Option<WrenchStatus> {
    match s {
        SolverStatus::Solved | SolverStatus::AlmostSolved => None,
        SolverStatus::PrimalInfeasible | SolverStatus::AlmostPrimalInfeasible => {
            Some(WrenchStatus::Infeasible)
        }
        SolverStatus::MaxIterations | SolverStatus::MaxTime => Some(WrenchStatus::IterationLimit),
        _ => Some(WrenchStatus::NumericalFailure),
    }
}

impl<const NC: usize> WrenchBackend<NC> for ConicWrenchQp<NC> {
    fn solve(&mut self, p: &WrenchProblem<NC>) -> Result<WrenchSolution<NC>> {
        crate::error::finite_vec("body_wrench", &p.body_wrench)?;
        crate::error::finite_vec("reference_point", &p.reference_point)?;
        for c in &p.cop_reference {
            crate::error::finite_vec("cop_reference", c)?;
        }
        let mut out = WrenchSolution::unsolved(&p.body_wrench);
        if self.settings.relaxation != Relaxation::Always {
            match self.attempt(p, true, &mut out)? {
                None => return Ok(out),
                Some(WrenchStatus::Infeasible)
                    if self.settings.relaxation == Relaxation::OnInfeasible => {}
                Some(s) => {
                    out.status = s;
                    return Ok(out);
                }
            }
        }
        if let Some(s) = self.attempt(p, false, &mut out)? {
            out.status = s;
        }
        Ok(out)
    }
}

impl<const NC: usize> ConicWrenchQp<NC> {
    /// Solves the strict (5.180) or the relaxed (5.181) problem, adding its
    /// iterations to `out`; on success fills `out` (status `Solved` or
    /// `Relaxed`) and returns `None`, otherwise the failure status.
    fn attempt(
        &mut self,
        p: &WrenchProblem<NC>,
        strict: bool,
        out: &mut WrenchSolution<NC>,
    ) -> Result<Option<WrenchStatus>> {
        let maps = self.assemble(p, strict)?;
        let (status, obj, it) = self.run(strict)?;
        out.iterations += it;
        if let Some(s) = map_status(status) {
            return Ok(Some(s));
        }
        out.wrenches = unpack(&self.xs, p);
        out.objective = if strict {
            out.status = WrenchStatus::Solved;
            obj
        } else {
            out.status = WrenchStatus::Relaxed;
            // clarabel's objective 1/2 x^T P x + q^T x lacks the constant
            // F_ref^T W_SD F_ref of c_SD (5.181).
            let c: f64 = p
                .body_wrench
                .iter()
                .zip(self.settings.sd_weight.iter())
                .map(|(b, w)| w * b * b)
                .sum();
            obj + c
        };
        out.max_violation = self.violation(strict);
        out.body_wrench_error = body_error(&maps, &out.wrenches, &p.body_wrench);
        Ok(None)
    }
}

/// The world-axes wrenches `F_k = T_k x_k` of the local solution (zero for
/// inactive slots).
#[allow(clippy::indexing_slicing)] // indices bounded by `NC`, the 6 components and the row counts fixed at setup
fn unpack<const NC: usize>(x: &[f64], p: &WrenchProblem<NC>) -> [Wrench; NC] {
    let mut w = [Wrench::zeros(); NC];
    for (k, wk) in w.iter_mut().enumerate() {
        if let (true, Some(c)) = (p.contacts.is_active(k), p.contacts.get(k)) {
            let mut l = Wrench::zeros();
            for i in 0..6 {
                l[i] = x.get(6 * k + i).copied().unwrap_or(0.0);
            }
            *wk = c.to_world(&l);
        }
    }
    w
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Vec3;
    use crate::contact::{Contact, ContactSet};
    use crate::math::ConvexPolygon;
    use crate::optimize::{DenseQpSettings, TwoFootDenseWrenchQp};

    fn problem(fx: f64) -> WrenchProblem<2> {
        let bos = ConvexPolygon::rectangle(-0.040, 0.058, -0.0315, 0.0315).unwrap();
        let mut s = ContactSet::<2>::new();
        for y in [0.1, -0.1] {
            s.insert(
                Contact::plane(
                    Vec3::new(0.0, y, 0.0),
                    nalgebra::Matrix3::identity(),
                    bos,
                    0.5,
                    0.02,
                )
                .unwrap(),
            )
            .unwrap();
        }
        // Reference point on the ground: the lateral force adds no moment, so
        // friction (not the BoS) is the binding constraint.
        WrenchProblem::new(
            s,
            Wrench::new(fx, fx, 200.0, 0.0, 0.0, 0.0),
            Vec3::new(0.0, 0.0, 0.0),
        )
    }

    #[test]
    fn pattern_grows_when_a_foot_tilts_and_the_answer_matches_a_fresh_solver() {
        // Flat feet and a centred CoP reference first (a sparse pattern),
        // then a tilted, yawed foot with an offset CoP reference (entries
        // outside it: the solver is rebuilt with the grown pattern), then
        // flat again (inside the grown pattern: an update).
        let flat = problem(10.0);
        let mut tilted = flat;
        let rot = nalgebra::Rotation3::from_euler_angles(0.05, -0.08, 0.3).into_inner();
        tilted.contacts = {
            let mut s = ContactSet::<2>::new();
            for (k, c) in flat.contacts.iter_active() {
                let mut c = *c;
                if k == 0 {
                    c.rotation = rot;
                }
                s.insert(c).unwrap();
            }
            s
        };
        tilted.cop_reference[1] = crate::Vec2::new(0.01, -0.005);
        let mut c =
            ConicWrenchQp::<2>::new(WrenchSettings::default(), ConicSettings::default()).unwrap();
        for p in [flat, tilted, flat, tilted] {
            let s = c.solve(&p).unwrap();
            let f = ConicWrenchQp::<2>::new(WrenchSettings::default(), ConicSettings::default())
                .unwrap()
                .solve(&p)
                .unwrap();
            assert_eq!(s.status, WrenchStatus::Solved);
            assert!(s.body_wrench_error.amax() < 1e-4);
            assert!((s.objective - f.objective).abs() <= 1e-6 * (1.0 + f.objective.abs()));
            for k in 0..2 {
                assert!((s.wrenches[k] - f.wrenches[k]).amax() < 1e-3);
            }
        }
        // The rotated foot's F_SD entries are now in the pattern.
        let inst = c.strict.as_ref().unwrap();
        let full = inst.a_struct.iter().filter(|x| **x).count();
        let used = inst.a_pat.mask.iter().filter(|x| **x).count();
        assert!(
            used < full,
            "the flat foot's zeros stay out: {used} of {full}"
        );
    }

    #[test]
    fn exact_cone_admits_more_tangential_force_than_the_pyramid() {
        // mu = 0.5, f_n = 200 N: the cone allows 100 N lateral in any
        // direction; the inscribed 4-facet pyramid (edges on the cone along
        // the axes) only 100 cos(pi/4) = 70.7 N along the diagonal.
        let diag = core::f64::consts::FRAC_1_SQRT_2;
        let p = problem(90.0 * diag);
        let mut c =
            ConicWrenchQp::<2>::new(WrenchSettings::default(), ConicSettings::default()).unwrap();
        let s = c.solve(&p).unwrap();
        assert_eq!(s.status, WrenchStatus::Solved);
        assert!(s.body_wrench_error.amax() < 1e-4);
        let mut d =
            TwoFootDenseWrenchQp::new(WrenchSettings::default(), DenseQpSettings::default())
                .unwrap();
        assert_eq!(d.solve(&p).unwrap().status, WrenchStatus::Relaxed);
        // Beyond the cone both relax.
        let s = c.solve(&problem(120.0 * diag)).unwrap();
        assert_eq!(s.status, WrenchStatus::Relaxed);
        for (k, ct) in p.contacts.iter_active() {
            assert!(ct.friction_cone_margin(&s.wrenches[k]) > -1e-4);
        }
    }
}
