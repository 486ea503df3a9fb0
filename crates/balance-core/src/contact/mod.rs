//! Contacts and their constraints (sections 3.3, 4.x, 5.9, 5.10): point and
//! plane contacts, the friction cone (3.9) exact and as an inscribed
//! pyramid, torsional friction (3.11), the unilateral normal force, the
//! CoP-in-BoS condition (4.32) per contact, the contact map `C_c` (5.117),
//! the net wrench (5.118), the net CoP, and the contact-consistency test of
//! a body wrench (CRB wrench cone `F_BWC`, Table 5.2).
//!
//! # Conventions
//!
//! - A wrench is the 6-vector `[force; moment]` ([`Wrench`]), SI units
//!   (N, N m). Contact wrenches are the **reactions acting on the robot**.
//! - A contact `k` has a frame at `r_k` (the ground projection of the
//!   ankle, or the wrist contact point) with rotation `R_k` (world from
//!   contact); its local `z` axis (third column of `R_k`) is the contact
//!   normal pointing into the robot. Its wrench `F_k = [f_k; m_k]` is given
//!   in **world-aligned axes, with the moment about `r_k`**. The local
//!   wrench is `[R_k^T f_k; R_k^T m_k]`.
//! - Body wrench (5.117) about a point `r_C` (the CoM):
//!   `f_C = sum_k f_k`, `m_C = sum_k (m_k + (r_k - r_C) x f_k)`; the block
//!   of contact `k` in `C_c` is `[[E, 0], [[(r_k - r_C)x], E]]`, which is
//!   (5.117) with `r_Ck = r_C - r_k`.
//! - Net wrench (5.118), with the sign of `docs/errata.md` that makes the
//!   contact moments sum to the net moment:
//!   `f_net = f_C`, `m_net = m_C - sum_k (r_k - r_C) x f_k = sum_k m_k`.
//! - Point contacts transmit no moment: their moment components are zero
//!   (their columns of `C_c` are zero, their constraint rows force `m = 0`).
//!
//! Everything here is fixed-size, allocation-free and `no_std`.
//!
//! Indices in this file run over the fixed capacities (`NC` contacts,
//! [`MAX_ROWS`] rows, 6 wrench components, the LP's fixed sizes), never over
//! caller-chosen numbers that were not checked against them (each function
//! that indexes says so).

#[cfg(feature = "alloc")]
mod jacobians;

#[cfg(feature = "alloc")]
pub use jacobians::{ContactAxes, ContactJacobians};

use crate::error::check_finite;
use crate::math::ConvexPolygon;
use crate::math::float::{cos, sin, sqrt};
use crate::math::lp::{DenseLp, LpOutcome, LpSettings};
use crate::{Error, Result, Vec2, Vec3};
use nalgebra::{Matrix3, Matrix6, SVector};

pub use crate::Wrench;

/// Most facets of an inscribed friction pyramid.
pub const MAX_FACETS: usize = 16;

/// Capacity of [`WrenchRows`]: pyramid facets, two torsion rows, one
/// unilateral row, the BoS edges and the six moment rows of a point contact.
pub const MAX_ROWS: usize = MAX_FACETS + 3 + crate::math::MAX_VERTICES + 6;

/// Largest number of simultaneously active contacts that
/// [`ContactSet::check_consistency`] supports (two feet and two hands).
pub const MAX_LP_CONTACTS: usize = 4;

const LP_N: usize = 6 * MAX_LP_CONTACTS + 1;
const LP_R: usize = 136;

/// Force part of a wrench.
#[inline]
#[must_use]
pub fn force(w: &Wrench) -> Vec3 {
    Vec3::new(w[0], w[1], w[2])
}

/// Moment part of a wrench.
#[inline]
#[must_use]
pub fn moment(w: &Wrench) -> Vec3 {
    Vec3::new(w[3], w[4], w[5])
}

/// Builds `[f; m]`.
#[inline]
#[must_use]
pub fn wrench(f: &Vec3, m: &Vec3) -> Wrench {
    Wrench::new(f.x, f.y, f.z, m.x, m.y, m.z)
}

/// Moves the reference point of a wrench: `w` has its moment about `from`;
/// the result has the same force and the moment about `to`:
/// `m_to = m_from + (from - to) x f` (the transformation in (5.117)).
#[inline]
#[must_use]
pub fn shift_wrench(w: &Wrench, from: &Vec3, to: &Vec3) -> Wrench {
    let f = force(w);
    wrench(&f, &(moment(w) + (from - to).cross(&f)))
}

/// The block of one contact in the contact map (5.117): maps the contact
/// wrench (moment about `r_k`) to the wrench about `r_c`,
/// `[[E, 0], [[(r_k - r_c)x], E]]`.
#[must_use]
pub fn contact_map_block(r_k: &Vec3, r_c: &Vec3) -> Matrix6<f64> {
    let mut x = Matrix6::identity();
    x.fixed_view_mut::<3, 3>(3, 0)
        .copy_from(&(r_k - r_c).cross_matrix());
    x
}

