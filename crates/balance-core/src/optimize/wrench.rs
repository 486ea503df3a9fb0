//! The iterative contact-wrench optimization of 5.14.3 (the "WD" task of
//! Table 5.3): find the contact wrenches `x = [F_1; ...; F_NC]` that
//!
//! ```text
//! minimize   c_CW + c_CoP                                      (5.180)
//! subject to F_SD:  sum_k C_k F_k = F_C^ref (body wrench, (5.117))
//!            F_FC:  friction cone (3.9) per contact
//!            F_FT:  |m_n| <= gamma f_n (3.11)
//!            F_BoS: CoP in the BoS (4.32), written as B (-m_y, m_x) <= c f_n
//!            f_n >= f_min (unilateral contact with a minimum)
//! ```
//!
//! or, relaxed (5.181), `minimize c_CW + c_CoP + c_SD` without F_SD, with
//! `c_SD = ||sum_k C_k F_k - F_C^ref||^2_{W_SD}`. The relaxed form is both an
//! option ([`Relaxation::Always`]) and the automatic fallback when the strict
//! problem is infeasible ([`Relaxation::OnInfeasible`], the default): the
//! status then says [`WrenchStatus::Relaxed`], so a caller always knows that
//! the body wrench was not reproduced (and by how much:
//! [`WrenchSolution::body_wrench_error`]).
//!
//! Costs (in each contact's frame, `F^l = [R^T f; R^T m]`):
//! - `c_CW = sum_k F_k^l^T W F_k^l`, `W = diag(force_weight, moment_weight)`:
//!   the wrench norm, whose moment part is the ankle torque of (5.177)/(5.178)
//!   for plane contacts whose frame sits at the ankle projection;
//! - `c_CoP = w_p sum_k ||(m^l_x - p^ref_y f^l_n, m^l_y + p^ref_x f^l_n)||^2`:
//!   the CoP-tracking relaxation of (5.179) multiplied by `f_n` so that it
//!   stays quadratic (the CoP `p = (-m_y, m_x)/f_n` is nonlinear); with
//!   `p^ref = 0` (the ankle projection, "the usual, though somewhat
//!   conservative setting") it adds to the ankle-torque weight.
//!
//! Conventions of [`crate::contact`]: contact wrenches are the reactions on
//! the robot, in world-aligned axes with the moment about the contact origin
//! `r_k`; the body wrench is about `reference_point` (the CoM).
//!
//! Two backends share [`WrenchProblem`] and [`WrenchSolution`]:
//! [`DenseWrenchQp`] (allocation-free, `no_std`, friction cones linearized by
//! an inscribed pyramid with [`WrenchSettings::facets`] facets) and, with
//! feature `conic`, `ConicWrenchQp` (exact second-order cones).
//!
//! Inactive contact slots carry a zero wrench (seven rows
//! `F_j <= 0, -sum_j F_j <= 0`), so contact switches only change data, never
//! the problem's size.
// Indices are bounded by NC, NV = 6 NC, NI and the 6 wrench components,
// which `new` checks against each other, never by caller data.
#![allow(clippy::needless_range_loop)]

use nalgebra::{Matrix6, SMatrix, SVector};

use super::dense::{DenseQp, DenseQpSettings, QpProblem, QpStatus};
use crate::contact::{ContactSet, ContactShape, Wrench};
use crate::{Error, Result, Vec2, Vec3};

/// Which problem is solved: strict (5.180), relaxed (5.181), or strict
/// with the relaxed one as fallback.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Relaxation {
    /// Only the strict problem; infeasibility is reported as such.
    Never,
    /// The strict problem, and the relaxed one if it is infeasible.
    OnInfeasible,
    /// Only the relaxed problem (5.181).
    Always,
}

