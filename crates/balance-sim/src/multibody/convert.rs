//! Conversions between `balance_core`'s nalgebra types and rapier's glam
//! types (rapier 0.36 uses glam vectors, matrices and poses).

use balance_core::Vec3;
use balance_core::math::spatial::Se3;
use nalgebra::Matrix3;
use rapier3d_f64::glamx::{DMat3, DQuat, DVec3};
use rapier3d_f64::math::Pose;

/// A nalgebra vector as a rapier (glam) vector.
pub(super) fn vec_to_rapier(v: &Vec3) -> DVec3 {
    DVec3::new(v.x, v.y, v.z)
}

/// A rapier (glam) vector as a nalgebra vector.
pub(super) fn vec_from_rapier(v: DVec3) -> Vec3 {
    Vec3::new(v.x, v.y, v.z)
}

/// A nalgebra 3x3 matrix as a rapier (glam, column-major) matrix.
pub(super) fn mat_to_rapier(m: &Matrix3<f64>) -> DMat3 {
    DMat3::from_cols(
        DVec3::new(m[(0, 0)], m[(1, 0)], m[(2, 0)]),
        DVec3::new(m[(0, 1)], m[(1, 1)], m[(2, 1)]),
        DVec3::new(m[(0, 2)], m[(1, 2)], m[(2, 2)]),
    )
}

/// A `balance_core` rigid transform as a rapier pose.
pub(super) fn pose_to_rapier(x: &Se3) -> Pose {
    Pose::from_parts(
        vec_to_rapier(&x.translation),
        DQuat::from_mat3(&mat_to_rapier(&x.rotation)).normalize(),
    )
}