/// The kind of a contact.
///
/// (`Plane` holds a fixed-capacity polygon inline so that contacts stay
/// `Copy` and allocation-free; the size difference is intended.)
#[allow(clippy::large_enum_variant)]
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum ContactShape {
    /// A point contact: force only, no moment.
    Point,
    /// A plane contact whose base of support is this convex polygon in the
    /// contact frame's `(x, y)` plane, about the frame origin (e.g. the
    /// HOAP-2 foot `(58, -40, 31.5, -31.5)` mm about the ankle projection).
    Plane(ConvexPolygon),
}

/// One contact: pose, friction and shape (see the module conventions).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Contact {
    /// Origin `r_k` of the contact frame, world coordinates (m).
    pub position: Vec3,
    /// Rotation `R_k`, world from contact; column 2 is the normal.
    pub rotation: Matrix3<f64>,
    /// Coulomb friction coefficient `mu` of (3.9), `> 0`.
    pub mu: f64,
    /// Torsional friction coefficient `gamma` of (3.11) (m), `>= 0`
    /// (`|m_n| <= gamma f_n`); ignored for point contacts.
    pub gamma: f64,
    /// Smallest admissible normal force (N), `>= 0` (unilateral contact).
    pub min_normal_force: f64,
    /// Point or plane.
    pub shape: ContactShape,
}

impl Contact {
    /// A plane contact with base of support `bos` (contact frame, m).
    ///
    /// Errors: non-finite data, `mu <= 0`, `gamma < 0`, a rotation that is
    /// not orthonormal with determinant 1 (tolerance 1e-9).
    pub fn plane(
        position: Vec3,
        rotation: Matrix3<f64>,
        bos: ConvexPolygon,
        mu: f64,
        gamma: f64,
    ) -> Result<Self> {
        let c = Self {
            position,
            rotation,
            mu,
            gamma,
            min_normal_force: 0.0,
            shape: ContactShape::Plane(bos),
        };
        c.validate()?;
        Ok(c)
    }

    /// A point contact (force only), e.g. a hand.
    pub fn point(position: Vec3, rotation: Matrix3<f64>, mu: f64) -> Result<Self> {
        let c = Self {
            position,
            rotation,
            mu,
            gamma: 0.0,
            min_normal_force: 0.0,
            shape: ContactShape::Point,
        };
        c.validate()?;
        Ok(c)
    }

    /// Same contact with a minimum normal force (N).
    pub fn with_min_normal_force(mut self, f_min: f64) -> Result<Self> {
        self.min_normal_force = f_min;
        self.validate()?;
        Ok(self)
    }

    /// Checks every field (see [`Contact::plane`]).
    pub fn validate(&self) -> Result<()> {
        crate::error::finite_vec("contact.position", &self.position)?;
        if !self.rotation.iter().all(|x| x.is_finite()) {
            return Err(Error::NonFinite {
                name: "contact.rotation",
            });
        }
        let err = (self.rotation.transpose() * self.rotation - Matrix3::identity()).amax();
        if err > 1e-9 || (self.rotation.determinant() - 1.0).abs() > 1e-9 {
            return Err(Error::InvalidSetting {
                name: "contact.rotation",
                reason: "must be a rotation matrix (orthonormal, det 1)",
            });
        }
        crate::error::positive("contact.mu", self.mu)?;
        crate::error::nonnegative("contact.gamma", self.gamma)?;
        crate::error::nonnegative("contact.min_normal_force", self.min_normal_force)?;
        Ok(())
    }

    /// True for a point contact.
    #[inline]
    #[must_use]
    pub fn is_point(&self) -> bool {
        matches!(self.shape, ContactShape::Point)
    }

    /// Unit contact normal in world coordinates (third column of `R_k`).
    #[inline]
    #[must_use]
    pub fn normal(&self) -> Vec3 {
        self.rotation.column(2).into_owned()
    }

    /// World-axes wrench (moment about `r_k`) to the contact frame.
    #[inline]
    #[must_use]
    pub fn to_local(&self, w: &Wrench) -> Wrench {
        let rt = self.rotation.transpose();
        wrench(&(rt * force(w)), &(rt * moment(w)))
    }

    /// Contact-frame wrench to world axes (moment about `r_k`).
    #[inline]
    #[must_use]
    pub fn to_world(&self, w_local: &Wrench) -> Wrench {
        wrench(
            &(self.rotation * force(w_local)),
            &(self.rotation * moment(w_local)),
        )
    }

    /// Exact friction-cone margin (3.9): `mu f_n - ||f_t||` (N); the force
    /// is inside the cone iff this is `>= 0`.
    #[must_use]
    #[allow(clippy::indexing_slicing)] // indices below the fixed capacities (`NC`, `MAX_ROWS`, 6 components, the LP sizes)
    pub fn friction_cone_margin(&self, w: &Wrench) -> f64 {
        let l = self.to_local(w);
        self.mu * l[2] - sqrt(l[0] * l[0] + l[1] * l[1])
    }

    /// Exact friction cone (3.9): `||f_t|| <= mu f_n`.
    #[must_use]
    pub fn in_friction_cone(&self, w: &Wrench) -> bool {
        self.friction_cone_margin(w) >= 0.0
    }

