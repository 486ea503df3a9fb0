//! Spatial algebra (Featherstone / Pinocchio conventions): motion and force
//! 6-vectors, rigid transforms (SE(3)), the cross operators and spatial
//! inertias.
//!
//! Conventions, exactly as Pinocchio's:
//!
//! - A [`Motion`] (twist) is `[linear; angular]`: `linear` is the velocity of
//!   the point at the frame's origin, `angular` the angular velocity, both in
//!   the frame's axes (m/s, rad/s).
//! - A [`Force`] (wrench) is `[linear; angular]`: force (N) and moment about
//!   the frame's origin (N m), in the frame's axes.
//! - An [`Se3`] `a_from_b` maps coordinates in `b` to coordinates in `a`:
//!   `p_a = R p_b + t` (Pinocchio's `aMb`).
//! - An [`Inertia`] stores the mass, the center of mass in the body frame and
//!   the rotational inertia about the center of mass in the body axes.
//!
//! Everything here is fixed-size, `Copy`, allocation-free and `no_std`.

use crate::Vec3;
use nalgebra::{Matrix3, Matrix4, Matrix6, SVector, UnitQuaternion, Vector6};

/// Six-dimensional vector `[linear; angular]` (motion or force coordinates).
pub type SpatialVector = Vector6<f64>;

/// A spatial motion vector (twist) `[linear; angular]` in some frame: the
/// linear velocity of the point at the frame's origin (m/s) and the angular
/// velocity (rad/s), both in the frame's axes.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Motion {
    /// Linear part (m/s, or m/s^2 for accelerations).
    pub linear: Vec3,
    /// Angular part (rad/s, or rad/s^2 for accelerations).
    pub angular: Vec3,
}

/// A spatial force vector (wrench) `[linear; angular]` in some frame: force
/// (N) and moment about the frame's origin (N m), in the frame's axes. Also
/// used for momenta `[linear; angular]` (kg m/s, kg m^2/s).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Force {
    /// Force (N) or linear momentum.
    pub linear: Vec3,
    /// Moment about the origin (N m) or angular momentum.
    pub angular: Vec3,
}

/// A rigid transform `a_from_b` (Pinocchio's `aMb`): `p_a = rotation * p_b +
/// translation`; `translation` is the origin of `b` in `a` (m).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Se3 {
    /// Rotation matrix whose columns are the axes of `b` in `a`.
    pub rotation: Matrix3<f64>,
    /// Origin of `b` expressed in `a` (m).
    pub translation: Vec3,
}

/// A spatial inertia: mass (kg), center of mass in the body frame (m) and
/// rotational inertia about the center of mass in the body axes (kg m^2).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Inertia {
    /// Mass (kg).
    pub mass: f64,
    /// Center of mass in the body frame (m).
    pub com: Vec3,
    /// Rotational inertia about the center of mass, body axes (kg m^2).
    pub rotational: Matrix3<f64>,
}

/// What twists and wrenches share: both are pairs `[linear; angular]` of
/// 3-vectors in one frame's axes, added, subtracted and scaled part by part.
macro_rules! spatial_pair {
    ($t:ident, $what:literal) => {
        impl $t {
            #[doc = concat!("The zero ", $what, ".")]
            pub const ZERO: $t = $t {
                linear: Vec3::new(0.0, 0.0, 0.0),
                angular: Vec3::new(0.0, 0.0, 0.0),
            };

            #[doc = concat!("A ", $what, " from its linear and angular parts.")]
            #[inline]
            pub fn new(linear: Vec3, angular: Vec3) -> Self {
                Self { linear, angular }
            }

            /// From a 6-vector `[linear; angular]`.
            #[inline]
            pub fn from_vector(v: &SpatialVector) -> Self {
                Self {
                    linear: Vec3::new(v.x, v.y, v.z),
                    angular: Vec3::new(v.w, v.a, v.b),
                }
            }

            /// As a 6-vector `[linear; angular]`.
            #[inline]
            pub fn to_vector(&self) -> SpatialVector {
                SpatialVector::new(
                    self.linear.x,
                    self.linear.y,
                    self.linear.z,
                    self.angular.x,
                    self.angular.y,
                    self.angular.z,
                )
            }

            #[doc = concat!("The scaled ", $what, " `s * self`.")]
            #[inline]
            pub fn scaled(&self, s: f64) -> Self {
                Self {
                    linear: self.linear * s,
                    angular: self.angular * s,
                }
            }
        }

        impl core::ops::Add for $t {
            type Output = $t;
            #[inline]
            fn add(self, o: $t) -> $t {
                $t {
                    linear: self.linear + o.linear,
                    angular: self.angular + o.angular,
                }
            }
        }

        impl core::ops::AddAssign for $t {
            #[inline]
            fn add_assign(&mut self, o: $t) {
                self.linear += o.linear;
                self.angular += o.angular;
            }
        }

        impl core::ops::Sub for $t {
            type Output = $t;
            #[inline]
            fn sub(self, o: $t) -> $t {
                $t {
                    linear: self.linear - o.linear,
                    angular: self.angular - o.angular,
                }
            }
        }
    };
}

