//! Rigid-body algorithms on a [`Model`], writing into its [`Data`]
//! (Pinocchio's free functions): forward kinematics, frame placements and
//! Jacobians, the classical acceleration bias `J_dot v`, CoM and CoM
//! Jacobian, CRBA, RNEA, nonlinear effects, gravity torques, forward
//! dynamics, kinetic energy and the centroidal momentum map (`A_G`, the
//! chapter's `A_C` of (5.147), with `A_G_dot v`, the CRB inertia `I_C`, the
//! coupling inertia `H_C` and `J_omega = I_C^-1 H_C` of (5.91)).
//!
//! Every function checks the sizes of its inputs (`Error::DimensionMismatch`)
//! and their finiteness (`Error::NonFinite`), checks that `data` was made for
//! a model of the same shape, and allocates nothing. Each function computes
//! the kinematics it needs from `q` (and `v`) itself.
//!
//! Indexing: every index below comes from the model (joint parents precede
//! their children, `idx_q`/`idx_v` are consistent with `nq`/`nv`, validated
//! by [`Model::from_parts`]); input slices and `data` are checked against the
//! model on entry, so no index depends on unchecked caller data.

use super::{Data, Joint, JointType, Model};
use crate::error::finite_slice;
use crate::math::dense::{cholesky_in_place, cholesky_solve};
use crate::math::spatial::{Force, Inertia, Motion, Se3, SpatialVector};
use crate::{Error, Result, Vec3};
use nalgebra::{DMatrix, DVector, Matrix3};

/// Axes in which a frame Jacobian or velocity is expressed (Pinocchio's
/// `ReferenceFrame`); the reference point is always the frame's origin.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ReferenceFrame {
    /// World-aligned axes at the frame origin (`LOCAL_WORLD_ALIGNED`).
    LocalWorldAligned,
    /// The frame's own axes (`LOCAL`).
    Local,
}

/// Centroidal quantities of [`centroidal_dynamics`], all about the CoM in
/// world-aligned axes.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Centroidal {
    /// Center of mass in the world (m).
    pub com: Vec3,
    /// Total mass (kg).
    pub mass: f64,
    /// Momentum `h_G = A_G v` `[linear (kg m/s); angular (kg m^2/s)]`.
    pub momentum: Force,
    /// `A_G_dot v`: momentum rate at zero acceleration `[N; N m]`.
    pub momentum_bias: Force,
    /// CRB (locked-joint) rotational inertia `I_C` about the CoM (kg m^2).
    pub locked_inertia: Matrix3<f64>,
    /// System angular velocity `omega_C = I_C^-1 L_C` (4.87) (rad/s).
    pub system_angular_velocity: Vec3,
}

/// A spatial inertia about the origin of the frame it is expressed in, as
/// the ten numbers of its 6x6 matrix `[m E, -[h]x; [h]x, I_o]`: mass `m`
/// (kg), first moment `h = m c` (kg m) and the rotational inertia about the
/// origin `I_o` (kg m^2, symmetric, stored `xx xy xz yy yz zz`). Unlike the
/// (mass, CoM, inertia about the CoM) form of [`Inertia`], composite
/// inertias add entry by entry, and the product with a twist needs no
/// parallel-axis terms.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct OriginInertia {
    mass: f64,
    first_moment: Vec3,
    rot: [f64; 6],
}

impl OriginInertia {
    pub(crate) const ZERO: OriginInertia = OriginInertia {
        mass: 0.0,
        first_moment: Vec3::new(0.0, 0.0, 0.0),
        rot: [0.0; 6],
    };

    /// The body inertia `y` (body frame) expressed in the frame where the
    /// body frame is placed at `o`.
    #[inline(always)]
    #[allow(clippy::indexing_slicing)] // indices from the model (validated by `Model::from_parts`), `data` and inputs checked against it on entry
    fn from_body(o: &Se3, y: &Inertia) -> OriginInertia {
        let r = &o.rotation;
        let m = y.mass;
        let c = r * y.com + o.translation;
        // R I_c R^T (symmetric: six entries of (R I_c) R^T).
        let a = r * y.rotational;
        let e = |i: usize, k: usize| {
            a[(i, 0)] * r[(k, 0)] + a[(i, 1)] * r[(k, 1)] + a[(i, 2)] * r[(k, 2)]
        };
        let (xx, yy, zz) = (c.x * c.x, c.y * c.y, c.z * c.z);
        OriginInertia {
            mass: m,
            first_moment: c * m,
            rot: [
                e(0, 0) + m * (yy + zz),
                e(0, 1) - m * c.x * c.y,
                e(0, 2) - m * c.x * c.z,
                e(1, 1) + m * (xx + zz),
                e(1, 2) - m * c.y * c.z,
                e(2, 2) + m * (xx + yy),
            ],
        }
    }

    #[inline(always)]
    fn add(&mut self, o: &OriginInertia) {
        self.mass += o.mass;
        self.first_moment += o.first_moment;
        for (a, b) in self.rot.iter_mut().zip(o.rot.iter()) {
            *a += b;
        }
    }

    /// `I_o w`.
    #[inline(always)]
    fn rot_mul(&self, w: &Vec3) -> Vec3 {
        let i = &self.rot;
        Vec3::new(
            i[0] * w.x + i[1] * w.y + i[2] * w.z,
            i[1] * w.x + i[3] * w.y + i[4] * w.z,
            i[2] * w.x + i[4] * w.y + i[5] * w.z,
        )
    }

    /// Momentum `Y nu`: `f = m v - h x w`, `n = I_o w + h x v`.
    #[inline(always)]
    fn mul_motion(&self, nu: &Motion) -> Force {
        Force {
            linear: nu.linear * self.mass - self.first_moment.cross(&nu.angular),
            angular: self.rot_mul(&nu.angular) + self.first_moment.cross(&nu.linear),
        }
    }

    /// The (mass, CoM, inertia about the CoM) form.
    fn to_inertia(self) -> Inertia {
        let m = self.mass;
        if m <= 0.0 {
            return Inertia::ZERO;
        }
        let c = self.first_moment / m;
        let i = &self.rot;
        let (xx, yy, zz) = (c.x * c.x, c.y * c.y, c.z * c.z);
        let xy = i[1] + m * c.x * c.y;
        let xz = i[2] + m * c.x * c.z;
        let yz = i[4] + m * c.y * c.z;
        Inertia::new(
            m,
            c,
            Matrix3::new(
                i[0] - m * (yy + zz),
                xy,
                xz,
                xy,
                i[3] - m * (xx + zz),
                yz,
                xz,
                yz,
                i[5] - m * (xx + yy),
            ),
        )
    }
}