    /// Torsional friction (3.11): `|m_n| <= gamma f_n` (always true for a
    /// point contact, whose moment is zero by construction).
    #[must_use]
    #[allow(clippy::indexing_slicing)] // indices below the fixed capacities (`NC`, `MAX_ROWS`, 6 components, the LP sizes)
    pub fn satisfies_torsion(&self, w: &Wrench) -> bool {
        let l = self.to_local(w);
        self.is_point() || l[5].abs() <= self.gamma * l[2]
    }

    /// Local CoP in the contact frame (m): `(-m_y / f_n, m_x / f_n)`;
    /// `None` if `f_n <= 0` or a value is not finite.
    #[must_use]
    #[allow(clippy::indexing_slicing)] // indices below the fixed capacities (`NC`, `MAX_ROWS`, 6 components, the LP sizes)
    pub fn cop_local(&self, w: &Wrench) -> Option<Vec2> {
        let l = self.to_local(w);
        if l[2].is_nan() || l[2] <= 0.0 {
            return None;
        }
        let p = Vec2::new(-l[4] / l[2], l[3] / l[2]);
        (p.x.is_finite() && p.y.is_finite()).then_some(p)
    }

    /// Local CoP in world coordinates, `r_k + R_k [p; 0]`.
    #[must_use]
    pub fn cop_world(&self, w: &Wrench) -> Option<Vec3> {
        self.cop_local(w)
            .map(|p| self.position + self.rotation * Vec3::new(p.x, p.y, 0.0))
    }

    /// Every constraint exactly (3.9), (3.11), `f_n >= f_min`, CoP-in-BoS
    /// (4.32) (plane) or zero moment (point), each with tolerance `tol`
    /// (N, N m, m).
    #[must_use]
    #[allow(clippy::indexing_slicing)] // indices below the fixed capacities (`NC`, `MAX_ROWS`, 6 components, the LP sizes)
    pub fn is_admissible(&self, w: &Wrench, tol: f64) -> bool {
        if !w.iter().all(|x| x.is_finite()) {
            return false;
        }
        let l = self.to_local(w);
        if l[2] < self.min_normal_force - tol || self.friction_cone_margin(w) < -tol {
            return false;
        }
        match &self.shape {
            ContactShape::Point => moment(&l).amax() <= tol,
            ContactShape::Plane(bos) => {
                if l[5].abs() > self.gamma * l[2] + tol {
                    return false;
                }
                if l[2] <= tol {
                    // No load: admissible only without moment.
                    return moment(&l).amax() <= tol;
                }
                let p = Vec2::new(-l[4] / l[2], l[3] / l[2]);
                bos.signed_distance(&p) >= -tol
            }
        }
    }

    /// The linearized constraints as rows `A F <= b` on the world-axes
    /// contact wrench `F` (moment about `r_k`): an inscribed `facets`-sided
    /// friction pyramid (rows `[cos a_i, sin a_i, -mu cos(pi/n)] R^T f <= 0`,
    /// `a_i = (2 i + 1) pi / n`, so the pyramid's edges lie on the cone),
    /// the unilateral row `-f_n <= -f_min`, and for a plane contact the two
    /// torsion rows `+-m_n - gamma f_n <= 0` (3.11) and the BoS rows
    /// `B_i (-m_y, m_x) - c_i f_n <= 0` (4.32, multiplied by `f_n`); for a
    /// point contact six rows `+-m_j <= 0`.
    ///
    /// Errors: `facets` outside `3..=MAX_FACETS`.
    #[allow(clippy::indexing_slicing)] // indices below the fixed capacities (`NC`, `MAX_ROWS`, 6 components, the LP sizes)
    pub fn linear_constraints(&self, facets: usize) -> Result<WrenchRows> {
        if !(3..=MAX_FACETS).contains(&facets) {
            return Err(Error::InvalidSetting {
                name: "facets",
                reason: "must be in 3..=16",
            });
        }
        let mut rows = WrenchRows::new();
        // A row given in the contact frame, stored in world axes.
        let mut push = |local: Wrench, b: f64| rows.push(&self.to_world(&local), b);
        let n = facets as f64;
        let half = core::f64::consts::PI / n;
        let mu_in = self.mu * cos(half);
        for i in 0..facets {
            let a = (2.0 * i as f64 + 1.0) * half;
            push(Wrench::new(cos(a), sin(a), -mu_in, 0.0, 0.0, 0.0), 0.0)?;
        }
        push(
            Wrench::new(0.0, 0.0, -1.0, 0.0, 0.0, 0.0),
            -self.min_normal_force,
        )?;
        match &self.shape {
            ContactShape::Point => {
                for j in 3..6 {
                    let mut r = Wrench::zeros();
                    r[j] = 1.0;
                    push(r, 0.0)?;
                    push(-r, 0.0)?;
                }
            }
            ContactShape::Plane(bos) => {
                push(Wrench::new(0.0, 0.0, -self.gamma, 0.0, 0.0, 1.0), 0.0)?;
                push(Wrench::new(0.0, 0.0, -self.gamma, 0.0, 0.0, -1.0), 0.0)?;
                for (nrm, c) in bos.half_planes() {
                    // B (px, py) <= c with px = -m_y/f_n, py = m_x/f_n.
                    push(Wrench::new(0.0, 0.0, -c, nrm.y, -nrm.x, 0.0), 0.0)?;
                }
            }
        }
        Ok(rows)
    }
}