spatial_pair!(Motion, "twist");
spatial_pair!(Force, "wrench");

impl Motion {
    /// Motion cross motion `self x m` (Featherstone's `crm(self) m`):
    /// `[w x v_m + v x w_m; w x w_m]`.
    #[inline]
    pub fn cross_motion(&self, m: &Motion) -> Motion {
        Motion {
            linear: self.angular.cross(&m.linear) + self.linear.cross(&m.angular),
            angular: self.angular.cross(&m.angular),
        }
    }

    /// Motion cross force `self x* f` (Featherstone's `crf(self) f`):
    /// `[w x f; w x n + v x f]`.
    #[inline]
    pub fn cross_force(&self, f: &Force) -> Force {
        Force {
            linear: self.angular.cross(&f.linear),
            angular: self.angular.cross(&f.angular) + self.linear.cross(&f.linear),
        }
    }

    /// Power `self . f` (W) of a force on this twist.
    #[inline]
    pub fn dot(&self, f: &Force) -> f64 {
        self.linear.dot(&f.linear) + self.angular.dot(&f.angular)
    }
}

impl Force {
    /// The same wrench with its moment taken about `point` (same axes):
    /// `n_p = n - p x f`.
    #[inline]
    pub fn about_point(&self, point: &Vec3) -> Force {
        Force {
            linear: self.linear,
            angular: self.angular - point.cross(&self.linear),
        }
    }
}

impl Se3 {
    /// The identity transform.
    pub const IDENTITY: Se3 = Se3 {
        rotation: Matrix3::new(1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0),
        translation: Vec3::new(0.0, 0.0, 0.0),
    };

    /// A transform from rotation and translation.
    #[inline]
    pub fn new(rotation: Matrix3<f64>, translation: Vec3) -> Self {
        Self {
            rotation,
            translation,
        }
    }

    /// URDF `<origin xyz rpy>`: `R = Rz(yaw) Ry(pitch) Rx(roll)`.
    pub fn from_xyz_rpy(xyz: [f64; 3], rpy: [f64; 3]) -> Self {
        let r = nalgebra::Rotation3::from_euler_angles(rpy[0], rpy[1], rpy[2]);
        Self {
            rotation: *r.matrix(),
            translation: Vec3::new(xyz[0], xyz[1], xyz[2]),
        }
    }

    /// From a unit quaternion given as `(x, y, z, w)` (Pinocchio's order in
    /// `q`); the quaternion is normalized first.
    pub fn from_translation_quaternion(t: Vec3, x: f64, y: f64, z: f64, w: f64) -> Self {
        let q = UnitQuaternion::from_quaternion(nalgebra::Quaternion::new(w, x, y, z));
        Self {
            rotation: *q.to_rotation_matrix().matrix(),
            translation: t,
        }
    }

    /// Composition `self * o` (`aMc = aMb * bMc`).
    #[inline]
    pub fn compose(&self, o: &Se3) -> Se3 {
        Se3 {
            rotation: self.rotation * o.rotation,
            translation: self.rotation * o.translation + self.translation,
        }
    }

    /// The inverse `b_from_a`.
    #[inline]
    pub fn inverse(&self) -> Se3 {
        let rt = self.rotation.transpose();
        Se3 {
            rotation: rt,
            translation: -(rt * self.translation),
        }
    }