/// Weights and options of the contact-wrench problem.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WrenchSettings {
    /// Weights of the local force components `(f_x, f_y, f_n)` in `c_CW`
    /// (1/N^2), `> 0`; `Default`: `(1, 1, 1) * 1e-3`.
    pub force_weight: Vec3,
    /// Weights of the local moment components (ankle torque) in `c_CW`
    /// (1/(N m)^2), `> 0`; `Default`: `(1, 1, 1)`.
    pub moment_weight: Vec3,
    /// Weight `w_p` of the CoP-tracking term `c_CoP` (1/(N m)^2), `>= 0`;
    /// `Default`: 10.
    pub cop_weight: f64,
    /// Diagonal of `W_SD` of the relaxed form (5.181), on `[f; m]` of the
    /// body wrench (1/N^2, 1/(N m)^2), `> 0`; `Default`: `1e3` each.
    pub sd_weight: Wrench,
    /// Facets of the inscribed friction pyramid (dense backend; the conic
    /// backend with `exact_cone = false` too), `3..=16`; `Default`: 4.
    pub facets: usize,
    /// Strict, relaxed, or strict with fallback; `Default`: `OnInfeasible`.
    pub relaxation: Relaxation,
}

impl Default for WrenchSettings {
    fn default() -> Self {
        Self {
            force_weight: Vec3::new(1e-3, 1e-3, 1e-3),
            moment_weight: Vec3::new(1.0, 1.0, 1.0),
            cop_weight: 10.0,
            sd_weight: Wrench::repeat(1e3),
            facets: 4,
            relaxation: Relaxation::OnInfeasible,
        }
    }
}

impl WrenchSettings {
    /// Checks every field.
    pub fn validate(&self) -> Result<()> {
        for &w in self.force_weight.iter().chain(self.moment_weight.iter()) {
            crate::error::positive("force/moment weight", w)?;
        }
        for &w in self.sd_weight.iter() {
            crate::error::positive("sd_weight", w)?;
        }
        crate::error::nonnegative("cop_weight", self.cop_weight)?;
        if !(3..=crate::contact::MAX_FACETS).contains(&self.facets) {
            return Err(Error::InvalidSetting {
                name: "facets",
                reason: "must be in 3..=16",
            });
        }
        Ok(())
    }
}

/// One contact-wrench problem: contacts, desired body wrench, CoP references.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WrenchProblem<const NC: usize> {
    /// The contacts (pose, BoS, mu, gamma, minimum normal force, active mask).
    pub contacts: ContactSet<NC>,
    /// Desired body wrench `F_C^ref = [f_C; m_C]` (N, N m), world axes, moment
    /// about `reference_point` ((5.117), F_SD).
    pub body_wrench: Wrench,
    /// The point `r_C` (m, world) the body moment is taken about (the CoM).
    pub reference_point: Vec3,
    /// Reference CoP `r_P^ref` of each contact in its own frame (m), (5.179).
    pub cop_reference: [Vec2; NC],
}

impl<const NC: usize> WrenchProblem<NC> {
    /// A problem with CoP references at the contact origins (ankle
    /// projections).
    pub fn new(contacts: ContactSet<NC>, body_wrench: Wrench, reference_point: Vec3) -> Self {
        Self {
            contacts,
            body_wrench,
            reference_point,
            cop_reference: [Vec2::zeros(); NC],
        }
    }

    fn validate(&self) -> Result<()> {
        crate::error::finite_vec("body_wrench", &self.body_wrench)?;
        crate::error::finite_vec("reference_point", &self.reference_point)?;
        for p in &self.cop_reference {
            crate::error::finite_vec("cop_reference", p)?;
        }
        Ok(())
    }
}

/// What a wrench solve achieved.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum WrenchStatus {
    /// The strict problem (5.180) was solved: the wrenches reproduce the body
    /// wrench and satisfy every contact constraint.
    Solved,
    /// The relaxed problem (5.181) was solved (asked for, or because the
    /// strict one is infeasible): every contact constraint holds, the body
    /// wrench is only approximated.
    Relaxed,
    /// No solution (strict infeasible and relaxation not allowed, or the
    /// relaxed problem failed too); the wrenches are zero.
    Infeasible,
    /// The solver's iteration limit was hit; the wrenches are zero.
    IterationLimit,
    /// Numerical failure of the backend; the wrenches are zero.
    NumericalFailure,
}

