//! Mixed quasivelocity `V_M = [v_C; omega_B; theta_dot]` (chapter 4.8.2,
//! used throughout 5.8-5.12) and the equation of motion expressed in it.
//!
//! - `v_C` (m/s): CoM velocity, world axes; `omega_B` (rad/s): base angular
//!   velocity, **world** axes; `theta_dot`: joint rates (`v[6..]`).
//! - The base quasivelocity `v = [v_B (base axes); omega_B (base axes);
//!   theta_dot]` (Pinocchio's) maps as `V_M = T(q) v` with
//!   `T = [[R, J_com,w, J_com,th]; [0, R, 0]; [0, 0, E]]` (`R` the base
//!   rotation, `J_com = [R, J_com,w, J_com,th]` the CoM Jacobian); the
//!   inverse is closed form, so no factorization is needed.
//! - Dynamics: with `M v_dot + h = tau + J_c^T f`, the mixed form is
//!   `M_M V_M_dot + h_M = T^-T tau + (J_c T^-1)^T f` with
//!   `M_M = T^-T M T^-1`, `h_M = T^-T (h - M T^-1 T_dot v)` and
//!   `T_dot v = [J_com_dot v; 0; 0]`. `M_M` has the block structure of
//!   (4.158) / (5.159): `[[M E, 0, 0]; [0, I_C, H_C]; [0, H_C^T, M_thM]]`:
//!   the CoM rows decouple (`M v_C_dot = f_C - g_f`, (5.158)), the upper
//!   `6 x 6` block is the CRB inertia `M_C = diag(M E, I_C)` of (5.104) and
//!   `[0; H_C]` is the coupling inertia `H_CM` of (5.88), (5.109). Gravity
//!   acts on the CoM rows only: `g_M = [g_f; 0; 0]` with `g_f = M (0, 0,
//!   9.81)` (the `[g_f; 0; 0]` of (5.193)).
//!
//! Indexing: all indices are below `nv`, checked on entry against the model
//! this workspace was made for (floating base, `nv >= 6`).

use super::algorithms::check_data;
use super::{Data, Model};
use crate::error::{finite_slice, length};
use crate::{Error, Result, Vec3};
use nalgebra::{DMatrix, DMatrixView, DVector, Dyn, Matrix, Matrix3, RawStorage};

/// The transform `T(q)` between the base and the mixed quasivelocity
/// (`V_M = T v`), held as the base rotation and the CoM Jacobian.
#[derive(Debug, Clone)]
pub struct MixedTransform {
    nv: usize,
    rotation: Matrix3<f64>,
    /// CoM Jacobian columns of the base angular velocity (base axes).
    com_jac_angular: Matrix3<f64>,
    /// CoM Jacobian columns of the joints (`3 x (nv - 6)`).
    com_jac_joints: DMatrix<f64>,
    mass: f64,
    com: Vec3,
}

/// Workspace for the mixed quasivelocity: the transform `T(q)` and the
/// mixed dynamics `M_M`, `h_M`, `g_M`, allocated once.
#[derive(Debug, Clone)]
pub struct MixedDynamics {
    transform: MixedTransform,
    mass_matrix: DMatrix<f64>,
    nonlinear: DVector<f64>,
    gravity: DVector<f64>,
}

impl MixedTransform {
    /// The transform for `model` (identity rotation, zero CoM Jacobian until
    /// [`update`](Self::update)); `Error::InvalidSetting` without a floating
    /// base.
    pub fn new(model: &Model) -> Result<MixedTransform> {
        if !model.has_floating_base() {
            return Err(Error::InvalidSetting {
                name: "model",
                reason: "the mixed quasivelocity needs a floating base",
            });
        }
        let nv = model.nv;
        Ok(MixedTransform {
            nv,
            rotation: Matrix3::identity(),
            com_jac_angular: Matrix3::zeros(),
            com_jac_joints: DMatrix::zeros(3, nv - 6),
            mass: model.total_mass(),
            com: Vec3::zeros(),
        })
    }