/// Linear constraint rows `a_i^T F <= b_i` on one contact wrench (world
/// axes, moment about the contact origin), fixed capacity [`MAX_ROWS`]: an
/// LP constraint set on the 6-vector `F`
/// ([`DenseLp::max_violation`] checks a wrench against it).
pub type WrenchRows = DenseLp<6, MAX_ROWS>;

/// Result of [`ContactSet::check_consistency`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Consistency<const NC: usize> {
    /// True if contact wrenches exist that satisfy the linearized
    /// constraints of every active contact and reproduce the body wrench.
    pub consistent: bool,
    /// Largest common slack `t` (rows normalized to unit norm, so `t` is a
    /// distance in wrench units) with which all inequality rows hold,
    /// capped at 1; `>= 0` iff consistent; `-inf` if even the equality
    /// `C_c F = F_C` has no solution.
    pub margin: f64,
    /// A witness: contact wrenches (zero for inactive slots) realizing the
    /// body wrench with that margin (zeros if `margin = -inf`).
    pub wrenches: [Wrench; NC],
}

/// A fixed-capacity set of contacts (`NC >= 4` for two feet and two hands)
/// with an active mask; the contact map `C_c` (5.117) is built over the
/// active contacts.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ContactSet<const NC: usize> {
    slots: [Option<Contact>; NC],
    active: [bool; NC],
}

impl<const NC: usize> Default for ContactSet<NC> {
    fn default() -> Self {
        Self::new()
    }
}

impl<const NC: usize> ContactSet<NC> {
    /// An empty set.
    #[must_use]
    pub fn new() -> Self {
        Self {
            slots: [None; NC],
            active: [false; NC],
        }
    }

    /// The capacity `NC`.
    #[must_use]
    pub const fn capacity(&self) -> usize {
        NC
    }

    /// Stores a (validated) contact in the first free slot, active, and
    /// returns the slot index. Errors: invalid contact;
    /// [`Error::CapacityExceeded`] if all `NC` slots are used.
    #[allow(clippy::indexing_slicing)] // indices below the fixed capacities (`NC`, `MAX_ROWS`, 6 components, the LP sizes)
    pub fn insert(&mut self, c: Contact) -> Result<usize> {
        c.validate()?;
        let (i, slot) = self
            .slots
            .iter_mut()
            .enumerate()
            .find(|(_, s)| s.is_none())
            .ok_or(Error::CapacityExceeded {
                name: "contact set",
                capacity: NC,
            })?;
        *slot = Some(c);
        self.active[i] = true;
        Ok(i)
    }

    /// Replaces the contact in slot `i` (keeps its active flag).
    pub fn replace(&mut self, i: usize, c: Contact) -> Result<()> {
        c.validate()?;
        let slot = self.slots.get_mut(i).ok_or(Error::InvalidSetting {
            name: "contact index",
            reason: "out of range",
        })?;
        *slot = Some(c);
        Ok(())
    }

    /// Removes and returns the contact in slot `i`.
    pub fn remove(&mut self, i: usize) -> Option<Contact> {
        let c = self.slots.get_mut(i)?.take();
        if let Some(a) = self.active.get_mut(i) {
            *a = false;
        }
        c
    }

    /// Activates or deactivates slot `i` (an empty slot cannot be active).
    pub fn set_active(&mut self, i: usize, on: bool) -> Result<()> {
        match (self.slots.get(i), self.active.get_mut(i)) {
            (Some(Some(_)), Some(a)) => {
                *a = on;
                Ok(())
            }
            _ => Err(Error::InvalidSetting {
                name: "contact index",
                reason: "no contact in this slot",
            }),
        }
    }

    /// True if slot `i` holds an active contact.
    #[must_use]
    pub fn is_active(&self, i: usize) -> bool {
        self.active.get(i).copied().unwrap_or(false)
    }

    /// The contact in slot `i`.
    #[must_use]
    pub fn get(&self, i: usize) -> Option<&Contact> {
        self.slots.get(i)?.as_ref()
    }

    /// Number of active contacts.
    #[must_use]
    pub fn active_count(&self) -> usize {
        self.iter_active().count()
    }