/// Result of a wrench solve.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WrenchSolution<const NC: usize> {
    /// Contact wrenches (N, N m; world axes, moment about each contact
    /// origin); zero for inactive slots and whenever the status is not
    /// `Solved` or `Relaxed`.
    pub wrenches: [Wrench; NC],
    /// Status.
    pub status: WrenchStatus,
    /// `sum_k C_k F_k - F_C^ref`: zero (to tolerance) when `Solved`.
    pub body_wrench_error: Wrench,
    /// Objective `c_CW + c_CoP` (plus `c_SD` when relaxed) at the solution:
    /// the true value of (5.180)/(5.181), constant term of `c_SD` included
    /// (so never negative), on both backends.
    pub objective: f64,
    /// Largest violation of the backend's constraint rows (N or N m).
    pub max_violation: f64,
    /// Solver iterations (both attempts when a fallback happened).
    pub iterations: usize,
    /// Active inequality rows (dense backend; 0 for conic).
    pub active_inequalities: usize,
}

impl<const NC: usize> WrenchSolution<NC> {
    /// The result before any solve: no wrenches, [`WrenchStatus::Infeasible`],
    /// the whole body wrench as the error.
    pub(crate) fn unsolved(body_wrench: &Wrench) -> Self {
        Self {
            wrenches: [Wrench::zeros(); NC],
            status: WrenchStatus::Infeasible,
            body_wrench_error: -body_wrench,
            objective: f64::NAN,
            max_violation: f64::NAN,
            iterations: 0,
            active_inequalities: 0,
        }
    }
}

/// Common interface of the two backends.
pub trait WrenchBackend<const NC: usize> {
    /// Solves `problem`. Errors: non-finite problem data, more constraint
    /// rows than the backend's capacity. Everything else is a status.
    fn solve(&mut self, problem: &WrenchProblem<NC>) -> Result<WrenchSolution<NC>>;
}

/// The 6x6 block `Q_k` of the cost `F^T Q F` of one contact (world axes):
/// `T (W + w_p (u u^T + v v^T)) T^T`, `T = diag(R, R)`,
/// `u = e_mx - p_y e_fn`, `v = e_my + p_x e_fn` (local).
#[allow(clippy::indexing_slicing)] // indices bounded by `NC`, `NV = 6 NC`, `NI` and the 6 components, checked against each other in `new`
pub fn contact_cost_block(
    settings: &WrenchSettings,
    rotation: &nalgebra::Matrix3<f64>,
    cop_ref: &Vec2,
) -> Matrix6<f64> {
    let mut q = Matrix6::zeros();
    for i in 0..3 {
        q[(i, i)] = settings.force_weight[i];
        q[(i + 3, i + 3)] = settings.moment_weight[i];
    }
    let mut u = Wrench::zeros();
    u[3] = 1.0;
    u[2] = -cop_ref.y;
    let mut v = Wrench::zeros();
    v[4] = 1.0;
    v[2] = cop_ref.x;
    q += (u * u.transpose() + v * v.transpose()) * settings.cop_weight;
    let mut t = Matrix6::zeros();
    t.fixed_view_mut::<3, 3>(0, 0).copy_from(rotation);
    t.fixed_view_mut::<3, 3>(3, 3).copy_from(rotation);
    t * q * t.transpose()
}

/// Contact-map blocks of all slots (zero for inactive ones; moment columns
/// zero for point contacts): [`ContactSet::contact_map`] about `r_C`.
pub(crate) fn map_blocks<const NC: usize>(p: &WrenchProblem<NC>) -> [Matrix6<f64>; NC] {
    p.contacts.contact_map(&p.reference_point)
}