// ---------------------------------------------------------------- checks

pub(crate) fn check_data(model: &Model, data: &Data) -> Result<()> {
    if data.nq != model.nq
        || data.nv != model.nv
        || data.parent_from_joint.len() != model.njoints()
        || data.world_from_frame.len() != model.frames.len()
    {
        return Err(Error::DimensionMismatch {
            name: "data",
            expected: model.nv,
            got: data.nv,
        });
    }
    Ok(())
}

/// The entry checks of an algorithm at `(q, v)`: `data` created for
/// `model` ([`check_data`]), `q` of length `nq` and `v` of length `nv`,
/// both finite.
#[inline]
pub(crate) fn check_state(model: &Model, data: &Data, q: &[f64], v: &[f64]) -> Result<()> {
    check_data(model, data)?;
    finite_slice("q", q, model.nq)?;
    finite_slice("v", v, model.nv)
}

pub(crate) fn check_frame(model: &Model, frame: usize) -> Result<()> {
    if frame < model.frames.len() {
        Ok(())
    } else {
        Err(Error::DimensionMismatch {
            name: "frame",
            expected: model.frames.len(),
            got: frame,
        })
    }
}

// ------------------------------------------------------- joint primitives

/// A one-DoF joint axis that is (plus or minus) a coordinate axis of the
/// joint frame (Pinocchio's `RevoluteX/Y/Z`): the joint rotation, the motion
/// subspace and its projections become component picks. The sign is the
/// axis' component (`+1` or `-1`).
#[derive(Clone, Copy)]
enum Axis {
    X(f64),
    Y(f64),
    Z(f64),
    Other,
}

/// Classifies a unit axis (exact comparisons: URDF axes like `0 1 0`).
#[inline(always)]
fn classify(a: &Vec3) -> Axis {
    let unit = |x: f64| x == 1.0 || x == -1.0;
    if a.y == 0.0 && a.z == 0.0 && unit(a.x) {
        Axis::X(a.x)
    } else if a.x == 0.0 && a.z == 0.0 && unit(a.y) {
        Axis::Y(a.y)
    } else if a.x == 0.0 && a.y == 0.0 && unit(a.z) {
        Axis::Z(a.z)
    } else {
        Axis::Other
    }
}

/// `r * rot(axis, angle)` for the angle with cosine `c`, sine `s`: for a
/// coordinate axis only two columns of `r` mix (12 multiplications instead
/// of building the rotation and a 27-multiplication product).
#[inline(always)]
fn rotate_about(r: &Matrix3<f64>, axis: &Vec3, c: f64, s: f64) -> Matrix3<f64> {
    let c0 = r.column(0).into_owned();
    let c1 = r.column(1).into_owned();
    let c2 = r.column(2).into_owned();
    match classify(axis) {
        Axis::X(sg) => {
            let s = s * sg;
            Matrix3::from_columns(&[c0, c1 * c + c2 * s, c2 * c - c1 * s])
        }
        Axis::Y(sg) => {
            let s = s * sg;
            Matrix3::from_columns(&[c0 * c - c2 * s, c1, c0 * s + c2 * c])
        }
        Axis::Z(sg) => {
            let s = s * sg;
            Matrix3::from_columns(&[c0 * c + c1 * s, c1 * c - c0 * s, c2])
        }
        Axis::Other => r * axis_rotation(axis, c, s),
    }
}

/// `r * axis` (a column pick for a coordinate axis).
#[inline(always)]
fn rotate_axis(r: &Matrix3<f64>, axis: &Vec3) -> Vec3 {
    match classify(axis) {
        Axis::X(sg) => r.column(0) * sg,
        Axis::Y(sg) => r.column(1) * sg,
        Axis::Z(sg) => r.column(2) * sg,
        Axis::Other => r * axis,
    }
}

/// Identity rotation (joint placements are mostly unrotated in URDFs).
const IDENTITY3: Matrix3<f64> = Se3::IDENTITY.rotation;

/// `rot(axis, angle)` for the angle with cosine `c`, sine `s` (built
/// directly for a coordinate axis).
#[inline(always)]
fn rotation_about(axis: &Vec3, c: f64, s: f64) -> Matrix3<f64> {
    match classify(axis) {
        Axis::X(sg) => {
            let s = s * sg;
            Matrix3::new(1.0, 0.0, 0.0, 0.0, c, -s, 0.0, s, c)
        }
        Axis::Y(sg) => {
            let s = s * sg;
            Matrix3::new(c, 0.0, s, 0.0, 1.0, 0.0, -s, 0.0, c)
        }
        Axis::Z(sg) => {
            let s = s * sg;
            Matrix3::new(c, -s, 0.0, s, c, 0.0, 0.0, 0.0, 1.0)
        }
        Axis::Other => axis_rotation(axis, c, s),
    }
}

/// Cosine and sine of a revolute joint's angle.
#[inline(always)]
#[allow(clippy::indexing_slicing)] // indices from the model (validated by `Model::from_parts`), `data` and inputs checked against it on entry
fn cos_sin(j: &Joint, q: &[f64]) -> (f64, f64) {
    let iq = j.idx_q;
    if j.kind == JointType::RevoluteUnbounded {
        (q[iq], q[iq + 1])
    } else {
        let (s, c) = super::trig::sin_cos(q[iq]);
        (c, s)
    }
}