    /// The active contacts with their slot index.
    pub fn iter_active(&self) -> impl Iterator<Item = (usize, &Contact)> + '_ {
        self.slots
            .iter()
            .zip(self.active.iter())
            .enumerate()
            .filter_map(|(i, (s, &a))| if a { s.as_ref().map(|c| (i, c)) } else { None })
    }

    /// The blocks of the contact map `C_c` (5.117) about `r_c`, one per
    /// slot: `[[E, 0], [[(r_k - r_c)x], E]]` for an active plane contact,
    /// with the moment columns zeroed for a point contact, zero for an
    /// inactive or empty slot. `C_c = [X_1 ... X_NC]`.
    #[must_use]
    #[allow(clippy::indexing_slicing)] // indices below the fixed capacities (`NC`, `MAX_ROWS`, 6 components, the LP sizes)
    pub fn contact_map(&self, r_c: &Vec3) -> [Matrix6<f64>; NC] {
        let mut out = [Matrix6::zeros(); NC];
        for (i, c) in self.iter_active() {
            let mut x = contact_map_block(&c.position, r_c);
            if c.is_point() {
                x.fixed_view_mut::<6, 3>(0, 3).fill(0.0);
            }
            out[i] = x;
        }
        out
    }

    /// Body wrench about `r_c` (5.117) of the given contact wrenches
    /// (inactive slots are ignored; point-contact moments are ignored).
    pub fn body_wrench(&self, wrenches: &[Wrench; NC], r_c: &Vec3) -> Result<Wrench> {
        crate::error::finite_vec("r_c", r_c)?;
        let map = self.contact_map(r_c);
        let mut sum = Wrench::zeros();
        for (i, (x, w)) in map.iter().zip(wrenches.iter()).enumerate() {
            if self.is_active(i) {
                crate::error::finite_vec("contact wrench", w)?;
                sum += x * w;
            }
        }
        Ok(sum)
    }

    /// Net wrench (5.118) of a body wrench `body` about `r_c`, given the
    /// contact forces `forces[k]` (world, N) of the active contacts:
    /// `[f_C; m_C - sum_k (r_k - r_C) x f_k]` (the sign of `docs/errata.md`). If the forces
    /// are those of a distribution reproducing `body`, `m_net = sum_k m_k`.
    #[allow(clippy::indexing_slicing)] // indices below the fixed capacities (`NC`, `MAX_ROWS`, 6 components, the LP sizes)
    pub fn net_wrench(&self, body: &Wrench, r_c: &Vec3, forces: &[Vec3; NC]) -> Result<Wrench> {
        crate::error::finite_vec("body wrench", body)?;
        crate::error::finite_vec("r_c", r_c)?;
        let mut m = moment(body);
        for (i, c) in self.iter_active() {
            let f = &forces[i];
            crate::error::finite_vec("contact force", f)?;
            m -= (c.position - r_c).cross(f);
        }
        Ok(wrench(&force(body), &m))
    }

    /// Net CoP of the active contacts' wrenches on the horizontal plane
    /// `z = ground_z` (world, m): the point about which the total wrench has
    /// no horizontal moment (5.10.1's `x_P, y_P` for point contacts).
    /// Errors: non-finite input; [`Error::Infeasible`] if the total normal
    /// (vertical) force is `<= 1e-9` N.
    pub fn net_cop(&self, wrenches: &[Wrench; NC], ground_z: f64) -> Result<Vec3> {
        crate::error::finite("ground_z", ground_z)?;
        let origin = Vec3::zeros();
        let total = self.body_wrench(wrenches, &origin)?;
        cop_of_wrench(&total, &origin, ground_z)
    }

    /// Whether a body wrench `body` about `r_c` is contact-consistent
    /// (inside the CRB wrench cone `F_BWC`, Table 5.2, (3.77)) for the
    /// **linearized** constraints of [`Contact::linear_constraints`] with
    /// `facets` pyramid facets (an inscribed pyramid: a body wrench found
    /// consistent here is consistent for the exact cones too; near the
    /// boundary the exact cone may accept more). Decided by the dense LP
    /// [`DenseLp`]: maximize the common slack `t <= 1` of the unit-normalized
    /// inequality rows subject to `C_c F = body`.
    ///
    /// Errors: non-finite input, `facets` outside `3..=8`, more than
    /// [`MAX_LP_CONTACTS`] active contacts ([`Error::CapacityExceeded`]),
    /// iteration limit ([`Error::NotConverged`]).
    #[allow(clippy::indexing_slicing)] // indices below the fixed capacities (`NC`, `MAX_ROWS`, 6 components, the LP sizes)
    pub fn check_consistency(
        &self,
        body: &Wrench,
        r_c: &Vec3,
        facets: usize,
    ) -> Result<Consistency<NC>> {
        crate::error::finite_vec("body wrench", body)?;
        crate::error::finite_vec("r_c", r_c)?;
        if !(3..=8).contains(&facets) {
            return Err(Error::InvalidSetting {
                name: "facets",
                reason: "must be in 3..=8 for the consistency LP",
            });
        }
        if self.active_count() > MAX_LP_CONTACTS {
            return Err(Error::CapacityExceeded {
                name: "consistency check contacts",
                capacity: MAX_LP_CONTACTS,
            });
        }
        let map = self.contact_map(r_c);
        let mut lp = DenseLp::<LP_N, LP_R>::new();
        let mut slot_of = [usize::MAX; MAX_LP_CONTACTS];
        // Inequalities with the common slack t (variable LP_N - 1).
        for (v, (i, c)) in self.iter_active().enumerate() {
            slot_of[v] = i;
            let rows = c.linear_constraints(facets)?;
            for (a, &b) in rows.rows().iter().zip(rows.offsets()) {
                let n = sqrt(a.norm_squared());
                if n.is_nan() || n <= 0.0 {
                    continue;
                }
                let mut s = SVector::<f64, LP_N>::zeros();
                for j in 0..6 {
                    s[6 * v + j] = a[j] / n;
                }
                s[LP_N - 1] = 1.0;
                lp.push(&s, b / n)?;
            }
        }
        // Equalities C_c F = body as two inequalities each.
        for r in 0..6 {
            let mut s = SVector::<f64, LP_N>::zeros();
            for (v, &i) in slot_of.iter().enumerate() {
                if let Some(x) = map.get(i) {
                    for j in 0..6 {
                        s[6 * v + j] = x[(r, j)];
                    }
                }
            }
            lp.push(&s, body[r])?;
            lp.push(&(-s), -body[r])?;
        }
        let mut cap = SVector::<f64, LP_N>::zeros();
        cap[LP_N - 1] = 1.0;
        lp.push(&cap, 1.0)?;
        let mut obj = SVector::<f64, LP_N>::zeros();
        obj[LP_N - 1] = 1.0;
        match lp.maximize(&obj, &LpSettings::default())? {
            LpOutcome::Optimal { x, value, .. } => {
                let mut wrenches = [Wrench::zeros(); NC];
                for (v, &i) in slot_of.iter().enumerate() {
                    if let Some(w) = wrenches.get_mut(i) {
                        for j in 0..6 {
                            w[j] = x[6 * v + j];
                        }
                    }
                }
                Ok(Consistency {
                    consistent: value >= -1e-9,
                    margin: value,
                    wrenches,
                })
            }
            LpOutcome::Infeasible { .. } => Ok(Consistency {
                consistent: false,
                margin: f64::NEG_INFINITY,
                wrenches: [Wrench::zeros(); NC],
            }),
            // t is capped by the last row, so this cannot happen; report it
            // as a numerical breakdown rather than a wrong answer.
            LpOutcome::Unbounded { .. } => Err(Error::Singular {
                name: "consistency LP",
            }),
            LpOutcome::IterationLimit { iterations } => Err(Error::NotConverged {
                name: "consistency LP",
                iterations,
            }),
        }
    }
}