    /// Maps a point of `b` into `a`: `R p + t`.
    #[inline]
    pub fn act_point(&self, p: &Vec3) -> Vec3 {
        self.rotation * p + self.translation
    }

    /// Maps a twist in `b` to `a` (Featherstone's `X`): `w_a = R w`,
    /// `v_a = R v + t x w_a`.
    #[inline]
    pub fn act_motion(&self, m: &Motion) -> Motion {
        let w = self.rotation * m.angular;
        Motion {
            linear: self.rotation * m.linear + self.translation.cross(&w),
            angular: w,
        }
    }

    /// Maps a twist in `a` to `b` (the inverse action).
    #[inline]
    pub fn inv_act_motion(&self, m: &Motion) -> Motion {
        let rt = self.rotation.transpose();
        Motion {
            linear: rt * (m.linear - self.translation.cross(&m.angular)),
            angular: rt * m.angular,
        }
    }

    /// Maps a wrench in `b` to `a`: `f_a = R f`, `n_a = R n + t x f_a`.
    #[inline]
    pub fn act_force(&self, f: &Force) -> Force {
        let fl = self.rotation * f.linear;
        Force {
            linear: fl,
            angular: self.rotation * f.angular + self.translation.cross(&fl),
        }
    }

    /// Maps a wrench in `a` to `b` (the inverse action).
    #[inline]
    pub fn inv_act_force(&self, f: &Force) -> Force {
        let rt = self.rotation.transpose();
        Force {
            linear: rt * f.linear,
            angular: rt * (f.angular - self.translation.cross(&f.linear)),
        }
    }

    /// Expresses an inertia given in `b` in the frame `a`.
    #[inline]
    pub fn act_inertia(&self, y: &Inertia) -> Inertia {
        Inertia {
            mass: y.mass,
            com: self.act_point(&y.com),
            rotational: self.rotation * y.rotational * self.rotation.transpose(),
        }
    }

    /// The 4x4 homogeneous matrix `[R t; 0 1]`.
    pub fn to_homogeneous(&self) -> Matrix4<f64> {
        let mut h = Matrix4::identity();
        h.fixed_view_mut::<3, 3>(0, 0).copy_from(&self.rotation);
        h.fixed_view_mut::<3, 1>(0, 3).copy_from(&self.translation);
        h
    }

    /// The 6x6 motion-transform matrix acting on `[linear; angular]`.
    pub fn action_matrix(&self) -> Matrix6<f64> {
        let mut x = Matrix6::zeros();
        x.fixed_view_mut::<3, 3>(0, 0).copy_from(&self.rotation);
        x.fixed_view_mut::<3, 3>(3, 3).copy_from(&self.rotation);
        x.fixed_view_mut::<3, 3>(0, 3)
            .copy_from(&(self.translation.cross_matrix() * self.rotation));
        x
    }

    /// The exponential map of a twist `nu` (in the body frame) held for unit
    /// time: the transform `exp6(nu)` (Pinocchio's `exp6`).
    pub fn exp6(nu: &Motion) -> Se3 {
        let w = nu.angular;
        let v = nu.linear;
        let t2 = w.norm_squared();
        let t = crate::math::float::sqrt(t2);
        // Coefficients of Rodrigues' formula and of the left Jacobian V.
        let (a, b, c) = if t < 1e-4 {
            (1.0 - t2 / 6.0, 0.5 - t2 / 24.0, 1.0 / 6.0 - t2 / 120.0)
        } else {
            let (s, co) = (crate::math::float::sin(t), crate::math::float::cos(t));
            (s / t, (1.0 - co) / t2, (t - s) / (t2 * t))
        };
        let k = w.cross_matrix();
        let k2 = k * k;
        let rotation = Matrix3::identity() + k * a + k2 * b;
        let vmat = Matrix3::identity() + k * b + k2 * c;
        Se3 {
            rotation,
            translation: vmat * v,
        }
    }