/// `parent_from_joint` at joint coordinates `q[idx_q..]`.
#[inline(always)]
#[allow(clippy::indexing_slicing)] // indices from the model (validated by `Model::from_parts`), `data` and inputs checked against it on entry
fn joint_transform(j: &Joint, q: &[f64]) -> Se3 {
    let p = &j.placement;
    let iq = j.idx_q;
    match j.kind {
        JointType::Universe => *p,
        JointType::FreeFlyer => p.compose(&Se3::from_translation_quaternion(
            Vec3::new(q[iq], q[iq + 1], q[iq + 2]),
            q[iq + 3],
            q[iq + 4],
            q[iq + 5],
            q[iq + 6],
        )),
        JointType::Revolute | JointType::RevoluteUnbounded => {
            let (c, s) = cos_sin(j, q);
            let r = if p.rotation == IDENTITY3 {
                rotation_about(&j.axis, c, s)
            } else {
                rotate_about(&p.rotation, &j.axis, c, s)
            };
            Se3::new(r, p.translation)
        }
        JointType::Prismatic => Se3::new(
            p.rotation,
            p.translation + rotate_axis(&p.rotation, &j.axis) * q[iq],
        ),
    }
}

/// `parent_from_joint` and `world_from_joint` of joint `j` whose parent is
/// placed at `op`: for a revolute joint with an unrotated placement, the
/// world rotation is `op.R rot(axis, q)` (two columns mix) instead of a
/// full 3x3 product.
#[inline(always)]
fn joint_placements(j: &Joint, q: &[f64], op: &Se3) -> (Se3, Se3) {
    let p = &j.placement;
    match j.kind {
        JointType::Revolute | JointType::RevoluteUnbounded if p.rotation == IDENTITY3 => {
            let (c, s) = cos_sin(j, q);
            let li = Se3::new(rotation_about(&j.axis, c, s), p.translation);
            let o = Se3::new(
                rotate_about(&op.rotation, &j.axis, c, s),
                op.act_point(&p.translation),
            );
            (li, o)
        }
        _ => {
            let li = joint_transform(j, q);
            let o = op.compose(&li);
            (li, o)
        }
    }
}

/// Rotation about the unit `axis` by the angle with cosine `c`, sine `s`.
#[inline(always)]
fn axis_rotation(a: &Vec3, c: f64, s: f64) -> Matrix3<f64> {
    let k = 1.0 - c;
    let (x, y, z) = (a.x, a.y, a.z);
    Matrix3::new(
        c + k * x * x,
        k * x * y - s * z,
        k * x * z + s * y,
        k * x * y + s * z,
        c + k * y * y,
        k * y * z - s * x,
        k * x * z - s * y,
        k * y * z + s * x,
        c + k * z * z,
    )
}

/// Motion subspace column of a one-DoF joint, in the joint frame.
#[inline(always)]
fn subspace(j: &Joint) -> Motion {
    match j.kind {
        JointType::Prismatic => Motion::new(j.axis, Vec3::zeros()),
        _ => Motion::new(Vec3::zeros(), j.axis),
    }
}

/// Joint twist `S qdot` in the joint frame.
#[inline]
#[allow(clippy::indexing_slicing)] // indices from the model (validated by `Model::from_parts`), `data` and inputs checked against it on entry
pub(crate) fn joint_twist(j: &Joint, v: &[f64]) -> Motion {
    let iv = j.idx_v;
    match j.kind {
        JointType::Universe => Motion::ZERO,
        JointType::FreeFlyer => Motion::new(
            Vec3::new(v[iv], v[iv + 1], v[iv + 2]),
            Vec3::new(v[iv + 3], v[iv + 4], v[iv + 5]),
        ),
        _ => subspace(j).scaled(v[iv]),
    }
}

/// `m + S x` for a one-DoF joint (a component add for a coordinate axis);
/// `m + x` itself (6 entries of `x`) for a free flyer.
#[inline(always)]
#[allow(clippy::indexing_slicing)] // indices from the model (validated by `Model::from_parts`), `data` and inputs checked against it on entry
fn add_joint_motion(j: &Joint, m: &mut Motion, x: &[f64]) {
    let iv = j.idx_v;
    match j.kind {
        JointType::Universe => {}
        JointType::FreeFlyer => {
            m.linear += Vec3::new(x[iv], x[iv + 1], x[iv + 2]);
            m.angular += Vec3::new(x[iv + 3], x[iv + 4], x[iv + 5]);
        }
        JointType::Prismatic => m.linear += j.axis * x[iv],
        JointType::Revolute | JointType::RevoluteUnbounded => match classify(&j.axis) {
            Axis::X(sg) => m.angular.x += sg * x[iv],
            Axis::Y(sg) => m.angular.y += sg * x[iv],
            Axis::Z(sg) => m.angular.z += sg * x[iv],
            Axis::Other => m.angular += j.axis * x[iv],
        },
    }
}

/// `m x (S x)` (motion cross motion with the joint twist).
#[inline(always)]
#[allow(clippy::indexing_slicing)] // indices from the model (validated by `Model::from_parts`), `data` and inputs checked against it on entry
fn cross_joint_motion(m: &Motion, j: &Joint, x: &[f64]) -> Motion {
    let iv = j.idx_v;
    // a x (k e_x) = k (0, a.z, -a.y), and cyclically.
    let cx = |a: &Vec3, k: f64| Vec3::new(0.0, a.z * k, -a.y * k);
    let cy = |a: &Vec3, k: f64| Vec3::new(-a.z * k, 0.0, a.x * k);
    let cz = |a: &Vec3, k: f64| Vec3::new(a.y * k, -a.x * k, 0.0);
    match (j.kind, classify(&j.axis)) {
        (JointType::Revolute | JointType::RevoluteUnbounded, Axis::X(sg)) => {
            let k = sg * x[iv];
            Motion::new(cx(&m.linear, k), cx(&m.angular, k))
        }
        (JointType::Revolute | JointType::RevoluteUnbounded, Axis::Y(sg)) => {
            let k = sg * x[iv];
            Motion::new(cy(&m.linear, k), cy(&m.angular, k))
        }
        (JointType::Revolute | JointType::RevoluteUnbounded, Axis::Z(sg)) => {
            let k = sg * x[iv];
            Motion::new(cz(&m.linear, k), cz(&m.angular, k))
        }
        _ => m.cross_motion(&joint_twist(j, x)),
    }
}