/// The strict Hessian `H = 2 blockdiag(Q_k)` (objective `1/2 x^T H x`).
#[allow(clippy::indexing_slicing)] // indices bounded by `NC`, `NV = 6 NC`, `NI` and the 6 components, checked against each other in `new`
pub(crate) fn strict_hessian<const NC: usize, const NV: usize>(
    s: &WrenchSettings,
    p: &WrenchProblem<NC>,
) -> SMatrix<f64, NV, NV> {
    let mut h = SMatrix::<f64, NV, NV>::zeros();
    for k in 0..NC {
        let rot = p
            .contacts
            .get(k)
            .map(|c| c.rotation)
            .unwrap_or_else(nalgebra::Matrix3::identity);
        let q = contact_cost_block(s, &rot, &p.cop_reference[k]) * 2.0;
        for i in 0..6 {
            for j in 0..6 {
                h[(6 * k + i, 6 * k + j)] = q[(i, j)];
            }
        }
    }
    h
}

/// Writes the linear rows of every slot into `a_in x <= b_in`: for an
/// active contact its [`crate::contact::Contact::linear_constraints`]
/// (pyramid rows skipped when `skip_pyramid`), for an inactive slot the
/// seven rows forcing a zero wrench; the remaining rows are `0 <= 1`.
/// Returns the number of rows used per slot, or a capacity error.
#[allow(clippy::indexing_slicing)] // indices bounded by `NC`, `NV = 6 NC`, `NI` and the 6 components, checked against each other in `new`
pub(crate) fn fill_rows<const NC: usize>(
    s: &WrenchSettings,
    p: &WrenchProblem<NC>,
    skip_pyramid: bool,
    mut put: impl FnMut(usize, usize, &Wrench, f64),
    capacity_per_slot: Option<usize>,
    capacity_total: usize,
) -> Result<()> {
    let mut row = 0usize;
    for k in 0..NC {
        let start = row;
        match (p.contacts.is_active(k), p.contacts.get(k)) {
            (true, Some(c)) => {
                let rows = c.linear_constraints(s.facets)?;
                let skip = if skip_pyramid { s.facets } else { 0 };
                for (a, &b) in rows.rows().iter().zip(rows.offsets()).skip(skip) {
                    if row >= capacity_total {
                        return Err(Error::CapacityExceeded {
                            name: "wrench QP inequality rows",
                            capacity: capacity_total,
                        });
                    }
                    put(row, k, a, b);
                    row += 1;
                }
            }
            _ => {
                for j in 0..7 {
                    if row >= capacity_total {
                        return Err(Error::CapacityExceeded {
                            name: "wrench QP inequality rows",
                            capacity: capacity_total,
                        });
                    }
                    let a = if j < 6 {
                        let mut e = Wrench::zeros();
                        e[j] = 1.0;
                        e
                    } else {
                        -Wrench::repeat(1.0)
                    };
                    put(row, k, &a, 0.0);
                    row += 1;
                }
            }
        }
        if let Some(cap) = capacity_per_slot {
            if row - start > cap {
                return Err(Error::CapacityExceeded {
                    name: "wrench QP rows per contact",
                    capacity: cap,
                });
            }
            // Pad the slot with `0 <= 1`.
            while row - start < cap {
                put(row, k, &Wrench::zeros(), 1.0);
                row += 1;
            }
        }
    }
    while row < capacity_total {
        put(row, 0, &Wrench::zeros(), 1.0);
        row += 1;
    }
    Ok(())
}

#[cfg(feature = "conic")]
pub(crate) fn body_error<const NC: usize>(
    maps: &[Matrix6<f64>; NC],
    wrenches: &[Wrench; NC],
    target: &Wrench,
) -> Wrench {
    let mut sum = -*target;
    for (x, w) in maps.iter().zip(wrenches.iter()) {
        sum += x * w;
    }
    sum
}