    fn check_model(&self, model: &Model) -> Result<()> {
        length("model", model.nv, self.nv)
    }

    /// Updates `T(q)` (base rotation and CoM Jacobian) at `q`; needed by the
    /// maps below ([`MixedDynamics::compute`] calls it).
    #[allow(clippy::indexing_slicing)] // indices below `nv` of buffers sized for the model, inputs checked on entry
    pub fn update(&mut self, model: &Model, data: &mut Data, q: &[f64]) -> Result<()> {
        self.check_model(model)?;
        let jc = super::com_jacobian(model, data, q)?;
        for r in 0..3 {
            for c in 0..3 {
                self.com_jac_angular[(r, c)] = jc[(r, 3 + c)];
            }
            for c in 0..self.nv - 6 {
                self.com_jac_joints[(r, c)] = jc[(r, 6 + c)];
            }
        }
        self.rotation = data.world_from_joint[1].rotation;
        self.com = data.com;
        Ok(())
    }

    /// Base rotation `R` (world from base) of the last update.
    pub fn base_rotation(&self) -> &Matrix3<f64> {
        &self.rotation
    }

    /// CoM (m, world) of the last update.
    pub fn com(&self) -> &Vec3 {
        &self.com
    }

    /// Total mass `M` (kg).
    pub fn total_mass(&self) -> f64 {
        self.mass
    }

    /// `V_M = T v`: base quasivelocity `v` (`nv`) to the mixed quasivelocity
    /// `[v_C; omega_B (world); theta_dot]`, into `out` (`nv`).
    #[allow(clippy::indexing_slicing)] // indices below `nv` of buffers sized for the model, inputs checked on entry
    pub fn to_mixed(&self, v: &[f64], out: &mut [f64]) -> Result<()> {
        finite_slice("v", v, self.nv)?;
        length("out", out.len(), self.nv)?;
        let vl = Vec3::new(v[0], v[1], v[2]);
        let w = Vec3::new(v[3], v[4], v[5]);
        let mut vc = self.rotation * vl + self.com_jac_angular * w;
        for (c, th) in v[6..].iter().enumerate() {
            vc += self.com_jac_joints.fixed_view::<3, 1>(0, c) * *th;
        }
        let ww = self.rotation * w;
        out[..3].copy_from_slice(vc.as_slice());
        out[3..6].copy_from_slice(ww.as_slice());
        out[6..].copy_from_slice(&v[6..]);
        Ok(())
    }

    /// `v = T^-1 V_M`: mixed quasivelocity (`nv`) to the base quasivelocity,
    /// into `out` (`nv`).
    #[allow(clippy::indexing_slicing)] // indices below `nv` of buffers sized for the model, inputs checked on entry
    pub fn to_base(&self, v_mixed: &[f64], out: &mut [f64]) -> Result<()> {
        finite_slice("v_mixed", v_mixed, self.nv)?;
        length("out", out.len(), self.nv)?;
        let rt = self.rotation.transpose();
        let w = rt * Vec3::new(v_mixed[3], v_mixed[4], v_mixed[5]);
        let mut rest = Vec3::new(v_mixed[0], v_mixed[1], v_mixed[2]) - self.com_jac_angular * w;
        for (c, th) in v_mixed[6..].iter().enumerate() {
            rest -= self.com_jac_joints.fixed_view::<3, 1>(0, c) * *th;
        }
        let vl = rt * rest;
        out[..3].copy_from_slice(vl.as_slice());
        out[3..6].copy_from_slice(w.as_slice());
        out[6..].copy_from_slice(&v_mixed[6..]);
        Ok(())
    }