/// `S^T f` written into `out[idx_v..]`.
#[inline(always)]
#[allow(clippy::indexing_slicing)] // indices from the model (validated by `Model::from_parts`), `data` and inputs checked against it on entry
fn project_force(j: &Joint, f: &Force, out: &mut [f64]) {
    let iv = j.idx_v;
    match j.kind {
        JointType::Universe => {}
        JointType::FreeFlyer => {
            out[iv..iv + 3].copy_from_slice(f.linear.as_slice());
            out[iv + 3..iv + 6].copy_from_slice(f.angular.as_slice());
        }
        JointType::Prismatic => out[iv] = j.axis.dot(&f.linear),
        JointType::Revolute | JointType::RevoluteUnbounded => {
            out[iv] = match classify(&j.axis) {
                Axis::X(sg) => sg * f.angular.x,
                Axis::Y(sg) => sg * f.angular.y,
                Axis::Z(sg) => sg * f.angular.z,
                Axis::Other => j.axis.dot(&f.angular),
            }
        }
    }
}

// ---------------------------------------------------------- kinematics

#[allow(clippy::indexing_slicing)] // indices from the model (validated by `Model::from_parts`), `data` and inputs checked against it on entry
pub(crate) fn fk_positions(model: &Model, data: &mut Data, q: &[f64]) {
    for (i, j) in model.joints.iter().enumerate().skip(1) {
        let (li, o) = joint_placements(j, q, &data.world_from_joint[j.parent]);
        data.parent_from_joint[i] = li;
        data.world_from_joint[i] = o;
    }
}

#[allow(clippy::indexing_slicing)] // indices from the model (validated by `Model::from_parts`), `data` and inputs checked against it on entry
pub(crate) fn fk_frames(model: &Model, data: &mut Data) {
    for (f, o) in model.frames.iter().zip(data.world_from_frame.iter_mut()) {
        let oj = &data.world_from_joint[f.parent_joint];
        // Most frames are the child link of their joint (identity placement).
        *o = if f.placement == Se3::IDENTITY {
            *oj
        } else {
            oj.compose(&f.placement)
        };
    }
}

#[allow(clippy::indexing_slicing)] // indices from the model (validated by `Model::from_parts`), `data` and inputs checked against it on entry
fn fk_velocities(model: &Model, data: &mut Data, v: &[f64]) {
    data.joint_velocity[0] = Motion::ZERO;
    for (i, j) in model.joints.iter().enumerate().skip(1) {
        let vp = data.joint_velocity[j.parent];
        data.joint_velocity[i] = data.parent_from_joint[i].inv_act_motion(&vp) + joint_twist(j, v);
    }
}

/// Joint twists and bias accelerations (`v_dot = 0`, no gravity) in the
/// joint frames, into `data.joint_velocity` / `data.joint_acceleration`,
/// from the placements of [`fk_positions`].
#[allow(clippy::indexing_slicing)] // indices from the model (validated by `Model::from_parts`), `data` and inputs checked against it on entry
pub(crate) fn bias_accelerations(model: &Model, data: &mut Data, v: &[f64]) {
    data.joint_velocity[0] = Motion::ZERO;
    data.joint_acceleration[0] = Motion::ZERO;
    for (i, j) in model.joints.iter().enumerate().skip(1) {
        let li = data.parent_from_joint[i];
        let vj = joint_twist(j, v);
        let vi = li.inv_act_motion(&data.joint_velocity[j.parent]) + vj;
        data.joint_velocity[i] = vi;
        data.joint_acceleration[i] =
            li.inv_act_motion(&data.joint_acceleration[j.parent]) + vi.cross_motion(&vj);
    }
}

/// World-frame joint Jacobian columns (Pinocchio's `computeJointJacobians`).
#[allow(clippy::indexing_slicing)] // indices from the model (validated by `Model::from_parts`), `data` and inputs checked against it on entry
pub(crate) fn joint_jacobians(model: &Model, data: &mut Data) {
    for (i, j) in model.joints.iter().enumerate().skip(1) {
        let o = data.world_from_joint[i];
        let iv = j.idx_v;
        match j.kind {
            JointType::Universe => {}
            JointType::FreeFlyer => {
                for k in 0..3 {
                    let e = o.rotation.column(k).into_owned();
                    data.joint_jacobian_columns[iv + k] = Motion::new(e, Vec3::zeros());
                    data.joint_jacobian_columns[iv + 3 + k] =
                        Motion::new(o.translation.cross(&e), e);
                }
            }
            JointType::Prismatic => {
                data.joint_jacobian_columns[iv] =
                    Motion::new(rotate_axis(&o.rotation, &j.axis), Vec3::zeros());
            }
            JointType::Revolute | JointType::RevoluteUnbounded => {
                let a = rotate_axis(&o.rotation, &j.axis);
                data.joint_jacobian_columns[iv] = Motion::new(o.translation.cross(&a), a);
            }
        }
    }
}

/// Forward kinematics: `parent_from_joint`, `world_from_joint` and
/// `world_from_frame` at `q` (length `nq`).
pub fn forward_kinematics(model: &Model, data: &mut Data, q: &[f64]) -> Result<()> {
    check_data(model, data)?;
    finite_slice("q", q, model.nq)?;
    fk_positions(model, data, q);
    fk_frames(model, data);
    Ok(())
}

/// World placement (`world_from_frame`, Pinocchio's `oMf`) of frame `frame`
/// at `q`.
#[allow(clippy::indexing_slicing)] // indices from the model (validated by `Model::from_parts`), `data` and inputs checked against it on entry
pub fn frame_placement<'a>(
    model: &Model,
    data: &'a mut Data,
    q: &[f64],
    frame: usize,
) -> Result<&'a Se3> {
    check_frame(model, frame)?;
    forward_kinematics(model, data, q)?;
    Ok(&data.world_from_frame[frame])
}

/// The entry of the frame algorithms at `(q, v)`: the checks, the joint
/// placements ([`fk_positions`]) and the frame.
#[allow(clippy::indexing_slicing)] // `frame` checked against the model first
fn frame_at<'m>(
    model: &'m Model,
    data: &mut Data,
    q: &[f64],
    v: &[f64],
    frame: usize,
) -> Result<&'m super::Frame> {
    check_frame(model, frame)?;
    check_state(model, data, q, v)?;
    fk_positions(model, data, q);
    Ok(&model.frames[frame])
}

