//! Configuration-space operations on the manifold (Pinocchio's `neutral`,
//! `integrate`, `difference`): the free flyer is integrated on SE(3) with the
//! exponential map of the body twist, continuous joints on the circle.
//!
//! Indices below come from the model (validated at construction) and the
//! slices are checked against `nq` / `nv` on entry.

use super::{JointType, Model};
use crate::error::{finite_slice, length};
use crate::math::float::{atan2, cos, sin, sqrt};
use crate::math::spatial::{Motion, Se3};
use crate::{Error, Result, Vec3};
use nalgebra::{Quaternion, UnitQuaternion};

/// Writes the neutral configuration into `q` (length `nq`; shorter slices
/// are filled as far as they go).
pub fn neutral(model: &Model, q: &mut [f64]) {
    q.iter_mut().for_each(|x| *x = 0.0);
    for j in model.joints.iter().skip(1) {
        match j.kind {
            JointType::FreeFlyer => {
                if let Some(w) = q.get_mut(j.idx_q + 6) {
                    *w = 1.0;
                }
            }
            JointType::RevoluteUnbounded => {
                if let Some(c) = q.get_mut(j.idx_q) {
                    *c = 1.0;
                }
            }
            _ => {}
        }
    }
}

#[allow(clippy::indexing_slicing)] // joint indices and idx_q/idx_v from the model (validated by `Model::from_parts`), slices checked on entry
fn quat(q: &[f64], i: usize) -> UnitQuaternion<f64> {
    UnitQuaternion::from_quaternion(Quaternion::new(q[i + 6], q[i + 3], q[i + 4], q[i + 5]))
}

/// The placement (world from base) of a free flyer whose coordinates start
/// at `q[i]`: position, then the quaternion `(x, y, z, w)`.
#[allow(clippy::indexing_slicing)] // `i + 2 < nq`: a free flyer's coordinates, slices checked on entry
fn base_placement(q: &[f64], i: usize) -> Se3 {
    Se3::new(
        *quat(q, i).to_rotation_matrix().matrix(),
        Vec3::new(q[i], q[i + 1], q[i + 2]),
    )
}

/// `q_out = q (+) v dt`: the configuration reached from `q` by holding the
/// velocity `v` (Pinocchio's convention: base twist in the base frame) for
/// `dt` seconds. Quaternions are renormalized.
#[allow(clippy::indexing_slicing)] // joint indices and idx_q/idx_v from the model (validated by `Model::from_parts`), slices checked on entry
pub fn integrate(model: &Model, q: &[f64], v: &[f64], dt: f64, q_out: &mut [f64]) -> Result<()> {
    finite_slice("q", q, model.nq)?;
    finite_slice("v", v, model.nv)?;
    length("q_out", q_out.len(), model.nq)?;
    if !dt.is_finite() {
        return Err(Error::NonFinite { name: "dt" });
    }
    for j in model.joints.iter().skip(1) {
        let (iq, iv) = (j.idx_q, j.idx_v);
        match j.kind {
            JointType::Universe => {}
            JointType::FreeFlyer => {
                let nu = Motion::new(
                    Vec3::new(v[iv], v[iv + 1], v[iv + 2]) * dt,
                    Vec3::new(v[iv + 3], v[iv + 4], v[iv + 5]) * dt,
                );
                let r0 = quat(q, iq);
                let d = Se3::exp6(&nu);
                let p = Vec3::new(q[iq], q[iq + 1], q[iq + 2]) + r0 * d.translation;
                let r1 = r0 * UnitQuaternion::from_scaled_axis(nu.angular);
                q_out[iq] = p.x;
                q_out[iq + 1] = p.y;
                q_out[iq + 2] = p.z;
                q_out[iq + 3] = r1.i;
                q_out[iq + 4] = r1.j;
                q_out[iq + 5] = r1.k;
                q_out[iq + 6] = r1.w;
            }
            JointType::RevoluteUnbounded => {
                let (c, s) = (q[iq], q[iq + 1]);
                let (cd, sd) = (cos(v[iv] * dt), sin(v[iv] * dt));
                let (c1, s1) = (c * cd - s * sd, s * cd + c * sd);
                let n = sqrt(c1 * c1 + s1 * s1);
                let n = if n > 0.0 { n } else { 1.0 };
                q_out[iq] = c1 / n;
                q_out[iq + 1] = s1 / n;
            }
            JointType::Revolute | JointType::Prismatic => q_out[iq] = q[iq] + v[iv] * dt,
        }
    }
    Ok(())
}

/// `v_out = q1 (-) q0`: the velocity that, held for one second from `q0`,
/// reaches `q1` (inverse of [`integrate`] with `dt = 1`).
#[allow(clippy::indexing_slicing)] // joint indices and idx_q/idx_v from the model (validated by `Model::from_parts`), slices checked on entry
pub fn difference(model: &Model, q0: &[f64], q1: &[f64], v_out: &mut [f64]) -> Result<()> {
    finite_slice("q0", q0, model.nq)?;
    finite_slice("q1", q1, model.nq)?;
    length("v_out", v_out.len(), model.nv)?;
    for j in model.joints.iter().skip(1) {
        let (iq, iv) = (j.idx_q, j.idx_v);
        match j.kind {
            JointType::Universe => {}
            JointType::FreeFlyer => {
                let nu = base_placement(q0, iq)
                    .inverse()
                    .compose(&base_placement(q1, iq))
                    .log6();
                v_out[iv..iv + 3].copy_from_slice(nu.linear.as_slice());
                v_out[iv + 3..iv + 6].copy_from_slice(nu.angular.as_slice());
            }
            JointType::RevoluteUnbounded => {
                let (c0, s0, c1, s1) = (q0[iq], q0[iq + 1], q1[iq], q1[iq + 1]);
                v_out[iv] = atan2(s1 * c0 - c1 * s0, c1 * c0 + s1 * s0);
            }
            JointType::Revolute | JointType::Prismatic => v_out[iv] = q1[iq] - q0[iq],
        }
    }
    Ok(())
}