/// CoP of a wrench `w` (moment about `about`) on the horizontal plane
/// `z = ground_z`: the point `p` on that plane about which the moment has no
/// horizontal components (world, m). Errors: non-finite input;
/// [`Error::Infeasible`] if `f_z <= 1e-9` N.
pub fn cop_of_wrench(w: &Wrench, about: &Vec3, ground_z: f64) -> Result<Vec3> {
    crate::error::finite_vec("wrench", w)?;
    check_finite!(about, ground_z);
    let f = force(w);
    if f.z.is_nan() || f.z <= 1e-9 {
        return Err(Error::Infeasible {
            name: "cop: vertical force <= 0",
        });
    }
    // Moment about the origin, then solve (m_O - p x f)_{x,y} = 0.
    let m_o = moment(w) + about.cross(&f);
    let h = ground_z;
    let px = (h * f.x - m_o.y) / f.z;
    let py = (m_o.x + h * f.y) / f.z;
    let p = Vec3::new(px, py, h);
    crate::error::finite_vec("cop", &p)?;
    Ok(p)
}

#[cfg(test)]
mod tests {
    #![allow(clippy::needless_range_loop)]
    use super::*;
    use proptest::prelude::*;

    use crate::test_support::{flat_foot, foot_bos};

    fn foot(y: f64) -> Contact {
        flat_foot(Vec3::new(0.0, y, 0.0))
    }

    fn feet() -> ContactSet<4> {
        let mut s = ContactSet::<4>::new();
        s.insert(foot(-0.04)).unwrap();
        s.insert(foot(0.04)).unwrap();
        s
    }

    #[test]
    fn full_capacity_is_an_error_value() {
        let mut s = feet();
        s.insert(foot(0.2)).unwrap();
        s.insert(foot(0.3)).unwrap();
        assert_eq!(
            s.insert(foot(0.4)),
            Err(Error::CapacityExceeded {
                name: "contact set",
                capacity: 4
            })
        );
        s.remove(1);
        assert_eq!(s.insert(foot(0.4)), Ok(1));
    }

    #[test]
    fn invalid_contacts_are_rejected() {
        let r = Matrix3::new(1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, -1.0);
        assert!(Contact::point(Vec3::zeros(), r, 0.5).is_err());
        assert!(Contact::point(Vec3::zeros(), Matrix3::identity(), 0.0).is_err());
        assert!(Contact::point(Vec3::new(f64::NAN, 0.0, 0.0), Matrix3::identity(), 0.5).is_err());
    }