/// Twist of frame `frame` at `(q, v)`: velocity of its origin and angular
/// velocity, in `reference` axes.
#[allow(clippy::indexing_slicing)] // indices from the model (validated by `Model::from_parts`), `data` and inputs checked against it on entry
pub fn frame_velocity(
    model: &Model,
    data: &mut Data,
    q: &[f64],
    v: &[f64],
    frame: usize,
    reference: ReferenceFrame,
) -> Result<Motion> {
    let f = frame_at(model, data, q, v, frame)?;
    fk_velocities(model, data, v);
    let vl = f
        .placement
        .inv_act_motion(&data.joint_velocity[f.parent_joint]);
    Ok(match reference {
        ReferenceFrame::Local => vl,
        ReferenceFrame::LocalWorldAligned => {
            let r = data.world_from_joint[f.parent_joint].rotation * f.placement.rotation;
            Motion::new(r * vl.linear, r * vl.angular)
        }
    })
}

/// Jacobian (`6 x nv`, rows `[linear; angular]`) of frame `frame` at `q`:
/// maps `v` to the frame twist at its origin, in `reference` axes.
#[allow(clippy::indexing_slicing)] // indices from the model (validated by `Model::from_parts`), `data` and inputs checked against it on entry
pub fn frame_jacobian<'a>(
    model: &Model,
    data: &'a mut Data,
    q: &[f64],
    frame: usize,
    reference: ReferenceFrame,
) -> Result<&'a DMatrix<f64>> {
    check_frame(model, frame)?;
    forward_kinematics(model, data, q)?;
    joint_jacobians(model, data);
    let f = &model.frames[frame];
    let o = data.world_from_frame[frame];
    let rt = o.rotation.transpose();
    data.frame_jacobian.fill(0.0);
    let mut i = f.parent_joint;
    while i > 0 {
        let j = &model.joints[i];
        for k in j.idx_v..j.idx_v + j.kind.nv() {
            let c = data.joint_jacobian_columns[k];
            let mut lin = c.linear + c.angular.cross(&o.translation);
            let mut ang = c.angular;
            if reference == ReferenceFrame::Local {
                lin = rt * lin;
                ang = rt * ang;
            }
            for r in 0..3 {
                data.frame_jacobian[(r, k)] = lin[r];
                data.frame_jacobian[(r + 3, k)] = ang[r];
            }
        }
        i = j.parent;
    }
    Ok(&data.frame_jacobian)
}

/// The classical acceleration bias `J_dot v` of frame `frame` at `(q, v)`
/// for the world-aligned Jacobian of [`frame_jacobian`]: `[p_ddot; omega_dot]`
/// of the frame origin when `v_dot = 0` (no gravity), world axes. Together
/// with `J`, `[p_ddot; omega_dot] = J v_dot + J_dot v`.
#[allow(clippy::indexing_slicing)] // indices from the model (validated by `Model::from_parts`), `data` and inputs checked against it on entry
pub fn frame_jdot_v(
    model: &Model,
    data: &mut Data,
    q: &[f64],
    v: &[f64],
    frame: usize,
) -> Result<SpatialVector> {
    let f = frame_at(model, data, q, v, frame)?;
    bias_accelerations(model, data, v);
    let vf = f
        .placement
        .inv_act_motion(&data.joint_velocity[f.parent_joint]);
    let af = f
        .placement
        .inv_act_motion(&data.joint_acceleration[f.parent_joint]);
    let r = data.world_from_joint[f.parent_joint].rotation * f.placement.rotation;
    let lin = r * (af.linear + vf.angular.cross(&vf.linear));
    let ang = r * af.angular;
    Ok(SpatialVector::new(lin.x, lin.y, lin.z, ang.x, ang.y, ang.z))
}

// ------------------------------------------------------------- CoM

#[allow(clippy::indexing_slicing)] // indices from the model (validated by `Model::from_parts`), `data` and inputs checked against it on entry
fn subtree_com(model: &Model, data: &mut Data) {
    for (i, j) in model.joints.iter().enumerate() {
        if i == 0 {
            data.subtree_mass[0] = 0.0;
            data.subtree_mass_com[0] = Vec3::zeros();
            continue;
        }
        data.subtree_mass[i] = j.inertia.mass;
        data.subtree_mass_com[i] =
            data.world_from_joint[i].act_point(&j.inertia.com) * j.inertia.mass;
    }
    for (i, j) in model.joints.iter().enumerate().skip(1).rev() {
        let (m, mc) = (data.subtree_mass[i], data.subtree_mass_com[i]);
        data.subtree_mass[j.parent] += m;
        data.subtree_mass_com[j.parent] += mc;
    }
    let m = data.subtree_mass[0];
    data.com = if m > 0.0 {
        data.subtree_mass_com[0] / m
    } else {
        Vec3::zeros()
    };
}

/// Center of mass (m, world) at `q`; also fills the subtree masses.
pub fn center_of_mass<'a>(model: &Model, data: &'a mut Data, q: &[f64]) -> Result<&'a Vec3> {
    forward_kinematics(model, data, q)?;
    subtree_com(model, data);
    Ok(&data.com)
}

/// CoM velocity (m/s, world) at `(q, v)`; also updates `data.com`.
#[allow(clippy::indexing_slicing)] // indices from the model (validated by `Model::from_parts`), `data` and inputs checked against it on entry
pub fn center_of_mass_velocity<'a>(
    model: &Model,
    data: &'a mut Data,
    q: &[f64],
    v: &[f64],
) -> Result<&'a Vec3> {
    finite_slice("v", v, model.nv)?;
    forward_kinematics(model, data, q)?;
    fk_velocities(model, data, v);
    subtree_com(model, data);
    let mut mv = Vec3::zeros();
    for (i, j) in model.joints.iter().enumerate().skip(1) {
        let vi = data.joint_velocity[i];
        let local = vi.linear + vi.angular.cross(&j.inertia.com);
        mv += data.world_from_joint[i].rotation * local * j.inertia.mass;
    }
    let m = data.subtree_mass[0];
    data.com_velocity = if m > 0.0 { mv / m } else { Vec3::zeros() };
    Ok(&data.com_velocity)
}