/// Dense backend: one [`DenseQp`] with `NC` contact slots, `NV = 6 NC`
/// variables, the 6 equalities of F_SD and `NI` inequality rows (at least the
/// rows of every active contact; an inactive slot needs 7). Allocation-free,
/// `no_std`, warm-started.
///
/// The F_SD rows are written about the world origin, `C^0 x = T(r_C)^-1
/// F_C^ref` with `T(r) = [I 0; -[r]x I]` (the moment about `r_C` is the
/// moment about the origin minus `r_C x f`), so that they depend on the
/// contact positions only: while the contacts stay, every matrix of the QP
/// and its factorization are cached and a tick only changes the right side.
/// The relaxed form (5.181) is the same QP with soft equalities,
/// `c_SD = ||T (C^0 x - b^0)||^2_{W_SD}`, solved by
/// [`DenseQp::solve_soft`] with `P = (2 T^T W_SD T)^-1 = T^-1 (2 W_SD)^-1
/// T^-T` in closed form: the fallback reuses the cache (no second
/// factorization of a Hessian).
#[derive(Debug, Clone)]
pub struct DenseWrenchQp<const NC: usize, const NV: usize, const NI: usize> {
    settings: WrenchSettings,
    qp_solver: DenseQp<NV, 6, NI>,
    h_strict: SMatrix<f64, NV, NV>,
    strict_ready: bool,
    qp: QpProblem<NV, 6, NI>,
    /// The problem whose rows and Hessian are in `qp`, `h_strict` and the
    /// solver's cache (`None`: rebuild at the next solve).
    built_for: Option<WrenchProblem<NC>>,
}

/// Whether `a` and `b` give the same QP matrices: active mask, and per
/// active contact its position, rotation, kind, mu, gamma, minimum normal
/// force and BoS half-planes (inequality and F_SD rows), and the same strict
/// Hessian (rotations and CoP references of every slot). The reference point
/// and the body wrench enter only the right side of F_SD, refilled every
/// tick. NaN never compares equal, so non-finite data always takes the
/// rebuilding path.
#[allow(clippy::indexing_slicing)] // indices bounded by `NC`, `NV = 6 NC`, `NI` and the 6 components, checked against each other in `new`
fn same_rows_and_hessian<const NC: usize>(a: &WrenchProblem<NC>, b: &WrenchProblem<NC>) -> bool {
    for k in 0..NC {
        if a.contacts.is_active(k) != b.contacts.is_active(k)
            || a.cop_reference[k] != b.cop_reference[k]
        {
            return false;
        }
        let (ca, cb) = match (a.contacts.get(k), b.contacts.get(k)) {
            (None, None) => continue,
            (Some(ca), Some(cb)) => (ca, cb),
            _ => return false,
        };
        if ca.rotation != cb.rotation {
            return false;
        }
        if !a.contacts.is_active(k) {
            continue;
        }
        if ca.position != cb.position
            || ca.mu != cb.mu
            || ca.gamma != cb.gamma
            || ca.min_normal_force != cb.min_normal_force
        {
            return false;
        }
        match (&ca.shape, &cb.shape) {
            (ContactShape::Point, ContactShape::Point) => {}
            (ContactShape::Plane(pa), ContactShape::Plane(pb)) => {
                if pa.normals() != pb.normals() || pa.offsets() != pb.offsets() {
                    return false;
                }
            }
            _ => return false,
        }
    }
    true
}

/// Two plane contacts with 4-vertex BoS and 4-facet pyramids: 12 variables,
/// 6 equalities, 22 inequalities (the chapter's WD problem of Table 5.3).
pub type TwoFootDenseWrenchQp = DenseWrenchQp<2, 12, 22>;

/// `T(r)^-1 w = [f; m + r x f]`: a wrench about `r` as a wrench about the
/// origin.
fn about_origin(w: &Wrench, r: &Vec3) -> Wrench {
    let f = Vec3::new(w[0], w[1], w[2]);
    let m = Vec3::new(w[3], w[4], w[5]) + r.cross(&f);
    Wrench::new(f.x, f.y, f.z, m.x, m.y, m.z)
}

/// `T(r) w = [f; m - r x f]`: a wrench about the origin as one about `r`.
fn about_point(w: &Wrench, r: &Vec3) -> Wrench {
    let f = Vec3::new(w[0], w[1], w[2]);
    let m = Vec3::new(w[3], w[4], w[5]) - r.cross(&f);
    Wrench::new(f.x, f.y, f.z, m.x, m.y, m.z)
}