    #[test]
    fn pyramid_is_inscribed_in_the_exact_cone() {
        let c = foot(0.0);
        let rows = c.linear_constraints(4).unwrap();
        // On a pyramid edge direction (angle 0): |f_t| = mu f_n exactly on the cone.
        let on_edge = Wrench::new(0.7, 0.0, 1.0, 0.0, 0.0, 0.0);
        assert!(rows.max_violation(&on_edge).abs() < 1e-12);
        // Facet midpoint direction (45 deg): the pyramid allows mu cos(pi/4).
        let a = 0.7 * (core::f64::consts::FRAC_PI_4).cos();
        let mid = Wrench::new(a / 2f64.sqrt(), a / 2f64.sqrt(), 1.0, 0.0, 0.0, 0.0);
        assert!(rows.max_violation(&mid).abs() < 1e-12);
        assert!(c.in_friction_cone(&mid));
        // Inside the cone but outside the pyramid.
        let out = Wrench::new(0.6 / 2f64.sqrt(), 0.6 / 2f64.sqrt(), 1.0, 0.0, 0.0, 0.0);
        assert!(c.in_friction_cone(&out));
        assert!(rows.max_violation(&out) > 0.0);
    }

    #[test]
    fn bos_rows_match_the_cop_test() {
        let c = foot(0.0);
        let rows = c.linear_constraints(8).unwrap();
        // f_n = 100 N, CoP at (50, 10) mm: m_x = p_y f, m_y = -p_x f.
        let w = Wrench::new(0.0, 0.0, 100.0, 1.0, -5.0, 0.0);
        assert!((c.cop_local(&w).unwrap() - Vec2::new(0.05, 0.01)).norm() < 1e-12);
        assert!(rows.max_violation(&w) <= 1e-12);
        assert!(c.is_admissible(&w, 1e-9));
        // CoP at x = 60 mm > 58 mm: violated by 2 mm * 100 N.
        let w2 = Wrench::new(0.0, 0.0, 100.0, 0.0, -6.0, 0.0);
        assert!((rows.max_violation(&w2) - 0.2).abs() < 1e-12);
        assert!(!c.is_admissible(&w2, 1e-9));
    }

    #[test]
    fn torsion_rows_and_unilateral_minimum() {
        let c = foot(0.0).with_min_normal_force(5.0).unwrap();
        let rows = c.linear_constraints(4).unwrap();
        // |m_z| = 2 N m > gamma f = 0.02 * 50 = 1 N m.
        let w = Wrench::new(0.0, 0.0, 50.0, 0.0, 0.0, 2.0);
        assert!(!c.satisfies_torsion(&w));
        assert!((rows.max_violation(&w) - 1.0).abs() < 1e-12);
        let w_low = Wrench::new(0.0, 0.0, 4.0, 0.0, 0.0, 0.0);
        assert!((rows.max_violation(&w_low) - 1.0).abs() < 1e-12);
    }

    #[test]
    fn rotated_contact_rows_use_the_local_normal() {
        // Wall contact: normal along world +y.
        let r = Matrix3::new(1.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, -1.0, 0.0);
        let c = Contact::point(Vec3::new(0.3, -0.2, 0.5), r, 0.5).unwrap();
        assert!((c.normal() - Vec3::new(0.0, 1.0, 0.0)).norm() < 1e-15);
        let push = Wrench::new(0.0, 10.0, 4.0, 0.0, 0.0, 0.0);
        assert!(c.in_friction_cone(&push));
        assert!(c.linear_constraints(8).unwrap().max_violation(&push) <= 0.0);
        let pull = Wrench::new(0.0, -10.0, 0.0, 0.0, 0.0, 0.0);
        assert!(c.linear_constraints(8).unwrap().max_violation(&pull) > 0.0);
    }

    #[test]
    fn body_wrench_and_net_wrench_signs() {
        let s = feet();
        let r_c = Vec3::new(0.01, 0.02, 0.28);
        let w = [
            Wrench::new(1.0, 2.0, 30.0, 0.1, -0.2, 0.05),
            Wrench::new(-1.0, 0.5, 40.0, -0.3, 0.1, 0.0),
            Wrench::zeros(),
            Wrench::zeros(),
        ];
        let body = s.body_wrench(&w, &r_c).unwrap();
        // Direct sum of moments about r_c.
        let mut m = Vec3::zeros();
        for k in 0..2 {
            m += moment(&w[k]) + (s.get(k).unwrap().position - r_c).cross(&force(&w[k]));
        }
        assert!((moment(&body) - m).norm() < 1e-12);
        let forces = [force(&w[0]), force(&w[1]), Vec3::zeros(), Vec3::zeros()];
        let net = s.net_wrench(&body, &r_c, &forces).unwrap();
        // docs/errata.md sign of (5.118): the contact moments sum to the net moment.
        assert!((moment(&net) - (moment(&w[0]) + moment(&w[1]))).norm() < 1e-12);
    }

    #[test]
    fn net_cop_of_two_feet() {
        let s = feet();
        // 30 N at the right ankle, 10 N at the left ankle: CoP at y = -0.02.
        let w = [
            Wrench::new(0.0, 0.0, 30.0, 0.0, 0.0, 0.0),
            Wrench::new(0.0, 0.0, 10.0, 0.0, 0.0, 0.0),
            Wrench::zeros(),
            Wrench::zeros(),
        ];
        let p = s.net_cop(&w, 0.0).unwrap();
        assert!((p - Vec3::new(0.0, -0.02, 0.0)).norm() < 1e-12);
        assert!(s.net_cop(&[Wrench::zeros(); 4], 0.0).is_err());
    }