/// CoM Jacobian (`3 x nv`, world axes) at `q`: `c_dot = J_com v`.
#[allow(clippy::indexing_slicing)] // indices from the model (validated by `Model::from_parts`), `data` and inputs checked against it on entry
pub fn com_jacobian<'a>(model: &Model, data: &'a mut Data, q: &[f64]) -> Result<&'a DMatrix<f64>> {
    forward_kinematics(model, data, q)?;
    subtree_com(model, data);
    joint_jacobians(model, data);
    let m = data.subtree_mass[0];
    let inv = if m > 0.0 { 1.0 / m } else { 0.0 };
    for (i, j) in model.joints.iter().enumerate().skip(1) {
        let (ms, mc) = (data.subtree_mass[i], data.subtree_mass_com[i]);
        for k in j.idx_v..j.idx_v + j.kind.nv() {
            let c = data.joint_jacobian_columns[k];
            let col = (c.linear * ms + c.angular.cross(&mc)) * inv;
            for r in 0..3 {
                data.com_jacobian[(r, k)] = col[r];
            }
        }
    }
    Ok(&data.com_jacobian)
}

// ------------------------------------------------------------- dynamics

#[derive(Clone, Copy, PartialEq, Eq)]
enum Target {
    Tau,
    Nle,
    Gravity,
}

/// RNEA core: `v`/`a` of `None` mean zero; `gravity` false drops it.
#[allow(clippy::indexing_slicing)] // indices from the model (validated by `Model::from_parts`), `data` and inputs checked against it on entry
fn rnea_impl(
    model: &Model,
    data: &mut Data,
    q: &[f64],
    v: Option<&[f64]>,
    a: Option<&[f64]>,
    gravity: bool,
    target: Target,
) {
    data.joint_velocity[0] = Motion::ZERO;
    data.joint_acceleration[0] = if gravity {
        Motion::new(-model.gravity, Vec3::zeros())
    } else {
        Motion::ZERO
    };
    for (i, j) in model.joints.iter().enumerate().skip(1) {
        let li = joint_transform(j, q);
        data.parent_from_joint[i] = li;
        let y = &j.inertia;
        let mut ai = li.inv_act_motion(&data.joint_acceleration[j.parent]);
        if let Some(a) = a {
            add_joint_motion(j, &mut ai, a);
        }
        let f = if let Some(v) = v {
            let mut vi = li.inv_act_motion(&data.joint_velocity[j.parent]);
            add_joint_motion(j, &mut vi, v);
            data.joint_velocity[i] = vi;
            ai += cross_joint_motion(&vi, j, v);
            y.mul_motion(&ai) + vi.cross_force(&y.mul_motion(&vi))
        } else {
            y.mul_motion(&ai)
        };
        data.joint_acceleration[i] = ai;
        data.joint_force[i] = f;
    }
    data.joint_force[0] = Force::ZERO;
    let out = match target {
        Target::Tau => data.tau.as_mut_slice(),
        Target::Nle => data.nle.as_mut_slice(),
        Target::Gravity => data.gravity_torque.as_mut_slice(),
    };
    for (i, j) in model.joints.iter().enumerate().skip(1).rev() {
        let f = data.joint_force[i];
        project_force(j, &f, out);
        let fp = data.parent_from_joint[i].act_force(&f);
        data.joint_force[j.parent] += fp;
    }
}

/// Inverse dynamics by RNEA: `tau = M(q) a + h(q, v)` (N m / N), O(n).
pub fn rnea<'a>(
    model: &Model,
    data: &'a mut Data,
    q: &[f64],
    v: &[f64],
    a: &[f64],
) -> Result<&'a DVector<f64>> {
    check_state(model, data, q, v)?;
    finite_slice("a", a, model.nv)?;
    rnea_impl(model, data, q, Some(v), Some(a), true, Target::Tau);
    Ok(&data.tau)
}

/// Nonlinear effects `h(q, v) = C(q, v) v + g(q)` (Coriolis, centrifugal
/// and gravity), into `data.nle`.
pub fn nonlinear_effects<'a>(
    model: &Model,
    data: &'a mut Data,
    q: &[f64],
    v: &[f64],
) -> Result<&'a DVector<f64>> {
    check_state(model, data, q, v)?;
    rnea_impl(model, data, q, Some(v), None, true, Target::Nle);
    Ok(&data.nle)
}

/// Generalized gravity `g(q)`, into `data.gravity_torque`.
pub fn gravity_torques<'a>(
    model: &Model,
    data: &'a mut Data,
    q: &[f64],
) -> Result<&'a DVector<f64>> {
    check_data(model, data)?;
    finite_slice("q", q, model.nq)?;
    rnea_impl(model, data, q, None, None, true, Target::Gravity);
    Ok(&data.gravity_torque)
}

/// Composite inertias in the world, about the world origin
/// (`data.composite_origin`); the whole robot's also in the (mass, CoM,
/// inertia about the CoM) form in `data.composite_inertia_world[0]`.
#[allow(clippy::indexing_slicing)] // indices from the model (validated by `Model::from_parts`), `data` and inputs checked against it on entry
fn composite_inertias(model: &Model, data: &mut Data) {
    data.composite_origin[0] = OriginInertia::ZERO;
    for (i, j) in model.joints.iter().enumerate().skip(1) {
        data.composite_origin[i] = OriginInertia::from_body(&data.world_from_joint[i], &j.inertia);
    }
    for (i, j) in model.joints.iter().enumerate().skip(1).rev() {
        let y = data.composite_origin[i];
        data.composite_origin[j.parent].add(&y);
    }
    data.composite_inertia_world[0] = data.composite_origin[0].to_inertia();
}

/// Velocity-coordinate counts of the subtrees into `data.nv_subtree`;
/// true when the joints are in depth-first preorder, so that the subtree of
/// every joint `i` is the joints `i..i + size` and its velocities the range
/// `idx_v..idx_v + nv_subtree` (the URDF loader's order; a tree built by hand
/// may differ). Preorder holds iff every joint's interval of `size` joints
/// lies inside its parent's.
#[allow(clippy::indexing_slicing)] // indices from the model (validated by `Model::from_parts`), `data` and inputs checked against it on entry
fn subtree_ranges(model: &Model, data: &mut Data) -> bool {
    for (j, (n, s)) in model
        .joints
        .iter()
        .zip(data.nv_subtree.iter_mut().zip(data.subtree_size.iter_mut()))
    {
        *n = j.kind.nv();
        *s = 1;
    }
    for (i, j) in model.joints.iter().enumerate().skip(1).rev() {
        let (n, s) = (data.nv_subtree[i], data.subtree_size[i]);
        data.nv_subtree[j.parent] += n;
        data.subtree_size[j.parent] += s;
    }
    model.joints.iter().enumerate().skip(1).all(|(i, j)| {
        let p = j.parent;
        i + data.subtree_size[i] <= p + data.subtree_size[p]
    })
}