/// `P = T(r)^-1 (2 W)^-1 T(r)^-T` for `W = diag(w)`, `T(r)^-1 = [I 0; [r]x
/// I]`: the soft-equality matrix of the relaxed form about the origin.
fn soft_matrix(w: &Wrench, r: &Vec3) -> Matrix6<f64> {
    let s = r.cross_matrix();
    let df = nalgebra::Matrix3::from_diagonal(&Vec3::new(0.5 / w[0], 0.5 / w[1], 0.5 / w[2]));
    let dm = nalgebra::Matrix3::from_diagonal(&Vec3::new(0.5 / w[3], 0.5 / w[4], 0.5 / w[5]));
    let sdf = s * df;
    let mut p = Matrix6::zeros();
    p.fixed_view_mut::<3, 3>(0, 0).copy_from(&df);
    p.fixed_view_mut::<3, 3>(3, 0).copy_from(&sdf);
    p.fixed_view_mut::<3, 3>(0, 3).copy_from(&sdf.transpose());
    p.fixed_view_mut::<3, 3>(3, 3)
        .copy_from(&(sdf * s.transpose() + dm));
    p
}

impl<const NC: usize, const NV: usize, const NI: usize> DenseWrenchQp<NC, NV, NI> {
    /// Creates the backend. Errors: `NV != 6 NC`, invalid settings.
    pub fn new(settings: WrenchSettings, qp_settings: DenseQpSettings) -> Result<Self> {
        settings.validate()?;
        if NV != 6 * NC || NC == 0 {
            return Err(Error::DimensionMismatch {
                name: "NV (variables) must be 6 NC",
                expected: 6 * NC,
                got: NV,
            });
        }
        Ok(Self {
            settings,
            qp_solver: DenseQp::new(qp_settings)?,
            h_strict: SMatrix::zeros(),
            strict_ready: false,
            qp: QpProblem::zeros(),
            built_for: None,
        })
    }

    /// The settings.
    pub fn settings(&self) -> &WrenchSettings {
        &self.settings
    }

    /// Forgets the warm-start active sets.
    pub fn reset(&mut self) {
        self.qp_solver.reset();
    }

    /// Makes the next solve rebuild every row, the Hessian and the solver's
    /// cache from the contacts, as if they had changed. Never needed for
    /// correctness (each solve compares the contacts with those the rows were
    /// built for and rebuilds only then); for tests and measurements of the
    /// full path.
    pub fn invalidate(&mut self) {
        self.built_for = None;
    }

    /// The strict QP data of the last solve (for tests and export): `H`, and
    /// the rows with F_SD written about the world origin (`C^0 x = T(r_C)^-1
    /// F_C^ref`, an equivalent form of (5.117); see the type's docs).
    pub fn strict_qp(&self) -> (&SMatrix<f64, NV, NV>, &QpProblem<NV, 6, NI>) {
        (&self.h_strict, &self.qp)
    }

    /// Fills the strict QP. Per tick only the right side of F_SD is written;
    /// the rows, the Hessian and the solver's cache are rebuilt only when the
    /// contacts' positions, rotations, friction, BoS, activity or CoP
    /// references differ from the previous build ([`same_rows_and_hessian`]).
    fn fill(&mut self, p: &WrenchProblem<NC>) -> Result<()> {
        let fresh = self
            .built_for
            .as_ref()
            .is_some_and(|b| same_rows_and_hessian(b, p));
        if !fresh {
            self.built_for = None;
            self.build_rows_and_hessian(p)?;
            self.built_for = Some(*p);
        }
        self.qp.b_eq = about_origin(&p.body_wrench, &p.reference_point);
        Ok(())
    }