    /// The logarithm of a transform: the body twist `nu` with
    /// `exp6(nu) = self` (Pinocchio's `log6`), rotation angle in `[0, pi]`.
    pub fn log6(&self) -> Motion {
        let w = log3(&self.rotation);
        let t2 = w.norm_squared();
        let t = crate::math::float::sqrt(t2);
        let k = w.cross_matrix();
        // V^-1 = I - K/2 + (1/t^2)(1 - (t sin t)/(2(1 - cos t))) K^2
        let c = if t < 1e-4 {
            1.0 / 12.0 + t2 / 720.0
        } else {
            let (s, co) = (crate::math::float::sin(t), crate::math::float::cos(t));
            (1.0 - t * s / (2.0 * (1.0 - co))) / t2
        };
        let vinv = Matrix3::identity() - k * 0.5 + k * k * c;
        Motion {
            linear: vinv * self.translation,
            angular: w,
        }
    }
}

/// The rotation vector `theta * axis` of a rotation matrix (`log3`), angle in
/// `[0, pi]`.
pub fn log3(r: &Matrix3<f64>) -> Vec3 {
    // sin(theta) axis from the skew part, cos(theta) from the trace: atan2
    // keeps full relative precision at small angles (acos does not).
    let v = Vec3::new(
        r[(2, 1)] - r[(1, 2)],
        r[(0, 2)] - r[(2, 0)],
        r[(1, 0)] - r[(0, 1)],
    ) * 0.5;
    let s = v.norm();
    let c = 0.5 * (r.trace() - 1.0);
    if c > -0.9 {
        let theta = crate::math::float::atan2(s, c);
        if s > 0.0 {
            v * (theta / s)
        } else {
            Vec3::zeros()
        }
    } else {
        // Near pi the skew part vanishes: use the symmetric part.
        nalgebra::Rotation3::from_matrix_unchecked(*r).scaled_axis()
    }
}

impl Inertia {
    /// The zero inertia (a massless body).
    pub const ZERO: Inertia = Inertia {
        mass: 0.0,
        com: Vec3::new(0.0, 0.0, 0.0),
        rotational: Matrix3::new(0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0),
    };

    /// An inertia from mass (kg), center of mass (m, body frame) and the
    /// rotational inertia about the center of mass (kg m^2, body axes).
    #[inline]
    pub fn new(mass: f64, com: Vec3, rotational: Matrix3<f64>) -> Self {
        Self {
            mass,
            com,
            rotational,
        }
    }

    /// Momentum `I nu`: `f = m (v - c x w)`, `n = I_c w + c x f`.
    #[inline]
    pub fn mul_motion(&self, nu: &Motion) -> Force {
        let f = (nu.linear - self.com.cross(&nu.angular)) * self.mass;
        Force {
            linear: f,
            angular: self.rotational * nu.angular + self.com.cross(&f),
        }
    }

    /// Kinetic energy `nu . (I nu) / 2` (J) of a body with twist `nu`.
    #[inline]
    pub fn kinetic_energy(&self, nu: &Motion) -> f64 {
        0.5 * nu.dot(&self.mul_motion(nu))
    }

    /// The rotational inertia about the frame's origin: `I_c + m [c]x^T [c]x`.
    #[inline]
    pub fn rotational_about_origin(&self) -> Matrix3<f64> {
        let s = self.com.cross_matrix();
        self.rotational - s * s * self.mass
    }

    /// The 6x6 matrix acting on `[linear; angular]` twists.
    pub fn matrix(&self) -> Matrix6<f64> {
        let mut m = Matrix6::zeros();
        let s = self.com.cross_matrix() * self.mass;
        m.fixed_view_mut::<3, 3>(0, 0)
            .copy_from(&(Matrix3::identity() * self.mass));
        m.fixed_view_mut::<3, 3>(0, 3).copy_from(&(-s));
        m.fixed_view_mut::<3, 3>(3, 0).copy_from(&s);
        m.fixed_view_mut::<3, 3>(3, 3)
            .copy_from(&self.rotational_about_origin());
        m
    }
}

impl core::ops::Add for Inertia {
    type Output = Inertia;
    /// Composite inertia of two bodies expressed in the same frame.
    fn add(self, o: Inertia) -> Inertia {
        let m = self.mass + o.mass;
        if m <= 0.0 {
            return Inertia {
                mass: 0.0,
                com: Vec3::zeros(),
                rotational: self.rotational + o.rotational,
            };
        }
        let c = (self.com * self.mass + o.com * o.mass) / m;
        let d1 = self.com - c;
        let d2 = o.com - c;
        let s1 = d1.cross_matrix();
        let s2 = d2.cross_matrix();
        Inertia {
            mass: m,
            com: c,
            rotational: self.rotational + o.rotational - s1 * s1 * self.mass - s2 * s2 * o.mass,
        }
    }
}