/// CRBA by subtree rows (Pinocchio's world-convention CRBA): the momenta
/// `F_k = Y_i J_k` of every column first, then for each joint the row
/// block `M[i, subtree(i)] = J_i^T F[subtree(i)]` over a contiguous range of
/// columns (no walk up the parent chain). Needs preorder
/// ([`subtree_ranges`] true).
#[allow(clippy::indexing_slicing)] // indices from the model (validated by `Model::from_parts`), `data` and inputs checked against it on entry
fn crba_subtree_rows(model: &Model, data: &mut Data) {
    let nv = model.nv;
    let cols = &data.joint_jacobian_columns;
    let forces = &mut data.column_forces;
    for (j, y) in model
        .joints
        .iter()
        .zip(data.composite_origin.iter())
        .skip(1)
    {
        for k in j.idx_v..j.idx_v + j.kind.nv() {
            forces[k] = y.mul_motion(&cols[k]);
        }
    }
    let mm = data.mass_matrix.as_mut_slice();
    for (i, j) in model.joints.iter().enumerate().skip(1) {
        let r0 = j.idx_v;
        let range = r0..r0 + data.nv_subtree[i];
        if j.kind == JointType::FreeFlyer {
            // The six base rows at once: S^T F = each wrench in the base frame.
            let o = &data.world_from_joint[i];
            for (k, f) in range.clone().zip(forces[range].iter()) {
                for (r, m) in free_flyer_rows(o, f).into_iter().enumerate() {
                    set_symmetric(mm, nv, r0 + r, k, m);
                }
            }
        } else {
            let c = cols[r0];
            for (k, f) in range.clone().zip(forces[range].iter()) {
                set_symmetric(mm, nv, r0, k, c.dot(f));
            }
        }
    }
}

/// `S^T f` of a free flyer with world placement `o`: the momentum `f`
/// (world axes, about the world origin) in the base frame, `[linear;
/// angular]`: the six base rows of a mass-matrix column.
#[inline]
fn free_flyer_rows(o: &Se3, f: &Force) -> [f64; 6] {
    let lin = o.rotation.tr_mul(&f.linear);
    let ang = o
        .rotation
        .tr_mul(&(f.angular - o.translation.cross(&f.linear)));
    [lin.x, lin.y, lin.z, ang.x, ang.y, ang.z]
}

/// Writes `m` at `(r, c)` and `(c, r)` of the column-major `nv x nv`
/// matrix `mm`.
#[inline]
#[allow(clippy::indexing_slicing)] // `r, c < nv` (velocity indices of the model), `mm` is `nv x nv`
fn set_symmetric(mm: &mut [f64], nv: usize, r: usize, c: usize, m: f64) {
    mm[r + c * nv] = m;
    mm[c + r * nv] = m;
}

/// CRBA for any joint order: each column's momentum projected on the
/// joints up the parent chain.
#[allow(clippy::indexing_slicing)] // indices from the model (validated by `Model::from_parts`), `data` and inputs checked against it on entry
fn crba_ancestor_walk(model: &Model, data: &mut Data) {
    let nv = model.nv;
    let mm = data.mass_matrix.as_mut_slice();
    let cols = &data.joint_jacobian_columns;
    for (i, j) in model.joints.iter().enumerate().skip(1) {
        let y = data.composite_origin[i];
        for k in j.idx_v..j.idx_v + j.kind.nv() {
            // Momentum of the subtree moving with DoF k alone; its power on
            // every DoF of the joints from i up to the root fills column k.
            let f = y.mul_motion(&cols[k]);
            let mut a = i;
            while a > 0 {
                let ja = &model.joints[a];
                let iv = ja.idx_v;
                if ja.kind == JointType::FreeFlyer {
                    // The six base columns at once: S^T f = the wrench in
                    // the base frame.
                    let o = &data.world_from_joint[a];
                    for (r, m) in free_flyer_rows(o, &f).into_iter().enumerate() {
                        set_symmetric(mm, nv, iv + r, k, m);
                    }
                } else {
                    set_symmetric(mm, nv, iv, k, cols[iv].dot(&f));
                }
                a = ja.parent;
            }
        }
    }
}

/// Joint-space inertia matrix `M(q)` (`nv x nv`, full symmetric) by the
/// composite-rigid-body algorithm (world-frame variant).
pub fn crba<'a>(model: &Model, data: &'a mut Data, q: &[f64]) -> Result<&'a DMatrix<f64>> {
    check_data(model, data)?;
    finite_slice("q", q, model.nq)?;
    fk_positions(model, data, q);
    joint_jacobians(model, data);
    composite_inertias(model, data);
    if subtree_ranges(model, data) {
        crba_subtree_rows(model, data);
    } else {
        crba_ancestor_walk(model, data);
    }
    Ok(&data.mass_matrix)
}

/// Forward dynamics: `ddq = M(q)^-1 (tau - h(q, v))` by CRBA, RNEA and an
/// in-place Cholesky factorization; `Error::Singular` if `M` is not
/// positive definite (e.g. a massless chain).
pub fn forward_dynamics<'a>(
    model: &Model,
    data: &'a mut Data,
    q: &[f64],
    v: &[f64],
    tau: &[f64],
) -> Result<&'a DVector<f64>> {
    finite_slice("tau", tau, model.nv)?;
    finite_slice("v", v, model.nv)?;
    crba(model, data, q)?;
    rnea_impl(model, data, q, Some(v), None, true, Target::Nle);
    // M = L L^T in the lower triangle of `data.cholesky`; other modules
    // solve with this factor after calling this function
    // (`wholebody::ConstrainedDynamics`).
    let n = model.nv;
    data.cholesky.copy_from(&data.mass_matrix);
    cholesky_in_place(&mut data.cholesky, n, "mass_matrix")?;
    for ((x, t), h) in data.ddq.iter_mut().zip(tau.iter()).zip(data.nle.iter()) {
        *x = t - h;
    }
    cholesky_solve(&data.cholesky, n, data.ddq.as_mut_slice())?;
    Ok(&data.ddq)
}