    #[test]
    fn consistency_check_beyond_four_active_contacts_is_a_capacity_error() {
        // The LP is sized for MAX_LP_CONTACTS = 4 active contacts (two feet,
        // two hands); a fifth active contact is a typed error, not a panic
        // or a silent answer, and deactivating one makes it solvable.
        let mut s = ContactSet::<5>::new();
        for k in 0..5 {
            let y = 0.1 * k as f64 - 0.2;
            s.insert(Contact::point(Vec3::new(0.0, y, 0.0), Matrix3::identity(), 0.7).unwrap())
                .unwrap();
        }
        let body = Wrench::new(0.0, 0.0, 50.0, 0.0, 0.0, 0.0);
        let r = Vec3::new(0.0, 0.0, 0.3);
        assert_eq!(
            s.check_consistency(&body, &r, 4).unwrap_err(),
            Error::CapacityExceeded {
                name: "consistency check contacts",
                capacity: MAX_LP_CONTACTS
            }
        );
        s.set_active(4, false).unwrap();
        assert!(s.check_consistency(&body, &r, 4).unwrap().consistent);
    }

    #[test]
    fn gravity_over_the_feet_is_consistent_and_outside_is_not() {
        let s = feet();
        let mg = 7.0 * crate::GRAVITY;
        let body = Wrench::new(0.0, 0.0, mg, 0.0, 0.0, 0.0);
        let inside = s
            .check_consistency(&body, &Vec3::new(0.0, 0.0, 0.28), 4)
            .unwrap();
        assert!(inside.consistent && inside.margin > 0.0);
        // The witness reproduces the body wrench and satisfies the rows.
        let back = s
            .body_wrench(&inside.wrenches, &Vec3::new(0.0, 0.0, 0.28))
            .unwrap();
        assert!((back - body).norm() < 1e-8);
        for k in 0..2 {
            let rows = s.get(k).unwrap().linear_constraints(4).unwrap();
            assert!(rows.max_violation(&inside.wrenches[k]) < 1e-8);
        }
        // CoM 10 cm in front of the toes (x = 0.158 m > 0.058 m): not consistent.
        let out = s
            .check_consistency(&body, &Vec3::new(0.158, 0.0, 0.28), 4)
            .unwrap();
        assert!(!out.consistent);
        // Pulling the robot down: not consistent.
        let down = Wrench::new(0.0, 0.0, -mg, 0.0, 0.0, 0.0);
        assert!(
            !s.check_consistency(&down, &Vec3::new(0.0, 0.0, 0.28), 4)
                .unwrap()
                .consistent
        );
        // Too much sideways force for mu = 0.7 (pyramid: 0.7 cos(pi/4) along a diagonal... along x the edge allows 0.7).
        let side = Wrench::new(0.8 * mg, 0.0, mg, 0.0, 0.0, 0.0);
        assert!(
            !s.check_consistency(&side, &Vec3::new(0.0, 0.0, 0.0), 4)
                .unwrap()
                .consistent
        );
    }

    #[test]
    fn single_point_contact_cannot_hold_a_moment() {
        let mut s = ContactSet::<4>::new();
        s.insert(Contact::point(Vec3::zeros(), Matrix3::identity(), 0.5).unwrap())
            .unwrap();
        let body = Wrench::new(0.0, 0.0, 10.0, 1.0, 0.0, 0.0);
        let r = s.check_consistency(&body, &Vec3::zeros(), 4).unwrap();
        assert!(!r.consistent);
        assert_eq!(r.margin, f64::NEG_INFINITY);
    }

    #[test]
    fn more_than_four_active_contacts_is_a_capacity_error() {
        let mut s = ContactSet::<6>::new();
        for k in 0..5 {
            s.insert(foot(0.1 * k as f64)).unwrap();
        }
        let body = Wrench::new(0.0, 0.0, 10.0, 0.0, 0.0, 0.0);
        assert!(matches!(
            s.check_consistency(&body, &Vec3::zeros(), 4),
            Err(Error::CapacityExceeded { .. })
        ));
        s.set_active(4, false).unwrap();
        assert!(
            s.check_consistency(&body, &Vec3::new(0.0, 0.15, 0.3), 4)
                .unwrap()
                .consistent
        );
    }

    proptest! {
        #[test]
        fn no_panic_on_any_input(v in proptest::array::uniform6(proptest::num::f64::ANY),
                                 p in proptest::array::uniform3(proptest::num::f64::ANY)) {
            let s = feet();
            let w = Wrench::from_row_slice(&v);
            let r = Vec3::from_row_slice(&p);
            let _ = s.check_consistency(&w, &r, 4);
            let _ = s.body_wrench(&[w; 4], &r);
            let _ = s.net_cop(&[w; 4], p[0]);
            let _ = cop_of_wrench(&w, &r, p[1]);
            let c = s.get(0).unwrap();
            let _ = c.is_admissible(&w, 1e-9);
            let _ = c.cop_world(&w);
            let _ = Contact::plane(r, Matrix3::identity(), foot_bos(), p[0], p[1]);
        }
    }
}