    /// `T^-T x` in place on a slice of length `nv` (generalized forces in
    /// base coordinates to mixed coordinates; power is preserved).
    #[allow(clippy::indexing_slicing)] // indices below `nv` of buffers sized for the model, inputs checked on entry
    pub(crate) fn inv_transpose_in_place(&self, x: &mut [f64]) {
        let fl = Vec3::new(x[0], x[1], x[2]);
        let rfl = self.rotation * fl;
        let fw = Vec3::new(x[3], x[4], x[5]) - self.com_jac_angular.transpose() * rfl;
        let top = rfl;
        let mid = self.rotation * fw;
        x[..3].copy_from_slice(top.as_slice());
        x[3..6].copy_from_slice(mid.as_slice());
        for (c, xc) in x[6..].iter_mut().enumerate() {
            *xc -= self.com_jac_joints.column(c).dot(&rfl);
        }
    }

    /// `T^-T f`: generalized forces `f` (`nv`, e.g. `tau` with zero base
    /// rows, or `J^T w`) to the mixed coordinates, into `out` (`nv`), so
    /// that `f^T v = out^T V_M`.
    pub fn forces_to_mixed(&self, f: &[f64], out: &mut [f64]) -> Result<()> {
        finite_slice("f", f, self.nv)?;
        length("out", out.len(), self.nv)?;
        out.copy_from_slice(f);
        self.inv_transpose_in_place(out);
        Ok(())
    }

    /// `J T^-1`: a Jacobian `j` (`k x nv`, acting on `v`) to the Jacobian
    /// acting on `V_M` (e.g. the mixed constraint Jacobian `J_cM` of (5.110)),
    /// into the first `k` rows of `out` (at least `k x nv`).
    #[allow(clippy::indexing_slicing)] // indices below `nv` of buffers sized for the model, inputs checked on entry
    pub fn jacobian_to_mixed<S: RawStorage<f64, Dyn, Dyn>>(
        &self,
        j: &Matrix<f64, Dyn, Dyn, S>,
        out: &mut DMatrix<f64>,
    ) -> Result<()> {
        length("jacobian", j.ncols(), self.nv)?;
        length("out", out.ncols(), self.nv)?;
        if out.nrows() < j.nrows() {
            return Err(Error::DimensionMismatch {
                name: "out",
                expected: j.nrows(),
                got: out.nrows(),
            });
        }
        if !j.iter().all(|x| x.is_finite()) {
            return Err(Error::NonFinite { name: "jacobian" });
        }
        for r in 0..j.nrows() {
            let jl = Vec3::new(j[(r, 0)], j[(r, 1)], j[(r, 2)]);
            let jw = Vec3::new(j[(r, 3)], j[(r, 4)], j[(r, 5)]);
            // a = (jl R^T)^T
            let a = self.rotation * jl;
            let b = self.rotation * (jw - self.com_jac_angular.transpose() * a);
            for e in 0..3 {
                out[(r, e)] = a[e];
                out[(r, 3 + e)] = b[e];
            }
            for c in 0..self.nv - 6 {
                out[(r, 6 + c)] = j[(r, 6 + c)] - self.com_jac_joints.column(c).dot(&a);
            }
        }
        Ok(())
    }
}

impl MixedDynamics {
    /// A workspace for `model`; `Error::InvalidSetting` without a floating
    /// base.
    pub fn new(model: &Model) -> Result<MixedDynamics> {
        let transform = MixedTransform::new(model)?;
        let nv = model.nv;
        Ok(MixedDynamics {
            transform,
            mass_matrix: DMatrix::zeros(nv, nv),
            nonlinear: DVector::zeros(nv),
            gravity: DVector::zeros(nv),
        })
    }