/// Kinetic energy `v^T M v / 2` (J) as the sum of the bodies' energies.
pub fn kinetic_energy(model: &Model, data: &mut Data, q: &[f64], v: &[f64]) -> Result<f64> {
    check_state(model, data, q, v)?;
    fk_positions(model, data, q);
    fk_velocities(model, data, v);
    Ok(model
        .joints
        .iter()
        .zip(data.joint_velocity.iter())
        .skip(1)
        .map(|(j, vi)| j.inertia.kinetic_energy(vi))
        .sum())
}

// ------------------------------------------------------------ centroidal

/// Centroidal momentum matrix `A_G` (`6 x nv`) at `q`: maps `v` to the
/// momentum `[linear; angular]` about the CoM in world-aligned axes (the
/// chapter's `A_C`, (5.147); Pinocchio's `ccrba`). Also sets `data.com`.
#[allow(clippy::indexing_slicing)] // indices from the model (validated by `Model::from_parts`), `data` and inputs checked against it on entry
pub fn centroidal_momentum_matrix<'a>(
    model: &Model,
    data: &'a mut Data,
    q: &[f64],
) -> Result<&'a DMatrix<f64>> {
    check_data(model, data)?;
    finite_slice("q", q, model.nq)?;
    fk_positions(model, data, q);
    joint_jacobians(model, data);
    composite_inertias(model, data);
    let com = data.composite_inertia_world[0].com;
    data.com = com;
    let ag = data.centroidal_momentum_matrix.as_mut_slice();
    for (i, j) in model.joints.iter().enumerate().skip(1) {
        let y = data.composite_origin[i];
        for k in j.idx_v..j.idx_v + j.kind.nv() {
            let f = y
                .mul_motion(&data.joint_jacobian_columns[k])
                .about_point(&com);
            let col = &mut ag[6 * k..6 * k + 6];
            col[..3].copy_from_slice(f.linear.as_slice());
            col[3..].copy_from_slice(f.angular.as_slice());
        }
    }
    Ok(&data.centroidal_momentum_matrix)
}

/// Centroidal state at `(q, v)`: CoM, total mass, momentum `h_G`, its bias
/// rate `A_G_dot v`, the locked (CRB) inertia `I_C` about the CoM and the
/// system angular velocity `omega_C = I_C^-1 L_C` (4.87). `Error::Singular`
/// if `I_C` is not invertible.
#[allow(clippy::indexing_slicing)] // indices from the model (validated by `Model::from_parts`), `data` and inputs checked against it on entry
pub fn centroidal_dynamics(
    model: &Model,
    data: &mut Data,
    q: &[f64],
    v: &[f64],
) -> Result<Centroidal> {
    check_state(model, data, q, v)?;
    fk_positions(model, data, q);
    composite_inertias(model, data);
    let total = data.composite_inertia_world[0];
    let com = total.com;
    // Forward pass without gravity and with v_dot = 0: body momenta and rates.
    data.joint_velocity[0] = Motion::ZERO;
    data.joint_acceleration[0] = Motion::ZERO;
    let mut h_o = Force::ZERO;
    let mut hdot_o = Force::ZERO;
    for (i, j) in model.joints.iter().enumerate().skip(1) {
        let li = data.parent_from_joint[i];
        let vj = joint_twist(j, v);
        let vi = li.inv_act_motion(&data.joint_velocity[j.parent]) + vj;
        let ai = li.inv_act_motion(&data.joint_acceleration[j.parent]) + vi.cross_motion(&vj);
        data.joint_velocity[i] = vi;
        data.joint_acceleration[i] = ai;
        let y = &j.inertia;
        let hi = y.mul_motion(&vi);
        let fi = y.mul_motion(&ai) + vi.cross_force(&hi);
        let o = &data.world_from_joint[i];
        h_o += o.act_force(&hi);
        hdot_o += o.act_force(&fi);
    }
    let momentum = h_o.about_point(&com);
    let momentum_bias = hdot_o.about_point(&com);
    let locked = total.rotational;
    let inv = locked.try_inverse().ok_or(Error::Singular {
        name: "locked_inertia",
    })?;
    data.com = com;
    Ok(Centroidal {
        com,
        mass: total.mass,
        momentum,
        momentum_bias,
        locked_inertia: locked,
        system_angular_velocity: inv * momentum.angular,
    })
}

/// Coupling inertia `H_C` (`3 x (nv - 6)`) of (5.91): the joint columns of
/// the angular rows of `A_G`, so that `L_C = I_C omega_B + H_C theta_dot`;
/// written into `h_c`, and `J_omega = I_C^-1 H_C` into `j_omega` (both
/// `3 x (nv - 6)`). Needs a floating base. Calls
/// [`centroidal_momentum_matrix`] first.
#[allow(clippy::indexing_slicing)] // indices from the model (validated by `Model::from_parts`), `data` and inputs checked against it on entry
pub fn coupling_inertia(
    model: &Model,
    data: &mut Data,
    q: &[f64],
    h_c: &mut DMatrix<f64>,
    j_omega: &mut DMatrix<f64>,
) -> Result<Matrix3<f64>> {
    if !model.has_floating_base() {
        return Err(Error::InvalidSetting {
            name: "model",
            reason: "coupling inertia needs a floating base",
        });
    }
    let nj = model.nv - 6;
    for (name, m) in [("h_c", &*h_c), ("j_omega", &*j_omega)] {
        if m.nrows() != 3 || m.ncols() != nj {
            return Err(Error::DimensionMismatch {
                name,
                expected: 3 * nj,
                got: m.nrows() * m.ncols(),
            });
        }
    }
    centroidal_momentum_matrix(model, data, q)?;
    let locked = data.composite_inertia_world[0].rotational;
    let inv = locked.try_inverse().ok_or(Error::Singular {
        name: "locked_inertia",
    })?;
    for c in 0..nj {
        let col = Vec3::new(
            data.centroidal_momentum_matrix[(3, 6 + c)],
            data.centroidal_momentum_matrix[(4, 6 + c)],
            data.centroidal_momentum_matrix[(5, 6 + c)],
        );
        let jw = inv * col;
        for r in 0..3 {
            h_c[(r, c)] = col[r];
            j_omega[(r, c)] = jw[r];
        }
    }
    Ok(locked)
}