    /// The inequality rows `A_in`, `b_in`, the F_SD rows about the origin,
    /// the zero `g` and the strict Hessian (refactored only if it changed),
    /// cached in the solver.
    #[allow(clippy::indexing_slicing)] // indices bounded by `NC`, `NV = 6 NC`, `NI` and the 6 components, checked against each other in `new`
    fn build_rows_and_hessian(&mut self, p: &WrenchProblem<NC>) -> Result<()> {
        let qp = &mut self.qp;
        fill_rows(
            &self.settings,
            p,
            false,
            |r, k, a, b| {
                for j in 0..NV {
                    qp.a_in[(r, j)] = 0.0;
                }
                for j in 0..6 {
                    qp.a_in[(r, 6 * k + j)] = a[j];
                }
                qp.b_in[r] = b;
            },
            None,
            NI,
        )?;
        let mut origin = *p;
        origin.reference_point = Vec3::zeros();
        let maps = map_blocks(&origin);
        for (k, x) in maps.iter().enumerate() {
            for j in 0..6 {
                for i in 0..6 {
                    qp.a_eq[(i, 6 * k + j)] = x[(i, j)];
                }
            }
        }
        qp.g = SVector::zeros();
        let h = strict_hessian::<NC, NV>(&self.settings, p);
        if !self.strict_ready || h != self.h_strict {
            self.strict_ready = false;
            self.qp_solver.set_hessian(&h)?;
            self.h_strict = h;
            self.strict_ready = true;
        }
        self.qp_solver.set_constraints(&self.qp.a_eq, &self.qp.a_in)
    }

    /// `sum_k C_k F_k - F_C^ref` about `r_C` from `x`.
    fn body_error(&self, x: &SVector<f64, NV>, p: &WrenchProblem<NC>) -> Wrench {
        let e0 = self.qp.a_eq * x - self.qp.b_eq;
        about_point(&e0, &p.reference_point)
    }
}

fn status_of(s: QpStatus) -> WrenchStatus {
    match s {
        QpStatus::Solved => WrenchStatus::Solved,
        QpStatus::Infeasible => WrenchStatus::Infeasible,
        QpStatus::IterationLimit => WrenchStatus::IterationLimit,
        QpStatus::NonFiniteInput | QpStatus::NumericalFailure => WrenchStatus::NumericalFailure,
    }
}

fn unpack<const NC: usize, const NV: usize>(x: &SVector<f64, NV>) -> [Wrench; NC] {
    let mut w = [Wrench::zeros(); NC];
    for (k, wk) in w.iter_mut().enumerate() {
        for i in 0..6 {
            wk[i] = x[6 * k + i];
        }
    }
    w
}

impl<const NC: usize, const NV: usize, const NI: usize> WrenchBackend<NC>
    for DenseWrenchQp<NC, NV, NI>
{
    fn solve(&mut self, p: &WrenchProblem<NC>) -> Result<WrenchSolution<NC>> {
        p.validate()?;
        self.fill(p)?;
        let mut iterations = 0;
        let mut out = WrenchSolution::unsolved(&p.body_wrench);
        let mut x = SVector::<f64, NV>::zeros();
        if self.settings.relaxation != Relaxation::Always {
            let info = self
                .qp_solver
                .solve_rhs(&self.qp.g, &self.qp.b_eq, &self.qp.b_in)?;
            iterations += info.iterations;
            out.status = status_of(info.status);
            out.objective = info.objective;
            out.max_violation = info.max_violation;
            out.active_inequalities = info.active_inequalities;
            if let Some(xs) = self.qp_solver.solution() {
                x = xs;
            }
            let fallback = self.settings.relaxation == Relaxation::OnInfeasible
                && info.status == QpStatus::Infeasible;
            if !fallback {
                out.wrenches = unpack::<NC, NV>(&x);
                out.iterations = iterations;
                out.body_wrench_error = self.body_error(&x, p);
                return Ok(out);
            }
        }
        let pm = soft_matrix(&self.settings.sd_weight, &p.reference_point);
        let info = self
            .qp_solver
            .solve_soft(&self.qp.g, &self.qp.b_eq, &self.qp.b_in, &pm)?;
        iterations += info.iterations;
        out.status = match info.status {
            QpStatus::Solved => WrenchStatus::Relaxed,
            s => status_of(s),
        };
        out.objective = info.objective;
        out.max_violation = info.max_violation;
        out.active_inequalities = info.active_inequalities;
        x = self.qp_solver.solution().unwrap_or_else(SVector::zeros);
        out.wrenches = unpack::<NC, NV>(&x);
        out.iterations = iterations;
        out.body_wrench_error = self.body_error(&x, p);
        Ok(out)
    }
}