    /// Computes `T(q)`, `M_M = T^-T M T^-1`, `h_M = T^-T (h - M T^-1 T_dot v)`
    /// (Coriolis, centrifugal and gravity) and `g_M = T^-T g` at `(q, v)`
    /// (one CRBA, two RNEA passes and one centroidal pass).
    #[allow(clippy::indexing_slicing)] // indices below `nv` of buffers sized for the model, inputs checked on entry
    pub fn compute(&mut self, model: &Model, data: &mut Data, q: &[f64], v: &[f64]) -> Result<()> {
        let t = &mut self.transform;
        t.check_model(model)?;
        check_data(model, data)?;
        finite_slice("v", v, t.nv)?;
        t.update(model, data, q)?;
        let cd = super::centroidal_dynamics(model, data, q, v)?;
        super::crba(model, data, q)?;
        super::nonlinear_effects(model, data, q, v)?;
        super::gravity_torques(model, data, q)?;
        let t = &self.transform;
        // M_M = T^-T (M T^-1): right multiplication row by row, then T^-T
        // column by column.
        t.jacobian_to_mixed(&data.mass_matrix, &mut self.mass_matrix)?;
        for c in 0..t.nv {
            let mut col = self.mass_matrix.column_mut(c);
            t.inv_transpose_in_place(col.as_mut_slice());
        }
        // h_M = T^-T (h - M T^-1 T_dot v), T_dot v = [J_com_dot v; 0; 0] and
        // T^-1 [a_c; 0; 0] = [R^T a_c; 0; 0].
        let a_c = cd.momentum_bias.linear / t.mass;
        let vl = t.rotation.transpose() * a_c;
        for (r, h) in self.nonlinear.iter_mut().enumerate() {
            *h = data.nle[r]
                - (data.mass_matrix[(r, 0)] * vl.x
                    + data.mass_matrix[(r, 1)] * vl.y
                    + data.mass_matrix[(r, 2)] * vl.z);
        }
        t.inv_transpose_in_place(self.nonlinear.as_mut_slice());
        self.gravity.copy_from(&data.gravity_torque);
        t.inv_transpose_in_place(self.gravity.as_mut_slice());
        Ok(())
    }

    /// The transform `T(q)` of the last [`compute`](Self::compute).
    pub fn transform(&self) -> &MixedTransform {
        &self.transform
    }

    /// `M_M = T^-T M T^-1` (`nv x nv`) of the last [`compute`](Self::compute).
    pub fn mass_matrix(&self) -> &DMatrix<f64> {
        &self.mass_matrix
    }

    /// `h_M` (`nv`): nonlinear effects (velocity terms and gravity) in mixed
    /// coordinates; rows `[c_fM + g_f; c_mM; c_thM]` of (5.109), (5.146),
    /// (5.159).
    pub fn nonlinear_effects(&self) -> &DVector<f64> {
        &self.nonlinear
    }

    /// `g_M = T^-T g` (`nv`): `[g_f; 0; 0]`, `g_f = M (0, 0, 9.81)` N.
    pub fn gravity(&self) -> &DVector<f64> {
        &self.gravity
    }

    /// The CRB inertia `M_C = diag(M E, I_C)` (`6 x 6` upper block of `M_M`,
    /// (5.104)).
    pub fn crb_inertia(&self) -> DMatrixView<'_, f64> {
        self.mass_matrix.view((0, 0), (6, 6))
    }

    /// The locked rotational inertia `I_C` about the CoM (kg m^2, world axes).
    pub fn locked_inertia(&self) -> Matrix3<f64> {
        self.mass_matrix.fixed_view::<3, 3>(3, 3).into_owned()
    }

    /// The coupling inertia `H_C` (`3 x (nv - 6)`, (5.91), (5.146), (5.159)).
    pub fn coupling_inertia(&self) -> DMatrixView<'_, f64> {
        self.mass_matrix.view((3, 6), (3, self.transform.nv - 6))
    }

    /// The joint-space block `M_thM` (`(nv - 6) x (nv - 6)`, (5.110), (5.159)).
    pub fn joint_inertia(&self) -> DMatrixView<'_, f64> {
        self.mass_matrix
            .view((6, 6), (self.transform.nv - 6, self.transform.nv - 6))
    }
}