impl core::ops::AddAssign for Inertia {
    #[inline]
    fn add_assign(&mut self, o: Inertia) {
        *self = *self + o;
    }
}

/// Columns `[linear; angular]` as a 6-vector alias used by Jacobians.
pub type SpatialColumn = SVector<f64, 6>;

#[cfg(test)]
mod tests {
    use super::*;

    fn sample() -> (Se3, Motion, Force, Inertia) {
        let x = Se3::from_xyz_rpy([0.1, -0.2, 0.3], [0.4, -0.5, 0.6]);
        let m = Motion::new(Vec3::new(0.3, 0.1, -0.7), Vec3::new(-0.2, 0.9, 0.4));
        let f = Force::new(Vec3::new(1.0, -2.0, 0.5), Vec3::new(0.2, 0.1, -0.3));
        let i = Inertia::new(
            2.0,
            Vec3::new(0.01, 0.02, -0.03),
            Matrix3::new(0.3, 0.01, 0.0, 0.01, 0.2, 0.02, 0.0, 0.02, 0.25),
        );
        (x, m, f, i)
    }

    #[test]
    fn actions_match_the_6x6_matrices() {
        let (x, m, f, i) = sample();
        let xm = x.action_matrix();
        assert!((x.act_motion(&m).to_vector() - xm * m.to_vector()).norm() < 1e-12);
        // Force transform is X^-T.
        let xf = x.inverse().action_matrix().transpose();
        assert!((x.act_force(&f).to_vector() - xf * f.to_vector()).norm() < 1e-12);
        assert!((x.inv_act_motion(&x.act_motion(&m)).to_vector() - m.to_vector()).norm() < 1e-12);
        assert!((x.inv_act_force(&x.act_force(&f)).to_vector() - f.to_vector()).norm() < 1e-12);
        assert!((i.mul_motion(&m).to_vector() - i.matrix() * m.to_vector()).norm() < 1e-12);
    }

    #[test]
    fn power_is_frame_invariant_and_inertia_transforms_covariantly() {
        let (x, m, f, i) = sample();
        assert!((x.act_motion(&m).dot(&x.act_force(&f)) - m.dot(&f)).abs() < 1e-12);
        let lhs = x.act_inertia(&i).mul_motion(&x.act_motion(&m));
        let rhs = x.act_force(&i.mul_motion(&m));
        assert!((lhs.to_vector() - rhs.to_vector()).norm() < 1e-12);
    }

    #[test]
    fn inertia_sum_equals_matrix_sum() {
        let (x, _, _, i) = sample();
        let j = x.act_inertia(&i);
        assert!(((i + j).matrix() - (i.matrix() + j.matrix())).norm() < 1e-12);
    }

    #[test]
    fn cross_force_is_minus_transpose_of_cross_motion() {
        let (_, m, f, _) = sample();
        let n = Motion::new(Vec3::new(0.5, -0.1, 0.2), Vec3::new(0.3, 0.3, -0.6));
        // (m x n) . f == -n . (m x* f)
        assert!((m.cross_motion(&n).dot(&f) + n.dot(&m.cross_force(&f))).abs() < 1e-12);
    }

    #[test]
    fn exp6_log6_round_trip() {
        let (_, m, _, _) = sample();
        let x = Se3::exp6(&m);
        assert!((x.rotation.transpose() * x.rotation - Matrix3::identity()).norm() < 1e-12);
        let back = x.log6();
        assert!((back.to_vector() - m.to_vector()).norm() < 1e-10);
        let small = m.scaled(1e-6);
        let err = (Se3::exp6(&small).log6().to_vector() - small.to_vector()).norm();
        assert!(err < 1e-14, "small twist round trip error {err}");
        // Near pi (symmetric-part branch of log3).
        let w = Vec3::new(0.3, -0.5, 0.8).normalize() * 3.1;
        let big = Motion::new(Vec3::new(0.1, 0.2, 0.3), w);
        let err = (Se3::exp6(&big).log6().to_vector() - big.to_vector()).norm();
        assert!(err < 1e-9, "near-pi round trip error {err}");
    }
}
